//! Bones: lengthening signs whose nonmanuals outlast their manual part (the hands hold), and
//! the pseudomorphs composed onto the spine, neck, head, eye and clavicle tracks.

use glam::{Quat, Vec3};
use signcast_avatar::nonmanuals::PSEUDOMORPH_RIGS;
use signcast_clip::{Clip, Curve, Playhead};

use super::Sums;
use super::envelope::Envelope;

/// A hold inserted at the end of one sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The sign's end on the old timeline.
    pub old_end: f32,
    /// How much later the sign starts on the new timeline (the holds before it).
    pub shift: f32,
    /// Length of the hold.
    pub extra: f32,
}

/// Re-keys every bone track for the new timeline: keys move by the holds before them, and
/// each hold keeps the pose the sign ended in.
pub fn retime(clip: &mut Clip, holds: &[Hold]) {
    // Holds come in sign order, so the ones before a time are a prefix of them: their
    // extras' running sums (added in the same order as a filtered sum) give the shift.
    let ordered = holds.windows(2).all(|w| w[0].old_end <= w[1].old_end);
    let mut prefix: Vec<f32> = Vec::with_capacity(holds.len() + 1);
    prefix.push(std::iter::empty::<f32>().sum());
    for h in holds {
        let last = prefix.last().copied().unwrap_or(0.0);
        prefix.push(last + h.extra);
    }
    // Holds out of order: each key's shift summed over the holds before it.
    let map = |t: f32| -> f32 {
        t + holds
            .iter()
            .filter(|h| before(h, t))
            .map(|h| h.extra)
            .sum::<f32>()
    };
    // Key times increase and the running sums do not decrease: the moved keys are in order
    // (rounded additions keep order; a −0.0 cannot follow a +0.0).
    let rising = ordered && prefix.windows(2).all(|w| w[0] <= w[1]);
    let held: Vec<&Hold> = holds.iter().filter(|h| h.extra > 0.0).collect();
    // Only the holds after which the running sum changes end a stretch of keys moved alike
    // (an empty hold adds 0, which changes the bits of a −0.0 sum only), each with the sum of
    // the keys up to it.
    let steps: Vec<(&Hold, f32)> = holds
        .iter()
        .zip(prefix.windows(2))
        .filter(|(_, p)| p[0].to_bits() != p[1].to_bits())
        .map(|(h, p)| (h, p[0]))
        .collect();
    // Which of the held ones each step's hold is (all but an empty first one).
    let step_held: Vec<Option<usize>> = steps
        .iter()
        .map(|&(h, _)| held.iter().position(|&x| std::ptr::eq(x, h)))
        .collect();
    // Each hold's two keys, at the same times on every bone: whether they come in order is
    // known once.
    let hold_times: Vec<[f32; 2]> = held
        .iter()
        .map(|h| [h.old_end + h.shift, h.old_end + h.shift + h.extra])
        .collect();
    let hold_times_sorted = hold_times
        .as_flattened()
        .windows(2)
        .all(|w| w[0].total_cmp(&w[1]).is_le());
    // The count of a bone's keys up to each held hold's end (on the old timeline), and each
    // hold key with that of its hold.
    let mut ends: Vec<usize> = Vec::with_capacity(held.len());
    let mut hold_keys: Vec<(f32, Quat, usize)> = Vec::with_capacity(2 * held.len());
    let mut mapped: Vec<f32> = Vec::new();
    for b in &mut clip.bones {
        if b.rotation.is_constant() {
            continue;
        }
        let c = &b.rotation;
        let (times, values) = (c.times(), c.values());
        hold_keys.clear();
        ends.clear();
        // Holds come in time order: the cursor widens its way forward to each hold's key
        // (a few holds in many keys: walking there key by key cost more), then samples there
        // (and searches afresh where a hold goes back).
        let mut cursor = 0;
        for (h, &[y0, y1]) in held.iter().zip(&hold_times) {
            // A hold after the bone's last key (at the last sign's end, often): all of them.
            cursor = if times.last().is_some_and(|&k| k <= h.old_end) {
                times.len()
            } else {
                cursor + partition_near_front(&times[cursor..], |&k| k <= h.old_end)
            };
            let q = c.sample_from(h.old_end, &mut cursor);
            ends.push(cursor);
            hold_keys.push((y0, q, cursor));
            hold_keys.push((y1, q, cursor));
        }
        // Stable, as the sort of all keys is: equal times keep the order they come in
        // (they come in order but where holds meet).
        if !hold_times_sorted {
            hold_keys.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let last = times.last().copied().unwrap_or(0.0);
        // No hold comes before any key (a sign lengthened at its end, the common case), and
        // adding the empty sum changes no bits: the keys stay where they are.
        let unmoved = ordered
            && steps
                .first()
                .is_some_and(|&(h, p)| p == 0.0 && p.is_sign_negative() && !before(h, last));
        // All hold keys (finite) at or after the last key, and the keys apart: the merge below
        // would copy the keys as they are and append the hold keys but those near the last
        // one kept. Appended to the curve itself instead.
        if unmoved
            && hold_keys
                .iter()
                .all(|&(y, _, _)| y.is_finite() && last.total_cmp(&y).is_le())
            && apart(times) == times.len()
        {
            for &(y, q, _) in &hold_keys {
                if !b.rotation.times().last().is_some_and(|&l| near(y, l)) {
                    // Cannot fail: `y` is finite and, not near the last key, later than it.
                    let _ = b.rotation.push(y, q);
                }
            }
            continue;
        }
        let moved: &[f32] = if unmoved {
            times
        } else {
            mapped.clear();
            if ordered {
                // The keys a hold comes before are those after a point in time: the keys
                // between consecutive such points move by the same running sum.
                let mut start = 0;
                for (&(h, p), held_at) in steps.iter().zip(&step_held) {
                    let after = |t: &f32| !before(h, *t);
                    // Usually where the keys up to the hold's end end: checked there first.
                    let end = match held_at.map(|k| ends[k]) {
                        Some(e) if splits_at(times, e, after) => e.max(start),
                        _ => start + partition_near_front(&times[start..], after),
                    };
                    mapped.extend(times[start..end].iter().map(|&t| t + p));
                    start = end;
                }
                let p = prefix.last().copied().unwrap_or(0.0);
                mapped.extend(times[start..].iter().map(|&t| t + p));
            } else {
                mapped.extend(times.iter().map(|&t| map(t)));
            }
            &mapped
        };
        let (mut t, mut v): (Vec<f32>, Vec<Quat>);
        if rising || moved.windows(2).all(|w| w[0].total_cmp(&w[1]).is_le()) {
            // The moved keys are still in order: merging the hold keys in (after moved keys
            // at equal times) gives what the stable sort of both would.
            let n = moved.len() + hold_keys.len();
            (t, v) = (Vec::with_capacity(n), Vec::with_capacity(n));
            let mut from = 0;
            for &(y, q, up_to_end) in &hold_keys {
                // The moved keys up to a hold's keys are usually those up to its end before
                // the move: checked there (two comparisons) before searching.
                let at = if splits_at(moved, up_to_end, |x| x.total_cmp(&y).is_le()) {
                    up_to_end.max(from)
                } else {
                    from + partition_near_front(&moved[from..], |x| x.total_cmp(&y).is_le())
                };
                // No keys between a hold's two (usually): no call.
                if at > from {
                    extend_apart(&mut t, &mut v, &moved[from..at], &values[from..at]);
                }
                if !t.last().is_some_and(|&l| near(y, l)) {
                    t.push(y);
                    v.push(q);
                }
                from = at;
            }
            extend_apart(&mut t, &mut v, &moved[from..], &values[from..]);
        } else {
            let mut keys: Vec<(f32, Quat)> = moved
                .iter()
                .copied()
                .zip(values.iter().copied())
                .chain(hold_keys.iter().map(|&(y, q, _)| (y, q)))
                .collect();
            keys.sort_by(|a, b| a.0.total_cmp(&b.0));
            keys.dedup_by(|a, b| near(a.0, b.0));
            (t, v) = keys.into_iter().unzip();
        }
        if let Ok(curve) = Curve::new(t, v) {
            b.rotation = curve;
        }
    }
}

/// Appends the keys `(ts, vs)` to `(t, v)` but those within the tolerance of the last key
/// kept, as `dedup_by(|a, b| near(a.0, b.0))` on all the pairs would: runs of kept keys go in
/// one copy (deduplicating after the merge moved every key after a hold's again).
fn extend_apart(t: &mut Vec<f32>, v: &mut Vec<Quat>, ts: &[f32], vs: &[Quat]) {
    let n = ts.len().min(vs.len());
    let mut k = 0;
    while k < n {
        if t.last().is_some_and(|&l| near(ts[k], l)) {
            k += 1;
            continue;
        }
        // Kept, and so is each next key not near the one before it.
        let run = apart(&ts[k..n]);
        t.extend_from_slice(&ts[k..k + run]);
        v.extend_from_slice(&vs[k..k + run]);
        k += run;
    }
}

/// How many keys from the start of `t` come each after one they are not [`near`]: the
/// index of the first key near the one before it, or the length. Eight keys are tested at a
/// time without branching (near keys are rare: where holds meet), then key by key.
fn apart(t: &[f32]) -> usize {
    if t.len() < 2 {
        return t.len();
    }
    let mut k = 1;
    while let Some(Ok(w)) = t.get(k - 1..k + 8).map(<&[f32; 9]>::try_from) {
        if (0..8).fold(false, |any, m| any | near(w[m + 1], w[m])) {
            break;
        }
        k += 8;
    }
    k + t[k - 1..]
        .windows(2)
        .take_while(|p| !near(p[1], p[0]))
        .count()
}

/// `xs.partition_point(pred)` for a point usually near the front (the next hold's keys are a
/// few keys on): the search widens from the front, then halves the last span only.
fn partition_near_front<T>(xs: &[T], pred: impl Fn(&T) -> bool) -> usize {
    let mut hi = 1;
    while xs.get(hi - 1).is_some_and(&pred) {
        hi *= 2;
    }
    let lo = hi / 2;
    lo + xs[lo..hi.min(xs.len())].partition_point(pred)
}

/// Whether `i` is `xs.partition_point(pred)` (`xs` partitioned by `pred`): the one index
/// with `pred` true of the item before it and not of the item at it (if any).
fn splits_at<T>(xs: &[T], i: usize, pred: impl Fn(&T) -> bool) -> bool {
    i.checked_sub(1)
        .is_none_or(|k| xs.get(k).is_some_and(&pred))
        && !xs.get(i).is_some_and(&pred)
}

/// Whether hold `h` comes before key time `t` (on the old timeline).
#[inline]
fn before(h: &Hold, t: f32) -> bool {
    h.old_end < t - 1e-6
}

/// Whether two key times count as one (the dedup test of [`retime`]).
#[inline]
fn near(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-5
}

/// The clavicle's child that counter-rotates so that the arm keeps its direction when a
/// shoulder code moves the clavicle (Animgen keeps the hand in place; this keeps the arm's
/// orientation, so the hand moves only by the shoulder's small displacement).
fn compensating_child(joint: &str) -> Option<&'static str> {
    match joint {
        "LCLR" => Some("LUPA"),
        "RCLR" => Some("RUPA"),
        _ => None,
    }
}

/// Axes that the avatar crate gives only as "≈": the shoulder-forward code, measured on
/// Animgen's `HL` frames (corpus-nm `nm_sh_HL`: LCLR turns 17.19° about (0.174, 0, 0.985) for
/// 0.3). The right clavicle's local frame mirrors the left one (X and Z flip, as the other
/// clavicle codes show), hence RSF.
fn measured_axis(code: &str) -> Option<Vec3> {
    match code {
        "LSF" => Some(Vec3::new(0.174, 0.0, 0.985).normalize()),
        "RSF" => Some(Vec3::new(-0.174, 0.0, -0.985).normalize()),
        _ => None,
    }
}

/// Turns the pseudomorph envelopes into rotations of their joints (amount = radians, shared
/// among the joints as measured, §3.7), composed after each joint's own rotation.
pub fn apply_pseudomorphs(clip: &mut Clip, envs: &[&Envelope], times: &[f32]) {
    if envs.is_empty() {
        return;
    }
    // Per code (in rig order) its envelopes; per joint the (axis, share, code) acting on it.
    let mut codes: Vec<Vec<&Envelope>> = Vec::new();
    // (axis, share, index into `codes`)
    type Parts = Vec<(Vec3, f32, usize)>;
    let mut joints: Vec<(&'static str, Parts)> = Vec::new();
    for rig in &PSEUDOMORPH_RIGS {
        let mine: Vec<&Envelope> = envs
            .iter()
            .copied()
            .filter(|e| e.name == rig.code)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let code = codes.len();
        codes.push(mine);
        let axis = measured_axis(rig.code)
            .unwrap_or_else(|| Vec3::from_array(rig.axis).normalize_or_zero());
        for &(joint, share) in rig.joints {
            let part = (axis, share, code);
            match joints.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, parts)) => parts.push(part),
                None => joints.push((joint, vec![part])),
            }
        }
    }
    let times_sorted = times.windows(2).all(|w| w[0].total_cmp(&w[1]).is_le());
    let times_apart = times.windows(2).all(|w| !near(w[1], w[0]));
    let merged = |old: &[f32], t: &mut Vec<f32>| {
        t.clear();
        if times_sorted {
            merge_dedup(times, old, times_apart, t);
        } else {
            t.extend(times.iter().chain(old));
            t.sort_by(f32::total_cmp);
            t.dedup_by(|a, b| near(*a, *b));
        }
    };
    // Bones that do not move of themselves (one key, almost always at 0) get the same key
    // times, and so the same sums of each code: worked out once per such key time.
    let mut still: Option<(u32, Vec<f32>, Vec<Option<Sums>>)> = None;
    let mut own_t: Vec<f32> = Vec::new();
    let mut own_sums: Vec<Option<Sums>> = vec![None; codes.len()];
    let mut vals: Vec<Quat> = Vec::new();
    for (joint, parts) in &joints {
        let compensate = compensating_child(joint);
        for b in clip.bones.iter_mut() {
            let post = &*b.bone == *joint;
            let pre = compensate == Some(&*b.bone);
            if !post && !pre {
                continue;
            }
            let old = &b.rotation;
            let (t, sums) = match old.times() {
                &[key] if old.is_constant() => {
                    if still.as_ref().is_none_or(|s| s.0 != key.to_bits()) {
                        let mut t = Vec::new();
                        merged(old.times(), &mut t);
                        still = Some((key.to_bits(), t, vec![None; codes.len()]));
                    }
                    match &mut still {
                        Some((_, t, sums)) => (&*t, sums),
                        None => continue,
                    }
                }
                own => {
                    merged(own, &mut own_t);
                    own_sums.iter_mut().for_each(|s| *s = None);
                    (&own_t, &mut own_sums)
                }
            };
            for &(_, _, code) in parts {
                if let (Some(slot @ None), Some(es)) = (sums.get_mut(code), codes.get(code)) {
                    *slot = Some(super::envelope_sums(es, t));
                }
            }
            let parts: Vec<(Vec3, f32, &Sums)> = parts
                .iter()
                .filter_map(|&(axis, share, code)| Some((axis, share, sums.get(code)?.as_ref()?)))
                .collect();
            joint_keys(old, post, &parts, t, &mut vals);
            b.rotation = compress_quat(t, &vals);
        }
    }
}

/// The rotations of one bone at key times `t`: its own (`old`) with the parts' rotations
/// (about `axis` by `share` × the sum) composed after it (`post`) or, undone, before it.
/// Each part's rotation is made again only where its amount changes (it holds over attacks'
/// sustains and is 0 outside the envelopes), and the result only where that or the bone's
/// own rotation changes.
fn joint_keys(
    old: &Curve<Quat>,
    post: bool,
    parts: &[(Vec3, f32, &Sums)],
    t: &[f32],
    vals: &mut Vec<Quat>,
) {
    vals.clear();
    vals.reserve(t.len());
    let n = t.len();
    let mut rots: Vec<(u32, Quat)> = vec![(0, Quat::IDENTITY); parts.len()];
    let turn = |was: Quat, d: Quat| {
        if post {
            (was * d).normalize()
        } else {
            (d.inverse() * was).normalize()
        }
    };
    // A bone without keys of its own has one rotation at every time.
    let still = old.is_constant().then(|| old.sample(0.0));
    // Runs of keys over which no amount changes: the parts' rotations are made once per
    // run, and for a still bone the result too.
    let mut next = vec![0_usize; parts.len()];
    // The bone's own keys' playhead and its last value.
    let mut own: Option<(Playhead<'_, Quat>, Quat)> = None;
    let mut i = 0;
    // The running products of the parts' rotations in order: after a change only those
    // from the first changed part on are made again (the same products, the same order).
    let mut prods = vec![Quat::IDENTITY; parts.len()];
    while i < n {
        let mut first = parts.len();
        for (k, ((axis, share, sums), (memo, nx))) in parts
            .iter()
            .zip(rots.iter_mut().zip(next.iter_mut()))
            .enumerate()
        {
            if i == 0 || *nx == i {
                let a = sums.get(i);
                if i == 0 || memo.0 != a.to_bits() {
                    *memo = (a.to_bits(), Quat::from_axis_angle(*axis, a * share));
                    first = first.min(k);
                }
                *nx = next_change(sums, i, n);
            }
        }
        for k in first..parts.len() {
            let before = if k == 0 { Quat::IDENTITY } else { prods[k - 1] };
            prods[k] = before * rots[k].1;
        }
        let d = prods.last().copied().unwrap_or(Quat::IDENTITY);
        let end = next.iter().copied().min().unwrap_or(n).clamp(i + 1, n);
        match still {
            Some(was) => vals.resize(end, turn(was, d)),
            None => {
                // The bone's own rotation at each time, from a playhead walking its keys
                // along the times (sorted: the walk only goes forward); the result is made
                // once while the rotation holds (a held segment, before the first key or after
                // the last), and again for each run, whose `d` is new.
                let mut made: Option<Quat> = None;
                vals.extend(t[i..end].iter().map(|&tj| {
                    let (moved, was) = match &mut own {
                        Some((head, was)) => match head.step(tj) {
                            Some(q) => {
                                *was = q;
                                (true, q)
                            }
                            None => (false, *was),
                        },
                        None => {
                            let (head, q) = old.playhead(tj);
                            own = Some((head, q));
                            (true, q)
                        }
                    };
                    let r = match made {
                        Some(r) if !moved => r,
                        _ => turn(was, d),
                    };
                    made = Some(r);
                    r
                }));
            }
        }
        i = end;
    }
}

/// The first key after `i` (of `n`) where the sum's bits differ from those at `i`; `n` if
/// none does.
fn next_change(sums: &Sums, i: usize, n: usize) -> usize {
    let bits = sums.get(i).to_bits();
    let (lo, hi) = (sums.lo.min(n), sums.hi().min(n));
    // Before the stored keys the sum is `outside`, as at `i` when `i` is there too.
    let mut j = (i + 1).max(lo);
    if j < hi {
        let k = super::first_not(&sums.vals[j - lo..hi - lo], |v| v.to_bits() == bits);
        if j + k < hi {
            return j + k;
        }
        j = hi;
    }
    if j < n && sums.outside.to_bits() != bits {
        j
    } else {
        n
    }
}

/// Two sorted lists merged and deduplicated as sorting their concatenation and
/// `dedup_by(|a, b| near(*a, *b))` would (equal times are equal bits, so which
/// list they come from does not matter), appended to `out` (empty, or ending before both
/// lists). With `a_apart` (no two neighbours in `a` are
/// [`near`]), a run of `a` goes in one copy after its first time: none of the others is near
/// the time kept before it (the one before it, or one at most as late as that one).
fn merge_dedup(a: &[f32], b: &[f32], a_apart: bool, out: &mut Vec<f32>) {
    out.reserve(a.len() + b.len());
    let mut last = out.last().copied().unwrap_or(f32::NAN);
    let (mut i, mut j) = (0, 0);
    while let (Some(&x), Some(&y)) = (a.get(i), b.get(j)) {
        if y.total_cmp(&x).is_lt() {
            push_apart(out, &mut last, y);
            j += 1;
        } else {
            push_apart(out, &mut last, x);
            i += 1;
            if a_apart {
                let run = a[i..]
                    .iter()
                    .take_while(|z| !y.total_cmp(z).is_lt())
                    .count();
                copy_apart(out, &mut last, &a[i..i + run]);
                i += run;
            }
        }
    }
    if let Some((&x, rest)) = a.get(i..).and_then(<[f32]>::split_first) {
        push_apart(out, &mut last, x);
        if a_apart {
            copy_apart(out, &mut last, rest);
        } else {
            rest.iter().for_each(|&x| push_apart(out, &mut last, x));
        }
    }
    for &y in b.get(j..).unwrap_or_default() {
        push_apart(out, &mut last, y);
    }
}

/// Appends `x` unless it is [`near`] the last time kept (`last`, kept at hand rather than read
/// back from `out`; NaN, near no time, while there is none).
#[inline]
fn push_apart(out: &mut Vec<f32>, last: &mut f32, x: f32) {
    if !near(x, *last) {
        out.push(x);
        *last = x;
    }
}

/// Appends times known to be apart from each other and from the last time kept.
#[inline]
fn copy_apart(out: &mut Vec<f32>, last: &mut f32, xs: &[f32]) {
    if let Some(&l) = xs.last() {
        out.extend_from_slice(xs);
        *last = l;
    }
}

/// A rotation curve with keys that their neighbours interpolate closely dropped.
fn compress_quat(times: &[f32], vals: &[Quat]) -> Curve<Quat> {
    crate::keying::compress(times, vals, Quat::IDENTITY)
}

#[cfg(test)]
mod tests {
    use super::*;
    use signcast_avatar::nonmanuals::Anchor;
    use signcast_clip::{BoneTrack, SignSpan};

    use crate::nonmanual::tests::{Lcg, key_times_ref, sums_ref};

    /// The straightforward forms that the functions above must match bit for bit.
    fn retime_ref(clip: &mut Clip, holds: &[Hold]) {
        let map = |t: f32| -> f32 {
            t + holds
                .iter()
                .filter(|h| h.old_end < t - 1e-6)
                .map(|h| h.extra)
                .sum::<f32>()
        };
        for b in &mut clip.bones {
            if b.rotation.is_constant() {
                continue;
            }
            let c = &b.rotation;
            let mut keys: Vec<(f32, Quat)> = c
                .times()
                .iter()
                .zip(c.values())
                .map(|(&t, &q)| (map(t), q))
                .collect();
            for h in holds.iter().filter(|h| h.extra > 0.0) {
                let q = c.sample(h.old_end);
                keys.push((h.old_end + h.shift, q));
                keys.push((h.old_end + h.shift + h.extra, q));
            }
            keys.sort_by(|a, b| a.0.total_cmp(&b.0));
            keys.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-5);
            let (t, v): (Vec<f32>, Vec<Quat>) = keys.into_iter().unzip();
            if let Ok(curve) = Curve::new(t, v) {
                b.rotation = curve;
            }
        }
    }

    fn apply_ref(clip: &mut Clip, envs: &[&Envelope], times: &[f32]) {
        type Parts<'a> = Vec<(Vec3, f32, Vec<&'a Envelope>)>;
        let mut joints: Vec<(&'static str, Parts<'_>)> = Vec::new();
        for rig in &PSEUDOMORPH_RIGS {
            let mine: Vec<&Envelope> = envs
                .iter()
                .copied()
                .filter(|e| e.name == rig.code)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let axis = measured_axis(rig.code)
                .unwrap_or_else(|| Vec3::from_array(rig.axis).normalize_or_zero());
            for &(joint, share) in rig.joints {
                let part = (axis, share, mine.clone());
                match joints.iter_mut().find(|(j, _)| *j == joint) {
                    Some((_, parts)) => parts.push(part),
                    None => joints.push((joint, vec![part])),
                }
            }
        }
        for (joint, parts) in &joints {
            let compensate = compensating_child(joint);
            for b in clip.bones.iter_mut() {
                let post = &*b.bone == *joint;
                let pre = compensate == Some(&*b.bone);
                if !post && !pre {
                    continue;
                }
                let old = &b.rotation;
                let mut t: Vec<f32> = times.iter().chain(old.times()).copied().collect();
                t.sort_by(f32::total_cmp);
                t.dedup_by(|a, b| (*a - *b).abs() < 1e-5);
                let sums: Vec<Vec<f32>> = parts.iter().map(|(_, _, es)| sums_ref(es, &t)).collect();
                let mut cursor = 0;
                let vals: Vec<Quat> = t
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| {
                        let mut d = Quat::IDENTITY;
                        for ((axis, share, _), a) in parts.iter().zip(&sums) {
                            d *= Quat::from_axis_angle(*axis, a[i] * share);
                        }
                        let was = old.sample_from(t, &mut cursor);
                        if post {
                            (was * d).normalize()
                        } else {
                            (d.inverse() * was).normalize()
                        }
                    })
                    .collect();
                b.rotation = compress_quat(&t, &vals);
            }
        }
    }

    /// The searches and scans match the library forms they stand for, on sorted times with
    /// near neighbours here and there.
    #[test]
    fn helpers_match_their_straightforward_forms() {
        let mut r = Lcg(5);
        for case in 0..300 {
            let n = case % 40;
            let mut t = 0.0_f32;
            let times: Vec<f32> = (0..n)
                .map(|_| {
                    t += if r.next() < 0.15 {
                        4e-6
                    } else {
                        0.04 * r.next()
                    };
                    t
                })
                .collect();
            let first_near = times
                .windows(2)
                .position(|w| near(w[1], w[0]))
                .map_or(n, |p| p + 1);
            assert_eq!(apart(&times), first_near, "case {case}");
            let y = t * r.next();
            assert_eq!(
                partition_near_front(&times, |x| x.total_cmp(&y).is_le()),
                times.partition_point(|x| x.total_cmp(&y).is_le()),
                "case {case}"
            );
            let split = times.partition_point(|x| x.total_cmp(&y).is_le());
            for i in 0..=n + 1 {
                let le = |x: &f32| x.total_cmp(&y).is_le();
                assert_eq!(splits_at(&times, i, le), i == split, "case {case}, {i}");
            }
            let other: Vec<f32> = (0..case % 7).map(|k| k as f32 * t / 6.0).collect();
            let mut sorted: Vec<f32> = times.iter().chain(&other).copied().collect();
            sorted.sort_by(f32::total_cmp);
            sorted.dedup_by(|a, b| near(*a, *b));
            // Near neighbours in `times` here and there: copied in runs where there are none.
            for a_apart in [false, first_near == n] {
                let mut merged = Vec::new();
                merge_dedup(&times, &other, a_apart, &mut merged);
                assert_eq!(merged, sorted, "case {case}");
                merged.clear();
                merge_dedup(&other, &times, false, &mut merged);
                assert_eq!(merged, sorted, "case {case}, swapped");
            }
            // And times kept apart, as key times are, with the other list's near them.
            let mut spread = times.clone();
            spread.dedup_by(|a, b| near(*a, *b));
            let close: Vec<f32> = spread.iter().step_by(3).map(|&x| x + 5e-6).collect();
            let mut sorted: Vec<f32> = spread.iter().chain(&close).copied().collect();
            sorted.sort_by(f32::total_cmp);
            sorted.dedup_by(|a, b| near(*a, *b));
            let mut merged = Vec::new();
            merge_dedup(&spread, &close, true, &mut merged);
            assert_eq!(merged, sorted, "case {case}, apart");
        }
    }

    fn quat_bits(c: &Clip) -> Vec<(Vec<u32>, Vec<[u32; 4]>)> {
        c.bones
            .iter()
            .map(|b| {
                (
                    b.rotation.times().iter().map(|t| t.to_bits()).collect(),
                    b.rotation
                        .values()
                        .iter()
                        .map(|q| q.to_array().map(f32::to_bits))
                        .collect(),
                )
            })
            .collect()
    }

    fn random_clip(r: &mut Lcg, duration: f32, still: usize) -> Clip {
        let names = [
            "HEAD", "NEC1", "SPI1", "SPI3", "LCLR", "LUPA", "RCLR", "RUPA", "LEYE", "RWRI",
        ];
        let bones = names
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let rotation = if k == 8 {
                    Curve::new(vec![0.5], vec![Quat::from_rotation_y(r.next())]).unwrap()
                } else if (k + still) % 3 == 2 {
                    Curve::constant(Quat::from_rotation_y(r.next()))
                } else {
                    let n = 2 + (duration * 25.0 * r.next()) as usize;
                    let times: Vec<f32> = (0..n).map(|i| i as f32 * duration / n as f32).collect();
                    let mut q = Quat::from_rotation_x(r.next());
                    let values = (0..n)
                        .map(|i| {
                            // Held stretches as well as moves.
                            if i % 4 != 0 {
                                q = (q * Quat::from_rotation_z(0.3 * r.next())).normalize();
                            }
                            q
                        })
                        .collect();
                    Curve::new(times, values).unwrap()
                };
                BoneTrack {
                    bone: (*name).into(),
                    rest_translation: Vec3::ZERO,
                    rotation,
                }
            })
            .collect();
        Clip {
            bones,
            morphs: Vec::new(),
            signs: Vec::new(),
            duration,
        }
    }

    #[test]
    fn fast_forms_match_the_straightforward_ones_bit_for_bit() {
        let mut r = Lcg(11);
        let codes = [
            "HTLF", "HTRR", "BTLF", "LSR", "LSF", "RSEP", "LEU", "LER", "HNOU",
        ];
        for case in 0..120 {
            let duration = 0.5 + 4.0 * r.next();
            let base = random_clip(&mut r, duration, case);
            // Holds, sometimes out of order.
            let mut shift = 0.0;
            let mut holds: Vec<Hold> = (0..(case % 5))
                .map(|k| {
                    let extra = if k % 2 == 0 { 0.5 * r.next() } else { 0.0 };
                    let h = Hold {
                        old_end: duration * (k as f32 + r.next()) / 5.0,
                        shift,
                        extra,
                    };
                    shift += extra;
                    h
                })
                .collect();
            if case % 3 == 0 {
                // Holds at key times: their keys fall on moved keys.
                let keys = base.bones[0].rotation.times().to_vec();
                for h in &mut holds {
                    let k = keys.partition_point(|&t| t < h.old_end).min(keys.len() - 1);
                    h.old_end = keys[k];
                }
            }
            if case % 7 == 3 {
                holds.reverse();
            }
            if case % 4 == 2 {
                // One sign lengthened at its end, after every key: no key moves.
                holds = vec![Hold {
                    old_end: duration,
                    shift: 0.0,
                    extra: 0.3,
                }];
            }
            let (mut a, mut b) = (base.clone(), base.clone());
            retime(&mut a, &holds);
            retime_ref(&mut b, &holds);
            assert_eq!(quat_bits(&a), quat_bits(&b), "retime, case {case}");

            let envs: Vec<Envelope> = (0..(1 + case % 6))
                .map(|k| Envelope {
                    name: codes[(case + 3 * k) % codes.len()].into(),
                    amount: r.next() - 0.5,
                    start_amount: if k % 3 == 1 { 0.1 } else { 0.0 },
                    end_amount: 0.0,
                    start: duration * r.next() - 0.05,
                    attack: 0.3 * r.next(),
                    sustain: if k % 2 == 0 { 0.0 } else { r.next() },
                    release: 0.3 * r.next(),
                    anchors: (Anchor::Anchored, Anchor::Elastic),
                    tail: false,
                })
                .collect();
            let refs: Vec<&Envelope> = envs.iter().collect();
            let times = key_times_ref(duration, 100.0, &envs);
            let (mut a, mut b) = (base.clone(), base);
            apply_pseudomorphs(&mut a, &refs, &times);
            apply_ref(&mut b, &refs, &times);
            assert_eq!(quat_bits(&a), quat_bits(&b), "pseudomorphs, case {case}");
        }
    }

    fn clip() -> Clip {
        let track = |bone: &str, rotation| BoneTrack {
            bone: bone.into(),
            rest_translation: Vec3::ZERO,
            rotation,
        };
        Clip {
            bones: vec![
                track("HEAD", Curve::constant(Quat::IDENTITY)),
                track("NEC1", Curve::constant(Quat::IDENTITY)),
                track(
                    "RWRI",
                    Curve::new(
                        vec![0.0, 1.0, 2.0],
                        vec![Quat::IDENTITY, Quat::from_rotation_x(1.0), Quat::IDENTITY],
                    )
                    .unwrap(),
                ),
            ],
            morphs: Vec::new(),
            signs: vec![
                SignSpan {
                    gloss: "a".into(),
                    start: 0.0,
                    end: 1.0,
                },
                SignSpan {
                    gloss: "b".into(),
                    start: 1.0,
                    end: 2.0,
                },
            ],
            duration: 2.0,
        }
    }

    #[test]
    fn a_hold_keeps_the_end_pose_and_delays_the_rest() {
        let mut c = clip();
        retime(
            &mut c,
            &[
                Hold {
                    old_end: 1.0,
                    shift: 0.0,
                    extra: 0.5,
                },
                Hold {
                    old_end: 2.0,
                    shift: 0.5,
                    extra: 0.0,
                },
            ],
        );
        let w = &c.bones[2].rotation;
        let peak = Quat::from_rotation_x(1.0);
        assert!(w.sample(1.0).angle_between(peak) < 1e-5);
        assert!(w.sample(1.25).angle_between(peak) < 1e-5, "held");
        assert!(w.sample(1.5).angle_between(peak) < 1e-5);
        assert!(
            w.sample(2.0).angle_between(Quat::from_rotation_x(0.5)) < 1e-3,
            "then on, later"
        );
        assert!(w.sample(2.5).angle_between(Quat::IDENTITY) < 1e-5);
    }

    #[test]
    fn nod_turns_head_and_neck_by_their_shares() {
        let mut c = clip();
        let e = Envelope {
            name: "HTLF".into(),
            amount: 0.2,
            start_amount: 0.0,
            end_amount: 0.0,
            start: 0.0,
            attack: 0.5,
            sustain: 1.0,
            release: 0.2,
            anchors: (Anchor::Anchored, Anchor::Elastic),
            tail: false,
        };
        let times: Vec<f32> = (0..=20).map(|i| i as f32 * 0.1).collect();
        apply_pseudomorphs(&mut c, &[&e], &times);
        let head = c.bones[0].rotation.sample(1.0);
        let neck = c.bones[1].rotation.sample(1.0);
        // HEAD 1.1 and NEC1 -0.1 of 0.2 rad about −Y: a net nod of 0.2 rad.
        assert!((head.angle_between(Quat::IDENTITY) - 0.22).abs() < 1e-4);
        assert!((neck.angle_between(Quat::IDENTITY) - 0.02).abs() < 1e-4);
        assert!(((neck * head).angle_between(Quat::IDENTITY) - 0.2).abs() < 1e-4);
        let (axis, _) = head.to_axis_angle();
        assert!(axis.dot(Vec3::NEG_Y) > 0.999);
        assert!(
            c.bones[0]
                .rotation
                .sample(1.95)
                .angle_between(Quat::IDENTITY)
                < 1e-6
        );
        // Other bones are untouched.
        assert_eq!(c.bones[2], clip().bones[2]);
    }
}
