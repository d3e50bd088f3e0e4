//! The particles of a coupled split-velocity solver: the schema of an OpenFOAM case's
//! `constant/vpmProperties.toml`, assembled from the tables of the code they configure
//! (see [`crate::config`]), and the tables only a coupled solver has.

use crate::config::{parse_checked, Check};
use crate::coupling::seeding::SeedingConfig;
use crate::coupling::sources::{SourcesConfig, Switch};
use crate::coupling::parallel::ParallelConfig;
use crate::coupling::substeps::SubstepsConfig;
use crate::error::{Result, VpmError};
use crate::lagrangian::integrate::FreeStreamConfig;
use crate::lagrangian::remesh::RemeshConfig;
use crate::lagrangian::vortices::{check_vortices, ParticlesConfig, VortexConfig};
use crate::velocity::options::FmmConfig;
use serde::Deserialize;
use std::path::Path;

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
    /// `[initial]`: how the `[[vortex]]` particles relate to the case's initial U.
    #[serde(default)]
    pub initial: InitialConfig,
    /// `[substeps]`: particle steps within one CFD step (the core's rotation per step).
    #[serde(default)]
    pub substeps: SubstepsConfig,
    /// `[parallel]`: the library's worker threads on each MPI rank.
    #[serde(default)]
    pub parallel: ParallelConfig,
}

/// `[initial]` of a coupled solver.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConfig {
    /// `vortex`: whether the case's initial U already holds the `[[vortex]]` vortices.
    #[serde(default)]
    pub vortex: InitialVortex,
}

/// How the `[[vortex]]` particles meet the case's initial U (a start without particle
/// files; a restart's U always holds them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialVortex {
    /// Decided from the mesh: the circulation of U where the particles' vorticity lies,
    /// against theirs (the solver's log says which it found, and stops if neither).
    #[default]
    Auto,
    /// The vortices are added to the flow: u = U + û (the case's U has no vortex).
    Superposed,
    /// U already holds the vortices (as a stock run of the same case needs): ũ = U − û.
    InU,
}

impl InitialVortex {
    /// The key's value as written in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            InitialVortex::Auto => "auto",
            InitialVortex::Superposed => "superposed",
            InitialVortex::InU => "in-u",
        }
    }
}

/// `[output]` of a coupled solver.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingOutputConfig {
    /// Write `<time>/uniform/vpmParticles.csv` at every write time (needed to restart).
    #[serde(default = "crate::config::yes")]
    pub particles: bool,
}

impl Default for CouplingOutputConfig {
    fn default() -> Self {
        CouplingOutputConfig { particles: true }
    }
}

/// `[diffusion]` of a coupled solver: only the switch; ν is the CFD's.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledDiffusionConfig {
    /// Diffuse particle strengths by PSE. Default true.
    #[serde(default = "crate::config::yes")]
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

    /// The checks of every table, in file order, then of the vortices.
    fn check(&self) -> Check {
        self.particles.check(false)?;
        self.fmm.check()?;
        if let Some(fs) = &self.free_stream {
            fs.check()?;
        }
        self.remesh.check()?;
        self.substeps.check()?;
        self.parallel.check()?;
        if let Some(sd) = &self.seeding {
            sd.check()?;
        }
        check_vortices(&self.vortices)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `second_line` that is not two distinct finite points is a config error naming the
    /// key and its line in the file.
    #[test]
    fn a_degenerate_second_line_is_a_config_error_naming_it() {
        for l2 in ["[[0.1, 0.5], [0.1, 0.5]]", "[[0.1, nan], [0.1, 0.5]]"] {
            let text = format!(
                "[particles]\nspacing = 0.02\noverlap = 0.5\n[seeding]\nline = [[0.0, -0.5], [0.0, 0.5]]\n\
                 second_line = {l2}\n"
            );
            match CouplingConfig::from_toml_str(&text, Path::new("t.toml")) {
                Err(VpmError::Config { line, message, .. }) => {
                    assert!(message.contains("second_line"), "{message}");
                    assert!(line >= 4, "line {line}: {message}");
                }
                other => panic!("{l2}: expected a Config error, got {other:?}"),
            }
        }
    }

    /// `[initial] vortex` takes auto (the default), superposed and in-u; anything else is
    /// a config error at the key's line that lists the valid values.
    #[test]
    fn initial_vortex_values_and_a_wrong_one() {
        let base = "[particles]\nspacing = 0.02\n";
        let c = CouplingConfig::from_toml_str(base, Path::new("t.toml")).unwrap();
        assert_eq!(c.initial.vortex, InitialVortex::Auto);
        for (v, want) in [("auto", InitialVortex::Auto), ("superposed", InitialVortex::Superposed), ("in-u", InitialVortex::InU)] {
            let c = CouplingConfig::from_toml_str(&format!("{base}[initial]\nvortex = \"{v}\"\n"), Path::new("t.toml")).unwrap();
            assert_eq!(c.initial.vortex, want);
            assert_eq!(want.as_str(), v);
        }
        match CouplingConfig::from_toml_str(&format!("{base}[initial]\nvortex = \"added\"\n"), Path::new("t.toml")) {
            Err(VpmError::Config { line, message, .. }) => {
                assert_eq!(line, 4, "{message}");
                assert!(message.contains("superposed") && message.contains("in-u"), "{message}");
            }
            other => panic!("expected a Config error, got {other:?}"),
        }
    }
}
