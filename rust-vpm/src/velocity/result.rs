//! What an evaluation returns: û (m/s) and ∇û (1/s) at the targets (Eqs. 9, 25), the path
//! it took and how long it took.

use crate::velocity::direct;
use nalgebra::Matrix2;
use rayon::prelude::*;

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

/// Result of [`crate::velocity::evaluate::induce`]: the field, how it was computed, and how
/// long it took.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub induced: Induced,
    pub method: MethodUsed,
    pub timings: Timings,
}
