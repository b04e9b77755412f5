//! `signcast avatar …` (being built).

use std::process::ExitCode;

#[derive(Debug, clap::Subcommand)]
pub enum AvatarCommand {}

pub fn run(cmd: AvatarCommand) -> anyhow::Result<ExitCode> {
    match cmd {}
}
