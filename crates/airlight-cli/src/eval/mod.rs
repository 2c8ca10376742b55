//! `airlight eval`: JSON Lines queries (conventions.md section 5) in, one
//! JSON answer per line out, in order.
//!
//! A bad line answers `{"error": "...", "line": N}` naming the field (its
//! path in the query and, for syntax errors, the column) and the batch goes
//! on; a line that is not UTF-8 is such a bad line too. The exit status is 1
//! if any line failed. Blank lines are skipped. `--method` and `--tolerance`
//! replace what each line says (the command line wins over the file), so a
//! file of queries can be re-run with another evaluator unchanged.
//!
//! Data flows one way:
//!
//! | step | module |
//! |---|---|
//! | read lines as bytes, decode each | [`input`] |
//! | parse and validate a query | [`query`] |
//! | evaluate: CPU (f64, rayon, in chunks) or GPU (f32, one batch) | [`cpu`], [`gpu`] |
//! | write the answers in input order, the exit status | [`write`] |

pub mod cpu;
pub mod gpu;
pub mod input;
pub mod query;
pub mod write;

use std::io::BufRead;
use std::path::PathBuf;
use std::process::ExitCode;

use query::Overrides;
use write::Answers;

#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// Query file (JSON Lines); standard input when absent or `-`.
    pub input: Option<PathBuf>,
    /// Evaluator for every line (a name, or a JSON object such as
    /// '{"type": "dual", "terms": 12}'); overrides the lines' "method".
    #[arg(long)]
    pub method: Option<String>,
    /// Relative tolerance for every line; overrides the lines' "tolerance".
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Where to evaluate: cpu (f64) or gpu (f32 WGSL through wgpu).
    #[arg(long, default_value = "cpu")]
    pub backend: String,
}

/// Where the queries are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Backend {
    Cpu,
    Gpu,
}

pub fn run(a: EvalArgs) -> ExitCode {
    let ov = match Overrides::parse(a.method.as_deref(), a.tolerance) {
        Ok(o) => o,
        Err(e) => return fail(&e),
    };
    let backend = match a.backend.as_str() {
        "cpu" => Backend::Cpu,
        "gpu" => Backend::Gpu,
        other => return fail(&format!("--backend: unknown backend {other:?} (expected cpu or gpu)")),
    };
    let reader: Box<dyn BufRead> = match &a.input {
        None => Box::new(std::io::stdin().lock()),
        Some(p) if p.as_os_str() == "-" => Box::new(std::io::stdin().lock()),
        Some(p) => match std::fs::File::open(p) {
            Ok(f) => Box::new(std::io::BufReader::new(f)),
            Err(e) => return fail(&format!("{}: {e}", p.display())),
        },
    };
    let stdout = std::io::stdout();
    let mut answers = Answers::new(stdout.lock());
    let done = match backend {
        Backend::Cpu => input::read_chunks(reader, |chunk| {
            let evaluated = cpu::answer_chunk(&chunk, &ov);
            answers.put_all(chunk.iter().map(|l| l.0).zip(evaluated))
        }),
        Backend::Gpu => {
            let mut lines = Vec::new();
            input::read_chunks(reader, |chunk| {
                lines.extend(chunk);
                true
            })
            .and_then(|()| {
                let parsed: Vec<_> = lines.iter().map(|(n, t)| (*n, query::parse_text(t, &ov))).collect();
                let evaluated = gpu::answer_all(&parsed)?;
                answers.put_all(parsed.iter().map(|p| p.0).zip(evaluated));
                Ok(())
            })
        }
    };
    if let Err(e) = done {
        return fail(&e);
    }
    answers.finish()
}

fn fail(message: &str) -> ExitCode {
    eprintln!("airlight eval: {message}");
    ExitCode::from(2)
}
