//! What the solvers log: the solver's description and active components at the start, the
//! per-step counts and invariants, the evaluation counters at write times.

use crate::error::{guard, Error};
use crate::solver::Solver;
use crate::bridge::Substeps;

impl Solver {
    /// One line: particle count, σ, spacing and the active components.
    pub fn describe(&self) -> String {
        let cfg = self.coupler.config();
        format!(
            "{} particles (sigma {} m, spacing {} m), {}",
            self.coupler.particles().len(),
            cfg.particles.sigma(),
            cfg.particles.spacing,
            self.components()
        )
    }

    /// The active components (FMM tolerance, diffusion, remeshing, free stream, …).
    pub fn components(&self) -> String {
        let c = &self.coupler;
        let cfg = c.config();
        let on = |b: bool| if b { "on" } else { "off" };
        format!(
            "FMM tol {:.1e} ({:?}), PSE diffusion {}, remesh {}, free stream {}, Laplacian of u^ {}, energy source {} \
             (compressible only), seeding {}, particle output {}",
            cfg.fmm.tol,
            cfg.fmm.method,
            match c.diffusion() {
                Some(d) => format!("on (nu {})", d.nu),
                None => "off".into(),
            },
            if cfg.remesh.rotation > 0.0 {
                format!("every {} rad of rotation", cfg.remesh.rotation)
            } else {
                "off".into()
            },
            cfg.free_stream.map_or("none".into(), |f| format!("({}, {})", f.u, f.v)),
            on(self.laplacian),
            on(cfg.wants_energy_source()),
            cfg.seeding.map_or("off".into(), |sd| format!("on (line {:?}, every {} steps)", sd.line, sd.every)),
            on(cfg.output.particles),
        )
    }

    /// The points at which û, its gradient, its Laplacian and the particle vorticity were
    /// evaluated since the start, one line.
    pub fn counters(&self) -> String {
        let c = self.counts;
        format!(
            "u^ at {} points, grad u^ at {}, Lap u^ at {}, omega^ at {}",
            c.velocity, c.gradient, c.laplacian, c.vorticity
        )
    }

    pub fn particle_count(&self) -> usize {
        self.coupler.particles().len()
    }

    /// Particles removed so far because they left the mesh.
    pub fn removed_count(&self) -> usize {
        self.coupler.removed_total()
    }

    pub fn remesh_count(&self) -> usize {
        self.coupler.remeshes()
    }

    pub fn substeps(&self) -> Substeps {
        let r = self.coupler.substeps();
        let c = self.coupler.config().substeps;
        Substeps {
            count: r.count,
            rotation: r.rotation,
            limited: r.limited,
            max_rotation: c.max_rotation,
            max_count: c.max_count,
        }
    }

    pub fn particle_extent(&self) -> Vec<f64> {
        let p = self.coupler.particles();
        if p.is_empty() {
            return Vec::new();
        }
        let (mut b0, mut b1) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (x, y) in p.x.iter().zip(&p.y) {
            b0 = [b0[0].min(*x), b0[1].min(*y)];
            b1 = [b1[0].max(*x), b1[1].max(*y)];
        }
        let strength = p.gamma.iter().map(|g| g.abs()).sum();
        vec![b0[0], b0[1], b1[0], b1[1], strength]
    }

    /// Total circulation of the particles, sum of Γ (m²/s): a sum, so under the guard's
    /// masked traps like every computation.
    pub fn circulation(&self) -> Result<f64, Error> {
        guard("circulation", || Ok(self.coupler.particles().total_circulation()))
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::{solver_from, VORTEX};

    #[test]
    fn the_description_names_the_components() {
        let (s, _dir) = solver_from(VORTEX);
        let d = s.describe();
        assert!(d.starts_with(&format!("{} particles (sigma ", s.particle_count())), "{d}");
        assert!(d.ends_with(&s.components()), "{d}");
        assert!(d.contains("free stream (1, 0)") && d.contains("seeding off"), "{d}");
        assert_eq!(s.counters(), "u^ at 0 points, grad u^ at 0, Lap u^ at 0, omega^ at 0");
        let gamma = s.circulation().unwrap();
        assert!((gamma - 0.5).abs() < 1e-3, "{gamma}");
        assert_eq!((s.removed_count(), s.remesh_count()), (0, 0));
    }
}
