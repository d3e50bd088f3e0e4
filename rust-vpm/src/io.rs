//! Particle, target and field files: CSV with a header line, NumPy `.npy` float64 arrays
//! (chosen by the `.npy` extension), and legacy VTK polydata for viewing in ParaView.
//!
//! These files come from other tools (NumPy, spreadsheets, other solvers), so a reader
//! names the file, line and column of the first bad entry rather than failing vaguely, and
//! a writer replaces its output atomically so that a failed or interrupted run never
//! leaves a truncated file where a previous good one was.

use crate::error::{Result, VpmError};
use crate::{Induced, Particles};
use npyz::WriterBuilder;
use std::fmt;
use std::fs::{self, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

const PARTICLE_COLUMNS: [&str; 4] = ["x", "y", "gamma", "sigma"];
const PARTICLE_COLUMNS_DIP: [&str; 5] = ["x", "y", "gamma", "sigma", "h_dip"];
const TARGET_COLUMNS: [&str; 2] = ["x", "y"];

/// Read particles from CSV (header naming `x,y,gamma,sigma` in any order, and optionally
/// `h_dip`, the enthalpy-dip strength of [`crate::coupling::dip`]) or `.npy` (float64, shape (N,4),
/// columns x, y, gamma, sigma, C or Fortran order).
pub fn read_particles(path: &Path) -> Result<Particles> {
    if !is_npy(path) && csv_header_has(path, "h_dip")? {
        let [x, y, gamma, sigma, h_dip] = read_table(path, &PARTICLE_COLUMNS_DIP)?;
        return Particles::from_columns(x, y, gamma, sigma)?.with_h_dip(h_dip);
    }
    let [x, y, gamma, sigma] = read_table(path, &PARTICLE_COLUMNS)?;
    Particles::from_columns(x, y, gamma, sigma)
}

/// Does the first line that is not a `#` comment name `column`?
fn csv_header_has(path: &Path, column: &str) -> Result<bool> {
    let text = fs::read_to_string(path).map_err(|e| VpmError::io(path, e))?;
    let header = text.lines().find(|l| !l.trim_start().starts_with('#')).unwrap_or("");
    Ok(header.split(',').any(|c| c.trim() == column))
}

/// Read target points from CSV (header `x,y`) or `.npy` (float64, shape (M,2)).
pub fn read_targets(path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let [x, y] = read_table(path, &TARGET_COLUMNS)?;
    Ok((x, y))
}

/// Write the induced field at the targets: columns x,y,u,v (+ dudx,dudy,dvdx,dvdy with a
/// gradient), as CSV or, for a `.npy` path, a C-order float64 array of shape (M,4)/(M,8).
pub fn write_field(path: &Path, tx: &[f64], ty: &[f64], field: &Induced) -> Result<()> {
    let mut cols: Vec<(&'static str, &[f64])> = vec![("x", tx), ("y", ty), ("u", &field.u), ("v", &field.v)];
    if let Some(g) = &field.gradient {
        cols.extend([("dudx", &g.dudx[..]), ("dudy", &g.dudy), ("dvdx", &g.dvdx), ("dvdy", &g.dvdy)]);
    }
    write_table(path, &cols, is_npy(path))
}

/// Write a scalar field at the targets: columns x,y,<name>, as CSV or, for a `.npy` path,
/// a C-order float64 array of shape (M,3).
pub fn write_scalar_field(path: &Path, tx: &[f64], ty: &[f64], name: &'static str, field: &[f64]) -> Result<()> {
    write_table(path, &[("x", tx), ("y", ty), (name, field)], is_npy(path))
}

/// Write particles as CSV with header x,y,gamma,sigma (whatever the extension), and a
/// column h_dip when they carry an enthalpy dip, readable back by [`read_particles`] with
/// bit-identical values.
pub fn write_particles_csv(path: &Path, p: &Particles) -> Result<()> {
    if p.has_h_dip() {
        let [x, y, g, s] = particle_columns(p);
        return write_table(path, &[x, y, g, s, ("h_dip", &p.h_dip)], false);
    }
    write_table(path, &particle_columns(p), false)
}

/// Write particles as legacy ASCII VTK polydata (one vertex per particle, z = 0) with point
/// scalars gamma and sigma and a TIME field, which ParaView uses to order a file series.
pub fn write_particles_vtk(path: &Path, p: &Particles, time: f64) -> Result<()> {
    check_lengths(&particle_columns(p))?;
    let n = p.len();
    write_atomic(path, |w| {
        write!(w, "# vtk DataFile Version 3.0\nrust-vpm particles, t = {}\nASCII\nDATASET POLYDATA\n", Num(time))?;
        writeln!(w, "FIELD FieldData 1\nTIME 1 1 double\n{}", Num(time))?;
        writeln!(w, "POINTS {n} double")?;
        for i in 0..n {
            writeln!(w, "{} {} 0", Num(p.x[i]), Num(p.y[i]))?;
        }
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        writeln!(w, "POINT_DATA {n}")?;
        for (name, values) in [("gamma", &p.gamma), ("sigma", &p.sigma)] {
            writeln!(w, "SCALARS {name} double 1\nLOOKUP_TABLE default")?;
            for &v in values {
                writeln!(w, "{}", Num(v))?;
            }
        }
        Ok(())
    })
}

fn particle_columns(p: &Particles) -> [(&'static str, &[f64]); 4] {
    [("x", &p.x), ("y", &p.y), ("gamma", &p.gamma), ("sigma", &p.sigma)]
}

fn is_npy(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("npy"))
}

/// Why `value` cannot stand in column `name`, if it cannot: the solver needs finite
/// values everywhere and a positive core radius, and rejecting them here lets the error
/// point at the file position instead of at a particle index.
fn value_problem(name: &str, value: f64) -> Option<&'static str> {
    if !value.is_finite() {
        Some("is not finite")
    } else if name == "sigma" && value <= 0.0 {
        Some("must be positive")
    } else {
        None
    }
}

/// Read the columns `names` (returned in that order) from a CSV or `.npy` file.
fn read_table<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
    if is_npy(path) {
        read_npy(path, names)
    } else {
        read_csv(path, names)
    }
}

fn read_csv<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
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

fn read_npy<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
    let format_error = |message: String| VpmError::Format { path: path.to_path_buf(), message };
    let bytes = fs::read(path).map_err(|e| VpmError::io(path, e))?;
    // npyz multiplies the header's shape without overflow checks; a corrupt header must
    // give an error, not a panic.
    let npy = std::panic::catch_unwind(|| npyz::NpyFile::new(&bytes[..]))
        .map_err(|_| format_error("corrupt NumPy header".into()))?
        .map_err(|e| format_error(format!("not a NumPy .npy file: {e}")))?;
    let dtype = npy.dtype();
    let is_f64 =
        matches!(&dtype, npyz::DType::Plain(t) if t.type_char() == npyz::TypeChar::Float && t.size_field() == 8);
    if !is_f64 {
        return Err(format_error(format!("dtype is {}, expected float64 ('<f8')", dtype.descr())));
    }
    let shape = npy.shape();
    if shape.len() != 2 || shape[1] != N as u64 {
        let dims: Vec<String> = shape.iter().map(u64::to_string).collect();
        let found = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
        return Err(format_error(format!("shape is {found}, expected (n, {N}) with columns {}", names.join(","))));
    }
    let fortran = npy.order() == npyz::Order::Fortran;
    let rows = shape[0];
    let values: Vec<f64> = npy.into_vec().map_err(|e| format_error(format!("cannot read the data: {e}")))?;
    if rows.checked_mul(N as u64) != Some(values.len() as u64) {
        return Err(format_error(format!("shape ({rows}, {N}) does not match the {} values stored", values.len())));
    }
    let n = values.len() / N;
    let mut cols: [Vec<f64>; N] = std::array::from_fn(|_| Vec::with_capacity(n));
    for i in 0..n {
        for (j, col) in cols.iter_mut().enumerate() {
            let value = if fortran { values[j * n + i] } else { values[i * N + j] };
            if let Some(why) = value_problem(names[j], value) {
                return Err(format_error(format!("row {i}, column {j} ({}) = {value} {why}", names[j])));
            }
            col.push(value);
        }
    }
    Ok(cols)
}

fn check_lengths(cols: &[(&'static str, &[f64])]) -> Result<()> {
    let expected = cols.first().map_or(0, |c| c.1.len());
    match cols.iter().find(|c| c.1.len() != expected) {
        Some(&(what, c)) => Err(VpmError::LengthMismatch { what, got: c.len(), expected }),
        None => Ok(()),
    }
}

/// Write named, equal-length columns as CSV or a C-order float64 `.npy` array.
fn write_table(path: &Path, cols: &[(&'static str, &[f64])], npy: bool) -> Result<()> {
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
fn write_atomic(path: &Path, body: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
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
struct Num(f64);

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Gradient;
    use std::fs::File;
    use std::path::PathBuf;

    /// Values whose decimal forms are long or extreme, to catch lossy formatting.
    const TRICKY: [f64; 6] = [0.1 + 0.2, 1.0 / 3.0, 1e-300, 6.02214076e23, f64::MAX / 16.0, 5e-324];

    fn file(dir: &tempfile::TempDir, name: &str, contents: &str) -> PathBuf {
        let path = dir.path().join(name);
        fs::write(&path, contents).unwrap();
        path
    }

    fn npy_file<T: npyz::AutoSerialize + Copy>(
        dir: &tempfile::TempDir,
        name: &str,
        shape: &[u64],
        order: npyz::Order,
        data: &[T],
    ) -> PathBuf {
        let path = dir.path().join(name);
        let options = npyz::WriteOptions::new().default_dtype().shape(shape).order(order);
        let mut w = options.writer(File::create(&path).unwrap()).begin_nd().unwrap();
        w.extend(data.iter().copied()).unwrap();
        w.finish().unwrap();
        path
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Parse a particle CSV expected to be bad: (line, column, message, displayed error).
    fn bad_particles(contents: &str) -> (usize, usize, String, String) {
        let dir = tempfile::tempdir().unwrap();
        let err = read_particles(&file(&dir, "bad.csv", contents)).unwrap_err();
        let shown = err.to_string();
        match err {
            VpmError::Parse { line, column, message, .. } => (line, column, message, shown),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    fn npy_format_error(path: &Path) -> String {
        match read_particles(path).unwrap_err() {
            VpmError::Format { message, .. } => message,
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    fn sample_particles() -> Particles {
        let mut p = Particles::new();
        for (i, &v) in TRICKY.iter().enumerate() {
            p.push(v, -v, v * (i as f64 - 2.5), v);
        }
        p.push(-0.0, 0.0, -1.5, 0.05);
        p
    }

    #[test]
    fn particles_csv_round_trip_is_bit_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.csv");
        let p = sample_particles();
        write_particles_csv(&path, &p).unwrap();
        let q = read_particles(&path).unwrap();
        for (a, b) in [(&p.x, &q.x), (&p.y, &q.y), (&p.gamma, &q.gamma), (&p.sigma, &q.sigma)] {
            assert_eq!(bits(a), bits(b));
        }
        // No temporary file is left next to the output.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(!fs::read_to_string(&path).unwrap().contains("h_dip"));
    }

    #[test]
    fn enthalpy_dip_strengths_round_trip_and_are_checked() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.csv");
        let p = sample_particles();
        let q: Vec<f64> = (0..p.len()).map(|i| -1e3 * (i as f64 + 0.1) / 3.0).collect();
        let p = p.with_h_dip(q).unwrap();
        write_particles_csv(&path, &p).unwrap();
        assert!(fs::read_to_string(&path).unwrap().starts_with("x,y,gamma,sigma,h_dip\n"));
        let back = read_particles(&path).unwrap();
        assert_eq!(bits(&p.h_dip), bits(&back.h_dip));
        assert_eq!(bits(&p.gamma), bits(&back.gamma));
        fs::write(&path, "x,y,gamma,sigma,h_dip\n0,0,1,0.1,nan\n").unwrap();
        let e = read_particles(&path).unwrap_err().to_string();
        assert!(e.contains("h_dip"), "{e}");
    }

    #[test]
    fn particles_npy_c_and_fortran_order() {
        let dir = tempfile::tempdir().unwrap();
        let p = sample_particles();
        let n = p.len();
        let c: Vec<f64> = (0..n).flat_map(|i| [p.x[i], p.y[i], p.gamma[i], p.sigma[i]]).collect();
        let f: Vec<f64> = [&p.x, &p.y, &p.gamma, &p.sigma].into_iter().flatten().copied().collect();
        for (name, order, data) in [("c.npy", npyz::Order::C, c), ("f.npy", npyz::Order::Fortran, f)] {
            let q = read_particles(&npy_file(&dir, name, &[n as u64, 4], order, &data)).unwrap();
            assert_eq!(bits(&q.gamma), bits(&p.gamma), "{name}");
            assert_eq!(bits(&q.sigma), bits(&p.sigma), "{name}");
            assert_eq!(bits(&q.x), bits(&p.x), "{name}");
        }
    }

    #[test]
    fn targets_csv_and_npy() {
        let dir = tempfile::tempdir().unwrap();
        let csv = file(&dir, "t.csv", "# probe points\n y , x\n2,1\n\n-0.5,3e-7\n");
        assert_eq!(read_targets(&csv).unwrap(), (vec![1.0, 3e-7], vec![2.0, -0.5]));
        let npy = npy_file(&dir, "t.NPY", &[3, 2], npyz::Order::C, &TRICKY);
        let (x, y) = read_targets(&npy).unwrap();
        assert_eq!(bits(&x), bits(&[TRICKY[0], TRICKY[2], TRICKY[4]]));
        assert_eq!(bits(&y), bits(&[TRICKY[1], TRICKY[3], TRICKY[5]]));
    }

    #[test]
    fn header_only_is_an_empty_set() {
        let dir = tempfile::tempdir().unwrap();
        assert!(read_particles(&file(&dir, "p.csv", "x,y,gamma,sigma\n")).unwrap().is_empty());
        assert!(read_particles(&npy_file::<f64>(&dir, "p.npy", &[0, 4], npyz::Order::C, &[])).unwrap().is_empty());
    }

    #[test]
    fn field_round_trip_csv_and_npy() {
        const NAMES: [&str; 8] = ["x", "y", "u", "v", "dudx", "dudy", "dvdx", "dvdy"];
        let dir = tempfile::tempdir().unwrap();
        let t = |k: usize| TRICKY.iter().map(|v| v * k as f64).collect::<Vec<f64>>();
        let field =
            Induced { u: t(3), v: t(4), gradient: Some(Gradient { dudx: t(5), dudy: t(6), dvdx: t(7), dvdy: t(8) }) };
        let (tx, ty) = (t(1), t(2));
        for name in ["f.csv", "f.npy"] {
            let path = dir.path().join(name);
            write_field(&path, &tx, &ty, &field).unwrap();
            let cols = read_table(&path, &NAMES).unwrap();
            for (k, col) in cols.iter().enumerate() {
                assert_eq!(bits(col), bits(&t(k + 1)), "{name} column {}", NAMES[k]);
            }
        }
        let head = fs::read_to_string(dir.path().join("f.csv")).unwrap();
        assert!(head.starts_with("x,y,u,v,dudx,dudy,dvdx,dvdy\n"));

        let plain = Induced { gradient: None, ..field };
        let path = dir.path().join("g.npy");
        write_field(&path, &tx, &ty, &plain).unwrap();
        let bytes = fs::read(&path).unwrap();
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[TRICKY.len() as u64, 4]);
    }

    #[test]
    fn failed_write_leaves_existing_output_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let path = file(&dir, "out.csv", "precious\n");
        let field = Induced { u: vec![1.0], v: vec![], gradient: None };
        let err = write_field(&path, &[0.0], &[0.0], &field).unwrap_err();
        assert!(matches!(err, VpmError::LengthMismatch { what: "v", got: 0, expected: 1 }), "{err:?}");
        assert!(write_field(&dir.path().join("missing/out.csv"), &[], &[], &Induced::default()).is_err());
        assert_eq!(fs::read_to_string(&path).unwrap(), "precious\n");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn malformed_number_names_file_line_column() {
        let text = "# made by hand\r\nx,y,gamma,sigma\r\n\r\n0,0,1,0.1\r\n# note\n\n0, 0, abc, 0.1\n";
        let (line, column, message, shown) = bad_particles(text);
        assert_eq!((line, column), (7, 3));
        assert_eq!(message, "gamma = 'abc' is not a number");
        assert!(shown.contains("bad.csv:7:3"), "{shown}");
        let (line, _, _, _) = bad_particles("\n# header follows\nx,y,gamma\n");
        assert_eq!(line, 3);
    }

    #[test]
    fn columns_in_any_order_report_file_column_number() {
        let (line, column, message, _) = bad_particles(" sigma , gamma ,x,y\n0.1,1,0,0\n0.1,1,zz,0\n");
        assert_eq!((line, column, message.as_str()), (3, 3, "x = 'zz' is not a number"));
        let dir = tempfile::tempdir().unwrap();
        let p = read_particles(&file(&dir, "p.csv", "sigma,gamma,x,y\n0.25,2,3,4\n")).unwrap();
        assert_eq!((p.x[0], p.y[0], p.gamma[0], p.sigma[0]), (3.0, 4.0, 2.0, 0.25));
    }

    #[test]
    fn non_finite_values_are_rejected() {
        let (line, column, message, _) = bad_particles("x,y,gamma,sigma\nNaN,0,1,0.1\n");
        assert_eq!((line, column, message.as_str()), (2, 1, "x = NaN is not finite"));
        let (line, column, message, _) = bad_particles("x,y,gamma,sigma\n0,0,1,0.1\n0,-inf,1,0.1\n");
        assert_eq!((line, column, message.as_str()), (3, 2, "y = -inf is not finite"));
    }

    #[test]
    fn negative_and_zero_sigma_are_rejected() {
        let (line, column, message, _) = bad_particles("x,y,gamma,sigma\n0,0,1,-0.1\n");
        assert_eq!((line, column, message.as_str()), (2, 4, "sigma = -0.1 must be positive"));
        let (_, column, message, _) = bad_particles("x,y,gamma,sigma\n0,0,1,0\n");
        assert_eq!((column, message.as_str()), (4, "sigma = 0 must be positive"));
    }

    #[test]
    fn wrong_field_counts_are_rejected() {
        let (line, column, message, _) = bad_particles("x,y,gamma,sigma\n0,0,1,0.1\n0,0,1\n");
        assert_eq!((line, column, message.as_str()), (3, 4, "expected 4 fields (x,y,gamma,sigma), found 3"));
        let (line, column, message, _) = bad_particles("x,y,gamma,sigma\n0,0,1,0.1,7\n");
        assert_eq!((line, column, message.as_str()), (2, 5, "expected 4 fields (x,y,gamma,sigma), found 5"));
    }

    #[test]
    fn header_problems_are_named() {
        let (line, _, message, _) = bad_particles("x,y,gamma\n0,0,1\n");
        assert_eq!(line, 1);
        assert!(message.starts_with("missing column 'sigma'"), "{message}");
        let (_, column, message, _) = bad_particles("x,y,gamma,sigma,w\n");
        assert_eq!(column, 5);
        assert!(message.starts_with("unknown column 'w'"), "{message}");
        let (_, column, message, _) = bad_particles("x,y,x,sigma\n");
        assert_eq!((column, message.as_str()), (3, "duplicate column 'x'"));
        let (line, _, message, _) = bad_particles("0,0,1,0.1\n");
        assert_eq!(line, 1);
        assert!(message.starts_with("missing header line"), "{message}");
    }

    #[test]
    fn empty_file_is_a_parse_error_at_line_1() {
        for contents in ["", "\n\n", "# only a comment\n"] {
            let (line, column, message, _) = bad_particles(contents);
            assert_eq!((line, column), (1, 1));
            assert!(message.starts_with("empty file"), "{message}");
        }
    }

    #[test]
    fn missing_file_is_an_io_error() {
        let err = read_targets(Path::new("/nonexistent/t.csv")).unwrap_err();
        assert!(matches!(err, VpmError::Io { .. }), "{err:?}");
    }

    #[test]
    fn npy_wrong_dtype_is_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let path = npy_file(&dir, "f32.npy", &[1, 4], npyz::Order::C, &[0.0f32, 0.0, 1.0, 0.1]);
        assert_eq!(npy_format_error(&path), "dtype is '<f4', expected float64 ('<f8')");
        let path = npy_file(&dir, "i64.npy", &[1, 4], npyz::Order::C, &[0i64, 0, 1, 1]);
        assert_eq!(npy_format_error(&path), "dtype is '<i8', expected float64 ('<f8')");
    }

    #[test]
    fn npy_wrong_shape_is_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let path = npy_file(&dir, "p3.npy", &[2, 3], npyz::Order::C, &[0.0; 6]);
        assert_eq!(npy_format_error(&path), "shape is (2, 3), expected (n, 4) with columns x,y,gamma,sigma");
        let path = npy_file(&dir, "p1.npy", &[4], npyz::Order::C, &[0.0; 4]);
        assert!(npy_format_error(&path).starts_with("shape is (4,)"));
    }

    #[test]
    fn npy_bad_values_name_row_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = npy_file(&dir, "nan.npy", &[2, 4], npyz::Order::C, &[0.0, 0.0, 1.0, 0.1, 0.0, 0.0, f64::NAN, 0.1]);
        assert_eq!(npy_format_error(&path), "row 1, column 2 (gamma) = NaN is not finite");
        let data = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.1, -0.1]; // Fortran: columns stored one after another
        let path = npy_file(&dir, "sig.npy", &[2, 4], npyz::Order::Fortran, &data);
        assert_eq!(npy_format_error(&path), "row 1, column 3 (sigma) = -0.1 must be positive");
    }

    #[test]
    fn npy_garbage_and_truncation_are_format_errors() {
        let dir = tempfile::tempdir().unwrap();
        assert!(npy_format_error(&file(&dir, "junk.npy", "x,y,gamma,sigma\n")).starts_with("not a NumPy .npy file"));
        let path = npy_file(&dir, "cut.npy", &[2, 4], npyz::Order::C, &[1.0; 8]);
        let bytes = fs::read(&path).unwrap();
        fs::write(&path, &bytes[..bytes.len() - 3]).unwrap();
        assert!(npy_format_error(&path).starts_with("cannot read the data"));
    }

    /// A legacy-VTK polydata file as a minimal reader sees it.
    #[derive(Debug, Default)]
    struct Vtk {
        time: f64,
        points: Vec<[f64; 3]>,
        vertices: Vec<Vec<usize>>,
        scalars: Vec<(String, Vec<f64>)>,
    }

    /// Parse the subset of legacy ASCII VTK that `write_particles_vtk` emits, checking
    /// every count against the data that follows.
    fn parse_vtk(text: &str) -> Vtk {
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("# vtk DataFile Version 3.0"));
        assert!(lines.next().unwrap().len() <= 256, "title line too long");
        let mut tok = lines.flat_map(str::split_whitespace);
        let mut word = || tok.next().expect("unexpected end of file");
        assert_eq!([word(), word(), word()], ["ASCII", "DATASET", "POLYDATA"]);
        let mut vtk = Vtk::default();
        let mut n_points = 0;
        while let Some(section) = tok.next() {
            let mut word = || tok.next().expect("unexpected end of file");
            let num = |w: &str| w.parse::<f64>().unwrap();
            let int = |w: &str| w.parse::<usize>().unwrap();
            match section {
                "FIELD" => {
                    assert_eq!([word(), word()], ["FieldData", "1"]);
                    assert_eq!([word(), word(), word(), word()], ["TIME", "1", "1", "double"]);
                    vtk.time = num(word());
                }
                "POINTS" => {
                    n_points = int(word());
                    assert_eq!(word(), "double");
                    vtk.points = (0..n_points).map(|_| [num(word()), num(word()), num(word())]).collect();
                }
                "VERTICES" => {
                    let (cells, size) = (int(word()), int(word()));
                    vtk.vertices = (0..cells).map(|_| (0..int(word())).map(|_| int(word())).collect()).collect();
                    assert_eq!(size, vtk.vertices.iter().map(|c| c.len() + 1).sum::<usize>());
                }
                "POINT_DATA" => assert_eq!(int(word()), n_points),
                "SCALARS" => {
                    let name = word().to_string();
                    assert_eq!([word(), word(), word(), word()], ["double", "1", "LOOKUP_TABLE", "default"]);
                    vtk.scalars.push((name, (0..n_points).map(|_| num(word())).collect()));
                }
                other => panic!("unexpected section {other}"),
            }
        }
        vtk
    }

    #[test]
    fn npy_absurd_shape_is_an_error_not_a_panic() {
        let dir = tempfile::tempdir().unwrap();
        let dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (4611686018427387904, 4), }";
        let mut header = format!("{dict:<117}\n").into_bytes();
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend((header.len() as u16).to_le_bytes());
        bytes.append(&mut header);
        bytes.extend(1.0f64.to_le_bytes());
        let path = dir.path().join("huge.npy");
        fs::write(&path, bytes).unwrap();
        let message = npy_format_error(&path);
        assert!(["corrupt NumPy header", "shape"].iter().any(|m| message.starts_with(m)), "{message}");
    }

    #[test]
    fn vtk_is_legacy_polydata_with_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.vtk");
        let p = sample_particles();
        write_particles_vtk(&path, &p, 0.125).unwrap();
        let vtk = parse_vtk(&fs::read_to_string(&path).unwrap());
        assert_eq!(vtk.time, 0.125);
        let xyz: Vec<[u64; 3]> = (0..p.len()).map(|i| [p.x[i].to_bits(), p.y[i].to_bits(), 0]).collect();
        assert_eq!(vtk.points.iter().map(|q| q.map(f64::to_bits)).collect::<Vec<_>>(), xyz);
        assert_eq!(vtk.vertices, (0..p.len()).map(|i| vec![i]).collect::<Vec<_>>());
        assert_eq!(vtk.scalars.len(), 2);
        assert_eq!((vtk.scalars[0].0.as_str(), bits(&vtk.scalars[0].1)), ("gamma", bits(&p.gamma)));
        assert_eq!((vtk.scalars[1].0.as_str(), bits(&vtk.scalars[1].1)), ("sigma", bits(&p.sigma)));
    }
}
