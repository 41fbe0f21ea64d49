//! Batch input: one record a line, comma-separated numbers, streamed.
//!
//! The format, shared by every command that reads `--input FILE`:
//! - one record (a joint configuration, a pose, ...) a line, fields separated by commas;
//! - whitespace around fields is allowed; a trailing `\r` (Windows line endings) is removed;
//! - blank lines and lines whose first non-blank character is `#` are skipped;
//! - every field must be a finite number (`NaN` and infinities are refused);
//! - the last line needs no final newline.
//!
//! [`for_each_line`] reads the input line by line (never all at once) and hands each record to
//! a closure, which typically writes its result right away: a 100 MB input never sits in
//! memory, and the results of the lines before a bad one are not lost. Errors name the
//! 1-based line number (counting skipped lines too).

use std::fs::File;
use std::io::{self, BufRead, BufReader};
use std::path::Path;

use crate::error::Error;

/// Read buffer size for input files.
const BUFFER: usize = 1 << 16;

/// An opened batch input: a file, or standard input for `-`.
pub struct Input {
    /// How errors name the input: the path, or `standard input`.
    pub name: String,
    /// The buffered reader.
    pub reader: Box<dyn BufRead>,
}

impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Input")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// Opens `path` for reading, or standard input when `path` is `-`.
pub fn open(path: &Path) -> Result<Input, Error> {
    if path == Path::new("-") {
        return Ok(Input {
            name: "standard input".to_owned(),
            reader: Box::new(io::stdin().lock()),
        });
    }
    let name = format!("`{}`", path.display());
    match File::open(path) {
        Ok(file) => Ok(Input {
            reader: Box::new(BufReader::with_capacity(BUFFER, file)),
            name,
        }),
        Err(e) => Err(Error::io(format!("cannot open {name}"), e)),
    }
}

/// Calls `record(values)` for every record of `input`, in order, and returns the number of
/// records.
///
/// Stops at the first bad line or failing call: a line that is not UTF-8 or has a field that is
/// not a finite number, or an input error returned by `record` (such as a wrong number of
/// values), gives `Error::Input("line N: ...")`; I/O errors (reading the input, or returned by
/// `record`) pass through with their context.
pub fn for_each_line(
    input: Input,
    mut record: impl FnMut(&[f64]) -> Result<(), Error>,
) -> Result<u64, Error> {
    let Input { name, mut reader } = input;
    let mut buf = Vec::new();
    let mut values = Vec::new();
    let mut line = 0u64;
    let mut records = 0u64;
    loop {
        buf.clear();
        let read = reader
            .read_until(b'\n', &mut buf)
            .map_err(|e| Error::io(format!("cannot read {name}"), e))?;
        if read == 0 {
            return Ok(records);
        }
        line += 1;
        let at_line = |e: Error| e.context(format_args!("line {line}"));
        let text = std::str::from_utf8(&buf)
            .map_err(|_| at_line(Error::input("the line is not valid UTF-8 text")))?;
        let text = text.strip_suffix('\n').unwrap_or(text);
        let text = text.strip_suffix('\r').unwrap_or(text).trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        parse_fields(text, &mut values).map_err(at_line)?;
        record(&values).map_err(at_line)?;
        records += 1;
    }
}

/// Parses a comma-separated list of finite numbers (whitespace around fields allowed) into
/// `values` (cleared first). Errors name the 1-based field.
pub fn parse_fields(text: &str, values: &mut Vec<f64>) -> Result<(), Error> {
    values.clear();
    for (i, field) in text.split(',').enumerate() {
        let field = field.trim();
        let n = i + 1;
        if field.is_empty() {
            return Err(Error::input(format!(
                "field {n} is empty (expected a number)"
            )));
        }
        let value: f64 = field
            .parse()
            .map_err(|_| Error::input(format!("field {n}: `{}` is not a number", shown(field))))?;
        if !value.is_finite() {
            return Err(Error::input(format!(
                "field {n}: `{}` is not finite (NaN and infinite values are not allowed)",
                shown(field)
            )));
        }
        values.push(value);
    }
    Ok(())
}

/// Parses a single comma-separated list given on the command line (`--rad 0.1,0.2`); errors
/// are prefixed with `flag`.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>, Error> {
    let mut values = Vec::new();
    parse_fields(text.trim(), &mut values).map_err(|e| e.context(flag))?;
    Ok(values)
}

/// A field as shown in a message: at most 40 characters.
fn shown(field: &str) -> String {
    const MAX: usize = 40;
    match field.char_indices().nth(MAX) {
        Some((end, _)) => format!("{}...", &field[..end]),
        None => field.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(text: &'static str) -> Input {
        Input {
            name: "test".to_owned(),
            reader: Box::new(text.as_bytes()),
        }
    }

    fn collect(text: &'static str) -> (Vec<Vec<f64>>, Result<u64, Error>) {
        let mut seen = Vec::new();
        let result = for_each_line(input(text), |v| {
            seen.push(v.to_vec());
            Ok(())
        });
        (seen, result)
    }

    #[test]
    fn skips_comments_blank_lines_and_carriage_returns() {
        let (seen, result) = collect("# header\r\n 1, 2 ,3\r\n\r\n   \n  # note\n4,5,6");
        assert_eq!(seen, vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
        assert!(matches!(result, Ok(2)));
    }

    #[test]
    fn names_the_line_and_field() {
        let (seen, result) = collect("1,2\n3,x\n5,6\n");
        assert_eq!(seen, vec![vec![1.0, 2.0]]);
        let message = result.err().map(|e| e.to_string());
        assert_eq!(
            message.as_deref(),
            Some("line 2: field 2: `x` is not a number")
        );
    }

    #[test]
    fn refuses_non_finite_and_empty_fields() {
        for (text, expect) in [
            ("1,NaN", "line 1: field 2: `NaN` is not finite"),
            ("inf", "line 1: field 1: `inf` is not finite"),
            ("1,,2", "line 1: field 2 is empty"),
            ("1,2,", "line 1: field 3 is empty"),
        ] {
            let (_, result) = collect(text);
            let message = result.err().map(|e| e.to_string()).unwrap_or_default();
            assert!(message.starts_with(expect), "{text:?}: {message}");
        }
    }

    #[test]
    fn record_errors_get_the_line_number() {
        let result = for_each_line(input("1\n\n2\n"), |v| {
            if v[0] > 1.5 {
                Err(Error::input("too big"))
            } else {
                Ok(())
            }
        });
        let message = result.err().map(|e| e.to_string());
        assert_eq!(message.as_deref(), Some("line 3: too big"));
    }

    #[test]
    fn long_fields_are_shortened() {
        let long = "y".repeat(100);
        let mut values = Vec::new();
        let message = parse_fields(&long, &mut values)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(message.len() < 80, "{message}");
    }
}
