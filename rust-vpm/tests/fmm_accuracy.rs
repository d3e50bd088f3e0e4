//! FMM against direct summation of the regularized kernel (Eq. 9) on the distributions
//! the coupled solver meets: uniform, clustered blobs, a seeding line, a dense cluster
//! inside a sparse field, and degenerate sets; velocity and gradient at tolerances
//! 1e-3, 1e-6 and 1e-10. The achieved relative L2 error must not exceed the tolerance.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_vpm::velocity::direct::{direct_sum, Sources};
use rust_vpm::velocity::evaluate::Strength;
use rust_vpm::velocity::rate::{direct_rate_sum, RateSources};
use rust_vpm::{induce, EvalOptions, Method, MethodUsed, Particles};

const TOLS: [f64; 3] = [1e-3, 1e-6, 1e-10];

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Mixed-sign strengths so that velocities partly cancel, the harder case for a
/// relative error.
fn with_strengths(x: Vec<f64>, y: Vec<f64>, sigma: f64, seed: u64) -> Particles {
    let mut r = rng(seed);
    let n = x.len();
    let gamma = (0..n).map(|_| r.gen_range(-1.0..1.0)).collect();
    Particles::from_columns(x, y, gamma, vec![sigma; n]).unwrap()
}

fn uniform(n: usize, seed: u64) -> Particles {
    let mut r = rng(seed);
    let x = (0..n).map(|_| r.gen::<f64>()).collect();
    let y = (0..n).map(|_| r.gen::<f64>()).collect();
    with_strengths(x, y, 1.0 / (n as f64).sqrt(), seed + 1)
}

fn blobs(n: usize, seed: u64) -> Particles {
    let mut r = rng(seed);
    let centres = [(0.2, 0.3, 0.05), (0.7, 0.8, 0.02), (0.6, 0.2, 0.1), (0.1, 0.9, 0.01)];
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..n {
        let (cx, cy, s) = centres[i % centres.len()];
        // Box–Muller normal deviates.
        let (u1, u2): (f64, f64) = (r.gen_range(1e-12..1.0), r.gen());
        let rad = (-2.0 * u1.ln()).sqrt() * s;
        x.push(cx + rad * (2.0 * std::f64::consts::PI * u2).cos());
        y.push(cy + rad * (2.0 * std::f64::consts::PI * u2).sin());
    }
    with_strengths(x, y, 0.002, seed + 1)
}

/// A seeding line (Eqs. 26–28): particles spaced h along x = 0.5 in a few columns,
/// σ = h/β with β = 0.5.
fn seeding_line(n: usize, seed: u64) -> Particles {
    let cols = 4;
    let rows = n / cols;
    let h = 1.0 / rows as f64;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for c in 0..cols {
        for k in 0..rows {
            x.push(0.5 + c as f64 * h);
            y.push(k as f64 * h);
        }
    }
    with_strengths(x, y, h / 0.5, seed)
}

/// A dense cluster (90% of the points in a 1e-3-wide square) inside a sparse field.
fn adaptive(n: usize, seed: u64) -> Particles {
    let mut r = rng(seed);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..n {
        if i % 10 == 0 {
            x.push(r.gen::<f64>());
            y.push(r.gen::<f64>());
        } else {
            x.push(0.4 + 1e-3 * r.gen::<f64>());
            y.push(0.7 + 1e-3 * r.gen::<f64>());
        }
    }
    // Cores follow the dense spacing; the sparse particles are then point-like.
    with_strengths(x, y, 1e-3 / ((0.9 * n as f64).sqrt()), seed + 1)
}

fn rel_l2(got: &[&[f64]], want: &[&[f64]]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (g, w) in got.iter().zip(want) {
        for (a, b) in g.iter().zip(w.iter()) {
            num += (a - b) * (a - b);
            den += b * b;
        }
    }
    if den == 0.0 {
        num.sqrt()
    } else {
        (num / den).sqrt()
    }
}

/// Run the FMM at every tolerance, with and without gradient, against direct summation.
fn check(name: &str, p: &Particles, tx: &[f64], ty: &[f64]) {
    let reference = direct_sum(&Sources::from_particles(p), tx, ty, true);
    let col = |c: usize| reference.iter().skip(c).step_by(6).copied().collect::<Vec<f64>>();
    let (u, v) = (col(0), col(1));
    let grad: Vec<Vec<f64>> = (2..6).map(col).collect();
    for &tol in &TOLS {
        for gradient in [false, true] {
            let e = induce(p, tx, ty, &EvalOptions { tol, gradient, method: Method::Fmm }).unwrap();
            let ev = rel_l2(&[&e.induced.u, &e.induced.v], &[&u, &v]);
            assert!(ev <= tol, "{name}: velocity error {ev:e} > tol {tol:e} (gradient {gradient})");
            if gradient {
                let g = e.induced.gradient.as_ref().unwrap();
                let eg = rel_l2(&[&g.dudx, &g.dudy, &g.dvdx, &g.dvdy], &[&grad[0], &grad[1], &grad[2], &grad[3]]);
                assert!(eg <= tol, "{name}: gradient error {eg:e} > tol {tol:e}");
                eprintln!("{name:>12} tol {tol:e}: velocity {ev:.2e}, gradient {eg:.2e}, {:?}", e.method);
            }
            if p.len() > 1000 {
                assert!(matches!(e.method, MethodUsed::Fmm { .. }));
            }
        }
    }
}

#[test]
fn uniform_particles_on_themselves() {
    let p = uniform(20_000, 1);
    check("uniform", &p, &p.x, &p.y);
}

#[test]
fn uniform_particles_to_separate_targets() {
    let p = uniform(5_000, 2);
    let t = uniform(30_000, 3);
    check("uniform->T", &p, &t.x, &t.y);
}

#[test]
fn clustered_blobs() {
    let p = blobs(20_000, 4);
    check("blobs", &p, &p.x, &p.y);
}

#[test]
fn seeding_line_particles() {
    let p = seeding_line(8_000, 5);
    // Targets on a grid over the line, as CFD cell centres would be.
    let (mut tx, mut ty) = (Vec::new(), Vec::new());
    for i in 0..100 {
        for j in 0..100 {
            tx.push(0.3 + 0.5 * i as f64 / 100.0);
            ty.push(j as f64 / 100.0);
        }
    }
    check("line", &p, &tx, &ty);
}

#[test]
fn dense_cluster_in_sparse_field() {
    let p = adaptive(20_000, 6);
    check("adaptive", &p, &p.x, &p.y);
}

#[test]
fn degenerate_sets() {
    // Coincident particles: the regularized kernel is finite, so is the FMM.
    let n = 500;
    let p = with_strengths(vec![0.3; n], vec![0.4; n], 0.01, 7);
    let t = uniform(3_000, 8);
    check("coincident", &p, &t.x, &t.y);
    // Half of the particles coincident, half spread: the tree must still terminate.
    let mut q = uniform(3_000, 9);
    for i in 0..1500 {
        q.x[i] = 0.5;
        q.y[i] = 0.5;
    }
    check("half-coinc.", &q, &q.x, &q.y);
    // One particle.
    let one = Particles::from_columns(vec![0.1], vec![0.2], vec![1.0], vec![0.05]).unwrap();
    check("single", &one, &t.x, &t.y);
    // No particles: zero velocity everywhere. No targets: empty result.
    let none = Particles::new();
    let e = induce(&none, &t.x, &t.y, &EvalOptions { tol: 1e-6, gradient: true, method: Method::Fmm }).unwrap();
    assert!(e.induced.u.iter().chain(&e.induced.v).all(|&x| x == 0.0) && e.induced.u.len() == t.len());
    let e = induce(&q, &[], &[], &EvalOptions { tol: 1e-6, gradient: true, method: Method::Fmm }).unwrap();
    assert!(e.induced.u.is_empty());
}

/// A compact vortex on a large mesh, the coupled solvers' case: most targets take the
/// single multipole of the whole cloud, the rest the tree; both must meet the tolerance,
/// pointwise too (the far field is small, so an L2 over all targets could hide it).
#[test]
fn compact_cloud_on_a_large_mesh() {
    let mut r = rng(11);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    while x.len() < 1500 {
        let (a, b): (f64, f64) = (r.gen_range(-0.4..0.4), r.gen_range(-0.4..0.4));
        if a * a + b * b < 0.16 {
            x.push(a);
            y.push(b);
        }
    }
    let p = with_strengths(x, y, 0.02, 12);
    let (tx, ty): (Vec<f64>, Vec<f64>) = (0..300)
        .flat_map(|i| (0..80).map(move |j| (-2.0 + (i as f64 + 0.5) / 30.0, -2.0 + (j as f64 + 0.5) / 20.0)))
        .unzip();
    check("cloud->mesh", &p, &tx, &ty);
    let reference = direct_sum(&Sources::from_particles(&p), &tx, &ty, true);
    let scale = reference.chunks(6).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
    let q: Vec<f64> = p.gamma.iter().map(|g| 0.5 * g).collect();
    // The rate set (∂û/∂t by the chain rule) of particles moving with the free stream
    // and spinning, their circulation changing: against its direct sum.
    let n = p.len();
    let dgamma: Vec<f64> = (0..n).map(|j| (j as f64 * 0.37).sin()).collect();
    let up: Vec<f64> = (0..n).map(|j| 1.0 - 3.0 * p.y[j]).collect();
    let vp: Vec<f64> = (0..n).map(|j| 3.0 * p.x[j]).collect();
    let sets = [
        Strength::Field { gamma: &p.gamma, gradient: true },
        Strength::Field { gamma: &q, gradient: false },
        Strength::Rate { gamma: &p.gamma, dgamma: &dgamma, u: &up, v: &vp },
    ];
    let evs = rust_vpm::velocity::evaluate::induce_many(&p, &sets, &tx, &ty, 1e-6, Method::Fmm).unwrap();
    let rate = direct_rate_sum(&RateSources::new(&p, &dgamma, &up, &vp, None), &tx, &ty);
    let rate_scale = rate.chunks(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max);
    for k in 0..tx.len() {
        let (u, v) = (reference[6 * k], reference[6 * k + 1]);
        let e0 = (evs[0].induced.u[k] - u).hypot(evs[0].induced.v[k] - v);
        let e1 = (evs[1].induced.u[k] - 0.5 * u).hypot(evs[1].induced.v[k] - 0.5 * v);
        assert!(e0 <= 1e-6 * scale && e1 <= 1e-6 * scale, "target {k}: errors {e0:e}, {e1:e} of max |u| {scale:e}");
        let e2 = (evs[2].induced.u[k] - rate[2 * k]).hypot(evs[2].induced.v[k] - rate[2 * k + 1]);
        assert!(e2 <= 1e-6 * rate_scale, "target {k}: rate error {e2:e} of max |du/dt| {rate_scale:e}");
    }
}
