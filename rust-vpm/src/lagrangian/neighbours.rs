//! Fixed-radius neighbour search over the particle positions, for the short-range
//! Gaussian sums of ω̂, ∇²û ([`super::vorticity`]) and PSE ([`super::diffusion`]).
//!
//! A cell list: the particles binned on a uniform grid of square bins at least as wide as
//! the search radius and stored sorted by bin, row by row, so that every point within the
//! radius of a query lies in the 3 × 3 bins around it, which are three contiguous runs of
//! the sorted arrays. The sums then run over those runs with a distance mask instead of a
//! list of indices: no per-query allocation or sort, and loops that vectorise. (It replaced
//! an R*-tree of the `rstar` crate, whose queries and index sorting were a third of a
//! coupled step's library time on the convected vortex.)
//!
//! Each query visits its runs in a fixed order (bin rows upwards, points in bin order), so
//! sums over them are bit-identical whatever the thread count.

use crate::velocity::direct::LANES;
use rayon::prelude::*;
use std::ops::Range;

/// Particles binned for queries of one radius.
#[derive(Debug, Clone)]
pub(crate) struct CellList {
    /// Lower-left corner of the bin grid and 1 / bin width.
    x0: f64,
    y0: f64,
    inv_width: f64,
    nbx: usize,
    nby: usize,
    /// Bin b holds the sorted points start[b]..start[b + 1].
    start: Vec<u32>,
    /// The points sorted by bin, and the original index of each.
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) index: Vec<u32>,
}

impl CellList {
    /// Bin points (x_i, y_i) for queries of `radius` (> 0); the caller guarantees finite
    /// coordinates and `x.len() == y.len()`.
    ///
    /// # Panics
    /// With more than `u32::MAX` points (over 100 GiB of particles, far past any run).
    pub(crate) fn new(x: &[f64], y: &[f64], radius: f64) -> Self {
        debug_assert_eq!(x.len(), y.len());
        let n = u32::try_from(x.len()).expect("more than u32::MAX particles") as usize;
        let [xmin, ymin, xmax, ymax] = bounding_box(x, y);
        let (w_extent, h_extent) = ((xmax - xmin).max(0.0), (ymax - ymin).max(0.0));
        // Bins of the search radius, but not more bins than a few per point: far-apart
        // groups (two vortices, an outlier) would otherwise make the grid, not the points,
        // the cost. Wider bins stay correct, the 3 × 3 block still covers the radius.
        let cap = (4 * n + 16) as f64;
        // A hair wider than the radius, so that rounding in the bin index never puts a
        // point within the radius two bins away.
        let mut width = radius * (1.0 + 1e-9);
        if (w_extent / width + 1.0) * (h_extent / width + 1.0) > cap {
            width = width.max(w_extent.max(h_extent) / (cap.sqrt() - 1.0));
        }
        let inv_width = 1.0 / width;
        let nbx = (w_extent * inv_width) as usize + 1;
        let nby = (h_extent * inv_width) as usize + 1;
        let mut cells = CellList {
            x0: xmin,
            y0: ymin,
            inv_width,
            nbx,
            nby,
            start: vec![0; nbx * nby + 1],
            x: vec![],
            y: vec![],
            index: vec![],
        };
        // Counting sort by bin.
        let bin: Vec<usize> = (0..n).map(|i| cells.bin_of(x[i], y[i])).collect();
        for &b in &bin {
            cells.start[b + 1] += 1;
        }
        for b in 0..nbx * nby {
            cells.start[b + 1] += cells.start[b];
        }
        let mut next: Vec<u32> = cells.start[..nbx * nby].to_vec();
        cells.index = vec![0; n];
        for (i, &b) in bin.iter().enumerate() {
            cells.index[next[b] as usize] = i as u32;
            next[b] += 1;
        }
        cells.x = cells.index.iter().map(|&i| x[i as usize]).collect();
        cells.y = cells.index.iter().map(|&i| y[i as usize]).collect();
        cells
    }

    fn bin_xy(&self, qx: f64, qy: f64) -> (usize, usize) {
        let i = ((qx - self.x0) * self.inv_width).max(0.0) as usize;
        let j = ((qy - self.y0) * self.inv_width).max(0.0) as usize;
        (i.min(self.nbx - 1), j.min(self.nby - 1))
    }

    fn bin_of(&self, qx: f64, qy: f64) -> usize {
        let (i, j) = self.bin_xy(qx, qy);
        j * self.nbx + i
    }

    /// Gather a per-point quantity into the sorted order.
    pub(crate) fn sorted(&self, values: &[f64]) -> Vec<f64> {
        self.index.iter().map(|&i| values[i as usize]).collect()
    }

    /// The sorted points that may lie within the radius of (qx, qy): up to three runs, one
    /// per bin row of the 3 × 3 block around the query's bin (a superset: the caller tests
    /// the distance). Queries outside the grid by more than a bin get empty runs.
    pub(crate) fn runs(&self, qx: f64, qy: f64) -> [Range<usize>; 3] {
        let mut out = [0..0, 0..0, 0..0];
        if self.bin_near(qx, qy).is_none() {
            return out;
        }
        let (i, j) = self.bin_xy(qx, qy);
        let (i0, i1) = (i.saturating_sub(1), (i + 1).min(self.nbx - 1));
        for (k, jj) in (j.saturating_sub(1)..=(j + 1).min(self.nby - 1)).enumerate() {
            let row = jj * self.nbx;
            out[k] = self.start[row + i0] as usize..self.start[row + i1 + 1] as usize;
        }
        out
    }
}

impl CellList {
    /// Σ_j `term`(x − x_j, y − y_j, j) over the points j strictly within √`r2_cut` of each
    /// target (x, y) (j in the sorted order; `r2_cut` at most the radius the list was built
    /// for, squared). `term` takes the offsets of a block of [`LANES`] targets from point
    /// j and returns its C values for each lane, so that its body, not a call per lane,
    /// is the vectorised loop. The targets are grouped by bin into blocks of [`LANES`] that share
    /// their bins' candidate runs, and each candidate is applied to the whole block with a
    /// distance mask: the loop vectorises across targets, with no reordering of any sum, so
    /// results are bit-identical whatever the thread count. Targets more than a bin outside
    /// the grid get zeros without a look.
    pub(crate) fn sum_near<const C: usize>(
        &self,
        tx: &[f64],
        ty: &[f64],
        r2_cut: f64,
        term: impl Fn(&[f64; LANES], &[f64; LANES], usize) -> [[f64; LANES]; C] + Sync,
    ) -> Vec<[f64; C]> {
        let nb = self.nbx * self.nby;
        // Targets by bin (counting sort), those beyond the grid left out.
        let bins: Vec<Option<usize>> = tx.iter().zip(ty).map(|(&x, &y)| self.bin_near(x, y)).collect();
        let mut start = vec![0u32; nb + 1];
        for b in bins.iter().flatten() {
            start[b + 1] += 1;
        }
        for b in 0..nb {
            start[b + 1] += start[b];
        }
        let mut next = start[..nb].to_vec();
        let mut order = vec![0u32; start[nb] as usize];
        for (i, b) in bins.iter().enumerate() {
            if let Some(b) = *b {
                order[next[b] as usize] = i as u32;
                next[b] += 1;
            }
        }
        let per_bin: Vec<Vec<[f64; C]>> = (0..nb)
            .into_par_iter()
            .with_min_len(16)
            .map(|b| {
                let targets = &order[start[b] as usize..start[b + 1] as usize];
                if targets.is_empty() {
                    return Vec::new();
                }
                let (cx, cy) = (tx[targets[0] as usize], ty[targets[0] as usize]);
                let runs = self.runs(cx, cy);
                let mut out = Vec::with_capacity(targets.len());
                for block in targets.chunks(LANES) {
                    let mut bx = [tx[block[block.len() - 1] as usize]; LANES];
                    let mut by = [ty[block[block.len() - 1] as usize]; LANES];
                    for (l, &i) in block.iter().enumerate() {
                        (bx[l], by[l]) = (tx[i as usize], ty[i as usize]);
                    }
                    let mut acc = [[0.0; LANES]; C];
                    for run in runs.iter() {
                        for j in run.clone() {
                            let (xj, yj) = (self.x[j], self.y[j]);
                            let dx: [f64; LANES] = std::array::from_fn(|l| bx[l] - xj);
                            let dy: [f64; LANES] = std::array::from_fn(|l| by[l] - yj);
                            let t = term(&dx, &dy, j);
                            for l in 0..LANES {
                                let inside = dx[l] * dx[l] + dy[l] * dy[l] < r2_cut;
                                for c in 0..C {
                                    acc[c][l] += if inside { t[c][l] } else { 0.0 };
                                }
                            }
                        }
                    }
                    out.extend((0..block.len()).map(|l| std::array::from_fn(|c| acc[c][l])));
                }
                out
            })
            .collect();
        let mut result = vec![[0.0; C]; tx.len()];
        for (b, values) in per_bin.into_iter().enumerate() {
            for (k, v) in values.into_iter().enumerate() {
                result[order[start[b] as usize + k] as usize] = v;
            }
        }
        result
    }

    /// The bin of (qx, qy), or None more than a bin outside the grid (no point within the
    /// radius there). Every target of one bin has the same candidate runs.
    fn bin_near(&self, qx: f64, qy: f64) -> Option<usize> {
        let (fx, fy) = ((qx - self.x0) * self.inv_width, (qy - self.y0) * self.inv_width);
        if fx < -1.0 || fy < -1.0 || fx >= (self.nbx + 1) as f64 || fy >= (self.nby + 1) as f64 {
            return None;
        }
        Some(self.bin_of(qx, qy))
    }
}

fn bounding_box(x: &[f64], y: &[f64]) -> [f64; 4] {
    let b =
        x.iter().zip(y).fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, (&xi, &yi)| {
            [b[0].min(xi), b[1].min(yi), b[2].max(xi), b[3].max(yi)]
        });
    if x.is_empty() {
        [0.0; 4]
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every index strictly within `r` of (qx, qy), ascending: the reference answer.
    fn brute_force(x: &[f64], y: &[f64], qx: f64, qy: f64, r: f64) -> Vec<u32> {
        (0..x.len()).filter(|&i| (qx - x[i]).powi(2) + (qy - y[i]).powi(2) < r * r).map(|i| i as u32).collect()
    }

    /// The indices the runs of a cell list give within `r`, ascending.
    fn within(c: &CellList, qx: f64, qy: f64, r: f64) -> Vec<u32> {
        let mut got: Vec<u32> = c
            .runs(qx, qy)
            .into_iter()
            .flatten()
            .filter(|&k| (qx - c.x[k]).powi(2) + (qy - c.y[k]).powi(2) < r * r)
            .map(|k| c.index[k])
            .collect();
        got.sort_unstable();
        got
    }

    #[test]
    fn neighbour_search_matches_brute_force_on_lattices_and_clouds() {
        // A lattice (many shared coordinates, exact distances equal to the radius), a
        // coincident stack and far-away outliers (which widen the bins).
        let (mut x, mut y) = (vec![], vec![]);
        for i in 0..60 {
            for j in 0..60 {
                x.push(i as f64 * 0.1);
                y.push(j as f64 * 0.1);
            }
        }
        for _ in 0..50 {
            x.push(1.0);
            y.push(1.0);
        }
        let lattice = x.len();
        let queries = [(1.0, 1.0), (0.05, 3.0), (-0.3, -0.3), (6.0, 6.0), (0.1, 0.3), (5.95, -0.1), (9.0, 2.0)];
        for outliers in [false, true] {
            let (mut x, mut y) = (x[..lattice].to_vec(), y[..lattice].to_vec());
            if outliers {
                x.extend([1e12, -3e15, 2.5]);
                y.extend([-1e12, 7.0, 1e300]);
            }
            for rq in [0.25, 0.1, 0.1000001] {
                let c = CellList::new(&x, &y, rq);
                for (qx, qy) in queries.iter().copied().chain([(1e12, -1e12), (2.5, 1e300)]) {
                    assert_eq!(within(&c, qx, qy, rq), brute_force(&x, &y, qx, qy, rq), "({qx}, {qy}) radius {rq}");
                }
            }
        }
    }

    #[test]
    fn neighbour_search_handles_coincident_points_and_scrambled_lattices() {
        let (x, y) = (vec![0.5; 10_000], vec![-0.25; 10_000]);
        let c = CellList::new(&x, &y, 1e-9);
        assert_eq!(within(&c, 0.5, -0.25, 1e-9), (0..10_000).collect::<Vec<u32>>());
        assert!(within(&c, 0.5 + 2e-9, -0.25, 1e-9).is_empty());

        let h = 0.02;
        let (mut x, mut y) = (vec![], vec![]);
        for i in -40..=40 {
            for j in -40..=40 {
                x.push(i as f64 * h);
                y.push(j as f64 * h);
            }
        }
        let n = x.len();
        let perm: Vec<usize> = (0..n).map(|k| k * 1231 % n).collect();
        let (xs, ys): (Vec<f64>, Vec<f64>) = perm.iter().map(|&k| (x[k], y[k])).unzip();
        for r in [h, 3.0 * h, 5.68 * h, 20.0 * h] {
            let c = CellList::new(&xs, &ys, r);
            for k in (0..n).step_by(89) {
                for (qx, qy) in [(xs[k], ys[k]), (xs[k] + 0.5 * h, ys[k] - 0.3 * h)] {
                    assert_eq!(within(&c, qx, qy, r), brute_force(&xs, &ys, qx, qy, r), "query {k} radius {r}");
                }
            }
        }
        // An interior lattice point's neighbours within 1.5 h: itself and its 8 around it.
        let c = CellList::new(&x, &y, 1.5 * h);
        assert_eq!(within(&c, 0.0, 0.0, 1.5 * h).len(), 9);
    }

    #[test]
    fn an_empty_set_answers_nothing() {
        let c = CellList::new(&[], &[], 0.1);
        assert!(c.runs(0.0, 0.0).iter().all(|r| r.is_empty()));
    }
}
