//! BVH (Biovision hierarchy) motion: the skeleton from the clip's rest offsets and a parent
//! list, one frame per `1/fps` with ZXY Euler angles in degrees (the usual BVH order) of each
//! bone's full local rotation. The root also gets position channels (its constant offset).

use std::fmt::Write as _;

use glam::EulerRot;
use signcast_clip::{Clip, Pose};

use crate::ExportError;

/// Write `clip` as BVH. `parents[i]` is the parent of clip bone `i` (a parent must come
/// before its child). Several roots are grouped under a synthetic `signcast_root` joint,
/// since BVH has one hierarchy.
///
/// # Errors
/// [`ExportError::Rig`] when `parents` does not have one entry per clip bone or a parent does
/// not come before its child; [`ExportError::FrameRate`] for a non-positive fps.
pub fn to_bvh(clip: &Clip, parents: &[Option<usize>], fps: f32) -> Result<String, ExportError> {
    if !(fps.is_finite() && fps > 0.0) {
        return Err(ExportError::FrameRate(fps));
    }
    if parents.len() != clip.bones.len() {
        return Err(ExportError::Rig(format!(
            "{} parents for {} clip bones",
            parents.len(),
            clip.bones.len()
        )));
    }
    if clip.bones.is_empty() {
        return Err(ExportError::Rig("the clip has no bones".into()));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); clip.bones.len()];
    let mut roots = Vec::new();
    for (i, p) in parents.iter().enumerate() {
        match *p {
            Some(p) if p < i => children.get_mut(p).into_iter().for_each(|c| c.push(i)),
            Some(p) => {
                return Err(ExportError::Rig(format!(
                    "bone {i} ({}): parent {p} does not come before it",
                    clip.bones.get(i).map_or("", |b| &*b.bone)
                )));
            }
            None => roots.push(i),
        }
    }

    let mut out = String::from("HIERARCHY\n");
    // Channel order of the MOTION lines: (bone, has position channels).
    let mut channels: Vec<(Option<usize>, bool)> = Vec::new();
    if let [root] = roots.as_slice() {
        write_joint(&mut out, clip, &children, *root, 0, true, &mut channels);
    } else {
        out.push_str("ROOT signcast_root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
        channels.push((None, true));
        for &r in &roots {
            write_joint(&mut out, clip, &children, r, 1, false, &mut channels);
        }
        out.push_str("}\n");
    }

    let frames = clip.frame_count(fps);
    let _ = write!(
        out,
        "MOTION\nFrames: {frames}\nFrame Time: {:.6}\n",
        1.0 / fps
    );
    let mut pose = Pose::default();
    let mut it = clip.frames(fps);
    while it.next_into(&mut pose).is_some() {
        let mut line = String::new();
        for &(bone, position) in &channels {
            let t = bone
                .and_then(|b| clip.bones.get(b))
                .map_or(glam::Vec3::ZERO, |b| b.rest_translation);
            if position {
                let _ = write!(line, "{} {} {} ", num(t.x), num(t.y), num(t.z));
            }
            let q = bone
                .and_then(|b| pose.rotations.get(b))
                .copied()
                .unwrap_or_default()
                .normalize();
            let (z, x, y) = q.to_euler(EulerRot::ZXY);
            let _ = write!(
                line,
                "{} {} {} ",
                num(z.to_degrees()),
                num(x.to_degrees()),
                num(y.to_degrees())
            );
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    Ok(out)
}

fn write_joint(
    out: &mut String,
    clip: &Clip,
    children: &[Vec<usize>],
    bone: usize,
    depth: usize,
    root: bool,
    channels: &mut Vec<(Option<usize>, bool)>,
) {
    let pad = "\t".repeat(depth);
    let Some(track) = clip.bones.get(bone) else {
        return;
    };
    let t = track.rest_translation;
    let _ = writeln!(
        out,
        "{pad}{} {}",
        if root { "ROOT" } else { "JOINT" },
        bvh_name(&track.bone, bone)
    );
    let _ = writeln!(out, "{pad}{{");
    let _ = writeln!(out, "{pad}\tOFFSET {} {} {}", num(t.x), num(t.y), num(t.z));
    if root {
        let _ = writeln!(
            out,
            "{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
        );
    } else {
        let _ = writeln!(out, "{pad}\tCHANNELS 3 Zrotation Xrotation Yrotation");
    }
    channels.push((Some(bone), root));
    let kids = children.get(bone).map(Vec::as_slice).unwrap_or(&[]);
    if kids.is_empty() {
        let _ = writeln!(
            out,
            "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET 0 0 0\n{pad}\t}}"
        );
    }
    for &c in kids {
        write_joint(out, clip, children, c, depth + 1, false, channels);
    }
    let _ = writeln!(out, "{pad}}}");
}

/// BVH names are single tokens: whitespace and braces become `_`; an empty name gets one.
fn bvh_name(name: &str, index: usize) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_whitespace() || c == '{' || c == '}' {
                '_'
            } else {
                c
            }
        })
        .collect();
    if s.is_empty() {
        format!("bone{index}")
    } else {
        s
    }
}

/// A number without exponent notation (BVH readers expect plain decimals).
fn num(v: f32) -> String {
    let v = if v.is_finite() { v } else { 0.0 };
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s.into()
    }
}
