//! Locations: where a hand goes for a SiGML location — sites on the head and face (the hand's
//! contact point on the site, or a hand's breadth in front of it), the torso grid of signing
//! space (rows at shoulders, chest, stomach…, columns centre / at / beside, layers close /
//! ordinary / arm extended, spaced by config's `signingspace`), and sites on the arms and
//! hands from asd.xml.
//!
//! Calibrated on Animgen's output for anna: the palm centre is what sits on a signing-space
//! grid point, the row spacing is `vert_spacing` × arm length, the layers are `nearbelly` and
//! `inout_spacing` × arm length in front of the chest, and a sign "at" the right is
//! `horiz_spacing` × half the shoulder width out, a little more in the outer layers.

use std::borrow::Cow;

use glam::Vec3;
use signcast_sigml::document::{
    BodyContact, BodyLocation, BodySite, HandContact, HandLocation, HandSite, Side,
};

use crate::skeleton::{Hand, Skeleton, World};

/// Signing-space parameters in metres, derived from the skeleton and config.
#[derive(Debug, Clone)]
pub struct Space {
    /// Shoulder-joint height.
    pub shoulder_y: f32,
    /// Half the distance between the shoulder joints.
    pub half_shoulders: f32,
    /// Shoulder to wrist length.
    pub arm_len: f32,
    /// Row spacing.
    pub vert: f32,
    /// Column spacing (the "at" column).
    pub horiz: f32,
    /// Depth of the chest surface and the three layers in front of it.
    pub chest_z: f32,
    pub close_z: f32,
    pub layer: f32,
    /// Distance kept from a head site for `close`.
    pub head_distance: f32,
    /// A straight movement of medium size.
    pub move_size: f32,
    /// Height of chin and head top.
    pub chin_y: f32,
    pub headtop_y: f32,
}

/// Signing-space settings from config (`signingspace`), with COMMON's values as defaults.
#[derive(Debug, Clone, Copy)]
pub struct SpaceConfig {
    pub horiz_spacing: f32,
    pub vert_spacing: f32,
    pub inout_spacing: f32,
    pub nearbelly: f32,
    pub head_distance: f32,
}

impl Default for SpaceConfig {
    fn default() -> Self {
        Self {
            horiz_spacing: 0.8,
            vert_spacing: 0.25,
            inout_spacing: 0.15,
            nearbelly: 0.3,
            head_distance: 0.10,
        }
    }
}

/// The standard straight movement as a fraction of arm length (Animgen: 17.6 cm on anna's
/// 61 cm arm).
const MOVE_PER_ARM: f32 = 0.2885;

impl Space {
    pub fn new(sk: &Skeleton, rest: &World, cfg: &SpaceConfig) -> Space {
        let arm = &sk.arms[Hand::Dominant.index()];
        let left = &sk.arms[Hand::Nondominant.index()];
        let shoulder = rest.pos[arm.upper];
        let shoulder_l = rest.pos[left.upper];
        let half = ((shoulder_l.x - shoulder.x).abs() * 0.5).max(0.05);
        let arm_len = arm.upper_len + arm.fore_len;
        let site_y = |name: &str, dflt: f32| sk.site_world(rest, name).map_or(dflt, |p| p.y);
        let chest_z = sk.site_world(rest, "T-CC").map_or(0.15 * arm_len, |p| p.z);
        Space {
            shoulder_y: shoulder.y,
            half_shoulders: half,
            arm_len,
            vert: cfg.vert_spacing * arm_len,
            horiz: cfg.horiz_spacing * half,
            chest_z,
            close_z: chest_z + cfg.nearbelly * arm_len,
            layer: cfg.inout_spacing * arm_len,
            head_distance: cfg.head_distance,
            move_size: MOVE_PER_ARM * arm_len,
            chin_y: site_y("S-chin-C", shoulder.y + 0.15),
            headtop_y: site_y("S-headtop-C", shoulder.y + 0.4),
        }
    }
}

/// Where a hand goes: a world point for one of its own sites.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    pub point: Vec3,
    /// The part of the moving hand that is put at `point`.
    pub hand_point: HandPoint,
}

/// A point of the moving hand.
#[derive(Debug, Clone, PartialEq)]
pub enum HandPoint {
    /// The palm centre (grid locations).
    Palm,
    /// The handshape's own contact point (index tip for finger2, …).
    Default,
    /// Named sites of the moving hand, averaged (their names with `x` for the side letter).
    Sites(Vec<SiteName>),
}

/// The gap between the nearest points of the two hands placed either side of a central site
/// in front of the body, by layer (measured on Animgen's output: about 7, 16 and 34 cm for
/// close, ordinary and arm extended), as each hand's distance from the middle.
pub fn central_gap(contact: Option<BodyContact>) -> f32 {
    match contact {
        Some(BodyContact::Close) => 0.035,
        Some(BodyContact::Armextended) => 0.17,
        _ => 0.08,
    }
}

/// The gap between the nearest points of two hands side by side in a constellation without
/// sites (touching, or a little apart when `close`).
pub fn side_by_side_gap(contact: Option<HandContact>) -> f32 {
    match contact {
        Some(HandContact::Close) => 0.06,
        _ => 0.0,
    }
}

/// The layer of a contact: 0 close, 1 ordinary, 2 arm extended.
fn layer(contact: Option<BodyContact>) -> f32 {
    match contact {
        Some(BodyContact::Close) => 0.0,
        Some(BodyContact::Armextended) => 2.0,
        _ => 1.0,
    }
}

/// A site on the middle line of the face (not one of a pair, as the cheeks or ears are).
pub fn is_mid_face(site: BodySite) -> bool {
    use BodySite::*;
    is_face(site)
        && !matches!(
            site,
            Eyebrows | Eyes | Uppereyelid | Lowereyelid | Ear | Earlobe | Cheek
        )
}

fn is_face(site: BodySite) -> bool {
    use BodySite::*;
    matches!(
        site,
        Forehead
            | Eyebrows
            | Eyes
            | Uppereyelid
            | Lowereyelid
            | Nose
            | Nostrils
            | Lips
            | Upperlip
            | Lowerlip
            | Tongue
            | Teeth
            | Upperteeth
            | Lowerteeth
            | Chin
            | Underchin
            | Ear
            | Earlobe
            | Cheek
    )
}

/// The asd names of a face site on the left, in the middle and on the right (`S-nose-L`,
/// `S-nose-C`, `S-nose-R`), written out rather than formatted at each lookup.
fn face_sites(site: BodySite) -> [&'static str; 3] {
    macro_rules! sides {
        ($stem:literal) => {
            [
                concat!($stem, "-L"),
                concat!($stem, "-C"),
                concat!($stem, "-R"),
            ]
        };
    }
    use BodySite::*;
    match site {
        Forehead => sides!("S-forehead"),
        Eyebrows => sides!("S-eyebrows"),
        Eyes => sides!("S-eyes"),
        Uppereyelid => sides!("S-uppereyelid"),
        Lowereyelid => sides!("S-lowereyelid"),
        Nose => sides!("S-nose"),
        Nostrils => sides!("S-nostrils"),
        Lips => sides!("S-lips"),
        Upperlip => sides!("S-upperlip"),
        Lowerlip => sides!("S-lowerlip"),
        Tongue => sides!("S-tongue"),
        Teeth => sides!("S-teeth"),
        Upperteeth => sides!("S-upperteeth"),
        Lowerteeth => sides!("S-lowerteeth"),
        Chin => sides!("S-chin"),
        Underchin => sides!("S-underchin"),
        Ear => sides!("S-ear"),
        Earlobe => sides!("S-earlobe"),
        Cheek => sides!("S-cheek"),
        _ => sides!("S-nose"),
    }
}

/// Column offset along −X (towards the dominant side) for a side: 0 centre, 1 at, 2 beside.
fn column(side: Option<Side>) -> f32 {
    match side {
        Some(Side::RightAt) => 1.0,
        Some(Side::RightBeside) => 2.0,
        Some(Side::LeftAt) => -1.0,
        Some(Side::LeftBeside) => -2.0,
        _ => 0.0,
    }
}

/// A world point for a body location, for the dominant hand (mirror it for the other hand of
/// a symmetric sign).
pub fn body_target(sk: &Skeleton, rest: &World, sp: &Space, loc: &BodyLocation) -> Target {
    let first = single_body_target(sk, rest, sp, loc.location, loc.side, loc.contact);
    match loc.second_location {
        Some(second) => {
            let b = single_body_target(sk, rest, sp, Some(second), loc.second_side, loc.contact);
            Target {
                point: (first.point + b.point) * 0.5,
                hand_point: first.hand_point,
            }
        }
        None => first,
    }
}

/// Where a two-handed constellation at a body location sits. At `shouldertop` with no side it
/// stays in the middle, at the ordinary depth but shouldertop height (measured: `rectangle`'s
/// index tips at exactly that height and depth; `classroom` and `kerala` 4–5 cm above the
/// shoulders row). A touch there has no measured case and keeps to the shoulders row.
pub fn constellation_point(sk: &Skeleton, rest: &World, sp: &Space, loc: &BodyLocation) -> Vec3 {
    let central_top = loc.location == Some(BodySite::Shouldertop) && loc.side.is_none();
    if central_top && loc.contact != Some(BodyContact::Touch) {
        let mut p = body_target(sk, rest, sp, loc).point;
        p.x = 0.0;
        return p;
    }
    let mut loc = loc.clone();
    if central_top {
        loc.location = Some(BodySite::Shoulders);
    }
    body_target(sk, rest, sp, &loc).point
}

fn single_body_target(
    sk: &Skeleton,
    rest: &World,
    sp: &Space,
    site: Option<BodySite>,
    side: Option<Side>,
    contact: Option<BodyContact>,
) -> Target {
    let col = column(side);
    let site = site.unwrap_or(BodySite::Neutralspace);
    if is_face(site) {
        return face_target(sk, rest, sp, site, side, contact);
    }
    if contact == Some(BodyContact::Touch) {
        if let Some(t) = torso_touch(sk, rest, site, col) {
            return t;
        }
        if site == BodySite::Neck {
            return Target {
                point: Vec3::new(0.0, (sp.shoulder_y + sp.chin_y) * 0.5, 0.45 * sp.chest_z),
                hand_point: HandPoint::Default,
            };
        }
        let head_site = match site {
            BodySite::Headtop => Some("S-headtop-C"),
            BodySite::Head => Some("S-forehead-C"),
            _ => None,
        };
        if let Some(p) = head_site.and_then(|n| sk.site_world(rest, n)) {
            return Target {
                point: p,
                hand_point: HandPoint::Default,
            };
        }
    }
    use BodySite::*;
    let y = match site {
        Headtop => sp.headtop_y,
        Head => sp.shoulder_y + 1.65 * sp.vert,
        Neck => (sp.shoulder_y + sp.chin_y) * 0.5,
        Shouldertop => sp.shoulder_y + 0.33 * sp.vert,
        Shoulders => sp.shoulder_y,
        Chest | Neutralspace => sp.shoulder_y - sp.vert,
        Stomach => sp.shoulder_y - 2.0 * sp.vert,
        Belowstomach => sp.shoulder_y - 2.93 * sp.vert,
        Upperarm | Elbow | Elbowinside | Lowerarm => sp.shoulder_y - sp.vert,
        _ => sp.shoulder_y - sp.vert,
    };
    let lay = layer(contact);
    let z = sp.close_z + lay * sp.layer;
    // The outer layers spread sideways a little (Animgen: ×1.17 per layer).
    let spread = 1.0 + 0.17 * lay;
    let x = -col * sp.horiz * spread;
    // Shouldertop with no side is still over the dominant shoulder.
    let x = if site == Shouldertop && col == 0.0 {
        -sp.horiz * spread
    } else {
        x
    };
    Target {
        point: Vec3::new(x, y, z),
        hand_point: HandPoint::Palm,
    }
}

fn torso_touch(sk: &Skeleton, rest: &World, site: BodySite, col: f32) -> Option<Target> {
    use BodySite::*;
    if site == Shouldertop {
        // On top of the shoulder joint of that side (anna's A-?ST sites are misplaced).
        let arm = if col < 0.0 {
            &sk.arms[Hand::Nondominant.index()]
        } else {
            &sk.arms[Hand::Dominant.index()]
        };
        return Some(Target {
            point: rest.pos[arm.upper] + Vec3::new(0.0, 0.07, 0.02),
            hand_point: HandPoint::Default,
        });
    }
    // The row's sites from the far left to the far right, written out rather than formatted.
    macro_rules! row {
        ($row:literal) => {
            [
                concat!("T-LL", $row),
                concat!("T-L", $row),
                concat!("T-C", $row),
                concat!("T-R", $row),
                concat!("T-RR", $row),
            ]
        };
    }
    let [far_left, left, centre, right, far_right] = match site {
        Shoulders => row!("S"),
        Chest => row!("C"),
        Stomach => row!("A"),
        Belowstomach => row!("B"),
        _ => return None,
    };
    let name = match col as i32 {
        1 => right,
        2 => far_right,
        -1 => left,
        -2 => far_left,
        _ => centre,
    };
    let p = sk
        .site_world(rest, name)
        .or_else(|| sk.site_world(rest, centre))?;
    Some(Target {
        point: p,
        hand_point: HandPoint::Default,
    })
}

fn face_target(
    sk: &Skeleton,
    rest: &World,
    sp: &Space,
    site: BodySite,
    side: Option<Side>,
    contact: Option<BodyContact>,
) -> Target {
    let [left, middle, right] = face_sites(site);
    let col = column(side);
    let own = if col > 0.0 {
        right
    } else if col < 0.0 {
        left
    } else {
        middle
    };
    let p = [own, middle, right]
        .into_iter()
        .find_map(|n| sk.site_world(rest, n))
        .unwrap_or(Vec3::new(0.0, sp.chin_y, sp.chest_z));
    let ears = (
        sk.site_world(rest, "S-ear-L"),
        sk.site_world(rest, "S-ear-R"),
    );
    let centre = match ears {
        (Some(a), Some(b)) => (a + b) * 0.5,
        _ => Vec3::new(0.0, p.y, 0.0),
    };
    let normal = (p - centre).normalize_or_zero();
    // Kept distances are measured horizontally out from the face (Animgen: a hand "close"
    // to the chin is level with it, not below it), except under the chin.
    let normal = if site == BodySite::Underchin {
        normal
    } else {
        Vec3::new(normal.x, 0.0, normal.z).normalize_or_zero()
    };
    let normal = if normal == Vec3::ZERO {
        Vec3::Z
    } else {
        normal
    };
    let mut point = p;
    let outwards = Vec3::new(-col.signum(), 0.0, 0.0);
    // Beside: further out to that side, as far again as the site is from its centre
    // counterpart (measured on `donotunderstand`, `remind` and `vegetable`: 2.5–3.4 cm at the
    // forehead, not 6), or 0.6 of the head distance from a site without one (ear, cheek, teeth).
    let beside = if col.abs() > 1.5 {
        let off = sk
            .site_world(rest, middle)
            .map_or(0.0, |c| (p.x - c.x).abs());
        let out = if off > 0.005 {
            off
        } else {
            sp.head_distance * 0.6
        };
        outwards * out
    } else {
        Vec3::ZERO
    };
    point += match contact {
        // Close beside the face on the hand's own side is a hand's distance out to that side,
        // a little in front: measured on `australia`, `knowledge` and `wales` (about 11 cm
        // sideways and 3 cm forward of the site), not beside and then a hand's distance
        // forward. Across the face (`ugly`) Animgen's hand stays nearer the centre than that.
        Some(BodyContact::Close) if col > 1.5 => (outwards + normal * 0.3) * sp.head_distance,
        Some(BodyContact::Close) => beside + normal * sp.head_distance,
        Some(BodyContact::Armextended) => beside + normal * (sp.head_distance + 2.0 * sp.layer),
        _ => beside,
    };
    Target {
        point,
        hand_point: HandPoint::Default,
    }
}

/// A site name: a fixed one, or one spelt out for an unusual digit.
pub type SiteName = Cow<'static, str>;

/// `H-x{d}-{suffix}` for the digits 1 to 5.
macro_rules! digit_sites {
    ($suffix:literal) => {
        (
            $suffix,
            [
                concat!("H-x1-", $suffix),
                concat!("H-x2-", $suffix),
                concat!("H-x3-", $suffix),
                concat!("H-x4-", $suffix),
                concat!("H-x5-", $suffix),
            ],
        )
    };
}

/// A finger part's suffix and its site on each digit.
type DigitSites = (&'static str, [&'static str; 5]);

const B2_P: DigitSites = digit_sites!("B2-P");
const B2_R: DigitSites = digit_sites!("B2-R");
const B3_D: DigitSites = digit_sites!("B3-D");
const B3_P: DigitSites = digit_sites!("B3-P");
const TIP: DigitSites = digit_sites!("TIP");
const J1_P: DigitSites = digit_sites!("J1-P");
const J1_D: DigitSites = digit_sites!("J1-D");
const J2_P: DigitSites = digit_sites!("J2-P");
const J2_D: DigitSites = digit_sites!("J2-D");

/// Site names (with `x` standing for the hand's side letter) of a hand location: a part of the
/// hand, a finger part of some digits, or an arm site.
pub fn hand_sites(loc: &HandLocation) -> Vec<SiteName> {
    let digits: &[u8] = loc.digits.as_ref().map_or(&[], |d| d.as_slice());
    let palmar_side = !matches!(loc.side, Some(Side::Dorsal));
    let per_digit = |(suffix, sites): DigitSites| -> Vec<SiteName> {
        // The index finger when no digit is given.
        let ds = if digits.is_empty() { &[2] } else { digits };
        ds.iter()
            .map(
                |&d| match usize::from(d).checked_sub(1).and_then(|i| sites.get(i)) {
                    Some(name) => Cow::Borrowed(*name),
                    None => Cow::Owned(format!("H-x{d}-{suffix}")),
                },
            )
            .collect()
    };
    let one = |name: &'static str| vec![Cow::Borrowed(name)];
    match loc.location {
        None => {
            if digits.is_empty() {
                one("H-xP")
            } else {
                per_digit(B2_P)
            }
        }
        Some(site) => match site {
            HandSite::Palm => one("H-xP"),
            HandSite::Handback => one("H-xD"),
            HandSite::Thumbside => one("H-xR"),
            HandSite::Pinkyside => one("H-xU"),
            HandSite::Wristback => one(if palmar_side && loc.side.is_some() {
                "A-xWF"
            } else {
                "A-xWB"
            }),
            HandSite::Thumbball => one("H-x1-J1-P"),
            HandSite::Tip => per_digit(TIP),
            HandSite::Nail => per_digit(B3_D),
            HandSite::Pad => per_digit(B3_P),
            HandSite::Midjoint => per_digit(if palmar_side { J2_P } else { J2_D }),
            HandSite::Base => per_digit(if palmar_side { J1_P } else { J1_D }),
            HandSite::Side => per_digit(B2_R),
            HandSite::Upperarm => one(arm_site(UPPER_ARM, loc.side)),
            HandSite::Elbow => one(arm_site(ELBOW, loc.side)),
            HandSite::Elbowinside => one("A-xEF"),
            HandSite::Lowerarm => one(arm_site(LOWER_ARM, loc.side)),
        },
    }
}

/// The sites of the upper arm, the elbow and the lower arm on their front, back, inner and
/// outer faces (`x` for the arm's side letter).
const UPPER_ARM: [&str; 4] = ["A-xUF", "A-xUB", "A-xUI", "A-xUO"];
const ELBOW: [&str; 4] = ["A-xEF", "A-xEB", "A-xEI", "A-xEO"];
const LOWER_ARM: [&str; 4] = ["A-xLF", "A-xLB", "A-xLI", "A-xLO"];

/// The site name (with `x` for the arm's side letter) of an arm site used as a body location,
/// on the face its side names (as for the arm sites of a hand location); `None` for a site
/// that is not on the arm.
pub fn body_arm_site(site: BodySite, side: Option<Side>) -> Option<&'static str> {
    Some(match site {
        BodySite::Upperarm => arm_site(UPPER_ARM, side),
        BodySite::Elbow => arm_site(ELBOW, side),
        BodySite::Elbowinside => "A-xEF",
        BodySite::Lowerarm => arm_site(LOWER_ARM, side),
        _ => return None,
    })
}

/// The one of an arm part's sites (on its front, back, inner and outer face) that `side`
/// names.
fn arm_site([front, back, inner, outer]: [&'static str; 4], side: Option<Side>) -> &'static str {
    match side {
        Some(Side::Palmar) | Some(Side::Front) => front,
        Some(Side::Back) | Some(Side::Dorsal) => back,
        Some(Side::Radial) | Some(Side::LeftAt) | Some(Side::LeftBeside) => inner,
        _ => outer,
    }
}

/// `f` of a site name with its first `x` made the side letter of `hand`, spelt out on the
/// stack (hand and arm site names are short); a name without `x` is passed as it is.
pub fn with_side<R>(name: &str, hand: Hand, f: impl FnOnce(&str) -> R) -> R {
    let Some(i) = name.find('x') else {
        return f(name);
    };
    let mut buf = [0u8; 24];
    if let Some(out) = buf.get_mut(..name.len()) {
        out.copy_from_slice(name.as_bytes());
        if let Some(b) = out.get_mut(i) {
            *b = hand.letter() as u8;
        }
        // An ASCII letter in place of an ASCII letter: still UTF-8.
        if let Ok(s) = std::str::from_utf8(out) {
            return f(s);
        }
    }
    f(&name.replacen('x', &hand.letter().to_string(), 1))
}
