//! `signcast`: SiGML in, signing animation out — on the command line and as a service.
//!
//! ```text
//! signcast avatar inspect ../shared/reference/avatars/anna --json
//! ```

use clap::{Parser, Subcommand};

mod animate_cmd;
mod avatar_cmd;
mod avatar_import_cmd;
mod avatars;
mod bench_cmd;
mod render_cmd;
mod serve;
mod sigml_cmd;
mod vmc_cmd;

// Synthesis makes many small allocations per clip; mimalloc serves them ~20 % faster than
// glibc's malloc (`cargo bench -p signcast-synth --bench synth`, which uses it too).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// SiGML to signing-avatar animation: inspect avatars, convert SiGML, animate, render, serve.
#[derive(Debug, Parser)]
#[command(name = "signcast", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Read, validate, write back and export signing avatars.
    #[command(subcommand)]
    Avatar(avatar_cmd::AvatarCommand),
    /// Convert or check SiGML: HNS-SiGML, HamNoSys strings and Gestural SiGML.
    #[command(subcommand)]
    Sigml(sigml_cmd::SigmlCommand),
    /// Synthesize SiGML on an avatar and write Animgen-style CAS JSON.
    Animate(animate_cmd::AnimateArgs),
    /// Render SiGML on an avatar to MP4, animated PNG/GIF or PNG frames (offscreen, wgpu).
    Render(render_cmd::RenderArgs),
    /// Run the animation service: HTTP/JSON, WebSocket and gRPC.
    Serve(serve::ServeArgs),
    /// Benchmarks that drive a real server on loopback.
    #[command(subcommand)]
    Bench(bench_cmd::BenchCommand),
    /// Re-send a stream as VMC protocol OSC (bones and expressions) to a VMC receiver.
    Vmc(vmc_cmd::VmcArgs),
}

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Avatar(cmd) => avatar_cmd::run(cmd),
        Command::Sigml(cmd) => sigml_cmd::run(cmd),
        Command::Animate(args) => animate_cmd::run(args),
        Command::Render(args) => render_cmd::run(args),
        Command::Serve(args) => serve::run(args),
        Command::Bench(cmd) => bench_cmd::run(cmd),
        Command::Vmc(args) => vmc_cmd::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::from(2)
        }
    }
}
