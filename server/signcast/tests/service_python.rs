//! Foreign clients: tests/python/service_clients.py (grpcio with stubs generated from
//! proto/signcast.proto by grpcio-tools, and the `websockets` package) against the real
//! server. Needs $SIGNCAST_REFERENCE and the packages of tests/python/requirements.txt; when
//! those are missing it says so and skips, except under CI=true where missing packages fail.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "service_support.rs"]
mod support;

use std::path::Path;
use std::process::Command;

use support::{Server, avatar_dir};

#[test]
fn python_grpcio_and_websockets_clients() {
    let Some(dir) = avatar_dir("python_clients", &["anna"]) else {
        return;
    };
    let have = Command::new("python3")
        .args(["-c", "import grpc, grpc_tools, websockets"])
        .status()
        .is_ok_and(|s| s.success());
    if !have {
        assert!(
            std::env::var("CI").is_err(),
            "python3 with grpcio, grpcio-tools and websockets is required in CI (pip install -r tests/python/requirements.txt)"
        );
        println!(
            "python packages missing (pip install -r tests/python/requirements.txt): skipping python_grpcio_and_websockets_clients"
        );
        return;
    }
    let server = Server::start(&dir, &[]);
    let script =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/python/service_clients.py");
    let out = Command::new("python3")
        .arg(&script)
        .args([
            "--grpc",
            &server.grpc.to_string(),
            "--http",
            &server.http.to_string(),
            "--avatar",
            "anna",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "python clients failed");
    assert!(stdout.contains(" 0 failed"));
}
