//! One hand's geometry, read once from asd.xml, and the joint rotations of a [`ShapeParams`].
//!
//! Everything is computed in a right-hand convention: the left hand's bones are first mirrored
//! (its joint frames are the right's reflected in their local XZ plane: positions (x, −y, z),
//! rotations (−x, y, −z, w)), and the results mirrored back.

use std::f32::consts::FRAC_PI_2;

use std::collections::HashMap;

use glam::{Mat3, Quat, Vec3};
use signcast_avatar::asd::Asd;
use signcast_avatar::config::{FingerLimits, HandTables};

use super::{HandshapeError, JOINTS, ShapeParams, Side, bone_names};

/// Twist shape of a bending finger base: the fraction of the full fist twist reached at a
/// fraction of the base joint's limit. Measured on anna's index and little fingers (the same
/// curve for both).
const TWIST_CURVE: [(f32, f32); 8] = [
    (0.0, 0.0),
    (0.1, 0.058),
    (0.25, 0.174),
    (0.5, 0.43),
    (0.67, 0.63),
    (0.795, 0.78),
    (0.9175, 0.92),
    (1.0, 1.0),
];

/// Mid-bend splay bulge per radian of fist twist (× sin 2·bend); measured on anna.
const TWIST_SPLAY: f32 = 0.354;

fn twist_curve(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    for w in TWIST_CURVE.windows(2) {
        if let [(x0, y0), (x1, y1)] = *w
            && x <= x1
        {
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
        }
    }
    1.0
}

fn mirror_q(q: Quat) -> Quat {
    Quat::from_xyzw(-q.x, q.y, -q.z, q.w)
}

fn mirror_v(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, v.z)
}

/// The X angle of the intrinsic Z·Y·X decomposition of `q` (its twist about the bone).
fn twist_zyx(q: Quat) -> f32 {
    let m = Mat3::from_quat(q);
    // Row 2 of the matrix: m[col][row].
    m.y_axis.z.atan2(m.z_axis.z)
}

#[derive(Debug, Clone, Copy)]
struct Finger {
    /// The hand frame in the base joint's parent frame (the metacarpal's bind): the inverse of
    /// the rotation from the wrist frame to that parent, times the hand frame.
    parent_hand: Quat,
    /// The bind twist kept by the base joint.
    twist0: f32,
    /// Frame of the middle and end hinges: the hand frame turned by the bind twist, and its
    /// inverse.
    hinge: Quat,
    hinge_inv: Quat,
}

/// A joint's rotation made once for each of the few cases most handshapes give it, by the bits
/// of what it depends on: its bend straight, half and fully bent (0, 2 and 4 units: 93 % of the
/// corpus's finger joints), and a base joint's bend with the fan of a spread hand.
#[derive(Debug, Clone, Copy)]
struct Usual<K, const N: usize>([(K, Quat); N]);

impl<K: PartialEq, const N: usize> Usual<K, N> {
    /// `turn()`: the rotation made already where `key` is a usual one.
    fn at(&self, key: K, turn: impl FnOnce() -> Quat) -> Quat {
        match self.0.iter().find(|(k, _)| *k == key) {
            Some(&(_, q)) => q,
            None => turn(),
        }
    }
}

/// Straight, half and fully bent, in quarter-limit units.
const USUAL_BENDS: [f32; 3] = [0.0, 2.0, 4.0];

/// One hand's geometry in the right-hand convention.
#[derive(Debug, Clone)]
pub(crate) struct Rig {
    side: Side,
    /// asd joint index of each entry of [`JOINTS`].
    pub joints: [Option<usize>; 19],
    /// The hand frame in the wrist frame.
    hand: Quat,
    fingers: [Finger; 4],
    /// The digits' limits (thumb first).
    limits: DigitLimits,
    /// Each finger's base, middle and end joint rotations at its usual bends (without a fan).
    usual: [[Usual<u32, 3>; 3]; 4],
    /// Each finger's base joint rotation, straight and half bent, fanned as in a hand with all
    /// four fingers spread by 4 (the open hands) or the first two (the vee): 80 % of the
    /// corpus's fanned fingers. Keyed by the bend's and the fan's bits.
    spread: [Usual<(u32, u32), 4>; 4],
    /// Bind rotations of the metacarpals as in the file (their output rotation).
    metacarpals: [Quat; 4],
    /// Thumb base: TH1 = `thumb_frame · Rz(e1) Rx(e2) Rz(e3) · thumb_post`.
    thumb_frame: Quat,
    thumb_post: Quat,
    th2_axis: Vec3,
    th3_axis: Vec3,
    th2_bind: Quat,
    th3_bind: Quat,
    /// The thumb's rotations for each of the tables' class thumb vectors (most handshapes keep
    /// one as it is), by the vector's bits, made once.
    thumbs: HashMap<[u32; 5], [Quat; 3], fnv::FnvBuildHasher>,
}

impl Rig {
    /// `thumbs`: the thumb vectors of the hand tables' classes, whose rotations are made here.
    pub fn new(
        asd: &Asd,
        side: Side,
        limits: &DigitLimits,
        thumbs: &[[f32; 5]],
    ) -> Result<Rig, HandshapeError> {
        let c = side.letter();
        let names = bone_names(side);
        let mut joints = [None; 19];
        for (slot, name) in joints.iter_mut().zip(names) {
            *slot = asd.joint_index(name);
        }
        for (i, name) in names.iter().enumerate() {
            let optional = JOINTS.get(i).is_some_and(|j| j.starts_with("MC"));
            if !optional && joints.get(i).copied().flatten().is_none() {
                return Err(HandshapeError::MissingJoint((*name).to_string()));
            }
        }
        let wrist_name = format!("{c}WRI");
        let wrist = asd
            .joint_index(&wrist_name)
            .ok_or(HandshapeError::MissingJoint(wrist_name))?;
        let m = |q: Quat| if side == Side::Left { mirror_q(q) } else { q };
        let mv = |v: Vec3| if side == Side::Left { mirror_v(v) } else { v };
        let joint = |name: &str| -> Result<(usize, &signcast_avatar::asd::Joint), HandshapeError> {
            asd.joint_index(name)
                .and_then(|i| asd.joints.get(i).map(|j| (i, j)))
                .ok_or_else(|| HandshapeError::MissingJoint(name.to_string()))
        };
        // Position and rotation of a joint's parent frame relative to the wrist (mirrored).
        let chain = |j: usize| -> Result<(Vec3, Quat), HandshapeError> {
            let mut links: Vec<usize> = Vec::new();
            let mut cur = asd.joints.get(j).and_then(|x| x.parent);
            while let Some(p) = cur {
                if p == wrist {
                    let mut pos = Vec3::ZERO;
                    let mut rot = Quat::IDENTITY;
                    for jl in links.iter().rev().filter_map(|&l| asd.joints.get(l)) {
                        pos += rot * mv(jl.position);
                        rot *= m(jl.rotation);
                    }
                    return Ok((pos, rot));
                }
                links.push(p);
                cur = asd.joints.get(p).and_then(|x| x.parent);
            }
            Err(HandshapeError::Geometry(format!(
                "joint {} does not hang below {c}WRI",
                asd.joints.get(j).map_or("?", |x| x.name.as_str())
            )))
        };
        let knuckle = |name: &str| -> Result<Vec3, HandshapeError> {
            let (j, jt) = joint(name)?;
            let (p, r) = chain(j)?;
            Ok(p + r * mv(jt.position))
        };
        let d = knuckle(&format!("{c}IF1"))? - knuckle(&format!("{c}RF1"))?;
        if d.y.hypot(d.z) < 1e-6 {
            return Err(HandshapeError::Geometry(format!(
                "{c}IF1 and {c}RF1 knuckles are not apart across the hand"
            )));
        }
        let hand = Quat::from_rotation_x((-d.y).atan2(d.z));
        let mut fingers = [Finger {
            parent_hand: hand,
            twist0: 0.0,
            hinge: hand,
            hinge_inv: hand.inverse(),
        }; 4];
        let mut metacarpals = [Quat::IDENTITY; 4];
        for (k, code) in ["IF", "MF", "RF", "PF"].iter().enumerate() {
            let (j, jt) = joint(&format!("{c}{code}1"))?;
            let (_, to_parent) = chain(j)?;
            let bind_w = to_parent * m(jt.rotation);
            let twist0 = twist_zyx(hand.inverse() * bind_w * hand);
            if let (Some(f), Some(slot)) = (fingers.get_mut(k), metacarpals.get_mut(k)) {
                let hinge = hand * Quat::from_rotation_x(-twist0);
                *f = Finger {
                    parent_hand: to_parent.inverse() * hand,
                    twist0,
                    hinge,
                    hinge_inv: hinge.inverse(),
                };
                if let Ok((_, mc)) = joint(&format!("{c}MC{}", k + 2)) {
                    *slot = mc.rotation;
                }
            }
        }
        // Thumb: the Euler frame is the hand frame with its axes permuted (x→−y, y→z, z→−x);
        // the constant twist about the bone is the one that gives the bind pose e3 = 0.
        let (th1, th1j) = joint(&format!("{c}TH1"))?;
        let (_, th2j) = joint(&format!("{c}TH2"))?;
        let (_, th3j) = joint(&format!("{c}TH3"))?;
        let (_, th_parent) = chain(th1)?;
        let thumb_frame =
            hand * Quat::from_rotation_z(-FRAC_PI_2) * Quat::from_rotation_x(FRAC_PI_2);
        let x = thumb_frame.inverse() * th_parent * m(th1j.rotation);
        let v = -(x * Vec3::X);
        let t2 = v.z.clamp(-1.0, 1.0).acos();
        let t1 = v.x.atan2(-v.y);
        // The thumb base's parent is the wrist on every known avatar; fold any other parent
        // chain into the frame so that the formula stays a local rotation.
        let thumb_post = Quat::from_rotation_x(-t2) * Quat::from_rotation_z(-t1) * x;
        let thumb_frame = th_parent.inverse() * thumb_frame;
        let th2_bind = m(th2j.rotation);
        let th3_bind = m(th3j.rotation);
        let th2_axis = (thumb_post.inverse() * Vec3::Y).normalize_or_zero();
        let th3_axis = (th2_bind.inverse() * th2_axis).normalize_or_zero();
        let hand_inv = hand.inverse();
        let usual = std::array::from_fn(|k| {
            let (geo, lim) = (&fingers[k], &limits.0[k + 1]);
            let at = |limit: f32, zero: f32, turn: &dyn Fn(f32) -> Quat| {
                Usual(USUAL_BENDS.map(|u| {
                    let b = bend(u, limit, zero);
                    (b.to_bits(), turn(b))
                }))
            };
            [
                at(lim.base, lim.basezero, &|b1| {
                    base_turn(geo, lim, hand_inv, b1, base_reach(b1, lim), 0.0)
                }),
                at(lim.midjoint, lim.midjointzero, &|b| hinge_turn(geo, b)),
                at(lim.endjoint, lim.endjointzero, &|b| hinge_turn(geo, b)),
            ]
        });
        let spread = std::array::from_fn(|k| {
            let (geo, lim) = (&fingers[k], &limits.0[k + 1]);
            let cases = [(0.0, 4), (0.0, 2), (2.0, 4), (2.0, 2)];
            Usual(cases.map(|(u, spread)| {
                let b1 = bend(u, lim.base, lim.basezero);
                let x = base_reach(b1, lim);
                let fan = fan_of(4.0, k.min(spread - 1), spread, lim, x);
                let key = (b1.to_bits(), fan.to_bits());
                (key, base_turn(geo, lim, hand_inv, b1, x, fan))
            }))
        });
        let mut rig = Rig {
            side,
            joints,
            hand,
            fingers,
            limits: limits.clone(),
            usual,
            spread,
            metacarpals,
            thumb_frame,
            thumb_post,
            th2_axis,
            th3_axis,
            th2_bind,
            th3_bind,
            thumbs: HashMap::default(),
        };
        rig.thumbs = thumbs
            .iter()
            .map(|&e| (e.map(f32::to_bits), rig.thumb_turns(e)))
            .collect();
        Ok(rig)
    }

    /// The joint rotations for `p`, in the order of [`JOINTS`], written into `r` (the caller's,
    /// so that the 19 rotations are not copied on their way out).
    pub fn pose_into(&self, p: &ShapeParams, r: &mut [Quat; 19]) {
        *r = [Quat::IDENTITY; 19];
        let limits = &self.limits;
        let hand_inv = self.hand.inverse();
        // Fingers with a spread fan out from the one nearest the thumb (maxsplay) to the one
        // nearest the little finger (minsplay), the others in proportion.
        let spread = p.fingers.iter().filter(|f| f[3] != 0.0).count();
        let mut spread_before = 0;
        for (k, (((f, geo), usual), spread_usual)) in p
            .fingers
            .iter()
            .zip(&self.fingers)
            .zip(&self.usual)
            .zip(&self.spread)
            .enumerate()
        {
            let Some(lim) = limits.0.get(k + 1) else {
                continue;
            };
            let b1 = bend(f[0], lim.base, lim.basezero);
            let b2 = bend(f[1], lim.midjoint, lim.midjointzero);
            let b3 = bend(f[2], lim.endjoint, lim.endjointzero);
            let x = base_reach(b1, lim);
            let fan = if f[3] != 0.0 {
                let i = spread_before;
                spread_before += 1;
                fan_of(f[3], i, spread, lim, x)
            } else {
                0.0
            };
            let base = || base_turn(geo, lim, hand_inv, b1, x, fan);
            let base = if fan == 0.0 {
                usual[0].at(b1.to_bits(), base)
            } else {
                spread_usual.at((b1.to_bits(), fan.to_bits()), base)
            };
            let mid = usual[1].at(b2.to_bits(), || hinge_turn(geo, b2));
            // Both hinges bent alike (a straight finger, most often) turn alike, bit for bit.
            let end = if b3.to_bits() == b2.to_bits() {
                mid
            } else {
                usual[2].at(b3.to_bits(), || hinge_turn(geo, b3))
            };
            let at = 3 + 4 * k;
            if let Some(s) = r.get_mut(at..at + 4) {
                s.copy_from_slice(&[
                    Quat::IDENTITY, // metacarpal, set below
                    base,
                    mid,
                    end,
                ]);
            }
        }
        let thumb = match self.thumbs.get(&p.thumb.map(f32::to_bits)) {
            Some(&turns) => turns,
            None => self.thumb_turns(p.thumb),
        };
        if let Some(s) = r.get_mut(..3) {
            s.copy_from_slice(&thumb);
        }
        if self.side == Side::Left {
            for q in r.iter_mut() {
                *q = mirror_q(*q);
            }
        }
        for (k, mc) in self.metacarpals.iter().enumerate() {
            if let Some(slot) = r.get_mut(3 + 4 * k) {
                *slot = *mc;
            }
        }
    }
}

impl Rig {
    /// The thumb's three joint rotations for its vector `e` (quarter limits).
    fn thumb_turns(&self, e: [f32; 5]) -> [Quat; 3] {
        let th = &self.limits.0[0];
        let unit = |v: f32, lim: f32| v * lim / 4.0;
        let th1 = self.thumb_frame
            * Quat::from_rotation_z(unit(e[0], th.base))
            * Quat::from_rotation_x(unit(e[1], th.base))
            * Quat::from_rotation_z(unit(e[2], th.base))
            * self.thumb_post;
        [
            th1.normalize(),
            (Quat::from_axis_angle(self.th2_axis, unit(e[3], th.midjoint)) * self.th2_bind)
                .normalize(),
            (Quat::from_axis_angle(self.th3_axis, unit(e[4], th.endjoint)) * self.th3_bind)
                .normalize(),
        ]
    }
}

/// How far a finger's base is bent, 0 (straight) to 1 (at its limit).
fn base_reach(b1: f32, lim: &FingerLimits) -> f32 {
    if lim.base > 0.0 {
        (b1 / lim.base).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The fan of the `i`th of `spread` fingers spread by `units` with its base `x` of the way to its
/// limit: the one nearest the thumb by `maxsplay`, the one nearest the little finger by
/// `minsplay`, the others in proportion, less as the finger bends.
fn fan_of(units: f32, i: usize, spread: usize, lim: &FingerLimits, x: f32) -> f32 {
    let frac = if spread > 1 {
        i as f32 / (spread - 1) as f32
    } else {
        0.0
    };
    units / 4.0 * ((1.0 - frac) * lim.maxsplay + frac * lim.minsplay) * (1.0 - x)
}

/// A finger's base joint bent by `b1` (`x` of the way to its limit) and fanned by `fan`.
fn base_turn(geo: &Finger, lim: &FingerLimits, hand_inv: Quat, b1: f32, x: f32, fan: f32) -> Quat {
    let flat = lim.flatsplay.unwrap_or(0.0);
    let fist = lim.fistsplay.unwrap_or(flat);
    let fist_twist = lim.fisttwist.unwrap_or(0.0);
    // A finger without fist twist (anna's middle and ring) neither bulges nor twists as
    // it bends: no sine and no twist curve to work out for it.
    let (bulge, twist) = if fist_twist != 0.0 {
        (
            TWIST_SPLAY * fist_twist * (2.0 * b1).sin(),
            geo.twist0 - 2.0 * fist_twist * twist_curve(x),
        )
    } else {
        (0.0, geo.twist0)
    };
    let splay = flat + (fist - flat) * x + bulge;
    // No fan (most fingers) turns by (0, ∓0, 0, 1), whose product with the bend is the
    // bend bit for bit: the turn is left out, and with it a sine and a product.
    let fanned = if fan != 0.0 {
        Quat::from_rotation_y(-fan) * Quat::from_rotation_z(b1)
    } else {
        Quat::from_rotation_z(b1)
    };
    let in_hand = fanned * Quat::from_rotation_y(-splay) * Quat::from_rotation_x(twist);
    (geo.parent_hand * in_hand * hand_inv).normalize()
}

/// A finger's middle or end joint bent by `b` about its hinge.
fn hinge_turn(geo: &Finger, b: f32) -> Quat {
    (geo.hinge * Quat::from_rotation_z(b) * geo.hinge_inv).normalize()
}

/// Bend in radians of `units` quarter-limits from the flat-hand bend `zero`.
fn bend(units: f32, limit: f32, zero: f32) -> f32 {
    zero + units * (limit - zero) / 4.0
}

/// The limits of the five digits (thumb first), looked up once per avatar.
#[derive(Debug, Clone)]
pub(crate) struct DigitLimits(pub [FingerLimits; 5]);

impl DigitLimits {
    pub fn new(tables: &HandTables) -> Self {
        DigitLimits([1, 2, 3, 4, 5].map(|digit| limits(tables, digit)))
    }
}

/// A digit's limits; a digit the tables lack gets the plain right-angle limits with no
/// splay (the engine too has built-in defaults, avatar-files.md §2.1).
fn limits(tables: &HandTables, digit: u8) -> FingerLimits {
    tables
        .finger_limits(digit)
        .cloned()
        .unwrap_or(FingerLimits {
            digit,
            base: FRAC_PI_2,
            midjoint: FRAC_PI_2,
            endjoint: FRAC_PI_2,
            basezero: 0.0,
            midjointzero: 0.0,
            endjointzero: 0.0,
            minsplay: 0.0,
            maxsplay: 0.0,
            flatsplay: None,
            fistsplay: None,
            fisttwist: None,
        })
}
