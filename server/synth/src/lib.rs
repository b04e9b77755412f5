//! Synthesis: a Gestural SiGML [`Document`] and a signing avatar into a [`Clip`] of bone
//! rotation tracks, modelled on JASigning's Animgen and measured against its output.
//!
//! A [`Rig`] is built once per avatar (skeleton in metres, signing space, timing from config,
//! the rest posture of config's wait gesture); [`synthesize_with`] then turns documents into
//! clips. Each sign starts with a lax transition from where the hands were into its initial
//! posture (hand configuration and location), then performs its motions; a sign that cannot be
//! made is reported in [`Synthesis::failures`] and skipped.
//!
//! ```
//! use signcast_synth::{Options, Rig, synthesize_with};
//! use signcast_sigml::document::{Document, Manual, Sign};
//!
//! let rig = Rig::from_parts(signcast_synth::testing::tiny_skeleton(), &Default::default()).unwrap();
//! let doc = Document { signs: vec![Sign { gloss: "hello".into(), manual: Some(Manual::default()), ..Sign::default() }] };
//! let out = synthesize_with(&doc, &rig, &Options::default());
//! assert!(out.failures.is_empty());
//! assert_eq!(out.clip.signs.len(), 1);
//! assert!(out.clip.duration > 0.2);
//! ```

pub mod fingers;
pub mod handshape;
pub mod ik;
pub mod keying;
pub mod location;
pub mod motion;
pub mod nonmanual;
pub mod orientation;
pub mod posture;
pub mod sequence;
pub mod skeleton;
pub mod testing;
pub mod timing;

use glam::{Quat, Vec3};
use signcast_avatar::Avatar;
use signcast_avatar::asd::Asd;
use signcast_avatar::config::Config;
pub use signcast_clip::Clip;
use signcast_sigml::document::Document;

use crate::fingers::FingerShaper;
use crate::location::{Space, SpaceConfig};
use crate::motion::Geometry;
use crate::posture::HandPose;
use crate::skeleton::{Hand, Skeleton, World};
use crate::timing::Timing;

/// Why synthesis cannot start or a sign cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SynthError {
    /// The avatar lacks something synthesis needs.
    #[error("avatar: {0}")]
    Avatar(String),
    /// A sign cannot be performed.
    #[error("sign {index} ({gloss:?}): {message}")]
    Sign {
        index: usize,
        gloss: String,
        message: String,
    },
}

/// Synthesis options.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Frame rate the clip will mostly be sampled at: the arm tracks are keyed at this rate
    /// (at least 25 per second) and interpolated in between.
    pub fps: f32,
}

impl Default for Options {
    fn default() -> Self {
        Self { fps: 25.0 }
    }
}

/// A sign that could not be synthesized.
#[derive(Debug, Clone, PartialEq)]
pub struct SignFailure {
    pub index: usize,
    pub gloss: String,
    pub message: String,
}

/// The result of synthesis: the clip of every sign that worked, and the ones that did not.
#[derive(Debug, Clone)]
pub struct Synthesis {
    pub clip: Clip,
    pub failures: Vec<SignFailure>,
    /// What was performed only in part (e.g. a nonmanual code the avatar does not define):
    /// the clip has everything else. One line each, naming the sign.
    pub warnings: Vec<String>,
}

/// Settings read from an avatar's merged config (COMMON's values where absent).
#[derive(Debug, Clone, Default)]
pub struct Settings {
    pub timing: Timing,
    pub space: SpaceConfig,
    pub geometry: Geometry,
    /// The arm's reach and the clavicle's limits (`bodyconstraints`).
    pub reach: ik::Reach,
    /// The `<waitgesture>` element.
    pub wait: Option<signcast_avatar::xml::Element>,
}

impl Settings {
    /// Reads timing, signing space and geometry from a merged config.
    pub fn from_config(c: &Config) -> Settings {
        let f = |path: &str, attr: &str, d: f32| c.f32(path, attr).unwrap_or(d);
        let gt = &c.gesture_timing;
        let mt = &c.manner_times;
        let d = Timing::default();
        let timing = Timing {
            std_move: gt.std_move,
            lax: mt.lax,
            targetted: mt.targetted,
            fast: mt.fast,
            slow: mt.slow,
            tense: mt.tense,
            rest: mt.rest,
            halt: mt.halt,
            small_curve: gt.small_curve,
            medium_curve: gt.medium_curve,
            big_curve: gt.big_curve,
            circle: gt.circle,
            zigzag: gt.zigzag,
            lax_return: f("repetitions", "timeratio_laxreturn", d.lax_return),
        };
        let ss = &c.signing_space;
        let space = SpaceConfig {
            horiz_spacing: ss.horiz_spacing,
            vert_spacing: ss.vert_spacing,
            inout_spacing: ss.inout_spacing,
            nearbelly: ss.nearbelly,
            head_distance: c.gesture_geometry.head_distance,
        };
        let g = Geometry::default();
        let geometry = Geometry {
            straight_small: f("gesturegeometry/straight_sizes", "small", g.straight_small),
            straight_big: f("gesturegeometry/straight_sizes", "big", g.straight_big),
            circle_small: f("gesturegeometry/circle_radii", "small", g.circle_small),
            circle_medium: f("gesturegeometry/circle_radii", "medium", g.circle_medium),
            circle_big: f("gesturegeometry/circle_radii", "big", g.circle_big),
            zigzag_ratio: c.gesture_geometry.zigzag_ratio,
        };
        Settings {
            timing,
            space,
            geometry,
            reach: ik::Reach::from_config(&c.body_constraints),
            wait: c.wait_gesture().cloned(),
        }
    }
}

/// Everything synthesis needs from one avatar, built once.
#[derive(Debug, Clone)]
pub struct Rig {
    pub sk: Skeleton,
    /// The world of the bind pose (body sites, shoulders).
    pub rest: World,
    pub space: Space,
    pub timing: Timing,
    pub geometry: Geometry,
    pub reach: ik::Reach,
    pub shaper: FingerShaper,
    /// The wait posture of each hand.
    pub wait: [HandPose; 2],
    /// The avatar's nonmanuals, when the rig was made from a whole avatar
    /// ([`Rig::from_avatar`]): [`synthesize_with`] then adds them to every clip.
    pub nonmanuals: Option<nonmanual::NonmanualRig>,
    /// Each arm's IK constants (from `sk`, `rest` and `reach`), made once for every clip.
    arms: [ik::Prepared; 2],
    /// Each hand's neutral orientation and lean (from `sk`), for every sign's turns.
    neutral: [(Quat, Vec3); 2],
}

/// Borrowed parts of a rig being built (for the wait posture).
#[derive(Debug)]
pub struct RigParts<'a> {
    pub sk: &'a Skeleton,
    pub rest: &'a World,
    pub space: &'a Space,
    pub timing: &'a Timing,
    pub geometry: &'a Geometry,
    pub shaper: &'a FingerShaper,
}

impl Rig {
    /// The IK constants of `hand`'s arm.
    pub fn arm(&self, hand: Hand) -> &ik::Prepared {
        &self.arms[hand.index()]
    }

    /// `hand`'s neutral orientation, from which its turns are seen, and the lean of its half
    /// turns ([`motion::Item::turn_from`]).
    pub fn neutral(&self, hand: Hand) -> (Quat, Vec3) {
        self.neutral[hand.index()]
    }

    /// The rig's parts, borrowed (what a [`motion::Planner`] plans with).
    pub fn parts(&self) -> RigParts<'_> {
        RigParts {
            sk: &self.sk,
            rest: &self.rest,
            space: &self.space,
            timing: &self.timing,
            geometry: &self.geometry,
            shaper: &self.shaper,
        }
    }

    /// A rig from a whole avatar: the manual part and its nonmanuals.
    pub fn from_avatar(avatar: &Avatar) -> Result<Rig, SynthError> {
        let mut rig = Rig::new(&avatar.asd, &avatar.config)?;
        rig.nonmanuals = Some(nonmanual::NonmanualRig::new(avatar));
        Ok(rig)
    }

    /// A rig from an avatar's `asd.xml` and merged config (manual part only).
    pub fn new(asd: &Asd, config: &Config) -> Result<Rig, SynthError> {
        let hands = handshape::Hands::new(&config.hands, asd, config.wait_gesture())
            .map_err(|e| SynthError::Avatar(format!("hand tables: {e}")))?;
        Rig::from_parts_with_hands(
            Skeleton::from_asd(asd)?,
            &Settings::from_config(config),
            Some(hands),
        )
    }

    /// A rig from a skeleton and settings.
    pub fn from_parts(sk: Skeleton, settings: &Settings) -> Result<Rig, SynthError> {
        Rig::from_parts_with_hands(sk, settings, None)
    }

    /// A rig from a skeleton, settings and the avatar's hands (handshapes from its tables).
    pub fn from_parts_with_hands(
        sk: Skeleton,
        settings: &Settings,
        hands: Option<handshape::Hands>,
    ) -> Result<Rig, SynthError> {
        let rest = sk.world(&sk.bind);
        let space = Space::new(&sk, &rest, &settings.space);
        let shaper = FingerShaper::new(&sk, hands);
        let parts = RigParts {
            sk: &sk,
            rest: &rest,
            space: &space,
            timing: &settings.timing,
            geometry: &settings.geometry,
            shaper: &shaper,
        };
        let wait = sequence::wait_posture(&parts, settings.wait.as_ref());
        let arms = [Hand::Dominant, Hand::Nondominant]
            .map(|h| ik::Prepared::new(&sk, &rest, &settings.reach, h));
        let neutral =
            [Hand::Dominant, Hand::Nondominant].map(|h| sequence::neutral_rotation(&sk, h));
        Ok(Rig {
            arms,
            neutral,
            rest,
            space,
            timing: settings.timing,
            geometry: settings.geometry,
            reach: settings.reach,
            shaper,
            wait,
            sk,
            nonmanuals: None,
        })
    }
}

/// Synthesizes every sign of `doc` on `avatar`, manual part and nonmanuals (builds a
/// [`Rig`]; build one yourself with [`Rig::from_avatar`] to synthesize many documents).
pub fn synthesize(
    doc: &Document,
    avatar: &Avatar,
    options: &Options,
) -> Result<Synthesis, SynthError> {
    let rig = Rig::from_avatar(avatar)?;
    Ok(synthesize_with(doc, &rig, options))
}

/// Constant zero tracks for the given morph channels.
pub fn zero_morphs(ids: &[String]) -> Vec<signcast_clip::MorphTrack> {
    ids.iter()
        .map(|m| signcast_clip::MorphTrack {
            morph: m.as_str().into(),
            weight: signcast_clip::Curve::constant(0.0),
        })
        .collect()
}

/// Synthesizes every sign of `doc` on the rig's avatar (with its nonmanuals when the rig has
/// them).
pub fn synthesize_with(doc: &Document, rig: &Rig, options: &Options) -> Synthesis {
    let mut tl = sequence::Timeline::default();
    let mut poses = rig.wait.clone();
    let mut t = 0.0_f32;
    let mut failures = Vec::new();
    for (index, sign) in doc.signs.iter().enumerate() {
        match sequence::plan_sign(rig, sign, t, &poses) {
            Ok((a, b, end_poses, end)) => {
                // The first sign's items become the timeline (no copy); later ones join it.
                for (hand, items) in tl.hands.iter_mut().zip([a, b]) {
                    if hand.is_empty() {
                        *hand = items;
                    } else {
                        hand.extend(items);
                    }
                }
                tl.spans.push(signcast_clip::SignSpan {
                    gloss: sign.gloss.to_lowercase(),
                    start: t,
                    end,
                });
                poses = end_poses;
                t = end;
            }
            Err(e) => failures.push(SignFailure {
                index,
                gloss: sign.gloss.clone(),
                message: e.to_string(),
            }),
        }
    }
    tl.duration = t;
    let mut clip = keying::build_clip(rig, &tl, options.fps);
    let warnings = match &rig.nonmanuals {
        Some(nm) => nm.apply(&mut clip, doc, &failures, options.fps).warnings,
        None => Vec::new(),
    };
    Synthesis {
        clip,
        failures,
        warnings,
    }
}
