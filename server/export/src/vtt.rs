//! WebVTT captions of a clip's sign timeline: one cue per sign, its gloss as the text.

use std::fmt::Write as _;

use signcast_clip::Clip;

/// Write the sign spans of `clip` as a WebVTT file. Cue times are clamped to the clip and made
/// at least 1 ms long (WebVTT needs end > start); `-->`, `<` and `&` in glosses are escaped.
pub fn to_vtt(clip: &Clip) -> String {
    let mut out = String::from("WEBVTT\n");
    for (i, s) in clip.signs.iter().enumerate() {
        let start = finite(s.start).max(0.0);
        let end = finite(s.end).max(start + 0.001);
        let text = escape(&s.gloss);
        let text = if text.trim().is_empty() {
            format!("sign {}", i + 1)
        } else {
            text
        };
        let _ = write!(
            out,
            "\n{}\n{} --> {}\n{}\n",
            i + 1,
            timestamp(start),
            timestamp(end),
            text
        );
    }
    out
}

fn finite(v: f32) -> f64 {
    if v.is_finite() { f64::from(v) } else { 0.0 }
}

/// `hh:mm:ss.ttt`.
fn timestamp(seconds: f64) -> String {
    let ms = (seconds * 1000.0).round() as u64;
    format!(
        "{:02}:{:02}:{:02}.{:03}",
        ms / 3_600_000,
        ms / 60_000 % 60,
        ms / 1000 % 60,
        ms % 1000
    )
}

fn escape(text: &str) -> String {
    // A cue's text ends at a blank line, so newlines inside a gloss become spaces.
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace(['\n', '\r'], " ")
}
