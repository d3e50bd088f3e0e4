//! Subcommands of the `vpm` tool: argument parsing and printing only; the work is done
//! by the library.
pub mod bench;
pub mod induce;
pub mod run;
pub mod vorticity;
