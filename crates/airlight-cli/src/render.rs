//! `airlight render` (being written).
use std::process::ExitCode;
#[derive(clap::Args)]
pub struct RenderArgs {}
pub fn run(_a: RenderArgs) -> ExitCode { ExitCode::from(2) }
