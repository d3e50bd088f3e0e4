//! The bridge's errors. Each fallible entry of [`crate::bridge`] returns
//! `Result<T, Error>`; cxx turns an `Err` into a C++ `rust::Error` whose `what()` is the
//! [`Error`]'s text, "call: cause", which the C++ side puts into its FatalError.

use crate::fpenv::FpTrapsMasked;
use rust_vpm::VpmError;
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Why a call failed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input or a failed computation in the library (the message names what and where,
    /// e.g. file:line:column of a bad `vpmProperties.toml`).
    #[error(transparent)]
    Vpm(#[from] VpmError),
    /// A call the bridge cannot serve as asked (no such set, no seeding line, a particle
    /// outside the mesh with no free stream to give it, …).
    #[error("{0}")]
    Usage(String),
    /// A bug: a Rust panic, caught at the boundary.
    #[error("internal error (please report): {0}")]
    Panic(String),
}

/// A failed call: which, and why. Displayed as "call: cause".
#[derive(Debug, thiserror::Error)]
#[error("{call}: {failure}")]
pub struct Error {
    /// The entry of [`crate::bridge`] that failed.
    pub call: &'static str,
    #[source]
    pub failure: Failure,
}

/// Run `body` on the bridge's thread pool ([`crate::pool`]) with OpenFOAM's floating-point
/// traps masked ([`crate::fpenv`]), naming a failure by `call`, and a panic too: nothing
/// unwinds into C++.
pub fn guard<T: Send>(call: &'static str, body: impl FnOnce() -> Result<T, Failure> + Send) -> Result<T, Error> {
    let _fp = FpTrapsMasked::new();
    named(call, crate::pool::install(|| catch_unwind(AssertUnwindSafe(body))))
}

/// [`guard`] on the calling thread: for what must run before the pool starts (the
/// configuration that sizes it, [`crate::solver::create`]).
pub fn guard_here<T>(call: &'static str, body: impl FnOnce() -> Result<T, Failure>) -> Result<T, Error> {
    let _fp = FpTrapsMasked::new();
    named(call, catch_unwind(AssertUnwindSafe(body)))
}

/// The outcome of a guarded body, its failure or panic named by `call`.
fn named<T>(call: &'static str, outcome: std::thread::Result<Result<T, Failure>>) -> Result<T, Error> {
    match outcome {
        Ok(result) => result.map_err(|failure| Error { call, failure }),
        Err(payload) => Err(Error { call, failure: Failure::Panic(panic_message(payload.as_ref())) }),
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// A `Usage` failure from anything that reads as text.
pub fn usage(msg: impl Into<String>) -> Failure {
    Failure::Usage(msg.into())
}

/// Each output array must have the length `expected` (that of the set or of the inputs).
pub fn check_lengths(expected: usize, arrays: &[(&'static str, usize)]) -> Result<(), Failure> {
    match arrays.iter().find(|(_, len)| *len != expected) {
        Some(&(what, got)) => Err(VpmError::LengthMismatch { what, got, expected }.into()),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_error_naming_the_call() {
        let r: Result<(), Error> = guard("probe", || panic!("boom"));
        let e = r.unwrap_err();
        assert_eq!(e.to_string(), "probe: internal error (please report): boom");
        assert!(matches!(e.failure, Failure::Panic(_)));
    }

    #[test]
    fn errors_read_call_then_cause() {
        let e = guard("seed", || -> Result<(), Failure> { Err(usage("no seeding line")) }).unwrap_err();
        assert_eq!(e.to_string(), "seed: no seeding line");
        let e = guard("x", || check_lengths(3, &[("u", 3), ("v", 2)])).unwrap_err();
        assert!(e.to_string().contains('v') && e.to_string().contains('2'), "{e}");
    }
}
