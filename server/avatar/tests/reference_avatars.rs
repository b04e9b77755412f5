//! The 17 JASigning avatars in `$SIGNCAST_REFERENCE/avatars`: all load, counts are plausible,
//! validation finds no errors, and anna's CAS morph order matches Animgen's output.
//! Skipped (with a message) when `SIGNCAST_REFERENCE` is not set.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::Read;
use std::path::PathBuf;

use signcast_avatar::avatar::Avatar;
use signcast_avatar::nonmanuals::NonmanualKind;
use signcast_avatar::validate::{self, Severity};

const AVATARS: [&str; 17] = [
    "anna", "bahia", "beatrice", "candy", "carmen", "darshan", "dino", "dinoex", "dinototo",
    "genie", "luna", "marc", "max", "monkey", "otis", "robotboy", "siggi",
];

fn reference() -> Option<PathBuf> {
    match std::env::var_os("SIGNCAST_REFERENCE") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            println!("SIGNCAST_REFERENCE not set: skipping the reference avatar tests");
            None
        }
    }
}

#[test]
fn all_seventeen_load_with_plausible_counts_and_validate_without_errors() {
    let Some(root) = reference() else { return };
    let avatars = root.join("avatars");
    println!(
        "{:<9} {:>6} {:>5} {:>6} {:>5} {:>6} {:>6} {:>5} {:>6} {:>9}  warnings",
        "avatar", "verts", "dups", "tris", "parts", "bones", "joints", "sites", "morphs", "texture"
    );
    let mut failures = Vec::new();
    for name in AVATARS {
        let av = Avatar::load(&avatars.join(name), None).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mesh = av.def.main_mesh().unwrap();
        let stats = mesh.stats();
        let report = validate::validate(&av);
        let warnings: Vec<String> = report
            .findings
            .iter()
            .filter(|f| f.severity == Severity::Warning)
            .map(|f| format!("{}={}", f.code, f.count))
            .collect();
        println!(
            "{:<9} {:>6} {:>5} {:>6} {:>5} {:>6} {:>6} {:>5} {:>6} {:>4}x{:<4}  {}",
            name,
            stats.vertices,
            stats.duplicates,
            stats.triangles,
            stats.parts,
            av.def.skeleton.len(),
            av.asd.joints.len(),
            av.asd.sites.len(),
            stats.morphs,
            av.texture.width,
            av.texture.height,
            warnings.join(" ")
        );
        for e in report
            .findings
            .iter()
            .filter(|f| f.severity == Severity::Error)
        {
            failures.push(format!("{name}: {} ({})", e.message, e.code));
        }

        assert_eq!(av.name, name);
        assert!(
            (3000..=10_000).contains(&stats.vertices),
            "{name}: {stats:?}"
        );
        assert!(stats.triangles > stats.vertices, "{name}: {stats:?}");
        assert!((6..=60).contains(&stats.parts), "{name}: {stats:?}");
        assert!((1..=4).contains(&stats.max_links), "{name}");
        assert!(
            [66, 74].contains(&av.asd.joints.len()),
            "{name}: {}",
            av.asd.joints.len()
        );
        assert!([389, 391].contains(&av.asd.sites.len()), "{name}");
        assert!(
            (0.02..0.11).contains(&av.asd.scale),
            "{name}: {}",
            av.asd.scale
        );
        // Every avatar defines the same 237 entries with 66 names (51 morphs, 15 pseudomorphs).
        assert_eq!(av.nonmanuals.entries.len(), 237, "{name}");
        assert_eq!(av.nonmanuals.count(NonmanualKind::Sampa), 29, "{name}");
        assert_eq!(
            av.nonmanuals.count(NonmanualKind::MouthGesture),
            79,
            "{name}"
        );
        assert_eq!(av.cas_morph_ids().len(), 51, "{name}");
        assert!(
            av.nonmanuals.warnings.is_empty(),
            "{name}: {:?}",
            av.nonmanuals.warnings
        );
        // The merge brings COMMON's sections in; the avatar's own values win.
        assert_eq!(av.config.gesture_timing.std_move, 0.27, "{name}");
        assert_eq!(
            av.config.body_constraints.forearm_twist_ratio, 0.0,
            "{name}"
        );
        assert_eq!(av.config.hands.handshapes.len(), 12, "{name}");
        assert_eq!(av.config.controllers.len(), 6, "{name}");
        assert_eq!(av.config.elbow_directions.right[1], 80.0, "{name}");
        let twisting = av.config.oscillation("wrist_waggling/twisting").unwrap();
        assert_eq!(twisting.numcycles, 3.0, "{name}");
        let circle = av
            .config
            .size_factor("gesturegeometry/circle_radii", "small")
            .unwrap();
        assert_eq!(circle, 0.2, "{name}");
        let nearbelly = if name == "marc" { 0.45 } else { 0.3 };
        assert_eq!(av.config.signing_space.nearbelly, nearbelly, "{name}");
        for site in av.asd.sites.iter() {
            assert!(site.joint < av.asd.joints.len());
        }
        assert!(av.bone_index("HEAD").is_some() && av.site("S-nose-C").is_some());
    }
    assert!(
        failures.is_empty(),
        "validation errors:\n{}",
        failures.join("\n")
    );
}

#[test]
fn anna_has_every_standard_site_on_the_expected_joints() {
    let Some(root) = reference() else { return };
    let av = Avatar::load(&root.join("avatars/anna"), None).unwrap();
    let standard = validate::standard_sites();
    assert_eq!(standard.len(), 391);
    let names: Vec<&str> = av.asd.sites.iter().map(|s| s.name.as_str()).collect();
    for s in &standard {
        assert!(names.contains(&s.as_str()), "standard site {s} not in anna");
    }
    let owner = |site: &str| &av.asd.joints[av.site(site).unwrap().joint].name;
    assert_eq!(owner("S-nose-C"), "HEAD");
    assert_eq!(owner("T-CC"), "ROOT");
    assert_eq!(owner("H-R2-TIP"), "RIF3");
    assert_eq!(owner("A-LST"), "LCLR");
    // Spine offsets × scale are the CAS trans values (avatar-files.md §1.2).
    let spi2 = av
        .asd
        .scaled_position(av.joint_index("SPI2").unwrap())
        .unwrap();
    assert!((spi2.x - 0.15113).abs() < 1e-4, "{spi2}");
}

#[test]
fn anna_cas_morph_order_matches_animgen_output() {
    let Some(root) = reference() else { return };
    let av = Avatar::load(&root.join("avatars/anna"), None).unwrap();
    let cas_dir = root.join("corpus/cas-anna");
    let mut files: Vec<_> = std::fs::read_dir(&cas_dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".cas.json.gz"))
        .collect();
    files.sort();
    let file = files.first().expect("a CAS file");
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(file).unwrap())
        .read_to_string(&mut text)
        .unwrap();
    let cas: serde_json::Value = serde_json::from_str(&text).unwrap();
    let frame0 = &cas[0]["frames"][0];
    let morphs: Vec<&str> = frame0["morphs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id4cc"].as_str().unwrap())
        .collect();
    assert_eq!(av.cas_morph_ids(), morphs, "{}", file.display());
    let bones: Vec<&str> = frame0["bones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["id4cc"].as_str().unwrap())
        .collect();
    let joints: Vec<&str> = av.asd.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(joints, bones, "asd joint order is the CAS bone order");
}

#[test]
fn merged_config_writes_back_and_reloads_with_the_same_values() {
    let Some(root) = reference() else { return };
    for name in ["anna", "candy", "luna"] {
        let av = Avatar::load(&root.join("avatars").join(name), None).unwrap();
        let text = av.config.to_xml();
        let again = signcast_avatar::config::Config::parse(&text, "<config/>").unwrap();
        assert_eq!(again.gesture_timing, av.config.gesture_timing, "{name}");
        assert_eq!(again.body_constraints, av.config.body_constraints, "{name}");
        assert_eq!(again.hands, av.config.hands, "{name}");
        assert_eq!(again.trajectories, av.config.trajectories, "{name}");
        assert_eq!(
            again.tree.children.len(),
            av.config.tree.children.len(),
            "{name}"
        );
        assert!(again.wait_gesture().is_some());
    }
    // anna's own pinch values win over COMMON's; candy gets the six handshapes it lacks.
    let anna = Avatar::load(&root.join("avatars/anna"), None).unwrap();
    let pinchall = anna.config.hands.handshape("pinchall").unwrap();
    assert_eq!(pinchall.special_bends.0, [2.7, 2.0, 1.0, 0.0]);
    let candy = Avatar::load(&root.join("avatars/candy"), None).unwrap();
    let fist = candy.config.hands.handshape("fist").unwrap();
    assert_eq!(fist.ordinary_bends.0, [4.0, 4.0, 4.0, 0.0]);
    assert_eq!(candy.config.hands.handshapes.len(), 12);
}

#[test]
fn anna_site_world_positions_match_the_spec_table() {
    let Some(root) = reference() else { return };
    let av = Avatar::load(&root.join("avatars/anna"), None).unwrap();
    // features_anna.tsv: name, owner, file position, world position in metres (4 decimals).
    // The spec folder sits next to the reference folder in /work/shared.
    let table = std::fs::read_to_string(root.join("../spec/features_anna.tsv"));
    let Ok(table) = table else {
        println!("features_anna.tsv not found: skipping");
        return;
    };
    let world = av.asd.rest_world();
    let mut checked = 0;
    for line in table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("feature"))
    {
        let cols: Vec<&str> = line.split('\t').collect();
        let [name, owner, _, _, _, x, y, z] = cols[..] else {
            continue;
        };
        let site = av.site(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(av.asd.joints[site.joint].name, owner, "{name}");
        let p = av.asd.site_world_position(&world, site).unwrap();
        let want = glam::Vec3::new(x.parse().unwrap(), y.parse().unwrap(), z.parse().unwrap());
        assert!(
            (p - want).abs().max_element() < 2e-4,
            "{name}: {p} vs {want}"
        );
        checked += 1;
    }
    assert_eq!(checked, 391);
    assert_eq!(
        av.site_rest_position("S-nose-C"),
        av.asd
            .site_world_position(&world, av.site("S-nose-C").unwrap())
    );
}
