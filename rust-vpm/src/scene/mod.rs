//! Pure-Lagrangian scenes: analytic vortices turned into particles, advanced with RK4
//! (Eq. 7) and PSE diffusion (Eq. 8), with the result checked against the analytic
//! solution where one exists.
//!
//! # Initialisation (Eq. 31)
//! Each vortex is seeded on its own lattice ([`crate::lagrangian::vortices`]) with its
//! core blurred by the particles' ([`crate::lagrangian::vortices::Core::Blurred`]): the
//! exact particle field at time t of a Lamb–Oseen vortex is Lamb–Oseen with
//! s² = r_c² + 2σ² + 4νt, which is what the report compares against.
//!
//! # Output paths
//! A relative `output.dir` is resolved against the scene file's directory, so a scene
//! writes to the same place whatever the current directory (scenes built in code, without
//! a source file, use the current directory).

pub mod config;
pub mod report;
pub mod run;
