//! The ARP skeleton of an imported avatar: joint origins from the source rig, bone frames in
//! the CAS convention (each bone along its local +X), end markers from bone tails.
//!
//! **Intermediate bones are folded, not kept.** A source bone with no ARP equivalent
//! (MakeHuman's spine04, spine02, neck02/03, shoulder01, the upperarm02/lowerarm02 twist
//! bones, pelvis, upperleg02, lowerleg02) hands its skin weights to its nearest mapped
//! ancestor. Synthesis drives only the ARP joints and never rotates a bone it does not know,
//! so such a bone would stay at its rest rotation for ever — exactly the rigid motion that
//! folding gives, but at the cost of a non-standard skeleton that the JASigning players,
//! `validate` and the 74-joint site layout do not expect. The forearm twist that the
//! lowerarm02 bone carried is restored the ARP way: links to `xLRA`/`xUPA` keep their
//! `dist` along the bone, which the players use to spread a twist (arp-format §8.3).
//!
//! Frame conventions (matching anna's bind pose, arp-format §9): spine, neck, head and eyes
//! have X up, Y the avatar's right, Z forward (`ROOT` and `HEAD` are exactly +90° about Z);
//! clavicles have Z down; upper arms and legs have Z towards the midline; forearm, wrist,
//! metacarpals and fingers have Z towards the thumb side, so that Y is dorsal on the left hand
//! and palmar on the right; the thumb shares the wrist's Y.

use std::collections::HashMap;

use glam::{Mat3, Quat, Vec3};

use super::ImportError;
use super::mapping::{self, ARP_JOINTS, Mapping};
use super::source::Source;

/// A bone of the imported skeleton, in metres, relative to the ROOT joint.
#[derive(Debug, Clone, PartialEq)]
pub struct RigBone {
    /// 4-character name.
    pub name: String,
    /// Parent index (parents come first).
    pub parent: Option<usize>,
    /// World rotation (bind pose).
    pub rotation: Quat,
    /// World position of the joint origin.
    pub position: Vec3,
    /// Length along local +X.
    pub length: f32,
}

/// The imported skeleton and where each source node's weights go.
#[derive(Debug, Clone)]
pub struct Rig {
    /// Bones, parents first.
    pub bones: Vec<RigBone>,
    /// For each source node, the bone index that receives its skin weights.
    pub node_bone: Vec<usize>,
    /// World position of the source's ROOT joint (subtracted from every position).
    pub origin: Vec3,
    /// The mapping used.
    pub mapping: Mapping,
}

impl Rig {
    /// Index of a bone by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    /// A bone by name.
    pub fn bone(&self, name: &str) -> Option<&RigBone> {
        self.bones.iter().find(|b| b.name == name)
    }
}

/// Finds the ARP joints in the source with one mapping: ARP name → node index.
fn resolve(source: &Source, mapping: Mapping) -> HashMap<&'static str, usize> {
    if matches!(mapping, Mapping::Vrm0 | Mapping::Vrm1) && !source.vrm_bones.is_empty() {
        return ARP_JOINTS
            .iter()
            .filter_map(|arp| {
                let n = mapping.source_name(arp)?;
                source.vrm_bones.get(&n).map(|&i| (*arp, i))
            })
            .collect();
    }
    let names: Vec<&str> = source.nodes.iter().map(|n| n.name.as_str()).collect();
    mapping.resolve(&names)
}

fn missing_required(found: &HashMap<&'static str, usize>) -> Vec<&'static str> {
    ARP_JOINTS
        .iter()
        .copied()
        .filter(|j| !mapping::is_optional(j) && !found.contains_key(j))
        .collect()
}

/// Picks the mapping (`None` = the one that finds the most joints) and resolves it; a
/// required joint that is missing is an error naming the source bone it looked for.
pub fn choose(
    source: &Source,
    mapping: Option<Mapping>,
) -> Result<(Mapping, HashMap<&'static str, usize>), ImportError> {
    let candidates: Vec<Mapping> = match mapping {
        Some(m) => vec![m],
        None => Mapping::ALL.to_vec(),
    };
    let mut best: Option<(Mapping, HashMap<&'static str, usize>)> = None;
    for m in candidates {
        let found = resolve(source, m);
        let better = best.as_ref().is_none_or(|(_, b)| {
            (missing_required(&found).len(), usize::MAX - found.len())
                < (missing_required(b).len(), usize::MAX - b.len())
        });
        if better {
            best = Some((m, found));
        }
    }
    let Some((m, found)) = best else {
        return Err(ImportError::Malformed("no mapping to try".into()));
    };
    let missing = missing_required(&found);
    if !missing.is_empty() {
        let list: Vec<String> = missing
            .iter()
            .map(|arp| {
                format!(
                    "{arp} ({})",
                    m.source_name(arp).unwrap_or_else(|| "?".into())
                )
            })
            .collect();
        return Err(ImportError::MissingBones {
            mapping: m.name(),
            bones: list.join(", "),
        });
    }
    Ok((m, found))
}

/// Frame with +X along `x` and +Z as close to `z_ref` as possible.
pub fn frame_xz(x: Vec3, z_ref: Vec3) -> Quat {
    let x = x.normalize_or(Vec3::X);
    let mut z = z_ref - x * x.dot(z_ref);
    if z.length_squared() < 1e-8 {
        // z_ref along the bone: any perpendicular will do, pick one deterministically.
        let alt = if x.y.abs() < 0.9 { Vec3::Y } else { Vec3::Z };
        z = alt - x * x.dot(alt);
    }
    let z = z.normalize();
    let y = z.cross(x);
    Quat::from_mat3(&Mat3::from_cols(x, y, z)).normalize()
}

/// Frame with +X along `x` and +Y as close to `y_ref` as possible.
fn frame_xy(x: Vec3, y_ref: Vec3) -> Quat {
    let x = x.normalize_or(Vec3::X);
    let mut y = y_ref - x * x.dot(y_ref);
    if y.length_squared() < 1e-8 {
        let alt = if x.y.abs() < 0.9 { Vec3::Y } else { Vec3::Z };
        y = alt - x * x.dot(alt);
    }
    let y = y.normalize();
    let z = x.cross(y);
    Quat::from_mat3(&Mat3::from_cols(x, y, z)).normalize()
}

/// The standard end-marker name after a bone (anna's numbering), if it has one.
fn end_marker(arp: &str) -> Option<&'static str> {
    Some(match arp {
        "LPF3" => "EN02",
        "LRF3" => "EN03",
        "LMF3" => "EN04",
        "LIF3" => "EN05",
        "LTH3" => "EN06",
        "RTH3" => "EN07",
        "RIF3" => "EN08",
        "RMF3" => "EN09",
        "RRF3" => "EN10",
        "RPF3" => "EN11",
        "LFOT" => "EN12",
        "RFOT" => "EN13",
        "LEYE" => "EN14",
        "REYE" => "EN15",
        _ => return None,
    })
}

/// Builds the skeleton. `head_top` is the highest mesh point above the head (world), used for
/// the head's length.
pub fn build(
    source: &Source,
    mapping: Mapping,
    found: &HashMap<&'static str, usize>,
    head_top: Option<Vec3>,
) -> Result<Rig, ImportError> {
    let node_pos = |i: usize| {
        source
            .nodes
            .get(i)
            .map_or(Vec3::ZERO, |n| n.world.w_axis.truncate())
    };
    let root_node = *found.get("ROOT").ok_or_else(|| ImportError::MissingBones {
        mapping: mapping.name(),
        bones: "ROOT".into(),
    })?;
    let origin = node_pos(root_node);
    let present: Vec<&'static str> = ARP_JOINTS
        .iter()
        .copied()
        .filter(|j| found.contains_key(j))
        .collect();
    let pos: HashMap<&str, Vec3> = present
        .iter()
        .map(|j| (*j, node_pos(found[j]) - origin))
        .collect();
    let get = |j: &str| pos.get(j).copied();

    // Where each chain ends: the tail recorded by the exporter, else a child node that is not
    // mapped, else the bone extrapolated by 0.8 of its own length.
    let mapped_nodes: std::collections::HashSet<usize> = found.values().copied().collect();
    let tail_of = |arp: &str| -> Option<Vec3> {
        let node = *found.get(arp)?;
        if let Some(t) = source.nodes.get(node).and_then(|n| n.tail) {
            return Some(t - origin);
        }
        let child = source
            .nodes
            .iter()
            .enumerate()
            .find(|(i, n)| n.parent == Some(node) && !mapped_nodes.contains(i))
            .map(|(i, _)| node_pos(i) - origin);
        if child.is_some() {
            return child;
        }
        let p = pos.get(arp).copied()?;
        let parent = mapping::arp_parent(arp).and_then(|pa| pos.get(pa).copied())?;
        Some(p + (p - parent) * 0.8)
    };

    let radial = |side: &str| -> Vec3 {
        match (get(&format!("{side}IF1")), get(&format!("{side}PF1"))) {
            (Some(i), Some(p)) if (i - p).length() > 1e-4 => (i - p).normalize(),
            _ => Vec3::Z,
        }
    };
    let first = |names: &[String]| names.iter().find_map(|n| get(n));

    let mut bones: Vec<RigBone> = Vec::new();
    for arp in &present {
        let p = pos[arp];
        let side = arp.get(..1).unwrap_or("");
        let part = arp.get(1..).unwrap_or("");
        let inward = if side == "L" { -Vec3::X } else { Vec3::X };
        let s = |suffix: &str| format!("{side}{suffix}");
        // (x direction, rotation, length)
        let (rotation, length) = match *arp {
            "ROOT" => (Quat::from_rotation_z(std::f32::consts::FRAC_PI_2), 0.0),
            "HEAD" => {
                let len = head_top.map_or(0.2, |t| (t - origin - p).y.max(0.05));
                (Quat::from_rotation_z(std::f32::consts::FRAC_PI_2), len)
            }
            "SPI1" | "SPI2" | "SPI3" | "NEC1" => {
                let chain = ["SPI1", "SPI2", "SPI3", "NEC1", "HEAD"];
                let at = chain.iter().position(|c| c == arp).unwrap_or(0);
                let next: Vec<String> = chain.iter().skip(at + 1).map(|c| c.to_string()).collect();
                let to = first(&next).unwrap_or(p + Vec3::Y * 0.1);
                (frame_xz(to - p, Vec3::Z), (to - p).length())
            }
            _ if part == "EYE" => (Quat::from_rotation_z(std::f32::consts::FRAC_PI_2), 0.01),
            _ if part == "CLR" => {
                let to = get(&s("UPA")).unwrap_or(p + inward * -0.15);
                (frame_xz(to - p, -Vec3::Y), (to - p).length())
            }
            _ if matches!(part, "UPA" | "THG" | "CLF" | "FOT") => {
                let next = match part {
                    "UPA" => get(&s("LRA")),
                    "THG" => get(&s("CLF")),
                    "CLF" => get(&s("FOT")),
                    _ => tail_of(arp),
                };
                let to = next.unwrap_or(p - Vec3::Y * 0.3);
                (frame_xz(to - p, inward), (to - p).length())
            }
            _ if part == "LRA" => {
                let to = get(&s("WRI")).unwrap_or(p - Vec3::Y * 0.25);
                (frame_xz(to - p, radial(side)), (to - p).length())
            }
            _ if part == "WRI" => {
                let to = first(&[s("MF1"), s("IF1")]).unwrap_or(p - Vec3::Y * 0.08);
                let x = (to - p).normalize_or(-Vec3::Y);
                let len = get(&s("MC3"))
                    .map(|m| (m - p).dot(x))
                    .filter(|l| *l > 1e-3)
                    .unwrap_or(0.2 * (to - p).length());
                (frame_xz(x, radial(side)), len)
            }
            _ if part.starts_with("TH") => {
                let next = match part {
                    "TH1" => get(&s("TH2")),
                    "TH2" => get(&s("TH3")),
                    _ => tail_of(arp),
                };
                let to = next.unwrap_or(p + radial(side) * 0.03);
                let wrist_y = bones
                    .iter()
                    .find(|b| b.name == s("WRI"))
                    .map_or(Vec3::Y, |b| b.rotation * Vec3::Y);
                (frame_xy(to - p, wrist_y), (to - p).length())
            }
            _ => {
                // Metacarpals and the four fingers.
                let next = match part.get(2..) {
                    Some("1") => get(&s(&format!("{}2", &part[..2]))),
                    Some("2") => get(&s(&format!("{}3", &part[..2]))),
                    Some("3") => tail_of(arp),
                    _ => {
                        let finger = match part {
                            "MC2" => "IF1",
                            "MC3" => "MF1",
                            "MC4" => "RF1",
                            _ => "PF1",
                        };
                        get(&s(finger))
                    }
                };
                let to = next.unwrap_or(p + Vec3::Y * -0.02);
                (frame_xz(to - p, radial(side)), (to - p).length())
            }
        };
        let parent = {
            let mut pa = mapping::arp_parent(arp);
            let mut idx = None;
            while let Some(name) = pa {
                if let Some(i) = bones.iter().position(|b| b.name == name) {
                    idx = Some(i);
                    break;
                }
                pa = mapping::arp_parent(name);
            }
            idx
        };
        bones.push(RigBone {
            name: (*arp).to_string(),
            parent,
            rotation,
            position: p,
            length: length.max(1e-4),
        });
        if let Some(en) = end_marker(arp) {
            let me = bones.len() - 1;
            let b = &bones[me];
            let end = b.position + b.rotation * Vec3::new(b.length, 0.0, 0.0);
            bones.push(RigBone {
                name: en.to_string(),
                parent: Some(me),
                rotation: b.rotation,
                position: end,
                length: (b.length * 0.02).max(1e-4),
            });
        }
    }
    // Reorder depth first (parents before children, children in insertion order), as the
    // avatardef and asd.xml require.
    let bones = depth_first(bones);

    // Source node → receiving bone: the node itself if mapped, else its nearest mapped
    // ancestor, else ROOT.
    let by_node: HashMap<usize, &str> = found.iter().map(|(k, v)| (*v, *k)).collect();
    let index_of: HashMap<&str, usize> = bones
        .iter()
        .enumerate()
        .map(|(i, b)| (b.name.as_str(), i))
        .collect();
    let node_bone = (0..source.nodes.len())
        .map(|n| {
            let mut cur = Some(n);
            let mut steps = 0;
            while let Some(c) = cur {
                if let Some(i) = by_node.get(&c).and_then(|arp| index_of.get(arp)) {
                    return *i;
                }
                cur = source.nodes.get(c).and_then(|x| x.parent);
                steps += 1;
                if steps > source.nodes.len() {
                    break;
                }
            }
            0
        })
        .collect();
    Ok(Rig {
        bones,
        node_bone,
        origin,
        mapping,
    })
}

fn depth_first(bones: Vec<RigBone>) -> Vec<RigBone> {
    let n = bones.len();
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<usize> = (0..n)
        .rev()
        .filter(|&i| bones[i].parent.is_none())
        .collect();
    while let Some(i) = stack.pop() {
        order.push(i);
        let kids: Vec<usize> = (0..n).filter(|&c| bones[c].parent == Some(i)).collect();
        stack.extend(kids.into_iter().rev());
    }
    let mut new_index = vec![0usize; n];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    order
        .iter()
        .map(|&old| {
            let mut b = bones[old].clone();
            b.parent = b.parent.map(|p| new_index[p]);
            b
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_put_x_along_the_bone_and_z_near_the_reference() {
        let q = frame_xz(Vec3::new(0.0, -2.0, 0.0), -Vec3::X);
        assert!((q * Vec3::X - -Vec3::Y).length() < 1e-5);
        assert!((q * Vec3::Z - -Vec3::X).length() < 1e-5);
        // Right-handed: y = z × x.
        assert!((q * Vec3::Y - (-Vec3::X).cross(-Vec3::Y)).length() < 1e-5);
        // A reference along the bone still gives a unit quaternion.
        let q = frame_xz(Vec3::Z, Vec3::Z);
        assert!((q.length() - 1.0).abs() < 1e-5);
        assert!((q * Vec3::X - Vec3::Z).length() < 1e-5);
        // The spine convention: X up, Y the avatar's right (−X world), Z forward.
        let root = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        assert!((root * Vec3::Y - -Vec3::X).length() < 1e-6);
    }
}
