//! The XML files of an imported avatar: asd.xml (joints in the reference pose = the bind
//! pose, skeleton scale, feature sites) and config.xml (only what differs per avatar).

use glam::Vec3;

use super::meshbuild::UNITS_PER_METRE;
use super::rig::Rig;
use super::sites::SitePoint;
use crate::avatardef::AvatarDef;
use crate::validate::standard_sites;
use crate::xml::Element;

/// A number with `decimals` places, without a negative zero.
pub fn num(v: f32, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn vec_text(v: Vec3, d: usize) -> String {
    format!("{} {} {}", num(v.x, d), num(v.y, d), num(v.z, d))
}

/// asd.xml as an element tree. Joint positions and rotations are the avatardef bind pose (6
/// decimals); sites are in their owner's frame, in internal units (3 decimals = 0.01 mm).
pub fn asd(name: &str, def: &AvatarDef, rig: &Rig, sites: &[SitePoint]) -> Element {
    let order = standard_sites();
    let rank = |n: &str| order.iter().position(|s| s == n).unwrap_or(usize::MAX);
    let mut elements: Vec<Element> = def
        .skeleton
        .iter()
        .map(|b| {
            let q = b.rotation;
            Element::new("joint")
                .with_attr("name", b.name.name())
                .with_attr("position", vec_text(b.translation, 6))
                .with_attr(
                    "rotation",
                    format!(
                        "{} {} {} {}",
                        num(q.x, 6),
                        num(q.y, 6),
                        num(q.z, 6),
                        num(q.w, 6)
                    ),
                )
        })
        .collect();
    let mut ordered: Vec<&SitePoint> = sites.iter().collect();
    ordered.sort_by_key(|s| (rank(&s.name), s.name.clone()));
    for s in ordered {
        let (Some(bone), Some(el)) = (rig.bones.get(s.owner), elements.get_mut(s.owner)) else {
            continue;
        };
        let local = bone.rotation.inverse() * (s.position - bone.position) * UNITS_PER_METRE;
        el.children.push(
            Element::new("feature")
                .with_attr("name", s.name.clone())
                .with_attr("position", vec_text(local, 3)),
        );
    }
    // Nest children under parents (children after the sites), last bone first so that each
    // subtree is complete when it is moved into its parent.
    let parents: Vec<Option<usize>> = rig.bones.iter().map(|b| b.parent).collect();
    let mut slots: Vec<Option<Element>> = elements.into_iter().map(Some).collect();
    for i in (0..slots.len()).rev() {
        if let Some(p) = parents.get(i).copied().flatten().filter(|&p| p < i)
            && let Some(child) = slots.get_mut(i).and_then(Option::take)
            && let Some(Some(parent)) = slots.get_mut(p)
        {
            // Inserted in reverse, so put each child before its later siblings.
            let first_joint = parent
                .children
                .iter()
                .position(|c| c.name == "joint")
                .unwrap_or(parent.children.len());
            parent.children.insert(first_joint, child);
        }
    }
    let mut skeleton = Element::new("skeleton").with_attr("scale", num(1.0 / UNITS_PER_METRE, 6));
    skeleton.children.extend(slots.into_iter().flatten());
    Element::new("avatarStaticData")
        .with_attr("version", "1.0")
        .with_child(
            Element::new("avatar")
                .with_attr("name", format!("arp-{name}"))
                .with_attr("version", "1.0")
                .with_child(skeleton),
        )
}

/// The average over both sides of the distance between two sites (`{side}` in the names).
fn span(sites: &[SitePoint], a: &str, b: &str) -> Option<f32> {
    let get = |n: String| sites.iter().find(|s| s.name == n).map(|s| s.position);
    let mut d = Vec::new();
    for side in ["L", "R"] {
        if let (Some(p), Some(q)) = (
            get(a.replace("{side}", side)),
            get(b.replace("{side}", side)),
        ) {
            d.push((p - q).length());
        }
    }
    (!d.is_empty()).then(|| d.iter().sum::<f32>() / d.len() as f32)
}

/// Arm length (shoulder to wrist joint, mean of both sides) of anna, the avatar COMMON's
/// absolute sizes were tuned on: (7.1 + 6.64) units × 0.04445 m.
const REFERENCE_ARM_M: f32 = 0.6107;

/// config.xml with the avatar-specific overrides only; COMMON supplies everything else.
///
/// * `signingspace`: `nearbelly` 0.3, as every JASigning avatar sets it (COMMON's 0.10 puts
///   the "near" sites inside the belly), and `torsositesize` (an absolute size) scaled by the
///   arm length. The other spacings are multiples of the arm length already.
/// * `avatargeometry`: thumb ratio from the bone lengths, limb thicknesses from the arm sites,
///   and the fingertip ratios (last phalanx / the one before) of all ten digits — a list of
///   same-tag elements must be given whole (avatar-files.md §2.1).
pub fn config(rig: &Rig, sites: &[SitePoint]) -> Element {
    let len = |n: &str| rig.bone(n).map(|b| b.length);
    let mut arm = Vec::new();
    for side in ["L", "R"] {
        if let (Some(u), Some(l)) = (len(&format!("{side}UPA")), len(&format!("{side}LRA"))) {
            arm.push(u + l);
        }
    }
    let arm = if arm.is_empty() {
        REFERENCE_ARM_M
    } else {
        arm.iter().sum::<f32>() / arm.len() as f32
    };
    let signing = Element::new("signingspace")
        .with_attr("nearbelly", "0.3")
        .with_attr("torsositesize", num(0.10 * arm / REFERENCE_ARM_M, 3));
    let mut geometry = Element::new("avatargeometry");
    let ratio = |a: &str, b: &str| -> Option<f32> {
        let mut r = Vec::new();
        for side in ["L", "R"] {
            if let (Some(x), Some(y)) = (len(&format!("{side}{a}")), len(&format!("{side}{b}")))
                && y > 0.0
            {
                r.push(x / y);
            }
        }
        (!r.is_empty()).then(|| r.iter().sum::<f32>() / r.len() as f32)
    };
    if let Some(t) = ratio("TH1", "IF1") {
        geometry.set_attr("thumbratio", num(t, 3));
    }
    for (attr, a, b) in [
        ("forearmthickness", "A-{side}LI", "A-{side}LO"),
        ("upperarmthickness", "A-{side}UI", "A-{side}UO"),
        ("wristsize", "A-{side}WI", "A-{side}WO"),
    ] {
        if let Some(d) = span(sites, a, b) {
            geometry.set_attr(attr, num(d, 3));
        }
    }
    let mut fingers = Element::new("fingergeometry");
    for side in ["left", "right"] {
        let s = if side == "left" { "L" } else { "R" };
        for (digit, code) in [(1, "TH"), (2, "IF"), (3, "MF"), (4, "RF"), (5, "PF")] {
            let (Some(l3), Some(l2)) = (len(&format!("{s}{code}3")), len(&format!("{s}{code}2")))
            else {
                continue;
            };
            if l2 <= 0.0 {
                continue;
            }
            fingers.children.push(
                Element::new("onefingergeometry")
                    .with_attr("digit", digit.to_string())
                    .with_attr("side", side)
                    .with_attr("tipratio", num(l3 / l2, 3)),
            );
        }
    }
    if fingers.children.len() == 10 {
        geometry.children.push(fingers);
    }
    Element::new("config")
        .with_child(signing)
        .with_child(geometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_fixed_places_and_no_negative_zero() {
        assert_eq!(num(-0.0000001, 3), "0.000");
        assert_eq!(num(-1.23456, 3), "-1.235");
        assert_eq!(num(2.0, 6), "2.000000");
    }
}
