//! A small avatar skeleton built in code, for examples and tests that must not depend on
//! JASigning's files: a spine, a head with a few face sites, two arms whose hands point along
//! their local +X with an index finger and a thumb.

use glam::{Quat, Vec3};
use signcast_avatar::asd::{Asd, Joint, Site};

use crate::skeleton::Skeleton;

/// The tiny skeleton (metres; arm 0.3 + 0.28 long, shoulders 0.36 apart).
#[allow(clippy::expect_used)]
pub fn tiny_skeleton() -> Skeleton {
    Skeleton::from_asd(&tiny_asd()).expect("the built-in test skeleton is valid")
}

/// The `asd.xml` model of [`tiny_skeleton`].
pub fn tiny_asd() -> Asd {
    let mut joints: Vec<Joint> = Vec::new();
    let mut sites: Vec<Site> = Vec::new();
    let mut add = |name: &str, parent: Option<usize>, position: Vec3, rotation: Quat| -> usize {
        joints.push(Joint {
            name: name.into(),
            parent,
            position,
            rotation,
        });
        joints.len() - 1
    };
    let root = add("ROOT", None, Vec3::ZERO, Quat::IDENTITY);
    let spine = add(
        "SPI3",
        Some(root),
        Vec3::new(0.0, 0.35, 0.0),
        Quat::IDENTITY,
    );
    let head = add(
        "HEAD",
        Some(spine),
        Vec3::new(0.0, 0.2, 0.0),
        Quat::IDENTITY,
    );
    let mut arm_sites = Vec::new();
    for (c, sx) in [('R', -1.0_f32), ('L', 1.0)] {
        let clr = add(
            &format!("{c}CLR"),
            Some(spine),
            Vec3::new(sx * 0.02, 0.0, 0.0),
            Quat::IDENTITY,
        );
        let upa = add(
            &format!("{c}UPA"),
            Some(clr),
            Vec3::new(sx * 0.16, 0.0, 0.0),
            Quat::IDENTITY,
        );
        // Elbow bent forwards in the bind pose, as in most JASigning avatars.
        let lra = add(
            &format!("{c}LRA"),
            Some(upa),
            Vec3::new(0.0, -0.3, 0.0),
            Quat::IDENTITY,
        );
        let wri = add(
            &format!("{c}WRI"),
            Some(lra),
            Vec3::new(0.0, 0.0, 0.28),
            Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2),
        );
        // In the wrist frame +X points along the fingers, −Y out of the palm.
        let if1 = add(
            &format!("{c}IF1"),
            Some(wri),
            Vec3::new(0.09, 0.0, 0.0),
            Quat::IDENTITY,
        );
        let if2 = add(
            &format!("{c}IF2"),
            Some(if1),
            Vec3::new(0.04, 0.0, 0.0),
            Quat::IDENTITY,
        );
        let if3 = add(
            &format!("{c}IF3"),
            Some(if2),
            Vec3::new(0.03, 0.0, 0.0),
            Quat::IDENTITY,
        );
        let th1 = add(
            &format!("{c}TH1"),
            Some(wri),
            Vec3::new(0.03, -0.01, -sx * 0.03),
            Quat::IDENTITY,
        );
        let th2 = add(
            &format!("{c}TH2"),
            Some(th1),
            Vec3::new(0.04, 0.0, 0.0),
            Quat::IDENTITY,
        );
        // The outer face of the lower arm, half way along it.
        arm_sites.push((format!("A-{c}LO"), lra, Vec3::new(sx * 0.03, 0.0, 0.14)));
        arm_sites.push((format!("H-{c}P"), wri, Vec3::new(0.05, -0.02, 0.0)));
        arm_sites.push((format!("H-{c}D"), wri, Vec3::new(0.05, 0.02, 0.0)));
        // The thumb and little-finger edges of the hand.
        arm_sites.push((format!("H-{c}R"), wri, Vec3::new(0.05, 0.0, -sx * 0.04)));
        arm_sites.push((format!("H-{c}U"), wri, Vec3::new(0.05, 0.0, sx * 0.04)));
        arm_sites.push((format!("H-{c}2-TIP"), if3, Vec3::new(0.02, 0.0, 0.0)));
        arm_sites.push((format!("H-{c}1-TIP"), th2, Vec3::new(0.03, 0.0, 0.0)));
    }
    for (name, joint, position) in arm_sites {
        sites.push(Site {
            name,
            joint,
            position,
        });
    }
    for (name, joint, p) in [
        ("T-CC", root, Vec3::new(0.0, 0.3, 0.12)),
        ("T-RC", root, Vec3::new(-0.09, 0.3, 0.11)),
        ("T-LC", root, Vec3::new(0.09, 0.3, 0.11)),
        ("S-chin-C", head, Vec3::new(0.0, 0.05, 0.1)),
        ("S-nose-C", head, Vec3::new(0.0, 0.12, 0.11)),
        ("S-forehead-C", head, Vec3::new(0.0, 0.18, 0.1)),
        ("S-forehead-R", head, Vec3::new(-0.025, 0.18, 0.095)),
        ("S-ear-L", head, Vec3::new(0.08, 0.12, 0.0)),
        ("S-ear-R", head, Vec3::new(-0.08, 0.12, 0.0)),
        ("S-headtop-C", head, Vec3::new(0.0, 0.25, 0.0)),
    ] {
        sites.push(Site {
            name: name.into(),
            joint,
            position: p,
        });
    }
    Asd {
        name: "tiny".into(),
        version: "1".into(),
        scale: 1.0,
        joints,
        sites,
    }
}
