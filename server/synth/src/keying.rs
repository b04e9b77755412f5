//! Keying: the hands' timelines sampled through arm IK into the clip's bone curves, one key
//! per frame (the fingers' only where they change), and the clip slowed down where a wrist
//! would move faster than a signer's can.
//!
//! The speed limit: the rule is no wrist step above 15 cm between frames at 25 fps
//! (3.75 m/s). Animgen breaks it on about 6 % of the corpus — parallel parts whose moves add
//! up, contacts reached in one frame — and those jumps are glitches, not signing. Here the
//! keys are checked as they are made; where a wrist's speed between two keys exceeds
//! [`MAX_WRIST_SPEED`], that stretch of the timeline is played slower (a time warp), the
//! rest of the clip keeps its timing, and sign spans move with the warp.

use std::slice::ChunksExact;

use glam::{Quat, Vec3, Vec3A};
use signcast_clip::{BoneTrack, Clip, Curve};

use crate::Rig;
use crate::motion::{self, KeyChange, KeyCursor};
use crate::sequence::Timeline;
use crate::skeleton::Hand;

/// Fastest wrist speed kept, m/s: a margin under the 3.75 m/s (15 cm per 25 fps frame) limit,
/// because keys are checked between key times and the motion can be uneven inside a step.
pub const MAX_WRIST_SPEED: f32 = 3.4;

/// How many times the keys are made again with a stronger warp before giving up (each pass
/// only slows the stretches that are still too fast; two are almost always enough).
const MAX_WARP_PASSES: usize = 4;

/// Samples both hands' timelines through IK into a clip of every skeleton bone, keyed at
/// `key_rate` keys per second (at least 25), slowed where a wrist would exceed
/// [`MAX_WRIST_SPEED`].
pub fn build_clip(rig: &Rig, tl: &Timeline, key_rate: f32) -> Clip {
    let key_rate = clamp_rate(key_rate);
    let sk = &rig.sk;
    let n = sk.names.len();
    let dur = tl.duration.max(0.0);
    // Only the arms are driven by the timelines: every other bone keeps its bind rotation
    // (nonmanuals add theirs later), so only the arm bones are keyed: the arm joints at every
    // key, the fingers where they change ([`FingerKeys`]).
    let driven: Vec<usize> = sk
        .arms
        .iter()
        .flat_map(|a| [a.clavicle, a.upper, a.lower, a.wrist])
        .filter(|&j| j < n)
        .collect();
    let mut warp = Warp::identity(dur, key_rate);
    let mut keyed = key(rig, tl, &driven, &warp, key_rate, None);
    for _ in 0..MAX_WARP_PASSES {
        let Some(first) = warp.slow_down(&keyed, MAX_WRIST_SPEED) else {
            break;
        };
        // Keys before the first slowed cell show the same timeline times as before.
        let unchanged = warp.at[first];
        keyed = key(rig, tl, &driven, &warp, key_rate, Some((keyed, unchanged)));
    }

    let Keyed {
        times,
        keys,
        fingers,
        ..
    } = keyed;
    let nt = times.len();
    // Every bone at its bind rotation, then the keyed ones' curves in their place (a finger
    // curve last, where a joint is both).
    let bound = sk.names.iter().zip(&sk.offsets).zip(&sk.bind);
    let mut bones: Vec<BoneTrack> = bound
        .map(|((name, &offset), &bind)| BoneTrack {
            bone: name.clone(),
            rest_translation: offset,
            rotation: Curve::constant(bind),
        })
        .collect();
    for (k, &j) in driven.iter().enumerate() {
        let row = keys.get(k * nt..(k + 1) * nt).unwrap_or(&[]);
        bones[j].rotation = every_key(&times, row, sk.bind[j]);
    }
    for (arm, fingers) in sk.arms.iter().zip(&fingers) {
        fingers.put_curves(&times, &arm.fingers, &sk.bind, &mut bones);
    }
    let signs = tl
        .spans
        .iter()
        .map(|s| signcast_clip::SignSpan {
            gloss: s.gloss.clone(),
            start: warp.forward(s.start),
            end: warp.forward(s.end),
        })
        .collect();
    Clip {
        bones,
        morphs: Vec::new(),
        signs,
        duration: warp.forward(dur),
    }
}

/// A key rate kept within 25–1000 keys per second (25 for a non-number): the manual and the
/// nonmanual keys of a clip both follow the frame rate asked for, within these bounds.
pub(crate) fn clamp_rate(rate: f32) -> f32 {
    if rate.is_finite() {
        rate.clamp(25.0, 1000.0)
    } else {
        25.0
    }
}

/// The keys of one pass: clip times, the timeline times they show, the driven arm joints'
/// local rotations and both wrists' positions at each, and each hand's finger keys.
struct Keyed {
    times: Vec<f32>,
    source: Vec<f32>,
    /// Bone-major, `times.len()` keys per driven bone.
    keys: Vec<Quat>,
    /// In SIMD vectors, for [`Warp::slow_down`]'s quick test.
    wrists: Vec<[Vec3A; 2]>,
    fingers: [FingerKeys; 2],
}

/// One hand's finger rotations, a block of them at each key where any changed: most strokes
/// keep their handshape, and a key that repeats the last block costs one comparison (not one
/// key per finger joint, to be found equal again when the curves are made).
#[derive(Debug, Clone)]
struct FingerKeys {
    /// Key index where each block starts; a block lasts until the next one starts.
    starts: Vec<usize>,
    /// `per` rotations per block.
    values: Vec<Quat>,
    per: usize,
    /// The rotations before the first block.
    bind: Vec<Quat>,
}

impl FingerKeys {
    /// Room for `keys` blocks: at most one per key, and growing block by block would copy
    /// the values again at each doubling.
    fn new(bind: Vec<Quat>, keys: usize) -> Self {
        Self {
            starts: Vec::with_capacity(keys),
            values: Vec::with_capacity(keys * bind.len()),
            per: bind.len(),
            bind,
        }
    }

    /// The blocks before key `upto`, continued from there.
    fn truncated(mut self, upto: usize) -> Self {
        let keep = self.starts.partition_point(|&s| s < upto);
        self.starts.truncate(keep);
        self.values.truncate(keep * self.per);
        self
    }

    /// The hand's finger rotations at key `i` (a finger `pose` does not give keeps its last).
    /// A whole pose is the new block as it is: one copy, not one into the rotations in force
    /// and another from there.
    fn push(&mut self, i: usize, pose: &[Quat]) {
        let (per, at) = (self.per, self.values.len());
        let m = pose.len().min(per);
        let last = at.saturating_sub(per);
        if !self.starts.is_empty() && pose[..m] == self.values[last..last + m] {
            return;
        }
        if m < per {
            if self.starts.is_empty() {
                self.values.extend_from_slice(&self.bind);
            } else {
                self.values.extend_from_within(last..at);
            }
            self.values[at..at + m].copy_from_slice(&pose[..m]);
        } else {
            self.values.extend_from_slice(&pose[..m]);
        }
        self.starts.push(i);
    }

    /// Each finger's [`curve`](Self::curve) in its bone's place, the fingers' joints
    /// `joints` (their bind rotations the fallbacks). Not inlined: inside `synthesize_with`
    /// the curves' loops kept their state on the stack; and one call a hand, not a finger.
    #[inline(never)]
    fn put_curves(&self, times: &[f32], joints: &[usize], bind: &[Quat], bones: &mut [BoneTrack]) {
        let count = self.starts.len().min(self.values.len() / self.per.max(1));
        // Where each later block starts, looked up once for all the hand's fingers.
        let edges: Vec<Edge> = self.starts[..count]
            .iter()
            .skip(1)
            .map(|&key| {
                let t = &times[key - 1..=key];
                Edge {
                    key,
                    before: t[0],
                    at: t[1],
                }
            })
            .collect();
        // Room for one finger's keys at a time (at most two a block), copied out at their
        // number: no room zeroed and filled for each finger.
        let mut keys = KeyWriter::with_room(2 * count);
        let blocks = self.values.chunks_exact(self.per.max(1));
        // Each finger's first rotation, tested once a hand (no blocks, no keys or a joint past
        // the blocks: its fallback).
        let first_block = blocks.clone().next().filter(|_| !times.is_empty());
        for (p, &j) in joints.iter().enumerate() {
            if let Some(b) = bones.get_mut(j) {
                b.rotation = match first_block.and_then(|f| f.get(p)) {
                    Some(&first) => self.curve(times, p, first, &edges, blocks.clone(), &mut keys),
                    None => Curve::constant(bind[j]),
                };
            }
        }
    }

    /// The curve of finger `p`, `first` in the first block: what [`every_key`] makes of its
    /// key at every time. `blocks` are the hand's, `edges` where each after the first starts;
    /// the keys are written in `keys`.
    fn curve(
        &self,
        times: &[f32],
        p: usize,
        first: Quat,
        edges: &[Edge],
        blocks: ChunksExact<'_, Quat>,
        keys: &mut KeyWriter,
    ) -> Curve<Quat> {
        let (Some(&t0), Some(&t_end)) = (times.first(), times.last()) else {
            return Curve::constant(first);
        };
        if let Some(still) = still_curve(blocks.clone().map(|b| b[p]), first) {
            return still;
        }
        // A run of equal keys is keyed at its first and last time, as every_key keys it.
        let (mut from, mut t_from, mut run) = (0, t0, first);
        for (e, q) in edges.iter().zip(blocks.skip(1).map(|b| b[p])) {
            if q != run {
                keys.push_run(t_from, e.before, run, e.key - 1 > from);
                (from, t_from, run) = (e.key, e.at, q);
            }
        }
        keys.push_run(t_from, t_end, run, times.len() - 1 > from);
        keys.take_curve(first)
    }
}

/// Where a block after a hand's first starts: its key, that key's time and the time of the
/// key before it (where a finger that changes there ends its run).
struct Edge {
    key: usize,
    before: f32,
    at: f32,
}

/// Key times and values written into room made for them beforehand: `Vec::push` may grow
/// the vector, and that call kept both vectors' lengths in memory through the key loops.
struct KeyWriter {
    times: Vec<f32>,
    values: Vec<Quat>,
    len: usize,
}

// Both ends inlined into the curve makers: LLVM kept them as calls, one pair a moving curve.
impl KeyWriter {
    #[inline(always)]
    fn with_room(keys: usize) -> Self {
        Self {
            times: vec![0.0; keys],
            values: vec![Quat::IDENTITY; keys],
            len: 0,
        }
    }

    /// The next key (none past the room made).
    fn push(&mut self, t: f32, q: Quat) {
        let i = self.len;
        if let (Some(kt), Some(kv)) = (self.times.get_mut(i), self.values.get_mut(i)) {
            (*kt, *kv) = (t, q);
            self.len += 1;
        }
    }

    /// A run's keys: its first at `t0`, and where `both` its last at `t1` (both slots are
    /// written either way, with no branch; none past the room made).
    fn push_run(&mut self, t0: f32, t1: f32, q: Quat, both: bool) {
        let i = self.len;
        let slots = (self.times.get_mut(i..i + 2), self.values.get_mut(i..i + 2));
        if let (Some(kt), Some(kv)) = slots {
            kt.copy_from_slice(&[t0, t1]);
            kv.copy_from_slice(&[q, q]);
            self.len += 1 + usize::from(both);
        }
    }

    /// The curve through the keys written (constant at `first` if they do not make one).
    #[inline(always)]
    fn curve(mut self, first: Quat) -> Curve<Quat> {
        self.times.truncate(self.len);
        self.values.truncate(self.len);
        Curve::new(self.times, self.values).unwrap_or_else(|_| Curve::constant(first))
    }

    /// The curve through the keys written, copied out (the room is written again from its
    /// start).
    fn take_curve(&mut self, first: Quat) -> Curve<Quat> {
        let n = std::mem::take(&mut self.len).min(self.times.len());
        let (times, values) = (self.times[..n].to_vec(), self.values[..n].to_vec());
        Curve::new(times, values).unwrap_or_else(|_| Curve::constant(first))
    }
}

/// Keys every driven bone at `key_rate` through `warp`. With `earlier` (the keys of a previous
/// warp and a clip time before which both warps agree), keys before that time are copied
/// rather than solved again.
fn key(
    rig: &Rig,
    tl: &Timeline,
    driven: &[usize],
    warp: &Warp,
    key_rate: f32,
    earlier: Option<(Keyed, f32)>,
) -> Keyed {
    let sk = &rig.sk;
    let total = warp.forward(tl.duration.max(0.0));
    let steps = ((total * key_rate).ceil() as usize).max(1);
    let mut times: Vec<f32> = (0..=steps)
        .map(|i| (i as f32 / key_rate).min(total))
        .collect();
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let source = warp.inverse_all(&times);
    let nt = source.len();
    // Bone-major: the keys of driven bone k are keys[k * nt..(k + 1) * nt].
    let mut keys: Vec<Quat> = vec![Quat::IDENTITY; nt * driven.len()];
    let mut wrists = Vec::with_capacity(nt);
    let mut reused = 0;
    let mut fingers = sk
        .arms
        .each_ref()
        .map(|a| FingerKeys::new(a.fingers.iter().map(|&j| sk.bind[j]).collect(), nt));
    if let Some((old, before)) = earlier {
        let ont = old.times.len();
        reused = times
            .iter()
            .zip(&old.times)
            .take_while(|&(&t, &o)| t < before && t == o)
            .count()
            .min(ont);
        for k in 0..driven.len() {
            keys[k * nt..k * nt + reused].copy_from_slice(&old.keys[k * ont..k * ont + reused]);
        }
        wrists.extend_from_slice(&old.wrists[..reused]);
        if reused > 0 {
            fingers = old.fingers.map(|f| f.truncated(reused));
        }
    }
    // The driven bones' rotations at the key, in their rows' order, and the rows of each
    // arm's joints (`driven.len()` for none; a bone driven twice takes its last row, the one
    // build_clip keeps): each key's rotations are then copied row by row, not looked up again.
    let mut now: Vec<Quat> = driven.iter().map(|&j| sk.bind[j]).collect();
    let rows = sk.arms.each_ref().map(|a| {
        [a.clavicle, a.upper, a.lower, a.wrist]
            .map(|j| driven.iter().rposition(|&d| d == j).unwrap_or(driven.len()))
    });
    let mut poses = [rig.wait[0].clone(), rig.wait[1].clone()];
    let mut pool = Vec::new();
    let mut cursors = [KeyCursor::default(); 2];
    let mut arms = [Hand::Dominant, Hand::Nondominant].map(|h| crate::ik::Held::new(*rig.arm(h)));
    for (i, &t) in source.iter().enumerate().skip(reused) {
        let mut at = [Vec3A::ZERO; 2];
        // Each hand's state by reference (indexing the arrays by hand made the loop pick
        // between both hands' fields at every access).
        let hands = poses
            .iter_mut()
            .zip(&mut cursors)
            .zip(&mut arms)
            .zip(&mut fingers)
            .zip(&rows);
        for (h, ((((pose, cursor), arm), fingers), rows)) in hands.enumerate() {
            let change =
                motion::eval_items_keyed(&tl.hands[h], t, &rig.wait[h], pose, &mut pool, cursor);
            // Where nothing changed, `now` and the finger keys hold this key already.
            if change != KeyChange::None {
                let p = arm.solve(pose.wrist, pose.rot);
                // In `ArmPose::set`'s order.
                for (&k, q) in rows.iter().zip([p.clavicle, p.upper, p.lower, p.wrist]) {
                    if let Some(r) = now.get_mut(k) {
                        *r = q;
                    }
                }
            }
            if change == KeyChange::HandAndFingers {
                fingers.push(i, &pose.fingers);
            }
            at[h] = pose.wrist.into();
        }
        for (row, &q) in keys.chunks_exact_mut(nt).zip(&now) {
            row[i] = q;
        }
        wrists.push(at);
    }
    Keyed {
        times,
        source,
        keys,
        wrists,
        fingers,
    }
}

/// A monotone map from timeline time to clip time: piecewise linear over a grid of timeline
/// intervals, each played `rate` times slower (rate ≥ 1).
#[derive(Debug, Clone)]
struct Warp {
    /// Grid step (timeline seconds) and the grid's end.
    step: f32,
    end: f32,
    rate: Vec<f32>,
    /// Clip time at each grid point (one more than `rate`).
    at: Vec<f32>,
}

impl Warp {
    fn identity(end: f32, key_rate: f32) -> Self {
        let step = 1.0 / key_rate;
        let cells = ((end / step).ceil() as usize).max(1);
        let mut w = Self {
            step,
            end,
            rate: vec![1.0; cells],
            at: Vec::new(),
        };
        w.integrate();
        w
    }

    fn integrate(&mut self) {
        self.at.clear();
        self.at.reserve(self.rate.len() + 1);
        self.at.push(0.0);
        let mut acc = 0.0;
        for (i, r) in self.rate.iter().enumerate() {
            let len = (self.end - i as f32 * self.step).clamp(0.0, self.step);
            acc += len * r;
            self.at.push(acc);
        }
    }

    fn forward(&self, t: f32) -> f32 {
        let t = t.clamp(0.0, self.end);
        let i = ((t / self.step) as usize).min(self.rate.len() - 1);
        self.at[i] + (t - i as f32 * self.step) * self.rate[i]
    }

    /// The timeline times of clip times `taus`: the first grid point past each, found going on
    /// from the last one's (keys come in increasing order, and the grid points do not
    /// decrease), then back along that cell's rate.
    fn inverse_all(&self, taus: &[f32]) -> Vec<f32> {
        let mut past = 0;
        taus.iter()
            .map(|&tau| {
                if past > 0 && self.at[past - 1] > tau {
                    past = self.at.partition_point(|&a| a <= tau);
                }
                while self.at.get(past).is_some_and(|&a| a <= tau) {
                    past += 1;
                }
                let i = past.clamp(1, self.rate.len()) - 1;
                let t = i as f32 * self.step + (tau - self.at[i]) / self.rate[i];
                t.clamp(0.0, self.end)
            })
            .collect()
    }

    /// Slows the grid cells under every key step where a wrist moves faster than `limit`;
    /// returns the first cell changed, if any.
    fn slow_down(&mut self, keyed: &Keyed, limit: f32) -> Option<usize> {
        let mut changed: Option<usize> = None;
        let steps = keyed.times.windows(2).zip(keyed.wrists.windows(2));
        for (k, (t, w)) in steps.enumerate().map(|(k, s)| (k + 1, s)) {
            let dt = t[1] - t[0];
            if dt <= 1e-6 {
                continue;
            }
            let (a, b) = (w[0], w[1]);
            // Most steps are well under the limit: squared lengths show it without two square
            // roots and a division (the 0.9 margin covers their rounding).
            let slow2 = (0.9 * limit * dt).powi(2);
            if (b[0] - a[0]).length_squared() < slow2 && (b[1] - a[1]).length_squared() < slow2 {
                continue;
            }
            let length = |a: Vec3A, b: Vec3A| (Vec3::from(b) - Vec3::from(a)).length();
            let step = length(a[0], b[0]).max(length(a[1], b[1]));
            let speed = step / dt;
            if !speed.is_finite() || speed <= limit {
                continue;
            }
            // A little more than needed, so that one more pass rarely is.
            let factor = speed / limit * 1.05;
            let (t0, t1) = (keyed.source[k - 1], keyed.source[k]);
            let first = ((t0 / self.step) as usize).min(self.rate.len() - 1);
            let last = ((t1 / self.step).ceil() as usize).clamp(first + 1, self.rate.len());
            for r in &mut self.rate[first..last] {
                *r *= factor;
            }
            changed = Some(changed.map_or(first, |c| c.min(first)));
        }
        if changed.is_some() {
            self.integrate();
        }
        changed
    }
}

/// The constant curve of keys that do not move (`fallback` for none), or `None` when some key
/// moves. Same rotation up to rounding: a dot-product test cannot tell (1 − 1e-9 is 1.0 in f32).
fn still_curve(vals: impl IntoIterator<Item = Quat>, fallback: Quat) -> Option<Curve<Quat>> {
    let mut vals = vals.into_iter();
    let Some(first) = vals.next() else {
        return Some(Curve::constant(fallback));
    };
    vals.all(|q| q == first || same_rotation(q, first, 1e-12))
        .then(|| Curve::constant(first))
}

/// A curve through every key but the inside of held runs, constant when nothing moves. Keys
/// are made at the clip's frame rate, so sampling at that rate reads them back exactly.
/// Dropping the keys that neighbours interpolate ([`compress`]) tested every key of every
/// moving bone to drop 62 % of them on the corpus, and cost more than it saved. Not inlined,
/// like [`FingerKeys::put_curves`].
#[inline(never)]
fn every_key(times: &[f32], vals: &[Quat], fallback: Quat) -> Curve<Quat> {
    if let Some(still) = still_curve(vals.iter().copied(), fallback) {
        return still;
    }
    let first = vals.first().copied().unwrap_or(fallback);
    let n = vals.len().min(times.len());
    // Inside a run of equal keys the first and last hold the value exactly: the ones between
    // are dropped (sampling then skips the run in one step).
    let (times, vals) = (&times[..n], &vals[..n]);
    let (Some((&t0, inner)), Some(&q_end)) = (times.split_first(), vals.last()) else {
        return Curve::constant(first);
    };
    let mut keys = KeyWriter::with_room(n);
    keys.push(t0, first);
    for (w, &t) in vals.windows(3).zip(inner) {
        if w[1] != w[0] || w[1] != w[2] {
            keys.push(t, w[1]);
        }
    }
    if let Some(&t_end) = inner.last() {
        keys.push(t_end, q_end);
    }
    keys.curve(first)
}

/// A curve through the keys, constant when nothing moves, with keys dropped where their
/// neighbours interpolate them closely (sampling stays cheap).
pub(crate) fn compress(times: &[f32], vals: &[Quat], fallback: Quat) -> Curve<Quat> {
    if let Some(still) = still_curve(vals.iter().copied(), fallback) {
        return still;
    }
    let first = vals.first().copied().unwrap_or(fallback);
    let n = vals.len().min(times.len());
    let mut kt = Vec::with_capacity(n);
    let mut kv = Vec::with_capacity(n);
    kt.push(times[0]);
    kv.push(first);
    let (mut t0, mut q0) = (times[0], first);
    // Whether the line from the last kept key `(t0, q0)` to key `i + 1` passes close to key `i`
    // (a cheap sufficient test first, for keys within 2e-5 of a unit `q0`, cost more than it
    // saved: the nonmanual bones' keys tested move, and held ones are skipped below).
    let interpolated = |t0: f32, q0: Quat, i: usize| {
        let s = (times[i] - t0) / (times[i + 1] - t0);
        let next = vals[i + 1];
        // glam's `lerp` (normalised, normalised again), with its flip of `next` where the dot
        // product's sign bit is set done in one test: it flipped again what a negative product
        // flipped here, but not a −0.0 (a NaN only makes a NaN guess, rejected either way).
        let b = if q0.dot(next).is_sign_negative() {
            -next
        } else {
            next
        };
        let guess = (q0 * (1.0 - s) + b * s).normalize().normalize();
        same_rotation(guess, vals[i], 1e-8)
    };
    // With `q0` unit, a key equal to it between two equal ones is dropped by the test above
    // (`s` is inside (0, 1) for increasing times): held stretches skip the arithmetic, a run
    // of them in one scan (up to its last key, whose next differs).
    let mut q0_unit = unit_enough(q0);
    let mut i = 1;
    while i < n {
        if i + 1 < n {
            if q0_unit && vals[i] == q0 && vals[i + 1] == q0 {
                i += vals[i + 1..n]
                    .iter()
                    .position(|&q| q != q0)
                    .unwrap_or(n - i - 1);
                continue;
            }
            if interpolated(t0, q0, i) {
                i += 1;
                continue;
            }
        }
        (t0, q0) = (times[i], vals[i]);
        q0_unit = unit_enough(q0);
        kt.push(t0);
        kv.push(q0);
        i += 1;
    }
    Curve::new(kt, kv).unwrap_or_else(|_| Curve::constant(first))
}

/// Whether `q` is a unit quaternion to 5e-6.
fn unit_enough(q: Quat) -> bool {
    (q.length_squared() - 1.0).abs() < 1e-5
}

/// Whether unit quaternions `a` and `b` are the same rotation within a squared chord of
/// `chord2` (the chord between unit quaternions is about half the angle between them, so
/// 1e-8 is an angle under 2e-4 rad), without acos (imprecise this close to 1).
fn same_rotation(a: Quat, b: Quat, chord2: f32) -> bool {
    // Each sign tested in turn, not their minimum: the same answer (a NaN fails either way)
    // without min's NaN handling, and the nearer sign (the usual one) answers alone.
    (a - b).length_squared() < chord2 || (a + b).length_squared() < chord2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::posture::HandPose;
    use crate::timing::Profile;
    use crate::{Rig, Settings};

    /// The finger blocks give each finger the curve that keying it at every key gives
    /// ([`every_key`] over the dense keys): held runs across blocks where only other fingers
    /// changed, a pose shorter than the hand (fingers keep their last value), still fingers.
    #[test]
    fn finger_blocks_make_the_curves_of_keying_every_key() {
        let mut r = crate::nonmanual::tests::Lcg(11);
        let bind = vec![
            Quat::from_rotation_x(0.2),
            Quat::IDENTITY,
            Quat::from_rotation_z(-0.4),
        ];
        for case in 0..40 {
            let nt = 1 + case % 17;
            let times: Vec<f32> = (0..nt).map(|i| i as f32 / 25.0).collect();
            let mut blocks = FingerKeys::new(bind.clone(), nt);
            let mut dense: Vec<Vec<Quat>> = vec![Vec::new(); bind.len()];
            let mut now = bind.clone();
            for i in 0..nt {
                // Few distinct values, so that runs and repeats are common; finger 2 never
                // moves in even cases.
                let pose: Vec<Quat> = (0..bind.len())
                    .map(|p| match (p, case % 2, (r.next() * 3.0) as i32) {
                        (2, 0, _) => bind[2],
                        (_, _, 0) => now[p],
                        (_, _, k) => Quat::from_rotation_y(k as f32 * 0.3 + p as f32),
                    })
                    .collect();
                let given = if r.next() < 0.2 { 1 } else { pose.len() };
                now[..given].copy_from_slice(&pose[..given]);
                blocks.push(i, &pose[..given]);
                for (p, d) in dense.iter_mut().enumerate() {
                    d.push(now[p]);
                }
            }
            let mut bones: Vec<BoneTrack> = bind
                .iter()
                .map(|&q| BoneTrack {
                    bone: "b".into(),
                    rest_translation: Vec3::ZERO,
                    rotation: Curve::constant(q),
                })
                .collect();
            let joints: Vec<usize> = (0..bind.len()).collect();
            blocks.put_curves(&times, &joints, &bind, &mut bones);
            for (p, d) in dense.iter().enumerate() {
                assert_eq!(
                    bones[p].rotation,
                    every_key(&times, d, bind[p]),
                    "case {case}, finger {p}"
                );
            }
        }
    }

    #[test]
    fn warp_inverse_undoes_forward_and_slowed_cells_last_longer() {
        let mut w = Warp::identity(1.0, 25.0);
        assert!((w.forward(0.5) - 0.5).abs() < 1e-6);
        w.rate[10] = 3.0;
        w.integrate();
        assert!(
            (w.forward(1.0) - 1.08).abs() < 1e-5,
            "one 40 ms cell 3x slower"
        );
        // Forward and backward in clip time.
        let ts: Vec<f32> = (0..=100)
            .chain((0..=100).rev())
            .map(|i| i as f32 / 100.0)
            .collect();
        let taus: Vec<f32> = ts.iter().map(|&t| w.forward(t)).collect();
        for (t, back) in ts.iter().zip(w.inverse_all(&taus)) {
            assert!((back - t).abs() < 1e-5, "t {t}");
        }
    }

    /// The dominant wrist jumps 60 cm in 40 ms in the middle of a 1 s timeline: the clip must
    /// slow that stretch so that no 25 fps step exceeds 15 cm, keep the rest of its timing,
    /// and move the sign spans with it.
    #[test]
    fn a_wrist_faster_than_the_limit_is_slowed_and_the_rest_keeps_its_timing() {
        let rig = Rig::from_parts(crate::testing::tiny_skeleton(), &Settings::default()).unwrap();
        let w0 = rig.wait[0].clone();
        let mut w1 = w0.clone();
        w1.wrist += Vec3::new(0.0, 0.6, 0.0);
        let stroke = |t0: f32, t1: f32, from: &HandPose, to: &HandPose| {
            motion::Item::Stroke(motion::Stroke::new(
                t0,
                t1,
                from.clone(),
                to.clone(),
                motion::Path::Line,
                Profile::Linear,
            ))
        };
        let tl = Timeline {
            hands: [
                vec![
                    stroke(0.0, 0.48, &w0, &w0),
                    stroke(0.48, 0.52, &w0, &w1),
                    stroke(0.52, 1.0, &w1, &w1),
                ],
                Vec::new(),
            ],
            spans: vec![
                signcast_clip::SignSpan {
                    gloss: "a".into(),
                    start: 0.0,
                    end: 0.48,
                },
                signcast_clip::SignSpan {
                    gloss: "b".into(),
                    start: 0.48,
                    end: 1.0,
                },
            ],
            duration: 1.0,
        };
        let clip = build_clip(&rig, &tl, 25.0);
        // 60 cm at <= 3.4 m/s takes >= 0.176 s instead of 0.04 s.
        assert!(clip.duration > 1.13, "duration {}", clip.duration);
        assert!(
            clip.duration < 1.3,
            "only the fast stretch is slowed: {}",
            clip.duration
        );
        assert!((clip.signs[0].end - 0.48).abs() < 0.045, "{:?}", clip.signs);
        assert!((clip.signs[1].end - clip.duration).abs() < 1e-5);
        let sk = &rig.sk;
        let wrist = sk.arms[0].wrist;
        let mut last: Option<Vec3> = None;
        let mut pose = signcast_clip::Pose::default();
        let mut frames = clip.frames(25.0);
        let mut moved = 0.0_f32;
        while frames.next_into(&mut pose).is_some() {
            let p = sk.world(&pose.rotations).pos[wrist];
            if let Some(l) = last {
                let step = (p - l).length();
                assert!(step <= 0.15, "wrist step {step} m");
                moved += step;
            }
            last = Some(p);
        }
        assert!(moved > 0.2, "the wrist still makes the move: {moved} m");
    }
}
