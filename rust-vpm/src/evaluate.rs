//! The public evaluation entry point: velocity û (Eq. 9) and its gradient ∇û (Eq. 25)
//! induced by a particle set at arbitrary targets, by direct summation or the adaptive FMM,
//! chosen by a cost model.

use crate::direct::{self, Sources};
use crate::error::{Result, VpmError};
use crate::{fmm, Particles};
use nalgebra::Matrix2;
use rayon::prelude::*;
use std::time::Instant;

/// How to sum the Biot–Savart law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Pick direct summation or the FMM from the cost model ([`prefer_direct`]).
    #[default]
    Auto,
    /// O(N·M) direct summation.
    Direct,
    /// Adaptive fast multipole method.
    Fmm,
}

/// Options of one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct EvalOptions {
    /// Requested relative accuracy of the FMM (1e-15 ≤ tol < 1).
    pub tol: f64,
    /// Also compute the velocity gradient.
    pub gradient: bool,
    /// Summation method.
    pub method: Method,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions { tol: 1e-6, gradient: false, method: Method::Auto }
    }
}

impl EvalOptions {
    /// Check the tolerance range.
    pub fn validate(&self) -> Result<()> {
        if !(self.tol >= 1e-15 && self.tol < 1.0) {
            return Err(VpmError::InvalidOption {
                name: "tol",
                value: self.tol.to_string(),
                reason: "the FMM tolerance must lie in [1e-15, 1)".into(),
            });
        }
        Ok(())
    }
}

/// Velocity gradient components at each target (1/s).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Gradient {
    pub dudx: Vec<f64>,
    pub dudy: Vec<f64>,
    pub dvdx: Vec<f64>,
    pub dvdy: Vec<f64>,
}

/// Particle-induced velocity û (m/s) and optionally ∇û at each target.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Induced {
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub gradient: Option<Gradient>,
}

impl Induced {
    /// ∇û at target `i` as a matrix [[∂u/∂x, ∂u/∂y], [∂v/∂x, ∂v/∂y]], if computed.
    pub fn gradient_at(&self, i: usize) -> Option<Matrix2<f64>> {
        self.gradient.as_ref().map(|g| Matrix2::new(g.dudx[i], g.dudy[i], g.dvdx[i], g.dvdy[i]))
    }

    /// Split interleaved per-target values (see [`direct::components`]) into columns.
    pub(crate) fn from_interleaved(vals: &[f64], gradient: bool) -> Self {
        let nc = direct::components(gradient);
        let col = |c: usize| vals.par_chunks(nc).map(|t| t[c]).collect::<Vec<f64>>();
        Induced {
            u: col(0),
            v: col(1),
            gradient: gradient.then(|| Gradient { dudx: col(2), dudy: col(3), dvdx: col(4), dvdy: col(5) }),
        }
    }
}

/// Which path an evaluation took, and at what expansion order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodUsed {
    Direct,
    Fmm { order: usize },
}

/// Wall-clock seconds spent in each phase.
#[derive(Debug, Clone, Copy, Default)]
pub struct Timings {
    /// Building the quadtree and its interaction lists.
    pub tree: f64,
    /// Everything else: expansions, translations and near-field sums.
    pub evaluate: f64,
}

/// Result of [`induce`]: the field, how it was computed, and how long it took.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub induced: Induced,
    pub method: MethodUsed,
    pub timings: Timings,
}

/// Cost model: direct summation costs N·M kernel evaluations; the FMM costs about
/// `FMM_POINT_COST` kernel evaluations' worth per point (its near field of a few hundred
/// pairs per target at the default tolerance, plus tree and expansions: ~2 µs per point
/// against ~1e-8 s per kernel evaluation in `vpm bench`). Direct wins when
/// N·M < FMM_POINT_COST·(N + M), i.e. below ~600 particles interacting with themselves.
pub fn prefer_direct(n_sources: usize, n_targets: usize) -> bool {
    const FMM_POINT_COST: f64 = 300.0;
    (n_sources as f64) * (n_targets as f64) < FMM_POINT_COST * (n_sources + n_targets) as f64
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
        let vals = direct::direct_sum(&src, tx, ty, opts.gradient);
        let induced = Induced::from_interleaved(&vals, opts.gradient);
        return Ok(Evaluation {
            induced,
            method: MethodUsed::Direct,
            timings: Timings { tree: 0.0, evaluate: t0.elapsed().as_secs_f64() },
        });
    }
    fmm::evaluate(particles, tx, ty, opts)
}

/// [`induce`] for several strength sets of the same particles at the same targets, each
/// `(strengths, gradient)`; the FMM builds its tree once for all (see
/// [`fmm::evaluate_many`]). Strength sets must have one finite value per particle.
pub fn induce_many(
    particles: &Particles,
    strengths: &[(&[f64], bool)],
    tx: &[f64],
    ty: &[f64],
    tol: f64,
    method: Method,
) -> Result<Vec<Evaluation>> {
    EvalOptions { tol, gradient: false, method }.validate()?;
    particles.validate()?;
    validate_targets(tx, ty)?;
    for &(q, _) in strengths {
        if q.len() != particles.len() {
            return Err(VpmError::LengthMismatch { what: "strengths", got: q.len(), expected: particles.len() });
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(VpmError::InvalidParticle { index: i, field: "strength", value: q[i], reason: "not finite" });
        }
    }
    let use_direct = match method {
        Method::Direct => true,
        Method::Fmm => false,
        Method::Auto => prefer_direct(particles.len(), tx.len()),
    };
    if use_direct || particles.is_empty() || tx.is_empty() {
        return strengths
            .iter()
            .map(|&(q, gradient)| {
                let p = Particles { gamma: q.to_vec(), ..particles.clone() };
                induce(&p, tx, ty, &EvalOptions { tol, gradient, method: Method::Direct })
            })
            .collect();
    }
    let gradient = strengths.iter().any(|s| s.1);
    let params = fmm::FmmParams::for_tolerance(tol, gradient, particles.sigma_max());
    Ok(fmm::evaluate_many(particles, strengths, tx, ty, &params))
}

/// Self-induced velocity û_p of the particles (targets = particle positions).
pub fn induce_self(particles: &Particles, opts: &EvalOptions) -> Result<Evaluation> {
    induce(particles, &particles.x, &particles.y, opts)
}
