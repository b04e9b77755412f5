//! HamNoSys 4: HNS-SiGML (`hns_sign` with `ham*` tags and `hnm_*` tiers) and HamNoSys Unicode
//! strings, parsed with the HamNoSys 4 grammar into a typed syntax tree and converted to
//! Gestural SiGML the way JASigning's converter does (minus its documented bugs).

mod error;

pub use error::HnsError;

use crate::tree;

/// Convert one `hns_sign` element into the `hamgestural_sign` element the converter would write.
pub fn convert_sign(hns_sign: &tree::Element) -> Result<tree::Element, HnsError> {
    let _ = hns_sign;
    Err(HnsError {
        token_index: 0,
        pos: Some(hns_sign.pos),
        char_offset: None,
        message: "HamNoSys conversion not implemented yet".into(),
        expected: Vec::new(),
    })
}

/// Parse a HamNoSys 4 Unicode string into a `sign_manual` element.
pub fn parse_string(text: &str) -> Result<tree::Element, HnsError> {
    let _ = text;
    Err(HnsError {
        token_index: 0,
        pos: None,
        char_offset: Some(0),
        message: "HamNoSys conversion not implemented yet".into(),
        expected: Vec::new(),
    })
}
