//! Locations (rules L1–L15): body and arm sites, sites on the other hand, hand
//! constellations, split locations, and non-manual articulators named by a site.

use super::{digits, flag, suffix};
use crate::hamnosys::symbols::Sym;
use crate::hamnosys::syntax::*;
use crate::tree::Element;

pub fn location1(l: &Location1) -> Element {
    match l {
        Location1::CorefRef(d) => {
            Element::new("use_locname").with_attr("use_locname", super::digit_char(*d).to_string())
        }
        Location1::Hand(h) => location_hand(h),
        Location1::BodyArm(b) => location_bodyarm(b),
    }
}

pub fn location2(l: &Location2) -> Element {
    match l {
        Location2::One(l) => location1(l),
        Location2::Constellation(hc, body) => {
            let mut el = constellation(hc);
            el.children.extend(body.as_ref().map(location_bodyarm));
            el
        }
        Location2::Split(a, b) => Element::new("split_location")
            .with_child(location1(a))
            .with_child(location1(b)),
    }
}

/// A hand constellation: the relation between the hands and, optionally, the site on each.
pub fn constellation(hc: &HandConstellation) -> Element {
    let mut el = Element::new("handconstellation");
    if let Some((a, b)) = &hc.pair {
        el.children.push(location_hand(a));
        el.children.push(location_hand(b));
    }
    match &hc.contact {
        Contact::Plain(c) => el.set_attr("contact", contact_name(*c)),
        Contact::OfHand {
            contact,
            first,
            second,
        } => {
            // `[ contact site ]` on its own: the same site on both hands (rule L12).
            el.set_attr("contact", contact_name(*contact));
            let site = contact_site(first, second.as_ref());
            el.children.push(site.clone());
            el.children.push(site);
        }
    }
    el
}

fn contact_name(c: Sym) -> &'static str {
    suffix(c, "ham")
}

fn location_bodyarm(b: &LocationBodyArm) -> Element {
    let mut el = Element::new("location_bodyarm");
    match b {
        LocationBodyArm::Neutral { armextended } => {
            if *armextended {
                el.set_attr("contact", "armextended");
            }
        }
        LocationBodyArm::Site {
            first,
            second,
            behind,
            contact,
        } => {
            level_attrs(first, "", &mut el);
            if let Some(s) = second {
                level_attrs(s, "second_", &mut el);
            }
            flag(&mut el, "behind", *behind);
            add_contact(contact.as_ref(), &mut el);
        }
    }
    el
}

fn add_contact(contact: Option<&Contact>, el: &mut Element) {
    match contact {
        None => {}
        Some(Contact::Plain(c)) => el.set_attr("contact", contact_name(*c)),
        Some(Contact::OfHand {
            contact,
            first,
            second,
        }) => {
            el.set_attr("contact", contact_name(*contact));
            el.children.push(contact_site(first, second.as_ref()));
        }
    }
}

/// The site of the moving hand that makes a contact (`[ contact site ]`).
fn contact_site(first: &ContactSite, second: Option<&ContactSite>) -> Element {
    let mut el = Element::new("location_hand");
    for (site, prefix) in std::iter::once((first, "")).chain(second.map(|s| (s, "second_"))) {
        match site {
            ContactSite::Hand(h) => hand_level_attrs(h, prefix, &mut el),
            ContactSite::Arm(a) => level_attrs(a, prefix, &mut el),
        }
    }
    el
}

fn site_name(l: &Level) -> &'static str {
    match (l.site, l.upper_lower) {
        (Sym::Eyes, Some(Sym::Doublebent)) => "uppereyelid",
        (Sym::Eyes, Some(_)) => "lowereyelid",
        (Sym::Lips, Some(Sym::Doublebent)) => "upperlip",
        (Sym::Lips, Some(_)) => "lowerlip",
        (Sym::Teeth, Some(Sym::Doublebent)) => "upperteeth",
        (Sym::Teeth, Some(_)) => "lowerteeth",
        (s, _) => suffix(s, "ham"),
    }
}

/// Side written before a site means the left side, after it the right side (§6.4.6 rule 7).
fn side_value(l_before: Option<Sym>, l_after: Option<Sym>) -> Option<&'static str> {
    match (l_before, l_after) {
        (Some(Sym::Lrat), _) => Some("left_at"),
        (Some(_), _) => Some("left_beside"),
        (None, Some(Sym::Lrat)) => Some("right_at"),
        (None, Some(_)) => Some("right_beside"),
        (None, None) => None,
    }
}

fn dorsal_palmar(s: Sym) -> &'static str {
    if s == Sym::Palm { "palmar" } else { "dorsal" }
}

fn level_attrs(l: &Level, prefix: &str, el: &mut Element) {
    el.set_attr(&format!("{prefix}location"), site_name(l));
    if let Some(dp) = l.dorsal_palmar {
        el.set_attr(&format!("{prefix}side"), dorsal_palmar(dp));
    }
    if let Some(side) = side_value(l.side_before, l.side_after) {
        el.set_attr(&format!("{prefix}side"), side);
    }
    if l.etc {
        let name = if prefix.is_empty() {
            "approx_location".to_string()
        } else {
            format!("approx_{prefix}location")
        };
        el.set_attr(&name, "true");
    }
}

fn hand_level_attrs(h: &HandLevel, prefix: &str, el: &mut Element) {
    let mut palmar_normalised = false;
    match &h.site {
        HandSite::Part(Sym::Wristpulse) => {
            el.set_attr(&format!("{prefix}location"), "wristback");
            palmar_normalised = true;
        }
        HandSite::Part(p) => el.set_attr(&format!("{prefix}location"), suffix(*p, "ham")),
        HandSite::FingerPart(part, ds) => {
            palmar_normalised = finger_part(*part, prefix, el);
            if !ds.is_empty() {
                el.set_attr(&format!("{prefix}digits"), digits(ds));
            }
        }
        HandSite::Digits(ds, part) => {
            el.set_attr(&format!("{prefix}digits"), digits(ds));
            if let Some(part) = part {
                palmar_normalised = finger_part(*part, prefix, el);
            }
        }
    }
    if palmar_normalised {
        el.set_attr(&format!("{prefix}side"), "palmar");
    }
    if let Some(dp) = h.dorsal_palmar {
        el.set_attr(&format!("{prefix}side"), dorsal_palmar(dp));
    }
    if let Some(side) = side_value(h.side_before, h.side_after) {
        el.set_attr(&format!("{prefix}side"), side);
    }
}

/// A finger part as a location; the HamNoSys 3 finger pad becomes the palmar side of the nail.
fn finger_part(part: Sym, prefix: &str, el: &mut Element) -> bool {
    if part == Sym::Fingerpad {
        el.set_attr(&format!("{prefix}location"), "nail");
        true
    } else {
        el.set_attr(&format!("{prefix}location"), suffix(part, "hamfinger"));
        false
    }
}

fn location_hand(h: &LocationHand) -> Element {
    let mut el = Element::new("location_hand");
    hand_level_attrs(&h.first, "", &mut el);
    if let Some(s) = &h.second {
        hand_level_attrs(s, "second_", &mut el);
    }
    add_contact(h.contact.as_ref(), &mut el);
    el
}

/// `<handconfig bodypart=... side=.../>` naming a non-manual articulator (rule H16, M18).
pub fn bodypart(l: &Level) -> Element {
    let mut el = Element::new("handconfig").with_attr("bodypart", site_name(l));
    if let Some(side) = side_value(l.side_before, l.side_after) {
        el.set_attr("side", side);
    }
    if let Some(dp) = l.dorsal_palmar {
        el.set_attr("side", dorsal_palmar(dp));
    }
    el
}
