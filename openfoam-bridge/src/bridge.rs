//! The interface between the split-velocity solvers (C++) and rust-vpm: every entry the C++
//! side calls, and the one C++ type Rust calls back, the mesh sampler. `build.rs` generates
//! from this module the header `vpm_bridge/src/bridge.rs.h` (under `target/cxxbridge/`)
//! that `openfoam-bridge/splitVelocity/splitVelocity.H` includes, and compiles the C++ half
//! of the glue into the static library; a C++ call that does not match these declarations
//! does not compile.
//!
//! In C++ (namespace `vpm`): `rust::Box<vpm::Solver>` owns a solver; `&[f64]` is
//! `rust::Slice<const double>`, `&mut [f64]` is `rust::Slice<double>`, `&CxxString` a
//! `const std::string&` (a `Foam::fileName`), `String` a `rust::String`, `Vec<usize>` a
//! `rust::Vec<size_t>`. A `Result` that is an `Err` is thrown as `rust::Error`, its
//! `what()` "call: cause" ([`crate::error::Error`]). Units SI, 2D (x, y); equations of
//! Huntley, Jones & Gaitonde, J. Aircraft 2019.

use crate::solver::{create, Solver};
use std::pin::Pin;

pub use ffi::{MeshSampler, SeedingCounts, Substeps};

#[cxx::bridge(namespace = "vpm")]
pub mod ffi {
    /// The particle steps of the last advance (`Solver::substeps`,
    /// rust_vpm::coupling::substeps).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Substeps {
        /// Particle steps in the last CFD step.
        pub count: usize,
        /// The fastest core's rotation in one of them (rad).
        pub rotation: f64,
        /// `[substeps] max_count` held the count below what `max_rotation` asks.
        pub limited: bool,
        /// `[substeps] max_rotation` (rad) and `max_count`, for the log.
        pub max_rotation: f64,
        pub max_count: usize,
    }

    /// Seeding counters (`Solver::seeding_counts`).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct SeedingCounts {
        /// Seeding steps so far.
        pub attempts: usize,
        /// Particles seeded at the last attempt.
        pub last: usize,
        /// Particles seeded in total.
        pub total: usize,
        /// Circulation seeded in total (m²/s).
        pub gamma: f64,
    }

    extern "Rust" {
        /// The particle solver of one coupled run.
        type Solver;

        // The solver's life and switches (solver.rs).

        /// A solver from a coupling file (`constant/vpmProperties.toml`), the CFD's laminar
        /// viscosity `nu` (m²/s) and the run's duration (s, widens the seeding radius for
        /// viscous spreading); a compressible solver's particles carry the core's
        /// enthalpy dip too. `ranks`: the MPI ranks of the run, which share the machine's
        /// cores unless `[parallel] threads` says otherwise (the first solver of a process
        /// sizes the library's thread pool).
        fn create(path: &CxxString, nu: f64, duration: f64, compressible: bool, ranks: usize) -> Result<Box<Solver>>;
        /// The library's worker threads on this rank.
        fn threads(self: &Solver) -> usize;
        /// `[sources] laplacian`: whether ν∇²û is evaluated.
        fn wants_laplacian(self: &Solver) -> bool;
        /// `[sources] energy`: the compressible energy source.
        fn wants_energy(self: &Solver) -> bool;
        /// `[output] particles`: particle files at write times.
        fn wants_particle_output(self: &Solver) -> bool;
        /// Whether the coupling file has a `[seeding]` table.
        fn has_seeding(self: &Solver) -> bool;
        /// `[initial] vortex`: "auto", "superposed" or "in-u" (how the `[[vortex]]`
        /// particles meet the case's initial U).
        fn initial_vortex(self: &Solver) -> String;

        // The log (report.rs).

        /// One line: particle count, σ, spacing and the active components.
        fn describe(self: &Solver) -> String;
        /// The active components alone (FMM tolerance, diffusion, remeshing, free stream, …).
        fn components(self: &Solver) -> String;
        /// The points at which û, ∇û, ∇²û and ω̂ were evaluated since the start, one line.
        fn counters(self: &Solver) -> String;
        fn particle_count(self: &Solver) -> usize;
        /// Particles removed so far because they left the mesh.
        fn removed_count(self: &Solver) -> usize;
        fn remesh_count(self: &Solver) -> usize;
        /// The particle steps of the last advance.
        fn substeps(self: &Solver) -> Substeps;
        /// The particles' bounding box and total absolute strength,
        /// [x_min, y_min, x_max, y_max (m), Σ|Γ| (m²/s)]; empty without particles.
        fn particle_extent(self: &Solver) -> Vec<f64>;
        /// Total circulation of the particles, sum of Γ (m²/s).
        fn circulation(self: &Solver) -> Result<f64>;

        // Particle files and the restart state (particles.rs).

        /// Replace the particles by those of a CSV or .npy file (a restart).
        fn read_particles(self: &mut Solver, path: &CxxString) -> Result<()>;
        /// The particles as CSV `x,y,gamma,sigma`, written atomically.
        fn write_particles(self: &Solver, path: &CxxString) -> Result<()>;
        /// The restart state (remeshing clock, counters, the seeder's peak) as TOML,
        /// written atomically.
        fn write_state(self: &Solver, path: &CxxString) -> Result<()>;
        /// Read a state written by `write_state` (after `seeding_create`, if any).
        fn read_state(self: &mut Solver, path: &CxxString) -> Result<()>;

        // The particles' step (advance.rs).

        /// RK4 (Eq. 7) with PSE (Eq. 8) from `t` to `t + dt` (s), the particles moving with
        /// û_p plus ũ from `sampler` (the free stream of the config where a stage point is
        /// outside the mesh); M4′ remeshing when due; then the particles the sampler finds
        /// outside are removed, and the particle rates (for ∂û/∂t) taken at the new state.
        /// On error the particles are left at time `t`.
        fn advance(self: &mut Solver, t: f64, dt: f64, sampler: Pin<&mut MeshSampler>) -> Result<()>;
        /// ω̂ (1/s) of the particles at the points (x, y) (Eqs. 4–6).
        fn vorticity_at(self: &Solver, x: &[f64], y: &[f64], omega: &mut [f64]) -> Result<()>;

        // Point and segment sets (sets.rs): fixed points evaluated together; ∂û/∂t follows
        // by the chain rule (Eqs. 20–22) from the particle rates of the last `advance`.

        /// Register cell or face centres; with `gradient`, ∇û too (Eq. 25). Returns the id.
        fn point_set_create(self: &mut Solver, x: &[f64], y: &[f64], gradient: bool) -> Result<usize>;
        /// Evaluate point set `id` at time `time` (s).
        fn point_set_update(self: &mut Solver, id: usize, time: f64) -> Result<()>;
        /// û, v̂ (m/s) of point set `id` at its latest level (arrays of the set's length).
        fn point_set_velocity(self: &Solver, id: usize, u: &mut [f64], v: &mut [f64]) -> Result<()>;
        /// The inviscid acceleration a = −s_m(û)/ρ = −(∂û/∂t + ((ũ + û)·∇)û) (m/s², Eq. 14)
        /// at the points of set `id` (created with `gradient`, updated after an `advance`),
        /// with ũ (m/s) at the points; a compressible solver multiplies it by its own ρ.
        fn point_set_acceleration(
            self: &Solver,
            id: usize,
            u_tilde: &[f64],
            v_tilde: &[f64],
            ax: &mut [f64],
            ay: &mut [f64],
        ) -> Result<()>;
        /// Register segments a → b (m), owner to neighbour cell centre of every face, along
        /// which the source is integrated by 3-point Gauss. Returns the id.
        fn segment_set_create(self: &mut Solver, ax: &[f64], ay: &[f64], bx: &[f64], by: &[f64]) -> Result<usize>;
        /// Evaluate segment set `id` at time `time` (s).
        fn segment_set_update(self: &mut Solver, id: usize, time: f64) -> Result<()>;
        /// ∫_a^b f·dl (m²/s²) along every segment, f = −s_m(û) + ν∇²û (Eq. 14, per unit
        /// mass), with ũ (m/s) at both ends from the previous level.
        fn segment_set_sources(
            self: &Solver,
            id: usize,
            u_tilde_a: &[f64],
            v_tilde_a: &[f64],
            u_tilde_b: &[f64],
            v_tilde_b: &[f64],
            out: &mut [f64],
        ) -> Result<()>;
        /// ∫_a^b a·dl (m²/s²) along every segment, a the inviscid acceleration.
        fn segment_set_acceleration(
            self: &Solver,
            id: usize,
            u_tilde_a: &[f64],
            v_tilde_a: &[f64],
            u_tilde_b: &[f64],
            v_tilde_b: &[f64],
            out: &mut [f64],
        ) -> Result<()>;
        /// ∫_a^b ∇²û·dl (1/s) along every segment: the viscous part, which a solver with
        /// variable viscosity multiplies by its own face μ (needs `[sources] laplacian`).
        fn segment_set_laplacian(self: &Solver, id: usize, out: &mut [f64]) -> Result<()>;

        // Seeding from the mesh vorticity (seeding.rs; docs/coupling.md, "Seeding").

        /// Set up the seeding line on the mesh's cells, centres (x, y) and sizes (m);
        /// returns the indices of the cells whose vorticity each seeding reads (the band).
        fn seeding_create(self: &mut Solver, x: &[f64], y: &[f64], size: &[f64]) -> Result<Vec<usize>>;
        /// The vortex peak |ω̃| (1/s) the relative threshold refers to (the mesh's at the
        /// start; the running peak on the line is used when larger).
        fn seeding_reference(self: &mut Solver, peak: f64) -> Result<()>;
        /// Whether step `step` (1, 2, … since the start of the run) is a seeding step.
        fn seeding_due(self: &Solver, step: usize) -> Result<bool>;
        /// Seed from ω̃ (1/s) at the band's cells, time step `dt` (s) (for h = u_ref dt,
        /// Eq. 26): the new particles join the solver; returns their number. The caller
        /// then transfers their velocity and flux from ũ and φ̃.
        fn seed(self: &mut Solver, dt: f64, omega: &[f64]) -> Result<usize>;
        fn seeding_counts(self: &Solver) -> Result<SeedingCounts>;

        // The core's enthalpy dip carried by the particles (dip.rs; rust_vpm::coupling::dip,
        // docs/coupling.md, "The core's thermodynamic dip").

        fn has_enthalpy_dip(self: &Solver) -> bool;
        /// ĥ (J/kg) at the points (x, y) (m); zero without a dip.
        fn enthalpy_dip(self: &Solver, x: &[f64], y: &[f64], out: &mut [f64]) -> Result<()>;
        /// The face value of ĥ at faces of centre (x, y), unit normal (nx, ny) and distance
        /// `h` (m) between the face's two cell centres along the normal: the value whose
        /// finite-volume flux difference is the point derivative of ĥ at the cell centres.
        fn face_enthalpy_dip(
            self: &Solver,
            x: &[f64],
            y: &[f64],
            nx: &[f64],
            ny: &[f64],
            h: &[f64],
            out: &mut [f64],
        ) -> Result<()>;
    }

    // SAFETY: the declarations below must match openfoam-bridge/include/vpmMeshSampler.H,
    // which cxx checks at C++ compile time (the generated glue takes a member pointer of
    // the exact signature), so a mismatch fails the build; and `sample` writes only within
    // the slices it is given and keeps none of them once it returns (splitVelocity's
    // particleSampler), so calling it from safe Rust is sound.
    unsafe extern "C++" {
        include!("vpmMeshSampler.H");

        /// The CFD's remaining velocity ũ, implemented by the solvers (particleSampler.C).
        type MeshSampler;

        /// ũ (m/s) at the points (x, y) into `u`, `v`, and `inside` 1 where the point is in
        /// the mesh, 0 outside; all slices of the same length. A C++ exception arrives as
        /// an `Err`.
        fn sample(
            self: Pin<&mut MeshSampler>,
            x: &[f64],
            y: &[f64],
            u: &mut [f64],
            v: &mut [f64],
            inside: &mut [u8],
        ) -> Result<()>;
    }
}

// SAFETY: `ExternalVelocity` (what the RK4 stepper samples) must be `Sync`, so the sampler
// is held in a `Mutex` ([`crate::advance`]), which needs it to be `Send`: calls never
// overlap, and the C++ object (a mesh search and an interpolation over fields that do not
// change during the advance) keeps no thread-local state, so being called from another
// thread than the one that made it is sound.
unsafe impl Send for MeshSampler {}

/// What the advance needs from a sampler: the C++ [`MeshSampler`], or a Rust one in tests.
pub trait Sampler: Send {
    /// As [`MeshSampler`]'s `sample`; an `Err` carries the reason.
    fn sample(&mut self, x: &[f64], y: &[f64], u: &mut [f64], v: &mut [f64], inside: &mut [u8]) -> Result<(), String>;
}

impl Sampler for Pin<&mut MeshSampler> {
    fn sample(&mut self, x: &[f64], y: &[f64], u: &mut [f64], v: &mut [f64], inside: &mut [u8]) -> Result<(), String> {
        self.as_mut().sample(x, y, u, v, inside).map_err(|e| format!("the mesh velocity sampler failed: {e}"))
    }
}
