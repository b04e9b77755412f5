//! Motions: each SiGML motion of one hand becomes timed strokes — a move from one hand pose to
//! another along a path (straight, arc, zigzag or wavy, circle) with an oscillation of the
//! wrist or the fingers on top — combined in sequence, in parallel (their changes add up),
//! per hand (split) and repeated.

use std::cell::RefCell;
use std::f32::consts::{PI, TAU};

use glam::{Mat4, Quat, Vec3, Vec3A, Vec4};
use signcast_sigml::document::{
    BodyLocation, CircularMotion, DirectedMotion, Direction8, EllipseDirection, HandConfig,
    HandLocation, Location, Manner, Motion, MotionKind, Repetition, Side, SimpleLocation, Size,
    WristMotionKind, ZigzagStyle,
};

use crate::fingers::FingerShaper;
use crate::location::{self, HandPoint, Space, Target};
use crate::orientation;
use crate::posture::{self, HandPose};
use crate::skeleton::{Hand, Skeleton, World};
use crate::timing::{Profile, Timing};

/// The shape of a stroke on top of the straight blend from start to end pose.
#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    Line,
    /// A bow: the mid point is pushed out by `bulge`.
    Arc {
        bulge: Vec3,
    },
    /// Side-to-side `amp` for `cycles` waves (wavy: smooth, zigzag: sharp), the amplitude
    /// scaled by `1 + grow·(2s − 1)` along the stroke (a size change; 0: constant).
    Zigzag {
        amp: Vec3,
        cycles: f32,
        wavy: bool,
        grow: f32,
    },
    /// Round `centre` about `axis` by `angle` radians.
    Circle {
        centre: Vec3,
        axis: Vec3,
        angle: f32,
    },
    /// A circle made elliptical, growing or shrinking, or bent to touch a place in passing
    /// (a plain circle stays [`Path::Circle`]).
    Ellipse(Orbit),
    /// The hand rocks about an axis of its own frame.
    Wrist {
        axis_local: Vec3,
        amp1: f32,
        amp2: f32,
        cycles: f32,
    },
    /// The base joints of some fingers bend to and fro, one after another.
    Fingers {
        joints: Vec<(usize, Vec3)>,
        amp1: f32,
        amp2: f32,
        cycles: f32,
    },
}

/// The geometry of [`Path::Ellipse`]: round `centre` about `axis` by `angle` radians, the
/// offset from the centre squashed by `squash` along `short` (the ellipse's short axis, in the
/// circle's plane), scaled from 1 to `grow` over the stroke (a spiral), pushed by `bump`,
/// fully at progress `bump_at` and fading to nothing at both ends (brushing contact), and
/// swinging by `wave` for `waves` waves (a zigzag or wavy circle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub centre: Vec3,
    pub axis: Vec3,
    pub angle: f32,
    pub short: Vec3,
    pub squash: f32,
    pub grow: f32,
    pub bump: Vec3,
    pub bump_at: f32,
    pub wave: Vec3,
    pub waves: f32,
    pub wavy: bool,
}

impl Orbit {
    /// The wrist at progress `s` of a stroke from `from` that drifts by `drift` overall.
    fn at(&self, from: Vec3, drift: Vec3, s: f32) -> Vec3 {
        let squash = |v: Vec3, k: f32| v + self.short * (self.short.dot(v) * (k - 1.0));
        // The offset on the round circle whose squashed image is the start.
        let r0 = squash(from - self.centre, 1.0 / self.squash.max(1e-3));
        let q = Quat::from_axis_angle(self.axis, self.angle * s);
        let scale = 1.0 + (self.grow - 1.0) * s;
        let bell = if s <= self.bump_at {
            smoothstep(s / self.bump_at.max(1e-3))
        } else {
            smoothstep((1.0 - s) / (1.0 - self.bump_at).max(1e-3))
        };
        self.centre
            + squash(q * r0, self.squash) * scale
            + drift * s
            + self.bump * bell
            + self.wave * wave(s * self.waves, self.wavy)
    }
}

/// One wave of a zigzag (sharp) or wavy (smooth) line at `phase` (in cycles), through zero
/// at whole cycles.
fn wave(phase: f32, wavy: bool) -> f32 {
    if wavy {
        (TAU * phase).sin()
    } else {
        // Triangle wave through zero at the ends.
        let f = (phase + 0.25).fract();
        if f < 0.5 {
            4.0 * f - 1.0
        } else {
            3.0 - 4.0 * f
        }
    }
}

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// One move of a hand between two times.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    pub t0: f32,
    pub t1: f32,
    from: HandPose,
    /// The end's wrist and rotation; its fingers are `from`'s unless they change (kept by
    /// [`FingerChange::Blend`]): a stroke keeping its handshape holds one copy of them.
    to_wrist: Vec3,
    to_rot: Quat,
    pub path: Path,
    pub profile: Profile,
    /// Whether a change of handshape leads the wrist ([`Profile::fingers`]) although this
    /// stroke keeps the wrist where it is: another part of its parallel group moves it.
    lead: bool,
    /// What the fingers do, known once rather than compared joint by joint at every key.
    fingers: FingerChange,
    /// How the hand turns when it turns as Animgen's does ([`Item::turn_from`]); without it
    /// the hand turns the short way.
    turn_ref: Option<TurnRef>,
    /// The hand's rotation throughout where both ends have the same ([`Stroke::still_rot`]):
    /// normalised once, not at every key.
    still_rot: Option<Quat>,
}

/// A stroke's neutral orientation and tie lean ([`seen_negated`]), and which of its ends are seen
/// negated from there: known when the reference or an end is set, not worked out at every key.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TurnRef {
    neutral: Quat,
    lean: Vec3,
    flip_from: bool,
    flip_to: bool,
}

impl TurnRef {
    fn new(neutral: Quat, lean: Vec3, from: Quat, to: Quat) -> Self {
        Self {
            neutral,
            lean,
            flip_from: seen_negated(from, neutral, lean),
            flip_to: seen_negated(to, neutral, lean),
        }
    }
}

/// How a stroke's fingers go from `from` to `to`.
#[derive(Debug, Clone, PartialEq)]
enum FingerChange {
    /// The same rotations at both ends (most strokes keep their handshape): copied.
    Keep,
    /// A change of handshape to `to`: each joint's `to − from` on the short arc, so that the
    /// blend at every key is `from + s·delta`, normalised (what
    /// [`Quat::interpolate`](signcast_clip::Interpolate) computes, without the arc test and the
    /// difference each time), four joints at a time (as many as both ends have).
    Blend {
        to: Vec<Quat>,
        lanes: Vec<BlendLanes>,
    },
}

/// Four joints of a [`FingerChange::Blend`], one in each lane of the components' vectors
/// ([`transposed`]): a blend's normalisation then takes one square root and four divisions
/// for the four, not one of each per joint (measured: the blend per joint was over half of
/// what evaluating a stroke cost). Past the last joint the lanes hold the identity, unmoved.
#[derive(Debug, Clone, PartialEq)]
struct BlendLanes {
    from: [Vec4; 4],
    delta: [Vec4; 4],
}

impl BlendLanes {
    /// Four joints from `a` to `b` (laid out by [`lanes`]), each `b` taken on the short arc
    /// from its `a`: negated where their dot product is negative, summed as glam's `Quat::dot`
    /// sums it, `(x·x' + z·z') + (y·y' + w·w')` (so the same joints negated as joint by joint,
    /// without a dot product's shuffles for each).
    fn between(a: [Vec4; 4], b: [Vec4; 4]) -> Self {
        let dot = (a[0] * b[0] + a[2] * b[2]) + (a[1] * b[1] + a[3] * b[3]);
        let negated = dot.cmplt(Vec4::ZERO);
        let b = b.map(|c| Vec4::select(negated, -c, c));
        Self {
            from: a,
            delta: [0, 1, 2, 3].map(|c| b[c] - a[c]),
        }
    }

    /// The four joints at progress `s`: `from + s·delta` normalised, each joint's components
    /// in a vector. The operations of glam's `Quat` blend and `normalize` in their order, so
    /// the same bits (its dot product sums `(x² + z²) + (y² + w²)`).
    fn at(&self, s: Vec4) -> [Vec4; 4] {
        transposed(self.lanes_at(s))
    }

    /// [`BlendLanes::at`] as it is before it is written out joint by joint: their x's, y's,
    /// z's and w's each a vector ([`lanes`] of the joints `at` gives, bit for bit).
    fn lanes_at(&self, s: Vec4) -> [Vec4; 4] {
        let [x, y, z, w] = [0, 1, 2, 3].map(|c| self.from[c] + self.delta[c] * s);
        let len = ((x * x + z * z) + (y * y + w * w)).sqrt();
        [x / len, y / len, z / len, w / len]
    }
}

impl FingerChange {
    fn between(from: &[Quat], to: Vec<Quat>) -> Self {
        if from == to {
            return FingerChange::Keep;
        }
        let joints = from.len().min(to.len());
        let whole = joints - joints % 4;
        // The last four padded with the identity at both ends (unmoved).
        let padded = |q: &[Quat]| {
            let mut four = [Quat::IDENTITY; 4];
            four[..joints - whole].copy_from_slice(&q[whole..joints]);
            four
        };
        let last = (whole < joints).then(|| (padded(from), padded(&to)));
        let lanes = from[..whole]
            .chunks_exact(4)
            .zip(to[..whole].chunks_exact(4))
            .map(|(a, b)| (lanes(a), lanes(b)))
            .chain(last.map(|(a, b)| (lanes(&a), lanes(&b))))
            .map(|(a, b)| BlendLanes::between(a, b))
            .collect();
        FingerChange::Blend { to, lanes }
    }
}

/// A piece of a hand's timeline.
#[derive(Debug, Clone, PartialEq)]
// A tag of its own: otherwise the variant is told by a niche in a stroke's fields, decoded by
// every `start`, `end` and match (keying reads them at every key; measured 21 M instructions).
#[repr(u8)]
pub enum Item {
    Stroke(Stroke),
    /// Parallel parts from a common start pose; their changes add up. Made by [`Item::par`].
    Par {
        t0: f32,
        t1: f32,
        start: HandPose,
        parts: Vec<Vec<Item>>,
        /// For each part, whether it always leaves the fingers as `start` has them (known
        /// once, not compared joint by joint at every key).
        keeps_fingers: Vec<bool>,
        /// `start`'s whole fours of finger joints as [`add_change`] takes them (laid out once,
        /// not at every key).
        start_lanes: Vec<[Vec4; 4]>,
    },
    /// Contiguous items played over `t0..t1`, backwards or not (the other hand of an
    /// out-of-phase sign, sigml.md §3.1 `outofphase`).
    Replayed {
        t0: f32,
        t1: f32,
        items: Vec<Item>,
        backwards: bool,
    },
}

impl Item {
    /// Parallel `parts` from `start` over `t0..t1`.
    pub fn par(t0: f32, t1: f32, start: HandPose, mut parts: Vec<Vec<Item>>) -> Item {
        // A handshape changing beside a movement is on the way too (measured on `check` and
        // `get`: the fingers change beside a straight movement as in a transition).
        if parts.iter().flatten().any(Item::travels) {
            for item in parts.iter_mut().flatten() {
                item.lead_fingers();
            }
        }
        let keeps_fingers = parts
            .iter()
            .map(|part| keeps_fingers(part, &start.fingers))
            .collect();
        let start_lanes = start.fingers.chunks_exact(4).map(lanes).collect();
        Item::Par {
            t0,
            t1,
            start,
            parts,
            keeps_fingers,
            start_lanes,
        }
    }

    /// Calls `f` on every stroke of the item, those inside parallel groups and replays too.
    fn for_each_stroke_mut(&mut self, f: &mut impl FnMut(&mut Stroke)) {
        match self {
            Item::Stroke(s) => f(s),
            Item::Par { parts, .. } => parts
                .iter_mut()
                .flatten()
                .for_each(|i| i.for_each_stroke_mut(f)),
            Item::Replayed { items, .. } => items.iter_mut().for_each(|i| i.for_each_stroke_mut(f)),
        }
    }

    /// Makes every stroke of the item change its handshape ahead of the wrist.
    fn lead_fingers(&mut self) {
        self.for_each_stroke_mut(&mut |s| s.lead = true);
    }

    /// Makes every stroke of the item turn the hand as Animgen does, seen from `neutral` (the
    /// hand's orientation with the fingers out and the thumb up): each end orientation is the
    /// rotation from `neutral` of at most half a turn, and the hand turns from one to the other
    /// without choosing the short way; `lean` settles the ties ([`seen_negated`]). Measured on the
    /// corpus's approaches from rest: of the 241 that turn the hand by 100° or more, this gives
    /// the way of every one (`deaf`'s 172° and `hill`'s 154° the long way); and within signs
    /// (`any`, `us`, `almirah`, `cobbler` turn the long way).
    pub fn turn_from(&mut self, neutral: Quat, lean: Vec3) {
        self.for_each_stroke_mut(&mut |s| {
            s.turn_ref = Some(TurnRef::new(neutral, lean, s.from.rot, s.to_rot));
        });
    }

    /// Whether some stroke of the item takes the wrist somewhere else.
    fn travels(&self) -> bool {
        match self {
            Item::Stroke(s) => s.travels(),
            Item::Par { parts, .. } => parts.iter().flatten().any(Item::travels),
            Item::Replayed { items, .. } => items.iter().any(Item::travels),
        }
    }

    pub fn start(&self) -> f32 {
        match self {
            Item::Stroke(s) => s.t0,
            Item::Par { t0, .. } | Item::Replayed { t0, .. } => *t0,
        }
    }

    pub fn end(&self) -> f32 {
        match self {
            Item::Stroke(s) => s.t1,
            Item::Par { t1, .. } | Item::Replayed { t1, .. } => *t1,
        }
    }

    pub fn eval(&self, t: f32) -> HandPose {
        let mut out = empty_pose();
        self.eval_into(t, &mut out);
        out
    }

    /// [`Item::eval`] into `out`, reusing its finger buffer (keying evaluates every key).
    pub fn eval_into(&self, t: f32, out: &mut HandPose) {
        self.eval_in(t, out, &mut Vec::new(), true);
    }

    /// Whether the item leaves the fingers as they are at its start throughout: a stroke that
    /// keeps its handshape without finger play, parallel parts that all do.
    fn fixed_fingers(&self) -> bool {
        match self {
            Item::Stroke(s) => s.keeps_fingers(),
            Item::Par { keeps_fingers, .. } => keeps_fingers.iter().all(|&k| k),
            Item::Replayed { .. } => false,
        }
    }

    /// Whether the item's pose is the same throughout: a stroke that stays where it starts.
    fn held(&self) -> bool {
        match self {
            Item::Stroke(s) => {
                s.fingers == FingerChange::Keep
                    && s.path == Path::Line
                    && s.from.wrist == s.to_wrist
                    && s.from.rot == s.to_rot
            }
            Item::Par { .. } | Item::Replayed { .. } => false,
        }
    }

    /// `pool` holds spare poses for parallel parts, so that nested items allocate nothing
    /// once it is warm. Without `fingers`, `out.fingers` is left as it is (the caller knows
    /// they have not changed, or does not need them).
    #[inline]
    fn eval_in(&self, t: f32, out: &mut HandPose, pool: &mut Vec<HandPose>, fingers: bool) {
        match self {
            Item::Stroke(s) => s.eval_in(t, out, fingers),
            _ => self.eval_combined(t, out, pool, fingers),
        }
    }

    /// [`Item::eval_in`] of a parallel group or a replay, apart from a stroke's so that a
    /// stroke (most keys) is not evaluated through this larger function's entry and exit.
    fn eval_combined(&self, t: f32, out: &mut HandPose, pool: &mut Vec<HandPose>, fingers: bool) {
        match self {
            Item::Stroke(s) => s.eval_in(t, out, fingers),
            Item::Replayed {
                t0,
                t1,
                items,
                backwards,
            } => match (items.first(), items.last()) {
                (Some(first), Some(last)) => {
                    // The items' own span, played over [t0, t1].
                    let (a, b) = (first.start(), last.end());
                    let u = if *t1 > *t0 + 1e-6 {
                        ((t - *t0) / (*t1 - *t0)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    // `items` is not empty, so no pose before it is needed.
                    let u = if *backwards { 1.0 - u } else { u };
                    eval_items_in(items, a + u * (b - a), None, out, pool, fingers);
                }
                _ => {
                    out.wrist = Vec3::ZERO;
                    out.rot = Quat::IDENTITY;
                    if fingers {
                        out.fingers.clear();
                    }
                }
            },
            Item::Par {
                start,
                parts,
                keeps_fingers,
                start_lanes,
                ..
            } => {
                // The fingers are the start's once no part changes them; the first that does
                // writes them whole (not copied first to be overwritten).
                copy_pose(out, start, false);
                let inv = start.rot.inverse();
                let mut p = pool.pop().unwrap_or_else(empty_pose);
                let mut fresh = true;
                let joints = start.fingers.len();
                for (part, &keeps) in parts.iter().zip(keeps_fingers) {
                    // A part that leaves the handshape as it started changes no finger: its
                    // fingers are not even evaluated.
                    let changes_fingers = fingers && !keeps;
                    // A stroke blending the handshape alone gives its fingers in lanes as the
                    // blend makes them, not written out joint by joint to be gathered again.
                    let blend = match changes_fingers.then(|| active(part, t)).flatten() {
                        Some((_, Item::Stroke(s), at)) => {
                            s.blend_at(at, joints).map(|b| (s, at, b))
                        }
                        _ => None,
                    };
                    match blend {
                        Some((s, at, _)) => s.eval_in(at, &mut p, false),
                        None => eval_items_in(part, t, Some(start), &mut p, pool, changes_fingers),
                    }
                    out.wrist += p.wrist - start.wrist;
                    out.rot = (p.rot * inv) * out.rot;
                    let changed = match blend {
                        // The same test as the joints' below, four joints at a time.
                        Some((_, _, (lanes, s))) => {
                            let same = lanes
                                .iter()
                                .zip(start_lanes)
                                .all(|(l, f)| l.lanes_at(s) == *f);
                            if !same {
                                let fours = lanes.iter().map(|l| l.lanes_at(s));
                                add_fours(
                                    &mut out.fingers,
                                    joints,
                                    fours,
                                    &[],
                                    &start.fingers,
                                    start_lanes,
                                    fresh,
                                );
                            }
                            !same
                        }
                        None if changes_fingers && p.fingers != start.fingers => {
                            add_change(
                                &mut out.fingers,
                                &p.fingers,
                                &start.fingers,
                                start_lanes,
                                fresh,
                            );
                            true
                        }
                        None => false,
                    };
                    fresh &= !changed;
                }
                pool.push(p);
                if fingers && fresh {
                    out.fingers.clear();
                    out.fingers.extend_from_slice(&start.fingers);
                }
                out.rot = out.rot.normalize();
            }
        }
    }
}

/// `f = (p · s⁻¹) · f` for each joint's `f` in `out`, `p` in `part`, `s` in `start`'s fingers: a
/// parallel part's change of the fingers added on. Four joints at a time, one in each lane of
/// the components' vectors: the operations of glam's two products in their order, so the same
/// bits, without the shuffles each product makes of its quaternions (measured: a third of the
/// instructions, the products having been most of what evaluating a parallel group costs).
/// `start_lanes` are `start`'s fours so laid out ([`lanes`]).
///
/// `fresh`: no part has added a change yet, so that `out` is to be `start` with this change and
/// is not read: the lanes of `f` are those of `start`, and `start` need not be copied into it
/// first.
fn add_change(
    out: &mut Vec<Quat>,
    part: &[Quat],
    start: &[Quat],
    start_lanes: &[[Vec4; 4]],
    fresh: bool,
) {
    let fours = part.chunks_exact(4).map(lanes);
    add_fours(out, part.len(), fours, part, start, start_lanes, fresh);
}

/// [`add_change`] of a part of `part_len` joints given as their fours' lanes (`part_fours`)
/// and, past its whole fours, joint by joint (`part`, its joints from the first; a part
/// given in whole fours alone leaves it empty).
fn add_fours(
    out: &mut Vec<Quat>,
    part_len: usize,
    part_fours: impl Iterator<Item = [Vec4; 4]>,
    part: &[Quat],
    start: &[Quat],
    start_lanes: &[[Vec4; 4]],
    fresh: bool,
) {
    if fresh {
        // Mostly the length the last key left.
        out.resize(start.len(), Quat::IDENTITY);
        let reached = part_len.min(start.len());
        out[reached..].copy_from_slice(&start[reached..]);
    }
    let n = out.len().min(part_len).min(start.len());
    let whole = n - n % 4;
    let (out, rest) = out[..n].split_at_mut(whole);
    let fours = out.chunks_exact_mut(4).zip(part_fours).zip(start_lanes);
    let add = |f: &mut [Quat], p: [Vec4; 4], s: [Vec4; 4], now: [Vec4; 4]| {
        let change = lane_product_conjugate(p, s);
        for (q, c) in f.iter_mut().zip(transposed(lane_product(change, now))) {
            *q = Quat::from_vec4(c);
        }
    };
    // A loop for each case: a single one tested `fresh` at every four and kept registers for
    // both cases' lanes.
    if fresh {
        for ((f, p), &s) in fours {
            add(f, p, s, s);
        }
    } else {
        for ((f, p), &s) in fours {
            let now = lanes(f);
            add(f, p, s, now);
        }
    }
    let part_rest = part.get(whole..).unwrap_or_default();
    for ((f, p), s) in rest.iter_mut().zip(part_rest).zip(&start[whole..]) {
        let now = if fresh { *s } else { *f };
        *f = (*p * s.inverse()) * now;
    }
}

/// Four joints' rotations (the first four of `q`), one in each lane of the components' vectors.
fn lanes(q: &[Quat]) -> [Vec4; 4] {
    transposed([0, 1, 2, 3].map(|k| Vec4::from(q[k])))
}

/// The four vectors' components as four vectors, the x's, the y's, the z's and the w's (and
/// back again).
fn transposed(v: [Vec4; 4]) -> [Vec4; 4] {
    let m = Mat4::from_cols(v[0], v[1], v[2], v[3]).transpose();
    [m.x_axis, m.y_axis, m.z_axis, m.w_axis]
}

/// The quaternion products `l · r` of four pairs, their x, y, z and w components each a
/// vector: glam's SSE2 `Quat * Quat` lane for lane (its sums of the same products in the
/// same order; its multiplications by −1 are negations).
fn lane_product(l: [Vec4; 4], r: [Vec4; 4]) -> [Vec4; 4] {
    let ([lx, ly, lz, lw], [rx, ry, rz, rw]) = (l, r);
    [
        (lx * rw + lw * rx) + (ly * rz - lz * ry),
        (lw * ry - lx * rz) + (lz * rx + ly * rw),
        (lx * ry + lw * rz) + (lz * rw - ly * rx),
        (lw * rw - lx * rx) + (-(lz * rz) - ly * ry),
    ]
}

/// [`lane_product`] of `l` and the conjugates of `r` (the inverses of unit quaternions): its
/// sums with the negations of `r`'s x, y and z folded into them (`a·(−b) = −(a·b)` and
/// `a + (−b) = a − b` exactly), so the same bits without negating `r` (four registers fewer
/// held in the loop of [`add_change`]).
fn lane_product_conjugate(l: [Vec4; 4], r: [Vec4; 4]) -> [Vec4; 4] {
    let ([lx, ly, lz, lw], [rx, ry, rz, rw]) = (l, r);
    [
        (lx * rw - lw * rx) + (lz * ry - ly * rz),
        (lx * rz - lw * ry) + (ly * rw - lz * rx),
        (lz * rw + ly * rx) - (lx * ry + lw * rz),
        (lw * rw + lx * rx) + (lz * rz + ly * ry),
    ]
}

/// For each joint, `(f · e⁻¹) · s` normalised: the change from `e` to `f` applied to `s` (a
/// target's fix of the fingers). Four joints at a time in lanes, as [`add_change`] and
/// [`BlendLanes::at`] do glam's products and `normalize` in their order, so the same bits.
fn fix_fingers(f: &[Quat], e: &[Quat], s: &[Quat]) -> Vec<Quat> {
    let n = f.len().min(e.len()).min(s.len());
    let whole = n - n % 4;
    // Written over a copy of `f` (no room to check and no length to keep at each four).
    let mut out = f[..n].to_vec();
    let (four, rest) = out.split_at_mut(whole);
    for ((o, e), s) in four
        .chunks_exact_mut(4)
        .zip(e.chunks_exact(4))
        .zip(s.chunks_exact(4))
    {
        let [x, y, z, w] = lane_product(lane_product_conjugate(lanes(o), lanes(e)), lanes(s));
        let len = ((x * x + z * z) + (y * y + w * w)).sqrt();
        for (q, c) in o
            .iter_mut()
            .zip(transposed([x / len, y / len, z / len, w / len]))
        {
            *q = Quat::from_vec4(c);
        }
    }
    for ((o, e), s) in rest.iter_mut().zip(&e[whole..n]).zip(&s[whole..n]) {
        *o = (*o * e.inverse() * *s).normalize();
    }
    out
}

/// The handshape of `shaping` and the wrist and orientation of `moving`, joined in parallel
/// from `start`; `None` when either holds anything but straight strokes.
fn shaped_apart(shaping: &[Item], moving: &[Item], start: &HandPose) -> Option<Item> {
    let part = |items: &[Item], fingers: bool| {
        items
            .iter()
            .map(|it| keep_part(it, start, fingers))
            .collect::<Option<Vec<_>>>()
    };
    let t0 = shaping.first()?.start().min(moving.first()?.start());
    let t1 = shaping.last()?.end().max(moving.last()?.end());
    let parts = vec![part(shaping, true)?, part(moving, false)?];
    Some(Item::par(t0, t1, start.clone(), parts))
}

/// `item` with only its fingers (`fingers`) or only its wrist and orientation changing, the
/// rest held as `start` has it; `None` for anything but straight strokes.
fn keep_part(item: &Item, start: &HandPose, fingers: bool) -> Option<Item> {
    let hold = |p: &mut HandPose| {
        if fingers {
            p.wrist = start.wrist;
            p.rot = start.rot;
        } else {
            p.fingers.clone_from(&start.fingers);
        }
    };
    match item {
        Item::Stroke(s) if s.path == Path::Line => {
            let (mut from, mut to) = (s.from.clone(), s.to_pose());
            hold(&mut from);
            hold(&mut to);
            Some(Item::Stroke(Stroke {
                lead: s.lead,
                ..Stroke::new(s.t0, s.t1, from, to, Path::Line, s.profile)
            }))
        }
        Item::Par {
            t0,
            t1,
            start: own,
            parts,
            ..
        } => {
            let parts = parts
                .iter()
                .map(|part| {
                    part.iter()
                        .map(|it| keep_part(it, start, fingers))
                        .collect()
                })
                .collect::<Option<Vec<_>>>()?;
            let mut own = own.clone();
            hold(&mut own);
            Some(Item::par(*t0, *t1, own, parts))
        }
        _ => None,
    }
}

/// Whether evaluating `items` gives the fingers `fingers` at every time: plain strokes that
/// keep the handshape they start in, which is `fingers` (anything else may change them).
fn keeps_fingers(items: &[Item], fingers: &[Quat]) -> bool {
    items.iter().all(|it| match it {
        Item::Stroke(s) => s.keeps_fingers() && s.from.fingers == fingers,
        Item::Par { .. } | Item::Replayed { .. } => false,
    })
}

fn empty_pose() -> HandPose {
    HandPose {
        wrist: Vec3::ZERO,
        rot: Quat::IDENTITY,
        fingers: Vec::new(),
    }
}

/// `*out = src.clone()` keeping `out`'s finger buffer (and its fingers without `fingers`).
fn copy_pose(out: &mut HandPose, src: &HandPose, fingers: bool) {
    out.wrist = src.wrist;
    out.rot = src.rot;
    if fingers {
        out.fingers.clear();
        out.fingers.extend_from_slice(&src.fingers);
    }
}

/// The pose of a list of contiguous items at `t` (`before` until the first item starts).
pub fn eval_items(items: &[Item], t: f32, before: &HandPose) -> HandPose {
    let mut out = empty_pose();
    eval_items_in(items, t, Some(before), &mut out, &mut Vec::new(), true);
    out
}

/// What changed in a hand's pose since the last key ([`eval_items_keyed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum KeyChange {
    /// Nothing: the pose is the last key's.
    None,
    /// Wrist and hand rotation were evaluated again; the fingers are the last key's.
    Hand,
    /// The whole pose was evaluated again.
    HandAndFingers,
}

/// What [`eval_items_keyed`] remembers between the keys of one timeline.
#[derive(Debug, Clone, Copy, Default)]
pub struct KeyCursor {
    /// The item in force at the last key and the time it was evaluated at (for no items at
    /// all, index 0 at 0).
    last: Option<(usize, f32)>,
    /// What that item's keys need of the timeline, read once rather than at every key.
    known: Option<InForce>,
}

/// The times that tell whether an item is still in force ([`active_near`]'s tests on it),
/// and whether it holds still or keeps its fingers.
#[derive(Debug, Clone, Copy)]
struct InForce {
    first_start: f32,
    start: f32,
    next_start: Option<f32>,
    end: f32,
    held: bool,
    fixed_fingers: bool,
}

impl InForce {
    /// What is known of `it`, item `i` of `items`.
    fn of(items: &[Item], i: usize, it: &Item) -> Self {
        Self {
            first_start: items.first().unwrap_or(it).start(),
            start: it.start(),
            next_start: items.get(i + 1).map(Item::start),
            end: it.end(),
            held: it.held(),
            fixed_fingers: it.fixed_fingers(),
        }
    }

    /// Whether [`active_near`] with this item as the hint gives it at `t`.
    fn in_force(&self, t: f32) -> bool {
        let before_first = t <= self.first_start;
        let started = |start: f32| start <= t;
        !before_first && started(self.start) && self.next_start.is_none_or(|n| !started(n))
    }
}

/// [`eval_items`] into `out` one key after another (its finger buffer reused, `pool` as
/// spare poses for parallel parts, kept between calls), `cursor` kept between the keys of
/// one timeline. What cannot have changed since the last key is not evaluated again: nothing
/// while the same item is evaluated at the same time (before the first item, after the last,
/// no items) or holds still, the fingers while the item in force leaves them as they were.
/// `out` is left holding the last key's values there, which are the values at `t`.
pub fn eval_items_keyed(
    items: &[Item],
    t: f32,
    before: &HandPose,
    out: &mut HandPose,
    pool: &mut Vec<HandPose>,
    cursor: &mut KeyCursor,
) -> KeyChange {
    let last = cursor.last;
    // The last key's item while it is still in force, found without reading the items.
    let still = last
        .zip(cursor.known)
        .filter(|(_, k)| k.in_force(t))
        .and_then(|((i, _), k)| Some((i, items.get(i)?, no_later(t, k.end), k)));
    let (i, it, at, known) = match still {
        Some(found) => found,
        None => {
            let Some((i, it, at)) = active_near(items, t, last.map(|l| l.0)) else {
                if last.is_some() {
                    return KeyChange::None;
                }
                copy_pose(out, before, true);
                cursor.last = Some((0, 0.0));
                return KeyChange::HandAndFingers;
            };
            let known = InForce::of(items, i, it);
            cursor.known = Some(known);
            (i, it, at, known)
        }
    };
    cursor.last = Some((i, at));
    match last {
        Some(l) if l == (i, at) || (l.0 == i && known.held) => KeyChange::None,
        Some((l, _)) if l == i && known.fixed_fingers => {
            it.eval_in(at, out, pool, false);
            KeyChange::Hand
        }
        _ => {
            it.eval_in(at, out, pool, true);
            KeyChange::HandAndFingers
        }
    }
}

/// The item of `items` in force at `t`, its index and the time it is evaluated at (its
/// start before it begins, its end after it ends).
fn active(items: &[Item], t: f32) -> Option<(usize, &Item, f32)> {
    active_near(items, t, None)
}

/// [`active`], trying first the item at `hint` and the one after it (keys go forward in
/// time, so the item in force is mostly the last key's or the next).
fn active_near(items: &[Item], t: f32, hint: Option<usize>) -> Option<(usize, &Item, f32)> {
    let first = items.first()?;
    if t <= first.start() {
        return Some((0, first, first.start()));
    }
    // Item `i` is in force when it has started and the next one has not (the index the
    // search gives: the starts are in order).
    let started = |it: &Item| it.start() <= t;
    let in_force = |i: usize| started(&items[i]) && items.get(i + 1).is_none_or(|n| !started(n));
    let i = match hint {
        Some(h) if h < items.len() && in_force(h) => h,
        Some(h) if h + 1 < items.len() && in_force(h + 1) => h + 1,
        _ => items.partition_point(started).saturating_sub(1),
    };
    let it = items.get(i)?;
    Some((i, it, no_later(t, it.end())))
}

/// `t.min(end)` for a time `t` that is a number (as evaluation's are), without `f32::min`'s
/// test of `t` for NaN at every key: the same for every `end`, NaN included.
fn no_later(t: f32, end: f32) -> f32 {
    if end < t { end } else { t }
}

fn eval_items_in(
    items: &[Item],
    t: f32,
    before: Option<&HandPose>,
    out: &mut HandPose,
    pool: &mut Vec<HandPose>,
    fingers: bool,
) {
    match active(items, t) {
        Some((_, it, at)) => it.eval_in(at, out, pool, fingers),
        None => match before {
            Some(b) => copy_pose(out, b, fingers),
            None => *out = empty_pose(),
        },
    }
}

/// The pose at the end of a list of items.
pub fn end_pose(items: &[Item], before: &HandPose) -> HandPose {
    items
        .last()
        .map_or_else(|| before.clone(), |it| it.eval(it.end()))
}

impl Stroke {
    pub fn new(
        t0: f32,
        t1: f32,
        from: HandPose,
        to: HandPose,
        path: Path,
        profile: Profile,
    ) -> Self {
        let still_rot = Self::still_rot(from.rot, to.rot);
        Self {
            t0,
            t1,
            to_wrist: to.wrist,
            to_rot: to.rot,
            fingers: FingerChange::between(&from.fingers, to.fingers),
            from,
            path,
            profile,
            lead: false,
            turn_ref: None,
            still_rot,
        }
    }

    /// A stroke's rotation from `from` to `to` where it does not turn. Not blended: a blend
    /// of equal values differs from them by rounding, and a hold would tremble by that much.
    fn still_rot(from: Quat, to: Quat) -> Option<Quat> {
        (from == to).then(|| from.normalize())
    }

    /// A stroke that starts and ends in `pose` (held, or moving on the spot along `path`): its
    /// fingers are kept without comparing them joint by joint (nor copied for its end).
    pub fn staying(t0: f32, t1: f32, pose: HandPose, path: Path, profile: Profile) -> Self {
        Self {
            t0,
            t1,
            still_rot: Self::still_rot(pose.rot, pose.rot),
            to_wrist: pose.wrist,
            to_rot: pose.rot,
            from: pose,
            path,
            profile,
            lead: false,
            fingers: FingerChange::Keep,
            turn_ref: None,
        }
    }

    /// Whether the stroke takes the wrist somewhere else (more than a centimetre).
    fn travels(&self) -> bool {
        (self.to_wrist - self.from.wrist).length_squared() > 1e-4
    }

    /// The pose the stroke ends in.
    fn to_pose(&self) -> HandPose {
        HandPose {
            wrist: self.to_wrist,
            rot: self.to_rot,
            fingers: match &self.fingers {
                FingerChange::Keep => self.from.fingers.clone(),
                FingerChange::Blend { to, .. } => to.clone(),
            },
        }
    }

    /// Whether the stroke leaves the fingers as it starts with them: it keeps its handshape and
    /// plays no fingers.
    fn keeps_fingers(&self) -> bool {
        self.fingers == FingerChange::Keep && !matches!(self.path, Path::Fingers { .. })
    }

    /// Makes the stroke end in `to` instead.
    pub fn set_to(&mut self, to: HandPose) {
        self.fingers = FingerChange::between(&self.from.fingers, to.fingers);
        if let Some(r) = &mut self.turn_ref {
            r.flip_to = seen_negated(to.rot, r.neutral, r.lean);
        }
        self.still_rot = Self::still_rot(self.from.rot, to.rot);
        self.to_wrist = to.wrist;
        self.to_rot = to.rot;
    }

    pub fn eval(&self, t: f32) -> HandPose {
        let mut out = empty_pose();
        self.eval_into(t, &mut out);
        out
    }

    /// [`Stroke::eval`] into `out`, reusing its finger buffer.
    pub fn eval_into(&self, t: f32, out: &mut HandPose) {
        self.eval_in(t, out, true);
    }

    /// The normalised time at `t` and the way covered by then.
    fn progress(&self, t: f32) -> (f32, f32) {
        let span = self.t1 - self.t0;
        let u = if span > 1e-6 {
            ((t - self.t0) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        (u, self.profile.at(u))
    }

    /// How far a handshape change has got at normalised time `u`, the wrist having gone `s`.
    /// Inlined, as `Profile::fingers` is into it: a call from `eval_in` saved and restored its
    /// registers around it.
    #[inline(always)]
    fn finger_progress(&self, u: f32, s: f32) -> Vec4 {
        // A handshape changing on the way leads the wrist; one changing in place keeps the
        // move's profile (measured on `temple`, `welcome`, `quote`).
        Vec4::splat(if self.lead || self.travels() {
            self.profile.fingers().at(u)
        } else {
            s
        })
    }

    /// The lanes of a stroke's handshape change over `joints` joints in whole fours, with no
    /// fingers played, and its progress at `t`: [`BlendLanes::lanes_at`] of them are the
    /// fingers `eval_in` writes, four joints at a time.
    fn blend_at(&self, t: f32, joints: usize) -> Option<(&[BlendLanes], Vec4)> {
        let FingerChange::Blend { to, lanes } = &self.fingers else {
            return None;
        };
        let whole = joints.is_multiple_of(4) && self.from.fingers.len().min(to.len()) == joints;
        if !whole || matches!(self.path, Path::Fingers { .. }) {
            return None;
        }
        let (u, s) = self.progress(t);
        Some((lanes, self.finger_progress(u, s)))
    }

    /// [`Stroke::eval_into`], leaving `out.fingers` as it is without `fingers`.
    fn eval_in(&self, t: f32, out: &mut HandPose, fingers: bool) {
        let (u, s) = self.progress(t);
        // What does not move is not blended: a blend of equal values differs from them by
        // rounding, and a hold would tremble by that much.
        let mut wrist = if self.from.wrist == self.to_wrist {
            self.from.wrist
        } else {
            self.from.wrist.lerp(self.to_wrist, s)
        };
        let mut rot = if let Some(still) = self.still_rot {
            still
        } else {
            match self.turn_ref {
                Some(r) => {
                    let seen = |q: Quat, flip: bool| if flip { -q } else { q };
                    let a = seen(self.from.rot, r.flip_from);
                    let b = seen(self.to_rot, r.flip_to);
                    blend_as_seen(a, b, s)
                }
                None => nlerp(self.from.rot, self.to_rot, s),
            }
        };
        if fingers {
            match &self.fingers {
                // A copy, not one blend per finger joint per key (the blend of equal rotations
                // differs from them by rounding only).
                FingerChange::Keep => {
                    out.fingers.clear();
                    out.fingers.extend_from_slice(&self.from.fingers);
                }
                FingerChange::Blend { to, lanes } => {
                    let s = self.finger_progress(u, s);
                    // Mostly the length the last key left: nothing to do but overwrite.
                    let joints = self.from.fingers.len().min(to.len());
                    out.fingers.resize(joints, Quat::IDENTITY);
                    // Whole fours and lanes zipped as slices (one count for both), the rest
                    // after them.
                    let (whole, rest) = out.fingers.split_at_mut(joints - joints % 4);
                    let (fours, last) = lanes.split_at(lanes.len().min(whole.len() / 4));
                    for (f, l) in whole.chunks_exact_mut(4).zip(fours) {
                        for (f, q) in f.iter_mut().zip(l.at(s)) {
                            *f = Quat::from_vec4(q);
                        }
                    }
                    if let Some(l) = last.first().filter(|_| !rest.is_empty()) {
                        for (f, q) in rest.iter_mut().zip(l.at(s)) {
                            *f = Quat::from_vec4(q);
                        }
                    }
                }
            }
        }
        let played = if fingers {
            &mut out.fingers[..]
        } else {
            &mut []
        };
        match &self.path {
            Path::Line => {}
            Path::Arc { bulge } => wrist += *bulge * (4.0 * s * (1.0 - s)),
            Path::Zigzag {
                amp,
                cycles,
                wavy,
                grow,
            } => {
                let w = wave(s * cycles, *wavy);
                // `grow` 0 leaves `w` as it is, bit for bit.
                wrist += *amp * (w * (1.0 + *grow * (2.0 * s - 1.0)));
            }
            Path::Ellipse(o) => {
                wrist = o.at(self.from.wrist, self.to_wrist - self.from.wrist, s);
            }
            Path::Circle {
                centre,
                axis,
                angle,
            } => {
                let r = self.from.wrist - *centre;
                let q = Quat::from_axis_angle(*axis, angle * s);
                wrist = *centre + q * r + (self.to_wrist - self.from.wrist) * s;
            }
            Path::Wrist {
                axis_local,
                amp1,
                amp2,
                cycles,
            } => {
                let a = oscillation(u, *amp1, *amp2, *cycles);
                rot *= Quat::from_axis_angle(*axis_local, a);
            }
            Path::Fingers {
                joints,
                amp1,
                amp2,
                cycles,
            } => {
                let n = joints.len().max(1) as f32;
                for (k, (j, axis)) in joints.iter().enumerate() {
                    // Successive fingers lag by a fraction of a cycle.
                    let lag = k as f32 / n * 0.5 / cycles.max(0.5);
                    let a = oscillation((u - lag).max(0.0), *amp1, *amp2, *cycles);
                    if let Some(f) = played.get_mut(*j) {
                        *f *= Quat::from_axis_angle(*axis, a);
                    }
                }
            }
        }
        out.wrist = wrist;
        out.rot = rot;
    }
}

fn nlerp(a: Quat, b: Quat, s: f32) -> Quat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    a.lerp(b, s).normalize()
}

/// The blend of `a` and `b` as they are, the long way when their dot product is negative
/// (`Quat::lerp` would take the short way).
fn blend_as_seen(a: Quat, b: Quat, s: f32) -> Quat {
    let q = a * (1.0 - s) + b * s;
    if q.length_squared() > 1e-6 {
        q.normalize()
    } else {
        nlerp(a, b, s)
    }
}

/// Whether `-q` rather than `q` is the rotation from `neutral` of at most half a turn (how `q`
/// is seen from `neutral`). An orientation within [`HALF_TURN_TIE`] of half a turn (every one
/// with the fingers pointing in) is taken about the axis that leans along `lean` (measured on
/// the near ties of Animgen's frames: `hungry`, `clown`, `cover`, `everyday`, `past`,
/// `cobbler`'s hands, `hill`, `english`).
fn seen_negated(q: Quat, neutral: Quat, lean: Vec3) -> bool {
    let d = q.dot(neutral);
    if d.abs() < HALF_TURN_TIE {
        (q * neutral.conjugate()).xyz().dot(lean) < 0.0
    } else {
        d < 0.0
    }
}

/// How close to half a turn from the neutral orientation (as the cosine of half the angle,
/// about 2°) an orientation is a tie between the two ways of seeing it.
const HALF_TURN_TIE: f32 = 0.02;

/// A to-and-fro angle: `amp1` one way, `amp2` (negative) the other, `cycles` times, easing in
/// and out over the first and last quarter cycle.
fn oscillation(u: f32, amp1: f32, amp2: f32, cycles: f32) -> f32 {
    let phase = TAU * cycles * u;
    let s = phase.sin();
    let env = (u * cycles * 4.0)
        .min((1.0 - u) * cycles * 4.0)
        .clamp(0.0, 1.0);
    env * if s >= 0.0 { amp1 * s } else { -amp2 * s }
}

/// How much a size change (`incrdecr` + its size) grows a motion: the factor runs from
/// `1 − k` to `1 + k` of the plain size over the motion (so the mean size is kept), `k`
/// positive for increasing, negative for decreasing; 0 without a change. Normal is 3 : 1
/// from one end to the other, small 5 : 3, big 7 : 1 (no measured values: Animgen's corpus has
/// no size changes).
fn size_change(change: Option<signcast_sigml::document::IncrDecr>, size: Option<Size>) -> f32 {
    use signcast_sigml::document::IncrDecr;
    let k = match size {
        Some(Size::Small) => 0.25,
        Some(Size::Big) => 0.75,
        None => 0.5,
    };
    match change {
        Some(IncrDecr::Increasing) => k,
        Some(IncrDecr::Decreasing) => -k,
        None => 0.0,
    }
}

/// Geometry factors of `gesturegeometry` (COMMON's values by default).
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    pub straight_small: f32,
    pub straight_big: f32,
    pub circle_small: f32,
    pub circle_medium: f32,
    pub circle_big: f32,
    pub zigzag_ratio: f32,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            straight_small: 0.4,
            straight_big: 1.6,
            circle_small: 0.2,
            circle_medium: 0.5,
            circle_big: 1.0,
            zigzag_ratio: 0.33,
        }
    }
}

/// Everything planning one hand needs (borrowed and small: a copy is cheap).
#[derive(Debug, Clone, Copy)]
pub struct Planner<'a> {
    pub sk: &'a Skeleton,
    pub rest: &'a World,
    pub space: &'a Space,
    pub timing: &'a Timing,
    pub geometry: &'a Geometry,
    pub shaper: &'a FingerShaper,
    pub hand: Hand,
    /// Mirror written directions left/right (the non-dominant hand of a mirrored sign).
    pub mirror: bool,
    /// The non-dominant hand's own split configuration is literal.
    pub literal_split: bool,
    /// The other hand's timeline, planned first (the dominant hand aims at its sites when a
    /// target is a hand constellation).
    pub partner: Option<&'a [Item]>,
    /// The hand is the passive non-dominant hand of a sign without `both_hands`: it performs
    /// only its own parts of split motions, split configurations and split locations
    /// (sigml.md §3.1) and otherwise holds still.
    pub passive: bool,
    /// Mirror movement directions out/in (`oi_symm`) and up/down (`ud_symm`).
    pub mirror_oi: bool,
    pub mirror_ud: bool,
    /// Where the sign began (the middle of its first location): a later hand constellation
    /// without a location of its own is made there.
    pub home: Option<Vec3>,
    /// Both hands articulate (`both_hands`).
    pub both: bool,
    /// Mirror the hand configuration left/right (the other hand of a two-handed sign, also
    /// when its movements are parallel).
    pub mirror_config: bool,
    /// How the hands of a two-handed sign began: what a later hand constellation with neither
    /// sites nor a location brings them back to (`None`: it leaves the hands where they are).
    pub rejoin: Option<&'a Rejoin>,
    /// The hand plans a part of a parallel group beside a movement: a posture change without
    /// a location there keeps the palm centre in place, not the wrist.
    pub beside_movement: bool,
    /// Spare poses for the parts of the parallel groups the planner evaluates
    /// ([`Planner::eval_into`]), kept while one sign is planned (`None`: each evaluation
    /// allocates its own).
    pub pool: Option<&'a RefCell<Vec<HandPose>>>,
}

/// The hands' first relation in a two-handed sign, to which a later bare hand constellation
/// returns (measured: `cricket` and `differences` come back to their first sites, `absorb`,
/// `fight` and `opendoors` meet side by side where the sign began).
#[derive(Debug, Clone, PartialEq)]
pub struct Rejoin {
    /// The sign's first constellation's sites (the first on the non-dominant hand); without
    /// them the hands meet side by side.
    pub sites: Option<(HandLocation, HandLocation)>,
    /// The dominant hand's site of a first constellation that touches with no location of
    /// its own: a later body location without a contact is touched with that site (measured
    /// on `bhagat` and `add`: the fingertips, the index midjoint end on the body's site; a
    /// constellation placed at a body location, as in `coolie` and `carry`, leaves it apart).
    pub touch_site: Option<HandLocation>,
}

/// The state of a hand while its motions are planned.
#[derive(Debug, Clone)]
pub struct State {
    pub pose: HandPose,
    pub cfg: HandConfig,
    /// Where a target last put the pair of hands together (a later bare constellation is
    /// made there); `None`: where the sign began.
    pub place: Option<Vec3>,
}

impl<'a> Planner<'a> {
    /// A planner for `hand` on these rig parts, as for a one-handed sign: nothing mirrored,
    /// no partner, no home (the fields say what a two-handed sign changes).
    pub fn new(rig: &crate::RigParts<'a>, hand: Hand) -> Self {
        Planner {
            sk: rig.sk,
            rest: rig.rest,
            space: rig.space,
            timing: rig.timing,
            geometry: rig.geometry,
            shaper: rig.shaper,
            hand,
            mirror: false,
            literal_split: false,
            partner: None,
            passive: false,
            mirror_oi: false,
            mirror_ud: false,
            home: None,
            both: false,
            mirror_config: false,
            rejoin: None,
            beside_movement: false,
            pool: None,
        }
    }
}

impl Planner<'_> {
    /// [`Item::eval_into`] with the planner's spare poses for parallel parts: a group's part
    /// pose and its fingers are allocated once for the sign, not at every group (measured: a
    /// throwaway pool was a tenth of the 2,700 instructions of a target's evaluation).
    fn eval_into(&self, item: &Item, t: f32, out: &mut HandPose) {
        match self.pool {
            Some(pool) => item.eval_in(t, out, &mut pool.borrow_mut(), true),
            None => item.eval_into(t, out),
        }
    }

    fn dir(&self, code: &str) -> Vec3 {
        let mut v = orientation::direction(code).unwrap_or(Vec3::Z);
        if self.mirror {
            v = orientation::mirror(v);
        }
        // `oi_symm` / `ud_symm` (sigml.md §3.1): the other hand's movements are mirrored in
        // the out/in (up/down) direction too (measured on `criticize`: one hand moves out
        // while the other moves in).
        if self.mirror_oi {
            v.z = -v.z;
        }
        if self.mirror_ud {
            v.y = -v.y;
        }
        v
    }

    /// Whether the written directions are mirrored an odd number of times (a circle then
    /// turns the other way round its mirrored axis).
    fn flips_odd(&self) -> bool {
        self.mirror ^ self.mirror_oi ^ self.mirror_ud
    }

    fn straight_size(&self, size: Option<Size>) -> f32 {
        self.space.move_size
            * match size {
                Some(Size::Small) => self.geometry.straight_small,
                Some(Size::Big) => self.geometry.straight_big,
                None => 1.0,
            }
    }

    /// Natural duration of a motion for this planner's hand.
    pub fn duration(&self, m: &Motion) -> f32 {
        let t = self.timing;
        let k = t.manner(&m.attrs);
        let d = match &m.kind {
            MotionKind::Directed(d) => {
                if d.zigzag.style.is_some() {
                    t.zigzag * t.std_move
                } else if d.curve.is_some() {
                    t.curve(d.curve_size) * t.move_time()
                } else {
                    t.move_time()
                }
            }
            MotionKind::Circular(c) => {
                t.circle_time(c.size)
                    * (1.0 + f32::from(c.clockplus as u8) + f32::from(c.second_clockplus as u8))
            }
            MotionKind::Wrist { motion, .. } => {
                let (_, _, cycles, per) = wrist_table(*motion);
                cycles * per * t.std_move
            }
            MotionKind::Fingerplay { .. } => 2.0 * t.std_move,
            MotionKind::ChangePosture { .. } | MotionKind::NoMotion | MotionKind::Cross(_) => {
                t.move_time()
            }
            MotionKind::Nonmanual { .. } => 0.0,
            MotionKind::Par(ms) => ms.iter().map(|m| self.duration(m)).fold(0.0, f32::max),
            MotionKind::Seq(ms) => ms.iter().map(|m| self.duration(m)).sum(),
            MotionKind::Split {
                dominant,
                nondominant,
            } => self.duration(dominant).max(self.duration(nondominant)),
            MotionKind::Repeat { motion, repetition } => {
                let d = self.duration(motion);
                let ret = if !needs_return(motion, repetition) {
                    0.0
                } else {
                    t.lax_return * d
                };
                repeat_program(repetition.repetition, repetition.second_repetition)
                    .iter()
                    .map(|s| match s {
                        Step::Motion | Step::Reverse => d,
                        Step::Return => ret,
                    })
                    .sum()
            }
            MotionKind::Target { motion, .. } => self.duration(motion),
        };
        let d = d * k;
        match m.attrs.timing.duration {
            Some(fixed) if fixed.is_finite() && fixed >= 0.0 => fixed,
            _ => d,
        }
    }

    /// Plan `m` from the state at time `*t`, appending items and advancing `*t` and the state.
    /// `m` planned from `t0` on a copy of `st`: the caller keeps what it wants of the copy's
    /// end state (the parts of a parallel motion).
    fn plan_on_copy(&self, m: &Motion, st: &State, t0: f32) -> (State, Vec<Item>) {
        self.plan_on_copy_timed(m, self.duration(m), st, t0)
    }

    /// [`Planner::plan_on_copy`] of `m` lasting `dur` (a part given its whole group's time).
    fn plan_on_copy_timed(&self, m: &Motion, dur: f32, st: &State, t0: f32) -> (State, Vec<Item>) {
        let mut sub = st.clone();
        let mut t = t0;
        let mut items = Vec::with_capacity(4);
        self.plan_timed(m, dur, &mut sub, &mut t, &mut items, &mut false);
        (sub, items)
    }

    pub fn plan(&self, m: &Motion, st: &mut State, t: &mut f32, out: &mut Vec<Item>) {
        self.plan_ending(m, st, t, out, &mut false);
    }

    /// [`Planner::plan`], keeping `ends_last` true exactly while `st.pose` is the pose of
    /// `out`'s last item at its end, bit for bit (what [`end_pose`] would evaluate again): each
    /// change of either sets it, what changes neither leaves it.
    pub(crate) fn plan_ending(
        &self,
        m: &Motion,
        st: &mut State,
        t: &mut f32,
        out: &mut Vec<Item>,
        ends_last: &mut bool,
    ) {
        self.plan_timed(m, self.duration(m), st, t, out, ends_last);
    }

    /// [`Planner::plan_ending`] of `m` lasting `dur`, its [`Planner::duration`] where the caller
    /// has it already (each performance of a repeated motion).
    fn plan_timed(
        &self,
        m: &Motion,
        dur: f32,
        st: &mut State,
        t: &mut f32,
        out: &mut Vec<Item>,
        ends_last: &mut bool,
    ) {
        let t0 = *t;
        let t1 = t0 + dur;
        if self.passive && !motions_split(std::slice::from_ref(m)) && !targets_split(m) {
            // Nothing here addresses the passive hand: it holds while the other one moves.
            *ends_last = self.push(out, st, t0, t1, None, Path::Line, Profile::Linear);
            *t = t1;
            return;
        }
        match &m.kind {
            MotionKind::Directed(d) => {
                let to = self.directed_end(d, &st.pose);
                let mut path = self.directed_path(d, &st.pose, &to);
                // Brushing contact: the path bows so that its middle touches the location in
                // passing (a curve's own bow gives way to it; a zigzag keeps its waves, and the
                // brushing is not made).
                if matches!(path, Path::Line | Path::Arc { .. })
                    && let Some(w) = self.brushing_wrist(d.brushing.as_ref(), st)
                {
                    path = Path::Arc {
                        bulge: w - (st.pose.wrist + to.wrist) * 0.5,
                    };
                }
                let profile = if d.zigzag.style.is_some() {
                    Profile::Linear
                } else if m.attrs.bouncing {
                    // Bounces off where it stops, in space (after `halt`) or on a contact.
                    Profile::Bounce
                } else if m.attrs.has_manner(Manner::Halt) {
                    // Stops abruptly: no landing at the end.
                    Profile::Halt
                } else {
                    Profile::Targetted
                };
                *ends_last = self.push(out, st, t0, t1, Some(to), path, profile);
            }
            MotionKind::Circular(c) => {
                let path = self.circle_path(c, st);
                *ends_last = self.push(out, st, t0, t1, None, path, Profile::Linear);
            }
            MotionKind::Wrist { motion, size } => {
                let (a1, a2, cycles, _) = wrist_table(*motion);
                let k = match size {
                    Some(Size::Small) => 0.5,
                    Some(Size::Big) => 1.5,
                    None => 1.0,
                };
                let axis_local = self.wrist_axis(*motion);
                let path = Path::Wrist {
                    axis_local,
                    amp1: a1 * k,
                    amp2: a2 * k,
                    cycles,
                };
                *ends_last = self.push(out, st, t0, t1, None, path, Profile::Linear);
            }
            MotionKind::Fingerplay { digits } => {
                let joints = self.fingerplay_joints(digits.as_ref().map(|d| d.as_slice()));
                let path = Path::Fingers {
                    joints,
                    amp1: 0.35,
                    amp2: -0.05,
                    cycles: 2.0,
                };
                *ends_last = self.push(out, st, t0, t1, None, path, Profile::Linear);
            }
            MotionKind::ChangePosture { .. }
            | MotionKind::NoMotion
            | MotionKind::Cross(_)
            | MotionKind::Nonmanual { .. } => {
                *ends_last = self.push(out, st, t0, t1, None, Path::Line, Profile::Targetted);
            }
            MotionKind::Seq(ms) => {
                for c in ms {
                    self.plan_ending(c, st, t, out, ends_last);
                }
            }
            MotionKind::Par(ms) => {
                // A bare constellation beside a parallel movement leaves the place to that
                // movement (measured on `carrom`: the hands move in but stay apart).
                let inner = Planner {
                    rejoin: None,
                    beside_movement: self.beside_movement
                        || ms
                            .iter()
                            .any(|c| !matches!(c.kind, MotionKind::Target { .. })),
                    ..*self
                };
                let start = st.pose.clone();
                let mut parts = Vec::new();
                // The last part that changes the configuration gives it (moved, not copied).
                let mut cfg = None;
                // Beside a target at a body location, a straight movement adds nothing to
                // where the hand ends: the hand goes to the location, taking as long as the
                // whole group (measured on `form` and `benefit`, whose `d` and `il` beside
                // their targets are not added, and `form`'s slow `d` sets the pace).
                let placed = ms.iter().any(|c| self.places(c));
                let straight = |c: &Motion| matches!(c.kind, MotionKind::Directed(_));
                let beside_straight = ms.iter().any(straight);
                let beside_circle = ms.iter().any(|c| matches!(c.kind, MotionKind::Circular(_)));
                // Of parts that each take the hand to a location, the last one places it; the
                // ones before only change the posture (measured on `clinic`: the hands go down
                // to the stomach, not also up to the shoulders).
                let located = |c: &Motion| {
                    matches!(
                        c.kind,
                        MotionKind::Target {
                            location: Some(_),
                            ..
                        }
                    )
                };
                let last_located = ms.iter().rposition(located);
                for (i, c) in ms.iter().enumerate() {
                    if placed && straight(c) {
                        continue;
                    }
                    let unplaced;
                    let c = if last_located.is_some_and(|last| i < last) && located(c) {
                        let mut m = c.clone();
                        if let MotionKind::Target { location, .. } = &mut m.kind {
                            *location = None;
                        }
                        unplaced = m;
                        &unplaced
                    } else {
                        c
                    };
                    let (sub, items) = if !self.places(c) {
                        inner.plan_on_copy(c, st, t0)
                    } else if beside_straight {
                        inner.plan_on_copy_timed(c, t1 - t0, st, t0)
                    } else if beside_circle {
                        // Beside a circle, the hand moves and turns to the location with the
                        // whole group but changes its handshape in the target's own time
                        // (measured on `forgive`: the circle's centre comes down all the way,
                        // the fingers open early; the whole target over the group opened them
                        // late, finger rotation error 10.3 -> 17.6 deg).
                        let (own_st, own) = inner.plan_on_copy(c, st, t0);
                        let (sub, grouped) = inner.plan_on_copy_timed(c, t1 - t0, st, t0);
                        match shaped_apart(&own, &grouped, &start) {
                            Some(split) => (sub, vec![split]),
                            None => (own_st, own),
                        }
                    } else {
                        inner.plan_on_copy(c, st, t0)
                    };
                    if sub.cfg != st.cfg {
                        cfg = Some(sub.cfg);
                    }
                    parts.push(items);
                }
                let item = Item::par(t0, t1.max(t0 + 1e-3), start, parts);
                self.eval_into(&item, t1, &mut st.pose);
                *ends_last = item.end() == t1;
                if let Some(cfg) = cfg {
                    st.cfg = cfg;
                }
                out.push(item);
            }
            MotionKind::Split {
                dominant,
                nondominant,
            } => {
                let mine = if self.hand == Hand::Dominant {
                    dominant
                } else {
                    nondominant
                };
                let inner = Planner {
                    // Split parts are written for each hand literally (sigml.md §3.1: the
                    // other hand copies the dominant one "unless split elements say
                    // otherwise"; measured on `acting`).
                    mirror: false,
                    passive: false,
                    mirror_oi: false,
                    mirror_ud: false,
                    ..*self
                };
                let mut tt = t0;
                inner.plan_ending(mine, st, &mut tt, out, ends_last);
                if tt < t1 - 1e-4 {
                    *ends_last = self.push(out, st, tt, t1, None, Path::Line, Profile::Linear);
                }
            }
            MotionKind::Repeat { motion, repetition } => {
                let start = st.clone();
                let d = self.duration(motion);
                let mut tt = t0;
                let program = repeat_program(repetition.repetition, repetition.second_repetition);
                // Where the last performance began, kept only for a reversal or a size change
                // (`None`: where the repetition started).
                let reverses = program.contains(&Step::Reverse);
                let mut seg_start: Option<State> = None;
                // Each performance is `grow` times the size of the one before
                // (`repetition_incrdecr`), and a moving repetition starts each one
                // `shift_step` further on from the last start, the step itself changing by
                // `step_grow` (`baseshift_incrdecr`).
                let grow = repetition_growth(repetition.incrdecr, repetition.incrdecr_size);
                let step_grow = repetition_growth(
                    repetition.baseshift_incrdecr,
                    repetition.baseshift_incrdecr_size,
                );
                let mut shift_step = repetition.baseshift.map_or(Vec3::ZERO, |b| {
                    self.dir(b.code()) * self.straight_size(repetition.baseshift_size)
                });
                let mut shift = Vec3::ZERO;
                let mut scale = 1.0;
                for step in program {
                    match step {
                        Step::Motion => {
                            if reverses || scale != 1.0 {
                                seg_start = Some(st.clone());
                            }
                            let first = out.len();
                            self.plan_timed(motion, d, st, &mut tt, out, ends_last);
                            if let Some(seg) = seg_start.as_ref().filter(|_| scale != 1.0) {
                                scale_items(&mut out[first..], seg.pose.wrist, scale);
                                st.pose = end_pose(&out[first..], &seg.pose);
                                *ends_last = out.len() > first;
                            }
                            scale *= grow;
                        }
                        Step::Reverse => {
                            // Back along the same way, as long as the motion took.
                            let seg = seg_start.as_ref().unwrap_or(&start);
                            let to = Some(seg.pose.clone());
                            *ends_last =
                                self.push(out, st, tt, tt + d, to, Path::Line, Profile::Targetted);
                            st.cfg = seg.cfg.clone();
                            tt += d;
                        }
                        Step::Return => {
                            if needs_return(motion, repetition) {
                                let ret = self.timing.lax_return * d;
                                // Back to the start, moved on by the base shift [uncertain:
                                // only from-start repetitions shift; a continuing one goes on
                                // from where it ended anyway].
                                shift += shift_step;
                                shift_step *= step_grow;
                                let mut to = start.pose.clone();
                                to.wrist += shift;
                                let to = Some(to);
                                *ends_last =
                                    self.push(out, st, tt, tt + ret, to, Path::Line, Profile::Lax);
                                st.cfg = start.cfg.clone();
                                tt += ret;
                            }
                        }
                    }
                }
                if tt < t1 - 1e-4 {
                    *ends_last = self.push(out, st, tt, t1, None, Path::Line, Profile::Linear);
                }
            }
            MotionKind::Target {
                motion,
                hand_configs,
                location,
            } => {
                let start = st.pose.clone();
                // Only a target inside the inner motion changes the configuration: the one to
                // compare with is kept only then.
                let start_cfg = has_target(std::slice::from_ref(motion)).then(|| st.cfg.clone());
                // Inner motion first, from the current pose: a posture change inside it (a
                // nested target, as in `boat`) is what this target's own configuration
                // builds on. It is planned on the state itself, every part of which the target
                // sets again.
                // Room for what a first push would make room for, without growing into it.
                let mut inner = Vec::with_capacity(4);
                let mut t_inner = t0;
                let d = self.duration(motion);
                self.plan_timed(motion, d, st, &mut t_inner, &mut inner, &mut false);
                let mut cfg = std::mem::take(&mut st.cfg);
                let sub_place = st.place;
                let inner_end = &st.pose;
                let inner_changed = start_cfg.is_some_and(|c| c != cfg);
                let home = sub_place.or(self.home);
                // Applied in place: what addresses no item of this hand leaves `cfg` as it is.
                let changed = if self.passive {
                    posture::apply_split_items(&mut cfg, hand_configs, self.hand)
                } else {
                    posture::apply_items(&mut cfg, hand_configs, self.hand)
                };
                // A hand whose orientation was written literally (split) stays literal until a
                // shared orientation is given for both hands.
                let shared_orientation = hand_configs.iter().any(|i| {
                    matches!(i, signcast_sigml::document::HandConfigItem::Both(c)
                        if c.extfidir.is_some() || c.palmor.is_some())
                });
                let mirror_cfg = (self.mirror || self.mirror_config)
                    && !(self.literal_split
                        && self.hand == Hand::Nondominant
                        && (posture::has_split(hand_configs) || !shared_orientation));
                let (rot, fingers) = if inner_changed && !changed {
                    // Only the inner motion changes the posture: the hand keeps what it ends
                    // in, which was resolved with that change's own mirroring (`bake`: the
                    // other hand's shared `extfidir="l"` is mirrored there, not here).
                    (inner_end.rot, inner_end.fingers.clone())
                } else {
                    let rot = if mirror_cfg && !self.mirror {
                        posture::hand_rotation_parallel(self.sk, self.hand, &cfg)
                    } else {
                        posture::hand_rotation(self.sk, self.hand, &cfg, mirror_cfg)
                    };
                    (rot, posture::finger_rotations(self.shaper, self.hand, &cfg))
                };
                // A bare constellation (neither sites nor a location) returns to how the sign
                // began.
                let bare = match location {
                    Some(Location::Constellation(c))
                        if c.sites.is_none() && c.location.is_none() =>
                    {
                        Some(c)
                    }
                    _ => None,
                };
                let rejoin = bare.and(self.rejoin);
                // Where the posture change puts the wrist: the palm centre stays put unless a
                // location says otherwise.
                let meet = match (location, self.partner) {
                    (Some(Location::Constellation(c)), Some(partner))
                        if self.hand == Hand::Dominant =>
                    {
                        let sites = c.sites.as_ref().or(rejoin.and_then(|r| r.sites.as_ref()));
                        sites.map(|(a, b)| {
                            // As for a sign's first constellation: the first site is on the
                            // other hand.
                            let other = eval_items(partner, t1, &start);
                            let names = location::hand_sites(a);
                            let gap = if c.contact
                                == Some(signcast_sigml::document::HandContact::Close)
                            {
                                0.04
                            } else {
                                0.0
                            };
                            let point =
                                hand_point_world(self.sk, Hand::Nondominant, &other, &names)
                                    + Vec3::new(-gap, 0.0, 0.0);
                            Target {
                                point,
                                hand_point: HandPoint::Sites(location::hand_sites(b)),
                            }
                        })
                    }
                    _ => None,
                };
                // The other hand of a two-handed constellation puts its own site (the first
                // of the pair) at the constellation's location, or, without one, back where
                // the sign began (measured on `boat`: the hands come back down to meet), moved
                // up or down, in or out as the pair is by the target's own movement: the mean
                // of the two hands' movements, nothing where one mirrors the other's (measured
                // on `difficult`: the hands meet one move below where they began; `best`'s
                // hands, one moving out and one in, meet at the depth they began).
                let moved = inner_end.wrist - start.wrist;
                let pair_moved = Vec3::new(
                    0.0,
                    if self.mirror_ud { 0.0 } else { moved.y },
                    if self.mirror_oi { 0.0 } else { moved.z },
                );
                let meet = meet.or_else(|| match location {
                    Some(Location::Constellation(c))
                        if self.hand == Hand::Nondominant
                            && !self.passive
                            && (c.sites.is_some() || c.location.is_some() || rejoin.is_some()) =>
                    {
                        let point = c
                            .location
                            .as_ref()
                            .map(|b| {
                                location::constellation_point(self.sk, self.rest, self.space, b)
                            })
                            .or(home.map(|h| h + pair_moved))?;
                        let gap = if c.contact == Some(signcast_sigml::document::HandContact::Close)
                        {
                            0.02
                        } else {
                            0.0
                        };
                        let sites = c.sites.as_ref().or(rejoin.and_then(|r| r.sites.as_ref()));
                        Some(Target {
                            point: point + Vec3::new(gap, 0.0, 0.0),
                            hand_point: match sites {
                                Some((a, _)) => HandPoint::Sites(location::hand_sites(a)),
                                None => HandPoint::Palm,
                            },
                        })
                    }
                    _ => None,
                });
                // Without sites to join, each hand comes to where the pair was placed, side by
                // side and meeting in the middle, as for a sign's first constellation. The
                // target's own movement still takes the pair up or down, in or out (measured on
                // `carry`: the touching palms end one move below the shoulders).
                let side_by_side = rejoin
                    .filter(|r| r.sites.is_none())
                    .and(home)
                    .filter(|_| !self.passive)
                    .map(|home| {
                        let home = home + Vec3::new(0.0, moved.y, moved.z);
                        let gap = location::side_by_side_gap(bare.and_then(|c| c.contact));
                        (home, gap)
                    });
                let meet = match side_by_side {
                    Some((home, _)) => Some(Target {
                        point: home,
                        hand_point: HandPoint::Palm,
                    }),
                    None => meet,
                };
                let target_wrist = match meet.or_else(|| {
                    location
                        .as_ref()
                        .filter(|l| !self.passive || matches!(l, Location::Split { .. }))
                        .and_then(|l| self.touch_target(l).or_else(|| self.target_of(l)))
                }) {
                    Some(target) => {
                        let mut w = self.wrist_for(&target, rot, &fingers, &cfg);
                        if let Some((home, gap)) = side_by_side {
                            w.x = self.beside_middle_x(home.x, gap * 0.5, rot, &fingers);
                        } else if let Some(Location::Constellation(c)) = location
                            && let (None, Some(b)) = (&c.sites, &c.location)
                            && self.both
                            && self.rejoin.is_some()
                        {
                            // A constellation at a location without sites: the hands side by
                            // side there, as for a sign's first one, not both palms on its
                            // point (measured on `factory`, `announce`, `farmer`, `organise`,
                            // `cricket`). Inside a parallel group (no rejoin) the place is the
                            // group's: `clinic` keeps its wrist on the palm.
                            let middle =
                                location::constellation_point(self.sk, self.rest, self.space, b);
                            w.x = self.beside_middle_x(
                                middle.x,
                                location::side_by_side_gap(c.contact) * 0.5,
                                rot,
                                &fingers,
                            );
                        } else if let Some(Location::BodyArm(b)) = location
                            && self.both
                            && b.side.is_none()
                            && target.hand_point == HandPoint::Palm
                        {
                            // Both hands at a central site in front of the body: either side
                            // of the middle, as for a sign's first location, but no further
                            // apart than they come from (measured on `uniform`: from touching
                            // the shoulders the hands move straight down to the stomach; also
                            // `coolie`, `calm-down`).
                            let toward = -self.hand.outward();
                            let now = -toward * start.wrist.x
                                - self.reach_along(start.rot, &start.fingers, Vec3::X * toward);
                            w.x = self.beside_middle_x(
                                0.0,
                                location::central_gap(b.contact).min(now.max(0.0)),
                                rot,
                                &fingers,
                            );
                        }
                        w
                    }
                    // A posture change on its own turns the hand about the wrist; beside a
                    // movement it keeps the palm centre where it was (measured: `cucumber`,
                    // `silver`, `engine` and `carrom` 3 cm closer, 31 of 34 such signs closer;
                    // keeping the palm on its own made `velvet`, `weaver` and `tie` 3-5 cm worse).
                    None if self.beside_movement => {
                        let palm_before = self.palm_world(inner_end);
                        let palm_after = self.palm_at(inner_end.wrist, rot, &fingers);
                        palm_before - (palm_after - inner_end.wrist)
                    }
                    None => inner_end.wrist,
                };
                let fix = HandPose {
                    wrist: start.wrist + (target_wrist - inner_end.wrist),
                    rot: rot * inner_end.rot.inverse() * start.rot,
                    fingers: fix_fingers(&fingers, &inner_end.fingers, &start.fingers),
                };
                let fix_dist = (fix.wrist - start.wrist).length();
                let fix_stroke = Item::Stroke(Stroke::new(
                    t0,
                    t1.max(t0 + 1e-3),
                    start.clone(),
                    fix,
                    Path::Line,
                    Profile::Targetted.limited(
                        fix_dist,
                        (t1 - t0).max(1e-3),
                        crate::timing::STEP_FPS,
                        crate::timing::MAX_STEP,
                    ),
                ));
                let item = Item::par(t0, t1.max(t0 + 1e-3), start, vec![inner, vec![fix_stroke]]);
                self.eval_into(&item, t1, &mut st.pose);
                *ends_last = item.end() == t1;
                st.cfg = cfg;
                st.place = sub_place;
                if let Some(l) = location
                    && self.pair_middle(l)
                    && let Some(target) = self.target_of(l)
                {
                    st.place = Some(target.point);
                }
                out.push(item);
            }
        }
        *t = t1;
    }

    /// Appends a stroke to `to` (`None`: where the state is, held or moving on the spot along
    /// `path`) and moves the state to its end; true when it did, false when the time is too
    /// short for one and the state only jumps to `to`.
    #[allow(clippy::too_many_arguments)]
    fn push(
        &self,
        out: &mut Vec<Item>,
        st: &mut State,
        t0: f32,
        t1: f32,
        to: Option<HandPose>,
        path: Path,
        profile: Profile,
    ) -> bool {
        if t1 <= t0 + 1e-5 {
            if let Some(to) = to {
                st.pose = to;
            }
            return false;
        }
        let dist = to
            .as_ref()
            .map_or(0.0, |to| (to.wrist - st.pose.wrist).length());
        let profile = profile.limited(
            dist,
            t1 - t0,
            crate::timing::STEP_FPS,
            crate::timing::MAX_STEP,
        );
        out.push(Item::Stroke(match to {
            Some(to) => Stroke::new(t0, t1, st.pose.clone(), to, path, profile),
            None => Stroke::staying(t0, t1, st.pose.clone(), path, profile),
        }));
        // Evaluated where it is kept (evaluated first, it was copied twice on its way there).
        // The fingers of a stroke that keeps them are the state's already.
        if let Some(Item::Stroke(s)) = out.last() {
            s.eval_in(t1, &mut st.pose, !s.keeps_fingers());
        }
        true
    }

    fn directed_end(&self, d: &DirectedMotion, from: &HandPose) -> HandPose {
        let mut v = self.dir(d.direction.code()) * self.straight_size(d.size);
        if let Some(second) = d.second_direction {
            let w = self.dir(second.code()) * self.straight_size(d.second_size.or(d.size));
            v = (v + w) * 0.5;
        }
        HandPose {
            wrist: from.wrist + v,
            ..from.clone()
        }
    }

    fn directed_path(&self, d: &DirectedMotion, from: &HandPose, to: &HandPose) -> Path {
        let chord = to.wrist - from.wrist;
        let len = chord.length();
        let along = chord.normalize_or_zero();
        if let Some(style) = d.zigzag.style {
            let k = match d.zigzag.size {
                Some(Size::Small) => 0.6,
                Some(Size::Big) => 2.0,
                None => 1.0,
            };
            // `ellipse_direction` gives the plane of the zigzag: the hand swings along that
            // direction (in the plane facing the signer), square to the motion. Without it the
            // swing is level, across the motion, first towards the left and in whichever way
            // the motion goes (measured on Animgen's output: `library`, `write`, `urdu` moving
            // sideways swing in first; `actor` moving in and `their` moving out swing to the
            // left first, `chase` and `hockey` on the diagonal across theirs). Moving up or down
            // the hands swing sideways, mirrored in a left/right symmetric sign (measured on
            // `advise`, `bath`, `climb`, `climbdown`: the other hand swings the other way).
            let across = match d.ellipse_direction {
                Some(e) => self.dir(ellipse_code(e)),
                None if along.y.abs() > 0.7 => self.dir("l"),
                None => {
                    let level = Vec3::Y.cross(along);
                    let first = self.dir("il");
                    if level.dot(first) < 0.0 {
                        -level
                    } else {
                        level
                    }
                }
            };
            let side = perpendicular(along, across);
            // Animgen's swings measure 1.7 to 2 times `zigzag_ratio` × half the length (`axe`,
            // `chase`, `library`, `advise`); 1.5 times is best for the corpus, as inside a
            // target (`art`, `badminton`, `officer`) ours are out of phase with Animgen's.
            return Path::Zigzag {
                amp: side * (self.geometry.zigzag_ratio * len * 0.75 * k),
                cycles: 3.0,
                wavy: style == ZigzagStyle::Wavy,
                // `zigzag_incrdecr`, or the converter's `incrdecr` (read into the same field).
                grow: size_change(d.zigzag.incrdecr, d.zigzag.incrdecr_size),
            };
        }
        if let Some(curve) = d.curve {
            let angle = match d.curve_size {
                Some(Size::Small) => 1.5,
                Some(Size::Big) => PI,
                None => 2.8,
            };
            let code = palm_code(curve);
            let code = if self.mirror {
                orientation::mirror(code)
            } else {
                code
            };
            // Moving in, Animgen's arc bows to the same side of the signer as moving out
            // (measured on `achakan` and `karate`: an arc "l" moving in bows to the signer's
            // left); the compass of `i` would turn it half about the vertical.
            let frame = Vec3::new(along.x, along.y, along.z.abs());
            let bend = perpendicular(along, orientation::compass(frame) * code);
            let sagitta = len * 0.5 * (angle / 4.0_f32).tan();
            return Path::Arc {
                bulge: bend * sagitta,
            };
        }
        Path::Line
    }

    /// The wrist that puts the hand on a brushing location (`None`: no brushing, or one that
    /// is not made). Only sites on the body and arm are brushed: a site on the other hand is
    /// left alone, as Animgen does (measured on `remove`: the hand moves straight out past the
    /// other hand's palm it should brush).
    fn brushing_wrist(&self, loc: Option<&SimpleLocation>, st: &State) -> Option<Vec3> {
        let target = match loc? {
            SimpleLocation::BodyArm(b) => self.target_of(&Location::BodyArm(b.clone()))?,
            SimpleLocation::Hand(_) | SimpleLocation::Named(_) => return None,
        };
        let w = self.wrist_for(&target, st.pose.rot, &st.pose.fingers, &st.cfg);
        w.is_finite().then_some(w)
    }

    fn circle_path(&self, c: &CircularMotion, st: &State) -> Path {
        let from = &st.pose;
        let mut axis = self.dir(c.axis.code());
        if let Some(second) = c.second_axis {
            axis = (axis + self.dir(second.code())).normalize_or_zero();
        }
        // Animgen's circle radii are 5 % above the straight move size.
        let radius = 1.05
            * self.space.move_size
            * match c.size {
                Some(Size::Small) => self.geometry.circle_small,
                Some(Size::Big) => self.geometry.circle_big,
                None => self.geometry.circle_medium,
            };
        // The hand starts at the clock position `start` of the circle (default: the top as seen
        // along the axis); the centre lies the other way.
        // Without a start clock Animgen starts on the side towards the other hand (+X for the
        // dominant hand), or on the near side for a circle about the left/right axis.
        let start_dir = match c.start {
            Some(code) => {
                let v = palm_code(code);
                let mirrored = |v: Vec3| {
                    if self.mirror {
                        orientation::mirror(v)
                    } else {
                        v
                    }
                };
                if axis.y > 0.9 {
                    // About the vertical Animgen's clock is a quarter turn on from ours: start
                    // "d" is the side towards the other hand, like no start at all, and the
                    // other hand mirrors that (measured on `class`, the corpus's only such
                    // circle: each hand then moves towards the chest).
                    let p = perpendicular(axis, orientation::compass(axis) * v);
                    mirrored(Vec3::new(p.z, p.y, p.x))
                } else {
                    perpendicular(axis, orientation::compass(axis) * mirrored(v))
                }
            }
            None => {
                let toward = if self.mirror { Vec3::NEG_X } else { Vec3::X };
                if axis.x.abs() > 0.9 {
                    perpendicular(axis, Vec3::NEG_Z)
                } else {
                    perpendicular(axis, toward)
                }
            }
        };
        let turns = 1.0 + f32::from(c.clockplus as u8) + f32::from(c.second_clockplus as u8);
        let mut angle = TAU * turns;
        if let (Some(s), Some(e)) = (c.start, c.end) {
            let a = clock_angle(s);
            let b = clock_angle(e);
            let mut delta = (b - a).rem_euclid(TAU);
            if delta < 1e-3 {
                delta = TAU;
            }
            angle = delta + TAU * (turns - 1.0);
        }
        let turn_axis = if self.flips_odd() { -axis } else { axis };
        let brushing = self.brushing_wrist(c.brushing.as_ref(), st);
        if c.ellipse_direction.is_none()
            && c.incrdecr.is_none()
            && c.zigzag.style.is_none()
            && brushing.is_none()
        {
            return Path::Circle {
                centre: from.wrist - start_dir * radius,
                axis: turn_axis,
                angle,
            };
        }
        // An ellipse keeps the circle's radius along its long axis and is `aspect` times
        // narrower across it (2 : 1; small 1.5 : 1, big 3 : 1). The converter writes a size
        // after the ellipse to `size`, never `ellipse_size` (sigml.md M4 [quirk]): without
        // `ellipse_size`, `size` sizes the ellipse too [uncertain: it may be meant for the
        // ellipse only].
        let (short, squash) = match c.ellipse_direction {
            Some(e) => {
                let aspect = match c.ellipse_size.or(c.size) {
                    Some(Size::Small) => 1.5,
                    Some(Size::Big) => 3.0,
                    None => 2.0,
                };
                (
                    axis.cross(self.ellipse_long(e, axis)).normalize_or_zero(),
                    1.0 / aspect,
                )
            }
            None => (Vec3::ZERO, 1.0),
        };
        // A spiral runs from `1 − k` to `1 + k` of the radius.
        let k = size_change(c.incrdecr, c.incrdecr_size);
        let squashed = |v: Vec3| v + short * (short.dot(v) * (squash - 1.0));
        let mut orbit = Orbit {
            centre: from.wrist - squashed(start_dir * radius * (1.0 - k)),
            axis: turn_axis,
            angle,
            short,
            squash,
            grow: (1.0 + k) / (1.0 - k),
            bump: Vec3::ZERO,
            bump_at: 0.5,
            wave: Vec3::ZERO,
            waves: 0.0,
            wavy: false,
        };
        if let Some(style) = c.zigzag.style {
            // A zigzag or wavy circle swings across its plane, along the axis, at a constant
            // size (sigml.md §3.5.2): a third of the radius as for straight zigzags (small 0.6,
            // big 2 times that), two waves a turn, in whole half waves so that it ends in the
            // circle [uncertain: the sources give no numbers].
            let k = match c.zigzag.size {
                Some(Size::Small) => 0.6,
                Some(Size::Big) => 2.0,
                None => 1.0,
            };
            orbit.wave = axis * (self.geometry.zigzag_ratio * radius * k);
            orbit.waves = ((4.0 * angle / TAU).round() * 0.5).max(0.5);
            orbit.wavy = style == ZigzagStyle::Wavy;
        }
        if let Some(w) = brushing {
            // Brushing contact: the circle is bent so that its point nearest the location
            // reaches it (not too near either end, where the bend would be a jerk).
            let (mut best, mut best_d) = (0.5, f32::MAX);
            for i in 4..=28 {
                let s = i as f32 / 32.0;
                let d = (orbit.at(from.wrist, Vec3::ZERO, s) - w).length();
                if d < best_d {
                    (best, best_d) = (s, d);
                }
            }
            orbit.bump = w - orbit.at(from.wrist, Vec3::ZERO, best);
            orbit.bump_at = best;
        }
        Path::Ellipse(orbit)
    }

    /// The long axis of an ellipse in a circle about `axis` (unit, in the circle's plane).
    /// `ellipse_direction` is written in the vertical plane facing the signer; for a circle in
    /// another plane that plane is turned onto the circle's by the least rotation, so that a
    /// direction along the axis (vertical for a horizontal circle) still means one: the
    /// vertical becomes out/in there [uncertain: HamNoSys does not say].
    fn ellipse_long(&self, e: EllipseDirection, axis: Vec3) -> Vec3 {
        // Mirrored as other directions are (the other hand's ellipse leans the other way).
        let v = self.dir(ellipse_code(e));
        let n = if axis.z < 0.0 { -axis } else { axis };
        perpendicular(axis, Quat::from_rotation_arc(Vec3::Z, n) * v)
    }

    fn wrist_axis(&self, m: WristMotionKind) -> Vec3 {
        let palm = self.sk.arms[self.hand.index()].palm_local;
        match m {
            WristMotionKind::Nodding => Vec3::X.cross(palm).normalize_or_zero(),
            WristMotionKind::Swinging => palm,
            WristMotionKind::Twisting => Vec3::X,
            WristMotionKind::StirClockwise | WristMotionKind::StirCounterClockwise => palm,
        }
    }

    fn fingerplay_joints(&self, digits: Option<&[u8]>) -> Vec<(usize, Vec3)> {
        let arm = &self.sk.arms[self.hand.index()];
        let c = self.hand.letter();
        let codes = [(2u8, "IF1"), (3, "MF1"), (4, "RF1"), (5, "PF1")];
        codes
            .iter()
            .filter(|(d, _)| digits.is_none_or(|ds| ds.contains(d)))
            .filter_map(|(_, code)| {
                let j = self.sk.joint(&format!("{c}{code}"))?;
                let k = arm.fingers.iter().position(|&f| f == j)?;
                // Bend about the finger's own palm-crossing axis (local Z).
                Some((k, Vec3::Z))
            })
            .collect()
    }

    /// Whether `loc` sends both hands to one place in the body's middle (see
    /// [`Planner::target_of`]).
    fn pair_middle(&self, loc: &Location) -> bool {
        self.both
            && matches!(loc, Location::BodyArm(b)
                if matches!(b.side, Some(Side::RightBeside) | Some(Side::LeftBeside)))
    }

    /// Where a location inside a motion puts this hand.
    pub fn target_of(&self, loc: &Location) -> Option<Target> {
        // Both hands sent to a column beside the body meet at the site's middle instead
        // (measured on `carry`, `eid` and `carpenter`: the palms come together at x = 0; an
        // `_at` column still mirrors, as in `ballon` and `research`).
        let pair_middle = self.pair_middle(loc);
        if self.shared_arm_site(loc) {
            return None;
        }
        let body = match loc {
            Location::BodyArm(b) if pair_middle => Some(BodyLocation {
                side: None,
                ..b.clone()
            }),
            Location::BodyArm(b) => Some(b.clone()),
            Location::Split {
                dominant,
                nondominant,
            } => {
                let mine = if self.hand == Hand::Dominant {
                    dominant
                } else {
                    nondominant
                };
                match mine {
                    SimpleLocation::BodyArm(b) => Some(b.clone()),
                    _ => None,
                }
            }
            Location::Constellation(c) => c.location.clone(),
            _ => None,
        }?;
        let mut t = location::body_target(self.sk, self.rest, self.space, &body);
        // A constellation's location is one place for the pair of hands (measured on `eid`:
        // both hands go to the right shoulder); other locations mirror for the other hand.
        if pair_middle {
            // The body's middle also for a site that comes in pairs (`carpenter`'s
            // shouldertop).
            t.point.x = 0.0;
        } else if self.mirror && !matches!(loc, Location::Constellation(_)) {
            t.point.x = -t.point.x;
        }
        Some(t)
    }

    /// The dominant hand's touch of a body location without a contact after a first
    /// constellation that touches where it stands (see [`Rejoin::touch_site`]).
    fn touch_target(&self, loc: &Location) -> Option<Target> {
        let site = self.rejoin?.touch_site.as_ref()?;
        let Location::BodyArm(b) = loc else {
            return None;
        };
        if self.hand != Hand::Dominant || b.contact.is_some() {
            return None;
        }
        let touch = Location::BodyArm(BodyLocation {
            contact: Some(signcast_sigml::document::BodyContact::Touch),
            ..b.clone()
        });
        let mut t = self.target_of(&touch)?;
        t.hand_point = HandPoint::Sites(location::hand_sites(site));
        Some(t)
    }

    /// A site on an arm as the one location of both hands (not split): each hand would be
    /// on the other's moving arm, and Animgen leaves such a target out, changing the posture
    /// only (measured on `crow` and `bird`: both hands move the way their parallel movement
    /// goes and never come to an elbow).
    fn shared_arm_site(&self, loc: &Location) -> bool {
        matches!(loc, Location::BodyArm(b)
            if self.both
                && b.location
                    .is_some_and(|site| location::body_arm_site(site, None).is_some()))
    }

    /// Whether `m` is a target motion that puts the hand at a body location of its own.
    fn places(&self, m: &Motion) -> bool {
        matches!(&m.kind, MotionKind::Target {
            location: Some(l @ Location::BodyArm(_)),
            ..
        } if !self.shared_arm_site(l))
    }

    /// The wrist position that puts the target's hand point on its point.
    pub fn wrist_for(
        &self,
        target: &Target,
        rot: Quat,
        fingers: &[Quat],
        cfg: &HandConfig,
    ) -> Vec3 {
        target.point - rot * self.hand_point_local(&target.hand_point, fingers, cfg)
    }

    /// A point of the hand in the wrist frame, with the given finger rotations.
    pub fn hand_point_local(&self, hp: &HandPoint, fingers: &[Quat], cfg: &HandConfig) -> Vec3 {
        match hp {
            HandPoint::Palm => sites_local(self.sk, self.hand, fingers, &[PALM]),
            HandPoint::Default => sites_local(self.sk, self.hand, fingers, default_hand_point(cfg)),
            HandPoint::Sites(s) => sites_local(self.sk, self.hand, fingers, s),
        }
    }

    /// How far the hand reaches along `dir` from its wrist (the largest projection of any of
    /// its sites, the wrist itself included), with the given rotation and finger rotations.
    pub fn reach_along(&self, rot: Quat, fingers: &[Quat], dir: Vec3) -> f32 {
        let frames = self.sk.finger_frames(self.hand, fingers);
        // A site at `off` in a joint's frame (r, t) projects to t · d + off · (r⁻¹ d), d the
        // direction in the wrist frame: one rotation per joint, a dot product per site.
        let dir_wrist = rot.inverse() * Vec3A::from(dir);
        let [vx, vy, vz] = dir_wrist.to_array().map(Vec4::splat);
        let frame = |k: Option<usize>| {
            k.and_then(|k| frames.get(k).copied())
                .unwrap_or((Quat::IDENTITY, Vec3A::ZERO))
        };
        let mut far = Vec4::splat(f32::MIN);
        for four in self.sk.hand_sites(self.hand).chunks(4) {
            // Four groups' frames in lanes (a short last chunk repeats its last group), each
            // lane's r⁻¹ d made as glam's `Quat * Vec3A` makes it, with b = −(x, y, z):
            // d (w² − b·b) + b (2 d·b) + (b × d) 2w, its dot products summed (x + y) + z.
            let fr = [0, 1, 2, 3].map(|g| frame(four[g.min(four.len() - 1)].0));
            let [qx, qy, qz, w] = transposed(fr.map(|(r, _)| Vec4::from(r)));
            let [tx, ty, tz, _] = transposed(fr.map(|(_, t)| t.extend(0.0)));
            let (bx, by, bz) = (-qx, -qy, -qz);
            let square = w * w - ((bx * bx + by * by) + bz * bz);
            let along = ((vx * bx + vy * by) + vz * bz) * 2.0;
            let w2 = w * 2.0;
            let dx = (vx * square + bx * along) + (by * vz - vy * bz) * w2;
            let dy = (vy * square + by * along) + (bz * vx - vz * bx) * w2;
            let dz = (vz * square + bz * along) + (bx * vy - vx * by) * w2;
            let base = (tx * vx + ty * vy) + tz * vz;
            let lane = |g: usize| [dx[g], dy[g], dz[g], base[g]].map(Vec4::splat);
            for ((_, lanes), [dx, dy, dz, base]) in four.iter().zip([0, 1, 2, 3].map(lane)) {
                // Four sites at once, each lane the site's `t · d + off · d` as a `Vec3` dot
                // product sums it; a lane keeps its farthest (`maxps`: a NaN is passed over).
                far = lanes.iter().fold(far, |far, l| {
                    (base + (l.x * dx + l.y * dy + l.z * dz)).max(far)
                });
            }
        }
        far.max_element().max(0.0)
    }

    /// The wrist's x that stands this hand on its own side of `middle` (the dominant hand to
    /// the avatar's right) with its nearest point `half_gap` from it: one of a pair of hands
    /// side by side.
    pub fn beside_middle_x(&self, middle: f32, half_gap: f32, rot: Quat, fingers: &[Quat]) -> f32 {
        let toward = -self.hand.outward();
        middle - toward * (half_gap + self.reach_along(rot, fingers, Vec3::X * toward))
    }

    fn palm_world(&self, pose: &HandPose) -> Vec3 {
        self.palm_at(pose.wrist, pose.rot, &pose.fingers)
    }

    /// The palm centre of the hand with its wrist at `wrist`, turned by `rot`.
    fn palm_at(&self, wrist: Vec3, rot: Quat, fingers: &[Quat]) -> Vec3 {
        wrist + rot * sites_local(self.sk, self.hand, fingers, &[PALM])
    }
}

/// World position of named sites of `hand` in `pose` (`x` for the side letter, or already
/// filled in), averaged.
pub fn hand_point_world<S: AsRef<str>>(
    sk: &Skeleton,
    hand: Hand,
    pose: &HandPose,
    names: &[S],
) -> Vec3 {
    pose.wrist + pose.rot * sites_local(sk, hand, &pose.fingers, names)
}

/// The palm centre of a hand (`x` for the side letter).
const PALM: &str = "H-xP";

/// [`PALM`] of `hand`, its side letter filled in.
fn palm_site(hand: Hand) -> &'static str {
    match hand {
        Hand::Dominant => "H-RP",
        Hand::Nondominant => "H-LP",
    }
}

/// The average of named sites of `hand` (`x` standing for the side letter, or already filled
/// in) in its wrist frame, the finger joints posed by `fingers`; zero when none is known.
fn sites_local<S: AsRef<str>>(sk: &Skeleton, hand: Hand, fingers: &[Quat], names: &[S]) -> Vec3 {
    let mut sum = Vec3::ZERO;
    let mut n = 0usize;
    for name in names {
        // The palm, the site most asked for, is not spelt out again each time.
        let p = match name.as_ref() {
            PALM => sk.site_in_wrist(hand, fingers, palm_site(hand)),
            name => location::with_side(name, hand, |site| sk.site_in_wrist(hand, fingers, site)),
        };
        if let Some(p) = p {
            sum += p;
            n += 1;
        }
    }
    if n == 0 {
        return Vec3::ZERO;
    }
    sum / n as f32
}

/// The handshape's own contact point: the index tip for pointing shapes, between thumb and
/// index tips for pinches, the thumb tip for a cee, the palm centre otherwise (measured on
/// Animgen's output for sites on the face).
pub fn default_hand_point(cfg: &HandConfig) -> &'static [&'static str] {
    use signcast_sigml::document::Handshape as H;
    match cfg.handshape {
        Some(H::Finger2) | Some(H::Finger23) | Some(H::Finger23Spread) => &["H-x2-TIP"],
        Some(H::Cee12) | Some(H::Cee12Open) => &["H-x1-TIP"],
        Some(H::Pinch12) | Some(H::Pinch12Open) | Some(H::PinchAll) | Some(H::CeeAll) => {
            &["H-x1-TIP", "H-x2-TIP"]
        }
        _ => &[PALM],
    }
}

/// (amplitude1, amplitude2, cycles, duration per cycle) of `gesturegeometry`'s wrist motions.
fn wrist_table(m: WristMotionKind) -> (f32, f32, f32, f32) {
    match m {
        WristMotionKind::Nodding => (0.5, -0.3, 2.0, 1.15),
        WristMotionKind::Swinging => (0.3, -0.2, 2.0, 1.15),
        WristMotionKind::Twisting => (0.4, -0.4, 3.0, 0.9),
        WristMotionKind::StirClockwise | WristMotionKind::StirCounterClockwise => {
            (0.3, 0.0, 1.0, 1.6)
        }
    }
}

/// One step of a repetition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    /// The motion itself.
    Motion,
    /// The motion backwards.
    Reverse,
    /// A lax return to where the repetition started.
    Return,
}

/// The steps of a repetition (sigml.md §3.5.3: fromstart + fromstart is three performances,
/// several is three, reverse + reverse is to, fro, to, fro).
fn repeat_program(first: Option<Repetition>, second: Option<Repetition>) -> Vec<Step> {
    // Room for the longest program (two several-times repetitions), allocated once.
    let mut steps = Vec::with_capacity(9);
    steps.push(Step::Motion);
    for rep in [first, second].into_iter().flatten() {
        match rep {
            Repetition::Fromstart | Repetition::Swap => steps.extend([Step::Return, Step::Motion]),
            Repetition::FromstartSeveral | Repetition::Manyrandom => {
                steps.extend([Step::Return, Step::Motion, Step::Return, Step::Motion]);
            }
            Repetition::Continue => steps.push(Step::Motion),
            Repetition::ContinueSeveral => steps.extend([Step::Motion, Step::Motion]),
            Repetition::Reverse => {
                if steps.len() > 1 {
                    steps.push(Step::Motion);
                }
                steps.push(Step::Reverse);
            }
            Repetition::Tofroto => steps.extend([Step::Reverse, Step::Motion]),
        }
    }
    steps
}

/// The direction code along an ellipse direction (a line: either way round).
fn ellipse_code(e: EllipseDirection) -> &'static str {
    match e {
        EllipseDirection::Horizontal => "l",
        EllipseDirection::RisingRight => "ur",
        EllipseDirection::Vertical => "u",
        EllipseDirection::RisingLeft => "ul",
    }
}

/// Whether a from-start repetition of `m` needs a return stroke: unless the motion ends where
/// it began, and also then when each repetition starts elsewhere (a moving repetition).
fn needs_return(m: &Motion, rep: &signcast_sigml::document::RepetitionAttrs) -> bool {
    !returns_to_start(m) || rep.baseshift.is_some()
}

/// The size factor from one repetition to the next of a repetition's size change (1 without
/// one): ×1.5 (small 1.25, big 2) growing, the inverse shrinking; not measured (no size
/// changes in Animgen's corpus).
fn repetition_growth(
    change: Option<signcast_sigml::document::IncrDecr>,
    size: Option<Size>,
) -> f32 {
    use signcast_sigml::document::IncrDecr;
    let k = match size {
        Some(Size::Small) => 1.25,
        Some(Size::Big) => 2.0,
        None => 1.5,
    };
    match change {
        Some(IncrDecr::Increasing) => k,
        Some(IncrDecr::Decreasing) => 1.0 / k,
        None => 1.0,
    }
}

/// Scales the hand's movement in `items` about `origin` by `k` (a repetition made larger or
/// smaller): every wrist position, bow, wave and circle moves away from `origin` by `k`;
/// rotations and fingers stay.
fn scale_items(items: &mut [Item], origin: Vec3, k: f32) {
    let at = |p: Vec3| origin + (p - origin) * k;
    for it in items {
        match it {
            Item::Stroke(s) => {
                s.from.wrist = at(s.from.wrist);
                s.to_wrist = at(s.to_wrist);
                match &mut s.path {
                    Path::Arc { bulge } => *bulge *= k,
                    Path::Zigzag { amp, .. } => *amp *= k,
                    Path::Circle { centre, .. } => *centre = at(*centre),
                    Path::Ellipse(o) => {
                        o.centre = at(o.centre);
                        o.bump *= k;
                        o.wave *= k;
                    }
                    Path::Line | Path::Wrist { .. } | Path::Fingers { .. } => {}
                }
                // Larger, so perhaps too fast for the step limit.
                s.profile = s.profile.limited(
                    (s.to_wrist - s.from.wrist).length(),
                    (s.t1 - s.t0).max(1e-6),
                    crate::timing::STEP_FPS,
                    crate::timing::MAX_STEP,
                );
            }
            Item::Par { start, parts, .. } => {
                start.wrist = at(start.wrist);
                for part in parts {
                    scale_items(part, origin, k);
                }
            }
            Item::Replayed { items, .. } => scale_items(items, origin, k),
        }
    }
}

/// Turns every plain circle of `items` half a turn on about its centre (the other hand of an
/// out-of-phase sign); whether there was one.
pub(crate) fn turn_circles_half(items: &mut [Item]) -> bool {
    let mut turned = false;
    for it in items {
        it.for_each_stroke_mut(&mut |s| {
            if let Path::Circle { centre, axis, .. } = s.path {
                let half = Quat::from_axis_angle(axis, PI);
                s.from.wrist = centre + half * (s.from.wrist - centre);
                s.to_wrist = centre + half * (s.to_wrist - centre);
                turned = true;
            }
        });
    }
    turned
}

/// Motions that end where they began (whole circles, oscillations) need no return stroke.
fn returns_to_start(m: &Motion) -> bool {
    match &m.kind {
        // A spiral ends off its start.
        MotionKind::Circular(c) => c.incrdecr.is_none() && (c.end.is_none() || c.end == c.start),
        MotionKind::Wrist { .. } | MotionKind::Fingerplay { .. } | MotionKind::NoMotion => true,
        MotionKind::Par(ms) => ms.iter().all(returns_to_start),
        MotionKind::Seq(ms) => {
            ms.iter().all(returns_to_start) || net_offset(m).is_some_and(|v| v.length() < 0.25)
        }
        MotionKind::Split { dominant, .. } => returns_to_start(dominant),
        _ => false,
    }
}

/// The net displacement of straight movements, in medium move sizes (`None` when some part
/// is not a straight movement): out and back in again sums to zero.
fn net_offset(m: &Motion) -> Option<Vec3> {
    let size = |s: Option<Size>| match s {
        Some(Size::Small) => 0.4,
        Some(Size::Big) => 1.6,
        None => 1.0,
    };
    match &m.kind {
        MotionKind::Directed(d) => {
            let mut v = orientation::direction(d.direction.code())? * size(d.size);
            if let Some(second) = d.second_direction {
                let w = orientation::direction(second.code())? * size(d.second_size.or(d.size));
                v = (v + w) * 0.5;
            }
            Some(v)
        }
        MotionKind::Seq(ms) => ms.iter().map(net_offset).sum(),
        _ => None,
    }
}

/// The compass vector of an 8-direction code, in the out-pointing frame (u = +Y, l = +X).
fn palm_code(d: Direction8) -> Vec3 {
    orientation::direction(d.code()).unwrap_or(Vec3::Y)
}

/// Clock angle of an 8-direction position, counter-clockwise from up, seen from the front.
fn clock_angle(d: Direction8) -> f32 {
    let v = palm_code(d);
    v.x.atan2(v.y).rem_euclid(TAU) + if v == Vec3::ZERO { PI } else { 0.0 }
}

/// `v` made orthogonal to `axis` (or some perpendicular when parallel).
fn perpendicular(axis: Vec3, v: Vec3) -> Vec3 {
    let p = v - axis * v.dot(axis);
    if p.length() > 1e-4 {
        return p.normalize();
    }
    let alt = if axis.y.abs() < 0.9 { Vec3::Y } else { Vec3::Z };
    (alt - axis * alt.dot(axis)).normalize_or_zero()
}

/// Whether a motion's split parts address the hands separately (a split motion somewhere
/// inside it).
pub fn motions_split(ms: &[Motion]) -> bool {
    any_motion(ms, &|m| matches!(m.kind, MotionKind::Split { .. }))
}

/// Whether some motion in `ms` or inside one of them (parts, sequences, repetitions, targets,
/// split parts) is one that `found` is true of.
pub(crate) fn any_motion(ms: &[Motion], found: &impl Fn(&Motion) -> bool) -> bool {
    ms.iter().any(|m| {
        found(m)
            || match &m.kind {
                MotionKind::Par(v) | MotionKind::Seq(v) => any_motion(v, found),
                MotionKind::Repeat { motion, .. } | MotionKind::Target { motion, .. } => {
                    any_motion(std::slice::from_ref(motion), found)
                }
                MotionKind::Split {
                    dominant,
                    nondominant,
                } => {
                    any_motion(std::slice::from_ref(dominant), found)
                        || any_motion(std::slice::from_ref(nondominant), found)
                }
                _ => false,
            }
    })
}

/// Whether some motion is a target (a change of posture, perhaps of handshape).
pub(crate) fn has_target(ms: &[Motion]) -> bool {
    any_motion(ms, &|m| matches!(m.kind, MotionKind::Target { .. }))
}

/// Whether a motion has a target with a split configuration or a split location (a change
/// of the non-dominant hand of a sign without `both_hands`).
fn targets_split(m: &Motion) -> bool {
    match &m.kind {
        MotionKind::Target {
            motion,
            hand_configs,
            location,
        } => {
            posture::has_split(hand_configs)
                || matches!(location, Some(Location::Split { .. }))
                || targets_split(motion)
        }
        MotionKind::Par(v) | MotionKind::Seq(v) => v.iter().any(targets_split),
        MotionKind::Repeat { motion, .. } => targets_split(motion),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use signcast_clip::Interpolate;

    fn bits(v: &[Quat]) -> Vec<[u32; 4]> {
        v.iter().map(|q| q.to_array().map(f32::to_bits)).collect()
    }

    fn some_rotation(k: usize) -> Quat {
        let k = k as f32;
        Quat::from_euler(glam::EulerRot::XYZ, 0.3 * k - 1.0, 0.7 - 0.2 * k, 0.11 * k)
    }

    /// A parallel part's finger change added four joints at a time is bit for bit what the
    /// two quaternion products per joint give, for every count of joints, onto fingers that
    /// are the start's (a fresh change, into a buffer holding anything) and onto others.
    #[test]
    fn finger_changes_in_lanes_are_the_products_bit_for_bit() {
        let q = some_rotation;
        for n in 0..11 {
            let part: Vec<Quat> = (0..n).map(|k| q(k + 3)).collect();
            let start: Vec<Quat> = (0..n).map(|k| q(2 * k + 1)).collect();
            for fresh in [false, true] {
                let before: Vec<Quat> = if fresh {
                    start.clone()
                } else {
                    (0..n).map(|k| q(5 * k)).collect()
                };
                let want: Vec<Quat> = before
                    .iter()
                    .zip(&part)
                    .zip(&start)
                    .map(|((f, p), s)| (*p * s.inverse()) * *f)
                    .collect();
                // A fresh change reads nothing of `out`.
                let mut out = if fresh {
                    vec![Quat::from_xyzw(9.0, 9.0, 9.0, 9.0); 3]
                } else {
                    before
                };
                let start_lanes: Vec<_> = start.chunks_exact(4).map(lanes).collect();
                add_change(&mut out, &part, &start, &start_lanes, fresh);
                assert_eq!(bits(&out), bits(&want), "{n} joints");
            }
        }
    }

    /// A target's fingers fixed four joints at a time are bit for bit the two products and
    /// the normalisation per joint, for every count of joints and hands of unequal lengths.
    #[test]
    fn fixed_fingers_in_lanes_are_the_products_bit_for_bit() {
        let q = some_rotation;
        for n in 0..11 {
            let f: Vec<Quat> = (0..n).map(|k| q(k + 3)).collect();
            let e: Vec<Quat> = (0..n + 1).map(|k| q(2 * k + 1)).collect();
            let s: Vec<Quat> = (0..n + 2).map(|k| q(5 * k)).collect();
            let want: Vec<Quat> = f
                .iter()
                .zip(&e)
                .zip(&s)
                .map(|((f, e), s)| (*f * e.inverse() * *s).normalize())
                .collect();
            assert_eq!(bits(&fix_fingers(&f, &e, &s)), bits(&want), "{n} joints");
        }
    }

    /// The palm site spelt out once per hand is the one `with_side` makes of [`PALM`].
    #[test]
    fn the_sided_palm_site_is_palm_with_the_hands_letter() {
        for hand in [Hand::Dominant, Hand::Nondominant] {
            let spelt = location::with_side(PALM, hand, str::to_string);
            assert_eq!(palm_site(hand), spelt);
        }
    }

    /// A stroke that changes the handshape blends each finger joint as the clip's quaternion
    /// interpolation does (short arc, normalised), bit for bit, across a hemisphere flip and
    /// for every count of joints (four at a time and the rest), into a finger buffer longer
    /// or shorter than that; one that keeps it copies the fingers.
    #[test]
    fn a_handshape_change_blends_each_joint_on_the_short_arc() {
        let pose = |fingers: Vec<Quat>| HandPose {
            wrist: Vec3::ZERO,
            rot: Quat::IDENTITY,
            fingers,
        };
        for n in 1..11 {
            let a: Vec<Quat> = (0..n).map(|k| some_rotation(3 * k)).collect();
            // Every third joint the other way round: blended on the short arc.
            let b: Vec<Quat> = (0..n)
                .map(|k| some_rotation(3 * k + 2) * if k % 3 == 0 { -1.0 } else { 1.0 })
                .collect();
            let s = Stroke::new(
                0.0,
                1.0,
                pose(a.clone()),
                pose(b.clone()),
                Path::Line,
                Profile::Linear,
            );
            let mut out = pose(vec![Quat::IDENTITY; 6]);
            for k in 0..=10 {
                let t = k as f32 / 10.0;
                let want: Vec<Quat> = a
                    .iter()
                    .zip(&b)
                    .map(|(&x, &y)| Quat::interpolate(x, y, t))
                    .collect();
                s.eval_into(t, &mut out);
                assert_eq!(bits(&out.fingers), bits(&want), "{n} joints, t {t}");
            }
            let mut held = s.clone();
            held.set_to(pose(a.clone()));
            assert_eq!(held.eval(0.5).fingers, a);
        }
    }

    /// Keyed evaluation skips the fingers only while the item in force leaves them as they
    /// were: at every key the pose equals plain evaluation, across kept and changed
    /// handshapes, finger play, parallel parts that keep or change the fingers, a reversed
    /// list, before the first item and after the last.
    #[test]
    fn keyed_evaluation_gives_the_pose_of_plain_evaluation_at_every_key() {
        let hand = |x: f32, fingers: &[f32]| HandPose {
            wrist: Vec3::new(x, 0.1, 0.2),
            rot: Quat::from_rotation_y(x),
            fingers: fingers.iter().map(|&a| Quat::from_rotation_z(a)).collect(),
        };
        let stroke = |t0: f32, t1: f32, from: &HandPose, to: &HandPose, path: Path| {
            Item::Stroke(Stroke::new(
                t0,
                t1,
                from.clone(),
                to.clone(),
                path,
                Profile::Smooth,
            ))
        };
        let (a, b, c) = (
            hand(0.0, &[0.1, 0.2]),
            hand(0.3, &[0.1, 0.2]),
            hand(0.5, &[0.9, -0.4]),
        );
        let play = Path::Fingers {
            joints: vec![(1, Vec3::X)],
            amp1: 0.3,
            amp2: -0.2,
            cycles: 2.0,
        };
        let items = [
            stroke(0.1, 0.3, &a, &b, Path::Line),
            stroke(0.3, 0.5, &b, &b, Path::Line),
            stroke(0.5, 0.7, &b, &c, Path::Line),
            stroke(0.7, 0.9, &c, &c, play),
            Item::par(
                0.9,
                1.1,
                c.clone(),
                vec![
                    vec![stroke(0.9, 1.1, &c, &b, Path::Line)],
                    vec![stroke(0.9, 1.1, &c, &hand(0.1, &[0.9, -0.4]), Path::Line)],
                ],
            ),
            Item::par(
                1.1,
                1.3,
                c.clone(),
                vec![vec![stroke(
                    1.1,
                    1.3,
                    &c,
                    &hand(0.2, &[0.9, -0.4]),
                    Path::Line,
                )]],
            ),
            Item::Replayed {
                t0: 1.3,
                t1: 1.5,
                items: vec![stroke(1.3, 1.5, &c, &a, Path::Line)],
                backwards: true,
            },
            stroke(1.5, 1.7, &a, &a, Path::Line),
        ];
        for list in [&items[..], &items[..0]] {
            let (mut out, mut pool, mut cursor) = (empty_pose(), Vec::new(), KeyCursor::default());
            let mut seen = std::collections::HashMap::new();
            for k in 0..=50 {
                let t = k as f32 / 25.0;
                let change = eval_items_keyed(list, t, &a, &mut out, &mut pool, &mut cursor);
                *seen.entry(change).or_insert(0) += 1;
                assert_eq!(out, eval_items(list, t, &a), "t {t}");
            }
            // In holds, before the first item and after the last nothing is evaluated again;
            // while the handshape is kept the fingers are not.
            let skipped = |c| seen.get(&c).copied().unwrap_or(0);
            assert!(skipped(KeyChange::None) >= 10, "{seen:?}");
            assert!(list.is_empty() || skipped(KeyChange::Hand) >= 5, "{seen:?}");
        }
    }
}
