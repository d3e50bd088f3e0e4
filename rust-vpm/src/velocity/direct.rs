//! Direct summation of the regularized Biot–Savart law (Eq. 9): O(N·M), exact to
//! round-off. It is the FMM's near field and, for small problems, the whole evaluation.
//!
//! The inner loops run over a fixed block of [`LANES`] targets per source so that LLVM
//! turns them into SIMD code without reassociating any sum: every target accumulates its
//! sources in the same order whatever the vector width or thread count, which keeps the
//! results bit-identical for 1 and 2 threads.

use crate::particles::Particles;
use crate::velocity::kernel;
use rayon::prelude::*;

/// Targets processed together in the vectorised loops.
pub const LANES: usize = 8;

/// Sources prepared for summation: position and the per-particle factors of Eq. 9,
/// k = Γ/(2π) and a = 1/(2σ²).
#[derive(Debug, Clone, Default)]
pub struct Sources {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub k: Vec<f64>,
    pub a: Vec<f64>,
}

impl Sources {
    /// Prepare particles (in the given order) for summation.
    pub fn from_particles(p: &Particles) -> Self {
        Sources {
            x: p.x.clone(),
            y: p.y.clone(),
            k: p.gamma.iter().map(|g| g * kernel::INV_2PI).collect(),
            a: p.sigma.iter().map(|s| 0.5 / (s * s)).collect(),
        }
    }

    /// Number of sources.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// A contiguous range of sources as slices.
    pub fn slice(&self, r: std::ops::Range<usize>) -> SourceSlice<'_> {
        SourceSlice { x: &self.x[r.clone()], y: &self.y[r.clone()], k: &self.k[r.clone()], a: &self.a[r] }
    }
}

/// Borrowed view of a run of sources.
#[derive(Debug, Clone, Copy)]
pub struct SourceSlice<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub k: &'a [f64],
    pub a: &'a [f64],
}

/// Number of output components: u, v, then ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y when gradients are on.
pub const fn components(gradient: bool) -> usize {
    if gradient {
        6
    } else {
        2
    }
}

/// Add the velocity (and with `gradient` the velocity gradient) that `src` induces at the
/// targets `tx, ty` to `out`, which holds `components(gradient)` values per target,
/// interleaved (target-major).
pub fn p2p(src: SourceSlice<'_>, tx: &[f64], ty: &[f64], gradient: bool, out: &mut [f64]) {
    let nc = components(gradient);
    debug_assert_eq!(out.len(), tx.len() * nc);
    let mut start = 0;
    while start < tx.len() {
        let (n, bx, by) = load_block(tx, ty, start);
        let o = &mut out[start * nc..(start + n) * nc];
        if gradient {
            let acc = block_gradient(src, &bx, &by);
            for l in 0..n {
                for c in 0..6 {
                    o[l * 6 + c] += acc[c][l];
                }
            }
        } else {
            let (au, av) = block_velocity(src, &bx, &by);
            for l in 0..n {
                o[l * 2] += au[l];
                o[l * 2 + 1] += av[l];
            }
        }
        start += n;
    }
}

/// Like [`p2p`], but each block of [`LANES`] targets sums the sources at least `r_cut` from
/// all of its targets with the point-vortex kernel, which has no exponential and costs a
/// third as much. Beyond r_cut the Gaussian term is below the tolerance (the same rule the
/// expansions obey, see [`crate::velocity::fmm::lists`]), so this changes nothing but the cost; `scratch`
/// holds the per-block gathers between calls.
pub fn p2p_split(
    src: SourceSlice<'_>,
    tx: &[f64],
    ty: &[f64],
    gradient: bool,
    r_cut: f64,
    scratch: &mut SplitScratch,
    out: &mut [f64],
) {
    let nc = components(gradient);
    let r2_cut = r_cut * r_cut;
    let mut start = 0;
    while start < tx.len() {
        let (n, bx, by) = load_block(tx, ty, start);
        let (x0, x1) =
            (bx.iter().copied().fold(f64::INFINITY, f64::min), bx.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let (y0, y1) =
            (by.iter().copied().fold(f64::INFINITY, f64::min), by.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        // One pass: the sources beyond r_cut of the whole block go straight into the
        // point-vortex sums, those within are set aside for the regularized kernel; no
        // copies of the far sources (most of them).
        scratch.near.clear();
        let far_reach = |j: usize| {
            let dx = (x0 - src.x[j]).max(src.x[j] - x1).max(0.0);
            let dy = (y0 - src.y[j]).max(src.y[j] - y1).max(0.0);
            let d2 = dx * dx + dy * dy;
            d2 >= r2_cut && d2 > 0.0
        };
        let o = &mut out[start * nc..(start + n) * nc];
        if gradient {
            let mut acc_far = [[0.0; LANES]; 6];
            for j in 0..src.x.len() {
                if far_reach(j) {
                    point_gradient(src.x[j], src.y[j], src.k[j], &bx, &by, &mut acc_far);
                } else {
                    scratch.near.push(&src, j);
                }
            }
            let near = scratch.near.slice(0..scratch.near.len());
            let acc = block_gradient(near, &bx, &by);
            for l in 0..n {
                for c in 0..6 {
                    o[l * 6 + c] += acc[c][l] + acc_far[c][l];
                }
            }
        } else {
            let (mut fu, mut fv) = ([0.0; LANES], [0.0; LANES]);
            for j in 0..src.x.len() {
                if far_reach(j) {
                    point_velocity(src.x[j], src.y[j], src.k[j], &bx, &by, &mut fu, &mut fv);
                } else {
                    scratch.near.push(&src, j);
                }
            }
            let near = scratch.near.slice(0..scratch.near.len());
            let (au, av) = block_velocity(near, &bx, &by);
            for l in 0..n {
                o[l * 2] += au[l] + fu[l];
                o[l * 2 + 1] += av[l] + fv[l];
            }
        }
        start += n;
    }
}

/// Reusable buffers of [`p2p_split`]: the sources near a block.
#[derive(Debug, Default)]
pub struct SplitScratch {
    near: Sources,
}

impl Sources {
    /// Empty the set, keeping its allocations.
    pub fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.k.clear();
        self.a.clear();
    }

    /// Append source `j` of `other`.
    #[inline]
    pub fn push(&mut self, other: &SourceSlice<'_>, j: usize) {
        self.x.push(other.x[j]);
        self.y.push(other.y[j]);
        self.k.push(other.k[j]);
        self.a.push(other.a[j]);
    }

    /// Append the sources `r` of `other`.
    pub fn extend_from(&mut self, other: &Sources, r: std::ops::Range<usize>) {
        self.x.extend_from_slice(&other.x[r.clone()]);
        self.y.extend_from_slice(&other.y[r.clone()]);
        self.k.extend_from_slice(&other.k[r.clone()]);
        self.a.extend_from_slice(&other.a[r]);
    }
}

/// The block of up to [`LANES`] targets from `start`: its size and coordinates, a short
/// block padded with its last target (whose extra results are computed and discarded).
#[inline(always)]
pub(crate) fn load_block(tx: &[f64], ty: &[f64], start: usize) -> (usize, [f64; LANES], [f64; LANES]) {
    let n = (tx.len() - start).min(LANES);
    let mut bx = [tx[start + n - 1]; LANES];
    let mut by = [ty[start + n - 1]; LANES];
    bx[..n].copy_from_slice(&tx[start..start + n]);
    by[..n].copy_from_slice(&ty[start..start + n]);
    (n, bx, by)
}

#[inline(always)]
fn block_velocity(src: SourceSlice<'_>, bx: &[f64; LANES], by: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let mut au = [0.0; LANES];
    let mut av = [0.0; LANES];
    for j in 0..src.x.len() {
        let (xj, yj, kj, aj) = (src.x[j], src.y[j], src.k[j], src.a[j]);
        for l in 0..LANES {
            let (u, v) = kernel::velocity(bx[l] - xj, by[l] - yj, kj, aj);
            au[l] += u;
            av[l] += v;
        }
    }
    (au, av)
}

#[inline(always)]
fn block_gradient(src: SourceSlice<'_>, bx: &[f64; LANES], by: &[f64; LANES]) -> [[f64; LANES]; 6] {
    let mut acc = [[0.0; LANES]; 6];
    for j in 0..src.x.len() {
        let (xj, yj, kj, aj) = (src.x[j], src.y[j], src.k[j], src.a[j]);
        for l in 0..LANES {
            let g = kernel::velocity_gradient(bx[l] - xj, by[l] - yj, kj, aj);
            for c in 0..6 {
                acc[c][l] += g[c];
            }
        }
    }
    acc
}

/// Add one point vortex's velocity (k = Γ/(2π)) at the block's targets.
#[inline(always)]
fn point_velocity(
    xj: f64,
    yj: f64,
    kj: f64,
    bx: &[f64; LANES],
    by: &[f64; LANES],
    au: &mut [f64; LANES],
    av: &mut [f64; LANES],
) {
    for l in 0..LANES {
        let (dx, dy) = (bx[l] - xj, by[l] - yj);
        let f = kj / (dx * dx + dy * dy);
        au[l] -= dy * f;
        av[l] += dx * f;
    }
}

/// Add one point vortex's velocity and gradient at the block's targets.
#[inline(always)]
fn point_gradient(xj: f64, yj: f64, kj: f64, bx: &[f64; LANES], by: &[f64; LANES], acc: &mut [[f64; LANES]; 6]) {
    for l in 0..LANES {
        let (dx, dy) = (bx[l] - xj, by[l] - yj);
        // F = 1/r², F' = −1/r⁴ in the formulas of `kernel::velocity_gradient`.
        let inv = 1.0 / (dx * dx + dy * dy);
        let f = kj * inv;
        let kdf2 = -2.0 * f * inv;
        acc[0][l] -= dy * f;
        acc[1][l] += dx * f;
        acc[2][l] -= kdf2 * dx * dy;
        acc[3][l] -= f + kdf2 * dy * dy;
        acc[4][l] += f + kdf2 * dx * dx;
        acc[5][l] += kdf2 * dx * dy;
    }
}

/// Direct summation over all sources for every target, parallel over blocks of targets.
/// Returns `components(gradient)` interleaved values per target.
pub fn direct_sum(src: &Sources, tx: &[f64], ty: &[f64], gradient: bool) -> Vec<f64> {
    let nc = components(gradient);
    let mut out = vec![0.0; tx.len() * nc];
    // Chunks of 64 targets: enough work per task, sources stay in cache across the chunk.
    const CHUNK: usize = 64;
    out.par_chunks_mut(CHUNK * nc).enumerate().for_each(|(c, o)| {
        let s = c * CHUNK;
        let e = (s + CHUNK).min(tx.len());
        p2p(src.slice(0..src.len()), &tx[s..e], &ty[s..e], gradient, o);
    });
    out
}

/// [`direct_sum`] with the point-vortex kernel for the pairs at least `r_cut` apart
/// ([`p2p_split`]): the same to the tolerance that set r_cut, at a third of the cost where
/// most pairs are beyond the Gaussian's reach (a vortex's particles on themselves).
pub fn direct_sum_split(src: &Sources, tx: &[f64], ty: &[f64], gradient: bool, r_cut: f64) -> Vec<f64> {
    let nc = components(gradient);
    let mut out = vec![0.0; tx.len() * nc];
    const CHUNK: usize = 64;
    out.par_chunks_mut(CHUNK * nc).enumerate().for_each_init(SplitScratch::default, |scratch, (c, o)| {
        let s = c * CHUNK;
        let e = (s + CHUNK).min(tx.len());
        p2p_split(src.slice(0..src.len()), &tx[s..e], &ty[s..e], gradient, r_cut, scratch, o);
    });
    out
}

/// Gaussian vorticity ω̂ (Eq. 4) and ∇²û at the targets by direct summation, for checking
/// the fast evaluators. Returns (ω̂, ∇²û_x, ∇²û_y) per target.
pub fn direct_vorticity_laplacian(src: &Sources, tx: &[f64], ty: &[f64]) -> Vec<[f64; 3]> {
    (0..tx.len())
        .into_par_iter()
        .map(|i| {
            let mut acc = [0.0; 3];
            for j in 0..src.len() {
                let (dx, dy) = (tx[i] - src.x[j], ty[i] - src.y[j]);
                acc[0] += kernel::vorticity(dx, dy, src.k[j], src.a[j]);
                let (lx, ly) = kernel::laplacian(dx, dy, src.k[j], src.a[j]);
                acc[1] += lx;
                acc[2] += ly;
            }
            acc
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocked_sum_equals_scalar_sum_for_ragged_sizes() {
        let mut p = Particles::new();
        for j in 0..37 {
            let t = j as f64;
            p.push((t * 0.37).sin(), (t * 0.91).cos(), 0.1 + (t * 0.5).sin(), 0.05 + 0.01 * (j % 3) as f64);
        }
        let src = Sources::from_particles(&p);
        let tx: Vec<f64> = (0..19).map(|i| (i as f64 * 0.13).cos()).collect();
        let ty: Vec<f64> = (0..19).map(|i| (i as f64 * 0.29).sin()).collect();
        for gradient in [false, true] {
            let out = direct_sum(&src, &tx, &ty, gradient);
            let nc = components(gradient);
            for i in 0..tx.len() {
                let mut want = [0.0; 6];
                for j in 0..src.len() {
                    let g = kernel::velocity_gradient(tx[i] - src.x[j], ty[i] - src.y[j], src.k[j], src.a[j]);
                    for c in 0..6 {
                        want[c] += g[c];
                    }
                }
                for c in 0..nc {
                    assert!((out[i * nc + c] - want[c]).abs() < 1e-13 * (1.0 + want[c].abs()));
                }
            }
        }
    }
}
