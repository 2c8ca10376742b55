//! `airlight`: evaluate air-light queries (`eval`) and render scenes (`render`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod eval;
mod render;

#[derive(Parser)]
#[command(name = "airlight", version, about = "Analytic single scattering of light in fog")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate JSON Lines queries (conventions.md section 5) from a file or standard input.
    Eval(eval::EvalArgs),
    /// Render a scene file (TOML, JSON, glTF or GLB) to OpenEXR.
    Render(render::RenderArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Eval(a) => eval::run(a),
        Command::Render(a) => render::run(a),
    }
}
