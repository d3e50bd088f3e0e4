//! `vpm induce` (to be written).
use rust_vpm::Result;

/// Arguments of `vpm induce`.
#[derive(clap::Args, Debug)]
pub struct InduceArgs {}

/// Run the subcommand.
pub fn run(_args: InduceArgs) -> Result<()> {
    Ok(())
}
