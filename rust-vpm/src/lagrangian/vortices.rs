//! Analytic vortices (Lamb–Oseen, Scully, point) and the lattice particles that represent
//! them at the start of a run (Eq. 31).
//!
//! Each vortex gets its own square lattice of spacing h centred on the vortex, keeping the
//! nodes within the seeding radius R, with Γ_i = ω(x_i) h². The particle field is then the
//! lattice quadrature of ω convolved with the particle core ζ_σ (Eqs. 4–6), i.e. a Gaussian
//! blur of variance σ² per axis: a Lamb–Oseen vortex of core r_c (variance r_c²/2 per axis)
//! is represented as a Lamb–Oseen vortex of core r_eff with r_eff² = r_c² + 2σ² ([`Core`]).
//! Heat diffusion then adds 4νt, so the exact particle field at time t is Lamb–Oseen with
//! s² = r_c² + 2σ² + 4νt, which is what a scene's report compares against. (Eq. 32, solving
//! for strengths that reproduce ω itself, is not done here.)

use crate::config::{fail, finite, positive, Check, Seg::Index, Seg::Key};
use crate::error::{Result, VpmError};
use crate::particles::Particles;
use serde::Deserialize;
use std::f64::consts::PI;

/// `[particles]`: the initial lattice.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesConfig {
    /// Lattice spacing h (m), > 0; particle volume V = h² (Eqs. 8, 31).
    pub spacing: f64,
    /// Core radius σ (m), > 0 (exclusive with `overlap`).
    #[serde(default)]
    pub sigma: Option<f64>,
    /// Overlap ratio β, > 0, giving σ = h/β (Eq. 28; the paper uses β = 0.5).
    #[serde(default)]
    pub overlap: Option<f64>,
}

impl ParticlesConfig {
    /// The core radius σ (m), = spacing when neither `sigma` nor `overlap` is given. Call
    /// after the file's validation ([`crate::scene::config::SceneConfig::validate`]).
    pub fn sigma(&self) -> f64 {
        match (self.sigma, self.overlap) {
            (Some(s), _) => s,
            (None, Some(b)) => self.spacing / b,
            (None, None) => self.spacing,
        }
    }

    /// Range check of `[particles]`; with `core_required`, one of `sigma` and `overlap`
    /// must be given.
    pub(crate) fn check(&self, core_required: bool) -> Check {
        positive(vec![Key("particles"), Key("spacing")], self.spacing, "the particle spacing")?;
        match (self.sigma, self.overlap) {
            (Some(_), Some(_)) => {
                fail(vec![Key("particles"), Key("overlap")], "give either `sigma` or `overlap`, not both".into())
            }
            (None, None) if core_required => fail(vec![Key("particles")], "missing `sigma` or `overlap`".into()),
            (None, None) => Ok(()),
            (Some(s), None) => positive(vec![Key("particles"), Key("sigma")], s, "the core radius"),
            (None, Some(b)) => positive(vec![Key("particles"), Key("overlap")], b, "the overlap ratio"),
        }
    }
}

/// The analytic vortex models available for initialisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VortexKind {
    /// ω = Γ/(π r_c²) e^(−r²/r_c²), u_θ = Γ/(2πr)(1 − e^(−r²/r_c²)).
    LambOseen,
    /// u_θ = Γ r/(2π(r² + r_c²)), ω = Γ r_c²/(π(r² + r_c²)²).
    Scully,
    /// A single particle of strength Γ and core `particles.sigma`.
    Point,
}

/// `[[vortex]]`: one analytic vortex.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VortexConfig {
    /// Model.
    pub kind: VortexKind,
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Circulation Γ (m²/s), counter-clockwise positive, ≠ 0.
    pub gamma: f64,
    /// Core radius r_c (m), > 0; required for lamb-oseen and scully, not allowed for point.
    #[serde(default)]
    pub core_radius: Option<f64>,
    /// Seeding radius R (m), > 0: particles are placed on lattice nodes with r ≤ R. Default
    /// R₀ = 3.717 r_c (Lamb–Oseen: 1e-6 of Γ outside) or 9.95 r_c (Scully: 1% of Γ
    /// outside), widened to √(R₀² + 3.717²·4ν t_end) with diffusion (see
    /// [`seeding_radius`]).
    #[serde(default)]
    pub radius: Option<f64>,
}

/// Range checks of `[[vortex]]` tables, shared by scenes and coupled solvers.
pub(crate) fn check_vortices(vortices: &[VortexConfig]) -> Check {
    for (i, v) in vortices.iter().enumerate() {
        let at = |k: &'static str| vec![Key("vortex"), Index(i), Key(k)];
        finite(at("x"), v.x)?;
        finite(at("y"), v.y)?;
        if !(v.gamma.is_finite() && v.gamma != 0.0) {
            return fail(at("gamma"), format!("the circulation must be finite and non-zero, got {}", v.gamma));
        }
        match (v.kind, v.core_radius) {
            (VortexKind::Point, Some(_)) => {
                return fail(at("core_radius"), "a point vortex takes its core from particles.sigma".into())
            }
            (VortexKind::Point, None) => {
                if v.radius.is_some() {
                    return fail(at("radius"), "a point vortex is a single particle and has no seeding radius".into());
                }
            }
            (_, None) => return fail(vec![Key("vortex"), Index(i)], "missing `core_radius`".into()),
            (_, Some(rc)) => positive(at("core_radius"), rc, "the core radius")?,
        }
        if let Some(r) = v.radius {
            positive(at("radius"), r, "the seeding radius")?;
        }
    }
    Ok(())
}

/// Default seeding radius of a Lamb–Oseen vortex in core radii: the circulation outside R
/// is Γ e^(−R²/r_c²), so R = r_c √(ln 1e6) leaves out 1e-6 of Γ.
pub const LAMB_OSEEN_RADIUS: f64 = 3.716_922_188_849_721;
/// Default seeding radius of a Scully vortex in core radii: the circulation outside R is
/// Γ r_c²/(R² + r_c²) (algebraic decay), so R = √99 r_c leaves out 1% of Γ.
pub const SCULLY_RADIUS: f64 = 9.949_874_371_066_2;
/// Refuse scenes that would seed more particles than this (a typo in `spacing`).
pub const MAX_PARTICLES: usize = 20_000_000;

/// Lamb–Oseen vorticity (1/s) of circulation Γ and squared core s² at squared radius r²:
/// ω = Γ/(π s²) e^(−r²/s²).
pub fn lamb_oseen_vorticity(gamma: f64, core2: f64, r2: f64) -> f64 {
    gamma / (PI * core2) * (-r2 / core2).exp()
}

/// Lamb–Oseen velocity (m/s) at offset (dx, dy) from the centre:
/// u_θ = Γ/(2πr)(1 − e^(−r²/s²)), finite (zero) at r = 0.
pub fn lamb_oseen_velocity(gamma: f64, core2: f64, dx: f64, dy: f64) -> (f64, f64) {
    let r2 = dx * dx + dy * dy;
    let q = r2 / core2;
    // (1 − e^(−q))/r² by its series near 0, where the closed form cancels.
    let f = if q < 1e-8 { (1.0 - 0.5 * q) / core2 } else { -(-q).exp_m1() / r2 };
    let k = gamma / (2.0 * PI) * f;
    (-k * dy, k * dx)
}

/// Scully vorticity (1/s): ω = Γ r_c²/(π(r² + r_c²)²), from u_θ = Γ r/(2π(r² + r_c²)).
pub fn scully_vorticity(gamma: f64, rc2: f64, r2: f64) -> f64 {
    gamma * rc2 / (PI * (r2 + rc2) * (r2 + rc2))
}

/// ∇²ω of the Scully vortex: with s = r² + r_c², ω = A/s² (A = Γ r_c²/π) and
/// ∇²ω = (1/r) d/dr (r dω/dr) = −8A (r_c² − 2r²)/s⁴.
pub fn scully_vorticity_laplacian(gamma: f64, rc2: f64, r2: f64) -> f64 {
    let s = r2 + rc2;
    -8.0 * gamma * rc2 / PI * (rc2 - 2.0 * r2) / (s * s * s * s)
}

/// Analytic vorticity of a configured vortex at squared distance r² from its centre.
/// A point vortex has none (it is seeded as one particle).
pub fn vortex_vorticity(v: &VortexConfig, r2: f64) -> f64 {
    let rc = v.core_radius.unwrap_or(0.0);
    match v.kind {
        VortexKind::LambOseen => lamb_oseen_vorticity(v.gamma, rc * rc, r2),
        VortexKind::Scully => scully_vorticity(v.gamma, rc * rc, r2),
        VortexKind::Point => 0.0,
    }
}

/// Seeding radius R (m) of a vortex: `radius` if given, else the model's default R₀
/// widened for viscous spreading over the run, R = √(R₀² + 3.717² · 4ν t_end). PSE only
/// moves strength between existing particles, so the lattice must already cover the
/// final vortex: for Lamb–Oseen this is R = 3.717 √(r_c² + 4νt_end), the radius outside
/// which the vortex at t_end holds 1e-6 of Γ. `spread2` is 4ν t_end (m²).
pub fn seeding_radius(v: &VortexConfig, spread2: f64) -> f64 {
    let rc = v.core_radius.unwrap_or(0.0);
    let r0 = match v.kind {
        VortexKind::LambOseen => LAMB_OSEEN_RADIUS * rc,
        VortexKind::Scully => SCULLY_RADIUS * rc,
        VortexKind::Point => return 0.0,
    };
    v.radius.unwrap_or_else(|| (r0 * r0 + LAMB_OSEEN_RADIUS * LAMB_OSEEN_RADIUS * spread2).sqrt())
}

/// The initial particles and, for each, the index of the `[[vortex]]` it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub particles: Particles,
    pub labels: Vec<usize>,
}

/// How a lattice of Gaussian particles represents a smooth vortex core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Core {
    /// Γ_i = ω(x_i) h² (Eq. 31): the particle field is ω blurred by the particle core, a
    /// Lamb–Oseen core r_c becoming √(r_c² + 2σ²) (pure-Lagrangian scenes, whose reports
    /// compare against that).
    Blurred,
    /// The particle field is the vortex itself: a Lamb–Oseen vortex is seeded with core
    /// √(r_c² − 2σ²), which the particle blur widens back to r_c exactly (a Gaussian
    /// convolved with a Gaussian). A Scully core takes Γ_i = h²(ω − (σ²/2)∇²ω)(x_i): the
    /// blur of variance σ² per axis adds (σ²/2)∇²ω + O(σ⁴∇⁴ω), so the particle field is
    /// the vortex to O(σ⁴/r_c⁴) (the BVI's particles, σ = 0.16 r_c: the velocity within
    /// 0.35% of its peak where the blurred core was 4.9% off). Coupled solvers need this:
    /// any difference between the particle field and the vortex is left to the mesh,
    /// which smears it.
    /// A compressible coupled solver's particles carry the core's enthalpy dip as well,
    /// seeded on the same lattices by [`crate::coupling::dip::seed_vortex_dips`].
    Exact,
}

/// Lattice particles for `vortices` (see the module notes): spacing `h` (m), core `sigma`
/// (m), seeding radii widened by the viscous spread `spread2` = 4ν t_end (m²).
pub fn seed_vortices(vortices: &[VortexConfig], h: f64, sigma: f64, spread2: f64, core: Core) -> Result<Scene> {
    let estimate: f64 = vortices.iter().map(|v| PI * (seeding_radius(v, spread2) / h + 1.0).powi(2)).sum();
    if estimate > MAX_PARTICLES as f64 {
        return Err(VpmError::InvalidOption {
            name: "particles.spacing",
            value: h.to_string(),
            reason: format!("the scene would need about {estimate:.3e} particles (limit {MAX_PARTICLES})"),
        });
    }
    let mut particles = Particles::with_capacity(estimate as usize);
    let mut labels = Vec::with_capacity(estimate as usize);
    for (k, v) in vortices.iter().enumerate() {
        if v.kind == VortexKind::Point {
            particles.push(v.x, v.y, v.gamma, sigma);
            labels.push(k);
            continue;
        }
        let seeded = seeded_core(v, k, sigma, core)?;
        let (offset_x, offset_y, _) = lattice_offsets(v, h, spread2);
        let deblur = core == Core::Exact && v.kind == VortexKind::Scully;
        let rc2 = v.core_radius.unwrap_or(0.0).powi(2);
        for (&dx, &dy) in offset_x.iter().zip(&offset_y) {
            let r2 = dx * dx + dy * dy;
            // Eq. 31: Γ_i = ω(x_i) h² (less the blur's first term for an exact Scully core)
            let mut omega = vortex_vorticity(&seeded, r2);
            if deblur {
                omega -= 0.5 * sigma * sigma * scully_vorticity_laplacian(v.gamma, rc2, r2);
            }
            particles.push(v.x + dx, v.y + dy, omega * h * h, sigma);
            labels.push(k);
        }
    }
    particles.validate()?;
    Ok(Scene { particles, labels })
}

/// The vortex whose vorticity vortex `k`'s lattice samples: `v` itself, or with
/// [`Core::Exact`] a Lamb–Oseen core narrowed to √(r_c² − 2σ²) for cores σ.
fn seeded_core(v: &VortexConfig, k: usize, sigma: f64, core: Core) -> Result<VortexConfig> {
    let mut seeded = *v;
    if core == Core::Exact && v.kind == VortexKind::LambOseen {
        let rc = v.core_radius.unwrap_or(0.0);
        let s2 = rc * rc - 2.0 * sigma * sigma;
        if s2 <= 0.0 {
            return Err(VpmError::InvalidOption {
                name: "particles.sigma",
                value: sigma.to_string(),
                reason: format!(
                    "vortex {k}: a Lamb–Oseen core r_c = {rc} needs σ < r_c/√2 = {:.4e} to be represented exactly",
                    rc / std::f64::consts::SQRT_2
                ),
            });
        }
        seeded.core_radius = Some(s2.sqrt());
    }
    Ok(seeded)
}

/// The offsets (dx, dy) (m) from the centre of vortex `v` of the nodes of its lattice of
/// spacing `h` within its seeding radius R ([`seeding_radius`] with `spread2`), row after
/// row, and R: where [`seed_vortices`] puts that vortex's particles, in their order.
pub fn lattice_offsets(v: &VortexConfig, h: f64, spread2: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let r = seeding_radius(v, spread2);
    let m = (r / h).floor() as i64;
    let r2_max = r * r;
    let (mut offset_x, mut offset_y) = (Vec::new(), Vec::new());
    for i in -m..=m {
        for j in -m..=m {
            let (dx, dy) = (i as f64 * h, j as f64 * h);
            if dx * dx + dy * dy <= r2_max {
                offset_x.push(dx);
                offset_y.push(dy);
            }
        }
    }
    (offset_x, offset_y, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scully_laplacian_is_the_laplacian_of_the_vorticity() {
        // Radial ∇²ω = ω'' + ω'/r by central differences in r.
        let (g, rc2) = (-54.45, 0.05f64 * 0.05);
        let w = |r: f64| scully_vorticity(g, rc2, r * r);
        for r in [0.0101, 0.03, 0.05, 0.08, 0.2, 0.6] {
            let d = 1e-5 * r;
            let lap = (w(r + d) - 2.0 * w(r) + w(r - d)) / (d * d) + (w(r + d) - w(r - d)) / (2.0 * d * r);
            let exact = scully_vorticity_laplacian(g, rc2, r * r);
            assert!((lap - exact).abs() < 1e-5 * exact.abs().max(1e3), "r = {r}: {lap} vs {exact}");
        }
    }

    #[test]
    fn lamb_oseen_velocity_is_the_curl_partner_of_the_vorticity() {
        // Circulation inside r from u_θ: 2πr u_θ = Γ(1 − e^(−r²/s²)).
        let (g, s2) = (1.5, 0.02);
        let (u, v) = lamb_oseen_velocity(g, s2, 0.0, 0.1);
        assert!(v.abs() < 1e-18);
        assert!((-u * 2.0 * PI * 0.1 - g * (1.0 - (-0.01f64 / s2).exp())).abs() < 1e-14);
        let (u, v) = lamb_oseen_velocity(g, s2, 1e-7, 0.0);
        assert!(u.abs() < 1e-20 && (v - g / (2.0 * PI * s2) * 1e-7).abs() < 1e-18);
    }
}
