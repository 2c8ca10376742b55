//! The query lines: read as bytes and decoded one line at a time, so that a
//! line that is not UTF-8 is answered as a bad line and the batch goes on.

use std::io::BufRead;

/// Lines per chunk handed on (the CPU evaluates a chunk in parallel).
pub const CHUNK: usize = 4096;

/// One input line: its 1-based number and its text, or why it has none.
pub type Line = (usize, Result<String, String>);

/// The text of one line's bytes (the `\n` or `\r\n` already removed).
pub fn decode(bytes: Vec<u8>) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "the line is not valid UTF-8 (invalid byte at byte {} of the line)",
            e.utf8_error().valid_up_to() + 1
        )
    })
}

/// Reads the lines in chunks of [`CHUNK`], skipping blank ones, and hands
/// each chunk to `each` until it returns false. A read error ends the batch
/// (`Err`, naming the line).
pub fn read_chunks(mut reader: Box<dyn BufRead>, mut each: impl FnMut(Vec<Line>) -> bool) -> Result<(), String> {
    let mut chunk = Vec::with_capacity(CHUNK);
    let mut bytes = Vec::new();
    for n in 1.. {
        bytes.clear();
        let got = reader
            .read_until(b'\n', &mut bytes)
            .map_err(|e| format!("reading line {n}: {e}"))?;
        if got == 0 {
            break;
        }
        if bytes.last() == Some(&b'\n') {
            bytes.pop();
            if bytes.last() == Some(&b'\r') {
                bytes.pop();
            }
        }
        let text = decode(std::mem::take(&mut bytes));
        if matches!(&text, Ok(t) if t.trim().is_empty()) {
            continue;
        }
        chunk.push((n, text));
        if chunk.len() == CHUNK && !each(std::mem::take(&mut chunk)) {
            return Ok(());
        }
    }
    if !chunk.is_empty() {
        each(chunk);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(input: &'static [u8]) -> Vec<Line> {
        let mut all = Vec::new();
        read_chunks(Box::new(input), |c| {
            all.extend(c);
            true
        })
        .unwrap();
        all
    }

    #[test]
    fn lines_are_numbered_blank_ones_skipped_bad_bytes_kept_as_errors() {
        let l = lines(b"a\r\n\n  \n\xff\xfeb\nc");
        assert_eq!(l.len(), 3);
        assert_eq!(l[0], (1, Ok("a".to_string())));
        assert_eq!(l[1].0, 4);
        assert!(l[1].1.as_ref().unwrap_err().contains("not valid UTF-8"), "{:?}", l[1]);
        assert_eq!(l[2], (5, Ok("c".to_string())));
    }
}
