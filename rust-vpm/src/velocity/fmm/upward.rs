//! The upward pass (Eqs. 16, 18): P2M of every leaf's sources into its multipole, and M2M
//! of every box's children into its own.

use crate::velocity::fmm::expansions::{self as ex, Binomials};
use crate::velocity::fmm::strength::Sorted;
use crate::velocity::fmm::tree::Tree;
use num_complex::Complex64 as C64;
use rayon::prelude::*;

/// The multipole of every box (order `p`, box after box) for the strength set `set` in
/// the tree's source order; level by level from the finest so children are done first.
pub(super) fn upward_pass(tree: &Tree, set: &Sorted, p: usize, binom: &Binomials) -> Vec<C64> {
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
                set.p2m(bx.src.clone(), &tree.sx, &tree.sy, bx.cx, bx.cy, bx.half, mb);
            } else {
                for c in bx.children() {
                    let mc = &children[(c - level.end) * p..(c - level.end + 1) * p];
                    ex::m2m(mc, tree.centre(c), tree.boxes[c].half, mb, tree.centre(b), bx.half, binom);
                }
            }
        });
    }
    m
}
