//! `vpm run` (to be written).
use rust_vpm::Result;

/// Arguments of `vpm run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {}

/// Run the subcommand.
pub fn run(_args: RunArgs) -> Result<()> {
    Ok(())
}
