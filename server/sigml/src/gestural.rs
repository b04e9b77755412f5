//! Gestural SiGML: the element tree of a `hamgestural_sign` read into the typed
//! [`Document`] and written back.
//!
//! Reading is strict about vocabulary — an unknown element, attribute or value is an error
//! naming the element, the attribute, the value and the position — and about the order of a
//! `sign_manual`'s parts. Writing emits attributes in the DTD's order and booleans only when
//! `true`, so `from_tree` then `to_tree` gives a structurally equal tree
//! ([`Element::same_structure`]) for everything in the corpus.

mod handshape;
mod location;
mod motion;
mod nonmanual;

use crate::document::{AttrValue, Document, HandUse, Manual, Sign, SourceSpan, Timing};
use crate::tree::{Element, Pos};

pub(crate) use handshape::{read_hand_config_item, write_hand_config_item};
pub(crate) use location::{read_location, write_location};
pub(crate) use motion::{is_motion, read_motion, write_motion};

/// Why an element is not valid Gestural SiGML, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{pos}: <{element}>: {message}")]
pub struct GesturalError {
    /// Position of the offending element.
    pub pos: Pos,
    /// Its name.
    pub element: String,
    pub message: String,
}

/// Deepest element nesting accepted inside one sign, counting the `hamgestural_sign` itself.
/// Real signs need about 10; the bound keeps the recursive reader and writer far from the
/// stack limit whatever the XML limits allow.
pub const MAX_SIGN_DEPTH: usize = 40;

pub(crate) type Result<T> = std::result::Result<T, GesturalError>;

pub(crate) fn error(el: &Element, message: impl Into<String>) -> GesturalError {
    GesturalError {
        pos: el.pos,
        element: el.name.clone(),
        message: message.into(),
    }
}

/// Read a whole `<sigml>` document made only of `hamgestural_sign`s (the first invalid sign
/// fails the document; [`crate::parse`] is the forgiving entry point).
pub fn from_tree(root: &Element) -> Result<Document> {
    if root.name != "sigml" {
        return Err(error(root, "expected the root element <sigml>"));
    }
    let mut signs = Vec::new();
    for (i, child) in root.children.iter().enumerate() {
        if child.name != "hamgestural_sign" {
            return Err(error(child, "expected <hamgestural_sign>"));
        }
        signs.push(read_sign(child, i)?);
    }
    Ok(Document { signs })
}

/// Write a document as a `<sigml>` element of `hamgestural_sign`s.
pub fn to_tree(doc: &Document) -> Element {
    let mut root = Element::new("sigml");
    root.children = doc.signs.iter().map(write_sign).collect();
    root
}

/// Write a document as Gestural SiGML XML text (with an XML declaration).
pub fn to_xml(doc: &Document) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{}",
        to_tree(doc).to_xml()
    )
}

/// Read one `hamgestural_sign` element; `sign_index` is its index in the document.
pub fn read_sign(el: &Element, sign_index: usize) -> Result<Sign> {
    if el.name != "hamgestural_sign" {
        return Err(error(el, "expected <hamgestural_sign>"));
    }
    if depth(el, MAX_SIGN_DEPTH) > MAX_SIGN_DEPTH {
        return Err(error(
            el,
            format!("elements nested deeper than {MAX_SIGN_DEPTH} levels inside one sign"),
        ));
    }
    let mut a = Attrs::new(el);
    let gloss = a.string("gloss").unwrap_or_default();
    let gloss_language = a.string("gloss_language");
    let sign_language = a.string("sign_language");
    let timing = read_timing(&mut a)?;
    a.finish()?;
    let mut sign = Sign {
        gloss,
        gloss_language,
        sign_language,
        timing,
        source: SourceSpan {
            line: el.pos.line,
            column: el.pos.column,
            offset: el.pos.offset,
            sign_index,
        },
        ..Sign::default()
    };
    let mut seen_nonmanual = false;
    for child in &el.children {
        match child.name.as_str() {
            "sign_manual" if sign.manual.is_none() => {
                sign.manual = Some(read_manual(child)?);
            }
            "sign_nonmanual" if !seen_nonmanual => {
                seen_nonmanual = true;
                sign.nonmanual_first = sign.manual.is_none();
                sign.nonmanual = nonmanual::read_nonmanual(child)?;
            }
            "sign_manual" | "sign_nonmanual" => {
                return Err(error(child, "given twice in one sign"));
            }
            _ => {
                return Err(error(
                    child,
                    "unknown element in <hamgestural_sign> (expected sign_manual or sign_nonmanual)",
                ));
            }
        }
    }
    Ok(sign)
}

/// Write one sign as a `hamgestural_sign` element.
pub fn write_sign(sign: &Sign) -> Element {
    let mut el = Element::new("hamgestural_sign");
    el.attrs.push(("gloss".into(), sign.gloss.clone()));
    if let Some(l) = &sign.gloss_language {
        el.attrs.push(("gloss_language".into(), l.clone()));
    }
    if let Some(l) = &sign.sign_language {
        el.attrs.push(("sign_language".into(), l.clone()));
    }
    write_timing(&mut el, &sign.timing);
    let nonmanual = (!sign.nonmanual.is_empty() || sign.nonmanual.present_but_empty)
        .then(|| nonmanual::write_nonmanual(&sign.nonmanual));
    let manual = sign.manual.as_ref().map(write_manual);
    if sign.nonmanual_first {
        el.children.extend(nonmanual);
        el.children.extend(manual);
    } else {
        el.children.extend(manual);
        el.children.extend(nonmanual);
    }
    el
}

/// Read a `sign_manual` element.
pub fn read_manual(el: &Element) -> Result<Manual> {
    let mut a = Attrs::new(el);
    let hands = HandUse {
        both_hands: a.flag("both_hands")?,
        lr_symm: a.flag("lr_symm")?,
        ud_symm: a.flag("ud_symm")?,
        oi_symm: a.flag("oi_symm")?,
        outofphase: a.flag("outofphase")?,
        realspace: a.flag("realspace")?,
        nondominant: a.flag("nondominant")?,
        holdover: a.flag("holdover")?,
    };
    a.finish()?;
    let mut manual = Manual {
        hands,
        ..Manual::default()
    };
    if el.children.iter().any(|c| c.name == "sign_manual") {
        for child in &el.children {
            if child.name != "sign_manual" {
                return Err(error(
                    child,
                    "a compound <sign_manual> holds only nested <sign_manual>s",
                ));
            }
            manual.compound.push(read_manual(child)?);
        }
        return Ok(manual);
    }
    // The parts must come in the DTD's order: nonmanualconfig*, hand configs*, location?,
    // motions*.
    let mut stage = 0u8;
    for child in &el.children {
        let name = child.name.as_str();
        let this = match name {
            "nonmanualconfig" => 0,
            "handconfig" | "split_handconfig" => 1,
            n if location::is_location(n) => 2,
            n if is_motion(n) => 3,
            _ => {
                return Err(error(child, "unknown element in <sign_manual>"));
            }
        };
        if this < stage || (this == 2 && stage == 2) {
            return Err(error(
                child,
                "out of order in <sign_manual> (expected nonmanualconfig*, handconfig*, one location, motions*)",
            ));
        }
        stage = this;
        match this {
            0 => manual
                .nonmanual_configs
                .push(motion::read_nonmanual_config(child)?),
            1 => manual.hand_configs.push(read_hand_config_item(child)?),
            2 => manual.location = Some(read_location(child)?),
            _ => manual.motions.push(read_motion(child)?),
        }
    }
    Ok(manual)
}

/// Write a `sign_manual` element.
pub fn write_manual(manual: &Manual) -> Element {
    let mut el = Element::new("sign_manual");
    let h = &manual.hands;
    put_flag(&mut el, "both_hands", h.both_hands);
    put_flag(&mut el, "lr_symm", h.lr_symm);
    put_flag(&mut el, "ud_symm", h.ud_symm);
    put_flag(&mut el, "oi_symm", h.oi_symm);
    put_flag(&mut el, "outofphase", h.outofphase);
    put_flag(&mut el, "realspace", h.realspace);
    put_flag(&mut el, "nondominant", h.nondominant);
    put_flag(&mut el, "holdover", h.holdover);
    el.children.extend(
        manual
            .nonmanual_configs
            .iter()
            .map(motion::write_nonmanual_config),
    );
    el.children
        .extend(manual.hand_configs.iter().map(write_hand_config_item));
    el.children
        .extend(manual.location.as_ref().map(write_location));
    el.children.extend(manual.motions.iter().map(write_motion));
    el.children.extend(manual.compound.iter().map(write_manual));
    el
}

pub(crate) fn read_timing(a: &mut Attrs<'_>) -> Result<Timing> {
    Ok(Timing {
        duration: a.get("duration")?,
        speed: a.get("speed")?,
        timescale: a.get("timescale")?,
    })
}

pub(crate) fn write_timing(el: &mut Element, t: &Timing) {
    put(el, "duration", &t.duration);
    put(el, "speed", &t.speed);
    put(el, "timescale", &t.timescale);
}

/// Reads the attributes of one element, remembering which were used so that the rest can be
/// reported as unknown.
pub(crate) struct Attrs<'a> {
    el: &'a Element,
    used: Vec<bool>,
}

impl<'a> Attrs<'a> {
    pub(crate) fn new(el: &'a Element) -> Self {
        Self {
            el,
            used: vec![false; el.attrs.len()],
        }
    }

    fn raw(&mut self, name: &str) -> Option<&'a str> {
        let i = self.el.attrs.iter().position(|(k, _)| k == name)?;
        if let Some(u) = self.used.get_mut(i) {
            *u = true;
        }
        self.el.attrs.get(i).map(|(_, v)| v.as_str())
    }

    /// An optional attribute of type `T`.
    pub(crate) fn get<T: AttrValue>(&mut self, name: &str) -> Result<Option<T>> {
        match self.raw(name) {
            None => Ok(None),
            Some(v) => T::parse_value(v).map(Some).ok_or_else(|| {
                error(
                    self.el,
                    format!(
                        "attribute {name}=\"{v}\" has an unknown value (expected {})",
                        T::expected()
                    ),
                )
            }),
        }
    }

    /// A boolean attribute, absent = `false`.
    pub(crate) fn flag(&mut self, name: &str) -> Result<bool> {
        Ok(self.get::<bool>(name)?.unwrap_or(false))
    }

    /// A required attribute.
    pub(crate) fn required<T: AttrValue>(&mut self, name: &str) -> Result<T> {
        self.get(name)?
            .ok_or_else(|| error(self.el, format!("missing required attribute {name}")))
    }

    /// A free-text attribute.
    pub(crate) fn string(&mut self, name: &str) -> Option<String> {
        self.raw(name).map(str::to_string)
    }

    /// Error on the first attribute nobody asked for.
    pub(crate) fn finish(self) -> Result<()> {
        match self
            .el
            .attrs
            .iter()
            .zip(&self.used)
            .find(|(_, used)| !**used)
        {
            Some(((k, v), _)) => Err(error(self.el, format!("unknown attribute {k}=\"{v}\""))),
            None => Ok(()),
        }
    }
}

/// Nesting depth of `el` (1 = no children), computed without recursion and stopping early
/// once it exceeds `cap`.
fn depth(el: &Element, cap: usize) -> usize {
    let mut stack: Vec<(&Element, usize)> = vec![(el, 1)];
    let mut max = 0;
    while let Some((e, d)) = stack.pop() {
        max = max.max(d);
        if max > cap {
            break;
        }
        stack.extend(e.children.iter().map(|c| (c, d + 1)));
    }
    max
}

/// Error unless `el` has no child elements.
pub(crate) fn no_children(el: &Element) -> Result<()> {
    match el.children.first() {
        Some(c) => Err(error(c, format!("unexpected element inside <{}>", el.name))),
        None => Ok(()),
    }
}

pub(crate) fn put<T: AttrValue>(el: &mut Element, name: &str, value: &Option<T>) {
    if let Some(v) = value {
        el.attrs.push((name.to_string(), v.value().into_owned()));
    }
}

pub(crate) fn put_flag(el: &mut Element, name: &str, value: bool) {
    if value {
        el.attrs.push((name.to_string(), "true".to_string()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::*;

    fn el(name: &str, attrs: &[(&str, &str)]) -> Element {
        attrs
            .iter()
            .fold(Element::new(name), |e, (k, v)| e.with_attr(*k, *v))
    }

    fn sign(manual: Element) -> Element {
        el("hamgestural_sign", &[("gloss", "test")]).with_child(manual)
    }

    /// Read a sign, check it writes back structurally equal, return it.
    fn round_trip(tree: &Element) -> Sign {
        let s = read_sign(tree, 0).unwrap_or_else(|e| panic!("{e}\n{}", tree.to_xml()));
        let back = write_sign(&s);
        assert!(
            tree.same_structure(&back),
            "read\n{}written\n{}",
            tree.to_xml(),
            back.to_xml()
        );
        s
    }

    #[test]
    fn handconfig_attributes_are_typed() {
        let hc = el(
            "handconfig",
            &[
                ("handshape", "finger23spread"),
                ("thumbpos", "43"),
                ("mainbend", "hooked"),
                ("bend3", "012"),
                ("specialfingers", "25"),
                ("contactpair", "23"),
                ("contactkind", "nail"),
                ("extfidir", "uol"),
                ("palmor", "dr"),
                ("approx_palmor", "true"),
                ("rel_extfidir", "false"),
            ],
        );
        let mut tree = sign(Element::new("sign_manual").with_child(hc));
        let s = read_sign(&tree, 0).unwrap();
        let manual = s.manual.unwrap();
        let [HandConfigItem::Both(h)] = manual.hand_configs.as_slice() else {
            panic!("{:?}", manual.hand_configs)
        };
        assert_eq!(h.handshape, Some(Handshape::Finger23Spread));
        assert_eq!(h.thumbpos.map(ThumbPos::angles), Some([4, 3]));
        assert_eq!(h.mainbend.map(Bend::joints), Some([0, 4, 4]));
        assert_eq!(h.bend[2], Some(Bend::Code([0, 1, 2])));
        assert_eq!(
            h.specialfingers.as_ref().map(Digits::as_slice),
            Some(&[2, 5][..])
        );
        assert_eq!(h.contactpair, Some(DigitPair(2, 3)));
        assert_eq!(h.contactkind, Some(FingerPart::Nail));
        assert_eq!(h.extfidir, Some(Direction::UpOutLeft));
        assert_eq!(h.palmor, Some(Direction8::DownRight));
        assert!(h.approx_palmor && !h.rel_extfidir && !h.abs_palmor);
        // An explicit `false` means the same as absent, so it is not written back.
        tree.children[0].children[0]
            .attrs
            .retain(|(k, _)| k != "rel_extfidir");
        round_trip(&tree);
    }

    #[test]
    fn unknown_values_and_attributes_name_element_attribute_value_and_position() {
        let mut hc = el("handconfig", &[("extfidir", "up")]);
        hc.pos = Pos {
            line: 7,
            column: 9,
            offset: 120,
        };
        let e =
            read_sign(&sign(Element::new("sign_manual").with_child(hc.clone())), 0).unwrap_err();
        assert_eq!(e.pos, hc.pos);
        assert_eq!(e.element, "handconfig");
        let text = e.to_string();
        assert!(
            text.starts_with("7:9: <handconfig>: attribute extfidir=\"up\""),
            "{text}"
        );
        assert!(text.contains("uol"), "lists the valid values: {text}");

        for (attrs, want) in [
            (
                &[("handshape", "flat"), ("colour", "red")][..],
                "unknown attribute colour=\"red\"",
            ),
            (&[("approx_shape", "yes")][..], "approx_shape=\"yes\""),
            (&[("bend2", "045")][..], "bend2=\"045\""),
            (&[("specialfingers", "22")][..], "specialfingers=\"22\""),
            (&[("splay", "3")][..], "splay=\"3\""),
        ] {
            let tree = sign(Element::new("sign_manual").with_child(el("handconfig", attrs)));
            let e = read_sign(&tree, 0).unwrap_err();
            assert!(e.message.contains(want), "{e}");
        }
        let e = read_sign(
            &sign(Element::new("sign_manual").with_child(el("directedmotion", &[("size", "big")]))),
            0,
        )
        .unwrap_err();
        assert!(
            e.message.contains("missing required attribute direction"),
            "{e}"
        );
    }

    #[test]
    fn sign_manual_parts_must_come_in_order() {
        let tree = sign(
            Element::new("sign_manual")
                .with_child(el("directedmotion", &[("direction", "u")]))
                .with_child(el("handconfig", &[("handshape", "fist")])),
        );
        let e = read_sign(&tree, 0).unwrap_err();
        assert_eq!(e.element, "handconfig");
        assert!(e.message.contains("out of order"), "{e}");
        let two_locations = sign(
            Element::new("sign_manual")
                .with_child(el("location_bodyarm", &[("location", "chin")]))
                .with_child(el("location_bodyarm", &[("location", "nose")])),
        );
        assert!(read_sign(&two_locations, 0).is_err());
    }

    #[test]
    fn composite_motions_nest_and_round_trip() {
        let target = el("tgt_motion", &[("fast", "true")])
            .with_child(Element::new("changeposture"))
            .with_child(
                Element::new("split_handconfig")
                    .with_child(el("handconfig", &[("handshape", "fist")]))
                    .with_child(Element::new("handconfig")),
            )
            .with_child(
                el(
                    "location_bodyarm",
                    &[("location", "chest"), ("side", "right_beside")],
                )
                .with_child(el("location_hand", &[("location", "tip"), ("digits", "2")])),
            );
        let repeated = el(
            "rpt_motion",
            &[
                ("repetition", "continue_several"),
                ("repetition_baseshift", "r"),
            ],
        )
        .with_child(el(
            "circularmotion",
            &[("axis", "o"), ("start", "u"), ("clockplus", "true")],
        ));
        let seq = el("seq_motion", &[("fused", "true")])
            .with_child(target)
            .with_child(repeated)
            .with_child(
                Element::new("split_motion")
                    .with_child(el("wristmotion", &[("motion", "stircw")]))
                    .with_child(Element::new("nomotion")),
            );
        let tree = sign(el("sign_manual", &[("both_hands", "true")]).with_child(seq));
        let s = round_trip(&tree);
        let manual = s.manual.unwrap();
        assert!(manual.hands.both_hands && !manual.hands.lr_symm);
        let [
            Motion {
                kind: MotionKind::Seq(parts),
                attrs,
            },
        ] = manual.motions.as_slice()
        else {
            panic!()
        };
        assert!(attrs.fused);
        let MotionKind::Target {
            motion,
            hand_configs,
            location,
        } = &parts[0].kind
        else {
            panic!()
        };
        assert!(parts[0].attrs.has_manner(Manner::Fast));
        assert_eq!(motion.kind, MotionKind::ChangePosture { def_locname: None });
        assert!(matches!(
            &hand_configs[0],
            HandConfigItem::Split { nondominant, .. } if *nondominant == HandConfig::default()
        ));
        let Some(Location::BodyArm(b)) = location else {
            panic!()
        };
        assert_eq!(b.location, Some(BodySite::Chest));
        assert_eq!(b.hand_site.as_ref().unwrap().location, Some(HandSite::Tip));
        let MotionKind::Repeat { motion, repetition } = &parts[1].kind else {
            panic!()
        };
        assert_eq!(repetition.repetition, Some(Repetition::ContinueSeveral));
        assert_eq!(repetition.baseshift, Some(Direction::Right));
        let MotionKind::Circular(c) = &motion.kind else {
            panic!()
        };
        assert_eq!(
            (c.axis, c.start, c.clockplus),
            (Direction::Out, Some(Direction8::Up), true)
        );
    }

    #[test]
    fn composite_motion_child_counts_are_checked() {
        for bad in [
            Element::new("split_motion").with_child(Element::new("nomotion")),
            Element::new("rpt_motion"),
            Element::new("par_motion"),
            Element::new("tgt_motion"),
            Element::new("split_handconfig").with_child(Element::new("handconfig")),
        ] {
            let name = bad.name.clone();
            let e = read_sign(&sign(Element::new("sign_manual").with_child(bad)), 0).unwrap_err();
            assert_eq!(e.element, name, "{e}");
        }
    }

    #[test]
    fn zigzag_size_change_keeps_its_spelling() {
        for attr in ["incrdecr", "zigzag_incrdecr"] {
            let tree = sign(Element::new("sign_manual").with_child(el(
                "directedmotion",
                &[
                    ("direction", "r"),
                    ("zigzag_style", "wavy"),
                    (attr, "decreasing"),
                ],
            )));
            let s = round_trip(&tree);
            let MotionKind::Directed(d) = &s.manual.unwrap().motions[0].kind else {
                panic!()
            };
            assert_eq!(d.zigzag.incrdecr, Some(IncrDecr::Decreasing));
            assert_eq!(d.converter_incrdecr, attr == "incrdecr");
        }
    }

    #[test]
    fn locations_split_and_constellation() {
        let split = Element::new("split_location")
            .with_child(el(
                "location_hand",
                &[("location", "palm"), ("contact", "touch")],
            ))
            .with_child(el("use_locname", &[("use_locname", "3")]));
        let s = round_trip(&sign(Element::new("sign_manual").with_child(split)));
        let Some(Location::Split {
            dominant,
            nondominant,
        }) = s.manual.unwrap().location
        else {
            panic!()
        };
        assert!(
            matches!(dominant, SimpleLocation::Hand(h) if h.contact == Some(HandContact::Touch))
        );
        assert_eq!(nondominant, SimpleLocation::Named(LocName::L3));

        let hc = el("handconstellation", &[("contact", "close")])
            .with_child(el(
                "location_hand",
                &[("location", "side"), ("digits", "5")],
            ))
            .with_child(el("location_hand", &[("location", "thumbside")]))
            .with_child(el(
                "location_bodyarm",
                &[("location", "chest"), ("contact", "armextended")],
            ));
        let s = round_trip(&sign(Element::new("sign_manual").with_child(hc)));
        let Some(Location::Constellation(c)) = s.manual.unwrap().location else {
            panic!()
        };
        assert_eq!(c.contact, Some(HandContact::Close));
        let (d, n) = c.sites.unwrap();
        assert_eq!(
            (d.location, n.location),
            (Some(HandSite::Side), Some(HandSite::Thumbside))
        );
        assert_eq!(c.location.unwrap().contact, Some(BodyContact::Armextended));
    }

    #[test]
    fn nonmanual_tiers_steps_and_long_codes() {
        let nm = Element::new("sign_nonmanual")
            .with_child(
                el("head_tier", &[("postsynchronization", "lasts_longer")])
                    .with_child(
                        Element::new("head_par")
                            .with_child(el("head_movement", &[("movement", "NO")]))
                            .with_child(el(
                                "head_movement",
                                &[("movement", "SH_shaking_left_and_right")],
                            )),
                    )
                    .with_child(Element::new("neutral"))
                    .with_child(el("head_movement", &[("movement", "ND")])),
            )
            .with_child(
                el("mouthing_tier", &[("fitpicturetomanual", "true")])
                    .with_child(el("mouth_picture", &[("picture", "hVlU")]))
                    .with_child(el("mouth_gesture", &[("movement", "L35")])),
            );
        let tree = el("hamgestural_sign", &[("gloss", "nm"), ("speed", "1.5")]).with_child(nm);
        let s = read_sign(&tree, 0).unwrap();
        assert!(s.manual.is_none());
        assert_eq!(s.timing.speed, Some(1.5));
        let head = s.nonmanual.head.as_ref().unwrap();
        assert_eq!(head.postsynchronization, Some(PostSync::LastsLonger));
        assert_eq!(
            head.steps[0].items,
            [
                HeadMovement::NoddingUpAndDown,
                HeadMovement::ShakingLeftAndRight
            ]
        );
        assert!(head.steps[1].neutral_before);
        assert_eq!(head.steps[1].items, [HeadMovement::Nd]);
        let mouth = s.nonmanual.mouthing.as_ref().unwrap();
        assert!(mouth.fitpicturetomanual);
        assert_eq!(
            mouth.steps[1].items,
            [MouthingItem::Gesture(MouthGesture::L35)]
        );
        // The long form is written as its code.
        let back = write_sign(&s);
        let par = &back.children[0].children[0].children[0];
        assert_eq!(par.children[1].attr("movement"), Some("SH"));

        let bad = el("hamgestural_sign", &[("gloss", "x")]).with_child(
            Element::new("sign_nonmanual").with_child(
                Element::new("body_tier").with_child(el("body_movement", &[("movement", "XX")])),
            ),
        );
        let e = read_sign(&bad, 0).unwrap_err();
        assert!(e.message.contains("movement=\"XX\""), "{e}");
    }

    #[test]
    fn compound_manual_and_part_order() {
        let part = |hs: &str| {
            Element::new("sign_manual").with_child(el("handconfig", &[("handshape", hs)]))
        };
        let tree = el("hamgestural_sign", &[("gloss", "compound")])
            .with_child(
                Element::new("sign_manual")
                    .with_child(part("fist"))
                    .with_child(part("flat")),
            )
            .with_child(Element::new("sign_nonmanual").with_child(
                Element::new("eyegaze_tier").with_child(el("eye_gaze", &[("direction", "AD")])),
            ));
        let s = round_trip(&tree);
        assert!(!s.nonmanual_first);
        assert_eq!(s.manual.unwrap().compound.len(), 2);
        let mixed = Element::new("sign_manual")
            .with_child(part("fist"))
            .with_child(el("handconfig", &[("handshape", "flat")]));
        assert!(read_sign(&sign(mixed), 0).is_err());
    }
}
