//! The avatardef binary (being built).
