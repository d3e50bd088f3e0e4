//! placeholder: FMM driver (in progress)
use crate::{EvalOptions, Evaluation, Particles, Result};
pub fn evaluate(p: &Particles, tx: &[f64], ty: &[f64], opts: &EvalOptions) -> Result<Evaluation> {
    let o = EvalOptions { method: crate::Method::Direct, ..*opts };
    crate::induce(p, tx, ty, &o)
}
