//! Scene configuration: a TOML file describing the initial vortices, the particle lattice,
//! time stepping, viscosity, the velocity evaluation and output. The key-by-key reference
//! is in `docs/vpm-physics.md`; `scenes/*.toml` are commented examples.
//!
//! Every table rejects unknown keys, so a misspelt key is an error naming the nearest valid
//! one rather than a silently ignored setting. Every error, from TOML syntax to an
//! out-of-range value, is a [`VpmError::Config`] with the file and the 1-based line and
//! column (in characters) of the offending key or value.

use crate::error::{Result, VpmError};
use crate::lagrangian::diffusion::Diffusion;
use crate::lagrangian::vortices::{ParticlesConfig, VortexConfig, VortexKind};
use crate::velocity::options::{EvalOptions, Method};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A complete scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// `[time]`: step size and duration.
    pub time: TimeConfig,
    /// `[fmm]`: velocity evaluation (Eq. 9) options.
    #[serde(default)]
    pub fmm: FmmConfig,
    /// `[diffusion]`: viscous diffusion by PSE (Eq. 8); absent = inviscid.
    #[serde(default)]
    pub diffusion: Option<DiffusionConfig>,
    /// `[particles]`: lattice spacing and core radius.
    pub particles: ParticlesConfig,
    /// `[free_stream]`: uniform external velocity; absent = none.
    #[serde(default)]
    pub free_stream: Option<FreeStreamConfig>,
    /// `[[vortex]]`: the initial vortices, one table each.
    #[serde(rename = "vortex")]
    pub vortices: Vec<VortexConfig>,
    /// `[remesh]`: M4′ remeshing onto the lattice of the first vortex, as the coupled
    /// solvers do; absent = never (the lattice then distorts after a few core turns).
    #[serde(default)]
    pub remesh: Option<RemeshConfig>,
    /// `[output]`: particle files; absent = write nothing.
    #[serde(default)]
    pub output: Option<OutputConfig>,
    /// The file this scene was read from; relative output paths are resolved against its
    /// directory. `None` for scenes built in code (then: the current directory).
    #[serde(skip)]
    pub source: Option<PathBuf>,
}

/// `[time]`: Δt and either a step count or an end time.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeConfig {
    /// Time step Δt (s), > 0.
    pub dt: f64,
    /// Number of steps, ≥ 1 (exclusive with `t_end`).
    #[serde(default)]
    pub steps: Option<usize>,
    /// End time (s), > 0 (exclusive with `steps`): the run takes ⌈t_end/dt⌉ steps with Δt
    /// shrunk to t_end/steps so it ends exactly at t_end.
    #[serde(default)]
    pub t_end: Option<f64>,
}

impl TimeConfig {
    /// The (Δt, steps) actually used. Call after [`SceneConfig::validate`].
    pub fn schedule(&self) -> (f64, usize) {
        match (self.steps, self.t_end) {
            (Some(n), _) => (self.dt, n),
            (None, Some(t)) => {
                // The 1e-9 slack keeps t_end = k·dt from rounding up to k + 1 steps.
                let n = ((t / self.dt) - 1e-9).ceil().max(1.0) as usize;
                (t / n as f64, n)
            }
            (None, None) => (self.dt, 1),
        }
    }
}

fn default_tol() -> f64 {
    1e-6
}

/// `[fmm]`: how the particle velocity (Eq. 9) is summed.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmmConfig {
    /// Requested relative accuracy, in [1e-15, 1). Also the cutoff of the short-range
    /// vorticity sums used for the report.
    #[serde(default = "default_tol")]
    pub tol: f64,
    /// "auto" (cost model), "direct" or "fmm".
    #[serde(default)]
    pub method: Method,
}

impl Default for FmmConfig {
    fn default() -> Self {
        FmmConfig { tol: default_tol(), method: Method::Auto }
    }
}

impl FmmConfig {
    /// Evaluation options for velocities (no gradient).
    pub fn eval_options(&self) -> EvalOptions {
        EvalOptions { tol: self.tol, gradient: false, method: self.method }
    }
}

fn yes() -> bool {
    true
}

/// `[diffusion]`: particle strength exchange.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiffusionConfig {
    /// Switch; defaults to true when the table is present. false costs nothing.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Kinematic viscosity ν (m²/s), ≥ 0.
    pub nu: f64,
}

/// `[free_stream]`: a uniform velocity added in Eq. 7.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeStreamConfig {
    /// x velocity (m/s).
    #[serde(default)]
    pub u: f64,
    /// y velocity (m/s).
    #[serde(default)]
    pub v: f64,
}

/// `[output]`: particle files.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Directory (created if missing); a relative path is relative to the scene file's
    /// directory. Default "output".
    #[serde(default = "default_dir")]
    pub dir: PathBuf,
    /// Write every `every` steps (and always the initial and final state); 0 = only those.
    #[serde(default)]
    pub every: usize,
    /// Write `particles_NNNNNN.csv` (x,y,gamma,sigma).
    #[serde(default = "yes")]
    pub csv: bool,
    /// Write `particles_NNNNNN.vtk` (legacy VTK polydata with TIME).
    #[serde(default = "yes")]
    pub vtk: bool,
}

fn default_dir() -> PathBuf {
    PathBuf::from("output")
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig { dir: default_dir(), every: 0, csv: true, vtk: true }
    }
}

/// The particle configuration of a coupled split-velocity solver (vpmPisoFoam,
/// vpmRhoPimpleFoam): `constant/vpmProperties.toml` of an OpenFOAM case. Time stepping and
/// viscosity come from the CFD case, so they are not repeated here. Key-by-key reference:
/// `docs/coupling.md`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingConfig {
    /// `[particles]`: lattice spacing and core radius (σ = spacing when neither `sigma`
    /// nor `overlap` is given).
    pub particles: ParticlesConfig,
    /// `[fmm]`: tolerance and method of every particle-velocity evaluation.
    #[serde(default)]
    pub fmm: FmmConfig,
    /// `[diffusion]`: PSE (Eq. 8) with the CFD's laminar viscosity; absent = on.
    #[serde(default)]
    pub diffusion: CoupledDiffusionConfig,
    /// `[free_stream]`: velocity given to particles outside the mesh during an RK4 stage.
    #[serde(default)]
    pub free_stream: Option<FreeStreamConfig>,
    /// `[[vortex]]`: analytic vortices turned into particles at the start; none = no particles.
    #[serde(default, rename = "vortex")]
    pub vortices: Vec<VortexConfig>,
    /// `[remesh]`: putting the particles back on their lattice.
    #[serde(default)]
    pub remesh: RemeshConfig,
    /// `[seeding]`: particles made from the CFD's vorticity on a line (§II.C.4,
    /// Eqs. 26–33); absent = no seeding, at no cost.
    #[serde(default)]
    pub seeding: Option<SeedingConfig>,
    /// `[sources]`: which terms of the split-velocity sources are evaluated.
    #[serde(default)]
    pub sources: SourcesConfig,
    /// `[output]`: what the solver writes besides the fields.
    #[serde(default)]
    pub output: CouplingOutputConfig,
}

/// On, off, or decided by the case (`"auto"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Switch {
    #[default]
    Auto,
    On,
    Off,
}

/// `[sources]`: the terms of s_m and s_e (Eqs. 14–15). A term that is off is not
/// evaluated and its storage is not allocated.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourcesConfig {
    /// ν∇²û, the viscous stress on û: "auto" = on iff the case's laminar viscosity is > 0.
    #[serde(default)]
    pub laplacian: Switch,
    /// The energy source of the compressible split form (and the ∇û at cell centres it
    /// needs): "auto" = on in compressible solvers. Off is for experiments only: the
    /// energy equation is then not the split form.
    #[serde(default)]
    pub energy: Switch,
}

/// `[output]` of a coupled solver.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingOutputConfig {
    /// Write `<time>/uniform/vpmParticles.csv` at every write time (needed to restart).
    #[serde(default = "yes")]
    pub particles: bool,
}

impl Default for CouplingOutputConfig {
    fn default() -> Self {
        CouplingOutputConfig { particles: true }
    }
}

/// `[seeding]`: a seeding line and when to seed on it ([`crate::coupling::seeding::seeder::Seeder`]). The
/// particles take the spacing h and core σ = h/β of `[particles]`; h should be u_ref Δt
/// (Eq. 26) so that no vorticity slips past between two seedings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedingConfig {
    /// The line's end points `[[x0, y0], [x1, y1]]` (m); N = L/h particles (Eq. 27).
    pub line: [[f64; 2]; 2],
    /// Attempt a seeding every this many time steps (≥ 1).
    #[serde(default = "one_step")]
    pub every: usize,
    /// Seed only where |ω| ≥ this fraction of the largest |ω| seen on the line so far
    /// (conditional seeding), in [0, 1).
    #[serde(default)]
    pub relative_threshold: f64,
    /// ... and where |ω| ≥ this (1/s), ≥ 0. Both 0: wherever ω ≠ 0.
    #[serde(default)]
    pub absolute_threshold: f64,
    /// Particles seeded beside each one above the thresholds, on both sides, so that the
    /// edge of a vortex is not cut off.
    #[serde(default = "two")]
    pub margin: usize,
    /// Weight μ of the fourth-order dissipation in A Γ = ω (Eqs. 32–33), ≥ 0.
    #[serde(default = "default_dissipation")]
    pub dissipation: f64,
    /// Power p of the inverse distance weighting (Eqs. 29–30), > 0; the paper's 7.
    #[serde(default = "seven")]
    pub idw_power: f64,
    /// CFD cell centres weighted for each particle, ≥ 1.
    #[serde(default = "eight")]
    pub neighbours: usize,
    /// u_ref (m/s) of Eq. 26, if given: the run stops unless h = u_ref·every·Δt within 1%.
    #[serde(default)]
    pub u_ref: Option<f64>,
    /// Divide the vorticity each new line solves for by Σ_{k≥0} exp(−k²h²/(2σ²)), the
    /// overlap of the lines already seeded downstream (`crate::coupling::seeding::strengths::row_overlap`):
    /// without it, in a steady stream at u_ref whose lines the mesh resolves, the particles
    /// settle at Σ_all/Σ_{k≥0} times the vorticity (1.67 at β = 0.5) and the mesh keeps the
    /// negative rest. Off by default.
    #[serde(default)]
    pub overlap_correction: bool,
    /// A second seeding line `[[x0, y0], [x1, y1]]` (m), a few cells downstream of `line`
    /// and parallel to it, seeded at the same steps and with the same thresholds from the
    /// mesh vorticity the first line has left (the same h, σ, overlap correction and
    /// transfer), for (d + 4σ)/h seedings after the first line last seeded, d the distance
    /// between the lines: what the first line under-seeds is taken up there
    /// (`crate::coupling::seeding::seeder::Seeder`). None: one line.
    #[serde(default)]
    pub second_line: Option<[[f64; 2]; 2]>,
}

fn one_step() -> usize {
    1
}

fn two() -> usize {
    2
}

fn seven() -> f64 {
    7.0
}

fn eight() -> usize {
    8
}

fn default_dissipation() -> f64 {
    crate::coupling::seeding::strengths::DEFAULT_DISSIPATION
}

fn one_radian() -> f64 {
    1.0
}

/// `[remesh]`: M4′ remeshing onto the seeding lattice ([`crate::lagrangian::remesh`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemeshConfig {
    /// Remesh once the fastest-spinning particle has turned this many radians; 0 = never.
    #[serde(default = "one_radian")]
    pub rotation: f64,
    /// Drop lattice nodes whose |Γ| is below this fraction of the largest.
    #[serde(default = "default_drop_below")]
    pub drop_below: f64,
}

fn default_drop_below() -> f64 {
    1e-6
}

impl RemeshConfig {
    fn check(&self) -> std::result::Result<(), Invalid> {
        use Seg::Key;
        if !(self.rotation.is_finite() && self.rotation >= 0.0) {
            return Err(Invalid {
                path: vec![Key("remesh"), Key("rotation")],
                message: format!("must be finite and >= 0 (0 = never remesh), got {}", self.rotation),
            });
        }
        if !(0.0..1.0).contains(&self.drop_below) {
            return Err(Invalid {
                path: vec![Key("remesh"), Key("drop_below")],
                message: format!("must lie in [0, 1), got {}", self.drop_below),
            });
        }
        Ok(())
    }
}

impl Default for RemeshConfig {
    fn default() -> Self {
        RemeshConfig { rotation: one_radian(), drop_below: default_drop_below() }
    }
}

/// `[diffusion]` of a coupled solver: only the switch; ν is the CFD's.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledDiffusionConfig {
    /// Diffuse particle strengths by PSE. Default true.
    #[serde(default = "yes")]
    pub enabled: bool,
}

impl Default for CoupledDiffusionConfig {
    fn default() -> Self {
        CoupledDiffusionConfig { enabled: true }
    }
}

impl CouplingConfig {
    /// Whether ν∇²û is evaluated, for a case of laminar viscosity `nu` (m²/s).
    pub fn wants_laplacian(&self, nu: f64) -> bool {
        match self.sources.laplacian {
            Switch::Auto => nu > 0.0,
            Switch::On => true,
            Switch::Off => false,
        }
    }

    /// Whether a compressible solver adds the energy source.
    pub fn wants_energy_source(&self) -> bool {
        self.sources.energy != Switch::Off
    }

    /// Read, parse and validate a coupling file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| VpmError::io(path, e))?;
        Self::from_toml_str(&text, path)
    }

    /// Parse and validate coupling text; `path` is only used in error messages.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self> {
        parse_checked(text, path, Self::check)
    }

    fn check(&self) -> std::result::Result<(), Invalid> {
        use Seg::Key;
        let p = &self.particles;
        let bad = |path: Vec<Seg>, what: &str, v: f64| {
            Err(Invalid { path, message: format!("{what} must be finite and > 0, got {v}") })
        };
        if !(p.spacing.is_finite() && p.spacing > 0.0) {
            return bad(vec![Key("particles"), Key("spacing")], "the particle spacing", p.spacing);
        }
        match (p.sigma, p.overlap) {
            (Some(_), Some(_)) => {
                return Err(Invalid {
                    path: vec![Key("particles"), Key("overlap")],
                    message: "give either `sigma` or `overlap`, not both".into(),
                })
            }
            (Some(s), None) if !(s.is_finite() && s > 0.0) => {
                return bad(vec![Key("particles"), Key("sigma")], "the core radius", s)
            }
            (None, Some(b)) if !(b.is_finite() && b > 0.0) => {
                return bad(vec![Key("particles"), Key("overlap")], "the overlap ratio", b)
            }
            _ => {}
        }
        let tol = self.fmm.tol;
        if !(1e-15..1.0).contains(&tol) {
            return Err(Invalid {
                path: vec![Key("fmm"), Key("tol")],
                message: format!("must lie in [1e-15, 1), got {tol}"),
            });
        }
        if let Some(fs) = &self.free_stream {
            for (k, v) in [("u", fs.u), ("v", fs.v)] {
                if !v.is_finite() {
                    return Err(Invalid {
                        path: vec![Key("free_stream"), Key(k)],
                        message: format!("must be finite, got {v}"),
                    });
                }
            }
        }
        self.remesh.check()?;
        if let Some(sd) = &self.seeding {
            check_seeding(sd)?;
        }
        check_vortices(&self.vortices)
    }
}

fn check_seeding(sd: &SeedingConfig) -> std::result::Result<(), Invalid> {
    use Seg::Key;
    let fail = |k: &'static str, message: String| Err(Invalid { path: vec![Key("seeding"), Key(k)], message });
    let [[x0, y0], [x1, y1]] = sd.line;
    if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) || (x1 - x0).hypot(y1 - y0) == 0.0 {
        return fail("line", format!("needs two distinct finite end points, got {:?}", sd.line));
    }
    if let Some(l2 @ [[x0, y0], [x1, y1]]) = sd.second_line {
        if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) || (x1 - x0).hypot(y1 - y0) == 0.0 {
            return fail("second_line", format!("needs two distinct finite end points, got {l2:?}"));
        }
    }
    if sd.every == 0 {
        return fail("every", "must be >= 1 (steps between seedings)".into());
    }
    if !(0.0..1.0).contains(&sd.relative_threshold) {
        return fail("relative_threshold", format!("must lie in [0, 1), got {}", sd.relative_threshold));
    }
    if !(sd.absolute_threshold.is_finite() && sd.absolute_threshold >= 0.0) {
        return fail("absolute_threshold", format!("must be finite and >= 0, got {}", sd.absolute_threshold));
    }
    if !(sd.dissipation.is_finite() && sd.dissipation >= 0.0) {
        return fail("dissipation", format!("must be finite and >= 0, got {}", sd.dissipation));
    }
    if !(sd.idw_power.is_finite() && sd.idw_power > 0.0) {
        return fail("idw_power", format!("must be finite and > 0, got {}", sd.idw_power));
    }
    if sd.neighbours == 0 {
        return fail("neighbours", "must be >= 1".into());
    }
    if let Some(u) = sd.u_ref {
        if !(u.is_finite() && u > 0.0) {
            return fail("u_ref", format!("must be finite and > 0, got {u}"));
        }
    }
    Ok(())
}

/// One step of a key path such as `vortex[1].core_radius`.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(&'static str),
    Index(usize),
}

/// A validation failure: where (key path) and why.
struct Invalid {
    path: Vec<Seg>,
    message: String,
}

fn key_path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

impl SceneConfig {
    /// Read, parse and validate a scene file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| VpmError::io(path, e))?;
        let mut cfg = Self::from_toml_str(&text, path)?;
        cfg.source = Some(path.to_path_buf());
        Ok(cfg)
    }

    /// Parse and validate scene text; `path` is only used in error messages.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self> {
        parse_checked(text, path, Self::check)
    }

    /// Check value ranges and combinations (the parse only checks types). Scenes built in
    /// code should call this; errors name the key (line/column 1:1, there is no file).
    pub fn validate(&self) -> Result<()> {
        self.check().map_err(|bad| VpmError::Config {
            path: self.source.clone().unwrap_or_default(),
            line: 1,
            column: 1,
            message: format!("{}: {}", key_path_string(&bad.path), bad.message),
        })
    }

    fn check(&self) -> std::result::Result<(), Invalid> {
        use Seg::Key;
        let fail = |path: Vec<Seg>, message: String| Err(Invalid { path, message });
        let positive = |path: Vec<Seg>, v: f64, what: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                fail(path, format!("{what} must be finite and > 0, got {v}"))
            }
        };
        let finite = |path: Vec<Seg>, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                fail(path, format!("must be finite, got {v}"))
            }
        };

        let t = &self.time;
        positive(vec![Key("time"), Key("dt")], t.dt, "the time step")?;
        match (t.steps, t.t_end) {
            (Some(_), Some(_)) => {
                return fail(vec![Key("time"), Key("t_end")], "give either `steps` or `t_end`, not both".into())
            }
            (None, None) => return fail(vec![Key("time")], "missing `steps` or `t_end`".into()),
            (Some(0), None) => return fail(vec![Key("time"), Key("steps")], "must be at least 1".into()),
            (None, Some(te)) => {
                positive(vec![Key("time"), Key("t_end")], te, "the end time")?;
                if te / t.dt > 1e9 {
                    return fail(
                        vec![Key("time"), Key("t_end")],
                        format!("t_end/dt = {:.3e} steps is more than 1e9", te / t.dt),
                    );
                }
            }
            (Some(_), None) => {}
        }

        let tol = self.fmm.tol;
        if !(1e-15..1.0).contains(&tol) {
            return fail(vec![Key("fmm"), Key("tol")], format!("must lie in [1e-15, 1), got {tol}"));
        }

        if let Some(d) = &self.diffusion {
            if !(d.nu.is_finite() && d.nu >= 0.0) {
                return fail(
                    vec![Key("diffusion"), Key("nu")],
                    format!("the viscosity must be finite and >= 0, got {}", d.nu),
                );
            }
        }

        let p = &self.particles;
        positive(vec![Key("particles"), Key("spacing")], p.spacing, "the particle spacing")?;
        match (p.sigma, p.overlap) {
            (Some(_), Some(_)) => {
                return fail(
                    vec![Key("particles"), Key("overlap")],
                    "give either `sigma` or `overlap`, not both".into(),
                )
            }
            (None, None) => return fail(vec![Key("particles")], "missing `sigma` or `overlap`".into()),
            (Some(s), None) => positive(vec![Key("particles"), Key("sigma")], s, "the core radius")?,
            (None, Some(b)) => positive(vec![Key("particles"), Key("overlap")], b, "the overlap ratio")?,
        }

        if let Some(d) = self.diffusion.filter(|d| d.enabled && d.nu > 0.0) {
            // An explicit PSE step beyond its stability limit blows up within a few dozen
            // steps; say so now rather than report a divergence later.
            let pse = Diffusion::for_lattice(d.nu, p.spacing, p.sigma())
                .map_err(|e| Invalid { path: vec![Key("diffusion")], message: e.to_string() })?;
            let (dt, _) = t.schedule();
            if dt > pse.max_stable_dt() {
                return fail(
                    vec![Key("time"), Key("dt")],
                    format!(
                        "RK4 with PSE diffusion (ν = {}, ε = √2σ = {:.4e}) is stable only for dt ≤ 0.696 ε²/ν = {:.4e}, got {dt}",
                        d.nu,
                        pse.epsilon,
                        pse.max_stable_dt()
                    ),
                );
            }
        }

        if let Some(fs) = &self.free_stream {
            finite(vec![Key("free_stream"), Key("u")], fs.u)?;
            finite(vec![Key("free_stream"), Key("v")], fs.v)?;
        }

        if self.vortices.is_empty() {
            return Err(Invalid { path: vec![Key("vortex")], message: "at least one [[vortex]] is needed".into() });
        }
        check_vortices(&self.vortices)?;
        if let Some(r) = &self.remesh {
            r.check()?;
            // Remeshing merges the vortices' particles, so the pair's tracker (which follows
            // each vortex's own particles) would lose them.
            if self.vortices.len() > 1 && r.rotation > 0.0 {
                return fail(
                    vec![Key("remesh")],
                    "is supported only for a single [[vortex]] (remeshing merges the vortices' particles)".into(),
                );
            }
        }

        if let Some(o) = &self.output {
            if o.dir.as_os_str().is_empty() {
                return fail(vec![Key("output"), Key("dir")], "must not be empty".into());
            }
        }
        Ok(())
    }
}

/// Range checks of `[[vortex]]` tables, shared by scenes and coupled solvers.
fn check_vortices(vortices: &[VortexConfig]) -> std::result::Result<(), Invalid> {
    use Seg::{Index, Key};
    let fail = |path: Vec<Seg>, message: String| Err(Invalid { path, message });
    let positive = |path: Vec<Seg>, v: f64, what: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            fail(path, format!("{what} must be finite and > 0, got {v}"))
        }
    };
    let finite = |path: Vec<Seg>, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            fail(path, format!("must be finite, got {v}"))
        }
    };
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

/// Parse TOML `text` into `T` and run `check` on it. Every failure is a
/// [`VpmError::Config`] at the offending key: the value's span if it exists, else the
/// innermost enclosing table (a missing key), else the file start.
fn parse_checked<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
    check: impl Fn(&T) -> std::result::Result<(), Invalid>,
) -> Result<T> {
    let cfg: T = toml::from_str(text).map_err(|e| toml_error(text, path, &e))?;
    if let Err(bad) = check(&cfg) {
        let tree: Option<SpanTree> = toml::from_str(text).ok();
        let span = tree.as_ref().and_then(|t| t.locate(&bad.path));
        let (line, column) = span.map_or((1, 1), |s| line_column(text, s.start));
        return Err(VpmError::Config {
            path: path.to_path_buf(),
            line,
            column,
            message: format!("{}: {}", key_path_string(&bad.path), bad.message),
        });
    }
    Ok(cfg)
}

/// 1-based (line, column) of byte offset `offset` in `text`; the column counts characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    (line, text[line_start..offset].chars().count() + 1)
}

/// Convert a toml error: position from its span, message kept (it lists the expected keys
/// for an unknown one), plus a "did you mean" for the closest expected key or variant.
fn toml_error(text: &str, path: &Path, e: &toml::de::Error) -> VpmError {
    let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
    let mut message = e.message().trim_end().to_string();
    if let Some(hint) = suggestion(&message) {
        message.push_str(&format!("; did you mean `{hint}`?"));
    }
    VpmError::Config { path: path.to_path_buf(), line, column, message }
}

/// For serde's "unknown field `a`, expected one of `b`, `c`" (or "unknown variant …"), the
/// expected name closest to `a` in edit distance, if reasonably close.
fn suggestion(message: &str) -> Option<String> {
    if !(message.starts_with("unknown field") || message.starts_with("unknown variant")) {
        return None;
    }
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    let (given, expected) = quoted.split_first()?;
    let (best, dist) = expected.iter().map(|c| (*c, edit_distance(given, c))).min_by_key(|&(_, d)| d)?;
    // Beyond half the word it is a different word, not a typo.
    (dist <= given.chars().count().max(best.chars().count()).div_ceil(2)).then(|| best.to_string())
}

/// Levenshtein distance (case-insensitive).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The document's structure with the byte span of every value, used to point validation
/// errors at the offending key. Built by a hand-written visitor so that toml hands each
/// nested value over with its [`Spanned`] position.
enum SpanTree {
    Table(Vec<(String, Spanned<SpanTree>)>),
    Array(Vec<Spanned<SpanTree>>),
    Leaf,
}

impl SpanTree {
    /// Span of the value at `path`, or of the deepest existing ancestor.
    fn locate(&self, path: &[Seg]) -> Option<std::ops::Range<usize>> {
        let mut node = self;
        let mut span = None;
        for seg in path {
            let next = match (node, seg) {
                (SpanTree::Table(entries), Seg::Key(k)) => entries.iter().find(|(name, _)| name == k).map(|(_, v)| v),
                (SpanTree::Array(items), Seg::Index(i)) => items.get(*i),
                _ => None,
            };
            match next {
                Some(v) => {
                    span = Some(v.span());
                    node = v.get_ref();
                }
                None => break,
            }
        }
        span
    }
}

impl<'de> Deserialize<'de> for SpanTree {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(SpanTreeVisitor)
    }
}

struct SpanTreeVisitor;

impl<'de> Visitor<'de> for SpanTreeVisitor {
    type Value = SpanTree;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any TOML value")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_str<E: de::Error>(self, _: &str) -> std::result::Result<SpanTree, E> {
        Ok(SpanTree::Leaf)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<SpanTree, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<Spanned<SpanTree>>()? {
            items.push(v);
        }
        Ok(SpanTree::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<SpanTree, A::Error> {
        let mut entries = Vec::new();
        while let Some(k) = map.next_key::<String>()? {
            let v = map.next_value::<Spanned<SpanTree>>()?;
            entries.push((k, v));
        }
        Ok(SpanTree::Table(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[time]
dt = 0.01
t_end = 0.105

[particles]
spacing = 0.02
overlap = 0.5

[[vortex]]
kind = "lamb-oseen"
x = 0
y = 0.5
gamma = 1
core_radius = 0.1

[[vortex]]
kind = "point"
x = 1.0
y = 0.0
gamma = -0.5
"#;

    fn parse(text: &str) -> Result<SceneConfig> {
        SceneConfig::from_toml_str(text, Path::new("scene.toml"))
    }

    fn config_error(text: &str) -> (usize, usize, String) {
        match parse(text) {
            Err(VpmError::Config { line, column, message, .. }) => (line, column, message),
            other => panic!("expected a Config error, got {other:?}"),
        }
    }

    #[test]
    fn parses_defaults_and_derived_values() {
        let c = parse(GOOD).unwrap();
        assert_eq!(c.time.schedule().1, 11);
        assert!((c.time.schedule().0 * 11.0 - 0.105).abs() < 1e-15);
        assert_eq!(c.particles.sigma(), 0.04);
        assert_eq!(c.fmm, FmmConfig { tol: 1e-6, method: Method::Auto });
        assert_eq!(c.diffusion, None);
        assert_eq!(c.output, None);
        assert_eq!(c.vortices[1].kind, VortexKind::Point);
        // t_end an exact multiple of dt does not gain a step from rounding.
        let t = TimeConfig { dt: 0.1, steps: None, t_end: Some(0.3) };
        assert_eq!(t.schedule().1, 3);
    }

    #[test]
    fn unknown_key_points_at_it_and_suggests_the_nearest() {
        let text = GOOD.replace("dt = 0.01", "dt = 0.01\n  stpes = 3");
        let (line, column, message) = config_error(&text);
        assert_eq!((line, column), (4, 3), "{message}");
        assert!(message.contains("unknown field `stpes`"), "{message}");
        assert!(message.contains("did you mean `steps`?"), "{message}");
        let text = GOOD.replace("\"point\"", "\"piont\"");
        let (_, _, message) = config_error(&text);
        assert!(message.contains("did you mean `point`?"), "{message}");
    }

    #[test]
    fn validation_errors_name_the_key_and_its_position() {
        let text = GOOD.replace("core_radius = 0.1", "core_radius = -0.1");
        let (line, column, message) = config_error(&text);
        assert_eq!((line, column), (15, 15), "{message}");
        assert!(message.starts_with("vortex[0].core_radius:"), "{message}");
        let text = GOOD.replace("t_end = 0.105", "t_end = 0.105\nsteps = 4");
        let (line, _, message) = config_error(&text);
        assert_eq!(line, 4, "{message}");
        assert!(message.contains("not both"), "{message}");
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\nσσx", 7), (2, 3));
        assert_eq!(line_column("ab", 0), (1, 1));
        assert_eq!(line_column("ab", 99), (1, 3));
        assert_eq!(edit_distance("core_radus", "core_radius"), 1);
        assert_eq!(suggestion("unknown field `zzzzzz`, expected `dt`"), None);
    }
}
