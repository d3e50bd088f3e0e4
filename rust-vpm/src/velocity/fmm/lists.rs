//! The Carrier–Greengard–Rokhlin interaction lists of the quadtree ([`super::tree`]) and the
//! regularization rule that splits them into near and far pairs (§II.C.3).
//!
//! For each box B the lists are:
//! - **U** (leaves only): leaves adjacent to B, and B itself — summed directly;
//! - **V**: children of the colleagues of B's parent that are not adjacent to B — M2L;
//! - **W** (leaves only): descendants of B's colleagues that are not adjacent to B but whose
//!   parents are — their multipoles are evaluated at B's targets (M2P);
//! - **X**: the dual of W — the sources of those leaves go into B's local expansion (P2L).
//!
//! **Regularization rule.** The expansions represent point vortices; the Gaussian core
//! makes the true kernel differ from that by the factor e^(−r²/(2σ²)) (Eq. 9). A V, W or X
//! pair is therefore only treated as far field when the smallest distance between the
//! target box's targets and the source box's sources is at least
//! r_cut = σ_max·√(2 ln(1/ε)) (see [`crate::velocity::kernel::gaussian_cutoff_radius`]),
//! where the Gaussian term is below the tolerance ε. Closer pairs are summed directly with
//! the regularized kernel, so no kernel switch ever happens inside the Gaussian's reach and
//! the field has no jump across box boundaries.

use crate::velocity::fmm::tree::{bbox_distance, Tree, NONE};
use rayon::prelude::*;

/// Near pairs with at most this many sources are not split further (see `classify`).
const FEW_SOURCES: usize = 4;

/// Compressed lists: entries of box `b` are `items[offsets[b]..offsets[b + 1]]`.
#[derive(Debug, Clone, Default)]
pub struct Lists {
    pub offsets: Vec<usize>,
    pub items: Vec<u32>,
}

impl Lists {
    fn from_nested(nested: Vec<Vec<u32>>) -> Self {
        let mut offsets = Vec::with_capacity(nested.len() + 1);
        offsets.push(0);
        let mut items = Vec::with_capacity(nested.iter().map(Vec::len).sum());
        for l in nested {
            items.extend_from_slice(&l);
            offsets.push(items.len());
        }
        Lists { offsets, items }
    }

    /// Entries of box `b`.
    pub fn of(&self, b: usize) -> &[u32] {
        &self.items[self.offsets[b]..self.offsets[b + 1]]
    }

    /// Total number of entries.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when there are no entries.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
}

/// The interaction lists after the regularization rule and the cost choice. Entries of a
/// non-leaf box apply to every target below it.
#[derive(Debug, Clone, Default)]
pub struct InteractionLists {
    /// Summed directly with the regularized kernel: adjacent leaves (U list), every V, W
    /// or X pair closer than r_cut, and far pairs too small to pay for an expansion.
    pub direct: Lists,
    /// Far V pairs by M2L.
    pub m2l: Lists,
    /// Far pairs whose sources go straight into the local expansion: the X list, and
    /// V pairs with few sources.
    pub p2l: Lists,
    /// Far pairs whose multipole is evaluated at each target: the W list, and V pairs
    /// with few targets.
    pub m2p: Lists,
}

/// How a far-field pair is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FarOp {
    Direct,
    M2l,
    P2l,
    M2p,
}

/// Cheapest exact-enough way to evaluate a far pair with `ns` sources and `nt` targets at
/// expansion order `p`, from rough flop counts: M2L ≈ 4p² (real binomial matrix times a
/// complex vector), P2L ≈ 8p per source, M2P ≈ 12p per target (with its derivative), and
/// a regularized kernel evaluation ≈ 50.
fn cheapest(ns: usize, nt: usize, p: usize, allowed: &[FarOp]) -> FarOp {
    let (ns, nt, p) = (ns as f64, nt as f64, p as f64);
    let cost = |op: FarOp| match op {
        FarOp::Direct => 50.0 * ns * nt,
        FarOp::M2l => 4.0 * p * p + 30.0 * p,
        FarOp::P2l => 8.0 * p * ns,
        FarOp::M2p => 12.0 * p * nt,
    };
    let mut best = allowed[0];
    for &op in &allowed[1..] {
        if cost(op) < cost(best) {
            best = op;
        }
    }
    best
}

/// A (target box, source box, operation) pair of the lists.
type Pair = (u32, u32, FarOp);

impl Tree {
    /// Colleagues: same-level boxes adjacent to each box (the box itself excluded).
    pub fn colleagues(&self) -> Lists {
        let mut coll: Vec<Vec<u32>> = vec![Vec::new(); self.boxes.len()];
        for l in 1..self.levels.len() {
            let r = self.levels[l].clone();
            let level_coll: Vec<Vec<u32>> = r
                .clone()
                .into_par_iter()
                .map(|b| {
                    let p = self.boxes[b].parent as usize;
                    let mut out = Vec::new();
                    for &pc in coll[p].iter().chain(std::iter::once(&(p as u32))) {
                        for c in self.boxes[pc as usize].children() {
                            if c != b && self.adjacent(c, b) {
                                out.push(c as u32);
                            }
                        }
                    }
                    out.sort_unstable();
                    out
                })
                .collect();
            for (b, c) in r.zip(level_coll) {
                coll[b] = c;
            }
        }
        Lists::from_nested(coll)
    }

    /// Build the CGR lists, split them by the regularization rule with radius `r_cut`, and
    /// choose for each far pair the cheapest evaluation at expansion order `p`.
    pub fn interaction_lists(&self, r_cut: f64, p: usize) -> InteractionLists {
        let coll = self.colleagues();
        let v_all = self.v_lists(&coll);
        let (mut u_all, w_all) = self.u_and_w_lists(&coll);
        let x_all = self.complete_u_and_x_lists(&mut u_all, &w_all);
        let nb = self.boxes.len();
        // Split by the regularization rule; every list is sorted so that the summation
        // order, hence the result, does not depend on how the lists were built.
        let pairs: Vec<Vec<Pair>> = (0..nb)
            .into_par_iter()
            .map(|b| {
                let mut out = Vec::new();
                if self.boxes[b].tgt.is_empty() {
                    return out;
                }
                for &c in &u_all[b] {
                    if !self.boxes[c as usize].src.is_empty() {
                        out.push((b as u32, c, FarOp::Direct));
                    }
                }
                for &c in v_all[b].iter().chain(&w_all[b]).chain(&x_all[b]) {
                    self.classify(b, c as usize, r_cut, p, &mut out);
                }
                out
            })
            .collect();
        pack(pairs, nb)
    }

    /// V list of every box with targets: children of the parent's colleagues not adjacent
    /// to the box.
    fn v_lists(&self, coll: &Lists) -> Vec<Vec<u32>> {
        (0..self.boxes.len())
            .into_par_iter()
            .map(|b| {
                let bx = &self.boxes[b];
                if bx.parent == NONE || bx.tgt.is_empty() {
                    return Vec::new();
                }
                let mut out = Vec::new();
                for &pc in coll.of(bx.parent as usize) {
                    for c in self.boxes[pc as usize].children() {
                        if !self.adjacent(c, b) && !self.boxes[c].src.is_empty() {
                            out.push(c as u32);
                        }
                    }
                }
                out
            })
            .collect()
    }

    /// U and W lists of the leaves, by descending from the colleagues.
    fn u_and_w_lists(&self, coll: &Lists) -> (Vec<Vec<u32>>, Vec<Vec<u32>>) {
        let nb = self.boxes.len();
        let uw: Vec<(Vec<u32>, Vec<u32>)> = (0..nb)
            .into_par_iter()
            .map(|b| {
                let bx = &self.boxes[b];
                let (mut u, mut w) = (Vec::new(), Vec::new());
                if !bx.is_leaf() {
                    return (u, w);
                }
                let mut stack: Vec<u32> = coll.of(b).to_vec();
                stack.push(b as u32);
                while let Some(c) = stack.pop() {
                    let cb = &self.boxes[c as usize];
                    if cb.is_leaf() {
                        u.push(c);
                    } else {
                        for d in cb.children() {
                            if self.adjacent(d, b) {
                                stack.push(d as u32);
                            } else {
                                w.push(d as u32);
                            }
                        }
                    }
                }
                (u, w)
            })
            .collect();
        let mut u_all: Vec<Vec<u32>> = Vec::with_capacity(nb);
        let mut w_all: Vec<Vec<u32>> = Vec::with_capacity(nb);
        for (u, w) in uw {
            u_all.push(u);
            w_all.push(w);
        }
        (u_all, w_all)
    }

    /// U is symmetric: a coarse leaf adjacent to a finer one is not found from the coarse
    /// side's colleagues, so add it to `u_all` from the fine side. Returns the X lists, the
    /// dual of W.
    fn complete_u_and_x_lists(&self, u_all: &mut [Vec<u32>], w_all: &[Vec<u32>]) -> Vec<Vec<u32>> {
        let nb = self.boxes.len();
        let mut x_all: Vec<Vec<u32>> = vec![Vec::new(); nb];
        for b in 0..nb {
            for i in 0..u_all[b].len() {
                let a = u_all[b][i] as usize;
                if self.boxes[a].level > self.boxes[b].level {
                    u_all[a].push(b as u32);
                }
            }
            for &d in &w_all[b] {
                x_all[d as usize].push(b as u32);
            }
        }
        x_all
    }

    /// Decide how targets of box `t` receive the sources of box `c`, a well-separated pair
    /// of the CGR lists (or a descendant pair of one). Far enough for the Gaussian: the
    /// cheapest valid expansion. Too close: split the pair into its children pairs until
    /// they are far enough or both boxes are leaves, so that the directly summed region
    /// hugs the r_cut disc at leaf resolution instead of the V-list box size.
    fn classify(&self, t: usize, c: usize, r_cut: f64, p: usize, out: &mut Vec<Pair>) {
        let (bt, bc) = (&self.boxes[t], &self.boxes[c]);
        let (ns, nt) = (bc.src.len(), bt.tgt.len());
        if ns == 0 || nt == 0 {
            return;
        }
        if bbox_distance(&bt.tgt_bbox, &bc.src_bbox) >= r_cut {
            // Separation holds relative to the smaller box, so a local expansion of a larger
            // target box (or a multipole of a larger source box) is not valid: such pairs
            // take the W-list (M2P) or X-list (P2L) route.
            let allowed: &[FarOp] = match bt.level.cmp(&bc.level) {
                std::cmp::Ordering::Equal => &[FarOp::M2l, FarOp::P2l, FarOp::M2p, FarOp::Direct],
                std::cmp::Ordering::Less => &[FarOp::M2p, FarOp::Direct],
                std::cmp::Ordering::Greater => &[FarOp::P2l, FarOp::Direct],
            };
            out.push((t as u32, c as u32, cheapest(ns, nt, p, allowed)));
            return;
        }
        // A handful of sources is summed directly as it is: splitting the pair further
        // would only multiply list entries, and the leaf pass already sends the sources
        // beyond r_cut of each target block to the cheap point-vortex kernel.
        if ns <= FEW_SOURCES {
            out.push((t as u32, c as u32, FarOp::Direct));
            return;
        }
        match (bt.is_leaf(), bc.is_leaf()) {
            (true, true) => out.push((t as u32, c as u32, FarOp::Direct)),
            (true, false) => bc.children().for_each(|cc| self.classify(t, cc, r_cut, p, out)),
            (false, true) => bt.children().for_each(|tc| self.classify(tc, c, r_cut, p, out)),
            (false, false) => {
                if bt.level <= bc.level {
                    bt.children().for_each(|tc| self.classify(tc, c, r_cut, p, out));
                } else {
                    bc.children().for_each(|cc| self.classify(t, cc, r_cut, p, out));
                }
            }
        }
    }
}

/// The four lists of `nb` boxes from the pairs. Pairs go to their target boxes, found
/// anywhere below the box that produced them: pack (target, operation, source) into one key
/// and sort, which groups them by target and orders every list, so the summation order does
/// not depend on the threads.
fn pack(pairs: Vec<Vec<Pair>>, nb: usize) -> InteractionLists {
    let mut keys: Vec<u64> = pairs
        .into_par_iter()
        .flat_map_iter(|v| {
            v.into_iter().map(|(t, c, op)| {
                let k = match op {
                    FarOp::Direct => 0u64,
                    FarOp::M2l => 1,
                    FarOp::P2l => 2,
                    FarOp::M2p => 3,
                };
                ((t as u64) << 34) | (k << 32) | c as u64
            })
        })
        .collect();
    keys.par_sort_unstable();
    keys.dedup();
    let lists: [Lists; 4] = std::array::from_fn(|k| {
        let of_kind: Vec<u64> = keys.par_iter().copied().filter(|key| ((key >> 32) & 3) as usize == k).collect();
        let offsets =
            (0..=nb).into_par_iter().map(|b| of_kind.partition_point(|key| ((key >> 34) as usize) < b)).collect();
        Lists { offsets, items: of_kind.par_iter().map(|&key| key as u32).collect() }
    });
    let [direct, m2l, p2l, m2p] = lists;
    InteractionLists { direct, m2l, p2l, m2p }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Every (target, source) pair must be covered exactly once by the lists: directly, by
    /// an M2L/P2L at the target's leaf or an ancestor, or by an M2P at the leaf.
    #[test]
    fn lists_cover_every_pair_exactly_once() {
        let mut seed = 7;
        let mut sx = Vec::new();
        let mut sy = Vec::new();
        // Strongly adaptive: a dense cluster in a sparse field.
        for i in 0..400 {
            if i % 4 == 0 {
                sx.push(lcg(&mut seed));
                sy.push(lcg(&mut seed));
            } else {
                sx.push(0.3 + 0.01 * lcg(&mut seed));
                sy.push(0.6 + 0.01 * lcg(&mut seed));
            }
        }
        let tx: Vec<f64> = (0..300).map(|_| lcg(&mut seed)).collect();
        let ty: Vec<f64> = (0..300).map(|_| lcg(&mut seed)).collect();
        for r_cut in [0.0, 0.05] {
            let tree = Tree::build(&sx, &sy, &tx, &ty, 8);
            let lists = tree.interaction_lists(r_cut, 12);
            let mut count = vec![0u32; sx.len() * tx.len()];
            let src_of = |c: u32| tree.boxes[c as usize].src.clone();
            for (b, bx) in tree.boxes.iter().enumerate() {
                if !bx.is_leaf() {
                    continue;
                }
                // Ancestors' direct/V/X entries apply to this leaf's targets too.
                let mut chain = vec![b];
                let mut p = bx.parent;
                while p != NONE {
                    chain.push(p as usize);
                    p = tree.boxes[p as usize].parent;
                }
                let mut sources: Vec<usize> = Vec::new();
                for &a in &chain {
                    for l in [&lists.direct, &lists.m2l, &lists.p2l, &lists.m2p] {
                        for &c in l.of(a) {
                            sources.extend(src_of(c));
                        }
                    }
                }
                for t in bx.tgt.clone() {
                    for &s in &sources {
                        count[t * sx.len() + s] += 1;
                    }
                }
            }
            assert!(
                count.iter().all(|&c| c == 1),
                "r_cut {r_cut}: counts {:?}",
                count.iter().filter(|&&c| c != 1).count()
            );
            // Far pairs respect the cutoff.
            for b in 0..tree.boxes.len() {
                for l in [&lists.m2l, &lists.p2l, &lists.m2p] {
                    for &c in l.of(b) {
                        assert!(bbox_distance(&tree.boxes[b].tgt_bbox, &tree.boxes[c as usize].src_bbox) >= r_cut);
                    }
                }
            }
        }
    }
}
