//! Particle sub-steps within one CFD step: the particles keep their own accuracy when the
//! CFD's step is too long for the core's rotation.
//!
//! RK4 (Eq. 7) integrates a particle's turn about the core accurately while the core turns
//! little in one step: at Ω Δt = 0.5 rad (Ω = ω/2, the core's rotation rate) its amplitude
//! error is ~(ΩΔt)⁶/144 ≈ 1e-4 and its phase error ~(ΩΔt)⁵/120 ≈ 3e-4 per step; at 5 rad the
//! integration is wrong outright (a vortex 30× the convected-vortex scene's, at that scene's
//! step, ended with 0.35 of its peak and "stable"). The coupler therefore splits a CFD step
//! into n = ⌈Ω Δt / max_rotation⌉ particle steps, with ũ sampled at each sub-step's stage
//! positions from the field of the start of the CFD step (the only one there is before the
//! CFD solves: the same level the single step uses), and reports n. When n would exceed
//! `max_count` it takes `max_count` and reports that the limit held, naming it; past a full
//! turn per particle step the coupler stops with an error instead (the particles would
//! scatter, and every remesh multiply them). The particle
//! CFL |u| Δt / h is not a limit of the particles' own integration (their velocity varies on
//! the scale of the core, which the rotation criterion measures), so it is not used.

use crate::config::{fail, Check, Seg::Key};
use serde::Deserialize;

/// `[substeps]` of a coupled solver.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubstepsConfig {
    /// Largest rotation (rad) of the fastest-turning core in one particle step.
    #[serde(default = "half_radian")]
    pub max_rotation: f64,
    /// Most particle steps in one CFD step.
    #[serde(default = "sixty_four")]
    pub max_count: usize,
}

fn half_radian() -> f64 {
    0.5
}

fn sixty_four() -> usize {
    64
}

impl Default for SubstepsConfig {
    fn default() -> Self {
        SubstepsConfig { max_rotation: half_radian(), max_count: sixty_four() }
    }
}

impl SubstepsConfig {
    /// Range check of `[substeps]`.
    pub(crate) fn check(&self) -> Check {
        if !(self.max_rotation.is_finite() && self.max_rotation > 0.0) {
            return fail(
                vec![Key("substeps"), Key("max_rotation")],
                format!("must be finite and > 0 (rad), got {}", self.max_rotation),
            );
        }
        if self.max_count == 0 {
            return fail(vec![Key("substeps"), Key("max_count")], "must be at least 1".into());
        }
        Ok(())
    }

    /// The particle steps for a CFD step `dt` (s) with the fastest core turning at `spin`
    /// (rad/s), and whether `max_count` cut them short of `max_rotation`.
    pub fn count(&self, spin: f64, dt: f64) -> (usize, bool) {
        let want = (spin.abs() * dt / self.max_rotation).ceil();
        if !want.is_finite() || want > self.max_count as f64 {
            return (self.max_count, true);
        }
        ((want as usize).max(1), false)
    }
}

/// What the last CFD step's particle advance did, for the solver's log.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SubstepReport {
    /// Particle steps taken in the last CFD step.
    pub count: usize,
    /// The fastest core's rotation in one of them (rad).
    pub rotation: f64,
    /// True when `max_count` held the count below what `max_rotation` asks.
    pub limited: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn count_follows_the_rotation_and_stops_at_the_limit() {
        let c = SubstepsConfig::default();
        assert_eq!(c.count(0.0, 0.1), (1, false));
        assert_eq!(c.count(4.9, 0.1), (1, false)); // 0.49 rad
        assert_eq!(c.count(5.1, 0.1), (2, false)); // 0.51 rad
        assert_eq!(c.count(239.0, 1.0 / 30.0), (16, false)); // 7.97 rad
        assert_eq!(c.count(1e4, 1.0), (64, true));
        assert_eq!(c.count(f64::NAN, 1.0), (64, true));
    }
}
