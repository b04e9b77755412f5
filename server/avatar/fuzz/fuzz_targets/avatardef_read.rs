//! Fuzz the avatardef reader: any input must give a value or an error, never a panic, an
//! unbounded allocation or a hang; what it accepts must write back to the same bytes, and
//! the topology helpers and glTF export must not panic on it.
//!
//! Run (nightly toolchain, `cargo install cargo-fuzz` once), from server/avatar:
//!
//! ```sh
//! cargo +nightly fuzz run avatardef_read -- -max_total_time=300 -max_len=65536
//! ```
//!
//! Without cargo-fuzz, the same build by hand (what cargo-fuzz does; from server/avatar/fuzz):
//!
//! ```sh
//! RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
//!   -Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
//!   -Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions" \
//!   cargo +nightly build --release --target x86_64-unknown-linux-gnu --bin avatardef_read
//! target/x86_64-unknown-linux-gnu/release/avatardef_read CORPUS_DIR -max_total_time=300
//! ```
//!
//! Seed the corpus with a small valid file for deeper coverage, e.g. the output of
//! `signcast avatar write-arp` on a test avatar, copied to `fuzz/corpus/avatardef_read/`
//! (never commit JASigning avatar files there).
#![no_main]

use libfuzzer_sys::fuzz_target;
use signcast_avatar::{avatardef, gltf_export};

fuzz_target!(|data: &[u8]| {
    if let Ok(def) = avatardef::read(data) {
        assert_eq!(
            avatardef::write(&def),
            data,
            "accepted input must round-trip"
        );
        for mesh in &def.meshes {
            let _ = mesh.stats();
        }
        let _ = gltf_export::to_glb(&def, None, &gltf_export::ExportOptions::default());
    }
});
