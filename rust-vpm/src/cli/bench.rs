//! `vpm bench` (to be written).
use rust_vpm::Result;

/// Arguments of `vpm bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {}

/// Run the subcommand.
pub fn run(_args: BenchArgs) -> Result<()> {
    Ok(())
}
