//! Automatic feature sites (avatar-files.md §1.5) on the rest-pose surface.
//!
//! * Torso grid, arms, hand and fingers: rays cast from the bone axis (points at each joint
//!   and midway between joints, on the owner's two cross axes) to the first surface they
//!   leave through. A ray that runs far past its three siblings (it went through a webbing
//!   or into the torso) is replaced by the surface point nearest to where the siblings say
//!   the surface is.
//! * Head: face landmarks decide what rays alone cannot. The eye bones give the eye level,
//!   separation (the face's unit) and depth; a profile of the face's midline (rays from the
//!   front every millimetre) gives the nose tip and the lips and chin as its alternating
//!   bulges and hollows. Front sites are then rays from the front at those heights; crown,
//!   ears, jaw angle and the back of the head are rays from the head's axis outwards; eyes
//!   and teeth are rays onto those parts of the mesh.
//!
//! Every site returned lies on a triangle of the surface.

use glam::Vec3;

use super::meshbuild::{Part, Surface};
use super::rig::Rig;

/// A computed site: name, owner bone index, world position (metres, relative to ROOT).
#[derive(Debug, Clone, PartialEq)]
pub struct SitePoint {
    /// Site name.
    pub name: String,
    /// Owner bone index in the rig.
    pub owner: usize,
    /// World position.
    pub position: Vec3,
}

/// Ray queries on the rest surface.
struct Caster<'a> {
    surface: &'a Surface,
}

const ALL: &[Part] = &[Part::Body, Part::Eyes, Part::Teeth, Part::Tongue];
const BODY: &[Part] = &[Part::Body];

impl Caster<'_> {
    fn tri(&self, t: &[u32; 3]) -> Option<(Vec3, Vec3, Vec3)> {
        let p = &self.surface.points;
        Some((
            *p.get(t[0] as usize)?,
            *p.get(t[1] as usize)?,
            *p.get(t[2] as usize)?,
        ))
    }

    fn has(&self, parts: &[Part]) -> bool {
        self.surface
            .triangles
            .iter()
            .any(|(_, p)| parts.contains(p))
    }

    /// Nearest hit along the ray (two-sided Möller–Trumbore), distance and point.
    fn cast(&self, origin: Vec3, dir: Vec3, parts: &[Part]) -> Option<(f32, Vec3)> {
        let dir = dir.normalize_or_zero();
        let mut best: Option<f32> = None;
        for (t, part) in &self.surface.triangles {
            if !parts.contains(part) {
                continue;
            }
            let Some((a, b, c)) = self.tri(t) else {
                continue;
            };
            let e1 = b - a;
            let e2 = c - a;
            let pv = dir.cross(e2);
            let det = e1.dot(pv);
            if det.abs() < 1e-12 {
                continue;
            }
            let inv = 1.0 / det;
            let tv = origin - a;
            let u = tv.dot(pv) * inv;
            if !(0.0..=1.0).contains(&u) {
                continue;
            }
            let qv = tv.cross(e1);
            let v = dir.dot(qv) * inv;
            if v < 0.0 || u + v > 1.0 {
                continue;
            }
            let d = e2.dot(qv) * inv;
            if d > 1e-6 && best.is_none_or(|b| d < b) {
                best = Some(d);
            }
        }
        best.map(|d| (d, origin + dir * d))
    }

    /// The outer surface along a ray from inside: the first hit, then on through every further
    /// hit that follows within `gap` (clothing over skin), stopping at the first larger gap
    /// (open air before a hand or an arm held in front).
    fn cast_layers(&self, origin: Vec3, dir: Vec3, parts: &[Part], gap: f32) -> Option<Vec3> {
        let dir = dir.normalize_or_zero();
        let mut hits: Vec<f32> = Vec::new();
        let mut o = origin;
        let mut travelled = 0.0;
        // Successive nearest hits, each search starting just past the previous hit.
        while let Some((d, p)) = self.cast(o, dir, parts) {
            let at = travelled + d;
            if let Some(&last) = hits.last()
                && at - last > gap
            {
                break;
            }
            hits.push(at);
            travelled = at + 1e-5;
            o = p + dir * 1e-5;
            if hits.len() > 16 {
                break;
            }
        }
        hits.last().map(|d| origin + dir * *d)
    }

    /// The surface point nearest to `p`.
    fn closest(&self, p: Vec3, parts: &[Part]) -> Option<Vec3> {
        let mut best: Option<(f32, Vec3)> = None;
        for (t, part) in &self.surface.triangles {
            if !parts.contains(part) {
                continue;
            }
            let Some((a, b, c)) = self.tri(t) else {
                continue;
            };
            let q = closest_on_triangle(p, a, b, c);
            let d = (q - p).length_squared();
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, q));
            }
        }
        best.map(|(_, q)| q)
    }

    /// A ray hit, or else the surface point nearest to `fallback`.
    fn cast_or(&self, origin: Vec3, dir: Vec3, parts: &[Part], fallback: Vec3) -> Vec3 {
        let parts = if self.has(parts) { parts } else { ALL };
        self.cast(origin, dir, parts)
            .map(|(_, p)| p)
            .or_else(|| self.closest(fallback, parts))
            .unwrap_or(fallback)
    }

    /// Four rays from a limb axis point; outliers (more than twice the shortest plus 1 cm)
    /// replaced by the surface point nearest to the typical radius in their direction.
    fn cross_section(&self, centre: Vec3, dirs: [Vec3; 4]) -> [Vec3; 4] {
        let hits: Vec<Option<(f32, Vec3)>> =
            dirs.iter().map(|d| self.cast(centre, *d, BODY)).collect();
        let dists: Vec<f32> = hits.iter().flatten().map(|h| h.0).collect();
        let min = dists.iter().copied().fold(f32::MAX, f32::min);
        let limit = 2.0 * min + 0.01;
        let good: Vec<f32> = dists.iter().copied().filter(|d| *d <= limit).collect();
        let typical = if good.is_empty() {
            0.02
        } else {
            good.iter().sum::<f32>() / good.len() as f32
        };
        let mut out = [Vec3::ZERO; 4];
        for ((slot, hit), d) in out.iter_mut().zip(&hits).zip(dirs) {
            *slot = match hit {
                Some((dist, p)) if *dist <= limit => *p,
                _ => {
                    let guess = centre + d.normalize_or_zero() * typical;
                    self.closest(guess, BODY).unwrap_or(guess)
                }
            };
        }
        out
    }
}

/// Closest point to `p` on triangle abc (Ericson, Real-Time Collision Detection §5.1.5).
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Distance from `p` to the nearest point of the surface (all parts).
pub fn distance_to_surface(surface: &Surface, p: Vec3) -> f32 {
    Caster { surface }
        .closest(p, ALL)
        .map_or(f32::MAX, |q| (q - p).length())
}

/// Heights of the face landmarks along the midline, from the front profile.
#[derive(Debug, Clone, Copy)]
struct Profile {
    nose: f32,
    upper_lip: f32,
    stomion: f32,
    lower_lip: f32,
    sulcus: f32,
    chin: f32,
    chin_z: f32,
}

/// Computes all sites the rig supports (those of bones it lacks are left out).
pub fn compute(rig: &Rig, surface: &Surface) -> Vec<SitePoint> {
    let c = Caster { surface };
    // Shared by the helper closures below, hence a RefCell.
    let out: std::cell::RefCell<Vec<SitePoint>> = std::cell::RefCell::new(Vec::new());
    let idx = |n: &str| rig.index(n);
    let pos = |n: &str| rig.bone(n).map(|b| b.position);
    let push = |name: String, owner: Option<usize>, p: Vec3| {
        if let Some(owner) = owner {
            out.borrow_mut().push(SitePoint {
                name,
                owner,
                position: p,
            });
        }
    };

    // ---- Torso (ROOT) ----
    let root = idx("ROOT");
    let (Some(lupa), Some(rupa)) = (pos("LUPA"), pos("RUPA")) else {
        return out.into_inner();
    };
    let y_s = (lupa.y + rupa.y) / 2.0;
    let half = (lupa.x - rupa.x) / 2.0;
    let spine: Vec<Vec3> = ["ROOT", "SPI1", "SPI2", "SPI3", "NEC1", "HEAD"]
        .iter()
        .filter_map(|n| pos(n))
        .collect();
    let spine_z = |y: f32| -> f32 {
        for w in spine.windows(2) {
            let (a, b) = (w[0], w[1]);
            if (a.y..=b.y).contains(&y) && b.y > a.y {
                return a.z + (b.z - a.z) * (y - a.y) / (b.y - a.y);
            }
        }
        spine.first().map_or(0.0, |p| p.z)
    };
    for (row, frac) in [("S", 1.0f32), ("C", 0.770), ("A", 0.453), ("B", 0.135)] {
        let y = y_s * frac;
        let z = spine_z(y);
        let centre = Vec3::new(0.0, y, z);
        for (col, x) in [("L", 1.0f32), ("C", 0.0), ("R", -1.0)] {
            let o = if row == "S" {
                match col {
                    "L" => lupa,
                    "R" => rupa,
                    _ => centre,
                }
            } else {
                Vec3::new(x * half * 0.5, y, z)
            };
            let p = c
                .cast_layers(o, Vec3::Z, BODY, 0.03)
                .unwrap_or_else(|| c.cast_or(o, Vec3::Z, BODY, o));
            push(format!("T-{col}{row}"), root, p);
        }
        if row != "S" {
            for (col, dir) in [("LL", Vec3::X), ("RR", -Vec3::X)] {
                let p = c
                    .cast_layers(centre, dir, BODY, 0.03)
                    .unwrap_or_else(|| c.cast_or(centre, dir, BODY, centre + dir * half * 0.6));
                push(format!("T-{col}{row}"), root, p);
            }
        }
    }
    for (side, dir) in [("L", Vec3::X), ("R", -Vec3::X)] {
        let y = -0.6 * y_s;
        let (Some(hip), Some(knee)) = (pos(&format!("{side}THG")), pos(&format!("{side}CLF")))
        else {
            continue;
        };
        let t = ((y - hip.y) / (knee.y - hip.y)).clamp(0.0, 1.0);
        let o = hip + (knee - hip) * t;
        let p = c.cast_or(o, dir, BODY, o);
        push(format!("T-armhang-{side}"), root, p);
    }

    // ---- Head (HEAD) ----
    let head = idx("HEAD");
    if let (Some(le), Some(re), Some(hj)) = (pos("LEYE"), pos("REYE"), pos("HEAD")) {
        let e = (le + re) / 2.0;
        let sep = (le - re).length().max(0.02);
        let front = e.z + 3.0 * sep;
        // The head's axis lies midway between the front of the face and the back of the
        // skull at brow height (anna: 1.3 eye separations behind the eyes, the fallback).
        let brow = e.y + 0.29 * sep;
        let face_z = c
            .cast(Vec3::new(e.x, brow, front), -Vec3::Z, BODY)
            .map(|h| h.1.z);
        let back_z = c
            .cast(Vec3::new(e.x, brow, e.z - 8.0 * sep), Vec3::Z, BODY)
            .map(|h| h.1.z);
        let za = match (face_z, back_z) {
            (Some(f), Some(b)) if f > b && f - b < 6.0 * sep => (f + b) / 2.0,
            _ => e.z - 1.3 * sep,
        };
        let from_front = |x: f32, y: f32, parts: &[Part]| -> Vec3 {
            let o = Vec3::new(e.x + x * sep, y, front);
            c.cast_or(o, -Vec3::Z, parts, Vec3::new(o.x, y, e.z + 0.35 * sep))
        };
        let prof = profile(&c, e, sep, front);
        let y = |k: f32| e.y + k * sep;
        let face = |name: &str, x: f32, yy: f32, parts: &[Part]| {
            let p = from_front(x, yy, parts);
            push(format!("S-{name}"), head, p);
        };
        let both = &[Part::Body, Part::Eyes][..];
        for (n, x) in [("C", 0.0f32), ("L", 0.58), ("R", -0.58)] {
            face(&format!("forehead-{n}"), x, y(0.63), BODY);
        }
        for (n, x) in [("C", 0.0f32), ("L", 0.66), ("R", -0.66)] {
            face(&format!("eyebrows-{n}"), x, y(0.33), BODY);
        }
        face("eyes-C", 0.0, e.y, BODY);
        for (n, sx) in [("L", 1.0f32), ("R", -1.0)] {
            let eye = if n == "L" { le } else { re };
            let ex = (eye.x - e.x) / sep;
            face(&format!("uppereyelid-{n}"), ex, eye.y + 0.14 * sep, both);
            face(&format!("lowereyelid-{n}"), ex, eye.y - 0.15 * sep, both);
            face(&format!("upperorbit-{n}"), ex, eye.y + 0.19 * sep, both);
            face(&format!("lowerorbit-{n}"), ex, eye.y - 0.21 * sep, both);
            face(&format!("innerorbit-{n}"), sx * 0.28, eye.y, both);
            face(&format!("outerorbit-{n}"), sx * 0.73, eye.y, both);
            face(&format!("nose-{n}"), sx * 0.23, prof.nose, BODY);
            face(
                &format!("nostrils-{n}"),
                sx * 0.11,
                prof.nose - 0.15 * sep,
                BODY,
            );
            face(
                &format!("cheek-{n}"),
                sx * 0.71,
                prof.nose - 0.06 * sep,
                BODY,
            );
            face(&format!("cheekbone-{n}"), sx * 0.8, y(-0.28), BODY);
            face(&format!("lips-{n}"), sx * 0.38, prof.stomion, BODY);
            face(&format!("upperlip-{n}"), sx * 0.22, prof.upper_lip, BODY);
            face(&format!("lowerlip-{n}"), sx * 0.22, prof.lower_lip, BODY);
            face(
                &format!("chin-{n}"),
                sx * 0.37,
                prof.chin + 0.04 * sep,
                BODY,
            );
            // The eyeball: a ray forward from the eye centre onto the eye mesh.
            let on_eye = c.cast_or(eye, Vec3::Z, &[Part::Eyes], eye + Vec3::Z * 0.4 * sep);
            push(format!("S-eyes-{n}"), head, on_eye);
            push(format!("S-cornea-{n}"), head, on_eye);
        }
        face("nose-C", 0.0, prof.nose, BODY);
        face("nostrils-C", 0.0, prof.nose - 0.15 * sep, BODY);
        face("lips-C", 0.0, prof.stomion, BODY);
        face("upperlip-C", 0.0, prof.upper_lip, BODY);
        face("lowerlip-C", 0.0, prof.lower_lip, BODY);
        face("chinhollow-C", 0.0, prof.sulcus, BODY);
        face("chin-C", 0.0, prof.chin, BODY);
        face("teeth-C", 0.0, prof.stomion, &[Part::Teeth]);
        face(
            "upperteeth-C",
            0.0,
            prof.stomion + 0.07 * sep,
            &[Part::Teeth],
        );
        face(
            "lowerteeth-C",
            0.0,
            prof.stomion - 0.05 * sep,
            &[Part::Teeth],
        );
        face("tongue-C", 0.0, prof.stomion - 0.02 * sep, &[Part::Tongue]);
        // Below the chin: from inside the jaw, down (and down-forward for its extent).
        // A ray that runs further than half an eye separation left the head through an
        // opening (or started outside it): use the surface nearest to where the point should be.
        let jaw = Vec3::new(e.x, prof.chin, prof.chin_z - 0.5 * sep);
        for (name, dir) in [
            ("S-underchin-C", Vec3::new(0.0, -1.0, 0.0)),
            ("S-chinextent-C", Vec3::new(0.0, -1.0, 0.6).normalize()),
        ] {
            let expected = jaw + dir * 0.3 * sep;
            let p = match c.cast(jaw, dir, BODY) {
                Some((d, p)) if d <= 0.5 * sep => p,
                _ => c.closest(expected, BODY).unwrap_or(expected),
            };
            push(name.into(), head, p);
        }
        // Round the head's axis.
        let axis = |k: f32| Vec3::new(e.x, y(k), za);
        // From outside, towards the axis: the outermost surface (the ear rather than the
        // head behind it, the skin rather than the inside of the mouth). The rays start 2.5
        // eye separations out (a head is about 1.3 wide), so that big hair is skipped.
        let radial = |name: &str, o: Vec3, d: Vec3| {
            let d = d.normalize_or_zero();
            let p = c.cast_or(o + d * 2.5 * sep, -d, BODY, o + d * sep);
            push(format!("S-{name}"), head, p);
        };
        radial("headtop-C", axis(0.0), Vec3::Y);
        let ring = [
            ("F", 0.0f32),
            ("FL", 45.0),
            ("L", 90.0),
            ("BL", 135.0),
            ("B", 180.0),
            ("BR", 225.0),
            ("R", 270.0),
            ("FR", 315.0),
        ];
        for (n, deg) in ring {
            let a = deg.to_radians();
            let horizontal = Vec3::new(a.sin(), 0.0, a.cos());
            let elev = 35f32.to_radians();
            let d = horizontal * elev.cos() + Vec3::Y * elev.sin();
            radial(&format!("headtop-{n}"), axis(0.6), d);
        }
        for (n, sx) in [("L", 1.0f32), ("R", -1.0)] {
            radial(&format!("ear-{n}"), axis(-0.18), Vec3::X * sx);
            radial(&format!("eartop-{n}"), axis(0.32), Vec3::X * sx);
            radial(&format!("earlobe-{n}"), axis(-0.63), Vec3::X * sx);
            radial(
                &format!("gonion-{n}"),
                axis(-0.75),
                Vec3::new(1.1 * sx, 0.0, 0.5),
            );
        }
        radial("skullback-C", axis(0.29), -Vec3::Z);
        radial("necktopback-C", Vec3::new(e.x, y(-1.6), hj.z), -Vec3::Z);
    }

    // ---- Arms, hands, fingers ----
    for side in ["L", "R"] {
        let left = side == "L";
        let b = |n: &str| rig.bone(&format!("{side}{n}"));
        let bi = |n: &str| rig.index(&format!("{side}{n}"));
        // Shoulder top on the clavicle: up from the shoulder joint.
        if let (Some(clr), Some(upa)) = (b("CLR"), b("UPA")) {
            let up = clr.rotation * -Vec3::Z;
            let p = c.cast_or(upa.position, up, BODY, upa.position);
            push(format!("A-{side}ST"), bi("CLR"), p);
        }
        // Upper arm: I = +z, O = −z, F = ±y (left +y).
        if let Some(upa) = b("UPA") {
            let f = if left { 1.0 } else { -1.0 };
            let dirs = [Vec3::Z, -Vec3::Z, Vec3::Y * f, -Vec3::Y * f].map(|d| upa.rotation * d);
            for (level, t) in [("S", 0.0f32), ("U", 0.5)] {
                let centre = upa.position + upa.rotation * Vec3::X * (upa.length * t);
                let hits = c.cross_section(centre, dirs);
                for (dir, p) in ["I", "O", "F", "B"].iter().zip(hits) {
                    push(format!("A-{side}{level}{dir}"), bi("UPA"), p);
                }
            }
        }
        // Forearm and wrist: F = +z (thumb side), B = −z, I = palmar (left −y, right +y).
        let palmar = if left { -Vec3::Y } else { Vec3::Y };
        for (bone, stations) in [
            ("LRA", &[("E", 0.0f32), ("L", 0.5)][..]),
            ("WRI", &[("W", 0.0)][..]),
        ] {
            let Some(bn) = b(bone) else { continue };
            let dirs = [palmar, -palmar, Vec3::Z, -Vec3::Z].map(|d| bn.rotation * d);
            for (level, t) in stations {
                let centre = bn.position + bn.rotation * Vec3::X * (bn.length * t);
                let hits = c.cross_section(centre, dirs);
                for (dir, p) in ["I", "O", "F", "B"].iter().zip(hits) {
                    push(format!("A-{side}{level}{dir}"), bi(bone), p);
                }
            }
        }
        // Hand and finger labels: "+z" is R on the right hand and U on the left (the left
        // labels are swapped, as in the JASigning avatars); P palmar, D dorsal.
        let (plus_z, minus_z) = if left { ("U", "R") } else { ("R", "U") };
        let label_dirs = |rot: glam::Quat| {
            [
                (plus_z, rot * Vec3::Z),
                (minus_z, rot * -Vec3::Z),
                ("P", rot * palmar),
                ("D", rot * -palmar),
            ]
        };
        if let Some(wri) = b("WRI") {
            let knuckle = b("MF1").or(b("IF1")).map(|k| k.position);
            let reach = knuckle.map_or(wri.length * 3.0, |k| (k - wri.position).length() * 0.6);
            let centre = wri.position + wri.rotation * Vec3::X * reach;
            let ld = label_dirs(wri.rotation);
            let hits = c.cross_section(centre, ld.map(|x| x.1));
            for ((label, _), p) in ld.iter().zip(hits) {
                push(format!("H-{side}{label}"), bi("WRI"), p);
            }
        }
        for (digit, code) in [(1, "TH"), (2, "IF"), (3, "MF"), (4, "RF"), (5, "PF")] {
            for n in 1..=3 {
                let Some(bn) = b(&format!("{code}{n}")) else {
                    continue;
                };
                let owner = bi(&format!("{code}{n}"));
                let ld = label_dirs(bn.rotation);
                for (station, t) in [("J", 0.0f32), ("B", 0.5)] {
                    let centre = bn.position + bn.rotation * Vec3::X * (bn.length * t);
                    let hits = c.cross_section(centre, ld.map(|x| x.1));
                    for ((label, _), p) in ld.iter().zip(hits) {
                        push(format!("H-{side}{digit}-{station}{n}-{label}"), owner, p);
                    }
                }
                if n == 3 {
                    let d = bn.rotation * Vec3::X;
                    let end = bn.position + d * bn.length;
                    let p = match c.cast(bn.position, d, BODY) {
                        Some((dist, p)) if dist <= bn.length * 2.0 => p,
                        _ => c.closest(end, BODY).unwrap_or(end),
                    };
                    push(format!("H-{side}{digit}-TIP"), owner, p);
                }
            }
        }
    }
    out.into_inner()
}

/// The midline profile of the face: z of the front surface every millimetre below the eyes,
/// and the landmarks read from its bulges (nose tip, upper lip, lower lip, chin) and hollows
/// (between the lips, above the chin). Falls back to typical proportions (in eye separations
/// below the eyes) when the profile does not show them.
fn profile(c: &Caster<'_>, e: Vec3, sep: f32, front: f32) -> Profile {
    let step = 0.001f32;
    let top = e.y - 0.2 * sep;
    let bottom = e.y - 2.0 * sep;
    let mut samples: Vec<(f32, f32)> = Vec::new();
    let mut y = top;
    while y > bottom {
        if let Some((_, p)) = c.cast(Vec3::new(e.x, y, front), -Vec3::Z, BODY) {
            samples.push((y, p.z));
        }
        y -= step;
    }
    let typical = Profile {
        nose: e.y - 0.61 * sep,
        upper_lip: e.y - 1.02 * sep,
        stomion: e.y - 1.11 * sep,
        lower_lip: e.y - 1.21 * sep,
        sulcus: e.y - 1.38 * sep,
        chin: e.y - 1.60 * sep,
        chin_z: e.z + 0.39 * sep,
    };
    if samples.len() < 20 {
        return typical;
    }
    // Smooth over 5 mm, then alternate maxima and minima going down from the nose tip.
    let z: Vec<f32> = (0..samples.len())
        .map(|i| {
            let lo = i.saturating_sub(2);
            let hi = (i + 3).min(samples.len());
            samples[lo..hi].iter().map(|s| s.1).sum::<f32>() / (hi - lo) as f32
        })
        .collect();
    let nose_search = samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.0 < e.y - 0.3 * sep && s.0 > e.y - 1.0 * sep)
        .map(|(i, _)| i);
    let Some(nose_i) = nose_search.max_by(|a, b| z[*a].total_cmp(&z[*b])) else {
        return typical;
    };
    // Extrema after the nose tip: (index, is_max).
    let mut ext: Vec<(usize, bool)> = Vec::new();
    let min_drop = 0.0002;
    let mut looking_for_max = false;
    let mut cand = nose_i;
    for i in nose_i + 1..z.len() {
        if looking_for_max {
            if z[i] > z[cand] {
                cand = i;
            } else if z[cand] - z[i] > min_drop {
                ext.push((cand, true));
                looking_for_max = false;
                cand = i;
            }
        } else if z[i] < z[cand] {
            cand = i;
        } else if z[i] - z[cand] > min_drop {
            ext.push((cand, false));
            looking_for_max = true;
            cand = i;
        }
    }
    // Expected: min (below nose), max (upper lip), min (stomion), max (lower lip),
    // min (sulcus), max (chin). What is not found keeps its typical distance from the last
    // landmark that was.
    let ys: Vec<f32> = ext.iter().map(|(i, _)| samples[*i].0).collect();
    let nose = samples[nose_i].0;
    let mut p = typical;
    p.nose = nose;
    let shift = nose - typical.nose;
    p.upper_lip += shift;
    p.stomion += shift;
    p.lower_lip += shift;
    p.sulcus += shift;
    p.chin += shift;
    let pattern_ok = |n: usize| {
        ext.len() >= n
            && ext
                .iter()
                .take(n)
                .enumerate()
                .all(|(k, e)| e.1 == (k % 2 == 1))
    };
    if pattern_ok(4) {
        let d = ys[3] - p.lower_lip;
        p.upper_lip = ys[1];
        p.stomion = ys[2];
        p.lower_lip = ys[3];
        p.sulcus += d;
        p.chin += d;
    }
    if pattern_ok(6) {
        p.sulcus = ys[4];
        p.chin = ys[5];
        p.chin_z = samples[ext[5].0].1;
    } else if let Some(s) = samples
        .iter()
        .min_by(|a, b| (a.0 - p.chin).abs().total_cmp(&(b.0 - p.chin).abs()))
    {
        p.chin_z = s.1;
    }
    // Sanity: the chin within 2 eye separations below the eyes, lips below the nose.
    if p.chin < e.y - 2.0 * sep || p.upper_lip > p.nose {
        return typical;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_on_triangle_regions() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let inside = closest_on_triangle(Vec3::new(0.2, 0.2, 1.0), a, b, c);
        assert!((inside - Vec3::new(0.2, 0.2, 0.0)).length() < 1e-6);
        assert_eq!(closest_on_triangle(Vec3::new(-1.0, -1.0, 0.0), a, b, c), a);
        assert_eq!(closest_on_triangle(Vec3::new(2.0, -0.5, 0.0), a, b, c), b);
        let edge = closest_on_triangle(Vec3::new(1.0, 1.0, 0.0), a, b, c);
        assert!((edge - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }

    #[test]
    fn rays_hit_the_nearest_triangle_from_either_side() {
        let surface = Surface {
            points: vec![
                Vec3::new(-1.0, -1.0, 1.0),
                Vec3::new(1.0, -1.0, 1.0),
                Vec3::new(0.0, 1.0, 1.0),
                Vec3::new(-1.0, -1.0, 2.0),
                Vec3::new(1.0, -1.0, 2.0),
                Vec3::new(0.0, 1.0, 2.0),
            ],
            triangles: vec![([0, 1, 2], Part::Body), ([3, 5, 4], Part::Eyes)],
        };
        let c = Caster { surface: &surface };
        let (d, p) = c.cast(Vec3::ZERO, Vec3::Z, BODY).unwrap();
        assert!((d - 1.0).abs() < 1e-6 && (p.z - 1.0).abs() < 1e-6);
        let (d, _) = c.cast(Vec3::ZERO, Vec3::Z, &[Part::Eyes]).unwrap();
        assert!((d - 2.0).abs() < 1e-6);
        assert!(c.cast(Vec3::ZERO, -Vec3::Z, ALL).is_none());
        assert!((distance_to_surface(&surface, Vec3::new(0.0, 0.0, 1.5)) - 0.5).abs() < 1e-6);
    }
}
