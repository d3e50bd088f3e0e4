//! # rust-vpm
//!
//! A 2D vortex particle method (VPM) with an adaptive fast multipole method, after
//! Huntley, Jones & Gaitonde, "Vortex Preservation Using a Coupled Eulerian-Lagrangian
//! Solver", J. Aircraft 56(2), 2019. Modules in the order of the method, with the paper's
//! equations:
//!
//! | module | idea | paper |
//! |---|---|---|
//! | [`particles`] | Gaussian particles x, Γ, σ (and the dip strength q) | Eqs. 4–6 |
//! | **[`velocity`]** | **û and ∇û of the particles at any points** | **Eqs. 9, 25** |
//! | [`velocity::kernel`] | regularized Biot–Savart kernel, ω̂, ∇²û of one particle | Eqs. 5, 6, 9 |
//! | [`velocity::direct`] | direct summation, P2P (near field, small problems) | Eq. 9 |
//! | [`velocity::fmm`] | the adaptive FMM driver | Eqs. 16–19, 25 |
//! | [`velocity::fmm::tree`] | adaptive quadtree over sources and targets | §II.C.3 |
//! | [`velocity::fmm::lists`] | Carrier–Greengard–Rokhlin lists, regularization rule | §II.C.3 |
//! | [`velocity::fmm::expansions`] | complex multipole/local expansions and translations | Eqs. 16–19, 25 |
//! | [`velocity::fmm::upward`] | upward pass: P2M, M2M | Eqs. 16–18 |
//! | [`velocity::fmm::downward`] | downward pass: L2L, M2L, P2L | Eq. 16 |
//! | [`velocity::fmm::leaves`] | leaf pass: P2P, L2P, M2P | Eqs. 9, 16, 19, 25 |
//! | [`velocity::fmm::far_targets`] | one multipole for targets far from the cloud | Eqs. 16, 18, 19 |
//! | [`velocity::options`] | direct / FMM / auto, tolerance; `[fmm]` | Eq. 9 |
//! | [`velocity::result`] | û, ∇û, the path taken, timings | Eqs. 9, 25 |
//! | [`velocity::evaluate`] | public entry point, direct-vs-FMM cost model | Eq. 9 |
//! | **[`lagrangian`]** | **the particle method** | **Eqs. 4–8, 31** |
//! | [`lagrangian::vortices`] | analytic vortices on lattices; `[particles]`, `[[vortex]]` | Eqs. 28, 31 |
//! | [`lagrangian::vorticity`] | ω̂ and ∇²û at points (short-range Gaussian sums) | Eqs. 4, 8 |
//! | [`lagrangian::neighbours`] | fixed-radius neighbour search for those sums | |
//! | [`lagrangian::integrate`] | RK4 convection with an external velocity; `[free_stream]` | Eq. 7 |
//! | [`lagrangian::diffusion`] | particle strength exchange; `[diffusion]` | Eq. 8 |
//! | [`lagrangian::remesh`] | M4′ remeshing onto the lattice; `[remesh]` | |
//! | **[`coupling`]** | **the particles of a split-velocity CFD solver** | **Eqs. 10–33** |
//! | [`coupling::config`] | `vpmProperties.toml` of an OpenFOAM case | |
//! | [`coupling::coupler`] | particles moved with û_p + ũ, PSE, remeshing, removal | Eqs. 7, 8, 21 |
//! | [`coupling::sources`] | split-velocity sources; `[sources]` | Eqs. 10–15, 20–25 |
//! | [`coupling::sources::points`] | û, ∇û, ∇²û, ∂û/∂t (chain rule) and f at mesh points | Eqs. 14, 20–22, 25 |
//! | [`coupling::sources::segments`] | f integrated along face segments | Eq. 14 |
//! | [`coupling::seeding`] | seeding from the mesh vorticity; `[seeding]` | Eqs. 26–33 |
//! | [`coupling::seeding::line`] | spacing h = u_ref Δt, particles along a line | Eqs. 26–28 |
//! | [`coupling::seeding::idw`] | inverse distance weighting of the mesh vorticity | Eqs. 29–30 |
//! | [`coupling::seeding::strengths`] | A Γ = ω with fourth-order dissipation | Eqs. 32–33 |
//! | [`coupling::seeding::seeder`] | conditional seeding on one or two lines, step by step | Eqs. 26–33 |
//! | [`coupling::dip`] | the core's enthalpy dip carried by the particles, face values | (Eq. 13) |
//! | [`coupling::state`] | what a restart needs besides particles and fields | |
//! | **[`scene`]** | **pure-Lagrangian runs of analytic vortices** | **Eqs. 7, 8, 31** |
//! | [`scene::config`] | scene files (`[time]`, `[output]` and the tables above) | |
//! | [`scene::run`] | seed, step, remesh, write | Eqs. 7, 8 |
//! | [`scene::report`] | invariants and the check against the analytic solution | |
//! | [`config`] | TOML files: key paths, file:line:column of every error, did-you-mean | |
//! | [`io`] | CSV / NumPy / VTK particle and point files | |
//! | [`bench`] | seeded benchmark inputs, sample errors, peak RSS | |
//! | [`error`] | typed errors | |
//!
//! Dependencies go one way: `error` ← `config`, `particles` ← `velocity` ← `lagrangian` ←
//! `coupling`, `scene` (and `io` ← `scene`); the crate-root re-exports below are the
//! public API, not used inside the crate.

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
