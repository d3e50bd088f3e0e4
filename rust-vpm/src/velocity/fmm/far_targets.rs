//! Targets far from the whole particle cloud: one multipole expansion (Eqs. 16, 18) of all
//! particles about the cloud's centre, evaluated by M2P with as many terms as each
//! target's distance needs, instead of the tree (see [`super::evaluate_many`]).

use crate::particles::Particles;
use crate::velocity::fmm::expansions as ex;
use crate::velocity::fmm::strength::Strength;
use crate::velocity::result::{Evaluation, Gradient, Induced, Timings};
use num_complex::Complex64 as C64;
use rayon::prelude::*;
use std::time::Instant;

/// Targets beyond R/FAR_RATIO of a particle cloud of radius R take its single multipole
/// (see [`super::evaluate_many`]). Closer than the tree's separation (0.45), so the far
/// expansion carries more terms; the near disc, where the tree costs ~1 µs a target, is
/// then (0.45/0.6)² = 0.56 times the area.
pub const FAR_RATIO: f64 = 0.6;

/// Far targets evaluated together, one per lane.
const FAR_LANES: usize = 8;

/// η = ρ/(z − z_c) and (R/|z − z_c|)² of a block of far targets, real and imaginary parts
/// in lanes so that the series below vectorise across targets.
#[derive(Default)]
struct Lanes {
    re: [f64; FAR_LANES],
    im: [f64; FAR_LANES],
    ratio2: [f64; FAR_LANES],
}

impl Lanes {
    fn set(&mut self, l: usize, d: C64, rho: f64) {
        let d2 = d.norm_sqr();
        (self.re[l], self.im[l]) = (rho * d.re / d2, -rho * d.im / d2);
        self.ratio2[l] = rho * rho / d2;
    }

    /// [`ex::m2p_at`] in every lane: [w (re, im), dw/dz (re, im)].
    #[inline(always)]
    fn m2p(&self, m: &[C64], rho: f64, gradient: bool) -> [[[f64; FAR_LANES]; 2]; 2] {
        let p = m.len();
        let (er, ei) = (&self.re, &self.im);
        let mut sr = [m[p - 1].re; FAR_LANES];
        let mut si = [m[p - 1].im; FAR_LANES];
        for k in (0..p - 1).rev() {
            for l in 0..FAR_LANES {
                let r = sr[l] * er[l] - si[l] * ei[l] + m[k].re;
                si[l] = sr[l] * ei[l] + si[l] * er[l] + m[k].im;
                sr[l] = r;
            }
        }
        let mut w = [[0.0; FAR_LANES]; 2];
        for l in 0..FAR_LANES {
            w[0][l] = (sr[l] * er[l] - si[l] * ei[l]) / rho;
            w[1][l] = (sr[l] * ei[l] + si[l] * er[l]) / rho;
        }
        let mut dw = [[0.0; FAR_LANES]; 2];
        if gradient {
            let top = m[p - 1] * (p as f64);
            let (mut gr, mut gi) = ([top.re; FAR_LANES], [top.im; FAR_LANES]);
            for k in (0..p - 1).rev() {
                let c = m[k] * ((k + 1) as f64);
                for l in 0..FAR_LANES {
                    let r = gr[l] * er[l] - gi[l] * ei[l] + c.re;
                    gi[l] = gr[l] * ei[l] + gi[l] * er[l] + c.im;
                    gr[l] = r;
                }
            }
            // dw = −g η² / ρ²
            for l in 0..FAR_LANES {
                let (e2r, e2i) = (er[l] * er[l] - ei[l] * ei[l], 2.0 * er[l] * ei[l]);
                dw[0][l] = -(gr[l] * e2r - gi[l] * e2i) / (rho * rho);
                dw[1][l] = -(gr[l] * e2i + gi[l] * e2r) / (rho * rho);
            }
        }
        [w, dw]
    }
}

/// The particle cloud's centre and radius, and which targets are far from it.
pub(super) struct FarCloud {
    /// Centre z_c of the particles' bounding box and the largest distance R of a particle
    /// from it (m).
    zc: C64,
    radius: f64,
    /// Indices of the targets evaluated through the tree, and of those far from the cloud.
    near: Vec<usize>,
    far: Vec<usize>,
}

impl FarCloud {
    /// The split of the targets, or None when no target is far (or the cloud is a point or
    /// empty): then every target goes through the tree.
    pub(super) fn split(particles: &Particles, tx: &[f64], ty: &[f64], r_cut: f64) -> Option<Self> {
        let n = particles.len();
        if n == 0 || tx.is_empty() {
            return None;
        }
        let [x0, y0, x1, y1] = particles.bounding_box();
        let zc = C64::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let radius =
            (0..n).map(|i| (C64::new(particles.x[i], particles.y[i]) - zc).norm_sqr()).fold(0.0, f64::max).sqrt();
        let separation = (radius / FAR_RATIO).max(radius + r_cut);
        let s2 = separation * separation;
        let far: Vec<bool> =
            tx.par_iter().zip(ty).with_min_len(1024).map(|(&x, &y)| (C64::new(x, y) - zc).norm_sqr() >= s2).collect();
        let n_far = far.iter().filter(|&&f| f).count();
        if n_far == 0 || radius == 0.0 {
            return None;
        }
        let near = (0..tx.len()).filter(|&k| !far[k]).collect();
        let far = (0..tx.len()).filter(|&k| far[k]).collect();
        Some(FarCloud { zc, radius, near, far })
    }

    /// Coordinates of the near targets, in order.
    pub(super) fn near_targets(&self, tx: &[f64], ty: &[f64]) -> (Vec<f64>, Vec<f64>) {
        self.near.iter().map(|&k| (tx[k], ty[k])).unzip()
    }

    /// u, v, ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y of every strength set at every far target: six
    /// values per set, the sets side by side, far target after far target. `order` is the
    /// tree's expansion order p, whose tolerance the far expansion meets.
    pub(super) fn far_values(
        &self,
        particles: &Particles,
        strengths: &[Strength],
        tx: &[f64],
        ty: &[f64],
        order: usize,
    ) -> Vec<f64> {
        let (zc, radius) = (self.zc, self.radius);
        // Terms decay as (R/|z − z_c|)^k: the tolerance the tree's order p was chosen for,
        // 0.45^(p − 2), takes p_far terms at the nearest far target (ratio FAR_RATIO) and k
        // terms once the ratio is below that tolerance^(1/(k − 2)) (the 2 covers the
        // gradient's extra factor k).
        let tol_of_order = ex::CONVERGENCE_RATIO.powi(order as i32 - 2);
        let p = (tol_of_order.ln() / FAR_RATIO.ln()).ceil() as usize + 2;
        // (squared, to compare with |z − z_c|² without a square root)
        let ratio2_for_terms: Vec<f64> =
            (0..=p).map(|k| if k < 3 { 0.0 } else { tol_of_order.powf(2.0 / (k - 2) as f64) }).collect();
        let multipoles: Vec<Vec<C64>> = strengths
            .iter()
            .map(|set| {
                let mut m = vec![C64::new(0.0, 0.0); p];
                set.p2m(&particles.x, &particles.y, zc.re, zc.im, radius, &mut m);
                m
            })
            .collect();
        // All strength sets at once per block of far targets: one η and one term count for
        // all, the series summed across the block's lanes (vectorised).
        let width = 6 * strengths.len();
        let mut far_vals = vec![0.0; self.far.len() * width];
        let gradients: Vec<bool> = strengths.iter().map(Strength::gradient).collect();
        far_vals.par_chunks_mut(width * FAR_LANES).zip(self.far.par_chunks(FAR_LANES)).with_min_len(64).for_each(
            |(o, block)| {
                let mut lanes = Lanes::default();
                for (l, &k) in block.iter().enumerate() {
                    lanes.set(l, C64::new(tx[k], ty[k]) - zc, radius);
                }
                // padding lanes repeat the first target
                for l in block.len()..FAR_LANES {
                    lanes.set(l, C64::new(tx[block[0]], ty[block[0]]) - zc, radius);
                }
                let ratio2 = lanes.ratio2.iter().copied().fold(0.0, f64::max);
                let terms = (3..=p).find(|&t| ratio2 <= ratio2_for_terms[t]).unwrap_or(p);
                for (s, (m, &gradient)) in multipoles.iter().zip(&gradients).enumerate() {
                    let [w, dw] = lanes.m2p(&m[..terms], radius, gradient);
                    for l in 0..block.len() {
                        // As in the leaf pass: w = u − iv, dw/dz = ∂u/∂x − i ∂v/∂x (irrotational here).
                        let (wr, wi, gr, gi) = (w[0][l], w[1][l], dw[0][l], dw[1][l]);
                        o[l * width + 6 * s..l * width + 6 * s + 6].copy_from_slice(&[wr, -wi, gr, -gi, -gi, -gr]);
                    }
                }
            },
        );
        far_vals
    }

    /// Each strength set's evaluation at all `m` targets, from the tree's at the near
    /// targets and [`FarCloud::far_values`]; `t0` is when the near evaluation started.
    pub(super) fn merge(
        &self,
        strengths: &[Strength],
        near: Vec<Evaluation>,
        far_vals: &[f64],
        m: usize,
        t0: Instant,
    ) -> Vec<Evaluation> {
        let width = 6 * strengths.len();
        strengths
            .iter()
            .zip(near)
            .enumerate()
            .map(|(s, (set, ne))| {
                let gradient = set.gradient();
                let mut induced = Induced {
                    u: vec![0.0; m],
                    v: vec![0.0; m],
                    gradient: gradient.then(|| Gradient {
                        dudx: vec![0.0; m],
                        dudy: vec![0.0; m],
                        dvdx: vec![0.0; m],
                        dvdy: vec![0.0; m],
                    }),
                };
                for (j, &k) in self.far.iter().enumerate() {
                    let o = &far_vals[j * width + 6 * s..j * width + 6 * s + 6];
                    induced.u[k] = o[0];
                    induced.v[k] = o[1];
                    if let Some(g) = induced.gradient.as_mut() {
                        (g.dudx[k], g.dudy[k], g.dvdx[k], g.dvdy[k]) = (o[2], o[3], o[4], o[5]);
                    }
                }
                self.scatter_near(&ne.induced, &mut induced);
                Evaluation {
                    induced,
                    method: ne.method,
                    timings: Timings {
                        tree: ne.timings.tree,
                        evaluate: ne.timings.evaluate + t0.elapsed().as_secs_f64() / strengths.len() as f64,
                    },
                }
            })
            .collect()
    }

    /// Copy the near targets' values into their places among all targets.
    fn scatter_near(&self, near: &Induced, all: &mut Induced) {
        for (j, &k) in self.near.iter().enumerate() {
            all.u[k] = near.u[j];
            all.v[k] = near.v[j];
            if let (Some(g), Some(gn)) = (all.gradient.as_mut(), near.gradient.as_ref()) {
                g.dudx[k] = gn.dudx[j];
                g.dudy[k] = gn.dudy[j];
                g.dvdx[k] = gn.dvdx[j];
                g.dvdy[k] = gn.dvdy[j];
            }
        }
    }
}
