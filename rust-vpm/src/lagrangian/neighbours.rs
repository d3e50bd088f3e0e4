//! Fixed-radius neighbour search over the particle positions, for the short-range
//! Gaussian sums of ω̂, ∇²û ([`super::vorticity`]) and PSE ([`super::diffusion`]).

use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Fixed-radius neighbour search over a static set of 2D points (particle positions): a
/// thin wrapper over an R*-tree of the `rstar` crate, bulk-loaded once per evaluation.
/// Answers come sorted by point index, so sums over them run in a fixed order and are
/// bit-identical whatever the thread count.
///
/// Why rstar and not kiddo: kiddo 4.2.1 panics on particle lattices, where many points
/// share a coordinate — its mutable `KdTree` once more than 32 points share one (kiddo
/// issues #78, #475) and its `ImmutableKdTree` in `optimize_stems` ("mid > len") on an
/// 81×81 lattice. Lattices are exactly what scenes seed. rstar's bulk load splits by
/// partitioning (select_nth), so equal coordinates and coincident points only make leaves of equal
/// envelopes; the tests below cover an 81×81 lattice and 10,000 coincident points.
pub(crate) struct Neighbours {
    tree: RTree<GeomWithData<[f64; 2], u32>>,
    /// Bounding box of the points (x_min, y_min, x_max, y_max).
    bbox: [f64; 4],
}

impl Neighbours {
    /// Index points (x_i, y_i); the caller guarantees finite coordinates and
    /// `x.len() == y.len()`.
    ///
    /// # Panics
    /// With more than `u32::MAX` points (over 100 GiB of particles, far past any run).
    pub(crate) fn new(x: &[f64], y: &[f64]) -> Self {
        debug_assert_eq!(x.len(), y.len());
        let points = x
            .iter()
            .zip(y)
            .enumerate()
            .map(|(i, (&xi, &yi))| GeomWithData::new([xi, yi], u32::try_from(i).expect("more than u32::MAX particles")))
            .collect();
        let bbox = x
            .iter()
            .zip(y)
            .fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, (&xi, &yi)| {
                [b[0].min(xi), b[1].min(yi), b[2].max(xi), b[3].max(yi)]
            });
        Neighbours { tree: RTree::bulk_load(points), bbox }
    }

    /// Indices of the points strictly closer than `radius` to (qx, qy), written to `out`
    /// (cleared first) in increasing order.
    pub(crate) fn within(&self, qx: f64, qy: f64, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        let r2 = radius * radius;
        // Most targets of a coupled solver lie far from every particle: answer them from
        // the bounding box without walking the tree.
        let dx = (self.bbox[0] - qx).max(qx - self.bbox[2]).max(0.0);
        let dy = (self.bbox[1] - qy).max(qy - self.bbox[3]).max(0.0);
        if dx * dx + dy * dy >= r2 {
            return;
        }
        // rstar keeps points at squared distance ≤ r2; the sum is rounded the same way as
        // here, so the strict test below drops exactly the points on the circle.
        let (mut lo, mut hi) = (u32::MAX, 0);
        out.extend(self.tree.locate_within_distance([qx, qy], r2).filter_map(|p| {
            let [px, py] = *p.geom();
            let (dx, dy) = (qx - px, qy - py);
            (dx * dx + dy * dy < r2).then(|| {
                lo = lo.min(p.data);
                hi = hi.max(p.data);
                p.data
            })
        }));
        // The tree returns points in spatial order, and sorting them took about a third of
        // a PSE rate evaluation on a 3025-particle lattice. When the indices span few 64-bit words (lattices, where
        // neighbours' indices are close), a bitmap orders them in one pass instead.
        if out.len() < 32 || ((hi >> 6) - (lo >> 6)) as usize >= out.len() {
            out.sort_unstable();
            return;
        }
        SCRATCH.with_borrow_mut(|words| {
            let (first, last) = ((lo >> 6) as usize, (hi >> 6) as usize);
            if words.len() <= last {
                words.resize(last + 1, 0);
            }
            for &j in out.iter() {
                words[(j >> 6) as usize] |= 1 << (j & 63);
            }
            out.clear();
            // Every word is left zero again for the next query.
            for (w, word) in words[first..=last].iter_mut().enumerate() {
                let mut bits = std::mem::take(word);
                while bits != 0 {
                    out.push(((first + w) as u32) << 6 | bits.trailing_zeros());
                    bits &= bits - 1;
                }
            }
        });
    }
}

thread_local! {
    /// Per-thread all-zero bitmap of point indices for [`Neighbours::within`].
    static SCRATCH: std::cell::RefCell<Vec<u64>> = const { std::cell::RefCell::new(Vec::new()) };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every index strictly within `r` of (qx, qy), ascending: the reference answer.
    fn brute_force(x: &[f64], y: &[f64], qx: f64, qy: f64, r: f64) -> Vec<u32> {
        (0..x.len()).filter(|&i| (qx - x[i]).powi(2) + (qy - y[i]).powi(2) < r * r).map(|i| i as u32).collect()
    }

    #[test]
    fn neighbour_search_matches_brute_force_on_lattices_and_clouds() {
        // A lattice (many shared coordinates, exact distances equal to the radius), a
        // coincident stack and far-away outliers.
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
        x.extend([1e12, -3e15, 2.5]);
        y.extend([-1e12, 7.0, 1e300]);
        let tree = Neighbours::new(&x, &y);
        let mut got = Vec::new();
        let queries = [(1.0, 1.0), (0.05, 3.0), (-0.3, -0.3), (1e12, -1e12), (2.5, 1e300), (6.0, 6.0), (0.1, 0.3)];
        for (qx, qy) in queries {
            for rq in [0.25, 0.1, 0.1000001, 1e13] {
                tree.within(qx, qy, rq, &mut got);
                assert_eq!(got, brute_force(&x, &y, qx, qy, rq), "query ({qx}, {qy}) radius {rq}");
            }
        }
    }

    #[test]
    fn neighbour_search_survives_what_kiddo_panics_on() {
        // 10,000 coincident points: kiddo's KdTree panics past 32 equal coordinates.
        let (x, y) = (vec![0.5; 10_000], vec![-0.25; 10_000]);
        let tree = Neighbours::new(&x, &y);
        let mut got = Vec::new();
        tree.within(0.5, -0.25, 1e-9, &mut got);
        assert_eq!(got, (0..10_000).collect::<Vec<u32>>());
        tree.within(0.5 + 2e-9, -0.25, 1e-9, &mut got);
        assert!(got.is_empty());

        // An 81×81 lattice: kiddo's ImmutableKdTree panics in optimize_stems ("mid > len").
        let h = 0.02;
        let (mut x, mut y) = (vec![], vec![]);
        for i in -40..=40 {
            for j in -40..=40 {
                x.push(i as f64 * h);
                y.push(j as f64 * h);
            }
        }
        let tree = Neighbours::new(&x, &y);
        for k in (0..x.len()).step_by(97) {
            for r in [h, 3.0 * h, 5.68 * h] {
                // Queries on lattice points (ties at the radius) and between them.
                for (qx, qy) in [(x[k], y[k]), (x[k] + 0.5 * h, y[k] - 0.3 * h)] {
                    tree.within(qx, qy, r, &mut got);
                    assert_eq!(got, brute_force(&x, &y, qx, qy, r), "query ({qx}, {qy}) radius {r}");
                }
            }
        }
        // An interior lattice point's neighbours within 1.5 h: itself and its 8 around it.
        tree.within(0.0, 0.0, 1.5 * h, &mut got);
        assert_eq!(got.len(), 9);

        // The same lattice with scrambled indices (neighbours' indices far apart, as after
        // convection), which orders the answers by sorting rather than by bitmap.
        let n = x.len();
        let perm: Vec<usize> = (0..n).map(|k| k * 1231 % n).collect();
        let (xs, ys): (Vec<f64>, Vec<f64>) = perm.iter().map(|&k| (x[k], y[k])).unzip();
        let tree = Neighbours::new(&xs, &ys);
        for k in (0..n).step_by(89) {
            for r in [3.0 * h, 5.68 * h, 20.0 * h] {
                tree.within(xs[k], ys[k], r, &mut got);
                assert_eq!(got, brute_force(&xs, &ys, xs[k], ys[k], r), "scrambled query {k} radius {r}");
            }
        }
    }
}
