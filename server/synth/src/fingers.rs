//! The bridge to [`crate::handshape`]: finger-joint rotations of one hand for a hand
//! configuration, in the order of [`crate::skeleton::Arm::fingers`].

use glam::Quat;
use signcast_sigml::document::HandConfig;

use crate::handshape::{Hands, Side};
use crate::skeleton::{Hand, Skeleton};

/// Gives finger rotations for hand configurations.
#[derive(Debug, Clone)]
pub struct FingerShaper {
    /// Rest rotations of each hand's finger joints (the wait gesture's handshape, or the bind
    /// pose without hand tables).
    rest: [Vec<Quat>; 2],
    hands: Option<Hands>,
    /// For each hand, the position in `Arm::fingers` of each of the 19 handshape joints.
    slots: [Vec<(usize, usize)>; 2],
}

fn side(hand: Hand) -> Side {
    match hand {
        Hand::Dominant => Side::Right,
        Hand::Nondominant => Side::Left,
    }
}

impl FingerShaper {
    /// With `hands` (the avatar's hand tables) handshapes follow config; without, every hand
    /// keeps its bind pose.
    pub fn new(sk: &Skeleton, hands: Option<Hands>) -> Self {
        let mut rest: [Vec<Quat>; 2] = [Vec::new(), Vec::new()];
        let mut slots: [Vec<(usize, usize)>; 2] = [Vec::new(), Vec::new()];
        for hand in [Hand::Dominant, Hand::Nondominant] {
            let h = hand.index();
            let fingers = &sk.arms[h].fingers;
            rest[h] = fingers.iter().map(|&j| sk.bind[j]).collect();
            if let Some(hs) = &hands {
                for (k, joint) in hs.bone_indices(side(hand)).iter().enumerate() {
                    if let Some(j) = joint
                        && let Some(pos) = fingers.iter().position(|f| f == j)
                    {
                        slots[h].push((k, pos));
                    }
                }
                let pose = hs.rest_pose(side(hand));
                for &(k, pos) in &slots[h] {
                    rest[h][pos] = pose.rotations[k];
                }
            }
        }
        Self { rest, hands, slots }
    }

    /// The rest finger rotations of `hand`.
    pub fn rest(&self, hand: Hand) -> Vec<Quat> {
        self.rest[hand.index()].clone()
    }

    /// Local rotations of `hand`'s finger joints for `cfg`; the rest shape when `cfg` names no
    /// handshape or the tables cannot make it.
    pub fn shape(&self, hand: Hand, cfg: &HandConfig) -> Vec<Quat> {
        let h = hand.index();
        let mut out = self.rest[h].clone();
        let Some(hs) = &self.hands else {
            return out;
        };
        if cfg.handshape.is_none() {
            return out;
        }
        match hs.hand_pose(cfg, side(hand)) {
            Ok(pose) => {
                for &(k, pos) in &self.slots[h] {
                    out[pos] = pose.rotations[k];
                }
            }
            Err(e) => tracing::debug!("handshape fallback to rest: {e}"),
        }
        out
    }
}
