//! The columns of the files and the checks of their values.

use crate::error::{Result, VpmError};
use crate::particles::Particles;

/// The four columns x, y, gamma, sigma of `p`, named as in the files.
pub(super) fn particle_columns(p: &Particles) -> [(&'static str, &[f64]); 4] {
    [("x", &p.x), ("y", &p.y), ("gamma", &p.gamma), ("sigma", &p.sigma)]
}

/// Why `value` cannot stand in column `name`, if it cannot: the solver needs finite
/// values everywhere and a positive core radius, and rejecting them here lets the error
/// point at the file position instead of at a particle index.
pub(super) fn value_problem(name: &str, value: f64) -> Option<&'static str> {
    if !value.is_finite() {
        Some("is not finite")
    } else if name == "sigma" && value <= 0.0 {
        Some("must be positive")
    } else {
        None
    }
}

pub(super) fn check_lengths(cols: &[(&'static str, &[f64])]) -> Result<()> {
    let expected = cols.first().map_or(0, |c| c.1.len());
    match cols.iter().find(|c| c.1.len() != expected) {
        Some(&(what, c)) => Err(VpmError::LengthMismatch { what, got: c.len(), expected }),
        None => Ok(()),
    }
}
