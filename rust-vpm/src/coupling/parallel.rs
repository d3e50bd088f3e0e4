//! `[parallel]`: the library's share of the machine when the CFD runs on several MPI ranks.
//!
//! Every rank of a `-parallel` run holds the whole particle set and runs the same library
//! calls (docs/coupling.md, "Parallel runs"); each rank's calls run on a thread pool of
//! their own, so two ranks on a 2-core machine with a worker per core each would fight for
//! the cores. The pool's size is fixed when it starts, at the solver's creation.

use crate::config::{fail, Check, Seg::Key};
use serde::Deserialize;

/// `[parallel]` of a coupled solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParallelConfig {
    /// `threads`: the library's worker threads on each rank; absent = the machine's cores
    /// shared among the ranks (at least one each).
    #[serde(default)]
    pub threads: Option<usize>,
}

/// More workers than this on one rank is a typing error rather than a machine.
const MAX_THREADS: usize = 4096;

impl ParallelConfig {
    /// Range check of `[parallel]`.
    pub(crate) fn check(&self) -> Check {
        match self.threads {
            Some(n) if n == 0 || n > MAX_THREADS => fail(
                vec![Key("parallel"), Key("threads")],
                format!("must be between 1 and {MAX_THREADS} (worker threads per rank), got {n}"),
            ),
            _ => Ok(()),
        }
    }

    /// The worker threads of each of `ranks` ranks on a machine of `cores` cores.
    pub fn threads_for(&self, ranks: usize, cores: usize) -> usize {
        self.threads.unwrap_or_else(|| (cores / ranks.max(1)).max(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::config::CouplingConfig;
    use crate::error::VpmError;
    use std::path::Path;

    /// Absent: the cores shared among the ranks, at least one each; given: that count on
    /// every rank.
    #[test]
    fn threads_default_to_the_cores_per_rank() {
        let auto = ParallelConfig::default();
        assert_eq!(auto.threads_for(1, 8), 8);
        assert_eq!(auto.threads_for(2, 8), 4);
        assert_eq!(auto.threads_for(3, 8), 2);
        assert_eq!(auto.threads_for(16, 8), 1);
        assert_eq!(auto.threads_for(0, 2), 2);
        assert_eq!(ParallelConfig { threads: Some(3) }.threads_for(2, 8), 3);
    }

    /// The key is read from the file; zero threads and unknown keys are config errors at
    /// their line.
    #[test]
    fn the_key_and_its_errors() {
        let base = "[particles]\nspacing = 0.02\n";
        let c = CouplingConfig::from_toml_str(&format!("{base}[parallel]\nthreads = 2\n"), Path::new("t.toml")).unwrap();
        assert_eq!(c.parallel.threads, Some(2));
        for bad in ["threads = 0", "cores = 2"] {
            match CouplingConfig::from_toml_str(&format!("{base}[parallel]\n{bad}\n"), Path::new("t.toml")) {
                Err(VpmError::Config { line, message, .. }) => assert_eq!(line, 4, "{bad}: {message}"),
                other => panic!("{bad}: expected a Config error, got {other:?}"),
            }
        }
    }
}
