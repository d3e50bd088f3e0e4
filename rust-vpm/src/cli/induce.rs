//! `vpm induce`: velocity (and gradient) of a particle set at target points, file to file.
use rust_vpm::{io, EvalOptions, Method, MethodUsed, Result};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `vpm induce`.
#[derive(clap::Args, Debug)]
pub struct InduceArgs {
    /// Particle file with columns x,y,gamma,sigma (position m, circulation m²/s, core
    /// radius m > 0).
    ///
    /// A .npy file is a float64 NumPy array of shape (N,4) in that column order; any other
    /// extension is CSV whose header line names the four columns in any order.
    #[arg(long, value_name = "P")]
    particles: PathBuf,

    /// Target point file with columns x,y.
    ///
    /// A .npy file is a float64 NumPy array of shape (M,2); otherwise CSV with header x,y.
    #[arg(long, value_name = "T")]
    targets: PathBuf,

    /// Output file: columns x,y,u,v (+ dudx,dudy,dvdx,dvdy with --gradient).
    ///
    /// A .npy path gives a float64 array of shape (M,4) or (M,8); otherwise CSV with a
    /// header line. The file is replaced atomically, so a failed run leaves an old one intact.
    #[arg(long, value_name = "O")]
    out: PathBuf,

    /// Requested relative L2 accuracy of the FMM velocity, in [1e-15, 1).
    ///
    /// Sets the expansion order; direct summation is exact to rounding and ignores it.
    #[arg(long, default_value = "1e-6", value_name = "TOL")]
    tol: f64,

    /// Also compute the velocity gradient dudx,dudy,dvdx,dvdy.
    #[arg(long)]
    gradient: bool,

    /// Force O(N·M) direct summation (default: chosen by a cost model).
    #[arg(long, conflicts_with = "fmm")]
    direct: bool,

    /// Force the fast multipole method, even where direct summation would be faster.
    #[arg(long)]
    fmm: bool,

    /// Print one JSON line of phase timings and problem sizes to stderr.
    #[arg(long)]
    timings: bool,
}

/// Run the subcommand.
pub fn run(args: InduceArgs) -> Result<()> {
    let method = match (args.direct, args.fmm) {
        (true, _) => Method::Direct,
        (_, true) => Method::Fmm,
        _ => Method::Auto,
    };
    let opts = EvalOptions { tol: args.tol, gradient: args.gradient, method };
    // Reject a bad option before spending time on large input files.
    opts.validate()?;

    let start = Instant::now();
    let particles = io::read_particles(&args.particles)?;
    let (tx, ty) = io::read_targets(&args.targets)?;
    let read_seconds = start.elapsed().as_secs_f64();

    let eval = rust_vpm::induce(&particles, &tx, &ty, &opts)?;

    let start = Instant::now();
    io::write_field(&args.out, &tx, &ty, &eval.induced)?;
    let write_seconds = start.elapsed().as_secs_f64();

    if args.timings {
        let (method, order) = match eval.method {
            MethodUsed::Direct => ("direct", None),
            MethodUsed::Fmm { order } => ("fmm", Some(order)),
        };
        let line = serde_json::json!({
            "tree_seconds": eval.timings.tree,
            "evaluate_seconds": eval.timings.evaluate,
            "read_seconds": read_seconds,
            "write_seconds": write_seconds,
            "method": method,
            "order": order,
            "n_sources": particles.len(),
            "n_targets": tx.len(),
            "threads": rayon::current_num_threads(),
        });
        eprintln!("{line}");
    }
    Ok(())
}
