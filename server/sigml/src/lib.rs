//! SiGML front end: HamNoSys-SiGML (`hns_sign`), HamNoSys 4 Unicode strings and Gestural
//! SiGML (`hamgestural_sign`) read into one typed gestural [`Document`], with diagnostics
//! that say where and in which sign something went wrong.
//!
//! One failing sign does not lose the document: it becomes a [`Diagnostic`] and the other
//! signs still come through.
//!
//! ```
//! use signcast_sigml::document::{Direction, Handshape, HandConfigItem, MotionKind};
//!
//! let parsed = signcast_sigml::parse(br#"<sigml>
//!   <hamgestural_sign gloss="hello">
//!     <sign_manual>
//!       <handconfig handshape="flat" extfidir="u" palmor="l"/>
//!       <location_bodyarm location="forehead" contact="touch"/>
//!       <directedmotion direction="o" size="big"/>
//!     </sign_manual>
//!   </hamgestural_sign>
//!   <hamgestural_sign gloss="broken">
//!     <sign_manual><handconfig handshape="spoon"/></sign_manual>
//!   </hamgestural_sign>
//! </sigml>"#);
//!
//! // The valid sign is typed ...
//! let sign = &parsed.document.signs[0];
//! let manual = sign.manual.as_ref().unwrap();
//! let HandConfigItem::Both(hand) = &manual.hand_configs[0] else { panic!() };
//! assert_eq!(hand.handshape, Some(Handshape::Flat));
//! let MotionKind::Directed(motion) = &manual.motions[0].kind else { panic!() };
//! assert_eq!(motion.direction, Direction::Out);
//!
//! // ... and the invalid one is a diagnostic naming its position, sign and gloss.
//! assert_eq!(parsed.document.signs.len(), 1);
//! let message = parsed.diagnostics[0].to_string();
//! assert!(message.starts_with(r#"10:18: sign 2 "broken": <handconfig>: attribute handshape="spoon""#), "{message}");
//!
//! // Write the signs that were read as Gestural SiGML.
//! let xml = signcast_sigml::to_gestural_xml(&parsed);
//! assert!(xml.contains(r#"<directedmotion direction="o" size="big"/>"#));
//! ```

pub mod diagnostics;
pub mod document;
pub mod gestural;
pub mod hamnosys;
pub mod tree;

pub use diagnostics::{Diagnostic, Severity};
pub use document::{Document, Sign};

use tree::{Element, Limits, Pos};

/// A document as read, with everything that went wrong or was ignored on the way.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parsed {
    /// The signs that could be read, in document order.
    pub document: Document,
    /// Problems, in document order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Parsed {
    /// Whether any diagnostic is an error (some sign, or the whole document, is missing).
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Read a SiGML document (UTF-8 bytes) with the default [`Limits`].
///
/// The `<sigml>` root may hold any mix of `hamgestural_sign`, `hns_sign` (converted to
/// gestural form as JASigning's converter does), `hamgestural_segment` (expanded into its
/// signs, each taking the segment's non-manual tiers it does not give itself, speeds
/// multiplied), `avatar` and `player_settings` (ignored with a warning), and
/// `animdata_sign` / `signing_ref` (not supported: an error each, the rest still read).
/// A `sigmlstream` root is read section by section, its timing ignored.
pub fn parse(bytes: &[u8]) -> Parsed {
    parse_with_limits(bytes, Limits::default())
}

/// [`parse`] with explicit limits on nesting depth and element count.
pub fn parse_with_limits(bytes: &[u8], limits: Limits) -> Parsed {
    let mut out = Parsed::default();
    let root = match tree::parse(bytes, limits) {
        Ok(root) => root,
        Err(e) => {
            out.diagnostics.push(Diagnostic::error(e.pos, e.message));
            return out;
        }
    };
    let mut reader = Reader {
        out: &mut out,
        next_index: 0,
    };
    match root.name.as_str() {
        "sigml" => {
            let mut a = gestural::Attrs::new(&root);
            let _ = a.string("base_uri");
            if let Err(e) = a.finish() {
                reader.warn(e.pos, e.message);
            }
            reader.units(&root.children);
        }
        "sigmlstream" => {
            reader.warn(
                root.pos,
                "<sigmlstream>: section presentation times are ignored; sections are signed in order",
            );
            for section in &root.children {
                if section.name == "sigmlsection" {
                    reader.units(&section.children);
                } else {
                    reader.error(
                        section.pos,
                        format!("<{}>: expected <sigmlsection>", section.name),
                    );
                }
            }
        }
        "hamgestural_sign" | "hns_sign" => {
            reader.warn(
                root.pos,
                format!(
                    "<{}> as the root: read as a document of one sign",
                    root.name
                ),
            );
            reader.units(std::slice::from_ref(&root));
        }
        other => {
            reader.error(
                root.pos,
                format!("root element is <{other}>, expected <sigml>"),
            );
        }
    }
    if out.document.signs.is_empty() && out.diagnostics.is_empty() {
        out.diagnostics
            .push(Diagnostic::warning(root.pos, "document has no signs"));
    }
    out
}

/// Read a HamNoSys 4 Unicode string as one sign (gloss empty). Positions in diagnostics are
/// line 1, column = character position in the string.
pub fn parse_hamnosys(text: &str) -> Parsed {
    let mut out = Parsed::default();
    let at = |char_offset: usize| Pos {
        line: 1,
        column: u32::try_from(char_offset)
            .unwrap_or(u32::MAX)
            .saturating_add(1),
        offset: text
            .char_indices()
            .nth(char_offset)
            .map_or(text.len(), |(i, _)| i),
    };
    match hamnosys::parse_string(text) {
        Ok(manual_el) => match gestural::read_manual(&manual_el) {
            Ok(manual) => out.document.signs.push(Sign {
                manual: Some(manual),
                source: document::SourceSpan {
                    line: 1,
                    column: 1,
                    offset: 0,
                    sign_index: 0,
                },
                ..Sign::default()
            }),
            Err(e) => out.diagnostics.push(
                Diagnostic::error(
                    at(0),
                    format!("converted sign is not valid Gestural SiGML: {e}"),
                )
                .in_sign(0, None),
            ),
        },
        Err(e) => {
            let pos = at(e.char_offset.unwrap_or(e.token_index));
            out.diagnostics
                .push(Diagnostic::error(pos, hns_message(&e)).in_sign(0, None));
        }
    }
    out
}

/// The document's signs as a Gestural SiGML document (`<sigml>` of `hamgestural_sign`s).
pub fn to_gestural_xml(parsed: &Parsed) -> String {
    gestural::to_xml(&parsed.document)
}

fn hns_message(e: &hamnosys::HnsError) -> String {
    // The converter's messages usually say what was expected already.
    if e.expected.is_empty() || e.message.contains("expected") {
        e.to_string()
    } else {
        format!("{e} (expected {})", e.expected.join(", "))
    }
}

/// Walks the signing units of a document, collecting signs and diagnostics.
struct Reader<'a> {
    out: &'a mut Parsed,
    next_index: usize,
}

impl Reader<'_> {
    fn warn(&mut self, pos: Pos, message: impl Into<String>) {
        self.out.diagnostics.push(Diagnostic::warning(pos, message));
    }

    fn error(&mut self, pos: Pos, message: impl Into<String>) {
        self.out.diagnostics.push(Diagnostic::error(pos, message));
    }

    fn take_index(&mut self) -> usize {
        let i = self.next_index;
        self.next_index += 1;
        i
    }

    fn units(&mut self, children: &[Element]) {
        for el in children {
            match el.name.as_str() {
                "hamgestural_sign" => {
                    let index = self.take_index();
                    let _ = self.gestural(el, el, index);
                }
                "hns_sign" => {
                    let index = self.take_index();
                    match hamnosys::convert_sign(el) {
                        Ok(g) => {
                            let _ = self.gestural(&g, el, index);
                        }
                        Err(e) => {
                            let pos = e.pos.unwrap_or(el.pos);
                            self.out.diagnostics.push(
                                Diagnostic::error(pos, hns_message(&e))
                                    .in_sign(index, el.attr("gloss")),
                            );
                        }
                    }
                }
                "hamgestural_segment" => self.segment(el),
                "avatar" => self.warn(el.pos, "<avatar> ignored: the avatar is chosen by the caller"),
                "player_settings" => self.warn(el.pos, "<player_settings> ignored"),
                "animdata_sign" | "signing_ref" => {
                    let index = self.take_index();
                    self.out.diagnostics.push(
                        Diagnostic::error(el.pos, format!("<{}> is not supported", el.name))
                            .in_sign(index, el.attr("gloss")),
                    );
                }
                other => self.error(
                    el.pos,
                    format!(
                        "unknown element <{other}> (expected hamgestural_sign, hns_sign, hamgestural_segment, avatar, player_settings, animdata_sign or signing_ref)"
                    ),
                ),
            }
        }
    }

    /// Read a gestural sign `g`; `origin` is the element in the source (the `hns_sign` it was
    /// converted from, or `g` itself).
    fn gestural(&mut self, g: &Element, origin: &Element, index: usize) -> Option<usize> {
        match gestural::read_sign(g, index) {
            Ok(mut sign) => {
                sign.source = document::SourceSpan {
                    line: origin.pos.line,
                    column: origin.pos.column,
                    offset: origin.pos.offset,
                    sign_index: index,
                };
                self.out.document.signs.push(sign);
                Some(self.out.document.signs.len() - 1)
            }
            Err(e) => {
                // Converted trees carry no source positions: point at the hns_sign then.
                let converted = !std::ptr::eq(g, origin);
                let pos = if e.pos.line == 0 { origin.pos } else { e.pos };
                let message = if converted {
                    format!(
                        "converted sign is not valid Gestural SiGML: <{}>: {}",
                        e.element, e.message
                    )
                } else {
                    format!("<{}>: {}", e.element, e.message)
                };
                self.out
                    .diagnostics
                    .push(Diagnostic::error(pos, message).in_sign(index, origin.attr("gloss")));
                None
            }
        }
    }

    /// `hamgestural_segment`: several signs sharing one non-manual part.
    fn segment(&mut self, seg: &Element) {
        let mut a = gestural::Attrs::new(seg);
        let gloss = a.string("gloss");
        let gloss_language = a.string("gloss_language");
        let sign_language = a.string("sign_language");
        let speed: Option<f32> = match a.get("speed") {
            Ok(s) => s,
            Err(e) => {
                self.error(e.pos, format!("<{}>: {}", e.element, e.message));
                None
            }
        };
        if let Err(e) = a.finish() {
            self.warn(e.pos, format!("<{}>: {}", e.element, e.message));
        }
        let mut shared = document::Nonmanual::default();
        for c in seg.children.iter().filter(|c| c.name == "sign_nonmanual") {
            // Read through a throw-away sign so the tier reader is shared.
            let holder = Element::new("hamgestural_sign").with_child(c.clone());
            match gestural::read_sign(&holder, 0) {
                Ok(s) => shared = s.nonmanual,
                Err(e) => self.error(e.pos, format!("<{}>: {}", e.element, e.message)),
            }
        }
        for c in &seg.children {
            match c.name.as_str() {
                "sign_nonmanual" => {}
                "hamgestural_sign" => {
                    let index = self.take_index();
                    let Some(at) = self.gestural(c, c, index) else {
                        continue;
                    };
                    let Some(sign) = self.out.document.signs.get_mut(at) else {
                        continue;
                    };
                    inherit(sign, &shared, speed);
                    if sign.gloss.is_empty() {
                        sign.gloss = gloss.clone().unwrap_or_default();
                    }
                    if sign.gloss_language.is_none() {
                        sign.gloss_language.clone_from(&gloss_language);
                    }
                    if sign.sign_language.is_none() {
                        sign.sign_language.clone_from(&sign_language);
                    }
                }
                other => self.error(
                    c.pos,
                    format!("<{other}> in <hamgestural_segment> (expected hamgestural_sign or sign_nonmanual)"),
                ),
            }
        }
    }
}

/// A segment's tiers apply where the sign gives none; speeds multiply.
fn inherit(sign: &mut Sign, shared: &document::Nonmanual, speed: Option<f32>) {
    let n = &mut sign.nonmanual;
    if n.shoulder.is_none() {
        n.shoulder.clone_from(&shared.shoulder);
    }
    if n.body.is_none() {
        n.body.clone_from(&shared.body);
    }
    if n.head.is_none() {
        n.head.clone_from(&shared.head);
    }
    if n.eyegaze.is_none() {
        n.eyegaze.clone_from(&shared.eyegaze);
    }
    if n.facialexpr.is_none() {
        n.facialexpr.clone_from(&shared.facialexpr);
    }
    if n.mouthing.is_none() {
        n.mouthing.clone_from(&shared.mouthing);
    }
    if n.extra.is_none() {
        n.extra.clone_from(&shared.extra);
    }
    if let Some(s) = speed {
        sign.timing.speed = Some(sign.timing.speed_or_default() * s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::{HandConfigItem, Handshape, HeadMovement};

    #[test]
    fn mixed_document_keeps_good_signs_and_reports_the_bad_one() {
        let src = r#"<sigml>
  <avatar name="anna"/>
  <hns_sign gloss="hns">
    <hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamchest/></hamnosys_manual>
  </hns_sign>
  <hns_sign gloss="nonsense">
    <hamnosys_manual><hamflathand/><hamnotasymbol/></hamnosys_manual>
  </hns_sign>
  <hamgestural_sign gloss="g"><sign_manual><handconfig handshape="fist"/></sign_manual></hamgestural_sign>
  <signing_ref uri="x.cas" format="CAS" compressed="no"/>
</sigml>"#;
        let p = parse(src.as_bytes());
        let glosses: Vec<&str> = p.document.signs.iter().map(|s| s.gloss.as_str()).collect();
        assert_eq!(glosses, ["hns", "g"]);
        assert_eq!(p.document.signs[0].source.line, 3);
        assert_eq!(p.document.signs[1].source.sign_index, 2);
        let errors: Vec<&Diagnostic> = p.diagnostics.iter().filter(|d| d.is_error()).collect();
        assert_eq!(errors.len(), 2, "{:?}", p.diagnostics);
        assert_eq!(errors[0].sign_index, Some(1));
        assert_eq!(errors[0].gloss.as_deref(), Some("nonsense"));
        assert_eq!(errors[0].line, 7, "{}", errors[0]);
        assert_eq!(errors[1].sign_index, Some(3));
        assert!(errors[1].message.contains("signing_ref"));
        let warnings = p.diagnostics.iter().filter(|d| !d.is_error()).count();
        assert_eq!(warnings, 1, "the avatar element is ignored with a warning");
        // The converted sign is typed like any other.
        let manual = p.document.signs[0].manual.as_ref().unwrap();
        assert!(
            manual.hand_configs.iter().any(
                |h| matches!(h, HandConfigItem::Both(c) if c.handshape == Some(Handshape::Flat))
            )
        );
        // The output is a gestural document with both signs.
        let out = parse(to_gestural_xml(&p).as_bytes());
        assert!(out.diagnostics.is_empty(), "{:?}", out.diagnostics);
        assert_eq!(out.document.signs.len(), 2);
    }

    #[test]
    fn segment_signs_share_its_nonmanual_part_and_multiply_speeds() {
        let src = r#"<sigml><hamgestural_segment gloss="seg" speed="2">
  <sign_nonmanual><head_tier><head_movement movement="NO"/></head_tier></sign_nonmanual>
  <hamgestural_sign gloss="a" speed="0.75"/>
  <hamgestural_sign gloss="b"><sign_nonmanual><head_tier><head_movement movement="SH"/></head_tier></sign_nonmanual></hamgestural_sign>
</hamgestural_segment></sigml>"#;
        let p = parse(src.as_bytes());
        assert!(p.diagnostics.is_empty(), "{:?}", p.diagnostics);
        let [a, b] = p.document.signs.as_slice() else {
            panic!()
        };
        assert_eq!(a.timing.speed, Some(1.5));
        assert_eq!(b.timing.speed, Some(2.0));
        let head = |s: &Sign| s.nonmanual.head.as_ref().unwrap().steps[0].items[0];
        assert_eq!(head(a), HeadMovement::NoddingUpAndDown);
        assert_eq!(
            head(b),
            HeadMovement::ShakingLeftAndRight,
            "the sign's own tier wins"
        );
    }

    #[test]
    fn hamnosys_strings_read_and_errors_give_the_character_position() {
        let p = parse_hamnosys("\u{E001}\u{E020}\u{E03C}\u{E052}");
        assert!(p.diagnostics.is_empty(), "{:?}", p.diagnostics);
        assert_eq!(p.document.signs.len(), 1);
        let p = parse_hamnosys("\u{E001}\u{E020}x");
        let [d] = p.diagnostics.as_slice() else {
            panic!("{:?}", p.diagnostics)
        };
        assert!(d.is_error());
        assert_eq!((d.line, d.column, d.offset), (1, 3, 6), "{d}");
        assert_eq!(d.sign_index, Some(0));
    }

    #[test]
    fn wrong_root_and_no_signs() {
        let p = parse(b"<html/>");
        assert!(p.has_errors());
        assert!(p.diagnostics[0].message.contains("<html>"));
        let p = parse(b"<hamgestural_sign gloss=\"solo\"/>");
        assert!(!p.has_errors());
        assert_eq!(p.document.signs.len(), 1);
    }
}
