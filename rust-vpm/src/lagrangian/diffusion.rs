//! Viscous diffusion of the particle strengths, Eq. 8 (dΓ/dt = ν ∇²ω V), by particle
//! strength exchange (PSE; Degond & Mas-Gallic 1989, Cottet & Koumoutsakos 2000 §5.3).
//!
//! PSE replaces the Laplacian by an integral operator that, discretised on the particles,
//! becomes an exchange of strength between neighbours:
//!
//!   dΓ_i/dt = (ν/ε²) Σ_j (V_i Γ_j − V_j Γ_i) η_ε(x_i − x_j),
//!   η_ε(x) = (4/(π ε²)) exp(−|x|²/ε²).
//!
//! η_ε = ε⁻² η(x/ε) with η(x) = (4/π) e^(−|x|²), whose second moments ∫ x_k x_l η dx = 2δ_kl
//! make the operator ν∇² + O(ε²) (second order). In Fourier space the continuous operator
//! is −νk² (1 − k²ε²/8 + …), so ε sets the scale below which diffusion is under-resolved.
//!
//! With equal volumes V_i = V the exchange term V(Γ_j − Γ_i)η_ij is exactly antisymmetric
//! in (i, j) (η_ij and η_ji are computed from the same squared distance), so Σ_i dΓ_i/dt is
//! zero up to the round-off of summing: total circulation is conserved. Σ Γ_i |x_i|² grows
//! at 4νΣΓ_i as in the continuum, as long as the particles cover the vorticity's support.

use crate::config::{fail, Check, Seg::Key};
use crate::error::{Result, VpmError};
use crate::lagrangian::neighbours::CellList;
use crate::particles::Particles;
use crate::velocity::direct::LANES;
use crate::velocity::kernel;
use serde::Deserialize;

/// Kernel values below this fraction of η_ε(0) are dropped: the neighbour cutoff radius is
/// r_cut = ε √(ln 1e14) ≈ 5.68 ε, so the neglected tail of each exchange is < 1e-14 relative.
pub const PSE_CUTOFF: f64 = 1e-14;

/// Where the classical RK4 stability region meets the negative real axis: |R(z)| = 1 at
/// z = −2.785293563405282 for R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
pub const RK4_REAL_STABILITY: f64 = 2.785_293_563_405_282;

/// PSE diffusion parameters. All particles share one volume `volume` = h² (the lattice
/// cell of Eq. 31) and one kernel width `epsilon`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diffusion {
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
    /// Particle volume V (m², an area in 2D), Eq. 8.
    pub volume: f64,
    /// PSE kernel width ε (m).
    pub epsilon: f64,
}

impl Diffusion {
    /// Check and build: ν ≥ 0, V > 0, ε > 0, all finite.
    pub fn new(nu: f64, volume: f64, epsilon: f64) -> Result<Self> {
        let bad = |name: &'static str, value: f64, reason: &str| {
            Err(VpmError::InvalidOption { name, value: value.to_string(), reason: reason.into() })
        };
        if !(nu.is_finite() && nu >= 0.0) {
            return bad("nu", nu, "the viscosity must be finite and non-negative");
        }
        if !(volume.is_finite() && volume > 0.0) {
            return bad("volume", volume, "the particle volume must be finite and positive");
        }
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return bad("epsilon", epsilon, "the PSE kernel width must be finite and positive");
        }
        Ok(Diffusion { nu, volume, epsilon })
    }

    /// The choice used by scenes: particles on a lattice of spacing `h` (V = h²) with
    /// Gaussian cores σ, and ε = √2 σ, so that η_ε ∝ exp(−r²/(2σ²)) has the same width as the
    /// particles' own vorticity ζ_σ (Eq. 6): diffusion is resolved down to the scale the
    /// particles represent, and for σ ≥ h the lattice sum of η_ε is accurate to ~e^(−2π²σ²/h²).
    pub fn for_lattice(nu: f64, h: f64, sigma: f64) -> Result<Self> {
        Self::new(nu, h * h, std::f64::consts::SQRT_2 * sigma)
    }

    /// Largest Δt (s) for which RK4 integration of the exchange is stable on a lattice:
    /// the operator's most negative eigenvalue is ≈ −4ν/ε² (the symbol 4ν(e^(−k²ε²/4) − 1)/ε²
    /// at the lattice's Nyquist wavenumber), and RK4 is stable on the negative real axis
    /// down to −2.785, so Δt ≤ 0.696 ε²/ν. Infinite for ν = 0. Clustered particles exchange
    /// with more neighbours and need a somewhat smaller step.
    pub fn max_stable_dt(&self) -> f64 {
        if self.nu == 0.0 {
            f64::INFINITY
        } else {
            RK4_REAL_STABILITY / 4.0 * self.epsilon * self.epsilon / self.nu
        }
    }

    /// Neighbour cutoff radius (m): where exp(−r²/ε²) = [`PSE_CUTOFF`].
    pub fn cutoff_radius(&self) -> f64 {
        self.epsilon * (1.0 / PSE_CUTOFF).ln().sqrt()
    }

    /// dΓ_i/dt (m²/s²) of every particle by PSE, written to `dgamma`.
    ///
    /// Each particle sums its neighbours in the cell list's fixed order (vectorised across
    /// particles, `CellList::sum_near`), so the result is identical for any number of
    /// threads.
    pub fn rate(&self, p: &Particles, dgamma: &mut [f64]) -> Result<()> {
        if dgamma.len() != p.len() {
            return Err(VpmError::LengthMismatch { what: "dgamma", got: dgamma.len(), expected: p.len() });
        }
        p.validate()?;
        let r_cut = self.cutoff_radius();
        let cells = CellList::new(&p.x, &p.y, r_cut);
        let gamma = cells.sorted(&p.gamma);
        let inv_eps2 = 1.0 / (self.epsilon * self.epsilon);
        // (ν/ε²) · V · 4/(π ε²): the common factor of every exchange term.
        let scale = self.nu * inv_eps2 * self.volume * 4.0 * std::f64::consts::FRAC_1_PI * inv_eps2;
        // Σ_j (Γ_j − Γ_i) η_j = Σ_j Γ_j η_j − Γ_i Σ_j η_j, η_j = exp(−r²/ε²)
        let sums = cells.sum_near(&p.x, &p.y, r_cut * r_cut, |dx, dy, j| {
            let eta: [f64; LANES] =
                std::array::from_fn(|l| kernel::exp_neg(-(dx[l] * dx[l] + dy[l] * dy[l]) * inv_eps2));
            [eta.map(|e| gamma[j] * e), eta]
        });
        for ((out, [ge, e]), gi) in dgamma.iter_mut().zip(sums).zip(&p.gamma) {
            *out = scale * (ge - gi * e);
        }
        Ok(())
    }
}

/// `[diffusion]`: particle strength exchange.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiffusionConfig {
    /// Switch; defaults to true when the table is present. false costs nothing.
    #[serde(default = "crate::config::yes")]
    pub enabled: bool,
    /// Kinematic viscosity ν (m²/s), ≥ 0.
    pub nu: f64,
}

impl DiffusionConfig {
    /// Range check of `[diffusion]`.
    pub(crate) fn check(&self) -> Check {
        if !(self.nu.is_finite() && self.nu >= 0.0) {
            return fail(
                vec![Key("diffusion"), Key("nu")],
                format!("the viscosity must be finite and >= 0, got {}", self.nu),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lattice Gaussian ω = exp(−r²/s²) of spacing h, Γ_i = ω h².
    fn lattice(h: f64, s: f64, half: i32) -> Particles {
        let mut p = Particles::new();
        for i in -half..=half {
            for j in -half..=half {
                let (x, y) = (i as f64 * h, j as f64 * h);
                p.push(x, y, (-(x * x + y * y) / (s * s)).exp() * h * h, h);
            }
        }
        p
    }

    #[test]
    fn rate_matches_the_laplacian_of_a_gaussian() {
        // ω = e^(−r²/s²): ∇²ω = (4r²/s⁴ − 4/s²) ω. PSE error is O(ε²/s²).
        let (h, s, nu) = (0.02, 0.2, 0.1);
        let p = lattice(h, s, 40);
        let d = Diffusion::for_lattice(nu, h, h).unwrap();
        let mut dg = vec![0.0; p.len()];
        d.rate(&p, &mut dg).unwrap();
        let mut worst: f64 = 0.0;
        let peak = 4.0 / (s * s) * nu * h * h;
        for (i, &got) in dg.iter().enumerate() {
            let r2 = p.x[i] * p.x[i] + p.y[i] * p.y[i];
            if r2 > 0.25 {
                continue; // near the lattice edge the missing neighbours bias the sum
            }
            let want = nu * (4.0 * r2 / s.powi(4) - 4.0 / (s * s)) * (-r2 / (s * s)).exp() * h * h;
            worst = worst.max((got - want).abs() / peak);
        }
        // ε²/s² = 2e-2: the leading error term νε²∇⁴ω/8 is ~1.2e-2 of the peak.
        assert!(worst < 2e-2, "worst relative error {worst}");
    }

    #[test]
    fn exchange_conserves_circulation_and_neighbour_search_is_complete() {
        // Scattered particles: compare with an all-pairs sum (no cutoff).
        let mut p = Particles::new();
        for k in 0..400 {
            let t = k as f64;
            p.push((t * 0.731).fract() - 0.5, (t * 0.377).fract() - 0.5, (t * 1.7).sin(), 0.03);
        }
        let d = Diffusion::new(0.01, 1e-3, 0.05).unwrap();
        let mut dg = vec![0.0; p.len()];
        d.rate(&p, &mut dg).unwrap();
        let total: f64 = dg.iter().sum();
        let size: f64 = dg.iter().map(|g| g.abs()).sum();
        assert!(total.abs() < 1e-13 * size, "Σ dΓ/dt = {total} of {size}");
        let scale = d.nu / d.epsilon.powi(2) * d.volume * 4.0 / (std::f64::consts::PI * d.epsilon.powi(2));
        for i in (0..p.len()).step_by(37) {
            let (mut want, mut mag) = (0.0, 0.0);
            for j in 0..p.len() {
                let r2 = (p.x[i] - p.x[j]).powi(2) + (p.y[i] - p.y[j]).powi(2);
                want += (p.gamma[j] - p.gamma[i]) * (-r2 / d.epsilon.powi(2)).exp();
                mag += (p.gamma[j] - p.gamma[i]).abs();
            }
            // Every dropped term is below PSE_CUTOFF·|ΔΓ|.
            assert!((dg[i] - scale * want).abs() <= 1e-13 * scale * mag, "{i}: {} vs {}", dg[i], scale * want);
        }
    }

    /// RK4 on dΓ/dt = PSE(Γ) alone, from a random (all wavenumbers) start: the largest
    /// |Γ| after `steps` steps of `dt`.
    fn pse_rk4_growth(d: &Diffusion, p: &Particles, dt: f64, steps: usize) -> f64 {
        let n = p.len();
        let mut q = p.clone();
        let mut stage = p.clone();
        let (mut k, mut acc) = (vec![0.0; n], vec![0.0; n]);
        for _ in 0..steps {
            acc.fill(0.0);
            stage.gamma.clone_from(&q.gamma);
            for (s, (w, c)) in [(1.0, 0.5), (2.0, 0.5), (2.0, 1.0), (1.0, 0.0)].into_iter().enumerate() {
                d.rate(&stage, &mut k).unwrap();
                for i in 0..n {
                    acc[i] += w * k[i];
                    if s < 3 {
                        stage.gamma[i] = q.gamma[i] + c * dt * k[i];
                    }
                }
            }
            for (g, a) in q.gamma.iter_mut().zip(&acc) {
                *g += dt / 6.0 * a;
            }
        }
        q.gamma.iter().fold(0.0, |m, g| m.max(g.abs()))
    }

    #[test]
    fn max_stable_dt_is_the_lattice_stability_limit() {
        let h = 0.1;
        let mut p = lattice(h, 1.0, 10);
        for (i, g) in p.gamma.iter_mut().enumerate() {
            *g = ((i as f64) * 0.7548776662).fract() - 0.5; // quasi-random, every mode present
        }
        let d = Diffusion::for_lattice(1.0, h, h).unwrap();
        let dt_max = d.max_stable_dt();
        assert!((dt_max - 0.696 * 2.0 * h * h).abs() < 1e-3 * dt_max);
        let below = pse_rk4_growth(&d, &p, 0.95 * dt_max, 100);
        let above = pse_rk4_growth(&d, &p, 1.05 * dt_max, 100);
        assert!(below < 0.5, "stable step grew to {below}");
        assert!(above > 1e6, "unstable step only reached {above}");
        assert_eq!(Diffusion::new(0.0, 1.0, 1.0).unwrap().max_stable_dt(), f64::INFINITY);
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        assert!(matches!(Diffusion::new(-1.0, 1.0, 1.0), Err(VpmError::InvalidOption { name: "nu", .. })));
        assert!(matches!(Diffusion::new(1.0, 0.0, 1.0), Err(VpmError::InvalidOption { name: "volume", .. })));
        assert!(matches!(Diffusion::new(1.0, 1.0, f64::NAN), Err(VpmError::InvalidOption { name: "epsilon", .. })));
        let d = Diffusion::new(1.0, 1.0, 1.0).unwrap();
        let p = lattice(0.1, 0.3, 2);
        assert!(matches!(d.rate(&p, &mut [0.0; 3]), Err(VpmError::LengthMismatch { .. })));
    }
}
