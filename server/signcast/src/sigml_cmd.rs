//! `signcast sigml …`: convert SiGML (HNS-SiGML, HamNoSys strings, Gestural SiGML) to
//! Gestural SiGML, or only check it.

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

#[derive(Debug, clap::Subcommand)]
pub enum SigmlCommand {
    /// Print the document as Gestural SiGML on stdout; diagnostics on stderr. Signs that
    /// fail are left out (exit status 1); the others are still printed.
    ToGestural(Input),
    /// Print only the diagnostics (exit status 1 if there is an error).
    Check(Input),
}

/// Where the SiGML comes from.
#[derive(Debug, clap::Args)]
pub struct Input {
    /// SiGML file, or `-` for standard input.
    #[arg(required_unless_present = "hamnosys", conflicts_with = "hamnosys")]
    file: Option<PathBuf>,
    /// A HamNoSys 4 Unicode string to read instead of a file.
    #[arg(long, value_name = "HAMNOSYS")]
    hamnosys: Option<String>,
}

impl Input {
    /// Read and parse; also return the name used in diagnostics.
    fn parse(&self) -> anyhow::Result<(String, signcast_sigml::Parsed)> {
        if let Some(text) = &self.hamnosys {
            return Ok(("<hamnosys>".into(), signcast_sigml::parse_hamnosys(text)));
        }
        let Some(file) = &self.file else {
            anyhow::bail!("give a FILE, `-` for standard input, or --hamnosys");
        };
        let (name, bytes) = if file.as_os_str() == "-" {
            let mut bytes = Vec::new();
            std::io::stdin()
                .read_to_end(&mut bytes)
                .context("reading standard input")?;
            ("<stdin>".to_string(), bytes)
        } else {
            let bytes =
                std::fs::read(file).with_context(|| format!("reading {}", file.display()))?;
            (file.display().to_string(), bytes)
        };
        Ok((name, signcast_sigml::parse(&bytes)))
    }
}

pub fn run(cmd: SigmlCommand) -> anyhow::Result<ExitCode> {
    let (input, print_output) = match &cmd {
        SigmlCommand::ToGestural(input) => (input, true),
        SigmlCommand::Check(input) => (input, false),
    };
    let (name, parsed) = input.parse()?;
    if print_output {
        let mut stdout = std::io::stdout().lock();
        stdout
            .write_all(signcast_sigml::to_gestural_xml(&parsed).as_bytes())
            .context("writing standard output")?;
        stdout.flush().context("writing standard output")?;
    }
    for d in &parsed.diagnostics {
        eprintln!("{name}:{d}");
    }
    Ok(if parsed.has_errors() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
