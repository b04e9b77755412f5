//! Morph names and the generated nonmanuals.xml.
//!
//! Source morph targets keep their name when it is already an ARP morph name (2–4 lower-case
//! letters, e.g. `aaa`, `jawd`); ARKit blend-shape names and VRM expression names go through
//! [`ARP_FOR`]. Anything else is dropped: a longer name would be cut to 4 characters by the
//! players and could collide.
//!
//! nonmanuals.xml is written from our own table ([`RECIPES`]), built from the meanings of the
//! SiGML nonmanual codes (avatar-files.md §3.5, §3.7): each SiGML code becomes the morphs
//! (or bone-driven pseudomorphs) that show it. An entry is kept only when the avatar has every
//! mesh morph it names; pseudomorph-only entries (head, body, shoulders, gaze) are always
//! kept, since they rotate bones every ARP skeleton has.

use crate::nonmanuals::is_pseudomorph;
use crate::xml::Element;

/// ARKit and VRM names → ARP morph names (the first source found for an ARP name is used).
pub const ARP_FOR: &[(&str, &str)] = &[
    // ARKit (the character's own left/right)
    ("jawOpen", "jawd"),
    ("jawForward", "jawf"),
    ("jawLeft", "jawl"),
    ("jawRight", "jawr"),
    ("eyeBlinkLeft", "eylc"),
    ("eyeBlinkRight", "eyrc"),
    ("eyeWideLeft", "eywl"),
    ("eyeWideRight", "eywr"),
    ("eyeSquintLeft", "eyls"),
    ("eyeSquintRight", "eyrs"),
    ("browOuterUpLeft", "lbru"),
    ("browOuterUpRight", "rbru"),
    ("browDownLeft", "lbrd"),
    ("browDownRight", "rbrd"),
    ("cheekPuff", "puff"),
    ("mouthPucker", "kiss"),
    ("mouthFunnel", "ooo"),
    ("mouthClose", "mbp"),
    ("mouthSmileLeft", "smlc"),
    ("mouthRollLower", "llpc"),
    ("mouthShrugUpper", "ulpu"),
    ("mouthShrugLower", "llpu"),
    ("mouthUpperUpLeft", "ulpl"),
    ("mouthUpperUpRight", "ulpr"),
    ("mouthLowerDownLeft", "llpd"),
    ("noseSneerLeft", "nswr"),
    ("tongueOut", "tngo"),
    // VRM 1.0 expressions
    ("aa", "aaa"),
    ("ih", "eee"),
    ("ou", "ooo"),
    ("blinkLeft", "eylc"),
    ("blinkRight", "eyrc"),
    ("happy", "smlc"),
    // VRM 0.x blend-shape presets
    ("A", "aaa"),
    ("I", "eee"),
    ("U", "ooo"),
    ("Blink_L", "eylc"),
    ("Blink_R", "eyrc"),
    ("Joy", "smlc"),
    ("Sorrow", "sad"),
];

/// The ARP name for a source morph target, if it has one.
pub fn arp_name(source: &str) -> Option<String> {
    let is_arp = (1..=4).contains(&source.len())
        && source.bytes().all(|b| b.is_ascii_lowercase())
        // VRM 1.0 visemes are 2 lower-case letters too; they are mapped, not kept.
        && !matches!(source, "aa" | "ih" | "ou" | "ee" | "oh");
    if is_arp {
        return Some(source.to_string());
    }
    ARP_FOR
        .iter()
        .find(|(s, _)| *s == source)
        .map(|(_, a)| (*a).to_string())
}

/// Held postures: the sustain lasts to the end of the sign.
const HOLD: &str = "x m t - m t x";
const PLAIN: &str = "m t - m t";
const LONG: &str = "m t m m t";
const QUICK: &str = "f t - f t";

/// One nonmanual: element tag, name, and a sequence of parallel groups of
/// (morph, amount, timing).
type Recipe = (
    &'static str,
    &'static str,
    &'static [&'static [(&'static str, f32, &'static str)]],
);

/// Our nonmanual definitions.
pub const RECIPES: &[Recipe] = &[
    // Mouth pictures: SAMPA phoneme groups → visemes.
    ("sampa", "aA{V6", &[&[("aaa", 1.0, PLAIN)]]),
    ("sampa", "a:A:3:", &[&[("aaa", 1.0, LONG)]]),
    (
        "sampa",
        "eE@",
        &[&[("eee", 0.6, PLAIN), ("aaa", 0.3, PLAIN)]],
    ),
    ("sampa", "iIj", &[&[("eee", 1.0, PLAIN)]]),
    ("sampa", "i:e:", &[&[("eee", 1.0, LONG)]]),
    ("sampa", "oOQ", &[&[("ooo", 1.0, PLAIN)]]),
    ("sampa", "o:O:u:", &[&[("ooo", 1.0, LONG)]]),
    (
        "sampa",
        "uUy",
        &[&[("ooo", 0.8, PLAIN), ("pout", 0.5, PLAIN)]],
    ),
    ("sampa", "wH", &[&[("pout", 1.0, PLAIN)]]),
    ("sampa", "pbm", &[&[("mbp", 1.0, PLAIN)]]),
    ("sampa", "fv", &[&[("fv", 1.0, PLAIN)]]),
    ("sampa", "TD", &[&[("th", 1.0, PLAIN)]]),
    ("sampa", "tdnlrR", &[&[("dtnl", 1.0, PLAIN)]]),
    ("sampa", "kgNhx", &[&[("cgng", 1.0, PLAIN)]]),
    ("sampa", "szSZ", &[&[("jsch", 1.0, PLAIN)]]),
    (
        "sampa",
        "t_Sd_Z",
        &[&[("jsch", 1.0, PLAIN), ("pout", 0.3, PLAIN)]],
    ),
    // Mouth gestures (a selection, by their DTD meanings).
    ("mouth_gesture", "C01", &[&[("puff", 1.0, HOLD)]]),
    (
        "mouth_gesture",
        "C02",
        &[&[("puff", 1.0, HOLD), ("lpuf", 1.0, HOLD)]],
    ),
    ("mouth_gesture", "C04", &[&[("pufr", 1.0, HOLD)]]),
    ("mouth_gesture", "C07", &[&[("suck", 0.8, HOLD)]]),
    ("mouth_gesture", "C09", &[&[("chkr", 1.0, HOLD)]]),
    (
        "mouth_gesture",
        "D05",
        &[
            &[("cgng", 1.0, QUICK)],
            &[("cgng", 1.0, QUICK)],
            &[("cgng", 1.0, QUICK)],
        ],
    ),
    (
        "mouth_gesture",
        "J01",
        &[
            &[("jawl", 1.0, PLAIN)],
            &[("jawr", 1.0, PLAIN)],
            &[("jawl", 1.0, PLAIN)],
        ],
    ),
    (
        "mouth_gesture",
        "J02",
        &[
            &[("jawd", 0.4, QUICK)],
            &[("jawd", 0.4, QUICK)],
            &[("jawd", 0.4, QUICK)],
        ],
    ),
    (
        "mouth_gesture",
        "J03",
        &[&[("aaa", 0.6, HOLD), ("jawf", 1.0, HOLD)]],
    ),
    ("mouth_gesture", "L04", &[&[("kiss", 1.0, HOLD)]]),
    (
        "mouth_gesture",
        "L09",
        &[&[("mbp", 1.0, QUICK)], &[("aaa", 1.0, PLAIN)]],
    ),
    (
        "mouth_gesture",
        "L11",
        &[&[("mbp", 1.0, QUICK)], &[("aaa", 0.8, PLAIN)]],
    ),
    (
        "mouth_gesture",
        "L12",
        &[&[("mbp", 1.0, QUICK)], &[("eee", 1.0, PLAIN)]],
    ),
    ("mouth_gesture", "L23", &[&[("mbp", 1.0, HOLD)]]),
    ("mouth_gesture", "L26", &[&[("ulpr", 1.0, HOLD)]]),
    (
        "mouth_gesture",
        "L31",
        &[&[("mbp", 1.0, HOLD), ("llpc", 1.0, HOLD)]],
    ),
    ("mouth_gesture", "L34", &[&[("smlc", 1.0, HOLD)]]),
    ("mouth_gesture", "T01", &[&[("tulp", 1.0, PLAIN)]]),
    ("mouth_gesture", "T04", &[&[("tngo", 1.0, QUICK)]]),
    (
        "mouth_gesture",
        "T06",
        &[
            &[("tngo", 1.0, QUICK)],
            &[("tngo", 1.0, QUICK)],
            &[("tngo", 1.0, QUICK)],
        ],
    ),
    ("mouth_gesture", "T12", &[&[("tngr", 1.0, HOLD)]]),
    (
        "mouth_gesture",
        "T17",
        &[&[("aaa", 0.7, PLAIN), ("tngo", 1.0, QUICK)]],
    ),
    (
        "mouth_gesture",
        "sad",
        &[&[("llpc", 0.6, HOLD), ("sad", 1.0, HOLD)]],
    ),
    // Eyebrows, eyelids, nose.
    (
        "eye_brows",
        "RB",
        &[&[("lbru", 1.0, HOLD), ("rbru", 1.0, HOLD)]],
    ),
    ("eye_brows", "RR", &[&[("rbru", 1.0, HOLD)]]),
    ("eye_brows", "RL", &[&[("lbru", 1.0, HOLD)]]),
    (
        "eye_brows",
        "FU",
        &[&[("lbrd", 1.0, HOLD), ("rbrd", 1.0, HOLD)]],
    ),
    (
        "eye_lids",
        "WB",
        &[&[("eywl", 1.0, HOLD), ("eywr", 1.0, HOLD)]],
    ),
    ("eye_lids", "WR", &[&[("eywr", 1.0, HOLD)]]),
    ("eye_lids", "WL", &[&[("eywl", 1.0, HOLD)]]),
    (
        "eye_lids",
        "SB",
        &[&[("eyls", 1.0, HOLD), ("eyrs", 1.0, HOLD)]],
    ),
    ("eye_lids", "SR", &[&[("eyrs", 1.0, HOLD)]]),
    ("eye_lids", "SL", &[&[("eyls", 1.0, HOLD)]]),
    (
        "eye_lids",
        "CB",
        &[&[("eylc", 1.0, HOLD), ("eyrc", 1.0, HOLD)]],
    ),
    ("eye_lids", "CR", &[&[("eyrc", 1.0, HOLD)]]),
    ("eye_lids", "CL", &[&[("eylc", 1.0, HOLD)]]),
    (
        "eye_lids",
        "TB",
        &[&[
            ("eylc", 1.0, HOLD),
            ("eyrc", 1.0, HOLD),
            ("eyls", 1.0, HOLD),
            ("eyrs", 1.0, HOLD),
        ]],
    ),
    (
        "eye_lids",
        "TR",
        &[&[("eyrc", 1.0, HOLD), ("eyrs", 1.0, HOLD)]],
    ),
    (
        "eye_lids",
        "TL",
        &[&[("eylc", 1.0, HOLD), ("eyls", 1.0, HOLD)]],
    ),
    (
        "eye_lids",
        "BB",
        &[&[("eylc", 1.0, QUICK), ("eyrc", 1.0, QUICK)]],
    ),
    ("nose", "WR", &[&[("nswr", 1.0, HOLD)]]),
    (
        "nose",
        "TW",
        &[&[("nsps", 1.0, QUICK)], &[("nsps", 1.0, QUICK)]],
    ),
    ("nose", "WI", &[&[("nsfl", 1.0, HOLD)]]),
    // Eye gaze (pseudomorphs: radians; LEU/REU up, LER/RER to the avatar's right).
    (
        "eye_gaze",
        "UP",
        &[&[("LEU", 0.2, HOLD), ("REU", 0.2, HOLD)]],
    ),
    (
        "eye_gaze",
        "DN",
        &[&[("LEU", -0.25, HOLD), ("REU", -0.25, HOLD)]],
    ),
    (
        "eye_gaze",
        "RI",
        &[&[("LER", 0.3, HOLD), ("RER", 0.3, HOLD)]],
    ),
    (
        "eye_gaze",
        "LE",
        &[&[("LER", -0.3, HOLD), ("RER", -0.3, HOLD)]],
    ),
    (
        "eye_gaze",
        "RU",
        &[&[
            ("LER", 0.25, HOLD),
            ("RER", 0.25, HOLD),
            ("LEU", 0.15, HOLD),
            ("REU", 0.15, HOLD),
        ]],
    ),
    (
        "eye_gaze",
        "LU",
        &[&[
            ("LER", -0.25, HOLD),
            ("RER", -0.25, HOLD),
            ("LEU", 0.15, HOLD),
            ("REU", 0.15, HOLD),
        ]],
    ),
    (
        "eye_gaze",
        "RD",
        &[&[
            ("LER", 0.25, HOLD),
            ("RER", 0.25, HOLD),
            ("LEU", -0.2, HOLD),
            ("REU", -0.2, HOLD),
        ]],
    ),
    (
        "eye_gaze",
        "LD",
        &[&[
            ("LER", -0.25, HOLD),
            ("RER", -0.25, HOLD),
            ("LEU", -0.2, HOLD),
            ("REU", -0.2, HOLD),
        ]],
    ),
    // Head (HTRR turn right, HTLR tilt right, HTLF nod forward, HPSF push forward).
    (
        "head_movement",
        "NO",
        &[
            &[("HTLF", 0.08, QUICK)],
            &[("HTLF", -0.04, QUICK)],
            &[("HTLF", 0.08, QUICK)],
            &[("HTLF", -0.04, QUICK)],
        ],
    ),
    (
        "head_movement",
        "SH",
        &[
            &[("HTRR", 0.08, QUICK)],
            &[("HTRR", -0.08, QUICK)],
            &[("HTRR", 0.08, QUICK)],
            &[("HTRR", -0.08, QUICK)],
        ],
    ),
    ("head_movement", "SR", &[&[("HTRR", 0.15, HOLD)]]),
    ("head_movement", "SL", &[&[("HTRR", -0.15, HOLD)]]),
    ("head_movement", "TR", &[&[("HTLR", 0.12, HOLD)]]),
    ("head_movement", "TL", &[&[("HTLR", -0.12, HOLD)]]),
    ("head_movement", "NF", &[&[("HTLF", 0.2, HOLD)]]),
    ("head_movement", "NB", &[&[("HTLF", -0.2, HOLD)]]),
    ("head_movement", "PF", &[&[("HPSF", 0.2, HOLD)]]),
    ("head_movement", "PB", &[&[("HPSF", -0.2, HOLD)]]),
    ("head_movement", "NU", &[&[("HTLF", -0.1, PLAIN)]]),
    ("head_movement", "ND", &[&[("HTLF", 0.1, PLAIN)]]),
    // Body (BTRR turn, BTLR tilt, BTLF lean; the head counter-rotates to keep the gaze).
    (
        "body_movement",
        "RR",
        &[&[("BTRR", 0.5, HOLD), ("HTRR", -0.4, HOLD)]],
    ),
    (
        "body_movement",
        "RL",
        &[&[("BTRR", -0.5, HOLD), ("HTRR", 0.4, HOLD)]],
    ),
    (
        "body_movement",
        "TR",
        &[&[("BTLR", 0.1, HOLD), ("HTLR", -0.06, HOLD)]],
    ),
    (
        "body_movement",
        "TL",
        &[&[("BTLR", -0.1, HOLD), ("HTLR", 0.06, HOLD)]],
    ),
    (
        "body_movement",
        "TF",
        &[&[("BTLF", 0.22, HOLD), ("HTLF", -0.15, HOLD)]],
    ),
    (
        "body_movement",
        "TB",
        &[&[("BTLF", -0.18, HOLD), ("HTLF", 0.12, HOLD)]],
    ),
    (
        "body_movement",
        "RD",
        &[&[("BTLF", 0.22, HOLD), ("HTLF", -0.1, HOLD)]],
    ),
    ("body_movement", "SI", &[&[("BTLF", -0.06, PLAIN)]]),
    // Shoulders (LSR/RSR raise, LSF/RSF hunch forward).
    ("shoulder_movement", "UL", &[&[("LSR", 0.15, HOLD)]]),
    ("shoulder_movement", "UR", &[&[("RSR", 0.15, HOLD)]]),
    (
        "shoulder_movement",
        "UB",
        &[&[("LSR", 0.15, HOLD), ("RSR", 0.15, HOLD)]],
    ),
    ("shoulder_movement", "HL", &[&[("LSF", 0.3, HOLD)]]),
    ("shoulder_movement", "HR", &[&[("RSF", 0.3, HOLD)]]),
    (
        "shoulder_movement",
        "HB",
        &[&[("LSF", 0.3, HOLD), ("RSF", 0.3, HOLD)]],
    ),
    ("shoulder_movement", "SL", &[&[("LSR", 0.15, "m t m s t")]]),
    ("shoulder_movement", "SR", &[&[("RSR", 0.15, "m t m s t")]]),
    (
        "shoulder_movement",
        "SB",
        &[&[("LSR", 0.15, "m t m s t"), ("RSR", 0.15, "m t m s t")]],
    ),
];

fn amount_text(a: f32) -> String {
    let s = format!("{a:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn morph_element(name: &str, amount: f32, timing: &str) -> Element {
    let mut el = Element::new("morph")
        .with_attr("name", name)
        .with_attr("timing", timing);
    if amount != 1.0 {
        el.set_attr("amount", amount_text(amount));
    }
    el
}

/// nonmanuals.xml for an avatar with these mesh morphs; returns the tree and the number of
/// entries written.
pub fn nonmanuals(mesh_morphs: &[String]) -> (Element, usize) {
    let mut root = Element::new("nonmanuals");
    let mut count = 0;
    for (tag, name, seq) in RECIPES {
        let all_present = seq
            .iter()
            .flat_map(|g| g.iter())
            .all(|(m, _, _)| is_pseudomorph(m) || mesh_morphs.iter().any(|x| x == m));
        if !all_present {
            continue;
        }
        let attr = if *tag == "sampa" {
            "phonemes"
        } else {
            "sigmlName"
        };
        let mut el = Element::new(*tag).with_attr(attr, *name);
        for group in seq.iter() {
            match group {
                [(m, a, t)] => el.children.push(morph_element(m, *a, t)),
                _ => {
                    let mut par = Element::new("par_morph");
                    for (m, a, t) in group.iter() {
                        par.children.push(morph_element(m, *a, t));
                    }
                    el.children.push(par);
                }
            }
        }
        root.children.push(el);
        count += 1;
    }
    (root, count)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nonmanuals::{NonmanualKind, Nonmanuals};

    #[test]
    fn names_map_or_drop() {
        assert_eq!(arp_name("jawd").as_deref(), Some("jawd"));
        assert_eq!(arp_name("eyeBlinkLeft").as_deref(), Some("eylc"));
        assert_eq!(arp_name("aa").as_deref(), Some("aaa"));
        assert_eq!(arp_name("Blink_R").as_deref(), Some("eyrc"));
        assert_eq!(arp_name("mouthDimpleLeft"), None);
        assert_eq!(arp_name("Body"), None);
    }

    #[test]
    fn generated_nonmanuals_parse_and_keep_only_what_the_mesh_has() {
        let (tree, n) = nonmanuals(&["aaa".into(), "lbru".into(), "rbru".into()]);
        let text = tree.to_xml_document();
        let nm = Nonmanuals::parse(&text).unwrap();
        assert_eq!(nm.entries.len(), n);
        assert!(nm.warnings.is_empty(), "{:?}", nm.warnings);
        assert!(nm.get(NonmanualKind::EyeBrows, "RB").is_some());
        assert!(
            nm.get(NonmanualKind::EyeBrows, "FU").is_none(),
            "no lbrd/rbrd"
        );
        assert!(nm.phoneme("a").is_some() && nm.phoneme("a:").is_some());
        assert!(nm.phoneme("p").is_none(), "no mbp");
        // Bone-driven entries need no mesh morph.
        assert!(nm.get(NonmanualKind::HeadMovement, "SH").is_some());
        assert_eq!(nm.mesh_morph_names(), ["aaa", "lbru", "rbru"]);
    }
}
