//! The default avatar (avatars/default) is what `import` makes of avatars/default-source/avatar.glb:
//! regenerated here and compared byte for byte; then loaded, validated and checked for the
//! geometry of its sites.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use glam::Vec3;
use signcast_avatar::avatar::Avatar;
use signcast_avatar::import::sites::closest_on_triangle;
use signcast_avatar::import::{self, ImportOptions, Mapping};
use signcast_avatar::{skinning, validate};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load_default() -> Avatar {
    let dir = repo().join("avatars/default");
    Avatar::load(&dir, Some(&repo().join("avatars/COMMON/config.xml"))).unwrap()
}

#[test]
fn regenerated_folder_is_identical() {
    let glb = std::fs::read(repo().join("avatars/default-source/avatar.glb")).unwrap();
    let opts = ImportOptions {
        name: "default".into(),
        mapping: Some(Mapping::MakeHuman),
    };
    let imported = import::from_glb(&glb, &opts).unwrap();
    eprintln!("{:#?}", imported.report);
    if std::env::var_os("SIGNCAST_REGENERATE_DEFAULT").is_some() {
        // The same as `signcast avatar import avatars/default-source/avatar.glb --out
        // avatars/default --name default --mapping makehuman`.
        import::write_folder(&imported, &repo().join("avatars/default")).unwrap();
    }
    let tmp = std::env::temp_dir().join(format!("signcast-import-default-{}", std::process::id()));
    let out = tmp.join("default");
    import::write_folder(&imported, &out).unwrap();
    let committed = repo().join("avatars/default");
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut committed_names: Vec<String> = std::fs::read_dir(&committed)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    committed_names.sort();
    assert_eq!(names, committed_names);
    for n in &names {
        let a = std::fs::read(out.join(n)).unwrap();
        let b = std::fs::read(committed.join(n)).unwrap();
        assert!(
            a == b,
            "{n} differs from avatars/default/{n}: regenerate with `signcast avatar import`"
        );
    }
    std::fs::remove_dir_all(&tmp).unwrap();
    assert_eq!(imported.report.bones, 74);
    assert_eq!(imported.report.sites, 391);
}

#[test]
fn loads_and_validates_without_errors() {
    let avatar = load_default();
    let report = validate(&avatar);
    let errors: Vec<_> = report
        .findings
        .iter()
        .filter(|f| f.severity == signcast_avatar::validate::Severity::Error)
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
    assert_eq!(avatar.asd.joints.len(), 74);
    assert_eq!(avatar.asd.sites.len(), 391);
    // Every standard site is there.
    for s in signcast_avatar::validate::standard_sites() {
        assert!(avatar.site(&s).is_some(), "missing {s}");
    }
    // The mesh morphs named by nonmanuals.xml exist in the mesh.
    let mesh: Vec<&str> = avatar.def.meshes[0]
        .morphs
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    for m in avatar.mesh_morph_names() {
        assert!(mesh.contains(&m), "nonmanuals names {m}, the mesh lacks it");
    }
    assert!(avatar.nonmanuals.entries.len() > 80);
}

fn site(avatar: &Avatar, world: &[skinning::Rigid], name: &str) -> Vec3 {
    let s = avatar.site(name).unwrap_or_else(|| panic!("{name}"));
    avatar.asd.site_world_position(world, s).unwrap()
}

#[test]
fn sites_lie_on_the_skinned_mesh() {
    let avatar = load_default();
    let scale = avatar.asd.scale;
    let rest = skinning::rest_pose(&avatar.def, 0).unwrap();
    let mesh = &avatar.def.meshes[0];
    let tris: Vec<[Vec3; 3]> = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|i| rest.positions[mesh.point_of(i).unwrap() as usize] * scale))
        .collect();
    let world = avatar.asd.rest_world();
    let mut worst = (0.0f32, String::new());
    for s in &avatar.asd.sites {
        let p = avatar.asd.site_world_position(&world, s).unwrap();
        let d = tris
            .iter()
            .map(|[a, b, c]| (closest_on_triangle(p, *a, *b, *c) - p).length())
            .fold(f32::MAX, f32::min);
        if d > worst.0 {
            worst = (d, s.name.clone());
        }
    }
    eprintln!(
        "worst site off the mesh: {} {:.3} mm",
        worst.1,
        worst.0 * 1e3
    );
    assert!(
        worst.0 <= 0.002,
        "{} is {:.2} mm off the mesh",
        worst.1,
        worst.0 * 1e3
    );
}

/// The mirror twin of a site name (`S-ear-L` ↔ `S-ear-R`, `A-LUI` ↔ `A-RUI`, `T-LLC` ↔
/// `T-RRC`), or None for a centre site.
fn twin(name: &str) -> Option<String> {
    let swap = |c: char| match c {
        'L' => 'R',
        'R' => 'L',
        c => c,
    };
    if let Some(rest) = name
        .strip_prefix("S-")
        .or(name.strip_prefix("T-armhang-").map(|_| ""))
    {
        if name.starts_with("T-armhang-") {
            return Some(format!("T-armhang-{}", swap(name.chars().last()?)));
        }
        let (part, pos) = rest.rsplit_once('-')?;
        let pos: String = match pos {
            "L" | "R" | "FL" | "FR" | "BL" | "BR" => pos.chars().map(swap).collect(),
            _ => return None,
        };
        return Some(format!("S-{part}-{pos}"));
    }
    if let Some(rest) = name.strip_prefix("T-") {
        let col: String = rest
            .chars()
            .take_while(|c| *c == 'L' || *c == 'R')
            .collect();
        if col.is_empty() {
            return None;
        }
        let swapped: String = col.chars().map(swap).collect();
        return Some(format!("T-{swapped}{}", &rest[col.len()..]));
    }
    if let Some(rest) = name.strip_prefix("A-") {
        let mut c = rest.chars();
        let side = swap(c.next()?);
        return Some(format!("A-{side}{}", c.as_str()));
    }
    // Hand labels R/U are swapped on the left hand (as in the JASigning avatars), so the
    // mirror of a left R site is a right U site.
    let rest = name.strip_prefix("H-")?;
    let mut c = rest.chars();
    let side = swap(c.next()?);
    let mut tail: String = c.as_str().to_string();
    match tail.pop() {
        Some('R') => tail.push('U'),
        Some('U') => tail.push('R'),
        Some(other) => tail.push(other),
        None => {}
    }
    Some(format!("H-{side}{tail}"))
}

#[test]
fn left_sites_lie_left_of_their_right_twins_and_the_face_is_in_order() {
    let avatar = load_default();
    let world = avatar.asd.rest_world();
    let mut pairs = 0;
    let mut worst_mirror = (0.0f32, String::new());
    for s in &avatar.asd.sites {
        let Some(t) = twin(&s.name) else { continue };
        let is_left = match s.name.as_bytes() {
            [b'S', ..] | [b'T', b'-', b'a', ..] => {
                let pos = s.name.rsplit('-').next().unwrap();
                pos.contains('L')
            }
            [b'T', b'-', c, ..] | [b'A' | b'H', b'-', c, ..] => *c == b'L',
            _ => false,
        };
        if !is_left {
            continue;
        }
        let (l, r) = (site(&avatar, &world, &s.name), site(&avatar, &world, &t));
        assert!(
            l.x > r.x + 0.005,
            "{} x {:.3} not left of {t} x {:.3}",
            s.name,
            l.x,
            r.x
        );
        // Twins mirror each other within 1.5 cm.
        let mirrored = Vec3::new(-r.x, r.y, r.z);
        if (l - mirrored).length() > worst_mirror.0 {
            worst_mirror = ((l - mirrored).length(), s.name.clone());
        }
        assert!(
            (l - mirrored).length() < 0.015,
            "{} vs {t}: {l} {r}",
            s.name
        );
        pairs += 1;
    }
    eprintln!(
        "{pairs} left/right pairs, worst mirror mismatch {:.1} mm ({})",
        worst_mirror.0 * 1e3,
        worst_mirror.1
    );
    assert!(pairs > 160, "{pairs} pairs");
    let y = |n: &str| site(&avatar, &world, n).y;
    assert!(y("S-forehead-C") > y("S-nose-C"));
    assert!(y("S-nose-C") > y("S-upperlip-C"));
    assert!(y("S-upperlip-C") > y("S-lowerlip-C"));
    assert!(y("S-lowerlip-C") > y("S-chin-C"));
    assert!(y("S-headtop-C") > y("S-forehead-C"));
    // The nose sticks out of the face, the back of the skull is behind the ears.
    let z = |n: &str| site(&avatar, &world, n).z;
    assert!(z("S-nose-C") > z("S-eyes-C") && z("S-nose-C") > z("S-lips-C"));
    assert!(z("S-skullback-C") < z("S-ear-L"));
    // Fingertips beyond the last knuckle, palm sites on opposite sides of the hand.
    for side in ["L", "R"] {
        for d in 1..=5 {
            let tip = site(&avatar, &world, &format!("H-{side}{d}-TIP"));
            let j3 = (site(&avatar, &world, &format!("H-{side}{d}-J3-P"))
                + site(&avatar, &world, &format!("H-{side}{d}-J3-D")))
                / 2.0;
            let j2 = (site(&avatar, &world, &format!("H-{side}{d}-J2-P"))
                + site(&avatar, &world, &format!("H-{side}{d}-J2-D")))
                / 2.0;
            assert!((tip - j2).length() > (j3 - j2).length(), "H-{side}{d}-TIP");
        }
    }
}
