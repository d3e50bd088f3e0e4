//! Lattice strengths whose blob field reproduces a given vorticity at the nodes: A Γ = ω
//! (Eqs. 32–33) on a 2D lattice, solved by fixed-point (Van Cittert) iterations instead
//! of the line's dense solve (`coupling::seeding::strengths`), since a core's lattice holds
//! hundreds to thousands of nodes.
//!
//! Starting from Γ = ω h² (Eq. 31), each pass adds the residual: Γ_i += α h² (ω_i − ω̂_i),
//! ω̂ the particles' vorticity at the nodes. Per Fourier mode of the lattice the blob field
//! multiplies ω by a factor λ in (0, λ_max], λ → 1 for modes much wider than σ, so n passes
//! leave (1 − αλ)ⁿ of each mode's error: the smooth part of a core is matched in a few
//! passes, the modes the blobs cannot carry (λ ≪ 1) are left where Eq. 31 puts them, and
//! nothing is amplified, which is what the paper's fourth-order dissipation buys for the
//! line. α = 1/λ_max keeps |1 − αλ| < 1 for cores narrower than the spacing, where the
//! lattice sum of the blobs (λ_max) exceeds 1.

use crate::error::Result;
use crate::lagrangian::vorticity::vorticity_at;
use crate::particles::Particles;
use std::f64::consts::PI;

/// Passes at most; the iteration stops earlier once the residual is below [`RESIDUAL`] of
/// the peak vorticity.
pub const MAX_PASSES: usize = 40;
/// The residual (max |ω − ω̂| at the nodes over max |ω|) at which the passes stop.
pub const RESIDUAL: f64 = 1e-6;
/// Relative size below which blob terms are skipped in the sums.
const SUM_TOL: f64 = 1e-12;

/// Upper bound of the blob matrix's eigenvalues on a square lattice of spacing h with cores
/// σ: its row sum at a node, h²ζ_σ(0) (Σ_k e^(−k²h²/2σ²))².
fn lambda_max(h: f64, sigma: f64) -> f64 {
    let q = h * h / (2.0 * sigma * sigma);
    let row: f64 = 1.0 + 2.0 * (1..200).map(|k| (-(k * k) as f64 * q).exp()).take_while(|&t| t > 1e-17).sum::<f64>();
    h * h / (2.0 * PI * sigma * sigma) * row * row
}

/// The strengths (m²/s) of particles at (x, y) on a lattice of spacing `h` (m), cores `sigma`
/// (m), whose field matches `omega` (1/s) at the nodes (module notes), and the residual left
/// (max |ω − ω̂| over max |ω|).
pub fn lattice_strengths(x: &[f64], y: &[f64], omega: &[f64], h: f64, sigma: f64) -> Result<(Vec<f64>, f64)> {
    let area = h * h;
    let mut p = Particles::with_capacity(x.len());
    for ((&xi, &yi), &w) in x.iter().zip(y).zip(omega) {
        p.push(xi, yi, w * area, sigma);
    }
    let peak = omega.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    if peak == 0.0 {
        return Ok((p.gamma, 0.0));
    }
    let alpha = 1.0 / lambda_max(h, sigma).max(1.0);
    let mut residual = f64::INFINITY;
    for _ in 0..MAX_PASSES {
        let got = vorticity_at(&p, x, y, SUM_TOL)?;
        residual = omega.iter().zip(&got).fold(0.0f64, |m, (w, g)| m.max((w - g).abs())) / peak;
        if residual <= RESIDUAL {
            break;
        }
        for ((g, w), wh) in p.gamma.iter_mut().zip(omega).zip(&got) {
            *g += alpha * area * (w - wh);
        }
    }
    Ok((p.gamma, residual))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vorticity::relative_l2;

    /// A square lattice of spacing h within radius R of the origin.
    fn lattice(h: f64, radius: f64) -> (Vec<f64>, Vec<f64>) {
        let m = (radius / h) as i64;
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for i in -m..=m {
            for j in -m..=m {
                let (a, b) = (i as f64 * h, j as f64 * h);
                if a * a + b * b <= radius * radius {
                    x.push(a);
                    y.push(b);
                }
            }
        }
        (x, y)
    }

    #[test]
    fn a_gaussian_core_is_deconvolved_to_the_exact_strengths() {
        // ω = Lamb–Oseen of core rc; blobs of σ blur it to core √(rc² + 2σ²), so the exact
        // strengths are h² ω_s with core s = √(rc² − 2σ²) (vortices::Core::Exact). The
        // iteration finds them from ω alone.
        let (g, rc, h) = (0.5, 0.1, 0.03);
        let sigma = h;
        let (x, y) = lattice(h, 5.0 * rc);
        let w = |r2: f64, c2: f64| g / (PI * c2) * (-r2 / c2).exp();
        let omega: Vec<f64> = x.iter().zip(&y).map(|(a, b)| w(a * a + b * b, rc * rc)).collect();
        let (gamma, residual) = lattice_strengths(&x, &y, &omega, h, sigma).unwrap();
        let s2 = rc * rc - 2.0 * sigma * sigma;
        let exact: Vec<f64> = x.iter().zip(&y).map(|(a, b)| h * h * w(a * a + b * b, s2)).collect();
        let err = relative_l2(&gamma, &exact).unwrap();
        println!("{} nodes: residual {residual:.2e}, strengths off by {err:.2e} (L2)", x.len());
        assert!(residual <= RESIDUAL, "residual {residual:.2e}");
        assert!(err < 2e-3, "strengths off by {err:.2e}");
        // Eq. 31's strengths are off by the blur itself
        let plain: Vec<f64> = omega.iter().map(|w| w * h * h).collect();
        assert!(relative_l2(&plain, &exact).unwrap() > 0.1);
    }

    #[test]
    fn narrow_cores_converge_too() {
        // σ = h/4: the blobs' lattice sum is 2.5 at a node; plain passes (α = 1) would
        // grow the modes near λ_max by |1 − λ| > 1 each, α = 1/λ_max converges
        let h = 0.05;
        let sigma = 0.25 * h;
        assert!(lambda_max(h, sigma) > 2.0);
        let (x, y) = lattice(h, 0.6);
        let omega: Vec<f64> = x.iter().zip(&y).map(|(a, b)| (-(a * a + b * b) / 0.02).exp()).collect();
        let (_, residual) = lattice_strengths(&x, &y, &omega, h, sigma).unwrap();
        assert!(residual <= RESIDUAL, "residual {residual:.2e}");
    }

    #[test]
    fn lambda_max_is_the_lattice_sum_of_the_blobs() {
        // Wide cores: the lattice sum of a unit-area Gaussian is 1 (to spectral accuracy)
        assert!((lambda_max(0.01, 0.02) - 1.0).abs() < 1e-12);
        // σ = h/2: h²/(2πσ²) (1 + 2e^(−2) + 2e^(−8) + …)²
        let row = 1.0 + 2.0 * ((-2.0f64).exp() + (-8.0f64).exp() + (-18.0f64).exp());
        assert!((lambda_max(1.0, 0.5) - 2.0 / PI * row * row).abs() < 1e-12);
    }
}
