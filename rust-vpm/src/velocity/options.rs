//! How the particle velocity û (Eq. 9) is summed: the method and the requested accuracy.

use crate::error::{Result, VpmError};

/// How to sum the Biot–Savart law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Pick direct summation or the FMM from the cost model
    /// ([`crate::velocity::evaluate::prefer_direct`]).
    #[default]
    Auto,
    /// O(N·M) direct summation.
    Direct,
    /// Adaptive fast multipole method.
    Fmm,
}

/// Options of one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct EvalOptions {
    /// Requested relative accuracy of the FMM (1e-15 ≤ tol < 1).
    pub tol: f64,
    /// Also compute the velocity gradient.
    pub gradient: bool,
    /// Summation method.
    pub method: Method,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions { tol: 1e-6, gradient: false, method: Method::Auto }
    }
}

impl EvalOptions {
    /// Check the tolerance range.
    pub fn validate(&self) -> Result<()> {
        if !(self.tol >= 1e-15 && self.tol < 1.0) {
            return Err(VpmError::InvalidOption {
                name: "tol",
                value: self.tol.to_string(),
                reason: "the FMM tolerance must lie in [1e-15, 1)".into(),
            });
        }
        Ok(())
    }
}
