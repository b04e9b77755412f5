//! Motions (sigml.md §3.5): simple and composite, with their common attributes and
//! repetitions.

use super::handshape::HandConfig;
use super::location::{Location, SimpleLocation};
use super::vocabulary::{
    Digits, Direction, Direction8, EllipseDirection, IncrDecr, LocName, Size, vocabulary,
};
use super::{HandConfigItem, Timing};

/// One motion: what moves ([`MotionKind`]) and the common motion attributes.
///
/// `changeposture` and `nomotion` take no common attributes; for them `attrs` is always the
/// default.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub kind: MotionKind,
    pub attrs: MotionAttrs,
}

impl Motion {
    /// A motion with default common attributes.
    pub fn new(kind: MotionKind) -> Self {
        Self {
            kind,
            attrs: MotionAttrs::default(),
        }
    }
}

/// The common motion attribute set (sigml.md §3.5.1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionAttrs {
    pub timing: Timing,
    /// Quick.
    pub fast: bool,
    pub slow: bool,
    /// With effort.
    pub tense: bool,
    /// HamNoSys "rest" modality (meaning uncertain).
    pub rest: bool,
    /// Stop abruptly at the end.
    pub halt: bool,
    /// The older single-valued form of the manner flags.
    pub manner: Option<Manner>,
    /// Bounce in space or on contact.
    pub bouncing: bool,
    /// (seq_motion) the parts blend into one continuous movement.
    pub fused: bool,
    /// The hands alternate.
    pub alternating: bool,
    pub second_alternating: bool,
    /// Left/right of the motion taken literally (meaning uncertain).
    pub abs_motion: bool,
}

impl MotionAttrs {
    /// Whether `manner` `m` applies, from either the flag or the single-valued attribute.
    pub fn has_manner(&self, m: Manner) -> bool {
        self.manner == Some(m)
            || match m {
                Manner::Fast => self.fast,
                Manner::Slow => self.slow,
                Manner::Tense => self.tense,
                Manner::Rest => self.rest,
                Manner::Halt => self.halt,
            }
    }
}

/// What a motion does.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionKind {
    /// `directedmotion`: straight movement.
    Directed(DirectedMotion),
    /// `circularmotion`.
    Circular(CircularMotion),
    /// `wristmotion`: movement at the wrist, in place.
    Wrist {
        motion: WristMotionKind,
        size: Option<Size>,
    },
    /// `crossmotion` (obsolete HamNoSys 2).
    Cross(CrossKind),
    /// `fingerplay`: fingers wiggle, limited to `digits` when given.
    Fingerplay { digits: Option<Digits> },
    /// `changeposture`: only change to the posture of the enclosing `tgt_motion`.
    ChangePosture { def_locname: Option<LocName> },
    /// `nomotion`: no movement (e.g. the still hand of a `split_motion`).
    NoMotion,
    /// `nonman_motion`: motion of a non-manual articulator named by a `handconfig`.
    Nonmanual {
        articulator: HandConfig,
        motion: Box<Motion>,
    },
    /// `par_motion`: simultaneous.
    Par(Vec<Motion>),
    /// `seq_motion`: one after another (`attrs.fused` blends them).
    Seq(Vec<Motion>),
    /// `split_motion`: dominant, then non-dominant hand.
    Split {
        dominant: Box<Motion>,
        nondominant: Box<Motion>,
    },
    /// `rpt_motion`: repeat the child.
    Repeat {
        motion: Box<Motion>,
        repetition: RepetitionAttrs,
    },
    /// `tgt_motion`: perform the motion so that it ends in the target posture / location.
    Target {
        motion: Box<Motion>,
        hand_configs: Vec<HandConfigItem>,
        location: Option<Location>,
    },
}

/// Zigzag / wavy modulation of a motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Zigzag {
    pub style: Option<ZigzagStyle>,
    pub size: Option<Size>,
    pub incrdecr: Option<IncrDecr>,
    pub incrdecr_size: Option<Size>,
}

/// `directedmotion` (sigml.md §3.5.2).
#[derive(Debug, Clone, PartialEq)]
pub struct DirectedMotion {
    pub direction: Direction,
    pub size: Option<Size>,
    /// Between two directions.
    pub second_direction: Option<Direction>,
    pub second_size: Option<Size>,
    /// Arc bulging towards this side.
    pub curve: Option<Direction8>,
    pub curve_size: Option<Size>,
    pub zigzag: Zigzag,
    /// The zigzag's size change was spelled `incrdecr` / `incrdecr_size` (the reference
    /// converter's DTD-invalid spelling) instead of `zigzag_incrdecr`. Same meaning; kept so
    /// that converter output is written back as read.
    pub converter_incrdecr: bool,
    /// Plane of the zigzag.
    pub ellipse_direction: Option<EllipseDirection>,
    pub def_locname: Option<LocName>,
    /// Location touched in passing (brushing contact).
    pub brushing: Option<SimpleLocation>,
}

impl DirectedMotion {
    /// A straight motion in `direction` with nothing else specified.
    pub fn new(direction: Direction) -> Self {
        Self {
            direction,
            size: None,
            second_direction: None,
            second_size: None,
            curve: None,
            curve_size: None,
            zigzag: Zigzag::default(),
            converter_incrdecr: false,
            ellipse_direction: None,
            def_locname: None,
            brushing: None,
        }
    }
}

/// `circularmotion` (sigml.md §3.5.2).
#[derive(Debug, Clone, PartialEq)]
pub struct CircularMotion {
    /// The circle's axis (`hamcircleX` gives `axis = X`).
    pub axis: Direction,
    pub second_axis: Option<Direction>,
    pub size: Option<Size>,
    /// Clock position where the circle starts.
    pub start: Option<Direction8>,
    /// Clock position where it ends.
    pub end: Option<Direction8>,
    /// Extra revolution(s).
    pub clockplus: bool,
    pub second_clockplus: bool,
    /// Elliptical circle.
    pub ellipse_direction: Option<EllipseDirection>,
    pub ellipse_size: Option<Size>,
    /// Zigzag perpendicular to the circle's plane.
    pub zigzag: Zigzag,
    /// The circle grows / shrinks.
    pub incrdecr: Option<IncrDecr>,
    pub incrdecr_size: Option<Size>,
    pub def_locname: Option<LocName>,
    /// Location touched in passing.
    pub brushing: Option<SimpleLocation>,
}

impl CircularMotion {
    /// A circle around `axis` with nothing else specified.
    pub fn new(axis: Direction) -> Self {
        Self {
            axis,
            second_axis: None,
            size: None,
            start: None,
            end: None,
            clockplus: false,
            second_clockplus: false,
            ellipse_direction: None,
            ellipse_size: None,
            zigzag: Zigzag::default(),
            incrdecr: None,
            incrdecr_size: None,
            def_locname: None,
            brushing: None,
        }
    }
}

/// Repetition attributes of `rpt_motion` (sigml.md §3.5.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RepetitionAttrs {
    pub repetition: Option<Repetition>,
    /// A second repetition symbol of the same group.
    pub second_repetition: Option<Repetition>,
    /// Each repetition larger / smaller.
    pub incrdecr: Option<IncrDecr>,
    pub incrdecr_size: Option<Size>,
    /// The start position moves in this direction between repetitions.
    pub baseshift: Option<Direction>,
    pub baseshift_size: Option<Size>,
    pub baseshift_incrdecr: Option<IncrDecr>,
    pub baseshift_incrdecr_size: Option<Size>,
    /// Vary the start positions of the repetitions.
    pub approx_repetition: bool,
    /// Plane of the varied start positions.
    pub ellipse_direction: Option<EllipseDirection>,
}

vocabulary! {
    /// Kind of repetition of `rpt_motion`.
    Repetition {
        Fromstart = "fromstart",
        FromstartSeveral = "fromstart_several",
        Tofroto = "tofroto",
        Manyrandom = "manyrandom",
        Continue = "continue",
        ContinueSeveral = "continue_several",
        Reverse = "reverse",
        Swap = "swap",
    }
}

vocabulary! {
    /// Manner of a motion (the single-valued `manner` attribute).
    Manner {
        Fast = "fast",
        Slow = "slow",
        Tense = "tense",
        Rest = "rest",
        Halt = "halt",
    }
}

vocabulary! {
    /// Movement at the wrist.
    WristMotionKind {
        Nodding = "nodding",
        Swinging = "swinging",
        Twisting = "twisting",
        StirClockwise = "stircw",
        StirCounterClockwise = "stirccw",
    }
}

vocabulary! {
    /// Obsolete HamNoSys 2 crossing movement.
    CrossKind {
        Plus = "plus",
        X = "x",
    }
}

vocabulary! {
    /// Zigzag or wavy line.
    ZigzagStyle {
        Zigzag = "zigzag",
        Wavy = "wavy",
    }
}
