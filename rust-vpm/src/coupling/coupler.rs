//! The particle side of a coupled split-velocity solver: the particles, their motion with
//! the total local velocity (Eq. 7 with u_ext = ũ from the mesh), PSE diffusion with the
//! CFD's viscosity (Eq. 8), remeshing onto the seeding lattice
//! ([`crate::lagrangian::remesh`]), and the removal of particles that leave the mesh.
//!
//! The CFD code owns time: it calls [`Coupler::advance`] once per time step with a sampler
//! of ũ, then evaluates û and the sources at its points ([`crate::coupling::sources`]).

use crate::coupling::config::CouplingConfig;
use crate::coupling::dip;
use crate::coupling::sources::ParticleRates;
use crate::coupling::state::CouplerState;
use crate::coupling::substeps::SubstepReport;
use crate::error::{Result, VpmError};
use crate::lagrangian::diffusion::Diffusion;
use crate::lagrangian::integrate::{ExternalVelocity, Stepper};
use crate::lagrangian::remesh::{spin_rate, Lattice, Schedule};
use crate::lagrangian::vortices::{seed_vortices, Core};
use crate::particles::Particles;
use crate::velocity::evaluate::induce_self;
use crate::velocity::options::EvalOptions;

/// Particles of a coupled solver and how they move.
#[derive(Debug, Clone)]
pub struct Coupler {
    config: CouplingConfig,
    particles: Particles,
    stepper: Stepper,
    /// The seeding lattice and when to remesh onto it.
    lattice: Lattice,
    schedule: Schedule,
    remeshes: usize,
    /// Particles removed because they left the mesh, in total.
    removed: usize,
    /// dx/dt, dy/dt (m/s) and dΓ/dt (m²/s²) of every particle at the current state, once
    /// known ([`Coupler::update_rates`]).
    rates: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// û_p (m/s) at the current state, from the same call: the next RK4 step's first stage.
    own: Option<(Vec<f64>, Vec<f64>)>,
    /// The particle steps of the last advance.
    substeps: SubstepReport,
}

impl Coupler {
    /// Seed the configured vortices (their cores represented exactly, see [`Core::Exact`],
    /// and, for a compressible solver (`dips`), carrying their enthalpy dips,
    /// [`dip::seed_vortex_dips`], whose quadrature per particle an incompressible run would
    /// pay for nothing) for a run with laminar viscosity `nu` (m²/s) lasting `duration`
    /// (s), which widens the seeding radius for viscous spreading.
    pub fn new(config: CouplingConfig, nu: f64, duration: f64, dips: bool) -> Result<Self> {
        if !(nu.is_finite() && nu >= 0.0) {
            return Err(VpmError::InvalidOption {
                name: "nu",
                value: nu.to_string(),
                reason: "must be finite and >= 0".into(),
            });
        }
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(VpmError::InvalidOption {
                name: "duration",
                value: duration.to_string(),
                reason: "must be finite and >= 0".into(),
            });
        }
        let (h, sigma) = (config.particles.spacing, config.particles.sigma());
        let diffuse = config.diffusion.enabled && nu > 0.0;
        let spread2 = if diffuse { 4.0 * nu * duration } else { 0.0 };
        let mut particles = seed_vortices(&config.vortices, h, sigma, spread2, Core::Exact)?.particles;
        if dips {
            dip::seed_vortex_dips(&mut particles, &config.vortices, h, sigma, spread2)?;
        }
        let diffusion = if diffuse { Some(Diffusion::for_lattice(nu, h, sigma)?) } else { None };
        // Diffusion is slow beside convection here (νΔt/σ² ≪ 1): one PSE rate per step.
        let stepper = Stepper::new(config.fmm.eval_options(), diffusion)?.with_diffusion_every_stage(false);
        // The lattice of the first vortex (all are seeded on lattices of spacing h).
        // (or, in a scene that only seeds, the seeding line's first end)
        let origin = match (config.vortices.first(), &config.seeding) {
            (Some(v), _) => (v.x, v.y),
            (None, Some(sd)) => (sd.line[0][0], sd.line[0][1]),
            (None, None) => (0.0, 0.0),
        };
        let lattice = Lattice { origin, h, sigma, drop_below: config.remesh.drop_below };
        let schedule = Schedule::new(config.remesh.rotation);
        Ok(Coupler {
            config,
            particles,
            stepper,
            lattice,
            schedule,
            remeshes: 0,
            removed: 0,
            rates: None,
            own: None,
            substeps: SubstepReport::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &CouplingConfig {
        &self.config
    }

    /// The particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Replace all particles (a restart).
    pub fn set_particles(&mut self, p: Particles) -> Result<()> {
        p.validate()?;
        self.particles = p;
        self.rates = None;
        self.own = None;
        Ok(())
    }

    /// Append particles (validated first; on error nothing is added).
    pub fn add_particles(&mut self, p: &Particles) -> Result<()> {
        p.validate()?;
        self.rates = None;
        self.own = None;
        self.particles.extend(p);
        Ok(())
    }

    /// Options for evaluations of the particle field at CFD points.
    pub fn eval_options(&self, gradient: bool) -> EvalOptions {
        EvalOptions { gradient, ..self.config.fmm.eval_options() }
    }

    /// PSE, if active.
    pub fn diffusion(&self) -> Option<&Diffusion> {
        self.stepper.diffusion()
    }

    /// Advance the particles from `t` to `t + dt` (s) by RK4 (Eq. 7) with PSE (Eq. 8),
    /// moving with û_p plus `u_tilde`, the CFD's remaining velocity; then remesh if due.
    pub fn advance(&mut self, t: f64, dt: f64, u_tilde: &dyn ExternalVelocity) -> Result<()> {
        if let Some(d) = self.stepper.diffusion() {
            if dt > d.max_stable_dt() {
                return Err(VpmError::InvalidOption {
                    name: "dt",
                    value: dt.to_string(),
                    reason: format!(
                        "PSE diffusion with ν = {} and ε = √2σ = {:.4e} is stable only for dt <= {:.4e}",
                        d.nu,
                        d.epsilon,
                        d.max_stable_dt()
                    ),
                });
            }
        }
        // As many particle steps as the fastest core's rotation asks ([`substeps`]), all
        // with ũ of the CFD step's start.
        let spin = spin_rate(&self.particles, self.config.fmm.tol)?;
        let (n, limited) = self.config.substeps.count(spin, dt);
        let h = dt / n as f64;
        self.substeps = SubstepReport { count: n, rotation: spin * h, limited };
        // More than a turn in one particle step is no integration at all: the particles
        // scatter, and each remesh multiplies them (the solver warns below this)
        if limited && spin * h > 2.0 * std::f64::consts::PI {
            return Err(VpmError::InvalidOption {
                name: "substeps",
                value: format!("{:.3e} rad in each of {n} particle steps", spin * h),
                reason: format!(
                    "the fastest core turns more than once in a particle step even with [substeps] max_count = {n}: raise max_count or shorten the time step (dt = {dt:e} s)"
                ),
            });
        }
        // The state has not changed since update_rates, if that came last: reuse its û_p
        // and Γ̇ as the first RK4 stage.
        let (rates, own) = (self.rates.take(), self.own.take());
        for k in 0..n {
            let first = match (&rates, &own, k) {
                (Some((_, _, dg)), Some((u, v)), 0) => Some((u.as_slice(), v.as_slice(), dg.as_slice())),
                _ => None,
            };
            self.stepper.step_with_first_stage(&mut self.particles, t + k as f64 * h, h, u_tilde, first)?;
            if self.schedule.after_step(&self.particles, h, self.config.fmm.tol)? {
                self.particles = self.lattice.remesh(&self.particles)?;
                self.remeshes += 1;
            }
        }
        Ok(())
    }

    /// The particle steps of the last [`Coupler::advance`].
    pub fn substeps(&self) -> SubstepReport {
        self.substeps
    }

    /// Remeshes so far.
    pub fn remeshes(&self) -> usize {
        self.remeshes
    }

    /// The restart state (the seeder's part is filled in by its owner).
    pub fn state(&self) -> CouplerState {
        CouplerState {
            turned: self.schedule.turned,
            remeshes: self.remeshes,
            removed: self.removed,
            ..Default::default()
        }
    }

    /// Take up a restart state.
    pub fn set_state(&mut self, s: &CouplerState) -> Result<()> {
        if !(s.turned.is_finite() && s.turned >= 0.0) {
            return Err(VpmError::InvalidOption {
                name: "restart state turned",
                value: s.turned.to_string(),
                reason: "must be finite and >= 0".into(),
            });
        }
        self.schedule.turned = s.turned;
        self.remeshes = s.remeshes;
        self.removed = s.removed;
        Ok(())
    }

    /// Compute the particles' rates at the current state: dx/dt = û_p + `u_tilde` (Eq. 21;
    /// `u_tilde` is ũ at each particle) and dΓ/dt by PSE (Eq. 8).
    pub fn update_rates(&mut self, u_tilde: &[f64], v_tilde: &[f64]) -> Result<()> {
        let n = self.particles.len();
        for (what, len) in [("u_tilde at particles", u_tilde.len()), ("v_tilde at particles", v_tilde.len())] {
            if len != n {
                return Err(VpmError::LengthMismatch { what, got: len, expected: n });
            }
        }
        let own = induce_self(&self.particles, &self.eval_options(false))?.induced;
        let u = (0..n).map(|i| own.u[i] + u_tilde[i]).collect();
        let v = (0..n).map(|i| own.v[i] + v_tilde[i]).collect();
        let mut dgamma = vec![0.0; n];
        if let Some(d) = self.stepper.diffusion() {
            d.rate(&self.particles, &mut dgamma)?;
        }
        self.rates = Some((u, v, dgamma));
        self.own = Some((own.u, own.v));
        Ok(())
    }

    /// The rates of [`Coupler::update_rates`], if current.
    pub fn rates(&self) -> Option<ParticleRates<'_>> {
        self.rates.as_ref().map(|(u, v, dgamma)| ParticleRates { u, v, dgamma })
    }

    /// Remove the particles whose `keep` flag is false (they left the mesh); returns how
    /// many went.
    pub fn remove(&mut self, keep: &[bool]) -> Result<usize> {
        let n = self.particles.len();
        if keep.len() != n {
            return Err(VpmError::LengthMismatch { what: "keep flags", got: keep.len(), expected: n });
        }
        let p = &mut self.particles;
        let mut k = 0;
        for i in 0..n {
            if keep[i] {
                p.x[k] = p.x[i];
                p.y[k] = p.y[i];
                p.gamma[k] = p.gamma[i];
                p.sigma[k] = p.sigma[i];
                p.h_dip[k] = p.h_dip[i];
                k += 1;
            }
        }
        for col in [&mut p.x, &mut p.y, &mut p.gamma, &mut p.sigma, &mut p.h_dip] {
            col.truncate(k);
        }
        if k < n {
            self.rates = None;
            self.own = None;
        }
        self.removed += n - k;
        Ok(n - k)
    }

    /// Particles removed so far.
    pub fn removed_total(&self) -> usize {
        self.removed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::integrate::FreeStream;
    use crate::lagrangian::vortices::{lamb_oseen_velocity, VortexKind};
    use crate::velocity::direct::{direct_sum, Sources};
    use crate::velocity::evaluate::induce;
    use std::f64::consts::PI;
    use std::path::Path;

    const CASE: &str = "[particles]\nspacing = 0.02\noverlap = 1.0\n[fmm]\ntol = 1e-8\n[free_stream]\nu = 1.0\n\
                        [[vortex]]\nkind = \"lamb-oseen\"\nx = 0.0\ny = 0.0\ngamma = 0.5\ncore_radius = 0.1\n";

    /// The seeded particle field is the Lamb–Oseen vortex itself (core not blurred by σ).
    #[test]
    fn seeded_velocity_is_the_exact_vortex() {
        let cfg = CouplingConfig::from_toml_str(CASE, Path::new("vpmProperties.toml")).unwrap();
        let c = Coupler::new(cfg, 1e-4, 0.0, true).unwrap();
        let xs: Vec<f64> = (0..60).map(|k| 0.005 + 0.01 * k as f64).collect();
        let ys = vec![0.0; xs.len()];
        let ind = induce(c.particles(), &xs, &ys, &c.eval_options(false)).unwrap().induced;
        let peak = 0.5 / (2.0 * std::f64::consts::PI * 0.1) * 0.638;
        let worst = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| (ind.v[i] - lamb_oseen_velocity(0.5, 0.01, x, 0.0).1).abs() / peak)
            .fold(0.0, f64::max);
        assert!(worst < 1e-4, "particle velocity differs from Lamb–Oseen by {worst:.2e} of the peak");
    }

    #[test]
    fn no_vortices_means_no_particles_and_defaults_apply() {
        let cfg = CouplingConfig::from_toml_str("[particles]\nspacing = 0.01\n", Path::new("p.toml")).unwrap();
        assert_eq!(cfg.particles.sigma(), 0.01);
        assert!(cfg.diffusion.enabled);
        let c = Coupler::new(cfg, 1e-3, 1.0, true).unwrap();
        assert!(c.particles().is_empty());
    }

    #[test]
    fn unknown_keys_and_bad_cores_are_located() {
        let e = CouplingConfig::from_toml_str("[particles]\nspacing = 0.01\nsigmaa = 2\n", Path::new("p.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("p.toml:3:1:") && e.contains("did you mean `sigma`"), "{e}");
        let cfg =
            CouplingConfig::from_toml_str(&CASE.replace("core_radius = 0.1", "core_radius = 0.02"), Path::new("p"))
                .unwrap();
        let e = Coupler::new(cfg, 0.0, 0.0, true).unwrap_err().to_string();
        assert!(e.contains("needs σ < r_c/√2"), "{e}");
        // A tabulated core whose radii go back: the file's line of the profile, the entry
        let table = "[particles]\nspacing = 0.03\noverlap = 1.0\n[[vortex]]\nkind = \"table\"\nx = 0.0\ny = 0.0\n\
                     [vortex.profile]\nr = [0.0, 0.1, 0.3, 0.2, 0.6]\nu_theta = [0.0, 0.5, 0.3, 0.4, 0.13]\n";
        let e = CouplingConfig::from_toml_str(table, Path::new("p.toml")).unwrap_err().to_string();
        assert!(e.starts_with("p.toml:8:") && e.contains("r[3] = 0.2 after r[2] = 0.3"), "{e}");
    }

    /// A core turning ~8 rad in one CFD step (Γ 15, r_c 0.1, Δt 1/30, the convected-vortex
    /// scene's step for a vortex 30× its own): the default sub-steps ([`crate::coupling::substeps`])
    /// bring the particles within 1% of r_c of a run converged in the sub-step (0.05 rad),
    /// where two RK4 steps of 4 rad (max_count = 2, reported as limited) put them tens of
    /// percent off, and one step of 8 rad (more than a turn) is an error.
    #[test]
    fn substeps_keep_a_fast_core_accurate() {
        let text = CASE
            .replace("spacing = 0.02", "spacing = 0.03")
            .replace("gamma = 0.5", "gamma = 15.0")
            .replace("[free_stream]", "[remesh]\nrotation = 0.0\n[free_stream]");
        let try_run = |extra: &str| {
            let cfg = CouplingConfig::from_toml_str(&format!("{text}{extra}"), Path::new("p")).unwrap();
            let mut c = Coupler::new(cfg, 0.0, 0.0, false).unwrap();
            c.advance(0.0, 1.0 / 30.0, &FreeStream { u: 0.0, v: 0.0 }).map(|_| (c.particles().clone(), c.substeps()))
        };
        let run = |extra: &str| try_run(extra).unwrap();
        let (reference, r) = run("[substeps]\nmax_rotation = 0.05\nmax_count = 4096\n");
        assert!(r.count > 100 && !r.limited, "{r:?}");
        let off = |p: &Particles| {
            let d = (0..p.len()).map(|i| (p.x[i] - reference.x[i]).hypot(p.y[i] - reference.y[i]));
            d.fold(0.0, f64::max) / 0.1
        };
        let (p, r) = run("");
        assert!(r.count >= 15 && r.rotation <= 0.5 && !r.limited, "{r:?}");
        let (p2, r2) = run("[substeps]\nmax_count = 2\n");
        assert!(r2.count == 2 && r2.limited && r2.rotation > 3.5, "{r2:?}");
        let (e, e2) = (off(&p), off(&p2));
        assert!(e < 0.01, "default sub-steps: {e:.2e} r_c from the converged positions");
        assert!(e2 > 0.1, "two steps of 4 rad: only {e2:.2e} r_c off");
        // more than a turn in a particle step is an error naming the key
        let err = try_run("[substeps]\nmax_count = 1\n").err().expect("8 rad in one step").to_string();
        assert!(err.contains("max_count = 1") && err.contains("turns more than once"), "{err}");
    }

    /// Convected by a uniform ũ the vortex moves at that speed; removal counts particles.
    #[test]
    fn particles_move_with_the_remaining_velocity_and_are_removed_outside() {
        let cfg = CouplingConfig::from_toml_str(CASE, Path::new("p")).unwrap();
        let mut c = Coupler::new(cfg, 0.0, 0.0, true).unwrap();
        let g0 = c.particles().total_circulation();
        let cx = |p: &Particles| p.x.iter().zip(&p.gamma).map(|(x, g)| x * g).sum::<f64>() / p.total_circulation();
        for k in 0..10 {
            c.advance(0.01 * k as f64, 0.01, &FreeStream { u: 1.0, v: 0.0 }).unwrap();
        }
        assert!((cx(c.particles()) - 0.1).abs() < 1e-10, "centroid at {}", cx(c.particles()));
        let keep: Vec<bool> = c.particles().x.iter().map(|&x| x < 0.1).collect();
        let gone = keep.iter().filter(|k| !**k).count();
        assert_eq!(c.remove(&keep).unwrap(), gone);
        assert_eq!(c.removed_total(), gone);
        assert!(c.particles().x.iter().all(|&x| x < 0.1));
        assert!(c.particles().total_circulation() < g0);
    }

    /// The blade–vortex-interaction case's particles (`cases/bvi-naca0012`, the file
    /// itself): seeded as the coupled solver seeds them (`seed_vortices`, `Core::Exact`,
    /// no viscous spread since μ = 0), their direct-sum velocity matches the analytic
    /// Scully profile u_θ = Γr/(2π(r² + r_c²)) within 2% of its peak Γ/(4π r_c) for
    /// r_c/2 ≤ r ≤ 5c, on rays at several angles to the lattice.
    #[test]
    fn scully_bvi_particles_match_the_analytic_profile() {
        let text = include_str!("../../../cases/bvi-naca0012/constant/vpmProperties.toml");
        let cfg = CouplingConfig::from_toml_str(text, Path::new("vpmProperties.toml")).unwrap();
        assert_eq!(cfg.vortices.len(), 1);
        let v = cfg.vortices[0].clone();
        assert_eq!(v.kind, VortexKind::Scully);
        let rc = v.core_radius.unwrap();
        let (h, sigma) = (cfg.particles.spacing, cfg.particles.sigma());
        let s = seed_vortices(&cfg.vortices, h, sigma, 0.0, Core::Exact).unwrap();
        let p = &s.particles;
        let src = Sources::from_particles(p);
        // Radii r_c/2 … 5 m (5c): uniform through the core, geometric outside.
        let mut radii: Vec<f64> = (0..=60).map(|k| rc * (0.5 + 1.5 * k as f64 / 60.0)).collect();
        radii.extend((1..=120).map(|k| 2.0 * rc * (5.0 / (2.0 * rc)).powf(k as f64 / 120.0)));
        let peak = v.gamma.abs() / (4.0 * PI * rc);
        let mut worst: f64 = 0.0;
        for angle in [0.0, 0.3, PI / 4.0, 1.2, 2.5] {
            let (c, sn) = (f64::cos(angle), f64::sin(angle));
            let tx: Vec<f64> = radii.iter().map(|r| v.x + r * c).collect();
            let ty: Vec<f64> = radii.iter().map(|r| v.y + r * sn).collect();
            let uv = direct_sum(&src, &tx, &ty, false);
            for (i, &r) in radii.iter().enumerate() {
                let ut = -uv[2 * i] * sn + uv[2 * i + 1] * c;
                let exact = v.gamma * r / (2.0 * PI * (r * r + rc * rc));
                worst = worst.max((ut - exact).abs() / peak);
            }
        }
        println!("{} particles, h = {h}, sigma = {sigma}: max |u_theta - exact| = {worst:.4} of the peak", p.len());
        // With the core seeded exactly (Core::Exact, Eq. 32): 0.45% at the case's 0.48 r_c
        // spacing (the first-order deblur gave 0.35% at 0.24 r_c, the blurred core 4.9%)
        assert!(worst <= 0.01, "Scully particle velocity off by {worst:.4} of the peak (> 1%)");
    }
}
