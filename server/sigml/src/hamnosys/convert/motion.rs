//! Actions (rules M1–M19) and repetitions (R1–R6).

use super::handconfig;
use super::location;
use super::{digits, flag, incrdecr_name, size_name, suffix};
use crate::hamnosys::symbols::Sym;
use crate::hamnosys::syntax::*;
use crate::tree::Element;

/// The motion element of an action with its target and repetition.
pub fn action(a: &Action) -> Vec<Element> {
    let mut el = match &a.kind {
        ActionKind::Move { motion, target } => {
            let Some(mut m) = action1(motion) else {
                return Vec::new();
            };
            match target {
                None => m,
                Some(t) => {
                    let (loc, bounce) = match t {
                        Target::Constellation(hc) => (location::constellation(hc), false),
                        Target::Location(l, b) => (location::location1(l), *b),
                        Target::Two(l) => (location::location2(l), false),
                    };
                    flag(&mut m, "bouncing", bounce);
                    // The converter adds a one-hand target of a posture change to the same
                    // tgt_motion, but nests it for a two-hand target (corpus: absorb, allah).
                    let merge = !matches!(t, Target::Two(_));
                    if is_posture_change(&m) && merge {
                        // A replacement followed by a location: one tgt_motion for both.
                        m.children.push(loc);
                        m
                    } else {
                        Element::new("tgt_motion").with_child(m).with_child(loc)
                    }
                }
            }
        }
        ActionKind::Par(v) => group("par_motion", v.iter().flat_map(action).collect()),
        ActionKind::Seq(v) => group("seq_motion", v.iter().flat_map(action).collect()),
        ActionKind::Fused(v) => {
            let mut g = group("seq_motion", v.iter().flat_map(action).collect());
            if g.name == "seq_motion" {
                g.set_attr("fused", "true");
            }
            g
        }
        ActionKind::NonManual { site, action: a } => {
            let mut el = Element::new("nonman_motion").with_child(location::bodypart(site));
            el.children.extend(action(a));
            el
        }
        ActionKind::Split { dom, nondom } => split(
            one_or_seq(dom.iter().flat_map(action).collect()),
            one_or_seq(nondom.iter().flat_map(action).collect()),
        ),
        ActionKind::SplitTarget {
            dom,
            nondom,
            target,
        } => {
            let s = split(
                one_or_seq(dom.iter().filter_map(action1).collect()),
                one_or_seq(nondom.iter().filter_map(action1).collect()),
            );
            Element::new("tgt_motion")
                .with_child(s)
                .with_child(location::location2(target))
        }
    };
    if let Some(r) = &a.rep {
        el = repetition(r, el);
    }
    vec![el]
}

/// A posture change (`tgt_motion` starting with `changeposture`), to which a following
/// target location is added.
fn is_posture_change(m: &Element) -> bool {
    m.name == "tgt_motion"
        && m.children
            .first()
            .is_some_and(|c| c.name == "changeposture")
}

/// A bracketed group; the converter writes a group of one motion as that motion.
fn group(name: &str, mut children: Vec<Element>) -> Element {
    if children.len() == 1 {
        return children.remove(0);
    }
    let mut g = Element::new(name);
    g.children = children;
    g
}

fn one_or_seq(mut v: Vec<Element>) -> Element {
    if v.len() == 1 {
        v.remove(0)
    } else {
        group("seq_motion", v)
    }
}

fn split(a: Element, b: Element) -> Element {
    Element::new("split_motion").with_child(a).with_child(b)
}

fn repetition(r: &Repetitions, inner: Element) -> Element {
    let mut inner = inner;
    let alt = |el: &mut Element| {
        flag(el, "alternating", r.alternating >= 1);
        flag(el, "second_alternating", r.alternating >= 2);
    };
    if r.kind == RepKind::None {
        // Alternation without a repetition: on the motion itself; for a bracketed group the
        // converter also copies it onto every simple motion inside (rule R6), which says the
        // same thing again and is kept for conformance.
        if matches!(inner.name.as_str(), "par_motion" | "seq_motion") {
            let children = std::mem::take(&mut inner.children);
            inner.children = children
                .into_iter()
                .map(|mut c| {
                    if is_simple(&c.name) {
                        alt(&mut c);
                    }
                    c
                })
                .collect();
        }
        alt(&mut inner);
        return inner;
    }
    let mut el = Element::new("rpt_motion");
    match &r.kind {
        RepKind::None => {}
        RepKind::ApproxEllipse(e) => {
            el.set_attr("repetition", "fromstart_several");
            el.set_attr("approx_repetition", "true");
            el.set_attr("ellipse_direction", suffix(*e, "hamellipse"));
        }
        RepKind::Plain { first, second, etc } => {
            el.set_attr("repetition", repetition_name(*first));
            if let Some(s) = second {
                el.set_attr("second_repetition", repetition_name(*s));
            }
            flag(&mut el, "approx_repetition", *etc);
        }
        RepKind::Moving {
            rep,
            arrow,
            size,
            sizechange,
        } => {
            el.set_attr("repetition", repetition_name(*rep));
            el.set_attr("repetition_baseshift", suffix(*arrow, "hammove"));
            if let Some(s) = size {
                el.set_attr("baseshift_size", size_name(*s));
            }
            if let Some(sc) = sizechange {
                el.set_attr("baseshift_incrdecr", incrdecr_name(sc.dir));
                if let Some(s) = sc.size {
                    el.set_attr("baseshift_incrdecr_size", size_name(s));
                }
            }
        }
    }
    if let Some(sc) = r.sizechange {
        el.set_attr("repetition_incrdecr", incrdecr_name(sc.dir));
        if let Some(s) = sc.size {
            el.set_attr("repetition_incrdecr_size", size_name(s));
        }
    }
    alt(&mut el);
    el.children.push(inner);
    el
}

fn is_simple(name: &str) -> bool {
    matches!(
        name,
        "directedmotion" | "circularmotion" | "wristmotion" | "crossmotion" | "fingerplay"
    )
}

fn repetition_name(s: Sym) -> &'static str {
    match s {
        Sym::Repeatfromstart => "fromstart",
        Sym::Repeatfromstartseveral => "fromstart_several",
        Sym::Repeatcontinue => "continue",
        Sym::Repeatcontinueseveral => "continue_several",
        _ => "reverse",
    }
}

/// The element of an `action1` (no target, no repetition).
pub fn action1(a: &Action1) -> Option<Element> {
    Some(match a {
        Action1::NoMotion => Element::new("nomotion"),
        Action1::Move {
            mv,
            manner,
            bouncing,
        } => {
            let mut el = simple(mv);
            // The converter loses manner symbols after a wrist motion (corpus: cook, tabla,
            // maybe, ...); reproduced so that players see what JASigning users saw.
            if el.name != "wristmotion" {
                for m in manner {
                    flag(&mut el, suffix(*m, "ham"), true);
                }
            }
            flag(&mut el, "bouncing", *bouncing);
            el
        }
        Action1::FingerplayDigits(ds) => Element::new("fingerplay").with_attr("digits", digits(ds)),
        Action1::Par(v) => group("par_motion", v.iter().filter_map(action1).collect()),
        Action1::Seq(v) => group("seq_motion", v.iter().filter_map(action1).collect()),
        Action1::Fused(v) => {
            let mut g = group("seq_motion", v.iter().filter_map(action1).collect());
            if g.name == "seq_motion" {
                g.set_attr("fused", "true");
            }
            g
        }
    })
}

fn simple(mv: &SimpleMove) -> Element {
    let mut el = match &mv.kind {
        MoveKind::Straight {
            dir,
            between,
            size,
            arcs,
            zigzag,
        } => {
            let mut el =
                Element::new("directedmotion").with_attr("direction", suffix(*dir, "hammove"));
            if let Some(b) = between {
                el.set_attr("second_direction", suffix(*b, "hammove"));
            }
            if let Some(s) = size {
                el.set_attr("size", size_name(*s));
            }
            if let Some(a) = arcs {
                el.set_attr("curve", curve_value(a.first, a.second));
                if let Some(s) = a.size {
                    el.set_attr("curve_size", size_name(s));
                }
            }
            if let Some(z) = zigzag {
                el.set_attr("zigzag_style", suffix(z.style, "ham"));
                if let Some(s) = z.size {
                    el.set_attr("zigzag_size", size_name(s));
                }
                if let Some(e) = z.ellipse {
                    el.set_attr("ellipse_direction", suffix(e, "hamellipse"));
                }
                if let Some(sc) = z.sizechange {
                    // The converter writes `incrdecr`, which directedmotion does not declare;
                    // the DTD's attributes are zigzag_incrdecr(_size) (§8.2 item 6).
                    el.set_attr("zigzag_incrdecr", incrdecr_name(sc.dir));
                    if let Some(s) = sc.size {
                        el.set_attr("zigzag_incrdecr_size", size_name(s));
                    }
                }
            }
            el
        }
        MoveKind::Circle {
            axis,
            between,
            size,
            revolutions,
            ellipse,
            sizechange,
        } => {
            let mut el =
                Element::new("circularmotion").with_attr("axis", suffix(*axis, "hamcircle"));
            if let Some(b) = between {
                el.set_attr("second_axis", suffix(*b, "hamcircle"));
            }
            if let Some(s) = size {
                el.set_attr("size", size_name(*s));
            }
            if let Some(s) = revolutions.start {
                el.set_attr("start", suffix(s, "hamclock"));
            }
            flag(&mut el, "clockplus", revolutions.full >= 1);
            flag(&mut el, "second_clockplus", revolutions.full >= 2);
            if let Some(e) = revolutions.end {
                el.set_attr("end", suffix(e, "hamclock"));
            }
            if let Some((e, esize)) = ellipse {
                el.set_attr("ellipse_direction", suffix(*e, "hamellipse"));
                if let Some(s) = esize {
                    // The converter writes a size after the ellipse into `size`.
                    el.set_attr("size", size_name(*s));
                }
            }
            if let Some(sc) = sizechange {
                el.set_attr("incrdecr", incrdecr_name(sc.dir));
                if let Some(s) = sc.size {
                    el.set_attr("incrdecr_size", size_name(s));
                }
            }
            el
        }
        MoveKind::Cross(s, size) => {
            // The converter drops these obsolete symbols; the DTD has an element for them.
            let cross = if *s == Sym::Movecross { "plus" } else { "x" };
            let mut el = Element::new("crossmotion").with_attr("cross", cross);
            if let Some(s) = size {
                el.set_attr("size", size_name(*s));
            }
            el
        }
        MoveKind::Wrist(s, size) => {
            let mut el = Element::new("wristmotion").with_attr("motion", suffix(*s, "ham"));
            if let Some(s) = size {
                el.set_attr("size", size_name(*s));
            }
            el
        }
        MoveKind::Replace(r) => {
            let mut el = Element::new("tgt_motion");
            el.children = handconfig::replacement(r);
            el
        }
        MoveKind::Fingerplay => Element::new("fingerplay"),
    };
    if let Some(b) = &mv.brushing {
        el.children.push(location::location1(b));
    }
    if let Some(d) = mv.coref_tag {
        el.set_attr("def_locname", super::digit_char(d).to_string());
    }
    el
}

/// Two arcs (up/down then left/right, or the reverse) combine into a diagonal curve.
fn curve_value(first: Sym, second: Option<Sym>) -> String {
    let a = suffix(first, "hamarc");
    match second.map(|s| suffix(s, "hamarc")) {
        None => a.to_string(),
        Some(b) if "ud".contains(a) => format!("{a}{b}"),
        Some(b) => format!("{b}{a}"),
    }
}
