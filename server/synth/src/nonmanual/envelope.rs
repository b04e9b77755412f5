//! The timing grammar of nonmanuals.xml (avatar-files.md §3.3) laid out on a timeline: each
//! `<morph>` becomes an [`Envelope`] (attack, sustain, release), sequences start each item
//! when the previous one starts its release, parallel groups start together.

use signcast_avatar::config::MorphTimes;
use signcast_avatar::nonmanuals::{Anchor, MorphItem, MorphSpec};

/// Progress of a morph ramp at each tenth of its time, as measured on Animgen (§3.3: the
/// `targetted` controller; `t` and `l` give the same curve).
const RAMP: [f32; 11] = [
    0.0, 0.02, 0.06, 0.13, 0.21, 0.32, 0.49, 0.70, 0.88, 0.97, 1.0,
];

/// Fraction of the way through an attack at normalised time `u` (0..=1).
pub fn ramp(u: f32) -> f32 {
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = u * 10.0;
    // `x` is in 0..=10: truncation is its floor (without a call to `floorf`).
    let i = (x as i32).clamp(0, 9);
    let f = x - i as f32;
    let i = i as usize;
    match (RAMP.get(i), RAMP.get(i + 1)) {
        (Some(a), Some(b)) => a + (b - a) * f,
        _ => 1.0,
    }
}

/// Longest phase accepted from a timing string, seconds.
pub const MAX_PHASE: f32 = 60.0;

/// One morph instance on the timeline (seconds).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Morph or pseudomorph name as nonmanuals.xml writes it.
    pub name: String,
    /// Peak amount.
    pub amount: f32,
    /// Amount when the attack begins (0 before it).
    pub start_amount: f32,
    /// Amount when the release ends (0 after it).
    pub end_amount: f32,
    /// Start of the attack.
    pub start: f32,
    pub attack: f32,
    pub sustain: f32,
    pub release: f32,
    /// Effective anchors (`e … e` already read as `x … e`).
    pub anchors: (Anchor, Anchor),
    /// Part of the last item of its tier (the only place anchors act, §3.3).
    pub tail: bool,
}

impl Envelope {
    /// When the release starts.
    pub fn release_start(&self) -> f32 {
        self.start + self.attack + self.sustain
    }

    /// When the release ends.
    pub fn end(&self) -> f32 {
        self.release_start() + self.release
    }

    /// Whether [`Envelope::at`] can be other than 0 at `t` (the same test it makes).
    pub fn active(&self, t: f32) -> bool {
        !(t < self.start || t > self.end())
    }

    /// Of sorted times at which the envelope is [`active`](Envelope::active), the range
    /// where [`Envelope::at`] gives the held `amount` (the same tests it makes): after the
    /// attack's times, before the release's.
    pub fn held_range(&self, times: &[f32]) -> std::ops::Range<usize> {
        let a1 = self.start + self.attack;
        let r0 = self.release_start();
        let from = if self.attack > 0.0 {
            times.partition_point(|&t| t < a1)
        } else {
            0
        };
        let to = from + times[from..].partition_point(|&t| t <= r0);
        from..to
    }

    /// The amount at time `t`: `start_amount` → `amount` over the attack, held, then down to
    /// `end_amount`; 0 outside (Animgen jumps to `start_amount` and drops from `end_amount`).
    pub fn at(&self, t: f32) -> f32 {
        let a0 = self.start;
        let a1 = a0 + self.attack;
        let r0 = self.release_start();
        let r1 = r0 + self.release;
        if t < a0 || t > r1 {
            return 0.0;
        }
        if t < a1 && self.attack > 0.0 {
            return self.attack_at(t);
        }
        if t <= r0 {
            return self.amount;
        }
        self.release_at(t)
    }

    /// [`Envelope::at`] at a time of the attack (from `start`, before its end, `attack` > 0):
    /// for a caller that knows where `t` is (the branch `at` takes there).
    pub fn attack_at(&self, t: f32) -> f32 {
        let k = ramp((t - self.start) / self.attack);
        self.start_amount + (self.amount - self.start_amount) * k
    }

    /// [`Envelope::at`] at a time of the release (after [`Envelope::release_start`], to the
    /// end, and not before the attack's end): the branch `at` takes there.
    pub fn release_at(&self, t: f32) -> f32 {
        if self.release > 0.0 {
            let k = ramp((t - self.release_start()) / self.release);
            self.amount + (self.end_amount - self.amount) * k
        } else {
            self.amount
        }
    }
}

/// What an item placed at some start time occupies, relative to that start.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Extent {
    /// Length of the item's (first) attack: the part that leads up to the sign's posture.
    pub attack: f32,
    /// When the next item of a sequence starts (the last release starts).
    pub next: f32,
    /// When everything has ended.
    pub end: f32,
}

/// What lays out on the timeline as a [`MorphItem`] of its shape does: the items themselves,
/// and the definitions that a sign's tiers borrow from the avatar's (`tier::Definition`).
pub trait Layout {
    /// Lays the item out at `start`, appending envelopes to `out` (as [`layout_item`]).
    fn layout(
        &self,
        start: f32,
        tokens: &MorphTimes,
        tail: bool,
        out: &mut Vec<Envelope>,
    ) -> Extent;
    /// The [`Extent::attack`] that [`Layout::layout`] gives, without laying out.
    fn attack(&self, tokens: &MorphTimes) -> f32;
}

impl Layout for MorphItem {
    fn layout(
        &self,
        start: f32,
        tokens: &MorphTimes,
        tail: bool,
        out: &mut Vec<Envelope>,
    ) -> Extent {
        layout_item(self, start, tokens, tail, out)
    }

    fn attack(&self, tokens: &MorphTimes) -> f32 {
        item_attack(self, tokens)
    }
}

/// Items in sequence, as a `MorphItem::Sequence` of them.
impl Layout for &[MorphItem] {
    fn layout(
        &self,
        start: f32,
        tokens: &MorphTimes,
        tail: bool,
        out: &mut Vec<Envelope>,
    ) -> Extent {
        layout_sequence(self, start, tokens, tail, out)
    }

    fn attack(&self, tokens: &MorphTimes) -> f32 {
        first_attack(self, tokens)
    }
}

/// Lays out `items` as a sequence starting at `start`, appending envelopes to `out`; `tail`
/// marks the envelopes of the last item (recursively) as the tier's tail.
pub fn layout_sequence<I: Layout>(
    items: &[I],
    start: f32,
    tokens: &MorphTimes,
    tail: bool,
    out: &mut Vec<Envelope>,
) -> Extent {
    let mut ext = Extent::default();
    let mut t = start;
    let n = items.len();
    for (i, item) in items.iter().enumerate() {
        let e = item.layout(t, tokens, tail && i + 1 == n, out);
        if i == 0 {
            ext.attack = e.attack;
        }
        ext.end = ext.end.max(t - start + e.end);
        t += e.next;
        ext.next = t - start;
    }
    ext
}

/// The [`Extent::attack`] that [`layout_sequence`] gives `items`, without laying them out.
pub fn first_attack<I: Layout>(items: &[I], tokens: &MorphTimes) -> f32 {
    items.first().map_or(0.0, |item| item.attack(tokens))
}

/// The [`Extent::attack`] that [`layout_parallel`] gives `items`.
pub fn parallel_attack<I: Layout>(items: &[I], tokens: &MorphTimes) -> f32 {
    items
        .iter()
        .fold(0.0, |a, it| f32::max(a, it.attack(tokens)))
}

/// The [`Extent::attack`] that [`layout_item`] gives `item`.
fn item_attack(item: &MorphItem, tokens: &MorphTimes) -> f32 {
    match item {
        MorphItem::Morph(m) => phase_seconds(m.timing.attack, tokens),
        MorphItem::Sequence(items) => first_attack(items, tokens),
        MorphItem::Parallel(items) => parallel_attack(items, tokens),
    }
}

/// Lays out one item at `start`.
pub fn layout_item(
    item: &MorphItem,
    start: f32,
    tokens: &MorphTimes,
    tail: bool,
    out: &mut Vec<Envelope>,
) -> Extent {
    match item {
        MorphItem::Morph(m) => {
            let e = envelope(m, start, tokens, tail);
            let ext = Extent {
                attack: e.attack,
                next: e.attack + e.sustain,
                end: e.attack + e.sustain + e.release,
            };
            out.push(e);
            ext
        }
        MorphItem::Sequence(items) => layout_sequence(items, start, tokens, tail, out),
        MorphItem::Parallel(items) => layout_parallel(items, start, tokens, tail, out),
    }
}

/// Lays out `items` as a group starting together at `start`: the group's attack is its
/// longest, and the next item starts when the last member starts its release (§3.3).
pub fn layout_parallel<I: Layout>(
    items: &[I],
    start: f32,
    tokens: &MorphTimes,
    tail: bool,
    out: &mut Vec<Envelope>,
) -> Extent {
    let mut ext = Extent::default();
    for it in items {
        let e = it.layout(start, tokens, tail, out);
        ext.attack = ext.attack.max(e.attack);
        ext.next = ext.next.max(e.next);
        ext.end = ext.end.max(e.end);
    }
    ext
}

/// The envelope of one `<morph>` starting at `start`.
pub fn envelope(m: &MorphSpec, start: f32, tokens: &MorphTimes, tail: bool) -> Envelope {
    let secs = |p| phase_seconds(p, tokens);
    Envelope {
        name: m.name.clone(),
        amount: m.amount,
        start_amount: m.start_amount,
        end_amount: m.end_amount,
        start,
        attack: secs(m.timing.attack),
        sustain: secs(m.timing.sustain),
        release: secs(m.timing.release),
        anchors: m.timing.effective_anchors(),
        tail,
    }
}

/// A phase's length in seconds. A literal time in an avatar file is not trusted beyond a
/// minute: the clip is keyed over its whole length.
fn phase_seconds(p: signcast_avatar::nonmanuals::PhaseTime, tokens: &MorphTimes) -> f32 {
    let s = p.seconds(tokens);
    if s.is_finite() {
        s.clamp(0.0, MAX_PHASE)
    } else {
        0.0
    }
}

/// Applies the anchors of tail envelopes once the sign's end is known (§3.3): `x … x` holds
/// its sustain to the end of the sign and releases at the start of the next one; `e … x` is
/// delayed so that its release ends at the end of the sign; `x … e` plays as laid out.
pub fn anchor_tails(envs: &mut [Envelope], sign_start: f32, sign_end: f32) {
    for e in envs.iter_mut().filter(|e| e.tail) {
        match e.anchors {
            (Anchor::Anchored, Anchor::Anchored) => {
                let held = sign_end - e.start - e.attack;
                e.sustain = e.sustain.max(held);
            }
            (Anchor::Elastic, Anchor::Anchored) => {
                let want = sign_end - (e.attack + e.sustain + e.release);
                e.start = want.max(sign_start);
            }
            _ => {}
        }
    }
}

/// A state held into the next sign (`x … x`) that the next sign asks for again is not
/// released and attacked anew: Animgen keeps it (corpus-nm `nm_welkom_02`: FU in consecutive
/// signs stays at 0.8, NB keeps the head down). Only for the same morph at the same amount.
/// The held envelope lasts until the next one
/// starts, and that one starts from the held amount.
pub fn continue_held(prev: &mut [Envelope], next: &mut [Envelope]) {
    for h in prev
        .iter_mut()
        .filter(|e| e.tail && e.anchors == (Anchor::Anchored, Anchor::Anchored))
    {
        let release_end = h.end();
        let follower = next
            .iter_mut()
            .filter(|n| {
                // Only the same state: an opposite amount (body RR then RL) releases and
                // attacks additively in Animgen's frames (`nm_multi_5`).
                n.name == h.name
                    && (n.amount - h.amount).abs() < 1e-4
                    && n.start >= h.release_start() - 1e-4
                    && n.start <= release_end
            })
            .min_by(|a, b| a.start.total_cmp(&b.start));
        if let Some(n) = follower {
            // The release is cancelled: the held amount stays until the next one takes over.
            n.start_amount = h.amount;
            h.sustain = (n.start - 1e-4 - h.start - h.attack).max(0.0);
            h.release = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use signcast_avatar::nonmanuals::Timing;

    const TOKENS: MorphTimes = MorphTimes {
        fast: 0.1,
        medium: 0.2,
        slow: 0.4,
    };

    fn morph(name: &str, amount: f32, timing: &str) -> MorphItem {
        MorphItem::Morph(MorphSpec {
            name: name.into(),
            amount,
            start_amount: 0.0,
            end_amount: 0.0,
            timing: Timing::parse(timing).unwrap(),
        })
    }

    #[test]
    fn ramp_matches_the_measured_points_and_is_monotonic() {
        assert!((ramp(0.5) - 0.32).abs() < 1e-6);
        assert!((ramp(0.25) - 0.095).abs() < 1e-6);
        assert_eq!(ramp(-1.0), 0.0);
        assert_eq!(ramp(2.0), 1.0);
        let mut last = 0.0;
        for i in 0..=50 {
            let v = ramp(i as f32 / 50.0);
            assert!(v >= last);
            last = v;
        }
    }

    #[test]
    fn ramp_is_bit_for_bit_the_floor_form() {
        fn floor_form(u: f32) -> f32 {
            let u = if u.is_finite() {
                u.clamp(0.0, 1.0)
            } else {
                0.0
            };
            let x = u * 10.0;
            let i = (x.floor() as usize).min(9);
            let f = x - i as f32;
            RAMP[i] + (RAMP[i + 1] - RAMP[i]) * f
        }
        let special = [-0.0, 0.0, 1.0, 0.1, 0.3, 0.7, 0.9, 0.99999994, f32::NAN];
        let steps = (-200..=1200).map(|k| k as f32 / 1000.0);
        for u in special.into_iter().chain(steps) {
            assert_eq!(ramp(u).to_bits(), floor_form(u).to_bits(), "u={u}");
        }
    }

    #[test]
    fn phases_follow_the_tokens() {
        let mut out = Vec::new();
        let ext = layout_item(
            &morph("aaa", 0.5, "m t s f l"),
            1.0,
            &TOKENS,
            false,
            &mut out,
        );
        assert_eq!(ext.attack, 0.2);
        assert!((ext.next - 0.6).abs() < 1e-6);
        assert!((ext.end - 0.7).abs() < 1e-6);
        let e = &out[0];
        assert_eq!(e.at(0.99), 0.0);
        assert!(
            (e.at(1.1) - 0.5 * 0.32).abs() < 1e-6,
            "half-way up the attack"
        );
        assert_eq!(e.at(1.2), 0.5);
        assert_eq!(e.at(1.5), 0.5, "sustained");
        assert!(
            (e.at(1.65) - 0.5 * (1.0 - 0.32)).abs() < 1e-5,
            "release mirrors"
        );
        assert_eq!(e.at(1.71), 0.0);
        // Literal seconds are not scaled by the tokens.
        let mut out = Vec::new();
        let ext = layout_item(
            &morph("x", 1.0, "0.3 t 0.1 0.2 t"),
            0.0,
            &TOKENS,
            false,
            &mut out,
        );
        assert!((ext.end - 0.6).abs() < 1e-6);
    }

    #[test]
    fn sequence_starts_each_item_at_the_previous_release() {
        let items = vec![morph("a", 1.0, "m t m m t"), morph("b", 1.0, "f t - f t")];
        let mut out = Vec::new();
        let ext = layout_sequence(&items, 0.0, &TOKENS, true, &mut out);
        assert_eq!(out[1].start, out[0].release_start());
        assert!((out[1].start - 0.4).abs() < 1e-6);
        assert_eq!(ext.attack, 0.2);
        assert!((ext.end - 0.6).abs() < 1e-6, "{ext:?}");
        assert!(
            !out[0].tail && out[1].tail,
            "only the last item is the tail"
        );
    }

    #[test]
    fn parallel_members_start_together_and_next_waits_for_the_last_release() {
        let par = MorphItem::Parallel(vec![
            morph("a", 1.0, "m t - m t"),
            morph("b", 1.0, "s t m f t"),
        ]);
        let items = vec![par, morph("c", 1.0, "f t - f t")];
        let mut out = Vec::new();
        let ext = layout_sequence(&items, 0.0, &TOKENS, false, &mut out);
        assert_eq!(out[0].start, 0.0);
        assert_eq!(out[1].start, 0.0);
        assert_eq!(ext.attack, 0.4, "the longest attack");
        assert!((out[2].start - 0.6).abs() < 1e-6, "b releases at 0.6");
    }

    #[test]
    fn same_morph_in_sequence_cross_fades() {
        // Two amounts of one morph: their sum blends 1.0 into 0.5 (§3.3).
        let items = vec![morph("a", 1.0, "m t m m t"), morph("a", 0.5, "m t m m t")];
        let mut out = Vec::new();
        layout_sequence(&items, 0.0, &TOKENS, false, &mut out);
        let sum = |t: f32| out.iter().map(|e| e.at(t)).sum::<f32>();
        assert!((sum(0.3) - 1.0).abs() < 1e-6);
        for i in 0..=20 {
            let t = 0.4 + 0.01 * i as f32;
            assert!(
                sum(t) <= 1.0 + 1e-5 && sum(t) >= 0.5 - 1e-5,
                "t={t}: {}",
                sum(t)
            );
        }
        assert!((sum(0.7) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn anchors_hold_delay_or_play() {
        let mut out = Vec::new();
        layout_item(
            &morph("held", 1.0, "x m t m s l x"),
            0.1,
            &TOKENS,
            true,
            &mut out,
        );
        layout_item(
            &morph("late", 1.0, "e m t - m l x"),
            0.1,
            &TOKENS,
            true,
            &mut out,
        );
        layout_item(
            &morph("free", 1.0, "x m t - m t e"),
            0.1,
            &TOKENS,
            true,
            &mut out,
        );
        layout_item(
            &morph("inner", 1.0, "x m t m s l x"),
            0.1,
            &TOKENS,
            false,
            &mut out,
        );
        anchor_tails(&mut out, 0.0, 2.0);
        let [held, late, free, inner] = [&out[0], &out[1], &out[2], &out[3]];
        assert_eq!(held.at(1.99), 1.0, "x…x sustains to the sign's end");
        assert!(
            (held.release_start() - 2.0).abs() < 1e-6,
            "and releases in the next sign"
        );
        assert!((late.end() - 2.0).abs() < 1e-6, "e…x ends with the sign");
        assert_eq!(late.at(1.0), 0.0);
        assert_eq!(free.start, 0.1, "x…e plays at once");
        assert_eq!(inner.at(1.99), 0.0, "anchors act only on the tail");
    }

    #[test]
    fn a_held_state_asked_for_again_is_kept() {
        let mut a = Vec::new();
        layout_item(
            &morph("lbrd", 0.8, "x m t m s l x"),
            0.1,
            &TOKENS,
            true,
            &mut a,
        );
        anchor_tails(&mut a, 0.0, 1.0);
        let mut b = Vec::new();
        layout_item(
            &morph("lbrd", 0.8, "x m t m s l x"),
            1.2,
            &TOKENS,
            true,
            &mut b,
        );
        layout_item(
            &morph("other", 1.0, "x m t m s l x"),
            1.2,
            &TOKENS,
            true,
            &mut b,
        );
        anchor_tails(&mut b, 1.0, 3.0);
        continue_held(&mut a, &mut b);
        let sum = |t: f32| a.iter().chain(&b[..1]).map(|e| e.at(t)).sum::<f32>();
        for i in 0..=40 {
            let t = 0.4 + 0.05 * i as f32;
            assert!((sum(t) - 0.8).abs() < 1e-5, "t={t}: {}", sum(t));
        }
        assert_eq!(b[1].start_amount, 0.0, "other morphs are untouched");
    }

    #[test]
    fn start_and_end_amounts_jump() {
        let mut out = Vec::new();
        let MorphItem::Morph(mut m) = morph("a", 1.0, "m t - m t") else {
            unreachable!()
        };
        m.start_amount = 0.5;
        m.end_amount = 0.25;
        layout_item(&MorphItem::Morph(m), 1.0, &TOKENS, false, &mut out);
        let e = &out[0];
        assert_eq!(e.at(0.99), 0.0);
        assert_eq!(e.at(1.0), 0.5);
        assert!((e.at(1.4) - 0.25).abs() < 1e-6);
        assert_eq!(e.at(1.41), 0.0);
    }
}
