//! The coupling to a CFD solver by velocity splitting, u = ũ + û (Eq. 10): the particles
//! of the coupled solver and their motion ([`coupler`]), the split-velocity sources on the
//! mesh ([`sources`]), the seeding of particles from the mesh vorticity ([`seeding`]), the
//! core's enthalpy dip carried by the particles ([`dip`]), the restart state
//! ([`state`]), the particle sub-steps of a long CFD step ([`substeps`]) and the library's
//! threads on each MPI rank ([`parallel`]).

pub mod config;
pub mod coupler;
pub mod dip;
pub mod parallel;
pub mod seeding;
pub mod sources;
pub mod state;
pub mod substeps;
