//! Particle strengths along a seeding line from the vorticity at their centres: A Γ = ω
//! (Eqs. 32–33), A_ij = ζ_σ(x_j − x_i), rather than Γ = ω h² (Eq. 31). With overlapping
//! cores (β = 0.5 gives σ = 2h) A is nearly singular: its alternating mode has eigenvalue
//! ~1e-8 of the largest, so a plain solve returns odd–even strengths. As the paper does,
//! fourth-order dissipation is added:
//!
//!   (A + μ ζ_σ(0) D₄) Γ = ω,   D₄ = D₂ᵀD₂,  D₂ the second difference along the line,
//!
//! where the dimensionless weight μ multiplies the kernel's peak ζ_σ(0) = 1/(2πσ²) so it
//! does not depend on units. D₄ is zero on linear strength profiles and 16 on the
//! alternating one. The dissipation leaves smooth strengths almost untouched and damps the
//! odd–even mode by a factor of ~16μ/λ_min. With the default μ = [`DEFAULT_DISSIPATION`]
//! (1e-3) the test below reproduces a Lamb–Oseen profile at the centres to 1e-5 of its
//! peak. Its strengths are as smooth as the exact deconvolved profile, and positive, even
//! with odd–even noise of 1e-6 of the peak in ω. At μ = 1e-4 that noise still showed as
//! ±0.3% odd–even tails; at μ = 0 it dominates.

use crate::error::{Result, VpmError};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Default weight μ of the fourth-order dissipation in [`line_strengths`].
pub const DEFAULT_DISSIPATION: f64 = 1e-3;

/// Σ_{k≥0} exp(−k²h²/(2σ²)): at a point of a new seeding line, the field of that line and
/// of the lines seeded before it (k h downstream in a stream at u_ref), per unit of the
/// line's own. A steady stream of vorticity ω crossing the line is carried exactly
/// (Γ = ω h²) when each line solves A Γ = ω̃ / row_overlap: ω̃ at the line is then
/// ω (1 − (Σ₀ − 1)/Σ_all), and Σ_all = 2Σ₀ − 1 (lines on both sides) gives Γ = ω h².
/// Without the division the particles settle at Σ_all/Σ₀ ω and the mesh at the negative
/// difference (the transfer removes every line's field from ω̃ everywhere).
pub fn row_overlap(h: f64, sigma: f64) -> f64 {
    (0..200).map(|k| (-((k as f64 * h).powi(2)) / (2.0 * sigma * sigma)).exp()).take_while(|&c| c > 1e-16).sum()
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
    use crate::coupling::seeding::line::SeedingLine;
    use crate::lagrangian::vortices::lamb_oseen_vorticity;
    use crate::lagrangian::vorticity::vorticity_at;
    use crate::particles::Particles;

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

    /// Σ_{k≥0} exp(−k²β²/2): 3.0 at β = 0.5 (σ = 2h), 1.75 at β = 1; 1 without overlap.
    #[test]
    fn row_overlap_sums_the_lines_downstream() {
        assert!((row_overlap(0.01, 0.02) - 3.0066).abs() < 1e-3, "{}", row_overlap(0.01, 0.02));
        assert!((row_overlap(0.02, 0.02) - 1.7535).abs() < 1e-3);
        assert!((row_overlap(1.0, 0.01) - 1.0).abs() < 1e-12);
    }
}
