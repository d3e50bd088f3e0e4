//! The seeding of a coupled solver, step after step, from the building blocks of
//! [`super`] (docs/coupling.md, "Seeding"):
//!
//! - The vorticity seeded is the mesh's own, ω̃ = ∇×ũ: what the particles do not carry yet.
//!   The solver then *transfers* it: ũ (and its stored old times) loses the velocity the new
//!   particles induce, φ̃ their flux, so u and the total flux are unchanged at that moment
//!   and the total circulation (mesh plus particles) is conserved. Solving A Γ = ω̃ for the
//!   new line alone is then right: the earlier lines' share of the vorticity at the line is
//!   already gone from ω̃. (For a steady stream crossing the line the strengths settle at
//!   Γ = ω h², the first line carries the overlap of the strip it starts.)
//! - Only the cells next to the line are read: the k nearest cell centres of each line
//!   point, chosen once (R*-tree over all cells); each seeding costs O(N_line k), not O(mesh).
//! - Conditional seeding: a particle is seeded where |ω̃| ≥ max(absolute, relative × peak),
//!   the peak being the larger of the largest |ω̃| on the mesh at the start (the vortex's,
//!   [`Seeder::set_reference_peak`]) and the largest seen on the line so far, plus `margin`
//!   neighbours on each side; each contiguous run is solved on its own (D₄ must not reach
//!   across a gap). Where the vortex is made during the run, set `absolute_threshold`.
//! - A `second_line`, parallel to the first and a distance d downstream, is read at the
//!   same steps and seeded with the same thresholds, strengths and transfer from what the
//!   mesh holds there: what the first line has left (its own under-seeding of a passing
//!   core, `cases/naca0021-seeding/README.md`). It seeds only for ⌈(d + 4σ)/h⌉ attempts
//!   after the first line last seeded: by then what the first line left, out to the 4σ
//!   its last transfer reached, has been carried past it at u_ref.

use crate::coupling::seeding::idw::Idw;
use crate::coupling::seeding::line::{candidate_points, Candidates};
use crate::coupling::seeding::strengths::{line_strengths, row_overlap};
use crate::coupling::seeding::SeedingConfig;
use crate::error::{Result, VpmError};
use crate::particles::Particles;
use crate::velocity::evaluate::validate_targets;
use rstar::primitives::GeomWithData;
use rstar::RTree;
use std::ops::Range;

/// Seeding particles on a line from the mesh vorticity, step after step (module notes).
#[derive(Debug, Clone)]
pub struct Seeder {
    config: SeedingConfig,
    sigma: f64,
    /// Particle centres on the line, in order (m), then those of `second_line` if any.
    x: Vec<f64>,
    y: Vec<f64>,
    /// The points of each line in `x`, `y`: the first line's, then the second's.
    lines: Vec<Range<usize>>,
    /// The second line seeds for this many attempts after the first line last seeded:
    /// ⌈(d + 4σ)/h⌉, d the distance between the lines (0 without a second line).
    second_window: usize,
    /// The attempt (1, 2, …) at which the first line last seeded; 0: not yet.
    first_last: usize,
    /// The cells read (indices into the CFD's cell list), and their IDW over their centres.
    band: Vec<usize>,
    idw: Idw,
    /// The largest |ω̃| (1/s) seen on the line so far, for the relative threshold.
    peak: f64,
    attempts: usize,
    seeded_last: usize,
    seeded_total: usize,
    /// Circulation (m²/s) seeded in total.
    gamma_total: f64,
    /// What the vorticity a new line solves for is divided by: [`row_overlap`] with
    /// `overlap_correction`, else 1.
    overlap: f64,
}

impl Seeder {
    /// A seeder for particles of spacing `h` and core `sigma` (m) on a mesh whose cell
    /// centres are (`cells_x`, `cells_y`) with sizes `cell_size` (m, e.g. √(V/depth) in 2D).
    /// A line point farther than its nearest cell's size from that cell's centre is outside
    /// the mesh: an error naming it.
    pub fn new(
        config: SeedingConfig,
        h: f64,
        sigma: f64,
        cells_x: &[f64],
        cells_y: &[f64],
        cell_size: &[f64],
    ) -> Result<Self> {
        for (what, len) in [("cells y", cells_y.len()), ("cell sizes", cell_size.len())] {
            if len != cells_x.len() {
                return Err(VpmError::LengthMismatch { what, got: len, expected: cells_x.len() });
            }
        }
        let Candidates { x, y, lines, second_window } = candidate_points(config.line, config.second_line, h, sigma)?;
        let band = nearest_cells(&config, &x, &y, lines[0].end, cells_x, cells_y, cell_size)?;
        let bx: Vec<f64> = band.iter().map(|&i| cells_x[i]).collect();
        let by: Vec<f64> = band.iter().map(|&i| cells_y[i]).collect();
        let idw = Idw::new(&bx, &by, &vec![0.0; band.len()], config.idw_power, config.neighbours)?;
        let overlap = if config.overlap_correction { row_overlap(h, sigma) } else { 1.0 };
        Ok(Seeder {
            overlap,
            config,
            sigma,
            x,
            y,
            lines,
            second_window,
            first_last: 0,
            band,
            idw,
            peak: 0.0,
            attempts: 0,
            seeded_last: 0,
            seeded_total: 0,
            gamma_total: 0.0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SeedingConfig {
        &self.config
    }

    /// The cells whose ω̃ [`Seeder::seed`] needs, in the order it wants them.
    pub fn band(&self) -> &[usize] {
        &self.band
    }

    /// The candidate particle centres on the line (m), then on `second_line` if any.
    pub fn line_points(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.y)
    }

    /// The vortex peak the relative threshold refers to, if larger than the largest |ω̃|
    /// seen on the line so far: the solver passes the largest |ω̃| on the mesh at the start
    /// (1/s), so that a line the vortex never reaches does not seed its own noise.
    pub fn set_reference_peak(&mut self, peak: f64) -> Result<()> {
        if !(peak.is_finite() && peak >= 0.0) {
            return Err(VpmError::InvalidOption {
                name: "seeding reference peak",
                value: peak.to_string(),
                reason: "must be finite and >= 0".into(),
            });
        }
        self.peak = self.peak.max(peak);
        Ok(())
    }

    /// Whether time step `step` (1, 2, …) is a seeding step.
    pub fn due(&self, step: usize) -> bool {
        step.is_multiple_of(self.config.every)
    }

    /// With `u_ref` given, h must be u_ref Δt (Eq. 26) within 1%, Δt being the time
    /// between two seedings (`every` time steps of `dt`): a line seeded every other step
    /// must cover what crossed it in two steps.
    pub fn check_dt(&self, h: f64, dt: f64) -> Result<()> {
        if let Some(u) = self.config.u_ref {
            let every = self.config.every as f64;
            if ((u * every * dt - h) / h).abs() > 0.01 {
                return Err(VpmError::InvalidOption {
                    name: "seeding.u_ref",
                    value: u.to_string(),
                    reason: format!(
                        "h = u_ref every dt (Eq. 26) is {:.6e} m with every = {every} and dt = {dt:e} s, \
                         but [particles] spacing is {h:e} m: change one of them",
                        u * every * dt
                    ),
                });
            }
        }
        Ok(())
    }

    /// New particles from ω̃ (1/s) at the band's cells (in [`Seeder::band`] order), after
    /// the thresholds; empty when nothing on the line passes them.
    pub fn seed(&mut self, omega_band: &[f64]) -> Result<Particles> {
        self.idw.set_values(omega_band)?;
        self.attempts += 1;
        let omega: Vec<f64> = self.x.iter().zip(&self.y).map(|(&x, &y)| self.idw.at(x, y)).collect();
        // the running peak is the first line's: the second reads only what it has left
        self.peak = omega[self.lines[0].clone()].iter().fold(self.peak, |m, w| m.max(w.abs()));
        let threshold = self.config.absolute_threshold.max(self.config.relative_threshold * self.peak);
        let m = self.config.margin;
        // above the thresholds, plus `margin` on each side, within each line
        let above = |j: usize| omega[j].abs() >= threshold && omega[j] != 0.0;
        let mut keep = vec![false; omega.len()];
        for (l, line) in self.lines.iter().enumerate() {
            // the second line: only while what the first has left can still reach it
            if l > 0 && (self.first_last == 0 || self.attempts - self.first_last > self.second_window) {
                continue;
            }
            for i in line.clone() {
                keep[i] = (i.saturating_sub(m).max(line.start)..(i + m + 1).min(line.end)).any(above);
            }
            if l == 0 && keep[line.clone()].iter().any(|&k| k) {
                self.first_last = self.attempts;
            }
        }
        let mut out = Particles::from_columns(vec![], vec![], vec![], vec![])?;
        let ends: Vec<usize> = self.lines.iter().map(|l| l.end).collect();
        let n = omega.len();
        let mut i = 0;
        while i < n {
            if !keep[i] {
                i += 1;
                continue;
            }
            let start = i;
            // a run ends at the end of its line: each line is solved on its own
            let end = ends.iter().copied().find(|&e| e > start).unwrap_or(n);
            while i < end && keep[i] {
                i += 1;
            }
            let run = start..i;
            let target: Vec<f64> = omega[run.clone()].iter().map(|w| w / self.overlap).collect();
            let gamma = line_strengths(
                &self.x[run.clone()],
                &self.y[run.clone()],
                self.sigma,
                &target,
                self.config.dissipation,
            )?;
            out.x.extend_from_slice(&self.x[run.clone()]);
            out.y.extend_from_slice(&self.y[run]);
            out.sigma.extend(std::iter::repeat_n(self.sigma, gamma.len()));
            // Seeded particles carry no enthalpy dip: the mesh keeps all of it there
            out.h_dip.extend(std::iter::repeat_n(0.0, gamma.len()));
            out.gamma.extend(gamma);
        }
        self.seeded_last = out.x.len();
        self.seeded_total += out.x.len();
        self.gamma_total += out.gamma.iter().sum::<f64>();
        Ok(out)
    }

    /// (attempts, particles seeded at the last attempt, in total, circulation in total m²/s).
    pub fn counts(&self) -> (usize, usize, usize, f64) {
        (self.attempts, self.seeded_last, self.seeded_total, self.gamma_total)
    }

    /// Fill in the seeder's part of a restart state.
    pub fn save(&self, s: &mut crate::coupling::state::CouplerState) {
        s.seeding_peak = self.peak;
        s.seeding_attempts = self.attempts;
        s.seeded_total = self.seeded_total;
        s.seeded_gamma = self.gamma_total;
        s.seeding_first_last = self.first_last;
    }

    /// Take up the seeder's part of a restart state.
    pub fn restore(&mut self, s: &crate::coupling::state::CouplerState) {
        self.peak = s.seeding_peak;
        self.attempts = s.seeding_attempts;
        self.seeded_total = s.seeded_total;
        self.gamma_total = s.seeded_gamma;
        self.first_last = s.seeding_first_last;
    }
}

/// The cells read by a seeder with candidate centres (x, y) (those from `second_start` on
/// on the second line): the `config.neighbours` nearest cell centres of each, sorted and
/// without repeats. A centre farther than its nearest cell's size from that cell's centre
/// is outside the mesh: an error naming it.
fn nearest_cells(
    config: &SeedingConfig,
    x: &[f64],
    y: &[f64],
    second_start: usize,
    cells_x: &[f64],
    cells_y: &[f64],
    cell_size: &[f64],
) -> Result<Vec<usize>> {
    validate_targets(cells_x, cells_y)?;
    if cells_x.is_empty() {
        return Err(VpmError::InvalidOption {
            name: "seeding line",
            value: format!("{:?}", config.line),
            reason: "the mesh has no cells".into(),
        });
    }
    let all: RTree<GeomWithData<[f64; 2], u32>> = RTree::bulk_load(
        cells_x
            .iter()
            .zip(cells_y)
            .enumerate()
            .map(|(i, (&cx, &cy))| GeomWithData::new([cx, cy], u32::try_from(i).expect("more than u32::MAX cells")))
            .collect(),
    );
    let mut band = Vec::with_capacity(x.len() * config.neighbours);
    for (k, (&px, &py)) in x.iter().zip(y).enumerate() {
        let mut near = all.nearest_neighbor_iter(&[px, py]).take(config.neighbours).peekable();
        let first = near.peek().expect("a non-empty tree has a nearest point");
        let [cx, cy] = *first.geom();
        let (d, size) = ((px - cx).hypot(py - cy), cell_size[first.data as usize]);
        if d > size || d.is_nan() {
            let (name, line, k) = match config.second_line {
                Some(l2) if k >= second_start => ("seeding second_line", l2, k - second_start),
                _ => ("seeding line", config.line, k),
            };
            return Err(VpmError::InvalidOption {
                name,
                value: format!("{line:?}"),
                reason: format!(
                    "its point {k} at ({px:.6}, {py:.6}) is outside the mesh (nearest cell centre {d:.3e} m away, \
                     cell size {size:.3e} m)"
                ),
            });
        }
        band.extend(near.map(|p| p.data as usize));
    }
    band.sort_unstable();
    band.dedup();
    Ok(band)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vortices::lamb_oseen_vorticity;
    use crate::lagrangian::vorticity::vorticity_at;
    use std::f64::consts::PI;

    /// A uniform Cartesian "mesh" of cell centres over [x0, x1] × [y0, y1], spacing d.
    fn grid(x0: f64, x1: f64, y0: f64, y1: f64, d: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (nx, ny) = (((x1 - x0) / d).round() as usize, ((y1 - y0) / d).round() as usize);
        let mut cx = Vec::with_capacity(nx * ny);
        let mut cy = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                cx.push(x0 + (i as f64 + 0.5) * d);
                cy.push(y0 + (j as f64 + 0.5) * d);
            }
        }
        let n = cx.len();
        (cx, cy, vec![d; n])
    }

    fn config(line: [[f64; 2]; 2]) -> SeedingConfig {
        let text = format!("[particles]\nspacing = 0.02\noverlap = 0.5\n[seeding]\nline = {line:?}\n");
        crate::coupling::config::CouplingConfig::from_toml_str(&text, std::path::Path::new("t.toml"))
            .unwrap()
            .seeding
            .unwrap()
    }

    /// The seeder's particles reproduce a known field at their centres, read from a mesh
    /// (cell centres twice as coarse as the particles, IDW p = 7 over 8 cells): a Lamb–Oseen
    /// core cut through its centre, and a Gaussian shear layer crossed by the line.
    #[test]
    fn seeder_reproduces_lamb_oseen_and_a_shear_layer_at_the_centres() {
        let (h, sigma) = (0.02, 0.04);
        // The line x = 0 runs along cell faces, midway between two columns of centres, so
        // the IDW averages ω at x = ±d/2: the error is that of the mesh's sampling, set
        // by d/r_c (r_c = 0.1, δ = 0.1 here).
        let lamb_oseen = |x: f64, y: f64| lamb_oseen_vorticity(0.5, 0.01, x * x + y * y);
        // ΔU = 1 across a layer of thickness δ = 0.1: ω = ΔU/(√π δ) e^(−y²/δ²)
        let shear = |_x: f64, y: f64| (-(y * y) / 0.01).exp() / (PI.sqrt() * 0.1);
        type Case<'a> = (&'a str, &'a dyn Fn(f64, f64) -> f64, f64, f64);
        let cases: [Case; 4] = [
            // Measured: 1.0e-2, 2.8e-4 (cells = particle spacing), 5.1e-2, 1.3e-2 (twice it)
            ("Lamb-Oseen, cells 0.02", &lamb_oseen, 0.02, 0.015),
            ("shear layer, cells 0.02", &shear, 0.02, 1e-3),
            ("Lamb-Oseen, cells 0.04", &lamb_oseen, 0.04, 0.06),
            ("shear layer, cells 0.04", &shear, 0.04, 0.02),
        ];
        for (name, omega, d, limit) in cases {
            let (cx, cy, size) = grid(-1.0, 1.0, -1.0, 1.0, d);
            let mut sd = Seeder::new(config([[0.0, -0.5], [0.0, 0.5]]), h, sigma, &cx, &cy, &size).unwrap();
            let band: Vec<f64> = sd.band().iter().map(|&i| omega(cx[i], cy[i])).collect();
            // Only the cells next to the line are read.
            assert!(sd.band().len() < 8 * 50 && sd.band().len() < cx.len() / 10, "{name}: band {}", sd.band().len());
            let p = sd.seed(&band).unwrap();
            assert_eq!(p.len(), 50, "{name}: every point carries vorticity");
            let back = vorticity_at(&p, &p.x, &p.y, 1e-12).unwrap();
            let peak = omega(0.0, 0.0);
            let worst =
                p.x.iter().zip(&p.y).zip(&back).map(|((&x, &y), b)| (b - omega(x, y)).abs() / peak).fold(0.0, f64::max);
            assert!(worst < limit, "{name}: particle field off by {worst:.3e} of the peak at the centres");
            println!("{name}: {:.3e} of the peak", worst);
        }
    }

    /// Conditional seeding: nothing where the line meets no vorticity; once the vortex has
    /// passed (ω on the line below the relative threshold of the peak seen), nothing either;
    /// where it crosses, only the run above the threshold and its margin.
    #[test]
    fn conditional_seeding_follows_the_vorticity() {
        let (h, sigma) = (0.02, 0.04);
        let (cx, cy, size) = grid(-1.0, 1.0, -1.0, 1.0, 0.04);
        let mut cfg = config([[0.0, -0.5], [0.0, 0.5]]);
        cfg.relative_threshold = 0.05;
        let mut sd = Seeder::new(cfg, h, sigma, &cx, &cy, &size).unwrap();
        let zero = vec![0.0; sd.band().len()];
        assert_eq!(sd.seed(&zero).unwrap().len(), 0, "no vorticity, no particles");
        // A core at (0, 0.2): |ω| ≥ 5% of its peak within r ≤ 0.173 (r_c √ln 20)
        let band = sd.band().to_vec();
        let at = |yc: f64, scale: f64| -> Vec<f64> {
            band.iter()
                .map(|&i| scale * lamb_oseen_vorticity(0.5, 0.01, cx[i].powi(2) + (cy[i] - yc).powi(2)))
                .collect()
        };
        let w = at(0.2, 1.0);
        let p = sd.seed(&w).unwrap();
        let (lo, hi) = p.y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
        assert!(p.len() > 10 && p.len() < 25, "{} particles", p.len());
        assert!(lo > 0.2 - 0.173 - 3.0 * h && hi < 0.2 + 0.173 + 3.0 * h, "seeded from {lo} to {hi}");
        // The vortex has passed: 2% of the peak left on the line, below the 5%.
        let w = at(0.2, 0.02);
        assert_eq!(sd.seed(&w).unwrap().len(), 0, "below the relative threshold");
        let (attempts, last, total, _) = sd.counts();
        assert_eq!((attempts, last), (3, 0));
        assert_eq!(total, p.len());
    }

    /// A second line seeds, with the first line's thresholds and on its own runs, what the
    /// mesh holds there, but only for ⌈(d + 4σ)/h⌉ attempts after the first line last
    /// seeded (d = 0.1, σ = 0.04, h = 0.02: 13); a second line not parallel to the first,
    /// or on it, is an error.
    #[test]
    fn a_second_line_seeds_what_the_first_has_left_while_it_can_arrive() {
        let (h, sigma) = (0.02, 0.04);
        let (cx, cy, size) = grid(-1.0, 1.0, -1.0, 1.0, 0.04);
        let mut cfg = config([[0.0, -0.5], [0.0, 0.5]]);
        cfg.absolute_threshold = 0.1;
        cfg.second_line = Some([[0.1, -0.5], [0.1, 0.5]]);
        let mut sd = Seeder::new(cfg, h, sigma, &cx, &cy, &size).unwrap();
        let (px, _) = sd.line_points();
        assert_eq!((px.len(), px.iter().filter(|&&x| x == 0.1).count()), (100, 50));
        let band = sd.band().to_vec();
        // ω = 1 on the cells at x > 0.05 (the second line), `first` on those at x < 0.05
        let field = |first: f64| -> Vec<f64> { band.iter().map(|&i| if cx[i] > 0.05 { 1.0 } else { first }).collect() };
        // before the first line has seeded, the second does not
        assert_eq!(sd.seed(&field(0.0)).unwrap().len(), 0, "second line before the first");
        // both seed, each line a run of its own: 50 particles on each
        let p = sd.seed(&field(1.0)).unwrap();
        assert_eq!(p.len(), 100);
        assert_eq!(p.x.iter().filter(|&&x| x == 0.1).count(), 50);
        let g2: f64 = p.x.iter().zip(&p.gamma).filter(|(&x, _)| x == 0.1).map(|(_, g)| g).sum();
        let g1: f64 = p.x.iter().zip(&p.gamma).filter(|(&x, _)| x == 0.0).map(|(_, g)| g).sum();
        assert!((g1 - g2).abs() < 1e-12 * g1.abs(), "the same field gives the same strengths: {g1} {g2}");
        // the first line sees nothing from now on: the second seeds for 13 more attempts
        let counts: Vec<usize> = (0..16).map(|_| sd.seed(&field(0.0)).unwrap().len()).collect();
        assert_eq!(counts, [vec![50; 13], vec![0; 3]].concat(), "{counts:?}");
        // and again once the first line seeds again
        assert_eq!(sd.seed(&field(1.0)).unwrap().len(), 100);
        // the window survives a restart
        let mut state = crate::coupling::state::CouplerState::default();
        sd.save(&mut state);
        let mut again = Seeder::new(cfg, h, sigma, &cx, &cy, &size).unwrap();
        again.restore(&state);
        let a: Vec<usize> = (0..15).map(|_| sd.seed(&field(0.0)).unwrap().len()).collect();
        let b: Vec<usize> = (0..15).map(|_| again.seed(&field(0.0)).unwrap().len()).collect();
        assert_eq!(a, b);
        // not parallel, or on the first line: an error
        for l2 in [[[0.1, -0.5], [0.2, 0.5]], [[0.0, -0.4], [0.0, 0.4]]] {
            let bad = SeedingConfig { second_line: Some(l2), ..cfg };
            let err = Seeder::new(bad, h, sigma, &cx, &cy, &size).unwrap_err().to_string();
            assert!(err.contains("second_line") && err.contains("parallel"), "{err}");
        }
    }

    #[test]
    fn a_seeding_line_outside_the_mesh_is_an_error_naming_the_point() {
        let (cx, cy, size) = grid(-1.0, 1.0, -1.0, 1.0, 0.04);
        let err = Seeder::new(config([[0.0, 0.5], [0.0, 1.5]]), 0.02, 0.04, &cx, &cy, &size).unwrap_err().to_string();
        assert!(err.contains("outside the mesh") && err.contains("point 26 at (0.000000, 1.030000)"), "{err}");
        let cfg = config([[0.0, -0.5], [0.0, 0.5]]);
        let sd = Seeder::new(SeedingConfig { u_ref: Some(1.0), ..cfg }, 0.02, 0.04, &cx, &cy, &size).unwrap();
        assert!(sd.check_dt(0.02, 0.02).is_ok());
        let err = sd.check_dt(0.02, 0.01).unwrap_err().to_string();
        assert!(err.contains("Eq. 26"), "{err}");
        // Seeding every other step: h covers two steps
        let sd2 =
            Seeder::new(SeedingConfig { u_ref: Some(1.0), every: 2, ..cfg }, 0.02, 0.04, &cx, &cy, &size).unwrap();
        assert!(sd2.check_dt(0.02, 0.01).is_ok());
        assert!(sd2.check_dt(0.02, 0.02).is_err());
    }
}
