//! CAS JSON, the frame format of JASigning's Animgen (`-interface CAS2.1 -filetype JSON`).
//!
//! A list of signs, each with its frames; every frame lists all bones (`trans` in metres,
//! `rot` the full local quaternion x, y, z, w); the first frame of the clip lists every morph,
//! later frames only the non-zero ones. Numbers are rounded to 5 decimals, times are integer
//! milliseconds. Morph names are cut to 4 characters, as Animgen's 4cc ids are.

use std::io::{self, Write};

use serde::{Deserialize, Serialize};

use crate::{Clip, Pose};

/// One sign of a CAS document, as read back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct CasSign {
    pub sign_index: usize,
    pub gloss: String,
    pub base_frame_index: usize,
    pub frames: Vec<CasFrame>,
}

/// One frame of a CAS document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CasFrame {
    pub time: f64,
    pub duration: f64,
    pub morphs: Vec<CasMorph>,
    pub bones: Vec<CasBone>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CasMorph {
    pub id4cc: String,
    pub amount: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CasBone {
    pub id4cc: String,
    pub trans: [f64; 3],
    pub rot: [f64; 4],
}

/// Parse a CAS JSON document.
pub fn from_json(text: &str) -> Result<Vec<CasSign>, serde_json::Error> {
    serde_json::from_str(text)
}

/// Write `clip` sampled at `fps` as CAS JSON.
pub fn write<W: Write>(clip: &Clip, fps: f32, out: &mut W) -> io::Result<()> {
    let mut buf: Vec<u8> = Vec::with_capacity(64 * 1024);
    format(clip, fps, &mut buf, |buf| {
        out.write_all(buf)?;
        buf.clear();
        Ok(())
    })?;
    out.write_all(&buf)
}

/// [`write`] appending to `out` directly (no staging buffer to copy the text through: a CAS
/// document is about 6 KB per frame).
pub fn write_vec(clip: &Clip, fps: f32, out: &mut Vec<u8>) {
    // Appending to a Vec cannot fail.
    let _ = format(clip, fps, out, |_| Ok(()));
}

/// Formats the document into `buf`, calling `flush` on it whenever it holds more than 60 KB.
fn format(
    clip: &Clip,
    fps: f32,
    buf: &mut Vec<u8>,
    mut flush: impl FnMut(&mut Vec<u8>) -> io::Result<()>,
) -> io::Result<()> {
    let fps = if fps.is_finite() && fps > 0.0 {
        fps
    } else {
        25.0
    };
    let count = clip.frame_count(fps);
    let mut frames = clip.frames(fps);
    let mut pose = Pose::default();
    let names: Vec<&str> = clip.morphs.iter().map(|m| cut4(&m.morph)).collect();
    // Each bone's element as last written (`{"id4cc":"…","trans":[…],"rot":[…]}`), the length
    // of its part before the rotation, and the rotation it was written for: most bones do not
    // move in a frame, so their text is reused instead of formatted again; a moving bone's is
    // rewritten in place after its head, allocating nothing.
    let mut written: Vec<BoneText> = clip
        .bones
        .iter()
        .map(|b| {
            let mut h = b"{\"id4cc\":\"".to_vec();
            push_json_escaped(&mut h, cut4(&b.bone));
            h.extend_from_slice(b"\",\"trans\":[");
            let t = b.rest_translation;
            for (i, v) in [t.x, t.y, t.z].into_iter().enumerate() {
                if i > 0 {
                    h.push(b',');
                }
                push_fixed5(&mut h, v);
            }
            h.extend_from_slice(b"],\"rot\":[");
            BoneText {
                rot_bits: None,
                head_len: h.len(),
                text: h,
                element: Element::default(),
            }
        })
        .collect();

    // Frame i belongs to the last sign that has started by its time; signs without frames
    // still appear, so sign indices stay those of the document.
    let starts: Vec<usize> = clip
        .signs
        .iter()
        .map(|s| ((s.start * fps - 1e-3).ceil().max(0.0) as usize).min(count))
        .collect();
    let sign_count = clip.signs.len().max(1);
    buf.push(b'[');
    let mut frame_index = 0usize;
    for sign in 0..sign_count {
        let first = if sign == 0 {
            0
        } else {
            starts[sign].max(frame_index)
        };
        let end = if sign + 1 < sign_count {
            starts[sign + 1].max(first)
        } else {
            count
        };
        let gloss = clip.signs.get(sign).map_or("unknown", |s| s.gloss.as_str());
        if sign > 0 {
            buf.push(b',');
        }
        buf.extend_from_slice(b"{\"signIndex\":");
        push_u64(buf, sign as u64);
        buf.extend_from_slice(b",\"gloss\":");
        serde_json::to_writer(&mut *buf, gloss).map_err(io::Error::other)?;
        buf.extend_from_slice(b",\"baseFrameIndex\":");
        push_u64(buf, first as u64);
        buf.extend_from_slice(b",\"frames\":[\n");
        while frame_index < end {
            let Some((index, _)) = frames.next_into(&mut pose) else {
                break;
            };
            if index > first {
                buf.extend_from_slice(b",\n");
            }
            let time_ms = (index as f64 * 1000.0 / fps as f64).round() as i64;
            let next_ms = ((index + 1) as f64 * 1000.0 / fps as f64).round() as i64;
            buf.extend_from_slice(b"{\"time\":");
            push_u64(buf, time_ms.unsigned_abs());
            buf.extend_from_slice(b",\"duration\":");
            push_u64(buf, (next_ms - time_ms).unsigned_abs());
            buf.extend_from_slice(b",\"morphs\":[");
            let mut firstm = true;
            for (name, &w) in names.iter().zip(&pose.morph_weights) {
                if index == 0 || round5(w) != 0 {
                    if !firstm {
                        buf.push(b',');
                    }
                    firstm = false;
                    buf.extend_from_slice(b"{\"id4cc\":\"");
                    push_json_escaped(buf, name);
                    buf.extend_from_slice(b"\",\"amount\":");
                    push_fixed5(buf, w);
                    buf.push(b'}');
                }
            }
            buf.extend_from_slice(b"],\"bones\":[");
            for (i, (q, w)) in pose.rotations.iter().zip(&mut written).enumerate() {
                if i > 0 {
                    buf.push(b',');
                }
                let bits = [q.x, q.y, q.z, q.w].map(f32::to_bits);
                if w.rot_bits != Some(bits) {
                    w.text.truncate(w.head_len);
                    for (k, v) in [q.x, q.y, q.z, q.w].into_iter().enumerate() {
                        if k > 0 {
                            w.text.push(b',');
                        }
                        push_fixed5(&mut w.text, v);
                    }
                    w.text.extend_from_slice(b"]}");
                    w.rot_bits = Some(bits);
                    w.element = Element::new(&w.text);
                }
                w.element.push_to(buf, &w.text);
            }
            buf.extend_from_slice(b"]}");
            frame_index += 1;
            if buf.len() > 60 * 1024 {
                flush(buf)?;
            }
        }
        buf.extend_from_slice(b"]}");
    }
    buf.extend_from_slice(b"]\n");
    Ok(())
}

/// Write `clip` as CAS JSON into a string.
pub fn to_json(clip: &Clip, fps: f32) -> String {
    let mut out = Vec::new();
    write_vec(clip, fps, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

fn cut4(name: &str) -> &str {
    match name.char_indices().nth(4) {
        Some((i, _)) => &name[..i],
        None => name,
    }
}

fn round5(v: f32) -> i64 {
    if !v.is_finite() {
        return 0;
    }
    let x = v as f64 * 1e5;
    // An f32 times 1e5 has at most 41 significant bits, so below 2^52 adding one half is
    // exact and truncating |x| + 0.5 rounds half away from zero: `f64::round` without its
    // libm call (baseline x86-64 has no rounding instruction), in the hot loop of CAS output.
    let a = x.abs();
    if a < 4_503_599_627_370_496.0 {
        let r = (a + 0.5) as i64;
        if x < 0.0 { -r } else { r }
    } else {
        x.round() as i64
    }
}

/// `v` rounded to 5 decimals, shortest form ("0.70733", "1.0", "-0.5"), without going through
/// float formatting: the hot loop of CAS output. Made in a stack buffer, appended once; the
/// decimals by constant divisions (multiplications), not a loop over a varying divisor.
fn push_fixed5(out: &mut Vec<u8>, v: f32) {
    let n = round5(v);
    let a = n.unsigned_abs();
    // Sign, up to 20 integer digits, the point, 5 decimals.
    let mut b = [0u8; 27];
    let mut len = 0;
    if n < 0 {
        b[0] = b'-';
        len = 1;
    }
    let int = a / 100_000;
    if int < 10 {
        b[len] = b'0' + int as u8;
        len += 1;
    } else {
        let digits = int.ilog10() as usize + 1;
        let mut v = int;
        for k in (0..digits).rev() {
            b[len + k] = b'0' + (v % 10) as u8;
            v /= 10;
        }
        len += digits;
    }
    b[len] = b'.';
    len += 1;
    // Below 100 000: fits u32, whose constant divisions are cheapest.
    let f = (a % 100_000) as u32;
    let digits = [
        f / 10_000,
        f / 1_000 % 10,
        f / 100 % 10,
        f / 10 % 10,
        f % 10,
    ];
    // Five decimals, trailing zeros dropped (one zero kept: "1.0").
    let keep = digits.iter().rposition(|&d| d != 0).map_or(1, |k| k + 1);
    for (slot, d) in b[len..len + keep].iter_mut().zip(digits) {
        *slot = b'0' + d as u8;
    }
    len += keep;
    push_head(out, &b, len);
}

/// Appends the first `len` bytes of `bytes`: the whole fixed-size buffer, then cut, which is a
/// copy of known size (a few vector moves), not a `memmove` call (the hot loop of CAS output
/// appends a number or a bone's element at a time).
fn push_head<const N: usize>(out: &mut Vec<u8>, bytes: &[u8; N], len: usize) {
    let at = out.len();
    out.extend_from_slice(bytes);
    out.truncate(at + len);
}

/// A bone's element as last written: its text, the length of the part before the rotation,
/// and the rotation it was written for (bits).
struct BoneText {
    rot_bits: Option<[u32; 4]>,
    head_len: usize,
    text: Vec<u8>,
    element: Element,
}

/// A bone's element text (about 100 bytes) in a fixed-size buffer, appended every frame by
/// [`push_head`] (a `memmove` call per bone per frame was a fifth of CAS writing); a longer
/// text is appended from its Vec.
#[derive(Clone, Copy)]
struct Element {
    bytes: [u8; Element::SIZE],
    /// `None`: the text does not fit.
    len: Option<usize>,
}

impl Default for Element {
    fn default() -> Self {
        Self {
            bytes: [0; Element::SIZE],
            len: None,
        }
    }
}

impl Element {
    const SIZE: usize = 128;

    fn new(text: &[u8]) -> Self {
        let mut e = Self::default();
        if let Some(head) = e.bytes.get_mut(..text.len()) {
            head.copy_from_slice(text);
            e.len = Some(text.len());
        }
        e
    }

    /// Appends the element (`text`, the same bytes, when they did not fit).
    fn push_to(&self, out: &mut Vec<u8>, text: &[u8]) {
        match self.len {
            Some(len) => push_head(out, &self.bytes, len),
            None => out.extend_from_slice(text),
        }
    }
}

/// An unsigned integer's decimal digits.
fn push_u64(out: &mut Vec<u8>, v: u64) {
    if v < 10 {
        out.push(b'0' + v as u8);
        return;
    }
    let mut buf = [0u8; 20];
    let mut start = buf.len();
    let mut v = v;
    while v > 0 {
        start -= 1;
        buf[start] = b'0' + (v % 10) as u8;
        v /= 10;
    }
    out.extend_from_slice(&buf[start..]);
}

fn push_json_escaped(out: &mut Vec<u8>, name: &str) {
    for c in name.chars() {
        match c {
            '"' => out.extend_from_slice(b"\\\""),
            '\\' => out.extend_from_slice(b"\\\\"),
            c if (c as u32) < 0x20 => {
                out.extend_from_slice(format!("\\u{:04x}", c as u32).as_bytes())
            }
            c => {
                let mut b = [0u8; 4];
                out.extend_from_slice(c.encode_utf8(&mut b).as_bytes());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;
    use crate::{BoneTrack, Curve, MorphTrack, SignSpan};

    #[test]
    fn fixed5_formats_like_animgen() {
        let cases = [
            (0.0, "0.0"),
            (1.0, "1.0"),
            (0.707_33, "0.70733"),
            (-0.5, "-0.5"),
            (0.000_004, "0.0"),
            (0.000_01, "0.00001"),
            (-0.151_13, "-0.15113"),
            (12.25, "12.25"),
            (0.1, "0.1"),
            (-0.001, "-0.001"),
            (1234.5, "1234.5"),
        ];
        for (v, want) in cases {
            let mut s = Vec::new();
            push_fixed5(&mut s, v);
            assert_eq!(String::from_utf8(s).unwrap(), want, "{v}");
        }
    }

    /// Over a spread of values (both signs, tiny to huge, halves exactly between two
    /// outputs): `round5` is `f64::round` of v × 1e5, and the text is that integer / 1e5 in
    /// its shortest form — the digits read back exactly, no trailing zero but the one of "x.0".
    #[test]
    fn fixed5_is_the_rounded_value_in_shortest_form() {
        let mut bits: u32 = 0x1234_5678;
        let mut values: Vec<f32> = vec![0.5e-5, -0.5e-5, 1.5e-5, 2.5e-5, 0.000_125, 99_999.99];
        for _ in 0..20_000 {
            bits = bits.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let v = f32::from_bits(bits);
            if v.is_finite() && v.abs() < 1e13 {
                values.push(v);
                values.push(v / 1e8);
            }
        }
        for v in values {
            let n = round5(v);
            assert_eq!(n, (v as f64 * 1e5).round() as i64, "{v}");
            let mut s = Vec::new();
            push_fixed5(&mut s, v);
            let text = String::from_utf8(s).unwrap();
            let (int, dec) = text.trim_start_matches('-').split_once('.').unwrap();
            assert!(
                (1..=5).contains(&dec.len()) && (dec == "0" || !dec.ends_with('0')),
                "{v}: {text}"
            );
            let back: i64 = format!("{int}{dec:0<5}").parse().unwrap();
            assert_eq!(back, n.abs(), "{v}: {text}");
            assert_eq!(text.starts_with('-'), n < 0, "{v}: {text}");
        }
    }

    /// A writer that takes at most `chunk` bytes per call, to see every flush arrive.
    struct Trickle {
        out: Vec<u8>,
        chunk: usize,
        calls: usize,
    }

    impl Write for Trickle {
        fn write(&mut self, b: &[u8]) -> io::Result<usize> {
            let n = b.len().min(self.chunk);
            self.out.extend_from_slice(&b[..n]);
            self.calls += 1;
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    /// A clip long enough to flush the staging buffer many times gives the same bytes through
    /// any writer as appended straight to a Vec.
    #[test]
    fn write_through_a_writer_equals_write_vec() {
        let moving = |i: usize| BoneTrack {
            bone: format!("B{i:03}").into(),
            rest_translation: Vec3::new(0.01 * i as f32, 0.1, -0.2),
            rotation: Curve::new(
                vec![0.0, 20.0],
                vec![Quat::IDENTITY, Quat::from_rotation_y(1.0 + i as f32)],
            )
            .unwrap(),
        };
        let clip = Clip {
            bones: (0..40).map(moving).collect(),
            morphs: Vec::new(),
            signs: vec![SignSpan {
                gloss: "long".into(),
                start: 0.0,
                end: 20.0,
            }],
            duration: 20.0,
        };
        let mut direct = Vec::new();
        write_vec(&clip, 25.0, &mut direct);
        assert!(direct.len() > 10 * 64 * 1024, "{} bytes", direct.len());
        let mut w = Trickle {
            out: Vec::new(),
            chunk: 4096,
            calls: 0,
        };
        write(&clip, 25.0, &mut w).unwrap();
        assert!(w.calls > 100);
        assert!(w.out == direct, "the two paths differ");
        assert_eq!(
            from_json(std::str::from_utf8(&direct).unwrap()).unwrap()[0]
                .frames
                .len(),
            500
        );
    }

    #[test]
    fn written_cas_reads_back_with_signs_frames_and_morph_rule() {
        let clip = Clip {
            bones: vec![
                BoneTrack {
                    bone: "ROOT".into(),
                    rest_translation: Vec3::ZERO,
                    rotation: Curve::constant(Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)),
                },
                BoneTrack {
                    bone: "SPI2".into(),
                    rest_translation: Vec3::new(0.15113, 0.0, 0.0),
                    rotation: Curve::new(
                        vec![0.0, 1.0],
                        vec![Quat::IDENTITY, Quat::from_rotation_x(0.5)],
                    )
                    .unwrap(),
                },
            ],
            morphs: vec![
                MorphTrack {
                    morph: "aaa".into(),
                    weight: Curve::constant(0.0),
                },
                MorphTrack {
                    morph: "jawdrop".into(),
                    weight: Curve::new(vec![0.5, 0.6], vec![0.0, 0.8]).unwrap(),
                },
            ],
            signs: vec![
                SignSpan {
                    gloss: "zero \"0\"".into(),
                    start: 0.0,
                    end: 0.6,
                },
                SignSpan {
                    gloss: "one".into(),
                    start: 0.6,
                    end: 1.2,
                },
            ],
            duration: 1.2,
        };
        let signs = from_json(&to_json(&clip, 25.0)).unwrap();
        assert_eq!(signs.len(), 2);
        assert_eq!(signs[0].gloss, "zero \"0\"");
        assert_eq!(signs[0].frames.len(), 15);
        assert_eq!(signs[1].base_frame_index, 15);
        assert_eq!(signs[1].frames.len(), 15);
        assert_eq!(signs[1].frames[0].time, 600.0);
        assert!(
            signs
                .iter()
                .flat_map(|s| &s.frames)
                .all(|f| f.duration == 40.0)
        );
        let first = &signs[0].frames[0];
        assert_eq!(first.morphs.len(), 2, "first frame lists every morph");
        assert_eq!(
            first.morphs[1].id4cc, "jawd",
            "names are cut to 4 characters"
        );
        // 90° about Z, rounded to 5 decimals as Animgen writes it.
        let half = (std::f64::consts::FRAC_1_SQRT_2 * 1e5).round() / 1e5;
        assert_eq!(first.bones[0].rot, [0.0, 0.0, half, half]);
        assert_eq!(first.bones[1].trans, [0.15113, 0.0, 0.0]);
        assert!(
            signs[0].frames[1].morphs.is_empty(),
            "zero morphs are left out later"
        );
        let late = &signs[1].frames[5];
        assert_eq!(late.morphs.len(), 1);
        assert_eq!(late.morphs[0].amount, 0.8);
    }
}
