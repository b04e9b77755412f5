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
//! assert_eq!(&*clip.morphs[0].morph, "lbru");
//! assert!((clip.morphs[0].weight.sample(0.9) - 1.0).abs() < 1e-6, "held to the sign's end");
//! ```

pub mod envelope;
pub mod pose;
pub mod tier;

use signcast_avatar::Avatar;
use signcast_avatar::config::{Config, MorphTimes};
use signcast_avatar::nonmanuals::{Nonmanuals, is_pseudomorph};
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
    /// Keys per second of the generated curves (besides the envelopes' corners, keyed
    /// exactly). Synthesis keys at the clip's frame rate, as the manual part does, so that
    /// sampling at that rate reads a key at every frame: 4x the frame rate (the former 100 Hz)
    /// gave the same frames for 4x the work.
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
            key_rate: 25.0,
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
    cas_ids: Vec<signcast_clip::SmolStr>,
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
            cas_ids: defs
                .cas_morph_ids()
                .iter()
                .map(|s| s.as_str().into())
                .collect(),
            defs,
            settings,
            mesh_warning,
        }
    }

    /// Adds the nonmanuals of `doc` to `clip` (made by manual synthesis of the same document
    /// on this avatar, with `failures` the signs it skipped); returns what it could not do
    /// for this document (the caller reports it). Keyed at `key_rate` keys per second
    /// (synthesis passes the clip's frame rate).
    pub fn apply(
        &self,
        clip: &mut Clip,
        doc: &Document,
        failures: &[SignFailure],
        key_rate: f32,
    ) -> NonmanualReport {
        apply_prepared(clip, doc, self, failures, false, key_rate)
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
    let report = apply_prepared(clip, doc, &rig, failures, true, rig.settings.key_rate);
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
    apply_prepared(clip, doc, &prepared, failures, true, settings.key_rate)
}

fn apply_prepared(
    clip: &mut Clip,
    doc: &Document,
    rig: &NonmanualRig,
    failures: &[SignFailure],
    mesh_warning: bool,
    key_rate: f32,
) -> NonmanualReport {
    let (defs, settings) = (&rig.defs, &rig.settings);
    let mut report = NonmanualReport::default();
    let performed = doc
        .signs
        .iter()
        .enumerate()
        .filter(|(i, _)| !failures.iter().any(|f| f.index == *i))
        .map(|(_, s)| s);
    let count = performed.clone().count();
    if count != clip.signs.len() {
        report.warnings.push(format!(
            "{count} signs to perform but the clip has {}: nonmanuals of the extra signs dropped",
            clip.signs.len()
        ));
    }

    // Sign by sign, into one list (`all[from..]` the sign's own): its tiers laid out relative
    // to its start, its span made as long as its manual part or its nonmanuals (later signs
    // move later), then its envelopes placed on it. Lists per sign cost an allocation each,
    // and most documents have no nonmanuals.
    let mut all: Vec<Envelope> = Vec::new();
    let mut shifts = Vec::with_capacity(clip.signs.len());
    let mut shift = 0.0_f32;
    let mut prev_from = 0;
    for (sign, span) in performed.zip(clip.signs.iter_mut()) {
        let from = all.len();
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
        let mut seqs: Vec<(Vec<tier::Step<'_>>, f32)> = Vec::new();
        for steps in tiers {
            let mut seq = Vec::new();
            for step in steps {
                let mut par = Vec::new();
                for code in step {
                    match tier::resolve(&code, defs, gaze.as_ref()) {
                        Ok(def) if !def.is_empty() => par.push(def),
                        Ok(_) => {}
                        Err(Some(w)) => report.warnings.push(format!("sign {:?}: {w}", sign.gloss)),
                        Err(None) => {}
                    }
                }
                if !par.is_empty() {
                    seq.push(tier::Step(par));
                }
            }
            if !seq.is_empty() {
                let attack = envelope::first_attack(&seq, &settings.tokens);
                seqs.push((seq, attack));
            }
        }
        let start = tiers_start(posture_time(sign, settings), seqs.iter().map(|s| s.1));
        for (seq, _) in &seqs {
            envelope::layout_sequence(seq, start, &settings.tokens, true, &mut all);
        }
        let natural = all[from..]
            .iter()
            .map(Envelope::end)
            .fold(0.0_f32, f32::max);
        let (old_start, old_end) = (span.start, span.end);
        let len = natural.max((old_end - old_start).max(0.0));
        span.start = old_start + shift;
        let extra = (len - (old_end - old_start)).max(0.0);
        shifts.push(pose::Hold {
            old_end,
            shift,
            extra,
        });
        shift += extra;
        span.end = span.start + len;
        let (before, envs) = all.split_at_mut(from);
        for e in envs.iter_mut() {
            e.start += span.start;
        }
        envelope::anchor_tails(envs, span.start, span.start + len);
        envelope::continue_held(&mut before[prev_from..], envs);
        prev_from = from;
    }
    if shift > 0.0 {
        pose::retime(clip, &shifts);
        clip.duration += shift;
    }

    // Without envelopes every channel is 0 and no bone turns: the key times are not needed.
    let times = if all.is_empty() {
        Vec::new()
    } else {
        key_times(clip.duration, key_rate, &all)
    };
    clip.morphs = morph_tracks(&rig.cas_ids, &all, &times);
    if let Some(w) = rig.mesh_warning.as_ref().filter(|_| mesh_warning) {
        report.warnings.push(w.clone());
    }
    let pseudo: Vec<&Envelope> = all.iter().filter(|e| is_pseudomorph(&e.name)).collect();
    if !pseudo.is_empty() {
        pose::apply_pseudomorphs(clip, &pseudo, &times);
    }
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
/// boundaries (so that peaks and the drop after an `endamount` are keyed exactly). Sorted,
/// finite and strictly increasing (neighbours at least 1e-4 apart).
fn key_times(duration: f32, rate: f32, envs: &[Envelope]) -> Vec<f32> {
    let d = if duration.is_finite() {
        duration.max(0.0)
    } else {
        0.0
    };
    let rate = crate::keying::clamp_rate(rate);
    // Finite as `d` is: no other test for it.
    let keep = |x: &f32| *x >= 0.0 && *x <= d;
    // The boundaries kept, as their `total_cmp` keys: sorting and merging compare integers.
    let mut extra: Vec<i32> = Vec::with_capacity(envs.len() * 6);
    for e in envs {
        let a1 = e.start + e.attack;
        let r0 = e.release_start();
        let r1 = e.end();
        extra.extend(
            [e.start - 1e-3, e.start, a1, r0, r1, r1 + 1e-3]
                .into_iter()
                .filter(keep)
                .map(order_key),
        );
    }
    sort_nearly_sorted(&mut extra);
    // Bounded: a clip is minutes long at most, and the count grows with it only linearly.
    let n = (d * rate).ceil() as usize;
    // The grid is already sorted (and all of it kept): merging the sorted boundaries into it
    // gives the sorted list that sorting everything would, and dedup runs on the fly.
    let mut t: Vec<f32> = Vec::with_capacity(n + 1 + extra.len());
    // The last key kept (NaN: none yet).
    let mut last = f32::NAN;
    let mut keep_apart = |x: f32, t: &mut Vec<f32>| {
        if !within(x, last, 1e-4) {
            t.push(x);
            last = x;
        }
    };
    let mut rest = extra.as_slice();
    for i in 0..=n {
        let g = (i as f32 / rate).min(d);
        let gk = order_key(g);
        while let Some((&x, tail)) = rest.split_first()
            && x < gk
        {
            keep_apart(from_order_key(x), &mut t);
            rest = tail;
        }
        keep_apart(g, &mut t);
    }
    for &x in rest {
        keep_apart(from_order_key(x), &mut t);
    }
    t
}

/// The integer whose order is `f32::total_cmp`'s: the bits, with those after the sign
/// flipped in negative numbers (what `total_cmp` does to both sides of every comparison).
#[inline]
fn order_key(x: f32) -> i32 {
    let k = x.to_bits() as i32;
    k ^ (((k >> 31) as u32) >> 1) as i32
}

/// The time of an [`order_key`] (the flip is its own inverse).
#[inline]
fn from_order_key(k: i32) -> f32 {
    f32::from_bits((k ^ (((k >> 31) as u32) >> 1) as i32) as u32)
}

/// Sorts the [`order_key`]s of times (equal keys are the same bits: every sort gives the same
/// list). Envelopes come sign by sign, each with its boundaries in order, so the list is
/// nearly sorted: insertion moves each time past the few it overlaps (up to 10 moves a time
/// on the corpus). Past n·log2(n) moves, the order of the general sort's comparisons, that
/// sort finishes instead.
fn sort_nearly_sorted(xs: &mut [i32]) {
    let budget = xs.len() * xs.len().max(2).ilog2() as usize;
    let mut moves = 0;
    for i in 1..xs.len() {
        let x = xs[i];
        let mut j = i;
        while j > 0 && x < xs[j - 1] {
            xs[j] = xs[j - 1];
            j -= 1;
        }
        xs[j] = x;
        moves += i - j;
        if moves > budget {
            xs.sort_unstable();
            return;
        }
    }
}

/// Whether `a` is within `eps` of `b` (false for NaN).
#[inline(always)]
fn within(a: f32, b: f32, eps: f32) -> bool {
    (a - b).abs() < eps
}

/// The first four characters of a morph name: its CAS channel (§3.2).
fn cas_prefix(name: &str) -> &str {
    let end = name.char_indices().nth(4).map_or(name.len(), |(i, _)| i);
    &name[..end]
}

/// One weight track per CAS morph channel: the sum of every envelope of that channel.
fn morph_tracks(
    ids: &[signcast_clip::SmolStr],
    envs: &[Envelope],
    times: &[f32],
) -> Vec<MorphTrack> {
    // Each envelope's channel found once; the stable sort keeps a channel's envelopes in
    // their order, the order of the sum.
    let mut keyed: Vec<(usize, &Envelope)> = Vec::with_capacity(envs.len());
    keyed.extend(
        envs.iter()
            .filter(|e| !is_pseudomorph(&e.name))
            .filter_map(|e| {
                let p = cas_prefix(&e.name);
                ids.iter().position(|id| &**id == p).map(|k| (k, e))
            }),
    );
    if keyed.is_empty() {
        return ids
            .iter()
            .map(|id| MorphTrack {
                morph: id.clone(),
                weight: Curve::constant(0.0),
            })
            .collect();
    }
    keyed.sort_by_key(|&(k, _)| k);
    let mut rest = keyed.as_slice();
    let mut mine: Vec<&Envelope> = Vec::new();
    ids.iter()
        .enumerate()
        .map(|(k, id)| {
            let n = rest.iter().take_while(|(j, _)| *j == k).count();
            let (group, tail) = rest.split_at(n);
            rest = tail;
            let weight = if group.is_empty() {
                Curve::constant(0.0)
            } else {
                mine.clear();
                mine.extend(group.iter().map(|&(_, e)| e));
                compress_sums(times, &envelope_sums(&mine, times))
            };
            MorphTrack {
                morph: id.clone(),
                weight,
            }
        })
        .collect()
}

/// Sums of envelopes at sorted key times, stored only over the keys where some envelope is
/// active (and one key either side): everywhere else the sum is `outside`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sums {
    /// Index of the first stored key.
    pub(crate) lo: usize,
    pub(crate) vals: Vec<f32>,
    pub(crate) outside: f32,
}

impl Sums {
    /// The sum at key `i`.
    #[inline]
    pub(crate) fn get(&self, i: usize) -> f32 {
        i.checked_sub(self.lo)
            .and_then(|k| self.vals.get(k))
            .copied()
            .unwrap_or(self.outside)
    }

    /// One past the last stored key.
    pub(crate) fn hi(&self) -> usize {
        self.lo + self.vals.len()
    }
}

/// At each of the (sorted) `times`, the sum of the envelopes' amounts, bit for bit what
/// `envs.iter().map(|e| e.at(t)).sum()` gives, evaluating each envelope only over the times
/// it is active (a clip is keyed at 100 per second; an envelope lasts a fraction of it).
pub(crate) fn envelope_sums(envs: &[&Envelope], times: &[f32]) -> Sums {
    // The empty sum (−0.0 in current Rust): where an envelope is inactive the full sum adds
    // its +0.0, which changes nothing but the sign of a zero. So where some envelope is
    // inactive a zero sum is +0.0, and where none is active the sum is +0.0 (or the empty
    // sum when there are no envelopes at all).
    let empty: f32 = std::iter::empty::<f32>().sum();
    let outside = if envs.is_empty() { empty } else { 0.0 };
    // `active` is false, then true, then false again along sorted times: one range each.
    let ranges: Vec<(usize, usize)> = envs
        .iter()
        .map(|e| {
            let lo = times.partition_point(|&t| t < e.start);
            let hi = lo + times[lo..].partition_point(|&t| e.active(t));
            (lo, hi)
        })
        .collect();
    // Where some envelope is active: the union of the ranges, in order.
    let mut parts: Vec<(usize, usize)> = ranges.iter().copied().filter(|(a, b)| a < b).collect();
    parts.sort_unstable();
    let mut union: Vec<(usize, usize)> = Vec::with_capacity(parts.len());
    for (a, b) in parts {
        match union.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => union.push((a, b)),
        }
    }
    let (Some(&(lo, _)), Some(&(_, hi))) = (union.first(), union.last()) else {
        return Sums {
            lo: 0,
            vals: Vec::new(),
            outside,
        };
    };
    // One more key either side, where the sum is `outside` too: the compression of a
    // channel then finds a key's neighbours stored.
    let (lo, hi) = (lo.saturating_sub(1), (hi + 1).min(times.len()));
    // Keys where every envelope is active (where the sign of a zero sum stays).
    let all_lo = ranges.iter().map(|r| r.0).max().unwrap_or(0);
    let all_hi = ranges.iter().map(|r| r.1).min().unwrap_or(0);
    // The empty sum where some envelope is active, 0 between: written once, in order.
    let mut vals = Vec::with_capacity(hi - lo);
    for &(a, b) in &union {
        vals.resize(a - lo, 0.0_f32);
        vals.resize(b - lo, empty);
    }
    vals.resize(hi - lo, 0.0);
    for (e, &(a, b)) in envs.iter().zip(&ranges) {
        if a >= b {
            continue;
        }
        // Over the sustain the amount is the envelope's own: no need to evaluate it. Before
        // it the times are the attack's (`at` would find them there), after it the release's.
        let held = e.held_range(&times[a..b]);
        let (vals, times) = (&mut vals[a - lo..b - lo], &times[a..b]);
        for (v, &t) in vals.iter_mut().zip(times).take(held.start) {
            *v += e.attack_at(t);
        }
        for v in &mut vals[held.clone()] {
            *v += e.amount;
        }
        for (v, &t) in vals.iter_mut().zip(times).skip(held.end) {
            *v += e.release_at(t);
        }
    }
    for &(a, b) in &union {
        // Where some envelope is inactive: the keys before and after those where all are.
        let x = all_lo.clamp(a, b);
        let y = all_hi.clamp(a, b).max(x);
        for r in [a - lo..x - lo, y - lo..b - lo] {
            for v in &mut vals[r] {
                if *v == 0.0 {
                    *v = 0.0;
                }
            }
        }
    }
    Sums { lo, vals, outside }
}

/// The index of the first of `vs` that `same` rejects (`vs.len()` if none): eight at a time
/// without branching (the sums hold over sustains and between envelopes), then one by one.
pub(crate) fn first_not(vs: &[f32], same: impl Fn(f32) -> bool) -> usize {
    let mut k = 0;
    while let Some(Ok(w)) = vs.get(k..k + 8).map(<&[f32; 8]>::try_from) {
        if w.iter().fold(false, |any, &v| any | !same(v)) {
            break;
        }
        k += 8;
    }
    k + vs[k..]
        .iter()
        .position(|&v| !same(v))
        .unwrap_or(vs.len() - k)
}

/// Keeps key `(ti, vi)` unless the line from the last kept key to the next key `(tn, vn)`
/// passes within 1e-4 of it.
#[inline(always)]
fn keep_unless_interpolated(kt: &mut Vec<f32>, kv: &mut Vec<f32>, k: [f32; 4]) {
    let [ti, _, vi, vn] = k;
    if let (Some(&lt), Some(&lv)) = (kt.last(), kv.last()) {
        if held(lv, vi).is_some_and(|c| vn == c) {
            return;
        }
        if interpolated(lt, lv, k) {
            return;
        }
    }
    kt.push(ti);
    kv.push(vi);
}

/// The value `c` such that keys of value `c` followed by a key of value `c` pass the test of
/// [`interpolated`] after a last kept value `lv`, when key value `vi` is one: `lv` itself
/// (the line is flat), or 0 when `lv` is within 1e-4 of it (the line from `lv` down to 0
/// stays within `|lv|` of 0 for any fraction in 0..=1, as sorted key times give).
#[inline(always)]
fn held(lv: f32, vi: f32) -> Option<f32> {
    if vi == lv && lv.is_finite() {
        Some(lv)
    } else if vi == 0.0 && lv.abs() < 1e-4 {
        Some(0.0)
    } else {
        None
    }
}

/// Whether the line from the last kept key `(lt, lv)` to the next key passes within 1e-4 of
/// key `(ti, vi)` (`k` is `[ti, tn, vi, vn]`).
#[inline(always)]
fn interpolated(lt: f32, lv: f32, k: [f32; 4]) -> bool {
    let [ti, tn, vi, vn] = k;
    let s = (ti - lt) / (tn - lt);
    (lv + (vn - lv) * s - vi).abs() < 1e-4
}

/// A curve through the keys (`times` strictly increasing, as [`key_times`] makes them) with
/// those that their neighbours interpolate dropped.
fn compress_sums(times: &[f32], sums: &Sums) -> Curve<f32> {
    let n = times.len();
    let Some(&t0) = times.first() else {
        return Curve::constant(0.0);
    };
    let v0 = sums.get(0);
    let (lo, hi) = (sums.lo.min(n), sums.hi().min(n));
    let stored = &sums.vals[..hi - lo];
    let outside_too = lo > 0 || hi < n;
    if (!outside_too || (sums.outside - v0).abs() < 1e-6)
        && stored.iter().all(|v| (v - v0).abs() < 1e-6)
    {
        return Curve::constant(v0);
    }
    // Room for the keys usually kept (the first, the stored ones, a few outside them): grown
    // key by key the two vectors took ~7 reallocations a channel.
    let (mut kt, mut kv) = (
        Vec::with_capacity(stored.len() + 4),
        Vec::with_capacity(stored.len() + 4),
    );
    kt.push(t0);
    kv.push(v0);
    let generic = |kt: &mut Vec<f32>, kv: &mut Vec<f32>, i: usize| {
        if i + 1 < n {
            keep_unless_interpolated(
                kt,
                kv,
                [times[i], times[i + 1], sums.get(i), sums.get(i + 1)],
            );
        } else {
            kt.push(times[i]);
            kv.push(sums.get(i));
        }
    };
    let mut i = 1;
    if sums.outside == 0.0 && v0 == 0.0 {
        // Zeros between zeros after a zero first key: all pass the test.
        i = i.max(lo.saturating_sub(1));
    }
    while i < lo.min(n) {
        generic(&mut kt, &mut kv, i);
        i += 1;
    }
    // The stored keys whose next key is stored too, straight from the slices; a run of
    // keys holding the last kept value passes the test but for its last key.
    let b = hi.saturating_sub(1);
    if i < b {
        let (ts, vs) = (&times[lo..hi], stored);
        let (mut k, kb) = (i - lo, b - lo);
        let (mut lt, mut lv) = (kt[kt.len() - 1], kv[kv.len() - 1]);
        while k < kb {
            let (vi, vn) = (vs[k], vs[k + 1]);
            if let Some(c) = held(lv, vi) {
                let run = first_not(&vs[k..=kb], |v| v == c);
                if run >= 2 {
                    k += run - 1;
                    continue;
                }
            }
            if !interpolated(lt, lv, [ts[k], ts[k + 1], vi, vn]) {
                (lt, lv) = (ts[k], vi);
                kt.push(lt);
                kv.push(lv);
            }
            k += 1;
        }
        i = b;
    }
    // The last stored key, then the keys after them, all `outside`: once a zero is kept
    // after them, zeros pass the test up to the last key.
    if i < hi {
        generic(&mut kt, &mut kv, i);
        i += 1;
    }
    let z = sums.outside;
    while i + 1 < n {
        if kv.last().is_some_and(|&lv| held(lv, z) == Some(0.0)) {
            i = n - 1;
            break;
        }
        keep_unless_interpolated(&mut kt, &mut kv, [times[i], times[i + 1], z, z]);
        i += 1;
    }
    if i + 1 == n {
        kt.push(times[i]);
        kv.push(sums.get(i));
    }
    Curve::new(kt, kv).unwrap_or_else(|_| Curve::constant(v0))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use signcast_avatar::nonmanuals::Anchor;

    /// The straightforward forms that the functions above must match bit for bit.
    pub(crate) fn key_times_ref(duration: f32, rate: f32, envs: &[Envelope]) -> Vec<f32> {
        let d = if duration.is_finite() {
            duration.max(0.0)
        } else {
            0.0
        };
        let rate = crate::keying::clamp_rate(rate);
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

    pub(crate) fn sums_ref(envs: &[&Envelope], times: &[f32]) -> Vec<f32> {
        let empty: f32 = std::iter::empty::<f32>().sum();
        let mut vals = vec![empty; times.len()];
        let mut active = vec![0usize; times.len()];
        for e in envs {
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

    fn compress_ref(times: &[f32], vals: &[f32]) -> Curve<f32> {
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

    fn env(
        name: &str,
        amount: f32,
        start: f32,
        attack: f32,
        sustain: f32,
        release: f32,
    ) -> Envelope {
        Envelope {
            name: name.into(),
            amount,
            start_amount: 0.0,
            end_amount: 0.0,
            start,
            attack,
            sustain,
            release,
            anchors: (Anchor::Anchored, Anchor::Elastic),
            tail: false,
        }
    }

    /// Small deterministic pseudo-random numbers (no dependency needed).
    pub(crate) struct Lcg(pub(crate) u64);
    impl Lcg {
        pub(crate) fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    fn bits(c: &Curve<f32>) -> (Vec<u32>, Vec<u32>) {
        (
            c.times().iter().map(|t| t.to_bits()).collect(),
            c.values().iter().map(|v| v.to_bits()).collect(),
        )
    }

    #[test]
    fn fast_forms_match_the_straightforward_ones_bit_for_bit() {
        let mut r = Lcg(7);
        for case in 0..400 {
            let duration = 0.3 + 6.0 * r.next();
            let count = case % 7;
            let envs: Vec<Envelope> = (0..count)
                .map(|k| {
                    let amount = match k % 4 {
                        0 => 1.0,
                        1 => -0.5,
                        2 => 0.0,
                        _ => r.next() - 0.5,
                    };
                    let mut e = env(
                        "abcd",
                        amount,
                        duration * 1.1 * r.next() - 0.1,
                        0.3 * r.next(),
                        if k % 3 == 0 { 0.0 } else { 0.5 * r.next() },
                        0.3 * r.next(),
                    );
                    if k % 5 == 1 {
                        e.start_amount = 0.3;
                        e.end_amount = -0.2;
                    }
                    e
                })
                .collect();
            let times = key_times(duration, 100.0, &envs);
            assert_eq!(
                times.iter().map(|t| t.to_bits()).collect::<Vec<_>>(),
                key_times_ref(duration, 100.0, &envs)
                    .iter()
                    .map(|t| t.to_bits())
                    .collect::<Vec<_>>()
            );
            // Every subset of the envelopes in order, as channels and parts group them.
            for mask in 0..(1u32 << count) {
                let mine: Vec<&Envelope> = envs
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| mask & (1 << k) != 0)
                    .map(|(_, e)| e)
                    .collect();
                let sums = envelope_sums(&mine, &times);
                let dense = sums_ref(&mine, &times);
                for (i, v) in dense.iter().enumerate() {
                    assert_eq!(sums.get(i).to_bits(), v.to_bits(), "case {case} key {i}");
                    let full: f32 = mine.iter().map(|e| e.at(times[i])).sum();
                    assert_eq!(full.to_bits(), v.to_bits(), "as documented");
                }
                assert_eq!(
                    bits(&compress_sums(&times, &sums)),
                    bits(&compress_ref(&times, &dense)),
                    "case {case} mask {mask}"
                );
            }
        }
    }

    #[test]
    fn nearly_sorted_times_sort_as_the_general_sort_does() {
        let mut r = Lcg(3);
        for case in 0..200 {
            let n = case % 50;
            // Ascending times with noise growing with the case; every tenth reversed (past
            // the budget of moves).
            let mut xs: Vec<f32> = (0..n)
                .map(|i| i as f32 * 0.1 + (case as f32 / 20.0) * r.next())
                .collect();
            if case % 10 == 9 {
                xs.reverse();
            }
            xs.extend([0.0, -0.0, f32::NAN, -f32::NAN, -1.5, f32::INFINITY]);
            let mut want = xs.clone();
            want.sort_by(f32::total_cmp);
            let mut keys: Vec<i32> = xs.iter().copied().map(order_key).collect();
            sort_nearly_sorted(&mut keys);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let sorted: Vec<f32> = keys.into_iter().map(from_order_key).collect();
            assert_eq!(bits(&sorted), bits(&want), "case {case}");
        }
    }

    #[test]
    fn channels_take_the_first_four_characters() {
        assert_eq!(cas_prefix("toolongname"), "tool");
        assert_eq!(cas_prefix("ab"), "ab");
        assert_eq!(cas_prefix("äöüßx"), "äöüß");
        let ids: Vec<signcast_clip::SmolStr> = vec!["tool".into(), "ab".into(), "none".into()];
        let envs = vec![
            env("toolongname", 1.0, 0.1, 0.1, 0.1, 0.1),
            env("abc", 1.0, 0.1, 0.1, 0.1, 0.1),
            env("ab", 0.5, 0.2, 0.1, 0.1, 0.1),
            env("HTLF", 0.5, 0.2, 0.1, 0.1, 0.1),
        ];
        let times = key_times(1.0, 100.0, &envs);
        let tracks = morph_tracks(&ids, &envs, &times);
        assert_eq!(tracks.len(), 3);
        assert!((tracks[0].weight.sample(0.25) - 1.0).abs() < 1e-6);
        assert!(
            (tracks[1].weight.sample(0.35) - 0.5).abs() < 1e-6,
            "abc is not ab"
        );
        assert_eq!(tracks[2].weight, Curve::constant(0.0));
    }

    /// Keyed at the frame rate, the morph weights sampled at that rate are the envelopes'
    /// sums at every frame (within the 1e-4 of dropping a key its neighbours interpolate),
    /// whatever the rate; keyed at a lower rate they are not (at 10 keys per second the
    /// check fails by ~1e-3 in an attack).
    #[test]
    fn morph_weights_keyed_at_the_frame_rate_are_exact_at_every_frame() {
        let envs = vec![
            env("ab", 1.0, 0.13, 0.21, 0.3, 0.17),
            env("ab", 0.5, 0.4, 0.1, 0.2, 0.37),
        ];
        let refs: Vec<&Envelope> = envs.iter().collect();
        let ids: Vec<signcast_clip::SmolStr> = vec!["ab".into()];
        for fps in [25.0_f32, 30.0, 60.0] {
            let times = key_times(1.5, fps, &envs);
            let tracks = morph_tracks(&ids, &envs, &times);
            let frames = (1.5 * fps) as usize;
            let mut moving = 0;
            for i in 0..=frames {
                let t = i as f32 / fps;
                let exact = envelope_sums(&refs, &[t]).get(0);
                let got = tracks[0].weight.sample(t);
                assert!(
                    (got - exact).abs() < 2e-4,
                    "{fps} fps, t {t}: {got} vs {exact}"
                );
                moving += usize::from(exact > 1e-3 && exact < 0.99);
            }
            assert!(
                moving >= 5,
                "the check covers attacks and releases ({moving} frames)"
            );
        }
    }
}
