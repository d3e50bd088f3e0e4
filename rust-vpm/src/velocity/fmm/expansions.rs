//! Complex multipole and local expansions of the point-vortex field (Eqs. 16–19, 25).
//!
//! In complex form the conjugate velocity of point vortices is w(z) = u − iv =
//! Σ_j c_j/(z − z_j) with c_j = −iΓ_j/(2π) (Eq. 17). About a centre z_c:
//!
//! - multipole (Eqs. 16, 18, 19): w(z) = Σ_k a_k/(z − z_c)^(k+1), a_k = Σ_j c_j (z_j − z_c)^k;
//! - local: w(z) = Σ_l b_l (z − z_L)^l;
//! - gradient (Eq. 25): dw/dz = ∂u/∂x − i ∂v/∂x, from the derivative of either series.
//!
//! Coefficients are stored scaled by the box half-width ρ — M_k = a_k/ρ^k and
//! L_l = b_l ρ^l — so that they stay O(Σ|c|) at any tree depth and expansion order.
//! Translations are those of Greengard & Rokhlin; M2L is applied as diagonal scalings
//! around a real binomial matrix, which halves its cost against a complex one.

use num_complex::Complex64 as C64;

/// Expansion order p (number of terms) for a requested relative tolerance.
///
/// The V, W and X lists put a target at least 4 half-widths from a source box centre,
/// with sources and targets within √2 half-widths of their centres, so the worst-case
/// truncation error decays like (√2/(4 − √2))^p ≈ 0.55^p. Measured errors are far smaller
/// (relative L2 errors sum many pairs, most better separated than the worst case): with
/// gradients, the smallest p reaching the tolerance on uniform, mixed-sign and strongly
/// adaptive sets of 2e4 particles was 7, 15, 24 and 26 for 1e-3, 1e-6, 1e-9 and 1e-10,
/// i.e. a rate of about [`CONVERGENCE_RATIO`] = 0.45 per term. The order used is that rate
/// plus one safety term, plus one for the gradient series, which loses a power;
/// `tests/fmm_accuracy.rs` guards the choice on every distribution.
pub fn order_for_tolerance(tol: f64, gradient: bool) -> usize {
    let p = (tol.ln() / CONVERGENCE_RATIO.ln()).ceil() as usize + 1;
    (p + usize::from(gradient)).clamp(4, 60)
}

/// Calibrated error decay per expansion term (see [`order_for_tolerance`]).
pub const CONVERGENCE_RATIO: f64 = 0.45;

/// Binomial coefficients C(n, k) for n < 2p, row-major `n * two_p + k`.
#[derive(Debug, Clone)]
pub struct Binomials {
    two_p: usize,
    c: Vec<f64>,
    p: usize,
    /// Hankel matrix C(k + l, k), row k contiguous over l < p, for M2L.
    hankel: Vec<f64>,
}

impl Binomials {
    /// Table for expansions of order `p`.
    pub fn new(p: usize) -> Self {
        let two_p = 2 * p + 1;
        let mut c = vec![0.0; two_p * two_p];
        for n in 0..two_p {
            c[n * two_p] = 1.0;
            for k in 1..=n {
                c[n * two_p + k] = c[(n - 1) * two_p + k - 1] + if k < n { c[(n - 1) * two_p + k] } else { 0.0 };
            }
        }
        let hankel = (0..p * p).map(|i| c[(i / p + i % p) * two_p + i / p]).collect();
        Binomials { two_p, c, p, hankel }
    }

    /// C(n, k).
    #[inline]
    pub fn get(&self, n: usize, k: usize) -> f64 {
        self.c[n * self.two_p + k]
    }
}

/// Charge of Eq. 17, c = −iΓ/(2π), so that c/(z − z_j) = u − iv of a point vortex.
#[inline]
pub fn charge(gamma: f64) -> C64 {
    C64::new(0.0, -gamma * crate::velocity::kernel::INV_2PI)
}

/// P2M (Eq. 18): add sources (x, y, Γ) to the multipole `m` about (cx, cy) with scale ρ.
pub fn p2m(x: &[f64], y: &[f64], gamma: &[f64], cx: f64, cy: f64, rho: f64, m: &mut [C64]) {
    let inv = 1.0 / rho;
    for j in 0..x.len() {
        let w = C64::new((x[j] - cx) * inv, (y[j] - cy) * inv);
        let mut t = charge(gamma[j]);
        for mk in m.iter_mut() {
            *mk += t;
            t *= w;
        }
    }
}

/// P2M of the rate set (`velocity::rate`): the time derivative of Eq. 18's coefficients as
/// the sources move at ż_j = u_j + i v_j and their charges change at ċ_j = −iΓ̇_j/(2π),
/// ȧ_k = Σ_j ċ_j d_j^k + k c_j ż_j d_j^(k−1) with d_j = z_j − z_c (scaled: Ṁ_k = ȧ_k/ρ^k).
pub fn p2m_rate(
    x: &[f64],
    y: &[f64],
    gamma: &[f64],
    dgamma: &[f64],
    u: &[f64],
    v: &[f64],
    cx: f64,
    cy: f64,
    rho: f64,
    m: &mut [C64],
) {
    let inv = 1.0 / rho;
    for j in 0..x.len() {
        let w = C64::new((x[j] - cx) * inv, (y[j] - cy) * inv);
        let zdot = C64::new(u[j], v[j]) * inv;
        // t = ċ w^k, s = c ż/ρ w^(k−1) (s for k = 0 is multiplied by 0)
        let mut t = charge(dgamma[j]);
        let mut s = charge(gamma[j]) * zdot;
        m[0] += t;
        for (k, mk) in m.iter_mut().enumerate().skip(1) {
            t *= w;
            *mk += t + s * (k as f64);
            s *= w;
        }
    }
}

/// P2L of the rate set: the time derivative of [`p2l`]'s coefficients,
/// d/dt [−c/s^(l+1)] ρ^l = (−ċ/s^(l+1) + (l + 1) c ż/s^(l+2)) ρ^l with s = z_j − z_L.
pub fn p2l_rate(
    x: &[f64],
    y: &[f64],
    gamma: &[f64],
    dgamma: &[f64],
    u: &[f64],
    v: &[f64],
    cx: f64,
    cy: f64,
    rho: f64,
    l: &mut [C64],
) {
    for j in 0..x.len() {
        let s = C64::new(x[j] - cx, y[j] - cy);
        let inv_s = 1.0 / s;
        let ratio = inv_s * rho;
        let mut a = -charge(dgamma[j]) * inv_s;
        let mut b = charge(gamma[j]) * C64::new(u[j], v[j]) * inv_s * inv_s;
        for (n, lk) in l.iter_mut().enumerate() {
            *lk += a + b * ((n + 1) as f64);
            a *= ratio;
            b *= ratio;
        }
    }
}

/// d⁰, d¹, …, d^(p−1).
fn powers(d: C64, p: usize) -> Vec<C64> {
    std::iter::successors(Some(C64::new(1.0, 0.0)), |&x| Some(x * d)).take(p).collect()
}

/// M2M: shift a child multipole (centre zc, scale ρc) to its parent (zp, ρp), adding to `mp`.
/// a_k(parent) = Σ_{m≤k} C(k, m) a_m (z_c − z_p)^(k−m).
pub fn m2m(mc: &[C64], zc: C64, rho_c: f64, mp: &mut [C64], zp: C64, rho_p: f64, binom: &Binomials) {
    let p = mc.len();
    let d = (zc - zp) / rho_p;
    let r = rho_c / rho_p;
    let dpow = powers(d, p);
    let mut rpow = 1.0;
    let scaled: Vec<C64> = mc
        .iter()
        .map(|&a| {
            let s = a * rpow;
            rpow *= r;
            s
        })
        .collect();
    for k in 0..p {
        let mut acc = C64::new(0.0, 0.0);
        for m in 0..=k {
            acc += scaled[m] * (binom.get(k, m) * dpow[k - m]);
        }
        mp[k] += acc;
    }
}

/// M2L: multipole `m` (centre zm, scale ρm) to a local expansion `l` (zl, ρl), added.
/// With t = z_l − z_m: b_l = (−1)^l t^(−l−1) Σ_k C(k+l, k) a_k t^(−k).
pub fn m2l(
    m: &[C64],
    zm: C64,
    rho_m: f64,
    l: &mut [C64],
    zl: C64,
    rho_l: f64,
    binom: &Binomials,
    scratch: &mut M2lScratch,
) {
    let p = m.len();
    let t = zl - zm;
    let inv_t = 1.0 / t;
    // Scaled source: M_k (ρm/t)^k, split into real and imaginary parts so the binomial
    // product below is two real matrix–vector products that vectorise.
    let rm = inv_t * rho_m;
    let mut pw = C64::new(1.0, 0.0);
    for k in 0..p {
        let s = m[k] * pw;
        scratch.re[k] = s.re;
        scratch.im[k] = s.im;
        pw *= rm;
    }
    scratch.sre[..p].fill(0.0);
    scratch.sim[..p].fill(0.0);
    for k in 0..p {
        let (ar, ai) = (scratch.re[k], scratch.im[k]);
        let row = &binom.hankel[k * binom.p..k * binom.p + p];
        for ll in 0..p {
            scratch.sre[ll] += row[ll] * ar;
            scratch.sim[ll] += row[ll] * ai;
        }
    }
    let rl = inv_t * rho_l;
    let mut pw = inv_t;
    for ll in 0..p {
        let s = C64::new(scratch.sre[ll], scratch.sim[ll]) * pw;
        l[ll] += if ll % 2 == 0 { s } else { -s };
        pw *= rl;
    }
}

/// Work arrays of [`m2l`], reused across calls.
#[derive(Debug, Clone)]
pub struct M2lScratch {
    re: Vec<f64>,
    im: Vec<f64>,
    sre: Vec<f64>,
    sim: Vec<f64>,
}

impl M2lScratch {
    /// Scratch for order `p`.
    pub fn new(p: usize) -> Self {
        M2lScratch { re: vec![0.0; p], im: vec![0.0; p], sre: vec![0.0; p], sim: vec![0.0; p] }
    }
}

/// L2L: shift a parent local (zp, ρp) to a child (zc, ρc), added to `lc`.
/// With ζ the child's scaled coordinate and δ = (z_c − z_p)/ρ_p, r = ρ_c/ρ_p:
/// L'_m = r^m Σ_{l≥m} C(l, m) L_l δ^(l−m).
pub fn l2l(lp: &[C64], zp: C64, rho_p: f64, lc: &mut [C64], zc: C64, rho_c: f64, binom: &Binomials) {
    let p = lp.len();
    let d = (zc - zp) / rho_p;
    let r = rho_c / rho_p;
    let dpow = powers(d, p);
    let mut rpow = 1.0;
    for mm in 0..p {
        let mut acc = C64::new(0.0, 0.0);
        for ll in mm..p {
            acc += lp[ll] * (binom.get(ll, mm) * dpow[ll - mm]);
        }
        lc[mm] += acc * rpow;
        rpow *= r;
    }
}

/// P2L: add sources (x, y, Γ) to the local expansion `l` about (cx, cy) with scale ρ:
/// c/(z − z_j) = −(c/s) Σ_l (ρ/s)^l ζ^l with s = z_j − z_L.
pub fn p2l(x: &[f64], y: &[f64], gamma: &[f64], cx: f64, cy: f64, rho: f64, l: &mut [C64]) {
    for j in 0..x.len() {
        let s = C64::new(x[j] - cx, y[j] - cy);
        let inv_s = 1.0 / s;
        let ratio = inv_s * rho;
        let mut t = -charge(gamma[j]) * inv_s;
        for lk in l.iter_mut() {
            *lk += t;
            t *= ratio;
        }
    }
}

/// L2P: evaluate w and, with `gradient`, dw/dz of the local `l` (zl, ρ) at z.
#[inline]
pub fn l2p(l: &[C64], zl: C64, rho: f64, z: C64, gradient: bool) -> (C64, C64) {
    let zeta = (z - zl) / rho;
    let p = l.len();
    let mut w = l[p - 1];
    for k in (0..p - 1).rev() {
        w = w * zeta + l[k];
    }
    let mut dw = C64::new(0.0, 0.0);
    if gradient {
        for k in (1..p).rev() {
            dw = dw * zeta + l[k] * (k as f64);
        }
        dw /= rho;
    }
    (w, dw)
}

/// M2P: evaluate w and, with `gradient`, dw/dz of the multipole `m` (zc, ρ) at z.
/// With η = ρ/(z − z_c): w = (1/ρ) Σ_k M_k η^(k+1), dw/dz = −(1/ρ²) Σ_k (k+1) M_k η^(k+2).
#[inline]
pub fn m2p(m: &[C64], zc: C64, rho: f64, z: C64, gradient: bool) -> (C64, C64) {
    m2p_at(m, rho / (z - zc), rho, gradient)
}

/// [`m2p`] with η = ρ/(z − z_c) given, for several expansions about one centre at one z.
#[inline]
pub fn m2p_at(m: &[C64], eta: C64, rho: f64, gradient: bool) -> (C64, C64) {
    let p = m.len();
    let mut s = m[p - 1];
    for k in (0..p - 1).rev() {
        s = s * eta + m[k];
    }
    let w = s * eta / rho;
    let mut dw = C64::new(0.0, 0.0);
    if gradient {
        let mut g = m[p - 1] * (p as f64);
        for k in (0..p - 1).rev() {
            g = g * eta + m[k] * ((k + 1) as f64);
        }
        dw = -g * eta * eta / (rho * rho);
    }
    (w, dw)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direct(src: &[(f64, f64, f64)], z: C64) -> (C64, C64) {
        let mut w = C64::new(0.0, 0.0);
        let mut dw = C64::new(0.0, 0.0);
        for &(x, y, g) in src {
            let d = z - C64::new(x, y);
            w += charge(g) / d;
            dw -= charge(g) / (d * d);
        }
        (w, dw)
    }

    fn cluster(cx: f64, cy: f64, h: f64) -> Vec<(f64, f64, f64)> {
        (0..20)
            .map(|i| {
                let t = i as f64;
                (cx + h * (t * 0.77).sin(), cy + h * (t * 1.31).cos(), (t * 0.5).cos())
            })
            .collect()
    }

    fn rel(a: C64, b: C64) -> f64 {
        (a - b).norm() / b.norm()
    }

    #[test]
    fn translations_reproduce_the_direct_field() {
        let p = 30;
        let b = Binomials::new(p);
        let h = 0.5;
        let (zc, zp) = (C64::new(0.25, -0.25), C64::new(0.0, 0.0));
        let src = cluster(zc.re, zc.im, 0.2);
        let (xs, ys, gs): (Vec<f64>, Vec<f64>, Vec<f64>) =
            (src.iter().map(|s| s.0).collect(), src.iter().map(|s| s.1).collect(), src.iter().map(|s| s.2).collect());
        // Child multipole, shifted to the parent.
        let mut mc = vec![C64::new(0.0, 0.0); p];
        p2m(&xs, &ys, &gs, zc.re, zc.im, h / 2.0, &mut mc);
        let mut mp = vec![C64::new(0.0, 0.0); p];
        m2m(&mc, zc, h / 2.0, &mut mp, zp, h, &b);
        let z = C64::new(3.0, 1.0);
        let (w, dw) = direct(&src, z);
        let (wm, dwm) = m2p(&mp, zp, h, z, true);
        assert!(rel(wm, w) < 1e-10 && rel(dwm, dw) < 1e-10, "{} {}", rel(wm, w), rel(dwm, dw));
        // M2L to a distant box, then L2L to its child, then L2P.
        let zl = C64::new(2.5, 1.5);
        let mut l = vec![C64::new(0.0, 0.0); p];
        let mut scratch = M2lScratch::new(p);
        m2l(&mp, zp, h, &mut l, zl, h, &b, &mut scratch);
        let zlc = zl + C64::new(0.25, -0.25);
        let mut lc = vec![C64::new(0.0, 0.0); p];
        l2l(&l, zl, h, &mut lc, zlc, h / 2.0, &b);
        let z = zlc + C64::new(0.1, 0.05);
        let (w, dw) = direct(&src, z);
        let (wl, dwl) = l2p(&lc, zlc, h / 2.0, z, true);
        assert!(rel(wl, w) < 1e-9 && rel(dwl, dw) < 1e-8, "{} {}", rel(wl, w), rel(dwl, dw));
        // P2L directly.
        let mut l2 = vec![C64::new(0.0, 0.0); p];
        p2l(&xs, &ys, &gs, zl.re, zl.im, h, &mut l2);
        let z = zl + C64::new(-0.2, 0.3);
        let (w, dw) = direct(&src, z);
        let (wl, dwl) = l2p(&l2, zl, h, z, true);
        assert!(rel(wl, w) < 1e-9 && rel(dwl, dw) < 1e-8, "{} {}", rel(wl, w), rel(dwl, dw));
    }

    #[test]
    fn rate_expansions_are_the_time_derivatives_of_the_field_expansions() {
        // p2m/p2l of the sources moved by ±dt, differenced, against p2m_rate/p2l_rate.
        let p = 16;
        let src = cluster(0.25, -0.25, 0.2);
        let (xs, ys, gs): (Vec<f64>, Vec<f64>, Vec<f64>) =
            (src.iter().map(|s| s.0).collect(), src.iter().map(|s| s.1).collect(), src.iter().map(|s| s.2).collect());
        let n = xs.len();
        let dg: Vec<f64> = (0..n).map(|j| (j as f64 * 0.9).sin()).collect();
        let u: Vec<f64> = (0..n).map(|j| 1.0 + (j as f64 * 0.4).cos()).collect();
        let v: Vec<f64> = (0..n).map(|j| -0.5 + (j as f64 * 1.7).sin()).collect();
        let dt = 1e-6;
        let at = |s: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            (
                (0..n).map(|j| xs[j] + s * dt * u[j]).collect(),
                (0..n).map(|j| ys[j] + s * dt * v[j]).collect(),
                (0..n).map(|j| gs[j] + s * dt * dg[j]).collect(),
            )
        };
        let ((xp, yp, gp), (xm, ym, gm)) = (at(1.0), at(-1.0));
        for (local, (cx, cy, rho)) in [(false, (0.25, -0.25, 0.25)), (true, (2.5, 1.5, 0.5))] {
            let (mut plus, mut minus, mut rate) =
                (vec![C64::new(0.0, 0.0); p], vec![C64::new(0.0, 0.0); p], vec![C64::new(0.0, 0.0); p]);
            if local {
                p2l(&xp, &yp, &gp, cx, cy, rho, &mut plus);
                p2l(&xm, &ym, &gm, cx, cy, rho, &mut minus);
                p2l_rate(&xs, &ys, &gs, &dg, &u, &v, cx, cy, rho, &mut rate);
            } else {
                p2m(&xp, &yp, &gp, cx, cy, rho, &mut plus);
                p2m(&xm, &ym, &gm, cx, cy, rho, &mut minus);
                p2m_rate(&xs, &ys, &gs, &dg, &u, &v, cx, cy, rho, &mut rate);
            }
            let scale = rate.iter().fold(0.0f64, |a, c| a.max(c.norm()));
            for k in 0..p {
                let fd = (plus[k] - minus[k]) / (2.0 * dt);
                assert!((fd - rate[k]).norm() < 1e-7 * scale, "local {local} term {k}: {fd} vs {}", rate[k]);
            }
        }
    }

    #[test]
    fn order_grows_with_accuracy() {
        assert!(order_for_tolerance(1e-3, false) < order_for_tolerance(1e-6, false));
        assert!(order_for_tolerance(1e-6, false) < order_for_tolerance(1e-10, false));
        assert_eq!(order_for_tolerance(1e-6, true), order_for_tolerance(1e-6, false) + 1);
    }
}
