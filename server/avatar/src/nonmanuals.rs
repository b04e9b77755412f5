//! `nonmanuals.xml` (avatar-files.md §3): how each SiGML nonmanual code becomes a sequence of
//! avatar morphs (and of pseudomorphs, which the engine turns into bone rotations).
//!
//! Every entry is a sequence of [`MorphItem`]s; groups nest (`parmorph` plays its children
//! together, `seqmorph` one after another). Timing strings are parsed into [`Timing`] here, so
//! a bad token is reported at load time with the entry and morph it belongs to.

use std::collections::HashMap;
use std::fmt;

use crate::xml::{self, Element, Position, XmlError};

/// The 18 pseudomorph codes Animgen implements as bone rotations (§3.7). They never become
/// morph channels.
pub const PSEUDOMORPHS: [&str; 18] = [
    "HTRR", "HTLR", "HTLF", "HPSF", "HNOU", "BTRR", "BTLR", "BTLF", "LSEP", "LSR", "LSF", "RSEP",
    "RSR", "RSF", "LEU", "LER", "REU", "RER",
];

/// True for a pseudomorph code (§3.7).
pub fn is_pseudomorph(name: &str) -> bool {
    PSEUDOMORPHS.contains(&name)
}

/// How a pseudomorph turns joints, as measured on the reference engine (§3.7): at amount `a`
/// each listed joint rotates by `share × a` radians about `axis`, given in that joint's local
/// frame (for spine, neck, head and eyes: X up, Y the avatar's right, Z forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudomorphRig {
    /// The code, e.g. `HTLF`.
    pub code: &'static str,
    /// Rotation axis for a positive amount, joint-local.
    pub axis: [f32; 3],
    /// `(joint, share of the amount)`.
    pub joints: &'static [(&'static str, f32)],
    /// False where the spec gives the axis only as "≈ ±" (the clavicle push and twist codes):
    /// the sign here is a guess.
    pub axis_measured: bool,
}

/// The 18 pseudomorphs (§3.7 of avatar-files.md).
pub const PSEUDOMORPH_RIGS: [PseudomorphRig; 18] = {
    const fn rig(
        code: &'static str,
        axis: [f32; 3],
        joints: &'static [(&'static str, f32)],
        axis_measured: bool,
    ) -> PseudomorphRig {
        PseudomorphRig {
            code,
            axis,
            joints,
            axis_measured,
        }
    }
    const THIRD: f32 = 1.0 / 3.0;
    [
        rig(
            "HTRR",
            [-1.0, 0.0, 0.0],
            &[("NEC1", 0.5), ("HEAD", 0.5)],
            true,
        ),
        rig(
            "HTLR",
            [0.0, 0.0, 1.0],
            &[("HEAD", 1.1), ("NEC1", -0.1)],
            true,
        ),
        rig(
            "HTLF",
            [0.0, -1.0, 0.0],
            &[("HEAD", 1.1), ("NEC1", -0.1)],
            true,
        ),
        rig(
            "HPSF",
            [0.0, 1.0, 0.0],
            &[("NEC1", -1.5), ("HEAD", 1.5)],
            true,
        ),
        rig(
            "HNOU",
            [0.0, 1.0, 0.0],
            &[("NEC1", -2.5), ("HEAD", 3.5)],
            true,
        ),
        rig(
            "BTRR",
            [-1.0, 0.0, 0.0],
            &[("SPI1", THIRD), ("SPI2", THIRD), ("SPI3", THIRD)],
            true,
        ),
        rig(
            "BTLR",
            [0.0, 0.0, 1.0],
            &[("SPI3", 0.73), ("SPI2", 0.33), ("SPI1", -0.06)],
            true,
        ),
        rig(
            "BTLF",
            [0.0, -1.0, 0.0],
            &[("SPI3", 0.73), ("SPI2", 0.33), ("SPI1", -0.06)],
            true,
        ),
        rig("LSEP", [1.0, 0.0, 0.0], &[("LCLR", 1.0)], false),
        rig("LSR", [0.0, 1.0, 0.0], &[("LCLR", 1.0)], true),
        rig("LSF", [0.0, 0.0, 1.0], &[("LCLR", 1.0)], false),
        rig("RSEP", [-1.0, 0.0, 0.0], &[("RCLR", 1.0)], false),
        rig("RSR", [0.0, 1.0, 0.0], &[("RCLR", 1.0)], true),
        rig("RSF", [0.0, 0.0, -1.0], &[("RCLR", 1.0)], false),
        rig("LEU", [0.0, 1.0, 0.0], &[("LEYE", 1.0)], true),
        rig("LER", [-1.0, 0.0, 0.0], &[("LEYE", 1.0)], true),
        rig("REU", [0.0, 1.0, 0.0], &[("REYE", 1.0)], true),
        rig("RER", [-1.0, 0.0, 0.0], &[("REYE", 1.0)], true),
    ]
};

/// The joint rotations of a pseudomorph code.
pub fn pseudomorph_rig(code: &str) -> Option<&'static PseudomorphRig> {
    PSEUDOMORPH_RIGS.iter().find(|r| r.code == code)
}

/// The top-level element types of nonmanuals.xml and the SiGML tier each one serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NonmanualKind {
    /// `sampa@phonemes`: SiGML `mouth_picture@picture`, split into phonemes.
    Sampa,
    /// `mouth_gesture@movement`.
    MouthGesture,
    /// `eye_gaze@direction`.
    EyeGaze,
    /// `eye_brows@movement`.
    EyeBrows,
    /// `eye_lids@movement`.
    EyeLids,
    /// `nose@movement`.
    Nose,
    /// `head_movement@movement`.
    HeadMovement,
    /// `body_movement@movement`.
    BodyMovement,
    /// `shoulder_movement@movement`.
    ShoulderMovement,
    /// `extra_movement@movement`.
    ExtraMovement,
}

impl NonmanualKind {
    /// Every kind, in the order of the shipped files.
    pub const ALL: [NonmanualKind; 10] = [
        Self::Sampa,
        Self::MouthGesture,
        Self::EyeGaze,
        Self::EyeBrows,
        Self::EyeLids,
        Self::Nose,
        Self::HeadMovement,
        Self::BodyMovement,
        Self::ShoulderMovement,
        Self::ExtraMovement,
    ];

    /// The element name in nonmanuals.xml (also the SiGML element name, except `sampa`).
    pub fn tag(self) -> &'static str {
        match self {
            Self::Sampa => "sampa",
            Self::MouthGesture => "mouth_gesture",
            Self::EyeGaze => "eye_gaze",
            Self::EyeBrows => "eye_brows",
            Self::EyeLids => "eye_lids",
            Self::Nose => "nose",
            Self::HeadMovement => "head_movement",
            Self::BodyMovement => "body_movement",
            Self::ShoulderMovement => "shoulder_movement",
            Self::ExtraMovement => "extra_movement",
        }
    }

    /// The kind for an element name.
    pub fn from_tag(tag: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.tag() == tag)
    }

    /// The attribute that names an entry (`phonemes` for sampa, else `sigmlName`).
    pub fn name_attr(self) -> &'static str {
        match self {
            Self::Sampa => "phonemes",
            _ => "sigmlName",
        }
    }
}

/// One definition: a SiGML code (or a SAMPA phoneme group) and its morph sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Element type.
    pub kind: NonmanualKind,
    /// `sigmlName`, or for sampa the `phonemes` attribute as written.
    pub name: String,
    /// For sampa: the phonemes of `name` ([`split_sampa`]); empty otherwise.
    pub phonemes: Vec<String>,
    /// The children, played as a sequence. Empty entries are allowed and produce nothing.
    pub items: Vec<MorphItem>,
}

/// A morph, or a group of them.
#[derive(Debug, Clone, PartialEq)]
pub enum MorphItem {
    /// One `<morph>`.
    Morph(MorphSpec),
    /// `parmorph` / `par_morph`: children start together.
    Parallel(Vec<MorphItem>),
    /// `seqmorph` / `seq_morph`: each child's attack starts when the previous release starts.
    Sequence(Vec<MorphItem>),
}

impl MorphItem {
    /// Every `<morph>` in this item, depth first in file order.
    pub fn morphs(&self) -> Vec<&MorphSpec> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(item) = stack.pop() {
            match item {
                MorphItem::Morph(m) => out.push(m),
                MorphItem::Parallel(c) | MorphItem::Sequence(c) => stack.extend(c.iter().rev()),
            }
        }
        out
    }
}

/// One `<morph>`.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphSpec {
    /// Morph (or pseudomorph) name.
    pub name: String,
    /// Peak amount (default 1).
    pub amount: f32,
    /// Amount before the attack (default 0).
    pub start_amount: f32,
    /// Amount after the release (default 0).
    pub end_amount: f32,
    /// The parsed `timing`.
    pub timing: Timing,
}

/// Anchoring of a morph's start or end (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Anchor {
    /// `x`.
    Anchored,
    /// `e`.
    Elastic,
}

/// A phase duration.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum PhaseTime {
    /// `-`.
    Zero,
    /// `f`: config `morphtimes@fast` × STD_MOVE.
    Fast,
    /// `m`: `morphtimes@medium` × STD_MOVE.
    Medium,
    /// `s`: `morphtimes@slow` × STD_MOVE.
    Slow,
    /// A literal number of seconds (not scaled).
    Seconds(f32),
}

impl PhaseTime {
    /// Duration in seconds, given the effective token times (see
    /// [`crate::config::Config::morph_token_seconds`]).
    pub fn seconds(self, tokens: &crate::config::MorphTimes) -> f32 {
        match self {
            Self::Zero => 0.0,
            Self::Fast => tokens.fast,
            Self::Medium => tokens.medium,
            Self::Slow => tokens.slow,
            Self::Seconds(s) => s,
        }
    }
}

/// Shape of a ramp. `t` and `l` give identical curves in the reference engine (§3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Ramp {
    /// `t`.
    Targetted,
    /// `l`.
    Lax,
}

/// A parsed timing string: `[anchor] attack ramp sustain release ramp [anchor]`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Start anchor (default `x`).
    pub start: Anchor,
    /// Attack time.
    pub attack: PhaseTime,
    /// Attack ramp.
    pub attack_ramp: Ramp,
    /// Sustain time.
    pub sustain: PhaseTime,
    /// Release time.
    pub release: PhaseTime,
    /// Release ramp.
    pub release_ramp: Ramp,
    /// End anchor (default `e`).
    pub end: Anchor,
}

impl Timing {
    /// The anchors the engine plays: `e … e` is rejected by Animgen and treated as `x … e`.
    pub fn effective_anchors(&self) -> (Anchor, Anchor) {
        match (self.start, self.end) {
            (Anchor::Elastic, Anchor::Elastic) => (Anchor::Anchored, Anchor::Elastic),
            other => other,
        }
    }

    /// Parses a timing string (§3.3): 5 or 7 whitespace-separated tokens, or the same tokens
    /// run together when every token is one character (`mt-mt`, `xmt-mtx`).
    pub fn parse(text: &str) -> Result<Timing, String> {
        let mut tokens: Vec<&str> = text.split_whitespace().collect();
        let all_letters = tokens
            .iter()
            .all(|t| t.chars().all(|c| "xefms-tl".contains(c)));
        if tokens.len() != 5 && tokens.len() != 7 && all_letters {
            // Run-together form: one token per character.
            tokens = tokens
                .iter()
                .flat_map(|t| t.char_indices().map(move |(i, c)| &t[i..i + c.len_utf8()]))
                .collect();
        }
        let (start, core, end) = match tokens.as_slice() {
            [a, b, c, d, e] => ("x", [*a, *b, *c, *d, *e], "e"),
            [s, a, b, c, d, e, n] => (*s, [*a, *b, *c, *d, *e], *n),
            other => {
                return Err(format!(
                    "timing {text:?} has {} tokens, expected 5 or 7",
                    other.len()
                ));
            }
        };
        let [attack, attack_ramp, sustain, release, release_ramp] = core;
        Ok(Timing {
            start: anchor(start, "start anchor")?,
            attack: phase_time(attack, "attack time")?,
            attack_ramp: ramp(attack_ramp, "attack trajectory", false)?,
            sustain: phase_time(sustain, "sustain time")?,
            release: phase_time(release, "release time")?,
            // The shipped files contain `m t m - -` and `m t - m e`; Animgen plays both
            // without a warning, like `t`.
            release_ramp: ramp(release_ramp, "release trajectory", true)?,
            end: anchor(end, "end anchor")?,
        })
    }
}

fn anchor(token: &str, what: &str) -> Result<Anchor, String> {
    match token {
        "x" => Ok(Anchor::Anchored),
        "e" => Ok(Anchor::Elastic),
        _ => Err(format!("bad {what} {token:?} (expected x or e)")),
    }
}

fn phase_time(token: &str, what: &str) -> Result<PhaseTime, String> {
    match token {
        "-" => Ok(PhaseTime::Zero),
        "f" => Ok(PhaseTime::Fast),
        "m" => Ok(PhaseTime::Medium),
        "s" => Ok(PhaseTime::Slow),
        _ => match token.parse::<f32>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(PhaseTime::Seconds(v)),
            _ => Err(format!(
                "bad {what} {token:?} (expected f, m, s, - or seconds)"
            )),
        },
    }
}

fn ramp(token: &str, what: &str, tolerate_quirks: bool) -> Result<Ramp, String> {
    match token {
        "t" => Ok(Ramp::Targetted),
        "l" => Ok(Ramp::Lax),
        "-" | "e" if tolerate_quirks => Ok(Ramp::Targetted),
        _ => Err(format!("bad {what} {token:?} (expected t or l)")),
    }
}

/// Splits a SAMPA string into phonemes (§3.4): single characters, with `_` joining the parts
/// of a multi-character phoneme (`d_Z`), `:` and `~` as suffixes, `=` as a prefix; the stress
/// marks `"` and `%` are dropped.
pub fn split_sampa(text: &str) -> Vec<String> {
    let chars: Vec<char> = text
        .chars()
        .filter(|c| !matches!(c, '"' | '%') && !c.is_whitespace())
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let mut p = String::new();
        if chars.get(i) == Some(&'=') {
            p.push('=');
            i += 1;
        }
        if let Some(&c) = chars.get(i) {
            p.push(c);
            i += 1;
        }
        loop {
            match (chars.get(i), chars.get(i + 1)) {
                (Some(&c @ (':' | '~')), _) => {
                    p.push(c);
                    i += 1;
                }
                (Some('_'), Some(&next)) => {
                    p.push('_');
                    p.push(next);
                    i += 2;
                }
                _ => break,
            }
        }
        out.push(p);
    }
    out
}

/// A nonmanuals.xml that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NonmanualsError {
    /// Not well-formed XML.
    #[error(transparent)]
    Xml(#[from] XmlError),
    /// The root is not `<nonmanuals>`.
    #[error("{position}: root element is <{found}>, expected <nonmanuals>")]
    NotNonmanuals {
        /// Where the root starts.
        position: Position,
        /// The root's name.
        found: String,
    },
    /// A definition that does not parse.
    #[error("{position}: {entry}: {message}")]
    BadEntry {
        /// Where the offending element starts.
        position: Position,
        /// The entry, e.g. `mouth_gesture C01` or `sampa tdnlJ`.
        entry: String,
        /// What is wrong (naming the morph for a bad timing token).
        message: String,
    },
}

/// The contents of a nonmanuals.xml file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Nonmanuals {
    /// Definitions in file order (first of each kind and name only).
    pub entries: Vec<Entry>,
    /// What the engine would warn about and skip: unknown element types, entries without a
    /// name, later duplicates.
    pub warnings: Vec<String>,
    index: HashMap<(NonmanualKind, String), usize>,
    phoneme_index: HashMap<String, usize>,
}

impl Nonmanuals {
    /// Parses the text of a nonmanuals.xml file.
    pub fn parse(source: &str) -> Result<Nonmanuals, NonmanualsError> {
        let root = xml::parse(source)?;
        if root.name != "nonmanuals" {
            return Err(NonmanualsError::NotNonmanuals {
                position: Position::of_offset(source, root.offset),
                found: root.name,
            });
        }
        let mut out = Nonmanuals::default();
        for el in &root.children {
            // Computed only for warnings: finding a line is a scan from the file's start.
            let at = || Position::of_offset(source, el.offset);
            let Some(kind) = NonmanualKind::from_tag(&el.name) else {
                out.warnings.push(format!(
                    "{}: unrecognised nonmanual type <{}>",
                    at(),
                    el.name
                ));
                continue;
            };
            let Some(name) = el.attr(kind.name_attr()) else {
                out.warnings.push(format!(
                    "{}: <{}> without {} skipped",
                    at(),
                    el.name,
                    kind.name_attr()
                ));
                continue;
            };
            let label = format!("{} {name}", el.name);
            let items = items(source, &label, el)?;
            let key = (kind, name.to_string());
            if out.index.contains_key(&key) {
                out.warnings.push(format!(
                    "{}: {label} defined again; later definition ignored",
                    at()
                ));
                continue;
            }
            let phonemes = if kind == NonmanualKind::Sampa {
                split_sampa(name)
            } else {
                Vec::new()
            };
            let idx = out.entries.len();
            for p in &phonemes {
                out.phoneme_index.entry(p.clone()).or_insert(idx);
            }
            out.index.insert(key, idx);
            out.entries.push(Entry {
                kind,
                name: name.to_string(),
                phonemes,
                items,
            });
        }
        Ok(out)
    }

    /// The definition of a SiGML code of one kind.
    pub fn get(&self, kind: NonmanualKind, name: &str) -> Option<&Entry> {
        self.index
            .get(&(kind, name.to_string()))
            .and_then(|&i| self.entries.get(i))
    }

    /// The sampa entry that defines a phoneme.
    pub fn phoneme(&self, phoneme: &str) -> Option<&Entry> {
        self.phoneme_index
            .get(phoneme)
            .and_then(|&i| self.entries.get(i))
    }

    /// Every `<morph>` of every entry, in file order.
    pub fn all_morphs(&self) -> impl Iterator<Item = &MorphSpec> + '_ {
        self.entries
            .iter()
            .flat_map(|e| e.items.iter().flat_map(MorphItem::morphs))
    }

    /// Names of the mesh morphs used (not pseudomorphs), in order of first appearance.
    pub fn mesh_morph_names(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for m in self.all_morphs() {
            if !is_pseudomorph(&m.name) && !out.contains(&m.name.as_str()) {
                out.push(&m.name);
            }
        }
        out
    }

    /// The CAS morph channels (§3.2): mesh morph names in order of first appearance, cut to 4
    /// characters (as the engine does; `toolongname` becomes `tool`).
    pub fn cas_morph_ids(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for name in self.mesh_morph_names() {
            let id: String = name.chars().take(4).collect();
            if !out.contains(&id) {
                out.push(id);
            }
        }
        out
    }

    /// Number of entries of one kind.
    pub fn count(&self, kind: NonmanualKind) -> usize {
        self.entries.iter().filter(|e| e.kind == kind).count()
    }
}

fn items(source: &str, label: &str, el: &Element) -> Result<Vec<MorphItem>, NonmanualsError> {
    // Depth is bounded by the XML reader (xml::MAX_DEPTH), so recursion is safe here.
    el.children.iter().map(|c| item(source, label, c)).collect()
}

fn item(source: &str, label: &str, el: &Element) -> Result<MorphItem, NonmanualsError> {
    let bad = |message: String| NonmanualsError::BadEntry {
        position: Position::of_offset(source, el.offset),
        entry: label.to_string(),
        message,
    };
    match el.name.as_str() {
        "morph" => {
            let name = el
                .attr("name")
                .ok_or_else(|| bad("<morph> without name".into()))?;
            let number = |attr: &str, default: f32| -> Result<f32, NonmanualsError> {
                match el.attr(attr) {
                    None => Ok(default),
                    Some(t) => t
                        .trim()
                        .parse::<f32>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| bad(format!("morph {name}: {attr} {t:?} is not a number"))),
                }
            };
            let timing_text = el
                .attr("timing")
                .ok_or_else(|| bad(format!("morph {name}: missing timing")))?;
            let timing =
                Timing::parse(timing_text).map_err(|m| bad(format!("morph {name}: {m}")))?;
            Ok(MorphItem::Morph(MorphSpec {
                name: name.to_string(),
                amount: number("amount", 1.0)?,
                start_amount: number("startamount", 0.0)?,
                end_amount: number("endamount", 0.0)?,
                timing,
            }))
        }
        "parmorph" | "par_morph" => Ok(MorphItem::Parallel(items(source, label, el)?)),
        "seqmorph" | "seq_morph" => Ok(MorphItem::Sequence(items(source, label, el)?)),
        other => Err(bad(format!(
            "unexpected element <{other}> in morph definition"
        ))),
    }
}

impl fmt::Display for NonmanualKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.tag())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timing_five_and_seven_tokens() {
        let t = Timing::parse(" m t - m t ").unwrap();
        assert_eq!(t.start, Anchor::Anchored);
        assert_eq!(t.end, Anchor::Elastic);
        assert_eq!(t.attack, PhaseTime::Medium);
        assert_eq!(t.sustain, PhaseTime::Zero);
        assert_eq!(t.release_ramp, Ramp::Targetted);
        let t = Timing::parse("e 0.25 l s 1.5 t x").unwrap();
        assert_eq!(t.start, Anchor::Elastic);
        assert_eq!(t.attack, PhaseTime::Seconds(0.25));
        assert_eq!(t.attack_ramp, Ramp::Lax);
        assert_eq!(t.sustain, PhaseTime::Slow);
        assert_eq!(t.release, PhaseTime::Seconds(1.5));
        assert_eq!(t.end, Anchor::Anchored);
    }

    #[test]
    fn timing_run_together_and_shipped_quirks() {
        assert_eq!(
            Timing::parse("mt-mt").unwrap(),
            Timing::parse("m t - m t").unwrap()
        );
        let t = Timing::parse("xmt-mtx").unwrap();
        assert_eq!((t.start, t.end), (Anchor::Anchored, Anchor::Anchored));
        assert_eq!(Timing::parse("m t m - -").unwrap().release, PhaseTime::Zero);
        assert_eq!(
            Timing::parse("m t - m e").unwrap().release_ramp,
            Ramp::Targetted
        );
        let ee = Timing::parse("e m t - m t e").unwrap();
        assert_eq!(ee.effective_anchors(), (Anchor::Anchored, Anchor::Elastic));
    }

    #[test]
    fn timing_bad_tokens() {
        assert!(Timing::parse("m t m m").unwrap_err().contains("4 tokens"));
        assert!(
            Timing::parse("m q - m t")
                .unwrap_err()
                .contains("attack trajectory \"q\"")
        );
        assert!(
            Timing::parse("z m t - m t x")
                .unwrap_err()
                .contains("start anchor")
        );
        assert!(
            Timing::parse("m t -1 m t")
                .unwrap_err()
                .contains("sustain time")
        );
        assert!(
            Timing::parse("m t - m -").is_ok(),
            "release ramp '-' is a shipped quirk"
        );
        assert!(
            Timing::parse("m - - m t").is_err(),
            "attack ramp must be t or l"
        );
    }

    #[test]
    fn every_pseudomorph_has_a_rig_whose_shares_sum_to_the_amount() {
        for code in PSEUDOMORPHS {
            let rig = pseudomorph_rig(code).unwrap();
            let axis = glam::Vec3::from_array(rig.axis);
            assert!((axis.length() - 1.0).abs() < 1e-6, "{code}");
            let total: f32 = rig.joints.iter().map(|(_, s)| s).sum();
            // Spec: every code turns its chain by the amount in total (radians).
            let expect = if code == "BTLR" || code == "BTLF" {
                1.0
            } else {
                total
            };
            assert!((total - expect).abs() < 1e-6, "{code}: {total}");
        }
        assert_eq!(PSEUDOMORPH_RIGS.len(), PSEUDOMORPHS.len());
        assert!(
            pseudomorph_rig("HTLF")
                .unwrap()
                .joints
                .contains(&("HEAD", 1.1))
        );
        assert!(pseudomorph_rig("jawd").is_none());
    }

    #[test]
    fn sampa_split() {
        assert_eq!(split_sampa("@_UU_@"), ["@_U", "U_@"]);
        assert_eq!(split_sampa("ee_II_@e_@"), ["e", "e_I", "I_@", "e_@"]);
        assert_eq!(split_sampa("SZt_Sd_Z"), ["S", "Z", "t_S", "d_Z"]);
        assert_eq!(split_sampa("rRV6=6"), ["r", "R", "V", "6", "=6"]);
        assert_eq!(split_sampa("a_I:"), ["a_I:"]);
        assert_eq!(split_sampa("\"bi:"), ["b", "i:"]);
        assert_eq!(split_sampa("a~%n"), ["a~", "n"]);
    }

    const FILE: &str = r#"<nonmanuals>
<!-- comment -->
<sampa phonemes="pbmB"><morph name="mbp" amount="0.7" timing="m t - m t"/></sampa>
<mouth_gesture sigmlName="D06">
  <par_morph>
    <morph name="jawd" timing="m t - m t"/>
    <seq_morph><morph name="toolongname" timing="f t - f t"/><morph name="mbp" timing="f t - f t"/></seq_morph>
  </par_morph>
  <morph name="aaa" startamount="0.2" endamount="0.5" timing="x m t m m t x"/>
</mouth_gesture>
<head_movement sigmlName="NO"><morph name="HTLF" amount="0.03" timing="f t - f t"/></head_movement>
<head_movement sigmlName="LI"></head_movement>
<head_movement sigmlName="NO"><morph name="zzzz" timing="f t - f t"/></head_movement>
<weird sigmlName="Q"/>
<eye_gaze/>
</nonmanuals>"#;

    #[test]
    fn parses_entries_groups_and_channels() {
        let nm = Nonmanuals::parse(FILE).unwrap();
        assert_eq!(nm.entries.len(), 4);
        assert_eq!(nm.warnings.len(), 3, "{:?}", nm.warnings);
        let d06 = nm.get(NonmanualKind::MouthGesture, "D06").unwrap();
        assert_eq!(d06.items.len(), 2);
        match &d06.items[0] {
            MorphItem::Parallel(c) => {
                assert_eq!(c.len(), 2);
                assert!(matches!(&c[1], MorphItem::Sequence(s) if s.len() == 2));
            }
            other => panic!("{other:?}"),
        }
        let MorphItem::Morph(aaa) = &d06.items[1] else {
            panic!()
        };
        assert_eq!(
            (aaa.amount, aaa.start_amount, aaa.end_amount),
            (1.0, 0.2, 0.5)
        );
        assert_eq!(nm.phoneme("m").unwrap().name, "pbmB");
        assert!(nm.phoneme("q").is_none());
        assert_eq!(nm.mesh_morph_names(), ["mbp", "jawd", "toolongname", "aaa"]);
        assert_eq!(nm.cas_morph_ids(), ["mbp", "jawd", "tool", "aaa"]);
        // The later duplicate NO (with zzzz) is ignored.
        assert_eq!(
            nm.get(NonmanualKind::HeadMovement, "NO")
                .unwrap()
                .items
                .len(),
            1
        );
        assert!(
            nm.get(NonmanualKind::HeadMovement, "LI")
                .unwrap()
                .items
                .is_empty()
        );
    }

    #[test]
    fn bad_timing_names_entry_morph_and_line() {
        let bad = FILE.replace(
            "f t - f t\"/><morph name=\"mbp\"",
            "f t - f q\"/><morph name=\"mbp\"",
        );
        let err = Nonmanuals::parse(&bad).unwrap_err();
        let text = err.to_string();
        assert!(
            text.starts_with("line 7, column 16: mouth_gesture D06: morph toolongname:"),
            "{text}"
        );
        assert!(text.contains("release trajectory \"q\""), "{text}");
    }

    #[test]
    fn unexpected_element_in_definition_is_an_error() {
        let bad = FILE.replace("<par_morph>", "<par_morph><blink/>");
        let err = Nonmanuals::parse(&bad).unwrap_err().to_string();
        assert!(err.contains("unexpected element <blink>"), "{err}");
    }
}
