//! Reference suite for the avatardef binary: every avatar in `$SIGNCAST_REFERENCE/avatars`
//! is read, written back byte for byte, and its counts checked for sanity and printed.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use signcast_avatar::{avatardef, skinning};
use std::path::PathBuf;

fn reference_defs() -> Option<Vec<(String, PathBuf)>> {
    let Some(root) = std::env::var_os("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping avatardef reference tests");
        return None;
    };
    let dir = PathBuf::from(root).join("avatars");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("reading $SIGNCAST_REFERENCE/avatars") {
        let path = entry.unwrap().path();
        for name in ["avatardef.jarp", "avatardef.arp"] {
            let file = path.join(name);
            if file.is_file() {
                let avatar = path.file_name().unwrap().to_string_lossy().into_owned();
                out.push((avatar, file));
                break;
            }
        }
    }
    out.sort();
    Some(out)
}

#[test]
fn every_reference_avatardef_round_trips_byte_for_byte() {
    let Some(defs) = reference_defs() else { return };
    assert_eq!(defs.len(), 17, "expected the 17 reference avatars");
    for (name, file) in &defs {
        let bytes = std::fs::read(file).unwrap();
        let def = avatardef::read(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let again = avatardef::write(&def);
        assert_eq!(again.len(), bytes.len(), "{name}: written length");
        if let Some(at) = again.iter().zip(&bytes).position(|(a, b)| a != b) {
            panic!("{name}: first differing byte at {at:#x}");
        }
    }
}

#[test]
fn reference_counts_are_sane() {
    let Some(defs) = reference_defs() else { return };
    println!(
        "{:<10} {:>8} {:>6} {:>9} {:>5} {:>6} {:>5} {:>9} {:>8} {:>9} histogram",
        "avatar",
        "vertices",
        "dups",
        "triangles",
        "bones",
        "morphs",
        "parts",
        "max_links",
        "height_m",
        "spread_mm"
    );
    for (name, file) in &defs {
        let def = avatardef::read(&std::fs::read(file).unwrap()).unwrap();
        assert_eq!(def.meshes.len(), 1, "{name}: one mesh");
        let mesh = &def.meshes[0];
        let s = mesh.stats();
        // Rest pose in metres (volume scale): the figure's height, and how far apart the
        // per-link bind positions of one vertex lie (the ARP formula blends them; a single
        // bind position, as glTF has, matches it exactly only where they agree).
        let m = 1.0 / def.units_per_metre();
        let rest = skinning::rest_pose(&def, 0).unwrap();
        let (lo, hi) = rest
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        let height = (hi - lo) * m;
        let world = skinning::bind_world(&def);
        let lookup = skinning::bone_lookup(&def);
        let mut spread = 0f32;
        for (v, vert) in mesh.vertices.iter().enumerate() {
            for l in vert.links.iter().filter(|l| l.weight > 0.0) {
                let w = world[lookup[&avatardef::FourCC::from_name(&l.bone)]];
                spread = spread.max((w.transform_point(l.offset) - rest.positions[v]).length() * m);
            }
        }
        println!(
            "{:<10} {:>8} {:>6} {:>9} {:>5} {:>6} {:>5} {:>9} {:>8.3} {:>9.1} {:?}",
            name,
            s.vertices,
            s.duplicates,
            s.triangles,
            def.skeleton.len(),
            s.morphs,
            s.parts,
            s.max_links,
            height,
            spread * 1000.0,
            &s.link_histogram[1..]
        );
        assert!(
            rest.positions.iter().all(|p| p.is_finite()),
            "{name}: finite rest pose"
        );
        // Skeletons measure 1.93–2.21 m head top to foot end (avatar-files.md §1.2); meshes
        // are shorter or taller (genie has no legs), and the volume scale is within 7% of asd's.
        assert!(
            (1.2..2.5).contains(&height),
            "{name}: rest-pose height {height} m"
        );
        // Facts from arp-format.md, measured independently of this code.
        assert!(
            s.vertices + s.duplicates <= 65_536,
            "{name}: u16 strip indices"
        );
        assert!((1..=4).contains(&s.max_links), "{name}: 1..4 links");
        assert_eq!(s.link_histogram[0], 0, "{name}: no vertex without links");
        assert!(
            (6..=59).contains(&s.parts),
            "{name}: 6..59 components, got {}",
            s.parts
        );
        assert!(
            [66, 74, 77].contains(&def.skeleton.len()),
            "{name}: bone count"
        );
        assert_eq!(
            def.init_pose.len(),
            def.skeleton.len(),
            "{name}: init pose per bone"
        );
        assert!(
            s.triangles > s.vertices,
            "{name}: a closed-ish surface has more triangles than points"
        );
        assert!(
            def.ambient.frames.len() >= 1000,
            "{name}: ~50 s idle animation"
        );
        assert!(
            def.texture.file_name.ends_with(".png"),
            "{name}: texture {}",
            def.texture.file_name
        );
        assert!(!def.texture.is_embedded());
        // Every link bone is a skeleton bone; every vertex's weights sum to 1.
        for (i, v) in mesh.vertices.iter().enumerate() {
            let sum: f32 = v.links.iter().map(|l| l.weight).sum();
            assert!(
                (sum - 1.0).abs() < 1e-4,
                "{name}: vertex {i} weights sum {sum}"
            );
            for l in &v.links {
                assert!(
                    def.skeleton.iter().any(|b| b.name.name() == l.bone),
                    "{name}: vertex {i} links to unknown bone {}",
                    l.bone
                );
            }
        }
        // Parents precede children and the root is ROOT.
        let parents = def.parent_indices();
        assert_eq!(def.skeleton[0].name.name(), "ROOT");
        assert!(parents[0].is_none());
        assert!(
            parents[1..].iter().all(Option::is_some),
            "{name}: every non-root bone has an earlier parent"
        );
        if name == "anna" {
            // arp-format.md §8.4 and §12: anna.obj has 5218 vertices and 9274 triangles;
            // parts: right eye 0–73, three head pieces, left eye 557–630, body from 631.
            assert_eq!(s.vertices, 4649);
            assert_eq!(s.vertices + s.duplicates, 5218);
            assert_eq!(s.triangles, 9274);
            assert_eq!(def.meshes[0].morphs.len(), 51);
            let parts = mesh.parts();
            assert_eq!((parts[0].first_vertex, parts[0].last_vertex), (0, 73));
            assert_eq!(parts[0].bones, vec!["REYE".to_string()]);
        }
    }
}
