//! Motions: simple, composite, repeated, targeted, non-manual.

use super::handshape::{read_hand_config, write_hand_config};
use super::location::{is_location, read_simple_location, write_simple_location};
use super::{
    Attrs, Result, error, no_children, put, put_flag, read_hand_config_item, read_location,
    read_timing, write_hand_config_item, write_location, write_timing,
};
use crate::document::{
    CircularMotion, DirectedMotion, Motion, MotionAttrs, MotionKind, NonmanualConfig,
    RepetitionAttrs, SimpleLocation, Zigzag,
};
use crate::tree::Element;

pub(crate) fn is_motion(name: &str) -> bool {
    matches!(
        name,
        "directedmotion"
            | "circularmotion"
            | "wristmotion"
            | "crossmotion"
            | "fingerplay"
            | "changeposture"
            | "nomotion"
            | "nonman_motion"
            | "par_motion"
            | "seq_motion"
            | "split_motion"
            | "rpt_motion"
            | "tgt_motion"
    )
}

fn read_attrs(a: &mut Attrs<'_>) -> Result<MotionAttrs> {
    Ok(MotionAttrs {
        timing: read_timing(a)?,
        fast: a.flag("fast")?,
        slow: a.flag("slow")?,
        tense: a.flag("tense")?,
        rest: a.flag("rest")?,
        halt: a.flag("halt")?,
        manner: a.get("manner")?,
        bouncing: a.flag("bouncing")?,
        fused: a.flag("fused")?,
        alternating: a.flag("alternating")?,
        second_alternating: a.flag("second_alternating")?,
        abs_motion: a.flag("abs_motion")?,
    })
}

fn write_attrs(el: &mut Element, m: &MotionAttrs) {
    write_timing(el, &m.timing);
    put_flag(el, "fast", m.fast);
    put_flag(el, "slow", m.slow);
    put_flag(el, "tense", m.tense);
    put_flag(el, "rest", m.rest);
    put_flag(el, "halt", m.halt);
    put(el, "manner", &m.manner);
    put_flag(el, "bouncing", m.bouncing);
    put_flag(el, "fused", m.fused);
    put_flag(el, "alternating", m.alternating);
    put_flag(el, "second_alternating", m.second_alternating);
    put_flag(el, "abs_motion", m.abs_motion);
}

/// The optional brushing-contact child of a directed or circular motion.
fn brushing(el: &Element) -> Result<Option<SimpleLocation>> {
    match el.children.as_slice() {
        [] => Ok(None),
        [c] => read_simple_location(c).map(Some),
        [_, c, ..] => Err(error(
            c,
            format!("<{}> holds at most one brushing location", el.name),
        )),
    }
}

fn read_zigzag(a: &mut Attrs<'_>) -> Result<Zigzag> {
    Ok(Zigzag {
        style: a.get("zigzag_style")?,
        size: a.get("zigzag_size")?,
        incrdecr: a.get("zigzag_incrdecr")?,
        incrdecr_size: a.get("zigzag_incrdecr_size")?,
    })
}

fn write_zigzag(el: &mut Element, z: &Zigzag, converter_spelling: bool) {
    put(el, "zigzag_style", &z.style);
    put(el, "zigzag_size", &z.size);
    let (incr, size) = if converter_spelling {
        ("incrdecr", "incrdecr_size")
    } else {
        ("zigzag_incrdecr", "zigzag_incrdecr_size")
    };
    put(el, incr, &z.incrdecr);
    put(el, size, &z.incrdecr_size);
}

/// The motion children of a composite motion, at least `min`.
fn motions(el: &Element, min: usize) -> Result<Vec<Motion>> {
    let out = el
        .children
        .iter()
        .map(read_motion)
        .collect::<Result<Vec<_>>>()?;
    if out.len() < min {
        return Err(error(
            el,
            format!("needs at least {min} motion(s), found {}", out.len()),
        ));
    }
    Ok(out)
}

/// Read any motion element.
pub(crate) fn read_motion(el: &Element) -> Result<Motion> {
    let mut a = Attrs::new(el);
    let name = el.name.as_str();
    // changeposture and nomotion do not take the common attribute set.
    let attrs = if matches!(name, "changeposture" | "nomotion") {
        MotionAttrs::default()
    } else {
        read_attrs(&mut a)?
    };
    let kind = match name {
        "directedmotion" => {
            let mut zigzag = read_zigzag(&mut a)?;
            let mut converter_incrdecr = false;
            let legacy = a.get("incrdecr")?;
            let legacy_size = a.get("incrdecr_size")?;
            if legacy.is_some() || legacy_size.is_some() {
                if zigzag.incrdecr.is_some() || zigzag.incrdecr_size.is_some() {
                    return Err(error(
                        el,
                        "both incrdecr and zigzag_incrdecr given (they mean the same)",
                    ));
                }
                zigzag.incrdecr = legacy;
                zigzag.incrdecr_size = legacy_size;
                converter_incrdecr = true;
            }
            MotionKind::Directed(DirectedMotion {
                direction: a.required("direction")?,
                size: a.get("size")?,
                second_direction: a.get("second_direction")?,
                second_size: a.get("second_size")?,
                curve: a.get("curve")?,
                curve_size: a.get("curve_size")?,
                zigzag,
                converter_incrdecr,
                ellipse_direction: a.get("ellipse_direction")?,
                def_locname: a.get("def_locname")?,
                brushing: brushing(el)?,
            })
        }
        "circularmotion" => MotionKind::Circular(CircularMotion {
            axis: a.required("axis")?,
            second_axis: a.get("second_axis")?,
            size: a.get("size")?,
            start: a.get("start")?,
            end: a.get("end")?,
            clockplus: a.flag("clockplus")?,
            second_clockplus: a.flag("second_clockplus")?,
            ellipse_direction: a.get("ellipse_direction")?,
            ellipse_size: a.get("ellipse_size")?,
            zigzag: read_zigzag(&mut a)?,
            incrdecr: a.get("incrdecr")?,
            incrdecr_size: a.get("incrdecr_size")?,
            def_locname: a.get("def_locname")?,
            brushing: brushing(el)?,
        }),
        "wristmotion" => {
            no_children(el)?;
            MotionKind::Wrist {
                motion: a.required("motion")?,
                size: a.get("size")?,
            }
        }
        "crossmotion" => {
            no_children(el)?;
            MotionKind::Cross(a.required("cross")?)
        }
        "fingerplay" => {
            no_children(el)?;
            MotionKind::Fingerplay {
                digits: a.get("digits")?,
            }
        }
        "changeposture" => {
            no_children(el)?;
            MotionKind::ChangePosture {
                def_locname: a.get("def_locname")?,
            }
        }
        "nomotion" => {
            no_children(el)?;
            MotionKind::NoMotion
        }
        "nonman_motion" => {
            let (articulator, motion) = articulator_and_motion(el)?;
            MotionKind::Nonmanual {
                articulator,
                motion: Box::new(motion),
            }
        }
        "par_motion" => MotionKind::Par(motions(el, 1)?),
        "seq_motion" => MotionKind::Seq(motions(el, 1)?),
        "split_motion" => match el.children.as_slice() {
            [d, n] => MotionKind::Split {
                dominant: Box::new(read_motion(d)?),
                nondominant: Box::new(read_motion(n)?),
            },
            _ => {
                return Err(error(
                    el,
                    format!(
                        "needs exactly two motions (dominant, non-dominant), found {}",
                        el.children.len()
                    ),
                ));
            }
        },
        "rpt_motion" => {
            let repetition = RepetitionAttrs {
                repetition: a.get("repetition")?,
                second_repetition: a.get("second_repetition")?,
                incrdecr: a.get("repetition_incrdecr")?,
                incrdecr_size: a.get("repetition_incrdecr_size")?,
                baseshift: a.get("repetition_baseshift")?,
                baseshift_size: a.get("baseshift_size")?,
                baseshift_incrdecr: a.get("baseshift_incrdecr")?,
                baseshift_incrdecr_size: a.get("baseshift_incrdecr_size")?,
                approx_repetition: a.flag("approx_repetition")?,
                ellipse_direction: a.get("ellipse_direction")?,
            };
            match el.children.as_slice() {
                [m] => MotionKind::Repeat {
                    motion: Box::new(read_motion(m)?),
                    repetition,
                },
                _ => {
                    return Err(error(
                        el,
                        format!(
                            "needs exactly one motion to repeat, found {}",
                            el.children.len()
                        ),
                    ));
                }
            }
        }
        "tgt_motion" => {
            let Some((first, rest)) = el.children.split_first() else {
                return Err(error(
                    el,
                    "needs a motion, then the target posture / location",
                ));
            };
            let motion = Box::new(read_motion(first)?);
            let mut hand_configs = Vec::new();
            let mut location = None;
            for c in rest {
                match c.name.as_str() {
                    "handconfig" | "split_handconfig" if location.is_none() => {
                        hand_configs.push(read_hand_config_item(c)?);
                    }
                    n if is_location(n) && location.is_none() => {
                        location = Some(read_location(c)?);
                    }
                    _ => {
                        return Err(error(
                            c,
                            "unexpected in <tgt_motion> (expected a motion, hand configs, then one location)",
                        ));
                    }
                }
            }
            MotionKind::Target {
                motion,
                hand_configs,
                location,
            }
        }
        _ => return Err(error(el, "expected a motion element")),
    };
    a.finish()?;
    Ok(Motion { kind, attrs })
}

/// The `handconfig` + motion content of `nonman_motion` and `nonmanualconfig`.
fn articulator_and_motion(el: &Element) -> Result<(crate::document::HandConfig, Motion)> {
    match el.children.as_slice() {
        [h, m] => Ok((read_hand_config(h)?, read_motion(m)?)),
        _ => Err(error(
            el,
            format!(
                "needs a <handconfig> naming the articulator and one motion, found {} children",
                el.children.len()
            ),
        )),
    }
}

/// Write any motion.
pub(crate) fn write_motion(m: &Motion) -> Element {
    let mut el = match &m.kind {
        MotionKind::Directed(d) => {
            let mut el = Element::new("directedmotion");
            let e = &mut el;
            e.attrs
                .push(("direction".into(), d.direction.code().into()));
            put(e, "size", &d.size);
            put(e, "second_direction", &d.second_direction);
            put(e, "second_size", &d.second_size);
            put(e, "curve", &d.curve);
            put(e, "curve_size", &d.curve_size);
            write_zigzag(e, &d.zigzag, d.converter_incrdecr);
            put(e, "ellipse_direction", &d.ellipse_direction);
            put(e, "def_locname", &d.def_locname);
            el.children
                .extend(d.brushing.as_ref().map(write_simple_location));
            el
        }
        MotionKind::Circular(c) => {
            let mut el = Element::new("circularmotion");
            let e = &mut el;
            e.attrs.push(("axis".into(), c.axis.code().into()));
            put(e, "second_axis", &c.second_axis);
            put(e, "size", &c.size);
            put(e, "start", &c.start);
            put(e, "end", &c.end);
            put_flag(e, "clockplus", c.clockplus);
            put_flag(e, "second_clockplus", c.second_clockplus);
            put(e, "ellipse_direction", &c.ellipse_direction);
            put(e, "ellipse_size", &c.ellipse_size);
            write_zigzag(e, &c.zigzag, false);
            put(e, "incrdecr", &c.incrdecr);
            put(e, "incrdecr_size", &c.incrdecr_size);
            put(e, "def_locname", &c.def_locname);
            el.children
                .extend(c.brushing.as_ref().map(write_simple_location));
            el
        }
        MotionKind::Wrist { motion, size } => {
            let mut el = Element::new("wristmotion").with_attr("motion", motion.code());
            put(&mut el, "size", size);
            el
        }
        MotionKind::Cross(c) => Element::new("crossmotion").with_attr("cross", c.code()),
        MotionKind::Fingerplay { digits } => {
            let mut el = Element::new("fingerplay");
            put(&mut el, "digits", digits);
            el
        }
        MotionKind::ChangePosture { def_locname } => {
            let mut el = Element::new("changeposture");
            put(&mut el, "def_locname", def_locname);
            el
        }
        MotionKind::NoMotion => Element::new("nomotion"),
        MotionKind::Nonmanual {
            articulator,
            motion,
        } => Element::new("nonman_motion")
            .with_child(write_hand_config(articulator))
            .with_child(write_motion(motion)),
        MotionKind::Par(ms) => {
            let mut el = Element::new("par_motion");
            el.children = ms.iter().map(write_motion).collect();
            el
        }
        MotionKind::Seq(ms) => {
            let mut el = Element::new("seq_motion");
            el.children = ms.iter().map(write_motion).collect();
            el
        }
        MotionKind::Split {
            dominant,
            nondominant,
        } => Element::new("split_motion")
            .with_child(write_motion(dominant))
            .with_child(write_motion(nondominant)),
        MotionKind::Repeat { motion, repetition } => {
            let r = repetition;
            let mut el = Element::new("rpt_motion");
            let e = &mut el;
            put(e, "repetition", &r.repetition);
            put(e, "second_repetition", &r.second_repetition);
            put(e, "repetition_incrdecr", &r.incrdecr);
            put(e, "repetition_incrdecr_size", &r.incrdecr_size);
            put(e, "repetition_baseshift", &r.baseshift);
            put(e, "baseshift_size", &r.baseshift_size);
            put(e, "baseshift_incrdecr", &r.baseshift_incrdecr);
            put(e, "baseshift_incrdecr_size", &r.baseshift_incrdecr_size);
            put_flag(e, "approx_repetition", r.approx_repetition);
            put(e, "ellipse_direction", &r.ellipse_direction);
            el.with_child(write_motion(motion))
        }
        MotionKind::Target {
            motion,
            hand_configs,
            location,
        } => {
            let mut el = Element::new("tgt_motion").with_child(write_motion(motion));
            el.children
                .extend(hand_configs.iter().map(write_hand_config_item));
            el.children.extend(location.as_ref().map(write_location));
            el
        }
    };
    write_attrs(&mut el, &m.attrs);
    el
}

/// Read a `nonmanualconfig`.
pub(crate) fn read_nonmanual_config(el: &Element) -> Result<NonmanualConfig> {
    let mut a = Attrs::new(el);
    let attrs = read_attrs(&mut a)?;
    a.finish()?;
    let (articulator, motion) = articulator_and_motion(el)?;
    Ok(NonmanualConfig {
        articulator,
        motion,
        attrs,
    })
}

pub(crate) fn write_nonmanual_config(c: &NonmanualConfig) -> Element {
    let mut el = Element::new("nonmanualconfig")
        .with_child(write_hand_config(&c.articulator))
        .with_child(write_motion(&c.motion));
    write_attrs(&mut el, &c.attrs);
    el
}
