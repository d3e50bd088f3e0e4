//! The schema of a scene file: a TOML file describing the initial vortices, the particle
//! lattice, time stepping, viscosity, the velocity evaluation and output, assembled from
//! the tables of the code they configure (see [`crate::config`]), and the tables only a
//! scene has (`[time]`, `[output]`). The key-by-key reference is in `docs/vpm-physics.md`;
//! `scenes/*.toml` are commented examples.

use crate::config::{fail, parse_checked, positive, unlocated, Check, Invalid, Seg::Key};
use crate::error::{Result, VpmError};
use crate::lagrangian::diffusion::{Diffusion, DiffusionConfig};
use crate::lagrangian::integrate::FreeStreamConfig;
use crate::lagrangian::remesh::RemeshConfig;
use crate::lagrangian::vortices::{check_vortices, ParticlesConfig, VortexConfig};
use crate::velocity::options::FmmConfig;
use serde::Deserialize;
use std::path::{Path, PathBuf};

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
    #[serde(default = "crate::config::yes")]
    pub csv: bool,
    /// Write `particles_NNNNNN.vtk` (legacy VTK polydata with TIME).
    #[serde(default = "crate::config::yes")]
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
        self.check().map_err(|bad| unlocated(&self.source.clone().unwrap_or_default(), bad))
    }

    /// The checks of every table, in file order, and of their combinations.
    fn check(&self) -> Check {
        self.time.check()?;
        self.fmm.check()?;
        if let Some(d) = &self.diffusion {
            d.check()?;
        }
        self.particles.check(true)?;
        self.check_pse_stability()?;
        if let Some(fs) = &self.free_stream {
            fs.check()?;
        }
        if self.vortices.is_empty() {
            return fail(vec![Key("vortex")], "at least one [[vortex]] is needed".into());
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
            o.check()?;
        }
        Ok(())
    }

    /// An explicit PSE step beyond its stability limit blows up within a few dozen steps:
    /// say so now rather than report a divergence later.
    fn check_pse_stability(&self) -> Check {
        let Some(d) = self.diffusion.filter(|d| d.enabled && d.nu > 0.0) else { return Ok(()) };
        let p = &self.particles;
        let pse = Diffusion::for_lattice(d.nu, p.spacing, p.sigma())
            .map_err(|e| Invalid { path: vec![Key("diffusion")], message: e.to_string() })?;
        let (dt, _) = self.time.schedule();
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
        Ok(())
    }
}

impl TimeConfig {
    /// Range check of `[time]`.
    fn check(&self) -> Check {
        positive(vec![Key("time"), Key("dt")], self.dt, "the time step")?;
        match (self.steps, self.t_end) {
            (Some(_), Some(_)) => {
                fail(vec![Key("time"), Key("t_end")], "give either `steps` or `t_end`, not both".into())
            }
            (None, None) => fail(vec![Key("time")], "missing `steps` or `t_end`".into()),
            (Some(0), None) => fail(vec![Key("time"), Key("steps")], "must be at least 1".into()),
            (None, Some(te)) => {
                positive(vec![Key("time"), Key("t_end")], te, "the end time")?;
                if te / self.dt > 1e9 {
                    return fail(
                        vec![Key("time"), Key("t_end")],
                        format!("t_end/dt = {:.3e} steps is more than 1e9", te / self.dt),
                    );
                }
                Ok(())
            }
            (Some(_), None) => Ok(()),
        }
    }
}

impl OutputConfig {
    /// Range check of `[output]`.
    fn check(&self) -> Check {
        if self.dir.as_os_str().is_empty() {
            return fail(vec![Key("output"), Key("dir")], "must not be empty".into());
        }
        Ok(())
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vortices::VortexKind;
    use crate::velocity::options::Method;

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
}
