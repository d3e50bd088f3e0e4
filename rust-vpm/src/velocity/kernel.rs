//! The regularized Biot–Savart kernel of the second-order Gaussian blob (Eqs. 5, 6, 9).
//!
//! A particle of strength Γ and core σ at x_j induces at x (r = |x − x_j|)
//!
//!   u = Γ/(2π) · (−(y − y_j), x − x_j) · F(r²),   F(r²) = (1 − exp(−r²/(2σ²))) / r²,
//!
//! the velocity whose curl is the Gaussian vorticity Γ ζ_σ of Eqs. 5–6. F has the finite
//! limit 1/(2σ²) at r = 0, so a target on a particle gets zero self-velocity, and every
//! formula here is evaluated by a series near r = 0 to keep full precision there.
//!
//! The functions take per-source precomputed factors (`k = Γ/(2π)`, `a = 1/(2σ²)`) and are
//! `#[inline(always)]`, branch-free scalar code so that the summation loops in
//! [`crate::velocity::direct`] vectorise across targets.

/// 1/(2π).
pub const INV_2PI: f64 = 0.5 * std::f64::consts::FRAC_1_PI;

/// Below this value of q = r²/(2σ²), F and F' come from their Taylor series: the closed
/// forms lose relative precision as 1 − e^(−q) → 0. With four terms the series' error is
/// below q⁴/120 < 1e-14 relative.
const SERIES_Q: f64 = 1e-3;

/// e^(−q) split as 2^k · (1 + p₁) for q ≥ 0, the shared core of [`exp_neg`] and
/// [`one_minus_exp_neg`]: k = round(−q/ln 2) (Cody–Waite reduction to |r| ≤ ln2/2) and
/// p₁ = e^r − 1 by its Taylor polynomial of degree 12 (truncation < 2e-16 relative), by
/// Estrin's scheme — four dependent FMA levels instead of Horner's twelve, so the kernel
/// loops are not bound by FMA latency. Arguments beyond 700 are clamped: the result
/// (~1e-304) is then negligible and the clamp avoids slow paths for subnormal results.
/// Written without calls or branches so that loops using it vectorise.
#[inline(always)]
fn exp_neg_split(q: f64) -> (f64, f64) {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // 1.5·2^52: adding it rounds to an integer and leaves that integer in the low mantissa bits.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    const C: [f64; 12] = [
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
    ];
    let x = -q.min(700.0);
    let t = x.mul_add(LOG2E, MAGIC);
    let k = t - MAGIC;
    let r = k.mul_add(-LN2_LO, k.mul_add(-LN2_HI, x));
    // p₁ = r · Σ_{i<12} r^i/(i+1)!
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = C[1].mul_add(r, C[0]);
    let a1 = C[3].mul_add(r, C[2]);
    let a2 = C[5].mul_add(r, C[4]);
    let a3 = C[7].mul_add(r, C[6]);
    let a4 = C[9].mul_add(r, C[8]);
    let a5 = C[11].mul_add(r, C[10]);
    let b0 = a1.mul_add(r2, a0);
    let b1 = a3.mul_add(r2, a2);
    let b2 = a5.mul_add(r2, a4);
    let c0 = b1.mul_add(r4, b0);
    let p1 = r * b2.mul_add(r8, c0);
    // 2^k from the integer left in t's mantissa: (k + 1023) into the exponent field.
    let s = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    (s, p1)
}

/// exp(x) for x ≤ 0, accurate to about 2 ulp (positive x is treated as 0).
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    let (s, p1) = exp_neg_split(-x.min(0.0));
    s.mul_add(p1, s)
}

/// 1 − e^(−q) for q ≥ 0 to full relative precision, also as q → 0 where the difference
/// cancels: with e^(−q) = 2^k (1 + p₁), 1 − e^(−q) = (1 − 2^k) − 2^k p₁, exact in its first
/// term. Branch-free, like [`exp_neg`].
#[inline(always)]
pub fn one_minus_exp_neg(q: f64) -> f64 {
    let (s, p1) = exp_neg_split(q);
    (-s).mul_add(p1, 1.0 - s)
}

/// F(r²) and its derivative F'(r²) = dF/d(r²) = (a e^(−q) − F)/r², both with series near 0:
/// the precise (slower) reference for the branch-free forms used by the summation kernels.
#[inline(always)]
pub fn f_and_df_of_r2(r2: f64, a: f64) -> (f64, f64, f64) {
    let q = r2 * a;
    let g = exp_neg(-q);
    let small = q < SERIES_Q;
    let f_series = a * (1.0 - q * (0.5 - q * (1.0 / 6.0 - q * (1.0 / 24.0))));
    let f_closed = (1.0 - g) / r2;
    let f = if small { f_series } else { f_closed };
    let df_series = a * a * (-0.5 + q * (1.0 / 3.0 - q * (1.0 / 8.0 - q * (1.0 / 30.0))));
    let df_closed = (a * g - f) / r2;
    (f, if small { df_series } else { df_closed }, g)
}

/// Velocity (u, v) induced at offset (dx, dy) = x − x_j by one particle with
/// k = Γ/(2π) and a = 1/(2σ²) (Eq. 9).
#[inline(always)]
pub fn velocity(dx: f64, dy: f64, k: f64, a: f64) -> (f64, f64) {
    // F = (1 − e^(−q))/r², accurate down to r → 0 without a series switch; at r = 0 the
    // guard gives F = 0 instead of its limit a, which is harmless as dx = dy = 0 there.
    let r2 = dx * dx + dy * dy;
    let f = one_minus_exp_neg(a * r2) / r2.max(f64::MIN_POSITIVE);
    (-k * dy * f, k * dx * f)
}

/// Velocity and velocity gradient induced by one particle:
/// returns (u, v, ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y). Differentiating u = k(−dy, dx)F(r²):
/// ∂u/∂x = −2k dx dy F', ∂u/∂y = −k(F + 2dy² F'), ∂v/∂x = k(F + 2dx² F'), ∂v/∂y = 2k dx dy F'.
///
/// F' = (a e^(−q) − F)/r² cancels as r → 0, but only its products with dx², dy², dx·dy
/// (all ≤ r²) are used, and those keep an absolute error of order k·a·ε_mach, a round-off
/// of the gradient's own size k·a near the core. At r = 0 the result is the limit, solid-body
/// rotation at rate k·a. Valid for σ > 1e-140 m.
#[inline(always)]
pub fn velocity_gradient(dx: f64, dy: f64, k: f64, a: f64) -> [f64; 6] {
    // The tiny offset makes r = 0 take the limits without a branch: F = q/r² → a, and F'
    // stays finite (|F'| ≤ a·ε_mach/TINY) where it is multiplied by dx = dy = 0.
    const TINY: f64 = 1e-300;
    let r2 = dx * dx + dy * dy + TINY;
    let omg = one_minus_exp_neg(a * r2);
    let inv_r2 = 1.0 / r2;
    let f = omg * inv_r2;
    let df = (a * (1.0 - omg) - f) * inv_r2;
    let kdf2 = 2.0 * k * df;
    [-k * dy * f, k * dx * f, -kdf2 * dx * dy, -k * f - kdf2 * dy * dy, k * f + kdf2 * dx * dx, kdf2 * dx * dy]
}

/// ∂u/∂t at a fixed point x of one moving particle (Eqs. 20–22): with u = k G(x − x_j),
/// G = F(r²)(−dy, dx), d/dt = k̇ G − k (u_j ∂_x + v_j ∂_y) G, where k̇ = Γ̇/(2π) and
/// (u_j, v_j) = dx_j/dt; the derivatives of G are those of [`velocity_gradient`]. Returns
/// (∂u/∂t, ∂v/∂t).
#[inline(always)]
pub fn velocity_rate(dx: f64, dy: f64, k: f64, a: f64, kdot: f64, uj: f64, vj: f64) -> (f64, f64) {
    const TINY: f64 = 1e-300;
    let r2 = dx * dx + dy * dy + TINY;
    let omg = one_minus_exp_neg(a * r2);
    let inv_r2 = 1.0 / r2;
    let f = omg * inv_r2;
    let df2 = 2.0 * (a * (1.0 - omg) - f) * inv_r2;
    rate_of_g(dx, dy, k, kdot, uj, vj, f, df2)
}

/// [`velocity_rate`] of a point vortex (F = 1/r², F' = −1/r⁴): the far part of a sum.
#[inline(always)]
pub fn velocity_rate_point(dx: f64, dy: f64, k: f64, kdot: f64, uj: f64, vj: f64) -> (f64, f64) {
    let inv = 1.0 / (dx * dx + dy * dy);
    rate_of_g(dx, dy, k, kdot, uj, vj, inv, -2.0 * inv * inv)
}

/// k̇ G − k (u_j ∂_x G + v_j ∂_y G) from F and 2F'.
#[inline(always)]
fn rate_of_g(dx: f64, dy: f64, k: f64, kdot: f64, uj: f64, vj: f64, f: f64, df2: f64) -> (f64, f64) {
    // ∂_x G_u = −2 dx dy F', ∂_y G_u = −(F + 2 dy² F'), ∂_x G_v = F + 2 dx² F', ∂_y G_v = 2 dx dy F'
    let dxy = df2 * dx * dy;
    let du = -kdot * dy * f + k * (uj * dxy + vj * (f + df2 * dy * dy));
    let dv = kdot * dx * f - k * (uj * (f + df2 * dx * dx) + vj * dxy);
    (du, dv)
}

/// Particle vorticity (Eqs. 4–6): Γ ζ_σ(r) = Γ/(2πσ²) e^(−r²/(2σ²)) = 2 k a e^(−a r²).
#[inline(always)]
pub fn vorticity(dx: f64, dy: f64, k: f64, a: f64) -> f64 {
    2.0 * k * a * exp_neg(-a * (dx * dx + dy * dy))
}

/// ∇²û for one particle. û is divergence-free, so ∇²û = −∇×(ω ẑ) = (−∂ω/∂y, ∂ω/∂x),
/// with ∂ω/∂x = −2a dx ω, ∂ω/∂y = −2a dy ω.
#[inline(always)]
pub fn laplacian(dx: f64, dy: f64, k: f64, a: f64) -> (f64, f64) {
    let w = vorticity(dx, dy, k, a);
    (2.0 * a * dy * w, -2.0 * a * dx * w)
}

/// Radius beyond which the Gaussian part e^(−r²/(2σ²)) of the kernel is below `tol`
/// relative to the point-vortex value, for velocity and (with `gradient`) its gradient.
///
/// Velocity: the regularized kernel differs from the point vortex by the factor e^(−q),
/// so q ≥ ln(1/tol) suffices. Gradient: ∂/∂r of e^(−q)/r adds (1 + 2q) e^(−q) relative to
/// 1/r², so q is raised until (1 + 2q) e^(−q) ≤ tol.
pub fn gaussian_cutoff_radius(sigma_max: f64, tol: f64, gradient: bool) -> f64 {
    let mut q = (1.0 / tol).ln().max(0.0);
    if gradient {
        // Fixed point of q = ln((1 + 2q)/tol): converges in a few iterations.
        for _ in 0..20 {
            q = ((1.0 + 2.0 * q) / tol).ln();
        }
    }
    sigma_max * (2.0 * q).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_neg_matches_std_to_few_ulp() {
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let x = -(i as f64) * 3.5e-3;
            let e = x.exp();
            let rel = ((exp_neg(x) - e) / e).abs();
            worst = worst.max(rel);
        }
        assert!(worst < 5e-16, "worst relative error {worst}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert!(exp_neg(-1e6) < 1e-300 && exp_neg(-1e6) >= 0.0);
    }

    #[test]
    fn one_minus_exp_neg_is_accurate_near_zero_and_far() {
        let mut worst: f64 = 0.0;
        for i in 0..100_000 {
            let q = 1e-12 * 1.0003f64.powi(i);
            if q > 700.0 {
                break;
            }
            let want = -(-q).exp_m1();
            worst = worst.max(((one_minus_exp_neg(q) - want) / want).abs());
        }
        assert!(worst < 1.5e-15, "worst relative error {worst}");
        assert_eq!(one_minus_exp_neg(0.0), 0.0);
        assert_eq!(one_minus_exp_neg(1e6), 1.0);
    }

    #[test]
    fn velocity_matches_closed_form_and_has_finite_limit() {
        let (k, sigma) = (0.3, 0.2);
        let a = 1.0 / (2.0 * sigma * sigma);
        // Far away: the point vortex.
        let (u, v) = velocity(3.0, 4.0, k, a);
        assert!((u - (-k * 4.0 / 25.0)).abs() < 1e-15 && (v - k * 3.0 / 25.0).abs() < 1e-15);
        // At the particle: zero, and near it: solid-body rotation with rate k a.
        assert_eq!(velocity(0.0, 0.0, k, a), (0.0, 0.0));
        let (u, v) = velocity(1e-9, 0.0, k, a);
        assert!(u.abs() < 1e-30 && (v - k * a * 1e-9).abs() < 1e-22);
        // Across the series switch the value is continuous to round-off.
        let r_switch = (SERIES_Q / a).sqrt();
        let (r1, r2) = (r_switch * (1.0 - 1e-9), r_switch * (1.0 + 1e-9));
        let (_, v1) = velocity(r1, 0.0, k, a);
        let (_, v2) = velocity(r2, 0.0, k, a);
        // v/r = k F(r²) changes by only ~1e-12 across this interval.
        assert!((v1 / r1 - v2 / r2).abs() < 1e-11 * (v1 / r1).abs(), "{v1} {v2}");
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (k, a) = (-0.7, 3.0);
        for &(x, y) in &[(0.3, -0.2), (0.01, 0.02), (1.5, 0.4), (1e-4, -3e-5)] {
            let g = velocity_gradient(x, y, k, a);
            let h = 1e-6 * (x * x + y * y).sqrt().max(1e-3);
            let (upx, vpx) = velocity(x + h, y, k, a);
            let (umx, vmx) = velocity(x - h, y, k, a);
            let (upy, vpy) = velocity(x, y + h, k, a);
            let (umy, vmy) = velocity(x, y - h, k, a);
            let fd =
                [(upx - umx) / (2.0 * h), (upy - umy) / (2.0 * h), (vpx - vmx) / (2.0 * h), (vpy - vmy) / (2.0 * h)];
            for c in 0..4 {
                assert!(
                    (g[2 + c] - fd[c]).abs() < 1e-6 * (1.0 + fd[c].abs()),
                    "{x},{y} comp {c}: {} vs {}",
                    g[2 + c],
                    fd[c]
                );
            }
            // Divergence-free, and the curl is the Gaussian vorticity of Eqs. 4-6.
            assert!((g[2] + g[5]).abs() < 1e-12 * (1.0 + g[2].abs()));
            let curl = g[4] - g[3];
            assert!((curl - vorticity(x, y, k, a)).abs() < 1e-10 * (1.0 + curl.abs()));
        }
    }

    /// The branch-free gradient against the series/closed-form pair f_and_df_of_r2, from
    /// far outside the core down to r = 1e-12 σ and r = 0.
    #[test]
    fn gradient_is_accurate_near_the_particle() {
        let (k, sigma) = (0.8, 0.3);
        let a = 0.5 / (sigma * sigma);
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            let r = sigma * 1e-12 * 1.02f64.powi(i);
            if r > 20.0 * sigma {
                break;
            }
            let (dx, dy) = (r * 0.6, -r * 0.8);
            let (f, df, _) = f_and_df_of_r2(r * r, a);
            let kdf2 = 2.0 * k * df;
            let want = [
                -k * dy * f,
                k * dx * f,
                -kdf2 * dx * dy,
                -k * f - kdf2 * dy * dy,
                k * f + kdf2 * dx * dx,
                kdf2 * dx * dy,
            ];
            let got = velocity_gradient(dx, dy, k, a);
            for c in 2..6 {
                worst = worst.max((got[c] - want[c]).abs() / (k * a));
            }
        }
        assert!(worst < 1e-13, "worst error {worst} of k·a");
        let g = velocity_gradient(0.0, 0.0, k, a);
        for (got, want) in g.iter().zip([0.0, 0.0, 0.0, -k * a, k * a, 0.0]) {
            assert!((got - want).abs() <= 1e-15 * k * a, "{g:?}");
        }
    }

    #[test]
    fn laplacian_matches_finite_differences_of_velocity() {
        let (k, a) = (0.4, 2.0);
        let (x, y, h) = (0.2, 0.35, 1e-3);
        let (u0, v0) = velocity(x, y, k, a);
        let mut lu = -4.0 * u0;
        let mut lv = -4.0 * v0;
        for (sx, sy) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
            let (u, v) = velocity(x + sx, y + sy, k, a);
            lu += u;
            lv += v;
        }
        let (lu, lv) = (lu / (h * h), lv / (h * h));
        let (au, av) = laplacian(x, y, k, a);
        assert!(
            (au - lu).abs() < 1e-4 * (1.0 + au.abs()) && (av - lv).abs() < 1e-4 * (1.0 + av.abs()),
            "{au} {lu} {av} {lv}"
        );
    }

    #[test]
    fn cutoff_radius_bounds_the_gaussian() {
        for &tol in &[1e-3, 1e-6, 1e-10] {
            let r = gaussian_cutoff_radius(1.0, tol, false);
            assert!(((-r * r / 2.0).exp() - tol).abs() < 1e-3 * tol);
            let rg = gaussian_cutoff_radius(1.0, tol, true);
            let q = rg * rg / 2.0;
            assert!((1.0 + 2.0 * q) * (-q).exp() <= tol * (1.0 + 1e-9));
            assert!(rg > r);
        }
    }
}
