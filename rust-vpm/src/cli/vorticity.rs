//! `vpm vorticity`: the particles' vorticity ω̂ (Eqs. 4–6) at target points, file to file,
//! for pictures and checks that must show the vortex the particles carry (not a Python
//! copy of the kernel).
use rust_vpm::{io, vorticity_at, Result};
use std::path::PathBuf;

/// Arguments of `vpm vorticity`.
#[derive(clap::Args, Debug)]
pub struct VorticityArgs {
    /// Particle file with columns x,y,gamma,sigma (and optionally h_dip), as for `vpm induce`.
    #[arg(long, value_name = "P")]
    particles: PathBuf,

    /// Target point file with columns x,y (CSV) or a float64 .npy array of shape (M,2).
    #[arg(long, value_name = "T")]
    targets: PathBuf,

    /// Output file: columns x,y,omega (1/s, counter-clockwise positive); .npy gives (M,3).
    /// Replaced atomically, so a failed run leaves an old one intact.
    #[arg(long, value_name = "O")]
    out: PathBuf,

    /// Particles whose Gaussian term is below TOL times its peak at a target are skipped.
    #[arg(long, default_value = "1e-12", value_name = "TOL")]
    tol: f64,
}

/// Run the subcommand.
pub fn run(args: VorticityArgs) -> Result<()> {
    let particles = io::read_particles(&args.particles)?;
    let (tx, ty) = io::read_targets(&args.targets)?;
    let omega = vorticity_at(&particles, &tx, &ty, args.tol)?;
    io::write_scalar_field(&args.out, &tx, &ty, "omega", &omega)
}
