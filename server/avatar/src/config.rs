//! `config.xml`, the Animgen configuration (avatar-files.md §2), loaded over
//! `COMMON/config.xml` with the engine's override rule ([`merge`]).
//!
//! The merged document is kept as a generic [`Element`] tree (so that it can be written back,
//! e.g. to make our own COMMON) and the sections synthesis reads are also decoded into typed
//! structs when the config is built, so that a bad value is reported at load time with its
//! path (`gesturetiming/@STD_MOVE`).

use glam::Vec3;

use crate::xml::{self, Element, XmlError};

/// The engine's compiled config version: `<version majorid>` must equal it (§2.1).
pub const MAJOR_ID: &str = "2007-03-18";

/// A config value that is missing or cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// Not well-formed XML (in the avatar's file or in COMMON's).
    #[error(transparent)]
    Xml(#[from] XmlError),
    /// The root element is not `<config>`.
    #[error("root element is <{0}>, expected <config>")]
    NotConfig(String),
    /// An element or attribute that synthesis needs is absent from both files.
    #[error("{path}: missing")]
    Missing {
        /// `element/path/@attribute` below `<config>`.
        path: String,
    },
    /// A value that does not parse.
    #[error("{path}: {value:?} {problem}")]
    BadValue {
        /// `element/path/@attribute` below `<config>`.
        path: String,
        /// The text found.
        value: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// Merges `common` into `avatar` with Animgen's rule (`XMLCell::mergeXMLCell`, §2.1):
///
/// 1. nothing happens if the two element names differ;
/// 2. each attribute of `common` is copied only if `avatar` lacks it (the avatar wins);
/// 3. each child of `common` is merged into the **first** child of `avatar` with the same tag
///    name, recursively; a child with no such partner is appended.
///
/// Children are paired against the avatar's own children only, not against COMMON children
/// appended earlier in the same merge (the engine's behaviour in that corner, a repeated tag
/// that the avatar's element lacks entirely, is not established).
pub fn merge(mut avatar: Element, common: Element) -> Element {
    merge_into(&mut avatar, common);
    avatar
}

fn merge_into(target: &mut Element, source: Element) {
    if target.name != source.name {
        return;
    }
    for (k, v) in source.attributes {
        if target.attr(&k).is_none() {
            target.attributes.push((k, v));
        }
    }
    let own = target.children.len();
    for child in source.children {
        match target
            .children
            .iter_mut()
            .take(own)
            .find(|c| c.name == child.name)
        {
            Some(partner) => merge_into(partner, child),
            None => target.children.push(child),
        }
    }
}

/// A value type that can be read from one attribute.
pub trait FromAttr: Sized {
    /// Parses the attribute text, or says what is wrong with it.
    fn from_attr(text: &str) -> Result<Self, String>;
}

impl FromAttr for f32 {
    fn from_attr(text: &str) -> Result<Self, String> {
        text.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| "is not a number".to_string())
    }
}

impl FromAttr for Vec3 {
    fn from_attr(text: &str) -> Result<Self, String> {
        let v = numbers(text)?;
        match v.as_slice() {
            [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
            _ => Err(format!("needs 3 numbers, found {}", v.len())),
        }
    }
}

impl FromAttr for String {
    fn from_attr(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
}

/// Space-separated decimals.
fn numbers(text: &str) -> Result<Vec<f32>, String> {
    text.split_whitespace()
        .map(|t| {
            t.parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("has {t:?}, which is not a number"))
        })
        .collect()
}

/// A bend vector (§2.2.13): four (or three, or five) numbers in quarter-limit units, written
/// either space-separated (`2.5 2 1 0`) or as run-together single digits (`4440`).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Bends(pub Vec<f32>);

impl FromAttr for Bends {
    fn from_attr(text: &str) -> Result<Self, String> {
        let trimmed = text.trim();
        let run_together = !trimmed.contains(char::is_whitespace)
            && trimmed.len() > 1
            && trimmed.bytes().all(|b| b.is_ascii_digit());
        if run_together {
            Ok(Bends(
                trimmed.bytes().map(|b| f32::from(b - b'0')).collect(),
            ))
        } else {
            numbers(trimmed).map(Bends)
        }
    }
}

/// The merged configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The merged `<config>` document.
    pub tree: Element,
    /// `gesturetiming`.
    pub gesture_timing: GestureTiming,
    /// `signingspace`.
    pub signing_space: SigningSpace,
    /// `bodyconstraints`.
    pub body_constraints: BodyConstraints,
    /// `mannertimes`.
    pub manner_times: MannerTimes,
    /// `morphtimes`.
    pub morph_times: MorphTimes,
    /// `trajectories`.
    pub trajectories: Trajectories,
    /// `avatargeometry` hand tables.
    pub hands: HandTables,
    /// `gesturegeometry` attributes.
    pub gesture_geometry: GestureGeometry,
    /// `gesturegeometry/elbowdirections` (degrees), left arm falling back to the right.
    pub elbow_directions: ElbowDirections,
    /// `controllers` children (tracking-controller responses).
    pub controllers: Vec<Controller>,
}

impl Config {
    /// Parses an avatar's `config.xml` and COMMON's, and merges COMMON into the avatar's.
    pub fn parse(avatar: &str, common: &str) -> Result<Config, ConfigError> {
        let avatar = xml::parse(avatar)?;
        let common = xml::parse(common)?;
        if avatar.name != "config" {
            return Err(ConfigError::NotConfig(avatar.name));
        }
        if common.name != "config" {
            return Err(ConfigError::NotConfig(common.name));
        }
        Config::from_tree(merge(avatar, common))
    }

    /// Decodes the typed sections of an already merged tree.
    pub fn from_tree(tree: Element) -> Result<Config, ConfigError> {
        let major: String = get(&tree, "version", "majorid")?;
        if major != MAJOR_ID {
            return Err(ConfigError::BadValue {
                path: "version/@majorid".into(),
                value: major,
                problem: format!("is not the supported version {MAJOR_ID}"),
            });
        }
        if tree.child("waitgesture").is_none() {
            return Err(ConfigError::Missing {
                path: "waitgesture".into(),
            });
        }
        Ok(Config {
            gesture_timing: GestureTiming::read(&tree)?,
            signing_space: SigningSpace::read(&tree)?,
            body_constraints: BodyConstraints::read(&tree)?,
            manner_times: MannerTimes::read(&tree)?,
            morph_times: MorphTimes::read(&tree)?,
            trajectories: Trajectories::read(&tree)?,
            hands: HandTables::read(&tree)?,
            gesture_geometry: GestureGeometry::read(&tree)?,
            elbow_directions: ElbowDirections::read(&tree)?,
            controllers: Controller::read_all(&tree)?,
            tree,
        })
    }

    /// The element at a path below `<config>` (first match at each step).
    pub fn element(&self, path: &str) -> Option<&Element> {
        self.tree.at_path(path)
    }

    /// An attribute's text.
    pub fn attr(&self, path: &str, attr: &str) -> Option<&str> {
        self.element(path).and_then(|e| e.attr(attr))
    }

    /// An attribute as a number, with an error naming `path/@attr`.
    pub fn f32(&self, path: &str, attr: &str) -> Result<f32, ConfigError> {
        get(&self.tree, path, attr)
    }

    /// Any attribute that implements [`FromAttr`], with an error naming `path/@attr`.
    pub fn get<T: FromAttr>(&self, path: &str, attr: &str) -> Result<T, ConfigError> {
        get(&self.tree, path, attr)
    }

    /// A factor from one of the `gesturegeometry` size tables (§2.2.5), e.g.
    /// `size_factor("gesturegeometry/circle_radii", "small")`. As the COMMON comment says, a
    /// missing `medium` is 1 and a missing `undef` is the `medium` value.
    pub fn size_factor(&self, table: &str, size: &str) -> Result<f32, ConfigError> {
        match self.attr(table, size) {
            Some(_) => self.f32(table, size),
            None if size == "medium" => Ok(1.0),
            None if size == "undef" => self.size_factor(table, "medium"),
            None => Err(ConfigError::Missing {
                path: format!("{table}/@{size}"),
            }),
        }
    }

    /// The rest posture: the `<waitgesture>` element, holding a gestural SiGML sign.
    pub fn wait_gesture(&self) -> Option<&Element> {
        self.tree.child("waitgesture")
    }

    /// The effective f/m/s morph-time token durations in seconds (value × STD_MOVE, §2.2.10).
    pub fn morph_token_seconds(&self) -> MorphTimes {
        let k = self.gesture_timing.std_move;
        MorphTimes {
            fast: self.morph_times.fast * k,
            medium: self.morph_times.medium * k,
            slow: self.morph_times.slow * k,
        }
    }

    /// The merged document as XML text (comments are not kept).
    pub fn to_xml(&self) -> String {
        self.tree.to_xml_document()
    }
}

fn get<T: FromAttr>(tree: &Element, path: &str, attr: &str) -> Result<T, ConfigError> {
    let full = || format!("{path}/@{attr}");
    let text = tree
        .at_path(path)
        .and_then(|e| e.attr(attr))
        .ok_or_else(|| ConfigError::Missing { path: full() })?;
    T::from_attr(text).map_err(|problem| ConfigError::BadValue {
        path: full(),
        value: text.to_string(),
        problem,
    })
}

/// Declares a struct whose fields are required attributes of one config element.
macro_rules! section {
    ($(#[$meta:meta])* $name:ident = $path:literal { $($field:ident : $ty:ty = $attr:literal),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize)]
        pub struct $name {
            $(
                #[doc = concat!("`", $path, "/@", $attr, "`")]
                pub $field: $ty,
            )*
        }

        impl $name {
            /// The element's path below `<config>`.
            pub const PATH: &'static str = $path;

            fn read(tree: &Element) -> Result<Self, ConfigError> {
                Ok(Self { $($field: get(tree, $path, $attr)?,)* })
            }
        }
    };
}

section! {
    /// Movement time base (§2.2.3): STD_MOVE seconds and factors of it.
    GestureTiming = "gesturetiming" {
        std_move: f32 = "STD_MOVE",
        small_curve: f32 = "SMALLCURVE",
        medium_curve: f32 = "MEDIUMCURVE",
        big_curve: f32 = "BIGCURVE",
        circle: f32 = "CIRCLE",
        zigzag: f32 = "ZIGZAG",
        zigzag_reps: f32 = "ZIGZAG_REPS",
        return_move: f32 = "RETURN_MOVE",
        repeat_scale: f32 = "REPEAT_SCALE",
        sign_gap: f32 = "SIGN_GAP",
        phrase_gap: f32 = "PHRASE_GAP",
        successive_fingers: f32 = "SUCCESSIVE_FINGERS",
        shape_lead: f32 = "shape_lead",
        orientation_lead: f32 = "orientation_lead",
    }
}

section! {
    /// HamNoSys signing-space grid (§2.2.4).
    SigningSpace = "signingspace" {
        horiz_spacing: f32 = "horiz_spacing",
        vert_spacing: f32 = "vert_spacing",
        inout_spacing: f32 = "inout_spacing",
        signspacesitesize: f32 = "signspacesitesize",
        fan: f32 = "fan",
        curve: f32 = "curve",
        nearbelly: f32 = "nearbelly",
        torsositesize: f32 = "torsositesize",
        neckheight: f32 = "neckheight",
    }
}

section! {
    /// Arm IK limits in radians (§2.2.7).
    BodyConstraints = "bodyconstraints" {
        elbow_max_straightness: f32 = "elbow_max_straightness",
        elbow_max_raise: f32 = "elbow_max_raise",
        arm_plane_angle: f32 = "arm_plane_angle",
        sc_angle_proportion: f32 = "scAngleProportion",
        max_sc_angle_up: f32 = "maxScAngleUp",
        max_sc_angle_down: f32 = "maxScAngleDown",
        max_sc_angle_fwd: f32 = "maxScAngleFwd",
        max_sc_angle_back: f32 = "maxScAngleBack",
        reach_far: f32 = "reachFar",
        reach_near_hard: f32 = "reachNearHard",
        reach_near_soft: f32 = "reachNearSoft",
        body_angle: f32 = "bodyAngle",
        right_body_vector: Vec3 = "rightBodyVector",
        left_body_vector: Vec3 = "leftBodyVector",
        upper_arm_proportion: f32 = "upperArmProportion",
        forearm_twist_ratio: f32 = "forearmTwistRatio",
        upperarm_twist_ratio: f32 = "upperarmTwistRatio",
        hand_angle: f32 = "handAngle",
        wrist_radial_limit: f32 = "wristRadialLimit",
        wrist_ulnar_limit: f32 = "wristUlnarLimit",
        wrist_dorsal_limit: f32 = "wristDorsalLimit",
        wrist_palmar_limit: f32 = "wristPalmarLimit",
    }
}

section! {
    /// Movement-duration multipliers of a targetted move (§2.2.9).
    MannerTimes = "mannertimes" {
        targetted: f32 = "targetted",
        fast: f32 = "fast",
        slow: f32 = "slow",
        tense: f32 = "tense",
        rest: f32 = "rest",
        halt: f32 = "halt",
        lax: f32 = "lax",
        softcontact: f32 = "softcontact",
        hardcontact: f32 = "hardcontact",
        linear: f32 = "linear",
    }
}

section! {
    /// The f / m / s tokens of nonmanuals.xml timing strings (§2.2.10), as multiples of STD_MOVE.
    MorphTimes = "morphtimes" {
        fast: f32 = "fast",
        medium: f32 = "medium",
        slow: f32 = "slow",
    }
}

section! {
    /// Movement geometry (§2.2.5): default hand-to-site gaps and shape ratios.
    GestureGeometry = "gesturegeometry" {
        hand_distance: f32 = "handDistance",
        arm_distance: f32 = "armDistance",
        head_distance: f32 = "headDistance",
        torso_distance: f32 = "torsoDistance",
        leadin_angle: f32 = "leadinangle",
        leadout_angle: f32 = "leadoutangle",
        zigzag_ratio: f32 = "zigzag_ratio",
        baseshift_ratio: f32 = "baseshift_ratio",
        movement_to_size_ratio: f32 = "movement_to_size_ratio",
        elbow_raise: f32 = "elbowRaise",
    }
}

/// Where the elbow points for each extreme wrist position, in degrees (§2.2.5).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ElbowDirections {
    /// Right arm: `[out, in, up, down, forward, zero]`.
    pub right: [f32; 6],
    /// Left arm (`left_*`; the right values where missing, as the engine does).
    pub left: [f32; 6],
}

impl ElbowDirections {
    /// Attribute names, in the order of the arrays.
    pub const KEYS: [&'static str; 6] = ["out", "in", "up", "down", "forward", "zero"];
    const PATH: &'static str = "gesturegeometry/elbowdirections";

    fn read(tree: &Element) -> Result<Self, ConfigError> {
        let mut right = [0.0; 6];
        let mut left = [0.0; 6];
        for ((r, l), key) in right.iter_mut().zip(left.iter_mut()).zip(Self::KEYS) {
            *r = get(tree, Self::PATH, key)?;
            let left_key = format!("left_{key}");
            *l = match tree.at_path(Self::PATH).and_then(|e| e.attr(&left_key)) {
                Some(_) => get(tree, Self::PATH, &left_key)?,
                None => *r,
            };
        }
        Ok(Self { right, left })
    }
}

/// An oscillating motion of `gesturegeometry` (`fingerplay`, `wrist_waggling/nodding`, …).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Oscillation {
    /// Angle towards the palm / first direction (rad).
    pub amplitude1: f32,
    /// Angle the other way (rad).
    pub amplitude2: f32,
    /// Number of cycles.
    pub numcycles: f32,
    /// Duration per cycle, × STD_MOVE.
    pub duration: f32,
    /// Phase span over which the amplitude ramps up.
    pub leadinangle: f32,
    /// Phase span over which it ramps down.
    pub leadoutangle: f32,
}

impl Config {
    /// An oscillation table below `gesturegeometry`, e.g. `fingerplay` or
    /// `wrist_waggling/twisting`.
    pub fn oscillation(&self, name: &str) -> Result<Oscillation, ConfigError> {
        let path = format!("gesturegeometry/{name}");
        Ok(Oscillation {
            amplitude1: self.f32(&path, "amplitude1")?,
            amplitude2: self.f32(&path, "amplitude2")?,
            numcycles: self.f32(&path, "numcycles")?,
            duration: self.f32(&path, "duration")?,
            leadinangle: self.f32(&path, "leadinangle")?,
            leadoutangle: self.f32(&path, "leadoutangle")?,
        })
    }
}

/// One child of `<controllers>` (§2.2.12).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Controller {
    /// Child tag: `handLoc`, `handRot`, `handshape`, `wrist`, `arm`, `all`.
    pub name: String,
    /// `timeConstant`.
    pub time_constant: f32,
    /// `oscConstant`.
    pub osc_constant: f32,
    /// `speedUp`.
    pub speed_up: f32,
    /// `overshoot` (0 when absent).
    pub overshoot: f32,
}

impl Controller {
    fn read_all(tree: &Element) -> Result<Vec<Self>, ConfigError> {
        let Some(el) = tree.child("controllers") else {
            return Ok(Vec::new());
        };
        el.children
            .iter()
            .map(|c| {
                let path = format!("controllers/{}", c.name);
                Ok(Controller {
                    name: c.name.clone(),
                    time_constant: get(tree, &path, "timeConstant")?,
                    osc_constant: get(tree, &path, "oscConstant")?,
                    speed_up: get(tree, &path, "speedUp")?,
                    overshoot: match c.attr("overshoot") {
                        Some(_) => get(tree, &path, "overshoot")?,
                        None => 0.0,
                    },
                })
            })
            .collect()
    }
}

/// One damped controller of `<trajectories>` (§2.2.11).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Trajectory {
    /// Child tag: `targetted`, `lax`, `softcontact`, …
    pub name: String,
    /// `timeConstant`: roughly the inverse of the response time.
    pub time_constant: f32,
    /// `oscConstant`: 0 critical damping, > 0 under-damped.
    pub osc_constant: f32,
    /// `speedUp`: growth of the time constant as the error falls.
    pub speed_up: f32,
    /// `overshoot` (obsolete apart from contact stops).
    pub overshoot: f32,
    /// `endpoint` (the element's own, else the `<trajectories>` one).
    pub endpoint: f32,
    /// `overrun` (stop and contact types only).
    pub overrun: Option<f32>,
}

/// `<trajectories>`: shapes of movement and morph ramps.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Trajectories {
    /// `endpoint`.
    pub endpoint: f32,
    /// `numsteps`.
    pub numsteps: f32,
    /// The children in file order.
    pub kinds: Vec<Trajectory>,
}

impl Trajectories {
    fn read(tree: &Element) -> Result<Self, ConfigError> {
        let endpoint: f32 = get(tree, "trajectories", "endpoint")?;
        let numsteps: f32 = get(tree, "trajectories", "numsteps")?;
        let mut kinds = Vec::new();
        if let Some(el) = tree.child("trajectories") {
            for child in &el.children {
                let path = format!("trajectories/{}", child.name);
                let opt = |attr: &str| -> Result<Option<f32>, ConfigError> {
                    child
                        .attr(attr)
                        .map_or(Ok(None), |_| get(tree, &path, attr).map(Some))
                };
                kinds.push(Trajectory {
                    name: child.name.clone(),
                    time_constant: get(tree, &path, "timeConstant")?,
                    osc_constant: get(tree, &path, "oscConstant")?,
                    speed_up: get(tree, &path, "speedUp")?,
                    overshoot: opt("overshoot")?.unwrap_or(0.0),
                    endpoint: opt("endpoint")?.unwrap_or(endpoint),
                    overrun: opt("overrun")?,
                });
            }
        }
        Ok(Self {
            endpoint,
            numsteps,
            kinds,
        })
    }

    /// The controller with this tag name.
    pub fn get(&self, name: &str) -> Option<&Trajectory> {
        self.kinds.iter().find(|t| t.name == name)
    }
}

/// One `avatargeometry/handshapes` child: a HamNoSys base handshape.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Handshape {
    /// The tag, the SiGML `handshape` value (`fist`, `flat`, `pinch12`, …).
    pub name: String,
    /// Row of [`HandTables::classes`] used for modifiers and thumb positions.
    pub class: String,
    /// The selected digits (1 thumb … 5 little finger).
    pub extended_fingers: Vec<u8>,
    /// Bends of the selected digits.
    pub special_bends: Bends,
    /// Bends of the other digits.
    pub ordinary_bends: Bends,
}

/// One `avatargeometry/handshapeclasses` child: bend modifiers and thumb vectors.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HandshapeClass {
    /// Class name (`fist`, `flat`, `splay`, `pinchall`, …).
    pub name: String,
    /// `(modifier or thumb position, bend vector)` in file order.
    pub entries: Vec<(String, Bends)>,
}

impl HandshapeClass {
    /// The bend vector of a modifier (`bent`, `round`, …) or thumb position (`out`, …).
    pub fn get(&self, key: &str) -> Option<&Bends> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, b)| b)
    }
}

/// One `avatargeometry/fingerlimits/onefingerlimits` (radians).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FingerLimits {
    /// 1 thumb … 5 little finger.
    pub digit: u8,
    /// Largest base bend.
    pub base: f32,
    /// Largest middle-joint bend.
    pub midjoint: f32,
    /// Largest end-joint bend.
    pub endjoint: f32,
    /// Base bend of the flat hand.
    pub basezero: f32,
    /// Middle bend of the flat hand.
    pub midjointzero: f32,
    /// End bend of the flat hand.
    pub endjointzero: f32,
    /// Largest splay towards the little finger.
    pub minsplay: f32,
    /// Largest splay towards the thumb.
    pub maxsplay: f32,
    /// Splay of the flat hand (fingers only).
    pub flatsplay: Option<f32>,
    /// Splay in a fist (fingers only).
    pub fistsplay: Option<f32>,
    /// Twist in a fist (fingers only).
    pub fisttwist: Option<f32>,
}

/// The hand tables of `avatargeometry` (§2.2.13).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HandTables {
    /// `handshapes` children in order.
    pub handshapes: Vec<Handshape>,
    /// `handshapeclasses` children in order.
    pub classes: Vec<HandshapeClass>,
    /// `fingerlimits` children in order.
    pub finger_limits: Vec<FingerLimits>,
    /// `incrementalthumbbending`: modifier → extra thumb vector.
    pub incremental_thumb_bending: Vec<(String, Bends)>,
    /// `ceefingers@slack`.
    pub cee_slack: f32,
    /// `ceefingers@tight`.
    pub cee_tight: f32,
    /// `specialcases`: key → bend vector.
    pub special_cases: Vec<(String, Bends)>,
}

impl HandTables {
    fn read(tree: &Element) -> Result<Self, ConfigError> {
        let shapes_path = "avatargeometry/handshapes";
        let shapes = tree
            .at_path(shapes_path)
            .ok_or_else(|| ConfigError::Missing {
                path: shapes_path.into(),
            })?;
        let mut handshapes = Vec::new();
        for hs in &shapes.children {
            let path = format!("{shapes_path}/{}", hs.name);
            let fingers: String = get(tree, &path, "extendedfingers").unwrap_or_default();
            let extended_fingers = fingers
                .chars()
                .filter(|c| !c.is_whitespace())
                .map(|c| match c.to_digit(10) {
                    Some(d @ 1..=5) => Ok(d as u8),
                    _ => Err(ConfigError::BadValue {
                        path: format!("{path}/@extendedfingers"),
                        value: fingers.clone(),
                        problem: "has a character that is not a digit 1..5".into(),
                    }),
                })
                .collect::<Result<Vec<u8>, _>>()?;
            handshapes.push(Handshape {
                name: hs.name.clone(),
                class: get(tree, &path, "class")?,
                extended_fingers,
                special_bends: get(tree, &path, "specialbends")?,
                ordinary_bends: get(tree, &path, "ordinarybends")?,
            });
        }
        let bends_of = |path: &str, el: &Element| -> Result<Vec<(String, Bends)>, ConfigError> {
            el.attributes
                .iter()
                .map(|(k, v)| {
                    Bends::from_attr(v)
                        .map(|b| (k.clone(), b))
                        .map_err(|problem| ConfigError::BadValue {
                            path: format!("{path}/@{k}"),
                            value: v.clone(),
                            problem,
                        })
                })
                .collect()
        };
        let mut classes = Vec::new();
        if let Some(el) = tree.at_path("avatargeometry/handshapeclasses") {
            for class in &el.children {
                let path = format!("avatargeometry/handshapeclasses/{}", class.name);
                classes.push(HandshapeClass {
                    name: class.name.clone(),
                    entries: bends_of(&path, class)?,
                });
            }
        }
        let mut finger_limits = Vec::new();
        if let Some(el) = tree.at_path("avatargeometry/fingerlimits") {
            for (i, lim) in el.children_named("onefingerlimits").enumerate() {
                let path = format!("avatargeometry/fingerlimits/onefingerlimits[{}]", i + 1);
                let num = |attr: &str| -> Result<f32, ConfigError> {
                    let text = lim.attr(attr).ok_or_else(|| ConfigError::Missing {
                        path: format!("{path}/@{attr}"),
                    })?;
                    f32::from_attr(text).map_err(|problem| ConfigError::BadValue {
                        path: format!("{path}/@{attr}"),
                        value: text.to_string(),
                        problem,
                    })
                };
                let opt = |attr: &str| lim.attr(attr).map(|_| num(attr)).transpose();
                let digit = num("digit")?;
                if !(1.0..=5.0).contains(&digit) || digit.fract() != 0.0 {
                    return Err(ConfigError::BadValue {
                        path: format!("{path}/@digit"),
                        value: digit.to_string(),
                        problem: "is not a digit 1..5".into(),
                    });
                }
                finger_limits.push(FingerLimits {
                    digit: digit as u8,
                    base: num("base")?,
                    midjoint: num("midjoint")?,
                    endjoint: num("endjoint")?,
                    basezero: num("basezero")?,
                    midjointzero: num("midjointzero")?,
                    endjointzero: num("endjointzero")?,
                    minsplay: num("minsplay")?,
                    maxsplay: num("maxsplay")?,
                    flatsplay: opt("flatsplay")?,
                    fistsplay: opt("fistsplay")?,
                    fisttwist: opt("fisttwist")?,
                });
            }
        }
        let incremental_thumb_bending = match tree.at_path("avatargeometry/incrementalthumbbending")
        {
            Some(el) => bends_of("avatargeometry/incrementalthumbbending", el)?,
            None => Vec::new(),
        };
        let special_cases = match tree.at_path("avatargeometry/specialcases") {
            Some(el) => bends_of("avatargeometry/specialcases", el)?,
            None => Vec::new(),
        };
        Ok(Self {
            handshapes,
            classes,
            finger_limits,
            incremental_thumb_bending,
            cee_slack: get(tree, "avatargeometry/ceefingers", "slack")?,
            cee_tight: get(tree, "avatargeometry/ceefingers", "tight")?,
            special_cases,
        })
    }

    /// The handshape with this SiGML name.
    pub fn handshape(&self, name: &str) -> Option<&Handshape> {
        self.handshapes.iter().find(|h| h.name == name)
    }

    /// The handshape class with this name.
    pub fn class(&self, name: &str) -> Option<&HandshapeClass> {
        self.classes.iter().find(|c| c.name == name)
    }

    /// The limits of a digit (1 thumb … 5 little finger).
    pub fn finger_limits(&self, digit: u8) -> Option<&FingerLimits> {
        self.finger_limits.iter().find(|f| f.digit == digit)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn el(name: &str, attrs: &[(&str, &str)]) -> Element {
        attrs
            .iter()
            .fold(Element::new(name), |e, (k, v)| e.with_attr(*k, *v))
    }

    #[test]
    fn avatar_attribute_wins_and_missing_ones_come_from_common() {
        let avatar = Element::new("config").with_child(el("gesturetiming", &[("CIRCLE", "3.0")]));
        let common = Element::new("config").with_child(el(
            "gesturetiming",
            &[("STD_MOVE", "0.54"), ("CIRCLE", "1.5")],
        ));
        let merged = merge(avatar, common);
        let gt = merged.child("gesturetiming").unwrap();
        assert_eq!(gt.attr("CIRCLE"), Some("3.0"));
        assert_eq!(gt.attr("STD_MOVE"), Some("0.54"));
        assert_eq!(merged.children.len(), 1);
    }

    #[test]
    fn children_pair_by_tag_name_first_match_not_by_key() {
        // anna's single onefingerlimits for digit 2 receives the missing attributes of COMMON's
        // first onefingerlimits (digit 1), and every other COMMON one merges into it as well.
        let avatar = Element::new("config").with_child(
            Element::new("fingerlimits")
                .with_child(el("onefingerlimits", &[("digit", "2"), ("base", "0.785")])),
        );
        let common = Element::new("config").with_child(
            Element::new("fingerlimits")
                .with_child(el(
                    "onefingerlimits",
                    &[("digit", "1"), ("base", "1.57"), ("midjoint", "0.5")],
                ))
                .with_child(el(
                    "onefingerlimits",
                    &[("digit", "2"), ("base", "1.57"), ("flatsplay", "-0.12")],
                )),
        );
        let merged = merge(avatar, common);
        let fl = merged.child("fingerlimits").unwrap();
        assert_eq!(fl.children.len(), 1);
        let one = &fl.children[0];
        assert_eq!(one.attr("digit"), Some("2"));
        assert_eq!(one.attr("base"), Some("0.785"));
        assert_eq!(one.attr("midjoint"), Some("0.5"));
        assert_eq!(one.attr("flatsplay"), Some("-0.12"));
    }

    #[test]
    fn unpaired_common_children_are_appended_in_order() {
        let avatar = Element::new("config").with_child(
            Element::new("handshapes").with_child(el("pinch12", &[("specialbends", "2.6 2 1 0")])),
        );
        let common = Element::new("config")
            .with_child(el("version", &[("majorid", MAJOR_ID)]))
            .with_child(
                Element::new("handshapes")
                    .with_child(el("fist", &[("ordinarybends", "4440")]))
                    .with_child(el(
                        "pinch12",
                        &[("specialbends", "2.5 2 1 0"), ("class", "pinch12")],
                    )),
            );
        let merged = merge(avatar, common);
        let names: Vec<_> = merged.children.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["handshapes", "version"]);
        let hs = merged.child("handshapes").unwrap();
        let names: Vec<_> = hs.children.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["pinch12", "fist"]);
        assert_eq!(hs.children[0].attr("specialbends"), Some("2.6 2 1 0"));
        assert_eq!(hs.children[0].attr("class"), Some("pinch12"));
    }

    #[test]
    fn different_names_do_not_merge() {
        let merged = merge(Element::new("a"), el("b", &[("x", "1")]));
        assert_eq!(merged.attr("x"), None);
    }

    #[test]
    fn bend_vectors_in_both_spellings() {
        assert_eq!(Bends::from_attr("4440").unwrap().0, [4.0, 4.0, 4.0, 0.0]);
        assert_eq!(
            Bends::from_attr(" 2.5 2 1 0").unwrap().0,
            [2.5, 2.0, 1.0, 0.0]
        );
        assert_eq!(Bends::from_attr("-0.4 2 2.4 -0.0 -0.3").unwrap().0.len(), 5);
        assert_eq!(Bends::from_attr("0").unwrap().0, [0.0]);
        assert!(Bends::from_attr("4 x 4").is_err());
    }

    /// A complete minimal config, as COMMON would give it.
    pub(crate) fn common_text() -> String {
        r#"<config>
  <version majorid="2007-03-18" minorid="2007-03-18"/>
  <gesturetiming STD_MOVE="0.27" SMALLCURVE="1.05" MEDIUMCURVE="1.1" BIGCURVE="1.2" CIRCLE="1.5" ZIGZAG="3.5" ZIGZAG_REPS="3" RETURN_MOVE="0.7" REPEAT_SCALE="0.6" SIGN_GAP="0.15" PHRASE_GAP="2.6" SUCCESSIVE_FINGERS="0.5" shape_lead="0.8" orientation_lead="0"/>
  <signingspace horiz_spacing="0.8" vert_spacing="0.25" inout_spacing="0.15" signspacesitesize="1.2" fan="0.6" curve="1" nearbelly="0.10" torsositesize="0.10" neckheight="0.02"/>
  <bodyconstraints elbow_max_straightness="0.25" elbow_max_raise="1.6" arm_plane_angle="0.4" scAngleProportion="0.5" maxScAngleUp="0.6" maxScAngleDown="0.02" maxScAngleFwd="0.6" maxScAngleBack="0.6" reachFar="0.8" reachNearHard="0.16" reachNearSoft="2" bodyAngle="1.90" rightBodyVector="-1.5 1 1" leftBodyVector="1.5 1 1" upperArmProportion="0.3" forearmTwistRatio="0.5" upperarmTwistRatio="0.5" handAngle="0.6" wristRadialLimit="0.3" wristUlnarLimit="0.8" wristDorsalLimit="1.5" wristPalmarLimit="1.57"/>
  <mannertimes targetted="1" fast="0.45" slow="2.2" tense="2.3" rest="2" halt="1.05" lax="1.2" softcontact="1.1" hardcontact="1.25" linear="1"/>
  <morphtimes fast="0.39" medium="0.6" slow="1.2"/>
  <trajectories endpoint="0.99" numsteps="1000">
    <targetted timeConstant="4" oscConstant="0.05" speedUp="8" overshoot="0"/>
    <suddenstop timeConstant="8" oscConstant="0.15" speedUp="8" overshoot="0.2" endpoint="0.9" overrun="0.5"/>
  </trajectories>
  <avatargeometry>
    <handshapes>
      <fist specialbends="0000" ordinarybends="4440" extendedfingers="" class="fist"/>
      <flat specialbends="0000" ordinarybends="0000" extendedfingers="2345" class="flat"/>
    </handshapes>
    <handshapeclasses><fist straight="000" bent="400" out="-0.4 2.6 2.4 -0.0 0.3"/></handshapeclasses>
    <fingerlimits><onefingerlimits digit="1" base="1.57" midjoint="1.57" endjoint="1.57" basezero="0" midjointzero="0" endjointzero="0" minsplay="0" maxsplay="1.57"/></fingerlimits>
    <ceefingers slack="-0.8" tight="0.5"/>
  </avatargeometry>
  <gesturegeometry handDistance="0.10" armDistance="0.10" headDistance="0.10" torsoDistance="0.10" leadinangle="0.9" leadoutangle="0.9" zigzag_ratio="0.33" baseshift_ratio="0.5" movement_to_size_ratio="1.3" elbowRaise="15">
    <elbowdirections out="10" in="80" up="30" down="20" forward="20" zero="20" left_in="70"/>
    <fingerplay amplitude1="0.35" amplitude2="-0.05" numcycles="2" duration="1" leadinangle="1.5" leadoutangle="1.5"/>
  </gesturegeometry>
  <controllers><handLoc timeConstant="40" oscConstant="0.05" speedUp="10" overshoot="0"/><arm timeConstant="10" oscConstant="0.05" speedUp="5"/></controllers>
  <waitgesture><hamgestural_sign gloss="=wait"/></waitgesture>
</config>"#
            .to_string()
    }

    #[test]
    fn typed_sections_read_from_the_merged_tree() {
        let avatar =
            r#"<config><gesturetiming STD_MOVE="0.54"/><signingspace nearbelly="0.3"/></config>"#;
        let c = Config::parse(avatar, &common_text()).unwrap();
        assert_eq!(c.gesture_timing.std_move, 0.54);
        assert_eq!(c.gesture_timing.circle, 1.5);
        assert_eq!(c.signing_space.nearbelly, 0.3);
        assert_eq!(
            c.body_constraints.right_body_vector,
            Vec3::new(-1.5, 1.0, 1.0)
        );
        assert!((c.morph_token_seconds().fast - 0.39 * 0.54).abs() < 1e-6);
        let stop = c.trajectories.get("suddenstop").unwrap();
        assert_eq!((stop.endpoint, stop.overrun), (0.9, Some(0.5)));
        let t = c.trajectories.get("targetted").unwrap();
        assert_eq!((t.endpoint, t.overrun), (0.99, None));
        let flat = c.hands.handshape("flat").unwrap();
        assert_eq!(flat.extended_fingers, [2, 3, 4, 5]);
        assert_eq!(
            c.hands.handshape("fist").unwrap().ordinary_bends.0,
            [4.0, 4.0, 4.0, 0.0]
        );
        assert_eq!(
            c.hands.class("fist").unwrap().get("out").unwrap().0.len(),
            5
        );
        assert_eq!(c.hands.finger_limits(1).unwrap().maxsplay, 1.57);
        assert_eq!(c.hands.cee_tight, 0.5);
        assert!(c.wait_gesture().is_some());
        assert_eq!(c.gesture_geometry.elbow_raise, 15.0);
        assert_eq!(
            c.elbow_directions.right,
            [10.0, 80.0, 30.0, 20.0, 20.0, 20.0]
        );
        assert_eq!(
            c.elbow_directions.left,
            [10.0, 70.0, 30.0, 20.0, 20.0, 20.0]
        );
        assert_eq!(c.oscillation("fingerplay").unwrap().amplitude2, -0.05);
        let err = c.oscillation("wrist_waggling/nodding").unwrap_err();
        assert_eq!(
            err.to_string(),
            "gesturegeometry/wrist_waggling/nodding/@amplitude1: missing"
        );
        assert_eq!(c.controllers.len(), 2);
        assert_eq!(
            (c.controllers[1].name.as_str(), c.controllers[1].overshoot),
            ("arm", 0.0)
        );
    }

    #[test]
    fn size_tables_default_medium_to_one_and_undef_to_medium() {
        let common = common_text().replace(
            "<fingerplay ",
            r#"<straight_sizes verysmall="0.15" big="1.6"/><incrdecr_sizes undef="1" medium="2"/><fingerplay "#,
        );
        let c = Config::parse("<config/>", &common).unwrap();
        let t = "gesturegeometry/straight_sizes";
        assert_eq!(c.size_factor(t, "big").unwrap(), 1.6);
        assert_eq!(c.size_factor(t, "medium").unwrap(), 1.0);
        assert_eq!(c.size_factor(t, "undef").unwrap(), 1.0);
        assert_eq!(
            c.size_factor("gesturegeometry/incrdecr_sizes", "undef")
                .unwrap(),
            1.0
        );
        assert_eq!(
            c.size_factor("gesturegeometry/incrdecr_sizes", "medium")
                .unwrap(),
            2.0
        );
        let err = c.size_factor(t, "small").unwrap_err();
        assert_eq!(
            err.to_string(),
            "gesturegeometry/straight_sizes/@small: missing"
        );
    }

    #[test]
    fn bad_and_missing_values_name_their_path() {
        let avatar = r#"<config><gesturetiming STD_MOVE="fast"/></config>"#;
        let err = Config::parse(avatar, &common_text()).unwrap_err();
        assert_eq!(
            err,
            ConfigError::BadValue {
                path: "gesturetiming/@STD_MOVE".into(),
                value: "fast".into(),
                problem: "is not a number".into()
            }
        );
        assert!(err.to_string().starts_with("gesturetiming/@STD_MOVE:"));

        let common = common_text().replace(r#" CIRCLE="1.5""#, "");
        let err = Config::parse("<config/>", &common).unwrap_err();
        assert_eq!(err.to_string(), "gesturetiming/@CIRCLE: missing");

        let common = common_text().replace("2007-03-18\" minorid", "2001-01-01\" minorid");
        let err = Config::parse("<config/>", &common).unwrap_err();
        assert!(err.to_string().contains("version/@majorid"), "{err}");
    }

    #[test]
    fn merged_tree_writes_back_and_reloads_identically() {
        let avatar = r#"<config><signingspace nearbelly="0.3"/></config>"#;
        let c = Config::parse(avatar, &common_text()).unwrap();
        let again = Config::parse(&c.to_xml(), "<config/>").unwrap();
        assert_eq!(again.tree.children.len(), c.tree.children.len());
        assert_eq!(again.signing_space, c.signing_space);
        assert_eq!(again.hands, c.hands);
        assert_eq!(again.trajectories, c.trajectories);
    }
}
