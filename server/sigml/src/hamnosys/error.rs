//! Why a HamNoSys sign could not be read, and where.

use crate::tree;

/// A HamNoSys sign that is not valid HamNoSys 4 (or uses a symbol outside the grammar).
///
/// `token_index` counts the symbols of the sign from 0 (the `ham*` elements of
/// `hamnosys_manual`, or the characters of a string; for a bad non-manual element, the index of
/// that `hnm_*` element); `pos` is the source position of the offending element,
/// `char_offset` the character offset in a string. `expected` lists what the grammar would
/// have accepted at that token.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", render(self))]
pub struct HnsError {
    pub token_index: usize,
    pub pos: Option<tree::Pos>,
    pub char_offset: Option<usize>,
    pub message: String,
    pub expected: Vec<String>,
}

fn render(e: &HnsError) -> String {
    let mut out = format!("token {}", e.token_index);
    if let Some(c) = e.char_offset {
        out.push_str(&format!(" (character {c})"));
    }
    out.push_str(": ");
    out.push_str(&e.message);
    out
}
