//! The typed syntax tree of a HamNoSys 4 sign (sigml.md §6.2). Terminals are kept as [`Sym`]s
//! where the grammar only says "one of these symbols"; every grammar rule that combines symbols
//! has its own type, so the converter never re-parses token sequences.

use super::symbols::Sym;

/// A `hamnosys_manual`: one sign, or several joined by top-level `hamplus` (a compound).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signs(pub Vec<Sign>);

/// One manual sign.
#[derive(Debug, Clone, PartialEq)]
pub struct Sign {
    /// `hamnomotion` prefix: the non-dominant hand holds its previous position.
    pub holdover: bool,
    /// `hamnondominant` prefix: the sign is made with the non-dominant hand.
    pub nondominant: bool,
    pub symmetry: Option<Symmetry>,
    /// `[ site action ]` groups before the handshape: the initial non-manual pose.
    pub nm_init: Vec<NonManual>,
    pub config: Config,
    pub actions: Vec<Action>,
}

/// A symmetry operator with its modifiers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Symmetry {
    /// `hamsymmlr` (mirror left/right) rather than `hamsymmpar`.
    pub lr: bool,
    pub oi: bool,
    pub ud: bool,
    pub outofphase: bool,
    pub nonipsi: bool,
}

/// `[ site action ]`: a non-manual articulator moved with a manual motion symbol.
#[derive(Debug, Clone, PartialEq)]
pub struct NonManual {
    pub site: Level,
    pub action: Action1,
}

/// The initial configuration of the hand(s) and the initial location.
// One small tree per sign, built once: boxing the large variants would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Config {
    /// `init1`: one hand (non-dominant or holdover signs).
    One {
        hand: HandCfg1,
        location: Option<Location1>,
    },
    /// `handcfg2 location2?`
    Two {
        hand: HandCfg2,
        location: Option<Location2>,
    },
    /// `( handcfg1 + location1 )`: a location for the non-dominant hand.
    NondomLocation { hand: HandCfg1, location: Location1 },
    /// `( handcfg1 location1 + location1? )`
    SplitLocation {
        hand: HandCfg1,
        dom: Location1,
        nondom: Option<Location1>,
    },
}

/// Handshape with optional orientation (`handcfg1`).
#[derive(Debug, Clone, PartialEq)]
pub struct HandCfg1 {
    pub shape: Handshape1,
    pub orient: Option<(ExtFiDir1, PalmOr1)>,
}

/// `handcfg2`: a configuration shared by both hands, or one per hand.
#[derive(Debug, Clone, PartialEq)]
pub enum HandCfg2 {
    Shared {
        shape: Handshape2,
        orient: Option<Orient2>,
    },
    Split(HandCfg1, HandCfg1),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Handshape2 {
    One(Handshape1),
    Split(Handshape1, Handshape1),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Orient2 {
    Shared(ExtFiDir2, PalmOr2),
    Split((ExtFiDir1, PalmOr1), (ExtFiDir1, PalmOr1)),
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExtFiDir2 {
    One(ExtFiDir1),
    Split(ExtFiDir1, ExtFiDir1),
}

#[derive(Debug, Clone, PartialEq)]
pub enum PalmOr2 {
    One(PalmOr1),
    Split(PalmOr1, PalmOr1),
}

/// `handshape1`: base form(s), finger list, per-digit bendings, crossings, thumb special.
#[derive(Debug, Clone, PartialEq)]
pub struct Handshape1 {
    pub base: Basic,
    pub between: Option<Basic>,
    /// Finger list, each with "opposed to the thumb" (`hamlargemod`).
    pub fingers: Vec<(Sym, bool)>,
    /// `digit bending`
    pub digit_bends: Vec<(Sym, Sym)>,
    /// `digit fingerpart digit`
    pub crossings: Vec<(Sym, Sym, Sym)>,
    pub thumb: Option<ThumbSpecial>,
}

/// A base form with approximation, thumb position and bending.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basic {
    /// A shape class symbol or `hamnondominant`.
    pub class: Sym,
    pub etc: bool,
    pub thumbpos: Option<Sym>,
    pub bending: Option<Sym>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThumbSpecial {
    /// `finger hambetween finger`
    Between(Sym, Sym),
    /// lone `hambetween`: thumb enclosed
    Enclosed,
    /// lone `hamthumb`
    Thumb,
    /// a finger part: where the thumb touches
    Contact(Sym),
}

/// Extended finger direction: one or two direction symbols, `between`, relative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtFiDir1 {
    pub dir: Efd,
    pub between: Option<Efd>,
    pub relative: bool,
}

/// One extended finger direction, possibly written with two symbols (`ol` + `uo` = `uol`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Efd(pub Sym, pub Option<Sym>);

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmOr1 {
    pub dir: Sym,
    pub between: Option<Sym>,
    pub approx: bool,
    pub relative: bool,
}

// ---------- locations ----------

#[derive(Debug, Clone, PartialEq)]
pub enum Location1 {
    /// `digit hamcorefref`: a named location.
    CorefRef(Sym),
    Hand(LocationHand),
    BodyArm(LocationBodyArm),
}

#[derive(Debug, Clone, PartialEq)]
pub enum LocationBodyArm {
    Neutral {
        armextended: bool,
    },
    /// A body or arm site (the grammar keeps them apart, the output does not).
    Site {
        first: Level,
        second: Option<Level>,
        behind: bool,
        contact: Option<Contact>,
    },
}

/// A body or arm site with its sides (`levelbody`, `levelarm`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    pub side_before: Option<Sym>,
    pub site: Sym,
    /// `hamdoublebent` / `hamdoublehooked` after eyes, lips or teeth: upper / lower.
    pub upper_lower: Option<Sym>,
    pub etc: bool,
    pub dorsal_palmar: Option<Sym>,
    pub side_after: Option<Sym>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LocationHand {
    pub first: HandLevel,
    pub second: Option<HandLevel>,
    pub contact: Option<Contact>,
}

/// A site on a hand (`levelhand`).
#[derive(Debug, Clone, PartialEq)]
pub struct HandLevel {
    pub side_before: Option<Sym>,
    pub site: HandSite,
    pub dorsal_palmar: Option<Sym>,
    pub side_after: Option<Sym>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum HandSite {
    Part(Sym),
    /// `fingerpart digit*`
    FingerPart(Sym, Vec<Sym>),
    /// `digit+ fingerpart?`
    Digits(Vec<Sym>, Option<Sym>),
}

/// `contactbody` / `contacthand`.
#[derive(Debug, Clone, PartialEq)]
pub enum Contact {
    /// `hamtouch`, `hamclose`, `haminterlock`, `hamcross` or `hamarmextended`.
    Plain(Sym),
    /// `[ contact site (between site)? ]`: the moving hand's site making the contact.
    OfHand {
        contact: Sym,
        first: ContactSite,
        second: Option<ContactSite>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub enum ContactSite {
    Hand(HandLevel),
    Arm(Level),
}

#[derive(Debug, Clone, PartialEq)]
pub struct HandConstellation {
    pub pair: Option<(LocationHand, LocationHand)>,
    pub contact: Contact,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Location2 {
    One(Location1),
    Constellation(HandConstellation, Option<LocationBodyArm>),
    Split(Location1, Location1),
}

// ---------- actions ----------

/// An action with its optional repetition.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    pub kind: ActionKind,
    pub rep: Option<Repetitions>,
}

// One small tree per sign, built once: boxing the large variants would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum ActionKind {
    /// A motion with an optional target.
    Move {
        motion: Action1,
        target: Option<Target>,
    },
    Par(Vec<Action>),
    Seq(Vec<Action>),
    Fused(Vec<Action>),
    /// `[ site action ]`
    NonManual {
        site: Level,
        action: Box<Action>,
    },
    /// `( act+ + act+ )`: one motion per hand.
    Split {
        dom: Vec<Action>,
        nondom: Vec<Action>,
    },
    /// `( action1+ + action1+ ) location2`
    SplitTarget {
        dom: Vec<Action1>,
        nondom: Vec<Action1>,
        target: Location2,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    Constellation(HandConstellation),
    /// A location, with `hamlargemod` (bouncing).
    Location(Location1, bool),
    /// A two-hand location (constellation or split), only after a symmetry operator.
    Two(Location2),
}

/// `action1`: a motion without target or repetition.
// One small tree per sign, built once: boxing the large variants would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Action1 {
    NoMotion,
    /// A simple movement with manner modifiers and bouncing.
    Move {
        mv: SimpleMove,
        manner: Vec<Sym>,
        bouncing: bool,
    },
    /// `[ digit+ hamfingerplay ]`
    FingerplayDigits(Vec<Sym>),
    Par(Vec<Action1>),
    Seq(Vec<Action1>),
    Fused(Vec<Action1>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct SimpleMove {
    pub kind: MoveKind,
    /// `[ hambrushing location ]`
    pub brushing: Option<Location1>,
    /// `digit hamcoreftag`: names the location reached.
    pub coref_tag: Option<Sym>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MoveKind {
    Straight {
        dir: Sym,
        between: Option<Sym>,
        size: Option<Sym>,
        arcs: Option<Arcs>,
        zigzag: Option<Zigzag>,
    },
    Circle {
        axis: Sym,
        between: Option<Sym>,
        size: Option<Sym>,
        revolutions: Revolutions,
        ellipse: Option<(Sym, Option<Sym>)>,
        sizechange: Option<SizeChange>,
    },
    Cross(Sym, Option<Sym>),
    Wrist(Sym, Option<Sym>),
    Replace(Replacement),
    Fingerplay,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arcs {
    pub first: Sym,
    pub second: Option<Sym>,
    pub size: Option<Sym>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zigzag {
    pub style: Sym,
    pub size: Option<Sym>,
    pub ellipse: Option<Sym>,
    pub sizechange: Option<SizeChange>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeChange {
    pub dir: Sym,
    pub size: Option<Sym>,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Revolutions {
    pub start: Option<Sym>,
    /// Number of `hamclockfull` (0–2).
    pub full: u8,
    pub end: Option<Sym>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Replacement {
    pub sizechange: Option<SizeChange>,
    pub shape: Option<Handshape1>,
    pub tail: ReplaceTail,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ReplaceTail {
    None,
    /// `( tail + tail )`; `None` for the non-dominant side = `hamnomotion` (no change).
    Split(Tail, Option<Tail>),
    Plain(Tail),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tail {
    pub extfidir: Option<ExtFiDir1>,
    pub palmor: Option<PalmOr1>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Repetitions {
    pub kind: RepKind,
    pub sizechange: Option<SizeChange>,
    /// Number of `hamalternatingmotion` (0–2).
    pub alternating: u8,
}

#[derive(Debug, Clone, PartialEq)]
pub enum RepKind {
    /// Only alternation symbols.
    None,
    /// `[ hamrepeatfromstartseveral hametc ellipse ]`
    ApproxEllipse(Sym),
    Plain {
        first: Sym,
        second: Option<Sym>,
        etc: bool,
    },
    /// `[ repetition arrow size? sizechange? ]`: moving repetition.
    Moving {
        rep: Sym,
        arrow: Sym,
        size: Option<Sym>,
        sizechange: Option<SizeChange>,
    },
}
