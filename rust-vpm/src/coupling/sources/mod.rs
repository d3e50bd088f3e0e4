//! Split-velocity sources (Eqs. 13–15, 20–25) at fixed points of a CFD mesh.
//!
//! With u = ũ + û (Eq. 10) and û the particle velocity, the incompressible momentum
//! equation for ũ per unit mass reads
//!
//!   ∂ũ/∂t + ∇·((ũ + û) ũ) = −∇p + ν∇²ũ + f,   f = −s_m(û) + ν∇²û,
//!   s_m(û) = ∂û/∂t + ((ũ + û)·∇)û                                   (Eq. 14, ρ = 1)
//!
//! (∇·û = 0 for particle velocities, so ∇·((ũ+û)û) = ((ũ+û)·∇)û). The ν∇²û term puts the
//! viscous stress on the total velocity, the paper's remark after Eq. 15. ∇û and ∇²û come
//! from the particles (Eq. 25 and the Laplacian kernel), never from the mesh.
//!
//! ∂û/∂t at a fixed point follows from the particles by the chain rule (Eqs. 20–22):
//! û(x) = Σ_i Γ_i K(x − x_i), so
//!
//!   ∂û/∂t(x) = Σ_i Γ̇_i K(x − x_i) − Σ_i Γ_i (u_i·∇) K(x − x_i)
//!            = û[Γ̇](x) − ∂_x û[Γu](x) − ∂_y û[Γv](x),
//!
//! where û[q] is the velocity induced by the particles carrying strengths q_i instead of Γ_i,
//! u_i = dx_i/dt the particle velocity (Eq. 21) and Γ̇_i the PSE rate (Eq. 8). The paper
//! takes the strength term by a backward difference in Γ (Eqs. 23–24); with the PSE rate at
//! hand it is exact. A backward difference of û itself at fixed points, the alternative,
//! errs by O((UΔt/r_c)²) for a vortex crossing a third of its core per step; that error is
//! not a gradient, so the pressure cannot absorb it and it turned into spurious ũ vorticity
//! (3% of the peak after the first, Euler, step of the convected-vortex scene, growing after).
//!
//! A [`points::PointSet`] holds the points (cell centres, face centres) and the latest
//! evaluation of the particle field and the source at them; a [`segments::SegmentSet`]
//! integrates f along straight segments (between the two cell centres of each face) by
//! 3-point Gauss–Legendre quadrature, which a finite-volume solver turns into a face-normal
//! force balanced against snGrad(p).

pub mod points;
pub mod segments;

use serde::Deserialize;

/// What a [`points::PointSet`] evaluates besides û.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Wants {
    /// ∇û (Eq. 25), needed by the source.
    pub gradient: bool,
    /// ∇²û, needed by the source's viscous term.
    pub laplacian: bool,
    /// ω̂, for output.
    pub vorticity: bool,
}

impl Wants {
    /// Everything the momentum source needs.
    pub const SOURCE: Wants = Wants { gradient: true, laplacian: true, vorticity: false };
}

/// How the particles change: dx_i/dt (m/s, Eq. 21) and dΓ_i/dt (m²/s², Eq. 8).
#[derive(Debug, Clone, Copy)]
pub struct ParticleRates<'a> {
    pub u: &'a [f64],
    pub v: &'a [f64],
    pub dgamma: &'a [f64],
}

/// On, off, or decided by the case (`"auto"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Switch {
    #[default]
    Auto,
    On,
    Off,
}

/// `[sources]`: the terms of s_m and s_e (Eqs. 14–15). A term that is off is not
/// evaluated and its storage is not allocated.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourcesConfig {
    /// ν∇²û, the viscous stress on û: "auto" = on iff the case's laminar viscosity is > 0.
    #[serde(default)]
    pub laplacian: Switch,
    /// The energy source of the compressible split form (and the ∇û at cell centres it
    /// needs): "auto" = on in compressible solvers. Off is for experiments only: the
    /// energy equation is then not the split form.
    #[serde(default)]
    pub energy: Switch,
}

#[cfg(test)]
mod test_vortex {
    use crate::particles::Particles;

    /// One Gaussian particle is exactly a Lamb–Oseen vortex of core r_c = √2 σ (Eqs. 5, 9).
    pub(super) fn vortex_at(x: f64, y: f64, gamma: f64, sigma: f64) -> Particles {
        Particles::from_columns(vec![x], vec![y], vec![gamma], vec![sigma]).unwrap()
    }
}
