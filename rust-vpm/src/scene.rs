//! Pure-Lagrangian scenes: analytic vortices turned into particles, advanced with RK4
//! (Eq. 7) and PSE diffusion (Eq. 8), with the result checked against the analytic
//! solution where one exists.
//!
//! # Initialisation (Eq. 31)
//! Each vortex is seeded on its own lattice ([`crate::lagrangian::vortices`]) with its
//! core blurred by the particles' ([`Core::Blurred`]): the exact particle field at time t
//! of a Lamb–Oseen vortex is Lamb–Oseen with s² = r_c² + 2σ² + 4νt, which is what the
//! report compares against.
//!
//! # Output paths
//! A relative `output.dir` is resolved against the scene file's directory, so a scene
//! writes to the same place whatever the current directory (scenes built in code, without
//! a source file, use the current directory).

use crate::config::SceneConfig;
use crate::error::{Result, VpmError};
use crate::lagrangian::diffusion::Diffusion;
use crate::lagrangian::integrate::{ExternalVelocity, FreeStream, NoExternal, Stepper};
use crate::lagrangian::remesh::{Lattice, Schedule};
use crate::lagrangian::vortices::{lamb_oseen_velocity, lamb_oseen_vorticity, seed_vortices, Core, Scene, VortexKind};
use crate::lagrangian::vorticity::{relative_l2, vorticity_at};
use crate::{induce, io, Particles};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::f64::consts::PI;
use std::fmt;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// 4ν t_end (m²) of a configuration: the variance a vortex gains by diffusion in the run.
pub fn viscous_spread2(cfg: &SceneConfig) -> f64 {
    let nu = cfg.diffusion.filter(|d| d.enabled).map_or(0.0, |d| d.nu);
    let (dt, steps) = cfg.time.schedule();
    4.0 * nu * dt * steps as f64
}

/// Seed the configured vortices (see the module notes), checking the configuration first.
pub fn build_scene(cfg: &SceneConfig) -> Result<Scene> {
    cfg.validate()?;
    seed_vortices(&cfg.vortices, cfg.particles.spacing, cfg.particles.sigma(), viscous_spread2(cfg), Core::Blurred)
}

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

/// Γ-weighted centroid of each of the first `n` labels.
fn centroids(p: &Particles, labels: &[usize], n: usize) -> Vec<[f64; 2]> {
    let mut acc = vec![[0.0; 3]; n];
    for i in 0..p.len() {
        if labels[i] < n {
            let a = &mut acc[labels[i]];
            a[0] += p.gamma[i] * p.x[i];
            a[1] += p.gamma[i] * p.y[i];
            a[2] += p.gamma[i];
        }
    }
    acc.iter().map(|a| [a[0] / a[2], a[1] / a[2]]).collect()
}

/// Tracks the unwrapped angle and the length of the line between two vortex centroids.
struct PairTracker {
    angle: f64,
    last: f64,
}

impl PairTracker {
    fn line(p: &Particles, labels: &[usize]) -> (f64, f64) {
        let c = centroids(p, labels, 2);
        let (dx, dy) = (c[1][0] - c[0][0], c[1][1] - c[0][1]);
        (dy.atan2(dx), dx.hypot(dy))
    }

    fn new(p: &Particles, labels: &[usize]) -> Self {
        PairTracker { angle: 0.0, last: Self::line(p, labels).0 }
    }

    /// Call at least every half turn: the increment is taken in (−π, π].
    fn update(&mut self, p: &Particles, labels: &[usize]) {
        let a = Self::line(p, labels).0;
        let mut d = a - self.last;
        if d > PI {
            d -= 2.0 * PI;
        } else if d <= -PI {
            d += 2.0 * PI;
        }
        self.angle += d;
        self.last = a;
    }
}

struct Writer {
    dir: PathBuf,
    every: usize,
    csv: bool,
    vtk: bool,
    written: usize,
}

impl Writer {
    fn write(&mut self, p: &Particles, step: usize, t: f64) -> Result<()> {
        if self.csv {
            io::write_particles_csv(&self.dir.join(format!("particles_{step:06}.csv")), p)?;
            self.written += 1;
        }
        if self.vtk {
            io::write_particles_vtk(&self.dir.join(format!("particles_{step:06}.vtk")), p, t)?;
            self.written += 1;
        }
        Ok(())
    }
}

/// Run a scene: seed, step, write output, compare with the analytic solution.
/// `progress` shows a progress bar on stderr (never when stderr is not a terminal).
pub fn run_scene(cfg: &SceneConfig, progress: bool) -> Result<SceneReport> {
    let scene = build_scene(cfg)?;
    let Scene { mut particles, labels } = scene;
    let (dt, steps) = cfg.time.schedule();
    let h = cfg.particles.spacing;
    let sigma = cfg.particles.sigma();
    let nu = cfg.diffusion.filter(|d| d.enabled).map_or(0.0, |d| d.nu);
    // ν = 0 needs no exchange at all: skip it rather than compute zeros.
    let diffusion = if nu > 0.0 { Some(Diffusion::for_lattice(nu, h, sigma)?) } else { None };
    let opts = cfg.fmm.eval_options();
    let mut stepper = Stepper::new(opts, diffusion)?;
    let free_stream = cfg.free_stream.map(|f| FreeStream { u: f.u, v: f.v });
    let ext: &dyn ExternalVelocity = match &free_stream {
        Some(f) => f,
        None => &NoExternal,
    };

    let mut writer = match &cfg.output {
        Some(o) => {
            let dir = if o.dir.is_absolute() {
                o.dir.clone()
            } else {
                match cfg.source.as_ref().and_then(|s| s.parent()) {
                    Some(base) => base.join(&o.dir),
                    None => o.dir.clone(),
                }
            };
            std::fs::create_dir_all(&dir).map_err(|e| VpmError::io(&dir, e))?;
            Some(Writer { dir, every: o.every, csv: o.csv, vtk: o.vtk, written: 0 })
        }
        None => None,
    };

    // A pair rotates about its centre of vorticity only if that exists and the two are apart.
    let is_pair = cfg.vortices.len() == 2
        && cfg.vortices[0].gamma + cfg.vortices[1].gamma != 0.0
        && (cfg.vortices[0].x, cfg.vortices[0].y) != (cfg.vortices[1].x, cfg.vortices[1].y);
    let mut tracker = is_pair.then(|| PairTracker::new(&particles, &labels));
    let separation_start = if is_pair { PairTracker::line(&particles, &labels).1 } else { 0.0 };
    let start = Invariants::of(&particles);
    // As the coupled solvers do: back onto the first vortex's lattice (src/remesh.rs).
    let mut remesher = cfg.remesh.map(|r| {
        let origin = (cfg.vortices[0].x, cfg.vortices[0].y);
        (Lattice { origin, h, sigma, drop_below: r.drop_below }, Schedule::new(r.rotation))
    });
    let mut remeshes = 0;

    let bar = ProgressBar::with_draw_target(
        Some(steps as u64),
        if progress && std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps, t = {msg} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );

    let t0 = Instant::now();
    if let Some(w) = writer.as_mut() {
        w.write(&particles, 0, 0.0)?;
    }
    for n in 0..steps {
        let t = n as f64 * dt;
        stepper.step(&mut particles, t, dt, ext)?;
        if let Some((lattice, schedule)) = remesher.as_mut() {
            if schedule.after_step(&particles, dt, opts.tol)? {
                particles = lattice.remesh(&particles)?;
                remeshes += 1;
            }
        }
        if let Some(tr) = tracker.as_mut() {
            tr.update(&particles, &labels);
        }
        let done = n + 1;
        if let Some(w) = writer.as_mut() {
            if done == steps || (w.every > 0 && done % w.every == 0) {
                w.write(&particles, done, done as f64 * dt)?;
            }
        }
        bar.set_position(done as u64);
        bar.set_message(format!("{:.4}", done as f64 * dt));
    }
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let t_end = steps as f64 * dt;

    let accuracy = if let Some(tr) = &tracker {
        let (g1, g2) = (cfg.vortices[0].gamma, cfg.vortices[1].gamma);
        let omega = (g1 + g2) / (2.0 * PI * separation_start * separation_start);
        Some(Accuracy::Pair {
            separation_start,
            separation_end: PairTracker::line(&particles, &labels).1,
            omega,
            angle: tr.angle,
            angle_exact: omega * t_end,
        })
    } else if cfg.vortices.len() == 1 && cfg.vortices[0].kind == VortexKind::LambOseen {
        Some(lamb_oseen_accuracy(cfg, &particles, t_end, nu)?)
    } else {
        None
    };

    let name = cfg
        .source
        .as_ref()
        .and_then(|s| s.file_stem())
        .map_or_else(|| "scene".to_string(), |s| s.to_string_lossy().into_owned());
    Ok(SceneReport {
        name,
        particles: particles.len(),
        steps,
        dt,
        t_end,
        nu,
        start,
        end: Invariants::about(&particles, free_stream.map_or((0.0, 0.0), |f| (f.u * t_end, f.v * t_end))),
        angular_impulse_growth_exact: Some(4.0 * nu * start.circulation * t_end),
        accuracy,
        files_written: writer.as_ref().map_or(0, |w| w.written),
        output_dir: writer.map(|w| w.dir),
        seconds,
        remeshes,
    })
}

/// Compare a single Lamb–Oseen vortex with the exact particle-field solution at `t`.
fn lamb_oseen_accuracy(cfg: &SceneConfig, p: &Particles, t: f64, nu: f64) -> Result<Accuracy> {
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
        let rel = |a: f64, b: f64| if b != 0.0 { (a - b) / b.abs() } else { a - b };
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
        match &self.output_dir {
            Some(d) => writeln!(f, "  wrote {} files to {}", self.files_written, d.display()),
            None => writeln!(f, "  no output requested"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scene(text: &str) -> SceneConfig {
        SceneConfig::from_toml_str(text, Path::new("t.toml")).unwrap()
    }

    #[test]
    fn lattice_carries_the_circulation_and_the_blurred_core() {
        let cfg = scene(
            "[time]\ndt = 0.01\nsteps = 1\n[particles]\nspacing = 0.02\nsigma = 0.02\n\
             [[vortex]]\nkind = \"lamb-oseen\"\nx = 0.3\ny = -0.1\ngamma = 2.0\ncore_radius = 0.1\n",
        );
        let s = build_scene(&cfg).unwrap();
        let p = &s.particles;
        assert!(s.labels.iter().all(|&l| l == 0));
        assert!((p.total_circulation() - 2.0).abs() < 1e-5, "{}", p.total_circulation());
        // Second moment: Σ Γ |x − c|² = Γ r_c² for Lamb–Oseen.
        let m2: f64 = (0..p.len()).map(|i| p.gamma[i] * ((p.x[i] - 0.3).powi(2) + (p.y[i] + 0.1).powi(2))).sum();
        assert!((m2 / 2.0 - 0.01).abs() < 1e-4, "{m2}");
        // The particle field at the centre is the peak of Lamb–Oseen with r_c² + 2σ².
        let w = vorticity_at(p, &[0.3], &[-0.1], 1e-12).unwrap()[0];
        let want = lamb_oseen_vorticity(2.0, 0.01 + 2.0 * 0.02f64.powi(2), 0.0);
        assert!((w / want - 1.0).abs() < 1e-5, "{w} vs {want}");
        // Not the unblurred peak.
        assert!((w / lamb_oseen_vorticity(2.0, 0.01, 0.0) - 1.0).abs() > 0.05);
    }

    /// A fast-spinning core over many turns (the compressible vortex case's particles, 75
    /// steps, about 9 rad): without `[remesh]` the lattice distorts and the vorticity error
    /// against the exact field grows past 5%; remeshed every radian it stays within 1%,
    /// with the circulation kept.
    #[test]
    fn remeshing_keeps_a_spinning_scene_accurate() {
        let run = |remesh: &str| {
            let cfg = scene(&format!(
                "[time]\ndt = 1.919017e-4\nsteps = 75\n[fmm]\ntol = 1e-4\n\
                 [particles]\nspacing = 0.03\noverlap = 1.0\n{remesh}\
                 [[vortex]]\nkind = \"lamb-oseen\"\nx = 0\ny = 0\ngamma = 52.11\ncore_radius = 0.1\n"
            ));
            let r = run_scene(&cfg, false).unwrap();
            let err = match r.accuracy {
                Some(Accuracy::LambOseen { vorticity_error, .. }) => vorticity_error,
                other => panic!("expected a Lamb–Oseen check, got {other:?}"),
            };
            (err, r.remeshes, r.end.circulation / r.start.circulation - 1.0)
        };
        let (distorted, n, _) = run("");
        assert_eq!(n, 0);
        let (remeshed, n, dg) = run("[remesh]\nrotation = 1.0\n");
        assert!((7..=11).contains(&n), "{n} remeshes");
        assert!(dg.abs() < 1e-5, "circulation changed by {dg}");
        assert!(distorted > 0.05, "without remeshing: {distorted}");
        assert!(remeshed < 0.01, "remeshed: {remeshed}");
    }

    /// With a free stream the end invariants are taken about the origin it carried along:
    /// there the self-induced motion conserves both impulses, and the report says so.
    #[test]
    fn invariants_of_a_carried_vortex_are_taken_in_its_frame() {
        let cfg = scene(
            "[time]\ndt = 0.01\nsteps = 10\n[fmm]\nmethod = \"direct\"\n\
             [particles]\nspacing = 0.02\nsigma = 0.02\n[free_stream]\nu = 3.0\nv = -1.0\n\
             [[vortex]]\nkind = \"lamb-oseen\"\nx = 0.2\ny = 0.1\ngamma = 1.0\ncore_radius = 0.1\n",
        );
        let r = run_scene(&cfg, false).unwrap();
        let (s, e) = (r.start, r.end);
        // The impulse of the circulation displaced by the core, √(AΓ), sets the scale.
        let scale = (s.angular_impulse * s.circulation).sqrt();
        for c in 0..2 {
            assert!((e.linear_impulse[c] - s.linear_impulse[c]).abs() < 1e-12 * scale, "{e:?} vs {s:?}");
        }
        assert!((e.angular_impulse / s.angular_impulse - 1.0).abs() < 1e-6, "{e:?} vs {s:?}");
        // About a point o the linear impulse is I(0) − Γ(o_y, −o_x).
        let p = build_scene(&cfg).unwrap().particles;
        let (i0, io) = (Invariants::of(&p), Invariants::about(&p, (0.3, -0.1)));
        assert!((io.linear_impulse[0] - (i0.linear_impulse[0] + 0.1 * i0.circulation)).abs() < 1e-12);
        assert!((io.linear_impulse[1] - (i0.linear_impulse[1] + 0.3 * i0.circulation)).abs() < 1e-12);
        assert_eq!(r.angular_impulse_growth_exact, Some(0.0));
    }

    #[test]
    fn remeshing_a_pair_is_refused_by_name() {
        let text = "[time]\ndt = 0.01\nsteps = 1\n[particles]\nspacing = 0.02\nsigma = 0.02\n[remesh]\n\
                    [[vortex]]\nkind = \"point\"\nx = 0\ny = 0\ngamma = 1.0\n\
                    [[vortex]]\nkind = \"point\"\nx = 1\ny = 0\ngamma = 1.0\n";
        let e = SceneConfig::from_toml_str(text, Path::new("pair.toml")).unwrap_err().to_string();
        assert!(e.contains("pair.toml") && e.contains("remesh") && e.contains("single"), "{e}");
        let bad = text.replace("[remesh]\n", "[remesh]\nrotation = -1\n");
        let e = SceneConfig::from_toml_str(&bad, Path::new("pair.toml")).unwrap_err().to_string();
        assert!(e.contains("remesh.rotation") && e.contains("-1"), "{e}");
    }

    #[test]
    fn scully_and_point_vortices_seed_as_documented() {
        let cfg = scene(
            "[time]\ndt = 0.01\nsteps = 1\n[particles]\nspacing = 0.01\noverlap = 0.5\n\
             [[vortex]]\nkind = \"scully\"\nx = 0\ny = 0\ngamma = 1.0\ncore_radius = 0.05\n\
             [[vortex]]\nkind = \"point\"\nx = 2\ny = 0\ngamma = -0.25\n",
        );
        let s = build_scene(&cfg).unwrap();
        let p = &s.particles;
        let n0 = s.labels.iter().filter(|&&l| l == 0).count();
        assert_eq!(n0 + 1, p.len());
        assert_eq!((p.x[n0], p.gamma[n0], p.sigma[n0], s.labels[n0]), (2.0, -0.25, 0.02, 1));
        // 99% of the Scully circulation lies within the default seeding radius.
        let g: f64 = p.gamma[..n0].iter().sum();
        assert!((g - 0.99).abs() < 2e-3, "{g}");
    }
}
