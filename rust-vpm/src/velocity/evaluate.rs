//! The public evaluation entry point: velocity û (Eq. 9) and its gradient ∇û (Eq. 25)
//! induced by a particle set at arbitrary targets, by direct summation or the adaptive FMM,
//! chosen by a cost model.

use crate::error::{Result, VpmError};
use crate::particles::Particles;
use crate::velocity::direct::{self, Sources};
use crate::velocity::fmm;
pub use crate::velocity::fmm::strength::Strength;
use crate::velocity::kernel;
use crate::velocity::options::{EvalOptions, Method};
use crate::velocity::rate::{self, RateSources};
use crate::velocity::result::{Evaluation, Induced, MethodUsed, Timings};
use std::time::Instant;

/// Cost model: direct summation costs N·M kernel evaluations; the FMM costs about
/// `FMM_SOURCE_COST` kernel evaluations' worth per source (tree, P2M, the near field of a
/// few hundred pairs at the default tolerance) and `FMM_TARGET_COST` per target (far
/// targets take one expansion each, eight to a vectorised block: `fmm/far_targets.rs`).
/// Direct wins when N·M < FMM_SOURCE_COST·N + FMM_TARGET_COST·M: below ~700 particles
/// acting on themselves, and below ~150 sources acting on many more targets. The constants
/// come from the convected-vortex scene's own evaluations (2026-12-25, its `./Allrun --only
/// vpm-h0.1` with `[fmm] method` "direct" and "fmm" at 291 particles): on themselves (the
/// advance) the FMM took 2.4× direct's time, on the 28,000 mesh points (the face sources)
/// 0.54×. One cost per point for both (300, the model before) sent 291 particles on 28,000
/// points to direct summation at twice the FMM's time.
pub fn prefer_direct(n_sources: usize, n_targets: usize) -> bool {
    const FMM_SOURCE_COST: f64 = 550.0;
    const FMM_TARGET_COST: f64 = 150.0;
    (n_sources as f64) * (n_targets as f64)
        < FMM_SOURCE_COST * n_sources as f64 + FMM_TARGET_COST * n_targets as f64
}

/// Check target coordinates, naming the first bad one.
pub fn validate_targets(tx: &[f64], ty: &[f64]) -> Result<()> {
    if tx.len() != ty.len() {
        return Err(VpmError::LengthMismatch { what: "target y", got: ty.len(), expected: tx.len() });
    }
    for (i, (&x, &y)) in tx.iter().zip(ty).enumerate() {
        for (field, value) in [("x", x), ("y", y)] {
            if !value.is_finite() {
                return Err(VpmError::InvalidTarget { index: i, field, value });
            }
        }
    }
    Ok(())
}

/// Velocity û (and ∇û) induced by `particles` at targets (tx, ty) (Eq. 9, Eq. 25).
/// Targets may coincide with particles; the regularized kernel is then finite.
pub fn induce(particles: &Particles, tx: &[f64], ty: &[f64], opts: &EvalOptions) -> Result<Evaluation> {
    opts.validate()?;
    particles.validate()?;
    validate_targets(tx, ty)?;
    let use_direct = match opts.method {
        Method::Direct => true,
        Method::Fmm => false,
        Method::Auto => prefer_direct(particles.len(), tx.len()),
    };
    if use_direct || particles.is_empty() || tx.is_empty() {
        let t0 = Instant::now();
        let src = Sources::from_particles(particles);
        // Exact when asked for; to the tolerance (the point kernel beyond the Gaussian's
        // reach, as the FMM) when the cost model chose it
        let vals = if opts.method == Method::Direct {
            direct::direct_sum(&src, tx, ty, opts.gradient)
        } else {
            let r_cut = kernel::gaussian_cutoff_radius(particles.sigma_max(), opts.tol, opts.gradient);
            direct::direct_sum_split(&src, tx, ty, opts.gradient, r_cut)
        };
        let induced = Induced::from_interleaved(&vals, opts.gradient);
        return Ok(Evaluation {
            induced,
            method: MethodUsed::Direct,
            timings: Timings { tree: 0.0, evaluate: t0.elapsed().as_secs_f64() },
        });
    }
    fmm::evaluate(particles, tx, ty, opts)
}

/// [`induce`] for several strength sets of the same particles at the same targets (fields
/// of other strengths, or ∂û/∂t by the chain rule, see [`Strength`]); the FMM builds its
/// tree once for all (see [`fmm::evaluate_many`]). Every column of a set must have one
/// finite value per particle.
pub fn induce_many(
    particles: &Particles,
    strengths: &[Strength],
    tx: &[f64],
    ty: &[f64],
    tol: f64,
    method: Method,
) -> Result<Vec<Evaluation>> {
    EvalOptions { tol, gradient: false, method }.validate()?;
    particles.validate()?;
    validate_targets(tx, ty)?;
    for set in strengths {
        for (what, q) in set.columns() {
            if q.len() != particles.len() {
                return Err(VpmError::LengthMismatch { what, got: q.len(), expected: particles.len() });
            }
            if let Some(i) = q.iter().position(|v| !v.is_finite()) {
                return Err(VpmError::InvalidParticle { index: i, field: what, value: q[i], reason: "not finite" });
            }
        }
    }
    let use_direct = match method {
        Method::Direct => true,
        Method::Fmm => false,
        Method::Auto => prefer_direct(particles.len(), tx.len()),
    };
    if use_direct || particles.is_empty() || tx.is_empty() {
        return strengths.iter().map(|set| direct_set(particles, set, tx, ty)).collect();
    }
    let gradient = strengths.iter().any(|s| !matches!(s, Strength::Field { gradient: false, .. }));
    let params = fmm::FmmParams::for_tolerance(tol, gradient, particles.sigma_max());
    Ok(fmm::evaluate_many(particles, strengths, tx, ty, &params))
}

/// One strength set by direct summation.
fn direct_set(particles: &Particles, set: &Strength, tx: &[f64], ty: &[f64]) -> Result<Evaluation> {
    let t0 = Instant::now();
    let (vals, gradient) = match *set {
        Strength::Field { gamma, gradient } => {
            let src = Sources {
                k: gamma.iter().map(|g| g * kernel::INV_2PI).collect(),
                ..Sources::from_particles(particles)
            };
            (direct::direct_sum(&src, tx, ty, gradient), gradient)
        }
        Strength::Rate { dgamma, u, v, gamma } => {
            let p = Particles { gamma: gamma.to_vec(), ..particles.clone() };
            (rate::direct_rate_sum(&RateSources::new(&p, dgamma, u, v, None), tx, ty), false)
        }
    };
    Ok(Evaluation {
        induced: Induced::from_interleaved(&vals, gradient),
        method: MethodUsed::Direct,
        timings: Timings { tree: 0.0, evaluate: t0.elapsed().as_secs_f64() },
    })
}

/// Self-induced velocity û_p of the particles (targets = particle positions).
pub fn induce_self(particles: &Particles, opts: &EvalOptions) -> Result<Evaluation> {
    induce(particles, &particles.x, &particles.y, opts)
}
