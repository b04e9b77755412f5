//! Diagnostics: what went wrong (or was ignored) in a document, where, and in which sign.

use std::fmt;

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Something was ignored or accepted with a caveat; the output is complete otherwise.
    Warning,
    /// A sign (or the whole document) could not be read; it is missing from the output.
    Error,
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Severity::Warning => "warning",
            Severity::Error => "error",
        })
    }
}

/// One problem found while reading a document.
///
/// Displays as `LINE:COL: sign N "gloss": message` (the sign part only when the problem is
/// in a sign; `N` counts from 1 there, while [`Diagnostic::sign_index`] counts from 0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in characters.
    pub column: u32,
    /// Byte offset from the start of the input.
    pub offset: usize,
    /// 0-based index of the sign among the document's signing units.
    pub sign_index: Option<usize>,
    /// The sign's gloss, when it has one.
    pub gloss: Option<String>,
    pub message: String,
    pub severity: Severity,
}

impl Diagnostic {
    /// An error at `pos`.
    pub fn error(pos: crate::tree::Pos, message: impl Into<String>) -> Self {
        Self {
            line: pos.line,
            column: pos.column,
            offset: pos.offset,
            sign_index: None,
            gloss: None,
            message: message.into(),
            severity: Severity::Error,
        }
    }

    /// A warning at `pos`.
    pub fn warning(pos: crate::tree::Pos, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Warning,
            ..Self::error(pos, message)
        }
    }

    /// The same diagnostic, attributed to sign `index` with `gloss`.
    pub fn in_sign(mut self, index: usize, gloss: Option<&str>) -> Self {
        self.sign_index = Some(index);
        self.gloss = gloss.map(str::to_string);
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: ", self.line, self.column)?;
        if let Some(i) = self.sign_index {
            write!(f, "sign {}", i + 1)?;
            if let Some(g) = &self.gloss {
                write!(f, " {g:?}")?;
            }
            f.write_str(": ")?;
        }
        if self.severity == Severity::Warning {
            f.write_str("warning: ")?;
        }
        f.write_str(&self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::Pos;

    #[test]
    fn display_names_position_sign_and_gloss() {
        let pos = Pos {
            line: 3,
            column: 5,
            offset: 40,
        };
        let d = Diagnostic::error(pos, "bad").in_sign(1, Some("hello"));
        assert_eq!(d.to_string(), "3:5: sign 2 \"hello\": bad");
        let w = Diagnostic::warning(pos, "ignored");
        assert_eq!(w.to_string(), "3:5: warning: ignored");
        assert!(!w.is_error());
    }
}
