//! How the particle velocity û (Eq. 9) is summed: the method and the requested accuracy,
//! and the `[fmm]` table that sets them.

use crate::config::{fail, Check, Seg::Key};
use crate::error::{Result, VpmError};
use serde::Deserialize;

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

    /// Range check of `[fmm]`.
    pub(crate) fn check(&self) -> Check {
        let tol = self.tol;
        if !(1e-15..1.0).contains(&tol) {
            return fail(vec![Key("fmm"), Key("tol")], format!("must lie in [1e-15, 1), got {tol}"));
        }
        Ok(())
    }
}
