//! What a scene run reports: the invariants at the start and the end, the accuracy against
//! the analytic solution where there is one, and how the report is printed.

use crate::error::Result;
use crate::lagrangian::vortices::{lamb_oseen_velocity, lamb_oseen_vorticity};
use crate::lagrangian::vorticity::{relative_l2, vorticity_at};
use crate::particles::Particles;
use crate::scene::config::SceneConfig;
use crate::velocity::evaluate::induce;
use std::f64::consts::PI;
use std::fmt;
use std::path::PathBuf;

/// Circulation and impulses of a particle set (see [`Particles`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Invariants {
    /// Σ Γ_i (m²/s).
    pub circulation: f64,
    /// Σ Γ_i (y_i, −x_i) (m³/s).
    pub linear_impulse: [f64; 2],
    /// Σ Γ_i |x_i|² (m⁴/s).
    pub angular_impulse: f64,
}

impl Invariants {
    pub fn of(p: &Particles) -> Self {
        Self::about(p, (0.0, 0.0))
    }

    /// The same sums with positions taken from `origin` (m). A free stream carries every
    /// particle along; about the origin it carries (u∞t), the impulses are those of the
    /// self-induced motion, which conserves them (and the angular one grows by 4νΓt).
    pub fn about(p: &Particles, origin: (f64, f64)) -> Self {
        Invariants {
            circulation: p.total_circulation(),
            linear_impulse: p.linear_impulse_about(origin),
            angular_impulse: p.angular_impulse_about(origin),
        }
    }
}

/// Accuracy of the run against an analytic solution.
#[derive(Debug, Clone, PartialEq)]
pub enum Accuracy {
    /// One Lamb–Oseen vortex: the particle field against Lamb–Oseen with
    /// s² = r_c² + 2σ² + 4νt, on a polar grid of probes out to 3s.
    LambOseen {
        probes: usize,
        /// s at t = 0 and at the end (m).
        core_start: f64,
        core_end: f64,
        /// Relative L2 error of ω̂ and of û on the probes.
        vorticity_error: f64,
        velocity_error: f64,
        /// The same error of ω̂ against the undiffused profile (s² = r_c² + 2σ²): how much
        /// the diffusion mattered.
        vorticity_error_undiffused: f64,
        /// ω̂ at the (convected) centre and the analytic peak Γ/(π s²) (1/s).
        peak: f64,
        peak_exact: f64,
    },
    /// Two vortices: rotation of the line between their Γ-weighted centroids against
    /// Ω t, Ω = (Γ₁ + Γ₂)/(2π d²) (Γ/(πd²) for an equal pair).
    Pair {
        separation_start: f64,
        separation_end: f64,
        /// Ω (rad/s).
        omega: f64,
        /// Measured and expected rotation (rad, counter-clockwise, unwrapped).
        angle: f64,
        angle_exact: f64,
    },
}

/// What a run did and how accurate it was.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneReport {
    /// Scene name (file stem, or "scene").
    pub name: String,
    pub particles: usize,
    pub steps: usize,
    /// Δt actually used (s) and end time (s).
    pub dt: f64,
    pub t_end: f64,
    /// ν used (m²/s), 0 without diffusion.
    pub nu: f64,
    pub start: Invariants,
    pub end: Invariants,
    /// 4ν Σ Γ t: the angular-impulse growth of an unbounded viscous flow (no free stream).
    pub angular_impulse_growth_exact: Option<f64>,
    pub accuracy: Option<Accuracy>,
    /// Files written and where.
    pub files_written: usize,
    pub output_dir: Option<PathBuf>,
    /// Wall-clock seconds of the time loop.
    pub seconds: f64,
    /// Remeshes done (`[remesh]`; 0 without it).
    pub remeshes: usize,
}

/// Compare a single Lamb–Oseen vortex with the exact particle-field solution at `t`.
pub(crate) fn lamb_oseen_accuracy(cfg: &SceneConfig, p: &Particles, t: f64, nu: f64) -> Result<Accuracy> {
    let v = &cfg.vortices[0];
    let rc = v.core_radius.unwrap_or(0.0);
    let sigma = cfg.particles.sigma();
    let s2_start = rc * rc + 2.0 * sigma * sigma;
    let s2 = s2_start + 4.0 * nu * t;
    let (u0, v0) = cfg.free_stream.map_or((0.0, 0.0), |f| (f.u, f.v));
    let (cx, cy) = (v.x + u0 * t, v.y + v0 * t);
    // Polar grid: the centre plus 24 radii × 16 angles out to 3s, where ω is 1e-4 of peak.
    let s = s2.sqrt();
    let (mut tx, mut ty) = (vec![cx], vec![cy]);
    for k in 1..=24 {
        let r = 3.0 * s * k as f64 / 24.0;
        for a in 0..16 {
            // Offset by half a step per ring so the probes are not all on 16 rays.
            let th = 2.0 * PI * (a as f64 + 0.5 * (k % 2) as f64) / 16.0;
            tx.push(cx + r * th.cos());
            ty.push(cy + r * th.sin());
        }
    }
    let tol = cfg.fmm.tol;
    let w = vorticity_at(p, &tx, &ty, tol)?;
    let vel = induce(p, &tx, &ty, &cfg.fmm.eval_options())?.induced;
    let (mut w_exact, mut w_undiffused, mut vel_num, mut vel_exact) = (vec![], vec![], vec![], vec![]);
    for k in 0..tx.len() {
        let (dx, dy) = (tx[k] - cx, ty[k] - cy);
        let r2 = dx * dx + dy * dy;
        w_exact.push(lamb_oseen_vorticity(v.gamma, s2, r2));
        w_undiffused.push(lamb_oseen_vorticity(v.gamma, s2_start, r2));
        let (ue, ve) = lamb_oseen_velocity(v.gamma, s2, dx, dy);
        vel_exact.extend([ue, ve]);
        vel_num.extend([vel.u[k], vel.v[k]]);
    }
    Ok(Accuracy::LambOseen {
        probes: tx.len(),
        core_start: s2_start.sqrt(),
        core_end: s,
        vorticity_error: relative_l2(&w, &w_exact)?,
        velocity_error: relative_l2(&vel_num, &vel_exact)?,
        vorticity_error_undiffused: relative_l2(&w, &w_undiffused)?,
        peak: w[0],
        peak_exact: w_exact[0],
    })
}

impl fmt::Display for SceneReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "scene {}: {} particles, {} steps of dt = {:.6e} s to t = {:.6} s, nu = {:.3e} m^2/s ({:.2} s)",
            self.name, self.particles, self.steps, self.dt, self.t_end, self.nu, self.seconds
        )?;
        if self.remeshes > 0 {
            writeln!(f, "  remeshed onto the lattice {} times (M4′, [remesh])", self.remeshes)?;
        }
        self.fmt_invariants(f)?;
        self.fmt_accuracy(f)?;
        match &self.output_dir {
            Some(d) => writeln!(f, "  wrote {} files to {}", self.files_written, d.display()),
            None => writeln!(f, "  no output requested"),
        }
    }
}

/// Relative change from `b` to `a`, or the absolute one from 0.
fn rel(a: f64, b: f64) -> f64 {
    if b != 0.0 {
        (a - b) / b.abs()
    } else {
        a - b
    }
}

impl SceneReport {
    /// The table of invariants at the start and the end.
    fn fmt_invariants(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (s, e) = (&self.start, &self.end);
        writeln!(f, "  {:<22} {:>16} {:>16} {:>12}", "quantity", "start", "end", "rel. change")?;
        writeln!(
            f,
            "  {:<22} {:>16.9e} {:>16.9e} {:>12.3e}",
            "circulation",
            s.circulation,
            e.circulation,
            rel(e.circulation, s.circulation)
        )?;
        // The linear impulse is often 0 by symmetry: its change is measured against
        // max(|I|, √|AΓ|), the impulse of the circulation displaced by the vortex size.
        let i_scale =
            s.linear_impulse[0].hypot(s.linear_impulse[1]).max((s.angular_impulse * s.circulation).abs().sqrt());
        for (c, name) in ["linear impulse x", "linear impulse y"].iter().enumerate() {
            let change = if i_scale > 0.0 { (e.linear_impulse[c] - s.linear_impulse[c]) / i_scale } else { 0.0 };
            writeln!(
                f,
                "  {:<22} {:>16.9e} {:>16.9e} {:>12.3e}",
                name, s.linear_impulse[c], e.linear_impulse[c], change
            )?;
        }
        writeln!(
            f,
            "  {:<22} {:>16.9e} {:>16.9e} {:>12.3e}",
            "angular impulse",
            s.angular_impulse,
            e.angular_impulse,
            rel(e.angular_impulse, s.angular_impulse)
        )?;
        if let Some(g) = self.angular_impulse_growth_exact.filter(|&g| g != 0.0) {
            let got = e.angular_impulse - s.angular_impulse;
            writeln!(f, "  {:<22} {:>16.9e} {:>16.9e} {:>12.3e}", "ΔA: got | 4νΓt", got, g, rel(got, g))?;
        }
        Ok(())
    }

    /// The check against the analytic solution, if the scene has one.
    fn fmt_accuracy(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.accuracy {
            Some(Accuracy::LambOseen {
                probes,
                core_start,
                core_end,
                vorticity_error,
                velocity_error,
                vorticity_error_undiffused,
                peak,
                peak_exact,
            }) => {
                writeln!(f, "  Lamb–Oseen check on {probes} probes, core s = sqrt(r_c² + 2σ² + 4νt): {core_start:.6} → {core_end:.6} m")?;
                writeln!(f, "    vorticity rel. L2 error   {vorticity_error:.3e}   (vs undiffused profile: {vorticity_error_undiffused:.3e})")?;
                writeln!(f, "    velocity  rel. L2 error   {velocity_error:.3e}")?;
                writeln!(
                    f,
                    "    peak vorticity            {peak:.6e} (exact {peak_exact:.6e}, rel. error {:.3e})",
                    rel(*peak, *peak_exact)
                )?;
            }
            Some(Accuracy::Pair { separation_start, separation_end, omega, angle, angle_exact }) => {
                writeln!(f, "  vortex pair check, Ω = (Γ₁+Γ₂)/(2πd²) = {omega:.6} rad/s")?;
                writeln!(f, "    rotation angle            {angle:.6} rad (exact Ωt = {angle_exact:.6}, error {:.3e} rad, rel. {:.3e})",
                    angle - angle_exact, rel(*angle, *angle_exact))?;
                writeln!(
                    f,
                    "    separation                {separation_start:.6} → {separation_end:.6} m (drift {:.3e})",
                    rel(*separation_end, *separation_start)
                )?;
            }
            None => writeln!(f, "  no analytic solution for this scene")?,
        }
        Ok(())
    }
}
