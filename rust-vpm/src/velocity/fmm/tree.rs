//! Adaptive quadtree over separate source and target sets (§II.C.3; Carrier, Greengard &
//! Rokhlin 1988); its interaction lists are built in [`super::lists`].
//!
//! Points are sorted by Morton code, so every box owns one contiguous run of the sorted
//! sources and one of the sorted targets. A box is split while it holds more than
//! `leaf_capacity` points (sources plus targets), down to [`MAX_LEVEL`].

use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::ops::Range;

/// Deepest level: Morton codes carry 30 bits per axis.
pub const MAX_LEVEL: u32 = 30;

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

/// The root box: the bounding square of all points, slightly enlarged so that every point
/// quantises strictly inside it, with the sources' and targets' bounding boxes.
fn root_box(sx: &[f64], sy: &[f64], tx: &[f64], ty: &[f64]) -> TreeBox {
    let all = bbox(sx, sy);
    let tb = bbox(tx, ty);
    let (xmin, xmax) = (all[0].min(tb[0]), all[1].max(tb[1]));
    let (ymin, ymax) = (all[2].min(tb[2]), all[3].max(tb[3]));
    let mut half = 0.5 * (xmax - xmin).max(ymax - ymin);
    let scale = xmax.abs().max(xmin.abs()).max(ymax.abs()).max(ymin.abs()).max(1e-300);
    half = (half * (1.0 + 1e-9)).max(scale * 1e-12).max(1e-300);
    let (cx, cy) = (0.5 * (xmin + xmax), 0.5 * (ymin + ymax));
    TreeBox {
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
    }
}

/// (Morton code in the root box, index) of every point, sorted.
fn morton_keys(x: &[f64], y: &[f64], root: &TreeBox) -> Vec<(u64, u32)> {
    let half = root.half;
    let (x0, y0) = (root.cx - half, root.cy - half);
    let cells = (1u64 << MAX_LEVEL) as f64;
    let quant = |v: f64, o: f64| -> u32 { ((v - o) / (2.0 * half) * cells).floor().clamp(0.0, cells - 1.0) as u32 };
    let mut keys: Vec<(u64, u32)> = (0..x.len())
        .into_par_iter()
        .map(|i| (spread_bits(quant(x[i], x0)) | (spread_bits(quant(y[i], y0)) << 1), i as u32))
        .collect();
    // (code, index) is a total order, so the sort is the same for any thread count.
    keys.par_sort_unstable();
    keys
}

/// Split the boxes level by level from the root; returns the box ranges of the levels.
fn split_levels(
    boxes: &mut Vec<TreeBox>,
    leaf_capacity: usize,
    skeys: &[(u64, u32)],
    tkeys: &[(u64, u32)],
) -> Vec<Range<usize>> {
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
            .map(|b| split_box(&boxes[b], b, level, leaf_capacity, skeys, tkeys))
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
    levels
}

impl Tree {
    /// Build the tree over sources (sx, sy) and targets (tx, ty).
    pub fn build(sx: &[f64], sy: &[f64], tx: &[f64], ty: &[f64], leaf_capacity: usize) -> Tree {
        let root = root_box(sx, sy, tx, ty);
        let skeys = morton_keys(sx, sy, &root);
        // Particles acting on themselves: one sort serves both sets.
        let same = std::ptr::eq(sx, tx) && std::ptr::eq(sy, ty);
        let tkeys = if same { skeys.clone() } else { morton_keys(tx, ty, &root) };
        let src_order: Vec<u32> = skeys.iter().map(|k| k.1).collect();
        let tgt_order: Vec<u32> = tkeys.iter().map(|k| k.1).collect();
        let gather = |v: &[f64], ord: &[u32]| -> Vec<f64> { ord.par_iter().map(|&i| v[i as usize]).collect() };
        let (ssx, ssy) = (gather(sx, &src_order), gather(sy, &src_order));
        let (stx, sty) =
            if same { (ssx.clone(), ssy.clone()) } else { (gather(tx, &tgt_order), gather(ty, &tgt_order)) };

        let mut boxes = vec![root];
        let levels = split_levels(&mut boxes, leaf_capacity, &skeys, &tkeys);
        let mut tree = Tree { boxes, levels, src_order, tgt_order, sx: ssx, sy: ssy, tx: stx, ty: sty };
        tree.fill_bounding_boxes();
        tree
    }

    /// Bounding boxes bottom-up: leaves from their points, parents as the union of their
    /// children, so each point is visited once rather than once per level.
    fn fill_bounding_boxes(&mut self) {
        for level in self.levels.iter().rev() {
            let boxes = &self.boxes;
            let bbs: Vec<([f64; 4], [f64; 4])> = level
                .clone()
                .into_par_iter()
                .map(|b| {
                    let bx = &boxes[b];
                    if bx.is_leaf() {
                        (
                            bbox(&self.sx[bx.src.clone()], &self.sy[bx.src.clone()]),
                            bbox(&self.tx[bx.tgt.clone()], &self.ty[bx.tgt.clone()]),
                        )
                    } else {
                        bx.children().fold((EMPTY_BBOX, EMPTY_BBOX), |(s, t), c| {
                            (union(&s, &boxes[c].src_bbox), union(&t, &boxes[c].tgt_bbox))
                        })
                    }
                })
                .collect();
            for (b, (s, t)) in level.clone().zip(bbs) {
                self.boxes[b].src_bbox = s;
                self.boxes[b].tgt_bbox = t;
            }
        }
    }

    /// Centre of box `b` as a complex number (m).
    pub fn centre(&self, b: usize) -> C64 {
        C64::new(self.boxes[b].cx, self.boxes[b].cy)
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coincident_points_stop_splitting() {
        let sx = vec![0.5; 100];
        let sy = vec![0.5; 100];
        let tree = Tree::build(&sx, &sy, &sx, &sy, 4);
        assert_eq!(tree.boxes.len(), 1);
    }
}
