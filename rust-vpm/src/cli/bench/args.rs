//! The command line of `vpm bench`.

use rust_vpm::Method;
use std::path::PathBuf;

/// Which gradient settings to run.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientSel {
    /// Without and with the velocity gradient.
    Both,
    /// With the velocity gradient only.
    On,
    /// Velocity only.
    Off,
}

impl GradientSel {
    pub fn values(self) -> Vec<bool> {
        match self {
            GradientSel::Both => vec![false, true],
            GradientSel::On => vec![true],
            GradientSel::Off => vec![false],
        }
    }
}

/// Method passed to `induce` for the main rows.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodSel {
    /// `Method::Auto`: the cost model picks direct summation for small problems.
    Auto,
    /// `Method::Fmm`: always the FMM.
    Fmm,
}

impl MethodSel {
    pub fn method(self) -> Method {
        match self {
            MethodSel::Auto => Method::Auto,
            MethodSel::Fmm => Method::Fmm,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            MethodSel::Auto => "auto",
            MethodSel::Fmm => "fmm",
        }
    }
}

/// Arguments of `vpm bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Cases, comma-separated. `N` (or `N:self`) = N particles on themselves
    /// (particle–particle); `N:M` = N particles → M independent uniform targets. Counts may
    /// be written 1e4. Default: particle–particle 1e3,1e4,1e5,1e6 and 1e4:1e4,1e4:1e5,1e4:1e6.
    #[arg(long, value_delimiter = ',', value_name = "CASES", conflicts_with = "quick")]
    pub sizes: Vec<String>,

    /// CI-sized preset: particle–particle 1e3 and 1e4, and 1e4:1e5 (direct path timed up to 1e7 interactions).
    #[arg(long)]
    pub quick: bool,

    /// Requested tolerances (EvalOptions::tol and fmm2dpy's eps).
    #[arg(long, value_delimiter = ',', default_value = "1e-3,1e-6,1e-9", value_name = "TOL,..")]
    pub tols: Vec<f64>,

    /// Run without gradients, with them, or both.
    #[arg(long, value_enum, default_value_t = GradientSel::Both)]
    pub gradient: GradientSel,

    /// Thread counts; each configuration runs inside its own rayon pool of that size (and
    /// the peer with OMP_NUM_THREADS set to it).
    #[arg(long = "thread-counts", value_delimiter = ',', default_value = "1,2", value_name = "T,..")]
    pub threads: Vec<usize>,

    /// Timed repetitions per configuration; the median is reported.
    #[arg(long, default_value_t = 3, value_name = "R")]
    pub repeats: usize,

    /// Output directory for results.csv, results.md (and the peer's input .npy files).
    #[arg(long, default_value = "bench-results", value_name = "DIR")]
    pub out: PathBuf,

    /// Python interpreter of a virtual environment with numpy<2 and fmm2dpy
    /// (bench/run.sh makes one); runs the Flatiron FMM2D on the same inputs.
    #[arg(long, value_name = "PATH")]
    pub peer_python: Option<PathBuf>,

    /// The peer driver script [default: bench/fmm2d_peer.py under the current directory
    /// or the source tree].
    #[arg(long, value_name = "PATH")]
    pub peer_script: Option<PathBuf>,

    /// Number of targets (random sample) on which the achieved error is measured.
    #[arg(long, default_value_t = 1000, value_name = "K")]
    pub sample: usize,

    /// Also measure the peak RSS of one evaluation per case (tightest tolerance, gradient
    /// on, 1 thread) in a child `vpm bench --single` process (Linux /proc/self/status VmHWM).
    #[arg(long)]
    pub memory: bool,

    /// Time the direct path (Method::Direct) for cases with N·M up to this many
    /// interactions (0 disables) [default: 1e10, 1e7 with --quick]. Cases above 1e9
    /// interactions are timed once.
    #[arg(long, value_name = "NM")]
    pub direct_max: Option<f64>,

    /// Method for the main rows.
    #[arg(long, value_enum, default_value_t = MethodSel::Auto)]
    pub method: MethodSel,

    /// Seed of the inputs and of the error sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,

    /// Keep the .npy inputs written for the peer (overwritten per case; deleted otherwise).
    #[arg(long)]
    pub keep_inputs: bool,

    /// Internal: run the first case once at the first tolerance/thread count and print
    /// {"peak_rss", "rss_before", "seconds"} as JSON (used by --memory).
    #[arg(long, hide = true)]
    pub single: bool,

    /// Time one coupled step instead (rust_vpm::bench::coupled): `--sizes N:M` is N
    /// particles in a Lamb–Oseen core and a uniform grid of M cells, each step the RK4
    /// advance, the particle rates, û at cell and face centres and the face sources;
    /// `--repeats` fresh runs of `--steps` steps each, the median reported. Default sizes:
    /// 500, 2e3, 1e4, 1e5 particles on 4e3, 4e4, 4e5, 1e6 cells.
    #[arg(long)]
    pub coupled: bool,

    /// With --coupled: timed steps per run (after one untimed).
    #[arg(long, default_value_t = 10, value_name = "K", requires = "coupled")]
    pub steps: usize,

    /// With --coupled: also the compressible solver's cell-centred acceleration.
    #[arg(long, requires = "coupled")]
    pub compressible: bool,
}
