//! HamNoSys 4: HNS-SiGML (`hns_sign` with `ham*` tags and `hnm_*` tiers) and HamNoSys Unicode
//! strings, parsed with the HamNoSys 4 grammar into a typed syntax tree and converted to
//! Gestural SiGML the way JASigning's converter does (minus its documented bugs).
//!
//! ```
//! use signcast_sigml::hamnosys;
//! // flat hand, fingers up, palm down, at the chest
//! let manual = hamnosys::parse_string("\u{E001}\u{E020}\u{E03C}\u{E052}").unwrap();
//! assert_eq!(manual.name, "sign_manual");
//! assert_eq!(manual.children[0].attr("handshape"), Some("flat"));
//! assert_eq!(manual.children[3].attr("location"), Some("chest"));
//! ```

mod convert;
mod error;
pub mod lexer;
pub mod nonmanual;
pub mod parse;
pub mod symbols;
pub mod syntax;
#[cfg(test)]
mod tests;

pub use error::HnsError;
pub use symbols::Sym;

use crate::tree;
use lexer::Token;

/// Attributes of `hns_sign` that carry over to `hamgestural_sign`. The converter drops
/// `gloss_language` and `sign_language` (§8.2 item 9); we keep them, the DTD allows them.
const SIGN_ATTRS: &[&str] = &[
    "gloss",
    "gloss_language",
    "sign_language",
    "duration",
    "speed",
    "timescale",
];

/// Convert one `hns_sign` element into the `hamgestural_sign` element the converter would write.
pub fn convert_sign(hns_sign: &tree::Element) -> Result<tree::Element, HnsError> {
    let mut out = tree::Element::new("hamgestural_sign");
    out.pos = hns_sign.pos;
    for &a in SIGN_ATTRS {
        if let Some(v) = hns_sign.attr(a) {
            out.set_attr(a, v);
        }
    }
    let mut manual = None;
    let mut nonmanual = None;
    for child in &hns_sign.children {
        match child.name.as_str() {
            "hamnosys_manual" if manual.is_none() => manual = Some(child),
            "hamnosys_nonmanual" if nonmanual.is_none() => nonmanual = Some(child),
            other => {
                return Err(HnsError {
                    token_index: 0,
                    pos: Some(child.pos),
                    char_offset: None,
                    message: format!(
                        "unexpected <{other}> in hns_sign (expected hamnosys_nonmanual? hamnosys_manual)"
                    ),
                    expected: vec!["hamnosys_nonmanual".into(), "hamnosys_manual".into()],
                });
            }
        }
    }
    if let Some(nm) = nonmanual {
        let converted = nonmanual::sign_nonmanual(nm).map_err(|e| HnsError {
            token_index: e.index,
            pos: nm.children.get(e.index).map(|c| c.pos).or(Some(nm.pos)),
            char_offset: None,
            message: e.message,
            expected: Vec::new(),
        })?;
        out.children.extend(converted);
    }
    let Some(manual) = manual else {
        return Err(HnsError {
            token_index: 0,
            pos: Some(hns_sign.pos),
            char_offset: None,
            message: "hns_sign without hamnosys_manual".into(),
            expected: vec!["hamnosys_manual".into()],
        });
    };
    let tokens = lexer::tags(manual)?;
    let mut sm = convert_tokens(&tokens)?;
    sm.pos = manual.pos;
    out.children.push(sm);
    Ok(out)
}

/// Parse a HamNoSys 4 Unicode string into a `sign_manual` element.
pub fn parse_string(text: &str) -> Result<tree::Element, HnsError> {
    let tokens = lexer::chars(text)?;
    convert_tokens(&tokens)
}

/// Parse a symbol sequence into its typed syntax tree.
pub fn parse_tokens(tokens: &[Token]) -> Result<syntax::Signs, HnsError> {
    let syms: Vec<Sym> = tokens.iter().map(|t| t.sym).collect();
    parse::parse(&syms).map_err(|e| {
        let at = tokens.get(e.index);
        if e.too_deep {
            return HnsError {
                token_index: e.index,
                pos: at.and_then(|t| t.pos),
                char_offset: at.and_then(|t| t.char_offset),
                message: format!(
                    "motions nested too deeply (more than {} levels of brackets)",
                    parse::MAX_NESTING / 3
                ),
                expected: Vec::new(),
            };
        }
        let found = at.map_or_else(
            || "the end of the sign".to_string(),
            |t| t.sym.tag().to_string(),
        );
        let expected = if e.expected.is_empty() {
            "a HamNoSys symbol".to_string()
        } else {
            join_alternatives(&e.expected)
        };
        HnsError {
            token_index: e.index,
            pos: at
                .and_then(|t| t.pos)
                .or_else(|| tokens.last().and_then(|t| t.pos)),
            char_offset: at.and_then(|t| t.char_offset),
            message: format!("expected {expected}, found {found}"),
            expected: e.expected,
        }
    })
}

fn convert_tokens(tokens: &[Token]) -> Result<tree::Element, HnsError> {
    let signs = parse_tokens(tokens)?;
    Ok(convert::sign_manual(&signs))
}

/// "a, b or c"; long lists are cut (the full list stays in [`HnsError::expected`]).
fn join_alternatives(v: &[String]) -> String {
    const SHOWN: usize = 6;
    match v {
        [] => String::new(),
        [one] => one.clone(),
        _ if v.len() > SHOWN => format!("{} or another symbol", v[..SHOWN].join(", ")),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}
