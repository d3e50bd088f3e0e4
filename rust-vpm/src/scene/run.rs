//! Running a scene: seed the vortices, step them with RK4 (Eq. 7) and PSE (Eq. 8),
//! remesh, write the particles, and report against the analytic solution
//! ([`crate::scene::report`]).

use crate::error::{Result, VpmError};
use crate::io;
use crate::lagrangian::diffusion::Diffusion;
use crate::lagrangian::integrate::{ExternalVelocity, FreeStream, NoExternal, Stepper};
use crate::lagrangian::remesh::{Lattice, Schedule};
use crate::lagrangian::vortices::{seed_vortices, Core, Scene, VortexKind};
use crate::particles::Particles;
use crate::scene::config::SceneConfig;
use crate::scene::report::{lamb_oseen_accuracy, Accuracy, Invariants, SceneReport};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::f64::consts::PI;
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
    /// The writer of `cfg`'s `[output]`, its directory created; None without one.
    fn for_scene(cfg: &SceneConfig) -> Result<Option<Writer>> {
        let Some(o) = &cfg.output else { return Ok(None) };
        let dir = if o.dir.is_absolute() {
            o.dir.clone()
        } else {
            match cfg.source.as_ref().and_then(|s| s.parent()) {
                Some(base) => base.join(&o.dir),
                None => o.dir.clone(),
            }
        };
        std::fs::create_dir_all(&dir).map_err(|e| VpmError::io(&dir, e))?;
        Ok(Some(Writer { dir, every: o.every, csv: o.csv, vtk: o.vtk, written: 0 }))
    }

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
    let Scene { mut particles, labels } = build_scene(cfg)?;
    let (dt, steps) = cfg.time.schedule();
    let nu = cfg.diffusion.filter(|d| d.enabled).map_or(0.0, |d| d.nu);
    let mut stepper = scene_stepper(cfg, nu)?;
    let free_stream = cfg.free_stream.map(|f| FreeStream { u: f.u, v: f.v });
    let ext: &dyn ExternalVelocity = match &free_stream {
        Some(f) => f,
        None => &NoExternal,
    };
    let mut writer = Writer::for_scene(cfg)?;
    let mut pair = pair_tracker(cfg, &particles, &labels);
    let start = Invariants::of(&particles);
    let mut remesher = scene_remesher(cfg);
    let mut remeshes = 0;
    let bar = progress_bar(steps, progress);

    let t0 = Instant::now();
    if let Some(w) = writer.as_mut() {
        w.write(&particles, 0, 0.0)?;
    }
    for n in 0..steps {
        let t = n as f64 * dt;
        stepper.step(&mut particles, t, dt, ext)?;
        if let Some((lattice, schedule)) = remesher.as_mut() {
            if schedule.after_step(&particles, dt, stepper.options().tol)? {
                particles = lattice.remesh(&particles)?;
                remeshes += 1;
            }
        }
        if let Some((tr, _)) = pair.as_mut() {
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

    let accuracy = scene_accuracy(cfg, pair.as_ref(), &particles, &labels, t_end, nu)?;
    Ok(SceneReport {
        name: scene_name(cfg),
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

/// The RK4 stepper of a scene of viscosity `nu` (m²/s): PSE on its lattice when ν > 0 (ν =
/// 0 needs no exchange at all: skip it rather than compute zeros).
fn scene_stepper(cfg: &SceneConfig, nu: f64) -> Result<Stepper> {
    let (h, sigma) = (cfg.particles.spacing, cfg.particles.sigma());
    let diffusion = if nu > 0.0 { Some(Diffusion::for_lattice(nu, h, sigma)?) } else { None };
    Stepper::new(cfg.fmm.eval_options(), diffusion)
}

/// For a pair of vortices, its tracker and the initial separation (m). A pair rotates about
/// its centre of vorticity only if that exists and the two are apart.
fn pair_tracker(cfg: &SceneConfig, particles: &Particles, labels: &[usize]) -> Option<(PairTracker, f64)> {
    let is_pair = cfg.vortices.len() == 2
        && cfg.vortices[0].circulation() + cfg.vortices[1].circulation() != 0.0
        && (cfg.vortices[0].x, cfg.vortices[0].y) != (cfg.vortices[1].x, cfg.vortices[1].y);
    is_pair.then(|| (PairTracker::new(particles, labels), PairTracker::line(particles, labels).1))
}

/// With `[remesh]`, the lattice and the schedule: as the coupled solvers do, back onto the
/// first vortex's lattice ([`crate::lagrangian::remesh`]).
fn scene_remesher(cfg: &SceneConfig) -> Option<(Lattice, Schedule)> {
    let (h, sigma) = (cfg.particles.spacing, cfg.particles.sigma());
    cfg.remesh.map(|r| {
        let origin = (cfg.vortices[0].x, cfg.vortices[0].y);
        (Lattice { origin, h, sigma, drop_below: r.drop_below }, Schedule::new(r.rotation))
    })
}

/// A progress bar of `steps` steps on stderr, hidden unless `progress` and stderr is a
/// terminal.
fn progress_bar(steps: usize, progress: bool) -> ProgressBar {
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
    bar
}

/// The check against the analytic solution at `t_end` (s): a pair's rotation, or a single
/// Lamb–Oseen vortex's field; None for other scenes.
fn scene_accuracy(
    cfg: &SceneConfig,
    pair: Option<&(PairTracker, f64)>,
    particles: &Particles,
    labels: &[usize],
    t_end: f64,
    nu: f64,
) -> Result<Option<Accuracy>> {
    Ok(if let Some((tr, separation_start)) = pair {
        let separation_start = *separation_start;
        let (g1, g2) = (cfg.vortices[0].circulation(), cfg.vortices[1].circulation());
        let omega = (g1 + g2) / (2.0 * PI * separation_start * separation_start);
        Some(Accuracy::Pair {
            separation_start,
            separation_end: PairTracker::line(particles, labels).1,
            omega,
            angle: tr.angle,
            angle_exact: omega * t_end,
        })
    } else if cfg.vortices.len() == 1 && cfg.vortices[0].kind == VortexKind::LambOseen {
        Some(lamb_oseen_accuracy(cfg, particles, t_end, nu)?)
    } else {
        None
    })
}

/// The scene's name: its file's stem, or "scene".
fn scene_name(cfg: &SceneConfig) -> String {
    cfg.source
        .as_ref()
        .and_then(|s| s.file_stem())
        .map_or_else(|| "scene".to_string(), |s| s.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vortices::lamb_oseen_vorticity;
    use crate::lagrangian::vorticity::vorticity_at;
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
