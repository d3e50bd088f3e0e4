//! `vpm`: the command-line front end of rust-vpm.

mod cli;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// 2D vortex particle method with an adaptive fast multipole method.
///
/// Velocities follow the regularized Biot–Savart law of a second-order Gaussian particle
/// (Huntley, Jones & Gaitonde 2019, Eqs. 4–9), counter-clockwise circulation positive.
#[derive(Parser, Debug)]
#[command(name = "vpm", version, about, long_about = None)]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on this number.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,

    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate the particle-induced velocity (and its gradient) at target points.
    ///
    /// PARTICLES has columns x,y,gamma,sigma; TARGETS has x,y. OUT receives x,y,u,v and,
    /// with --gradient, dudx,dudy,dvdx,dvdy. Files ending in .npy are NumPy float64 arrays
    /// of shape (N,4), (M,2) and (M,4) or (M,8); anything else is CSV with a header line.
    Induce(cli::induce::InduceArgs),
    /// Run a pure-Lagrangian simulation described by a scene TOML file.
    ///
    /// Writes particles (CSV and VTK polydata) every `output.every` steps and prints the
    /// error against the scene's analytic solution where it has one.
    Run(cli::run::RunArgs),
    /// Benchmark the FMM against direct summation and the Flatiron FMM2D (fmm2dpy).
    ///
    /// Writes a results table with achieved error, seconds and points per second.
    Bench(cli::bench::args::BenchArgs),
    /// Evaluate the particles' vorticity (Eqs. 4–6) at target points.
    ///
    /// PARTICLES has columns x,y,gamma,sigma; TARGETS has x,y. OUT receives x,y,omega.
    Vorticity(cli::vorticity::VorticityArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build_global() {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::FAILURE;
        }
    }
    let result = match cli.command {
        Command::Induce(a) => cli::induce::run(a),
        Command::Run(a) => cli::run::run(a),
        Command::Bench(a) => cli::bench::run(a),
        Command::Vorticity(a) => cli::vorticity::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
