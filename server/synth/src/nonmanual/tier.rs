//! From a sign's SiGML tiers to morph definitions: each tier item looks up its code in the
//! avatar's nonmanuals.xml (a mouth picture is split into phonemes by the avatar's SAMPA rule
//! and each phoneme looked up), and codes that Animgen leaves undefined get our own meaning.
//!
//! A tier becomes a sequence of steps; a step (one item, or a `*_par` group) plays its items
//! together, each item its definition in sequence.

use std::borrow::Cow;

use signcast_avatar::config::MorphTimes;
use signcast_avatar::nonmanuals::{
    MorphItem, MorphSpec, NonmanualKind, Nonmanuals, Timing, split_sampa,
};
use signcast_sigml::document::{FacialItem, MouthingItem, Nonmanual, Tier};

use super::envelope::{self, Envelope, Extent, Layout};

/// One SiGML nonmanual code to look up.
#[derive(Debug, Clone, PartialEq)]
pub enum Code {
    /// A code of one nonmanuals.xml element type.
    Named(NonmanualKind, String),
    /// A SAMPA mouth picture.
    Picture(String),
    /// `mouth_meta`: accepted and, as in Animgen (corpus-nm README), without effect.
    Meta,
}

/// The tiers of a sign as steps of codes, in tier order.
pub fn tiers(nm: &Nonmanual) -> Vec<Vec<Vec<Code>>> {
    // Most signs have no nonmanuals.
    if nm.is_empty() {
        return Vec::new();
    }
    fn steps<T>(tier: &Option<Tier<T>>, f: impl Fn(&T) -> Code) -> Option<Vec<Vec<Code>>> {
        tier.as_ref().map(|t| {
            t.steps
                .iter()
                .map(|s| s.items.iter().map(&f).collect())
                .collect()
        })
    }
    use NonmanualKind as K;
    let named = |k: K, c: &str| Code::Named(k, c.to_string());
    [
        steps(&nm.shoulder, |m| named(K::ShoulderMovement, m.code())),
        steps(&nm.body, |m| named(K::BodyMovement, m.code())),
        steps(&nm.head, |m| named(K::HeadMovement, m.code())),
        steps(&nm.eyegaze, |m| named(K::EyeGaze, m.code())),
        steps(&nm.facialexpr, |m| match m {
            FacialItem::Eyebrows(c) => named(K::EyeBrows, c.code()),
            FacialItem::Eyelids(c) => named(K::EyeLids, c.code()),
            FacialItem::Nose(c) => named(K::Nose, c.code()),
        }),
        steps(&nm.mouthing, |m| match m {
            MouthingItem::Gesture(c) => named(K::MouthGesture, c.code()),
            MouthingItem::Picture(p) => Code::Picture(p.sampa.clone()),
            MouthingItem::Meta(_) => Code::Meta,
        }),
        steps(&nm.extra, |m| named(K::ExtraMovement, &m.0)),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// One code's definition, borrowed from the avatar's where it is theirs (copies of their
/// items cost more than laying them out): it plays as a sequence of its items, a mouth
/// picture's as a sequence of its phonemes, each a sequence of its items.
#[derive(Debug, Clone, PartialEq)]
pub enum Definition<'a> {
    Items(Cow<'a, [MorphItem]>),
    Phonemes(Vec<&'a [MorphItem]>),
}

impl Definition<'_> {
    /// Whether it animates nothing.
    pub fn is_empty(&self) -> bool {
        match self {
            Self::Items(items) => items.is_empty(),
            Self::Phonemes(phonemes) => phonemes.is_empty(),
        }
    }

    /// Every `<morph>` in it, depth first in order.
    pub fn morphs(&self) -> Vec<&MorphSpec> {
        let items: &[MorphItem] = match self {
            Self::Items(items) => items,
            Self::Phonemes(phonemes) => {
                return phonemes
                    .iter()
                    .flat_map(|p| p.iter().flat_map(MorphItem::morphs))
                    .collect();
            }
        };
        items.iter().flat_map(MorphItem::morphs).collect()
    }
}

impl Layout for Definition<'_> {
    fn layout(
        &self,
        start: f32,
        tokens: &MorphTimes,
        tail: bool,
        out: &mut Vec<Envelope>,
    ) -> Extent {
        match self {
            Self::Items(items) => envelope::layout_sequence(items, start, tokens, tail, out),
            Self::Phonemes(phonemes) => {
                envelope::layout_sequence(phonemes, start, tokens, tail, out)
            }
        }
    }

    fn attack(&self, tokens: &MorphTimes) -> f32 {
        match self {
            Self::Items(items) => envelope::first_attack(items, tokens),
            Self::Phonemes(phonemes) => envelope::first_attack(phonemes, tokens),
        }
    }
}

/// One step of a tier: the definitions of its codes, played together.
#[derive(Debug, Clone, PartialEq)]
pub struct Step<'a>(pub Vec<Definition<'a>>);

impl Layout for Step<'_> {
    fn layout(
        &self,
        start: f32,
        tokens: &MorphTimes,
        tail: bool,
        out: &mut Vec<Envelope>,
    ) -> Extent {
        envelope::layout_parallel(&self.0, start, tokens, tail, out)
    }

    fn attack(&self, tokens: &MorphTimes) -> f32 {
        envelope::parallel_attack(&self.0, tokens)
    }
}

/// Resolves one code to its definition. `None` with a message when nothing animates it; an
/// empty one for a silent no-op (empty definitions, meta).
pub fn resolve<'a>(
    code: &Code,
    defs: &'a Nonmanuals,
    gaze: Option<&Code>,
) -> Result<Definition<'a>, Option<String>> {
    match code {
        Code::Meta => Ok(Definition::Items(Cow::Borrowed(&[]))),
        Code::Picture(sampa) => {
            let mut out = Vec::new();
            let mut missing = Vec::new();
            for p in split_sampa(sampa) {
                match defs.phoneme(&p) {
                    Some(e) => out.push(e.items.as_slice()),
                    None => missing.push(p),
                }
            }
            if missing.is_empty() {
                Ok(Definition::Phonemes(out))
            } else if out.is_empty() {
                Err(Some(format!(
                    "mouth picture {sampa:?}: no phoneme defined for this avatar -- ignored"
                )))
            } else {
                // Animgen skips phonemes without a definition (avatar-files.md §3.4).
                Ok(Definition::Phonemes(out))
            }
        }
        Code::Named(kind, name) => {
            let entry = defs.get(*kind, name);
            if let Some(e) = entry.filter(|e| !e.items.is_empty()) {
                return Ok(Definition::Items(Cow::Borrowed(&e.items)));
            }
            if let Some(b) = builtin(*kind, name, defs, gaze) {
                return Ok(Definition::Items(Cow::Owned(b)));
            }
            match entry {
                Some(_) => Ok(Definition::Items(Cow::Borrowed(&[]))),
                None => Err(Some(format!(
                    "nonmanual {kind} {name} not defined for this avatar -- ignored"
                ))),
            }
        }
    }
}

fn spec(name: &str, amount: f32, timing: &str) -> MorphItem {
    MorphItem::Morph(MorphSpec {
        name: name.to_string(),
        amount,
        start_amount: 0.0,
        end_amount: 0.0,
        // The strings below are constants of this file; a bad one would be a bug caught by
        // the unit test `every_builtin_parses`.
        timing: Timing::parse(timing).unwrap_or(HOLD_FALLBACK),
    })
}

const HOLD_FALLBACK: Timing = Timing {
    start: signcast_avatar::nonmanuals::Anchor::Anchored,
    attack: signcast_avatar::nonmanuals::PhaseTime::Medium,
    attack_ramp: signcast_avatar::nonmanuals::Ramp::Targetted,
    sustain: signcast_avatar::nonmanuals::PhaseTime::Medium,
    release: signcast_avatar::nonmanuals::PhaseTime::Slow,
    release_ramp: signcast_avatar::nonmanuals::Ramp::Lax,
    end: signcast_avatar::nonmanuals::Anchor::Anchored,
};

/// The timing anna uses for held states (`x m t m s l x`).
const HOLD: &str = "x m t m s l x";

/// Our meanings for codes Animgen does not define or leaves empty (corpus-nm README: eye gaze
/// AD FR HD HI HC NO RO, body HE ST, head LI, extra EXP). They use the same pseudomorphs and
/// mesh morphs as the avatar's own definitions, so they work wherever those do:
///
/// * gaze `AD` (addressee) and `FR` (far): the eyes look straight ahead, which is the rest
///   pose, so nothing moves; `NO` (unfocussed): the lids drop a little (`eylc`/`eyrc` 0.2);
/// * gaze `HD` (own hands): down, as `DN`; `HI` (dominant = right hand): down and to the
///   avatar's right; `HC` (non-dominant hand): down and to the left;
/// * gaze `RO` (rolling eyes): the eyes sweep left-up, up, right-up in one sequence;
/// * body `HE` (heave): a breath — chest back a little and both shoulders up (`BTLF` −0.05,
///   `LSR`/`RSR` 0.08), not held; `ST` (straight): the rest posture, nothing moves;
/// * head `LI` (linked to eye gaze): the head turns half as far as the sign's first eye gaze
///   (its `LER`/`LEU` amounts as `HTRR`/`−HTLF`), with the same timing;
/// * extra `EXP` (expressive): brows up and eyes wide (`lbru`/`rbru` 0.5, `eywl`/`eywr` 0.4).
///
/// The 26 empty `Xnn` codes have no documented meaning and stay silent.
pub fn builtin(
    kind: NonmanualKind,
    name: &str,
    defs: &Nonmanuals,
    gaze: Option<&Code>,
) -> Option<Vec<MorphItem>> {
    use NonmanualKind as K;
    let eyes = |up: f32, right: f32| {
        MorphItem::Parallel(vec![
            spec("LEU", up, HOLD),
            spec("REU", up, HOLD),
            spec("LER", right, HOLD),
            spec("RER", right, HOLD),
        ])
    };
    let items = match (kind, name) {
        (K::EyeGaze, "AD" | "FR") => Vec::new(),
        (K::EyeGaze, "NO") => vec![MorphItem::Parallel(vec![
            spec("eylc", 0.2, HOLD),
            spec("eyrc", 0.2, HOLD),
        ])],
        (K::EyeGaze, "HD") => vec![eyes(-0.3, 0.0)],
        (K::EyeGaze, "HI") => vec![eyes(-0.3, 0.2)],
        (K::EyeGaze, "HC") => vec![eyes(-0.3, -0.2)],
        (K::EyeGaze, "RO") => {
            let step = |up: f32, right: f32| {
                MorphItem::Parallel(vec![
                    spec("LEU", up, "m t - m t"),
                    spec("REU", up, "m t - m t"),
                    spec("LER", right, "m t - m t"),
                    spec("RER", right, "m t - m t"),
                ])
            };
            vec![step(0.15, -0.3), step(0.25, 0.0), step(0.15, 0.3)]
        }
        (K::BodyMovement, "HE") => vec![MorphItem::Parallel(vec![
            spec("BTLF", -0.05, "m t m m t"),
            spec("LSR", 0.08, "m t m m t"),
            spec("RSR", 0.08, "m t m m t"),
        ])],
        (K::BodyMovement, "ST") => Vec::new(),
        (K::HeadMovement, "LI") => {
            let g = gaze?;
            let gazed = resolve(g, defs, None).ok()?;
            let mut head = Vec::new();
            for m in gazed.morphs() {
                let (code, k) = match m.name.as_str() {
                    "LER" => ("HTRR", 0.5),
                    "LEU" => ("HTLF", -0.5),
                    _ => continue,
                };
                head.push(MorphItem::Morph(MorphSpec {
                    name: code.to_string(),
                    amount: m.amount * k,
                    ..m.clone()
                }));
            }
            if head.is_empty() {
                return None;
            }
            vec![MorphItem::Parallel(head)]
        }
        (K::ExtraMovement, "EXP") => vec![MorphItem::Parallel(vec![
            spec("lbru", 0.5, HOLD),
            spec("rbru", 0.5, HOLD),
            spec("eywl", 0.4, HOLD),
            spec("eywr", 0.4, HOLD),
        ])],
        _ => return None,
    };
    Some(items)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses() {
        for t in [HOLD, "m t - m t", "m t m m t"] {
            assert!(Timing::parse(t).is_ok(), "{t}");
        }
    }

    const DEFS: &str = r#"<nonmanuals>
<sampa phonemes="pbmB"><morph name="mbp" amount="0.7" timing="m t - m t"/></sampa>
<sampa phonemes="a:A:"><morph name="aaa" timing="m t m m t"/></sampa>
<eye_gaze sigmlName="RI"><morph name="LER" amount="0.34" timing="x m t m s l x"/><morph name="RER" amount="0.34" timing="x m t m s l x"/></eye_gaze>
<head_movement sigmlName="LI"></head_movement>
</nonmanuals>"#;

    #[test]
    fn picture_splits_into_defined_phonemes_in_order() {
        let defs = Nonmanuals::parse(DEFS).unwrap();
        let def = resolve(&Code::Picture("\"ma: q".into()), &defs, None).unwrap();
        // m, a:, then q (undefined, skipped).
        let Definition::Phonemes(phonemes) = &def else {
            panic!("{def:?}")
        };
        assert_eq!(phonemes.len(), 2);
        let names: Vec<String> = def.morphs().iter().map(|m| m.name.clone()).collect();
        assert_eq!(names, ["mbp", "aaa"]);
        assert!(resolve(&Code::Picture("qqq".into()), &defs, None).is_err());
    }

    #[test]
    fn undefined_codes_warn_and_ignored_codes_get_a_meaning() {
        let defs = Nonmanuals::parse(DEFS).unwrap();
        let err = resolve(&Code::Named(NonmanualKind::Nose, "WR".into()), &defs, None).unwrap_err();
        assert!(err.unwrap().contains("nose WR not defined"));
        let hd = resolve(
            &Code::Named(NonmanualKind::EyeGaze, "HD".into()),
            &defs,
            None,
        )
        .unwrap();
        assert!(
            hd.morphs()
                .iter()
                .any(|m| m.name == "LEU" && m.amount < 0.0)
        );
        // LI follows the gaze: RI turns the head to the right at half the eyes' angle.
        let gaze = Code::Named(NonmanualKind::EyeGaze, "RI".into());
        let li = resolve(
            &Code::Named(NonmanualKind::HeadMovement, "LI".into()),
            &defs,
            Some(&gaze),
        )
        .unwrap();
        let m = li.morphs();
        assert_eq!(m.len(), 1);
        assert_eq!((m[0].name.as_str(), m[0].amount), ("HTRR", 0.17));
        // Without gaze, LI stays the avatar's empty definition: silent.
        assert_eq!(
            resolve(
                &Code::Named(NonmanualKind::HeadMovement, "LI".into()),
                &defs,
                None
            ),
            Ok(Definition::Items(Cow::Borrowed(&[])))
        );
    }
}
