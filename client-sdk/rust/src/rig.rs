//! An avatar's rig as the server describes it (`AvatarAsset`): bone names, parents, rest
//! transforms and morph names, with forward kinematics for posed rotations.

use glam::{Quat, Vec3};
use signcast_proto::v1;

use crate::ClientError;

/// One bone: name, parent index (parents come first), offset from the parent (metres) and
/// rest rotation.
#[derive(Debug, Clone, PartialEq)]
pub struct RigBone {
    pub name: String,
    pub parent: Option<usize>,
    pub rest_translation: Vec3,
    pub rest_rotation: Quat,
}

/// The rig of an avatar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rig {
    pub name: String,
    pub bones: Vec<RigBone>,
    pub morphs: Vec<String>,
}

impl Rig {
    /// Read the rig of an `AvatarAsset`.
    ///
    /// # Errors
    /// [`ClientError::Protocol`] when a bone has a parent that does not come before it or a
    /// translation/rotation of the wrong length.
    pub fn from_asset(asset: &v1::AvatarAsset) -> Result<Rig, ClientError> {
        let mut bones = Vec::with_capacity(asset.bones.len());
        for (i, b) in asset.bones.iter().enumerate() {
            let parent = match usize::try_from(b.parent) {
                Ok(p) if p < i => Some(p),
                Ok(p) => {
                    return Err(ClientError::Protocol(format!(
                        "bone {i} ({}): parent {p} does not come before it",
                        b.name
                    )));
                }
                Err(_) => None,
            };
            let t: [f32; 3] = b.rest_translation.as_slice().try_into().map_err(|_| {
                ClientError::Protocol(format!(
                    "bone {i} ({}): rest_translation needs 3 values",
                    b.name
                ))
            })?;
            let r: [f32; 4] = b.rest_rotation.as_slice().try_into().map_err(|_| {
                ClientError::Protocol(format!(
                    "bone {i} ({}): rest_rotation needs 4 values",
                    b.name
                ))
            })?;
            bones.push(RigBone {
                name: b.name.clone(),
                parent,
                rest_translation: Vec3::from_array(t),
                rest_rotation: Quat::from_array(r).normalize(),
            });
        }
        Ok(Rig {
            name: asset.name.clone(),
            bones,
            morphs: asset.morphs.clone(),
        })
    }

    /// Index of a bone by name.
    pub fn bone(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    /// World (rotation, position) of every bone for local rotations `rotations` (bone order;
    /// missing ones are the rest rotation): `Rw = Rw(parent)·R`, `Tw = Tw(parent) + Rw(parent)⊗T`.
    pub fn world(&self, rotations: &[Quat]) -> Vec<(Quat, Vec3)> {
        let mut out: Vec<(Quat, Vec3)> = Vec::with_capacity(self.bones.len());
        for (i, b) in self.bones.iter().enumerate() {
            let r = rotations.get(i).copied().unwrap_or(b.rest_rotation);
            let w = match b.parent.and_then(|p| out.get(p)) {
                Some(&(pr, pt)) => (pr * r, pt + pr * b.rest_translation),
                None => (r, b.rest_translation),
            };
            out.push(w);
        }
        out
    }
}
