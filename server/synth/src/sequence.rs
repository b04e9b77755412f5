//! Sequencing: the rest posture (config's wait gesture) at the start, each sign's initial
//! posture reached by a lax transition, its motions, the next sign from where the last one
//! ended, and the clip's tracks sampled from the hands' timelines through arm IK.

use std::cell::RefCell;

use glam::{Quat, Vec3};
use signcast_clip::SignSpan;
use signcast_sigml::document::{
    BodyContact, BodyLocation, BodySite, HandConfig, HandConfigItem, HandContact, Handshape,
    Location, Manual, Side, Sign, SimpleLocation,
};

use crate::fingers::FingerShaper;
use crate::location::{self, HandPoint, Target};
use crate::motion::{self, Item, Path, Planner, State, Stroke};
use crate::posture::{self, HandPose};
use crate::skeleton::{Hand, Skeleton};
use crate::timing::Profile;
use crate::{Rig, SynthError};

/// Both hands' timelines.
#[derive(Debug, Clone, Default)]
pub struct Timeline {
    pub hands: [Vec<Item>; 2],
    pub spans: Vec<SignSpan>,
    pub duration: f32,
}

/// The plan of one sign: each hand's items from `start`.
struct SignPlan {
    items: [Vec<Item>; 2],
    end_pose: [HandPose; 2],
    end: f32,
}

/// A planned sign: the dominant and the other hand's items, the hands' poses at its end, and
/// its end time.
pub type PlannedSign = (Vec<Item>, Vec<Item>, [HandPose; 2], f32);

/// Plans `sign` from `start`, starting from the hands' current poses.
pub fn plan_sign(
    rig: &Rig,
    sign: &Sign,
    start: f32,
    poses: &[HandPose; 2],
) -> Result<PlannedSign, SynthError> {
    let Some(manual) = sign.manual.as_ref() else {
        // Non-manual only: the hands hold still for one standard move.
        let end = start + rig.timing.move_time();
        return Ok((Vec::new(), Vec::new(), poses.clone(), end));
    };
    let mut t = start;
    let mut out: [Vec<Item>; 2] = [Vec::new(), Vec::new()];
    let mut ends: Option<[HandPose; 2]> = None;
    let parts = if manual.compound.is_empty() {
        std::slice::from_ref(manual)
    } else {
        manual.compound.as_slice()
    };
    // Only a later part or a target comes back to a handshape the sign has made.
    let sign_shaper;
    let shaper = if parts.len() > 1 || parts.iter().any(|m| motion::has_target(&m.motions)) {
        sign_shaper = rig.shaper.for_sign();
        &sign_shaper
    } else {
        &rig.shaper
    };
    for m in parts {
        let plan = plan_manual(rig, shaper, m, t, ends.as_ref().unwrap_or(poses))?;
        for (o, items) in out.iter_mut().zip(plan.items) {
            // The first part's items are taken as they are, not copied.
            if o.is_empty() {
                *o = items;
            } else {
                o.extend(items);
            }
        }
        ends = Some(plan.end_pose);
        t = plan.end;
    }
    for (items, hand) in out.iter_mut().zip([Hand::Dominant, Hand::Nondominant]) {
        let (neutral, lean) = rig.neutral(hand);
        items.iter_mut().for_each(|i| i.turn_from(neutral, lean));
    }
    let [a, b] = out;
    Ok((a, b, ends.unwrap_or_else(|| poses.clone()), t))
}

fn split_orients(items: &[HandConfigItem]) -> bool {
    items.iter().any(|i| match i {
        HandConfigItem::Split { nondominant, .. } => {
            nondominant.extfidir.is_some() || nondominant.palmor.is_some()
        }
        HandConfigItem::Both(_) => false,
    })
}

/// `shaper` makes the sign's handshapes (each once).
fn plan_manual(
    rig: &Rig,
    shaper: &FingerShaper,
    m: &Manual,
    start: f32,
    prev: &[HandPose; 2],
) -> Result<SignPlan, SynthError> {
    let both = m.hands.both_hands;
    let has_split_cfg = posture::has_split(&m.hand_configs);
    let two_handed_loc = matches!(
        m.location,
        Some(Location::Split { .. }) | Some(Location::Constellation(_)) | Some(Location::Hand(_))
    );
    let nd_active = both || has_split_cfg || two_handed_loc || motion::motions_split(&m.motions);
    // The other hand's configuration mirrors in every two-handed sign, also a parallel one
    // (measured: `spelling`, `worry`, `chair` without `lr_symm` have the palms facing each
    // other); only its movements stay parallel there.
    let mirror_nd = both && !split_orients(&m.hand_configs);

    // Configurations.
    let mut cfg = [HandConfig::default(), HandConfig::default()];
    posture::apply_items(&mut cfg[0], &m.hand_configs, Hand::Dominant);
    if nd_active {
        posture::apply_items(&mut cfg[1], &m.hand_configs, Hand::Nondominant);
        if cfg[1].handshape.is_none() && !both {
            // A passive hand with no shape of its own: a flat hand.
            cfg[1].handshape = Some(Handshape::Flat);
        }
        if cfg[1].extfidir.is_none() && !both {
            cfg[1].extfidir = Some(signcast_sigml::document::Direction::Out);
            cfg[1].palmor = Some(signcast_sigml::document::Direction8::Right);
        }
    }
    let literal = [false, !mirror_nd];
    let mirror = [false, mirror_nd];
    // An idle other hand keeps the wait posture: its own posture is never asked for.
    let rot = [
        posture::hand_rotation(&rig.sk, Hand::Dominant, &cfg[0], false),
        if !nd_active {
            Quat::IDENTITY
        } else if mirror[1] && !m.hands.lr_symm {
            posture::hand_rotation_parallel(&rig.sk, Hand::Nondominant, &cfg[1])
        } else {
            posture::hand_rotation(&rig.sk, Hand::Nondominant, &cfg[1], mirror[1])
        },
    ];
    let fingers = [
        posture::finger_rotations(shaper, Hand::Dominant, &cfg[0]),
        if nd_active {
            posture::finger_rotations(shaper, Hand::Nondominant, &cfg[1])
        } else {
            Vec::new()
        },
    ];
    let planner = |hand: Hand, partner| {
        make_planner(
            rig,
            shaper,
            hand,
            mirror[hand.index()],
            literal[hand.index()],
            partner,
        )
    };
    let pd = planner(Hand::Dominant, None);
    let pn = planner(Hand::Nondominant, None);

    // Initial wrist positions.
    let neutral = BodyLocation {
        location: Some(BodySite::Chest),
        ..BodyLocation::default()
    };
    let body_point = |b: &BodyLocation, _hand: Hand, mirror_x: bool| -> Target {
        let mut t = location::body_target(&rig.sk, &rig.rest, &rig.space, b);
        if let Some(hs) = &b.hand_site {
            t.hand_point = HandPoint::Sites(location::hand_sites(hs));
        }
        if mirror_x {
            t.point.x = -t.point.x;
        }
        t
    };
    let pose_at = |p: &Planner<'_>, t: &Target, h: usize| HandPose {
        wrist: p.wrist_for(t, rot[h], &fingers[h], &cfg[h]),
        rot: rot[h],
        fingers: fingers[h].clone(),
    };
    // Every location below places the dominant hand, and the other one when it is active.
    let unplaced = || HandPose {
        wrist: Vec3::ZERO,
        rot: Quat::IDENTITY,
        fingers: Vec::new(),
    };
    let mut init: [HandPose; 2] = [unplaced(), unplaced()];
    // The middle of the sign's first location, where the dominant hand's placing already
    // worked it out.
    let mut home = None;
    match &m.location {
        None | Some(Location::Named(_)) => {
            if !nd_active {
                // A lone hand in front of the chest is placed there by its handshape's own
                // point, as a passive hand is below (measured on `himself`, `c-x`, `few`,
                // `twelveclock`; two hands in neutral space keep their palms there: `join`,
                // `cobbler`).
                let mut t = body_point(&neutral, Hand::Dominant, false);
                t.hand_point = HandPoint::Default;
                home = Some(t.point);
                init[0] = pose_at(&pd, &t, 0);
            } else {
                // Two hands in neutral space stand two columns apart (measured): both hands
                // in the "at" columns, or a passive hand in the middle with the dominant one
                // "beside" it.
                let side = if both {
                    Side::RightAt
                } else {
                    Side::RightBeside
                };
                let dloc = BodyLocation {
                    side: Some(side),
                    ..neutral.clone()
                };
                init[0] = pose_at(&pd, &body_point(&dloc, Hand::Dominant, false), 0);
                let nloc = if both { &dloc } else { &neutral };
                let tn = body_point(nloc, Hand::Nondominant, true);
                init[1] = pose_at(&pn, &tn, 1);
            }
        }
        Some(Location::BodyArm(b)) => {
            // Both hands at a central site go to either side of it.
            let mut b = b.clone();
            // Between a central site and one beside the body is off the middle (measured:
            // `everyday`'s shouldertop-to-beside-the-head puts each hand on its own side,
            // `interpreter`'s chest-to-chest-right-at keeps them either side of the middle).
            let central = b.side.is_none()
                && !matches!(
                    b.second_side,
                    Some(Side::RightBeside) | Some(Side::LeftBeside)
                );
            if both && b.side.is_none() {
                b.side = Some(Side::RightAt);
                if b.second_location.is_some() && b.second_side.is_none() {
                    b.second_side = Some(Side::RightAt);
                }
            }
            let t = body_point(&b, Hand::Dominant, false);
            if !(both && central) {
                home = Some(t.point);
            }
            init[0] = pose_at(&pd, &t, 0);
            if nd_active {
                let tn = if both {
                    body_point(&b, Hand::Nondominant, true)
                } else {
                    // A passive hand waits in front of the chest, placed there by its
                    // handshape's own point (measured on `needle` and `trade-equipment`: the
                    // index tip of a pointing hand is where a flat hand's palm would be).
                    let mut t = body_point(&neutral, Hand::Nondominant, false);
                    t.hand_point = HandPoint::Default;
                    t
                };
                init[1] = pose_at(&pn, &tn, 1);
            }
            let torso_touch = b.contact == Some(BodyContact::Touch)
                && matches!(
                    b.location,
                    Some(BodySite::Shoulders)
                        | Some(BodySite::Chest)
                        | Some(BodySite::Stomach)
                        | Some(BodySite::Belowstomach)
                );
            // Both hands at the middle of the face without touching it stand either side of it
            // as below (measured on `Rain`: close to the chin, their thumb tips 9 cm apart).
            let mid_face = b.location.is_some_and(location::is_mid_face)
                && b.contact != Some(BodyContact::Touch);
            if both && central && (t.hand_point == HandPoint::Palm || torso_touch || mid_face) {
                // In front of the body the two hands stand either side of the middle with a
                // gap between their nearest points that widens with the distance from the body
                // (on the body: almost meeting, measured on `uniform`).
                let gap = if torso_touch {
                    0.01
                } else {
                    location::central_gap(b.contact)
                };
                for (h, p) in [(0usize, &pd), (1, &pn)] {
                    init[h].wrist.x = p.beside_middle_x(0.0, gap, init[h].rot, &init[h].fingers);
                }
            }
        }
        Some(Location::Split {
            dominant,
            nondominant,
        }) => {
            if let SimpleLocation::BodyArm(b) = dominant {
                init[0] = pose_at(&pd, &body_point(b, Hand::Dominant, false), 0);
            } else {
                init[0] = pose_at(&pd, &body_point(&neutral, Hand::Dominant, false), 0);
            }
            if let SimpleLocation::BodyArm(b) = nondominant {
                init[1] = pose_at(&pn, &body_point(b, Hand::Nondominant, false), 1);
            } else {
                init[1] = pose_at(&pn, &body_point(&neutral, Hand::Nondominant, true), 1);
            }
            // A site of the arm is on the other arm, where the other hand has put it.
            if let SimpleLocation::BodyArm(b) = dominant
                && let Some(point) = other_arm_site(rig, b, &init[1])
            {
                let hand_point = match &b.hand_site {
                    Some(hs) => HandPoint::Sites(location::hand_sites(hs)),
                    None => HandPoint::Palm,
                };
                init[0] = pose_at(&pd, &Target { point, hand_point }, 0);
            }
            if let SimpleLocation::Hand(hl) = dominant
                && let Some(facing) = site_facing(hl, &init[1], rig.sk.arms[1].palm_local)
            {
                // The dominant hand at a side of the other hand without contact: its palm
                // about 21 cm off the other palm, the way that side faces (measured on
                // `appointment`, `teacher`, `vote`, `catch-2`, `bandage`).
                // A contact written on the other hand's own site brings them closer
                // (`collect` 6 cm, `compass` 14 cm).
                let nd_contact = match nondominant {
                    SimpleLocation::Hand(n) => n.contact,
                    _ => None,
                };
                let dist = match hl.contact.or(nd_contact.map(|_| HandContact::Close)) {
                    Some(HandContact::Touch) | Some(HandContact::Interlock) => 0.0,
                    Some(HandContact::Close) => 0.1,
                    _ => 0.21,
                };
                let palm =
                    motion::hand_point_world(&rig.sk, Hand::Nondominant, &init[1], &["H-xP"]);
                init[0] = pose_at(
                    &pd,
                    &Target {
                        point: palm + facing * dist,
                        hand_point: HandPoint::Palm,
                    },
                    0,
                );
            }
            // Both hands articulating: the pair stands centred on the neutral place, half way
            // between the other hand's site the dominant hand goes to and the dominant hand's
            // site the other goes to (measured on `carpenter` and `ballon`: that midpoint is
            // within 1 cm of the neutral place, the other hand's palm 13 cm off it).
            if both
                && let (SimpleLocation::Hand(hl), SimpleLocation::Hand(nl)) =
                    (dominant, nondominant)
            {
                let on_nd = location::hand_sites(hl);
                let on_d = location::hand_sites(nl);
                let mid = (motion::hand_point_world(&rig.sk, Hand::Nondominant, &init[1], &on_nd)
                    + motion::hand_point_world(&rig.sk, Hand::Dominant, &init[0], &on_d))
                    * 0.5;
                let shift = body_point(&neutral, Hand::Nondominant, true).point - mid;
                for pose in &mut init {
                    pose.wrist += shift;
                }
            }
        }
        Some(Location::Hand(hl)) => {
            // The passive hand in front of the chest, the active hand on its site.
            let tn = body_point(&neutral, Hand::Nondominant, true);
            init[1] = pose_at(
                &pn,
                &Target {
                    point: tn.point,
                    hand_point: HandPoint::Palm,
                },
                1,
            );
            let sites = location::hand_sites(hl);
            let p = motion::hand_point_world(&rig.sk, Hand::Nondominant, &init[1], &sites);
            let hp = hl.hand_site.as_ref().map_or(HandPoint::Default, |h| {
                HandPoint::Sites(location::hand_sites(h))
            });
            init[0] = pose_at(
                &pd,
                &Target {
                    point: p,
                    hand_point: hp,
                },
                0,
            );
        }
        Some(Location::Constellation(c)) => {
            let base = c.location.clone().unwrap_or(neutral.clone());
            let centre = location::constellation_point(&rig.sk, &rig.rest, &rig.space, &base);
            home = Some(centre);
            // Animgen reads the pair the other way round from sigml.md: the first site is
            // on the non-dominant hand (measured: `advice` puts the dominant's little-finger
            // side on the other palm).
            let gap = match c.contact {
                Some(HandContact::Close) => 0.04,
                _ => 0.0,
            };
            match &c.sites {
                Some((a, b)) => {
                    // Animgen reads the pair the other way round from sigml.md: the first site
                    // is on the non-dominant hand (measured: `advice` puts the dominant's
                    // little-finger side on the other palm). The point of contact is what sits
                    // at the constellation's location (measured: a non-dominant hand pointing
                    // across the body has its wrist out on its own side).
                    let dsite = location::hand_sites(b);
                    let nsite = location::hand_sites(a);
                    // At a named location, a pointing or pinching dominant hand acting on a
                    // flat or closed other hand: Animgen puts that hand's palm centre on the
                    // location instead (measured: `fall`, `until`, `I`, `slow`, `time`,
                    // `quarterpast`, `late`, `wall-clock`; where both are alike, as in `parts`
                    // or `changeback`, or the dominant hand is flat, as in `axe`, the site
                    // stays there; without a location, `tear` and `writesend` keep the site).
                    let on_palm =
                        c.location.is_some() && ends_on_palm(&cfg[1]) && !ends_on_palm(&cfg[0]);
                    let n_point = if on_palm {
                        HandPoint::Palm
                    } else {
                        HandPoint::Sites(nsite.clone())
                    };
                    let n_local = pn.hand_point_local(&n_point, &fingers[1], &cfg[1]);
                    let np = centre + Vec3::new(gap * 0.5, 0.0, 0.0);
                    init[1] = HandPose {
                        wrist: np - rot[1] * n_local,
                        rot: rot[1],
                        fingers: fingers[1].clone(),
                    };
                    // Close to the palm, back or an edge of the other hand is a hand's distance
                    // off it the way it faces, as for a split location, the pair centred on the
                    // location (measured: `continue`, `trophy`, `visit` 9 to 10 cm; `enjoy`,
                    // `criticize`, `tailor`). Not for finger or wrist sites (`communicate`,
                    // `lotus` go wrong), nor a palm put on the location (`write`, `note-book`).
                    use signcast_sigml::document::HandSite as S;
                    let whole_side = matches!(
                        a.location,
                        Some(S::Palm | S::Handback | S::Thumbside | S::Pinkyside)
                    );
                    let facing = (c.contact == Some(HandContact::Close) && whole_side && !on_palm)
                        .then(|| site_facing(a, &init[1], rig.sk.arms[1].palm_local))
                        .flatten();
                    // An edge further off (`tear`, `tailor`, `certificate`: 15 to 16.5 cm).
                    let off = if matches!(a.location, Some(S::Thumbside | S::Pinkyside)) {
                        0.155
                    } else {
                        0.1
                    };
                    if let Some(f) = facing {
                        init[1].wrist -= f * (off * 0.5) + Vec3::new(gap * 0.5, 0.0, 0.0);
                    }
                    let at = motion::hand_point_world(&rig.sk, Hand::Nondominant, &init[1], &nsite);
                    let p = match facing {
                        Some(f) => at + f * off,
                        None => at + Vec3::new(-gap, 0.0, 0.0),
                    };
                    init[0] = pose_at(
                        &pd,
                        &Target {
                            point: p,
                            hand_point: HandPoint::Sites(dsite),
                        },
                        0,
                    );
                }
                None => {
                    // Only the relation is given: each hand's point (`pair_point`) at the
                    // location's height and depth, the hands side by side, meeting in the middle (measured: the
                    // dominant hand's furthest point to the left just reaches the middle).
                    let gap = location::side_by_side_gap(c.contact);
                    for (h, p) in [(0usize, &pd), (1, &pn)] {
                        let mut pose = pose_at(
                            p,
                            &Target {
                                point: centre,
                                hand_point: pair_point(&cfg[h]),
                            },
                            h,
                        );
                        pose.wrist.x = p.beside_middle_x(centre.x, gap * 0.5, rot[h], &fingers[h]);
                        init[h] = pose;
                    }
                    if !both && c.location.is_none() {
                        // In neutral space a passive hand stands in the middle, the dominant
                        // one beside it (measured on `sewingmachine` and `below`: the passive
                        // palm at the middle, the pair moved over together; at a location,
                        // as in `tuesday`, moving the pair would take the dominant hand away).
                        let local = pn.hand_point_local(&pair_point(&cfg[1]), &fingers[1], &cfg[1]);
                        let dx = centre.x - (init[1].wrist + rot[1] * local).x;
                        for pose in &mut init {
                            pose.wrist.x += dx;
                        }
                    }
                }
            }
        }
    }

    // The middle of the sign's first location.
    let home = home.unwrap_or_else(|| match &m.location {
        Some(Location::BodyArm(b)) => body_point(b, Hand::Dominant, false).point,
        Some(Location::Constellation(c)) => {
            let base = c.location.clone().unwrap_or(neutral.clone());
            location::constellation_point(&rig.sk, &rig.rest, &rig.space, &base)
        }
        _ => body_point(&neutral, Hand::Dominant, false).point,
    });

    // What a later bare hand constellation returns to: the first constellation's sites, or
    // the hands side by side where a two-handed sign began.
    let rejoin = match &m.location {
        _ if !nd_active => None,
        Some(Location::Constellation(c)) => Some(motion::Rejoin {
            sites: c.sites.clone(),
            touch_site: c
                .sites
                .as_ref()
                .filter(|_| c.location.is_none() && c.contact == Some(HandContact::Touch))
                .map(|(_, d)| d.clone()),
        }),
        // Each hand's location is a site of the other hand: the dominant hand's is on the
        // non-dominant one (measured on `appointment` and `vote`).
        Some(Location::Split {
            dominant: SimpleLocation::Hand(d),
            nondominant: SimpleLocation::Hand(n),
        }) => Some(motion::Rejoin {
            sites: Some((d.clone(), n.clone())),
            touch_site: None,
        }),
        Some(Location::BodyArm(_)) | None | Some(Location::Named(_)) if both => {
            Some(motion::Rejoin {
                sites: None,
                touch_site: None,
            })
        }
        _ => None,
    };

    // Transition into the initial posture, then the motions.
    let has_motion = !m.motions.is_empty();
    let trans_profile = if has_motion {
        Profile::Lax
    } else {
        Profile::Targetted
    };
    let far = (0..2)
        .map(|h| {
            let to = if h == 1 && !nd_active {
                &rig.wait[1]
            } else {
                &init[h]
            };
            (to.wrist - prev[h].wrist).length()
        })
        .fold(0.0_f32, f32::max);
    // A long way is given more time rather than a jump (Animgen jumps; we must not).
    let natural = if has_motion {
        rig.timing.transition()
    } else {
        rig.timing.move_time()
    };
    let trans = natural.max(crate::timing::min_duration(far, Profile::Linear));
    let t_motion = start + trans;
    // Room for what a first push would make room for, without growing into it.
    let mut items: [Vec<Item>; 2] = [Vec::with_capacity(4), Vec::with_capacity(4)];
    let mut ends = [t_motion, t_motion];
    // Each hand's pose at the end of its last item where planning left it there.
    let mut known_end: [Option<HandPose>; 2] = [None, None];
    // Spare poses for both hands' planners (see `Planner::pool`).
    let pool = RefCell::new(Vec::new());
    // The non-dominant hand first: the dominant hand may aim at it.
    for h in [1usize, 0] {
        let partner_items = if h == 0 {
            Some(std::mem::take(&mut items[1]))
        } else {
            None
        };
        let hand = if h == 0 {
            Hand::Dominant
        } else {
            Hand::Nondominant
        };
        // Movements mirror in every left/right symmetric sign, also when the hands' split
        // orientations are literal (measured on `factory`: the circles mirror).
        let mirror_moves = h == 1 && both && m.hands.lr_symm;
        let mut p = make_planner(
            rig,
            shaper,
            hand,
            mirror_moves,
            literal[h],
            partner_items.as_deref(),
        );
        p.passive = h == 1 && !both;
        p.mirror_config = mirror[h];
        p.mirror_oi = h == 1 && both && m.hands.oi_symm;
        p.mirror_ud = h == 1 && both && m.hands.ud_symm;
        p.home = Some(home);
        p.both = both;
        p.rejoin = rejoin.as_ref();
        p.pool = Some(&pool);
        let target = if h == 1 && !nd_active {
            rig.wait[1].clone()
        } else {
            std::mem::replace(&mut init[h], unplaced())
        };
        // A sign that is only a posture moves there as a targetted move.
        let profile = trans_profile.limited(
            (target.wrist - prev[h].wrist).length(),
            trans,
            crate::timing::STEP_FPS,
            crate::timing::MAX_STEP,
        );
        let way_in = |to| {
            Item::Stroke(Stroke::new(
                start,
                t_motion,
                prev[h].clone(),
                to,
                Path::Line,
                profile,
            ))
        };
        if h == 1 && !nd_active {
            // Nothing goes on from an idle hand's target: its way in takes it.
            items[h].push(way_in(target));
            continue;
        }
        items[h].push(way_in(target.clone()));
        let mut t = t_motion;
        let out_of_phase = h == 1 && both && m.hands.outofphase;
        // Only a hand out of phase looks back at where its motions began.
        let target_kept = if out_of_phase {
            target.clone()
        } else {
            unplaced()
        };
        let mut state = State {
            pose: target,
            cfg: std::mem::take(&mut cfg[h]),
            place: None,
        };
        // The transition's end is evaluated, not assumed to be `target`.
        let mut ends_last = false;
        for mo in &m.motions {
            if out_of_phase && !stays_in_phase(mo) {
                // Out of phase: the other hand performs each motion backwards, from its end
                // to its start (measured on `climb`: the hands cross, one going up while the
                // other comes down), but a circle the same way round, half a turn on
                // (measured on `sign` and `about`: the hands are on opposite sides of their
                // circles throughout).
                let t_start = t;
                let mut part = Vec::new();
                p.plan(mo, &mut state, &mut t, &mut part);
                ends_last = false;
                if t > t_start + 1e-4 && !part.is_empty() {
                    let backwards = !motion::turn_circles_half(&mut part);
                    let replayed = Item::Replayed {
                        t0: t_start,
                        t1: t,
                        items: part,
                        backwards,
                    };
                    // Animgen jumps to where the backwards motion begins; a quick move
                    // there instead, taken from the start of the motion's time. A first
                    // backwards motion is reached by the way in, a first circle only from
                    // where it starts in phase (measured on `sign`: the hands come in side by
                    // side, then one jumps across its circle).
                    let here = motion::end_pose(&items[h], &target_kept);
                    let begin = replayed.eval(t_start);
                    let jump = (begin.wrist - here.wrist).length();
                    let d =
                        crate::timing::min_duration(jump, Profile::Smooth).min(0.5 * (t - t_start));
                    if (items[h].len() > 1 || !backwards) && jump > 0.01 {
                        let Item::Replayed { items: part, .. } = replayed else {
                            continue;
                        };
                        items[h].push(Item::Stroke(Stroke::new(
                            t_start,
                            t_start + d,
                            here,
                            begin,
                            Path::Line,
                            Profile::Smooth,
                        )));
                        items[h].push(Item::Replayed {
                            t0: t_start + d,
                            t1: t,
                            items: part,
                            backwards,
                        });
                    } else {
                        items[h].push(replayed);
                    }
                } else {
                    items[h].extend(part);
                }
            } else {
                // After backwards motions a motion in phase begins where the hand would be
                // in phase, the end of the motions before it: the backwards motion ends early
                // for a quick move there (measured on `climbdown`: the other hand comes down
                // to the dominant hand's height before the posture change).
                let after_reversed = matches!(items[h].last(), Some(Item::Replayed { .. }));
                let here = after_reversed.then(|| motion::end_pose(&items[h], &target_kept));
                let jump = here
                    .as_ref()
                    .map_or(0.0, |p| (state.pose.wrist - p.wrist).length());
                if let (Some(here), Some(Item::Replayed { t0, t1, .. })) =
                    (here, items[h].last_mut())
                    && jump > 0.01
                {
                    let end = *t1;
                    let d =
                        crate::timing::min_duration(jump, Profile::Smooth).min(0.5 * (end - *t0));
                    *t1 = end - d;
                    items[h].push(Item::Stroke(Stroke::new(
                        end - d,
                        end,
                        here,
                        state.pose.clone(),
                        Path::Line,
                        Profile::Smooth,
                    )));
                }
                p.plan_ending(mo, &mut state, &mut t, &mut items[h], &mut ends_last);
            }
        }
        if out_of_phase {
            // The hand went to where its reversed motions begin rather than jump there.
            let begin = motion::eval_items(&items[h][1..], t_motion, &target_kept);
            if let Some(Item::Stroke(s)) = items[h].first_mut() {
                s.set_to(begin);
            }
        }
        ends[h] = t;
        // An out-of-phase hand's items are rearranged after planning: its end is evaluated.
        if ends_last && !out_of_phase {
            known_end[h] = Some(state.pose);
        }
        if let Some(back) = partner_items {
            items[1] = back;
        }
    }
    let mut end = ends[0].max(ends[1]);
    if !nd_active {
        end = ends[0];
    }
    // The shorter hand holds until the sign ends. The pose each hand ends in is its last
    // item's at its end: the hold's when one was added (evaluated, as keying will, rather than
    // assumed equal to where it starts), else the one just worked out.
    let end_pose = [0, 1].map(|h| {
        let last = known_end[h]
            .take()
            .unwrap_or_else(|| motion::end_pose(&items[h], &prev[h]));
        let last_t = items[h].last().map_or(start, Item::end);
        if last_t < end - 1e-4 {
            let hold = Stroke::staying(last_t, end, last, Path::Line, Profile::Linear);
            let pose = hold.eval(end);
            items[h].push(Item::Stroke(hold));
            pose
        } else {
            last
        }
    });
    Ok(SignPlan {
        items,
        end_pose,
        end,
    })
}

fn make_planner<'a>(
    rig: &'a Rig,
    shaper: &'a FingerShaper,
    hand: Hand,
    mirror: bool,
    literal_split: bool,
    partner: Option<&'a [Item]>,
) -> Planner<'a> {
    Planner {
        mirror,
        literal_split,
        partner,
        mirror_config: mirror,
        shaper,
        ..Planner::new(&rig.parts(), hand)
    }
}

/// Which motions the other hand of an out-of-phase sign performs backwards (waves, zigzags) or
/// half a turn on (circles), repeated or as the motion of a target (measured: `climb`,
/// `olympics`, `sign`, `about`); straight moves, sequences and repeated straight moves stay
/// in phase (`olympics`, `criticize`, `confuse`).
fn stays_in_phase(m: &signcast_sigml::document::Motion) -> bool {
    use signcast_sigml::document::MotionKind as K;
    match &m.kind {
        K::Directed(d) => d.zigzag.style.is_none(),
        K::Circular(_) => false,
        K::Repeat { motion, .. } => !matches!(motion.kind, K::Circular(_)),
        K::Target { motion, .. } => stays_in_phase(motion),
        // A parallel group with a circle in it goes half a turn on with it (measured on
        // `engine`: the other hand's circle beside a posture change, 5.8 -> 4.8 cm).
        K::Par(ms) => ms.iter().all(stays_in_phase),
        _ => true,
    }
}

/// The way a side of the non-dominant hand faces (palm, back, thumb or little-finger side,
/// the palmar or dorsal side of the fingers), from its pose; `None` for other sites.
fn site_facing(
    hl: &signcast_sigml::document::HandLocation,
    pose: &HandPose,
    palm_local: Vec3,
) -> Option<Vec3> {
    use signcast_sigml::document::HandSite as S;
    let palm = (pose.rot * palm_local).normalize_or_zero();
    let finger = (pose.rot * Vec3::X).normalize_or_zero();
    // The left hand's thumb side (right-handed frame: finger × palm points the other way).
    let thumb = -finger.cross(palm).normalize_or_zero();
    let dorsal = matches!(hl.side, Some(Side::Dorsal));
    let v = match hl.location? {
        S::Palm => palm,
        S::Handback | S::Wristback | S::Nail => -palm,
        S::Thumbside => thumb,
        S::Pinkyside => -thumb,
        S::Midjoint | S::Base | S::Pad if dorsal => -palm,
        S::Midjoint | S::Base | S::Pad => palm,
        _ => return None,
    };
    (v != Vec3::ZERO).then_some(v)
}

/// Where an arm site of a body location (`upperarm`, `elbow`, `elbowinside`, `lowerarm`) is:
/// on the non-dominant arm, with that hand in `pose` (the dominant hand cannot reach its own;
/// measured on `COMPUTER_B` in loc2021_welkom-ngt, 37 cm off when taken as a place beside the
/// body).
fn other_arm_site(rig: &Rig, b: &BodyLocation, pose: &HandPose) -> Option<Vec3> {
    let name = location::body_arm_site(b.location?, b.side)?;
    let sk = &rig.sk;
    let arm = &sk.arms[Hand::Nondominant.index()];
    let mut local = sk.bind.clone();
    crate::ik::solve(
        sk,
        &rig.rest,
        &rig.reach,
        Hand::Nondominant,
        pose.wrist,
        pose.rot,
    )
    .set(arm, &mut local);
    let world = sk.world(&local);
    location::with_side(name, Hand::Nondominant, |n| sk.site_world(&world, n))
}

/// The hand's neutral orientation, from which its turns are seen ([`Item::turn_from`]): the
/// fingers out, the palm facing the body's middle (the thumb up); and the way the axis of a
/// half turn from it leans: up, else forwards, mirrored for the other hand (an axis mirrors
/// as (x, −y, −z)). It depends on the skeleton alone: the [`Rig`] keeps it.
pub(crate) fn neutral_rotation(sk: &Skeleton, hand: Hand) -> (Quat, Vec3) {
    let (middle, lean) = match hand {
        Hand::Dominant => (Vec3::X, Vec3::new(0.0, 1.0, 0.1)),
        Hand::Nondominant => (Vec3::NEG_X, Vec3::new(0.0, -1.0, -0.1)),
    };
    let palm_local = sk.arms[hand.index()].palm_local;
    (
        crate::orientation::hand_rotation(Vec3::Z, middle, palm_local),
        lean,
    )
}

/// The rest posture from config's `<waitgesture>`: its hand configuration and location read
/// leniently (it uses finer directions than SiGML allows, e.g. `extfidir="ddool"`).
pub fn wait_posture(
    rig_parts: &crate::RigParts<'_>,
    wait: Option<&signcast_avatar::xml::Element>,
) -> [HandPose; 2] {
    let sk = rig_parts.sk;
    let mut handshape: Option<Handshape> = None;
    let mut ext = "ddool".to_string();
    let mut palm = "dlll".to_string();
    let mut loc = BodyLocation {
        location: Some(BodySite::Belowstomach),
        side: Some(Side::RightAt),
        second_location: Some(BodySite::Stomach),
        second_side: Some(Side::RightBeside),
        contact: Some(BodyContact::Close),
        ..BodyLocation::default()
    };
    if let Some(w) = wait {
        let mut stack = vec![w];
        while let Some(e) = stack.pop() {
            match e.name.as_str() {
                "handconfig" => {
                    if let Some(h) = e.attr("handshape").and_then(Handshape::from_code) {
                        handshape = Some(h);
                    }
                    if let Some(x) = e.attr("extfidir") {
                        ext = x.to_string();
                    }
                    if let Some(x) = e.attr("palmor") {
                        palm = x.to_string();
                    }
                }
                "location_bodyarm" => {
                    let site = |a: &str| e.attr(a).and_then(BodySite::from_code);
                    let side = |a: &str| e.attr(a).and_then(Side::from_code);
                    loc.location = site("location").or(loc.location);
                    loc.side = side("side");
                    loc.second_location = site("second_location");
                    loc.second_side = side("second_side");
                    loc.contact = e.attr("contact").and_then(BodyContact::from_code);
                }
                _ => {}
            }
            stack.extend(e.children.iter().rev());
        }
    }
    let cfg = HandConfig {
        handshape,
        ..HandConfig::default()
    };
    let finger = crate::orientation::direction(&ext).unwrap_or(Vec3::NEG_Y);
    let palm_code = crate::orientation::direction(&palm).unwrap_or(Vec3::X);
    let palm_dir = crate::orientation::palm_direction(finger, palm_code);
    let target = location::body_target(sk, rig_parts.rest, rig_parts.space, &loc);
    let mut out: Vec<HandPose> = Vec::new();
    for hand in [Hand::Dominant, Hand::Nondominant] {
        let (f, p, mut point) = (finger, palm_dir, target.point);
        let (f, p) = if hand == Hand::Nondominant {
            point.x = -point.x;
            (crate::orientation::mirror(f), crate::orientation::mirror(p))
        } else {
            (f, p)
        };
        let rot: Quat = crate::orientation::hand_rotation(f, p, sk.arms[hand.index()].palm_local);
        let fingers = rig_parts.shaper.rest(hand);
        let planner = Planner {
            literal_split: true,
            ..Planner::new(rig_parts, hand)
        };
        let wrist = planner.wrist_for(
            &Target {
                point,
                hand_point: HandPoint::Palm,
            },
            rot,
            &fingers,
            &cfg,
        );
        out.push(HandPose {
            wrist,
            rot,
            fingers,
        });
    }
    let second = out.pop().unwrap_or_else(|| HandPose {
        wrist: Vec3::ZERO,
        rot: Quat::IDENTITY,
        fingers: Vec::new(),
    });
    let first = out.pop().unwrap_or_else(|| second.clone());
    [first, second]
}

/// Whether the handshape's own contact point is its palm centre (a flat or closed hand rather
/// than a pointing or pinching one).
fn ends_on_palm(cfg: &HandConfig) -> bool {
    matches!(motion::default_hand_point(cfg), ["H-xP"])
}

/// The point of each hand that a constellation without sites puts at its location: the
/// handshape's own contact point (measured: `rectangle`'s index tips at the location's exact
/// height and depth, `tuesday`, `everyyear`, `nextyear`, `classroom` closer), but the palm for
/// a hand whose point is the thumb tip alone (`confuse` has its cee12 palms there).
fn pair_point(cfg: &HandConfig) -> HandPoint {
    if matches!(motion::default_hand_point(cfg), ["H-x1-TIP"]) {
        HandPoint::Palm
    } else {
        HandPoint::Default
    }
}
