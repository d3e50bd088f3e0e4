//! The particle method: analytic and tabulated vortices on lattices (Eqs. 31–32), ω̂ and ∇²û at points
//! (Eqs. 4, 8), RK4 convection (Eq. 7), PSE diffusion (Eq. 8), remeshing and
//! the conservative pruning of its weak nodes.

pub mod deblur;
pub mod diffusion;
pub mod integrate;
pub mod neighbours;
pub mod profile;
pub mod prune;
pub mod remesh;
pub mod vortices;
pub mod vorticity;
