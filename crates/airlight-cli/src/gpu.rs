//! `--backend gpu` (wired to airlight-gpu when it is built in).
use std::io::BufRead;
use std::process::ExitCode;

use crate::eval::Overrides;

pub fn eval(_reader: Box<dyn BufRead>, _ov: &Overrides) -> ExitCode {
    eprintln!("airlight eval: --backend gpu: this build has no GPU backend");
    ExitCode::from(2)
}
