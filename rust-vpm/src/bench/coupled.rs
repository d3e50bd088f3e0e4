//! One coupled step without OpenFOAM, for `vpm bench --coupled`: what the split-velocity
//! solvers ask of the library every time step, on a uniform grid.
//!
//! The scene is the convected vortex's: a Lamb–Oseen core (Γ = 0.5 m²/s, r_c = 0.1 m,
//! ν = 1e-4 m²/s) at the origin of a 10 m × 4 m channel from x = −2 m, carried by ũ = (1, 0)
//! m/s, its particles on a lattice seeded to R = 3.717 r_c (1e-6 of Γ outside) with the
//! spacing that gives about `n_particles`, σ equal to the spacing, FMM tol 1e-4, PSE and
//! remeshing as the case has them. The grid is uniform with about `n_cells` square cells.
//! A step is what `splitVelocity::correct` and `evaluate` do:
//!
//! 1. advance: RK4 (Eq. 7) with the external ũ and PSE (Eq. 8), remeshing when due;
//! 2. rates: û_p and Γ̇ at the new state (Eqs. 8, 21), for the chain rule;
//! 3. centres: û at the cell and face centres (the grid velocity û and its flux φ̂);
//! 4. segments: û, ∇û (Eq. 25), ∂û/∂t by the chain rule (Eqs. 20–22) and ∇²û at the
//!    quadrature points of every segment between neighbouring cell centres, and the
//!    line integrals of the source f = −s_m(û) + ν∇²û along them (Eq. 14);
//! 5. cells (compressible only): û, ∇û, ∂û/∂t and the acceleration at the cell centres.
//!
//! The mesh points per step are the centres and the segments' quadrature points (and the
//! cell centres again, compressible); the cost per point is the step's library time over
//! their number.

use crate::coupling::config::CouplingConfig;
use crate::coupling::coupler::Coupler;
use crate::coupling::sources::points::PointSet;
use crate::coupling::sources::segments::SegmentSet;
use crate::coupling::sources::Wants;
use crate::error::Result;
use crate::lagrangian::integrate::ExternalVelocity;
use std::path::Path;
use std::time::Instant;

/// The channel: x ∈ [−2, 8] m, y ∈ [−2, 2] m.
const CHANNEL: [f64; 4] = [-2.0, -2.0, 8.0, 2.0];
/// Seeding radius of the case's Lamb–Oseen core, m (3.717 r_c).
const SEEDING_RADIUS: f64 = 0.1 * crate::lagrangian::vortices::LAMB_OSEEN_RADIUS;
/// Laminar viscosity ν, m²/s.
const NU: f64 = 1e-4;
/// The free stream that carries the vortex, m/s: the whole of ũ here.
const U_TILDE: (f64, f64) = (1.0, 0.0);

/// ũ = (1, 0) everywhere, as the CFD would give it far from any wall.
struct UniformTilde;

impl ExternalVelocity for UniformTilde {
    fn velocity(&self, _x: &[f64], _y: &[f64], _t: f64, u: &mut [f64], v: &mut [f64]) {
        u.fill(U_TILDE.0);
        v.fill(U_TILDE.1);
    }
}

/// Seconds spent in each part of one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTimes {
    pub advance: f64,
    pub rates: f64,
    pub centres: f64,
    pub segments: f64,
    pub cells: f64,
}

impl StepTimes {
    /// The whole step.
    pub fn total(&self) -> f64 {
        self.advance + self.rates + self.centres + self.segments + self.cells
    }

    /// The parts in the order of [`StepTimes::NAMES`].
    pub fn parts(&self) -> [f64; 5] {
        [self.advance, self.rates, self.centres, self.segments, self.cells]
    }

    pub const NAMES: [&'static str; 5] = ["advance", "rates", "centres", "segments", "cells"];
}

/// A uniform grid's evaluation points as a finite-volume solver has them.
#[derive(Debug, Clone)]
pub struct Grid {
    pub cells: usize,
    /// Cell centres, then face centres (internal x-normal, internal y-normal, boundary).
    pub centres: (Vec<f64>, Vec<f64>),
    /// Segments between the two cell centres of each internal face, and from the cell
    /// centre to the face centre of each boundary face: (ax, ay, bx, by).
    pub segments: [Vec<f64>; 4],
}

impl Grid {
    /// About `n_cells` square cells over the channel.
    pub fn channel(n_cells: usize) -> Self {
        let [x0, y0, x1, y1] = CHANNEL;
        let h = ((x1 - x0) * (y1 - y0) / n_cells.max(1) as f64).sqrt();
        let (nx, ny) = ((((x1 - x0) / h).round() as usize).max(2), (((y1 - y0) / h).round() as usize).max(2));
        let (hx, hy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
        let cx = |i: usize| x0 + (i as f64 + 0.5) * hx;
        let cy = |j: usize| y0 + (j as f64 + 0.5) * hy;
        let mut g = Grid { cells: nx * ny, centres: (Vec::new(), Vec::new()), segments: Default::default() };
        for j in 0..ny {
            for i in 0..nx {
                g.centres.0.push(cx(i));
                g.centres.1.push(cy(j));
            }
        }
        for j in 0..ny {
            for i in 0..nx - 1 {
                g.face((x0 + (i + 1) as f64 * hx, cy(j)), (cx(i), cy(j)), (cx(i + 1), cy(j)));
            }
        }
        for j in 0..ny - 1 {
            for i in 0..nx {
                g.face((cx(i), y0 + (j + 1) as f64 * hy), (cx(i), cy(j)), (cx(i), cy(j + 1)));
            }
        }
        for j in 0..ny {
            g.face((x0, cy(j)), (cx(0), cy(j)), (x0, cy(j)));
            g.face((x1, cy(j)), (cx(nx - 1), cy(j)), (x1, cy(j)));
        }
        for i in 0..nx {
            g.face((cx(i), y0), (cx(i), cy(0)), (cx(i), y0));
            g.face((cx(i), y1), (cx(i), cy(ny - 1)), (cx(i), y1));
        }
        g
    }

    fn face(&mut self, centre: (f64, f64), a: (f64, f64), b: (f64, f64)) {
        self.centres.0.push(centre.0);
        self.centres.1.push(centre.1);
        for (s, v) in self.segments.iter_mut().zip([a.0, a.1, b.0, b.1]) {
            s.push(v);
        }
    }

    /// Grid spacing along x, m.
    pub fn spacing(&self) -> f64 {
        ((CHANNEL[2] - CHANNEL[0]) * (CHANNEL[3] - CHANNEL[1]) / self.cells as f64).sqrt()
    }
}

/// The particles of one vortex and the sets a coupled solver keeps, stepped in time.
pub struct CoupledStep {
    coupler: Coupler,
    centres: PointSet,
    segments: SegmentSet,
    cells: Option<PointSet>,
    grid: Grid,
    dt: f64,
    time: f64,
    tol: f64,
}

impl CoupledStep {
    /// About `n_particles` particles in the core, a grid of about `n_cells` cells, the
    /// compressible solver's cell-centred acceleration too if `compressible`.
    pub fn new(n_particles: usize, n_cells: usize, compressible: bool) -> Result<Self> {
        let spacing = SEEDING_RADIUS * (std::f64::consts::PI / n_particles.max(1) as f64).sqrt();
        let toml = format!(
            "[particles]\nspacing = {spacing:e}\noverlap = 1.0\n[fmm]\ntol = 1e-4\n[diffusion]\nenabled = true\n\
             [remesh]\nrotation = 1.0\n[free_stream]\nu = {}\nv = {}\n\
             [[vortex]]\nkind = \"lamb-oseen\"\nx = 0.0\ny = 0.0\ngamma = 0.5\ncore_radius = 0.1\n",
            U_TILDE.0, U_TILDE.1
        );
        let config = CouplingConfig::from_toml_str(&toml, Path::new("vpm bench --coupled"))?;
        let tol = config.fmm.tol;
        let grid = Grid::channel(n_cells);
        // The case's step: a third of a cell per step at U = 1 m/s
        let dt = grid.spacing() / 3.0;
        let coupler = Coupler::new(config, NU, 1.0, compressible)?;
        let centres = PointSet::new(grid.centres.0.clone(), grid.centres.1.clone(), Wants::default())?;
        let [ax, ay, bx, by] = grid.segments.clone();
        let segments = SegmentSet::new(ax, ay, bx, by, true)?;
        let cells = if compressible {
            let n = grid.cells;
            let wants = Wants { gradient: true, ..Wants::default() };
            Some(PointSet::new(grid.centres.0[..n].to_vec(), grid.centres.1[..n].to_vec(), wants)?)
        } else {
            None
        };
        Ok(CoupledStep { coupler, centres, segments, cells, grid, dt, time: 0.0, tol })
    }

    /// The particles and their motion.
    pub fn coupler(&self) -> &Coupler {
        &self.coupler
    }

    /// Particles now.
    pub fn particles(&self) -> usize {
        self.coupler.particles().len()
    }

    /// Grid cells.
    pub fn cells(&self) -> usize {
        self.grid.cells
    }

    /// Mesh points evaluated in the latest step (centres, segment quadrature points and,
    /// compressible, cell centres).
    pub fn points(&self) -> usize {
        self.centres.len() + self.segments.points().len() + self.cells.as_ref().map_or(0, PointSet::len)
    }

    /// One coupled step, timed part by part.
    pub fn step(&mut self) -> Result<StepTimes> {
        let mut times = StepTimes::default();
        let clock = Instant::now();
        self.coupler.advance(self.time, self.dt, &UniformTilde)?;
        self.time += self.dt;
        times.advance = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let n = self.coupler.particles().len();
        self.coupler.update_rates(&vec![U_TILDE.0; n], &vec![U_TILDE.1; n])?;
        times.rates = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let (method, t) = (crate::velocity::options::Method::Auto, self.time);
        self.centres.update(self.coupler.particles(), None, self.tol, method, t)?;
        times.centres = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let rates = self.coupler.rates();
        self.segments.update(self.coupler.particles(), rates, self.tol, method, t)?;
        let m = self.segments.len();
        let (ut, vt) = (vec![U_TILDE.0; m], vec![U_TILDE.1; m]);
        let mut integrals = vec![0.0; m];
        self.segments.line_integrals(NU, [&ut, &vt], [&ut, &vt], &mut integrals)?;
        times.segments = clock.elapsed().as_secs_f64();

        if let Some(cells) = self.cells.as_mut() {
            let clock = Instant::now();
            cells.update(self.coupler.particles(), rates, self.tol, method, t)?;
            let m = cells.len();
            let (ut, vt) = (vec![U_TILDE.0; m], vec![U_TILDE.1; m]);
            let (mut ax, mut ay) = (vec![0.0; m], vec![0.0; m]);
            cells.momentum_source(0.0, &ut, &vt, &mut ax, &mut ay)?;
            times.cells = clock.elapsed().as_secs_f64();
        }
        Ok(times)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_has_the_cells_faces_and_segments_of_a_structured_mesh() {
        let g = Grid::channel(4000);
        assert_eq!(g.cells, 100 * 40);
        // internal faces 99·40 + 100·39, boundary 2·40 + 2·100
        let faces = 99 * 40 + 100 * 39 + 2 * 40 + 2 * 100;
        assert_eq!(g.centres.0.len(), g.cells + faces);
        assert!(g.segments.iter().all(|s| s.len() == faces));
        assert!((g.spacing() - 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_step_advances_the_vortex_with_the_free_stream_and_counts_its_points() {
        let mut s = CoupledStep::new(400, 1000, true).unwrap();
        let n = s.particles();
        assert!((300..600).contains(&n), "{n} particles");
        let x0 = centroid_x(&s);
        for _ in 0..3 {
            let t = s.step().unwrap();
            assert!(t.total() > 0.0 && t.cells > 0.0);
        }
        // The vortex moves with ũ = 1 m/s (its self-induced velocity is zero)
        assert!((centroid_x(&s) - x0 - 3.0 * s.dt).abs() < 1e-3 * s.dt);
        assert_eq!(s.points(), s.centres.len() + s.segments.points().len() + s.cells());
    }

    fn centroid_x(s: &CoupledStep) -> f64 {
        let p = s.coupler.particles();
        let g: f64 = p.gamma.iter().sum();
        p.x.iter().zip(&p.gamma).map(|(x, g)| x * g).sum::<f64>() / g
    }
}
