//! The strength sets one FMM evaluation carries through the same tree: the field of the
//! particles (or of other strengths on them), and ∂û/∂t at fixed points as they move
//! (`velocity::rate`), whose expansions are the time derivatives of the field's.

use crate::velocity::direct::Sources;
use crate::velocity::fmm::expansions as ex;
use crate::velocity::kernel;
use crate::velocity::rate::RateSources;
use num_complex::Complex64 as C64;
use std::ops::Range;

/// One strength set of an evaluation (see [`super::evaluate_many`]).
#[derive(Debug, Clone, Copy)]
pub enum Strength<'a> {
    /// û, and ∇û with `gradient`, of the particles carrying `gamma` (m²/s) in place of
    /// their circulation.
    Field { gamma: &'a [f64], gradient: bool },
    /// ∂û/∂t at fixed points (Eqs. 20–22): the particles of circulation `gamma` (m²/s)
    /// moving at (`u`, `v`) (m/s) while their circulation changes at `dgamma` (m²/s²).
    /// Its evaluation's u, v are ∂û/∂t, ∂v̂/∂t (m/s²); no gradient.
    Rate { gamma: &'a [f64], dgamma: &'a [f64], u: &'a [f64], v: &'a [f64] },
}

impl<'a> Strength<'a> {
    /// Does the set's evaluation include ∇?
    pub fn gradient(&self) -> bool {
        matches!(self, Strength::Field { gradient: true, .. })
    }

    /// The per-particle columns the set reads, with their names (for validation).
    pub fn columns(&self) -> Vec<(&'static str, &'a [f64])> {
        match *self {
            Strength::Field { gamma, .. } => vec![("strength", gamma)],
            Strength::Rate { gamma, dgamma, u, v } => {
                vec![("strength", gamma), ("strength rate", dgamma), ("particle u", u), ("particle v", v)]
            }
        }
    }

    /// The set's columns in the tree's source order.
    pub(super) fn sorted(&self, order: &[u32]) -> Sorted {
        let pick = |c: &[f64]| order.iter().map(|&i| c[i as usize]).collect::<Vec<f64>>();
        match *self {
            Strength::Field { gamma, .. } => Sorted::Field(pick(gamma)),
            Strength::Rate { gamma, dgamma, u, v } => {
                Sorted::Rate { gamma: pick(gamma), dgamma: pick(dgamma), u: pick(u), v: pick(v) }
            }
        }
    }

    /// P2M of all particles (x, y) about (cx, cy) with scale ρ.
    pub(super) fn p2m(&self, x: &[f64], y: &[f64], cx: f64, cy: f64, rho: f64, m: &mut [C64]) {
        match *self {
            Strength::Field { gamma, .. } => ex::p2m(x, y, gamma, cx, cy, rho, m),
            Strength::Rate { gamma, dgamma, u, v } => ex::p2m_rate(x, y, gamma, dgamma, u, v, cx, cy, rho, m),
        }
    }
}

/// A strength set's columns in the tree's source order.
pub(super) enum Sorted {
    Field(Vec<f64>),
    Rate { gamma: Vec<f64>, dgamma: Vec<f64>, u: Vec<f64>, v: Vec<f64> },
}

impl Sorted {
    /// P2M of the sorted sources `r` (at x, y, the tree's sorted positions).
    pub(super) fn p2m(&self, r: Range<usize>, x: &[f64], y: &[f64], cx: f64, cy: f64, rho: f64, m: &mut [C64]) {
        let (x, y) = (&x[r.clone()], &y[r.clone()]);
        match self {
            Sorted::Field(g) => ex::p2m(x, y, &g[r], cx, cy, rho, m),
            Sorted::Rate { gamma, dgamma, u, v } => {
                ex::p2m_rate(x, y, &gamma[r.clone()], &dgamma[r.clone()], &u[r.clone()], &v[r], cx, cy, rho, m)
            }
        }
    }

    /// P2L of the sorted sources `r`.
    pub(super) fn p2l(&self, r: Range<usize>, x: &[f64], y: &[f64], cx: f64, cy: f64, rho: f64, l: &mut [C64]) {
        let (x, y) = (&x[r.clone()], &y[r.clone()]);
        match self {
            Sorted::Field(g) => ex::p2l(x, y, &g[r], cx, cy, rho, l),
            Sorted::Rate { gamma, dgamma, u, v } => {
                ex::p2l_rate(x, y, &gamma[r.clone()], &dgamma[r.clone()], &u[r.clone()], &v[r], cx, cy, rho, l)
            }
        }
    }

    /// The near-field sources of the leaf pass, with the cores `a` = 1/(2σ²) in tree order.
    pub(super) fn leaf_sources(&self, x: &[f64], y: &[f64], a: &[f64]) -> LeafSources {
        let k = |g: &[f64]| g.iter().map(|g| g * kernel::INV_2PI).collect::<Vec<f64>>();
        match self {
            Sorted::Field(g) => LeafSources::Field(Sources { x: x.to_vec(), y: y.to_vec(), k: k(g), a: a.to_vec() }),
            Sorted::Rate { gamma, dgamma, u, v } => LeafSources::Rate(RateSources {
                x: x.to_vec(),
                y: y.to_vec(),
                k: k(gamma),
                a: a.to_vec(),
                kdot: k(dgamma),
                u: u.clone(),
                v: v.clone(),
            }),
        }
    }
}

/// The sources of a leaf pass in tree order, by kind of set.
pub(super) enum LeafSources {
    Field(Sources),
    Rate(RateSources),
}
