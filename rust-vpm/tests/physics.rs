//! Physics checks of the Lagrangian solver: RK4 order (Eq. 7), PSE diffusion against the
//! diffusing Lamb–Oseen vortex (Eq. 8), conservation of circulation and impulses,
//! thread-count independence, and scene-file errors. Problem sizes stay below ~2000
//! particles so that they are fast whether velocities come from direct sums or the FMM.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_vpm::lagrangian::vortices::lamb_oseen_vorticity;
use rust_vpm::lagrangian::vorticity::relative_l2;
use rust_vpm::scene::report::Accuracy;
use rust_vpm::scene::run::{build_scene, run_scene};
use rust_vpm::{
    vorticity_at, CouplingConfig, Diffusion, EvalOptions, Method, NoExternal, Particles, SceneConfig, Stepper, VpmError,
};
use std::f64::consts::PI;
use std::path::Path;

/// Velocities accurate far beyond the effects measured here.
fn precise() -> EvalOptions {
    EvalOptions { tol: 1e-12, gradient: false, method: Method::Auto }
}

/// Lamb–Oseen scene text with the given lattice spacing (σ = h), viscosity and duration.
fn lamb_oseen_scene(h: f64, nu: Option<f64>, dt: f64, t_end: f64) -> SceneConfig {
    let diffusion = nu.map_or(String::new(), |nu| format!("[diffusion]\nnu = {nu}\n"));
    let text = format!(
        "[time]\ndt = {dt}\nt_end = {t_end}\n[fmm]\ntol = 1e-10\n{diffusion}\
         [particles]\nspacing = {h}\nsigma = {h}\n\
         [[vortex]]\nkind = \"lamb-oseen\"\nx = 0.0\ny = 0.0\ngamma = 1.0\ncore_radius = 0.1\n"
    );
    SceneConfig::from_toml_str(&text, Path::new("lamb-oseen-test.toml")).unwrap()
}

// ---------------------------------------------------------------------------------------
// RK4 order (Eq. 7)
// ---------------------------------------------------------------------------------------

/// Two equal vortices, d = 1 apart, σ = d/50 (so the regularisation is e^(−1250) away from
/// a point-vortex pair) rotate rigidly at Ω = Γ/(πd²). After one revolution each is back
/// where it started; the RK4 position error must fall 16× per halving of Δt.
#[test]
fn rk4_converges_at_fourth_order_on_a_corotating_pair() {
    let (gamma, d) = (1.0, 1.0);
    let sigma = d / 50.0;
    let omega = gamma / (PI * d * d);
    let period = 2.0 * PI / omega;
    let errors: Vec<f64> = [24usize, 48, 96]
        .iter()
        .map(|&n| {
            let mut p =
                Particles::from_columns(vec![-0.5 * d, 0.5 * d], vec![0.0, 0.0], vec![gamma; 2], vec![sigma; 2])
                    .unwrap();
            let dt = period / n as f64;
            let mut st = Stepper::new(precise(), None).unwrap();
            for k in 0..n {
                st.step(&mut p, k as f64 * dt, dt, &NoExternal).unwrap();
            }
            (p.x[0] + 0.5 * d).hypot(p.y[0])
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("RK4 pair: errors after one revolution {errors:?}, observed orders {orders:?}");
    for q in &orders {
        assert!((3.5..=4.5).contains(q), "observed order {q} (errors {errors:?})");
    }
    // The error must be a discretisation error, far above round-off.
    assert!(errors[2] > 1e-12, "{errors:?}");
}

// ---------------------------------------------------------------------------------------
// PSE diffusion (Eq. 8)
// ---------------------------------------------------------------------------------------

/// RK4 of the strengths alone under PSE (particles held fixed): isolates the diffusion
/// operator from lattice distortion by convection.
fn diffuse_in_place(p: &mut Particles, d: &Diffusion, dt: f64, steps: usize) {
    let n = p.len();
    let mut stage = p.clone();
    let (mut k, mut acc) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..steps {
        acc.fill(0.0);
        stage.gamma.clone_from(&p.gamma);
        for (s, (w, c)) in [(1.0, 0.5), (2.0, 0.5), (2.0, 1.0), (1.0, 0.0)].into_iter().enumerate() {
            d.rate(&stage, &mut k).unwrap();
            for i in 0..n {
                acc[i] += w * k[i];
                if s < 3 {
                    stage.gamma[i] = p.gamma[i] + c * dt * k[i];
                }
            }
        }
        for (g, a) in p.gamma.iter_mut().zip(&acc) {
            *g += dt / 6.0 * a;
        }
    }
}

/// Probes on a polar grid around the origin out to `r_max`.
fn polar_probes(r_max: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut y) = (vec![0.0], vec![0.0]);
    for k in 1..=20 {
        for a in 0..12 {
            let (r, th) = (r_max * k as f64 / 20.0, 2.0 * PI * (a as f64 + 0.5 * (k % 2) as f64) / 12.0);
            x.push(r * th.cos());
            y.push(r * th.sin());
        }
    }
    (x, y)
}

/// Result of diffusing a lattice Lamb–Oseen vortex (Γ = 1, r_c = 0.1) on fixed particles.
struct PseRun {
    particles: usize,
    /// ω̂ relative L2 error against Lamb–Oseen with s² = r_c² + 2σ² + 4νt, and of the
    /// undiffused profile against the same.
    error: f64,
    error_off: f64,
    peak: f64,
    peak_exact: f64,
    circulation_drift: f64,
    /// (ΔA)/(4νΓt) − 1.
    angular_growth_error: f64,
}

fn pse_run(h: f64, sigma: f64, epsilon: f64, nu: f64, t: f64) -> PseRun {
    let mut cfg = lamb_oseen_scene(h, Some(nu), 0.005, t);
    cfg.particles.sigma = Some(sigma);
    let mut p = build_scene(&cfg).unwrap().particles;
    let d = Diffusion::new(nu, h * h, epsilon).unwrap();
    let (dt, steps) = cfg.time.schedule();
    let (g0, a0) = (p.total_circulation(), p.angular_impulse());
    diffuse_in_place(&mut p, &d, dt, steps);
    let s2 = 0.01 + 2.0 * sigma * sigma + 4.0 * nu * t;
    let (tx, ty) = polar_probes(3.0 * s2.sqrt());
    let w = vorticity_at(&p, &tx, &ty, 1e-12).unwrap();
    let at = |core2: f64| -> Vec<f64> {
        tx.iter().zip(&ty).map(|(x, y)| lamb_oseen_vorticity(1.0, core2, x * x + y * y)).collect()
    };
    let (exact, undiffused) = (at(s2), at(s2 - 4.0 * nu * t));
    let run = PseRun {
        particles: p.len(),
        error: relative_l2(&w, &exact).unwrap(),
        error_off: relative_l2(&undiffused, &exact).unwrap(),
        peak: w[0],
        peak_exact: exact[0],
        circulation_drift: (p.total_circulation() - g0) / g0,
        angular_growth_error: (p.angular_impulse() - a0) / (4.0 * nu * g0 * t) - 1.0,
    };
    println!(
        "PSE h = {h}, σ = {sigma}, ε = {epsilon:.4}: {} particles, ω̂ rel. L2 error {:.3e} (diffusion off: {:.3e}), \
         peak {:.5} vs {:.5}, circulation drift {:.2e}, angular impulse growth error {:.2e}",
        run.particles,
        run.error,
        run.error_off,
        run.peak,
        run.peak_exact,
        run.circulation_drift,
        run.angular_growth_error
    );
    run
}

/// PSE with the scenes' choice (σ = h, ε = √2σ) on fixed particles against the diffusing
/// Lamb–Oseen vortex: ω̂ within the stated 1.5% (the O(ε²) truncation of second-order
/// PSE), far better than no diffusion; circulation to round-off; ΔA = 4νΓt.
#[test]
fn pse_matches_diffusing_lamb_oseen() {
    let h = 0.02;
    let r = pse_run(h, h, std::f64::consts::SQRT_2 * h, 0.01, 0.1);
    assert!(r.error < 1.5e-2, "PSE error {}", r.error);
    assert!(
        r.error < 0.05 * r.error_off,
        "PSE error {} is not much smaller than no diffusion's {}",
        r.error,
        r.error_off
    );
    assert!((r.peak / r.peak_exact - 1.0).abs() < 2e-2, "peak {} vs {}", r.peak, r.peak_exact);
    assert!(r.circulation_drift.abs() < 1e-12, "circulation drift {}", r.circulation_drift);
    assert!(r.angular_growth_error.abs() < 1e-3, "angular impulse growth off by {}", r.angular_growth_error);
}

/// The PSE operator is second order in ε: with the blob field fixed (σ = 0.04, so the
/// exact solution is the same) and ε = √2h, halving h and ε must quarter the error.
#[test]
fn pse_error_is_second_order_in_epsilon() {
    let e: Vec<f64> =
        [0.04, 0.02].iter().map(|&h| pse_run(h, 0.04, std::f64::consts::SQRT_2 * h, 0.01, 0.1).error).collect();
    let order = (e[0] / e[1]).log2();
    println!("PSE observed order in ε: {order:.3} (errors {e:?})");
    assert!((1.7..=2.3).contains(&order), "PSE order {order}, errors {e:?}");
}

/// The whole pipeline (seeding, RK4 of convection and PSE together, report) on the
/// diffusing Lamb–Oseen vortex, against the same run without diffusion.
#[test]
fn coupled_convection_and_pse_follow_lamb_oseen_decay() {
    let with = run_scene(&lamb_oseen_scene(0.025, Some(5e-3), 0.02, 0.4), false).unwrap();
    let without = run_scene(&lamb_oseen_scene(0.025, None, 0.02, 0.4), false).unwrap();
    println!("{with}{without}");
    let Some(Accuracy::LambOseen {
        vorticity_error, velocity_error, peak, peak_exact, vorticity_error_undiffused, ..
    }) = with.accuracy
    else {
        panic!("no Lamb–Oseen check in {with:?}")
    };
    let Some(Accuracy::LambOseen { vorticity_error: inviscid_self_error, peak: inviscid_peak, .. }) = without.accuracy
    else {
        panic!("no Lamb–Oseen check in {without:?}")
    };
    // Stated tolerances: 4% in ω̂, 2% in û, 4% at the peak; measured 2.3%, 0.9%, 2.8%.
    assert!(vorticity_error < 0.04, "ω̂ error {vorticity_error}");
    assert!(velocity_error < 0.02, "û error {velocity_error}");
    assert!((peak / peak_exact - 1.0).abs() < 0.04, "peak {peak} vs {peak_exact}");
    // Without diffusion the peak stays (the inviscid run matches its own steady profile)
    // and misses the decayed one by ~40%.
    assert!(inviscid_self_error < 0.03, "inviscid run drifted from its steady profile: {inviscid_self_error}");
    assert!((inviscid_peak / peak_exact - 1.0) > 0.5, "{inviscid_peak} vs {peak_exact}");
    assert!(vorticity_error < 0.1 * vorticity_error_undiffused, "{vorticity_error} vs {vorticity_error_undiffused}");
    // Conservation during the coupled run.
    let dg = (with.end.circulation - with.start.circulation) / with.start.circulation;
    assert!(dg.abs() < 1e-12, "circulation drift {dg}");
    let growth =
        (with.end.angular_impulse - with.start.angular_impulse) / with.angular_impulse_growth_exact.unwrap() - 1.0;
    assert!(growth.abs() < 5e-3, "angular impulse growth off by {growth}");
}

// ---------------------------------------------------------------------------------------
// Conservation (inviscid)
// ---------------------------------------------------------------------------------------

/// A random-ish cloud with both signs of Γ and non-zero total.
fn random_cloud(n: usize, seed: u64) -> Particles {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::with_capacity(n);
    while p.len() < n {
        let (x, y): (f64, f64) = (rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        if x * x + y * y < 1.0 {
            p.push(x, y, rng.gen_range(-1.0..1.0) * 0.01 + 0.002, 0.1);
        }
    }
    p
}

/// Inviscid self-induced motion conserves Γ, the linear impulse Σ Γ (y, −x) and the
/// angular impulse Σ Γ |x|². RK4 keeps linear invariants exactly (up to round-off) and
/// the quadratic angular impulse to O(Δt⁴).
#[test]
fn inviscid_cloud_conserves_circulation_and_impulses() {
    let mut p = random_cloud(400, 7);
    let scale_i: f64 = (0..p.len()).map(|i| p.gamma[i].abs() * p.x[i].hypot(p.y[i])).sum();
    let scale_a: f64 = (0..p.len()).map(|i| p.gamma[i].abs() * (p.x[i].powi(2) + p.y[i].powi(2))).sum();
    let (g0, i0, a0) = (p.total_circulation(), p.linear_impulse(), p.angular_impulse());
    let mut st = Stepper::new(precise(), None).unwrap();
    let dt = 0.05;
    for k in 0..40 {
        st.step(&mut p, k as f64 * dt, dt, &NoExternal).unwrap();
    }
    let i1 = p.linear_impulse();
    let di = (i1[0] - i0[0]).hypot(i1[1] - i0[1]) / scale_i;
    let da = (p.angular_impulse() - a0) / scale_a;
    let dg = (p.total_circulation() - g0) / g0;
    // How far the cloud moved, so that conservation is not trivially satisfied.
    let moved = (0..p.len()).map(|i| (p.x[i] - random_cloud(400, 7).x[i]).abs()).fold(0.0, f64::max);
    println!("inviscid cloud, 40 steps: |ΔI|/Σ|Γ||x| = {di:.2e}, ΔA/Σ|Γ||x|² = {da:.2e}, ΔΓ/Γ = {dg:.2e}, max |Δx| = {moved:.3}");
    assert!(moved > 0.05, "the cloud barely moved ({moved})");
    assert_eq!(dg, 0.0, "inviscid strengths must not change");
    assert!(di < 1e-12, "linear impulse drift {di}");
    assert!(da.abs() < 1e-6, "angular impulse drift {da}");
}

// ---------------------------------------------------------------------------------------
// Determinism
// ---------------------------------------------------------------------------------------

/// A few coupled convection + PSE steps give bit-identical particles for 1 and 2 threads.
#[test]
fn identical_results_for_one_and_two_threads() {
    let cfg = lamb_oseen_scene(0.04, Some(5e-3), 0.02, 0.06);
    let mut start = build_scene(&cfg).unwrap().particles;
    let cloud = random_cloud(300, 3);
    for i in 0..cloud.len() {
        start.push(cloud.x[i], cloud.y[i], cloud.gamma[i], 0.04);
    }
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut p = start.clone();
            let d = Diffusion::for_lattice(5e-3, 0.04, 0.04).unwrap();
            let mut st = Stepper::new(EvalOptions::default(), Some(d)).unwrap();
            for k in 0..3 {
                st.step(&mut p, k as f64 * 0.02, 0.02, &NoExternal).unwrap();
            }
            p
        })
    };
    let (one, two) = (run(1), run(2));
    assert_ne!(one, start);
    assert_eq!(one, two, "results depend on the thread count");
}

// ---------------------------------------------------------------------------------------
// Scene files
// ---------------------------------------------------------------------------------------

const BASE: &str = "[time]\ndt = 0.01\nsteps = 10\n\n[particles]\nspacing = 0.02\nsigma = 0.02\n\n\
[[vortex]]\nkind = \"lamb-oseen\"\nx = 0.0\ny = 0.0\ngamma = 1.0\ncore_radius = 0.1\n";

fn config_error(text: &str) -> (usize, usize, String) {
    match SceneConfig::from_toml_str(text, Path::new("bad.toml")) {
        Err(VpmError::Config { path, line, column, message }) => {
            assert_eq!(path, Path::new("bad.toml"));
            (line, column, message)
        }
        other => panic!("expected a Config error, got {other:?}"),
    }
}

#[test]
fn shipped_scenes_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for name in ["lamb-oseen.toml", "corotating-pair.toml", "lamb-oseen-remeshed.toml"] {
        let cfg = SceneConfig::from_file(&dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = build_scene(&cfg).unwrap().particles.len();
        assert!(n > 100 && n < 3000, "{name}: {n} particles");
    }
    assert!(SceneConfig::from_toml_str(BASE, Path::new("base.toml")).is_ok());
}

/// `lamb-oseen-remeshed.toml` is the compressible vortex case's particles alone: the same
/// vortex, lattice, core, remeshing and free stream as the case's vpmProperties.toml, so
/// that what it measures is what the case's particles contribute.
#[test]
fn remeshed_scene_mirrors_the_compressible_vortex_case() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = SceneConfig::from_file(&root.join("scenes/lamb-oseen-remeshed.toml")).unwrap();
    let case = root.join("../cases/compressible-vortex/constant/vpmProperties.toml");
    let case = CouplingConfig::from_file(&case).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.particles.spacing, case.particles.spacing);
    assert_eq!(scene.particles.sigma(), case.particles.sigma());
    assert_eq!(scene.remesh.map(|r| r.rotation), Some(case.remesh.rotation));
    assert_eq!(scene.vortices, case.vortices);
    let (fs, fc) = (scene.free_stream.unwrap(), case.free_stream.unwrap());
    assert_eq!((fs.u, fs.v), (fc.u, fc.v));
    assert!(scene.diffusion.is_none() && !case.diffusion.enabled);
}

/// What the remeshed scene measures, and why the case changed its particles: over 50 r_c
/// the case's particles alone (0.2 r_c, a remesh per half radian) stay within 1.5 % of the
/// exact vortex (1.1 % measured), where the earlier ones (0.3 r_c, a remesh per radian)
/// drift past it (1.8 %).
#[test]
fn remeshed_scene_keeps_the_case_particles_accurate_over_fifty_core_radii() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenes/lamb-oseen-remeshed.toml")).unwrap();
    let error = |text: &str| {
        let cfg = SceneConfig::from_toml_str(text, Path::new("lamb-oseen-remeshed.toml")).unwrap();
        let r = run_scene(&cfg, false).unwrap();
        match r.accuracy {
            Some(Accuracy::LambOseen { vorticity_error, peak, peak_exact, .. }) => {
                (vorticity_error, peak / peak_exact - 1.0, r.remeshes)
            }
            other => panic!("expected a Lamb–Oseen check, got {other:?}"),
        }
    };
    let (now, peak, remeshes) = error(&text);
    assert!(now < 0.015 && peak.abs() < 0.02, "0.2 r_c: error {now}, peak {peak}");
    assert!(remeshes > 30, "{remeshes} remeshes");
    let before = text.replace("spacing = 0.02 ", "spacing = 0.03 ").replace("rotation = 0.5 ", "rotation = 1.0 ");
    assert_ne!(before, text);
    let (then, _, _) = error(&before);
    assert!(then > 0.015, "0.3 r_c: error {then}");
}

#[test]
fn unknown_key_is_reported_at_its_line_and_column() {
    let text = BASE.replace("sigma = 0.02", "sigma = 0.02\n   sigmaa = 0.03");
    let (line, column, message) = config_error(&text);
    assert_eq!((line, column), (8, 4), "{message}");
    assert!(message.contains("unknown field `sigmaa`"), "{message}");
    assert!(message.contains("expected one of"), "toml's list of keys is kept: {message}");
    assert!(message.contains("did you mean `sigma`?"), "{message}");
    let (line, column, message) = config_error(&BASE.replace("[particles]", "[partcles]"));
    assert_eq!((line, column), (5, 2), "{message}");
    assert!(message.contains("did you mean `particles`?"), "{message}");
}

#[test]
fn wrong_value_type_is_reported_at_the_value() {
    let (line, column, message) = config_error(&BASE.replace("steps = 10", "steps = \"ten\""));
    assert_eq!((line, column), (3, 9), "{message}");
    assert!(message.contains("invalid type"), "{message}");
    let (line, column, message) = config_error(&BASE.replace("steps = 10", "steps = 2.5"));
    assert_eq!((line, column), (3, 9), "{message}");
    assert!(message.contains("invalid type"), "{message}");
}

#[test]
fn out_of_range_values_name_the_key() {
    for (from, to, key, line, column) in [
        ("dt = 0.01", "dt = -0.01", "time.dt", 2, 6),
        ("steps = 10", "steps = 0", "time.steps", 3, 9),
        ("spacing = 0.02", "spacing = 0.0", "particles.spacing", 6, 11),
        ("gamma = 1.0", "gamma = 0.0", "vortex[0].gamma", 13, 9),
        ("[time]", "[fmm]\ntol = 1.5\n[time]", "fmm.tol", 2, 7),
        ("[time]", "[diffusion]\nnu = -1e-3\n[time]", "diffusion.nu", 2, 6),
        // PSE stability: dt ≤ 0.696·2σ²/ν = 0.557 s for ν = 1e-3 here.
        ("[time]\ndt = 0.01", "[diffusion]\nnu = 1e-3\n[time]\ndt = 0.6", "time.dt", 4, 6),
    ] {
        let text = BASE.replace(from, to);
        let (l, c, message) = config_error(&text);
        assert!(message.starts_with(&format!("{key}:")), "{to}: {message}");
        assert_eq!((l, c), (line, column), "{to}: {message}");
    }
}

#[test]
fn missing_keys_are_reported() {
    // Required by the model (a table vortex has none): named at the enclosing table.
    let (line, _, message) = config_error(&BASE.replace("gamma = 1.0\n", ""));
    assert!(message.starts_with("vortex[0]: missing `gamma`"), "{message}");
    assert_eq!(line, 9, "{message}");
    // Required by the schema: toml names the field.
    let (_, _, message) = config_error(&BASE.replace("dt = 0.01\n", ""));
    assert!(message.contains("missing field `dt`"), "{message}");
    // Required by the model: core_radius for lamb-oseen, one of steps/t_end.
    let (line, _, message) = config_error(&BASE.replace("core_radius = 0.1\n", ""));
    assert!(message.starts_with("vortex[0]: missing `core_radius`"), "{message}");
    assert_eq!(line, 9, "{message}");
    let (line, _, message) = config_error(&BASE.replace("steps = 10\n", ""));
    assert!(message.starts_with("time: missing `steps` or `t_end`"), "{message}");
    assert_eq!(line, 1, "{message}");
    let (_, _, message) = config_error(&BASE.replace("[[vortex]]", "[[vortexx]]"));
    assert!(message.contains("unknown field `vortexx`"), "{message}");
}
