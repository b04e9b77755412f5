//! Hand postures: the accumulated hand configuration of one hand (handshape, extended finger
//! direction, palm orientation) resolved into finger rotations and a world hand rotation.

use glam::{Quat, Vec3};
use signcast_sigml::document::{HandConfig, HandConfigItem};

use crate::fingers::FingerShaper;
use crate::orientation;
use crate::skeleton::{Hand, Skeleton};

/// A hand's pose: wrist joint position, world rotation of the hand, local rotations of its
/// finger joints (in the order of [`crate::skeleton::Arm::fingers`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HandPose {
    pub wrist: Vec3,
    pub rot: Quat,
    pub fingers: Vec<Quat>,
}

/// Update `base` with the attributes a new configuration gives: a new handshape replaces every
/// shape attribute, a new finger direction or palm orientation replaces that one.
pub fn merge(base: &mut HandConfig, new: &HandConfig) {
    if new.handshape.is_some() {
        let keep = (
            base.extfidir,
            base.second_extfidir,
            base.abs_extfidir,
            base.rel_extfidir,
            base.palmor,
            base.second_palmor,
            base.abs_palmor,
            base.rel_palmor,
        );
        *base = new.clone();
        base.extfidir = new.extfidir.or(keep.0);
        base.second_extfidir = if new.extfidir.is_some() {
            new.second_extfidir
        } else {
            keep.1
        };
        base.abs_extfidir = if new.extfidir.is_some() {
            new.abs_extfidir
        } else {
            keep.2
        };
        base.rel_extfidir = if new.extfidir.is_some() {
            new.rel_extfidir
        } else {
            keep.3
        };
        base.palmor = new.palmor.or(keep.4);
        base.second_palmor = if new.palmor.is_some() {
            new.second_palmor
        } else {
            keep.5
        };
        base.abs_palmor = if new.palmor.is_some() {
            new.abs_palmor
        } else {
            keep.6
        };
        base.rel_palmor = if new.palmor.is_some() {
            new.rel_palmor
        } else {
            keep.7
        };
        return;
    }
    if new.extfidir.is_some() {
        base.extfidir = new.extfidir;
        base.second_extfidir = new.second_extfidir;
        base.abs_extfidir = new.abs_extfidir;
        base.rel_extfidir = new.rel_extfidir;
    }
    if new.palmor.is_some() {
        base.palmor = new.palmor;
        base.second_palmor = new.second_palmor;
        base.abs_palmor = new.abs_palmor;
        base.rel_palmor = new.rel_palmor;
    }
    // Modifiers given without a handshape (rare) add to the current one.
    if new.mainbend.is_some() {
        base.mainbend = new.mainbend;
    }
    if new.thumbpos.is_some() {
        base.thumbpos = new.thumbpos;
    }
    for (b, n) in base.bend.iter_mut().zip(new.bend.iter()) {
        if n.is_some() {
            *b = *n;
        }
    }
}

/// Apply configuration items for `hand`: shared items always, split items by hand. Returns
/// whether any item addressed this hand.
pub fn apply_items(base: &mut HandConfig, items: &[HandConfigItem], hand: Hand) -> bool {
    let mut any = false;
    for item in items {
        match item {
            HandConfigItem::Both(c) => {
                merge(base, c);
                any = true;
            }
            HandConfigItem::Split {
                dominant,
                nondominant,
            } => {
                let c = if hand == Hand::Dominant {
                    dominant
                } else {
                    nondominant
                };
                if *c != HandConfig::default() {
                    merge(base, c);
                    any = true;
                }
            }
        }
    }
    any
}

/// Apply only the split configuration items for `hand` (the passive hand of a one-handed
/// sign ignores shared items). Returns whether any item addressed this hand.
pub fn apply_split_items(base: &mut HandConfig, items: &[HandConfigItem], hand: Hand) -> bool {
    let split: Vec<HandConfigItem> = items
        .iter()
        .filter(|i| matches!(i, HandConfigItem::Split { .. }))
        .cloned()
        .collect();
    apply_items(base, &split, hand)
}

/// Whether the configuration items give the non-dominant hand a split configuration of its
/// own (directions literal instead of mirrored).
pub fn has_split(items: &[HandConfigItem]) -> bool {
    items
        .iter()
        .any(|i| matches!(i, HandConfigItem::Split { .. }))
}

/// The world rotation of a hand for a configuration. `mirror` mirrors the written directions
/// left/right (the non-dominant hand of a symmetric sign).
pub fn hand_rotation(sk: &Skeleton, hand: Hand, cfg: &HandConfig, mirror: bool) -> Quat {
    let (finger, palm_code) = written_directions(cfg);
    let mut palm = orientation::palm_direction(finger, palm_code);
    let mut finger = finger;
    if mirror {
        finger = orientation::mirror(finger);
        palm = orientation::mirror(palm);
    }
    orientation::hand_rotation(finger, palm, sk.arms[hand.index()].palm_local)
}

/// The world rotation of the other hand in a two-handed sign whose hands are parallel (no
/// `lr_symm`): the fingers point the written way, the palm faces the mirrored way as far as
/// that allows (measured: `spelling`'s palms face each other, `chase`'s hands both point
/// left with the palms down).
pub fn hand_rotation_parallel(sk: &Skeleton, hand: Hand, cfg: &HandConfig) -> Quat {
    let (finger, palm_code) = written_directions(cfg);
    let palm = orientation::mirror(orientation::palm_direction(finger, palm_code));
    orientation::hand_rotation(finger, palm, sk.arms[hand.index()].palm_local)
}

/// The written extended-finger direction and palm-orientation code of a configuration (with
/// their between-values), forward and palm down when not written.
fn written_directions(cfg: &HandConfig) -> (Vec3, Vec3) {
    let finger = dir_of(
        cfg.extfidir.map(|d| d.code()),
        cfg.second_extfidir.map(|d| d.code()),
    )
    .unwrap_or(Vec3::Z);
    let palm_code = dir_of(
        cfg.palmor.map(|d| d.code()),
        cfg.second_palmor.map(|d| d.code()),
    )
    .unwrap_or(Vec3::NEG_Y);
    (finger, palm_code)
}

fn dir_of(first: Option<&str>, second: Option<&str>) -> Option<Vec3> {
    let a = orientation::direction(first?)?;
    match second.and_then(orientation::direction) {
        Some(b) => Some((a + b).try_normalize().unwrap_or(a)),
        None => Some(a),
    }
}

/// The finger rotations of a hand for a configuration.
pub fn finger_rotations(shaper: &FingerShaper, hand: Hand, cfg: &HandConfig) -> Vec<Quat> {
    shaper.shape(hand, cfg)
}
