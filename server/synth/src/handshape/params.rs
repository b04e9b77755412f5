//! From a hand configuration to [`ShapeParams`] through config's hand tables.
//!
//! The rules were read from the config comments and checked on Animgen's output for anna
//! (avatar-files.md §2.2.13 and the measurements noted at each rule).

use std::borrow::Cow;

use signcast_avatar::config::{Bends, FromAttr, HandTables, HandshapeClass};
use signcast_avatar::xml::Element;
use signcast_sigml::document::{Bend, BendName, HandConfig, ThumbName, ThumbPos};

use super::HandshapeError;

/// A handshape as numbers, in the quarter-limit units of config's hand tables (4 = the
/// joint's limit in `fingerlimits`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeParams {
    /// Index, middle, ring, little finger: bends of the base, middle and end joints, and the
    /// spread (0 = the hand's natural splay, 4 = fully spread).
    pub fingers: [[f32; 4]; 4],
    /// The thumb vector: elements 1–3 the three Euler angles of the thumb base, 4 and 5 the
    /// bends of the thumb's middle and end joints.
    pub thumb: [f32; 5],
}

impl ShapeParams {
    /// Linear interpolation of every number from `self` (s = 0) to `other` (s = 1); `s` is
    /// clamped to 0..=1.
    pub fn blend(&self, other: &ShapeParams, s: f32) -> ShapeParams {
        let s = if s.is_finite() {
            s.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut out = *self;
        for (f, g) in out.fingers.iter_mut().zip(&other.fingers) {
            for (a, b) in f.iter_mut().zip(g) {
                *a += (b - *a) * s;
            }
        }
        for (a, b) in out.thumb.iter_mut().zip(&other.thumb) {
            *a += (b - *a) * s;
        }
        out
    }
}

/// A bend: a named modifier, or numbers (a `bbb` code, or the 5-number thumb vector that the
/// wait gesture writes in `bend1`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BendSpec {
    Named(BendName),
    Numbers(Vec<f32>),
}

/// A thumb position: by name or as a two-digit code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ThumbSpec {
    Named(ThumbName),
    Code([u8; 2]),
}

/// The handshape part of a `handconfig`, general enough for both the typed SiGML document and
/// the raw `waitgesture` of config.xml (which writes things SiGML's types do not allow).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Spec {
    pub handshape: Option<Name>,
    pub second_handshape: Option<Name>,
    pub splay: Option<u8>,
    pub mainbend: Option<BendSpec>,
    pub second_mainbend: Option<BendSpec>,
    pub thumbpos: Option<ThumbSpec>,
    pub second_thumbpos: Option<ThumbSpec>,
    pub ceeopening: Option<Name>,
    pub second_ceeopening: Option<Name>,
    pub specialfingers: Vec<u8>,
    pub exempteddigits: Vec<u8>,
    pub bend: [Option<BendSpec>; 5],
    pub thumbenclosed: bool,
    pub thumbbetween: Option<(u8, u8)>,
}

/// A name in a [`Spec`]: a SiGML code as it is, or text read from config.
pub(crate) type Name = Cow<'static, str>;

fn bend_spec(b: Bend) -> BendSpec {
    match b {
        Bend::Named(n) => BendSpec::Named(n),
        Bend::Code(c) => BendSpec::Numbers(c.iter().map(|&d| f32::from(d)).collect()),
    }
}

fn thumb_spec(t: ThumbPos) -> ThumbSpec {
    match t {
        ThumbPos::Named(n) => ThumbSpec::Named(n),
        ThumbPos::Code(c) => ThumbSpec::Code(c),
    }
}

impl Spec {
    pub fn from_config(c: &HandConfig) -> Spec {
        Spec {
            handshape: c.handshape.map(|h| h.code().into()),
            second_handshape: c.second_handshape.map(|h| h.code().into()),
            splay: c.splay.map(|s| s.0),
            mainbend: c.mainbend.map(bend_spec),
            second_mainbend: c.second_mainbend.map(bend_spec),
            thumbpos: c.thumbpos.map(thumb_spec),
            second_thumbpos: c.second_thumbpos.map(thumb_spec),
            ceeopening: c.ceeopening.map(|o| o.code().into()),
            second_ceeopening: c.second_ceeopening.map(|o| o.code().into()),
            specialfingers: c
                .specialfingers
                .as_ref()
                .map(|d| d.as_slice().to_vec())
                .unwrap_or_default(),
            exempteddigits: c
                .exempteddigits
                .as_ref()
                .map(|d| d.as_slice().to_vec())
                .unwrap_or_default(),
            bend: c.bend.map(|b| b.map(bend_spec)),
            thumbenclosed: c.thumbenclosed,
            thumbbetween: c.thumbbetween.map(|p| (p.0, p.1)),
        }
    }

    /// Whether `a` and `b` agree in every field [`Spec::from_config`] reads, so give the same
    /// spec: checked without building either spec (and its vectors). `a` is taken apart whole,
    /// so a field added to `HandConfig` does not compile until it is placed here as read or not.
    pub fn same_config(a: &HandConfig, b: &HandConfig) -> bool {
        let HandConfig {
            handshape,
            second_handshape,
            splay,
            mainbend,
            second_mainbend,
            thumbpos,
            second_thumbpos,
            ceeopening,
            second_ceeopening,
            specialfingers,
            exempteddigits,
            bend,
            thumbenclosed,
            thumbbetween,
            // Not read by `from_config`.
            opposedfinger: _,
            successivefingers: _,
            extfidir: _,
            second_extfidir: _,
            abs_extfidir: _,
            rel_extfidir: _,
            approx_extfidir: _,
            palmor: _,
            second_palmor: _,
            abs_palmor: _,
            rel_palmor: _,
            approx_palmor: _,
            bodypart: _,
            side: _,
            approx_shape: _,
            contactpair: _,
            contactkind: _,
            second_contactpair: _,
            second_contactkind: _,
            thumbcontact: _,
        } = a;
        *handshape == b.handshape
            && *second_handshape == b.second_handshape
            && *splay == b.splay
            && *mainbend == b.mainbend
            && *second_mainbend == b.second_mainbend
            && *thumbpos == b.thumbpos
            && *second_thumbpos == b.second_thumbpos
            && *ceeopening == b.ceeopening
            && *second_ceeopening == b.second_ceeopening
            && *specialfingers == b.specialfingers
            && *exempteddigits == b.exempteddigits
            && *bend == b.bend
            && *thumbenclosed == b.thumbenclosed
            && *thumbbetween == b.thumbbetween
    }

    /// COMMON's wait-gesture hand: flat, every finger joint bent one unit, the thumb vector
    /// `1 1 3 1 0`.
    pub fn relaxed() -> Spec {
        Spec {
            handshape: Some("flat".into()),
            splay: Some(1),
            mainbend: Some(BendSpec::Numbers(vec![1.0, 1.0, 1.0])),
            bend: [
                Some(BendSpec::Numbers(vec![1.0, 1.0, 3.0, 1.0, 0.0])),
                None,
                None,
                None,
                None,
            ],
            ..Spec::default()
        }
    }

    /// The hand of config's `<waitgesture>`: the union of its `handconfig` elements in
    /// document order.
    pub fn from_wait_gesture(wait: &Element) -> Result<Spec, HandshapeError> {
        let mut configs = Vec::new();
        collect(wait, &mut configs);
        let mut spec = Spec::default();
        for el in configs {
            for (name, value) in &el.attributes {
                spec.set(name, value)?;
            }
        }
        if spec.handshape.is_none() {
            return Err(HandshapeError::Rest(
                "no handconfig gives a handshape".into(),
            ));
        }
        Ok(spec)
    }

    fn set(&mut self, name: &str, value: &str) -> Result<(), HandshapeError> {
        let bad = |problem: &str| HandshapeError::BadValue {
            attribute: name.to_string(),
            value: value.to_string(),
            problem: problem.to_string(),
        };
        let digits = |v: &str| -> Result<Vec<u8>, HandshapeError> {
            v.chars()
                .filter(|c| !c.is_whitespace())
                .map(|c| match c.to_digit(10) {
                    Some(d @ 1..=5) => Ok(d as u8),
                    _ => Err(bad("expected digits 1..5")),
                })
                .collect()
        };
        match name {
            "handshape" => self.handshape = Some(value.to_string().into()),
            "second_handshape" => self.second_handshape = Some(value.to_string().into()),
            "splay" => {
                self.splay = Some(match value.trim() {
                    "0" => 0,
                    "1" => 1,
                    "2" => 2,
                    _ => return Err(bad("expected 0, 1 or 2")),
                })
            }
            "mainbend" => self.mainbend = Some(parse_bend(value).ok_or_else(|| bad("not a bend"))?),
            "second_mainbend" => {
                self.second_mainbend = Some(parse_bend(value).ok_or_else(|| bad("not a bend"))?)
            }
            "thumbpos" => {
                self.thumbpos = Some(parse_thumb(value).ok_or_else(|| bad("not a thumb position"))?)
            }
            "second_thumbpos" => {
                self.second_thumbpos =
                    Some(parse_thumb(value).ok_or_else(|| bad("not a thumb position"))?)
            }
            "ceeopening" => self.ceeopening = Some(value.to_string().into()),
            "second_ceeopening" => self.second_ceeopening = Some(value.to_string().into()),
            "specialfingers" => self.specialfingers = digits(value)?,
            "exempteddigits" => self.exempteddigits = digits(value)?,
            "thumbenclosed" => self.thumbenclosed = value.trim() == "true",
            "thumbbetween" => {
                let d = digits(value)?;
                match d.as_slice() {
                    [a, b] => self.thumbbetween = Some((*a, *b)),
                    _ => return Err(bad("expected two digits")),
                }
            }
            _ => {
                let slot = name
                    .strip_prefix("bend")
                    .and_then(|n| n.parse::<usize>().ok())
                    .and_then(|n| n.checked_sub(1))
                    .and_then(|i| self.bend.get_mut(i));
                if let Some(slot) = slot {
                    *slot = Some(parse_bend(value).ok_or_else(|| bad("not a bend"))?);
                }
                // Other attributes (orientation, contacts) are not about the handshape.
            }
        }
        Ok(())
    }
}

fn collect<'a>(el: &'a Element, out: &mut Vec<&'a Element>) {
    for c in &el.children {
        if c.name == "handconfig" {
            out.push(c);
        } else if c.name != "tgt_motion" {
            collect(c, out);
        }
    }
}

fn parse_bend(text: &str) -> Option<BendSpec> {
    if let Some(n) = BendName::from_code(text.trim()) {
        return Some(BendSpec::Named(n));
    }
    Bends::from_attr(text)
        .ok()
        .filter(|b| !b.0.is_empty() && b.0.iter().all(|v| v.is_finite()))
        .map(|b| BendSpec::Numbers(b.0))
}

fn parse_thumb(text: &str) -> Option<ThumbSpec> {
    let t = text.trim();
    if let Some(n) = ThumbName::from_code(t) {
        return Some(ThumbSpec::Named(n));
    }
    let b = t.as_bytes();
    match b {
        [a, c] if (b'0'..=b'4').contains(a) && (b'0'..=b'4').contains(c) => {
            Some(ThumbSpec::Code([a - b'0', c - b'0']))
        }
        _ => None,
    }
}

/// The class entry for a thumb position: `alongside` when none is given. `halfout` is midway
/// between `alongside` and `out`; a code picks the nearest named position (00 alongside, 40
/// out, 20 halfout, 24 across, 44 opposed).
fn thumb_key(t: Option<ThumbSpec>) -> ThumbKey {
    match t {
        None => ThumbKey::Alongside,
        Some(ThumbSpec::Named(n)) => match n {
            ThumbName::Out => ThumbKey::Out,
            ThumbName::Halfout => ThumbKey::Halfout,
            ThumbName::Across => ThumbKey::Across,
            ThumbName::Opposed => ThumbKey::Opposed,
        },
        Some(ThumbSpec::Code([a, b])) => {
            let named = [
                ((0i32, 0i32), ThumbKey::Alongside),
                ((4, 0), ThumbKey::Out),
                ((2, 0), ThumbKey::Halfout),
                ((2, 4), ThumbKey::Across),
                ((4, 4), ThumbKey::Opposed),
            ];
            let (a, b) = (i32::from(a), i32::from(b));
            named
                .iter()
                .min_by_key(|((x, y), _)| (x - a).pow(2) + (y - b).pow(2))
                .map_or(ThumbKey::Alongside, |(_, k)| *k)
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ThumbKey {
    Alongside,
    Out,
    Halfout,
    Across,
    Opposed,
}

fn vector<const N: usize>(
    b: &[f32],
    what: impl Fn() -> String,
    expected: &'static str,
) -> Result<[f32; N], HandshapeError> {
    if b.len() < N {
        return Err(HandshapeError::BadVector {
            what: what(),
            found: b.len(),
            expected,
        });
    }
    let mut out = [0.0; N];
    out.copy_from_slice(&b[..N]);
    Ok(out)
}

/// A finger bend vector: 4 numbers (base, middle, end, spread); 3 numbers get spread 0.
fn finger_vector(b: &Bends, what: impl Fn() -> String) -> Result<[f32; 4], HandshapeError> {
    match b.0.len() {
        3 => Ok([b.0[0], b.0[1], b.0[2], 0.0]),
        _ => vector::<4>(&b.0, what, "3 or 4"),
    }
}

fn class_entry<'a>(class: &'a HandshapeClass, key: &str) -> Result<&'a Bends, HandshapeError> {
    class
        .get(key)
        .ok_or_else(|| HandshapeError::MissingClassEntry {
            class: class.name.clone(),
            key: key.to_string(),
        })
}

/// The hand tables' entries every handshape needs, found once per avatar: each handshape's
/// class (by position in the tables) and each class's thumb vectors.
#[derive(Debug, Clone)]
pub(crate) struct TableIndex {
    class_of: Vec<Option<usize>>,
    thumbs: Vec<ClassThumbs>,
}

/// A class's thumb vector for each thumb position (`None` where the class cannot give one:
/// asked for, it gives its error again), and whether it has a bent thumb of its own.
#[derive(Debug, Clone)]
struct ClassThumbs {
    by_key: [Option<[f32; 5]>; 5],
    has_thumbbent: bool,
}

const THUMB_KEYS: [ThumbKey; 5] = [
    ThumbKey::Alongside,
    ThumbKey::Out,
    ThumbKey::Halfout,
    ThumbKey::Across,
    ThumbKey::Opposed,
];

impl TableIndex {
    pub fn new(tables: &HandTables) -> Self {
        TableIndex {
            class_of: tables
                .handshapes
                .iter()
                .map(|h| tables.classes.iter().position(|c| c.name == h.class))
                .collect(),
            thumbs: tables
                .classes
                .iter()
                .map(|c| ClassThumbs {
                    by_key: THUMB_KEYS.map(|k| thumb_vector(c, k).ok()),
                    has_thumbbent: c.get("thumbbent").is_some(),
                })
                .collect(),
        }
    }

    /// Every class's thumb vectors.
    pub fn thumb_vectors(&self) -> Vec<[f32; 5]> {
        self.thumbs
            .iter()
            .flat_map(|t| t.by_key.iter().flatten().copied())
            .collect()
    }
}

fn thumb_vector(class: &HandshapeClass, key: ThumbKey) -> Result<[f32; 5], HandshapeError> {
    let get = |k: &str| -> Result<[f32; 5], HandshapeError> {
        vector::<5>(
            &class_entry(class, k)?.0,
            || format!("handshapeclasses/{}/@{k}", class.name),
            "5",
        )
    };
    Ok(match key {
        ThumbKey::Alongside => get("alongside")?,
        ThumbKey::Out => get("out")?,
        ThumbKey::Across => get("across")?,
        ThumbKey::Opposed => get("opposed")?,
        ThumbKey::Halfout => {
            let (a, o) = (get("alongside")?, get("out")?);
            let mut m = a;
            for (x, y) in m.iter_mut().zip(o) {
                *x = (*x + y) / 2.0;
            }
            m
        }
    })
}

/// The parameters of `spec`; `rest` stands in for the relaxed `nondominant` base form.
pub(crate) fn compute(
    tables: &HandTables,
    index: &TableIndex,
    spec: &Spec,
    rest: Option<&ShapeParams>,
) -> Result<ShapeParams, HandshapeError> {
    let name = spec.handshape.as_deref().unwrap_or_default();
    let first = finite(single(tables, index, spec, rest)?, name)?;
    let between = spec.second_handshape.is_some()
        || spec.second_mainbend.is_some()
        || spec.second_thumbpos.is_some()
        || spec.second_ceeopening.is_some();
    if !between {
        return Ok(first);
    }
    // hambetween: the second handshape takes the second_* modifiers; a new base form does
    // not inherit the first one's modifiers. Checked on anna: midway reproduces Animgen.
    let new_base = spec.second_handshape.is_some();
    let keep = |second: &Option<BendSpec>, first: &Option<BendSpec>| {
        second
            .clone()
            .or(if new_base { None } else { first.clone() })
    };
    let second = Spec {
        handshape: spec
            .second_handshape
            .clone()
            .or_else(|| spec.handshape.clone()),
        mainbend: keep(&spec.second_mainbend, &spec.mainbend),
        thumbpos: spec
            .second_thumbpos
            .or(if new_base { None } else { spec.thumbpos }),
        ceeopening: spec.second_ceeopening.clone().or(if new_base {
            None
        } else {
            spec.ceeopening.clone()
        }),
        second_handshape: None,
        second_mainbend: None,
        second_thumbpos: None,
        second_ceeopening: None,
        ..spec.clone()
    };
    Ok(first.blend(&finite(single(tables, index, &second, rest)?, name)?, 0.5))
}

/// Config numbers are user data: a `NaN` or `inf` in a table must not reach the rotations.
fn finite(p: ShapeParams, name: &str) -> Result<ShapeParams, HandshapeError> {
    // All 21 numbers tested without stopping at the first bad one: vector compares.
    let ok = p
        .fingers
        .as_flattened()
        .iter()
        .chain(&p.thumb)
        .fold(true, |ok, v| ok & v.is_finite());
    if ok {
        Ok(p)
    } else {
        Err(HandshapeError::BadValue {
            attribute: "handshape".into(),
            value: name.to_string(),
            problem: "the hand tables give a number that is not finite".into(),
        })
    }
}

fn single(
    tables: &HandTables,
    index: &TableIndex,
    spec: &Spec,
    rest: Option<&ShapeParams>,
) -> Result<ShapeParams, HandshapeError> {
    let name = spec
        .handshape
        .as_deref()
        .ok_or(HandshapeError::NoHandshape)?;
    if name == "nondominant"
        && let Some(r) = rest
    {
        return Ok(*r);
    }
    let (at, hs) = tables
        .handshapes
        .iter()
        .enumerate()
        .find(|(_, h)| h.name == name)
        .ok_or_else(|| HandshapeError::UnknownHandshape(name.to_string()))?;
    let class_at = index.class_of.get(at).copied().flatten();
    let class = class_at
        .and_then(|c| tables.classes.get(c))
        .ok_or_else(|| HandshapeError::UnknownClass {
            handshape: name.to_string(),
            class: hs.class.clone(),
        })?;
    let thumbs = class_at.and_then(|c| index.thumbs.get(c));
    // The selected digits: the handshape's, or `specialfingers` for the fingers.
    let mut selected = [false; 6];
    for &d in &hs.extended_fingers {
        if let Some(s) = selected.get_mut(usize::from(d)) {
            *s = true;
        }
    }
    if !spec.specialfingers.is_empty() {
        for s in selected.iter_mut().skip(2) {
            *s = false;
        }
        for &d in &spec.specialfingers {
            if let Some(s) = selected.get_mut(usize::from(d)) {
                *s = true;
            }
        }
    }
    let is_selected = |d: usize| selected.get(d).copied().unwrap_or(false);
    let exempt = |d: usize| spec.exempteddigits.iter().any(|&e| usize::from(e) == d);
    let special = finger_vector(&hs.special_bends, || {
        format!("handshapes/{name}/@specialbends")
    })?;
    let ordinary = finger_vector(&hs.ordinary_bends, || {
        format!("handshapes/{name}/@ordinarybends")
    })?;
    let mut fingers = [[0.0f32; 4]; 4];
    for (i, f) in fingers.iter_mut().enumerate() {
        *f = if is_selected(i + 2) {
            special
        } else {
            ordinary
        };
    }
    let key = thumb_key(spec.thumbpos);
    let known = thumbs.and_then(|t| {
        let k = THUMB_KEYS.iter().position(|&k| k == key)?;
        t.by_key.get(k).copied().flatten()
    });
    let mut thumb = match known {
        Some(v) => v,
        None => thumb_vector(class, key)?,
    };
    let has_thumbbent =
        thumbs.map_or_else(|| class.get("thumbbent").is_some(), |t| t.has_thumbbent);

    if let Some(mb) = &spec.mainbend {
        // Borrowed where it can be: no vector made for it.
        let joints: [f32; 3];
        let m: &[f32] = match mb {
            BendSpec::Named(n) => match class.get(n.code()) {
                Some(b) => &b.0,
                None => {
                    joints = Bend::Named(*n).joints().map(f32::from);
                    &joints
                }
            },
            BendSpec::Numbers(v) => v,
        };
        if m.len() < 3 {
            return Err(HandshapeError::BadVector {
                what: "mainbend".into(),
                found: m.len(),
                expected: "3 or 4",
            });
        }
        for (i, f) in fingers.iter_mut().enumerate() {
            if is_selected(i + 2) && !exempt(i + 2) {
                f[..3].copy_from_slice(&m[..3]);
                if let Some(&s) = m.get(3) {
                    f[3] = s;
                }
            }
        }
        if !exempt(1)
            && let BendSpec::Named(n) = mb
        {
            // Pinch and cee classes give the thumb its own "bent" vector. Otherwise the
            // modifier adds its incremental thumb bending — measured on anna: always,
            // except that bent (base joints only) leaves an alongside or across thumb as
            // it is.
            let base_only = matches!(n, BendName::Bent | BendName::Halfbent);
            if *n == BendName::Bent && has_thumbbent {
                thumb = vector::<5>(
                    &class_entry(class, "thumbbent")?.0,
                    || format!("handshapeclasses/{}/@thumbbent", class.name),
                    "5",
                )?;
            } else if let Some((_, inc)) = tables
                .incremental_thumb_bending
                .iter()
                .find(|(k, _)| k == n.code())
            {
                let out_or_opposed = matches!(key, ThumbKey::Out | ThumbKey::Opposed);
                if out_or_opposed || !base_only || has_thumbbent {
                    for (t, v) in thumb.iter_mut().zip(&inc.0) {
                        *t += v;
                    }
                }
            }
        }
    }
    if let Some(open) = &spec.ceeopening
        && hs.class.starts_with("cee")
    {
        let extra = match open.as_ref() {
            "slack" => tables.cee_slack,
            "tight" => tables.cee_tight,
            other => {
                return Err(HandshapeError::BadValue {
                    attribute: "ceeopening".into(),
                    value: other.into(),
                    problem: "expected tight or slack".into(),
                });
            }
        };
        for (i, f) in fingers.iter_mut().enumerate() {
            if is_selected(i + 2) {
                f[0] += extra;
            }
        }
    }
    match spec.splay {
        Some(0) => fingers.iter_mut().for_each(|f| f[3] = 0.0),
        Some(2) => {
            for (i, f) in fingers.iter_mut().enumerate() {
                if is_selected(i + 2) {
                    f[3] = 4.0;
                }
            }
        }
        _ => {}
    }
    for (i, f) in fingers.iter_mut().enumerate() {
        if let Some(b) = spec.bend.get(i + 1).and_then(Option::as_ref) {
            let joints: [f32; 3];
            let v: &[f32] = match b {
                BendSpec::Named(n) => {
                    joints = Bend::Named(*n).joints().map(f32::from);
                    &joints
                }
                BendSpec::Numbers(v) => v,
            };
            if v.len() < 3 {
                return Err(HandshapeError::BadVector {
                    what: format!("bend{}", i + 2),
                    found: v.len(),
                    expected: "3",
                });
            }
            f[..3].copy_from_slice(&v[..3]);
        }
    }
    if let Some(Some(b)) = spec.bend.first() {
        // A 5-number bend1 is a thumb vector (the wait gesture's `1 1 3 1 0`). A finger-style
        // bend on the thumb resets it to the zero vector: measured on anna (bend1="hooked").
        thumb = match b {
            BendSpec::Numbers(v) if v.len() == 5 => vector::<5>(v, || "bend1".into(), "5")?,
            _ => [0.0; 5],
        };
    }
    let special_case = |k: &str| {
        tables
            .special_cases
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, b)| b)
    };
    if name == "fist"
        && spec.thumbenclosed
        && let (Some(t), Some(f)) = (
            special_case("FistAroundThumb_thumb"),
            special_case("FistAroundThumb_fingers"),
        )
    {
        thumb = vector::<5>(&t.0, || "specialcases/@FistAroundThumb_thumb".into(), "5")?;
        let fv = finger_vector(f, || "specialcases/@FistAroundThumb_fingers".into())?;
        fingers = [fv; 4];
    }
    if name == "fist"
        && spec.thumbbetween == Some((2, 3))
        && let (Some(t), Some(f)) = (
            special_case("Thumbbetween23Fist_thumb"),
            special_case("Thumbbetween23Fist_index"),
        )
    {
        thumb = vector::<5>(
            &t.0,
            || "specialcases/@Thumbbetween23Fist_thumb".into(),
            "5",
        )?;
        fingers[0] = finger_vector(f, || "specialcases/@Thumbbetween23Fist_index".into())?;
    }
    Ok(ShapeParams { fingers, thumb })
}
