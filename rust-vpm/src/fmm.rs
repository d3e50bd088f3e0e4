//! The adaptive fast multipole evaluation of û and ∇û (Eqs. 9, 16–19, 25), after
//! Carrier, Greengard & Rokhlin (1988), with the regularization rule of [`crate::tree`].
//!
//! 1. Build the quadtree over sources and targets and its lists (timed as "tree").
//! 2. Upward pass: P2M at leaves, M2M to parents (Eqs. 16, 18).
//! 3. Downward pass: every box's local expansion is its parent's (L2L) plus its far V
//!    pairs (M2L) and far X pairs (P2L).
//! 4. Leaves: L2P and the W pairs (M2P) for the far field; the direct list — adjacent
//!    leaves and every pair inside the Gaussian's reach — by the regularized kernel.
//!    Far pairs too small to pay for their expansion are moved to a cheaper operation
//!    (P2L, M2P or direct) by the tree's cost choice.
//!
//! Each box's expansion is gathered from its children, parent and lists in a fixed
//! order, so results are bit-identical for any thread count.

use crate::direct::{self, Sources};
use crate::evaluate::{EvalOptions, Evaluation, Induced, MethodUsed, Timings};
use crate::expansions::{self as ex, Binomials, M2lScratch};
use crate::kernel;
use crate::tree::{InteractionLists, Tree, NONE};
use crate::{Particles, Result};
use num_complex::Complex64 as C64;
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

/// Targets beyond R/FAR_RATIO of a particle cloud of radius R take its single multipole
/// (see [`evaluate_many`]). Closer than the tree's separation (0.45), so the far
/// expansion carries more terms; the near disc, where the tree costs ~1 µs a target, is
/// then (0.45/0.6)² = 0.56 times the area.
pub const FAR_RATIO: f64 = 0.6;

/// Evaluate with the FMM. Inputs are assumed validated by [`crate::induce`].
pub fn evaluate(particles: &Particles, tx: &[f64], ty: &[f64], opts: &EvalOptions) -> Result<Evaluation> {
    let params = FmmParams::for_tolerance(opts.tol, opts.gradient, particles.sigma_max());
    Ok(evaluate_with(particles, tx, ty, opts.gradient, &params))
}

/// [`evaluate`] with explicit parameters: for calibration, and for tests that show what
/// happens when the regularization rule is broken (`r_cut = 0`).
pub fn evaluate_with(particles: &Particles, tx: &[f64], ty: &[f64], gradient: bool, params: &FmmParams) -> Evaluation {
    evaluate_many(particles, &[(&particles.gamma, gradient)], tx, ty, params).pop().expect("one strength set")
}

/// The fields of the same particles carrying several strength sets (Γ, or e.g. Γu for the
/// chain rule of ∂û/∂t), each with or without the gradient, at the same targets: the tree
/// and its interaction lists, a good part of the cost, are built once. `params` must suit
/// the most demanding set (the gradient order if any set wants the gradient).
///
/// Targets far from the whole particle cloud (distance to its centre ≥ R/[`FAR_RATIO`] and
/// ≥ R + r_cut, R the cloud's radius) take one multipole expansion of all particles, with
/// as many terms as their distance needs, instead of the tree. That is
/// the common case of a coupled solver, a compact vortex on a large mesh: the tree over
/// every mesh point cost ~0.25 µs a target, the single expansion a few ns.
pub fn evaluate_many(
    particles: &Particles,
    strengths: &[(&[f64], bool)],
    tx: &[f64],
    ty: &[f64],
    params: &FmmParams,
) -> Vec<Evaluation> {
    let n = particles.len();
    if n == 0 || tx.is_empty() {
        return evaluate_many_tree(particles, strengths, tx, ty, params);
    }
    let [x0, y0, x1, y1] = particles.bounding_box();
    let zc = C64::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let radius = (0..n).map(|i| (C64::new(particles.x[i], particles.y[i]) - zc).norm()).fold(0.0, f64::max);
    let separation = (radius / FAR_RATIO).max(radius + params.r_cut);
    let far: Vec<bool> =
        (0..tx.len()).into_par_iter().map(|k| (C64::new(tx[k], ty[k]) - zc).norm() >= separation).collect();
    let n_far = far.iter().filter(|&&f| f).count();
    if n_far == 0 || radius == 0.0 {
        return evaluate_many_tree(particles, strengths, tx, ty, params);
    }
    let t0 = Instant::now();
    let near: Vec<usize> = (0..tx.len()).filter(|&k| !far[k]).collect();
    let (nx, ny): (Vec<f64>, Vec<f64>) = near.iter().map(|&k| (tx[k], ty[k])).unzip();
    let near_ev = evaluate_many_tree(particles, strengths, &nx, &ny, params);
    // Terms decay as (R/|z − z_c|)^k: the tolerance the tree's order p was chosen for,
    // 0.45^(p − 2), takes p_far terms at the nearest far target (ratio FAR_RATIO) and k
    // terms once the ratio is below that tolerance^(1/(k − 2)) (the 2 covers the
    // gradient's extra factor k).
    let tol_of_order = ex::CONVERGENCE_RATIO.powi(params.order as i32 - 2);
    let p = (tol_of_order.ln() / FAR_RATIO.ln()).ceil() as usize + 2;
    let ratio_for_terms: Vec<f64> =
        (0..=p).map(|k| if k < 3 { 0.0 } else { tol_of_order.powf(1.0 / (k - 2) as f64) }).collect();
    let multipoles: Vec<Vec<C64>> = strengths
        .iter()
        .map(|&(strength, _)| {
            let mut m = vec![C64::new(0.0, 0.0); p];
            ex::p2m(&particles.x, &particles.y, strength, zc.re, zc.im, radius, &mut m);
            m
        })
        .collect();
    // All strength sets at once per far target: one division and one term count for all.
    let far_index: Vec<usize> = (0..tx.len()).filter(|&k| far[k]).collect();
    let width = 6 * strengths.len();
    let mut far_vals = vec![0.0; far_index.len() * width];
    far_vals.par_chunks_mut(width).zip(far_index.par_iter()).for_each(|(o, &k)| {
        let z = C64::new(tx[k], ty[k]);
        let ratio = radius / (z - zc).norm();
        let terms = (3..=p).find(|&t| ratio <= ratio_for_terms[t]).unwrap_or(p);
        for (s, (m, &(_, gradient))) in multipoles.iter().zip(strengths).enumerate() {
            let (w, dw) = ex::m2p(&m[..terms], zc, radius, z, gradient);
            // As in the leaf pass: w = u − iv, dw/dz = ∂u/∂x − i ∂v/∂x (irrotational here).
            o[6 * s..6 * s + 6].copy_from_slice(&[w.re, -w.im, dw.re, -dw.im, -dw.im, -dw.re]);
        }
    });
    strengths
        .iter()
        .zip(near_ev)
        .enumerate()
        .map(|(s, (&(_, gradient), ne))| {
            let m = tx.len();
            let mut induced = Induced {
                u: vec![0.0; m],
                v: vec![0.0; m],
                gradient: gradient.then(|| crate::evaluate::Gradient {
                    dudx: vec![0.0; m],
                    dudy: vec![0.0; m],
                    dvdx: vec![0.0; m],
                    dvdy: vec![0.0; m],
                }),
            };
            for (j, &k) in far_index.iter().enumerate() {
                let o = &far_vals[j * width + 6 * s..j * width + 6 * s + 6];
                induced.u[k] = o[0];
                induced.v[k] = o[1];
                if let Some(g) = induced.gradient.as_mut() {
                    (g.dudx[k], g.dudy[k], g.dvdx[k], g.dvdy[k]) = (o[2], o[3], o[4], o[5]);
                }
            }
            for (j, &k) in near.iter().enumerate() {
                induced.u[k] = ne.induced.u[j];
                induced.v[k] = ne.induced.v[j];
                if let (Some(g), Some(gn)) = (induced.gradient.as_mut(), ne.induced.gradient.as_ref()) {
                    g.dudx[k] = gn.dudx[j];
                    g.dudy[k] = gn.dudy[j];
                    g.dvdx[k] = gn.dvdx[j];
                    g.dvdy[k] = gn.dvdy[j];
                }
            }
            Evaluation {
                induced,
                method: ne.method,
                timings: Timings {
                    tree: ne.timings.tree,
                    evaluate: ne.timings.evaluate + t0.elapsed().as_secs_f64() / strengths.len() as f64,
                },
            }
        })
        .collect()
}

/// [`evaluate_many`] through the tree for every target.
fn evaluate_many_tree(
    particles: &Particles,
    strengths: &[(&[f64], bool)],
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
        .map(|&(strength, gradient)| {
            let t1 = Instant::now();
            let gamma: Vec<f64> = tree.src_order.par_iter().map(|&i| strength[i as usize]).collect();
            let src = Sources {
                x: tree.sx.clone(),
                y: tree.sy.clone(),
                k: gamma.par_iter().map(|g| g * kernel::INV_2PI).collect(),
                a: a.clone(),
            };
            let multipoles = upward_pass(&tree, &gamma, p, &binom);
            let locals = downward_pass(&tree, &lists, &gamma, &multipoles, p, &binom);
            let sorted = leaf_pass(&tree, &lists, &src, &multipoles, &locals, p, gradient, params.r_cut);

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

fn centre(tree: &Tree, b: usize) -> C64 {
    C64::new(tree.boxes[b].cx, tree.boxes[b].cy)
}

/// P2M at leaves, M2M upwards; level by level from the finest so children are done first.
fn upward_pass(tree: &Tree, gamma: &[f64], p: usize, binom: &Binomials) -> Vec<C64> {
    let nb = tree.boxes.len();
    let mut m = vec![C64::new(0.0, 0.0); nb * p];
    for level in tree.levels.iter().rev() {
        let (head, children) = m.split_at_mut(level.end * p);
        let this = &mut head[level.start * p..];
        this.par_chunks_mut(p).enumerate().for_each(|(i, mb)| {
            let b = level.start + i;
            let bx = &tree.boxes[b];
            if bx.src.is_empty() {
                return;
            }
            if bx.is_leaf() {
                let r = bx.src.clone();
                ex::p2m(&tree.sx[r.clone()], &tree.sy[r.clone()], &gamma[r], bx.cx, bx.cy, bx.half, mb);
            } else {
                for c in bx.children() {
                    let mc = &children[(c - level.end) * p..(c - level.end + 1) * p];
                    ex::m2m(mc, centre(tree, c), tree.boxes[c].half, mb, centre(tree, b), bx.half, binom);
                }
            }
        });
    }
    m
}

/// L2L from the parent, M2L over the V list, P2L over the X list; level by level downwards.
fn downward_pass(
    tree: &Tree,
    lists: &InteractionLists,
    gamma: &[f64],
    m: &[C64],
    p: usize,
    binom: &Binomials,
) -> Vec<C64> {
    let nb = tree.boxes.len();
    let mut l = vec![C64::new(0.0, 0.0); nb * p];
    for level in tree.levels.iter().skip(1) {
        let (parents, rest) = l.split_at_mut(level.start * p);
        let this = &mut rest[..level.len() * p];
        this.par_chunks_mut(p).enumerate().for_each_init(
            || M2lScratch::new(p),
            |scratch, (i, lb)| {
                let b = level.start + i;
                let bx = &tree.boxes[b];
                if bx.tgt.is_empty() {
                    return;
                }
                let zb = centre(tree, b);
                let parent = bx.parent as usize;
                if bx.parent != NONE {
                    let lp = &parents[parent * p..(parent + 1) * p];
                    if lp.iter().any(|c| c.re != 0.0 || c.im != 0.0) {
                        ex::l2l(lp, centre(tree, parent), tree.boxes[parent].half, lb, zb, bx.half, binom);
                    }
                }
                for &c in lists.m2l.of(b) {
                    let c = c as usize;
                    ex::m2l(
                        &m[c * p..(c + 1) * p],
                        centre(tree, c),
                        tree.boxes[c].half,
                        lb,
                        zb,
                        bx.half,
                        binom,
                        scratch,
                    );
                }
                for &c in lists.p2l.of(b) {
                    let r = tree.boxes[c as usize].src.clone();
                    ex::p2l(&tree.sx[r.clone()], &tree.sy[r.clone()], &gamma[r], bx.cx, bx.cy, bx.half, lb);
                }
            },
        );
    }
    l
}

/// For every leaf with targets: the direct list (its own and its ancestors') with the
/// regularized kernel, then L2P and M2P for the far field. Returns interleaved values in
/// sorted target order.
#[allow(clippy::too_many_arguments)]
fn leaf_pass(
    tree: &Tree,
    lists: &InteractionLists,
    src: &Sources,
    m: &[C64],
    l: &[C64],
    p: usize,
    gradient: bool,
    r_cut: f64,
) -> Vec<f64> {
    let nc = direct::components(gradient);
    let leaves: Vec<usize> =
        (0..tree.boxes.len()).filter(|&b| tree.boxes[b].is_leaf() && !tree.boxes[b].tgt.is_empty()).collect();
    let per_leaf: Vec<Vec<f64>> = leaves
        .par_iter()
        .map_init(<(direct::SplitScratch, Sources)>::default, |(scratch, near), &b| {
            let bx = &tree.boxes[b];
            let (tx, ty) = (&tree.tx[bx.tgt.clone()], &tree.ty[bx.tgt.clone()]);
            let mut vals = vec![0.0; tx.len() * nc];
            // Gather the near sources of this leaf and its ancestors into one contiguous
            // buffer (merging runs that are adjacent in Morton order), so the kernel loop
            // runs long and vectorised instead of once per small box.
            let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
            let mut far_multipoles: Vec<u32> = Vec::new();
            let mut a = b;
            loop {
                runs.extend(lists.direct.of(a).iter().map(|&c| tree.boxes[c as usize].src.clone()));
                far_multipoles.extend_from_slice(lists.m2p.of(a));
                if tree.boxes[a].parent == NONE {
                    break;
                }
                a = tree.boxes[a].parent as usize;
            }
            runs.sort_unstable_by_key(|r| r.start);
            near.clear();
            for r in runs {
                near.x.extend_from_slice(&src.x[r.clone()]);
                near.y.extend_from_slice(&src.y[r.clone()]);
                near.k.extend_from_slice(&src.k[r.clone()]);
                near.a.extend_from_slice(&src.a[r]);
            }
            direct::p2p_split(near.slice(0..near.len()), tx, ty, gradient, r_cut, scratch, &mut vals);
            let lb = &l[b * p..(b + 1) * p];
            let has_local = lb.iter().any(|c| c.re != 0.0 || c.im != 0.0);
            let wl = &far_multipoles;
            if !has_local && wl.is_empty() {
                return vals;
            }
            let zb = centre(tree, b);
            for i in 0..tx.len() {
                let z = C64::new(tx[i], ty[i]);
                let (mut w, mut dw) =
                    if has_local { ex::l2p(lb, zb, bx.half, z, gradient) } else { Default::default() };
                for &c in wl {
                    let c = c as usize;
                    let (w2, dw2) = ex::m2p(&m[c * p..(c + 1) * p], centre(tree, c), tree.boxes[c].half, z, gradient);
                    w += w2;
                    dw += dw2;
                }
                // w = u − iv; dw/dz = ∂u/∂x − i ∂v/∂x, and the field is irrotational and
                // divergence-free here: ∂u/∂y = ∂v/∂x, ∂v/∂y = −∂u/∂x.
                let o = &mut vals[i * nc..(i + 1) * nc];
                o[0] += w.re;
                o[1] -= w.im;
                if gradient {
                    o[2] += dw.re;
                    o[3] -= dw.im;
                    o[4] -= dw.im;
                    o[5] -= dw.re;
                }
            }
            vals
        })
        .collect();
    let mut out = vec![0.0; tree.tx.len() * nc];
    for (&b, vals) in leaves.iter().zip(per_leaf) {
        let r = tree.boxes[b].tgt.clone();
        out[r.start * nc..r.end * nc].copy_from_slice(&vals);
    }
    out
}
