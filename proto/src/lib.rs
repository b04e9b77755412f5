//! The wire contract (being built).
