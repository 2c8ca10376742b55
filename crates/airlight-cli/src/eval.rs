//! `airlight eval` (being written).
use std::process::ExitCode;
#[derive(clap::Args)]
pub struct EvalArgs {}
pub fn run(_a: EvalArgs) -> ExitCode { ExitCode::from(2) }
