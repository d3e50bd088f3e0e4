//! The adaptive fast multipole evaluation of û and ∇û (Eqs. 9, 16–19, 25), after
//! Carrier, Greengard & Rokhlin (1988), with the regularization rule of [`lists`].
//! The passes are named after the operations they apply ([`expansions`]):
//!
//! 1. Build the quadtree over sources and targets ([`tree`]) and its interaction lists
//!    ([`lists`]) (timed as "tree").
//! 2. [`upward`]: P2M at leaves, M2M to parents (Eqs. 16, 18).
//! 3. [`downward`]: every box's local expansion is its parent's (L2L) plus its far V
//!    pairs (M2L) and far X pairs (P2L).
//! 4. [`leaves`]: L2P and the W pairs (M2P) for the far field; P2P over the direct list —
//!    adjacent leaves and every pair inside the Gaussian's reach — by the regularized
//!    kernel. Far pairs too small to pay for their expansion are moved to a cheaper
//!    operation (P2L, M2P or direct) by the lists' cost choice.
//!
//! Targets far from the whole particle cloud skip the tree and take one multipole of all
//! particles ([`far_targets`]).
//!
//! Each box's expansion is gathered from its children, parent and lists in a fixed
//! order, so results are bit-identical for any thread count.

pub mod downward;
pub mod expansions;
pub mod far_targets;
pub mod leaves;
pub mod lists;
pub mod strength;
pub mod tree;
pub mod upward;

use crate::error::Result;
use crate::particles::Particles;
use crate::velocity::direct;
use crate::velocity::fmm::expansions::{self as ex, Binomials};
use crate::velocity::fmm::far_targets::FarCloud;
use crate::velocity::fmm::strength::Strength;
use crate::velocity::fmm::tree::Tree;
use crate::velocity::kernel;
use crate::velocity::options::EvalOptions;
use crate::velocity::result::{Evaluation, Induced, MethodUsed, Timings};
use rayon::prelude::*;
use std::time::Instant;

/// A box is split while it holds more than this many points (sources plus targets).
pub const LEAF_CAPACITY: usize = 64;

/// Parameters of one FMM evaluation, normally derived from the tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FmmParams {
    /// Expansion order p (terms of Eqs. 16, 25).
    pub order: usize,
    /// Pairs closer than this (m) are summed with the regularized kernel.
    pub r_cut: f64,
    /// Split boxes holding more points than this.
    pub leaf_capacity: usize,
}

impl FmmParams {
    /// The parameters meeting relative tolerance `tol` for particles of largest core
    /// `sigma_max`: the order from [`ex::order_for_tolerance`] and the cutoff from
    /// [`kernel::gaussian_cutoff_radius`].
    pub fn for_tolerance(tol: f64, gradient: bool, sigma_max: f64) -> Self {
        FmmParams {
            order: ex::order_for_tolerance(tol, gradient),
            r_cut: kernel::gaussian_cutoff_radius(sigma_max, tol, gradient),
            leaf_capacity: LEAF_CAPACITY,
        }
    }
}

/// Evaluate with the FMM. Inputs are assumed validated by [`crate::velocity::evaluate::induce`].
pub fn evaluate(particles: &Particles, tx: &[f64], ty: &[f64], opts: &EvalOptions) -> Result<Evaluation> {
    let params = FmmParams::for_tolerance(opts.tol, opts.gradient, particles.sigma_max());
    Ok(evaluate_with(particles, tx, ty, opts.gradient, &params))
}

/// [`evaluate`] with explicit parameters: for calibration, and for tests that show what
/// happens when the regularization rule is broken (`r_cut = 0`).
pub fn evaluate_with(particles: &Particles, tx: &[f64], ty: &[f64], gradient: bool, params: &FmmParams) -> Evaluation {
    evaluate_many(particles, &[Strength::Field { gamma: &particles.gamma, gradient }], tx, ty, params)
        .pop()
        .expect("one strength set")
}

/// Several strength sets of the same particles (fields of Γ or of other strengths, each
/// with or without the gradient, and ∂û/∂t by the chain rule, [`Strength`]) at the same
/// targets: the tree and its interaction lists, a good part of the cost, are built once.
/// `params` must suit the most demanding set (the gradient order if any set wants the
/// gradient; the rate set's series, like the gradient's, carry an extra factor k).
///
/// Targets far from the whole particle cloud (distance to its centre ≥
/// R/[`far_targets::FAR_RATIO`] and ≥ R + r_cut, R the cloud's radius) take one multipole
/// expansion of all particles, with as many terms as their distance needs, instead of the
/// tree. That is the common case of a coupled solver, a compact vortex on a large mesh: the
/// tree over every mesh point cost ~0.25 µs a target, the single expansion a few ns.
pub fn evaluate_many(
    particles: &Particles,
    strengths: &[Strength],
    tx: &[f64],
    ty: &[f64],
    params: &FmmParams,
) -> Vec<Evaluation> {
    let Some(cloud) = FarCloud::split(particles, tx, ty, params.r_cut) else {
        return evaluate_many_tree(particles, strengths, tx, ty, params);
    };
    let t0 = Instant::now();
    let (nx, ny) = cloud.near_targets(tx, ty);
    let near = evaluate_many_tree(particles, strengths, &nx, &ny, params);
    let far_values = cloud.far_values(particles, strengths, tx, ty, params.order);
    cloud.merge(strengths, near, &far_values, tx.len(), t0)
}

/// [`evaluate_many`] through the tree for every target.
fn evaluate_many_tree(
    particles: &Particles,
    strengths: &[Strength],
    tx: &[f64],
    ty: &[f64],
    params: &FmmParams,
) -> Vec<Evaluation> {
    let t0 = Instant::now();
    let p = params.order;
    let tree = Tree::build(&particles.x, &particles.y, tx, ty, params.leaf_capacity.max(1));
    let lists = tree.interaction_lists(params.r_cut, p);
    let tree_seconds = t0.elapsed().as_secs_f64() / strengths.len().max(1) as f64;
    let mut sorted_index = vec![0u32; tx.len()];
    for (k, &orig) in tree.tgt_order.iter().enumerate() {
        sorted_index[orig as usize] = k as u32;
    }
    let binom = Binomials::new(p);
    let a: Vec<f64> = tree.src_order.par_iter().map(|&i| 0.5 / (particles.sigma[i as usize].powi(2))).collect();

    strengths
        .iter()
        .map(|set| {
            let t1 = Instant::now();
            let gradient = set.gradient();
            let sorted_set = set.sorted(&tree.src_order);
            let src = sorted_set.leaf_sources(&tree.sx, &tree.sy, &a);
            let multipoles = upward::upward_pass(&tree, &sorted_set, p, &binom);
            let locals = downward::downward_pass(&tree, &lists, &sorted_set, &multipoles, p, &binom);
            let sorted = leaves::leaf_pass(&tree, &lists, &src, &multipoles, &locals, p, gradient, params.r_cut);

            // Back to the caller's target order.
            let nc = direct::components(gradient);
            let mut vals = vec![0.0; tx.len() * nc];
            vals.par_chunks_mut(nc).zip(sorted_index.par_iter()).for_each(|(o, &k)| {
                let k = k as usize;
                o.copy_from_slice(&sorted[k * nc..(k + 1) * nc]);
            });
            Evaluation {
                induced: Induced::from_interleaved(&vals, gradient),
                method: MethodUsed::Fmm { order: p },
                timings: Timings { tree: tree_seconds, evaluate: t1.elapsed().as_secs_f64() },
            }
        })
        .collect()
}
