//! Seeding particles from CFD vorticity (§II.C.4, Eqs. 26–33): the building blocks.
//!
//! - [`spacing`]: h = u_ref Δt (Eq. 26), so that no vorticity crosses a seeding line
//!   between two seedings.
//! - [`SeedingLine`]: N = L/h particles along a straight line of any orientation (Eq. 27,
//!   with the line's length L in place of y_max − y_min), σ = h/β (Eq. 28).
//! - [`Idw`]: the vorticity at the particle centres from the CFD cell centres by inverse
//!   distance weighting with power p (Eqs. 29–30; the paper uses p = 7), over the k nearest
//!   cells found by an R*-tree, so the cost does not grow with the mesh.
//! - [`line_strengths`]: the strengths Γ from A Γ = ω (Eqs. 32–33), A_ij = ζ_σ(x_j − x_i),
//!   rather than Γ = ω h² (Eq. 31). With overlapping cores (β = 0.5 gives σ = 2h) A is
//!   nearly singular: its alternating mode has eigenvalue ~1e-8 of the largest, so a plain
//!   solve returns odd–even strengths. As the paper does, fourth-order dissipation is added:
//!
//!     (A + μ ζ_σ(0) D₄) Γ = ω,   D₄ = D₂ᵀD₂,  D₂ the second difference along the line,
//!
//!   where the dimensionless weight μ multiplies the kernel's peak ζ_σ(0) = 1/(2πσ²) so it
//!   does not depend on units. D₄ is zero on linear strength profiles and 16 on the
//!   alternating one. The dissipation leaves smooth strengths almost untouched and damps the
//!   odd–even mode by a factor of ~16μ/λ_min. With the default μ = [`DEFAULT_DISSIPATION`]
//!   (1e-3) the test below reproduces a Lamb–Oseen profile at the centres to 1e-5 of its
//!   peak. Its strengths are as smooth as the exact deconvolved profile, and positive, even
//!   with odd–even noise of 1e-6 of the peak in ω. At μ = 1e-4 that noise still showed as
//!   ±0.3% odd–even tails; at μ = 0 it dominates.
//!
//! How these are put together in a solver (what a seeded particle takes from the mesh,
//! which particles enter A, conditional seeding) is the seeding issue's, not this module's.

use crate::error::{Result, VpmError};
use nalgebra::{DMatrix, DVector};
use rstar::primitives::GeomWithData;
use rstar::RTree;
use std::f64::consts::PI;

/// Default weight μ of the fourth-order dissipation in [`line_strengths`].
pub const DEFAULT_DISSIPATION: f64 = 1e-3;

/// Particle spacing h = u_ref Δt (m) of Eq. 26.
pub fn spacing(u_ref: f64, dt: f64) -> Result<f64> {
    let h = u_ref * dt;
    if !(h.is_finite() && h > 0.0) {
        return Err(VpmError::InvalidOption {
            name: "seeding spacing",
            value: format!("u_ref = {u_ref}, dt = {dt}"),
            reason: "u_ref·dt must be finite and > 0".into(),
        });
    }
    Ok(h)
}

/// A straight seeding line from `a` to `b` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedingLine {
    pub a: (f64, f64),
    pub b: (f64, f64),
}

impl SeedingLine {
    /// Centres of N = max(1, round(L/h)) equal pieces of the line (Eq. 27), and the actual
    /// spacing L/N (m).
    pub fn points(&self, h: f64) -> Result<(Vec<f64>, Vec<f64>, f64)> {
        let (dx, dy) = (self.b.0 - self.a.0, self.b.1 - self.a.1);
        let length = dx.hypot(dy);
        if !(length.is_finite() && length > 0.0) {
            return Err(VpmError::InvalidOption {
                name: "seeding line",
                value: format!("{:?} -> {:?}", self.a, self.b),
                reason: "the line must have a finite, non-zero length".into(),
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(VpmError::InvalidOption {
                name: "seeding spacing",
                value: h.to_string(),
                reason: "must be finite and > 0".into(),
            });
        }
        let n = ((length / h).round() as usize).max(1);
        let (x, y) = (0..n)
            .map(|k| {
                let s = (k as f64 + 0.5) / n as f64;
                (self.a.0 + s * dx, self.a.1 + s * dy)
            })
            .unzip();
        Ok((x, y, length / n as f64))
    }
}

/// Inverse-distance weighting of values given at scattered points (Eqs. 29–30).
pub struct Idw {
    tree: RTree<GeomWithData<[f64; 2], u32>>,
    values: Vec<f64>,
    power: f64,
    neighbours: usize,
}

impl Idw {
    /// Values `w` at points (x, y) (CFD cell centres), weights d^(−power) over the
    /// `neighbours` nearest points.
    pub fn new(x: &[f64], y: &[f64], w: &[f64], power: f64, neighbours: usize) -> Result<Self> {
        for (what, len) in [("y", y.len()), ("values", w.len())] {
            if len != x.len() {
                return Err(VpmError::LengthMismatch { what, got: len, expected: x.len() });
            }
        }
        crate::evaluate::validate_targets(x, y)?;
        if let Some(i) = w.iter().position(|v| !v.is_finite()) {
            return Err(VpmError::InvalidTarget { index: i, field: "value", value: w[i] });
        }
        if !(power.is_finite() && power > 0.0) || neighbours == 0 || x.is_empty() {
            return Err(VpmError::InvalidOption {
                name: "inverse distance weighting",
                value: format!("power {power}, {neighbours} neighbours, {} points", x.len()),
                reason: "needs power > 0, at least one neighbour and one point".into(),
            });
        }
        let points = x
            .iter()
            .zip(y)
            .enumerate()
            .map(|(i, (&xi, &yi))| GeomWithData::new([xi, yi], u32::try_from(i).expect("more than u32::MAX points")))
            .collect();
        Ok(Idw { tree: RTree::bulk_load(points), values: w.to_vec(), power, neighbours })
    }

    /// The weighted value at (x, y): the value of a coincident point if there is one.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for p in self.tree.nearest_neighbor_iter(&[x, y]).take(self.neighbours) {
            let [px, py] = *p.geom();
            let d2 = (x - px) * (x - px) + (y - py) * (y - py);
            let value = self.values[p.data as usize];
            if d2 == 0.0 {
                return value;
            }
            let s = d2.powf(-0.5 * self.power);
            num += s * value;
            den += s;
        }
        num / den
    }
}

/// Strengths Γ (m²/s) of particles of core `sigma` (m) at (x, y), in order along a
/// seeding line, whose field reproduces the vorticity `omega` (1/s) at their centres:
/// (A + μ ζ_σ(0) D₄) Γ = ω (module notes), μ = `dissipation` ≥ 0.
pub fn line_strengths(x: &[f64], y: &[f64], sigma: f64, omega: &[f64], dissipation: f64) -> Result<Vec<f64>> {
    let n = x.len();
    for (what, len) in [("y", y.len()), ("omega", omega.len())] {
        if len != n {
            return Err(VpmError::LengthMismatch { what, got: len, expected: n });
        }
    }
    if !(sigma.is_finite() && sigma > 0.0 && dissipation.is_finite() && dissipation >= 0.0) {
        return Err(VpmError::InvalidOption {
            name: "line strengths",
            value: format!("sigma {sigma}, dissipation {dissipation}"),
            reason: "needs sigma > 0 and dissipation >= 0".into(),
        });
    }
    let zeta0 = 1.0 / (2.0 * PI * sigma * sigma);
    let inv2s2 = 0.5 / (sigma * sigma);
    let mut a = DMatrix::from_fn(n, n, |i, j| {
        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
        zeta0 * (-(dx * dx + dy * dy) * inv2s2).exp()
    });
    // D₄ = D₂ᵀD₂ with D₂ the (n − 2) × n second-difference matrix.
    let w = dissipation * zeta0;
    for r in 0..n.saturating_sub(2) {
        let row = [(r, 1.0), (r + 1, -2.0), (r + 2, 1.0)];
        for &(i, ci) in &row {
            for &(j, cj) in &row {
                a[(i, j)] += w * ci * cj;
            }
        }
    }
    let rhs = DVector::from_column_slice(omega);
    let solved = a.clone().cholesky().map(|c| c.solve(&rhs)).or_else(|| a.lu().solve(&rhs));
    let gamma = solved.ok_or_else(|| VpmError::InvalidOption {
        name: "line strengths",
        value: format!("{n} particles, sigma {sigma}, dissipation {dissipation}"),
        reason: "the system is singular: raise the dissipation".into(),
    })?;
    if let Some(i) = gamma.iter().position(|g| !g.is_finite()) {
        return Err(VpmError::InvalidParticle { index: i, field: "gamma", value: gamma[i], reason: "not finite" });
    }
    Ok(gamma.iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::lamb_oseen_vorticity;
    use crate::vorticity::vorticity_at;
    use crate::Particles;

    #[test]
    fn spacing_and_line_points() {
        assert_eq!(spacing(2.0, 0.01).unwrap(), 0.02);
        assert!(spacing(1.0, -0.1).is_err());
        let line = SeedingLine { a: (1.0, -0.5), b: (1.0, 0.5) };
        let (x, y, h) = line.points(0.1).unwrap();
        assert_eq!(x.len(), 10);
        assert!((h - 0.1).abs() < 1e-15 && x.iter().all(|&v| v == 1.0));
        assert!((y[0] + 0.45).abs() < 1e-15 && (y[9] - 0.45).abs() < 1e-15);
        // Any orientation: a diagonal line keeps the spacing along itself.
        let (x, y, h) = SeedingLine { a: (0.0, 0.0), b: (0.3, 0.4) }.points(0.05).unwrap();
        assert_eq!(x.len(), 10);
        assert!(((x[1] - x[0]).hypot(y[1] - y[0]) - h).abs() < 1e-15);
    }

    /// IDW gives node values at nodes and converges to a smooth field as the cloud refines.
    #[test]
    fn idw_reproduces_a_smooth_field() {
        let field = |x: f64, y: f64| lamb_oseen_vorticity(0.5, 0.01, x * x + y * y);
        let error = |h: f64| {
            let n = (1.0 / h) as i32;
            let (mut x, mut y, mut w) = (vec![], vec![], vec![]);
            for i in -n..=n {
                for j in -n..=n {
                    let (a, b) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                    x.push(a);
                    y.push(b);
                    w.push(field(a, b));
                }
            }
            let idw = Idw::new(&x, &y, &w, 7.0, 8).unwrap();
            assert_eq!(idw.at(x[5], y[5]), w[5]);
            let probes: Vec<(f64, f64)> = (0..50).map(|k| (-0.3 + 0.012 * k as f64, 0.013 * k as f64 - 0.2)).collect();
            let peak = field(0.0, 0.0);
            probes.iter().map(|&(a, b)| (idw.at(a, b) - field(a, b)).abs() / peak).fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(0.05), error(0.0125));
        assert!(fine < 0.35 * coarse, "IDW error {coarse:.3e} -> {fine:.3e} on refining 4x");
        assert!(fine < 0.05, "IDW error {fine:.3e} of the peak on h = r_c/8");
    }

    /// Across a Lamb–Oseen core with β = 0.5 (σ = 2h): the dissipated solve reproduces ω at
    /// the particle centres to 1e-4 of the peak with smooth strengths, where the plain solve
    /// of a slightly noisy ω (1e-6 of the peak, less than any CFD interpolation) returns
    /// strengths dominated by the odd–even mode.
    #[test]
    fn line_strengths_reproduce_the_vorticity_smoothly() {
        let (gamma, rc2) = (0.5, 0.01);
        let line = SeedingLine { a: (0.0, -0.4), b: (0.0, 0.4) };
        let h = 0.02;
        let sigma = h / 0.5;
        let (x, y, h) = line.points(h).unwrap();
        let peak = lamb_oseen_vorticity(gamma, rc2, 0.0);
        let omega: Vec<f64> = y
            .iter()
            .enumerate()
            .map(|(k, &b)| lamb_oseen_vorticity(gamma, rc2, b * b) + peak * 1e-6 * if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let roughness = |g: &[f64]| {
            let second: f64 = g.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).powi(2)).sum();
            (second / g.iter().map(|v| v * v).sum::<f64>()).sqrt()
        };
        let smooth = line_strengths(&x, &y, sigma, &omega, DEFAULT_DISSIPATION).unwrap();
        let p = Particles::from_columns(x.clone(), y.clone(), smooth.clone(), vec![sigma; x.len()]).unwrap();
        let back = vorticity_at(&p, &x, &y, 1e-12).unwrap();
        let worst = back.iter().zip(&omega).map(|(a, b)| (a - b).abs() / peak).fold(0.0, f64::max);
        // Measured: 9.5e-6 of the peak.
        assert!(worst < 1e-4, "dissipated solve reproduces ω to {worst:.3e} of the peak");
        let plain = line_strengths(&x, &y, sigma, &omega, 0.0).unwrap();
        let (rs, rp) = (roughness(&smooth), roughness(&plain));
        // The exact answer along the line is the Gaussian deconvolved by the cores, of
        // variance r_c²/2 − σ²: as smooth as that, and no smoother.
        let s2 = rc2 / 2.0 - sigma * sigma;
        let exact: Vec<f64> = y.iter().map(|b| (-b * b / (2.0 * s2)).exp()).collect();
        let re = roughness(&exact);
        assert!(rs < 1.2 * re, "dissipated strengths roughness {rs:.3e}, exact profile {re:.3e}");
        assert!(rp > 10.0 * rs, "plain solve roughness {rp:.3e} vs dissipated {rs:.3e}");
        // No sign changes from ringing: the strengths stay (numerically) non-negative.
        let g_max = smooth.iter().cloned().fold(0.0, f64::max);
        let g_min = smooth.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(g_min > -1e-3 * g_max, "negative strengths of a positive vortex: {g_min:e} vs {g_max:e}: {smooth:?}");
        assert!((h - 0.02).abs() < 1e-15);
    }
}
