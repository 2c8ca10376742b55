//! The answers, one JSON line per query line in input order, and the exit
//! status: 0, 1 if any line failed, 2 if the answers could not be written.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

use serde_json::{json, Value};

/// One line's answer: the JSON object, or the error it answers.
pub type Answer = Result<Value, String>;

/// The output line for input line `line`; true when it is not an error.
pub fn render(line: usize, answer: Answer) -> (String, bool) {
    match answer {
        Ok(v) => (v.to_string(), true),
        Err(msg) => (json!({"error": msg, "line": line}).to_string(), false),
    }
}

/// Writes answers as they come and remembers whether any failed.
pub struct Answers<W: Write> {
    out: BufWriter<W>,
    failed: bool,
    io_error: Option<std::io::Error>,
}

impl<W: Write> Answers<W> {
    pub fn new(out: W) -> Self {
        Answers {
            out: BufWriter::new(out),
            failed: false,
            io_error: None,
        }
    }

    /// Writes `(line, answer)` pairs; false once writing has failed.
    pub fn put_all(&mut self, answers: impl IntoIterator<Item = (usize, Answer)>) -> bool {
        for (line, a) in answers {
            if self.io_error.is_some() {
                return false;
            }
            let (s, ok) = render(line, a);
            self.failed |= !ok;
            if let Err(e) = writeln!(self.out, "{s}") {
                self.io_error = Some(e);
            }
        }
        self.io_error.is_none()
    }

    /// Flushes and gives the exit status.
    pub fn finish(mut self) -> ExitCode {
        if let Some(e) = self.io_error.take().or_else(|| self.out.flush().err()) {
            eprintln!("airlight eval: writing the answers: {e}");
            return ExitCode::from(2);
        }
        if self.failed {
            ExitCode::from(1)
        } else {
            ExitCode::SUCCESS
        }
    }
}
