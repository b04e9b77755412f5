//! Offscreen renderer (being built).
