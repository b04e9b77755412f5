//! signcast client SDK (in progress).
