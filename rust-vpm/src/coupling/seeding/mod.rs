//! Seeding particles from CFD vorticity (§II.C.4, Eqs. 26–33).
//!
//! - [`line`]: h = u_ref Δt (Eq. 26), so that no vorticity crosses a seeding line between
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
