//! Handshapes: the local rotations of the 19 digit joints of one hand (`?TH1-3`, `?MC2-5`,
//! `?IF1-3`, `?MF1-3`, `?RF1-3`, `?PF1-3`) for a SiGML hand configuration.
//!
//! Two steps, both pure:
//! 1. [`Hands::params`]: a `handconfig` (base form, `mainbend`, `thumbpos`, `ceeopening`,
//!    `specialfingers`, `exempteddigits`, `bend1..5`, `splay`, `thumbenclosed`,
//!    `thumbbetween`, and the `second_*` between-values) becomes [`ShapeParams`]: per finger
//!    the bends of its three joints and its splay, and the thumb's 5-number vector, all in the
//!    quarter-limit units of config.xml's `avatargeometry` hand tables (avatar-files.md
//!    §2.2.13).
//! 2. [`Hands::pose`]: the parameters become joint rotations through the avatar's geometry.
//!
//! The geometry was measured on Animgen's output for anna (where it reproduces Animgen's
//! static finger rotations to a median of 0.4° per sign):
//! - A *hand frame* per hand: the wrist frame turned about its long axis (+X) so that its Z
//!   axis lies along the knuckle line from the ring to the index base knuckle.
//! - Finger base joint, in the hand frame: `Ry(-spread) · Rz(bend) · Ry(-splay) · Rx(twist)`.
//!   `splay` runs from `flatsplay` to `fistsplay` as the finger bends, `twist` keeps the bind
//!   pose's twist and adds `-2 · fisttwist` at a full bend; `spread` (the 4th bend number) fans
//!   the spread fingers from `maxsplay` (the one nearest the thumb) to `minsplay` (the one
//!   nearest the little finger) and fades out as the base joint bends.
//! - Middle and end joints: hinges about the hand frame's Z (turned by the bind twist).
//! - Thumb base: proper Euler angles `Rz(e1) · Rx(e2) · Rz(e3)` in a frame fixed to the hand
//!   frame (first axis along the hand's −X, last along the thumb bone); its constant twist
//!   about the bone comes from the bind pose. Thumb middle and end joints hinge about that
//!   frame's Y axis by `e4`, `e5`.
//! - The left hand is the mirror image (its joint frames are the right's reflected in their
//!   XZ plane), computed from the left hand's own bones.
//!
//! Over time (also measured on anna): a change of handshape blends the *parameters* —
//! [`Hands::changing_pose`] with [`shape_progress`], a first-order approach at config's
//! handshape controller rate (58 % after 40 ms), much faster than the arm's transition — and
//! the non-dominant hand of a one-handed sign keeps the rest handshape ([`Hands::rest_pose`])
//! throughout.
//!
//! ```
//! use signcast_sigml::document::{HandConfig, Handshape};
//! use signcast_synth::handshape::{Hands, Side, bone_names};
//!
//! let hands = Hands::new(
//!     &signcast_synth::handshape::testing::tables(),
//!     &signcast_synth::handshape::testing::skeleton(),
//!     None,
//! )
//! .unwrap();
//! let fist = HandConfig { handshape: Some(Handshape::Fist), ..HandConfig::default() };
//! let pose = hands.hand_pose(&fist, Side::Right).unwrap();
//! assert_eq!(bone_names(Side::Right)[5], "RIF2");
//! // The index middle joint of a fist bends by its full limit (1.8 rad in these tables).
//! assert!((pose.rotations[5].angle_between(glam::Quat::IDENTITY) - 1.8).abs() < 0.01);
//! ```

mod params;
mod rig;
pub mod testing;

use glam::Quat;
use signcast_avatar::Avatar;
use signcast_avatar::asd::Asd;
use signcast_avatar::config::HandTables;
use signcast_avatar::xml::Element;
use signcast_sigml::document::HandConfig;

pub use params::ShapeParams;

/// Which hand. The right hand is the dominant one (DESIGN.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Right,
    Left,
}

impl Side {
    /// The side letter of joint names (`R`, `L`).
    pub fn letter(self) -> char {
        match self {
            Side::Right => 'R',
            Side::Left => 'L',
        }
    }
}

/// The 19 digit joints of a hand without the side letter, in the order of
/// [`HandPose::rotations`] (the order cascmp.py reports them in).
pub const JOINTS: [&str; 19] = [
    "TH1", "TH2", "TH3", "MC2", "IF1", "IF2", "IF3", "MC3", "MF1", "MF2", "MF3", "MC4", "RF1",
    "RF2", "RF3", "MC5", "PF1", "PF2", "PF3",
];

const RIGHT: [&str; 19] = [
    "RTH1", "RTH2", "RTH3", "RMC2", "RIF1", "RIF2", "RIF3", "RMC3", "RMF1", "RMF2", "RMF3", "RMC4",
    "RRF1", "RRF2", "RRF3", "RMC5", "RPF1", "RPF2", "RPF3",
];
const LEFT: [&str; 19] = [
    "LTH1", "LTH2", "LTH3", "LMC2", "LIF1", "LIF2", "LIF3", "LMC3", "LMF1", "LMF2", "LMF3", "LMC4",
    "LRF1", "LRF2", "LRF3", "LMC5", "LPF1", "LPF2", "LPF3",
];

/// The joint names of one hand, in the order of [`HandPose::rotations`].
pub fn bone_names(side: Side) -> [&'static str; 19] {
    match side {
        Side::Right => RIGHT,
        Side::Left => LEFT,
    }
}

/// Local rotations (full, relative to the parent joint, as in CAS `rot`) of one hand's 19
/// digit joints, in the order of [`JOINTS`]. The metacarpals (`MC2..5`) keep their bind
/// rotation; on avatars without metacarpals their entries are the identity and unused (see
/// [`Hands::bone_indices`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandPose {
    pub rotations: [Quat; 19],
}

impl HandPose {
    /// Per-joint spherical interpolation from `self` (s = 0) to `other` (s = 1), on the short
    /// arc. `s` is clamped to 0..=1.
    pub fn blend(&self, other: &HandPose, s: f32) -> HandPose {
        let s = if s.is_finite() {
            s.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut rotations = self.rotations;
        for (r, &b) in rotations.iter_mut().zip(&other.rotations) {
            let b = if r.dot(b) < 0.0 { -b } else { b };
            *r = r.slerp(b, s).normalize();
        }
        HandPose { rotations }
    }

    /// The rotation of a joint named without its side letter (`"IF2"`).
    pub fn rotation(&self, joint: &str) -> Option<Quat> {
        JOINTS
            .iter()
            .position(|j| *j == joint)
            .and_then(|i| self.rotations.get(i).copied())
    }
}

/// The handshape part of a hand configuration, all that its joint rotations depend on
/// (configurations that differ only in orientation have the same one).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeSpec(params::Spec);

impl ShapeSpec {
    pub fn of(config: &HandConfig) -> ShapeSpec {
        ShapeSpec(params::Spec::from_config(config))
    }

    /// Whether `a` and `b` have the same handshape part (`ShapeSpec::of` equal for both).
    pub fn same(a: &HandConfig, b: &HandConfig) -> bool {
        params::Spec::same_config(a, b)
    }
}

/// Why a hand shape cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandshapeError {
    /// The hand configuration names no base handshape.
    #[error("handconfig has no handshape")]
    NoHandshape,
    /// The base handshape is not in the avatar's hand tables.
    #[error("handshape {0:?} is not in config avatargeometry/handshapes")]
    UnknownHandshape(String),
    /// The handshape's class is not in the hand tables.
    #[error(
        "handshape {handshape:?}: class {class:?} is not in config avatargeometry/handshapeclasses"
    )]
    UnknownClass { handshape: String, class: String },
    /// A thumb position or bend modifier is missing from the handshape's class.
    #[error("config avatargeometry/handshapeclasses/{class}: no {key:?} entry")]
    MissingClassEntry { class: String, key: String },
    /// A bend or thumb vector has the wrong number of values.
    #[error("{what}: {found} numbers, expected {expected}")]
    BadVector {
        what: String,
        found: usize,
        expected: &'static str,
    },
    /// A value of the hand configuration is not understood.
    #[error("{attribute}={value:?}: {problem}")]
    BadValue {
        attribute: String,
        value: String,
        problem: String,
    },
    /// A digit joint the hand needs is not in asd.xml.
    #[error("asd.xml: joint {0} is missing")]
    MissingJoint(String),
    /// The hand's bones cannot give a hand frame (e.g. index and ring knuckles coincide).
    #[error("asd.xml: {0}")]
    Geometry(String),
    /// config's `waitgesture` has no usable hand configuration.
    #[error("config waitgesture: {0}")]
    Rest(String),
}

/// One avatar's hands: its hand tables, both hands' geometry and the rest handshape. Built
/// once per avatar; every method is pure.
#[derive(Debug, Clone)]
pub struct Hands {
    tables: HandTables,
    index: params::TableIndex,
    rigs: [rig::Rig; 2],
    rest: ShapeParams,
    shape_rate: f32,
}

/// Rate (per second) of Animgen's handshape controller when config does not give one
/// (COMMON's `controllers/handshape@timeConstant`).
pub const DEFAULT_SHAPE_RATE: f32 = 20.0;

impl Hands {
    /// From a loaded avatar: its merged config's hand tables and wait gesture, and its asd.xml
    /// skeleton.
    pub fn from_avatar(avatar: &Avatar) -> Result<Hands, HandshapeError> {
        let mut hands = Hands::new(
            &avatar.config.hands,
            &avatar.asd,
            avatar.config.wait_gesture(),
        )?;
        if let Ok(rate) = avatar.config.f32("controllers/handshape", "timeConstant")
            && rate.is_finite()
            && rate > 0.0
        {
            hands.shape_rate = rate;
        }
        Ok(hands)
    }

    /// From the parts: hand tables, skeleton and the `<waitgesture>` element (`None`: the rest
    /// handshape of COMMON's wait gesture, a relaxed flat hand).
    pub fn new(
        tables: &HandTables,
        asd: &Asd,
        wait: Option<&Element>,
    ) -> Result<Hands, HandshapeError> {
        let limits = rig::DigitLimits::new(tables);
        let index = params::TableIndex::new(tables);
        let thumbs = index.thumb_vectors();
        let rigs = [
            rig::Rig::new(asd, Side::Right, &limits, &thumbs)?,
            rig::Rig::new(asd, Side::Left, &limits, &thumbs)?,
        ];
        for l in &tables.finger_limits {
            let values = [
                l.base,
                l.midjoint,
                l.endjoint,
                l.basezero,
                l.midjointzero,
                l.endjointzero,
                l.minsplay,
                l.maxsplay,
            ];
            let optional = [l.flatsplay, l.fistsplay, l.fisttwist];
            if !values
                .iter()
                .chain(optional.iter().flatten())
                .all(|v| v.is_finite())
            {
                return Err(HandshapeError::BadValue {
                    attribute: format!("avatargeometry/fingerlimits digit {}", l.digit),
                    value: format!("{l:?}"),
                    problem: "a limit is not a finite number".into(),
                });
            }
        }
        let spec = match wait {
            Some(w) => params::Spec::from_wait_gesture(w)?,
            None => params::Spec::relaxed(),
        };
        let rest = params::compute(tables, &index, &spec, None)
            .map_err(|e| HandshapeError::Rest(e.to_string()))?;
        Ok(Hands {
            tables: tables.clone(),
            index,
            rigs,
            rest,
            shape_rate: DEFAULT_SHAPE_RATE,
        })
    }

    /// The parameters of a hand configuration (between-values resolved to the midpoint).
    /// The `nondominant` base form (a relaxed hand) gives the rest handshape.
    pub fn params(&self, config: &HandConfig) -> Result<ShapeParams, HandshapeError> {
        self.spec_params(&ShapeSpec::of(config))
    }

    /// [`Hands::params`] of a configuration's handshape part.
    pub fn spec_params(&self, spec: &ShapeSpec) -> Result<ShapeParams, HandshapeError> {
        params::compute(&self.tables, &self.index, &spec.0, Some(&self.rest))
    }

    /// The joint rotations of `side`'s hand for these parameters.
    pub fn pose(&self, params: &ShapeParams, side: Side) -> HandPose {
        let mut pose = HandPose {
            rotations: [Quat::IDENTITY; 19],
        };
        self.pose_into(params, side, &mut pose.rotations);
        pose
    }

    /// [`Hands::pose`]'s rotations written into `rotations` (the caller's: a pose is not
    /// copied on its way out).
    pub fn pose_into(&self, params: &ShapeParams, side: Side, rotations: &mut [Quat; 19]) {
        self.rig(side).pose_into(params, rotations);
    }

    /// [`Hands::params`] then [`Hands::pose`].
    pub fn hand_pose(&self, config: &HandConfig, side: Side) -> Result<HandPose, HandshapeError> {
        self.shape_pose(&ShapeSpec::of(config), side)
    }

    /// [`Hands::hand_pose`] of a configuration's handshape part.
    pub fn shape_pose(&self, spec: &ShapeSpec, side: Side) -> Result<HandPose, HandshapeError> {
        Ok(self.pose(&self.spec_params(spec)?, side))
    }

    /// The rest handshape (config's wait gesture), for the start and end of a clip.
    pub fn rest_params(&self) -> &ShapeParams {
        &self.rest
    }

    /// The rest pose of `side`'s hand.
    pub fn rest_pose(&self, side: Side) -> HandPose {
        self.pose(&self.rest, side)
    }

    /// The handshape controller's rate (per second) for [`shape_progress`]: config's
    /// `controllers/handshape@timeConstant` via [`Hands::from_avatar`], else
    /// [`DEFAULT_SHAPE_RATE`].
    pub fn shape_rate(&self) -> f32 {
        self.shape_rate
    }

    /// The hand `elapsed` seconds into a change from `from` to `to`, as Animgen moves it: a
    /// blend of the parameters (not of the rotations) at [`shape_progress`].
    pub fn changing_pose(
        &self,
        from: &ShapeParams,
        to: &ShapeParams,
        elapsed: f32,
        side: Side,
    ) -> HandPose {
        self.pose(
            &from.blend(to, shape_progress(elapsed, self.shape_rate)),
            side,
        )
    }

    /// Index in asd.xml's joint list of each entry of [`HandPose::rotations`]; `None` for a
    /// metacarpal the avatar does not have.
    pub fn bone_indices(&self, side: Side) -> [Option<usize>; 19] {
        self.rig(side).joints
    }

    fn rig(&self, side: Side) -> &rig::Rig {
        match side {
            Side::Right => &self.rigs[0],
            Side::Left => &self.rigs[1],
        }
    }
}

/// How far a handshape change has got `elapsed` seconds after it started, 0..=1.
///
/// Animgen changes handshapes in parameter space — its in-between frames are
/// `pose(from.blend(&to, s))`, within 0.2° on anna, where a per-joint slerp is off by up to
/// 1.4° — with `s` tracking the target like a first-order controller whose rate is config's
/// `controllers/handshape@timeConstant` (20 per second; `s` ≈ 0.58, 0.84, 0.92, 0.96, 0.98
/// at 40 ms steps after the wait posture). The change starts with the movement into the
/// posture, not at its end.
pub fn shape_progress(elapsed: f32, time_constant: f32) -> f32 {
    // NaN elapsed counts as not started.
    if elapsed.is_nan() || elapsed <= 0.0 {
        return 0.0;
    }
    if !time_constant.is_finite() || time_constant <= 0.0 {
        return 1.0;
    }
    (1.0 - (-time_constant * elapsed).exp()).clamp(0.0, 1.0)
}

/// Overlays the handshape attributes given in `later` onto `base` (the union of a sign's
/// `handconfig` items, later ones winning). A `later` with a new `handshape` starts afresh:
/// the modifiers of the old base form do not carry over.
pub fn overlay(base: &HandConfig, later: &HandConfig) -> HandConfig {
    let mut out = if later.handshape.is_some() {
        HandConfig {
            extfidir: base.extfidir,
            second_extfidir: base.second_extfidir,
            abs_extfidir: base.abs_extfidir,
            rel_extfidir: base.rel_extfidir,
            approx_extfidir: base.approx_extfidir,
            palmor: base.palmor,
            second_palmor: base.second_palmor,
            abs_palmor: base.abs_palmor,
            rel_palmor: base.rel_palmor,
            approx_palmor: base.approx_palmor,
            ..HandConfig::default()
        }
    } else {
        base.clone()
    };
    macro_rules! take {
        ($($f:ident),*) => { $( if later.$f.is_some() { out.$f = later.$f.clone(); } )* };
    }
    take!(
        bodypart,
        side,
        handshape,
        second_handshape,
        splay,
        mainbend,
        second_mainbend,
        thumbpos,
        second_thumbpos,
        ceeopening,
        second_ceeopening,
        specialfingers,
        exempteddigits,
        contactpair,
        contactkind,
        second_contactpair,
        second_contactkind,
        thumbbetween,
        thumbcontact,
        opposedfinger,
        successivefingers,
        extfidir,
        second_extfidir,
        palmor,
        second_palmor
    );
    for (o, l) in out.bend.iter_mut().zip(&later.bend) {
        if l.is_some() {
            *o = *l;
        }
    }
    out.approx_shape |= later.approx_shape;
    out.thumbenclosed |= later.thumbenclosed;
    out.abs_extfidir |= later.abs_extfidir;
    out.rel_extfidir |= later.rel_extfidir;
    out.approx_extfidir |= later.approx_extfidir;
    out.abs_palmor |= later.abs_palmor;
    out.rel_palmor |= later.rel_palmor;
    out.approx_palmor |= later.approx_palmor;
    out
}

#[cfg(test)]
mod tests;
