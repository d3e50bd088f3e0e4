//! The particles' step with ũ from the mesh, and their vorticity at points.
//!
//! During the RK4 stages Rust asks the C++ side for ũ at the stage positions through the
//! [`MeshSampler`] the caller passes (a C++ object declared in [`crate::bridge`]); a point
//! outside the mesh takes the free stream, and after the step the particles outside are
//! removed.

use crate::bridge::{MeshSampler, Sampler};
use crate::error::{check_lengths, guard, usage, Error, Failure};
use crate::solver::Solver;
use rust_vpm::{ExternalVelocity, VpmError};
use std::pin::Pin;
use std::sync::Mutex;

/// ũ from the mesh, with the free stream where a point is outside the mesh.
struct MeshVelocity<S> {
    /// Behind a lock: the stepper needs `Sync`; its calls never overlap.
    sampler: Mutex<S>,
    free_stream: Option<(f64, f64)>,
    /// The first failure; the step is then rejected.
    failure: Mutex<Option<String>>,
}

impl<S: Sampler> MeshVelocity<S> {
    fn new(sampler: S, free_stream: Option<(f64, f64)>) -> Self {
        MeshVelocity { sampler: Mutex::new(sampler), free_stream, failure: Mutex::new(None) }
    }

    /// Sample at the points; returns the inside flags.
    fn sample(&self, x: &[f64], y: &[f64], u: &mut [f64], v: &mut [f64]) -> Vec<u8> {
        let mut inside = vec![0u8; x.len()];
        let mut sampler = self.sampler.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(m) = sampler.sample(x, y, u, v, &mut inside) {
            self.fail(m);
        }
        inside
    }

    fn fail(&self, msg: String) {
        let mut f = self.failure.lock().unwrap_or_else(|e| e.into_inner());
        f.get_or_insert(msg);
    }

    /// The first failure so far, if any (taken).
    fn failed(&self) -> Option<String> {
        self.failure.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}

impl<S: Sampler> ExternalVelocity for MeshVelocity<S> {
    fn velocity(&self, x: &[f64], y: &[f64], _t: f64, u: &mut [f64], v: &mut [f64]) {
        let inside = self.sample(x, y, u, v);
        for k in 0..x.len() {
            if inside[k] == 0 {
                match self.free_stream {
                    Some((fu, fv)) => (u[k], v[k]) = (fu, fv),
                    None => {
                        self.fail(format!(
                            "particle {k} is outside the mesh at ({:.6}, {:.6}) during an RK4 stage and \
                             vpmProperties.toml has no [free_stream] to give it",
                            x[k], y[k]
                        ));
                        (u[k], v[k]) = (f64::NAN, f64::NAN);
                    }
                }
            }
        }
    }
}

impl Solver {
    /// `bridge::advance`: the step with ũ from the C++ mesh sampler.
    pub fn advance(&mut self, t: f64, dt: f64, sampler: Pin<&mut MeshSampler>) -> Result<(), Error> {
        self.advance_with(t, dt, sampler)
    }

    /// The step with ũ from any [`Sampler`].
    pub fn advance_with(&mut self, t: f64, dt: f64, sampler: impl Sampler) -> Result<(), Error> {
        guard("advance", || {
            let mesh = MeshVelocity::new(sampler, self.coupler.config().free_stream.map(|f| (f.u, f.v)));
            let before = self.coupler.particles().clone();
            let stepped = self.coupler.advance(t, dt, &mesh);
            if let Some(m) = mesh.failed() {
                self.coupler.set_particles(before)?;
                return Err(usage(m));
            }
            stepped?;
            // A particle that went non-finite stops the run here, named, with the particles
            // of the start of the step kept
            if let Err(e) = self.coupler.particles().validate() {
                let at = match &e {
                    VpmError::InvalidParticle { index, .. } if *index < before.len() => format!(
                        " (it was at ({}, {}) with gamma {} at t = {t})",
                        before.x[*index], before.y[*index], before.gamma[*index]
                    ),
                    _ => String::new(),
                };
                self.coupler.set_particles(before)?;
                return Err(usage(format!("the particle step from t = {t} went wrong: {e}{at}")));
            }
            self.remove_leavers(&mesh, before)
        })
    }

    /// After the step: remove the particles the sampler finds outside the mesh, and take
    /// the rates at t + dt, for ∂û/∂t by the chain rule (Eqs. 20–22). On a sampler failure
    /// the particles of the start of the step (`before`) come back.
    fn remove_leavers<S: Sampler>(
        &mut self,
        mesh: &MeshVelocity<S>,
        before: rust_vpm::Particles,
    ) -> Result<(), Failure> {
        let p = self.coupler.particles();
        let n = p.len();
        let (mut u, mut v) = (vec![0.0; n], vec![0.0; n]);
        let inside = mesh.sample(&p.x, &p.y, &mut u, &mut v);
        if let Some(m) = mesh.failed() {
            self.coupler.set_particles(before)?;
            return Err(usage(m));
        }
        let keep: Vec<bool> = inside.iter().map(|&f| f != 0).collect();
        self.coupler.remove(&keep)?;
        let kept = |w: &[f64]| w.iter().zip(&keep).filter(|(_, &k)| k).map(|(x, _)| *x).collect::<Vec<f64>>();
        Ok(self.coupler.update_rates(&kept(&u), &kept(&v))?)
    }

    /// ω̂ (1/s) of the particles at the points (x, y) (Eqs. 4–6).
    pub fn vorticity_at(&self, x: &[f64], y: &[f64], omega: &mut [f64]) -> Result<(), Error> {
        guard("vorticity_at", || {
            check_lengths(x.len(), &[("y", y.len()), ("omega", omega.len())])?;
            let tol = self.coupler.config().fmm.tol;
            omega.copy_from_slice(&rust_vpm::vorticity_at(self.coupler.particles(), x, y, tol)?);
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::bridge::Sampler;
    use crate::testing::{solver_from, VORTEX};

    /// ũ = (1, 0) on a "mesh" that ends at x = 0.5.
    struct Uniform;

    impl Sampler for Uniform {
        fn sample(
            &mut self,
            x: &[f64],
            _y: &[f64],
            u: &mut [f64],
            v: &mut [f64],
            inside: &mut [u8],
        ) -> Result<(), String> {
            u.fill(1.0);
            v.fill(0.0);
            for (k, f) in inside.iter_mut().enumerate() {
                *f = u8::from(x[k] < 0.5);
            }
            Ok(())
        }
    }

    struct Failing;

    impl Sampler for Failing {
        fn sample(&mut self, _: &[f64], _: &[f64], _: &mut [f64], _: &mut [f64], _: &mut [u8]) -> Result<(), String> {
            Err("the mesh velocity sampler failed: no mesh".into())
        }
    }

    /// Particles carried past the "mesh" edge x = 0.5 by ũ = (1, 0) are removed and counted
    /// (remeshing off, so that the count is the seeded one minus the removed).
    #[test]
    fn advance_moves_with_the_sampled_velocity_and_removes_leavers() {
        let (mut s, _dir) = solver_from(&format!("{VORTEX}[remesh]\nrotation = 0\n"));
        let n0 = s.particle_count();
        for k in 0..20 {
            s.advance_with(0.02 * k as f64, 0.02, Uniform).unwrap();
        }
        let (n, gone) = (s.particle_count(), s.removed_count());
        assert!(gone > 0 && n + gone == n0, "{n} + {gone} != {n0}");
        assert!(s.coupler.particles().x.iter().all(|&x| x < 0.5));
    }

    /// A sampler's failure stops the step, named, with the particles where they were.
    #[test]
    fn a_failing_sampler_leaves_the_particles_at_t() {
        let (mut s, _dir) = solver_from(VORTEX);
        let x0 = s.coupler.particles().x.clone();
        let e = s.advance_with(0.0, 0.01, Failing).unwrap_err().to_string();
        assert_eq!(e, "advance: the mesh velocity sampler failed: no mesh");
        assert_eq!(s.coupler.particles().x, x0);
    }

    #[test]
    fn nan_input_is_an_error_not_a_panic() {
        let (s, _dir) = solver_from(VORTEX);
        let mut omega = [0.0; 2];
        let e = s.vorticity_at(&[0.1, f64::NAN], &[0.0, 0.0], &mut omega).unwrap_err().to_string();
        assert!(e.starts_with("vorticity_at: ") && e.contains("target 1"), "{e}");
        let e = s.vorticity_at(&[0.1, 0.2], &[0.0], &mut omega).unwrap_err().to_string();
        assert!(e.contains('y'), "{e}");
        s.vorticity_at(&[0.0, 0.05], &[0.0, 0.0], &mut omega).unwrap();
        assert!(omega[0] > omega[1] && omega[1] > 0.0, "{omega:?}");
    }
}
