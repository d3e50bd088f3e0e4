//! The leaf pass, at every leaf's targets: P2P over the direct list with the regularized
//! kernel, then L2P of the leaf's local expansion and M2P of its W-list multipoles for the
//! far field.

use crate::velocity::direct::{self, Sources, SplitScratch};
use crate::velocity::fmm::expansions as ex;
use crate::velocity::fmm::lists::InteractionLists;
use crate::velocity::fmm::strength::LeafSources;
use crate::velocity::fmm::tree::{Tree, NONE};
use crate::velocity::rate::{self, RateScratch, RateSources};
use num_complex::Complex64 as C64;
use rayon::prelude::*;

/// For every leaf with targets: the direct list (its own and its ancestors') with the
/// regularized kernel, then L2P and M2P for the far field. Returns interleaved values
/// ([`direct::components`] per target; a rate set has no gradient) in sorted target order.
pub(super) fn leaf_pass(
    tree: &Tree,
    lists: &InteractionLists,
    src: &LeafSources,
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
        .map_init(Near::default, |near, &b| {
            let bx = &tree.boxes[b];
            let (tx, ty) = (&tree.tx[bx.tgt.clone()], &tree.ty[bx.tgt.clone()]);
            let mut vals = vec![0.0; tx.len() * nc];
            let (runs, far_multipoles) = direct_runs(tree, lists, b);
            match src {
                LeafSources::Field(s) => {
                    near.field.clear();
                    for r in &runs {
                        near.field.extend_from(s, r.clone());
                    }
                    let f = &near.field;
                    direct::p2p_split(f.slice(0..f.len()), tx, ty, gradient, r_cut, &mut near.scratch, &mut vals);
                }
                LeafSources::Rate(s) => {
                    near.rate.clear();
                    for r in &runs {
                        near.rate.extend_from(s, r.clone());
                    }
                    let len = near.rate.len();
                    rate::p2p_rate_split(&near.rate, 0..len, tx, ty, r_cut, &mut near.rate_scratch, &mut vals);
                }
            }
            l2p_and_m2p(tree, m, &l[b * p..(b + 1) * p], &far_multipoles, b, p, gradient, &mut vals);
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

/// A leaf's gathered near sources and the kernels' buffers, reused across leaves.
#[derive(Default)]
struct Near {
    field: Sources,
    scratch: SplitScratch,
    rate: RateSources,
    rate_scratch: RateScratch,
}

/// The source runs of the direct lists of leaf `b` and its ancestors, in Morton order, and
/// their M2P (W-list) boxes. The leaf pass gathers the runs into one contiguous buffer
/// (runs adjacent in Morton order merge), so the kernel loop runs long and vectorised
/// instead of once per small box.
fn direct_runs(tree: &Tree, lists: &InteractionLists, b: usize) -> (Vec<std::ops::Range<usize>>, Vec<u32>) {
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
    (runs, far_multipoles)
}

/// Add the far field at leaf `b`'s targets to `vals`: L2P of its local expansion `lb` and
/// M2P of the multipoles (in `m`) of the boxes `far_multipoles`.
fn l2p_and_m2p(
    tree: &Tree,
    m: &[C64],
    lb: &[C64],
    far_multipoles: &[u32],
    b: usize,
    p: usize,
    gradient: bool,
    vals: &mut [f64],
) {
    let has_local = lb.iter().any(|c| c.re != 0.0 || c.im != 0.0);
    if !has_local && far_multipoles.is_empty() {
        return;
    }
    let nc = direct::components(gradient);
    let bx = &tree.boxes[b];
    let (tx, ty) = (&tree.tx[bx.tgt.clone()], &tree.ty[bx.tgt.clone()]);
    let zb = tree.centre(b);
    for i in 0..tx.len() {
        let z = C64::new(tx[i], ty[i]);
        let (mut w, mut dw) = if has_local { ex::l2p(lb, zb, bx.half, z, gradient) } else { Default::default() };
        for &c in far_multipoles {
            let c = c as usize;
            let (w2, dw2) = ex::m2p(&m[c * p..(c + 1) * p], tree.centre(c), tree.boxes[c].half, z, gradient);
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
}
