//! Time integration of the particle equations of motion with the classical fourth-order
//! Runge–Kutta method (the paper's choice, §II.B):
//!
//!   dx_i/dt = û_p(x_i) + u_ext(x_i, t)                         (Eq. 7)
//!   dΓ_i/dt = ν ∇²ω V   (by particle strength exchange)        (Eq. 8)
//!
//! Positions and strengths are one state vector advanced by the same four stages, so the
//! strength exchange sees the stage positions and the velocity sees the stage strengths:
//! the coupled system is integrated to fourth order in time, not split.
//!
//! RK4 preserves every linear invariant of the semi-discrete system exactly, so the total
//! circulation (PSE) and the linear impulse (antisymmetric Biot–Savart sum for equal cores)
//! drift only by round-off and summation error; quadratic ones such as the angular impulse
//! drift at O(Δt⁴).

use crate::config::{finite, Check, Seg::Key};
use crate::error::{Result, VpmError};
use crate::lagrangian::diffusion::Diffusion;
use crate::particles::Particles;
use crate::velocity::evaluate::induce_self;
use crate::velocity::options::EvalOptions;
use serde::Deserialize;

/// An externally imposed velocity field u_ext(x, t) (m/s) added to the particle-induced
/// velocity in Eq. 7 (a free stream, or the CFD velocity of a coupled solver).
pub trait ExternalVelocity: Sync {
    /// Write u_ext at the points (x_k, y_k) and time t (s) into `u`, `v` (same length as
    /// `x`), overwriting their contents.
    fn velocity(&self, x: &[f64], y: &[f64], t: f64, u: &mut [f64], v: &mut [f64]);
}

/// No external velocity: purely self-induced motion.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoExternal;

impl ExternalVelocity for NoExternal {
    fn velocity(&self, _x: &[f64], _y: &[f64], _t: f64, u: &mut [f64], v: &mut [f64]) {
        u.fill(0.0);
        v.fill(0.0);
    }
}

/// A uniform free stream (u, v) (m/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FreeStream {
    pub u: f64,
    pub v: f64,
}

impl ExternalVelocity for FreeStream {
    fn velocity(&self, _x: &[f64], _y: &[f64], _t: f64, u: &mut [f64], v: &mut [f64]) {
        u.fill(self.u);
        v.fill(self.v);
    }
}

/// Any pointwise function (x, y, t) ↦ (u, v) is an external velocity.
impl<F> ExternalVelocity for F
where
    F: Fn(f64, f64, f64) -> (f64, f64) + Sync,
{
    fn velocity(&self, x: &[f64], y: &[f64], t: f64, u: &mut [f64], v: &mut [f64]) {
        for k in 0..x.len() {
            (u[k], v[k]) = self(x[k], y[k], t);
        }
    }
}

/// `[free_stream]`: a uniform velocity added in Eq. 7.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeStreamConfig {
    /// x velocity (m/s).
    #[serde(default)]
    pub u: f64,
    /// y velocity (m/s).
    #[serde(default)]
    pub v: f64,
}

impl FreeStreamConfig {
    /// Range check of `[free_stream]`.
    pub(crate) fn check(&self) -> Check {
        finite(vec![Key("free_stream"), Key("u")], self.u)?;
        finite(vec![Key("free_stream"), Key("v")], self.v)
    }
}

/// Weights of the four RK4 stage derivatives in the final combination (× Δt/6).
const RK4_WEIGHTS: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
/// Where stage s + 1 is evaluated: y₀ + c_s Δt k_s, at time t + c_s Δt.
const RK4_NODES: [f64; 3] = [0.5, 0.5, 1.0];

/// RK4 stepper for positions and (with diffusion) strengths. Holds its stage buffers so
/// repeated steps do not allocate beyond what [`induce_self`] returns.
#[derive(Debug, Clone)]
pub struct Stepper {
    opts: EvalOptions,
    diffusion: Option<Diffusion>,
    /// Evaluate the PSE rate at every RK4 stage (true) or only at the first, holding it for
    /// the step (false: Lie splitting, convection by RK4 and diffusion by forward Euler).
    diffusion_every_stage: bool,
    steps_taken: usize,
    /// The stage state y₀ + c Δt k.
    stage: Particles,
    ext_u: Vec<f64>,
    ext_v: Vec<f64>,
    /// dΓ/dt of the current stage.
    dgamma: Vec<f64>,
    /// Σ_s w_s k_s for x, y and Γ.
    acc_x: Vec<f64>,
    acc_y: Vec<f64>,
    acc_g: Vec<f64>,
}

impl Stepper {
    /// A stepper evaluating û_p with `opts` (the gradient flag is ignored: Eq. 7 needs only
    /// the velocity) and, with `Some(diffusion)`, strengths by PSE. `None` costs nothing.
    pub fn new(opts: EvalOptions, diffusion: Option<Diffusion>) -> Result<Self> {
        opts.validate()?;
        Ok(Stepper {
            opts: EvalOptions { gradient: false, ..opts },
            diffusion,
            diffusion_every_stage: true,
            steps_taken: 0,
            stage: Particles::new(),
            ext_u: Vec::new(),
            ext_v: Vec::new(),
            dgamma: Vec::new(),
            acc_x: Vec::new(),
            acc_y: Vec::new(),
            acc_g: Vec::new(),
        })
    }

    /// With `false`, the PSE rate is evaluated once per step, at its start, and held over
    /// the RK4 stages: diffusion becomes first order in Δt (forward Euler, split from the
    /// convection). Worth it where diffusion is slow beside convection, νΔt/σ² ≪ 1, as in the
    /// coupled solvers (νΔt/σ² ≈ 4e-3 in the convected-vortex scene), where it saves three of
    /// the four PSE evaluations; the circulation is still conserved exactly.
    pub fn with_diffusion_every_stage(mut self, every: bool) -> Self {
        self.diffusion_every_stage = every;
        self
    }

    /// The evaluation options in use.
    pub fn options(&self) -> &EvalOptions {
        &self.opts
    }

    /// The diffusion model, if any.
    pub fn diffusion(&self) -> Option<&Diffusion> {
        self.diffusion.as_ref()
    }

    /// Number of steps completed; [`VpmError::Diverged`] reports this as its `step`.
    pub fn steps_taken(&self) -> usize {
        self.steps_taken
    }

    /// Advance `p` from time `t` (s) to `t + dt` with one RK4 step (4 velocity
    /// evaluations, and 4 PSE evaluations with diffusion). σ is left unchanged.
    ///
    /// On a non-finite stage derivative or result, `p` is left at its state at time `t` and
    /// [`VpmError::Diverged`] names the first offending particle.
    pub fn step(&mut self, p: &mut Particles, t: f64, dt: f64, ext: &dyn ExternalVelocity) -> Result<()> {
        self.step_with_first_stage(p, t, dt, ext, None)
    }

    /// [`Stepper::step`] given the first stage's self-induced velocity û_p and PSE rate at
    /// the state `p` (a coupled solver has them from the end of its previous step), saving
    /// one evaluation of each. Ignored if their lengths do not match `p`.
    pub fn step_with_first_stage(
        &mut self,
        p: &mut Particles,
        t: f64,
        dt: f64,
        ext: &dyn ExternalVelocity,
        first: Option<(&[f64], &[f64], &[f64])>,
    ) -> Result<()> {
        check_time_and_step(t, dt)?;
        p.validate()?;
        let n = p.len();
        if n == 0 {
            self.steps_taken += 1;
            return Ok(());
        }
        for buf in
            [&mut self.ext_u, &mut self.ext_v, &mut self.dgamma, &mut self.acc_x, &mut self.acc_y, &mut self.acc_g]
        {
            buf.clear();
            buf.resize(n, 0.0);
        }
        self.stage.clone_from(p);
        for s in 0..4 {
            let given = first.filter(|f| s == 0 && f.0.len() == n && f.1.len() == n && f.2.len() == n);
            self.stage_step(p, s, t, dt, ext, given)?;
        }
        self.combine(p, t, dt)?;
        std::mem::swap(p, &mut self.stage);
        self.steps_taken += 1;
        Ok(())
    }

    /// RK4 stage `s` (0..4) of the step from `p` at `t`: the stage derivative k_s at the
    /// stage state (from `given` û_p, v̂_p, dΓ/dt if any), added to the weighted sums, and
    /// the next stage state y₀ + c_s Δt k_s.
    fn stage_step(
        &mut self,
        p: &Particles,
        s: usize,
        t: f64,
        dt: f64,
        ext: &dyn ExternalVelocity,
        given: Option<(&[f64], &[f64], &[f64])>,
    ) -> Result<()> {
        let t_s = if s == 0 { t } else { t + RK4_NODES[s - 1] * dt };
        let computed;
        let (own_u, own_v): (&[f64], &[f64]) = match given {
            Some((u, v, dg)) => {
                self.dgamma.copy_from_slice(dg);
                (u, v)
            }
            None => {
                computed = induce_self(&self.stage, &self.opts)?.induced;
                if let Some(d) = self.diffusion.as_ref().filter(|_| s == 0 || self.diffusion_every_stage) {
                    d.rate(&self.stage, &mut self.dgamma)?;
                }
                (&computed.u, &computed.v)
            }
        };
        ext.velocity(&self.stage.x, &self.stage.y, t_s, &mut self.ext_u, &mut self.ext_v);
        let w = RK4_WEIGHTS[s];
        for i in 0..p.len() {
            let kx = own_u[i] + self.ext_u[i];
            let ky = own_v[i] + self.ext_v[i];
            let kg = self.dgamma[i];
            if !(kx.is_finite() && ky.is_finite() && kg.is_finite()) {
                let (field, value) = if !kx.is_finite() {
                    ("dx/dt", kx)
                } else if !ky.is_finite() {
                    ("dy/dt", ky)
                } else {
                    ("dgamma/dt", kg)
                };
                return Err(self.diverged(t, format!("particle {i}: {field} = {value} at RK4 stage {}", s + 1)));
            }
            self.acc_x[i] += w * kx;
            self.acc_y[i] += w * ky;
            self.acc_g[i] += w * kg;
            if s < 3 {
                let c = RK4_NODES[s] * dt;
                self.stage.x[i] = p.x[i] + c * kx;
                self.stage.y[i] = p.y[i] + c * ky;
                self.stage.gamma[i] = p.gamma[i] + c * kg;
            }
        }
        Ok(())
    }

    /// The state at t + dt from `p` and the weighted stage sums, into the stage buffer
    /// first so that a failure leaves `p` untouched.
    fn combine(&mut self, p: &Particles, t: f64, dt: f64) -> Result<()> {
        let h6 = dt / 6.0;
        for i in 0..p.len() {
            self.stage.x[i] = p.x[i] + h6 * self.acc_x[i];
            self.stage.y[i] = p.y[i] + h6 * self.acc_y[i];
            self.stage.gamma[i] = p.gamma[i] + h6 * self.acc_g[i];
            for (field, value) in [("x", self.stage.x[i]), ("y", self.stage.y[i]), ("gamma", self.stage.gamma[i])] {
                if !value.is_finite() {
                    return Err(self.diverged(t, format!("particle {i}: {field} = {value} after the step")));
                }
            }
        }
        Ok(())
    }

    fn diverged(&self, t: f64, what: String) -> VpmError {
        VpmError::Diverged { step: self.steps_taken, time: t, what }
    }
}

/// A step must start at a finite time `t` (s) and have a finite, positive `dt` (s).
fn check_time_and_step(t: f64, dt: f64) -> Result<()> {
    if !t.is_finite() {
        return Err(VpmError::InvalidOption {
            name: "t",
            value: t.to_string(),
            reason: "the time must be finite".into(),
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(VpmError::InvalidOption {
            name: "dt",
            value: dt.to_string(),
            reason: "the time step must be finite and positive".into(),
        });
    }
    Ok(())
}

/// One RK4 step of Eq. 7 without diffusion: `p` moves with û_p + u_ext from `t` to
/// `t + dt`. Allocates its buffers on every call; use a [`Stepper`] for many steps (its
/// step counter also makes [`VpmError::Diverged`] name the step; here it is 0).
pub fn rk4_step(p: &mut Particles, t: f64, dt: f64, ext: &dyn ExternalVelocity, opts: &EvalOptions) -> Result<()> {
    Stepper::new(*opts, None)?.step(p, t, dt, ext)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Diffusion held over the stages: circulation still exact, strengths first order in Δt
    /// against the every-stage integration.
    #[test]
    fn diffusion_once_per_step_conserves_circulation_and_is_first_order() {
        let h = 0.05;
        let mut p0 = Particles::new();
        for i in -6..=6 {
            for j in -6..=6 {
                let (x, y) = (i as f64 * h, j as f64 * h);
                p0.push(x, y, (-(x * x + y * y) / 0.02).exp() * h * h, h);
            }
        }
        let d = Diffusion::for_lattice(1e-3, h, h).unwrap();
        let run = |dt: f64, every: bool| {
            let mut p = p0.clone();
            let mut st = Stepper::new(EvalOptions::default(), Some(d)).unwrap().with_diffusion_every_stage(every);
            for k in 0..(0.2 / dt).round() as usize {
                st.step(&mut p, k as f64 * dt, dt, &NoExternal).unwrap();
            }
            p
        };
        let g0 = p0.total_circulation();
        let gap = |dt: f64| {
            let (a, b) = (run(dt, false), run(dt, true));
            assert!((a.total_circulation() - g0).abs() < 1e-15 * g0.abs().max(1.0));
            a.gamma.iter().zip(&b.gamma).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
        };
        let order = (gap(0.04) / gap(0.02)).log2();
        assert!((order - 1.0).abs() < 0.2, "splitting error order {order}");
    }

    #[test]
    fn free_stream_translates_exactly_and_closures_are_external_velocities() {
        let mut p = Particles::from_columns(vec![0.0, 1.0], vec![0.0, 0.0], vec![0.0, 0.0], vec![0.1, 0.1]).unwrap();
        let opts = EvalOptions::default();
        rk4_step(&mut p, 0.0, 0.5, &FreeStream { u: 2.0, v: -1.0 }, &opts).unwrap();
        assert_eq!((p.x.clone(), p.y.clone()), (vec![1.0, 2.0], vec![-0.5, -0.5]));
        // u = t: x(t) = t²/2 is a polynomial of degree 2, integrated exactly by RK4.
        let shear = |_x: f64, _y: f64, t: f64| (t, 0.0);
        let mut q = Particles::from_columns(vec![0.0], vec![0.0], vec![0.0], vec![0.1]).unwrap();
        let mut st = Stepper::new(opts, None).unwrap();
        for k in 0..4 {
            st.step(&mut q, k as f64 * 0.25, 0.25, &shear).unwrap();
        }
        assert!((q.x[0] - 0.5).abs() < 1e-15, "{}", q.x[0]);
        assert_eq!(st.steps_taken(), 4);
    }

    #[test]
    fn non_finite_velocity_is_reported_with_particle_and_step() {
        let mut p = Particles::from_columns(vec![0.0, 1.0, 2.0], vec![0.0; 3], vec![0.0; 3], vec![0.1; 3]).unwrap();
        // Finite up to t = 0.1, infinite for particle 2 from the second stage of step 2 on.
        let blow_up = |x: f64, _y: f64, t: f64| if x > 1.5 && t >= 0.15 { (f64::INFINITY, 0.0) } else { (0.0, 1.0) };
        let mut st = Stepper::new(EvalOptions::default(), None).unwrap();
        st.step(&mut p, 0.0, 0.1, &blow_up).unwrap();
        let before = p.clone();
        match st.step(&mut p, 0.1, 0.1, &blow_up) {
            Err(VpmError::Diverged { step: 1, time, what }) => {
                assert_eq!(time, 0.1);
                assert_eq!(what, "particle 2: dx/dt = inf at RK4 stage 2");
            }
            other => panic!("unexpected {other:?}"),
        }
        assert_eq!(p, before, "a failed step must leave the particles unchanged");
    }

    #[test]
    fn bad_step_arguments_are_rejected() {
        let mut p = Particles::from_columns(vec![0.0], vec![0.0], vec![1.0], vec![0.1]).unwrap();
        let o = EvalOptions::default();
        assert!(matches!(rk4_step(&mut p, 0.0, 0.0, &NoExternal, &o), Err(VpmError::InvalidOption { name: "dt", .. })));
        assert!(matches!(
            rk4_step(&mut p, f64::NAN, 0.1, &NoExternal, &o),
            Err(VpmError::InvalidOption { name: "t", .. })
        ));
        let bad = EvalOptions { tol: 2.0, ..o };
        assert!(matches!(
            rk4_step(&mut p, 0.0, 0.1, &NoExternal, &bad),
            Err(VpmError::InvalidOption { name: "tol", .. })
        ));
    }
}
