//! Timing: how long each part of a sign takes (config's `gesturetiming` × `mannertimes`, the
//! size tables of `gesturegeometry`) and how a move progresses within its time (the shapes of
//! config's `trajectories`, tabulated from Animgen's output).

use signcast_sigml::document::{Manner, MotionAttrs, Size};

/// Timing constants, seconds or factors of `STD_MOVE`; COMMON's values by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub std_move: f32,
    pub lax: f32,
    pub targetted: f32,
    pub fast: f32,
    pub slow: f32,
    pub tense: f32,
    pub rest: f32,
    pub halt: f32,
    pub small_curve: f32,
    pub medium_curve: f32,
    pub big_curve: f32,
    pub circle: f32,
    pub zigzag: f32,
    /// Return stroke of a from-start repetition, as a fraction of the repeated move
    /// (`repetitions/@timeratio_laxreturn`).
    pub lax_return: f32,
}

impl Default for Timing {
    fn default() -> Self {
        Self {
            std_move: 0.27,
            lax: 1.2,
            targetted: 1.0,
            fast: 0.45,
            slow: 2.2,
            tense: 2.3,
            rest: 2.0,
            halt: 1.05,
            small_curve: 1.05,
            medium_curve: 1.1,
            big_curve: 1.2,
            circle: 1.5,
            zigzag: 3.5,
            lax_return: 0.55,
        }
    }
}

impl Timing {
    /// The transition from the previous posture into a sign's first posture.
    pub fn transition(&self) -> f32 {
        self.lax * self.std_move
    }

    /// One ordinary targetted move.
    pub fn move_time(&self) -> f32 {
        self.targetted * self.std_move
    }

    /// The product of the manner factors a motion asks for.
    pub fn manner(&self, a: &MotionAttrs) -> f32 {
        let mut f = 1.0;
        for (m, k) in [
            (Manner::Fast, self.fast),
            (Manner::Slow, self.slow),
            (Manner::Tense, self.tense),
            (Manner::Rest, self.rest),
            (Manner::Halt, self.halt),
        ] {
            if a.has_manner(m) {
                f *= k;
            }
        }
        // Explicit timing attributes (sigml.md §2.2): duration × timescale / speed.
        f *= a.timing.timescale_or_default();
        let speed = a.timing.speed_or_default();
        if speed.is_finite() && speed > 0.01 {
            f /= speed;
        }
        f
    }

    /// Duration factor of an arc of the given size.
    pub fn curve(&self, size: Option<Size>) -> f32 {
        let (factor, table) = match size {
            Some(Size::Small) => (self.small_curve, 1.0),
            Some(Size::Big) => (self.big_curve, 1.1),
            None => (self.medium_curve, 1.05),
        };
        factor * table
    }

    /// Duration of a circle of the given size (`CIRCLE` × `circle_durations`).
    pub fn circle_time(&self, size: Option<Size>) -> f32 {
        let table = match size {
            Some(Size::Small) => 1.2,
            Some(Size::Big) => 1.6,
            None => 1.3,
        };
        self.circle * table * self.std_move
    }
}

/// How a move progresses over its normalised time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// Targetted: slow start, late and steep, landing softly (Animgen's damped controller).
    Targetted,
    /// Lax: a quick start easing into the target (transitions between postures).
    Lax,
    /// Constant speed (inside oscillations and circles).
    Linear,
    /// Smoothstep: gentler than targetted, used when a targetted move would be too fast.
    Smooth,
    /// Stopping abruptly (`halt`): the move speeds up and stops dead, done in the first
    /// [`HALT_SPAN`] of the time, then holds (measured on Animgen's `book`: the way covered
    /// grows as the [`HALT_POWER`] of the time, the last frame step the largest).
    Halt,
    /// Bouncing (`bouncing`): there as for [`Profile::Halt`], then rebounding [`BOUNCE`] of the
    /// way back and settling at the end again [uncertain: no measured bounce].
    Bounce,
    /// The handshape's change in a sign's targetted transition from the previous posture
    /// (the fingers are mostly there at 40 % of the time, while the wrist is a quarter way).
    TargettedFingers,
    /// The handshape's change in a sign's lax transition: most of it in the first frames.
    LaxFingers,
    /// A tabulated profile ([`Profile::Targetted`], [`Profile::Lax`]) too steep for the step
    /// limit, never steeper than `slope`: it falls behind the table where the table is steeper
    /// and catches up in time to arrive where the table does ([`Profile::limited`]).
    Capped {
        table: &'static [f32; 11],
        slope: f32,
    },
}

/// The part of its time a halting move takes to get there ([`Profile::Halt`]).
const HALT_SPAN: f32 = 0.6;
/// How a halting move's progress grows with its time.
const HALT_POWER: f32 = 1.6;
/// How far a bouncing move rebounds, as a part of its way.
const BOUNCE: f32 = 0.15;

/// Progress of a targetted move at tenths of its time, from Animgen's frames.
const TARGETTED: [f32; 11] = [
    0.0, 0.022, 0.07, 0.14, 0.225, 0.35, 0.51, 0.73, 0.9, 0.985, 1.0,
];
/// Progress of a lax transition at tenths of its time.
const LAX: [f32; 11] = [
    0.0, 0.11, 0.28, 0.45, 0.62, 0.745, 0.835, 0.9, 0.945, 0.98, 1.0,
];
/// Progress of the handshape in a targetted transition at tenths of its time, from Animgen's
/// frames (the 42 static signs of 270 ms, within 0.002 of each other).
const TARGETTED_FINGERS: [f32; 11] = [
    0.0, 0.172, 0.363, 0.567, 0.701, 0.81, 0.897, 0.952, 0.984, 1.0, 1.0,
];
/// Progress of the handshape in a lax transition at tenths of its time, from Animgen's frames
/// (the median of 517 signs with motions; the wrist's [`LAX`] is far behind it).
const LAX_FINGERS: [f32; 11] = [
    0.0, 0.471, 0.741, 0.875, 0.934, 0.963, 0.978, 0.988, 0.994, 0.998, 1.0,
];

impl Profile {
    /// Fraction of the way at normalised time `u` (0..=1).
    ///
    /// Inlined for the plain tables (most keys' profiles), the rest apart: a call at every key
    /// made the caller save and restore its registers around it.
    #[inline]
    pub fn at(self, u: f32) -> f32 {
        let u = if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let table = match self {
            Profile::Linear => return u,
            Profile::Targetted => &TARGETTED,
            Profile::Lax => &LAX,
            Profile::TargettedFingers => &TARGETTED_FINGERS,
            Profile::LaxFingers => &LAX_FINGERS,
            _ => return self.shaped(u),
        };
        tabled(table, u)
    }

    /// [`Profile::at`] of the profiles other than the plain tables (which it leaves to it), `u`
    /// in 0..=1.
    #[inline(never)]
    fn shaped(self, u: f32) -> f32 {
        match self {
            Profile::Smooth => u * u * (3.0 - 2.0 * u),
            Profile::Halt => (u / HALT_SPAN).min(1.0).powf(HALT_POWER),
            Profile::Bounce => {
                if u < HALT_SPAN {
                    return (u / HALT_SPAN).powf(HALT_POWER);
                }
                let back = (std::f32::consts::PI * (u - HALT_SPAN) / (1.0 - HALT_SPAN)).sin();
                1.0 - BOUNCE * back.max(0.0)
            }
            Profile::Capped { table, slope } => {
                // The highest curve under the table that rises no faster than `slope` (the
                // table's lowest point less `slope` × time so far, plus `slope` × time), and
                // at least as high as a run at `slope` must be to end at 1.
                let behind = table
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (i as f32 / 10.0, v))
                    .take_while(|(x, _)| *x < u)
                    .fold(tabled(table, u) - slope * u, |m, (x, v)| {
                        m.min(v - slope * x)
                    });
                // Arriving where the table does, at its last tenth, when the slope allows
                // (measured on `past`: arriving only at the end leaves its last frame 9 cm short).
                let arrive: f32 = if tabled(table, 0.9) <= 0.9 * slope {
                    0.9
                } else {
                    1.0
                };
                let reach = tabled(table, arrive.max(u)) - slope * (arrive - u).max(0.0);
                (slope * u + behind).max(reach).clamp(0.0, 1.0)
            }
            Profile::Linear
            | Profile::Targetted
            | Profile::Lax
            | Profile::TargettedFingers
            | Profile::LaxFingers => self.at(u),
        }
    }

    /// How the handshape changes in a move of this profile: well ahead of the wrist in a
    /// targetted or lax one (measured on every sign of the corpus, `about` and `see` alike:
    /// 58 % of the change in the first frame of a lax transition, 26 % in a targetted one,
    /// where the wrist has gone 4 %; and on `coolie`'s posture change), as the wrist otherwise.
    /// Inlined: a call from `Stroke::eval_in` saved and restored the caller's registers.
    #[inline]
    pub fn fingers(self) -> Profile {
        // The plain tables by variant: comparing their entries is for capped ones only.
        match self {
            Profile::Targetted => Profile::TargettedFingers,
            Profile::Lax => Profile::LaxFingers,
            Profile::Capped { table, .. } if *table == TARGETTED => Profile::TargettedFingers,
            Profile::Capped { table, .. } if *table == LAX => Profile::LaxFingers,
            _ => self,
        }
    }

    /// The table a tabulated profile follows.
    fn table(self) -> Option<&'static [f32; 11]> {
        match self {
            Profile::Targetted => Some(&TARGETTED),
            Profile::Lax => Some(&LAX),
            Profile::Capped { table, .. } => Some(table),
            _ => None,
        }
    }
}

/// A table of progress at tenths of the time, read at `u` (0..=1) between its entries.
fn tabled(table: &[f32; 11], u: f32) -> f32 {
    let x = u * 10.0;
    // The cast truncates, which is the floor at and above 0 and saturates to 0 below as the
    // floor would (`floor` is a libm call without SSE4.1). To `i32`, not `usize`: a float's
    // conversion to a 64-bit unsigned takes two conversions and a sign test.
    let i = (x as i32).clamp(0, 9) as usize;
    let f = x - i as f32;
    table[i] + (table[i + 1] - table[i]) * f
}

impl Profile {
    /// The largest slope of the profile (progress per unit of normalised time).
    pub fn peak_slope(self) -> f32 {
        match self {
            Profile::Targetted => 2.2,
            Profile::Lax => 1.7,
            Profile::Linear => 1.0,
            Profile::Smooth => 1.5,
            Profile::Halt | Profile::Bounce => HALT_POWER / HALT_SPAN,
            Profile::TargettedFingers => 2.04,
            Profile::LaxFingers => 4.71,
            Profile::Capped { slope, .. } => slope,
        }
    }

    /// This profile, or a gentler one, so that a move of `distance` metres in `duration`
    /// seconds steps at most `max_step` metres between frames at `fps` (the 15 cm at
    /// 25 fps; Animgen itself jumps up to 36 cm).
    pub fn limited(self, distance: f32, duration: f32, fps: f32, max_step: f32) -> Profile {
        let frames = (duration * fps).max(1e-6);
        let step = |p: Profile| p.peak_slope() * distance / frames;
        // A tabulated profile keeps its shape, its steep stretch run at the fastest speed
        // allowed (measured on the 240 ms signs `see`, `problem`, `past`, `know`: Animgen's
        // approach from rest keeps the targetted shape, slow for half its time, however far).
        let base = self.table().filter(|_| step(self) > max_step);
        let slope = (max_step * fps).min(CAPPED_SPEED) * duration / distance.max(1e-6);
        if let Some(table) = base.filter(|_| slope >= 1.0) {
            return Profile::Capped { table, slope };
        }
        for p in [self, Profile::Smooth, Profile::Linear] {
            if p.peak_slope() <= self.peak_slope() && step(p) <= max_step {
                return p;
            }
        }
        Profile::Linear
    }
}

/// The speed of a capped profile's steep stretch, m/s ([`Profile::Capped`]): it is kept up
/// for several frames, so it stays under the speed at which keying slows the clip.
const CAPPED_SPEED: f32 = 0.97 * crate::keying::MAX_WRIST_SPEED;

/// Largest wrist step between frames that synthesis aims for, metres at [`STEP_FPS`].
pub const MAX_STEP: f32 = 0.145;
/// The frame rate the step limit refers to.
pub const STEP_FPS: f32 = 25.0;

/// The shortest time for a move of `distance` metres with `profile` within the step limit.
pub fn min_duration(distance: f32, profile: Profile) -> f32 {
    profile.peak_slope() * distance / (STEP_FPS * MAX_STEP)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_run_from_zero_to_one_monotonically() {
        for p in [
            Profile::Targetted,
            Profile::Lax,
            Profile::Linear,
            Profile::Smooth,
            Profile::Halt,
            Profile::TargettedFingers,
            Profile::LaxFingers,
            Profile::Targetted.limited(0.6, 0.27, 25.0, 0.145),
            Profile::Lax.limited(0.9, 0.324, 25.0, 0.145),
        ] {
            assert_eq!(p.at(0.0), 0.0);
            assert!((p.at(1.0) - 1.0).abs() < 1e-6);
            let mut last = 0.0;
            for i in 0..=100 {
                let v = p.at(i as f32 / 100.0);
                assert!(v >= last - 1e-6, "{p:?} not monotonic at {i}");
                last = v;
            }
        }
        // The targetted move is late, the lax one early.
        assert!(Profile::Targetted.at(0.3) < 0.3);
        assert!(Profile::Lax.at(0.3) > 0.3);
    }

    #[test]
    fn a_halt_stops_at_full_speed_and_a_bounce_comes_back() {
        for p in [Profile::Halt, Profile::Bounce] {
            assert_eq!(p.at(0.0), 0.0);
            assert!((p.at(HALT_SPAN) - 1.0).abs() < 1e-6);
            assert!((p.at(1.0) - 1.0).abs() < 1e-6);
            // Fastest just before the stop, and no faster than its peak slope says.
            let step = p.at(HALT_SPAN) - p.at(HALT_SPAN - 0.01);
            assert!(
                step > 0.02 && step <= 0.01 * p.peak_slope() + 1e-6,
                "{p:?}: {step}"
            );
        }
        assert!((Profile::Halt.at(0.8) - 1.0).abs() < 1e-6);
        assert!((Profile::Bounce.at(0.8) - (1.0 - BOUNCE)).abs() < 1e-6);
    }

    #[test]
    fn manner_factors_multiply_and_speed_divides() {
        let t = Timing::default();
        let mut a = MotionAttrs::default();
        assert_eq!(t.manner(&a), 1.0);
        a.fast = true;
        assert!((t.manner(&a) - 0.45).abs() < 1e-6);
        a.timing.speed = Some(2.0);
        assert!((t.manner(&a) - 0.225).abs() < 1e-6);
        let c = t.circle_time(None);
        assert!((c - 1.5 * 1.3 * 0.27).abs() < 1e-6);
    }
}
