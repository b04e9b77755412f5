//! Clip export formats (in progress).
