//! Locations (sigml.md §3.4): on the body or arm, on the other hand, named, split per hand,
//! and hand constellations.

use super::vocabulary::{Digits, LocName, Side, vocabulary};

/// The sign's (or a target's) location.
#[derive(Debug, Clone, PartialEq)]
pub enum Location {
    /// `location_bodyarm`.
    BodyArm(BodyLocation),
    /// `location_hand`: a site on the other hand or arm.
    Hand(HandLocation),
    /// `use_locname`: a location named earlier with `def_locname`.
    Named(LocName),
    /// `split_location`: dominant, then non-dominant hand.
    Split {
        dominant: SimpleLocation,
        nondominant: SimpleLocation,
    },
    /// `handconstellation`.
    Constellation(HandConstellation),
}

/// A location that is not split or a constellation: the items of `split_location` and the
/// brushing contact of a motion.
#[derive(Debug, Clone, PartialEq)]
pub enum SimpleLocation {
    BodyArm(BodyLocation),
    Hand(HandLocation),
    Named(LocName),
}

/// `location_bodyarm` (sigml.md §3.4.1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BodyLocation {
    /// The site; `None` = neutral space.
    pub location: Option<BodySite>,
    /// Which side of the site; `None` = centre.
    pub side: Option<Side>,
    pub approx_location: bool,
    /// Second site: the hand is between the two.
    pub second_location: Option<BodySite>,
    pub second_side: Option<Side>,
    pub approx_second_location: bool,
    /// At the back of the site.
    pub behind: bool,
    /// Distance from the body; `None` = ordinary signing distance.
    pub contact: Option<BodyContact>,
    /// Name this location for a later `use_locname`.
    pub def_locname: Option<LocName>,
    /// The part of the moving hand that makes the contact (child `location_hand`).
    pub hand_site: Option<Box<HandLocation>>,
}

/// `location_hand` (sigml.md §3.4.2).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandLocation {
    /// The site; with a finger part, the fingers are in `digits`.
    pub location: Option<HandSite>,
    pub side: Option<Side>,
    /// Fingers involved.
    pub digits: Option<Digits>,
    pub approx_location: bool,
    /// Second site: between the two.
    pub second_location: Option<HandSite>,
    pub second_side: Option<Side>,
    pub second_digits: Option<Digits>,
    pub approx_second_location: bool,
    /// Relation to the site.
    pub contact: Option<HandContact>,
    pub def_locname: Option<LocName>,
    /// Contact site on the active hand (child `location_hand`).
    pub hand_site: Option<Box<HandLocation>>,
}

/// `handconstellation` (sigml.md §3.4.5): how the two hands are placed relative to each other.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandConstellation {
    /// Relation between the hands.
    pub contact: Option<HandContact>,
    /// Site on the dominant hand, then site on the non-dominant hand.
    pub sites: Option<(HandLocation, HandLocation)>,
    /// Where in front of the body the constellation is placed.
    pub location: Option<BodyLocation>,
}

vocabulary! {
    /// A site on the body, head or arm, or neutral space (`location_bodyarm/@location`, `handconfig/@bodypart`).
    BodySite {
        Head = "head",
        Headtop = "headtop",
        Forehead = "forehead",
        Eyebrows = "eyebrows",
        Eyes = "eyes",
        Uppereyelid = "uppereyelid",
        Lowereyelid = "lowereyelid",
        Nose = "nose",
        Nostrils = "nostrils",
        Lips = "lips",
        Upperlip = "upperlip",
        Lowerlip = "lowerlip",
        Tongue = "tongue",
        Teeth = "teeth",
        Upperteeth = "upperteeth",
        Lowerteeth = "lowerteeth",
        Chin = "chin",
        Underchin = "underchin",
        Neck = "neck",
        Shoulders = "shoulders",
        Shouldertop = "shouldertop",
        Chest = "chest",
        Stomach = "stomach",
        Belowstomach = "belowstomach",
        Ear = "ear",
        Earlobe = "earlobe",
        Cheek = "cheek",
        Upperarm = "upperarm",
        Elbow = "elbow",
        Elbowinside = "elbowinside",
        Lowerarm = "lowerarm",
        Neutralspace = "neutralspace",
    }
}

vocabulary! {
    /// A site on a hand or arm (`location_hand/@location`).
    HandSite {
        Upperarm = "upperarm",
        Elbow = "elbow",
        Elbowinside = "elbowinside",
        Lowerarm = "lowerarm",
        Wristback = "wristback",
        Thumbball = "thumbball",
        Palm = "palm",
        Handback = "handback",
        Thumbside = "thumbside",
        Pinkyside = "pinkyside",
        Tip = "tip",
        Nail = "nail",
        Pad = "pad",
        Midjoint = "midjoint",
        Base = "base",
        Side = "side",
    }
}

vocabulary! {
    /// A part of a finger.
    FingerPart {
        Tip = "tip",
        Nail = "nail",
        Pad = "pad",
        Midjoint = "midjoint",
        Base = "base",
        Side = "side",
    }
}

vocabulary! {
    /// Distance from the body.
    BodyContact {
        Touch = "touch",
        Close = "close",
        Armextended = "armextended",
    }
}

vocabulary! {
    /// Relation to a hand site / between the hands.
    HandContact {
        Touch = "touch",
        Close = "close",
        Interlock = "interlock",
        Cross = "cross",
    }
}
