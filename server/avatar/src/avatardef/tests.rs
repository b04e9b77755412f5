//! Unit tests on small definitions built in code.

use super::*;
use glam::{Quat, Vec2, Vec3};

fn link(bone: &str, offset: Vec3, weight: f32) -> Link {
    Link {
        bone: bone.into(),
        offset,
        normal: Vec3::Y,
        weight,
        dist: offset.x.max(0.0),
    }
}

fn bone(name: &str, parent: &str, t: Vec3) -> Bone {
    Bone {
        name: FourCC::from_name(name),
        parent: FourCC::from_name(parent),
        translation: t,
        rotation: Quat::from_rotation_z(0.3),
        inv_init_rot_x: Quat::from_xyzw(-0.1, 0.0, 0.0, 0.995),
        length: 2.0,
    }
}

/// Two parts: a quad (points 0–3, point 3 also as seam duplicate 5) and a triangle (point 4),
/// joined into one strip with repeated indices.
pub(super) fn small_def() -> AvatarDef {
    let p = |x: f32, y: f32| Vertex {
        links: vec![link("ROOT", Vec3::new(x, y, 0.0), 1.0)],
    };
    let mut vertices = vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0), p(1.0, 1.0)];
    vertices.push(Vertex {
        links: vec![
            link("ROOT", Vec3::new(5.0, 0.0, 0.0), 0.25),
            link("ARM1", Vec3::new(1.0, 0.5, 0.0), 0.75),
        ],
    });
    let uvs = (0..6)
        .map(|i| Vec2::new(i as f32 / 6.0, 1.0 - i as f32 / 6.0))
        .collect();
    let tr = |name: &str| TrSet {
        bone: FourCC::from_name(name),
        translation: Vec3::new(1.0, 2.0, 3.0),
        rotation: Quat::from_rotation_x(0.5),
    };
    AvatarDef {
        version: VERSION.into(),
        scale: 1.0,
        vol_min: Vec3::new(-1.0, -10.0, -1.0),
        vol_max: Vec3::new(1.0, 8.0, 1.0),
        material_rgb: Vec3::splat(0.75),
        skeleton_y_offset: 0.0,
        meshes: vec![Mesh {
            lod_range: 0.0,
            vertices,
            // Quad 0 1 2 5 (5 = duplicate of 3), joined by repeated indices to triangle 4 3 1.
            strip: vec![0, 1, 2, 5, 5, 4, 4, 4, 3, 1],
            dup_source: vec![3],
            uvs,
            morphs: vec![Morph {
                name: "jawd".into(),
                entries: vec![MorphEntry {
                    vertex: 4,
                    weight: 0.5,
                    offset: Vec3::NEG_Y,
                    normal: Vec3::Z,
                }],
            }],
        }],
        init_pose: vec![tr("ROOT"), tr("ARM1")],
        skeleton: vec![
            bone("ROOT", "", Vec3::ZERO),
            bone("ARM1", "ROOT", Vec3::new(0.0, 2.0, 0.0)),
        ],
        ambient: Ambient {
            fps: 25.0,
            frames: vec![
                AmbientFrame {
                    morphs: vec![MorphAmount {
                        morph: FourCC::from_name("eylc"),
                        amount: 0.5,
                    }],
                    bones: vec![tr("ARM1")],
                },
                AmbientFrame::default(),
            ],
        },
        texture: TextureRef {
            file_name: "skin.png".into(),
            flags: png_flags(),
            embedded: None,
        },
    }
}

fn png_flags() -> [bool; 12] {
    let mut f = [false; 12];
    f[TextureRef::FLAG_PNG] = true;
    f
}

#[test]
fn round_trip_reproduces_model_and_bytes() {
    let def = small_def();
    let bytes = write(&def);
    let back = read(&bytes).unwrap();
    assert_eq!(back, def);
    assert_eq!(write(&back), bytes);
}

#[test]
fn fixed_header_layout() {
    let bytes = write(&small_def());
    assert_eq!(&bytes[..7], &[3, 0, 0, 0, b'3', b'.', b'1']);
    assert_eq!(
        &bytes[0x33..0x37],
        &1i32.to_le_bytes(),
        "mesh count at 0x33"
    );
    // The texture block ends the file: name, then 12 flag bytes.
    assert_eq!(
        &bytes[bytes.len() - 12..],
        &[0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    );
}

#[test]
fn every_truncation_is_an_error_within_the_file() {
    let bytes = write(&small_def());
    for n in 0..bytes.len() {
        match read(&bytes[..n]) {
            Ok(_) => panic!("a {n}-byte prefix was accepted"),
            Err(e) => assert!(
                e.offset <= n,
                "prefix {n}: offset {} beyond the end ({e})",
                e.offset
            ),
        }
    }
}

#[test]
fn truncated_vertex_names_its_section() {
    let bytes = write(&small_def());
    // Header (0x37) + lodRange + point count + vertices 0–3 (44 bytes each) + most of vertex 4
    // (count 2, then 76 of its 80 link bytes: enough to pass the count check).
    let cut = 0x37 + 8 + 4 * 44 + 4 + 76;
    let e = read(&bytes[..cut]).unwrap_err();
    assert_eq!(e.section, "mesh 0, vertex 4, links");
    assert!(matches!(e.kind, ReadErrorKind::Truncated { .. }));
    assert!(e.to_string().contains("mesh 0, vertex 4, links"));
}

#[test]
fn corrupt_bool_is_rejected_at_its_offset() {
    let mut bytes = write(&small_def());
    let at = bytes.len() - 12 + 5;
    bytes[at] = 2;
    let e = read(&bytes).unwrap_err();
    assert_eq!(e.offset, at);
    assert_eq!(e.section, "texture, flag 5");
    assert_eq!(e.kind, ReadErrorKind::BadBool(2));
}

#[test]
fn huge_and_negative_counts_fail_before_allocating() {
    let point_count_at = 0x37 + 4;
    for (value, negative) in [(i32::MAX, false), (0x4000_0000, false), (-1, true)] {
        let mut bytes = write(&small_def());
        bytes[point_count_at..point_count_at + 4].copy_from_slice(&value.to_le_bytes());
        let e = read(&bytes).unwrap_err();
        assert_eq!(e.offset, point_count_at);
        assert_eq!(e.section, "mesh 0, point count");
        if negative {
            assert_eq!(e.kind, ReadErrorKind::NegativeCount(-1));
        } else {
            assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }), "{e}");
        }
    }
    // A mesh count of i32::MAX at 0x33.
    let mut bytes = write(&small_def());
    bytes[0x33..0x37].copy_from_slice(&i32::MAX.to_le_bytes());
    assert!(matches!(
        read(&bytes).unwrap_err().kind,
        ReadErrorKind::CountTooLarge { .. }
    ));
}

#[test]
fn out_of_range_indices_are_errors() {
    let mut def = small_def();
    def.meshes[0].dup_source = vec![5];
    let e = read(&write(&def)).unwrap_err();
    assert_eq!(e.section, "mesh 0, duplicate 0");
    assert_eq!(
        e.kind,
        ReadErrorKind::IndexOutOfRange { index: 5, limit: 5 }
    );

    let mut def = small_def();
    def.meshes[0].strip.push(6);
    let e = read(&write(&def)).unwrap_err();
    assert_eq!(e.section, "mesh 0, strip index 10");

    let mut def = small_def();
    def.meshes[0].morphs[0].entries[0].vertex = 9;
    let e = read(&write(&def)).unwrap_err();
    assert!(
        e.section.starts_with("mesh 0, morph 0 (\"jawd\"), entry 0"),
        "{}",
        e.section
    );

    let mut def = small_def();
    def.meshes[0].uvs.pop();
    assert!(matches!(
        read(&write(&def)).unwrap_err().kind,
        ReadErrorKind::UvCountMismatch {
            found: 5,
            expected: 6
        }
    ));
}

#[test]
fn other_versions_and_trailing_bytes_are_rejected() {
    let mut def = small_def();
    def.version = "2.2".into();
    assert_eq!(
        read(&write(&def)).unwrap_err().kind,
        ReadErrorKind::UnsupportedVersion("2.2".into())
    );
    let mut bytes = write(&small_def());
    let end = bytes.len();
    bytes.push(0);
    let e = read(&bytes).unwrap_err();
    assert_eq!((e.offset, e.kind), (end, ReadErrorKind::TrailingBytes(1)));
}

#[test]
fn empty_ambient_and_embedded_png_round_trip() {
    let mut def = small_def();
    def.ambient = Ambient::default();
    def.texture.flags[TextureRef::FLAG_EMBEDDED] = true;
    def.texture.embedded = Some(EmbeddedImage::Png(vec![0x89, b'P', b'N', b'G']));
    let bytes = write(&def);
    assert_eq!(read(&bytes).unwrap(), def);
    // JIB: the raw rest of the file.
    def.texture.flags[TextureRef::FLAG_PNG] = false;
    def.texture.flags[TextureRef::FLAG_JIB] = true;
    def.texture.embedded = Some(EmbeddedImage::JibRaw(vec![1, 2, 3, 4, 5]));
    assert_eq!(read(&write(&def)).unwrap(), def);
}

#[test]
fn four_cc_names() {
    assert_eq!(FourCC::from_name("th").0, [b't', b'h', 0, 0]);
    assert_eq!(FourCC::from_name("HEADX").name(), "HEAD");
    assert!(FourCC::from_name("").is_none());
}

#[test]
fn triangles_skip_degenerates_and_alternate_winding() {
    let mesh = &small_def().meshes[0];
    // Windows: 0 1 2 | 1 2 5 | 2 5 5 x | 5 5 4 x | 5 4 4 x | 4 4 4 x | 4 4 3 x | 4 3 1.
    let tris = mesh.triangles();
    assert_eq!(tris, vec![[0, 1, 2], [2, 1, 5], [3, 4, 1]]);
}

#[test]
fn parts_follow_connectivity_through_seam_duplicates() {
    let mut mesh = small_def().meshes.remove(0);
    // Make point 4 its own part: a triangle of 4 and two new points 6 and 7.
    let p = |x: f32| Vertex {
        links: vec![link("ARM1", Vec3::new(x, 0.0, 0.0), 1.0)],
    };
    mesh.vertices.push(p(6.0));
    mesh.vertices.push(p(7.0));
    // GL list: points 0..=6, duplicate 7 → point 3.
    mesh.dup_source = vec![3];
    mesh.uvs = vec![Vec2::ZERO; 8];
    mesh.strip = vec![0, 1, 2, 7, 7, 4, 4, 5, 6];
    let parts = mesh.parts();
    assert_eq!(parts.len(), 2);
    assert_eq!(
        (
            parts[0].first_vertex,
            parts[0].last_vertex,
            parts[0].vertex_count
        ),
        (0, 3, 4)
    );
    assert_eq!(parts[0].triangle_count, 2);
    assert!(parts[0].contiguous);
    assert_eq!(parts[0].bones, vec!["ROOT".to_string()]);
    assert_eq!(
        (
            parts[1].first_vertex,
            parts[1].vertex_count,
            parts[1].triangle_count
        ),
        (4, 3, 1)
    );
    assert_eq!(parts[1].bones, vec!["ARM1".to_string(), "ROOT".to_string()]);
    let s = mesh.stats();
    assert_eq!(
        (
            s.vertices,
            s.duplicates,
            s.triangles,
            s.parts,
            s.unreferenced_vertices
        ),
        (7, 1, 3, 2, 0)
    );
    assert_eq!((s.max_links, s.link_histogram.clone()), (2, vec![0, 6, 1]));
}
