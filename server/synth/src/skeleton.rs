//! The avatar's skeleton as synthesis sees it: joints in metres with their bind rotations,
//! the named sites, and the two arms (clavicle to fingertips) that synthesis drives.

use std::collections::HashMap;

use glam::{Quat, Vec3, Vec3A, Vec4};
use signcast_avatar::asd::Asd;

use crate::SynthError;

/// Which hand: the right hand is the dominant one (DESIGN.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hand {
    Dominant,
    Nondominant,
}

impl Hand {
    /// 0 for the dominant (right) hand, 1 for the other.
    pub fn index(self) -> usize {
        match self {
            Hand::Dominant => 0,
            Hand::Nondominant => 1,
        }
    }

    /// The letter of this hand's side in joint and site names.
    pub fn letter(self) -> char {
        match self {
            Hand::Dominant => 'R',
            Hand::Nondominant => 'L',
        }
    }

    /// +1 towards this hand's own side along world X (the right is −X).
    pub fn outward(self) -> f32 {
        match self {
            Hand::Dominant => -1.0,
            Hand::Nondominant => 1.0,
        }
    }
}

/// One arm's joints and the geometry IK needs.
#[derive(Debug, Clone)]
pub struct Arm {
    pub clavicle: usize,
    pub upper: usize,
    pub lower: usize,
    pub wrist: usize,
    /// Upper-arm length (shoulder to elbow joint), metres.
    pub upper_len: f32,
    /// Forearm length (elbow to wrist joint), metres.
    pub fore_len: f32,
    /// The elbow's hinge axis in the upper arm's frame and in the forearm's frame (from the
    /// bind pose, where the elbow is bent).
    pub hinge_upper: Vec3,
    pub hinge_lower: Vec3,
    /// Palm normal (back of hand to palm) in the wrist's frame, orthogonal to the bone axis +X.
    pub palm_local: Vec3,
    /// The finger joints below the wrist (metacarpals, digits), in skeleton order.
    pub fingers: Vec<usize>,
    /// For each of `fingers`, the place in `fingers` of its parent (`None`: the wrist); a
    /// parent comes before its children, as in asd.xml.
    finger_parents: Vec<Option<usize>>,
    /// For each of `fingers`, its constant local offset (the skeleton's, kept here in the
    /// vector layout that rotations take).
    finger_offsets: Vec<Vec3A>,
    /// For each joint of the skeleton, its place in `fingers` (`None`: not a finger joint).
    finger_place: Vec<Option<usize>>,
}

/// Skeleton, sites and arms, in metres.
#[derive(Debug, Clone)]
pub struct Skeleton {
    /// Copied into every clip's bone tracks (inline names: a clone copies 24 bytes).
    pub names: Vec<signcast_clip::SmolStr>,
    pub parents: Vec<Option<usize>>,
    /// Constant local offsets (metres, CAS `trans`).
    pub offsets: Vec<Vec3>,
    /// Bind-pose local rotations.
    pub bind: Vec<Quat>,
    sites: NameMap<(usize, Vec3)>,
    /// Each hand's sites (`H-R…` / `H-L…`, by [`Hand::index`]) grouped by owner: its place in
    /// the arm's `fingers` (`None` for the wrist) and the offsets of its sites, in that order
    /// and then name order: planning measures the hand's reach over them many times per sign.
    hand_sites: [Vec<(Option<usize>, Vec<SiteLanes>)>; 2],
    index: NameMap<usize>,
    pub arms: [Arm; 2],
}

/// The offsets of four sites in their joint's frame, one site in each lane of the x, y and z
/// vectors (a group's last site fills the lanes past its end): the hand's reach tests four
/// sites at once.
#[derive(Debug, Clone, Copy)]
pub struct SiteLanes {
    pub x: Vec4,
    pub y: Vec4,
    pub z: Vec4,
}

impl SiteLanes {
    /// `offsets` four at a time (none for no offsets).
    fn of(offsets: &[Vec3]) -> Vec<SiteLanes> {
        offsets
            .chunks(4)
            .map(|four| {
                let at = |k: usize| four[k.min(four.len() - 1)];
                let lane = |c: fn(Vec3) -> f32| Vec4::from_array([0, 1, 2, 3].map(|k| c(at(k))));
                SiteLanes {
                    x: lane(|v| v.x),
                    y: lane(|v| v.y),
                    z: lane(|v| v.z),
                }
            })
            .collect()
    }
}

/// Joint and site names by name: a few bytes of the avatar's own files, looked up many times
/// per sign, which FNV-1a hashes in a few instructions a byte where SipHash's guard against
/// chosen keys costs about a hundred a lookup.
type NameMap<V> = HashMap<String, V, fnv::FnvBuildHasher>;

/// World rotation and position of every joint.
#[derive(Debug, Clone, Default)]
pub struct World {
    pub rot: Vec<Quat>,
    pub pos: Vec<Vec3>,
}

impl Skeleton {
    /// Builds the synthesis skeleton from an avatar's `asd.xml`.
    pub fn from_asd(asd: &Asd) -> Result<Skeleton, SynthError> {
        let s = asd.scale;
        let names: Vec<signcast_clip::SmolStr> =
            asd.joints.iter().map(|j| j.name.as_str().into()).collect();
        let parents: Vec<Option<usize>> = asd.joints.iter().map(|j| j.parent).collect();
        let offsets: Vec<Vec3> = asd.joints.iter().map(|j| j.position * s).collect();
        let bind: Vec<Quat> = asd.joints.iter().map(|j| j.rotation.normalize()).collect();
        let index: NameMap<usize> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), i))
            .collect();
        let sites: NameMap<(usize, Vec3)> = asd
            .sites
            .iter()
            .map(|x| (x.name.clone(), (x.joint, x.position * s)))
            .collect();
        let mut sk = Skeleton {
            names,
            parents,
            offsets,
            bind,
            sites,
            hand_sites: [Vec::new(), Vec::new()],
            index,
            arms: [placeholder_arm(), placeholder_arm()],
        };
        let world = sk.world(&sk.bind);
        for hand in [Hand::Dominant, Hand::Nondominant] {
            sk.arms[hand.index()] = sk.build_arm(hand, &world)?;
        }
        for hand in [Hand::Dominant, Hand::Nondominant] {
            let arm = &sk.arms[hand.index()];
            // A site on no joint of the hand has no place in its frames and is left out.
            let owner = |j: usize| {
                if j == arm.wrist {
                    Some(None)
                } else {
                    arm.finger_place[j].map(Some)
                }
            };
            let prefix = format!("H-{}", hand.letter());
            let mut sites: Vec<(Option<usize>, Vec3)> = sk
                .site_names(&prefix)
                .iter()
                .filter_map(|n| sk.site(n))
                .filter_map(|(j, off)| Some((owner(j)?, off)))
                .collect();
            sites.sort_by_key(|&(k, _)| k);
            sk.hand_sites[hand.index()] = sites
                .chunk_by(|a, b| a.0 == b.0)
                .map(|group| {
                    let offsets: Vec<Vec3> = group.iter().map(|&(_, off)| off).collect();
                    (group[0].0, SiteLanes::of(&offsets))
                })
                .collect();
        }
        Ok(sk)
    }

    fn build_arm(&self, hand: Hand, world: &World) -> Result<Arm, SynthError> {
        let c = hand.letter();
        let joint = |code: &str| {
            let name = format!("{c}{code}");
            self.joint(&name)
                .ok_or_else(|| SynthError::Avatar(format!("no joint {name} in the skeleton")))
        };
        let (clavicle, upper, lower, wrist) =
            (joint("CLR")?, joint("UPA")?, joint("LRA")?, joint("WRI")?);
        let upper_len = self.offsets[lower].length();
        let fore_len = self.offsets[wrist].length();
        if upper_len < 1e-4 || fore_len < 1e-4 {
            return Err(SynthError::Avatar(format!("{c} arm has zero-length bones")));
        }
        // Hinge: normal of the plane of upper arm and forearm in the bind pose.
        let u_dir = (world.pos[lower] - world.pos[upper]).normalize_or_zero();
        let f_dir = (world.pos[wrist] - world.pos[lower]).normalize_or_zero();
        let mut hinge = u_dir.cross(f_dir);
        if hinge.length() < 1e-3 {
            // Straight bind pose: bend forwards about the horizontal axis across the body.
            hinge = u_dir.cross(Vec3::Z);
        }
        let hinge = hinge.normalize_or_zero();
        let hinge_upper = world.rot[upper].inverse() * hinge;
        let hinge_lower = world.rot[lower].inverse() * hinge;
        let palm_site = format!("H-{c}P");
        let back_site = format!("H-{c}D");
        let palm_local = match (self.sites.get(&palm_site), self.sites.get(&back_site)) {
            (Some(&(pj, pp)), Some(&(bj, bp))) if pj == wrist && bj == wrist => {
                let n = pp - bp;
                Vec3::new(0.0, n.y, n.z).normalize_or_zero()
            }
            _ => Vec3::NEG_Y,
        };
        let palm_local = if palm_local == Vec3::ZERO {
            Vec3::NEG_Y
        } else {
            palm_local
        };
        let fingers: Vec<usize> = (0..self.names.len())
            .filter(|&j| j != wrist && self.is_below(j, wrist))
            .collect();
        let mut finger_place = vec![None; self.names.len()];
        for (k, &j) in fingers.iter().enumerate() {
            finger_place[j] = Some(k);
        }
        let finger_parents = fingers
            .iter()
            .map(|&j| finger_place[self.parents[j]?])
            .collect();
        let finger_offsets = fingers
            .iter()
            .map(|&j| Vec3A::from(self.offsets[j]))
            .collect();
        Ok(Arm {
            clavicle,
            upper,
            lower,
            wrist,
            upper_len,
            fore_len,
            hinge_upper,
            hinge_lower,
            palm_local,
            fingers,
            finger_parents,
            finger_offsets,
            finger_place,
        })
    }

    /// Index of a joint by name.
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// A site's owner joint and its offset in that joint's frame (metres).
    pub fn site(&self, name: &str) -> Option<(usize, Vec3)> {
        self.sites.get(name).copied()
    }

    /// Names of the sites whose name starts with `prefix`, sorted (e.g. every site of the
    /// right hand: `H-R`).
    pub fn site_names(&self, prefix: &str) -> Vec<String> {
        let mut v: Vec<String> = self
            .sites
            .keys()
            .filter(|n| n.starts_with(prefix))
            .cloned()
            .collect();
        v.sort();
        v
    }

    /// The sites of `hand` (names starting `H-` and its letter) grouped by owner: its place in
    /// [`Arm::fingers`] and [`Skeleton::finger_frames`] (`None` for the wrist), and the sites'
    /// offsets four at a time (in joint order, then name order).
    pub fn hand_sites(&self, hand: Hand) -> &[(Option<usize>, Vec<SiteLanes>)] {
        &self.hand_sites[hand.index()]
    }

    /// Rotation and origin of each of `hand`'s finger joints' frames in its wrist's, in the
    /// order of [`Arm::fingers`], posed by `fingers` (in that order; the bind pose past its
    /// end): one pass down the hand, each parent's frame made before its children's (a hand
    /// has about a hundred sites on a score of joints: walking each site's chain on its own
    /// cost seven times as much; a memo by joint filled on demand, read through a copy of the
    /// bind pose, cost 600 instructions more per call).
    /// The origins are in the vector layout (`Vec3A`: the same sums, without packing each
    /// rotated offset back into three floats and loading it again).
    pub fn finger_frames(&self, hand: Hand, fingers: &[Quat]) -> Vec<(Quat, Vec3A)> {
        let arm = &self.arms[hand.index()];
        let mut frames: Vec<(Quat, Vec3A)> = Vec::with_capacity(arm.fingers.len());
        let joints = arm.fingers.iter().zip(&arm.finger_parents);
        for (k, ((&j, &parent), &off)) in joints.zip(&arm.finger_offsets).enumerate() {
            let q = fingers.get(k).copied().unwrap_or_else(|| self.bind[j]);
            let (rp, tp) = parent
                .and_then(|p| frames.get(p).copied())
                .unwrap_or((Quat::IDENTITY, Vec3A::ZERO));
            frames.push((rp * q, tp + rp * off));
        }
        frames
    }

    /// True when `j` lies below `ancestor` in the joint tree.
    pub fn is_below(&self, mut j: usize, ancestor: usize) -> bool {
        while let Some(p) = self.parents.get(j).copied().flatten() {
            if p == ancestor {
                return true;
            }
            j = p;
        }
        false
    }

    /// World transforms for the given local rotations (one per joint).
    pub fn world(&self, local: &[Quat]) -> World {
        let n = self.names.len();
        let mut w = World {
            rot: Vec::with_capacity(n),
            pos: Vec::with_capacity(n),
        };
        for i in 0..n {
            let q = local.get(i).copied().unwrap_or(self.bind[i]);
            match self.parents[i].filter(|&p| p < i) {
                Some(p) => {
                    let (pr, pp) = (w.rot[p], w.pos[p]);
                    w.rot.push(pr * q);
                    w.pos.push(pp + pr * self.offsets[i]);
                }
                None => {
                    w.rot.push(q);
                    w.pos.push(self.offsets[i]);
                }
            }
        }
        w
    }

    /// A site of `hand` in its wrist's frame, the finger joints posed by `fingers` (in the
    /// order of [`Arm::fingers`]; the bind pose past its end); `None` for a site off the hand.
    /// The chain is walked by the joints' places in the fingers, not searched for them.
    pub fn site_in_wrist(&self, hand: Hand, fingers: &[Quat], name: &str) -> Option<Vec3> {
        let arm = &self.arms[hand.index()];
        let (j, mut p) = self.site(name)?;
        let mut at = if j == arm.wrist {
            None
        } else {
            Some((*arm.finger_place.get(j)?)?)
        };
        while let Some(k) = at {
            let j = arm.fingers[k];
            let q = fingers.get(k).copied().unwrap_or(self.bind[j]);
            p = self.offsets[j] + q * p;
            at = arm.finger_parents[k];
        }
        Some(p)
    }

    /// World position of a site in a posed world.
    pub fn site_world(&self, world: &World, name: &str) -> Option<Vec3> {
        let (j, off) = self.site(name)?;
        Some(world.pos[j] + world.rot[j] * off)
    }

    /// A site's position in the frame of `frame_joint` (an ancestor of its owner), with the
    /// joints in between posed by `local`.
    pub fn site_in_frame(&self, local: &[Quat], frame_joint: usize, name: &str) -> Option<Vec3> {
        let (j, p) = self.site(name)?;
        self.point_in_frame(local, frame_joint, j, p)
    }

    /// Point `p` of joint `j`'s frame in the frame of `frame_joint` (an ancestor of `j`), with
    /// the joints in between posed by `local`.
    pub fn point_in_frame(
        &self,
        local: &[Quat],
        frame_joint: usize,
        mut j: usize,
        mut p: Vec3,
    ) -> Option<Vec3> {
        while j != frame_joint {
            let q = local.get(j).copied().unwrap_or(self.bind[j]);
            p = self.offsets[j] + q * p;
            j = self.parents[j]?;
        }
        Some(p)
    }
}

fn placeholder_arm() -> Arm {
    Arm {
        clavicle: 0,
        upper: 0,
        lower: 0,
        wrist: 0,
        upper_len: 1.0,
        fore_len: 1.0,
        hinge_upper: Vec3::Z,
        hinge_lower: Vec3::Z,
        palm_local: Vec3::NEG_Y,
        fingers: Vec::new(),
        finger_parents: Vec::new(),
        finger_offsets: Vec::new(),
        finger_place: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The finger frames give every hand site where walking its own chain does, with the
    /// fingers bent (so that the shared frames matter).
    #[test]
    fn finger_frames_agree_with_each_sites_own_chain() {
        let sk = crate::testing::tiny_skeleton();
        for hand in [Hand::Dominant, Hand::Nondominant] {
            let arm = &sk.arms[hand.index()];
            let bent: Vec<Quat> = (0..arm.fingers.len())
                .map(|k| Quat::from_rotation_z(0.3 + 0.1 * k as f32))
                .collect();
            let mut local = sk.bind.clone();
            for (&j, &q) in arm.fingers.iter().zip(&bent) {
                local[j] = q;
            }
            let sites = sk.hand_sites(hand);
            assert!(!sites.is_empty(), "the test skeleton has hand sites");
            let frames = sk.finger_frames(hand, &bent);
            for (k, offsets) in sites {
                let j = k.map_or(arm.wrist, |k| arm.fingers[k]);
                let (r, t) = k.map_or((Quat::IDENTITY, Vec3A::ZERO), |k| frames[k]);
                let lane = |l: &SiteLanes, k: usize| Vec3::new(l.x[k], l.y[k], l.z[k]);
                for off in offsets.iter().flat_map(|l| (0..4).map(move |k| lane(l, k))) {
                    let walked = sk.point_in_frame(&local, arm.wrist, j, off).unwrap();
                    let shared = Vec3::from(t) + r * off;
                    assert!((walked - shared).length() < 1e-6, "{walked} vs {shared}");
                }
            }
        }
    }
}
