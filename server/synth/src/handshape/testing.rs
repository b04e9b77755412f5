//! A small hand built in code, for tests and examples: a skeleton with both hands (wrist,
//! metacarpals, digits) and hand tables shaped like config.xml's (values of our own).

use glam::{Quat, Vec3};
use signcast_avatar::asd::{Asd, Joint};
use signcast_avatar::config::{Bends, FingerLimits, HandTables, Handshape, HandshapeClass};

fn bends(v: &[f32]) -> Bends {
    Bends(v.to_vec())
}

/// Hand tables with every base form, the fist / flat / splay / pinch / cee classes and
/// limits of about a right angle per joint.
pub fn tables() -> HandTables {
    let hs = |name: &str, class: &str, ext: &[u8], special: &[f32], ordinary: &[f32]| Handshape {
        name: name.into(),
        class: class.into(),
        extended_fingers: ext.to_vec(),
        special_bends: bends(special),
        ordinary_bends: bends(ordinary),
    };
    let fist = [4.0, 4.0, 4.0, 0.0];
    let zero = [0.0, 0.0, 0.0, 0.0];
    let handshapes = vec![
        hs("fist", "fist", &[], &zero, &fist),
        hs("flat", "flat", &[2, 3, 4, 5], &zero, &zero),
        hs("finger2", "fist", &[2], &zero, &fist),
        hs("finger23", "fist", &[2, 3], &zero, &fist),
        hs(
            "finger23spread",
            "splay",
            &[2, 3],
            &[0.0, 0.0, 0.0, 4.0],
            &fist,
        ),
        hs(
            "finger2345",
            "splay",
            &[2, 3, 4, 5],
            &[0.0, 0.0, 0.0, 4.0],
            &fist,
        ),
        hs(
            "pinchall",
            "pinchall",
            &[1, 2, 3, 4, 5],
            &[2.5, 2.0, 1.0, 0.0],
            &fist,
        ),
        hs("pinch12", "pinch12", &[1, 2], &[2.5, 2.0, 1.0, 0.0], &fist),
        hs(
            "pinch12open",
            "pinch12",
            &[1, 2],
            &[2.5, 2.0, 1.0, 0.0],
            &[0.0, 1.0, 0.5, 4.0],
        ),
        hs(
            "ceeall",
            "ceeall",
            &[1, 2, 3, 4, 5],
            &[1.0, 2.0, 2.0, 0.0],
            &fist,
        ),
        hs("cee12", "cee12", &[1, 2], &[1.0, 2.0, 2.0, 0.0], &fist),
        hs(
            "cee12open",
            "cee12",
            &[1, 2],
            &[1.0, 2.0, 2.0, 0.0],
            &[0.0, 1.0, 0.5, 0.0],
        ),
    ];
    let modifiers3: [(&str, &[f32]); 7] = [
        ("straight", &[0.0, 0.0, 0.0]),
        ("bent", &[4.0, 0.0, 0.0]),
        ("round", &[2.0, 2.0, 2.0]),
        ("hooked", &[0.0, 4.0, 4.0]),
        ("dblbent", &[4.0, 4.0, 0.0]),
        ("dblhooked", &[4.0, 4.0, 4.0]),
        ("halfbent", &[2.0, 0.0, 0.0]),
    ];
    let thumbs: [(&str, &[f32]); 4] = [
        ("alongside", &[-1.0, 1.5, 3.0, 1.5, 0.0]),
        ("out", &[-0.5, 2.5, 2.5, 0.0, 0.0]),
        ("across", &[3.0, 1.0, 1.5, 1.5, 1.5]),
        ("opposed", &[4.0, 2.0, 2.5, -1.0, -0.5]),
    ];
    let class = |name: &str, spread: Option<f32>, thumb: Option<&[f32]>, bent: Option<&[f32]>| {
        let mut entries: Vec<(String, Bends)> = modifiers3
            .iter()
            .map(|(k, v)| {
                let mut v = v.to_vec();
                if let Some(s) = spread {
                    v.push(s);
                }
                ((*k).to_string(), bends(&v))
            })
            .collect();
        for (k, v) in thumbs {
            entries.push((k.to_string(), bends(thumb.unwrap_or(v))));
        }
        if let Some(b) = bent {
            entries.push(("thumbbent".into(), bends(b)));
        }
        HandshapeClass {
            name: name.into(),
            entries,
        }
    };
    let pinch_thumb: &[f32] = &[4.0, 3.0, 3.5, 1.0, 2.0];
    let cee_thumb: &[f32] = &[4.0, 2.0, 4.0, 0.5, 0.5];
    let classes = vec![
        class("fist", None, None, None),
        class("flat", None, None, None),
        class("splay", Some(4.0), None, None),
        class(
            "pinchall",
            Some(0.0),
            Some(pinch_thumb),
            Some(&[4.0, 1.5, 3.5, 0.0, -1.0]),
        ),
        class(
            "pinch12",
            Some(0.0),
            Some(pinch_thumb),
            Some(&[4.0, 1.5, 3.5, 0.0, -1.0]),
        ),
        class(
            "ceeall",
            Some(0.0),
            Some(cee_thumb),
            Some(&[4.0, 1.5, 3.5, 0.0, -0.5]),
        ),
        class(
            "cee12",
            Some(0.0),
            Some(cee_thumb),
            Some(&[4.0, 1.5, 3.5, 0.0, -0.5]),
        ),
    ];
    let lim = |digit: u8, min: f32, max: f32, flat: f32, fist: f32, twist: f32| FingerLimits {
        digit,
        base: 1.6,
        midjoint: 1.8,
        endjoint: 1.4,
        basezero: 0.0,
        midjointzero: 0.0,
        endjointzero: 0.0,
        minsplay: min,
        maxsplay: max,
        flatsplay: Some(flat),
        fistsplay: Some(fist),
        fisttwist: Some(twist),
    };
    let finger_limits = vec![
        FingerLimits {
            base: 1.6,
            midjoint: 1.6,
            endjoint: 1.6,
            flatsplay: None,
            fistsplay: None,
            fisttwist: None,
            ..lim(1, 0.0, 1.6, 0.0, 0.0, 0.0)
        },
        lim(2, -0.4, 0.4, -0.1, -0.1, 0.1),
        lim(3, -0.3, 0.1, 0.0, 0.0, 0.0),
        lim(4, -0.5, 0.1, 0.05, 0.05, 0.0),
        lim(5, -0.6, 0.2, 0.1, 0.15, -0.2),
    ];
    let incremental_thumb_bending = [
        ("straight", [0.0, 0.0, 0.0, 0.0, 0.0]),
        ("bent", [0.0, 0.0, 0.0, 2.0, 0.0]),
        ("round", [0.0, 0.0, 0.0, 1.0, 1.0]),
        ("hooked", [0.0, 0.0, 0.0, 0.0, 1.5]),
        ("dblbent", [0.0, 0.0, 0.0, 2.0, 1.0]),
        ("dblhooked", [0.0, 0.0, 0.0, 2.0, 2.0]),
        ("halfbent", [0.0, 0.0, 0.0, 0.5, 0.5]),
    ]
    .iter()
    .map(|(k, v)| ((*k).to_string(), bends(v)))
    .collect();
    let special_cases = [
        ("FistAroundThumb_thumb", vec![3.0, 0.5, 2.0, 2.0, 1.5]),
        ("FistAroundThumb_fingers", vec![3.5, 3.5, 3.5, 0.0]),
        ("Thumbbetween23Fist_thumb", vec![3.5, 2.0, 3.0, 2.5, -0.5]),
        ("Thumbbetween23Fist_index", vec![2.5, 4.0, 2.0, 0.0]),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), Bends(v)))
    .collect();
    HandTables {
        handshapes,
        classes,
        finger_limits,
        incremental_thumb_bending,
        cee_slack: -0.8,
        cee_tight: 0.6,
        special_cases,
    }
}

/// A skeleton of two hands hanging from a root: wrist, thumb (TH1–3) and four fingers with
/// metacarpals, all bones along +X, the thumb on the wrist's +Z side (right hand) and the
/// palm on +Y; the left hand the mirror image (palm on −Y). File units are centimetres.
pub fn skeleton() -> Asd {
    let mut joints = vec![Joint {
        name: "ROOT".into(),
        parent: None,
        position: Vec3::ZERO,
        rotation: Quat::IDENTITY,
    }];
    for side in ['R', 'L'] {
        let mirror = |v: Vec3| {
            if side == 'L' {
                Vec3::new(v.x, -v.y, v.z)
            } else {
                v
            }
        };
        let mirror_q = |q: Quat| {
            if side == 'L' {
                Quat::from_xyzw(-q.x, q.y, -q.z, q.w)
            } else {
                q
            }
        };
        let mut add = |name: String, parent: usize, pos: Vec3, rot: Quat| -> usize {
            joints.push(Joint {
                name,
                parent: Some(parent),
                position: mirror(pos),
                rotation: mirror_q(rot),
            });
            joints.len() - 1
        };
        let x = if side == 'R' { -20.0 } else { 20.0 };
        let wrist = add(
            format!("{side}WRI"),
            0,
            Vec3::new(x, 0.0, 0.0),
            Quat::IDENTITY,
        );
        // Thumb base pointing 45° towards the thumb side, slightly towards the palm.
        let th_rot = Quat::from_rotation_y(-0.8) * Quat::from_rotation_z(0.2);
        let th1 = add(
            format!("{side}TH1"),
            wrist,
            Vec3::new(0.5, 0.3, 0.6),
            th_rot,
        );
        let th2 = add(
            format!("{side}TH2"),
            th1,
            Vec3::new(3.5, 0.0, 0.0),
            Quat::from_rotation_z(0.03),
        );
        let th3 = add(
            format!("{side}TH3"),
            th2,
            Vec3::new(3.0, 0.0, 0.0),
            Quat::from_rotation_z(0.05),
        );
        add(
            format!("{side}THE"),
            th3,
            Vec3::new(2.5, 0.0, 0.0),
            Quat::IDENTITY,
        );
        let fingers = [
            ("IF", 0.9, 0.12, 8.0),
            ("MF", 0.3, 0.0, 8.5),
            ("RF", -0.3, -0.1, 8.0),
            ("PF", -0.9, -0.2, 7.0),
        ];
        for (k, (code, z, spread, len)) in fingers.iter().enumerate() {
            let mc = add(
                format!("{side}MC{}", k + 2),
                wrist,
                Vec3::new(1.0, 0.1 * k as f32, *z),
                Quat::from_rotation_y(-spread),
            );
            let f1 = add(
                format!("{side}{code}1"),
                mc,
                Vec3::new(*len, 0.0, 0.0),
                Quat::from_rotation_y(spread * 0.5),
            );
            let f2 = add(
                format!("{side}{code}2"),
                f1,
                Vec3::new(4.0, 0.0, 0.0),
                Quat::IDENTITY,
            );
            let f3 = add(
                format!("{side}{code}3"),
                f2,
                Vec3::new(2.5, 0.0, 0.0),
                Quat::IDENTITY,
            );
            add(
                format!("{side}{code}E"),
                f3,
                Vec3::new(2.0, 0.0, 0.0),
                Quat::IDENTITY,
            );
        }
    }
    Asd {
        name: "test-hands".into(),
        version: "1.0".into(),
        scale: 0.01,
        joints,
        sites: Vec::new(),
    }
}
