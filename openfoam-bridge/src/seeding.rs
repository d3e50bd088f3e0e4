//! Seeding from the mesh vorticity on a line (Eqs. 26–33, `[seeding]` in
//! `vpmProperties.toml`): the line and the cells it reads are set up once; on a seeding step
//! the C++ side passes ω̃ at those cells, the new particles join the solver, and the C++ side
//! then transfers their velocity and flux out of ũ and φ̃.

use crate::bridge::SeedingCounts;
use crate::error::{guard, usage, Error, Failure};
use crate::solver::Solver;
use rust_vpm::coupling::seeding::seeder::Seeder;

const NO_SEEDER: &str = "no seeding line: call seeding_create first";

impl Solver {
    fn seeder(&self) -> Result<&Seeder, Failure> {
        self.seeder.as_ref().ok_or_else(|| usage(NO_SEEDER))
    }

    /// Set up the seeding line on a mesh of cells with centres (x, y) and sizes (m); returns
    /// the indices of the cells whose vorticity each seeding needs (the band). An error if
    /// the file has no `[seeding]` or the line leaves the mesh.
    pub fn seeding_create(&mut self, x: &[f64], y: &[f64], size: &[f64]) -> Result<Vec<usize>, Error> {
        guard("seeding_create", || {
            let cfg = self.coupler.config();
            let seeding = cfg.seeding.ok_or_else(|| usage("the coupling file has no [seeding] table"))?;
            let (h, sigma) = (cfg.particles.spacing, cfg.particles.sigma());
            let seeder = Seeder::new(seeding, h, sigma, x, y, size)?;
            let band = seeder.band().to_vec();
            self.seeder = Some(seeder);
            Ok(band)
        })
    }

    /// The vortex peak |ω̃| (1/s) the relative threshold refers to: the largest on the mesh
    /// at the start (the running peak on the line is used when larger).
    pub fn seeding_reference(&mut self, peak: f64) -> Result<(), Error> {
        guard("seeding_reference", || {
            Ok(self.seeder.as_mut().ok_or_else(|| usage(NO_SEEDER))?.set_reference_peak(peak)?)
        })
    }

    /// Whether step `step` (1, 2, … since the start of the run) is a seeding step (`every`).
    pub fn seeding_due(&self, step: usize) -> Result<bool, Error> {
        guard("seeding_due", || Ok(self.seeder()?.due(step)))
    }

    /// Seed from the mesh vorticity ω̃ (1/s) at the band's cells, time step `dt` (s) (for
    /// the check h = u_ref dt, Eq. 26): the new particles join the solver; returns their
    /// number.
    pub fn seed(&mut self, dt: f64, omega: &[f64]) -> Result<usize, Error> {
        guard("seed", || {
            let h = self.coupler.config().particles.spacing;
            let seeder = self.seeder.as_mut().ok_or_else(|| usage(NO_SEEDER))?;
            seeder.check_dt(h, dt)?;
            let p = seeder.seed(omega)?;
            if !p.is_empty() {
                self.coupler.add_particles(&p)?;
            }
            Ok(p.len())
        })
    }

    /// Seeding counters: attempts, particles at the last attempt and in total, and the
    /// total circulation seeded (m²/s).
    pub fn seeding_counts(&self) -> Result<SeedingCounts, Error> {
        guard("seeding_counts", || {
            let (attempts, last, total, gamma) = self.seeder()?.counts();
            Ok(SeedingCounts { attempts, last, total, gamma })
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::bridge::SeedingCounts;
    use crate::testing::{solver_from, VORTEX};

    /// Cell centres and sizes of a 50 x 50 grid of 0.02 on [-0.5, 0.5]².
    fn grid() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut cx, mut cy) = (Vec::new(), Vec::new());
        for j in 0..50 {
            for i in 0..50 {
                cx.push(-0.5 + 0.02 * (i as f64 + 0.5));
                cy.push(-0.5 + 0.02 * (j as f64 + 0.5));
            }
        }
        let size = vec![0.02; cx.len()];
        (cx, cy, size)
    }

    /// A line across a Lamb–Oseen core on a 0.02 grid seeds the particles whose |ω̃| passes
    /// the threshold, joins them to the solver and counts them; a solver without `[seeding]`
    /// and a line off the mesh are errors naming the cause.
    #[test]
    fn seeding_through_the_bridge() {
        let (cx, cy, size) = grid();
        let (mut none, _d0) = solver_from(VORTEX);
        assert!(!none.has_seeding());
        let e = none.seeding_create(&cx, &cy, &size).unwrap_err().to_string();
        assert!(e.starts_with("seeding_create: ") && e.contains("no [seeding]"), "{e}");
        assert!(none.seed(0.02, &[]).unwrap_err().to_string().contains("call seeding_create first"));

        let text = "[particles]\nspacing = 0.02\noverlap = 0.5\n[seeding]\nline = [[0.0, -0.4], [0.0, 0.4]]\n\
                    relative_threshold = 0.01\nu_ref = 1.0\n";
        let (mut s, _d1) = solver_from(text);
        assert!(s.has_seeding());
        let band = s.seeding_create(&cx, &cy, &size).unwrap();
        let omega: Vec<f64> = band.iter().map(|&i| 15.9 * (-(cx[i] * cx[i] + cy[i] * cy[i]) / 0.01).exp()).collect();
        // dt must make h = u_ref dt
        let e = s.seed(0.01, &omega).unwrap_err().to_string();
        assert!(e.contains("Eq. 26"), "{e}");
        let seeded = s.seed(0.02, &omega).unwrap();
        // |ω| ≥ 1% of the peak: r ≤ r_c √ln 100 = 0.215, 21 or 22 points, plus 2 × 2 margin
        assert!((20..=28).contains(&seeded), "{seeded} seeded");
        assert_eq!(s.particle_count(), seeded);
        let c = s.seeding_counts().unwrap();
        assert_eq!(
            SeedingCounts { gamma: 0.0, ..c },
            SeedingCounts { attempts: 1, last: seeded, total: seeded, gamma: 0.0 }
        );
        assert!(c.gamma > 0.0);
        assert!(s.seeding_due(3).unwrap());

        let off = "[particles]\nspacing = 0.02\n[seeding]\nline = [[0.0, 0.3], [0.0, 0.9]]\n";
        let (mut s, _d2) = solver_from(off);
        let e = s.seeding_create(&cx, &cy, &size).unwrap_err().to_string();
        assert!(e.contains("outside the mesh"), "{e}");
    }
}
