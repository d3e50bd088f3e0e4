//! Properties of the FMM beyond its average accuracy: no jump across box boundaries, and
//! bit-identical results for any thread count.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_vpm::velocity::direct::{direct_sum, Sources};
use rust_vpm::velocity::fmm::{evaluate_with, FmmParams};
use rust_vpm::{induce, EvalOptions, Method, Particles};

fn uniform(n: usize, seed: u64) -> Particles {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::new();
    for _ in 0..n {
        p.push(r.gen(), r.gen(), r.gen_range(-1.0..1.0), 1.0 / (n as f64).sqrt());
    }
    p
}

/// Targets every 2e-5 along a line that crosses hundreds of box boundaries; the FMM
/// error must stay below tol × rms(u) at every single point, so any jump between
/// neighbouring targets is below twice that. The same test with the regularization rule
/// switched off (r_cut = 0: the Gaussian core ignored in the far field, as codes that only
/// regularize the near field do) must fail, showing the test can see the defect.
#[test]
fn no_jump_across_box_boundaries() {
    let p = uniform(20_000, 11);
    let m = 50_001;
    let tx: Vec<f64> = (0..m).map(|i| i as f64 / (m - 1) as f64).collect();
    let ty = vec![0.5013; m];
    let reference = direct_sum(&Sources::from_particles(&p), &tx, &ty, false);
    let rms = (reference.iter().map(|v| v * v).sum::<f64>() / m as f64).sqrt();
    let max_err = |e: &rust_vpm::Evaluation| -> f64 {
        (0..m)
            .map(|i| (e.induced.u[i] - reference[2 * i]).hypot(e.induced.v[i] - reference[2 * i + 1]))
            .fold(0.0, f64::max)
            / rms
    };
    let max_step = |u: &[f64]| u.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    for tol in [1e-3, 1e-6, 1e-10] {
        let e = induce(&p, &tx, &ty, &EvalOptions { tol, gradient: false, method: Method::Fmm }).unwrap();
        let err = max_err(&e);
        assert!(err <= tol, "tol {tol:e}: pointwise error {err:e} × rms");
        // The FMM's largest step between neighbours matches the exact field's.
        let exact_u: Vec<f64> = reference.iter().step_by(2).copied().collect();
        assert!((max_step(&e.induced.u) - max_step(&exact_u)).abs() <= 2.0 * tol * rms);
    }
    let tol = 1e-6;
    let mut broken = FmmParams::for_tolerance(tol, false, p.sigma_max());
    broken.r_cut = 0.0;
    let e = evaluate_with(&p, &tx, &ty, false, &broken);
    let err = max_err(&e);
    assert!(err > 100.0 * tol, "without the rule the error {err:e} should be far above tol");
}

#[test]
fn identical_results_for_one_and_two_threads() {
    let p = uniform(30_000, 12);
    let t = uniform(20_000, 13);
    for method in [Method::Fmm, Method::Direct] {
        let n = if method == Method::Direct { 3_000 } else { p.len() };
        let q =
            Particles::from_columns(p.x[..n].to_vec(), p.y[..n].to_vec(), p.gamma[..n].to_vec(), p.sigma[..n].to_vec())
                .unwrap();
        let run =
            |threads: usize| {
                rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
                    induce(&q, &t.x, &t.y, &EvalOptions { tol: 1e-6, gradient: true, method }).unwrap().induced
                })
            };
        let (one, two) = (run(1), run(2));
        assert!(one == two, "{method:?}: results differ between 1 and 2 threads");
    }
}
