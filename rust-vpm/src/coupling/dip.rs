//! The core's enthalpy dip, carried by the particles (coupled compressible solvers).
//!
//! The split-velocity method hands the vortex's velocity to the particles, but in a
//! compressible solver the core's thermodynamic dip (ρ, p, h lower in the core) stays on
//! the mesh. At h = r_c it is two cells wide, and a finite-volume transport carries it at
//! the phase speed of its discrete derivative, below U∞ at kh ≈ 1–3: the dip falls behind
//! the particles and the pressure equation's response slows the particles down with it
//! (docs/coupling.md, "Stop 16"). Here the particles carry the dip as well, so that the
//! solver's face interpolation of h and ρ can take the dip from the particles and
//! interpolate only the smooth rest (`vpmDip` in openfoam-bridge).
//!
//! - **The dip.** A homentropic vortex in cyclostrophic balance has dp/dr = ρu_θ²/r and
//!   dh = dp/ρ, so its enthalpy dip is ĥ(r) = −∫_r^∞ u_θ²(r')/r' dr' (J/kg), whatever the
//!   gas. ρ and e follow from it on the solver's side: ρ̂ = ρĥ/c², ê = pĥ/(ρc²).
//! - **On the particles.** A second strength q_i (J/kg·m²) with ĥ(x) = Σ q_i ζ_σ(x − x_i),
//!   the blob sum of ω̂ (Eqs. 4–6). Seeded on the lattice as q_i = h²(ĥ_R − (σ²/2)∇²ĥ)(r_i)
//!   where ĥ_R = ĥ − ĥ(R) inside the seeding radius R: the σ²/2 term undoes, to first
//!   order, the blob's blur (ζ_σ is a Gaussian of variance σ² per direction), and the
//!   offset ĥ(R) makes the carried dip end at zero where the particles end, leaving the
//!   smooth 1/r² tail to the mesh. Remeshing spreads q with Γ; nothing else changes it,
//!   since Dh/Dt of a homentropic core in a uniform stream is zero. Whatever the carried
//!   dip misses stays on the mesh, which still holds the whole field.
//! - **At a face.** A finite-volume flux difference (F(x + h/2) − F(x − h/2))/h of point
//!   values F = ĥ is the derivative only to O(h²): symbol sin θ/θ, θ = kh/2, 16% slow at
//!   kh = 2. The face value that makes the difference exactly the derivative at the cell
//!   centre x is the telescoping sum along the face normal n, with cells h apart:
//!
//!     F(x_f) = (h/2) [Σ_{m≥0} ∂_nĥ(x_f − (m + ½)h n) − Σ_{m≥0} ∂_nĥ(x_f + (m + ½)h n)],
//!
//!   since F(x_f) − F(x_f − h n) = h ∂_nĥ(x_f − h n/2) term by term. Both sums end where
//!   the dip ends, and far from it on either side F vanishes to the accuracy of the
//!   midpoint rule for ∫∂_nĥ = 0 (spectral for a smooth dip). It is exact on a uniform
//!   mesh and O(h²)-close to ĥ wherever the dip is resolved; on a stretched mesh the sample
//!   points are not the cell centres and it is an approximation of the same order as the
//!   mesh's own. Throw-away runs with the analytic dip (docs/coupling.md, "Stop 16"): the L2
//!   after 50 r_c went from 0.054 (exact point values at the faces) to 0.030 with exact
//!   face values of this kind.

use crate::error::{Result, VpmError};
use crate::lagrangian::vortices::{lattice_offsets, VortexConfig, VortexKind};
use crate::lagrangian::vorticity::{laplacian_at, vorticity_at};
use crate::particles::Particles;
use std::f64::consts::PI;

/// Relative size below which blob terms are skipped in the dip sums.
const SUM_TOL: f64 = 1e-10;

/// Azimuthal velocity u_θ(r) (m/s) of an analytic or tabulated vortex (Lamb–Oseen,
/// Scully, table); 0 for a point vortex, which has no resolved core.
pub fn u_theta(v: &VortexConfig, r: f64) -> f64 {
    if let (VortexKind::Table, Some(p)) = (v.kind, &v.profile) {
        return p.u_theta_at(r);
    }
    let rc = v.core_radius.unwrap_or(0.0);
    let k = v.gamma / (2.0 * PI);
    match v.kind {
        VortexKind::LambOseen if r > 1e-12 * rc => k / r * -(-(r * r) / (rc * rc)).exp_m1(),
        VortexKind::LambOseen => k * r / (rc * rc),
        VortexKind::Scully => k * r / (r * r + rc * rc),
        VortexKind::Point | VortexKind::Table => 0.0,
    }
}

/// The core's size (m): r_c, or a table's radius of its largest u_θ; None for a point.
fn core_scale(v: &VortexConfig) -> Option<f64> {
    match (v.kind, v.core_radius, &v.profile) {
        (VortexKind::Point, _, _) => None,
        (VortexKind::Table, _, Some(p)) => Some(p.core_scale()),
        (_, rc, _) => rc,
    }
}

/// ĥ(r) = −∫_r^∞ u_θ²/r' dr' (J/kg) of the homentropic core (module notes): Simpson's
/// rule in ln r' from r to 10³ r_c (a table's core scale for r_c, 10³ of it beyond its
/// end), and the potential vortex's −(Γ/2π)²/(2R²) beyond.
pub fn enthalpy_dip(v: &VortexConfig, r: f64) -> f64 {
    let Some(rc) = core_scale(v) else {
        return 0.0;
    };
    let far = 1e3 * rc;
    let k = v.circulation() / (2.0 * PI);
    let tail = -k * k / (2.0 * far * far);
    // Below 1e-4 r_c the integrand u_θ² ≈ (Ωr)² adds less than 1e-8 of the dip.
    let (a, b) = ((r.max(1e-4 * rc)).ln(), far.ln());
    if a >= b {
        return -k * k / (2.0 * r * r);
    }
    let n = 4000;
    let ds = (b - a) / n as f64;
    let f = |s: f64| u_theta(v, s.exp()).powi(2);
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * ds) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    -(sum * ds / 3.0) + tail
}

/// ∇²ĥ = (1/r) d(u_θ²)/dr (1/s²) of the same core.
pub fn enthalpy_dip_laplacian(v: &VortexConfig, r: f64) -> f64 {
    let rc = core_scale(v).unwrap_or(0.0);
    if rc <= 0.0 {
        return 0.0;
    }
    let d = 1e-4 * rc;
    let r = r.max(2.0 * d); // at r → 0 the limit 2Ω² is reached to O(d²)
    (u_theta(v, r + d).powi(2) - u_theta(v, r - d).powi(2)) / (2.0 * d * r)
}

/// The strengths q_i (J/kg·m²) of lattice particles at offsets (dx, dy) (m) from the
/// centre of vortex `v`, spacing `h`, cores `sigma`, seeding radius `radius` (module notes),
/// refined by two fixed-point passes q_i += h²(ĥ_R − Σ_j q_j ζ_σ)(x_i), which take the blob
/// sum from 0.4% to 0.01% of the dip at the centre on the compressible case's lattice.
pub fn seed_strengths(v: &VortexConfig, dx: &[f64], dy: &[f64], h: f64, sigma: f64, radius: f64) -> Result<Vec<f64>> {
    if v.kind == VortexKind::Point {
        return Ok(vec![0.0; dx.len()]);
    }
    let edge = enthalpy_dip(v, radius);
    let target: Vec<f64> = dx.iter().zip(dy).map(|(x, y)| enthalpy_dip(v, x.hypot(*y)) - edge).collect();
    let mut p = Particles::with_capacity(dx.len());
    for (i, (x, y)) in dx.iter().zip(dy).enumerate() {
        let r = x.hypot(*y);
        p.push_with_h_dip(*x, *y, 1.0, sigma, h * h * (target[i] - 0.5 * sigma * sigma * enthalpy_dip_laplacian(v, r)));
    }
    for _ in 0..2 {
        let got = enthalpy_dip_at(&p, dx, dy)?;
        for i in 0..p.len() {
            p.h_dip[i] += h * h * (target[i] - got[i]);
        }
    }
    Ok(p.h_dip)
}

/// Give the lattice particles of `vortices` in `p`, as
/// [`crate::lagrangian::vortices::seed_vortices`] seeded them (spacing `h`, cores `sigma`,
/// viscous spread `spread2`, vortex after vortex), their enthalpy-dip strengths: those of
/// [`seed_strengths`] for each vortex itself, not for the narrower core a
/// [`crate::lagrangian::vortices::Core::Exact`] lattice samples. Point vortices carry none.
pub fn seed_vortex_dips(p: &mut Particles, vortices: &[VortexConfig], h: f64, sigma: f64, spread2: f64) -> Result<()> {
    let mut first = 0;
    for v in vortices {
        if v.kind == VortexKind::Point {
            first += 1;
            continue;
        }
        let (dx, dy, radius) = lattice_offsets(v, h, spread2);
        let q = seed_strengths(v, &dx, &dy, h, sigma, radius)?;
        let expected = first + q.len();
        let Some(slot) = p.h_dip.get_mut(first..expected) else {
            return Err(VpmError::LengthMismatch { what: "particles of the vortices", got: p.len(), expected });
        };
        slot.copy_from_slice(&q);
        first = expected;
    }
    p.validate()
}

/// ĥ(x) = Σ q_i ζ_σi(x − x_i) (J/kg) at the targets.
pub fn enthalpy_dip_at(p: &Particles, tx: &[f64], ty: &[f64]) -> Result<Vec<f64>> {
    if !p.has_h_dip() {
        p.validate()?;
        return Ok(vec![0.0; tx.len()]);
    }
    let q = Particles { gamma: p.h_dip.clone(), ..p.clone() };
    vorticity_at(&q, tx, ty, SUM_TOL)
}

/// ∇ĥ (J/kg/m) at the targets: Σ q_i ∇ζ_σi, from the Laplacian sums of û, whose
/// (−∂ω̂/∂y, ∂ω̂/∂x) with Γ replaced by q is (−∂ĥ/∂y, ∂ĥ/∂x).
pub fn enthalpy_dip_gradient_at(p: &Particles, tx: &[f64], ty: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    if !p.has_h_dip() {
        p.validate()?;
        return Ok((vec![0.0; tx.len()], vec![0.0; tx.len()]));
    }
    let q = Particles { gamma: p.h_dip.clone(), ..p.clone() };
    let (lx, ly) = laplacian_at(&q, tx, ty, SUM_TOL)?;
    Ok((ly, lx.into_iter().map(|v| -v).collect()))
}

/// Faces given by centre (x, y), unit normal (nx, ny) and spacing h along the normal (the
/// distance between the two cell centres, m): the face value F of the module notes (J/kg).
/// Faces farther from every particle than the blob sums reach get 0.
pub fn face_enthalpy_dip(p: &Particles, x: &[f64], y: &[f64], nx: &[f64], ny: &[f64], h: &[f64]) -> Result<Vec<f64>> {
    let n = x.len();
    for (what, len) in [("face y", y.len()), ("face nx", nx.len()), ("face ny", ny.len()), ("face h", h.len())] {
        if len != n {
            return Err(VpmError::LengthMismatch { what, got: len, expected: n });
        }
    }
    if let Some(i) = (0..n).find(|&i| !(h[i].is_finite() && h[i] > 0.0)) {
        return Err(VpmError::InvalidOption {
            name: "face spacing",
            value: h[i].to_string(),
            reason: format!("face {i}: the distance between its cell centres must be finite and > 0"),
        });
    }
    let mut out = vec![0.0; n];
    if !p.has_h_dip() || n == 0 {
        p.validate()?;
        return Ok(out);
    }
    // The sums reach `reach` beyond the particles: the box where ∇ĥ is not negligible.
    let reach = crate::velocity::kernel::gaussian_cutoff_radius(p.sigma_max(), SUM_TOL, true);
    let [bx0, by0, bx1, by1] = p.bounding_box();
    let (bx0, by0, bx1, by1) = (bx0 - reach, by0 - reach, bx1 + reach, by1 + reach);
    // Per face: the samples m = 0, 1, … on each side whose points fall in the box.
    let mut faces: Vec<(usize, usize, usize)> = Vec::new(); // (face, first sample, count)
    let (mut tx, mut ty, mut sign) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        if x[i] < bx0 - reach || x[i] > bx1 + reach || y[i] < by0 - reach || y[i] > by1 + reach {
            continue; // F is the whole ∫∂_nĥ or nothing of it: 0 either way
        }
        let first = tx.len();
        // The box spans at most its diagonal along any ray through it.
        let span = (bx1 - bx0).hypot(by1 - by0) + 2.0 * reach;
        // (a face a millionth of the particles' extent apart is no mesh face: its samples
        // would take O(span/h) time and memory)
        let samples = (span / h[i]).ceil();
        if !(samples <= 1e6) {
            return Err(VpmError::InvalidOption {
                name: "face spacing",
                value: format!("face {i}: h = {:e} m", h[i]),
                reason: format!("below 1e-6 of the particles' extent with their reach ({span:e} m)"),
            });
        }
        let m_max = samples as usize + 1;
        for side in [-1.0f64, 1.0] {
            for m in 0..m_max {
                let s = side * (m as f64 + 0.5) * h[i];
                let (px, py) = (x[i] + s * nx[i], y[i] + s * ny[i]);
                if px >= bx0 && px <= bx1 && py >= by0 && py <= by1 {
                    tx.push(px);
                    ty.push(py);
                    sign.push(-side); // upstream (−) samples add, downstream subtract
                }
            }
        }
        faces.push((i, first, tx.len() - first));
    }
    let (gx, gy) = enthalpy_dip_gradient_at(p, &tx, &ty)?;
    for &(i, first, count) in &faces {
        out[i] = 0.5 * h[i] * (first..first + count).map(|k| sign[k] * (gx[k] * nx[i] + gy[k] * ny[i])).sum::<f64>();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vortices::{seed_vortices, seeding_radius, Core};

    /// The particles of one vortex as a coupled solver seeds them: exact core and dip.
    fn seed_with_dip(v: &VortexConfig, h: f64, sigma: f64) -> Particles {
        let v = std::slice::from_ref(v);
        let mut p = seed_vortices(v, h, sigma, 0.0, Core::Exact).unwrap().particles;
        seed_vortex_dips(&mut p, v, h, sigma, 0.0).unwrap();
        p
    }

    fn lamb_oseen(gamma: f64, rc: f64) -> VortexConfig {
        VortexConfig { kind: VortexKind::LambOseen, x: 0.0, y: 0.0, gamma, core_radius: Some(rc), radius: None, profile: None }
    }

    /// E1(x) by its series (x ≤ 1 here), for the closed form below.
    fn e1(x: f64) -> f64 {
        let mut sum = -0.577_215_664_901_532_9 - x.ln();
        let mut term = 1.0;
        for k in 1..60 {
            term *= -x / k as f64;
            sum -= term / k as f64;
        }
        sum
    }

    #[test]
    fn lamb_oseen_dip_is_the_closed_form_and_balances_the_rotation() {
        let (gamma, rc) = (52.11, 0.1);
        let v = lamb_oseen(gamma, rc);
        let k2 = (gamma / (2.0 * PI)).powi(2);
        // ĥ(0) = −(Γ/2π)² ln 2 / r_c²; ĥ(r) = −(Γ/2π)²/(2r_c²) [(1 − e^−s)²/s + 2(E1(s) − E1(2s))].
        let h0 = enthalpy_dip(&v, 0.0);
        assert!((h0 / (-k2 * 2f64.ln() / (rc * rc)) - 1.0).abs() < 1e-8, "{h0}");
        for r in [0.03, 0.07] {
            let s: f64 = r * r / (rc * rc);
            let exact = -k2 / (2.0 * rc * rc) * ((-(-s).exp_m1()).powi(2) / s + 2.0 * (e1(s) - e1(2.0 * s)));
            assert!((enthalpy_dip(&v, r) / exact - 1.0).abs() < 1e-8, "r {r}: {} vs {exact}", enthalpy_dip(&v, r));
        }
        // Cyclostrophic balance dĥ/dr = u_θ²/r, and far out the potential vortex's −(Γ/2π)²/(2r²).
        let (r, d) = (0.12, 1e-5);
        let slope = (enthalpy_dip(&v, r + d) - enthalpy_dip(&v, r - d)) / (2.0 * d);
        assert!((slope / (u_theta(&v, r).powi(2) / r) - 1.0).abs() < 1e-6);
        assert!((enthalpy_dip(&v, 2.0) / (-k2 / 8.0) - 1.0).abs() < 1e-9);
    }

    /// A tabulated Lamb–Oseen core (41 radii to 4 r_c, as `[vortex.profile]` in a file) has
    /// the analytic core's dip, velocity and dip Laplacian: the table's spline is used
    /// wherever u_θ is.
    #[test]
    fn a_tabulated_core_has_the_analytic_cores_dip() {
        let (gamma, rc) = (52.11, 0.1);
        let lo = lamb_oseen(gamma, rc);
        let r: Vec<f64> = (0..=40).map(|k| 0.4 * k as f64 / 40.0).collect();
        let u: Vec<String> = r.iter().map(|&x| format!("{:e}", u_theta(&lo, x))).collect();
        let rs: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
        let text = format!("r = [{}]\nu_theta = [{}]\n", rs.join(", "), u.join(", "));
        let table = VortexConfig {
            kind: VortexKind::Table,
            x: 0.0,
            y: 0.0,
            gamma: f64::NAN,
            core_radius: None,
            radius: None,
            profile: Some(toml::from_str(&text).unwrap()),
        };
        let h0 = enthalpy_dip(&lo, 0.0);
        for x in [0.0, 0.03, 0.1, 0.2, 0.35, 1.0] {
            let (a, b) = (enthalpy_dip(&table, x), enthalpy_dip(&lo, x));
            assert!((a - b).abs() < 1e-4 * h0.abs(), "r {x}: dip {a} against {b}");
        }
        let lap0 = enthalpy_dip_laplacian(&lo, 0.05);
        assert!((enthalpy_dip_laplacian(&table, 0.05) / lap0 - 1.0).abs() < 2e-3);
    }

    #[test]
    fn seeded_particles_carry_the_dip_inside_the_seeding_radius() {
        let (gamma, rc, h, sigma) = (52.11, 0.1, 0.02, 0.02);
        let v = lamb_oseen(gamma, rc);
        let particles = seed_with_dip(&v, h, sigma);
        let radius = seeding_radius(&v, 0.0);
        let edge = enthalpy_dip(&v, radius);
        let centre = enthalpy_dip(&v, 0.0) - edge;
        let r: Vec<f64> = (0..=30).map(|i| i as f64 * 0.01).collect();
        let got = enthalpy_dip_at(&particles, &r, &vec![0.0; r.len()]).unwrap();
        for (ri, g) in r.iter().zip(&got) {
            let want = enthalpy_dip(&v, *ri) - edge;
            assert!((g - want).abs() < 5e-4 * centre.abs(), "r {ri}: {g} vs {want}");
        }
        // Without the blur correction (q_i = h² ĥ_R(x_i)) the centre is more than 1% off.
        let plain: f64 = (0..particles.len())
            .map(|i| {
                let (x, y) = (particles.x[i], particles.y[i]);
                h * h * (enthalpy_dip(&v, x.hypot(y)) - edge) * (-(x * x + y * y) / (2.0 * sigma * sigma)).exp()
                    / (2.0 * PI * sigma * sigma)
            })
            .sum();
        assert!((plain - centre).abs() > 0.01 * centre.abs(), "{plain} {centre}");
    }

    #[test]
    fn face_values_make_the_flux_difference_the_point_derivative() {
        // A dip of core r_c = h carried along x: (F(x + h/2) − F(x − h/2))/h against ∂ĥ/∂x.
        let (gamma, rc, hp, sigma) = (52.11, 0.1, 0.02, 0.02);
        let v = lamb_oseen(gamma, rc);
        let p = seed_with_dip(&v, hp, sigma);
        let h = rc;
        let xs: Vec<f64> = (-6..=6).map(|i| i as f64 * 0.5 * h + 0.013).collect();
        let (mut err_face, mut err_point, mut norm) = (0.0f64, 0.0f64, 0.0f64);
        for &xc in &xs {
            let yc = 0.021;
            let face = |dx: f64| face_enthalpy_dip(&p, &[xc + dx], &[yc], &[1.0], &[0.0], &[h]).unwrap()[0];
            let point = |dx: f64| enthalpy_dip_at(&p, &[xc + dx], &[yc]).unwrap()[0];
            let d = 1e-4;
            let exact = (point(d) - point(-d)) / (2.0 * d);
            eprintln!(
                "x {xc:.3} exact {exact:.1} face {:.1} point {:.1}",
                (face(h / 2.0) - face(-h / 2.0)) / h - exact,
                (point(h / 2.0) - point(-h / 2.0)) / h - exact
            );
            err_face = err_face.max(((face(h / 2.0) - face(-h / 2.0)) / h - exact).abs());
            err_point = err_point.max(((point(h / 2.0) - point(-h / 2.0)) / h - exact).abs());
            norm = norm.max(exact.abs());
        }
        assert!(err_point > 0.05 * norm, "point values: {err_point} of {norm}");
        assert!(err_face < 1e-6 * norm, "face values: {err_face} of {norm}");
    }

    #[test]
    fn no_dip_gives_zero_and_mismatched_faces_are_named() {
        let mut p = Particles::new();
        p.push(0.0, 0.0, 1.0, 0.1);
        assert_eq!(enthalpy_dip_at(&p, &[0.0], &[0.0]).unwrap(), vec![0.0]);
        let e = face_enthalpy_dip(&p, &[0.0], &[0.0], &[1.0], &[0.0, 1.0], &[0.1]).unwrap_err().to_string();
        assert!(e.contains("face ny"), "{e}");
    }
}
