//! Arm inverse kinematics: shoulder, elbow and wrist rotations that put the wrist joint at a
//! target with the hand in a given world orientation, with a natural elbow (down, slightly out
//! and back) and the reach kept inside the arm's length.

use glam::{Mat3, Quat, Vec3};

use crate::skeleton::{Arm, Hand, Skeleton, World};

/// Local rotations of one arm's driven joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPose {
    pub upper: Quat,
    pub lower: Quat,
    pub wrist: Quat,
}

/// Shortest shoulder-to-wrist distance kept, as a fraction of full reach (config
/// `reachNearHard`), and the largest (an elbow never locks fully straight).
const NEAR: f32 = 0.16;
const FAR: f32 = 0.995;

/// Solves the arm of `hand` so that its wrist joint reaches `wrist_target` (clamped to the
/// reachable shell) and the hand has world rotation `hand_rot`. `rest` is the world of the
/// body with the clavicles at rest.
pub fn solve(
    sk: &Skeleton,
    rest: &World,
    hand: Hand,
    wrist_target: Vec3,
    hand_rot: Quat,
) -> ArmPose {
    Prepared::new(sk, rest, hand).solve(wrist_target, hand_rot)
}

/// What [`solve`] needs of one arm that does not change between targets, worked out once
/// (keying solves every arm at every key).
#[derive(Debug, Clone, Copy)]
pub struct Prepared {
    shoulder: Vec3,
    clavicle_rot: Quat,
    upper_len: f32,
    fore_len: f32,
    pole: Vec3,
    upper: Frame,
    lower: Frame,
}

/// A bone's frame matrix of its local (axis, hinge) pair, transposed.
#[derive(Debug, Clone, Copy)]
struct Frame {
    local_t: Mat3,
}

impl Frame {
    fn new(axis: Vec3, hinge: Vec3) -> Self {
        let h = (hinge - axis * hinge.dot(axis)).normalize_or_zero();
        let local = Mat3::from_cols(axis, h, axis.cross(h));
        Self {
            local_t: local.transpose(),
        }
    }
}

impl Prepared {
    /// The constants of `hand`'s arm (`rest` as for [`solve`]).
    pub fn new(sk: &Skeleton, rest: &World, hand: Hand) -> Self {
        let arm = &sk.arms[hand.index()];
        Self {
            shoulder: rest.pos[arm.upper],
            clavicle_rot: rest.rot[arm.clavicle],
            upper_len: arm.upper_len,
            fore_len: arm.fore_len,
            pole: elbow_pole(hand),
            upper: Frame::new(arm_axis(sk, arm.lower), arm.hinge_upper),
            lower: Frame::new(arm_axis(sk, arm.wrist), arm.hinge_lower),
        }
    }

    /// [`solve`] for this arm.
    pub fn solve(&self, wrist_target: Vec3, hand_rot: Quat) -> ArmPose {
        let shoulder = self.shoulder;
        let clavicle_rot = self.clavicle_rot;
        let (a, b) = (self.upper_len, self.fore_len);
        let mut d = wrist_target - shoulder;
        let reach = a + b;
        let min = ((a - b).abs() + 1e-3).max(NEAR * reach);
        let mut dist = d.length();
        if dist < 1e-6 {
            d = Vec3::new(0.0, -1.0, 0.0);
            dist = min;
        }
        let dist_c = dist.clamp(min, FAR * reach);
        let u = d / dist;
        let x = (a * a - b * b + dist_c * dist_c) / (2.0 * dist_c);
        let r = (a * a - x * x).max(0.0).sqrt();
        let pole = self.pole;
        let mut perp = pole - u * pole.dot(u);
        if perp.length() < 1e-4 {
            perp = Vec3::NEG_Z - u * (-u.z);
        }
        let perp = perp.normalize_or_zero();
        let elbow = shoulder + u * x + perp * r;
        let wrist = shoulder + u * dist_c;
        let ud = (elbow - shoulder).normalize_or_zero();
        let fd = (wrist - elbow).normalize_or_zero();
        let mut n = ud.cross(fd);
        // n = ud × fd is already perpendicular to both bones; only the straight-arm fallback
        // (ud × perp) has to be made perpendicular to the forearm.
        let straight = n.length() < 1e-4;
        if straight {
            n = ud.cross(perp);
        }
        let n = n.normalize_or_zero();
        let upper_world = frame_rotation_prepared(&self.upper, ud, n);
        let lower_world = if straight {
            frame_rotation_prepared(&self.lower, fd, (n - fd * n.dot(fd)).normalize_or_zero())
        } else {
            frame_rotation_prepared(&self.lower, fd, n)
        };
        ArmPose {
            upper: (clavicle_rot.inverse() * upper_world).normalize(),
            lower: (upper_world.inverse() * lower_world).normalize(),
            wrist: (lower_world.inverse() * hand_rot).normalize(),
        }
    }
}

/// A [`Prepared`] arm solved target after target, as keying does: a target that repeats the
/// last one (a hand held still, the rest before a sign, a handshape change in place — a sixth
/// of the corpus's keys) gives the last pose again without solving.
#[derive(Debug, Clone, Copy)]
pub struct Held {
    arm: Prepared,
    last: Option<(Vec3, Quat, ArmPose)>,
}

impl Held {
    pub fn new(arm: Prepared) -> Self {
        Self { arm, last: None }
    }

    /// [`Prepared::solve`], or the last pose when the target repeats exactly.
    pub fn solve(&mut self, wrist_target: Vec3, hand_rot: Quat) -> ArmPose {
        if let Some((w, r, pose)) = self.last
            && w == wrist_target
            && r == hand_rot
        {
            return pose;
        }
        let pose = self.arm.solve(wrist_target, hand_rot);
        self.last = Some((wrist_target, hand_rot, pose));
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

/// The rotation taking the local pair (axis, hinge) of `local` to the world pair
/// (axis_w, hinge_w), both unit and perpendicular. Not normalised: [`Prepared::solve`]
/// normalises what it makes of it.
fn frame_rotation_prepared(local: &Frame, axis_w: Vec3, hinge_w: Vec3) -> Quat {
    let world = Mat3::from_cols(axis_w, hinge_w, axis_w.cross(hinge_w));
    Quat::from_mat3(&(world * local.local_t))
}

/// The wrist position an arm pose gives (forward kinematics of the driven chain).
pub fn wrist_position(sk: &Skeleton, rest: &World, arm: &Arm, pose: &ArmPose) -> Vec3 {
    let ru = rest.rot[arm.clavicle] * pose.upper;
    let elbow = rest.pos[arm.upper] + ru * sk.offsets[arm.lower];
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
        let prepared = Prepared::new(&sk, &rest, Hand::Dominant);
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
}
