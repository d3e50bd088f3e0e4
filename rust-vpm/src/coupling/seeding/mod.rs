//! Seeding particles from CFD vorticity (§II.C.4, Eqs. 26–33).
//!
//! - [`mod@line`]: h = u_ref Δt (Eq. 26), so that no vorticity crosses a seeding line between
//!   two seedings; N = L/h particles along a straight line of any orientation (Eq. 27, with
//!   the line's length L in place of y_max − y_min), σ = h/β (Eq. 28).
//! - [`idw`]: the vorticity at the particle centres from the CFD cell centres by inverse
//!   distance weighting with power p (Eqs. 29–30; the paper uses p = 7), over the k nearest
//!   cells found by an R*-tree, so the cost does not grow with the mesh.
//! - [`strengths`]: the strengths Γ from A Γ = ω (Eqs. 32–33) with fourth-order
//!   dissipation, rather than Γ = ω h² (Eq. 31).
//! - [`seeder`]: the building blocks put together for a coupled solver, step after step
//!   (docs/coupling.md, "Seeding").

pub mod idw;
pub mod line;
pub mod seeder;
pub mod strengths;

use crate::config::{fail, Check, Seg::Key};
use serde::Deserialize;

/// `[seeding]`: a seeding line and when to seed on it ([`seeder::Seeder`]). The particles
/// take the spacing h and core σ = h/β of `[particles]`; h should be u_ref Δt (Eq. 26) so
/// that no vorticity slips past between two seedings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedingConfig {
    /// The line's end points `[[x0, y0], [x1, y1]]` (m); N = L/h particles (Eq. 27).
    pub line: [[f64; 2]; 2],
    /// Attempt a seeding every this many time steps (≥ 1).
    #[serde(default = "one_step")]
    pub every: usize,
    /// Seed only where |ω| ≥ this fraction of the largest |ω| seen on the line so far
    /// (conditional seeding), in [0, 1).
    #[serde(default)]
    pub relative_threshold: f64,
    /// ... and where |ω| ≥ this (1/s), ≥ 0. Both 0: wherever ω ≠ 0.
    #[serde(default)]
    pub absolute_threshold: f64,
    /// Particles seeded beside each one above the thresholds, on both sides, so that the
    /// edge of a vortex is not cut off.
    #[serde(default = "two")]
    pub margin: usize,
    /// Weight μ of the fourth-order dissipation in A Γ = ω (Eqs. 32–33), ≥ 0.
    #[serde(default = "default_dissipation")]
    pub dissipation: f64,
    /// Power p of the inverse distance weighting (Eqs. 29–30), > 0; the paper's 7.
    #[serde(default = "seven")]
    pub idw_power: f64,
    /// CFD cell centres weighted for each particle, ≥ 1.
    #[serde(default = "eight")]
    pub neighbours: usize,
    /// u_ref (m/s) of Eq. 26, if given: the run stops unless h = u_ref·every·Δt within 1%.
    #[serde(default)]
    pub u_ref: Option<f64>,
    /// Divide the vorticity each new line solves for by Σ_{k≥0} exp(−k²h²/(2σ²)), the
    /// overlap of the lines already seeded downstream ([`strengths::row_overlap`]):
    /// without it, in a steady stream at u_ref whose lines the mesh resolves, the particles
    /// settle at Σ_all/Σ_{k≥0} times the vorticity (1.67 at β = 0.5) and the mesh keeps the
    /// negative rest. Off by default.
    #[serde(default)]
    pub overlap_correction: bool,
    /// A second seeding line `[[x0, y0], [x1, y1]]` (m), a few cells downstream of `line`
    /// and parallel to it, seeded at the same steps and with the same thresholds from the
    /// mesh vorticity the first line has left (the same h, σ, overlap correction and
    /// transfer), for (d + 4σ)/h seedings after the first line last seeded, d the distance
    /// between the lines: what the first line under-seeds is taken up there
    /// ([`seeder::Seeder`]). None: one line.
    #[serde(default)]
    pub second_line: Option<[[f64; 2]; 2]>,
}

fn one_step() -> usize {
    1
}

fn two() -> usize {
    2
}

fn seven() -> f64 {
    7.0
}

fn eight() -> usize {
    8
}

fn default_dissipation() -> f64 {
    strengths::DEFAULT_DISSIPATION
}

impl SeedingConfig {
    /// Range check of `[seeding]`.
    pub(crate) fn check(&self) -> Check {
        let sd = self;
        let bad = |k: &'static str, message: String| fail(vec![Key("seeding"), Key(k)], message);
        let [[x0, y0], [x1, y1]] = sd.line;
        if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) || (x1 - x0).hypot(y1 - y0) == 0.0 {
            return bad("line", format!("needs two distinct finite end points, got {:?}", sd.line));
        }
        if let Some(l2 @ [[x0, y0], [x1, y1]]) = sd.second_line {
            if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) || (x1 - x0).hypot(y1 - y0) == 0.0 {
                return bad("second_line", format!("needs two distinct finite end points, got {l2:?}"));
            }
        }
        if sd.every == 0 {
            return bad("every", "must be >= 1 (steps between seedings)".into());
        }
        if !(0.0..1.0).contains(&sd.relative_threshold) {
            return bad("relative_threshold", format!("must lie in [0, 1), got {}", sd.relative_threshold));
        }
        if !(sd.absolute_threshold.is_finite() && sd.absolute_threshold >= 0.0) {
            return bad("absolute_threshold", format!("must be finite and >= 0, got {}", sd.absolute_threshold));
        }
        if !(sd.dissipation.is_finite() && sd.dissipation >= 0.0) {
            return bad("dissipation", format!("must be finite and >= 0, got {}", sd.dissipation));
        }
        if !(sd.idw_power.is_finite() && sd.idw_power > 0.0) {
            return bad("idw_power", format!("must be finite and > 0, got {}", sd.idw_power));
        }
        if sd.neighbours == 0 {
            return bad("neighbours", "must be >= 1".into());
        }
        if let Some(u) = sd.u_ref {
            if !(u.is_finite() && u > 0.0) {
                return bad("u_ref", format!("must be finite and > 0, got {u}"));
            }
        }
        Ok(())
    }
}
