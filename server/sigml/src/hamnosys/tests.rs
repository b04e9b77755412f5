//! Unit tests on small signs built in code, one group per grammar area. Expected elements come
//! from the rules and worked examples of sigml.md §6.4–6.5.

use super::*;
use crate::tree::Element;

/// An `hns_sign` from space-separated tag names written without the `ham` prefix.
fn hns(tokens: &str) -> Element {
    let mut manual = Element::new("hamnosys_manual");
    for (i, t) in tokens.split_whitespace().enumerate() {
        let mut el = Element::new(format!("ham{t}"));
        el.pos = tree::Pos {
            line: 10 + i as u32,
            column: 3,
            offset: 100 * i,
        };
        manual.children.push(el);
    }
    Element::new("hns_sign")
        .with_attr("gloss", "test")
        .with_child(manual)
}

fn manual(tokens: &str) -> Element {
    let sign = convert_sign(&hns(tokens)).unwrap_or_else(|e| panic!("{tokens}: {e}"));
    sign.children
        .into_iter()
        .find(|c| c.name == "sign_manual")
        .unwrap()
}

fn error(tokens: &str) -> HnsError {
    match convert_sign(&hns(tokens)) {
        Ok(s) => panic!("{tokens} converted to {}", s.to_xml()),
        Err(e) => e,
    }
}

fn is(el: &Element, name: &str, attrs: &[(&str, &str)]) {
    let mut got: Vec<(&str, &str)> = el
        .attrs
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    let mut want = attrs.to_vec();
    got.sort();
    want.sort();
    assert_eq!((el.name.as_str(), got), (name, want), "{}", el.to_xml());
}

fn child(el: &Element, i: usize) -> &Element {
    el.children
        .get(i)
        .unwrap_or_else(|| panic!("no child {i} in {}", el.to_xml()))
}

fn names(el: &Element) -> Vec<&str> {
    el.children.iter().map(|c| c.name.as_str()).collect()
}

// ---------- sign level ----------

#[test]
fn basic_sign_has_three_handconfigs_and_a_location() {
    let m = manual("flathand extfingeru palmd chest");
    is(&m, "sign_manual", &[]);
    is(child(&m, 0), "handconfig", &[("handshape", "flat")]);
    is(child(&m, 1), "handconfig", &[("extfidir", "u")]);
    is(child(&m, 2), "handconfig", &[("palmor", "d")]);
    is(child(&m, 3), "location_bodyarm", &[("location", "chest")]);
    assert_eq!(m.children.len(), 4);
}

#[test]
fn sign_attributes_and_nonmanuals_are_placed() {
    let mut sign = hns("fist")
        .with_attr("speed", "1.5")
        .with_attr("duration", "0.8")
        .with_attr("timescale", "2");
    sign.children.insert(
        0,
        Element::new("hamnosys_nonmanual")
            .with_child(Element::new("hnm_head").with_attr("tag", "nf")),
    );
    let g = convert_sign(&sign).unwrap();
    is(
        &g,
        "hamgestural_sign",
        &[
            ("gloss", "test"),
            ("speed", "1.5"),
            ("duration", "0.8"),
            ("timescale", "2"),
        ],
    );
    assert_eq!(names(&g), ["sign_nonmanual", "sign_manual"]);
    let head = child(child(&g, 0), 0);
    assert_eq!(head.name, "head_tier");
    is(child(head, 0), "head_movement", &[("movement", "NF")]);
}

#[test]
fn empty_manual_and_missing_orientation() {
    assert!(manual("").children.is_empty());
    // Rule H1: without orientation the converter writes two empty handconfigs.
    let m = manual("fist");
    assert_eq!(names(&m), ["handconfig", "handconfig", "handconfig"]);
    is(child(&m, 1), "handconfig", &[]);
}

#[test]
fn symmetry_operators_and_modifiers() {
    let m = manual(
        "symmlr fingerstraightmod largemod alternatingmotion nonipsi flathand extfingeru palml",
    );
    is(
        &m,
        "sign_manual",
        &[
            ("both_hands", "true"),
            ("lr_symm", "true"),
            ("oi_symm", "true"),
            ("ud_symm", "true"),
            ("outofphase", "true"),
            ("realspace", "true"),
        ],
    );
    // The straight modifier belongs to the operator, not to the handshape (§6.4.6 rule 6).
    is(child(&m, 0), "handconfig", &[("handshape", "flat")]);
    is(
        &manual("symmpar fist extfingeru palml"),
        "sign_manual",
        &[("both_hands", "true")],
    );
}

#[test]
fn nondominant_and_holdover_prefixes() {
    let m = manual("nondominant flathand extfingeru palml chest moveo");
    is(&m, "sign_manual", &[("nondominant", "true")]);
    // A one-hand configuration writes both orientation attributes in one handconfig.
    is(
        child(&m, 1),
        "handconfig",
        &[("extfidir", "u"), ("palmor", "l")],
    );
    let m = manual("nomotion nondominant flathand extfingeru palml chest moveo");
    is(
        &m,
        "sign_manual",
        &[("nondominant", "true"), ("holdover", "true")],
    );
    // hamnondominant in handshape position is the relaxed hand.
    let m = manual("nondominant etc extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[("handshape", "nondominant"), ("approx_shape", "true")],
    );
}

#[test]
fn hamplus_at_top_level_makes_a_compound() {
    let m = manual("flathand extfingeru palml chest plus fist extfingero palmd shoulders moveo");
    assert_eq!(names(&m), ["sign_manual", "sign_manual"]);
    is(
        child(child(&m, 1), 0),
        "handconfig",
        &[("handshape", "fist")],
    );
    is(
        child(child(&m, 1), 4),
        "directedmotion",
        &[("direction", "o")],
    );
}

// ---------- handshape ----------

#[test]
fn thumb_position_depends_on_the_base_form() {
    let hs = |t: &str| child(&manual(&format!("{t} extfingeru palml")), 0).clone();
    is(
        &hs("finger2 thumbacrossmod"),
        "handconfig",
        &[("handshape", "finger2"), ("thumbpos", "across")],
    );
    is(
        &hs("finger2 thumbopenmod"),
        "handconfig",
        &[("handshape", "finger2"), ("thumbpos", "opposed")],
    );
    is(
        &hs("cee12 thumbopenmod"),
        "handconfig",
        &[("handshape", "cee12"), ("ceeopening", "slack")],
    );
    is(
        &hs("cee12 thumbacrossmod"),
        "handconfig",
        &[("handshape", "cee12"), ("ceeopening", "tight")],
    );
    is(
        &hs("cee12 thumboutmod"),
        "handconfig",
        &[("handshape", "cee12")],
    );
    is(
        &hs("pinch12 thumboutmod"),
        "handconfig",
        &[("handshape", "pinch12")],
    );
    is(&hs("ceeopen"), "handconfig", &[("handshape", "cee12open")]);
    // Thumb and bending in either order (ex04).
    for t in [
        "flathand thumboutmod fingerbendmod",
        "flathand fingerbendmod thumboutmod",
    ] {
        is(
            &hs(t),
            "handconfig",
            &[
                ("handshape", "flat"),
                ("thumbpos", "out"),
                ("mainbend", "round"),
            ],
        );
    }
}

#[test]
fn bendings_name_the_main_bend() {
    for (t, v) in [
        ("fingerstraightmod", "bent"),
        ("fingerbendmod", "round"),
        ("fingerhookmod", "hooked"),
        ("doublebent", "dblbent"),
        ("doublehooked", "dblhooked"),
    ] {
        let m = manual(&format!("flathand {t} extfingeru palml"));
        is(
            child(&m, 0),
            "handconfig",
            &[("handshape", "flat"), ("mainbend", v)],
        );
    }
}

#[test]
fn digits_in_a_handshape_are_disambiguated() {
    // §6.4.6 rule 1, both examples.
    let m =
        manual("flathand fingerbendmod indexfinger middlefinger fingerhookmod extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "flat"),
            ("mainbend", "round"),
            ("exempteddigits", "2"),
            ("bend3", "hooked"),
        ],
    );
    let m = manual(
        "finger23 indexfinger middlefinger indexfinger fingerpad middlefinger extfingeru palml",
    );
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "finger23"),
            ("specialfingers", "23"),
            ("contactpair", "23"),
            ("contactkind", "pad"),
        ],
    );
    let m = manual("finger2 middlefinger extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[("handshape", "finger2"), ("specialfingers", "3")],
    );
    let m = manual("pinch12 indexfinger largemod middlefinger extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "pinch12"),
            ("specialfingers", "23"),
            ("opposedfinger", "2"),
        ],
    );
    let m = manual("flathand fingerbendmod thumb extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "flat"),
            ("mainbend", "round"),
            ("exempteddigits", "1"),
        ],
    );
}

#[test]
fn crossings_and_thumb_specials() {
    let m = manual(
        "finger23 indexfinger fingernail middlefinger thumb fingertip indexfinger extfingeru palml",
    );
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "finger23"),
            ("contactpair", "23"),
            ("contactkind", "nail"),
            ("second_contactpair", "12"),
            ("second_contactkind", "tip"),
        ],
    );
    let m = manual("fist thumbacrossmod middlefinger between ringfinger extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "fist"),
            ("thumbpos", "across"),
            ("thumbbetween", "34"),
        ],
    );
    let m = manual("fist between extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[("handshape", "fist"), ("thumbenclosed", "true")],
    );
    let m = manual("pinch12 fingertip extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[("handshape", "pinch12"), ("thumbcontact", "tip")],
    );
}

#[test]
fn between_two_handshapes() {
    let m =
        manual("flathand thumboutmod between flathand thumbopenmod fingerbendmod extfingeru palml");
    is(
        child(&m, 0),
        "handconfig",
        &[
            ("handshape", "flat"),
            ("thumbpos", "out"),
            ("second_handshape", "flat"),
            ("second_mainbend", "round"),
            ("second_thumbpos", "opposed"),
        ],
    );
}

#[test]
fn pinchopen_is_the_open_pinch() {
    let m = manual("pinchopen extfingeru palml chest close");
    is(child(&m, 0), "handconfig", &[("handshape", "pinch12open")]);
    is(
        child(&m, 3),
        "location_bodyarm",
        &[("location", "chest"), ("contact", "close")],
    );
}

// ---------- orientation ----------

#[test]
fn extended_finger_direction_variants() {
    let e = |t: &str| child(&manual(&format!("flathand {t} palml")), 1).clone();
    is(
        &e("extfingerol extfingeruo"),
        "handconfig",
        &[("extfidir", "uol")],
    );
    is(
        &e("extfingerir extfingerdi"),
        "handconfig",
        &[("extfidir", "dir")],
    );
    is(
        &e("extfingero between extfingerol"),
        "handconfig",
        &[("extfidir", "o"), ("second_extfidir", "ol")],
    );
    is(
        &e("extfingero orirelative"),
        "handconfig",
        &[("extfidir", "o"), ("rel_extfidir", "true")],
    );
}

#[test]
fn palm_orientation_variants() {
    let p = |t: &str| child(&manual(&format!("flathand extfingero {t}")), 2).clone();
    is(
        &p("palmd between palmdl"),
        "handconfig",
        &[("palmor", "d"), ("second_palmor", "dl")],
    );
    is(
        &p("palmd etc"),
        "handconfig",
        &[("palmor", "d"), ("approx_palmor", "true")],
    );
    is(
        &p("palml orirelative"),
        "handconfig",
        &[("palmor", "l"), ("rel_palmor", "true")],
    );
}

#[test]
fn orientation_is_all_or_nothing() {
    let e = error("flathand extfingeru chest");
    assert_eq!(e.token_index, 2);
    assert_eq!(e.pos.map(|p| p.line), Some(12));
    assert!(
        e.expected.iter().any(|x| x == "a palm orientation"),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("token 2: expected"), "{e}");
    assert!(e.message.ends_with("found hamchest"), "{e}");
}

#[test]
fn split_configurations() {
    // ex15: split orientation, shared handshape.
    let m = manual("symmlr flathand parbegin extfingero palmd plus extfingeru palml parend chest");
    assert_eq!(
        names(&m),
        ["handconfig", "split_handconfig", "location_bodyarm"]
    );
    let s = child(&m, 1);
    is(
        child(s, 0),
        "handconfig",
        &[("extfidir", "o"), ("palmor", "d")],
    );
    is(
        child(s, 1),
        "handconfig",
        &[("extfidir", "u"), ("palmor", "l")],
    );
    // Split extended finger direction only: split part, then the shared palm.
    let m = manual("symmlr flathand parbegin extfingero plus extfingeru parend palml chest");
    assert_eq!(
        names(&m),
        [
            "handconfig",
            "split_handconfig",
            "handconfig",
            "location_bodyarm"
        ]
    );
    is(child(&m, 2), "handconfig", &[("palmor", "l")]);
    // ex25: complete configuration per hand.
    let m = manual("parbegin flathand extfingeru palml plus fist extfingero palmd parend chest");
    assert_eq!(
        names(&m),
        ["split_handconfig", "split_handconfig", "location_bodyarm"]
    );
    is(
        child(child(&m, 0), 1),
        "handconfig",
        &[("handshape", "fist")],
    );
    is(
        child(child(&m, 1), 1),
        "handconfig",
        &[("extfidir", "o"), ("palmor", "d")],
    );
}

// ---------- locations ----------

#[test]
fn body_locations_with_sides_between_and_contact() {
    let l = |t: &str| {
        let m = manual(&format!("flathand extfingeru palml {t}"));
        child(&m, 3).clone()
    };
    is(
        &l("chest lrat"),
        "location_bodyarm",
        &[("location", "chest"), ("side", "right_at")],
    );
    is(
        &l("lrat chest"),
        "location_bodyarm",
        &[("location", "chest"), ("side", "left_at")],
    );
    is(
        &l("chest lrbeside"),
        "location_bodyarm",
        &[("location", "chest"), ("side", "right_beside")],
    );
    is(
        &l("chest between shoulders lrat"),
        "location_bodyarm",
        &[
            ("location", "chest"),
            ("second_location", "shoulders"),
            ("second_side", "right_at"),
        ],
    );
    is(
        &l("chest behind touch"),
        "location_bodyarm",
        &[
            ("location", "chest"),
            ("behind", "true"),
            ("contact", "touch"),
        ],
    );
    is(
        &l("neutralspace armextended"),
        "location_bodyarm",
        &[("contact", "armextended")],
    );
    is(
        &l("eyes doublebent touch"),
        "location_bodyarm",
        &[("location", "uppereyelid"), ("contact", "touch")],
    );
    is(
        &l("lips doublehooked"),
        "location_bodyarm",
        &[("location", "lowerlip")],
    );
    is(
        &l("lowerarm handback touch"),
        "location_bodyarm",
        &[
            ("location", "lowerarm"),
            ("side", "dorsal"),
            ("contact", "touch"),
        ],
    );
    is(
        &l("upperarm touch"),
        "location_bodyarm",
        &[("location", "upperarm"), ("contact", "touch")],
    );
    is(
        &l("chest etc"),
        "location_bodyarm",
        &[("location", "chest"), ("approx_location", "true")],
    );
}

#[test]
fn hand_locations() {
    let l = |t: &str| {
        let m = manual(&format!("finger2 extfingerl palmd {t}"));
        child(&m, 3).clone()
    };
    is(
        &l("fingertip indexfinger"),
        "location_hand",
        &[("location", "tip"), ("digits", "2")],
    );
    is(
        &l("palm touch"),
        "location_hand",
        &[("location", "palm"), ("contact", "touch")],
    );
    is(
        &l("wristpulse"),
        "location_hand",
        &[("location", "wristback"), ("side", "palmar")],
    );
    is(
        &l("fingerpad indexfinger"),
        "location_hand",
        &[("location", "nail"), ("digits", "2"), ("side", "palmar")],
    );
    is(
        &l("indexfinger middlefinger"),
        "location_hand",
        &[("digits", "23")],
    );
}

#[test]
fn contact_made_with_a_site_of_the_moving_hand() {
    let m = manual("flathand extfingeru palml chest seqbegin touch palm seqend");
    let loc = child(&m, 3);
    is(
        loc,
        "location_bodyarm",
        &[("location", "chest"), ("contact", "touch")],
    );
    is(child(loc, 0), "location_hand", &[("location", "palm")]);
}

#[test]
fn hand_constellations_and_split_locations() {
    // A contact with no site is a constellation (§6.4.6 rule 3).
    let m = manual("symmlr flathand extfingeru palml touch");
    is(child(&m, 3), "handconstellation", &[("contact", "touch")]);
    assert!(child(&m, 3).children.is_empty());
    let m = manual(
        "symmlr flathand extfingeru palml parbegin palm plus fingertip indexfinger parend touch chest",
    );
    let hc = child(&m, 3);
    is(hc, "handconstellation", &[("contact", "touch")]);
    is(child(hc, 0), "location_hand", &[("location", "palm")]);
    is(
        child(hc, 1),
        "location_hand",
        &[("location", "tip"), ("digits", "2")],
    );
    is(child(hc, 2), "location_bodyarm", &[("location", "chest")]);
    let m = manual("symmlr flathand extfingeru palml parbegin chest plus shoulders parend");
    let s = child(&m, 3);
    assert_eq!(s.name, "split_location");
    is(
        child(s, 1),
        "location_bodyarm",
        &[("location", "shoulders")],
    );
}

// ---------- motions ----------

fn motion(t: &str) -> Element {
    let m = manual(&format!("flathand extfingeru palml chest {t}"));
    child(&m, 4).clone()
}

#[test]
fn straight_motions() {
    is(
        &motion("moveo smallmod"),
        "directedmotion",
        &[("direction", "o"), ("size", "small")],
    );
    is(
        &motion("moveo between moveol"),
        "directedmotion",
        &[("direction", "o"), ("second_direction", "ol")],
    );
    is(
        &motion("moveo smallmod arcu largemod"),
        "directedmotion",
        &[
            ("direction", "o"),
            ("size", "small"),
            ("curve", "u"),
            ("curve_size", "big"),
        ],
    );
    // Two arcs combine into a diagonal curve (the converter crashes here, §8.2 item 4).
    is(
        &motion("moveo arcu arcl"),
        "directedmotion",
        &[("direction", "o"), ("curve", "ul")],
    );
    is(
        &motion("moveo zigzag largemod ellipseh"),
        "directedmotion",
        &[
            ("direction", "o"),
            ("zigzag_style", "zigzag"),
            ("zigzag_size", "big"),
            ("ellipse_direction", "h"),
        ],
    );
    // The DTD's attribute names for a zigzag growing or shrinking (§8.1).
    is(
        &motion("moveo zigzag decreasing largemod"),
        "directedmotion",
        &[
            ("direction", "o"),
            ("zigzag_style", "zigzag"),
            ("zigzag_incrdecr", "decreasing"),
            ("zigzag_incrdecr_size", "big"),
        ],
    );
}

#[test]
fn circular_and_wrist_motions() {
    is(
        &motion("circleo clocku clockfull clockr"),
        "circularmotion",
        &[
            ("axis", "o"),
            ("start", "u"),
            ("clockplus", "true"),
            ("end", "r"),
        ],
    );
    is(
        &motion("circleo clockfull clockfull clockd"),
        "circularmotion",
        &[
            ("axis", "o"),
            ("clockplus", "true"),
            ("second_clockplus", "true"),
            ("end", "d"),
        ],
    );
    is(
        &motion("circleo largemod ellipseur"),
        "circularmotion",
        &[("axis", "o"), ("size", "big"), ("ellipse_direction", "ur")],
    );
    is(
        &motion("circlei increasing"),
        "circularmotion",
        &[("axis", "i"), ("incrdecr", "increasing")],
    );
    is(
        &motion("circleo between circleol"),
        "circularmotion",
        &[("axis", "o"), ("second_axis", "ol")],
    );
    is(
        &motion("swinging largemod"),
        "wristmotion",
        &[("motion", "swinging"), ("size", "big")],
    );
    is(&motion("fingerplay"), "fingerplay", &[]);
    is(
        &motion("seqbegin indexfinger middlefinger fingerplay seqend"),
        "fingerplay",
        &[("digits", "23")],
    );
    // A zigzag after a circle is not in the grammar.
    let e = error("flathand extfingeru palml chest circleo zigzag");
    assert_eq!(e.token_index, 5);
}

#[test]
fn manner_bouncing_targets_and_brushing() {
    is(
        &motion("moveo slow tense"),
        "directedmotion",
        &[("direction", "o"), ("slow", "true"), ("tense", "true")],
    );
    is(
        &motion("moveo halt largemod"),
        "directedmotion",
        &[("direction", "o"), ("halt", "true"), ("bouncing", "true")],
    );
    let t = motion("moveo lrat shoulders touch");
    assert_eq!(t.name, "tgt_motion");
    is(child(&t, 0), "directedmotion", &[("direction", "o")]);
    is(
        child(&t, 1),
        "location_bodyarm",
        &[
            ("location", "shoulders"),
            ("side", "left_at"),
            ("contact", "touch"),
        ],
    );
    let t = motion("moveo shoulders largemod");
    is(
        child(&t, 0),
        "directedmotion",
        &[("direction", "o"), ("bouncing", "true")],
    );
    let b = motion("moveo seqbegin brushing palm seqend");
    is(&b, "directedmotion", &[("direction", "o")]);
    is(child(&b, 0), "location_hand", &[("location", "palm")]);
}

#[test]
fn replacements() {
    let t = motion("replace fist extfingero palmd");
    assert_eq!(names(&t), ["changeposture", "handconfig", "handconfig"]);
    is(child(&t, 1), "handconfig", &[("handshape", "fist")]);
    is(
        child(&t, 2),
        "handconfig",
        &[("extfidir", "o"), ("palmor", "d")],
    );
    let t = motion("replace increasing fist");
    is(
        child(&t, 1),
        "handconfig",
        &[
            ("handshape", "fist"),
            ("successivefingers", "towards_pinky"),
        ],
    );
    // A location after a replacement joins the same tgt_motion (rule M12).
    let t = motion("replace fist chest touch");
    assert_eq!(
        names(&t),
        ["changeposture", "handconfig", "location_bodyarm"]
    );
    let m = manual(
        "symmlr flathand extfingeru palml chest replace parbegin extfingero palmd plus nomotion parend",
    );
    let s = child(child(&m, 4), 1);
    assert_eq!(s.name, "split_handconfig");
    is(
        child(s, 0),
        "handconfig",
        &[("extfidir", "o"), ("palmor", "d")],
    );
    is(child(s, 1), "handconfig", &[]);
}

#[test]
fn brackets() {
    let p = motion("parbegin moveo circleo parend");
    assert_eq!(
        (p.name.as_str(), names(&p)),
        ("par_motion", vec!["directedmotion", "circularmotion"])
    );
    let f = motion("fusionbegin moveo moveu fusionend");
    is(&f, "seq_motion", &[("fused", "true")]);
    let s = motion("seqbegin moveo moveu seqend repeatreverse");
    is(&s, "rpt_motion", &[("repetition", "reverse")]);
    assert_eq!(child(&s, 0).name, "seq_motion");
    let m = manual("flathand extfingeru palml chest moveo moveu");
    assert_eq!(names(&m)[4..], ["directedmotion", "directedmotion"]);
}

#[test]
fn split_motions_need_a_symmetry_operator() {
    let m = manual("symmlr flathand extfingeru palml chest parbegin moveu plus nomotion parend");
    let s = child(&m, 4);
    assert_eq!(
        (s.name.as_str(), names(s)),
        ("split_motion", vec!["directedmotion", "nomotion"])
    );
    let m = manual(
        "symmlr flathand extfingeru palml chest parbegin moveu plus moved parend parbegin palm plus palm parend touch",
    );
    let t = child(&m, 4);
    assert_eq!(names(t), ["split_motion", "handconstellation"]);
    // Without a symmetry operator the actions belong to the dominant hand (§6.4.6 rule 8).
    let e = error("flathand extfingeru palml chest parbegin moveu plus moved parend");
    assert_eq!(e.token_index, 6);
}

#[test]
fn repetitions() {
    is(
        &motion("moveo repeatfromstartseveral"),
        "rpt_motion",
        &[("repetition", "fromstart_several")],
    );
    is(
        &motion("moveo repeatreverse repeatfromstart"),
        "rpt_motion",
        &[
            ("repetition", "reverse"),
            ("second_repetition", "fromstart"),
        ],
    );
    is(
        &motion("moveo repeatfromstart decreasing largemod"),
        "rpt_motion",
        &[
            ("repetition", "fromstart"),
            ("repetition_incrdecr", "decreasing"),
            ("repetition_incrdecr_size", "big"),
        ],
    );
    is(
        &motion("moveo seqbegin repeatfromstart mover largemod seqend"),
        "rpt_motion",
        &[
            ("repetition", "fromstart"),
            ("repetition_baseshift", "r"),
            ("baseshift_size", "big"),
        ],
    );
    is(
        &motion("moveo seqbegin repeatfromstartseveral etc ellipseh seqend"),
        "rpt_motion",
        &[
            ("repetition", "fromstart_several"),
            ("approx_repetition", "true"),
            ("ellipse_direction", "h"),
        ],
    );
    let m = manual(
        "symmlr flathand extfingeru palml chest moveo repeatfromstart alternatingmotion alternatingmotion",
    );
    let r = child(&m, 4);
    is(
        r,
        "rpt_motion",
        &[
            ("repetition", "fromstart"),
            ("alternating", "true"),
            ("second_alternating", "true"),
        ],
    );
    is(child(r, 0), "directedmotion", &[("direction", "o")]);
}

#[test]
fn nonmanual_articulators_with_manual_symbols() {
    let m = manual("seqbegin shoulders moveu seqend flathand extfingeru palml chest");
    let c = child(&m, 0);
    assert_eq!(c.name, "nonmanualconfig");
    is(child(c, 0), "handconfig", &[("bodypart", "shoulders")]);
    is(child(c, 1), "directedmotion", &[("direction", "u")]);
    let n = motion("seqbegin shoulders lrat moveu seqend");
    assert_eq!(n.name, "nonman_motion");
    is(
        child(&n, 0),
        "handconfig",
        &[("bodypart", "shoulders"), ("side", "right_at")],
    );
}

// ---------- non-manual tiers ----------

#[test]
fn nonmanual_tiers_follow_their_element() {
    let nm = Element::new("hamnosys_nonmanual")
        .with_child(Element::new("hnm_mouthpicture").with_attr("picture", "hi there"))
        .with_child(Element::new("hnm_eyebrows").with_attr("tag", "WB"))
        .with_child(Element::new("hnm_head").with_attr("tag", "no|SH_shaking_left_and_right"))
        .with_child(Element::new("hnm_extra").with_attr("tag", "L05"));
    let out = nonmanual::sign_nonmanual(&nm).unwrap().unwrap();
    assert_eq!(
        names(&out),
        [
            "head_tier",
            "facialexpr_tier",
            "mouthing_tier",
            "extra_tier"
        ]
    );
    let head_par = child(child(&out, 0), 0);
    assert_eq!(head_par.name, "head_par");
    is(child(head_par, 1), "head_movement", &[("movement", "SH")]);
    // Not re-sorted by code, not split at spaces (§8.2 item 10).
    is(child(child(&out, 1), 0), "eye_brows", &[("movement", "WB")]);
    is(
        child(child(&out, 2), 0),
        "mouth_picture",
        &[("picture", "hi there")],
    );
    is(
        child(child(&out, 3), 0),
        "extra_movement",
        &[("movement", "L05")],
    );
    let empty = Element::new("hamnosys_nonmanual");
    assert_eq!(nonmanual::sign_nonmanual(&empty).unwrap(), None);
    let bad = Element::new("hamnosys_nonmanual").with_child(Element::new("hnm_ears"));
    assert!(
        nonmanual::sign_nonmanual(&bad)
            .unwrap_err()
            .message
            .contains("hnm_ears")
    );
}

// ---------- strings and errors ----------

#[test]
fn strings_parse_like_tags() {
    let m = parse_string("\u{E0E9}\u{E001}\u{E020}\u{E03E}\u{E052}\u{E089}").unwrap();
    is(
        &m,
        "sign_manual",
        &[("both_hands", "true"), ("lr_symm", "true")],
    );
    is(child(&m, 4), "directedmotion", &[("direction", "o")]);
    // flathand extfingeru chest: the palm orientation is missing at character 2.
    let e = parse_string("\u{E001}\u{E020}\u{E052}").unwrap_err();
    assert_eq!((e.token_index, e.char_offset, e.pos), (2, Some(2), None));
    assert!(e.to_string().contains("character 2"), "{e}");
    let e = parse_string("\u{E001} \u{E020}").unwrap_err();
    assert_eq!(e.token_index, 1, "{e}");
}

#[test]
fn invalid_signs_say_where_and_what() {
    let e = error("flathand extfingeru palml chest moveo hamflathandx");
    assert_eq!(e.token_index, 5);
    let e = convert_sign(&hns("flathand extfingeru palml chest fullstop")).unwrap_err();
    assert_eq!(e.token_index, 4);
    assert!(e.message.contains("found hamfullstop"), "{e}");
    // The end of the sign is a position too.
    let e = error("flathand extfingeru palml parbegin moveo");
    assert!(e.message.contains("end of the sign"), "{e}");
    assert_eq!(e.token_index, 5);
}

#[test]
fn deep_bracket_nesting_is_an_error_not_a_stack_overflow() {
    let deep = format!(
        "flathand extfingeru palml chest {} moveo {}",
        "parbegin ".repeat(10_000),
        "parend ".repeat(10_000)
    );
    let e = error(&deep);
    assert!(e.message.contains("nested too deeply"), "{e}");
    assert!(e.token_index > 4 && e.token_index < 100, "{e}");
    // Ordinary nesting is fine.
    let m = manual(
        "flathand extfingeru palml chest parbegin seqbegin moveo moveu seqend circleo parend",
    );
    assert_eq!(names(child(&m, 4)), ["seq_motion", "circularmotion"]);
}
