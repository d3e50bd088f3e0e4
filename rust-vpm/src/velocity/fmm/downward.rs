//! The downward pass: every box's local expansion is L2L of its parent's, plus M2L of the
//! multipoles of its far V-list pairs and P2L of the sources of its far X-list pairs.

use crate::velocity::fmm::expansions::{self as ex, Binomials, M2lScratch};
use crate::velocity::fmm::lists::InteractionLists;
use crate::velocity::fmm::strength::Sorted;
use crate::velocity::fmm::tree::{Tree, NONE};
use num_complex::Complex64 as C64;
use rayon::prelude::*;

/// The local expansion of every box (order `p`, box after box) from the multipoles `m` of
/// [`super::upward::upward_pass`] and the strength set `set` in the tree's order;
/// level by level downwards, so a parent's local is complete before its children use it.
pub(super) fn downward_pass(
    tree: &Tree,
    lists: &InteractionLists,
    set: &Sorted,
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
                if tree.boxes[b].tgt.is_empty() {
                    return;
                }
                l2l_from_parent(tree, parents, b, p, binom, lb);
                m2l_from_v_list(tree, lists, m, b, p, binom, scratch, lb);
                p2l_from_x_list(tree, lists, set, b, lb);
            },
        );
    }
    l
}

/// L2L: add the parent's local expansion (from `parents`, the finished coarser levels),
/// shifted to box `b`, to `lb`.
fn l2l_from_parent(tree: &Tree, parents: &[C64], b: usize, p: usize, binom: &Binomials, lb: &mut [C64]) {
    let bx = &tree.boxes[b];
    if bx.parent == NONE {
        return;
    }
    let parent = bx.parent as usize;
    let lp = &parents[parent * p..(parent + 1) * p];
    if lp.iter().any(|c| c.re != 0.0 || c.im != 0.0) {
        ex::l2l(lp, tree.centre(parent), tree.boxes[parent].half, lb, tree.centre(b), bx.half, binom);
    }
}

/// M2L: add the multipoles of box `b`'s far V-list pairs to its local expansion `lb`.
fn m2l_from_v_list(
    tree: &Tree,
    lists: &InteractionLists,
    m: &[C64],
    b: usize,
    p: usize,
    binom: &Binomials,
    scratch: &mut M2lScratch,
    lb: &mut [C64],
) {
    let (zb, half) = (tree.centre(b), tree.boxes[b].half);
    for &c in lists.m2l.of(b) {
        let c = c as usize;
        ex::m2l(&m[c * p..(c + 1) * p], tree.centre(c), tree.boxes[c].half, lb, zb, half, binom, scratch);
    }
}

/// P2L: add the sources of box `b`'s far X-list pairs straight to its local expansion `lb`.
fn p2l_from_x_list(tree: &Tree, lists: &InteractionLists, set: &Sorted, b: usize, lb: &mut [C64]) {
    let bx = &tree.boxes[b];
    for &c in lists.p2l.of(b) {
        set.p2l(tree.boxes[c as usize].src.clone(), &tree.sx, &tree.sy, bx.cx, bx.cy, bx.half, lb);
    }
}
