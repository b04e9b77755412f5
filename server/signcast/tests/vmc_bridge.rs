//! `signcast vmc` against a receiver we did not write: python-osc (PyPI) parses every
//! datagram on loopback. Checks: every packet is one bundle (one per frame), every message
//! parses, bone names are Unity HumanBodyBones names, rotations are unit length, and each
//! bundle carries OK, T, Bone/Pos, Blend/Val and ends with Blend/Apply.
//! Needs SIGNCAST_REFERENCE (an avatar to serve) and python3 with python-osc.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// Unity's `HumanBodyBones` enum names (UnityEngine docs), written out here independently of
/// the bridge's mapping table.
const HUMAN_BODY_BONES: &str = "Hips LeftUpperLeg RightUpperLeg LeftLowerLeg RightLowerLeg LeftFoot RightFoot Spine Chest \
Neck Head LeftShoulder RightShoulder LeftUpperArm RightUpperArm LeftLowerArm RightLowerArm LeftHand RightHand LeftToes \
RightToes LeftEye RightEye Jaw LeftThumbProximal LeftThumbIntermediate LeftThumbDistal LeftIndexProximal \
LeftIndexIntermediate LeftIndexDistal LeftMiddleProximal LeftMiddleIntermediate LeftMiddleDistal LeftRingProximal \
LeftRingIntermediate LeftRingDistal LeftLittleProximal LeftLittleIntermediate LeftLittleDistal RightThumbProximal \
RightThumbIntermediate RightThumbDistal RightIndexProximal RightIndexIntermediate RightIndexDistal RightMiddleProximal \
RightMiddleIntermediate RightMiddleDistal RightRingProximal RightRingIntermediate RightRingDistal RightLittleProximal \
RightLittleIntermediate RightLittleDistal UpperChest";

const RECEIVER: &str = r#"
import json, socket, sys
from pythonosc.osc_bundle import OscBundle
from pythonosc.osc_message import OscMessage
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
s.bind(("127.0.0.1", 0))
print(s.getsockname()[1], flush=True)
s.settimeout(60)
out = {"bundles": 0, "not_bundles": 0, "bones": [], "blend": [], "max_norm_error": 0.0, "orders_ok": True, "times": []}
first = True
while True:
    try:
        data, _ = s.recvfrom(65536)
    except socket.timeout:
        break
    if first:
        s.settimeout(3)
        first = False
    if not OscBundle.dgram_is_bundle(data):
        out["not_bundles"] += 1
        continue
    b = OscBundle(data)
    out["bundles"] += 1
    addrs = []
    for m in b:
        if not isinstance(m, OscMessage):
            out["orders_ok"] = False
            continue
        addrs.append(m.address)
        if m.address == "/VMC/Ext/Bone/Pos":
            name, px, py, pz, qx, qy, qz, qw = m.params
            if name not in out["bones"]:
                out["bones"].append(name)
            out["max_norm_error"] = max(out["max_norm_error"], abs((qx*qx + qy*qy + qz*qz + qw*qw) ** 0.5 - 1))
        elif m.address == "/VMC/Ext/Blend/Val":
            if m.params[0] not in out["blend"]:
                out["blend"].append(m.params[0])
        elif m.address == "/VMC/Ext/T":
            out["times"].append(m.params[0])
    if addrs[:2] != ["/VMC/Ext/OK", "/VMC/Ext/T"] or addrs[-1] != "/VMC/Ext/Blend/Apply" or "/VMC/Ext/Bone/Pos" not in addrs:
        out["orders_ok"] = False
print(json.dumps(out), flush=True)
"#;

struct Kill(Child);
impl Drop for Kill {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn vmc_bundles_parse_in_python_osc() {
    let Ok(reference) = std::env::var("SIGNCAST_REFERENCE") else {
        println!("SIGNCAST_REFERENCE not set: skipping the VMC bridge test");
        return;
    };
    let has_osc = Command::new("python3")
        .args(["-c", "import pythonosc"])
        .status()
        .is_ok_and(|s| s.success());
    if !has_osc {
        println!(
            "python3 with python-osc (pip install python-osc) not available: skipping the VMC bridge test"
        );
        return;
    }
    let dir = std::env::temp_dir().join(format!("signcast-vmc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("anna");
    if !link.exists() {
        std::os::unix::fs::symlink(Path::new(&reference).join("avatars/anna"), &link).unwrap();
    }
    let bin = env!("CARGO_BIN_EXE_signcast");
    let mut server = Kill(
        Command::new(bin)
            .args([
                "serve",
                "--http",
                "127.0.0.1:0",
                "--grpc",
                "127.0.0.1:0",
                "--avatars",
            ])
            .arg(&dir)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let mut line = String::new();
    BufReader::new(server.0.stdout.as_mut().unwrap())
        .read_line(&mut line)
        .unwrap();
    let grpc = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("grpc="))
        .expect("server address line")
        .to_string();

    let mut receiver = Kill(
        Command::new("python3")
            .arg("-c")
            .arg(RECEIVER)
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let mut out = BufReader::new(receiver.0.stdout.take().unwrap());
    let mut port = String::new();
    out.read_line(&mut port).unwrap();

    let sigml = dir.join("sign.sigml");
    std::fs::write(&sigml, "<sigml><hns_sign gloss=\"HELLO\"><hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamshoulders/><hammoveo/></hamnosys_manual></hns_sign></sigml>").unwrap();
    let vmc = Command::new(bin)
        .args([
            "vmc",
            "--burst",
            "--server",
            &format!("http://{grpc}"),
            "--avatar",
            "anna",
            "--target",
        ])
        .arg(format!("127.0.0.1:{}", port.trim()))
        .arg(&sigml)
        .output()
        .unwrap();
    assert!(
        vmc.status.success(),
        "vmc failed: {}",
        String::from_utf8_lossy(&vmc.stderr)
    );
    let said = String::from_utf8(vmc.stdout).unwrap();
    let sent: u64 = said
        .split_whitespace()
        .nth(2)
        .and_then(|n| n.parse().ok())
        .expect("vmc: sent N bundles");

    let mut report = String::new();
    out.read_to_string(&mut report).unwrap();
    let r: serde_json::Value = serde_json::from_str(report.trim()).unwrap();
    assert!(sent > 10, "{said}");
    assert_eq!(r["not_bundles"], 0, "every datagram is a bundle");
    assert_eq!(
        r["bundles"].as_u64().unwrap(),
        sent,
        "one bundle per frame, none lost on loopback: {said}"
    );
    assert_eq!(
        r["orders_ok"], true,
        "OK, T first; Blend/Apply last; bones present"
    );
    assert!(
        r["max_norm_error"].as_f64().unwrap() < 1e-4,
        "unit rotations: {}",
        r["max_norm_error"]
    );
    let valid: Vec<&str> = HUMAN_BODY_BONES.split_whitespace().collect();
    let bones: Vec<&str> = r["bones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_str().unwrap())
        .collect();
    assert!(bones.len() >= 20, "bones {bones:?}");
    for b in &bones {
        assert!(valid.contains(b), "{b} is not a HumanBodyBones name");
    }
    assert!(bones.contains(&"RightHand") && bones.contains(&"Hips"));
    let times: Vec<f64> = r["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert!(
        times.windows(2).all(|w| w[1] > w[0]),
        "frame times increase"
    );
    println!(
        "python-osc received {} bundles, {} bones, expressions {:?}",
        sent,
        bones.len(),
        r["blend"]
    );
}
