//! `asd.xml`, the Avatar Standard Description (avatar-files.md §1): the joint tree with its
//! reference pose, the skeleton scale, and the named feature sites that SiGML locations use.
//!
//! Positions stay in file units; multiply by [`Asd::scale`] for metres. Joints are kept in file
//! order (parents before children) and must be looked up by name: the order differs between
//! avatars.

use glam::{Quat, Vec3};

use crate::skinning::{self, Rigid};
use crate::xml::{self, Element, Position, XmlError};

/// The contents of an `asd.xml` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Asd {
    /// `avatar@name` (free text, e.g. `arp-anna`; not checked by the engine).
    pub name: String,
    /// `avatar@version` (free text: "1.0", "3", "3.1", "").
    pub version: String,
    /// `skeleton@scale`: file units × scale = metres.
    pub scale: f32,
    /// Joints in file order (depth first, parents before children).
    pub joints: Vec<Joint>,
    /// Feature sites in file order.
    pub sites: Vec<Site>,
}

/// One `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Four-character name, unique.
    pub name: String,
    /// Index of the parent in [`Asd::joints`] (None for the root).
    pub parent: Option<usize>,
    /// Offset from the parent's origin in the parent's frame (file units).
    pub position: Vec3,
    /// Reference-pose rotation relative to the parent (x y z w in the file).
    pub rotation: Quat,
}

/// One `<feature>`: a named point fixed to a joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    /// Site name, e.g. `S-nose-C`, `H-R2-TIP`.
    pub name: String,
    /// Index of the owner joint in [`Asd::joints`].
    pub joint: usize,
    /// Position in the owner joint's frame (file units).
    pub position: Vec3,
}

/// An `asd.xml` that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AsdError {
    /// Not well-formed XML.
    #[error(transparent)]
    Xml(#[from] XmlError),
    /// Well-formed, but not a valid avatar description.
    #[error("{position}: <{element}>: {message}")]
    Invalid {
        /// Where the offending element starts.
        position: Position,
        /// The element, with its name attribute when it has one (e.g. `joint name="LUPA"`).
        element: String,
        /// What is wrong.
        message: String,
    },
}

impl Asd {
    /// Parses the text of an `asd.xml` file.
    pub fn parse(source: &str) -> Result<Asd, AsdError> {
        let root = xml::parse(source)?;
        let invalid = |el: &Element, message: String| AsdError::Invalid {
            position: Position::of_offset(source, el.offset),
            element: describe(el),
            message,
        };
        if root.name != "avatarStaticData" {
            return Err(invalid(
                &root,
                "expected <avatarStaticData> as the root".into(),
            ));
        }
        let avatar = root
            .child("avatar")
            .ok_or_else(|| invalid(&root, "no <avatar> element".into()))?;
        let skeleton = avatar
            .child("skeleton")
            .ok_or_else(|| invalid(avatar, "no <skeleton> element".into()))?;
        let scale_text = skeleton
            .attr("scale")
            .ok_or_else(|| invalid(skeleton, "missing attribute scale".into()))?;
        let scale = match scale_text.trim().parse::<f32>() {
            Ok(s) if s.is_finite() && s > 0.0 => s,
            _ => {
                return Err(invalid(
                    skeleton,
                    format!("scale {scale_text:?} is not a positive number"),
                ));
            }
        };
        let mut asd = Asd {
            name: avatar.attr("name").unwrap_or_default().to_string(),
            version: avatar.attr("version").unwrap_or_default().to_string(),
            scale,
            joints: Vec::new(),
            sites: Vec::new(),
        };
        // Walk the joint tree without recursion so that a deeply nested file cannot overflow
        // the stack.
        let mut pending: Vec<(&Element, Option<usize>)> = skeleton
            .children_named("joint")
            .rev()
            .map(|j| (j, None))
            .collect();
        while let Some((el, parent)) = pending.pop() {
            let name = el
                .attr("name")
                .ok_or_else(|| invalid(el, "missing attribute name".into()))?;
            if asd.joints.iter().any(|j| j.name == name) {
                return Err(invalid(el, format!("duplicate joint name {name:?}")));
            }
            let position = vec3_attr(el, "position").map_err(|m| invalid(el, m))?;
            let rotation = quat_attr(el, "rotation").map_err(|m| invalid(el, m))?;
            let index = asd.joints.len();
            asd.joints.push(Joint {
                name: name.to_string(),
                parent,
                position,
                rotation,
            });
            for feature in el.children_named("feature") {
                let site_name = feature
                    .attr("name")
                    .ok_or_else(|| invalid(feature, "missing attribute name".into()))?;
                let position = vec3_attr(feature, "position").map_err(|m| invalid(feature, m))?;
                asd.sites.push(Site {
                    name: site_name.to_string(),
                    joint: index,
                    position,
                });
            }
            pending.extend(el.children_named("joint").rev().map(|j| (j, Some(index))));
        }
        if asd.joint_index("ROOT").is_none() {
            return Err(invalid(skeleton, "no ROOT joint".into()));
        }
        Ok(asd)
    }

    /// Index of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joint with this name.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The site with this name.
    pub fn site(&self, name: &str) -> Option<&Site> {
        self.sites.iter().find(|s| s.name == name)
    }

    /// Parent index of every joint, in [`Asd::joints`] order.
    pub fn parents(&self) -> Vec<Option<usize>> {
        self.joints.iter().map(|j| j.parent).collect()
    }

    /// Local transforms of the reference pose, in metres (positions × scale).
    pub fn rest_locals(&self) -> Vec<Rigid> {
        self.joints
            .iter()
            .map(|j| Rigid {
                rotation: j.rotation,
                translation: j.position * self.scale,
            })
            .collect()
    }

    /// World transforms in metres for local rotations given per joint (e.g. a CAS frame's
    /// `rot` values in asd joint order); joints beyond `rotations` keep their reference
    /// rotation. Translations are the constant reference offsets.
    pub fn world_transforms(&self, rotations: &[Quat]) -> Vec<Rigid> {
        let mut locals = self.rest_locals();
        for (local, r) in locals.iter_mut().zip(rotations) {
            local.rotation = *r;
        }
        skinning::world_transforms(&locals, &self.parents())
    }

    /// World transforms of the reference pose, in metres.
    pub fn rest_world(&self) -> Vec<Rigid> {
        skinning::world_transforms(&self.rest_locals(), &self.parents())
    }

    /// World position in metres of a site, given world transforms from
    /// [`Asd::world_transforms`] or [`Asd::rest_world`].
    pub fn site_world_position(&self, world: &[Rigid], site: &Site) -> Option<Vec3> {
        skinning::site_world_position(world, site.joint, site.position * self.scale)
    }

    /// The joint's reference-pose offset from its parent in metres (the constant CAS `trans`).
    pub fn scaled_position(&self, joint: usize) -> Option<Vec3> {
        self.joints.get(joint).map(|j| j.position * self.scale)
    }
}

/// `joint name="LUPA"` or just the tag name.
fn describe(el: &Element) -> String {
    match el.attr("name") {
        Some(n) => format!("{} name=\"{n}\"", el.name),
        None => el.name.clone(),
    }
}

fn numbers<const N: usize>(el: &Element, attr: &str) -> Result<[f32; N], String> {
    let text = el
        .attr(attr)
        .ok_or_else(|| format!("missing attribute {attr}"))?;
    let mut out = [0.0f32; N];
    let mut count = 0usize;
    for token in text.split_whitespace() {
        let value: f32 = token
            .parse()
            .ok()
            .filter(|v: &f32| v.is_finite())
            .ok_or_else(|| format!("{attr}: {token:?} is not a number"))?;
        if let Some(slot) = out.get_mut(count) {
            *slot = value;
        }
        count += 1;
    }
    if count != N {
        return Err(format!(
            "{attr} needs {N} numbers, found {count} in {text:?}"
        ));
    }
    Ok(out)
}

fn vec3_attr(el: &Element, attr: &str) -> Result<Vec3, String> {
    numbers::<3>(el, attr).map(Vec3::from_array)
}

fn quat_attr(el: &Element, attr: &str) -> Result<Quat, String> {
    let [x, y, z, w] = numbers::<4>(el, attr)?;
    Ok(Quat::from_xyzw(x, y, z, w))
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"<?xml version="1.0"?>
<avatarStaticData version="1.0">
  <avatar name="arp-test" version="1.0">
    <skeleton scale="0.5">
      <joint name="ROOT" position="0 0 0" rotation="0 0 0.6 0.8">
        <feature name="T-CC" position="7 0 3" />
        <joint name="SPI1" position="1 0 0" rotation="0 0 0 1">
          <feature name="S-nose-C" position="1 2 3" />
        </joint>
        <joint name="LTHG" position="-1 -2 0" rotation="0 0 0 1"/>
      </joint>
    </skeleton>
  </avatar>
</avatarStaticData>"#;

    #[test]
    fn reads_joints_sites_and_scale() {
        let asd = Asd::parse(GOOD).unwrap();
        assert_eq!(asd.name, "arp-test");
        assert_eq!(asd.scale, 0.5);
        let names: Vec<_> = asd.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, ["ROOT", "SPI1", "LTHG"]);
        assert_eq!(asd.joints[1].parent, Some(0));
        assert_eq!(asd.joints[2].parent, Some(0));
        assert_eq!(asd.joints[0].parent, None);
        assert_eq!(asd.joints[0].rotation, Quat::from_xyzw(0.0, 0.0, 0.6, 0.8));
        let nose = asd.site("S-nose-C").unwrap();
        assert_eq!(nose.joint, 1);
        assert_eq!(nose.position, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(asd.site("T-CC").unwrap().joint, 0);
        assert_eq!(asd.scaled_position(1), Some(Vec3::new(0.5, 0.0, 0.0)));
        // ROOT turns +X into +Y here (0.6, 0.8 is a 73.7° turn about Z): SPI1 at scale 0.5 sits
        // 0.5 m along ROOT's x axis.
        let world = asd.rest_world();
        let root_x = Quat::from_xyzw(0.0, 0.0, 0.6, 0.8) * Vec3::X;
        assert!((world[1].translation - root_x * 0.5).length() < 1e-6);
        let nose = asd
            .site_world_position(&world, asd.site("S-nose-C").unwrap())
            .unwrap();
        let expect = world[1].rotation * Vec3::new(0.5, 1.0, 1.5) + world[1].translation;
        assert!((nose - expect).length() < 1e-6, "{nose} {expect}");
        // A posed frame: SPI1 turned a quarter about X moves the site but not the joint.
        let turn = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        let posed = asd.world_transforms(&[asd.joints[0].rotation, turn]);
        assert!((posed[1].translation - world[1].translation).length() < 1e-6);
        let moved = asd
            .site_world_position(&posed, asd.site("S-nose-C").unwrap())
            .unwrap();
        assert!((moved - nose).length() > 0.1);
    }

    #[test]
    fn wrong_component_count_names_the_joint_and_its_line() {
        let bad = GOOD.replace(
            r#"<joint name="SPI1" position="1 0 0" rotation="0 0 0 1">"#,
            r#"<joint name="SPI1" position="1 0 0" rotation="0 0 1">"#,
        );
        match Asd::parse(&bad).unwrap_err() {
            AsdError::Invalid {
                position,
                element,
                message,
            } => {
                assert_eq!(position, Position { line: 7, column: 9 });
                assert_eq!(element, "joint name=\"SPI1\"");
                assert!(
                    message.contains("rotation needs 4 numbers, found 3"),
                    "{message}"
                );
            }
            other => panic!("unexpected {other:?}"),
        }
    }

    #[test]
    fn bad_number_duplicate_and_missing_parts_are_errors() {
        let bad = GOOD.replace(r#"position="1 2 3""#, r#"position="1 x 3""#);
        let err = Asd::parse(&bad).unwrap_err().to_string();
        assert!(
            err.contains("line 8") && err.contains("S-nose-C") && err.contains("\"x\""),
            "{err}"
        );

        let dup = GOOD.replace(r#"name="LTHG""#, r#"name="SPI1""#);
        let err = Asd::parse(&dup).unwrap_err().to_string();
        assert!(
            err.contains("duplicate joint name \"SPI1\"") && err.contains("line 10"),
            "{err}"
        );

        let no_root = GOOD.replace(r#"name="ROOT""#, r#"name="HIPS""#);
        assert!(
            Asd::parse(&no_root)
                .unwrap_err()
                .to_string()
                .contains("no ROOT joint")
        );

        let no_scale = GOOD.replace(r#"scale="0.5""#, r#"scale="-1""#);
        assert!(
            Asd::parse(&no_scale)
                .unwrap_err()
                .to_string()
                .contains("positive")
        );
    }

    #[test]
    fn malformed_xml_reports_line_and_column() {
        let bad = GOOD.replace("</skeleton>", "</skeletn>");
        match Asd::parse(&bad).unwrap_err() {
            AsdError::Xml(e) => assert_eq!(e.position.line, 12, "{e}"),
            other => panic!("unexpected {other:?}"),
        }
    }
}
