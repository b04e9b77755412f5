//! Hostile and broken input: every case gives a clear error with line and column (or reads
//! what can be read), never a panic or a stack overflow. Speed is shown by `benches/parse.rs`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use signcast_sigml::{Diagnostic, Parsed, Severity, parse};

const SIGN: &str = r#"  <hamgestural_sign gloss="good">
    <sign_nonmanual>
      <mouthing_tier><mouth_picture picture="gUd"/></mouthing_tier>
    </sign_nonmanual>
    <sign_manual both_hands="true" lr_symm="true">
      <handconfig handshape="flat" thumbpos="across"/>
      <handconfig extfidir="uo" palmor="l"/>
      <location_bodyarm location="chin" contact="touch"/>
      <rpt_motion repetition="fromstart"><directedmotion direction="o" size="small"/></rpt_motion>
    </sign_manual>
  </hamgestural_sign>
"#;

fn only_error(p: &Parsed) -> &Diagnostic {
    let errors: Vec<&Diagnostic> = p.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert_eq!(errors.len(), 1, "{:?}", p.diagnostics);
    errors[0]
}

#[test]
fn malformed_xml_names_line_and_column() {
    let src = "<sigml>\n  <hamgestural_sign gloss=\"a\">\n    <sign_manual>\n  </hamgestural_sign>\n</sigml>";
    let p = parse(src.as_bytes());
    let e = only_error(&p);
    assert_eq!((e.line, e.column), (4, 3), "{e}");
    assert!(e.message.contains("</hamgestural_sign>"), "{e}");
    assert!(p.document.signs.is_empty());

    let p = parse(b"<sigml>\n<hamgestural_sign gloss=\"a></sigml>");
    let e = only_error(&p);
    assert!(
        e.message.contains("malformed") || e.message.contains("ends inside"),
        "{e}"
    );
    assert!(e.line >= 1 && e.column >= 1, "{e}");
}

#[test]
fn unknown_tags_are_errors_at_their_position_and_other_signs_survive() {
    let src = format!("<sigml>\n{SIGN}  <flying_sign/>\n{SIGN}</sigml>");
    let p = parse(src.as_bytes());
    let e = only_error(&p);
    assert_eq!((e.line, e.column), (13, 3), "{e}");
    assert!(e.message.contains("<flying_sign>"), "{e}");
    assert_eq!(p.document.signs.len(), 2);

    // Inside a sign: the sign is lost, with the element's position, index and gloss.
    let bad = SIGN.replace("<rpt_motion", "<teleport/><rpt_motion");
    let src = format!("<sigml>\n{SIGN}{bad}</sigml>");
    let p = parse(src.as_bytes());
    let e = only_error(&p);
    assert_eq!((e.line, e.column), (21, 7), "{e}");
    assert_eq!(e.sign_index, Some(1));
    assert_eq!(e.gloss.as_deref(), Some("good"));
    assert!(e.message.contains("<teleport>"), "{e}");
    assert_eq!(p.document.signs.len(), 1);
}

#[test]
fn unknown_attribute_values_name_element_attribute_value_and_position() {
    let bad = SIGN.replace("palmor=\"l\"", "palmor=\"sideways\"");
    let p = parse(format!("<sigml>\n{bad}</sigml>").as_bytes());
    let e = only_error(&p);
    assert_eq!((e.line, e.column), (8, 7), "{e}");
    for part in ["<handconfig>", "palmor", "\"sideways\""] {
        assert!(e.message.contains(part), "{part} missing in {e}");
    }
    let bad = SIGN.replace("size=\"small\"", "size=\"small\" colour=\"red\"");
    let e = only_error(&parse(format!("<sigml>\n{bad}</sigml>").as_bytes())).clone();
    assert!(
        e.message.contains("unknown attribute colour=\"red\""),
        "{e}"
    );
}

#[test]
fn invalid_utf8_names_line_and_column() {
    let mut src = b"<sigml>\n  <hamgestural_sign gloss=\"caf".to_vec();
    src.extend_from_slice(&[0xc3, 0x28]);
    src.extend_from_slice(b"\"/>\n</sigml>");
    let p = parse(&src);
    let e = only_error(&p);
    assert!(e.message.contains("invalid UTF-8"), "{e}");
    assert_eq!((e.line, e.column), (2, 31), "{e}");
    assert_eq!(e.offset, 38);
}

#[test]
fn ten_thousand_deep_nesting_is_an_error_not_a_stack_overflow() {
    let depth = 10_000;
    let src = "<sigml>".to_string()
        + &"<seq_motion>".repeat(depth)
        + &"</seq_motion>".repeat(depth)
        + "</sigml>";
    let p = parse(src.as_bytes());
    let e = only_error(&p);
    assert!(e.message.contains("nested deeper than 128"), "{e}");
    // The 129th open element: after <sigml> and 127 <seq_motion>s.
    assert_eq!((e.line, e.column), (1, 1 + 7 + 127 * 12), "{e}");

    // Within the XML limit but deeper than any sign needs: that sign is an error, the
    // others are read; nesting within the sign limit reads fine.
    let nested = |levels: usize| {
        format!(
            "<hamgestural_sign gloss=\"deep\"><sign_manual>{}<nomotion/>{}</sign_manual></hamgestural_sign>",
            "<rpt_motion repetition=\"fromstart\">".repeat(levels),
            "</rpt_motion>".repeat(levels)
        )
    };
    let src = format!("<sigml>{}\n{}</sigml>", nested(100), nested(20));
    let p = parse(src.as_bytes());
    let e = only_error(&p);
    assert!(e.message.contains("nested deeper than"), "{e}");
    assert_eq!((e.line, e.column, e.sign_index), (1, 8, Some(0)), "{e}");
    assert_eq!(p.document.signs.len(), 1);
}

#[test]
fn ten_megabyte_document_reads_every_sign_and_places_the_error() {
    let per_sign = SIGN.len();
    let count = 10 * 1024 * 1024 / per_sign + 1;
    let mut src = String::with_capacity(count * per_sign + 200);
    src.push_str("<sigml>\n");
    for _ in 0..count {
        src.push_str(SIGN);
    }
    let broken_line = 2 + count * SIGN.lines().count();
    src.push_str("  <hamgestural_sign gloss=\"last\"><sign_manual><directedmotion/></sign_manual></hamgestural_sign>\n</sigml>\n");
    assert!(src.len() >= 10 * 1024 * 1024);
    let p = parse(src.as_bytes());
    assert_eq!(p.document.signs.len(), count);
    let e = only_error(&p);
    assert_eq!(e.line as usize, broken_line, "{e}");
    assert_eq!(e.column, 47, "{e}");
    assert_eq!(e.sign_index, Some(count));
    assert!(
        e.message.contains("missing required attribute direction"),
        "{e}"
    );
}

#[test]
fn empty_documents_are_errors_at_the_end() {
    for (src, line, column) in [
        ("", 1, 1),
        ("   \n  ", 2, 3),
        ("<?xml version=\"1.0\"?>\n", 2, 1),
    ] {
        let p = parse(src.as_bytes());
        let e = only_error(&p);
        assert!(e.message.contains("empty document"), "{src:?}: {e}");
        assert_eq!((e.line, e.column), (line, column), "{src:?}: {e}");
    }
    // A root with no signs is readable, with a warning.
    let p = parse(b"<sigml/>");
    assert!(!p.has_errors());
    assert_eq!(p.diagnostics.len(), 1);
    assert_eq!(p.diagnostics[0].severity, Severity::Warning);
}

#[test]
fn every_truncation_of_a_valid_document_is_an_error_with_a_position() {
    let src = format!("<sigml>\n{SIGN}</sigml>\n");
    let full = parse(src.as_bytes());
    assert!(full.diagnostics.is_empty(), "{:?}", full.diagnostics);
    let end = src.trim_end().len();
    for cut in 0..end {
        let p = parse(&src.as_bytes()[..cut]);
        let e = p
            .diagnostics
            .iter()
            .find(|d| d.is_error())
            .unwrap_or_else(|| panic!("cut at {cut}: no error"));
        assert!(
            e.line >= 1 && e.column >= 1 && e.offset <= cut,
            "cut at {cut}: {e}"
        );
    }
}

#[test]
fn garbage_bytes_never_panic() {
    // A deterministic pseudo-random byte soup over SiGML-ish characters.
    let alphabet = b"<>/=\" \nabcdefghijklmnopqrstuvwxyz_&;#x0123456789\xc3\xa9\xff";
    let mut state = 0x2545_f491_u32;
    for len in 0..400 {
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                alphabet[(state as usize) % alphabet.len()]
            })
            .collect();
        let p = parse(&bytes);
        for d in &p.diagnostics {
            assert!(d.line >= 1 && d.column >= 1, "{d}");
        }
    }
}
