//! Fuzz the SiGML front end: any bytes give a `Parsed` (signs and/or diagnostics with
//! positions), never a panic, a hang or a stack overflow; what was read writes back as
//! Gestural SiGML that reads again without errors.
//!
//! `cd server/sigml/fuzz && cargo +nightly fuzz run parse`

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let parsed = signcast_sigml::parse(data);
    for d in &parsed.diagnostics {
        assert!(d.line >= 1 && d.column >= 1 && d.offset <= data.len());
    }
    let xml = signcast_sigml::to_gestural_xml(&parsed);
    let again = signcast_sigml::parse(xml.as_bytes());
    assert!(
        !again.has_errors(),
        "written output does not read back: {:?}",
        again.diagnostics
    );
    assert_eq!(again.document.signs.len(), parsed.document.signs.len());
    // Also the HamNoSys string entry point, on the same bytes as text.
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = signcast_sigml::parse_hamnosys(text);
    }
});
