//! Particle vorticity ω̂ (Eqs. 4–6) and the Laplacian of the particle velocity ∇²û at
//! arbitrary points.
//!
//! Both are sums of Gaussians, e^(−r²/(2σ²)) times a polynomial, so unlike the velocity
//! (Eq. 9, a 1/r far field) they are short-ranged: a particle farther than the cutoff of
//! [`kernel::gaussian_cutoff_radius`] contributes less than `tol` relative to its peak, and
//! a cell list of the particles ([`CellList`]) finds the few that matter. No FMM is needed.
//!
//! Each target sums its candidates in the cell list's fixed order, with a distance mask,
//! vectorised across the targets of a bin (`CellList::sum_near`), so the result does not
//! depend on the thread count. Targets beyond the particles' grid, most of a mesh, cost a
//! comparison.

use crate::error::{Result, VpmError};
use crate::lagrangian::neighbours::CellList;
use crate::particles::Particles;
use crate::velocity::direct::{Sources, LANES};
use crate::velocity::evaluate::validate_targets;
use crate::velocity::kernel;
use crate::velocity::options::EvalOptions;

fn check_inputs(p: &Particles, tx: &[f64], ty: &[f64], tol: f64) -> Result<()> {
    EvalOptions { tol, ..EvalOptions::default() }.validate()?;
    p.validate()?;
    validate_targets(tx, ty)
}

/// Particle vorticity ω̂(x) = Σ_i Γ_i ζ_σi(x − x_i) (1/s, Eqs. 4–6) at the targets (tx, ty).
///
/// Particles farther than `kernel::gaussian_cutoff_radius(σ_max, tol, false)` from a target
/// are skipped: each skipped term is below `tol` times that particle's peak vorticity.
pub fn vorticity_at(p: &Particles, tx: &[f64], ty: &[f64], tol: f64) -> Result<Vec<f64>> {
    check_inputs(p, tx, ty, tol)?;
    let r_cut = kernel::gaussian_cutoff_radius(p.sigma_max(), tol, false);
    let (cells, src) = near(p, r_cut);
    let sums = cells.sum_near(tx, ty, r_cut * r_cut, |dx, dy, j| {
        [std::array::from_fn(|l| kernel::vorticity(dx[l], dy[l], src.k[j], src.a[j]))]
    });
    Ok(sums.into_iter().map(|[w]| w).collect())
}

/// Laplacian of the particle velocity ∇²û = (−∂ω̂/∂y, ∂ω̂/∂x) (1/(m·s)) at the targets;
/// this is the viscous term ν∇²u of the momentum equation whose curl is Eq. 8's ν∇²ω.
///
/// The terms carry an extra factor r/σ² over the vorticity, so the cutoff is the gradient
/// one, `kernel::gaussian_cutoff_radius(σ_max, tol, true)`, where (1 + 2q)e^(−q) ≤ tol
/// with q = r²/(2σ²) bounds the skipped terms relative to their peak.
pub fn laplacian_at(p: &Particles, tx: &[f64], ty: &[f64], tol: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    check_inputs(p, tx, ty, tol)?;
    let r_cut = kernel::gaussian_cutoff_radius(p.sigma_max(), tol, true);
    let (cells, src) = near(p, r_cut);
    let sums = cells.sum_near(tx, ty, r_cut * r_cut, |dx, dy, j| {
        let mut out = [[0.0; LANES]; 2];
        for l in 0..LANES {
            (out[0][l], out[1][l]) = kernel::laplacian(dx[l], dy[l], src.k[j], src.a[j]);
        }
        out
    });
    Ok(sums.into_iter().map(|[a, b]| (a, b)).unzip())
}

/// The particles as a cell list for one cutoff, with their kernel factors in its order.
fn near(p: &Particles, r_cut: f64) -> (CellList, Sources) {
    let cells = CellList::new(&p.x, &p.y, r_cut);
    let s = Sources::from_particles(p);
    let src = Sources { x: cells.x.clone(), y: cells.y.clone(), k: cells.sorted(&s.k), a: cells.sorted(&s.a) };
    (cells, src)
}

/// Relative L2 difference ‖a − b‖₂ / ‖b‖₂ (0 when both are zero, ∞ when only `b` is).
pub fn relative_l2(a: &[f64], b: &[f64]) -> Result<f64> {
    if a.len() != b.len() {
        return Err(VpmError::LengthMismatch { what: "compared values", got: a.len(), expected: b.len() });
    }
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    Ok(if num == 0.0 { 0.0 } else { (num / den).sqrt() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::velocity::direct::direct_vorticity_laplacian;

    /// A lattice block plus a few scattered particles with unequal cores.
    fn cloud() -> Particles {
        let mut p = Particles::new();
        for i in 0..30 {
            for j in 0..30 {
                let (x, y) = (i as f64 * 0.02 - 0.3, j as f64 * 0.02 - 0.3);
                p.push(x, y, (-(x * x + y * y) / 0.02).exp() * 4e-4, 0.02);
            }
        }
        for k in 0..40 {
            let t = k as f64;
            p.push((t * 1.3).sin() * 0.5, (t * 0.7).cos() * 0.5, 0.01 * (t * 0.9).sin(), 0.01 + 0.002 * (k % 5) as f64);
        }
        p
    }

    fn targets() -> (Vec<f64>, Vec<f64>) {
        let tx: Vec<f64> = (0..500).map(|i| ((i as f64) * 0.618).fract() * 1.4 - 0.7).collect();
        let ty: Vec<f64> = (0..500).map(|i| ((i as f64) * 0.414).fract() * 1.4 - 0.7).collect();
        (tx, ty)
    }

    #[test]
    fn matches_direct_summation_within_tol() {
        let p = cloud();
        let (tx, ty) = targets();
        let exact = direct_vorticity_laplacian(&Sources::from_particles(&p), &tx, &ty);
        let w_exact: Vec<f64> = exact.iter().map(|e| e[0]).collect();
        let lx_exact: Vec<f64> = exact.iter().map(|e| e[1]).collect();
        let ly_exact: Vec<f64> = exact.iter().map(|e| e[2]).collect();
        for tol in [1e-4, 1e-8, 1e-12] {
            let w = vorticity_at(&p, &tx, &ty, tol).unwrap();
            let (lx, ly) = laplacian_at(&p, &tx, &ty, tol).unwrap();
            let ew = relative_l2(&w, &w_exact).unwrap();
            let el =
                ((relative_l2(&lx, &lx_exact).unwrap()).powi(2) + relative_l2(&ly, &ly_exact).unwrap().powi(2)).sqrt();
            assert!(ew <= tol, "tol {tol}: vorticity error {ew}");
            assert!(el <= tol, "tol {tol}: laplacian error {el}");
        }
    }

    #[test]
    fn identical_for_one_and_two_threads() {
        let p = cloud();
        let (tx, ty) = targets();
        let run =
            |n: usize| {
                rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(|| {
                    (vorticity_at(&p, &tx, &ty, 1e-10).unwrap(), laplacian_at(&p, &tx, &ty, 1e-10).unwrap())
                })
            };
        assert_eq!(run(1), run(2));
    }
    #[test]
    fn bad_input_is_a_typed_error() {
        let p = cloud();
        assert!(matches!(vorticity_at(&p, &[0.0], &[0.0], 0.0), Err(VpmError::InvalidOption { name: "tol", .. })));
        assert!(matches!(vorticity_at(&p, &[f64::NAN], &[0.0], 1e-6), Err(VpmError::InvalidTarget { index: 0, .. })));
        assert!(matches!(laplacian_at(&p, &[0.0, 1.0], &[0.0], 1e-6), Err(VpmError::LengthMismatch { .. })));
        let empty = Particles::new();
        assert_eq!(vorticity_at(&empty, &[0.0], &[0.0], 1e-6).unwrap(), vec![0.0]);
    }
}
