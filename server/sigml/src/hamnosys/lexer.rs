//! From the two written forms of HamNoSys to one symbol sequence: the `ham*` element tags of
//! a `hamnosys_manual` (canonical, alternative and older spellings) and the code points of a
//! HamNoSys 4 Unicode string.

use super::HnsError;
use super::symbols::Sym;
use crate::tree::{Element, Pos};

/// One symbol and where it was written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Token {
    pub sym: Sym,
    /// Position of the tag element (tag input).
    pub pos: Option<Pos>,
    /// Character offset (string input).
    pub char_offset: Option<usize>,
}

/// The tag that the reference converter does not know but the corpus uses for the open pinch
/// (thumb and index nearly touching): the same shape as `hampinch12open`.
pub const PINCH_OPEN_TAG: &str = "hampinchopen";

/// Symbols of a `hamnosys_manual` element, one per child element, in writing order. Text and
/// attributes inside are ignored (as the DTD says); an unknown tag is an error.
pub fn tags(manual: &Element) -> Result<Vec<Token>, HnsError> {
    manual
        .children
        .iter()
        .enumerate()
        .map(|(i, el)| {
            let sym = if el.name == PINCH_OPEN_TAG {
                Some(Sym::Pinch12open)
            } else {
                Sym::from_tag(&el.name)
            };
            sym.map(|sym| Token {
                sym,
                pos: Some(el.pos),
                char_offset: None,
            })
            .ok_or_else(|| HnsError {
                token_index: i,
                pos: Some(el.pos),
                char_offset: None,
                message: format!("unknown HamNoSys symbol <{}>", el.name),
                expected: Vec::new(),
            })
        })
        .collect()
}

/// Symbols of a HamNoSys 4 Unicode string (Private Use Area code points and the few ASCII
/// ones of the inventory). Surrounding white space is ignored; any other character that is
/// not a HamNoSys symbol is an error.
pub fn chars(text: &str) -> Result<Vec<Token>, HnsError> {
    let lead = text.chars().take_while(|c| c.is_whitespace()).count();
    let body = text.trim();
    body.chars()
        .enumerate()
        .map(|(i, c)| {
            let offset = lead + i;
            Sym::from_char(c)
                .map(|sym| Token {
                    sym,
                    pos: None,
                    char_offset: Some(offset),
                })
                .ok_or_else(|| HnsError {
                    token_index: i,
                    pos: None,
                    char_offset: Some(offset),
                    message: format!("U+{:04X} is not a HamNoSys 4 symbol", c as u32),
                    expected: Vec::new(),
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_accept_alternative_and_older_spellings() {
        let mut manual = Element::new("hamnosys_manual");
        for t in [
            "hamceeopen",
            "hamthumbacross",
            "hamfingerhookmod",
            "hampinchopen",
        ] {
            manual.children.push(Element::new(t));
        }
        let syms: Vec<Sym> = tags(&manual).unwrap().iter().map(|t| t.sym).collect();
        assert_eq!(
            syms,
            [
                Sym::Cee12open,
                Sym::Thumbacrossmod,
                Sym::Fingerhookedmod,
                Sym::Pinch12open
            ]
        );
    }

    #[test]
    fn unknown_tag_is_an_error_naming_it() {
        let manual = Element::new("hamnosys_manual")
            .with_child(Element::new("hamflathand"))
            .with_child(Element::new("hamflathandx"));
        let e = tags(&manual).unwrap_err();
        assert_eq!(e.token_index, 1);
        assert!(e.message.contains("hamflathandx"), "{e}");
    }

    #[test]
    fn string_code_points_and_offsets() {
        let toks = chars(" \u{E001}\u{E020}\u{E03C}").unwrap();
        assert_eq!(toks.len(), 3);
        assert_eq!(toks[0].sym, Sym::Flathand);
        assert_eq!(toks[2].sym, Sym::Palmd);
        assert_eq!(toks[2].char_offset, Some(3));
        let e = chars("\u{E001}x").unwrap_err();
        assert_eq!((e.token_index, e.char_offset), (1, Some(1)));
    }
}
