//! End-to-end tests of `vpm induce`: the binary on small files against the closed-form
//! field of a single Gaussian particle, and its behaviour on bad input.

use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SIGMA: f64 = 0.1;
const TARGETS: [(f64, f64); 3] = [(1.0, 0.0), (0.0, 2.0), (0.0, 0.0)];

/// One particle at the origin with Γ = 2π, σ = 0.1, and the three targets.
fn setup() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let particles = write(&dir, "p.csv", &format!("x,y,gamma,sigma\n0,0,{},{SIGMA}\n", 2.0 * PI));
    let targets = write(&dir, "t.csv", "x,y\n1,0\n0,2\n0,0\n");
    (dir, particles, targets)
}

fn write(dir: &tempfile::TempDir, name: &str, contents: &str) -> PathBuf {
    let path = dir.path().join(name);
    fs::write(&path, contents).unwrap();
    path
}

/// Run `vpm induce --particles P --targets T --out O` plus `extra` flags.
fn vpm(files: [&Path; 3], extra: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vpm"));
    cmd.arg("induce");
    for (flag, file) in ["--particles", "--targets", "--out"].into_iter().zip(files) {
        cmd.arg(flag).arg(file);
    }
    cmd.args(extra).output().unwrap()
}

/// u = Γ/(2π r²)(−y, x)(1 − exp(−r²/(2σ²))), zero at the particle; Γ/(2π) = 1 here.
fn exact_velocity(x: f64, y: f64) -> (f64, f64) {
    let r2 = x * x + y * y;
    if r2 == 0.0 {
        return (0.0, 0.0);
    }
    let f = -(-r2 / (2.0 * SIGMA * SIGMA)).exp_m1() / r2;
    (-y * f, x * f)
}

/// ∂v/∂x = F + 2x² F' with F = (1 − e^(−a r²))/r², F' = (a e^(−a r²) − F)/r², a = 1/(2σ²).
fn exact_dvdx(x: f64, y: f64) -> f64 {
    let (r2, a) = (x * x + y * y, 1.0 / (2.0 * SIGMA * SIGMA));
    let f = -(-a * r2).exp_m1() / r2;
    let df = (a * (-a * r2).exp() - f) / r2;
    f + 2.0 * x * x * df
}

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

fn read_npy(path: &Path) -> (Vec<u64>, Vec<f64>) {
    let bytes = fs::read(path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.order(), npyz::Order::C);
    (npy.shape().to_vec(), npy.into_vec().unwrap())
}

fn check_velocity(rows: &[Vec<f64>], tol: f64) {
    assert_eq!(rows.len(), TARGETS.len());
    for (row, &(x, y)) in rows.iter().zip(&TARGETS) {
        let (u, v) = exact_velocity(x, y);
        assert_eq!((row[0], row[1]), (x, y));
        assert!((row[2] - u).abs() < tol && (row[3] - v).abs() < tol, "at ({x},{y}): {row:?} vs ({u}, {v})");
    }
}

#[test]
fn csv_output_matches_closed_form() {
    let (dir, p, t) = setup();
    let out = dir.path().join("out.csv");
    let o = vpm([&p, &t, &out], &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = read_csv(&out);
    assert_eq!(header, "x,y,u,v");
    check_velocity(&rows, 1e-12);
}

#[test]
fn npy_output_matches_closed_form() {
    let (dir, p, t) = setup();
    let out = dir.path().join("out.npy");
    // The FMM is accurate to its tolerance, direct summation to rounding.
    for (flags, tol) in [(&["--direct"][..], 1e-12), (&["--fmm", "--tol", "1e-12"], 1e-9)] {
        let o = vpm([&p, &t, &out], flags);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (shape, data) = read_npy(&out);
        assert_eq!(shape, [3, 4]);
        check_velocity(&data.chunks(4).map(<[f64]>::to_vec).collect::<Vec<_>>(), tol);
    }
}

#[test]
fn gradient_adds_four_columns() {
    let (dir, p, t) = setup();
    for name in ["out.csv", "out.npy"] {
        let out = dir.path().join(name);
        let o = vpm([&p, &t, &out], &["--gradient"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let rows: Vec<Vec<f64>> = if name.ends_with(".csv") {
            let (header, rows) = read_csv(&out);
            assert_eq!(header, "x,y,u,v,dudx,dudy,dvdx,dvdy");
            rows
        } else {
            let (shape, data) = read_npy(&out);
            assert_eq!(shape, [3, 8]);
            data.chunks(8).map(<[f64]>::to_vec).collect()
        };
        assert!(rows.iter().all(|r| r.len() == 8));
        check_velocity(&rows, 1e-12);
        let dvdx = exact_dvdx(1.0, 0.0);
        assert!((rows[0][6] - dvdx).abs() < 1e-12, "{name}: dvdx {} vs {dvdx}", rows[0][6]);
    }
}

#[test]
fn timings_print_one_json_line() {
    let (dir, p, t) = setup();
    let out = dir.path().join("out.csv");
    let o = vpm([&p, &t, &out], &["--timings", "--tol", "1e-10"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8(o.stderr).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    for key in ["tree_seconds", "evaluate_seconds", "read_seconds", "write_seconds"] {
        assert!(json[key].as_f64().is_some_and(|s| s >= 0.0), "{key} in {json}");
    }
    assert_eq!(json["method"], "direct", "one source is summed directly");
    assert!(json["order"].is_null());
    assert_eq!((json["n_sources"].as_u64(), json["n_targets"].as_u64()), (Some(1), Some(3)));
    assert!(json["threads"].as_u64().is_some_and(|n| n >= 1));
}

#[test]
fn bad_input_fails_naming_file_and_position() {
    let (dir, p, t) = setup();
    let out = write(&dir, "out.csv", "previous result\n");
    let nan = write(&dir, "nan.csv", "x,y,gamma,sigma\n0,NaN,1,0.1\n");
    let neg = write(&dir, "neg.csv", "x,y,gamma,sigma\n0,0,1,0.1\n0,0,1,-0.1\n");
    let short = write(&dir, "short.csv", "x,y,gamma,sigma\n0,0,1\n");
    let letter = write(&dir, "letter.csv", "x,y\n1,0\n0,q\n");
    let cases: [(&Path, &Path, &str); 4] = [
        (&nan, &t, "nan.csv:2:2: y = NaN is not finite"),
        (&neg, &t, "neg.csv:3:4: sigma = -0.1 must be positive"),
        (&short, &t, "short.csv:2:4: expected 4 fields"),
        (&p, &letter, "letter.csv:3:2: y = 'q' is not a number"),
    ];
    for (particles, targets, expected) in cases {
        let o = vpm([particles, targets, &out], &[]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{expected}: exited successfully");
        assert!(stderr.contains(expected), "expected '{expected}' in: {stderr}");
        assert_eq!(fs::read_to_string(&out).unwrap(), "previous result\n");
    }
}

#[test]
fn bad_options_are_rejected() {
    let (dir, p, t) = setup();
    let out = dir.path().join("out.csv");
    let o = vpm([&p, &t, &out], &["--direct", "--fmm"]);
    assert!(!o.status.success());
    let o = vpm([&p, &t, &out], &["--tol", "2"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("tol"));
    assert!(!out.exists());
}

#[test]
fn help_names_the_columns() {
    let o = Command::new(env!("CARGO_BIN_EXE_vpm")).args(["induce", "--help"]).output().unwrap();
    assert!(o.status.success());
    let help = String::from_utf8(o.stdout).unwrap();
    for needle in ["x,y,gamma,sigma", "x,y,u,v", "dudx,dudy,dvdx,dvdy", ".npy", "--tol", "--timings", "L2"] {
        assert!(help.contains(needle), "'{needle}' missing from:\n{help}");
    }
}
