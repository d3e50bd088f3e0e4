//! # rust-vpm
//!
//! A 2D vortex particle method (VPM) with an adaptive fast multipole method, after
//! Huntley, Jones & Gaitonde, "Vortex Preservation Using a Coupled Eulerian-Lagrangian
//! Solver", J. Aircraft 56(2), 2019. Module by paper section:
//!
//! | module | idea | paper |
//! |---|---|---|
//! | [`particles`] | Gaussian particles x, Γ, σ | Eqs. 4–6 |
//! | [`kernel`] | regularized Biot–Savart kernel, ω̂, ∇²û | Eqs. 5, 6, 9 |
//! | [`bench`] | seeded benchmark inputs, sample errors, peak RSS | |
//! | [`direct`] | direct summation (near field, small problems) | Eq. 9 |
//! | [`tree`] | adaptive quadtree, Carrier–Greengard–Rokhlin lists | §II.C.3 |
//! | [`expansions`] | complex multipole/local expansions | Eqs. 16–19, 25 |
//! | [`fmm`] | the FMM evaluation driver | Eqs. 16–19, 25 |
//! | [`evaluate`] | public entry point, direct-vs-FMM cost model | Eq. 9 |
//! | [`vorticity`] | ω̂ and ∇²û at points (short-range Gaussian sums) | Eqs. 4, 8 |
//! | [`integrate`] | RK4 convection | Eq. 7 |
//! | [`diffusion`] | particle strength exchange | Eq. 8 |
//! | [`dip`] | the core's enthalpy dip carried by the particles, face values | (Eq. 13) |
//! | [`remesh`] | M4′ remeshing onto the lattice | |
//! | [`config`] | scene configuration (TOML) | |
//! | [`io`] | CSV / NumPy / VTK particle and point files | |
//! | [`scene`] | initial vortices and pure-Lagrangian runs | |
//! | [`seeding`] | seeding line, IDW, smooth strengths (building blocks) | Eqs. 26–33 |
//! | [`coupling`] | particles of a coupled CFD solver: motion with ũ, removal | Eqs. 7, 8 |
//! | [`split_velocity`] | split-velocity sources at mesh points and along face lines | Eqs. 14, 20–25 |

// Kernels and expansions index several arrays in step; index loops read clearer there.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

pub mod bench;
pub mod config;
pub mod coupling;
pub mod error;
pub mod io;
pub mod lagrangian;
pub mod particles;
pub mod scene;
pub mod velocity;

pub use coupling::config::CouplingConfig;
pub use coupling::coupler::Coupler;
pub use coupling::state::CouplerState;
pub use error::{Result, VpmError};
pub use lagrangian::diffusion::Diffusion;
pub use lagrangian::integrate::{rk4_step, ExternalVelocity, FreeStream, NoExternal, Stepper};
pub use lagrangian::vorticity::{laplacian_at, vorticity_at};
pub use particles::Particles;
pub use scene::config::SceneConfig;
pub use scene::report::SceneReport;
pub use scene::run::run_scene;
pub use velocity::evaluate::{induce, induce_self};
pub use velocity::options::{EvalOptions, Method};
pub use velocity::result::{Evaluation, Gradient, Induced, MethodUsed, Timings};
