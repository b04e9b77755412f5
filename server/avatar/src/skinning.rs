//! Forward kinematics and rest-pose skinning (arp-format.md §8.1).
//!
//! Bones compose as `Rw(b) = Rw(parent)·R(b)`, `Tw(b) = Tw(parent) + Rw(parent)⊗T(b)`; a vertex is
//! the weighted sum over its links of `Rw(bone)⊗offset + Tw(bone)`. The functions are pure and
//! work with any local rotations: the bind pose of an avatardef, or a posed frame (CAS / clip
//! `rot` values are full local rotations in the same convention, see [`crate::gltf_export`]).

use crate::avatardef::{AvatarDef, FourCC, Mesh};
use glam::{Quat, Vec3};
use std::collections::HashMap;

/// A rotation followed by a translation: `p ↦ rotation⊗p + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigid {
    /// Rotation (unit quaternion, x y z w).
    pub rotation: Quat,
    /// Translation.
    pub translation: Vec3,
}

impl Rigid {
    /// The identity transform.
    pub const IDENTITY: Rigid = Rigid {
        rotation: Quat::IDENTITY,
        translation: Vec3::ZERO,
    };

    /// Map a point.
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// `self ∘ child`: the world transform of a child whose local transform is `child`.
    pub fn then_local(&self, child: &Rigid) -> Rigid {
        Rigid {
            rotation: self.rotation * child.rotation,
            translation: self.translation + self.rotation * child.translation,
        }
    }
}

/// World transforms from local ones. `parents[i]` is the parent index of bone i (None for a
/// root); a parent must come before its child — a parent index ≥ i, or missing, makes the bone
/// a root. Rotations are used as given (normalise CAS values, which are printed to 5 decimals,
/// beforehand if exact unit length matters).
pub fn world_transforms(locals: &[Rigid], parents: &[Option<usize>]) -> Vec<Rigid> {
    let mut world: Vec<Rigid> = Vec::with_capacity(locals.len());
    for (i, local) in locals.iter().enumerate() {
        let parent = parents
            .get(i)
            .copied()
            .flatten()
            .filter(|&p| p < i)
            .and_then(|p| world.get(p));
        world.push(match parent {
            Some(pw) => pw.then_local(local),
            None => *local,
        });
    }
    world
}

/// Local bind-pose transforms of the skeleton (the pose the vertex offsets refer to).
pub fn bind_locals(def: &AvatarDef) -> Vec<Rigid> {
    def.skeleton
        .iter()
        .map(|b| Rigid {
            rotation: b.rotation,
            translation: b.translation,
        })
        .collect()
}

/// World bind-pose transforms of the skeleton, in internal units.
pub fn bind_world(def: &AvatarDef) -> Vec<Rigid> {
    world_transforms(&bind_locals(def), &def.parent_indices())
}

/// World position of a site (feature) owned by bone `owner`, at `offset` in the bone's frame.
pub fn site_world_position(world: &[Rigid], owner: usize, offset: Vec3) -> Option<Vec3> {
    world.get(owner).map(|w| w.transform_point(offset))
}

/// Skinned positions and normals of a mesh's GL vertices (points, then seam duplicates).
#[derive(Debug, Clone, PartialEq)]
pub struct Skinned {
    /// One position per GL vertex.
    pub positions: Vec<Vec3>,
    /// One normal per GL vertex: the blended normal, normalised (zero stays zero).
    pub normals: Vec<Vec3>,
}

/// A link names a bone that is not in the skeleton.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("vertex {vertex}, link {link}: bone {bone:?} is not in the skeleton")]
pub struct UnknownBone {
    /// Point index.
    pub vertex: usize,
    /// Link index within the vertex.
    pub link: usize,
    /// The bone name.
    pub bone: String,
}

/// Map from link bone names to skeleton indices (names reduced to 4cc, as the players do).
pub fn bone_lookup(def: &AvatarDef) -> HashMap<FourCC, usize> {
    let mut map = HashMap::with_capacity(def.skeleton.len());
    for (i, b) in def.skeleton.iter().enumerate() {
        map.entry(b.name).or_insert(i);
    }
    map
}

/// Skin `mesh` with bone world transforms `world` (indexed like `def.skeleton`):
/// `pos = Σ wᵢ (Rw⊗offsetᵢ + Tw)`, `normal = normalise(Σ wᵢ Rw⊗normalᵢ)`, then duplicates copied.
///
/// # Errors
/// [`UnknownBone`] when a link names a bone that `lookup` does not hold or `world` lacks.
pub fn skin(
    mesh: &Mesh,
    lookup: &HashMap<FourCC, usize>,
    world: &[Rigid],
) -> Result<Skinned, UnknownBone> {
    let n = mesh.vertices.len() + mesh.dup_source.len();
    let mut positions = Vec::with_capacity(n);
    let mut normals = Vec::with_capacity(n);
    for (vi, v) in mesh.vertices.iter().enumerate() {
        let (mut p, mut nrm) = (Vec3::ZERO, Vec3::ZERO);
        for (li, l) in v.links.iter().enumerate() {
            let w = lookup
                .get(&FourCC::from_name(&l.bone))
                .and_then(|&i| world.get(i))
                .ok_or_else(|| UnknownBone {
                    vertex: vi,
                    link: li,
                    bone: l.bone.clone(),
                })?;
            p += l.weight * w.transform_point(l.offset);
            nrm += l.weight * (w.rotation * l.normal);
        }
        positions.push(p);
        normals.push(nrm.normalize_or_zero());
    }
    for &src in &mesh.dup_source {
        let i = src as usize;
        positions.push(positions.get(i).copied().unwrap_or(Vec3::ZERO));
        normals.push(normals.get(i).copied().unwrap_or(Vec3::ZERO));
    }
    Ok(Skinned { positions, normals })
}

/// Rest-pose (bind-pose) skinning of `def`'s mesh `mesh_index`, in internal units.
///
/// # Errors
/// [`UnknownBone`] as for [`skin`]. A missing mesh gives empty lists.
pub fn rest_pose(def: &AvatarDef, mesh_index: usize) -> Result<Skinned, UnknownBone> {
    let Some(mesh) = def.meshes.get(mesh_index) else {
        return Ok(Skinned {
            positions: Vec::new(),
            normals: Vec::new(),
        });
    };
    skin(mesh, &bone_lookup(def), &bind_world(def))
}

/// The frame morph offsets are stored in: `Rw(HEAD)·Rz(−90°)` (arp-format §8.2), from bone
/// world transforms `world`; identity when there is no `HEAD` bone.
pub fn morph_frame(def: &AvatarDef, world: &[Rigid]) -> Quat {
    let head = def
        .bone_index(FourCC::from_name("HEAD"))
        .and_then(|i| world.get(i));
    match head {
        Some(h) => h.rotation * Quat::from_rotation_z(-std::f32::consts::FRAC_PI_2),
        None => Quat::IDENTITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avatardef::{Bone, Link, Vertex};

    fn bone(name: &str, parent: &str, t: Vec3, r: Quat, length: f32) -> Bone {
        Bone {
            name: FourCC::from_name(name),
            parent: FourCC::from_name(parent),
            translation: t,
            rotation: r,
            inv_init_rot_x: Quat::IDENTITY,
            length,
        }
    }

    fn two_bone_arm() -> AvatarDef {
        let mut def = AvatarDef::default();
        let quarter = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        def.skeleton = vec![
            bone("ROOT", "", Vec3::new(0.0, 1.0, 0.0), quarter, 0.0),
            bone("UPPR", "ROOT", Vec3::ZERO, Quat::IDENTITY, 2.0),
            bone("LOWR", "UPPR", Vec3::new(2.0, 0.0, 0.0), quarter, 1.0),
        ];
        def
    }

    #[test]
    fn chain_composes_rotation_then_translation() {
        let def = two_bone_arm();
        let w = bind_world(&def);
        // ROOT turns +X to +Y; UPPR runs up 2 units, LOWR then turns another 90°, towards −X.
        assert!((w[2].translation - Vec3::new(0.0, 3.0, 0.0)).length() < 1e-6);
        assert!((w[2].rotation * Vec3::X - Vec3::NEG_X).length() < 1e-6);
        let tip = site_world_position(&w, 2, Vec3::new(1.0, 0.0, 0.0)).unwrap();
        assert!((tip - Vec3::new(-1.0, 3.0, 0.0)).length() < 1e-6);
        assert_eq!(site_world_position(&w, 9, Vec3::ZERO), None);
    }

    #[test]
    fn parent_after_child_is_treated_as_root() {
        let locals = [Rigid {
            rotation: Quat::IDENTITY,
            translation: Vec3::X,
        }; 2];
        let w = world_transforms(&locals, &[Some(1), Some(0)]);
        assert_eq!(w[0].translation, Vec3::X);
        assert_eq!(w[1].translation, 2.0 * Vec3::X);
    }

    #[test]
    fn blended_vertex_lies_between_its_bones() {
        let mut def = two_bone_arm();
        let link = |bone: &str, offset: Vec3, weight: f32| Link {
            bone: bone.into(),
            offset,
            normal: Vec3::Z,
            weight,
            dist: offset.x.max(0.0),
        };
        def.meshes = vec![Mesh {
            vertices: vec![Vertex {
                links: vec![
                    link("UPPR", Vec3::new(2.0, 0.0, 0.0), 0.5),
                    link("LOWR", Vec3::new(1.0, 0.0, 0.0), 0.5),
                ],
            }],
            dup_source: vec![0],
            ..Mesh::default()
        }];
        let s = rest_pose(&def, 0).unwrap();
        // UPPR link: (0,3,0); LOWR link: (−1,3,0); halfway: (−0.5,3,0). Duplicate copies it.
        assert!((s.positions[0] - Vec3::new(-0.5, 3.0, 0.0)).length() < 1e-6);
        assert_eq!(s.positions[1], s.positions[0]);
        assert!((s.normals[0] - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn unknown_link_bone_is_an_error() {
        let mut def = two_bone_arm();
        def.meshes = vec![Mesh {
            vertices: vec![Vertex {
                links: vec![Link {
                    bone: "NOPE".into(),
                    offset: Vec3::ZERO,
                    normal: Vec3::Z,
                    weight: 1.0,
                    dist: 0.0,
                }],
            }],
            ..Mesh::default()
        }];
        let e = rest_pose(&def, 0).unwrap_err();
        assert_eq!((e.vertex, e.link, e.bone.as_str()), (0, 0, "NOPE"));
    }
}
