//! Arm inverse kinematics: clavicle, shoulder, elbow and wrist rotations that put the wrist
//! joint at a target with the hand in a given world orientation, with a natural elbow (down,
//! slightly out and back), the reach kept inside the arm's length, and the clavicle helping
//! with targets near the shoulder and far from it as config's `bodyconstraints` ask.

use glam::{Mat3, Quat, Vec3};

use crate::skeleton::{Arm, Hand, Skeleton, World};

/// Local rotations of one arm's driven joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPose {
    pub clavicle: Quat,
    pub upper: Quat,
    pub lower: Quat,
    pub wrist: Quat,
}

impl ArmPose {
    /// Puts these rotations into `local`, the local rotations of every joint, at `arm`'s
    /// driven joints.
    pub fn set(&self, arm: &Arm, local: &mut [Quat]) {
        local[arm.clavicle] = self.clavicle;
        local[arm.upper] = self.upper;
        local[arm.lower] = self.lower;
        local[arm.wrist] = self.wrist;
    }
}

/// What config's `bodyconstraints` say about the arm's reach (fractions of full reach and
/// radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Beyond this fraction of full reach the clavicle turns the shoulder towards the target
    /// (`reachFar`).
    pub far: f32,
    /// Shortest shoulder-to-wrist distance kept (`reachNearHard`), and the multiple of it
    /// within which the clavicle pulls the shoulder away from the target (`reachNearSoft`).
    pub near_hard: f32,
    pub near_soft: f32,
    /// Largest clavicle turns (`maxScAngleUp`, `…Down`, `…Fwd`, `…Back`).
    pub up: f32,
    pub down: f32,
    pub forward: f32,
    pub back: f32,
    /// Smallest exterior elbow angle: how straight the arm may get (`elbow_max_straightness`).
    pub elbow_straightness: f32,
}

/// COMMON's values.
impl Default for Reach {
    fn default() -> Self {
        Self {
            far: 0.8,
            near_hard: 0.16,
            near_soft: 2.0,
            up: 0.6,
            down: 0.02,
            forward: 0.6,
            back: 0.6,
            elbow_straightness: 0.25,
        }
    }
}

impl Reach {
    pub fn from_config(c: &signcast_avatar::config::BodyConstraints) -> Self {
        Self {
            far: c.reach_far,
            near_hard: c.reach_near_hard,
            near_soft: c.reach_near_soft.max(1.0),
            up: c.max_sc_angle_up,
            down: c.max_sc_angle_down,
            forward: c.max_sc_angle_fwd,
            back: c.max_sc_angle_back,
            elbow_straightness: c.elbow_max_straightness,
        }
    }
}

/// How far the clavicle moves the shoulder towards a target beyond `reachFar`, per metre the
/// target lies beyond it (fitted to Animgen's shoulder on the corpus: 0.7 cm at 85 % of the
/// reach, 1.4 cm at 90 %, where the down limit starts to hold it back). Not in config.
const FAR_SHOULDER_SHARE: f32 = 0.22;

/// Solves the arm of `hand` so that its wrist joint reaches `wrist_target` (clamped to the
/// reachable shell) and the hand has world rotation `hand_rot`. `rest` is the world of the
/// body with the clavicles at rest.
pub fn solve(
    sk: &Skeleton,
    rest: &World,
    reach: &Reach,
    hand: Hand,
    wrist_target: Vec3,
    hand_rot: Quat,
) -> ArmPose {
    Prepared::new(sk, rest, reach, hand).solve(wrist_target, hand_rot)
}

/// What [`solve`] needs of one arm that does not change between targets, worked out once
/// (keying solves every arm at every key).
#[derive(Debug, Clone, Copy)]
pub struct Prepared {
    shoulder: Vec3,
    clavicle: Clavicle,
    upper_len: f32,
    fore_len: f32,
    /// The upper arm's length squared, and less the forearm's squared (the triangle's sides).
    upper_sq: f32,
    sq_diff: f32,
    /// The clamp of the shoulder-to-wrist distance (NEAR and FAR of the reach, and never
    /// folded to the triangle's degenerate side).
    near: f32,
    far: f32,
    pole: Vec3,
    /// World rotations of the upper arm and forearm relative to the arm-plane frame, and the
    /// elbow's local rotation, each a turn about the hinge.
    upper: HingeTurn,
    lower: HingeTurn,
    bend: HingeTurn,
}

/// A rotation `before · ry(θ) · after` with `ry` the turn about the local y axis (the hinge):
/// linear in ry's two components (cos θ/2, sin θ/2), so two quaternions made once give it.
#[derive(Debug, Clone, Copy)]
struct HingeTurn {
    cos: Quat,
    sin: Quat,
}

impl HingeTurn {
    /// `ry(θ) · after`: the sin part is j · after, a permutation of its components.
    fn then(after: Quat) -> Self {
        Self {
            cos: after,
            sin: Quat::from_xyzw(after.z, after.w, -after.x, -after.y),
        }
    }

    /// `before · ry(θ) · after`.
    fn between(before: Quat, after: Quat) -> Self {
        let turn = Self::then(after);
        Self {
            cos: before * turn.cos,
            sin: before * turn.sin,
        }
    }

    /// The rotation at the half angle whose (cos, sin) is `half`.
    fn at(&self, half: (f32, f32)) -> Quat {
        self.cos * half.0 + self.sin * half.1
    }
}

/// The clavicle at rest and how far it may turn: it turns the shoulder about the clavicle's
/// root (the sternoclavicular joint), measured as elevation and azimuth of the root-to-shoulder
/// direction in the body's frame.
#[derive(Debug, Clone, Copy)]
struct Clavicle {
    root: Vec3,
    /// Root to shoulder at rest, its direction, and its direction angles.
    arm: Vec3,
    arm_dir: Vec3,
    elevation: f32,
    azimuth: f32,
    outward: f32,
    /// World rotation at rest and its inverse, its parent's inverse, and its local rotation
    /// at rest.
    rest: Quat,
    rest_inv: Quat,
    parent_inv: Quat,
    bind: Quat,
    /// Shoulder-to-wrist distances (metres) within which the shoulder is pulled away, and
    /// beyond which it turns towards the target.
    pull_within: f32,
    turn_beyond: f32,
    /// Turn limits (radians): up, down, forward, back.
    limits: [f32; 4],
}

impl Clavicle {
    fn new(sk: &Skeleton, rest: &World, reach: &Reach, hand: Hand, full: f32) -> Self {
        let arm = &sk.arms[hand.index()];
        let root = rest.pos[arm.clavicle];
        let to_shoulder = rest.pos[arm.upper] - root;
        let outward = hand.outward();
        let (elevation, azimuth) = direction_angles(to_shoulder, outward);
        let parent_inv =
            sk.parents[arm.clavicle].map_or(Quat::IDENTITY, |p| rest.rot[p].conjugate());
        Self {
            root,
            arm: to_shoulder,
            arm_dir: to_shoulder.normalize(),
            elevation,
            azimuth,
            outward,
            rest: rest.rot[arm.clavicle],
            rest_inv: rest.rot[arm.clavicle].conjugate(),
            parent_inv,
            bind: sk.bind[arm.clavicle],
            pull_within: reach.near_soft * reach.near_hard * full,
            turn_beyond: reach.far * full,
            limits: [reach.up, reach.down, reach.forward, reach.back].map(|a| a.max(0.0)),
        }
    }

    /// The clavicle's world turn for a wrist target `d` from the resting shoulder (`dist` its
    /// length), or `None` where it stays at rest. Near the shoulder it pulls the shoulder
    /// straight away from the target until the target is `pull_within` off; far out it turns
    /// the shoulder towards the target by a share of the distance beyond `turn_beyond`, and
    /// by what the arm cannot reach (`reachable`). The turn keeps its direction and is scaled
    /// down to stay inside every limit (Animgen's shoulder drops 0.4 cm, the 0.02 rad down
    /// limit, where more would be needed, and moves that much less in the other directions).
    fn turn(&self, d: Vec3, dist: f32, reachable: f32) -> Option<Quat> {
        let shift = if dist < self.pull_within {
            let away = if dist > 1e-6 { -d / dist } else { Vec3::NEG_Z };
            away * (self.pull_within - dist)
        } else if dist > self.turn_beyond {
            let beyond =
                FAR_SHOULDER_SHARE * (dist - self.turn_beyond) + (dist - reachable).max(0.0);
            d / dist * beyond
        } else {
            return None;
        };
        let (elevation, azimuth) = direction_angles(self.arm + shift, self.outward);
        let (up, side) = (elevation - self.elevation, azimuth - self.azimuth);
        let [max_up, max_down, max_fwd, max_back] = self.limits;
        let limit = |a: f32, pos: f32, neg: f32| {
            let m = if a >= 0.0 { pos } else { neg };
            if a.abs() > m { m / a.abs() } else { 1.0 }
        };
        let k = limit(up, max_up, max_down).min(limit(side, max_fwd, max_back));
        let to = direction(
            self.elevation + k * up,
            self.azimuth + k * side,
            self.outward,
        );
        Some(Quat::from_rotation_arc(self.arm_dir, to))
    }
}

/// Elevation (up from level) and azimuth (forward from straight out to the `outward` side) of
/// `v`, radians.
fn direction_angles(v: Vec3, outward: f32) -> (f32, f32) {
    let level = Vec3::new(v.x, 0.0, v.z).length();
    (v.y.atan2(level), v.z.atan2(outward * v.x))
}

/// The unit direction of [`direction_angles`].
fn direction(elevation: f32, azimuth: f32, outward: f32) -> Vec3 {
    let (se, ce) = elevation.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    Vec3::new(outward * ce * ca, se, ce * sa)
}

/// The rotation of a bone's local frame (axis, hinge, axis × hinge).
fn local_frame(axis: Vec3, hinge: Vec3) -> Quat {
    let h = (hinge - axis * hinge.dot(axis)).normalize_or_zero();
    Quat::from_mat3(&Mat3::from_cols(axis, h, axis.cross(h)))
}

impl Prepared {
    /// The constants of `hand`'s arm (`rest` as for [`solve`]).
    pub fn new(sk: &Skeleton, rest: &World, reach: &Reach, hand: Hand) -> Self {
        let arm = &sk.arms[hand.index()];
        let (a, b) = (arm.upper_len, arm.fore_len);
        let full = a + b;
        let upper = local_frame(arm_axis(sk, arm.lower), arm.hinge_upper);
        let lower = local_frame(arm_axis(sk, arm.wrist), arm.hinge_lower);
        // The straightest elbow allowed: the exterior angle never below elbow_max_straightness.
        let straight = (a * a + b * b + 2.0 * a * b * reach.elbow_straightness.cos())
            .max(0.0)
            .sqrt();
        Self {
            shoulder: rest.pos[arm.upper],
            clavicle: Clavicle::new(sk, rest, reach, hand, full),
            upper_len: a,
            fore_len: b,
            upper_sq: a * a,
            sq_diff: a * a - b * b,
            near: ((a - b).abs() + 1e-3).max(reach.near_hard * full),
            far: straight.min(full),
            pole: elbow_pole(hand),
            upper: HingeTurn::then(upper.conjugate()),
            lower: HingeTurn::then(lower.conjugate()),
            bend: HingeTurn::between(upper, lower.conjugate()),
        }
    }

    /// [`solve`] for this arm.
    ///
    /// The arm lies in the plane of u (shoulder to wrist) and p (towards the pole), with hinge
    /// n = p × u; in the frame B = (u, n, u × n) the upper arm is B turned by −α about n and
    /// the forearm B turned by β (α, β the triangle's angles at shoulder and wrist), so each
    /// bone's world rotation is B's quaternion times a [`HingeTurn`], and the elbow's local
    /// rotation, the turn by α + β, does not depend on B at all. n is the plane's normal
    /// however straight the arm, so no straight-arm case is needed.
    pub fn solve(&self, wrist_target: Vec3, hand_rot: Quat) -> ArmPose {
        self.reach(wrist_target).turn_hand(hand_rot)
    }

    /// The arm up to the forearm for `wrist_target`: all of [`Prepared::solve`] but the hand.
    fn reach(&self, wrist_target: Vec3) -> Reached {
        let (a, b) = (self.upper_len, self.fore_len);
        let d = wrist_target - self.shoulder;
        let dist = d.length();
        let c = &self.clavicle;
        // With the clavicle turned, the shoulder and so the target's direction and distance
        // from it move too.
        let (clavicle_inv, clavicle, d, dist) = match c.turn(d, dist, self.far) {
            None => (c.rest_inv, c.bind, d, dist),
            Some(turn) => {
                let world = turn * c.rest;
                let local = (c.parent_inv * world).normalize();
                let d = wrist_target - (c.root + turn * c.arm);
                (world.conjugate(), local, d, d.length())
            }
        };
        // A target at the shoulder: reach straight down, as near as allowed.
        let (u, dist) = if dist < 1e-6 {
            (Vec3::NEG_Y, self.near)
        } else {
            (d / dist, dist)
        };
        // Not `clamp`: it panics when near > far, which an avatar with a forearm almost
        // nothing long gives.
        let dist = dist.max(self.near).min(self.far);
        let x = (self.sq_diff + dist * dist) / (2.0 * dist);
        let r = (self.upper_sq - x * x).max(0.0).sqrt();
        let p = pole_side(u, self.pole);
        let n = p.cross(u);
        let frame = Quat::from_rotation_axes(u, n, u.cross(n));
        let at_shoulder = half_angle(x, r, a);
        let at_wrist = half_angle(dist - x, r, b);
        let (upper_world, upper_flip) =
            signed_as_from_mat3(frame * self.upper.at((at_shoulder.0, -at_shoulder.1)));
        let (lower_world, lower_flip) = signed_as_from_mat3(frame * self.lower.at(at_wrist));
        let bend = self.bend.at(half_angle_sum(at_shoulder, at_wrist));
        let bend = if upper_flip == lower_flip {
            bend
        } else {
            -bend
        };
        // Unit to rounding already; normalised so that chains of them stay unit to an ulp
        // (a world rotation a few ulps short is 1e-3 rad off through acos).
        Reached {
            clavicle,
            upper: (clavicle_inv * upper_world).normalize(),
            lower: bend.normalize(),
            lower_inv: lower_world.conjugate(),
        }
    }
}

/// An arm solved for a wrist target ([`Prepared::reach`]), the forearm's world rotation
/// inverted for the hand's.
#[derive(Debug, Clone, Copy)]
struct Reached {
    clavicle: Quat,
    upper: Quat,
    lower: Quat,
    lower_inv: Quat,
}

impl Reached {
    /// The arm with the hand in world rotation `hand_rot`.
    fn turn_hand(&self, hand_rot: Quat) -> ArmPose {
        self.with_wrist((self.lower_inv * hand_rot).normalize())
    }

    /// The arm with the wrist's local rotation `wrist`.
    fn with_wrist(&self, wrist: Quat) -> ArmPose {
        ArmPose {
            clavicle: self.clavicle,
            upper: self.upper,
            lower: self.lower,
            wrist,
        }
    }
}

/// The unit direction across `u` (unit) towards the elbow's `pole`, or towards −z where the
/// pole is along `u`.
fn pole_side(u: Vec3, pole: Vec3) -> Vec3 {
    let perp = pole - u * pole.dot(u);
    let len = perp.length();
    if len < 1e-4 {
        (Vec3::NEG_Z - u * (-u.z)).normalize_or_zero()
    } else {
        perp / len
    }
}

/// (cos, sin) of half the triangle angle θ between sides `hyp` and the one `adj` is
/// measured along, with `opp` the height: (1 + cos θ, sin θ) = 2 cos θ/2 (cos θ/2, sin θ/2),
/// and (hyp + adj, opp) is that times `hyp`.
fn half_angle(adj: f32, opp: f32, hyp: f32) -> (f32, f32) {
    let c = hyp + adj;
    let k = (c * c + opp * opp).sqrt().recip();
    (c * k, opp * k)
}

/// (cos, sin) of the sum of two half angles given by their (cos, sin).
fn half_angle_sum(p: (f32, f32), q: (f32, f32)) -> (f32, f32) {
    (p.0 * q.0 - p.1 * q.1, p.1 * q.0 + p.0 * q.1)
}

/// `q` or `−q`, the one `Quat::from_mat3` gives for q's rotation (it makes positive the
/// component its branch solves for: x or y where x² + y² ≥ ½, else z or w, the larger of
/// each pair), with whether it flipped; keeps the keys' signs those of the matrix solve.
fn signed_as_from_mat3(q: Quat) -> (Quat, bool) {
    let (x2, y2, z2, w2) = (q.x * q.x, q.y * q.y, q.z * q.z, q.w * q.w);
    let lead = if x2 + y2 >= z2 + w2 {
        if x2 >= y2 { q.x } else { q.y }
    } else if z2 >= w2 {
        q.z
    } else {
        q.w
    };
    if lead < 0.0 { (-q, true) } else { (q, false) }
}

/// A [`Prepared`] arm solved target after target, as keying does: a target that repeats the
/// last one (a hand held still, the rest before a sign, a handshape change in place — a sixth
/// of the corpus's keys) gives the last pose again without solving, and one that only turns
/// the hand (a tenth of the solves: wrist motions, turns in place) solves the hand alone.
#[derive(Debug, Clone, Copy)]
pub struct Held {
    arm: Prepared,
    /// The last target, its arm, the hand's rotation and the wrist's local rotation for it
    /// (the rest of the pose is the arm's: not stored twice at every solve).
    last: Option<(Vec3, Reached, Quat, Quat)>,
}

impl Held {
    pub fn new(arm: Prepared) -> Self {
        Self { arm, last: None }
    }

    /// [`Prepared::solve`]: the last pose when the target repeats exactly, the last arm with
    /// the hand turned when only the hand's rotation changes.
    pub fn solve(&mut self, wrist_target: Vec3, hand_rot: Quat) -> ArmPose {
        let reached = match self.last {
            Some((w, reached, r, wrist)) if w == wrist_target => {
                if r == hand_rot {
                    return reached.with_wrist(wrist);
                }
                reached
            }
            _ => self.arm.reach(wrist_target),
        };
        let pose = reached.turn_hand(hand_rot);
        self.last = Some((wrist_target, reached, hand_rot, pose.wrist));
        pose
    }
}

/// Where the elbow prefers to point: down, a little outwards and backwards.
fn elbow_pole(hand: Hand) -> Vec3 {
    Vec3::new(0.35 * hand.outward(), -1.0, -0.25).normalize()
}

/// The bone's axis in its parent's frame (the child joint's offset direction).
fn arm_axis(sk: &Skeleton, child: usize) -> Vec3 {
    let v = sk.offsets[child].normalize_or_zero();
    if v == Vec3::ZERO { Vec3::X } else { v }
}

/// The wrist position an arm pose gives (forward kinematics of the driven chain).
pub fn wrist_position(sk: &Skeleton, rest: &World, arm: &Arm, pose: &ArmPose) -> Vec3 {
    let parent = sk.parents[arm.clavicle].map_or(Quat::IDENTITY, |p| rest.rot[p]);
    let rc = parent * pose.clavicle;
    let shoulder = rest.pos[arm.clavicle] + rc * sk.offsets[arm.upper];
    let ru = rc * pose.upper;
    let elbow = shoulder + ru * sk.offsets[arm.lower];
    let rl = ru * pose.lower;
    elbow + rl * sk.offsets[arm.wrist]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Solving target after target gives what solving each afresh gives, when targets repeat,
    /// change, come back, and when only the hand rotation changes.
    #[test]
    fn held_solves_give_the_pose_of_fresh_solves() {
        let sk = crate::testing::tiny_skeleton();
        let rest = sk.world(&sk.bind);
        let prepared = Prepared::new(&sk, &rest, &Reach::default(), Hand::Dominant);
        let mut held = Held::new(prepared);
        let shoulder = rest.pos[sk.arms[0].upper];
        let (a, b) = (
            shoulder + Vec3::new(0.1, -0.3, 0.3),
            shoulder + Vec3::new(-0.1, 0.1, 0.35),
        );
        let (r, s) = (Quat::from_rotation_y(0.7), Quat::from_rotation_x(-0.4));
        for (target, rot) in [
            (a, r),
            (a, r),
            (b, r),
            (b, r),
            (b, s),
            (a, r),
            (a, s),
            (a, s),
        ] {
            assert_eq!(
                held.solve(target, rot),
                prepared.solve(target, rot),
                "{target} {rot}"
            );
        }
    }

    /// The solved bones lie along the arm triangle in the plane of the target and the elbow
    /// pole, turning about one hinge normal to it, for targets inside, beyond and short of the
    /// reach, and at the shoulder itself (straight down, as near as allowed).
    #[test]
    fn solved_bones_follow_the_arm_plane_about_one_hinge() {
        let sk = crate::testing::tiny_skeleton();
        let rest = sk.world(&sk.bind);
        let arm = &sk.arms[0];
        // A clavicle that cannot turn, so that the shoulder stays where it rests.
        let fixed = Reach {
            up: 0.0,
            down: 0.0,
            forward: 0.0,
            back: 0.0,
            ..Reach::default()
        };
        let prepared = Prepared::new(&sk, &rest, &fixed, Hand::Dominant);
        let shoulder = prepared.shoulder;
        for offset in [
            Vec3::new(0.1, -0.3, 0.3),
            Vec3::new(-0.1, 0.1, 0.35),
            Vec3::new(0.0, -2.0, 0.1),
            Vec3::new(0.01, 0.0, 0.01),
            Vec3::ZERO,
        ] {
            let pose = prepared.solve(shoulder + offset, Quat::IDENTITY);
            let ru = rest.rot[arm.clavicle] * pose.upper;
            let rl = ru * pose.lower;
            let elbow = shoulder + ru * sk.offsets[arm.lower];
            let wrist = elbow + rl * sk.offsets[arm.wrist];
            let u = if offset == Vec3::ZERO {
                Vec3::NEG_Y
            } else {
                offset.normalize()
            };
            let reach = (wrist - shoulder).dot(u);
            assert!((wrist - shoulder - u * reach).length() < 1e-5, "{offset}");
            assert!(reach >= prepared.near - 1e-5 && reach <= prepared.far + 1e-5);
            let hinge = ru * arm.hinge_upper;
            assert!((rl * arm.hinge_lower - hinge).length() < 1e-5, "{offset}");
            let normal = prepared.pole.cross(u).normalize();
            assert!(
                (hinge - normal).length() < 1e-5,
                "{offset}: {hinge} {normal}"
            );
            assert!((elbow - shoulder).dot(normal).abs() < 1e-5, "{offset}");
        }
    }

    /// The solved shoulder and wrist (forward kinematics of the whole pose, clavicle included).
    fn shoulder_and_wrist(sk: &Skeleton, pose: &ArmPose) -> (Vec3, Vec3) {
        let arm = &sk.arms[0];
        let mut local = sk.bind.clone();
        pose.set(arm, &mut local);
        let w = sk.world(&local);
        (w.pos[arm.upper], w.pos[arm.wrist])
    }

    /// Config's reach rules for the clavicle: at rest in the middle of the reach (bit for bit
    /// the bind rotation); a target near the shoulder pulls the shoulder away from it, the
    /// drop kept within the 0.02 rad down limit; a target beyond the arm's reach is reached,
    /// the shoulder turned towards it. The wrist reaches every target.
    #[test]
    fn the_clavicle_helps_near_and_far_targets_within_its_limits() {
        let sk = crate::testing::tiny_skeleton();
        let rest = sk.world(&sk.bind);
        let arm = &sk.arms[0];
        let reach = Reach::default();
        let prepared = Prepared::new(&sk, &rest, &reach, Hand::Dominant);
        let shoulder = rest.pos[arm.upper];
        let full = arm.upper_len + arm.fore_len;
        let clavicle_len = sk.offsets[arm.upper].length();

        let middle = prepared.solve(shoulder + Vec3::new(0.05, -0.2, 0.25), Quat::IDENTITY);
        assert_eq!(middle.clavicle, sk.bind[arm.clavicle]);

        // In front of the shoulder and a little below it: pulled back (and up, away from it).
        let near = shoulder + Vec3::new(0.0, -0.03, 0.06);
        let pose = prepared.solve(near, Quat::IDENTITY);
        let (s, w) = shoulder_and_wrist(&sk, &pose);
        assert!(
            (w - near).length() < 1e-3,
            "near target missed: {w} for {near}"
        );
        assert!(s.z < shoulder.z - 0.01, "shoulder not pulled back: {s}");
        assert!((near - s).length() > (near - shoulder).length() + 0.01);
        // Above the shoulder: pulling away from it would drop the shoulder; the drop is held
        // at the down limit.
        let above = shoulder + Vec3::new(0.0, 0.1, 0.03);
        let (s, w) = shoulder_and_wrist(&sk, &prepared.solve(above, Quat::IDENTITY));
        assert!((w - above).length() < 1e-3, "target above missed: {w}");
        assert!(
            s.y > shoulder.y - clavicle_len * reach.down.sin() - 1e-4,
            "shoulder dropped past the limit: {s}"
        );

        let far = shoulder + Vec3::new(0.0, 0.0, 1.05 * full);
        let (s, w) = shoulder_and_wrist(&sk, &prepared.solve(far, Quat::IDENTITY));
        assert!(
            (w - far).length() < 1e-3,
            "far target missed: {w} for {far}"
        );
        assert!(
            s.z > shoulder.z + 0.05 * full * 0.9,
            "shoulder not forward: {s}"
        );
    }

    /// An avatar whose forearm is almost nothing long (the near limit past the far one) is
    /// solved, not a panic.
    #[test]
    fn a_forearm_of_no_length_is_solved() {
        let mut asd = crate::testing::tiny_asd();
        for j in &mut asd.joints {
            if j.name.ends_with("WRI") {
                j.position = Vec3::new(0.0, 0.0, 1e-3);
            }
        }
        let sk = Skeleton::from_asd(&asd).unwrap();
        let rest = sk.world(&sk.bind);
        let arm = Prepared::new(&sk, &rest, &Reach::default(), Hand::Dominant);
        let pose = arm.solve(
            rest.pos[sk.arms[0].upper] + Vec3::new(0.1, -0.2, 0.2),
            Quat::IDENTITY,
        );
        assert!(pose.upper.is_finite() && pose.lower.is_finite() && pose.wrist.is_finite());
    }
}
