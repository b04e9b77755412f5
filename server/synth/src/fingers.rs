//! The bridge to [`crate::handshape`]: finger-joint rotations of one hand for a hand
//! configuration, in the order of [`crate::skeleton::Arm::fingers`].

use std::sync::{Arc, Mutex};

use glam::Quat;
use signcast_sigml::document::HandConfig;

use crate::handshape::{Hands, ShapeParams, ShapeSpec, Side};
use crate::skeleton::{Hand, Skeleton};

/// Gives finger rotations for hand configurations.
#[derive(Debug)]
pub struct FingerShaper {
    shapes: Arc<Shapes>,
    /// The rotations made so far for one sign, by hand and handshape (its targets come back to
    /// its handshapes, turned another way); `None` for the avatar's own shaper, which keeps
    /// nothing from one synthesis to the next ([`FingerShaper::for_sign`]).
    made: Option<Mutex<Vec<Made>>>,
}

/// A handshape made for a hand: its finger rotations.
#[derive(Debug)]
struct Made {
    hand: Hand,
    /// The configuration it was made for: later ones are compared with it field by field
    /// ([`ShapeSpec::same`]), cheaper than building and comparing their specs.
    cfg: HandConfig,
    /// Its parameters (`None`: the tables could not make it), the same for the other hand.
    params: Option<ShapeParams>,
    fingers: Vec<Quat>,
}

/// What a [`FingerShaper`] makes rotations from, built once per avatar.
#[derive(Debug)]
struct Shapes {
    /// Rest rotations of each hand's finger joints (the wait gesture's handshape, or the bind
    /// pose without hand tables).
    rest: [Vec<Quat>; 2],
    hands: Option<Hands>,
    /// For each hand, the position in `Arm::fingers` of each of the 19 handshape joints.
    slots: [Vec<(usize, usize)>; 2],
}

/// A copy shares the tables and starts with nothing made.
impl Clone for FingerShaper {
    fn clone(&self) -> Self {
        FingerShaper {
            shapes: Arc::clone(&self.shapes),
            made: self.made.as_ref().map(|_| Mutex::new(Vec::new())),
        }
    }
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
        Self {
            shapes: Arc::new(Shapes { rest, hands, slots }),
            made: None,
        }
    }

    /// A shaper for planning one sign: the same rotations, each handshape of a hand made once.
    pub fn for_sign(&self) -> Self {
        FingerShaper {
            shapes: Arc::clone(&self.shapes),
            made: Some(Mutex::new(Vec::new())),
        }
    }

    /// The rest finger rotations of `hand`.
    pub fn rest(&self, hand: Hand) -> Vec<Quat> {
        self.shapes.rest[hand.index()].clone()
    }

    /// Local rotations of `hand`'s finger joints for `cfg`; the rest shape when `cfg` names no
    /// handshape or the tables cannot make it.
    pub fn shape(&self, hand: Hand, cfg: &HandConfig) -> Vec<Quat> {
        if self.shapes.hands.is_none() || cfg.handshape.is_none() {
            return self.rest(hand);
        }
        let made = self.made.as_ref().and_then(|m| m.lock().ok());
        // The other hand's shape for the same configuration (a symmetric sign's) lends its
        // parameters: only the rig's rotations are made again.
        let mut params = None;
        if let Some(made) = &made {
            for m in made.iter() {
                if m.hand == hand {
                    if ShapeSpec::same(&m.cfg, cfg) {
                        return m.fingers.clone();
                    }
                } else if params.is_none() && ShapeSpec::same(&m.cfg, cfg) {
                    params = m.params;
                }
            }
        }
        let (fingers, params) = self.shapes.make(hand, cfg, params);
        if let Some(mut made) = made {
            made.push(Made {
                hand,
                cfg: cfg.clone(),
                params,
                fingers: fingers.clone(),
            });
        }
        fingers
    }
}

impl Shapes {
    /// `hand`'s rotations for `cfg`, from `params` when they are known already, and the
    /// parameters they were made from.
    fn make(
        &self,
        hand: Hand,
        cfg: &HandConfig,
        params: Option<ShapeParams>,
    ) -> (Vec<Quat>, Option<ShapeParams>) {
        let h = hand.index();
        let mut out = self.rest[h].clone();
        let Some(hs) = &self.hands else {
            return (out, None);
        };
        let params = match params.map_or_else(|| hs.spec_params(&ShapeSpec::of(cfg)), Ok) {
            Ok(p) => p,
            Err(e) => {
                tracing::debug!("handshape fallback to rest: {e}");
                return (out, None);
            }
        };
        let mut rotations = [Quat::IDENTITY; 19];
        hs.pose_into(&params, side(hand), &mut rotations);
        for &(k, pos) in &self.slots[h] {
            out[pos] = rotations[k];
        }
        (out, Some(params))
    }
}
