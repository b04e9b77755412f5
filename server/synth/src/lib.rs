//! Synthesis (being built).
