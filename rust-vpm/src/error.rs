//! Typed errors of the library. Every variant names *what* went wrong and *where*
//! (file, line, column, particle index), because users feed this library files written
//! by other tools and must be able to find the bad entry.

use std::path::PathBuf;

/// Errors raised by the vortex particle library.
#[derive(Debug, thiserror::Error)]
pub enum VpmError {
    /// A particle has a non-finite field or a non-positive core.
    #[error("particle {index}: {field} = {value} is invalid ({reason})")]
    InvalidParticle { index: usize, field: &'static str, value: f64, reason: &'static str },

    /// A target point has a non-finite coordinate.
    #[error("target {index}: {field} = {value} is not finite")]
    InvalidTarget { index: usize, field: &'static str, value: f64 },

    /// Arrays that must have equal length do not.
    #[error("length mismatch: {what} has {got} entries, expected {expected}")]
    LengthMismatch { what: &'static str, got: usize, expected: usize },

    /// A numerical option is out of its valid range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption { name: &'static str, value: String, reason: String },

    /// A data file could not be parsed; line and column are 1-based.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Parse { path: PathBuf, line: usize, column: usize, message: String },

    /// A data file has the wrong shape or dtype (NumPy files).
    #[error("{}: {message}", path.display())]
    Format { path: PathBuf, message: String },

    /// A configuration file is malformed; line and column are 1-based.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Config { path: PathBuf, line: usize, column: usize, message: String },

    /// The simulation produced a non-finite value.
    #[error("step {step} (t = {time}): {what}")]
    Diverged { step: usize, time: f64, what: String },

    /// An I/O operation on a named file failed.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl VpmError {
    /// Wrap an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        VpmError::Io { path: path.into(), source }
    }
}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, VpmError>;
