//! Writing named columns as CSV or `.npy`, atomically: a temporary file renamed into place.

use crate::error::{Result, VpmError};
use crate::io::columns::check_lengths;
use npyz::WriterBuilder;
use std::fmt;
use std::fs::{self, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Write named, equal-length columns as CSV or a C-order float64 `.npy` array.
pub(super) fn write_table(path: &Path, cols: &[(&'static str, &[f64])], npy: bool) -> Result<()> {
    check_lengths(cols)?;
    let m = cols.first().map_or(0, |c| c.1.len());
    write_atomic(path, |w| {
        if npy {
            let mut out =
                npyz::WriteOptions::new().default_dtype().shape(&[m as u64, cols.len() as u64]).writer(w).begin_nd()?;
            for i in 0..m {
                for (_, c) in cols {
                    out.push(&c[i])?;
                }
            }
            return out.finish();
        }
        let header: Vec<&str> = cols.iter().map(|c| c.0).collect();
        writeln!(w, "{}", header.join(","))?;
        for i in 0..m {
            for (j, (_, c)) in cols.iter().enumerate() {
                write!(w, "{}{}", if j == 0 { "" } else { "," }, Num(c[i]))?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// Write `path` through a temporary file in the same directory, then rename it into
/// place: a rename within a file system is atomic, so readers and crashes see either the
/// old file or the complete new one, never a truncated mix.
pub(super) fn write_atomic(path: &Path, body: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let name = path
        .file_name()
        .ok_or_else(|| VpmError::io(path, io::Error::new(io::ErrorKind::InvalidInput, "not a file name")))?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let unique = format!("{}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed));
    let tmp = dir.join(format!(".{}.{unique}.tmp", name.to_string_lossy()));
    let result = (|| {
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::new(&file);
        body(&mut w)?;
        w.flush()?;
        drop(w);
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        VpmError::io(path, e)
    })
}

/// Shortest decimal that parses back to the same f64; exponent form outside [1e-5, 1e16)
/// so that 1e-300 is not written as 300 zeros.
pub(super) struct Num(pub(super) f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}
