//! What a coupled solver's restart needs besides the particles and the CFD fields.

use crate::error::{Result, VpmError};
use std::path::Path;

/// What a restart needs besides the particles and the CFD fields, so that it reproduces the
/// uninterrupted run: the remeshing clock, the counters and the seeder's running peak.
/// Written as `<time>/uniform/vpmState.toml` beside `vpmParticles.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplerState {
    /// Rotation (rad) accumulated since the last remesh.
    pub turned: f64,
    pub remeshes: usize,
    pub removed: usize,
    /// The seeder's running peak |ω̃| (1/s) and counters (zero without seeding).
    #[serde(default)]
    pub seeding_peak: f64,
    #[serde(default)]
    pub seeding_attempts: usize,
    #[serde(default)]
    pub seeded_total: usize,
    #[serde(default)]
    pub seeded_gamma: f64,
    /// The seeding attempt (1, 2, …) at which the first line last seeded, 0 if never: the
    /// second line's window ([`crate::coupling::seeding::SeedingConfig::second_line`]).
    #[serde(default)]
    pub seeding_first_last: usize,
}

impl CouplerState {
    /// Write as TOML, atomically (a temporary file renamed).
    pub fn write(&self, path: &Path) -> Result<()> {
        let text =
            toml::to_string(self).map_err(|e| VpmError::Format { path: path.to_path_buf(), message: e.to_string() })?;
        let tmp = path.with_extension("toml.tmp");
        std::fs::write(&tmp, text).map_err(|e| VpmError::io(&tmp, e))?;
        std::fs::rename(&tmp, path).map_err(|e| VpmError::io(path, e))
    }

    /// Read a file written by [`CouplerState::write`].
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| VpmError::io(path, e))?;
        let state: Self = toml::from_str(&text).map_err(|e| {
            let (line, column) = e.span().map_or((1, 1), |s| crate::config::line_column(&text, s.start));
            VpmError::Parse { path: path.to_path_buf(), line, column, message: crate::config::syntax_message(&e) }
        })?;
        // The last first-line seeding is one of the attempts made
        if state.seeding_first_last > state.seeding_attempts {
            let line = text.lines().position(|l| l.trim_start().starts_with("seeding_first_last")).map_or(1, |i| i + 1);
            return Err(VpmError::Parse {
                path: path.to_path_buf(),
                line,
                column: 1,
                message: format!(
                    "seeding_first_last = {} is after seeding_attempts = {}: a state of another run?",
                    state.seeding_first_last, state.seeding_attempts
                ),
            });
        }
        Ok(state)
    }
}
