//! End-to-end test of `vpm vorticity`: the binary on small files against the closed-form
//! vorticity of Gaussian particles, ω = Γ/(2πσ²) exp(−r²/(2σ²)) (Eqs. 4–6).
use std::fs;
use std::process::Command;

#[test]
fn vorticity_of_two_particles_matches_the_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let particles = dir.path().join("p.csv");
    let targets = dir.path().join("t.csv");
    let out = dir.path().join("o.csv");
    fs::write(&particles, "x,y,gamma,sigma\n0,0,2,0.1\n0.3,-0.1,-0.5,0.05\n").unwrap();
    let pts: Vec<(f64, f64)> = (0..21).map(|i| (-0.2 + 0.03 * i as f64, 0.05 - 0.01 * i as f64)).collect();
    let mut t = String::from("x,y\n");
    for (x, y) in &pts {
        t += &format!("{x},{y}\n");
    }
    fs::write(&targets, t).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_vpm"))
        .args(["vorticity", "--particles"])
        .arg(&particles)
        .arg("--targets")
        .arg(&targets)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,omega"));
    let blob = |x: f64, y: f64, g: f64, s: f64| {
        g / (2.0 * std::f64::consts::PI * s * s) * (-(x * x + y * y) / (2.0 * s * s)).exp()
    };
    for ((x, y), line) in pts.iter().zip(lines) {
        let omega: f64 = line.split(',').nth(2).unwrap().parse().unwrap();
        let exact = blob(*x, *y, 2.0, 0.1) + blob(x - 0.3, y + 0.1, -0.5, 0.05);
        assert!((omega - exact).abs() <= 1e-10 * (1.0 + exact.abs()), "({x}, {y}): {omega} vs {exact}");
    }
}

#[test]
fn vorticity_with_a_bad_particle_file_names_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let particles = dir.path().join("p.csv");
    let targets = dir.path().join("t.csv");
    let out = dir.path().join("o.csv");
    fs::write(&particles, "x,y,gamma,sigma\n0,0,nan,0.1\n").unwrap();
    fs::write(&targets, "x,y\n0,0\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_vpm"))
        .args(["vorticity", "--particles"])
        .arg(&particles)
        .arg("--targets")
        .arg(&targets)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("p.csv:2"), "{err}");
    assert!(!out.exists());
}
