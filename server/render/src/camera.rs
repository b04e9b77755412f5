//! Where the camera stands: framing presets derived from the avatar's bind-pose skeleton, or
//! an explicit eye, target and field of view.

use std::str::FromStr;

use glam::{Mat4, Vec2, Vec3};

use crate::RenderError;
use crate::model::RenderModel;

/// Framings every avatar gets from its own skeleton.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraPreset {
    /// Head to waist with room for the hands on both sides and above the head: the signing
    /// space. The default.
    #[default]
    UpperBody,
    /// The head, for non-manual features.
    Face,
    /// The whole avatar.
    FullBody,
}

impl FromStr for CameraPreset {
    type Err = RenderError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().replace('_', "-").as_str() {
            "upper-body" | "upperbody" | "upper" => Ok(Self::UpperBody),
            "face" | "head" => Ok(Self::Face),
            "full-body" | "fullbody" | "full" => Ok(Self::FullBody),
            other => Err(RenderError::Settings(format!(
                "unknown camera preset {other:?} (upper-body, face, full-body)"
            ))),
        }
    }
}

/// The camera of a render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Camera {
    Preset(CameraPreset),
    /// Eye and target in world metres (+Y up); vertical field of view in degrees.
    Explicit {
        eye: Vec3,
        target: Vec3,
        fov_y_degrees: f32,
    },
}

impl Default for Camera {
    fn default() -> Self {
        Camera::Preset(CameraPreset::UpperBody)
    }
}

/// A resolved camera: view and projection for one aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraView {
    pub eye: Vec3,
    pub target: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    pub aspect: f32,
    pub near: f32,
    pub far: f32,
}

impl CameraView {
    /// Projection × view, depth 0..1 (wgpu clip space).
    pub fn view_proj(&self) -> Mat4 {
        let up = if (self.target - self.eye).normalize_or_zero().y.abs() > 0.999 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let view = glam::camera::rh::view::look_at_mat4(self.eye, self.target, up);
        let proj = glam::camera::rh::proj::directx::perspective(
            self.fov_y,
            self.aspect,
            self.near,
            self.far,
        );
        proj * view
    }

    /// Pixel position (x right, y down, origin top-left) of a world point in an image of
    /// `width`×`height`, or `None` when the point is behind the camera.
    pub fn project(&self, point: Vec3, width: u32, height: u32) -> Option<Vec2> {
        let clip = self.view_proj() * point.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x * 0.5 + 0.5) * width as f32,
            (0.5 - ndc.y * 0.5) * height as f32,
        ))
    }
}

/// Landmarks of the bind pose the presets frame.
struct Landmarks {
    lo: Vec3,
    hi: Vec3,
    hips: Option<Vec3>,
    neck: Option<Vec3>,
    head: Option<Vec3>,
    shoulders: Option<(Vec3, Vec3)>,
    wrists: Option<(Vec3, Vec3)>,
}

const HEAD: &[&str] = &["HEAD", "head", "Head"];
const NECK: &[&str] = &["NEC1", "neck01", "neck", "Neck"];
const HIPS: &[&str] = &["ROOT", "root", "hips", "Hips", "pelvis"];
const L_SHOULDER: &[&str] = &["LUPA", "upperarm01.L", "LeftArm", "upperarm.L"];
const R_SHOULDER: &[&str] = &["RUPA", "upperarm01.R", "RightArm", "upperarm.R"];
const L_WRIST: &[&str] = &["LWRI", "wrist.L", "LeftHand", "hand.L"];
const R_WRIST: &[&str] = &["RWRI", "wrist.R", "RightHand", "hand.R"];

impl Landmarks {
    fn of(model: &RenderModel) -> Self {
        let world = model.rest_world_matrices();
        let find = |names: &[&str]| {
            names
                .iter()
                .find_map(|n| model.node_index(n))
                .and_then(|i| world.get(i))
                .map(|m| m.w_axis.truncate())
        };
        let pair = |a, b| find(a).zip(find(b));
        let (lo, hi) = model.bind_bounds();
        Landmarks {
            lo,
            hi,
            hips: find(HIPS),
            neck: find(NECK),
            head: find(HEAD),
            shoulders: pair(L_SHOULDER, R_SHOULDER),
            wrists: pair(L_WRIST, R_WRIST),
        }
    }
}

/// A box to frame: centre, half extents in x and y (in the target plane) and how far the
/// avatar reaches towards the camera in front of that plane.
struct Frame {
    centre: Vec3,
    half: Vec2,
    front: f32,
}

const PRESET_FOV_DEGREES: f32 = 30.0;

fn preset_frame(preset: CameraPreset, lm: &Landmarks) -> Frame {
    let top = lm.hi.y;
    let height = (lm.hi.y - lm.lo.y).max(1e-3);
    let mid_x = (lm.lo.x + lm.hi.x) * 0.5;
    let front = lm.hi.z;
    match preset {
        CameraPreset::FullBody => {
            let c = (lm.lo + lm.hi) * 0.5;
            Frame {
                centre: c,
                half: Vec2::new((lm.hi.x - lm.lo.x) * 0.55, height * 0.55),
                front: front - c.z,
            }
        }
        CameraPreset::UpperBody => {
            let hips = lm.hips.map_or(lm.lo.y + height * 0.5, |h| h.y);
            let torso = (top - hips).max(height * 0.2);
            // Bottom: the hips, or the rest wrists if they hang lower, so the resting hands
            // stay in view; top: a little above the head for hands raised to the forehead.
            let rest_hands = lm.wrists.map_or(hips, |(l, r)| l.y.min(r.y));
            let bottom = hips.min(rest_hands) - torso * 0.08;
            let upper = top + torso * 0.12;
            let chest_z = lm.neck.map_or((lm.lo.z + lm.hi.z) * 0.5, |n| n.z);
            // Room for the hands: shoulders plus an arm's length on each side (hands come
            // nearer the camera than the chest, which the perspective widens).
            let half_x = match (lm.shoulders, lm.wrists) {
                (Some((ls, rs)), Some((lw, rw))) => {
                    let span = (ls.x - rs.x).abs() * 0.5;
                    let arm = ((ls - lw).length() + (rs - rw).length()) * 0.5;
                    span + arm
                }
                _ => (lm.hi.x - lm.lo.x) * 0.5,
            };
            Frame {
                centre: Vec3::new(mid_x, (bottom + upper) * 0.5, chest_z),
                half: Vec2::new(half_x, (upper - bottom) * 0.5),
                front: (front - chest_z).min(torso * 0.6),
            }
        }
        CameraPreset::Face => {
            let neck = lm.neck.or(lm.head).map_or(top - height * 0.12, |n| n.y);
            let head_z = lm.head.map_or((lm.lo.z + lm.hi.z) * 0.5, |h| h.z);
            let head_x = lm.head.map_or(mid_x, |h| h.x);
            let size = (top - neck).max(height * 0.05);
            let bottom = neck - size * 0.25;
            let upper = top + size * 0.1;
            Frame {
                centre: Vec3::new(head_x, (bottom + upper) * 0.5, head_z),
                half: Vec2::new(size * 0.5, (upper - bottom) * 0.5),
                front: size * 0.6,
            }
        }
    }
}

impl RenderModel {
    /// Resolve a camera for an image of aspect ratio `aspect` (width / height).
    pub fn camera_view(&self, camera: &Camera, aspect: f32) -> CameraView {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        match *camera {
            Camera::Explicit {
                eye,
                target,
                fov_y_degrees,
            } => {
                let dist = (eye - target).length().max(1e-3);
                CameraView {
                    eye,
                    target,
                    fov_y: fov_y_degrees.clamp(1.0, 170.0).to_radians(),
                    aspect,
                    near: (dist * 0.01).max(0.01),
                    far: dist * 10.0 + 10.0,
                }
            }
            Camera::Preset(preset) => {
                let frame = preset_frame(preset, &Landmarks::of(self));
                let fov_y = PRESET_FOV_DEGREES.to_radians();
                let t = (fov_y * 0.5).tan();
                // Distance at which the box fits both ways, plus the depth in front of it.
                let dist = (frame.half.y / t).max(frame.half.x / (t * aspect)) + frame.front;
                CameraView {
                    eye: frame.centre + Vec3::Z * dist,
                    target: frame.centre,
                    fov_y,
                    aspect,
                    near: (dist * 0.05).max(0.01),
                    far: dist * 4.0 + 5.0,
                }
            }
        }
    }
}
