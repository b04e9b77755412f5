//! Validation against the signing-avatar requirements: mesh parts, size and skinning limits,
//! bone naming, the joints and sites synthesis needs (avatar-files.md §4), morphs, texture.
//!
//! Problems that make an avatar unusable are errors. Quirks that the 17 JASigning avatars
//! have and that the players tolerate (zero-weight links, a bone repeated in one vertex, zero
//! normals, morphs named in nonmanuals.xml but absent from the mesh) are warnings with counts.

use std::collections::{BTreeSet, HashSet};

use crate::asd::Asd;
use crate::avatar::Avatar;
use crate::avatardef::{AvatarDef, FourCC};
use crate::nonmanuals::Nonmanuals;
use crate::texture::Texture;

/// Most real vertices a signing avatar may have.
pub const MAX_VERTICES: usize = 10_000;
/// Most bone links on one vertex.
pub const MAX_LINKS: usize = 4;
/// Smallest texture side.
pub const MIN_TEXTURE_SIDE: u32 = 1024;
/// Tolerance on the sum of a vertex's weights.
pub const WEIGHT_SUM_TOLERANCE: f32 = 1e-3;

/// Joints without which the reference engine refuses to animate (§4: "Cannot find joint").
pub const REQUIRED_JOINTS: [&str; 42] = [
    "ROOT", "HEAD", "LEYE", "REYE", "LCLR", "RCLR", "LUPA", "RUPA", "LLRA", "RLRA", "LWRI", "RWRI",
    "LTH1", "LTH2", "LTH3", "LIF1", "LIF2", "LIF3", "LMF1", "LMF2", "LMF3", "LRF1", "LRF2", "LRF3",
    "LPF1", "LPF2", "LPF3", "RTH1", "RTH2", "RTH3", "RIF1", "RIF2", "RIF3", "RMF1", "RMF2", "RMF3",
    "RRF1", "RRF2", "RRF3", "RPF1", "RPF2", "RPF3",
];

/// Joints the head, body and shoulder nonmanuals rotate; without them those come out
/// differently (§4), so their absence is a warning.
pub const OPTIONAL_JOINTS: [&str; 4] = ["SPI1", "SPI2", "SPI3", "NEC1"];

/// Sites without which the reference engine refuses to build the avatar (§4): 47 face points
/// and the ten fingertips.
pub const REQUIRED_SITES: [&str; 57] = [
    "S-headtop-C",
    "S-headtop-F",
    "S-headtop-FL",
    "S-headtop-L",
    "S-headtop-BL",
    "S-headtop-B",
    "S-headtop-BR",
    "S-headtop-R",
    "S-headtop-FR",
    "S-forehead-C",
    "S-forehead-L",
    "S-forehead-R",
    "S-eyes-L",
    "S-eyes-R",
    "S-eyes-C",
    "S-nose-C",
    "S-nose-L",
    "S-nose-R",
    "S-lips-R",
    "S-upperlip-C",
    "S-upperlip-L",
    "S-upperlip-R",
    "S-lowerlip-C",
    "S-lowerlip-L",
    "S-lowerlip-R",
    "S-chin-C",
    "S-chin-L",
    "S-chin-R",
    "S-underchin-C",
    "S-ear-L",
    "S-ear-R",
    "S-earlobe-L",
    "S-earlobe-R",
    "S-cheek-L",
    "S-cheek-R",
    "S-skullback-C",
    "S-eartop-L",
    "S-eartop-R",
    "S-gonion-L",
    "S-gonion-R",
    "S-chinhollow-C",
    "S-upperorbit-L",
    "S-upperorbit-R",
    "S-lowerorbit-R",
    "S-outerorbit-L",
    "S-outerorbit-R",
    "S-necktopback-C",
    "H-L1-TIP",
    "H-L2-TIP",
    "H-L3-TIP",
    "H-L4-TIP",
    "H-L5-TIP",
    "H-R1-TIP",
    "H-R2-TIP",
    "H-R3-TIP",
    "H-R4-TIP",
    "H-R5-TIP",
];

/// The full standard site set (391 names, §1.5) that SiGML locations refer to.
pub fn standard_sites() -> Vec<String> {
    let mut out = Vec::with_capacity(391);
    for col in ["L", "C", "R"] {
        for row in ["S", "C", "A", "B"] {
            out.push(format!("T-{col}{row}"));
        }
    }
    for col in ["LL", "RR"] {
        for row in ["C", "A", "B"] {
            out.push(format!("T-{col}{row}"));
        }
    }
    out.push("T-armhang-L".into());
    out.push("T-armhang-R".into());
    let head: [(&str, &[&str]); 32] = [
        (
            "headtop",
            &["C", "F", "FL", "L", "BL", "B", "BR", "R", "FR"],
        ),
        ("forehead", &["C", "L", "R"]),
        ("eyebrows", &["C", "L", "R"]),
        ("eyes", &["L", "R", "C"]),
        ("uppereyelid", &["L", "R"]),
        ("lowereyelid", &["L", "R"]),
        ("nose", &["C", "L", "R"]),
        ("nostrils", &["C", "L", "R"]),
        ("lips", &["C", "L", "R"]),
        ("upperlip", &["C", "L", "R"]),
        ("lowerlip", &["C", "L", "R"]),
        ("tongue", &["C"]),
        ("teeth", &["C"]),
        ("upperteeth", &["C"]),
        ("lowerteeth", &["C"]),
        ("chin", &["C", "L", "R"]),
        ("underchin", &["C"]),
        ("chinhollow", &["C"]),
        ("chinextent", &["C"]),
        ("ear", &["L", "R"]),
        ("eartop", &["L", "R"]),
        ("earlobe", &["L", "R"]),
        ("cheek", &["L", "R"]),
        ("cheekbone", &["L", "R"]),
        ("gonion", &["L", "R"]),
        ("skullback", &["C"]),
        ("necktopback", &["C"]),
        ("upperorbit", &["L", "R"]),
        ("lowerorbit", &["L", "R"]),
        ("innerorbit", &["L", "R"]),
        ("outerorbit", &["L", "R"]),
        ("cornea", &["L", "R"]),
    ];
    for (part, positions) in head {
        for p in positions {
            out.push(format!("S-{part}-{p}"));
        }
    }
    for side in ["L", "R"] {
        for level in ["S", "U", "E", "L", "W"] {
            for dir in ["I", "O", "F", "B"] {
                out.push(format!("A-{side}{level}{dir}"));
            }
        }
        out.push(format!("A-{side}ST"));
        for dir in ["R", "U", "P", "D"] {
            out.push(format!("H-{side}{dir}"));
        }
        for digit in 1..=5 {
            for n in 1..=3 {
                for station in ["J", "B"] {
                    for dir in ["P", "D", "R", "U"] {
                        out.push(format!("H-{side}{digit}-{station}{n}-{dir}"));
                    }
                }
            }
            out.push(format!("H-{side}{digit}-TIP"));
        }
    }
    out
}

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The avatar cannot be used for signing.
    Error,
    /// Tolerated quirk or missing optional data.
    Warning,
}

/// One problem found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// Stable short code, e.g. `zero-weight-links`.
    pub code: &'static str,
    /// What and where, for people.
    pub message: String,
    /// How many instances (vertices, links, names…).
    pub count: usize,
}

/// The result of [`validate`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Report {
    /// Avatar name.
    pub avatar: String,
    /// Number of errors.
    pub errors: usize,
    /// Number of warnings.
    pub warnings: usize,
    /// All findings, errors first.
    pub findings: Vec<Finding>,
}

impl Report {
    /// True when at least one finding is an error.
    pub fn has_errors(&self) -> bool {
        self.errors > 0
    }

    /// The finding with this code, if any.
    pub fn finding(&self, code: &str) -> Option<&Finding> {
        self.findings.iter().find(|f| f.code == code)
    }
}

#[derive(Default)]
struct Findings(Vec<Finding>);

impl Findings {
    fn add(&mut self, severity: Severity, code: &'static str, count: usize, message: String) {
        self.0.push(Finding {
            severity,
            code,
            message,
            count,
        });
    }
    fn error(&mut self, code: &'static str, count: usize, message: String) {
        self.add(Severity::Error, code, count, message);
    }
    fn warn(&mut self, code: &'static str, count: usize, message: String) {
        self.add(Severity::Warning, code, count, message);
    }
}

/// A short list of names for a message: the first few, then "…".
fn names_list<S: AsRef<str>>(names: &[S]) -> String {
    const SHOWN: usize = 12;
    let mut s: Vec<&str> = names.iter().take(SHOWN).map(AsRef::as_ref).collect();
    if names.len() > SHOWN {
        s.push("…");
    }
    s.join(" ")
}

/// Checks an avatar against the signing-avatar requirements.
pub fn validate(avatar: &Avatar) -> Report {
    validate_parts(Inputs {
        name: &avatar.name,
        def: &avatar.def,
        asd: &avatar.asd,
        nonmanuals: &avatar.nonmanuals,
        texture: &avatar.texture,
    })
}

/// What [`validate_parts`] checks: the pieces of an [`Avatar`] (config is not checked).
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// Avatar name, for the report.
    pub name: &'a str,
    /// The avatardef model.
    pub def: &'a AvatarDef,
    /// asd.xml.
    pub asd: &'a Asd,
    /// nonmanuals.xml.
    pub nonmanuals: &'a Nonmanuals,
    /// The texture.
    pub texture: &'a Texture,
}

impl Inputs<'_> {
    fn mesh_morph_names(&self) -> Vec<&str> {
        self.def
            .main_mesh()
            .map(|m| m.morphs.iter().map(|t| t.name.as_str()).collect())
            .unwrap_or_default()
    }
}

/// [`validate`] on parts that need not form a loaded [`Avatar`].
pub fn validate_parts(avatar: Inputs<'_>) -> Report {
    let avatar = &avatar;
    let mut f = Findings::default();
    check_mesh(avatar, &mut f);
    check_skeleton(avatar, &mut f);
    check_sites(avatar, &mut f);
    check_morphs(avatar, &mut f);
    check_texture(avatar, &mut f);
    for w in &avatar.nonmanuals.warnings {
        f.warn("nonmanuals-skipped", 1, w.clone());
    }
    let mut findings = f.0;
    findings.sort_by_key(|x| x.severity);
    let errors = findings
        .iter()
        .filter(|x| x.severity == Severity::Error)
        .count();
    Report {
        avatar: avatar.name.to_string(),
        errors,
        warnings: findings.len() - errors,
        findings,
    }
}

fn check_mesh(avatar: &Inputs<'_>, f: &mut Findings) {
    let def = &avatar.def;
    let Some(mesh) = def.main_mesh() else {
        f.error("no-mesh", 1, "the avatardef has no mesh".into());
        return;
    };
    if def.meshes.len() > 1 {
        f.warn(
            "extra-meshes",
            def.meshes.len() - 1,
            format!("{} meshes; clients draw only the first", def.meshes.len()),
        );
    }
    let n = mesh.vertices.len();
    if n > MAX_VERTICES {
        f.error(
            "too-many-vertices",
            n,
            format!("{n} vertices, at most {MAX_VERTICES} allowed"),
        );
    }

    // Skinning links.
    let bones: HashSet<FourCC> = def.skeleton.iter().map(|b| b.name).collect();
    let (mut too_many, mut bad_sum, mut zero_weight, mut repeated, mut zero_normal) =
        (0usize, 0usize, 0usize, 0usize, 0usize);
    let mut unknown: BTreeSet<&str> = BTreeSet::new();
    let mut unknown_links = 0usize;
    let mut no_links = 0usize;
    let mut bad_names: BTreeSet<&str> = BTreeSet::new();
    for v in &mesh.vertices {
        if v.links.is_empty() {
            no_links += 1;
            continue;
        }
        if v.links.len() > MAX_LINKS {
            too_many += 1;
        }
        let sum: f32 = v.links.iter().map(|l| l.weight).sum();
        let sum_ok = (sum - 1.0).abs() <= WEIGHT_SUM_TOLERANCE;
        if !sum_ok || v.links.iter().any(|l| l.weight < 0.0) {
            bad_sum += 1;
        }
        for (i, l) in v.links.iter().enumerate() {
            if l.weight == 0.0 {
                zero_weight += 1;
            }
            if l.normal.length_squared() == 0.0 {
                zero_normal += 1;
            }
            if l.bone.chars().count() != 4 {
                bad_names.insert(&l.bone);
            }
            if !bones.contains(&FourCC::from_name(&l.bone)) {
                unknown.insert(&l.bone);
                unknown_links += 1;
            }
            if v.links.iter().take(i).any(|o| o.bone == l.bone) {
                repeated += 1;
            }
        }
    }
    if no_links > 0 {
        f.error(
            "unskinned-vertices",
            no_links,
            format!("{no_links} vertices have no bone link"),
        );
    }
    if too_many > 0 {
        f.error(
            "too-many-links",
            too_many,
            format!("{too_many} vertices have more than {MAX_LINKS} links"),
        );
    }
    if bad_sum > 0 {
        f.error(
            "weights-not-normalized",
            bad_sum,
            format!("{bad_sum} vertices have weights that do not sum to 1 (±{WEIGHT_SUM_TOLERANCE}) or are negative"),
        );
    }
    if !unknown.is_empty() {
        let names: Vec<&str> = unknown.into_iter().collect();
        f.error(
            "unknown-link-bone",
            unknown_links,
            format!(
                "{unknown_links} links name bones not in the skeleton: {}",
                names_list(&names)
            ),
        );
    }
    if !bad_names.is_empty() {
        let names: Vec<&str> = bad_names.into_iter().collect();
        f.error(
            "link-bone-name-not-4cc",
            names.len(),
            format!(
                "link bone names that are not 4 characters: {}",
                names_list(&names)
            ),
        );
    }
    if zero_weight > 0 {
        f.warn(
            "zero-weight-links",
            zero_weight,
            format!("{zero_weight} links have weight 0"),
        );
    }
    if repeated > 0 {
        f.warn(
            "repeated-link-bone",
            repeated,
            format!("{repeated} links repeat a bone already linked to the same vertex"),
        );
    }
    if zero_normal > 0 {
        f.warn(
            "zero-normals",
            zero_normal,
            format!("{zero_normal} links have a zero normal"),
        );
    }
    let unreferenced = mesh.stats().unreferenced_vertices;
    if unreferenced > 0 {
        f.warn(
            "unreferenced-vertices",
            unreferenced,
            format!("{unreferenced} vertices are used by no triangle"),
        );
    }

    // Parts: the body (the largest part), one eye on each eye bone, and head-only parts for the
    // teeth and tongue.
    let parts = mesh.parts();
    let only = |p: &crate::avatardef::Part, bone: &str| p.bones.len() == 1 && p.bones[0] == bone;
    let body = parts.iter().max_by_key(|p| p.vertex_count);
    match body {
        None => f.error("no-body", 1, "the mesh has no triangles".into()),
        Some(b) => {
            // One connected piece from the spine to both hands and the head.
            let lacking: Vec<&str> = ["SPI2", "HEAD", "LWRI", "RWRI"]
                .into_iter()
                .filter(|bone| !b.bones.iter().any(|x| x == bone))
                .filter(|bone| *bone != "SPI2" || avatar.asd.joint_index("SPI2").is_some())
                .collect();
            if !lacking.is_empty() {
                // Several JASigning avatars have separate hands (dino) or head (siggi), or a
                // body in many pieces (luna): the players draw them all the same.
                f.warn(
                    "body-not-one-piece",
                    lacking.len(),
                    format!(
                        "the body (the largest connected part, {} vertices) is not skinned to {}: the body is in several pieces",
                        b.vertex_count,
                        lacking.join(" ")
                    ),
                );
            }
            if !b.contiguous {
                f.warn(
                    "body-range-interleaved",
                    1,
                    format!(
                        "the body's vertices {}..={} are interleaved with other parts",
                        b.first_vertex, b.last_vertex
                    ),
                );
            }
            let eye_linked = mesh
                .vertices
                .iter()
                .enumerate()
                .filter(|(i, _)| (b.first_vertex as usize..=b.last_vertex as usize).contains(i))
                .filter(|(_, v)| {
                    v.links
                        .iter()
                        .any(|l| l.weight != 0.0 && (l.bone == "LEYE" || l.bone == "REYE"))
                })
                .count();
            if eye_linked > 0 {
                f.warn(
                    "body-eye-links",
                    eye_linked,
                    format!("{eye_linked} vertices in the body's range are skinned to an eye bone"),
                );
            }
        }
    }
    // Eyes, teeth and tongue: separate parts, each a contiguous range of point indices so
    // that a client can draw or hide them as index ranges.
    for eye in ["LEYE", "REYE"] {
        match parts.iter().find(|p| only(p, eye)) {
            None => f.error(
                "no-eye-part",
                1,
                format!("no separate part skinned only to {eye}"),
            ),
            Some(p) if !p.contiguous => f.error(
                "part-not-contiguous",
                1,
                format!(
                    "the {eye} eye part's vertices {}..={} are not one contiguous range",
                    p.first_vertex, p.last_vertex
                ),
            ),
            Some(_) => {}
        }
    }
    // Other HEAD-only pieces (hair, brows) may interleave; teeth and tongue are the
    // contiguous ones.
    let mouth_parts = parts
        .iter()
        .filter(|p| only(p, "HEAD") && p.contiguous)
        .count();
    if mouth_parts < 2 {
        f.error(
            "no-mouth-parts",
            2 - mouth_parts,
            format!(
                "{mouth_parts} separate, contiguous HEAD-only parts; teeth and tongue need at least 2"
            ),
        );
    }
}

fn check_skeleton(avatar: &Inputs<'_>, f: &mut Findings) {
    let def = &avatar.def;
    let asd = &avatar.asd;
    let bad: Vec<String> = def
        .skeleton
        .iter()
        .map(|b| b.name.name())
        .chain(asd.joints.iter().map(|j| j.name.clone()))
        .filter(|n| n.chars().count() != 4)
        .collect();
    if !bad.is_empty() {
        f.error(
            "bone-name-not-4cc",
            bad.len(),
            format!("bone names that are not 4 characters: {}", names_list(&bad)),
        );
    }
    for (what, missing) in [
        (
            "asd.xml",
            REQUIRED_JOINTS
                .iter()
                .filter(|j| asd.joint_index(j).is_none())
                .collect::<Vec<_>>(),
        ),
        (
            "the avatardef skeleton",
            REQUIRED_JOINTS
                .iter()
                .filter(|j| def.bone_index(FourCC::from_name(j)).is_none())
                .collect(),
        ),
    ] {
        if !missing.is_empty() {
            f.error(
                "missing-joint",
                missing.len(),
                format!("{what} lacks required joints: {}", names_list(&missing)),
            );
        }
    }
    let optional: Vec<&&str> = OPTIONAL_JOINTS
        .iter()
        .filter(|j| asd.joint_index(j).is_none())
        .collect();
    if !optional.is_empty() {
        f.warn(
            "missing-optional-joint",
            optional.len(),
            format!(
                "asd.xml lacks {} (head and body nonmanuals will differ)",
                names_list(&optional)
            ),
        );
    }
    // The CAS frames name asd joints, and the renderer poses avatardef bones.
    let not_in_def: Vec<&str> = asd
        .joints
        .iter()
        .filter(|j| def.bone_index(FourCC::from_name(&j.name)).is_none())
        .map(|j| j.name.as_str())
        .collect();
    if !not_in_def.is_empty() {
        f.error(
            "joint-not-in-skeleton",
            not_in_def.len(),
            format!(
                "asd.xml joints missing from the avatardef skeleton: {}",
                names_list(&not_in_def)
            ),
        );
    }
    let not_in_asd: Vec<String> = def
        .skeleton
        .iter()
        .filter(|b| asd.joint_index(&b.name.name()).is_none())
        .map(|b| b.name.name())
        .collect();
    if !not_in_asd.is_empty() {
        f.warn(
            "bone-not-in-asd",
            not_in_asd.len(),
            format!(
                "avatardef bones that asd.xml does not have (never animated): {}",
                names_list(&not_in_asd)
            ),
        );
    }
    // Eye bones must hang below HEAD, in both skeletons.
    let def_parents = def.parent_indices();
    for eye in ["LEYE", "REYE"] {
        let asd_ok = asd.joint_index(eye).is_none_or(|i| {
            ancestors(i, |k| asd.joints.get(k).and_then(|j| j.parent))
                .any(|a| asd.joints.get(a).is_some_and(|j| j.name == "HEAD"))
        });
        let def_ok = def.bone_index(FourCC::from_name(eye)).is_none_or(|i| {
            ancestors(i, |k| def_parents.get(k).copied().flatten()).any(|a| {
                def.skeleton
                    .get(a)
                    .is_some_and(|b| b.name == FourCC::from_name("HEAD"))
            })
        });
        if !asd_ok || !def_ok {
            f.error("eye-not-under-head", 1, format!("{eye} is not below HEAD"));
        }
    }
    // Bind skeleton and asd should agree on size (both players scale by the reference volume).
    let upm = def.units_per_metre();
    if upm > 0.0 && asd.scale > 0.0 {
        let ratio = upm * asd.scale;
        if (ratio - 1.0).abs() > 0.1 {
            f.warn(
                "scale-mismatch",
                1,
                format!(
                    "avatardef reference volume gives {upm:.3} units/m, asd scale {:.3}",
                    1.0 / asd.scale
                ),
            );
        }
    }
}

/// Ancestors of `start` (excluding itself), bounded so that a cycle cannot loop forever.
fn ancestors(start: usize, parent: impl Fn(usize) -> Option<usize>) -> impl Iterator<Item = usize> {
    std::iter::successors(parent(start), move |&p| parent(p)).take(1024)
}

fn check_sites(avatar: &Inputs<'_>, f: &mut Findings) {
    let names: HashSet<&str> = avatar.asd.sites.iter().map(|s| s.name.as_str()).collect();
    let missing: Vec<&&str> = REQUIRED_SITES
        .iter()
        .filter(|s| !names.contains(**s))
        .collect();
    if !missing.is_empty() {
        f.error(
            "missing-required-site",
            missing.len(),
            format!(
                "asd.xml lacks sites the engine requires: {}",
                names_list(&missing)
            ),
        );
    }
    let standard = standard_sites();
    let other: Vec<&String> = standard
        .iter()
        .filter(|s| !names.contains(s.as_str()) && !REQUIRED_SITES.contains(&s.as_str()))
        .collect();
    if !other.is_empty() {
        f.warn(
            "missing-site",
            other.len(),
            format!(
                "asd.xml lacks standard sites (SiGML locations naming them will fall back): {}",
                names_list(&other)
            ),
        );
    }
    let mut seen = HashSet::new();
    let dups: Vec<&str> = avatar
        .asd
        .sites
        .iter()
        .filter(|s| !seen.insert(s.name.as_str()))
        .map(|s| s.name.as_str())
        .collect();
    if !dups.is_empty() {
        f.warn(
            "duplicate-site",
            dups.len(),
            format!(
                "sites defined twice (the first is used): {}",
                names_list(&dups)
            ),
        );
    }
}

fn check_morphs(avatar: &Inputs<'_>, f: &mut Findings) {
    let mesh: HashSet<&str> = avatar.mesh_morph_names().into_iter().collect();
    let missing: Vec<&str> = avatar
        .nonmanuals
        .mesh_morph_names()
        .into_iter()
        .filter(|m| !mesh.contains(m))
        .collect();
    if !missing.is_empty() {
        f.warn(
            "missing-morph",
            missing.len(),
            format!(
                "morphs named in nonmanuals.xml but absent from the mesh (they will not show): {}",
                names_list(&missing)
            ),
        );
    }
    let long: Vec<&str> = avatar
        .nonmanuals
        .mesh_morph_names()
        .into_iter()
        .filter(|m| m.chars().count() > 4)
        .collect();
    if !long.is_empty() {
        f.warn(
            "long-morph-name",
            long.len(),
            format!(
                "morph names longer than 4 characters are cut to 4 in the output: {}",
                names_list(&long)
            ),
        );
    }
}

fn check_texture(avatar: &Inputs<'_>, f: &mut Findings) {
    let t = &avatar.texture;
    if t.width < MIN_TEXTURE_SIDE || t.height < MIN_TEXTURE_SIDE {
        f.error(
            "texture-too-small",
            1,
            format!(
                "texture {} is {}×{}, at least {MIN_TEXTURE_SIDE}×{MIN_TEXTURE_SIDE} required",
                t.file_name, t.width, t.height
            ),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asd::{Joint, Site};
    use crate::avatardef::{Bone, Link, Mesh, Morph, Vertex};
    use glam::{Quat, Vec3};

    /// Joint tree of a 66-bone-style avatar without legs: every required joint plus the spine.
    fn joint_tree() -> Vec<(String, Option<String>)> {
        let mut out: Vec<(String, Option<String>)> = Vec::new();
        let mut add = |name: &str, parent: Option<&str>| {
            out.push((name.to_string(), parent.map(str::to_string)));
        };
        add("ROOT", None);
        add("SPI1", Some("ROOT"));
        add("SPI2", Some("SPI1"));
        add("SPI3", Some("SPI2"));
        add("NEC1", Some("SPI3"));
        add("HEAD", Some("NEC1"));
        add("LEYE", Some("HEAD"));
        add("REYE", Some("HEAD"));
        for side in ["L", "R"] {
            add(&format!("{side}CLR"), Some("SPI3"));
            add(&format!("{side}UPA"), Some(&format!("{side}CLR")));
            add(&format!("{side}LRA"), Some(&format!("{side}UPA")));
            add(&format!("{side}WRI"), Some(&format!("{side}LRA")));
            for digit in ["TH", "IF", "MF", "RF", "PF"] {
                add(&format!("{side}{digit}1"), Some(&format!("{side}WRI")));
                add(&format!("{side}{digit}2"), Some(&format!("{side}{digit}1")));
                add(&format!("{side}{digit}3"), Some(&format!("{side}{digit}2")));
            }
        }
        out
    }

    fn link(bone: &str, weight: f32) -> Link {
        Link {
            bone: bone.into(),
            offset: Vec3::X,
            normal: Vec3::Y,
            weight,
            dist: 1.0,
        }
    }

    fn vertex(bone: &str) -> Vertex {
        Vertex {
            links: vec![link(bone, 1.0)],
        }
    }

    struct Fixture {
        def: AvatarDef,
        asd: Asd,
        nonmanuals: Nonmanuals,
        texture: Texture,
    }

    impl Fixture {
        fn report(&self) -> Report {
            validate_parts(Inputs {
                name: "test",
                def: &self.def,
                asd: &self.asd,
                nonmanuals: &self.nonmanuals,
                texture: &self.texture,
            })
        }
        fn mesh(&mut self) -> &mut Mesh {
            &mut self.def.meshes[0]
        }
    }

    /// A minimal valid signing avatar: a 4-vertex body (two triangles) skinned to the spine,
    /// head and wrists; one triangle per eye; two triangles on HEAD for teeth and tongue.
    fn fixture() -> Fixture {
        let tree = joint_tree();
        let mut asd = Asd {
            name: "arp-test".into(),
            version: "1.0".into(),
            scale: 0.05,
            joints: Vec::new(),
            sites: Vec::new(),
        };
        for (name, parent) in &tree {
            let parent = parent.as_ref().and_then(|p| asd.joint_index(p));
            asd.joints.push(Joint {
                name: name.clone(),
                parent,
                position: Vec3::X,
                rotation: Quat::IDENTITY,
            });
        }
        for site in REQUIRED_SITES {
            let owner = if site.starts_with("H-") {
                let side = &site[2..3];
                let digit =
                    ["TH", "IF", "MF", "RF", "PF"][site[3..4].parse::<usize>().unwrap() - 1];
                format!("{side}{digit}3")
            } else {
                "HEAD".to_string()
            };
            asd.sites.push(Site {
                name: site.into(),
                joint: asd.joint_index(&owner).unwrap(),
                position: Vec3::ZERO,
            });
        }
        let mut def = AvatarDef {
            vol_max: Vec3::new(1.0, 1.8 / asd.scale, 1.0),
            ..AvatarDef::default()
        };
        for (name, parent) in &tree {
            def.skeleton.push(Bone {
                name: FourCC::from_name(name),
                parent: parent.as_deref().map_or(FourCC::NONE, FourCC::from_name),
                translation: Vec3::X,
                rotation: Quat::IDENTITY,
                inv_init_rot_x: Quat::IDENTITY,
                length: 1.0,
            });
        }
        let mut vertices = vec![
            vertex("SPI2"),
            vertex("HEAD"),
            vertex("LWRI"),
            vertex("RWRI"),
        ];
        for bone in ["LEYE", "LEYE", "LEYE", "REYE", "REYE", "REYE"] {
            vertices.push(vertex(bone));
        }
        for _ in 0..6 {
            vertices.push(vertex("HEAD"));
        }
        // Body 0..4 as a two-triangle strip, then one triangle per 3 points, joined by
        // degenerate triangles.
        let mut strip: Vec<u16> = vec![0, 1, 2, 3];
        for first in [4u16, 7, 10, 13] {
            let last = *strip.last().unwrap();
            strip.extend([last, first, first, first + 1, first + 2]);
        }
        let mesh = Mesh {
            uvs: vec![glam::Vec2::ZERO; vertices.len()],
            vertices,
            strip,
            morphs: vec![Morph {
                name: "jawd".into(),
                entries: Vec::new(),
            }],
            ..Mesh::default()
        };
        def.meshes.push(mesh);
        let nonmanuals = Nonmanuals::parse(
            r#"<nonmanuals><mouth_gesture sigmlName="J01"><morph name="jawd" timing="m t - m t"/><morph name="HTLF" timing="m t - m t"/></mouth_gesture></nonmanuals>"#,
        )
        .unwrap();
        let texture = Texture {
            file_name: "t.png".into(),
            png: Vec::new(),
            width: 1024,
            height: 1024,
        };
        Fixture {
            def,
            asd,
            nonmanuals,
            texture,
        }
    }

    fn codes(r: &Report, severity: Severity) -> Vec<&'static str> {
        r.findings
            .iter()
            .filter(|f| f.severity == severity)
            .map(|f| f.code)
            .collect()
    }

    #[test]
    fn minimal_avatar_has_no_errors() {
        let fx = fixture();
        let parts = fx.def.meshes[0].parts();
        assert_eq!(parts.len(), 5, "{parts:?}");
        let r = fx.report();
        assert_eq!(codes(&r, Severity::Error), Vec::<&str>::new(), "{r:#?}");
        assert!(!r.has_errors());
        // Only the required sites are given, so the rest of the standard set is a warning.
        let missing = r.finding("missing-site").unwrap();
        assert_eq!(missing.count, 391 - REQUIRED_SITES.len());
    }

    #[test]
    fn jasigning_quirks_are_warnings_with_counts() {
        let mut fx = fixture();
        let mesh = fx.mesh();
        // A zero-weight link, a bone repeated in one vertex, a zero normal.
        mesh.vertices[0].links.push(link("SPI3", 0.0));
        mesh.vertices[1].links = vec![link("HEAD", 0.5), link("HEAD", 0.5)];
        mesh.vertices[2].links[0].normal = Vec3::ZERO;
        mesh.vertices[3].links.push(link("RLRA", 0.0));
        fx.nonmanuals = Nonmanuals::parse(
            r#"<nonmanuals><nose sigmlName="WR"><morph name="nswr" timing="m t - m t"/><morph name="jawd" timing="m t - m t"/></nose></nonmanuals>"#,
        )
        .unwrap();
        let r = fx.report();
        assert_eq!(r.errors, 0, "{r:#?}");
        assert_eq!(r.finding("zero-weight-links").unwrap().count, 2);
        assert_eq!(r.finding("repeated-link-bone").unwrap().count, 1);
        assert_eq!(r.finding("zero-normals").unwrap().count, 1);
        let m = r.finding("missing-morph").unwrap();
        assert_eq!(m.count, 1);
        assert!(m.message.contains("nswr"));
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["findings"][0]["severity"], "warning");
        assert!(json["findings"][0]["count"].is_u64());
    }

    #[test]
    fn skinning_limits_are_errors() {
        let mut fx = fixture();
        let mesh = fx.mesh();
        mesh.vertices[0].links = ["SPI1", "SPI2", "SPI3", "NEC1", "HEAD"]
            .iter()
            .map(|b| link(b, 0.2))
            .collect();
        mesh.vertices[1].links[0].weight = 0.5;
        mesh.vertices[2].links[0].bone = "NOPE".into();
        let r = fx.report();
        let errors = codes(&r, Severity::Error);
        for code in [
            "too-many-links",
            "weights-not-normalized",
            "unknown-link-bone",
        ] {
            assert!(errors.contains(&code), "{code}: {errors:?}");
        }
        assert_eq!(r.finding("too-many-links").unwrap().count, 1);
    }

    #[test]
    fn too_many_vertices_is_an_error() {
        let mut fx = fixture();
        let extra = vec![vertex("HEAD"); MAX_VERTICES];
        fx.mesh().vertices.extend(extra);
        let r = fx.report();
        assert!(codes(&r, Severity::Error).contains(&"too-many-vertices"));
    }

    #[test]
    fn skeleton_rules_are_errors() {
        let mut fx = fixture();
        // Eye hung from the neck, a required finger joint missing, a 3-character bone name.
        let nec1 = fx.asd.joint_index("NEC1");
        let leye = fx.asd.joint_index("LEYE").unwrap();
        fx.asd.joints[leye].parent = nec1;
        let rif2 = fx.asd.joint_index("RIF2").unwrap();
        fx.asd.joints[rif2].name = "RIF".into();
        let r = fx.report();
        let errors = codes(&r, Severity::Error);
        for code in ["eye-not-under-head", "missing-joint", "bone-name-not-4cc"] {
            assert!(errors.contains(&code), "{code}: {errors:?}");
        }
        assert!(r.finding("missing-joint").unwrap().message.contains("RIF2"));
    }

    #[test]
    fn parts_sites_and_texture_rules_are_errors() {
        let mut fx = fixture();
        // The left eye's triangle skinned to HEAD: no separate LEYE part.
        for v in &mut fx.mesh().vertices[4..7] {
            v.links[0].bone = "HEAD".into();
        }
        fx.asd
            .sites
            .retain(|s| s.name != "S-nose-C" && s.name != "H-R2-TIP");
        fx.texture.width = 512;
        let r = fx.report();
        let errors = codes(&r, Severity::Error);
        for code in ["no-eye-part", "missing-required-site", "texture-too-small"] {
            assert!(errors.contains(&code), "{code}: {errors:?}");
        }
        assert_eq!(r.finding("missing-required-site").unwrap().count, 2);
        assert!(
            r.findings
                .first()
                .is_some_and(|f| f.severity == Severity::Error)
        );
    }

    #[test]
    fn standard_site_set_has_the_documented_size_and_no_duplicates() {
        let sites = standard_sites();
        assert_eq!(sites.len(), 391);
        let unique: HashSet<&String> = sites.iter().collect();
        assert_eq!(unique.len(), 391);
        for s in REQUIRED_SITES {
            assert!(sites.iter().any(|x| x == s), "{s}");
        }
    }
}
