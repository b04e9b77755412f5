//! A plain XML element tree with source positions: the common ground between the SiGML
//! syntaxes. The HamNoSys converter produces Gestural SiGML as such a tree, and the typed
//! gestural parser reads one, whatever syntax it came from.

use quick_xml::events::{BytesStart, Event};

/// Where something is in the source text: 1-based line and column (in characters), and the
/// byte offset from the start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, PartialOrd, Ord, Hash)]
pub struct Pos {
    pub line: u32,
    pub column: u32,
    pub offset: usize,
}

impl std::fmt::Display for Pos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// One XML element: name, attributes in source order, child elements, and the text directly
/// inside it (concatenated, entities resolved).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub text: String,
    /// Position of the `<` that opens the element.
    pub pos: Pos,
}

impl Element {
    /// A new element with no attributes or children (position unknown).
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// Builder: add an attribute.
    pub fn with_attr(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.attrs.push((name.into(), value.into()));
        self
    }

    /// Builder: add a child.
    pub fn with_child(mut self, child: Element) -> Self {
        self.children.push(child);
        self
    }

    /// The value of attribute `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// Set (or replace) attribute `name`.
    pub fn set_attr(&mut self, name: &str, value: impl Into<String>) {
        let value = value.into();
        match self.attrs.iter_mut().find(|(k, _)| k == name) {
            Some(slot) => slot.1 = value,
            None => self.attrs.push((name.to_string(), value)),
        }
    }

    /// Serialize as XML (two-space indentation, attributes in stored order).
    pub fn to_xml(&self) -> String {
        let mut out = String::new();
        self.write_xml(&mut out, 0);
        out
    }

    fn write_xml(&self, out: &mut String, depth: usize) {
        for _ in 0..depth {
            out.push_str("  ");
        }
        out.push('<');
        out.push_str(&self.name);
        for (k, v) in &self.attrs {
            out.push(' ');
            out.push_str(k);
            out.push_str("=\"");
            out.push_str(&quick_xml::escape::escape(v.as_str()));
            out.push('"');
        }
        let text = self.text.trim();
        if self.children.is_empty() && text.is_empty() {
            out.push_str("/>\n");
            return;
        }
        out.push('>');
        if self.children.is_empty() {
            out.push_str(&quick_xml::escape::escape(text));
        } else {
            out.push('\n');
            if !text.is_empty() {
                for _ in 0..=depth {
                    out.push_str("  ");
                }
                out.push_str(&quick_xml::escape::escape(text));
                out.push('\n');
            }
            for c in &self.children {
                c.write_xml(out, depth + 1);
            }
            for _ in 0..depth {
                out.push_str("  ");
            }
        }
        out.push_str("</");
        out.push_str(&self.name);
        out.push_str(">\n");
    }

    /// Structural equality as SiGML means it: same name, same attribute name/value set (order
    /// ignored), same children in order; text compared with surrounding white space trimmed.
    pub fn same_structure(&self, other: &Element) -> bool {
        if self.name != other.name
            || self.children.len() != other.children.len()
            || self.text.trim() != other.text.trim()
        {
            return false;
        }
        let mut a: Vec<_> = self.attrs.iter().collect();
        let mut b: Vec<_> = other.attrs.iter().collect();
        a.sort();
        b.sort();
        a == b
            && self
                .children
                .iter()
                .zip(&other.children)
                .all(|(x, y)| x.same_structure(y))
    }
}

/// Limits that keep a hostile document from exhausting the server.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Deepest element nesting accepted (SiGML needs about 12).
    pub max_depth: usize,
    /// Most elements in one document.
    pub max_elements: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_depth: 128,
            max_elements: 2_000_000,
        }
    }
}

/// Why a document is not well-formed XML (or breaks a limit), and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{pos}: {message}")]
pub struct XmlError {
    pub pos: Pos,
    pub message: String,
}

/// Parse `bytes` (UTF-8) into the root element.
pub fn parse(bytes: &[u8], limits: Limits) -> Result<Element, XmlError> {
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let pos = position(bytes, e.valid_up_to());
            return Err(XmlError {
                pos,
                message: format!(
                    "invalid UTF-8 (byte 0x{:02x} at offset {})",
                    bytes.get(e.valid_up_to()).copied().unwrap_or(0),
                    e.valid_up_to()
                ),
            });
        }
    };
    parse_str(text, limits)
}

/// Parse XML text into the root element.
pub fn parse_str(text: &str, limits: Limits) -> Result<Element, XmlError> {
    let bytes = text.as_bytes();
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(false);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut elements = 0usize;
    let mut locator = Locator::new(bytes);
    let err = |offset: usize, message: String| XmlError {
        pos: position(bytes, offset),
        message,
    };
    loop {
        let start = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| {
            err(
                reader.error_position() as usize,
                format!("malformed XML: {e}"),
            )
        })?;
        match event {
            Event::Start(e) | Event::Empty(e) if root.is_some() && stack.is_empty() => {
                let _ = e;
                return Err(err(start, "content after the root element".into()));
            }
            Event::Start(e) => {
                elements += 1;
                if stack.len() >= limits.max_depth {
                    return Err(err(
                        start,
                        format!("elements nested deeper than {} levels", limits.max_depth),
                    ));
                }
                check_count(elements, limits, || err(start, String::new()))?;
                stack.push(element(&e, locator.at(start), bytes, start)?);
            }
            Event::Empty(e) => {
                elements += 1;
                check_count(elements, limits, || err(start, String::new()))?;
                let el = element(&e, locator.at(start), bytes, start)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None => root = Some(el),
                }
            }
            Event::End(e) => {
                let Some(el) = stack.pop() else {
                    return Err(err(start, "closing tag without an opening tag".into()));
                };
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if name != el.name {
                    return Err(err(
                        start,
                        format!(
                            "closing tag </{name}> does not match <{}> opened at {}",
                            el.name, el.pos
                        ),
                    ));
                }
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None => root = Some(el),
                }
            }
            Event::Text(t) => {
                let s = t
                    .decode()
                    .map_err(|e| err(start, format!("bad text: {e}")))?;
                match stack.last_mut() {
                    Some(parent) => parent.text.push_str(&s),
                    None if s.trim().is_empty() => {}
                    None => return Err(err(start, "text outside the root element".into())),
                }
            }
            Event::CData(t) => {
                if let Some(parent) = stack.last_mut() {
                    parent.text.push_str(&String::from_utf8_lossy(&t));
                }
            }
            Event::GeneralRef(r) => {
                let name = String::from_utf8_lossy(&r).into_owned();
                let resolved = resolve_entity(&name)
                    .ok_or_else(|| err(start, format!("unknown entity &{name};")))?;
                match stack.last_mut() {
                    Some(parent) => parent.text.push(resolved),
                    None => return Err(err(start, "text outside the root element".into())),
                }
            }
            Event::Eof => break,
            // Declarations, comments, processing instructions and DOCTYPEs carry no SiGML.
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(err(
            bytes.len(),
            format!(
                "document ends inside <{}> opened at {}",
                open.name, open.pos
            ),
        ));
    }
    root.ok_or_else(|| err(bytes.len(), "empty document: no root element".into()))
}

fn check_count(elements: usize, limits: Limits, at: impl Fn() -> XmlError) -> Result<(), XmlError> {
    if elements > limits.max_elements {
        let mut e = at();
        e.message = format!("more than {} elements", limits.max_elements);
        return Err(e);
    }
    Ok(())
}

fn element(e: &BytesStart<'_>, pos: Pos, bytes: &[u8], start: usize) -> Result<Element, XmlError> {
    let mut el = Element::new(String::from_utf8_lossy(e.name().as_ref()).into_owned());
    el.pos = pos;
    for attr in e.attributes() {
        let attr = attr.map_err(|x| XmlError {
            pos: position(bytes, start),
            message: format!("bad attribute in <{}>: {x}", el.name),
        })?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr
            .unescape_value()
            .map_err(|x| XmlError {
                pos: position(bytes, start),
                message: format!("bad value of attribute {key} in <{}>: {x}", el.name),
            })?
            .into_owned();
        if el.attr(&key).is_some() {
            return Err(XmlError {
                pos: position(bytes, start),
                message: format!("attribute {key} given twice in <{}>", el.name),
            });
        }
        el.attrs.push((key, value));
    }
    Ok(el)
}

fn resolve_entity(name: &str) -> Option<char> {
    match name {
        "lt" => Some('<'),
        "gt" => Some('>'),
        "amp" => Some('&'),
        "apos" => Some('\''),
        "quot" => Some('"'),
        _ => {
            let num = name.strip_prefix('#')?;
            let code = match num.strip_prefix('x').or_else(|| num.strip_prefix('X')) {
                Some(hex) => u32::from_str_radix(hex, 16).ok()?,
                None => num.parse().ok()?,
            };
            char::from_u32(code)
        }
    }
}

/// Positions of increasing offsets in one pass: the parser asks for every element's
/// position, and recounting from the start each time would be quadratic in document size.
struct Locator<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: u32,
    /// Characters since the start of the line, up to `offset`.
    column: u32,
}

impl<'a> Locator<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            offset: 0,
            line: 1,
            column: 0,
        }
    }

    fn at(&mut self, offset: usize) -> Pos {
        let offset = offset.min(self.bytes.len());
        if offset < self.offset {
            return position(self.bytes, offset);
        }
        for &b in self.bytes.get(self.offset..offset).unwrap_or_default() {
            if b == b'\n' {
                self.line += 1;
                self.column = 0;
            } else if b & 0xc0 != 0x80 {
                // Count characters, not UTF-8 continuation bytes.
                self.column += 1;
            }
        }
        self.offset = offset;
        Pos {
            line: self.line,
            column: self.column + 1,
            offset,
        }
    }
}

/// Line and column (1-based, columns in characters) of byte `offset` in `bytes`.
pub fn position(bytes: &[u8], offset: usize) -> Pos {
    let offset = offset.min(bytes.len());
    let before = &bytes[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() as u32 + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count() as u32
        + 1;
    Pos {
        line,
        column,
        offset,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_elements_attributes_text_and_positions() {
        let src = "<?xml version=\"1.0\"?>\n<sigml>\n  <hns_sign gloss=\"a&amp;b\">\n    <hamfist/>\n  </hns_sign>\n  <x>1 &lt; 2</x>\n</sigml>\n";
        let root = parse_str(src, Limits::default()).unwrap();
        assert_eq!(root.name, "sigml");
        assert_eq!(root.pos.line, 2);
        let sign = &root.children[0];
        assert_eq!(sign.attr("gloss"), Some("a&b"));
        assert_eq!((sign.pos.line, sign.pos.column), (3, 3));
        assert_eq!(sign.children[0].name, "hamfist");
        assert_eq!(sign.children[0].pos.line, 4);
        assert_eq!(root.children[1].text, "1 < 2");
    }

    #[test]
    fn errors_say_where() {
        let cases: &[(&[u8], &str, u32)] = &[
            (b"<a>\n<b>\n</a>", "</b>", 3),
            (b"<a>\n<b>", "ends inside <b>", 2),
            (b"", "empty document", 1),
            (b"<a x='1' x='2'/>", "duplicated attribute", 1),
            (b"<a/><b/>", "after the root", 1),
            (b"<a>\n\xff</a>", "invalid UTF-8", 2),
            (b"<a>&bogus;</a>", "unknown entity", 1),
        ];
        for (src, want, line) in cases {
            let e = parse(src, Limits::default()).unwrap_err();
            assert!(
                e.message.contains(want),
                "{:?}: {e}",
                String::from_utf8_lossy(src)
            );
            assert_eq!(e.pos.line, *line, "{e}");
        }
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let src = "<a>".repeat(10_000) + &"</a>".repeat(10_000);
        let e = parse_str(&src, Limits::default()).unwrap_err();
        assert!(e.message.contains("nested deeper"), "{e}");
    }

    #[test]
    fn incremental_positions_agree_with_counting_from_the_start() {
        let text = "ab\n\u{e9}t\u{e000}\n\nxyz <a>\n  <b/>";
        let bytes = text.as_bytes();
        let mut loc = Locator::new(bytes);
        for offset in (0..=bytes.len()).filter(|&o| text.is_char_boundary(o)) {
            assert_eq!(loc.at(offset), position(bytes, offset), "offset {offset}");
        }
        assert_eq!(loc.at(1), position(bytes, 1), "going back");
    }

    #[test]
    fn xml_round_trip_keeps_structure() {
        let src = "<sigml><s gloss=\"x &quot;y&quot;\"><m a=\"1\" b=\"2\"/><t>hi &amp; bye</t></s></sigml>";
        let a = parse_str(src, Limits::default()).unwrap();
        let b = parse_str(&a.to_xml(), Limits::default()).unwrap();
        assert!(a.same_structure(&b), "{}", a.to_xml());
        let mut c = b.clone();
        c.children[0].children[0].attrs.reverse();
        assert!(a.same_structure(&c), "attribute order does not matter");
        c.children[0].children[0].set_attr("a", "3");
        assert!(!a.same_structure(&c));
    }
}
