//! Adaptive quadtree and the Carrier–Greengard–Rokhlin interaction lists (§II.C.3; Carrier,
//! Greengard & Rokhlin 1988), over separate source and target sets.
//!
//! Points are sorted by Morton code, so every box owns one contiguous run of the sorted
//! sources and one of the sorted targets. A box is split while it holds more than
//! `leaf_capacity` points (sources plus targets), down to [`MAX_LEVEL`].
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
//! r_cut = σ_max·√(2 ln(1/ε)) (see [`crate::kernel::gaussian_cutoff_radius`]), where the
//! Gaussian term is below the tolerance ε. Closer pairs are summed directly with the
//! regularized kernel, so no kernel switch ever happens inside the Gaussian's reach and the
//! field has no jump across box boundaries.

use rayon::prelude::*;
use std::ops::Range;

/// Deepest level: Morton codes carry 30 bits per axis.
pub const MAX_LEVEL: u32 = 30;

/// Near pairs with at most this many sources are not split further (see `classify`).
const FEW_SOURCES: usize = 4;

/// Sentinel for "no box".
pub const NONE: u32 = u32::MAX;

/// One box of the quadtree.
#[derive(Debug, Clone)]
pub struct TreeBox {
    pub level: u32,
    /// Integer position of the box at its level, 0 ≤ ix, iy < 2^level.
    pub ix: u32,
    pub iy: u32,
    /// Centre (m) and half-width (m).
    pub cx: f64,
    pub cy: f64,
    pub half: f64,
    pub parent: u32,
    /// Children are stored consecutively from `first_child`; empty quadrants get no box.
    pub first_child: u32,
    pub n_children: u32,
    /// Runs of the sorted sources and targets inside the box.
    pub src: Range<usize>,
    pub tgt: Range<usize>,
    /// Bounding boxes [xmin, xmax, ymin, ymax] of the box's sources and targets.
    pub src_bbox: [f64; 4],
    pub tgt_bbox: [f64; 4],
}

impl TreeBox {
    /// True when the box has no children.
    pub fn is_leaf(&self) -> bool {
        self.n_children == 0
    }

    /// Index range of the children.
    pub fn children(&self) -> Range<usize> {
        self.first_child as usize..(self.first_child + self.n_children) as usize
    }
}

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

/// Adaptive quadtree over sources and targets.
#[derive(Debug, Clone)]
pub struct Tree {
    pub boxes: Vec<TreeBox>,
    /// Box index ranges of each level (boxes are stored level by level).
    pub levels: Vec<Range<usize>>,
    /// `src_order[k]` = original index of the k-th sorted source; same for targets.
    pub src_order: Vec<u32>,
    pub tgt_order: Vec<u32>,
    /// Sorted coordinates.
    pub sx: Vec<f64>,
    pub sy: Vec<f64>,
    pub tx: Vec<f64>,
    pub ty: Vec<f64>,
}

fn spread_bits(v: u32) -> u64 {
    let mut x = v as u64 & 0x3fff_ffff;
    x = (x | (x << 16)) & 0x0000_ffff_0000_ffff;
    x = (x | (x << 8)) & 0x00ff_00ff_00ff_00ff;
    x = (x | (x << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
    x = (x | (x << 2)) & 0x3333_3333_3333_3333;
    x = (x | (x << 1)) & 0x5555_5555_5555_5555;
    x
}

/// Quadrant (0..4) of a Morton code at `level` (1-based: the quadrant chosen when going
/// from level − 1 to level).
fn quadrant(code: u64, level: u32) -> u64 {
    (code >> (2 * (MAX_LEVEL - level))) & 3
}

/// The bounding box of nothing: every union with it is the other box.
const EMPTY_BBOX: [f64; 4] = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];

fn union(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [a[0].min(b[0]), a[1].max(b[1]), a[2].min(b[2]), a[3].max(b[3])]
}

fn bbox(x: &[f64], y: &[f64]) -> [f64; 4] {
    let mut b = EMPTY_BBOX;
    for (&xi, &yi) in x.iter().zip(y) {
        b[0] = b[0].min(xi);
        b[1] = b[1].max(xi);
        b[2] = b[2].min(yi);
        b[3] = b[3].max(yi);
    }
    b
}

/// Smallest distance between two axis-aligned bounding boxes (0 if they overlap);
/// infinite if either is empty.
pub fn bbox_distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    if a[0] > a[1] || b[0] > b[1] {
        return f64::INFINITY;
    }
    let dx = (a[0] - b[1]).max(b[0] - a[1]).max(0.0);
    let dy = (a[2] - b[3]).max(b[2] - a[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// The children of box `bx` (index `b`, at `level`), or none if it stays a leaf: it holds
/// at most `leaf_capacity` points, is at [`MAX_LEVEL`], or all its points share one finest
/// cell, where splitting cannot separate them.
fn split_box(
    bx: &TreeBox,
    b: usize,
    level: u32,
    leaf_capacity: usize,
    skeys: &[(u64, u32)],
    tkeys: &[(u64, u32)],
) -> Vec<TreeBox> {
    if bx.src.len() + bx.tgt.len() <= leaf_capacity || level >= MAX_LEVEL {
        return Vec::new();
    }
    let codes = |keys: &[(u64, u32)], r: &Range<usize>| (!r.is_empty()).then(|| (keys[r.start].0, keys[r.end - 1].0));
    let (cs, ct) = (codes(skeys, &bx.src), codes(tkeys, &bx.tgt));
    let lo = cs.map(|c| c.0).into_iter().chain(ct.map(|c| c.0)).min();
    let hi = cs.map(|c| c.1).into_iter().chain(ct.map(|c| c.1)).max();
    if lo == hi {
        return Vec::new();
    }
    let child_level = level + 1;
    let split = |keys: &[(u64, u32)], r: &Range<usize>| -> [Range<usize>; 4] {
        let s = &keys[r.clone()];
        let mut cuts = [0usize; 5];
        for q in 1..4u64 {
            cuts[q as usize] = s.partition_point(|k| quadrant(k.0, child_level) < q);
        }
        cuts[4] = s.len();
        std::array::from_fn(|q| r.start + cuts[q]..r.start + cuts[q + 1])
    };
    let sr = split(skeys, &bx.src);
    let tr = split(tkeys, &bx.tgt);
    let h = 0.5 * bx.half;
    (0..4)
        .filter(|&q| !(sr[q].is_empty() && tr[q].is_empty()))
        .map(|q| {
            let (qx, qy) = ((q & 1) as u32, (q >> 1) as u32);
            TreeBox {
                level: child_level,
                ix: 2 * bx.ix + qx,
                iy: 2 * bx.iy + qy,
                cx: bx.cx + if qx == 1 { h } else { -h },
                cy: bx.cy + if qy == 1 { h } else { -h },
                half: h,
                parent: b as u32,
                first_child: NONE,
                n_children: 0,
                src_bbox: EMPTY_BBOX,
                tgt_bbox: EMPTY_BBOX,
                src: sr[q].clone(),
                tgt: tr[q].clone(),
            }
        })
        .collect()
}

impl Tree {
    /// Build the tree over sources (sx, sy) and targets (tx, ty).
    pub fn build(sx: &[f64], sy: &[f64], tx: &[f64], ty: &[f64], leaf_capacity: usize) -> Tree {
        // Root: the bounding square of all points, slightly enlarged so that every point
        // quantises strictly inside it.
        let all = bbox(sx, sy);
        let tb = bbox(tx, ty);
        let (xmin, xmax) = (all[0].min(tb[0]), all[1].max(tb[1]));
        let (ymin, ymax) = (all[2].min(tb[2]), all[3].max(tb[3]));
        let mut half = 0.5 * (xmax - xmin).max(ymax - ymin);
        let scale = xmax.abs().max(xmin.abs()).max(ymax.abs()).max(ymin.abs()).max(1e-300);
        half = (half * (1.0 + 1e-9)).max(scale * 1e-12).max(1e-300);
        let (cx, cy) = (0.5 * (xmin + xmax), 0.5 * (ymin + ymax));
        let (x0, y0) = (cx - half, cy - half);
        let cells = (1u64 << MAX_LEVEL) as f64;
        let quant = |v: f64, o: f64| -> u32 { ((v - o) / (2.0 * half) * cells).floor().clamp(0.0, cells - 1.0) as u32 };
        let morton = |x: &[f64], y: &[f64]| -> Vec<(u64, u32)> {
            let mut keys: Vec<(u64, u32)> = (0..x.len())
                .into_par_iter()
                .map(|i| (spread_bits(quant(x[i], x0)) | (spread_bits(quant(y[i], y0)) << 1), i as u32))
                .collect();
            // (code, index) is a total order, so the sort is the same for any thread count.
            keys.par_sort_unstable();
            keys
        };
        let skeys = morton(sx, sy);
        // Particles acting on themselves: one sort serves both sets.
        let same = std::ptr::eq(sx, tx) && std::ptr::eq(sy, ty);
        let tkeys = if same { skeys.clone() } else { morton(tx, ty) };
        let src_order: Vec<u32> = skeys.iter().map(|k| k.1).collect();
        let tgt_order: Vec<u32> = tkeys.iter().map(|k| k.1).collect();
        let gather = |v: &[f64], ord: &[u32]| -> Vec<f64> { ord.par_iter().map(|&i| v[i as usize]).collect() };
        let (ssx, ssy) = (gather(sx, &src_order), gather(sy, &src_order));
        let (stx, sty) =
            if same { (ssx.clone(), ssy.clone()) } else { (gather(tx, &tgt_order), gather(ty, &tgt_order)) };

        let mut boxes = vec![TreeBox {
            level: 0,
            ix: 0,
            iy: 0,
            cx,
            cy,
            half,
            parent: NONE,
            first_child: NONE,
            n_children: 0,
            src: 0..sx.len(),
            tgt: 0..tx.len(),
            src_bbox: all,
            tgt_bbox: tb,
        }];
        let mut levels: Vec<Range<usize>> = Vec::new();
        levels.push(0..1);
        let mut level = 0;
        loop {
            let range = levels[level as usize].clone();
            let start = boxes.len();
            // Children of every box of this level, found in parallel (binary searches on the
            // sorted codes), then appended in box order so the layout is thread-independent.
            let children: Vec<Vec<TreeBox>> = range
                .clone()
                .into_par_iter()
                .map(|b| split_box(&boxes[b], b, level, leaf_capacity, &skeys, &tkeys))
                .collect();
            for (b, kids) in range.zip(children) {
                if kids.is_empty() {
                    continue;
                }
                boxes[b].first_child = boxes.len() as u32;
                boxes[b].n_children = kids.len() as u32;
                boxes.extend(kids);
            }
            if boxes.len() == start {
                break;
            }
            levels.push(start..boxes.len());
            level += 1;
        }
        // Bounding boxes bottom-up: leaves from their points, parents as the union of their
        // children, so each point is visited once rather than once per level.
        for level in levels.iter().rev() {
            let bbs: Vec<([f64; 4], [f64; 4])> = level
                .clone()
                .into_par_iter()
                .map(|b| {
                    let bx = &boxes[b];
                    if bx.is_leaf() {
                        (
                            bbox(&ssx[bx.src.clone()], &ssy[bx.src.clone()]),
                            bbox(&stx[bx.tgt.clone()], &sty[bx.tgt.clone()]),
                        )
                    } else {
                        bx.children().fold((EMPTY_BBOX, EMPTY_BBOX), |(s, t), c| {
                            (union(&s, &boxes[c].src_bbox), union(&t, &boxes[c].tgt_bbox))
                        })
                    }
                })
                .collect();
            for (b, (s, t)) in level.clone().zip(bbs) {
                boxes[b].src_bbox = s;
                boxes[b].tgt_bbox = t;
            }
        }
        Tree { boxes, levels, src_order, tgt_order, sx: ssx, sy: ssy, tx: stx, ty: sty }
    }

    /// Whether boxes `a` and `b` touch (share an edge or a corner) or overlap.
    pub fn adjacent(&self, a: usize, b: usize) -> bool {
        let (a, b) = (&self.boxes[a], &self.boxes[b]);
        let (fine, coarse) = if a.level >= b.level { (a, b) } else { (b, a) };
        let d = fine.level - coarse.level;
        let (lo_x, lo_y) = ((coarse.ix as i64) << d, (coarse.iy as i64) << d);
        let span = 1i64 << d;
        let (fx, fy) = (fine.ix as i64, fine.iy as i64);
        fx >= lo_x - 1 && fx <= lo_x + span && fy >= lo_y - 1 && fy <= lo_y + span
    }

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
        let nb = self.boxes.len();
        // V list: children of the parent's colleagues not adjacent to the box.
        let v_all: Vec<Vec<u32>> = (0..nb)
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
            .collect();
        // U and W lists of the leaves, by descending from the colleagues.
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
        // U is symmetric: a coarse leaf adjacent to a finer one is not found from the
        // coarse side's colleagues, so add it from the fine side. X is the dual of W.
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
        // Split by the regularization rule; every list is sorted so that the summation
        // order, hence the result, does not depend on how the lists were built.
        let pairs: Vec<Vec<(u32, u32, FarOp)>> = (0..nb)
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
        // Pairs go to their target boxes, found anywhere below the box that produced them:
        // pack (target, operation, source) into one key and sort, which groups them by target
        // and orders every list, so the summation order does not depend on the threads.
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

    /// Decide how targets of box `t` receive the sources of box `c`, a well-separated pair
    /// of the CGR lists (or a descendant pair of one). Far enough for the Gaussian: the
    /// cheapest valid expansion. Too close: split the pair into its children pairs until
    /// they are far enough or both boxes are leaves, so that the directly summed region
    /// hugs the r_cut disc at leaf resolution instead of the V-list box size.
    fn classify(&self, t: usize, c: usize, r_cut: f64, p: usize, out: &mut Vec<(u32, u32, FarOp)>) {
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

    #[test]
    fn coincident_points_stop_splitting() {
        let sx = vec![0.5; 100];
        let sy = vec![0.5; 100];
        let tree = Tree::build(&sx, &sy, &sx, &sy, 4);
        assert_eq!(tree.boxes.len(), 1);
    }
}
