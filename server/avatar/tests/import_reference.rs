//! Beyond the reference: JASigning avatars exported to glb with our exporter and imported
//! back; the computed sites are compared with the hand-made ones (both in the bind pose).
//! Needs `SIGNCAST_REFERENCE`; prints the numbers, writes nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stdout)]

use std::path::PathBuf;

use signcast_avatar::asd::Asd;
use signcast_avatar::avatar::Avatar;
use signcast_avatar::avatardef::FourCC;
use signcast_avatar::gltf_export::{self, ExportOptions};
use signcast_avatar::import::{self, ImportOptions, Mapping};
use signcast_avatar::skinning;

fn reference() -> Option<PathBuf> {
    match std::env::var_os("SIGNCAST_REFERENCE") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            println!(
                "SIGNCAST_REFERENCE not set: skipping the import round trip on JASigning avatars"
            );
            None
        }
    }
}

/// (median, p90, worst sites) of the distances in metres between hand-made and computed sites.
fn compare(name: &str) -> (f32, f32, Vec<(f32, String)>) {
    let base = reference().unwrap().join("avatars");
    let avatar = Avatar::load(&base.join(name), Some(&base.join("COMMON/config.xml"))).unwrap();
    let scale = avatar.asd.scale;
    let glb = gltf_export::to_glb(
        &avatar.def,
        Some(&avatar.texture.png),
        &ExportOptions {
            metres_per_unit: Some(scale),
            name: name.into(),
        },
    )
    .unwrap();
    let imported = import::from_glb(
        &glb,
        &ImportOptions {
            name: name.into(),
            mapping: Some(Mapping::Arp),
        },
    )
    .unwrap();
    let ours = Asd::parse(&imported.asd_xml).unwrap();
    let our_world = ours.rest_world();
    // The hand-made sites in the bind pose: owner-local offsets (asd and avatardef share the
    // bone frames) on the avatardef's bind world transforms.
    let bind = skinning::bind_world(&avatar.def);
    let mut d: Vec<(f32, String)> = Vec::new();
    for s in &avatar.asd.sites {
        let owner = &avatar.asd.joints[s.joint].name;
        let Some(bi) = avatar.def.bone_index(FourCC::from_name(owner)) else {
            continue;
        };
        let theirs = bind[bi].transform_point(s.position) * scale;
        let Some(mine) = ours.site(&s.name) else {
            panic!("{name}: {} not computed", s.name);
        };
        let mine = ours.site_world_position(&our_world, mine).unwrap();
        if std::env::var_os("SIGNCAST_IMPORT_DEBUG").is_some() {
            println!("{name} {} ours {mine} theirs {theirs}", s.name);
        }
        d.push(((mine - theirs).length(), s.name.clone()));
    }
    d.sort_by(|a, b| a.0.total_cmp(&b.0));
    let median = d[d.len() / 2].0;
    let p90 = d[d.len() * 9 / 10].0;
    let worst: Vec<(f32, String)> = d.iter().rev().take(8).cloned().collect();
    (median, p90, worst)
}

#[test]
fn computed_sites_are_near_the_hand_made_ones() {
    if reference().is_none() {
        return;
    }
    let mut medians = Vec::new();
    for name in ["anna", "luna", "marc", "carmen", "max", "candy"] {
        let (median, p90, worst) = compare(name);
        let list: Vec<String> = worst
            .iter()
            .map(|(d, n)| format!("{n} {:.1}", d * 100.0))
            .collect();
        println!(
            "{name}: median {:.2} cm, p90 {:.2} cm, worst (cm): {}",
            median * 100.0,
            p90 * 100.0,
            list.join(", ")
        );
        medians.push(median);
    }
    // A loose bound: the layout is right (no site on the wrong body part) on every avatar.
    for m in &medians {
        assert!(*m < 0.04, "median {m}");
    }
}
