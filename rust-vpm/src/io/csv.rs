//! Reading CSV tables with a header line, naming the file, line and column of a bad entry.

use crate::error::{Result, VpmError};
use crate::io::columns::value_problem;
use std::fs;
use std::path::Path;

pub(super) fn read_csv<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
    let parse_error = |line: usize, column: usize, message: String| VpmError::Parse {
        path: path.to_path_buf(),
        line,
        column,
        message,
    };
    let expected = names.join(",");
    let text = fs::read(path).map_err(|e| VpmError::io(path, e))?;
    let mut lines = Lines { text: &text, offset: 0, line: 1 };
    // `flexible` so that a short or long row reaches our check, which names the counts.
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(&text[..]);
    let header = reader.headers().map_err(|e| csv_error(path, &mut lines, e))?.clone();
    let header_line = lines.of(header.position());
    if header.is_empty() {
        return Err(parse_error(1, 1, format!("empty file: expected a header line '{expected}'")));
    }
    // slot[i]: index in `names` of the file's i-th field.
    let mut slot: Vec<usize> = Vec::with_capacity(N);
    for (i, name) in header.iter().enumerate() {
        let column = i + 1;
        match names.iter().position(|n| *n == name) {
            None if name.parse::<f64>().is_ok() => {
                return Err(parse_error(header_line, column, format!("missing header line: expected '{expected}'")));
            }
            None => {
                return Err(parse_error(
                    header_line,
                    column,
                    format!("unknown column '{name}': expected '{expected}'"),
                ));
            }
            Some(k) if slot.contains(&k) => {
                return Err(parse_error(header_line, column, format!("duplicate column '{name}'")));
            }
            Some(k) => slot.push(k),
        }
    }
    if let Some(missing) = (0..N).find(|k| !slot.contains(k)) {
        let name = names[missing];
        return Err(parse_error(header_line, 1, format!("missing column '{name}': expected '{expected}'")));
    }

    let mut cols: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
    let mut record = csv::StringRecord::new();
    while reader.read_record(&mut record).map_err(|e| csv_error(path, &mut lines, e))? {
        let line = lines.of(record.position());
        if record.len() != N {
            let message = format!("expected {N} fields ({expected}), found {}", record.len());
            return Err(parse_error(line, record.len().min(N) + 1, message));
        }
        for (i, (cell, &k)) in record.iter().zip(&slot).enumerate() {
            let name = names[k];
            let value: f64 =
                cell.parse().map_err(|_| parse_error(line, i + 1, format!("{name} = '{cell}' is not a number")))?;
            if let Some(why) = value_problem(name, value) {
                return Err(parse_error(line, i + 1, format!("{name} = {cell} {why}")));
            }
            cols[k].push(value);
        }
    }
    Ok(cols)
}

fn csv_error(path: &Path, lines: &mut Lines, e: csv::Error) -> VpmError {
    let line = lines.of(e.position());
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(source) => VpmError::io(path, source),
        csv::ErrorKind::Utf8 { err, .. } => VpmError::Parse {
            path: path.to_path_buf(),
            line,
            column: err.field() + 1,
            message: "field is not valid UTF-8".into(),
        },
        _ => VpmError::Parse { path: path.to_path_buf(), line, column: 1, message },
    }
}

/// 1-based line numbers of CSV records. `csv::Position::line` counts from where parsing of
/// a record began, before the blank and comment lines the reader skipped, so the line is
/// found here by skipping those lines from the record's byte offset as the reader did.
struct Lines<'a> {
    text: &'a [u8],
    offset: usize,
    line: usize,
}

impl Lines<'_> {
    /// Line of the record at `pos`; positions must come in file order.
    fn of(&mut self, pos: Option<&csv::Position>) -> usize {
        let Some(pos) = pos else { return self.line };
        let mut p = (pos.byte() as usize).max(self.offset).min(self.text.len());
        loop {
            match self.text.get(p) {
                Some(b'\r' | b'\n') => p += 1,
                Some(b'#') => {
                    p += self.text[p..].iter().position(|&b| b == b'\n').map_or(self.text.len() - p, |e| e + 1)
                }
                _ => break,
            }
        }
        self.line += self.text[self.offset..p].iter().filter(|&&b| b == b'\n').count();
        self.offset = p;
        self.line
    }
}
