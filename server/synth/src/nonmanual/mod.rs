//! Nonmanual synthesis: a sign's shoulder, body, head, eye-gaze, facial-expression, mouthing
//! and extra tiers turned into morph-weight tracks (in Animgen's CAS channel order) and into
//! rotations of the spine, neck, head, eye and clavicle bones (the pseudomorphs,
//! avatar-files.md §3.7), timed by the grammar of nonmanuals.xml (§3.3).
//!
//! Fitting to the manual part, as measured on Animgen: every tier starts so that its first
//! attack ends when the hands reach the sign's initial posture (the lax transition,
//! `lax × STD_MOVE`, after the sign starts); a sign whose nonmanuals outlast its manual part is
//! lengthened (the hands hold their last pose, later signs move later); the last item of a
//! tier is anchored by its timing string (`x … x` held to the end of the sign and released
//! in the next, `e … x` ending with the sign). Amounts of the same morph add.
//!
//! ```
//! use signcast_avatar::nonmanuals::Nonmanuals;
//! use signcast_clip::{Clip, SignSpan};
//! use signcast_sigml::document::{Document, EyebrowMovement, FacialItem, Nonmanual, Sign, Tier};
//! use signcast_synth::nonmanual::{NmSettings, apply_with};
//!
//! let defs = Nonmanuals::parse(r#"<nonmanuals><eye_brows sigmlName="RB">
//!   <morph name="lbru" timing="x m t m s l x"/></eye_brows></nonmanuals>"#).unwrap();
//! let sign = Sign {
//!     nonmanual: Nonmanual {
//!         facialexpr: Some(Tier::simultaneous(vec![FacialItem::Eyebrows(
//!             EyebrowMovement::BothEyebrowsRaised,
//!         )])),
//!         ..Nonmanual::default()
//!     },
//!     ..Sign::default()
//! };
//! let mut clip = Clip {
//!     bones: Vec::new(),
//!     morphs: Vec::new(),
//!     signs: vec![SignSpan { gloss: "a".into(), start: 0.0, end: 1.0 }],
//!     duration: 1.0,
//! };
//! let report = apply_with(&mut clip, &Document { signs: vec![sign] }, &defs, None, &NmSettings::default(), &[]);
//! assert!(report.warnings.is_empty());
//! assert_eq!(clip.morphs[0].morph, "lbru");
//! assert!((clip.morphs[0].weight.sample(0.9) - 1.0).abs() < 1e-6, "held to the sign's end");
//! ```

pub mod envelope;
pub mod pose;
pub mod tier;

use signcast_avatar::Avatar;
use signcast_avatar::config::{Config, MorphTimes};
use signcast_avatar::nonmanuals::{MorphItem, Nonmanuals, is_pseudomorph};
use signcast_clip::{Clip, Curve, MorphTrack};
use signcast_sigml::document::Document;

use crate::SignFailure;
use envelope::Envelope;

/// Timing constants of nonmanual synthesis, from an avatar's merged config.
#[derive(Debug, Clone, PartialEq)]
pub struct NmSettings {
    /// Effective f / m / s token times in seconds (`morphtimes × STD_MOVE`).
    pub tokens: MorphTimes,
    /// From a sign's start to the hands reaching its initial posture (`lax × STD_MOVE`), for
    /// signs with motions and for signs without a manual part.
    pub posture_time: f32,
    /// The same for a sign (or first part of a compound) that is only a posture: the hands
    /// get there in one targetted move (`targetted × STD_MOVE`).
    pub still_posture_time: f32,
    /// Keys per second of the generated curves.
    pub key_rate: f32,
}

impl Default for NmSettings {
    fn default() -> Self {
        // COMMON's values: morphtimes 0.39 / 0.6 / 1.2, STD_MOVE 0.27, lax 1.2.
        let k = 0.27;
        Self {
            tokens: MorphTimes {
                fast: 0.39 * k,
                medium: 0.6 * k,
                slow: 1.2 * k,
            },
            posture_time: 1.2 * k,
            still_posture_time: k,
            key_rate: 100.0,
        }
    }
}

impl NmSettings {
    /// The settings of a merged config.
    pub fn from_config(c: &Config) -> Self {
        Self {
            tokens: c.morph_token_seconds(),
            posture_time: c.manner_times.lax * c.gesture_timing.std_move,
            still_posture_time: c.manner_times.targetted * c.gesture_timing.std_move,
            ..Self::default()
        }
    }
}

/// What nonmanual synthesis could not do; the clip still carries everything else.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NonmanualReport {
    /// One line per problem: undefined codes, morphs the avatar's mesh lacks (one line for
    /// all of them).
    pub warnings: Vec<String>,
}

/// One avatar's nonmanual definitions with what every clip needs from them worked out once:
/// the CAS morph channels, the timing settings, and the warning about morphs its mesh lacks.
#[derive(Debug, Clone)]
pub struct NonmanualRig {
    pub defs: Nonmanuals,
    pub settings: NmSettings,
    cas_ids: Vec<String>,
    mesh_warning: Option<String>,
}

impl NonmanualRig {
    /// Prepares `avatar`'s nonmanuals. What the avatar itself lacks (morphs its mesh does not
    /// have) is logged here, once, not with every clip.
    pub fn new(avatar: &Avatar) -> Self {
        let mesh = avatar.mesh_morph_names();
        let rig = Self::from_parts(
            avatar.nonmanuals.clone(),
            Some(&mesh),
            NmSettings::from_config(&avatar.config),
        );
        if let Some(w) = &rig.mesh_warning {
            tracing::warn!("avatar {}: {w}", avatar.name);
        }
        rig
    }

    /// Prepares definitions on their own; `mesh_morphs` as in [`apply_with`].
    pub fn from_parts(
        defs: Nonmanuals,
        mesh_morphs: Option<&[&str]>,
        settings: NmSettings,
    ) -> Self {
        let mesh_warning = mesh_morphs.and_then(|mesh| {
            let missing: Vec<&str> = defs
                .mesh_morph_names()
                .into_iter()
                .filter(|n| !mesh.contains(n))
                .collect();
            (!missing.is_empty()).then(|| {
                format!(
                    "the avatar's mesh lacks {} morph(s) that nonmanuals.xml names, their channels have no visible effect: {}",
                    missing.len(),
                    missing.join(" ")
                )
            })
        });
        Self {
            cas_ids: defs.cas_morph_ids(),
            defs,
            settings,
            mesh_warning,
        }
    }

    /// Adds the nonmanuals of `doc` to `clip` (made by manual synthesis of the same document
    /// on this avatar, with `failures` the signs it skipped); returns what it could not do
    /// for this document (the caller reports it).
    pub fn apply(
        &self,
        clip: &mut Clip,
        doc: &Document,
        failures: &[SignFailure],
    ) -> NonmanualReport {
        apply_prepared(clip, doc, self, failures, false)
    }
}

/// Adds the nonmanuals of `doc` to `clip` (made by manual synthesis of the same document on
/// `avatar`, with `failures` the signs it skipped). Warnings are also logged. To animate many
/// documents, prepare the avatar once with [`NonmanualRig::new`].
pub fn apply(
    clip: &mut Clip,
    doc: &Document,
    avatar: &Avatar,
    failures: &[SignFailure],
) -> NonmanualReport {
    let rig = NonmanualRig::from_parts(
        avatar.nonmanuals.clone(),
        Some(&avatar.mesh_morph_names()),
        NmSettings::from_config(&avatar.config),
    );
    let report = apply_prepared(clip, doc, &rig, failures, true);
    for w in &report.warnings {
        tracing::warn!("{}: {w}", avatar.name);
    }
    report
}

/// [`apply`] on parts: the avatar's definitions, the names of its mesh morphs (`None`: do not
/// check), and the timing settings.
pub fn apply_with(
    clip: &mut Clip,
    doc: &Document,
    defs: &Nonmanuals,
    mesh_morphs: Option<&[&str]>,
    settings: &NmSettings,
    failures: &[SignFailure],
) -> NonmanualReport {
    let prepared = NonmanualRig::from_parts(defs.clone(), mesh_morphs, settings.clone());
    apply_prepared(clip, doc, &prepared, failures, true)
}

fn apply_prepared(
    clip: &mut Clip,
    doc: &Document,
    rig: &NonmanualRig,
    failures: &[SignFailure],
    mesh_warning: bool,
) -> NonmanualReport {
    let (defs, settings) = (&rig.defs, &rig.settings);
    let mut report = NonmanualReport::default();
    let performed: Vec<_> = doc
        .signs
        .iter()
        .enumerate()
        .filter(|(i, _)| !failures.iter().any(|f| f.index == *i))
        .map(|(_, s)| s)
        .collect();
    if performed.len() != clip.signs.len() {
        report.warnings.push(format!(
            "{} signs to perform but the clip has {}: nonmanuals of the extra signs dropped",
            performed.len(),
            clip.signs.len()
        ));
    }

    // Lay out every sign's tiers relative to its start; lengthen signs that need it.
    let mut signs: Vec<(Vec<Envelope>, f32)> = Vec::new();
    for (sign, span) in performed.iter().zip(&clip.signs) {
        let mut envs = Vec::new();
        let tiers = tier::tiers(&sign.nonmanual);
        let gaze = sign
            .nonmanual
            .eyegaze
            .as_ref()
            .and_then(|t| t.steps.first())
            .and_then(|s| s.items.first())
            .map(|g| {
                tier::Code::Named(
                    signcast_avatar::nonmanuals::NonmanualKind::EyeGaze,
                    g.code().to_string(),
                )
            });
        let mut seqs: Vec<(Vec<MorphItem>, f32)> = Vec::new();
        for steps in tiers {
            let mut seq: Vec<MorphItem> = Vec::new();
            for step in steps {
                let mut par = Vec::new();
                for code in step {
                    match tier::resolve(&code, defs, gaze.as_ref()) {
                        Ok(items) if !items.is_empty() => par.push(MorphItem::Sequence(items)),
                        Ok(_) => {}
                        Err(Some(w)) => report.warnings.push(format!("sign {:?}: {w}", sign.gloss)),
                        Err(None) => {}
                    }
                }
                if !par.is_empty() {
                    seq.push(MorphItem::Parallel(par));
                }
            }
            if !seq.is_empty() {
                let mut probe = Vec::new();
                let ext = envelope::layout_sequence(&seq, 0.0, &settings.tokens, true, &mut probe);
                seqs.push((seq, ext.attack));
            }
        }
        let start = tiers_start(posture_time(sign, settings), seqs.iter().map(|s| s.1));
        for (seq, _) in &seqs {
            envelope::layout_sequence(seq, start, &settings.tokens, true, &mut envs);
        }
        let natural = envs.iter().map(Envelope::end).fold(0.0_f32, f32::max);
        let manual = (span.end - span.start).max(0.0);
        signs.push((envs, natural.max(manual)));
    }

    // New sign spans: each sign as long as its manual part or its nonmanuals.
    let mut shifts = Vec::with_capacity(signs.len());
    let mut shift = 0.0_f32;
    for ((_, len), span) in signs.iter().zip(clip.signs.iter_mut()) {
        let old = span.clone();
        span.start = old.start + shift;
        let extra = (*len - (old.end - old.start)).max(0.0);
        shifts.push(pose::Hold {
            old_end: old.end,
            shift,
            extra,
        });
        shift += extra;
        span.end = span.start + *len;
    }
    if shift > 0.0 {
        pose::retime(clip, &shifts);
        clip.duration += shift;
    }

    let mut placed: Vec<Vec<Envelope>> = Vec::new();
    for ((mut envs, len), span) in signs.into_iter().zip(&clip.signs) {
        for e in &mut envs {
            e.start += span.start;
        }
        envelope::anchor_tails(&mut envs, span.start, span.start + len);
        placed.push(envs);
    }
    for k in 1..placed.len() {
        let (before, after) = placed.split_at_mut(k);
        if let (Some(prev), Some(next)) = (before.last_mut(), after.first_mut()) {
            envelope::continue_held(prev, next);
        }
    }
    let all: Vec<Envelope> = placed.into_iter().flatten().collect();

    let times = key_times(clip.duration, settings.key_rate, &all);
    clip.morphs = morph_tracks(&rig.cas_ids, &all, &times);
    if let Some(w) = rig.mesh_warning.as_ref().filter(|_| mesh_warning) {
        report.warnings.push(w.clone());
    }
    let pseudo: Vec<&Envelope> = all.iter().filter(|e| is_pseudomorph(&e.name)).collect();
    pose::apply_pseudomorphs(clip, &pseudo, &times);
    report
}

/// When the hands reach a sign's initial posture, relative to its start: after the lax
/// transition, or one targetted move when the sign (or its first compound part) has no
/// motion (`nm_welkom_05`'s finger-spelt compound mouths earlier).
fn posture_time(sign: &signcast_sigml::Sign, settings: &NmSettings) -> f32 {
    let Some(m) = sign.manual.as_ref() else {
        return settings.posture_time;
    };
    let first = m.compound.first().unwrap_or(m);
    if first.motions.is_empty() {
        settings.still_posture_time
    } else {
        settings.posture_time
    }
}

/// When a sign's tiers start, relative to the sign: all together, so that the shortest first
/// attack ends when the hands reach the posture, and not before the sign. Measured on Animgen:
/// an `s` attack alone starts with the sign (`nm_mg_L31_L35`), but with an `m` attack in
/// another tier both start at `s − m` (`nm_body_SI`, `nm_combo_negation`).
pub fn tiers_start(posture_time: f32, first_attacks: impl Iterator<Item = f32>) -> f32 {
    let shortest = first_attacks.fold(f32::INFINITY, f32::min);
    if shortest.is_finite() {
        (posture_time - shortest).max(0.0)
    } else {
        0.0
    }
}

/// Key times from 0 to `duration` at `rate` per second, plus every envelope's phase
/// boundaries (so that peaks and the drop after an `endamount` are keyed exactly).
fn key_times(duration: f32, rate: f32, envs: &[Envelope]) -> Vec<f32> {
    let d = if duration.is_finite() {
        duration.max(0.0)
    } else {
        0.0
    };
    let rate = if rate.is_finite() && rate > 1.0 {
        rate
    } else {
        100.0
    };
    // Bounded: a clip is minutes long at most, and the count grows with it only linearly.
    let n = (d * rate).ceil() as usize;
    let mut t: Vec<f32> = (0..=n).map(|i| (i as f32 / rate).min(d)).collect();
    for e in envs {
        let a1 = e.start + e.attack;
        let r0 = e.release_start();
        let r1 = e.end();
        t.extend([e.start - 1e-3, e.start, a1, r0, r1, r1 + 1e-3]);
    }
    t.retain(|x| x.is_finite() && *x >= 0.0 && *x <= d);
    t.sort_by(f32::total_cmp);
    t.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
    t
}

/// One weight track per CAS morph channel: the sum of every envelope of that channel.
fn morph_tracks(ids: &[String], envs: &[Envelope], times: &[f32]) -> Vec<MorphTrack> {
    ids.iter()
        .map(|id| {
            let mine: Vec<&Envelope> = envs
                .iter()
                .filter(|e| !is_pseudomorph(&e.name) && e.name.chars().take(4).eq(id.chars()))
                .collect();
            let weight = if mine.is_empty() {
                Curve::constant(0.0)
            } else {
                compress_f32(times, &envelope_sums(&mine, times))
            };
            MorphTrack {
                morph: id.clone(),
                weight,
            }
        })
        .collect()
}

/// At each of the (sorted) `times`, the sum of the envelopes' amounts, bit for bit what
/// `envs.iter().map(|e| e.at(t)).sum()` gives, evaluating each envelope only over the times
/// it is active (a clip is keyed at 100 per second; an envelope lasts a fraction of it).
pub(crate) fn envelope_sums(envs: &[&Envelope], times: &[f32]) -> Vec<f32> {
    // The empty sum (−0.0 in current Rust): where an envelope is inactive the full sum adds
    // its +0.0, which changes nothing but the sign of a zero.
    let empty: f32 = std::iter::empty::<f32>().sum();
    let mut vals = vec![empty; times.len()];
    let mut active = vec![0usize; times.len()];
    for e in envs {
        // `active` is false, then true, then false again along sorted times.
        let lo = times.partition_point(|&t| t < e.start);
        let hi = lo + times[lo..].partition_point(|&t| e.active(t));
        for ((v, n), &t) in vals[lo..hi]
            .iter_mut()
            .zip(&mut active[lo..hi])
            .zip(&times[lo..hi])
        {
            *v += e.at(t);
            *n += 1;
        }
    }
    for (v, &n) in vals.iter_mut().zip(&active) {
        if n < envs.len() && *v == 0.0 {
            *v = 0.0;
        }
    }
    vals
}

/// A curve through the keys with those that their neighbours interpolate dropped.
fn compress_f32(times: &[f32], vals: &[f32]) -> Curve<f32> {
    let (Some(&t0), Some(&v0)) = (times.first(), vals.first()) else {
        return Curve::constant(0.0);
    };
    if vals.iter().all(|v| (v - v0).abs() < 1e-6) {
        return Curve::constant(v0);
    }
    let mut kt = vec![t0];
    let mut kv = vec![v0];
    let n = times.len().min(vals.len());
    for i in 1..n {
        if i + 1 < n {
            let (lt, lv) = (kt[kt.len() - 1], kv[kv.len() - 1]);
            let s = (times[i] - lt) / (times[i + 1] - lt);
            if (lv + (vals[i + 1] - lv) * s - vals[i]).abs() < 1e-4 {
                continue;
            }
        }
        kt.push(times[i]);
        kv.push(vals[i]);
    }
    Curve::new(kt, kv).unwrap_or_else(|_| Curve::constant(v0))
}
