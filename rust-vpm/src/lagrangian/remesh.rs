//! Remeshing: putting the particles back on a regular lattice.
//!
//! Lagrangian particles follow the flow, and in a vortex core the flow shears them: the
//! core of the convected-vortex scene turns 40 rad in its run. The particles' overlap, and
//! with it the accuracy of ω̂ = Σ Γ_i ζ_σ(x − x_i), then decays. Without remeshing the
//! Lamb–Oseen vortex of that scene had a 15% L2 vorticity error after t = 5 on particles
//! alone. The paper is silent on this; remeshing is the standard cure (Koumoutsakos 1997;
//! Cottet & Koumoutsakos 2000). Each particle's strength is spread to the 4×4 lattice
//! nodes around it with the M4′ kernel (Monaghan 1985):
//!
//!   W(s) = 1 − 5s²/2 + 3|s|³/2        for |s| < 1,
//!   W(s) = (2 − |s|)²(1 − |s|)/2       for 1 ≤ |s| < 2,   0 beyond,   s = distance / h.
//!
//! When: once the fastest-spinning particle has turned `rotation` radians since the last
//! remesh, counted as ∫ ½ max|ω̂(x_p)| dt (a fluid element spins at ω/2; the maximum is
//! taken over the 16 particles of largest |Γ|, where the vorticity is densest). With the
//! convected-vortex core (Ω = 8 rad/s, Δt = 1/30 s) the L2 error at t = 5 was 3.4% when
//! remeshing every step (each remesh smooths a little), 1.2% every 3 steps, 0.7% every 5
//! steps (1.3 rad), 8% every 10 steps (2.7 rad): past a radian the lattice is sheared
//! beyond repair. The default is 1 rad.
//!
//! M4′ reproduces polynomials up to degree 2, so the total circulation, the linear impulse
//! and the angular impulse are kept exactly (to round-off). A particle already on a node
//! stays there unchanged (W(0) = 1, W(±1) = W(±2) = 0). Nodes whose strength is at most
//! `drop_below` × the largest |Γ| are pruned, or the lattice would grow by a ring per
//! remesh; their strength goes to the kept nodes around them with the same three
//! invariants kept ([`crate::lagrangian::prune`]).

use crate::config::{fail, Check, Seg::Key};
use crate::error::{Result, VpmError};
use crate::lagrangian::prune::prune;
use crate::lagrangian::vortices::MAX_PARTICLES;
use crate::particles::Particles;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The M4′ interpolation kernel of the module notes.
pub fn m4_prime(s: f64) -> f64 {
    let a = s.abs();
    if a < 1.0 {
        1.0 - 2.5 * a * a + 1.5 * a * a * a
    } else if a < 2.0 {
        0.5 * (2.0 - a) * (2.0 - a) * (1.0 - a)
    } else {
        0.0
    }
}

/// The lattice particles are put back on: nodes at origin + (i, j)·h (m), cores σ (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    pub origin: (f64, f64),
    pub h: f64,
    pub sigma: f64,
    /// Relative strength at or below which a node is pruned (`prune`).
    pub drop_below: f64,
}

impl Lattice {
    /// Remesh `p` onto this lattice. Deterministic (nodes in lattice order); σ of every
    /// new particle is the lattice's.
    pub fn remesh(&self, p: &Particles) -> Result<Particles> {
        if !(self.h.is_finite() && self.h > 0.0) {
            return Err(VpmError::InvalidOption {
                name: "remesh spacing",
                value: self.h.to_string(),
                reason: "must be finite and > 0".into(),
            });
        }
        p.validate()?;
        let (x0, y0) = self.origin;
        // (Γ, q) per node: the enthalpy-dip strength q is spread with the same weights.
        let mut nodes: BTreeMap<(i64, i64), (f64, f64)> = BTreeMap::new();
        // Lattice indices, and their stencil's, must be exact in f64 and fit i64: a particle
        // farther than 2^52 spacings from the origin has been carried off by a blow-up
        const FAR: f64 = 4_503_599_627_370_496.0; // 2^52
        for k in 0..p.len() {
            let (sx, sy) = ((p.x[k] - x0) / self.h, (p.y[k] - y0) / self.h);
            if !(sx.abs() < FAR && sy.abs() < FAR) {
                return Err(VpmError::InvalidOption {
                    name: "particle position",
                    value: format!("particle {k} at ({:e}, {:e})", p.x[k], p.y[k]),
                    reason: format!(
                        "more than 2^52 remesh spacings ({:e} m) from the lattice origin: it cannot be remeshed (carried off by a blow-up?)",
                        self.h
                    ),
                });
            }
            let (i0, j0) = (sx.floor() as i64, sy.floor() as i64);
            let wx: [f64; 4] = std::array::from_fn(|a| m4_prime(sx - (i0 - 1 + a as i64) as f64));
            let wy: [f64; 4] = std::array::from_fn(|b| m4_prime(sy - (j0 - 1 + b as i64) as f64));
            for (a, wxa) in wx.iter().enumerate() {
                for (b, wyb) in wy.iter().enumerate() {
                    let w = wxa * wyb;
                    if w != 0.0 {
                        let node = nodes.entry((i0 - 1 + a as i64, j0 - 1 + b as i64)).or_insert((0.0, 0.0));
                        node.0 += w * p.gamma[k];
                        node.1 += w * p.h_dip[k];
                    }
                }
            }
            // Scattered particles (a blow-up) land on 16 nodes each, and every further remesh
            // multiplies them until memory runs out: stop at the particle limit instead
            if nodes.len() > MAX_PARTICLES {
                return Err(VpmError::InvalidOption {
                    name: "remesh",
                    value: format!("{} particles -> more than {MAX_PARTICLES} lattice nodes", p.len()),
                    reason: "the particles have scattered over the lattice (a blow-up? a time step too long for the cores' rotation?)".into(),
                });
            }
        }
        let g_max = nodes.values().fold(0.0f64, |m, n| m.max(n.0.abs()));
        // Pruned by Γ alone, so remeshing is the same with and without a dip; the
        // seeded dip ends where the circulation does (`dip`), so little goes with them.
        prune(&mut nodes, self.drop_below * g_max);
        let mut out = Particles::with_capacity(nodes.len());
        for ((i, j), (g, q)) in nodes {
            out.push_with_h_dip(x0 + i as f64 * self.h, y0 + j as f64 * self.h, g, self.sigma, q);
        }
        Ok(out)
    }
}

/// When to remesh: after the particles have turned `rotation` radians (module notes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Rotation (rad) between remeshes; 0 = never.
    pub rotation: f64,
    /// Rotation accumulated since the last remesh (rad).
    pub turned: f64,
}

impl Schedule {
    pub fn new(rotation: f64) -> Self {
        Schedule { rotation, turned: 0.0 }
    }

    /// Account for a step of `dt` (s) ending with particles `p`; true when it is time to
    /// remesh (the count then restarts). `tol` is the cutoff of the ω̂ sum.
    pub fn after_step(&mut self, p: &Particles, dt: f64, tol: f64) -> Result<bool> {
        if self.rotation <= 0.0 || p.is_empty() {
            return Ok(false);
        }
        self.turned += spin_rate(p, tol)? * dt;
        if self.turned >= self.rotation {
            self.turned = 0.0;
            return Ok(true);
        }
        Ok(false)
    }
}

/// The fastest rotation rate of the particles (rad/s): half the largest |ω̂|, sampled at the
/// 16 strongest particles, where the strength is densest (a core turns at ω/2). `tol` is the
/// cutoff of the ω̂ sum. Zero without particles.
pub fn spin_rate(p: &Particles, tol: f64) -> Result<f64> {
    if p.is_empty() {
        return Ok(0.0);
    }
    let mut strongest: Vec<usize> = (0..p.len()).collect();
    let k = strongest.len().min(16);
    strongest.select_nth_unstable_by(k - 1, |&a, &b| p.gamma[b].abs().total_cmp(&p.gamma[a].abs()));
    let (tx, ty): (Vec<f64>, Vec<f64>) = strongest[..k].iter().map(|&i| (p.x[i], p.y[i])).unzip();
    let w = crate::lagrangian::vorticity::vorticity_at(p, &tx, &ty, tol)?;
    Ok(0.5 * w.iter().fold(0.0f64, |m, w| m.max(w.abs())))
}

fn one_radian() -> f64 {
    1.0
}

/// `[remesh]`: M4′ remeshing onto the seeding lattice ([`Lattice`], [`Schedule`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemeshConfig {
    /// Remesh once the fastest-spinning particle has turned this many radians; 0 = never.
    #[serde(default = "one_radian")]
    pub rotation: f64,
    /// Prune lattice nodes whose |Γ| is at most this fraction of the largest, their
    /// strength given to the kept nodes around them (`prune`).
    #[serde(default = "default_drop_below")]
    pub drop_below: f64,
}

/// 1e-4: on a remeshed Lamb–Oseen core (r_c = 5 h) it keeps half the nodes of an
/// unpruned remesh at the same vorticity error (`prune` tests); 1e-3 costs 50% more error.
fn default_drop_below() -> f64 {
    1e-4
}

impl RemeshConfig {
    /// Range check of `[remesh]`.
    pub(crate) fn check(&self) -> Check {
        if !(self.rotation.is_finite() && self.rotation >= 0.0) {
            return fail(
                vec![Key("remesh"), Key("rotation")],
                format!("must be finite and >= 0 (0 = never remesh), got {}", self.rotation),
            );
        }
        if !(0.0..1.0).contains(&self.drop_below) {
            return fail(
                vec![Key("remesh"), Key("drop_below")],
                format!("must lie in [0, 1), got {}", self.drop_below),
            );
        }
        Ok(())
    }
}

impl Default for RemeshConfig {
    fn default() -> Self {
        RemeshConfig { rotation: one_radian(), drop_below: default_drop_below() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::diffusion::Diffusion;
    use crate::lagrangian::integrate::{NoExternal, Stepper};
    use crate::lagrangian::vortices::{lamb_oseen_vorticity, seed_vortices, Core};
    use crate::lagrangian::vortices::{VortexConfig, VortexKind};
    use crate::lagrangian::vorticity::{relative_l2, vorticity_at};
    use crate::velocity::options::EvalOptions;

    fn lattice() -> Lattice {
        Lattice { origin: (0.0, 0.0), h: 0.1, sigma: 0.1, drop_below: 1e-12 }
    }

    #[test]
    fn m4_prime_is_a_partition_of_unity_with_exact_moments() {
        for s in [0.0, 0.13, 0.5, 0.77] {
            let w: Vec<(f64, f64)> = (-2..=3).map(|i| (i as f64, m4_prime(s - i as f64))).collect();
            let moment = |k: i32| w.iter().map(|(x, w)| w * (x - s).powi(k)).sum::<f64>();
            assert!((moment(0) - 1.0).abs() < 1e-15 && moment(1).abs() < 1e-15 && moment(2).abs() < 1e-15);
        }
    }

    #[test]
    fn remeshing_keeps_circulation_and_impulses_and_lattice_particles() {
        let p = Particles::from_columns(
            vec![0.013, 0.27, -0.31, 0.5],
            vec![0.04, -0.18, 0.22, 0.1],
            vec![0.3, -0.1, 0.2, 0.05],
            vec![0.1; 4],
        )
        .unwrap();
        let q = lattice().remesh(&p).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        assert!(rel(q.total_circulation(), p.total_circulation()) < 1e-14);
        let (li, lj) = (p.linear_impulse(), q.linear_impulse());
        assert!((li[0] - lj[0]).abs() < 1e-15 && (li[1] - lj[1]).abs() < 1e-15);
        assert!(rel(q.angular_impulse(), p.angular_impulse()) < 1e-13);
        let on = Particles::from_columns(vec![0.2, -0.3], vec![0.1, 0.0], vec![1.0, -2.0], vec![0.1; 2]).unwrap();
        let again = lattice().remesh(&on).unwrap();
        assert_eq!(again.len(), 2, "{again:?}");
        assert!((again.gamma[0] + 2.0).abs() < 1e-14 && (again.gamma[1] - 1.0).abs() < 1e-14);
    }

    #[test]
    fn remeshing_spreads_the_enthalpy_dip_with_the_same_weights() {
        let p = Particles::from_columns(vec![0.013, 0.27], vec![0.04, -0.18], vec![0.3, 0.2], vec![0.1; 2])
            .unwrap()
            .with_h_dip(vec![-40.0, -7.0])
            .unwrap();
        let q = lattice().remesh(&p).unwrap();
        let sum: f64 = q.h_dip.iter().sum();
        assert!((sum + 47.0).abs() < 1e-12, "{sum}");
        // Its first moments too (M4' reproduces linear functions).
        let mx = |p: &Particles| p.x.iter().zip(&p.h_dip).map(|(x, q)| x * q).sum::<f64>();
        let my = |p: &Particles| p.y.iter().zip(&p.h_dip).map(|(y, q)| y * q).sum::<f64>();
        assert!((mx(&q) - mx(&p)).abs() < 1e-12 && (my(&q) - my(&p)).abs() < 1e-12);
    }

    /// The Lamb–Oseen core of the convected-vortex scene, turned 40 rad by its own rotation
    /// (t = 5): remeshing once per radian keeps the particle vorticity within 1.5% (L2) of
    /// the diffusing exact vortex; without, the distortion costs far more.
    #[test]
    fn remeshing_keeps_a_spinning_core_accurate() {
        let (gamma, rc, nu, h) = (0.5, 0.1, 1e-4, 0.02);
        let v =
            VortexConfig { kind: VortexKind::LambOseen, x: 0.0, y: 0.0, gamma, core_radius: Some(rc), radius: None, profile: None };
        let (dt, steps) = (1.0 / 30.0, 150);
        let t_end = dt * steps as f64;
        let p0 = seed_vortices(&[v], h, h, 4.0 * nu * t_end, Core::Exact).unwrap().particles;
        let opts = EvalOptions { tol: 1e-6, ..EvalOptions::default() };
        let run = |rotation: f64| {
            let mut p = p0.clone();
            let mut stepper = Stepper::new(opts, Some(Diffusion::for_lattice(nu, h, h).unwrap())).unwrap();
            let lat = Lattice { origin: (0.0, 0.0), h, sigma: h, drop_below: 1e-10 };
            let mut schedule = Schedule::new(rotation);
            let mut remeshes = 0;
            for s in 0..steps {
                stepper.step(&mut p, s as f64 * dt, dt, &NoExternal).unwrap();
                if schedule.after_step(&p, dt, 1e-6).unwrap() {
                    p = lat.remesh(&p).unwrap();
                    remeshes += 1;
                }
            }
            let s2 = rc * rc + 4.0 * nu * t_end;
            let probes: Vec<(f64, f64)> =
                (-15..=15).flat_map(|i| (-15..=15).map(move |j| (i as f64 * 0.02, j as f64 * 0.02))).collect();
            let (tx, ty): (Vec<f64>, Vec<f64>) = probes.iter().copied().unzip();
            let w = vorticity_at(&p, &tx, &ty, 1e-8).unwrap();
            let exact: Vec<f64> = probes.iter().map(|(x, y)| lamb_oseen_vorticity(gamma, s2, x * x + y * y)).collect();
            (relative_l2(&w, &exact).unwrap(), remeshes)
        };
        let ((with, remeshes), (without, none)) = (run(1.0), run(0.0));
        assert_eq!(none, 0);
        assert!(remeshes >= 30, "{remeshes} remeshes for 40 rad");
        assert!(with < 0.015, "L2 error with remeshing {with:.4}");
        assert!(without > 5.0 * with, "without remeshing {without:.4}, with {with:.4}");
    }
}
