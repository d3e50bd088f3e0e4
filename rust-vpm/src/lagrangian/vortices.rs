//! Analytic vortices (Lamb–Oseen, Scully, point) and the lattice particles that represent
//! them at the start of a run (Eq. 31).
//!
//! Each vortex gets its own square lattice of spacing h centred on the vortex, keeping the
//! nodes within the seeding radius R, with Γ_i = ω(x_i) h². The particle field is then the
//! lattice quadrature of ω convolved with the particle core ζ_σ (Eqs. 4–6), i.e. a Gaussian
//! blur of variance σ² per axis: a Lamb–Oseen vortex of core r_c (variance r_c²/2 per axis)
//! is represented as a Lamb–Oseen vortex of core r_eff with r_eff² = r_c² + 2σ² ([`Core`]).
//! Heat diffusion then adds 4νt, so the exact particle field at time t is Lamb–Oseen with
//! s² = r_c² + 2σ² + 4νt, which is what a scene's report compares against. Coupled solvers
//! take the cores exactly instead ([`Core::Exact`]; Scully and tabulated cores by Eq. 32,
//! [`crate::lagrangian::deblur`]).

use crate::config::{fail, finite, positive, Check, Seg::Index, Seg::Key};
use crate::error::{Result, VpmError};
use crate::lagrangian::deblur::lattice_strengths;
pub use crate::lagrangian::profile::Profile;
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
    /// u_θ(r) from a table, `[vortex.profile]` r = […] (m), u_theta = […] (m/s); Γ is the
    /// table's 2π r u_θ at its last radius, potential beyond ([`Profile`]).
    Table,
}

/// `[[vortex]]`: one analytic vortex.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VortexConfig {
    /// Model.
    pub kind: VortexKind,
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Circulation Γ (m²/s), counter-clockwise positive, ≠ 0; not given for a table, whose
    /// circulation is its own (read it by [`VortexConfig::circulation`]).
    #[serde(default = "not_given")]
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
    /// kind = "table": the tabulated u_θ(r), `[vortex.profile]`.
    #[serde(default)]
    pub profile: Option<Profile>,
}

fn not_given() -> f64 {
    f64::NAN
}

impl VortexConfig {
    /// Circulation Γ (m²/s): `gamma`, or a table's own.
    pub fn circulation(&self) -> f64 {
        match &self.profile {
            Some(p) if self.kind == VortexKind::Table => p.gamma(),
            _ => self.gamma,
        }
    }

    /// The table of a kind = "table" vortex (checked by the configuration's validation).
    fn table(&self) -> Option<&Profile> {
        if self.kind == VortexKind::Table {
            self.profile.as_ref()
        } else {
            None
        }
    }
}

/// Range checks of `[[vortex]]` tables, shared by scenes and coupled solvers.
pub(crate) fn check_vortices(vortices: &[VortexConfig]) -> Check {
    for (i, v) in vortices.iter().enumerate() {
        let at = |k: &'static str| vec![Key("vortex"), Index(i), Key(k)];
        finite(at("x"), v.x)?;
        finite(at("y"), v.y)?;
        if v.kind == VortexKind::Table {
            check_table_vortex(v, i)?;
            if let Some(r) = v.radius {
                positive(at("radius"), r, "the seeding radius")?;
            }
            continue;
        }
        if v.profile.is_some() {
            return fail(at("profile"), "a tabulated profile needs kind = \"table\"".into());
        }
        if v.gamma.is_nan() {
            return fail(vec![Key("vortex"), Index(i)], "missing `gamma`".into());
        }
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

/// A kind = "table" vortex: a `[vortex.profile]`, no `gamma` or `core_radius` (the table
/// gives both).
fn check_table_vortex(v: &VortexConfig, i: usize) -> Check {
    let at = |k: &'static str| vec![Key("vortex"), Index(i), Key(k)];
    if v.profile.is_none() {
        return fail(vec![Key("vortex"), Index(i)], "kind = \"table\" needs a [vortex.profile] with r and u_theta".into());
    }
    if !v.gamma.is_nan() {
        return fail(at("gamma"), "a table's circulation is its own (2π r u_theta at its last radius): leave out `gamma`".into());
    }
    if v.core_radius.is_some() {
        return fail(at("core_radius"), "a table's core is its own: leave out `core_radius`".into());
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

/// Analytic vorticity of a configured vortex at squared distance r² from its centre.
/// A point vortex has none (it is seeded as one particle).
pub fn vortex_vorticity(v: &VortexConfig, r2: f64) -> f64 {
    let rc = v.core_radius.unwrap_or(0.0);
    match v.kind {
        VortexKind::LambOseen => lamb_oseen_vorticity(v.gamma, rc * rc, r2),
        VortexKind::Scully => scully_vorticity(v.gamma, rc * rc, r2),
        VortexKind::Point => 0.0,
        VortexKind::Table => v.table().map_or(0.0, |p| p.vorticity(r2)),
    }
}

/// Seeding radius R (m) of a vortex: `radius` if given, else the model's default R₀
/// widened for viscous spreading over the run, R = √(R₀² + 3.717² · 4ν t_end), R₀ the
/// table's last radius for a table (no vorticity beyond it). PSE only
/// moves strength between existing particles, so the lattice must already cover the
/// final vortex: for Lamb–Oseen this is R = 3.717 √(r_c² + 4νt_end), the radius outside
/// which the vortex at t_end holds 1e-6 of Γ. `spread2` is 4ν t_end (m²).
pub fn seeding_radius(v: &VortexConfig, spread2: f64) -> f64 {
    let rc = v.core_radius.unwrap_or(0.0);
    let r0 = match v.kind {
        VortexKind::LambOseen => LAMB_OSEEN_RADIUS * rc,
        VortexKind::Scully => SCULLY_RADIUS * rc,
        VortexKind::Point => return 0.0,
        VortexKind::Table => v.table().map_or(0.0, Profile::end),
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
    /// convolved with a Gaussian). A Scully or tabulated core takes the strengths of
    /// A Γ = ω at the nodes (Eq. 32, [`lattice_strengths`]), its vorticity matched there to
    /// 1e-6 of its peak: the particles' own vorticity is then within 0.5% of the core's
    /// peak between the nodes too (the tests; the first-order deblur Γ_i = h²(ω −
    /// (σ²/2)∇²ω)(x_i) used for Scully until 2026-12-25 left 7.4% there, though its
    /// velocity was within 0.35%). Coupled solvers need this: any difference between the
    /// particle field and the vortex is left to the mesh, which smears it.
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
        // Eq. 31, Γ_i = ω(x_i) h², or the strengths of A Γ = ω (Eq. 32) for an exact Scully
        // or tabulated core
        let omega: Vec<f64> = offset_x.iter().zip(&offset_y).map(|(dx, dy)| vortex_vorticity(&seeded, dx * dx + dy * dy)).collect();
        let gamma = if core == Core::Exact && matches!(v.kind, VortexKind::Scully | VortexKind::Table) {
            lattice_strengths(&offset_x, &offset_y, &omega, h, sigma)?.0
        } else {
            omega.iter().map(|w| w * h * h).collect()
        };
        for ((dx, dy), g) in offset_x.iter().zip(&offset_y).zip(gamma) {
            particles.push(v.x + dx, v.y + dy, g, sigma);
            labels.push(k);
        }
    }
    particles.validate()?;
    Ok(Scene { particles, labels })
}

/// The vortex whose vorticity vortex `k`'s lattice samples: `v` itself, or with
/// [`Core::Exact`] a Lamb–Oseen core narrowed to √(r_c² − 2σ²) for cores σ.
fn seeded_core(v: &VortexConfig, k: usize, sigma: f64, core: Core) -> Result<VortexConfig> {
    let mut seeded = v.clone();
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
    use crate::lagrangian::vorticity::{relative_l2, vorticity_at};

    /// The particles' own vorticity ω̂ of one vortex seeded exactly ([`Core::Exact`]) against
    /// `exact`, on a polar grid off the lattice out to `r_max`: (max |ω̂ − ω| over the
    /// peak, relative L2).
    fn exact_core_error(v: &VortexConfig, h: f64, sigma: f64, r_max: f64, exact: impl Fn(f64) -> f64) -> (f64, f64) {
        let p = seed_vortices(std::slice::from_ref(v), h, sigma, 0.0, Core::Exact).unwrap().particles;
        let (mut tx, mut ty, mut want) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..=120 {
            let r = r_max * i as f64 / 120.0;
            for j in 0..13 {
                let a = 0.37 + j as f64 * 2.0 * PI / 13.0;
                tx.push(v.x + r * a.cos());
                ty.push(v.y + r * a.sin());
                want.push(exact(r * r));
            }
        }
        let got = vorticity_at(&p, &tx, &ty, 1e-12).unwrap();
        let peak = want.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        let worst = got.iter().zip(&want).fold(0.0f64, |m, (g, w)| m.max((g - w).abs())) / peak;
        (worst, relative_l2(&got, &want).unwrap())
    }

    fn vortex(kind: VortexKind, gamma: f64, rc: Option<f64>, profile: Option<Profile>) -> VortexConfig {
        VortexConfig { kind, x: 0.3, y: -0.2, gamma, core_radius: rc, radius: None, profile }
    }

    /// A table of `u(r)` on n + 1 radii from 0 to r_end, as `[vortex.profile]` in a file.
    fn tabulated(u: impl Fn(f64) -> f64, r_end: f64, n: usize) -> Profile {
        let r: Vec<f64> = (0..=n).map(|k| r_end * k as f64 / n as f64).collect();
        let u: Vec<String> = r.iter().map(|&r| format!("{:e}", u(r))).collect();
        let r: Vec<String> = r.iter().map(|r| format!("{r:e}")).collect();
        let text = format!("r = [{}]\nu_theta = [{}]\n", r.join(", "), u.join(", "));
        toml::from_str(&text).unwrap()
    }

    #[test]
    fn exact_cores_give_their_own_vorticity_to_a_percent_of_the_peak() {
        // The convected vortex's lattice (h = σ = 0.3 r_c, r_c = 0.1) and the BVI's
        // (h = 0.24 r_c, σ = h/1.5); the bound: within 1% of the peak, L2 ≤ 0.01
        let (g, rc) = (0.5, 0.1);
        let mut rows = Vec::new();
        let lo = vortex(VortexKind::LambOseen, g, Some(rc), None);
        let lo_w = |r2: f64| lamb_oseen_vorticity(g, rc * rc, r2);
        rows.push(("lamb-oseen", exact_core_error(&lo, 0.03, 0.03, 3.0 * rc, lo_w)));
        let sc = vortex(VortexKind::Scully, g, Some(rc), None);
        let sc_w = |r2: f64| scully_vorticity(g, rc * rc, r2);
        rows.push(("scully", exact_core_error(&sc, 0.03, 0.03, 6.0 * rc, sc_w)));
        rows.push(("scully, the BVI's lattice", exact_core_error(&sc, 0.024, 0.016, 6.0 * rc, sc_w)));
        // Lamb–Oseen tabulated at 41 radii to 4 r_c
        let lo_u = |r: f64| if r == 0.0 { 0.0 } else { g / (2.0 * PI * r) * -(-(r * r) / (rc * rc)).exp_m1() };
        let t = vortex(VortexKind::Table, f64::NAN, None, Some(tabulated(lo_u, 4.0 * rc, 40)));
        rows.push(("table of lamb-oseen", exact_core_error(&t, 0.03, 0.03, 3.0 * rc, lo_w)));
        // Vatistas n = 2, u_θ = Γr/(2π√(r_c⁴ + r⁴)), ω = Γr_c⁴/(π(r_c⁴ + r⁴)^(3/2)), tabulated
        // at 61 radii to 6 r_c (where its circulation is within 4e-4 of Γ)
        let rc4 = rc.powi(4);
        let va_u = |r: f64| g * r / (2.0 * PI * (rc4 + r.powi(4)).sqrt());
        let va_w = |r2: f64| g * rc4 / (PI * (rc4 + r2 * r2).powf(1.5));
        let t = vortex(VortexKind::Table, f64::NAN, None, Some(tabulated(va_u, 6.0 * rc, 60)));
        assert!((t.circulation() / g - 1.0).abs() < 4e-4);
        rows.push(("table of vatistas n = 2", exact_core_error(&t, 0.03, 0.03, 4.0 * rc, va_w)));
        for (name, (worst, l2)) in &rows {
            println!("{name}: max |ω̂ − ω| {worst:.2e} of the peak, L2 {l2:.2e}");
        }
        for (name, (worst, l2)) in rows {
            assert!(worst <= 0.01 && l2 <= 0.01, "{name}: {worst:.3e} of the peak, L2 {l2:.3e}");
        }
    }

    #[test]
    fn table_vortices_are_checked_naming_the_key() {
        let file = |body: &str| format!("[[vortex]]\nkind = \"table\"\nx = 0.0\ny = 0.0\n{body}");
        let table = "[vortex.profile]\nr = [0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 1.0]\nu_theta = [0.0, 0.5, 0.4, 0.27, 0.2, 0.134, 0.08]\n";
        let check = |text: &str| -> std::result::Result<(), String> {
            #[derive(Deserialize)]
            struct F {
                vortex: Vec<VortexConfig>,
            }
            let f: F = toml::from_str(text).map_err(|e| e.to_string())?;
            check_vortices(&f.vortex).map_err(|bad| bad.message)
        };
        assert_eq!(check(&file(table)), Ok(()));
        assert!(check(&file("")).unwrap_err().contains("needs a [vortex.profile]"));
        assert!(check(&file(&format!("gamma = 1.0\n{table}"))).unwrap_err().contains("leave out `gamma`"));
        assert!(check(&file(&format!("core_radius = 0.1\n{table}"))).unwrap_err().contains("leave out `core_radius`"));
        let bad = "[vortex.profile]\nr = [0.0, 0.1, 0.1, 0.3]\nu_theta = [0.0, 0.5, 0.4, 0.27]\n";
        assert!(check(&file(bad)).unwrap_err().contains("r[2] = 0.1 after r[1] = 0.1"));
        let lo = "[[vortex]]\nkind = \"lamb-oseen\"\nx = 0.0\ny = 0.0\ncore_radius = 0.1\n";
        assert!(check(lo).unwrap_err().contains("missing `gamma`"));
        assert!(check(&format!("{lo}gamma = 1.0\n{table}")).unwrap_err().contains("needs kind = \"table\""));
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
