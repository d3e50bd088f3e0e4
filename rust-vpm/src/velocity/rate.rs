//! ∂û/∂t at fixed points by the chain rule through the particles (Eqs. 20–22): with
//! û(x) = Σ_j Γ_j K_σ(x − x_j),
//!
//!   ∂û/∂t(x) = Σ_j Γ̇_j K_σ(x − x_j) − Σ_j Γ_j (u_j·∇) K_σ(x − x_j),
//!
//! u_j = dx_j/dt (Eq. 21) and Γ̇_j the PSE rate (Eq. 8); the paper takes the strength term
//! by a backward difference (Eqs. 23–24), with the rate at hand it is exact.
//!
//! In complex form, the conjugate velocity of point vortices w = Σ_j c_j/(z − z_j) gives
//! ẇ = Σ_j ċ_j/(z − z_j) + c_j ż_j/(z − z_j)²: one more field with the same expansions and
//! translations as w, whose multipole and local coefficients are the time derivatives of
//! w's (`expansions::p2m_rate`, `p2l_rate`). So the FMM carries ∂û/∂t as one strength set
//! without gradient instead of the three (Γ̇, and Γu, Γv with gradients) a sum of fields
//! would need. Near a particle the regularized kernel is differentiated directly
//! ([`kernel::velocity_rate`]); beyond the Gaussian's reach the point-vortex form
//! ([`kernel::velocity_rate_point`]) is exact to the tolerance, as in [`direct::p2p_split`].

use crate::particles::Particles;
use crate::velocity::direct::{load_block, LANES};
use crate::velocity::kernel;
use rayon::prelude::*;

/// Moving particles prepared for the rate sums: position, k = Γ/(2π), a = 1/(2σ²),
/// k̇ = Γ̇/(2π) and velocity (u, v).
#[derive(Debug, Clone, Default)]
pub struct RateSources {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub k: Vec<f64>,
    pub a: Vec<f64>,
    pub kdot: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
}

impl RateSources {
    /// The particles with their rates Γ̇ (m²/s²) and velocities (u, v) (m/s), in `order`
    /// (all of them in their own order when None).
    pub fn new(p: &Particles, dgamma: &[f64], u: &[f64], v: &[f64], order: Option<&[u32]>) -> Self {
        let pick = |f: &dyn Fn(usize) -> f64| -> Vec<f64> {
            match order {
                Some(o) => o.iter().map(|&i| f(i as usize)).collect(),
                None => (0..p.len()).map(f).collect(),
            }
        };
        RateSources {
            x: pick(&|i| p.x[i]),
            y: pick(&|i| p.y[i]),
            k: pick(&|i| p.gamma[i] * kernel::INV_2PI),
            a: pick(&|i| 0.5 / (p.sigma[i] * p.sigma[i])),
            kdot: pick(&|i| dgamma[i] * kernel::INV_2PI),
            u: pick(&|i| u[i]),
            v: pick(&|i| v[i]),
        }
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Empty the set, keeping its allocations.
    pub fn clear(&mut self) {
        for c in self.columns_mut() {
            c.clear();
        }
    }

    /// Append the sources `r` of `other`.
    pub fn extend_from(&mut self, other: &RateSources, r: std::ops::Range<usize>) {
        for (c, o) in self.columns_mut().into_iter().zip(other.columns()) {
            c.extend_from_slice(&o[r.clone()]);
        }
    }

    fn columns(&self) -> [&Vec<f64>; 7] {
        [&self.x, &self.y, &self.k, &self.a, &self.kdot, &self.u, &self.v]
    }

    fn columns_mut(&mut self) -> [&mut Vec<f64>; 7] {
        [&mut self.x, &mut self.y, &mut self.k, &mut self.a, &mut self.kdot, &mut self.u, &mut self.v]
    }
}

/// Reusable buffers of [`p2p_rate_split`]: the sources near a block.
#[derive(Debug, Default)]
pub struct RateScratch {
    near: RateSources,
}

/// Add ∂û/∂t, ∂v̂/∂t (two values per target, interleaved) that `src` gives at the targets
/// to `out`: each block of [`LANES`] targets takes the regularized kernel for the sources
/// within `r_cut` of the block and the point-vortex kernel for the rest (Gaussian terms
/// beyond r_cut are below the tolerance, as in `direct::p2p_split`).
pub fn p2p_rate_split(
    src: &RateSources,
    range: std::ops::Range<usize>,
    tx: &[f64],
    ty: &[f64],
    r_cut: f64,
    scratch: &mut RateScratch,
    out: &mut [f64],
) {
    let r2_cut = r_cut * r_cut;
    let mut start = 0;
    while start < tx.len() {
        let (n, bx, by) = load_block(tx, ty, start);
        let [x0, x1] =
            [bx.iter().copied().fold(f64::INFINITY, f64::min), bx.iter().copied().fold(f64::NEG_INFINITY, f64::max)];
        let [y0, y1] =
            [by.iter().copied().fold(f64::INFINITY, f64::min), by.iter().copied().fold(f64::NEG_INFINITY, f64::max)];
        // One pass: far sources straight into the point-vortex sums, near ones set aside.
        scratch.near.clear();
        let mut far = [[0.0; LANES]; 2];
        for j in range.clone() {
            let dx = (x0 - src.x[j]).max(src.x[j] - x1).max(0.0);
            let dy = (y0 - src.y[j]).max(src.y[j] - y1).max(0.0);
            let d2 = dx * dx + dy * dy;
            if d2 >= r2_cut && d2 > 0.0 {
                let (xj, yj, kj, kd, uj, vj) = (src.x[j], src.y[j], src.k[j], src.kdot[j], src.u[j], src.v[j]);
                for l in 0..LANES {
                    let (du, dv) = kernel::velocity_rate_point(bx[l] - xj, by[l] - yj, kj, kd, uj, vj);
                    far[0][l] += du;
                    far[1][l] += dv;
                }
            } else {
                scratch.near.extend_from(src, j..j + 1);
            }
        }
        let near = block_rate(&scratch.near, &bx, &by);
        for l in 0..n {
            out[(start + l) * 2] += near[0][l] + far[0][l];
            out[(start + l) * 2 + 1] += near[1][l] + far[1][l];
        }
        start += n;
    }
}

#[inline(always)]
fn block_rate(src: &RateSources, bx: &[f64; LANES], by: &[f64; LANES]) -> [[f64; LANES]; 2] {
    let mut acc = [[0.0; LANES]; 2];
    for j in 0..src.len() {
        let (xj, yj, kj, aj, kd, uj, vj) = (src.x[j], src.y[j], src.k[j], src.a[j], src.kdot[j], src.u[j], src.v[j]);
        for l in 0..LANES {
            let (dx, dy) = (bx[l] - xj, by[l] - yj);
            let (du, dv) = kernel::velocity_rate(dx, dy, kj, aj, kd, uj, vj);
            acc[0][l] += du;
            acc[1][l] += dv;
        }
    }
    acc
}

/// ∂û/∂t at every target by direct summation over all sources (the regularized kernel
/// for every pair), two interleaved values per target.
pub fn direct_rate_sum(src: &RateSources, tx: &[f64], ty: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; tx.len() * 2];
    const CHUNK: usize = 64;
    out.par_chunks_mut(CHUNK * 2).enumerate().for_each(|(c, o)| {
        let s = c * CHUNK;
        let e = (s + CHUNK).min(tx.len());
        let mut start = s;
        while start < e {
            let (n, bx, by) = load_block(&tx[..e], &ty[..e], start);
            let acc = block_rate(src, &bx, &by);
            for l in 0..n {
                o[(start - s + l) * 2] += acc[0][l];
                o[(start - s + l) * 2 + 1] += acc[1][l];
            }
            start += n;
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::velocity::direct::{direct_sum, Sources};

    /// Particles with mixed strengths, cores, rates and velocities.
    fn cloud(n: usize) -> (Particles, Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut p = Particles::new();
        let (mut dg, mut u, mut v) = (vec![], vec![], vec![]);
        for j in 0..n {
            let t = j as f64;
            p.push(0.3 * (t * 0.37).sin(), 0.3 * (t * 0.91).cos(), 0.2 + (t * 0.5).sin(), 0.04 + 0.01 * (j % 3) as f64);
            dg.push(0.7 * (t * 1.3).cos());
            u.push(1.0 + 0.5 * (t * 0.7).sin());
            v.push(-0.4 + 0.3 * (t * 1.1).cos());
        }
        (p, dg, u, v)
    }

    #[test]
    fn the_rate_is_the_time_derivative_of_the_moving_cloud() {
        // Central difference in time of û at fixed points as the particles move and change.
        let (p, dg, u, v) = cloud(40);
        let tx: Vec<f64> = (0..21).map(|i| -0.5 + 0.05 * i as f64).collect();
        let ty: Vec<f64> = (0..21).map(|i| 0.4 - 0.037 * i as f64).collect();
        let rate = direct_rate_sum(&RateSources::new(&p, &dg, &u, &v, None), &tx, &ty);
        let dt = 1e-5;
        let moved = |s: f64| {
            let mut q = p.clone();
            for j in 0..q.len() {
                q.x[j] += s * dt * u[j];
                q.y[j] += s * dt * v[j];
                q.gamma[j] += s * dt * dg[j];
            }
            direct_sum(&Sources::from_particles(&q), &tx, &ty, false)
        };
        let (plus, minus) = (moved(1.0), moved(-1.0));
        let scale = rate.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        for i in 0..tx.len() * 2 {
            let fd = (plus[i] - minus[i]) / (2.0 * dt);
            assert!((rate[i] - fd).abs() < 1e-6 * scale, "{i}: {} vs {fd}", rate[i]);
        }
    }

    #[test]
    fn the_split_sum_equals_the_regularized_sum_beyond_the_cutoff_to_the_tolerance() {
        let (p, dg, u, v) = cloud(57);
        let src = RateSources::new(&p, &dg, &u, &v, None);
        let tx: Vec<f64> = (0..37).map(|i| (i as f64 * 0.13).cos() * 0.6).collect();
        let ty: Vec<f64> = (0..37).map(|i| (i as f64 * 0.29).sin() * 0.6).collect();
        let tol = 1e-10;
        let r_cut = kernel::gaussian_cutoff_radius(0.06, tol, true);
        let mut split = vec![0.0; tx.len() * 2];
        p2p_rate_split(&src, 0..src.len(), &tx, &ty, r_cut, &mut RateScratch::default(), &mut split);
        let full = direct_rate_sum(&src, &tx, &ty);
        let scale = full.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        for i in 0..split.len() {
            assert!((split[i] - full[i]).abs() < 1e-8 * scale, "{i}: {} vs {}", split[i], full[i]);
        }
    }
}
