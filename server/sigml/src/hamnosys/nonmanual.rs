//! HNS non-manual tiers (`hnm_*` elements) → `sign_nonmanual` (sigml.md §2.3).
//!
//! Each element goes to the tier its name says. The reference converter instead re-classifies
//! every code by its text (so `<hnm_eyebrows tag="WB"/>` becomes an eyelid movement, an
//! `hnm_extra` code starting with d/j/l/c/t a mouth gesture) and splits mouth pictures at
//! spaces; those are bugs we do not copy (§8.2 item 10).

use crate::tree::Element;

/// Gestural tiers in the order they must appear, each with its parallel group element.
const TIERS: &[(&str, &str)] = &[
    ("shoulder_tier", "shoulder_par"),
    ("body_tier", "body_par"),
    ("head_tier", "head_par"),
    ("eyegaze_tier", "eye_par"),
    ("facialexpr_tier", "facial_expr_par"),
    ("mouthing_tier", "mouthing_par"),
    ("extra_tier", "extra_par"),
];

/// (HNS element, tier index, gestural item element, item attribute)
const ITEMS: &[(&str, usize, &str, &str)] = &[
    ("hnm_shoulder", 0, "shoulder_movement", "movement"),
    ("hnm_body", 1, "body_movement", "movement"),
    ("hnm_head", 2, "head_movement", "movement"),
    ("hnm_eyegaze", 3, "eye_gaze", "direction"),
    ("hnm_eyebrows", 4, "eye_brows", "movement"),
    ("hnm_eyelids", 4, "eye_lids", "movement"),
    ("hnm_nose", 4, "nose", "movement"),
    ("hnm_mouthgesture", 5, "mouth_gesture", "movement"),
    ("hnm_mouthpicture", 5, "mouth_picture", "picture"),
    ("hnm_extra", 6, "extra_movement", "movement"),
];

/// Why a non-manual element cannot be converted.
#[derive(Debug, Clone, PartialEq)]
pub struct NonManualError {
    /// Index of the offending element among the children of `hamnosys_nonmanual`.
    pub index: usize,
    pub message: String,
}

/// The `sign_nonmanual` element for a `hamnosys_nonmanual`, or `None` when it has no items
/// (real files often carry an empty `hamnosys_nonmanual`).
pub fn sign_nonmanual(nm: &Element) -> Result<Option<Element>, NonManualError> {
    let mut tiers: Vec<Vec<Element>> = vec![Vec::new(); TIERS.len()];
    for (index, child) in nm.children.iter().enumerate() {
        let Some(&(_, tier, item, attr)) = ITEMS.iter().find(|(n, ..)| *n == child.name) else {
            return Err(NonManualError {
                index,
                message: format!("unknown non-manual element <{}>", child.name),
            });
        };
        if child.name == "hnm_mouthpicture" {
            // SAMPA is case-sensitive: the picture is passed through unchanged.
            let picture = child.attr("picture").unwrap_or("").trim();
            if picture.is_empty() {
                return Err(NonManualError {
                    index,
                    message: "hnm_mouthpicture without a picture attribute".into(),
                });
            }
            if let Some(items) = tiers.get_mut(tier) {
                items.push(Element::new(item).with_attr(attr, picture));
            }
            continue;
        }
        let tag = child.attr("tag").unwrap_or("").trim();
        if tag.is_empty() {
            return Err(NonManualError {
                index,
                message: format!("<{}> without a tag attribute", child.name),
            });
        }
        // `tag="RB|FU"` gives several simultaneous items; codes are upper-cased (as the
        // converter does: players only know the bare upper-case codes). A DTD long form
        // (`NO_nodding_up_and_down`) is reduced to its code; the extra tier is free text.
        for code in tag.split('|').map(str::trim).filter(|c| !c.is_empty()) {
            let code = match code.split_once('_') {
                Some((bare, _)) if child.name != "hnm_extra" && !bare.is_empty() => bare,
                _ => code,
            };
            if let Some(items) = tiers.get_mut(tier) {
                items.push(Element::new(item).with_attr(attr, code.to_uppercase()));
            }
        }
    }
    let mut out = Element::new("sign_nonmanual");
    for (items, (tier, par)) in tiers.into_iter().zip(TIERS) {
        if items.is_empty() {
            continue;
        }
        let mut t = Element::new(*tier);
        if items.len() == 1 {
            t.children = items;
        } else {
            let mut p = Element::new(*par);
            p.children = items;
            t.children.push(p);
        }
        out.children.push(t);
    }
    Ok((!out.children.is_empty()).then_some(out))
}
