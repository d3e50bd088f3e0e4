//! The solver's life: created from the case's `vpmProperties.toml` (freed when C++ drops its
//! `rust::Box`), and the switches of its components that the C++ side reads once.

use crate::error::{guard, guard_here, usage, Error, Failure};
use cxx::CxxString;
use rust_vpm::coupling::seeding::seeder::Seeder;
use rust_vpm::coupling::sources::points::PointSet;
use rust_vpm::coupling::sources::segments::SegmentSet;
use rust_vpm::coupling::sources::Wants;
use rust_vpm::{Coupler, CouplingConfig};
use std::path::{Path, PathBuf};

/// The particle solver of one coupled run, owned by C++ as `rust::Box<vpm::Solver>`.
pub struct Solver {
    pub(crate) coupler: Coupler,
    pub(crate) nu: f64,
    pub(crate) point_sets: Vec<PointSet>,
    pub(crate) segment_sets: Vec<SegmentSet>,
    /// The seeding line, once `seeding_create` has been called on a file with `[seeding]`.
    pub(crate) seeder: Option<Seeder>,
    /// Whether ν∇²û is evaluated (`[sources] laplacian`).
    pub(crate) laplacian: bool,
    /// Points evaluated since the start, by what was evaluated at them: the log's proof
    /// that a component that is off costs nothing.
    pub(crate) counts: Counts,
}

/// Evaluations since the start (points, summed over updates).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Counts {
    pub velocity: u64,
    pub gradient: u64,
    pub laplacian: u64,
    pub vorticity: u64,
}

impl Counts {
    pub fn add(&mut self, n: usize, w: Wants) {
        let n = n as u64;
        self.velocity += n;
        self.gradient += if w.gradient { n } else { 0 };
        self.laplacian += if w.laplacian { n } else { 0 };
        self.vorticity += if w.vorticity { n } else { 0 };
    }
}

/// `bridge::create`.
pub fn create(path: &CxxString, nu: f64, duration: f64, compressible: bool, ranks: usize) -> Result<Box<Solver>, Error> {
    // The pool's size is fixed when it starts: the file is read first, on this thread
    let config = guard_here("create", || Ok(CouplingConfig::from_file(&path_of(path)?)?))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    crate::pool::start(config.parallel.threads_for(ranks, cores));
    guard("create", || Ok(Box::new(Solver::from_config(config, nu, duration, compressible)?)))
}

/// A path from C++ (a `Foam::fileName`).
pub(crate) fn path_of(path: &CxxString) -> Result<PathBuf, Failure> {
    Ok(PathBuf::from(path.to_str().map_err(|_| usage(format!("path {path:?} is not UTF-8")))?))
}

impl Solver {
    /// A solver from a coupling file, the CFD's laminar viscosity `nu` (m²/s) and the run's
    /// duration (s).
    pub fn new(path: &Path, nu: f64, duration: f64, compressible: bool) -> Result<Self, Failure> {
        Self::from_config(CouplingConfig::from_file(path)?, nu, duration, compressible)
    }

    /// A solver from a coupling file's contents.
    pub fn from_config(config: CouplingConfig, nu: f64, duration: f64, compressible: bool) -> Result<Self, Failure> {
        let laplacian = config.wants_laplacian(nu);
        Ok(Solver {
            coupler: Coupler::new(config, nu, duration, compressible)?,
            nu,
            point_sets: Vec::new(),
            segment_sets: Vec::new(),
            seeder: None,
            laplacian,
            counts: Counts::default(),
        })
    }

    /// The library's worker threads on this rank (`[parallel] threads`).
    pub fn threads(&self) -> usize {
        crate::pool::threads()
    }

    pub fn wants_laplacian(&self) -> bool {
        self.laplacian
    }

    pub fn wants_energy(&self) -> bool {
        self.coupler.config().wants_energy_source()
    }

    pub fn wants_particle_output(&self) -> bool {
        self.coupler.config().output.particles
    }

    pub fn has_seeding(&self) -> bool {
        self.coupler.config().seeding.is_some()
    }

    pub fn initial_vortex(&self) -> String {
        self.coupler.config().initial.vortex.as_str().to_string()
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::{create_at, solver_from, VORTEX};

    #[test]
    fn errors_name_the_call_and_the_cause() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, "[particles]\nspacing = -1\n").unwrap();
        let e = create_at(&path).err().expect("a negative spacing is an error").to_string();
        assert!(e.starts_with("create: ") && e.contains("bad.toml:2:11") && e.contains("spacing"), "{e}");
    }

    #[test]
    fn switches_follow_the_file() {
        let (s, _dir) = solver_from(&format!("{VORTEX}[output]\nparticles = false\n"));
        assert!(!s.wants_particle_output() && !s.has_seeding());
        assert!(s.wants_energy(), "the energy source is on unless switched off");
        let (s, _dir) = solver_from(VORTEX);
        assert!(s.wants_particle_output());
    }
}
