//! The typed Gestural SiGML document: what every front end (HNS-SiGML, HamNoSys strings,
//! Gestural SiGML) produces and what synthesis consumes.
//!
//! Every element and attribute of sigml.md §3–4 has a typed home here: closed value sets are
//! enums, digit strings and codes are validated newtypes, booleans are `bool` (absent =
//! `false`), optional attributes are `Option`. Element names and the reading/writing of XML
//! live in [`crate::gestural`]; this module is pure data.
//!
//! Conventions (sigml.md §1): directions are from the signer's point of view; in split
//! constructs the first item is the dominant hand, the second the non-dominant hand.

pub mod handshape;
pub mod location;
pub mod motion;
pub mod nonmanual;
pub mod vocabulary;

pub use handshape::*;
pub use location::*;
pub use motion::*;
pub use nonmanual::*;
pub use vocabulary::*;

/// A SiGML document: signs performed one after the other.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Document {
    pub signs: Vec<Sign>,
}

/// One sign (`hamgestural_sign`, or an `hns_sign` / HamNoSys string after conversion).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sign {
    /// Name of the sign (`gloss`, free text; empty when absent).
    pub gloss: String,
    /// ISO code of the gloss's spoken language (`gloss_language`).
    pub gloss_language: Option<String>,
    /// The sign language of the sign (`sign_language`).
    pub sign_language: Option<String>,
    /// Sign-level `duration`, `speed`, `timescale`.
    pub timing: Timing,
    /// The manual part (`sign_manual`); `None` for a non-manual-only or empty sign.
    pub manual: Option<Manual>,
    /// The non-manual part (`sign_nonmanual`); all tiers `None` when there is none.
    pub nonmanual: Nonmanual,
    /// Whether `sign_nonmanual` is written before `sign_manual` (the converter's order).
    /// Both orders mean the same; kept so that a document is written back as it was read.
    pub nonmanual_first: bool,
    /// Where the sign came from.
    pub source: SourceSpan,
}

/// Where a sign starts in its source document, and its index among the document's signs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SourceSpan {
    /// 1-based line of the sign element's `<`.
    pub line: u32,
    /// 1-based column (in characters).
    pub column: u32,
    /// Byte offset from the start of the document.
    pub offset: usize,
    /// 0-based index of the sign in its document (counting every signing unit).
    pub sign_index: usize,
}

/// Timing attributes shared by signs and motions (sigml.md §2.2): effective duration =
/// `duration × timescale / speed`, with `duration` defaulting to the natural duration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timing {
    /// Seconds; `None` = natural duration computed by the animator.
    pub duration: Option<f32>,
    /// Speed factor; `None` = 1.0.
    pub speed: Option<f32>,
    /// Time scale factor; `None` = 1.0.
    pub timescale: Option<f32>,
}

impl Timing {
    /// `true` when no timing attribute is given.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The speed factor with its default (1.0).
    pub fn speed_or_default(&self) -> f32 {
        self.speed.unwrap_or(1.0)
    }

    /// The time scale factor with its default (1.0).
    pub fn timescale_or_default(&self) -> f32 {
        self.timescale.unwrap_or(1.0)
    }
}

/// The manual part of a sign (`sign_manual`, sigml.md §3.1).
///
/// Either a simple manual sign (configuration, location, motions) or a compound: a sequence of
/// manual signs in [`Manual::compound`] (from `hamplus`), in which case the other content
/// fields are empty.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Manual {
    /// Symmetry and hand-use flags (`both_hands`, `lr_symm`, …).
    pub hands: HandUse,
    /// Initial non-manual poses written with manual elements (`nonmanualconfig`, rare).
    pub nonmanual_configs: Vec<NonmanualConfig>,
    /// The initial hand configuration: the union of these items (sigml.md §3.1).
    pub hand_configs: Vec<HandConfigItem>,
    /// The initial location; `None` = default neutral position.
    pub location: Option<Location>,
    /// Motions performed in sequence.
    pub motions: Vec<Motion>,
    /// Compound sign: manual signs performed in sequence (nested `sign_manual`s).
    pub compound: Vec<Manual>,
}

/// The boolean attributes of `sign_manual` (all default `false`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HandUse {
    /// Both hands articulate; the non-dominant hand copies the dominant one.
    pub both_hands: bool,
    /// The non-dominant hand mirrors left/right (else parallel).
    pub lr_symm: bool,
    /// Mirroring also up/down (meaning uncertain).
    pub ud_symm: bool,
    /// Mirroring also out/in (meaning uncertain).
    pub oi_symm: bool,
    /// The hands move out of phase (alternately).
    pub outofphase: bool,
    /// HamNoSys 4 "non-ipsi" mark (meaning uncertain).
    pub realspace: bool,
    /// The sign is made by the non-dominant hand.
    pub nondominant: bool,
    /// The non-dominant hand holds its position from the previous sign.
    pub holdover: bool,
}

/// One item of a hand configuration: for both hands, or split per hand.
#[derive(Debug, Clone, PartialEq)]
pub enum HandConfigItem {
    /// `handconfig`: applies to the active hand(s).
    Both(HandConfig),
    /// `split_handconfig`: dominant, then non-dominant hand. Inside a `tgt_motion` an empty
    /// non-dominant config means "this hand does not change".
    Split {
        dominant: HandConfig,
        nondominant: HandConfig,
    },
}

/// `nonmanualconfig` (sigml.md §3.2): a body part named by a `handconfig`, displaced from
/// neutral at the start as the motion describes.
#[derive(Debug, Clone, PartialEq)]
pub struct NonmanualConfig {
    /// Names the articulator through `bodypart` / `side`.
    pub articulator: HandConfig,
    pub motion: Motion,
    pub attrs: MotionAttrs,
}
