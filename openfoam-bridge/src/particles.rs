//! The particles on disk: the particle file and the restart state written at write times and
//! read back when a run starts from one of them.

use crate::error::{guard, Error};
use crate::solver::{path_of, Solver};
use cxx::CxxString;
use rust_vpm::{io, CouplerState};

impl Solver {
    /// Replace the particles by those of a CSV or .npy file written by `write_particles` or
    /// the `vpm` tool (a restart).
    pub fn read_particles(&mut self, path: &CxxString) -> Result<(), Error> {
        guard("read_particles", || {
            let p = io::read_particles(&path_of(path)?)?;
            Ok(self.coupler.set_particles(p)?)
        })
    }

    /// The particles as CSV `x,y,gamma,sigma` (atomically: a temporary file renamed).
    pub fn write_particles(&self, path: &CxxString) -> Result<(), Error> {
        guard("write_particles", || Ok(io::write_particles_csv(&path_of(path)?, self.coupler.particles())?))
    }

    /// The restart state (remeshing clock, counters, seeder's peak) as TOML, atomically.
    pub fn write_state(&self, path: &CxxString) -> Result<(), Error> {
        guard("write_state", || {
            let mut state = self.coupler.state();
            if let Some(sd) = &self.seeder {
                sd.save(&mut state);
            }
            Ok(state.write(&path_of(path)?)?)
        })
    }

    /// Read a restart state written by `write_state` (after `seeding_create`, if any).
    pub fn read_state(&mut self, path: &CxxString) -> Result<(), Error> {
        guard("read_state", || {
            let state = CouplerState::read(&path_of(path)?)?;
            self.coupler.set_state(&state)?;
            if let Some(sd) = self.seeder.as_mut() {
                sd.restore(&state);
            }
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::{solver_from, VORTEX};
    use cxx::let_cxx_string;

    /// Particles and state written and read back give the same solver.
    #[test]
    fn a_restart_reads_back_what_was_written() {
        let (a, dir) = solver_from(VORTEX);
        let csv = dir.path().join("p.csv");
        let toml = dir.path().join("s.toml");
        let_cxx_string!(csv_path = csv.to_str().unwrap());
        let_cxx_string!(state_path = toml.to_str().unwrap());
        a.write_particles(&csv_path).unwrap();
        a.write_state(&state_path).unwrap();
        let (mut b, _d2) = solver_from("[particles]\nspacing = 0.02\n[free_stream]\nu = 1.0\n");
        assert_eq!(b.particle_count(), 0);
        b.read_particles(&csv_path).unwrap();
        b.read_state(&state_path).unwrap();
        assert_eq!(b.coupler.particles().x, a.coupler.particles().x);
        assert_eq!(b.coupler.particles().gamma, a.coupler.particles().gamma);
        let_cxx_string!(missing = dir.path().join("none.csv").to_str().unwrap());
        let e = b.read_particles(&missing).unwrap_err().to_string();
        assert!(e.starts_with("read_particles: ") && e.contains("none.csv"), "{e}");
    }
}
