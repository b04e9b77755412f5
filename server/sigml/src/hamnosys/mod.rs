//! HamNoSys (being built).
