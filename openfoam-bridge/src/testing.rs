//! What the unit tests share: solvers made from TOML text.

use crate::error::{guard, Error};
use crate::solver::Solver;
use std::path::Path;

/// A Lamb–Oseen vortex (Γ = 0.5, r_c = 0.1) in a free stream (1, 0).
pub const VORTEX: &str = "[particles]\nspacing = 0.02\n[free_stream]\nu = 1.0\n[[vortex]]\nkind = \"lamb-oseen\"\n\
                          x = 0.0\ny = 0.0\ngamma = 0.5\ncore_radius = 0.1\n";

/// `bridge::create` on a file, ν = 1e-4, a run of 1 s.
pub fn create_at(path: &Path) -> Result<Solver, Error> {
    guard("create", || Solver::new(path, 1e-4, 1.0, true))
}

/// A solver from coupling-file text (the folder holding the file lives as long as it).
pub fn solver_from(text: &str) -> (Solver, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vpmProperties.toml");
    std::fs::write(&path, text).unwrap();
    (create_at(&path).unwrap_or_else(|e| panic!("{e}")), dir)
}
