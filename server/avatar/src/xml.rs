//! A small owned XML element tree (name, attributes in file order, children), read with
//! quick-xml and written back with it.
//!
//! The ARP XML files carry all their data in attributes, so the tree keeps attributes and
//! children and only the (trimmed) text of an element. Each element remembers the byte offset
//! of its `<` so that errors found later (a bad number, a missing attribute) can still name a
//! line and column in the file it came from.

use std::fmt;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

/// One XML element.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Element {
    /// Tag name.
    pub name: String,
    /// Attributes in file order, values unescaped.
    pub attributes: Vec<(String, String)>,
    /// Child elements in file order (comments and processing instructions are dropped).
    pub children: Vec<Element>,
    /// The element's own text, trimmed (empty for every element of the ARP files).
    pub text: String,
    /// Byte offset of the element's `<` in its source text (0 for elements built in code).
    pub offset: usize,
}

impl Element {
    /// An element with no attributes and no children.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// Builder: adds (or replaces) an attribute.
    #[must_use]
    pub fn with_attr(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.set_attr(name, value);
        self
    }

    /// Builder: appends a child.
    #[must_use]
    pub fn with_child(mut self, child: Element) -> Self {
        self.children.push(child);
        self
    }

    /// Value of an attribute.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// Sets an attribute, keeping its place if it already exists.
    pub fn set_attr(&mut self, name: impl Into<String>, value: impl Into<String>) {
        let name = name.into();
        let value = value.into();
        match self.attributes.iter_mut().find(|(k, _)| *k == name) {
            Some(slot) => slot.1 = value,
            None => self.attributes.push((name, value)),
        }
    }

    /// First child with this tag name.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// All children with this tag name, in order.
    pub fn children_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl DoubleEndedIterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// The element at a `/`-separated path of tag names below this one (first match at each
    /// step), e.g. `avatargeometry/handshapes/fist`.
    pub fn at_path(&self, path: &str) -> Option<&Element> {
        path.split('/')
            .filter(|s| !s.is_empty())
            .try_fold(self, |el, step| el.child(step))
    }

    /// Serializes the element (and its subtree) as an XML document with a declaration,
    /// indented by two spaces.
    pub fn to_xml_document(&self) -> String {
        let mut writer = quick_xml::Writer::new_with_indent(Vec::new(), b' ', 2);
        // Writing into a Vec cannot fail, so errors are impossible here.
        let _ = writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        let _ = write_element(&mut writer, self);
        let mut out = String::from_utf8_lossy(&writer.into_inner()).into_owned();
        out.push('\n');
        out
    }
}

fn write_element(
    writer: &mut quick_xml::Writer<Vec<u8>>,
    el: &Element,
) -> Result<(), std::io::Error> {
    let mut start = BytesStart::new(el.name.as_str());
    for (k, v) in &el.attributes {
        start.push_attribute((k.as_str(), v.as_str()));
    }
    if el.children.is_empty() && el.text.is_empty() {
        return writer.write_event(Event::Empty(start));
    }
    writer.write_event(Event::Start(start))?;
    if !el.text.is_empty() {
        writer.write_event(Event::Text(BytesText::new(&el.text)))?;
    }
    for child in &el.children {
        write_element(writer, child)?;
    }
    writer.write_event(Event::End(BytesEnd::new(el.name.as_str())))
}

/// A 1-based line and column (column counted in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub column: usize,
}

impl Position {
    /// Line and column of a byte offset in `source` (offsets past the end give the end).
    pub fn of_offset(source: &str, offset: usize) -> Self {
        let mut offset = offset.min(source.len());
        while !source.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = source.get(..offset).unwrap_or(source);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
        Self { line, column }
    }
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// Malformed XML.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{position}: {message}")]
pub struct XmlError {
    /// Where the problem was found.
    pub position: Position,
    /// What is wrong.
    pub message: String,
}

impl XmlError {
    fn at(source: &str, offset: usize, message: impl Into<String>) -> Self {
        Self {
            position: Position::of_offset(source, offset),
            message: message.into(),
        }
    }
}

/// Deepest element nesting accepted. The ARP files nest at most 30 deep (the joint tree);
/// the limit keeps recursive walks over the tree (merge, write, drop) off the stack's end.
pub const MAX_DEPTH: usize = 512;

/// Parses an XML document into its root element.
pub fn parse(source: &str) -> Result<Element, XmlError> {
    let mut reader = quick_xml::Reader::from_str(source);
    // Keep whitespace events so that the offset before each event is the offset of its `<`.
    reader.config_mut().trim_text(false);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let at = usize::try_from(reader.error_position()).unwrap_or(offset);
            XmlError::at(source, at, e.to_string())
        })?;
        match event {
            Event::Start(start) => {
                if stack.len() >= MAX_DEPTH {
                    return Err(XmlError::at(
                        source,
                        offset,
                        format!("elements nested deeper than {MAX_DEPTH}"),
                    ));
                }
                stack.push(open_element(source, offset, &start)?);
            }
            Event::Empty(start) => {
                let el = open_element(source, offset, &start)?;
                close_element(source, offset, &mut stack, &mut root, el)?;
            }
            Event::End(_) => {
                // quick-xml checks that end names match their start tags.
                let el = stack
                    .pop()
                    .ok_or_else(|| XmlError::at(source, offset, "end tag without a start tag"))?;
                close_element(source, offset, &mut stack, &mut root, el)?;
            }
            Event::Text(text) => {
                let decoded = text
                    .xml10_content()
                    .map_err(|e| XmlError::at(source, offset, e.to_string()))?;
                push_text(source, offset, &mut stack, &decoded)?;
            }
            Event::CData(data) => {
                let decoded = data
                    .xml10_content()
                    .map_err(|e| XmlError::at(source, offset, e.to_string()))?;
                push_text(source, offset, &mut stack, &decoded)?;
            }
            // quick-xml 0.38 reports `&name;` and `&#n;` in text as separate events.
            Event::GeneralRef(reference) => {
                let resolved = match reference
                    .resolve_char_ref()
                    .map_err(|e| XmlError::at(source, offset, e.to_string()))?
                {
                    Some(ch) => ch.to_string(),
                    None => {
                        let name = reference
                            .decode()
                            .map_err(|e| XmlError::at(source, offset, e.to_string()))?;
                        quick_xml::escape::resolve_predefined_entity(&name)
                            .ok_or_else(|| {
                                XmlError::at(source, offset, format!("unknown entity &{name};"))
                            })?
                            .to_string()
                    }
                };
                push_text(source, offset, &mut stack, &resolved)?;
            }
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        return Err(XmlError::at(
            source,
            open.offset,
            format!(
                "element <{}> is not closed before the end of the file",
                open.name
            ),
        ));
    }
    root.ok_or_else(|| XmlError::at(source, source.len(), "no root element"))
}

fn open_element(source: &str, offset: usize, start: &BytesStart<'_>) -> Result<Element, XmlError> {
    let name = std::str::from_utf8(start.name().as_ref())
        .map_err(|e| XmlError::at(source, offset, e.to_string()))?
        .to_string();
    let mut el = Element {
        name,
        offset,
        ..Element::default()
    };
    for attr in start.attributes() {
        let attr = attr.map_err(|e| XmlError::at(source, offset, format!("<{}>: {e}", el.name)))?;
        let key = std::str::from_utf8(attr.key.as_ref())
            .map_err(|e| XmlError::at(source, offset, e.to_string()))?
            .to_string();
        let value = attr
            .unescape_value()
            .map_err(|e| XmlError::at(source, offset, format!("<{}> @{key}: {e}", el.name)))?
            .into_owned();
        el.attributes.push((key, value));
    }
    Ok(el)
}

fn close_element(
    source: &str,
    offset: usize,
    stack: &mut [Element],
    root: &mut Option<Element>,
    mut el: Element,
) -> Result<(), XmlError> {
    el.text = el.text.trim().to_string();
    match stack.last_mut() {
        Some(parent) => parent.children.push(el),
        None if root.is_none() => *root = Some(el),
        None => {
            return Err(XmlError::at(
                source,
                offset,
                format!("second root element <{}>", el.name),
            ));
        }
    }
    Ok(())
}

fn push_text(
    source: &str,
    offset: usize,
    stack: &mut [Element],
    text: &str,
) -> Result<(), XmlError> {
    match stack.last_mut() {
        Some(el) => {
            el.text.push_str(text);
            Ok(())
        }
        None if text.trim().is_empty() => Ok(()),
        None => Err(XmlError::at(
            source,
            offset,
            "text outside the root element",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_attributes_children_and_offsets() {
        let src =
            "<?xml version=\"1.0\"?>\n<a x=\"1\" y='2'>\n  <b/>\n  <c z=\"&lt;\">t&amp;u</c>\n</a>";
        let root = parse(src).unwrap();
        assert_eq!(root.name, "a");
        assert_eq!(
            root.attributes,
            vec![("x".into(), "1".into()), ("y".into(), "2".into())]
        );
        assert_eq!(root.children.len(), 2);
        let c = &root.children[1];
        assert_eq!(c.attr("z"), Some("<"));
        assert_eq!(c.text, "t&u");
        assert_eq!(
            Position::of_offset(src, c.offset),
            Position { line: 4, column: 3 }
        );
    }

    #[test]
    fn reports_unclosed_and_mismatched_tags_with_position() {
        let err = parse("<a>\n  <b>\n</a>").unwrap_err();
        assert_eq!(err.position.line, 3, "{err}");
        let err = parse("<a>\n  <b>").unwrap_err();
        assert!(err.message.contains("not closed"), "{err}");
        assert_eq!(err.position, Position { line: 2, column: 3 });
    }

    /// Mutated inputs (bytes replaced, inserted, removed, cut) must give a value or an error,
    /// never a panic, in every parser built on this module.
    #[test]
    fn mutated_documents_never_panic() {
        let seeds = [
            concat!(
                "<avatarStaticData><avatar name=\"arp-x\"><skeleton scale=\"0.5\">",
                "<joint name=\"ROOT\" position=\"0 0 0\" rotation=\"0 0 0 1\">",
                "<feature name=\"T-CC\" position=\"1 2 3\"/>",
                "<joint name=\"HEAD\" position=\"1 0 0\" rotation=\"0 0 0 1\"/></joint>",
                "</skeleton></avatar></avatarStaticData>"
            ),
            concat!(
                "<nonmanuals><sampa phonemes=\"a_I:\"><morph name=\"aaa\" timing=\"m t - m t\"/>",
                "</sampa><mouth_gesture sigmlName=\"D06\"><par_morph><morph name=\"jawd\" ",
                "amount=\"0.5\" timing=\"x 0.2 t - m l e\"/></par_morph></mouth_gesture></nonmanuals>"
            ),
            "<config><a x=\"1 &amp; 2\"><b/>t&#233;xt</a><![CDATA[c]]><!-- c --></config>",
        ];
        let alphabet = b"<>/=\"' &;#x0123456789.-abcdefmstlxe\n\xc3\xa9";
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for seed in seeds {
            for _ in 0..1500 {
                let mut bytes = seed.as_bytes().to_vec();
                for _ in 0..(1 + next() % 4) {
                    let at = (next() as usize) % (bytes.len() + 1);
                    let b = alphabet[(next() as usize) % alphabet.len()];
                    match next() % 4 {
                        0 if at < bytes.len() => bytes[at] = b,
                        1 => bytes.insert(at, b),
                        2 if at < bytes.len() => {
                            bytes.remove(at);
                        }
                        _ => bytes.truncate(at),
                    }
                }
                let text = String::from_utf8_lossy(&bytes);
                let _ = parse(&text);
                let _ = crate::asd::Asd::parse(&text);
                let _ = crate::nonmanuals::Nonmanuals::parse(&text);
                let _ = crate::config::Config::parse(&text, &text);
            }
        }
    }

    #[test]
    fn round_trips_through_serialization() {
        let el = Element::new("config")
            .with_attr("v", "a\"b<")
            .with_child(Element::new("x").with_attr("k", "1"))
            .with_child(Element::new("y"));
        let text = el.to_xml_document();
        let back = parse(&text).unwrap();
        assert_eq!(back.name, "config");
        assert_eq!(back.attr("v"), Some("a\"b<"));
        assert_eq!(back.children.len(), 2);
        assert_eq!(back.at_path("x").and_then(|x| x.attr("k")), Some("1"));
    }
}
