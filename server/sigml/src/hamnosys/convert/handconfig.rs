//! Hand configuration: handshape, extended finger direction, palm orientation (rules H1–H16)
//! and the initial configuration of one or two hands with its location.

use super::location;
use super::{digit_char, flag, suffix};
use crate::hamnosys::symbols::Sym;
use crate::hamnosys::syntax::*;
use crate::tree::Element;

/// The initial configuration and location, appended to `out`.
pub fn config(c: &Config, out: &mut Vec<Element>) {
    match c {
        Config::One { hand, location } => {
            handcfg1(hand, out);
            out.extend(location.as_ref().map(location::location1));
        }
        Config::Two { hand, location } => {
            match hand {
                HandCfg2::Shared { shape, orient } => {
                    out.push(match shape {
                        Handshape2::One(h) => handshape(h),
                        Handshape2::Split(a, b) => split(handshape(a), handshape(b)),
                    });
                    match orient {
                        None => {
                            // The converter writes two empty handconfigs for the missing
                            // orientation (rule H1); harmless, and kept for conformance.
                            out.push(Element::new("handconfig"));
                            out.push(Element::new("handconfig"));
                        }
                        Some(Orient2::Shared(ExtFiDir2::Split(e1, e2), PalmOr2::Split(p1, p2))) => {
                            // Both parts split: one split_handconfig with both attributes.
                            out.push(split(
                                orient_hc(Some(&(*e1, *p1))),
                                orient_hc(Some(&(*e2, *p2))),
                            ));
                        }
                        Some(Orient2::Shared(e, p)) => {
                            out.push(match e {
                                ExtFiDir2::One(e) => extfidir_hc(e),
                                ExtFiDir2::Split(a, b) => split(extfidir_hc(a), extfidir_hc(b)),
                            });
                            out.push(match p {
                                PalmOr2::One(p) => palmor_hc(p),
                                PalmOr2::Split(a, b) => split(palmor_hc(a), palmor_hc(b)),
                            });
                        }
                        Some(Orient2::Split(a, b)) => {
                            out.push(split(orient_hc(Some(a)), orient_hc(Some(b))));
                        }
                    }
                }
                HandCfg2::Split(a, b) => {
                    out.push(split(handshape(&a.shape), handshape(&b.shape)));
                    out.push(split(
                        orient_hc(a.orient.as_ref()),
                        orient_hc(b.orient.as_ref()),
                    ));
                }
            }
            out.extend(location.as_ref().map(location::location2));
        }
        Config::NondomLocation { hand, location } => {
            // The converter loses the "non-dominant hand" meaning here (§8.2 item 8); a plain
            // location is the closest the gestural form has without a dominant location.
            handcfg1(hand, out);
            out.push(location::location1(location));
        }
        Config::SplitLocation { hand, dom, nondom } => {
            handcfg1(hand, out);
            out.push(match nondom {
                Some(n) => split_location(location::location1(dom), location::location1(n)),
                None => location::location1(dom),
            });
        }
    }
}

fn split_location(a: Element, b: Element) -> Element {
    Element::new("split_location").with_child(a).with_child(b)
}

/// A one-hand configuration: the handshape, then extended finger direction and palm
/// orientation in one element.
fn handcfg1(h: &HandCfg1, out: &mut Vec<Element>) {
    out.push(handshape(&h.shape));
    out.push(orient_hc(h.orient.as_ref()));
}

fn split(a: Element, b: Element) -> Element {
    Element::new("split_handconfig").with_child(a).with_child(b)
}

fn orient_hc(o: Option<&(ExtFiDir1, PalmOr1)>) -> Element {
    let mut hc = Element::new("handconfig");
    if let Some((e, p)) = o {
        extfidir_attrs(e, &mut hc);
        palmor_attrs(p, &mut hc);
    }
    hc
}

pub fn extfidir_hc(e: &ExtFiDir1) -> Element {
    let mut hc = Element::new("handconfig");
    extfidir_attrs(e, &mut hc);
    hc
}

pub fn palmor_hc(p: &PalmOr1) -> Element {
    let mut hc = Element::new("handconfig");
    palmor_attrs(p, &mut hc);
    hc
}

/// The 26-direction value of an extended finger direction; two symbols merge their letters in
/// the order up/down, out/in, left/right (`ol` + `uo` = `uol`).
pub fn efd_value(e: &Efd) -> String {
    let a = suffix(e.0, "hamextfinger");
    let Some(second) = e.1 else {
        return a.to_string();
    };
    let b = suffix(second, "hamextfinger");
    let letters: Vec<char> = a.chars().chain(b.chars()).collect();
    let mut out = String::new();
    for group in ["ud", "oi", "lr"] {
        if let Some(c) = letters.iter().find(|c| group.contains(**c)) {
            out.push(*c);
        }
    }
    out
}

pub fn extfidir_attrs(e: &ExtFiDir1, hc: &mut Element) {
    hc.set_attr("extfidir", efd_value(&e.dir));
    if let Some(b) = &e.between {
        hc.set_attr("second_extfidir", efd_value(b));
    }
    flag(hc, "rel_extfidir", e.relative);
}

pub fn palmor_attrs(p: &PalmOr1, hc: &mut Element) {
    hc.set_attr("palmor", suffix(p.dir, "hampalm"));
    if let Some(b) = p.between {
        hc.set_attr("second_palmor", suffix(b, "hampalm"));
    }
    flag(hc, "approx_palmor", p.approx);
    flag(hc, "rel_palmor", p.relative);
}

#[derive(Clone, Copy, PartialEq)]
enum Family {
    Cee,
    Pinch,
    Other,
}

fn family(class: Sym) -> Family {
    match class {
        Sym::Cee12 | Sym::Ceeall | Sym::Cee12open => Family::Cee,
        Sym::Pinch12 | Sym::Pinchall | Sym::Pinch12open => Family::Pinch,
        _ => Family::Other,
    }
}

fn shape_name(class: Sym) -> &'static str {
    match class {
        Sym::Flathand => "flat",
        s => suffix(s, "ham"),
    }
}

pub fn bend_name(b: Sym) -> &'static str {
    match b {
        Sym::Fingerstraightmod => "bent",
        Sym::Fingerbendmod => "round",
        Sym::Fingerhookedmod => "hooked",
        Sym::Doublebent => "dblbent",
        _ => "dblhooked",
    }
}

/// Thumb attribute of a base form: `thumbpos` for most shapes, `ceeopening` for cee shapes,
/// nothing for pinches (rule H3).
fn thumb_attr(class: Sym, thumb: Sym) -> Option<(&'static str, &'static str)> {
    match (family(class), thumb) {
        (Family::Pinch, _) => None,
        (Family::Cee, Sym::Thumbacrossmod) => Some(("ceeopening", "tight")),
        (Family::Cee, Sym::Thumbopenmod) => Some(("ceeopening", "slack")),
        (Family::Cee, _) => None,
        (Family::Other, Sym::Thumboutmod) => Some(("thumbpos", "out")),
        (Family::Other, Sym::Thumbacrossmod) => Some(("thumbpos", "across")),
        (Family::Other, _) => Some(("thumbpos", "opposed")),
    }
}

/// The `handconfig` with the handshape attributes (rules H2–H10).
pub fn handshape(h: &Handshape1) -> Element {
    let mut hc = Element::new("handconfig");
    handshape_attrs(h, &mut hc);
    hc
}

pub fn handshape_attrs(h: &Handshape1, hc: &mut Element) {
    let base = h.base;
    hc.set_attr("handshape", shape_name(base.class));
    flag(hc, "approx_shape", base.etc);
    if let Some((k, v)) = base.thumbpos.and_then(|t| thumb_attr(base.class, t)) {
        hc.set_attr(k, v);
    }
    if let Some(b) = base.bending {
        hc.set_attr("mainbend", bend_name(b));
    }
    if let Some(second) = h.between {
        hc.set_attr("second_handshape", shape_name(second.class));
        if let Some(b) = second.bending {
            hc.set_attr("second_mainbend", bend_name(b));
        }
        if let Some((k, v)) = second.thumbpos.and_then(|t| thumb_attr(second.class, t)) {
            hc.set_attr(&format!("second_{k}"), v);
        }
    }
    // Finger list (rule H7): its meaning depends on the base form.
    let listed: String = h.fingers.iter().map(|&(f, _)| digit_char(f)).collect();
    let bent = base.bending.is_some();
    // With a main bending, fingers that are not the selected fingers of a finger2/finger23
    // shape are exempted from it (for pinches and cees the combining fingers are both).
    let special = match base.class {
        Sym::Finger2 => listed.len() == 1,
        Sym::Finger23 | Sym::Finger23spread => listed.len() >= 2,
        Sym::Pinch12 | Sym::Pinch12open | Sym::Cee12 | Sym::Cee12open => !listed.is_empty(),
        _ => false,
    };
    if special {
        hc.set_attr("specialfingers", listed.as_str());
    }
    let mut exempted = String::new();
    if bent && (!special || family(base.class) != Family::Other) {
        exempted.push_str(&listed);
    }
    if let Some(&(f, _)) = h.fingers.iter().find(|(_, opposed)| *opposed) {
        hc.set_attr("opposedfinger", digit_char(f).to_string());
    }
    if h.thumb == Some(ThumbSpecial::Thumb) && bent {
        exempted.push('1');
    }
    if !exempted.is_empty() {
        hc.set_attr("exempteddigits", exempted);
    }
    for &(d, b) in &h.digit_bends {
        hc.set_attr(&format!("bend{}", digit_char(d)), bend_name(b));
    }
    for (i, &(a, part, b)) in h.crossings.iter().take(2).enumerate() {
        let prefix = if i == 0 { "" } else { "second_" };
        hc.set_attr(
            &format!("{prefix}contactpair"),
            format!("{}{}", digit_char(a), digit_char(b)),
        );
        hc.set_attr(&format!("{prefix}contactkind"), suffix(part, "hamfinger"));
    }
    match h.thumb {
        Some(ThumbSpecial::Between(a, b)) => hc.set_attr(
            "thumbbetween",
            format!("{}{}", digit_char(a), digit_char(b)),
        ),
        Some(ThumbSpecial::Enclosed) => flag(hc, "thumbenclosed", true),
        Some(ThumbSpecial::Contact(p)) => hc.set_attr("thumbcontact", suffix(p, "hamfinger")),
        Some(ThumbSpecial::Thumb) | None => {}
    }
}

/// Elements of a posture change after `hamreplace` (rule M12): `changeposture`, then the new
/// handshape and the new orientation.
pub fn replacement(r: &Replacement) -> Vec<Element> {
    let mut out = vec![Element::new("changeposture")];
    if let Some(shape) = &r.shape {
        let mut hc = handshape(shape);
        if let Some(sc) = r.sizechange {
            let order = if sc.dir == Sym::Increasing {
                "towards_pinky"
            } else {
                "towards_thumb"
            };
            hc.set_attr("successivefingers", order);
        }
        out.push(hc);
    }
    match &r.tail {
        ReplaceTail::None => {}
        ReplaceTail::Plain(t) => out.push(tail_hc(Some(t))),
        ReplaceTail::Split(a, b) => out.push(split(tail_hc(Some(a)), tail_hc(b.as_ref()))),
    }
    out
}

fn tail_hc(t: Option<&Tail>) -> Element {
    let mut hc = Element::new("handconfig");
    if let Some(t) = t {
        if let Some(e) = &t.extfidir {
            extfidir_attrs(e, &mut hc);
        }
        if let Some(p) = &t.palmor {
            palmor_attrs(p, &mut hc);
        }
    }
    hc
}
