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

impl HandConfig {
    /// Whether no attribute is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Lay `other` over this configuration: every attribute `other` gives replaces this
    /// one's; flags set in either stay set. This is how several `handconfig`s form one
    /// configuration (sigml.md §3.1; valid SiGML never gives conflicting values).
    pub fn overlay(&mut self, other: &HandConfig) {
        if other.bodypart.is_some() {
            self.bodypart.clone_from(&other.bodypart);
        }
        if other.side.is_some() {
            self.side.clone_from(&other.side);
        }
        if other.handshape.is_some() {
            self.handshape.clone_from(&other.handshape);
        }
        if other.second_handshape.is_some() {
            self.second_handshape.clone_from(&other.second_handshape);
        }
        if other.splay.is_some() {
            self.splay.clone_from(&other.splay);
        }
        if other.mainbend.is_some() {
            self.mainbend.clone_from(&other.mainbend);
        }
        if other.second_mainbend.is_some() {
            self.second_mainbend.clone_from(&other.second_mainbend);
        }
        if other.thumbpos.is_some() {
            self.thumbpos.clone_from(&other.thumbpos);
        }
        if other.second_thumbpos.is_some() {
            self.second_thumbpos.clone_from(&other.second_thumbpos);
        }
        if other.ceeopening.is_some() {
            self.ceeopening.clone_from(&other.ceeopening);
        }
        if other.second_ceeopening.is_some() {
            self.second_ceeopening.clone_from(&other.second_ceeopening);
        }
        if other.specialfingers.is_some() {
            self.specialfingers.clone_from(&other.specialfingers);
        }
        if other.exempteddigits.is_some() {
            self.exempteddigits.clone_from(&other.exempteddigits);
        }
        if other.contactpair.is_some() {
            self.contactpair.clone_from(&other.contactpair);
        }
        if other.contactkind.is_some() {
            self.contactkind.clone_from(&other.contactkind);
        }
        if other.second_contactpair.is_some() {
            self.second_contactpair
                .clone_from(&other.second_contactpair);
        }
        if other.second_contactkind.is_some() {
            self.second_contactkind
                .clone_from(&other.second_contactkind);
        }
        if other.thumbbetween.is_some() {
            self.thumbbetween.clone_from(&other.thumbbetween);
        }
        if other.thumbcontact.is_some() {
            self.thumbcontact.clone_from(&other.thumbcontact);
        }
        if other.opposedfinger.is_some() {
            self.opposedfinger.clone_from(&other.opposedfinger);
        }
        if other.successivefingers.is_some() {
            self.successivefingers.clone_from(&other.successivefingers);
        }
        if other.extfidir.is_some() {
            self.extfidir.clone_from(&other.extfidir);
        }
        if other.second_extfidir.is_some() {
            self.second_extfidir.clone_from(&other.second_extfidir);
        }
        if other.palmor.is_some() {
            self.palmor.clone_from(&other.palmor);
        }
        if other.second_palmor.is_some() {
            self.second_palmor.clone_from(&other.second_palmor);
        }
        for (mine, theirs) in self.bend.iter_mut().zip(&other.bend) {
            if theirs.is_some() {
                *mine = *theirs;
            }
        }
        self.approx_shape |= other.approx_shape;
        self.thumbenclosed |= other.thumbenclosed;
        self.abs_extfidir |= other.abs_extfidir;
        self.rel_extfidir |= other.rel_extfidir;
        self.approx_extfidir |= other.approx_extfidir;
        self.abs_palmor |= other.abs_palmor;
        self.rel_palmor |= other.rel_palmor;
        self.approx_palmor |= other.approx_palmor;
    }
}

/// The configuration of each hand.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandPair {
    pub dominant: HandConfig,
    pub nondominant: HandConfig,
}

impl HandPair {
    /// The union of a list of hand configuration items: a `handconfig` applies to both
    /// hands, a `split_handconfig` to each hand separately.
    pub fn from_items(items: &[super::HandConfigItem]) -> Self {
        let mut pair = Self::default();
        for item in items {
            match item {
                super::HandConfigItem::Both(h) => {
                    pair.dominant.overlay(h);
                    pair.nondominant.overlay(h);
                }
                super::HandConfigItem::Split {
                    dominant,
                    nondominant,
                } => {
                    pair.dominant.overlay(dominant);
                    pair.nondominant.overlay(nondominant);
                }
            }
        }
        pair
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::HandConfigItem;

    #[test]
    fn items_combine_per_hand() {
        let shape = HandConfig {
            handshape: Some(Handshape::Flat),
            thumbpos: Some(ThumbPos::Named(ThumbName::Across)),
            ..HandConfig::default()
        };
        let split = HandConfigItem::Split {
            dominant: HandConfig {
                extfidir: Some(Direction::Up),
                approx_extfidir: true,
                ..HandConfig::default()
            },
            nondominant: HandConfig {
                handshape: Some(Handshape::Fist),
                palmor: Some(Direction8::Left),
                ..HandConfig::default()
            },
        };
        let pair = HandPair::from_items(&[HandConfigItem::Both(shape), split]);
        assert_eq!(pair.dominant.handshape, Some(Handshape::Flat));
        assert_eq!(pair.dominant.extfidir, Some(Direction::Up));
        assert!(pair.dominant.approx_extfidir && !pair.nondominant.approx_extfidir);
        assert_eq!(
            pair.nondominant.handshape,
            Some(Handshape::Fist),
            "later items override"
        );
        assert_eq!(
            pair.nondominant.thumbpos,
            Some(ThumbPos::Named(ThumbName::Across))
        );
        assert_eq!(pair.nondominant.palmor, Some(Direction8::Left));
        assert_eq!(pair.dominant.palmor, None);
        assert!(HandPair::from_items(&[]).dominant.is_empty());
    }

    #[test]
    fn named_bends_and_thumb_positions_expand_to_codes() {
        assert_eq!(Bend::Named(BendName::Dblbent).joints(), [4, 4, 0]);
        assert_eq!(Bend::parse_value("031"), Some(Bend::Code([0, 3, 1])));
        assert_eq!(Bend::parse_value("051"), None);
        assert_eq!(
            ThumbPos::parse_value("halfout").map(ThumbPos::angles),
            Some([2, 0])
        );
        assert_eq!(ThumbPos::Code([1, 2]).value(), "12");
    }
}
