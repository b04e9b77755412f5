//! Hand configuration (`handconfig`, sigml.md §3.3).

use std::borrow::Cow;

use super::location::{BodySite, FingerPart};
use super::vocabulary::{
    AttrValue, DigitPair, Digits, Direction, Direction8, Finger, Side, vocabulary,
};

/// One `handconfig`: every attribute of sigml.md §3.3.1, in the DTD's processing order
/// (later ones may override what earlier ones implied). All optional; booleans default
/// `false`. The converter writes handshape, finger direction and palm orientation as three
/// separate `handconfig`s; hand-written files merge them — both mean the same.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandConfig {
    /// The "hand" is really this body part (inside `nonmanualconfig` / `nonman_motion`).
    pub bodypart: Option<BodySite>,
    /// Side of `bodypart`.
    pub side: Option<Side>,
    /// Base form.
    pub handshape: Option<Handshape>,
    /// Second end of "between two handshapes".
    pub second_handshape: Option<Handshape>,
    /// Handshape only approximate.
    pub approx_shape: bool,
    /// Spreading of the extended fingers 0..=2.
    pub splay: Option<Splay>,
    /// Bending of the base form's fingers.
    pub mainbend: Option<Bend>,
    pub second_mainbend: Option<Bend>,
    /// Thumb position.
    pub thumbpos: Option<ThumbPos>,
    pub second_thumbpos: Option<ThumbPos>,
    /// Opening of a cee shape.
    pub ceeopening: Option<CeeOpening>,
    pub second_ceeopening: Option<CeeOpening>,
    /// Non-standard selection of fingers (2–5).
    pub specialfingers: Option<Digits>,
    /// Digits that do not take `mainbend`.
    pub exempteddigits: Option<Digits>,
    /// Explicit bending of digit 1..=5 (`bend1` … `bend5`): index 0 = thumb.
    pub bend: [Option<Bend>; 5],
    /// Finger crossing: first digit touches the second …
    pub contactpair: Option<DigitPair>,
    /// … at this part of the first digit.
    pub contactkind: Option<FingerPart>,
    pub second_contactpair: Option<DigitPair>,
    pub second_contactkind: Option<FingerPart>,
    /// Thumb placed between these two fingers.
    pub thumbbetween: Option<DigitPair>,
    /// Thumb enclosed by the bent fingers.
    pub thumbenclosed: bool,
    /// Part of the finger(s) the thumb touches.
    pub thumbcontact: Option<FingerPart>,
    /// With several combining fingers: the one opposite the thumb.
    pub opposedfinger: Option<Finger>,
    /// Change into this posture finger by finger.
    pub successivefingers: Option<SuccessiveFingers>,
    /// Extended finger direction.
    pub extfidir: Option<Direction>,
    pub second_extfidir: Option<Direction>,
    pub abs_extfidir: bool,
    pub rel_extfidir: bool,
    pub approx_extfidir: bool,
    /// Palm orientation: the direction the palm faces.
    pub palmor: Option<Direction8>,
    pub second_palmor: Option<Direction8>,
    pub abs_palmor: bool,
    pub rel_palmor: bool,
    pub approx_palmor: bool,
}

/// Bending of the three joints of a digit (base knuckle first), each 0 (straight) ..= 4
/// (maximal, about 90°), written either by name or as a three-digit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bend {
    Named(BendName),
    Code([u8; 3]),
}

impl Bend {
    /// The joint values 0..=4 (named forms expanded: `bent` = 400, `round` = 222, …).
    pub fn joints(self) -> [u8; 3] {
        match self {
            Bend::Code(c) => c,
            Bend::Named(n) => match n {
                BendName::Bent => [4, 0, 0],
                BendName::Round => [2, 2, 2],
                BendName::Hooked => [0, 4, 4],
                BendName::Dblbent => [4, 4, 0],
                BendName::Dblhooked => [4, 4, 4],
                BendName::Halfbent => [2, 0, 0],
            },
        }
    }
}

impl AttrValue for Bend {
    fn parse_value(text: &str) -> Option<Self> {
        if let Some(n) = BendName::from_code(text) {
            return Some(Bend::Named(n));
        }
        codes::<3>(text).map(Bend::Code)
    }
    fn value(&self) -> Cow<'static, str> {
        match self {
            Bend::Named(n) => Cow::Borrowed(n.code()),
            Bend::Code(c) => Cow::Owned(c.iter().map(|d| char::from(b'0' + d)).collect()),
        }
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("bent, round, hooked, dblbent, dblhooked, halfbent or three digits 0-4")
    }
}

/// Thumb position: by name or as a two-digit code (spread angle, rotation in front of the
/// palm; each 0..=4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ThumbPos {
    Named(ThumbName),
    Code([u8; 2]),
}

impl ThumbPos {
    /// The two angle codes (named forms expanded: `out` = 40, `halfout` = 20, `across` = 24,
    /// `opposed` = 44).
    pub fn angles(self) -> [u8; 2] {
        match self {
            ThumbPos::Code(c) => c,
            ThumbPos::Named(n) => match n {
                ThumbName::Out => [4, 0],
                ThumbName::Halfout => [2, 0],
                ThumbName::Across => [2, 4],
                ThumbName::Opposed => [4, 4],
            },
        }
    }
}

impl AttrValue for ThumbPos {
    fn parse_value(text: &str) -> Option<Self> {
        if let Some(n) = ThumbName::from_code(text) {
            return Some(ThumbPos::Named(n));
        }
        codes::<2>(text).map(ThumbPos::Code)
    }
    fn value(&self) -> Cow<'static, str> {
        match self {
            ThumbPos::Named(n) => Cow::Borrowed(n.code()),
            ThumbPos::Code(c) => Cow::Owned(c.iter().map(|d| char::from(b'0' + d)).collect()),
        }
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("out, halfout, across, opposed or two digits 0-4")
    }
}

/// Finger spreading, 0 (together) ..= 2 (maximal).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Splay(pub u8);

impl AttrValue for Splay {
    fn parse_value(text: &str) -> Option<Self> {
        match text {
            "0" => Some(Splay(0)),
            "1" => Some(Splay(1)),
            "2" => Some(Splay(2)),
            _ => None,
        }
    }
    fn value(&self) -> Cow<'static, str> {
        Cow::Owned(self.0.to_string())
    }
    fn expected() -> Cow<'static, str> {
        Cow::Borrowed("0, 1 or 2")
    }
}

/// `N` digits each 0..=4.
fn codes<const N: usize>(text: &str) -> Option<[u8; N]> {
    let bytes = text.as_bytes();
    if bytes.len() != N {
        return None;
    }
    let mut out = [0u8; N];
    for (slot, b) in out.iter_mut().zip(bytes) {
        if !(b'0'..=b'4').contains(b) {
            return None;
        }
        *slot = b - b'0';
    }
    Some(out)
}

vocabulary! {
    /// HamNoSys base handshape (plus `nondominant`, only in `handshape`).
    Handshape {
        Fist = "fist",
        Flat = "flat",
        Finger2 = "finger2",
        Finger23 = "finger23",
        Finger23Spread = "finger23spread",
        Finger2345 = "finger2345",
        Pinch12 = "pinch12",
        PinchAll = "pinchall",
        Pinch12Open = "pinch12open",
        Cee12 = "cee12",
        CeeAll = "ceeall",
        Cee12Open = "cee12open",
        Nondominant = "nondominant",
    }
}

vocabulary! {
    /// Opening of a cee shape.
    CeeOpening {
        Tight = "tight",
        Slack = "slack",
    }
}

vocabulary! {
    /// Order in which fingers change posture.
    SuccessiveFingers {
        TowardsThumb = "towards_thumb",
        TowardsPinky = "towards_pinky",
    }
}

vocabulary! {
    /// Named bending of finger joints.
    BendName {
        Bent = "bent",
        Round = "round",
        Hooked = "hooked",
        Dblbent = "dblbent",
        Dblhooked = "dblhooked",
        Halfbent = "halfbent",
    }
}

vocabulary! {
    /// Named thumb position.
    ThumbName {
        Out = "out",
        Halfout = "halfout",
        Across = "across",
        Opposed = "opposed",
    }
}
