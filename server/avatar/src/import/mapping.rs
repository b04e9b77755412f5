//! Bone-name tables: how the humanoid rigs of VRM 0/1, Mixamo and MakeHuman/MPFB name the
//! joints that ARP avatars call by 4-character codes (avatar-files.md §1.4).
//!
//! Only the 60 driven ARP joints are mapped; end markers (`EN02`…`EN15`) are made by the
//! importer from bone tails. Rig bones with no ARP equivalent (spine04, neck02, shoulder01,
//! the upperarm02/lowerarm02 twist bones, pelvis.L, …) are not kept: see
//! [`super::rig`] for why their weights are folded into the nearest mapped ancestor.

use std::collections::HashMap;

/// Which naming convention a source rig follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mapping {
    /// VRM 0.x humanoid bone names (`leftThumbProximal` = thumb base).
    Vrm0,
    /// VRM 1.0 humanoid bone names (`leftThumbMetacarpal` = thumb base).
    Vrm1,
    /// Mixamo (`mixamorig:LeftForeArm`; any `prefix:` is ignored).
    Mixamo,
    /// MakeHuman / MPFB default rig (`upperarm01.L`), the default avatar's.
    MakeHuman,
    /// Nodes already named by their 4-character ARP codes (e.g. a JASigning avatar exported
    /// with `signcast avatar export-gltf`).
    Arp,
}

impl Mapping {
    /// All tables, in the order `auto` tries them.
    pub const ALL: [Mapping; 5] = [
        Mapping::MakeHuman,
        Mapping::Mixamo,
        Mapping::Vrm1,
        Mapping::Vrm0,
        Mapping::Arp,
    ];

    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Mapping::Vrm0 => "vrm0",
            Mapping::Vrm1 => "vrm1",
            Mapping::Mixamo => "mixamo",
            Mapping::MakeHuman => "makehuman",
            Mapping::Arp => "arp",
        }
    }

    /// The source bone name of an ARP joint in this convention (None: the convention has no
    /// such bone, e.g. metacarpals in VRM and Mixamo).
    pub fn source_name(self, arp: &str) -> Option<String> {
        if self == Mapping::Arp {
            return ARP_JOINTS.contains(&arp).then(|| arp.to_string());
        }
        let side = match arp.as_bytes().first() {
            Some(b'L') => Side::Left,
            _ => Side::Right,
        };
        let lr_part = arp.get(1..).unwrap_or("");
        // Unsided joints first.
        let unsided = match (self, arp) {
            (Mapping::MakeHuman, "ROOT") => Some("root"),
            (Mapping::MakeHuman, "SPI1") => Some("spine05"),
            (Mapping::MakeHuman, "SPI2") => Some("spine03"),
            (Mapping::MakeHuman, "SPI3") => Some("spine01"),
            (Mapping::MakeHuman, "NEC1") => Some("neck01"),
            (Mapping::MakeHuman, "HEAD") => Some("head"),
            (Mapping::Mixamo, "ROOT") => Some("Hips"),
            (Mapping::Mixamo, "SPI1") => Some("Spine"),
            (Mapping::Mixamo, "SPI2") => Some("Spine1"),
            (Mapping::Mixamo, "SPI3") => Some("Spine2"),
            (Mapping::Mixamo, "NEC1") => Some("Neck"),
            (Mapping::Mixamo, "HEAD") => Some("Head"),
            (Mapping::Vrm0 | Mapping::Vrm1, "ROOT") => Some("hips"),
            (Mapping::Vrm0 | Mapping::Vrm1, "SPI1") => Some("spine"),
            (Mapping::Vrm0 | Mapping::Vrm1, "SPI2") => Some("chest"),
            (Mapping::Vrm0 | Mapping::Vrm1, "SPI3") => Some("upperChest"),
            (Mapping::Vrm0 | Mapping::Vrm1, "NEC1") => Some("neck"),
            (Mapping::Vrm0 | Mapping::Vrm1, "HEAD") => Some("head"),
            _ => None,
        };
        if let Some(n) = unsided {
            return Some(n.to_string());
        }
        if !matches!(arp.as_bytes().first(), Some(b'L' | b'R')) {
            return None;
        }
        let part = lr_part;
        match self {
            Mapping::MakeHuman => {
                let base = match part {
                    "EYE" => "eye".to_string(),
                    "CLR" => "clavicle".to_string(),
                    "UPA" => "upperarm01".to_string(),
                    "LRA" => "lowerarm01".to_string(),
                    "WRI" => "wrist".to_string(),
                    "THG" => "upperleg01".to_string(),
                    "CLF" => "lowerleg01".to_string(),
                    "FOT" => "foot".to_string(),
                    _ => {
                        let (digit, joint) = digit_joint(part)?;
                        if joint == 0 {
                            // MakeHuman numbers metacarpals 1..4 for digits 2..5.
                            format!("metacarpal{}", digit - 1)
                        } else {
                            format!("finger{digit}-{joint}")
                        }
                    }
                };
                Some(format!("{base}.{}", side.letter()))
            }
            Mapping::Mixamo => {
                let s = side.word();
                let base = match part {
                    "EYE" => "Eye".to_string(),
                    "CLR" => "Shoulder".to_string(),
                    "UPA" => "Arm".to_string(),
                    "LRA" => "ForeArm".to_string(),
                    "WRI" => "Hand".to_string(),
                    "THG" => "UpLeg".to_string(),
                    "CLF" => "Leg".to_string(),
                    "FOT" => "Foot".to_string(),
                    _ => {
                        let (digit, joint) = digit_joint(part)?;
                        if joint == 0 {
                            return None;
                        }
                        // Mixamo calls the little finger "Pinky".
                        let word = if digit == 5 {
                            "Pinky"
                        } else {
                            FINGER_WORDS.get(digit - 1)?
                        };
                        format!("Hand{word}{joint}")
                    }
                };
                Some(format!("{s}{base}"))
            }
            Mapping::Vrm0 | Mapping::Vrm1 | Mapping::Arp => {
                let s = side.word().to_ascii_lowercase();
                let base = match part {
                    "EYE" => "Eye".to_string(),
                    "CLR" => "Shoulder".to_string(),
                    "UPA" => "UpperArm".to_string(),
                    "LRA" => "LowerArm".to_string(),
                    "WRI" => "Hand".to_string(),
                    "THG" => "UpperLeg".to_string(),
                    "CLF" => "LowerLeg".to_string(),
                    "FOT" => "Foot".to_string(),
                    _ => {
                        let (digit, joint) = digit_joint(part)?;
                        if joint == 0 {
                            return None;
                        }
                        let finger = FINGER_WORDS.get(digit - 1)?;
                        let segment = match (self, digit, joint) {
                            (Mapping::Vrm1, 1, 1) => "Metacarpal",
                            (Mapping::Vrm1, 1, 2) => "Proximal",
                            (_, _, 1) => "Proximal",
                            (_, _, 2) => "Intermediate",
                            _ => "Distal",
                        };
                        format!("{finger}{segment}")
                    }
                };
                Some(format!("{s}{base}"))
            }
        }
    }

    /// The bone name as this convention compares it: Mixamo drops a `prefix:`.
    fn normalise(self, name: &str) -> String {
        match self {
            Mapping::Mixamo => name.rsplit(':').next().unwrap_or(name).to_string(),
            _ => name.to_string(),
        }
    }

    /// Finds every ARP joint of [`ARP_JOINTS`] among `names` (the source rig's node names):
    /// ARP name → index into `names`.
    pub fn resolve(self, names: &[&str]) -> HashMap<&'static str, usize> {
        let by_name: HashMap<String, usize> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (self.normalise(n), i))
            .collect();
        let mut out = HashMap::new();
        for arp in ARP_JOINTS {
            if let Some(i) = self.source_name(arp).and_then(|s| by_name.get(&s)) {
                out.insert(arp, *i);
            }
        }
        out
    }
}

#[derive(Clone, Copy)]
enum Side {
    Left,
    Right,
}

impl Side {
    fn letter(self) -> &'static str {
        match self {
            Side::Left => "L",
            Side::Right => "R",
        }
    }
    fn word(self) -> &'static str {
        match self {
            Side::Left => "Left",
            Side::Right => "Right",
        }
    }
}

const FINGER_WORDS: [&str; 5] = ["Thumb", "Index", "Middle", "Ring", "Little"];

/// `TH2` → (1, 2), `MC3` → (3, 0), `PF1` → (5, 1).
fn digit_joint(part: &str) -> Option<(usize, usize)> {
    let digit = match part.get(..2)? {
        "TH" => 1,
        "IF" => 2,
        "MF" => 3,
        "RF" => 4,
        "PF" => 5,
        "MC" => {
            let d: usize = part.get(2..)?.parse().ok()?;
            return (2..=5).contains(&d).then_some((d, 0));
        }
        _ => return None,
    };
    let joint: usize = part.get(2..)?.parse().ok()?;
    (1..=3).contains(&joint).then_some((digit, joint))
}

/// The 60 driven joints of the 74-joint ARP skeleton (end markers excluded), parents first.
pub const ARP_JOINTS: [&str; 60] = [
    "ROOT", "SPI1", "SPI2", "SPI3", "NEC1", "HEAD", "LEYE", "REYE", "LCLR", "LUPA", "LLRA", "LWRI",
    "LTH1", "LTH2", "LTH3", "LMC2", "LIF1", "LIF2", "LIF3", "LMC3", "LMF1", "LMF2", "LMF3", "LMC4",
    "LRF1", "LRF2", "LRF3", "LMC5", "LPF1", "LPF2", "LPF3", "RCLR", "RUPA", "RLRA", "RWRI", "RTH1",
    "RTH2", "RTH3", "RMC2", "RIF1", "RIF2", "RIF3", "RMC3", "RMF1", "RMF2", "RMF3", "RMC4", "RRF1",
    "RRF2", "RRF3", "RMC5", "RPF1", "RPF2", "RPF3", "LTHG", "LCLF", "LFOT", "RTHG", "RCLF", "RFOT",
];

/// The ARP parent of each joint of [`ARP_JOINTS`] in the standard skeleton (the first
/// present ancestor is used when a parent is missing, e.g. no metacarpals or no SPI2).
pub fn arp_parent(arp: &str) -> Option<&'static str> {
    Some(match arp {
        "ROOT" => return None,
        "SPI1" | "LTHG" | "RTHG" => "ROOT",
        "SPI2" => "SPI1",
        "SPI3" => "SPI2",
        "NEC1" | "LCLR" | "RCLR" => "SPI3",
        "HEAD" => "NEC1",
        "LEYE" | "REYE" => "HEAD",
        "LCLF" => "LTHG",
        "RCLF" => "RTHG",
        "LFOT" => "LCLF",
        "RFOT" => "RCLF",
        _ => {
            let (side, part) = (arp.get(..1)?, arp.get(1..)?);
            let parent = match part {
                "UPA" => "CLR".to_string(),
                "LRA" => "UPA".to_string(),
                "WRI" => "LRA".to_string(),
                _ => {
                    let (digit, joint) = digit_joint(part)?;
                    match (digit, joint) {
                        (_, 0) | (1, 1) => "WRI".to_string(),
                        (d, 1) => format!("MC{d}"),
                        _ => format!("{}{}", part.get(..2)?, joint - 1),
                    }
                }
            };
            return ARP_JOINTS
                .iter()
                .copied()
                .find(|j| j.get(..1) == Some(side) && j.get(1..) == Some(parent.as_str()));
        }
    })
}

/// Joints that may be absent from a source rig: the spine and neck (the nonmanuals that turn
/// them come out differently without them), the metacarpals (the 66-joint family has none)
/// and the legs (only copied through at rest). Everything else is required.
pub fn is_optional(arp: &str) -> bool {
    matches!(arp, "SPI1" | "SPI2" | "SPI3" | "NEC1")
        || arp.get(1..3) == Some("MC")
        || matches!(arp.get(1..), Some("THG" | "CLF" | "FOT"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_name_the_documented_bones() {
        assert_eq!(
            Mapping::MakeHuman.source_name("LMC2").as_deref(),
            Some("metacarpal1.L")
        );
        assert_eq!(
            Mapping::MakeHuman.source_name("RPF3").as_deref(),
            Some("finger5-3.R")
        );
        assert_eq!(
            Mapping::Mixamo.source_name("RLRA").as_deref(),
            Some("RightForeArm")
        );
        assert_eq!(
            Mapping::Mixamo.source_name("LTH1").as_deref(),
            Some("LeftHandThumb1")
        );
        assert_eq!(
            Mapping::Mixamo.source_name("RPF2").as_deref(),
            Some("RightHandPinky2")
        );
        assert_eq!(
            Mapping::Vrm1.source_name("RPF2").as_deref(),
            Some("rightLittleIntermediate")
        );
        assert_eq!(Mapping::Arp.source_name("LMC2").as_deref(), Some("LMC2"));
        assert_eq!(Mapping::Arp.source_name("EN05"), None);
        assert_eq!(
            Mapping::Vrm0.source_name("LTH1").as_deref(),
            Some("leftThumbProximal")
        );
        assert_eq!(
            Mapping::Vrm1.source_name("LTH1").as_deref(),
            Some("leftThumbMetacarpal")
        );
        assert_eq!(
            Mapping::Vrm1.source_name("LTH2").as_deref(),
            Some("leftThumbProximal")
        );
        assert_eq!(Mapping::Vrm1.source_name("RLF1"), None, "not an ARP joint");
        assert_eq!(Mapping::Vrm1.source_name("LMC3"), None);
        assert_eq!(
            Mapping::Vrm0.source_name("REYE").as_deref(),
            Some("rightEye")
        );
    }

    #[test]
    fn mixamo_prefix_is_ignored_and_parents_form_the_standard_tree() {
        let names = ["mixamorig:Hips", "mixamorig:LeftHandIndex2", "Other"];
        let found = Mapping::Mixamo.resolve(&names);
        assert_eq!(found.get("ROOT"), Some(&0));
        assert_eq!(found.get("LIF2"), Some(&1));
        assert_eq!(found.len(), 2);
        assert_eq!(arp_parent("LIF1"), Some("LMC2"));
        assert_eq!(arp_parent("RTH1"), Some("RWRI"));
        assert_eq!(arp_parent("RTH2"), Some("RTH1"));
        assert_eq!(arp_parent("LMC5"), Some("LWRI"));
        assert_eq!(arp_parent("RUPA"), Some("RCLR"));
        assert_eq!(arp_parent("ROOT"), None);
        // Every joint's parent comes before it.
        for (i, j) in ARP_JOINTS.iter().enumerate() {
            if let Some(p) = arp_parent(j) {
                let pi = ARP_JOINTS.iter().position(|x| *x == p).unwrap();
                assert!(pi < i, "{j} before its parent {p}");
            }
        }
    }
}
