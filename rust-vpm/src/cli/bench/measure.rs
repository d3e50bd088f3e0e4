//! Timing `induce` and measuring its error on the sample of targets.

use crate::cli::bench::cases::Case;
use rust_vpm::bench as b;
use rust_vpm::{induce, EvalOptions, Induced, MethodUsed, Particles, Result, VpmError};
use std::time::Instant;

pub fn opt_err(name: &'static str, value: impl ToString, reason: impl Into<String>) -> VpmError {
    VpmError::InvalidOption { name, value: value.to_string(), reason: reason.into() }
}

pub fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| opt_err("threads", threads, e.to_string()))
}

/// Separate target coordinates (x, y).
pub type Targets = Option<(Vec<f64>, Vec<f64>)>;

/// The inputs of a case: particles and, unless particle–particle, separate targets.
pub fn case_inputs(case: Case, seed: u64) -> (Particles, Targets) {
    let p = b::uniform_particles(case.n, seed);
    let t = (!case.self_targets).then(|| b::uniform_points(case.m, seed));
    (p, t)
}

/// The values of `induced` at the sample indices: u, v and the gradient columns.
pub struct Sampled {
    vel: [Vec<f64>; 2],
    grad: Option<[Vec<f64>; 4]>,
}

pub fn sample_of(ind: &Induced, idx: &[usize]) -> Sampled {
    let g = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    Sampled {
        vel: [g(&ind.u), g(&ind.v)],
        grad: ind.gradient.as_ref().map(|gr| [g(&gr.dudx), g(&gr.dudy), g(&gr.dvdx), g(&gr.dvdy)]),
    }
}

pub fn errors(s: &Sampled, reference: &b::Field6) -> (f64, Option<f64>) {
    let grad = s.grad.as_ref().map(|g| [&g[0][..], &g[1][..], &g[2][..], &g[3][..]]);
    b::field_errors([&s.vel[0], &s.vel[1]], grad, reference)
}

pub struct Timed {
    pub method: MethodUsed,
    pub tree: f64,
    pub evaluate: f64,
    pub total: f64,
    pub sampled: Sampled,
}

/// Run `induce` `repeats` times in `pool`; the phase times are those of the median run.
pub fn time_induce(
    pool: &rayon::ThreadPool,
    p: &Particles,
    tx: &[f64],
    ty: &[f64],
    opts: &EvalOptions,
    repeats: usize,
    idx: &[usize],
) -> Result<Timed> {
    let mut runs = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        drop(last.take()); // free the previous output first
        let t0 = Instant::now();
        let ev = pool.install(|| induce(p, tx, ty, opts))?;
        let total = t0.elapsed().as_secs_f64();
        runs.push((total, ev.timings.tree, ev.timings.evaluate, ev.method));
        last = Some(sample_of(&ev.induced, idx));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let totals: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let mid = runs[(runs.len() - 1) / 2];
    Ok(Timed {
        method: mid.3,
        tree: mid.1,
        evaluate: mid.2,
        total: b::median(&totals),
        sampled: last.expect("at least one run"),
    })
}
