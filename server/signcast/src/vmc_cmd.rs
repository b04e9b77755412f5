//! `signcast vmc`: re-send a signcast stream as VMC protocol OSC, so VMC receivers (Unity
//! EVMC4U, Warudo, VSeeFace, Blender add-ons) show the signing with no custom code.
//!
//! ```text
//! signcast vmc --server http://127.0.0.1:50051 --avatar anna --target 127.0.0.1:39539 sign.sigml
//! ```
//!
//! One OSC bundle per frame: `/VMC/Ext/OK 1`, `/VMC/Ext/T time`, `/VMC/Ext/Bone/Pos` per
//! mapped bone (Unity HumanBodyBones name, local position x y z, local rotation x y z w),
//! `/VMC/Ext/Blend/Val` per mapped morph (VRM 1.0 or ARKit expression name, weight), then
//! `/VMC/Ext/Blend/Apply`.
//!
//! Rotations are retargeted by deltas from the rest pose: with `D(b) = Wposed(b)·Wrest(b)⁻¹`
//! the world rotation change of bone b, the bone's local rotation in world-aligned frames is
//! `D(parent)⁻¹·D(b)` — what a humanoid with identity rest rotations (VRM, Unity humanoid
//! muscle space) applies. Positions are the rest offsets in world axes. Both are converted
//! from our right-handed axes (+X avatar's left, +Z forward) to Unity's left-handed ones by
//! mirroring X: p = (−x, y, z), q = (x, −y, −z, w).

use std::net::SocketAddr;
use std::process::ExitCode;

use anyhow::Context;
use futures_util::StreamExt;
use glam::{Quat, Vec3};
use rosc::{OscBundle, OscMessage, OscPacket, OscTime, OscType};
use signcast_client::{Client, Decoded, Rig, StreamDecoder};
use signcast_proto::v1;

/// Arguments of `signcast vmc`.
#[derive(Debug, clap::Args)]
pub struct VmcArgs {
    /// gRPC address of a signcast server.
    #[arg(long, default_value = "http://127.0.0.1:50051")]
    pub server: String,
    /// VMC receiver address (UDP).
    #[arg(long, default_value = "127.0.0.1:39539")]
    pub target: SocketAddr,
    /// Avatar to animate on the server.
    #[arg(long, default_value = "default")]
    pub avatar: String,
    /// Frames per second.
    #[arg(long, default_value_t = 25.0)]
    pub fps: f32,
    /// Send frames as fast as they are made instead of in real time.
    #[arg(long)]
    pub burst: bool,
    /// SiGML file (`-` for standard input).
    pub input: String,
}

/// Our 4-character bones → Unity HumanBodyBones. Bones without a humanoid counterpart
/// (metacarpals, end markers) are not sent.
const BONES: &[(&str, &str)] = &[
    ("ROOT", "Hips"),
    ("SPI1", "Spine"),
    ("SPI2", "Chest"),
    ("SPI3", "UpperChest"),
    ("NEC1", "Neck"),
    ("HEAD", "Head"),
    ("LEYE", "LeftEye"),
    ("REYE", "RightEye"),
    ("LCLR", "LeftShoulder"),
    ("LUPA", "LeftUpperArm"),
    ("LLRA", "LeftLowerArm"),
    ("LWRI", "LeftHand"),
    ("RCLR", "RightShoulder"),
    ("RUPA", "RightUpperArm"),
    ("RLRA", "RightLowerArm"),
    ("RWRI", "RightHand"),
    ("LTH1", "LeftThumbProximal"),
    ("LTH2", "LeftThumbIntermediate"),
    ("LTH3", "LeftThumbDistal"),
    ("LIF1", "LeftIndexProximal"),
    ("LIF2", "LeftIndexIntermediate"),
    ("LIF3", "LeftIndexDistal"),
    ("LMF1", "LeftMiddleProximal"),
    ("LMF2", "LeftMiddleIntermediate"),
    ("LMF3", "LeftMiddleDistal"),
    ("LRF1", "LeftRingProximal"),
    ("LRF2", "LeftRingIntermediate"),
    ("LRF3", "LeftRingDistal"),
    ("LPF1", "LeftLittleProximal"),
    ("LPF2", "LeftLittleIntermediate"),
    ("LPF3", "LeftLittleDistal"),
    ("RTH1", "RightThumbProximal"),
    ("RTH2", "RightThumbIntermediate"),
    ("RTH3", "RightThumbDistal"),
    ("RIF1", "RightIndexProximal"),
    ("RIF2", "RightIndexIntermediate"),
    ("RIF3", "RightIndexDistal"),
    ("RMF1", "RightMiddleProximal"),
    ("RMF2", "RightMiddleIntermediate"),
    ("RMF3", "RightMiddleDistal"),
    ("RRF1", "RightRingProximal"),
    ("RRF2", "RightRingIntermediate"),
    ("RRF3", "RightRingDistal"),
    ("RPF1", "RightLittleProximal"),
    ("RPF2", "RightLittleIntermediate"),
    ("RPF3", "RightLittleDistal"),
    ("LTHG", "LeftUpperLeg"),
    ("LCLF", "LeftLowerLeg"),
    ("LFOT", "LeftFoot"),
    ("RTHG", "RightUpperLeg"),
    ("RCLF", "RightLowerLeg"),
    ("RFOT", "RightFoot"),
];

/// Nonmanual morphs → VRM 1.0 preset expressions where one fits, else ARKit blend shapes.
const MORPHS: &[(&str, &str)] = &[
    ("aaa", "aa"),
    ("eee", "ee"),
    ("ooo", "oh"),
    ("kiss", "ou"),
    ("eylc", "blinkLeft"),
    ("eyrc", "blinkRight"),
    ("eyeu", "lookUp"),
    ("eyed", "lookDown"),
    ("smlc", "happy"),
    ("sad", "sad"),
    ("fear", "surprised"),
    ("jawd", "jawOpen"),
    ("jawl", "jawLeft"),
    ("jawr", "jawRight"),
    ("lbru", "browOuterUpLeft"),
    ("rbru", "browOuterUpRight"),
    ("lbrd", "browDownLeft"),
    ("rbrd", "browDownRight"),
    ("brfu", "browInnerUp"),
    ("eywl", "eyeWideLeft"),
    ("eywr", "eyeWideRight"),
    ("eyls", "eyeSquintLeft"),
    ("eyrs", "eyeSquintRight"),
    ("puff", "cheekPuff"),
    ("pout", "mouthPucker"),
    ("mclo", "mouthClose"),
    ("tngo", "tongueOut"),
];

fn unity_position(p: Vec3) -> [f32; 3] {
    [-p.x, p.y, p.z]
}

fn unity_rotation(q: Quat) -> [f32; 4] {
    let q = q.normalize();
    [q.x, -q.y, -q.z, q.w]
}

fn msg(addr: &str, args: Vec<OscType>) -> OscPacket {
    OscPacket::Message(OscMessage {
        addr: addr.to_string(),
        args,
    })
}

/// Map header bones and morphs once: (header index, rig index, Unity name) and
/// (header index, expression name).
struct Mapping {
    bones: Vec<(usize, usize, &'static str)>,
    morphs: Vec<(usize, &'static str)>,
}

fn mapping(header: &v1::StreamHeader, rig: &Rig) -> Mapping {
    let bones = header
        .bones
        .iter()
        .enumerate()
        .filter_map(|(h, name)| {
            let unity = BONES.iter().find(|(ours, _)| ours == name)?.1;
            Some((h, rig.bone(name)?, unity))
        })
        .collect();
    let morphs = header
        .morphs
        .iter()
        .enumerate()
        .filter_map(|(h, name)| Some((h, MORPHS.iter().find(|(ours, _)| ours == name)?.1)))
        .collect();
    Mapping { bones, morphs }
}

/// The OSC bundle of one frame. `rotations` are in header order; the rig gives rest poses.
fn frame_bundle(
    map: &Mapping,
    header: &v1::StreamHeader,
    rig: &Rig,
    rest: &[(Quat, Vec3)],
    time: f32,
    rotations: &[Quat],
    weights: &[f32],
) -> OscPacket {
    // Local rotations in rig order: header values where sent, rest elsewhere.
    let mut locals: Vec<Quat> = rig.bones.iter().map(|b| b.rest_rotation).collect();
    for (h, name) in header.bones.iter().enumerate() {
        if let (Some(r), Some(slot)) = (
            rotations.get(h),
            rig.bone(name).and_then(|i| locals.get_mut(i)),
        ) {
            *slot = *r;
        }
    }
    let posed = rig.world(&locals);
    let delta = |i: usize| -> Quat {
        match (posed.get(i), rest.get(i)) {
            (Some(p), Some(r)) => p.0 * r.0.inverse(),
            _ => Quat::IDENTITY,
        }
    };
    let mut content = vec![
        msg("/VMC/Ext/OK", vec![OscType::Int(1)]),
        msg("/VMC/Ext/T", vec![OscType::Float(time)]),
    ];
    for &(_, bone, unity) in &map.bones {
        let parent = rig.bones.get(bone).and_then(|b| b.parent);
        let local = match parent {
            Some(p) => delta(p).inverse() * delta(bone),
            None => delta(bone),
        };
        let offset = match (parent.and_then(|p| rest.get(p)), rig.bones.get(bone)) {
            (Some(pr), Some(b)) => pr.0 * b.rest_translation,
            (None, Some(b)) => b.rest_translation,
            _ => Vec3::ZERO,
        };
        let [px, py, pz] = unity_position(offset);
        let [qx, qy, qz, qw] = unity_rotation(local);
        content.push(msg(
            "/VMC/Ext/Bone/Pos",
            vec![
                OscType::String(unity.to_string()),
                OscType::Float(px),
                OscType::Float(py),
                OscType::Float(pz),
                OscType::Float(qx),
                OscType::Float(qy),
                OscType::Float(qz),
                OscType::Float(qw),
            ],
        ));
    }
    for &(h, name) in &map.morphs {
        let w = weights.get(h).copied().unwrap_or(0.0);
        content.push(msg(
            "/VMC/Ext/Blend/Val",
            vec![OscType::String(name.to_string()), OscType::Float(w)],
        ));
    }
    content.push(msg("/VMC/Ext/Blend/Apply", vec![]));
    OscPacket::Bundle(OscBundle {
        timetag: OscTime {
            seconds: 0,
            fractional: 1,
        },
        content,
    })
}

pub fn run(args: VmcArgs) -> anyhow::Result<ExitCode> {
    let sigml = if args.input == "-" {
        std::io::read_to_string(std::io::stdin()).context("reading standard input")?
    } else {
        std::fs::read_to_string(&args.input).with_context(|| format!("reading {}", args.input))?
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the async runtime")?;
    runtime.block_on(bridge(args, sigml))
}

async fn bridge(args: VmcArgs, sigml: String) -> anyhow::Result<ExitCode> {
    let mut client = Client::connect(&args.server).await?;
    let asset = client
        .rig(&args.avatar)
        .await
        .with_context(|| format!("fetching the rig of {}", args.avatar))?;
    let rig = Rig::from_asset(&asset)?;
    let rest = rig.world(&[]);
    let socket = tokio::net::UdpSocket::bind("127.0.0.1:0")
        .await
        .context("opening a UDP socket")?;
    socket
        .connect(args.target)
        .await
        .with_context(|| format!("VMC target {}", args.target))?;
    let mode = if args.burst {
        v1::Mode::Burst
    } else {
        v1::Mode::Paced
    };
    let options = v1::StreamOptions {
        mode: mode as i32,
        fps: args.fps,
        speed: 1.0,
        ..Default::default()
    };
    let mut events = client.stream(&args.avatar, &sigml, options).await?;
    let mut decoder = StreamDecoder::new();
    let mut map = None;
    let (mut bundles, mut bones_sent, mut morphs_sent) = (0u64, 0usize, 0usize);
    while let Some(ev) = events.next().await {
        for d in decoder.apply(ev?)? {
            match d {
                Decoded::Header(h) => {
                    let m = mapping(&h, &rig);
                    bones_sent = m.bones.len();
                    morphs_sent = m.morphs.len();
                    map = Some((m, h));
                }
                Decoded::Frame(f) => {
                    let Some((m, h)) = &map else { continue };
                    let packet = frame_bundle(
                        m,
                        h,
                        &rig,
                        &rest,
                        f.timeline as f32,
                        &f.rotations,
                        &f.weights,
                    );
                    let bytes = rosc::encoder::encode(&packet).context("encoding OSC")?;
                    socket
                        .send(&bytes)
                        .await
                        .with_context(|| format!("sending to {}", args.target))?;
                    bundles += 1;
                    if args.burst {
                        // Loopback receivers drop datagrams that come faster than they read.
                        tokio::time::sleep(std::time::Duration::from_millis(2)).await;
                    }
                }
                Decoded::Sign(s) if s.start => eprintln!("sign {}: {}", s.sign, s.gloss),
                _ => {}
            }
        }
    }
    println!(
        "vmc: sent {bundles} bundles to {} ({bones_sent} bones, {morphs_sent} expressions per frame)",
        args.target
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_keeps_unit_length_and_flips_handedness() {
        let q = Quat::from_rotation_y(0.7);
        let [x, y, z, w] = unity_rotation(q);
        assert!(((x * x + y * y + z * z + w * w) - 1.0).abs() < 1e-6);
        // A turn about +Y becomes the opposite turn in a mirrored (left-handed) frame.
        assert!((Quat::from_xyzw(x, y, z, w).angle_between(Quat::from_rotation_y(-0.7))) < 1e-6);
        assert_eq!(unity_position(Vec3::new(1.0, 2.0, 3.0)), [-1.0, 2.0, 3.0]);
    }

    #[test]
    fn every_bone_maps_to_a_distinct_humanoid_bone() {
        let mut names: Vec<&str> = BONES.iter().map(|b| b.1).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), BONES.len());
    }
}
