//! Without a Vulkan driver the renderer fails with `NoGpu` and a message saying what to
//! install. The test re-runs itself with the Vulkan loader pointed at no driver (the loader
//! reads its environment once, so this needs a fresh process).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use signcast_render::{RenderError, RenderOptions, Renderer};

const CHILD: &str = "SIGNCAST_RENDER_NO_DRIVER_CHILD";

#[test]
fn no_vulkan_driver_is_a_clear_error() {
    if std::env::var_os(CHILD).is_some() {
        let e = Renderer::new(&RenderOptions::default()).unwrap_err();
        assert!(e.is_no_gpu(), "{e}");
        assert!(matches!(e, RenderError::NoGpu(_)));
        assert!(e.to_string().contains("install mesa-vulkan-drivers"), "{e}");
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "no_vulkan_driver_is_a_clear_error",
            "--nocapture",
        ])
        .env(CHILD, "1")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "child failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    // The child really ran the test (and did not filter it away).
    assert!(String::from_utf8_lossy(&out.stdout).contains("1 passed"));
}

#[test]
fn a_non_vulkan_backend_request_is_refused() {
    if std::env::var_os(CHILD).is_some() {
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "no_vulkan_driver_is_a_clear_error",
            "--nocapture",
        ])
        .env(CHILD, "1")
        .env("WGPU_BACKEND", "gl")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "child failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
