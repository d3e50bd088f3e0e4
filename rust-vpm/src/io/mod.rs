//! Particle, target and field files: CSV with a header line, NumPy `.npy` float64 arrays
//! (chosen by the `.npy` extension), and legacy VTK polydata for viewing in ParaView.
//!
//! These files come from other tools (NumPy, spreadsheets, other solvers), so a reader
//! names the file, line and column of the first bad entry rather than failing vaguely, and
//! a writer replaces its output atomically so that a failed or interrupted run never
//! leaves a truncated file where a previous good one was. Readers: `csv.rs` and `npy.rs`;
//! writers: `write.rs` (CSV and `.npy` tables) and `vtk.rs`.

mod columns;
mod csv;
#[cfg(test)]
mod fixtures;
mod npy;
mod vtk;
mod write;

pub use vtk::write_particles_vtk;

use crate::error::{Result, VpmError};
use crate::particles::Particles;
use crate::velocity::result::Induced;
use columns::particle_columns;
use std::fs;
use std::path::Path;
use write::write_table;

const PARTICLE_COLUMNS: [&str; 4] = ["x", "y", "gamma", "sigma"];
const PARTICLE_COLUMNS_DIP: [&str; 5] = ["x", "y", "gamma", "sigma", "h_dip"];
const TARGET_COLUMNS: [&str; 2] = ["x", "y"];

/// Read particles from CSV (header naming `x,y,gamma,sigma` in any order, and optionally
/// `h_dip`, the enthalpy-dip strength of [`crate::coupling::dip`]) or `.npy` (float64,
/// shape (N,4), columns x, y, gamma, sigma, C or Fortran order).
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

fn is_npy(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("npy"))
}

/// Read the columns `names` (returned in that order) from a CSV or `.npy` file.
fn read_table<const N: usize>(path: &Path, names: &[&'static str; N]) -> Result<[Vec<f64>; N]> {
    if is_npy(path) {
        npy::read_npy(path, names)
    } else {
        csv::read_csv(path, names)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::fixtures::{bits, file, npy_file, sample_particles, TRICKY};
    use crate::velocity::result::Gradient;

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
}
