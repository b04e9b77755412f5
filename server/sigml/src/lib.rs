//! SiGML front end (being built).

pub mod diagnostics;
pub mod document;
pub mod gestural;
pub mod hamnosys;
pub mod tree;
