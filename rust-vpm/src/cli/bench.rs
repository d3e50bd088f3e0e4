//! `vpm bench`: time rust-vpm's `induce` (FMM / cost-model auto) and its direct path on
//! seeded uniform inputs, measure the achieved error against direct summation on a sample
//! of targets, and run the Flatiron FMM2D (`fmm2dpy`, through `bench/fmm2d_peer.py`) on the
//! very same inputs, side by side. Writes `results.csv` and `results.md` into `--out`
//! (rewritten after every measurement, so an interrupted run keeps what it measured).
//!
//! Inputs and error definitions are in [`rust_vpm::bench`]; `bench/README.md` explains the
//! columns. Peak memory (`--memory`) is measured in a child `vpm bench --single` process
//! that reads its own `VmHWM` from /proc/self/status after one evaluation.

use rust_vpm::bench as b;
use rust_vpm::{induce, EvalOptions, Induced, Method, MethodUsed, Particles, Result, VpmError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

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
    fn values(self) -> Vec<bool> {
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
    fn method(self) -> Method {
        match self {
            MethodSel::Auto => Method::Auto,
            MethodSel::Fmm => Method::Fmm,
        }
    }
    fn name(self) -> &'static str {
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
}

// ---------------------------------------------------------------------------------------
// Cases

/// One benchmark case: N particles and M targets (the particles themselves when
/// `self_targets`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Case {
    pub n: usize,
    pub m: usize,
    pub self_targets: bool,
}

impl Case {
    /// Particle–particle: N particles on themselves.
    pub fn pp(n: usize) -> Self {
        Case { n, m: n, self_targets: true }
    }
    /// N particles → M independent targets.
    pub fn st(n: usize, m: usize) -> Self {
        Case { n, m, self_targets: false }
    }
    /// Points counted in points per second: N + M (a particle–particle case counts 2N).
    pub fn points(&self) -> usize {
        self.n + self.m
    }
    /// Kernel interactions of a direct sum, N·M.
    pub fn interactions(&self) -> f64 {
        self.n as f64 * self.m as f64
    }
    /// Human label: `pp 1e4` or `1e4→1e6`.
    pub fn label(&self) -> String {
        if self.self_targets {
            format!("pp {}", fmt_count(self.n))
        } else {
            format!("{}→{}", fmt_count(self.n), fmt_count(self.m))
        }
    }
    /// The `--sizes` spelling of this case.
    pub fn spec(&self) -> String {
        if self.self_targets {
            format!("{}", self.n)
        } else {
            format!("{}:{}", self.n, self.m)
        }
    }
}

/// `1e4`, `2.5e5`, `1.01e6` for counts ending in at least three zeros, the plain number otherwise.
pub fn fmt_count(n: usize) -> String {
    let s = n.to_string();
    let t = s.trim_end_matches('0');
    if s.len() - t.len() >= 3 {
        let (first, rest) = t.split_at(1);
        let dot = if rest.is_empty() { "" } else { "." };
        return format!("{first}{dot}{rest}e{}", s.len() - 1);
    }
    s
}

/// Parse a count such as `10000`, `1e4`, `2.5e5` or `1_000`.
pub fn parse_count(s: &str) -> Option<usize> {
    let t = s.trim().replace('_', "");
    if let Ok(n) = t.parse::<usize>() {
        return (n > 0).then_some(n);
    }
    let v: f64 = t.parse().ok()?;
    (v.is_finite() && v >= 1.0 && v.fract() == 0.0 && v <= 1e15).then_some(v as usize)
}

/// Parse one `--sizes` entry: `N`, `N:self` or `N:M`.
pub fn parse_case(s: &str) -> Result<Case> {
    let bad =
        |reason: &str| VpmError::InvalidOption { name: "sizes", value: s.to_string(), reason: reason.to_string() };
    let mut parts = s.split(':');
    let n = parts
        .next()
        .and_then(parse_count)
        .ok_or_else(|| bad("expected N, N:self or N:M with positive integer counts"))?;
    let case = match parts.next() {
        None => Case::pp(n),
        Some(x) if x.trim().eq_ignore_ascii_case("self") => Case::pp(n),
        Some(x) => Case::st(n, parse_count(x).ok_or_else(|| bad("M must be a positive integer count"))?),
    };
    if parts.next().is_some() {
        return Err(bad("too many ':'"));
    }
    Ok(case)
}

/// The default full set of cases.
pub fn full_cases() -> Vec<Case> {
    vec![
        Case::pp(1_000),
        Case::pp(10_000),
        Case::pp(100_000),
        Case::pp(1_000_000),
        Case::st(10_000, 10_000),
        Case::st(10_000, 100_000),
        Case::st(10_000, 1_000_000),
    ]
}

/// The `--quick` set.
pub fn quick_cases() -> Vec<Case> {
    vec![Case::pp(1_000), Case::pp(10_000), Case::st(10_000, 100_000)]
}

// ---------------------------------------------------------------------------------------
// Results and their tables

/// Result of one fmm2dpy run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PeerResult {
    /// Median seconds of the cfmm2d call.
    pub seconds: f64,
    pub err_vel: Option<f64>,
    pub err_grad: Option<f64>,
    /// Set when the peer failed; the other fields are then meaningless.
    pub error: Option<String>,
}

/// One `induce` configuration (ours), with the peer on the same inputs.
#[derive(Clone, Debug)]
pub struct Row {
    pub case: Case,
    pub tol: f64,
    pub gradient: bool,
    pub threads: usize,
    pub method: MethodUsed,
    pub err_vel: f64,
    pub err_grad: Option<f64>,
    /// Median-run phase times and median total (wall clock of the `induce` call), s.
    pub tree: f64,
    pub evaluate: f64,
    pub total: f64,
    pub peer: Option<PeerResult>,
}

impl Row {
    fn points_per_s(&self) -> f64 {
        self.case.points() as f64 / self.total
    }
    fn peer_ok(&self) -> Option<&PeerResult> {
        self.peer.as_ref().filter(|p| p.error.is_none())
    }
}

/// One timing of the direct path (Method::Direct).
#[derive(Clone, Debug)]
pub struct DirectRow {
    pub case: Case,
    pub gradient: bool,
    pub threads: usize,
    pub repeats: usize,
    pub total: f64,
    pub err_vel: f64,
    pub err_grad: Option<f64>,
}

impl DirectRow {
    fn rate_per_thread(&self) -> f64 {
        self.case.interactions() / self.total / self.threads as f64
    }
}

/// Peak memory of one evaluation in a child process.
#[derive(Clone, Debug)]
pub struct MemRow {
    pub case: Case,
    pub tol: f64,
    pub gradient: bool,
    /// VmHWM after the evaluation (bytes), and VmHWM with the inputs generated, before it.
    pub peak: u64,
    pub before: u64,
    pub seconds: f64,
}

/// Machine and invocation, for the table header.
#[derive(Clone, Debug, Default)]
pub struct Header {
    pub date: String,
    pub nproc: usize,
    pub cpu: String,
    pub command: String,
    pub version: String,
    pub repeats: usize,
    pub sample: usize,
    pub seed: u64,
    pub method: String,
    pub peer: Option<String>,
}

/// Everything measured in one `vpm bench` run.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub header: Header,
    pub rows: Vec<Row>,
    pub direct: Vec<DirectRow>,
    pub memory: Vec<MemRow>,
    pub notes: Vec<String>,
}

fn e1(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "—".into()
    }
}

fn e2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "—".into()
    }
}

/// Seconds with three significant digits.
fn secs(x: f64) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = (2 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{x:.digits$}")
}

fn opt(x: Option<f64>, f: fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "—".into())
}

fn method_name(m: MethodUsed) -> (&'static str, String) {
    match m {
        MethodUsed::Direct => ("direct", String::new()),
        MethodUsed::Fmm { order } => ("fmm", order.to_string()),
    }
}

/// Least-squares exponent b of t ∝ x^b; None with fewer than two distinct x.
pub fn fit_exponent(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> =
        points.iter().filter(|(x, t)| *x > 0.0 && *t > 0.0).map(|(x, t)| (x.ln(), t.ln())).collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

impl Report {
    /// The tolerance used for the linearity section: the measured one closest to 1e-6.
    fn linearity_tol(&self) -> Option<f64> {
        self.rows.iter().map(|r| r.tol).min_by(|a, b| (a.log10() + 6.0).abs().total_cmp(&(b.log10() + 6.0).abs()))
    }

    /// The results as CSV: one line per measurement, `kind` = auto|fmm (main rows),
    /// direct, or memory; empty cells where a column does not apply.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let head = [
            "kind",
            "case",
            "n",
            "m",
            "self_targets",
            "tol",
            "gradient",
            "threads",
            "method",
            "order",
            "err_vel",
            "err_grad",
            "tree_s",
            "evaluate_s",
            "total_s",
            "points_per_s",
            "interactions_per_s_per_thread",
            "peer_err_vel",
            "peer_err_grad",
            "peer_s",
            "peer_over_ours",
            "peer_error",
            "peak_rss_bytes",
            "rss_before_bytes",
            "repeats",
        ];
        w.write_record(head).expect("in-memory csv");
        let f = |x: f64| format!("{x:e}");
        let of = |x: Option<f64>| x.map(f).unwrap_or_default();
        for r in &self.rows {
            let (m, order) = method_name(r.method);
            let p = r.peer_ok();
            let rec = vec![
                self.header.method.clone(),
                r.case.label(),
                r.case.n.to_string(),
                r.case.m.to_string(),
                r.case.self_targets.to_string(),
                f(r.tol),
                r.gradient.to_string(),
                r.threads.to_string(),
                m.to_string(),
                order,
                f(r.err_vel),
                of(r.err_grad),
                f(r.tree),
                f(r.evaluate),
                f(r.total),
                f(r.points_per_s()),
                String::new(),
                of(p.and_then(|p| p.err_vel)),
                of(p.and_then(|p| p.err_grad)),
                of(p.map(|p| p.seconds)),
                of(p.map(|p| p.seconds / r.total)),
                r.peer.as_ref().and_then(|p| p.error.clone()).unwrap_or_default(),
                String::new(),
                String::new(),
                self.header.repeats.to_string(),
            ];
            w.write_record(&rec).expect("in-memory csv");
        }
        for d in &self.direct {
            let rec = vec![
                "direct".to_string(),
                d.case.label(),
                d.case.n.to_string(),
                d.case.m.to_string(),
                d.case.self_targets.to_string(),
                String::new(),
                d.gradient.to_string(),
                d.threads.to_string(),
                "direct".into(),
                String::new(),
                f(d.err_vel),
                of(d.err_grad),
                String::new(),
                f(d.total),
                f(d.total),
                f(d.case.points() as f64 / d.total),
                f(d.rate_per_thread()),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                d.repeats.to_string(),
            ];
            w.write_record(&rec).expect("in-memory csv");
        }
        for mrow in &self.memory {
            let rec = vec![
                "memory".to_string(),
                mrow.case.label(),
                mrow.case.n.to_string(),
                mrow.case.m.to_string(),
                mrow.case.self_targets.to_string(),
                f(mrow.tol),
                mrow.gradient.to_string(),
                "1".into(),
                self.header.method.clone(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                f(mrow.seconds),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                mrow.peak.to_string(),
                mrow.before.to_string(),
                "1".into(),
            ];
            w.write_record(&rec).expect("in-memory csv");
        }
        String::from_utf8(w.into_inner().expect("in-memory csv")).expect("utf-8 csv")
    }

    /// The results as a markdown report.
    pub fn to_markdown(&self) -> String {
        let h = &self.header;
        let mut s = String::new();
        let _ = writeln!(s, "# rust-vpm benchmark results\n");
        let _ = writeln!(s, "- Date: {}", h.date);
        let _ = writeln!(s, "- Machine: {} logical CPUs (nproc), CPU: {}", h.nproc, h.cpu);
        let _ = writeln!(s, "- Command: `{}`", h.command);
        let _ = writeln!(
            s,
            "- rust-vpm {}, `induce` with `Method::{}`; peer: {}",
            h.version,
            capitalize(&h.method),
            h.peer.as_deref().unwrap_or("not run (no --peer-python)")
        );
        let _ = writeln!(s, "- Inputs (seed {}): {}.", h.seed, b::INPUT_DESCRIPTION);
        let _ = writeln!(
            s,
            "- Times: median of {} repeats; ours = wall clock of the `induce` call (tree = quadtree and lists, \
             evaluate = the rest), peer = the `cfmm2d` call timed in-process with `time.perf_counter` \
             (Python start-up and file I/O excluded). points/s = (N + M) / total (a particle–particle case counts 2N).",
            h.repeats
        );
        let _ = writeln!(
            s,
            "- Achieved error: relative L2 over a random sample of {} targets (u, v together; the four gradient \
             components together). Ours against direct summation of the regularized (Gaussian) kernel; \
             fmm2dpy against the direct *point-vortex* sum, its own kernel (self term dropped).",
            h.sample
        );
        let _ = writeln!(
            s,
            "- Threads: each configuration runs in a rayon pool of that size; the peer with OMP_NUM_THREADS = threads \
             and OMP_WAIT_POLICY=PASSIVE. Thread scaling is meaningful only on an otherwise idle machine."
        );
        for n in &self.notes {
            let _ = writeln!(s, "- Note: {n}");
        }

        // Main table.
        let _ = writeln!(s, "\n## rust-vpm `induce` vs fmm2dpy (same inputs)\n");
        let _ = writeln!(
            s,
            "| case | N | M | tol | grad | thr | method | p | err u,v | err ∇u | tree s | eval s | total s | points/s | peer err u,v | peer err ∇u | peer s | peer/ours |"
        );
        let _ = writeln!(s, "|---|---:|---:|---:|:-:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for r in &self.rows {
            let (m, order) = method_name(r.method);
            let (pe, pg, ps, ratio) = match &r.peer {
                None => ("—".into(), "—".into(), "—".into(), "—".into()),
                Some(p) if p.error.is_some() => ("failed".into(), "—".into(), "—".into(), "—".into()),
                Some(p) => {
                    (opt(p.err_vel, e1), opt(p.err_grad, e1), secs(p.seconds), format!("{:.2}", p.seconds / r.total))
                }
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.0e} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.case.label(),
                fmt_count(r.case.n),
                fmt_count(r.case.m),
                r.tol,
                if r.gradient { "yes" } else { "no" },
                r.threads,
                m,
                order,
                e1(r.err_vel),
                opt(r.err_grad, e1),
                secs(r.tree),
                secs(r.evaluate),
                secs(r.total),
                e2(r.points_per_s()),
                pe,
                pg,
                ps,
                ratio
            );
        }
        let failures: Vec<&Row> =
            self.rows.iter().filter(|r| r.peer.as_ref().is_some_and(|p| p.error.is_some())).collect();
        if !failures.is_empty() {
            let _ = writeln!(s, "\nPeer failures:\n");
            for r in failures {
                let _ = writeln!(
                    s,
                    "- {} tol {:.0e} grad {} thr {}: {}",
                    r.case.label(),
                    r.tol,
                    if r.gradient { "yes" } else { "no" },
                    r.threads,
                    r.peer.as_ref().and_then(|p| p.error.as_deref()).unwrap_or("")
                );
            }
        }

        self.write_targets(&mut s);
        self.write_scaling(&mut s);
        self.write_linearity(&mut s);

        if !self.direct.is_empty() {
            let _ = writeln!(s, "\n## Direct summation (`Method::Direct`, regularized kernel)\n");
            let _ = writeln!(
                s,
                "Interactions = N·M per evaluation; the error column checks it against the reference (same sums, round-off only).\n"
            );
            let _ = writeln!(
                s,
                "| case | N·M | grad | thr | repeats | total s | interactions/s | interactions/s/thread | err u,v |"
            );
            let _ = writeln!(s, "|---|---:|:-:|---:|---:|---:|---:|---:|---:|");
            for d in &self.direct {
                let _ = writeln!(
                    s,
                    "| {} | {:.0e} | {} | {} | {} | {} | {} | {} | {} |",
                    d.case.label(),
                    d.case.interactions(),
                    if d.gradient { "yes" } else { "no" },
                    d.threads,
                    d.repeats,
                    secs(d.total),
                    e2(d.case.interactions() / d.total),
                    e2(d.rate_per_thread()),
                    e1(d.err_vel)
                );
            }
        }

        if !self.memory.is_empty() {
            let _ = writeln!(s, "\n## Peak memory (child process, 1 thread)\n");
            let _ = writeln!(
                s,
                "Peak = VmHWM of a child `vpm bench --single` process after one `induce` (it includes the inputs and \
                 the output arrays); before = VmHWM once the inputs were generated. Bytes per point = peak / (N + M).\n"
            );
            let _ = writeln!(
                s,
                "| case | N + M | tol | grad | peak MiB | before MiB | induce adds MiB | bytes/point | s |"
            );
            let _ = writeln!(s, "|---|---:|---:|:-:|---:|---:|---:|---:|---:|");
            for mrow in &self.memory {
                let mib = |x: u64| format!("{:.1}", x as f64 / 1048576.0);
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.0e} | {} | {} | {} | {} | {:.0} | {} |",
                    mrow.case.label(),
                    fmt_count(mrow.case.points()),
                    mrow.tol,
                    if mrow.gradient { "yes" } else { "no" },
                    mib(mrow.peak),
                    mib(mrow.before),
                    mib(mrow.peak.saturating_sub(mrow.before)),
                    mrow.peak as f64 / mrow.case.points() as f64,
                    secs(mrow.seconds)
                );
            }
        }
        s
    }

    /// The targets, evaluated on what was measured.
    fn write_targets(&self, s: &mut String) {
        let mut lines = Vec::new();
        for case in [Case::st(10_000, 1_000_000), Case::pp(1_000_000)] {
            let cands: Vec<&Row> =
                self.rows.iter().filter(|r| r.case == case && r.gradient && r.threads == 1).collect();
            if cands.is_empty() {
                continue;
            }
            let ours = cands
                .iter()
                .filter(|r| r.err_vel <= 1e-6 && r.err_grad.is_some_and(|e| e <= 1e-6))
                .min_by(|a, b| a.total.total_cmp(&b.total));
            let peer = cands
                .iter()
                .filter_map(|r| r.peer_ok())
                .filter(|p| p.err_vel.is_some_and(|e| e <= 1e-6) && p.err_grad.is_some_and(|e| e <= 1e-6))
                .min_by(|a, b| a.seconds.total_cmp(&b.seconds));
            let verdict = match (ours, peer) {
                (Some(o), Some(p)) => format!(
                    "ours {} s (tol {:.0e}) vs fmm2dpy {} s: {} ({:.2}×)",
                    secs(o.total),
                    o.tol,
                    secs(p.seconds),
                    if o.total < p.seconds { "**faster**" } else { "**slower**" },
                    p.seconds / o.total
                ),
                (Some(o), None) => {
                    format!("ours {} s (tol {:.0e}); no peer result at achieved error ≤ 1e-6", secs(o.total), o.tol)
                }
                (None, _) => "no configuration of ours reached achieved error ≤ 1e-6".into(),
            };
            lines.push(format!(
                "- {} with gradients, 1 thread, fastest run with achieved error ≤ 1e-6: {verdict}",
                case.label()
            ));
        }
        // Thread speed-up (ours) over the configurations of the largest measured case.
        let max_t = self.rows.iter().map(|r| r.threads).max().unwrap_or(1);
        let speedups = |case: Case| -> Vec<f64> {
            self.rows
                .iter()
                .filter(|r| r.threads == max_t && r.case == case)
                .filter_map(|r| {
                    self.rows
                        .iter()
                        .find(|o| o.threads == 1 && o.case == r.case && o.tol == r.tol && o.gradient == r.gradient)
                        .map(|one| one.total / r.total)
                })
                .collect()
        };
        if let Some(case) = self
            .rows
            .iter()
            .filter(|r| max_t > 1 && !speedups(r.case).is_empty())
            .map(|r| r.case)
            .max_by_key(|c| (c.points(), c.n))
        {
            let sp = speedups(case);
            let lo = sp.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = sp.iter().copied().fold(0.0, f64::max);
            lines.push(format!(
                "- {max_t} threads vs 1 at the largest case ({}): {lo:.2}–{hi:.2}× over {} configurations (target ≥ 1.8×; see the scaling table)",
                case.label(),
                sp.len()
            ));
        }
        for g in [false, true] {
            if let Some(d) = self
                .direct
                .iter()
                .filter(|d| d.gradient == g)
                .max_by(|a, b| a.rate_per_thread().total_cmp(&b.rate_per_thread()))
            {
                lines.push(format!(
                    "- Direct path, {}: best {} interactions/s/thread ({}, {} thr); target ≈ 4e8/s/core (velocity)",
                    if g { "with gradient" } else { "velocity" },
                    e2(d.rate_per_thread()),
                    d.case.label(),
                    d.threads
                ));
            }
        }
        if let Some(mrow) = self.memory.iter().max_by_key(|m| m.case.points()) {
            lines.push(format!(
                "- Peak memory at {}: {:.0} bytes per point (target ≤ 1024)",
                mrow.case.label(),
                mrow.peak as f64 / mrow.case.points() as f64
            ));
        }
        if !lines.is_empty() {
            let _ = writeln!(s, "\n## Targets of the issue\n");
            for l in lines {
                let _ = writeln!(s, "{l}");
            }
        }
    }

    fn write_scaling(&self, s: &mut String) {
        let max_t = self.rows.iter().map(|r| r.threads).max().unwrap_or(1);
        if max_t <= 1 || !self.rows.iter().any(|r| r.threads == 1) {
            return;
        }
        let _ = writeln!(s, "\n## Thread scaling: time(1 thread) / time({max_t} threads)\n");
        let _ = writeln!(s, "| case | tol | grad | ours | fmm2dpy |");
        let _ = writeln!(s, "|---|---:|:-:|---:|---:|");
        for r in self.rows.iter().filter(|r| r.threads == max_t) {
            if let Some(one) = self
                .rows
                .iter()
                .find(|o| o.threads == 1 && o.case == r.case && o.tol == r.tol && o.gradient == r.gradient)
            {
                let peer = match (one.peer_ok(), r.peer_ok()) {
                    (Some(a), Some(b)) => format!("{:.2}", a.seconds / b.seconds),
                    _ => "—".into(),
                };
                let _ = writeln!(
                    s,
                    "| {} | {:.0e} | {} | {:.2} | {} |",
                    r.case.label(),
                    r.tol,
                    if r.gradient { "yes" } else { "no" },
                    one.total / r.total,
                    peer
                );
            }
        }
    }

    fn write_linearity(&self, s: &mut String) {
        let Some(tol) = self.linearity_tol() else { return };
        let _ = writeln!(s, "\n## Linearity: seconds per point at tol = {tol:.0e}\n");
        let _ = writeln!(
            s,
            "µs/point = total / (N + M). The exponent b fits t ∝ (N + M)^b by least squares over the rows where the \
             FMM ran, separately for particle–particle (pp) and particles→targets (N→M) series (b ≈ 1: linear cost).\n"
        );
        let kind = |pp: bool| if pp { "pp" } else { "N→M" };
        let mut groups: Vec<(bool, bool, usize)> = Vec::new();
        for r in self.rows.iter().filter(|r| r.tol == tol) {
            let key = (r.case.self_targets, r.gradient, r.threads);
            if !groups.contains(&key) {
                groups.push(key);
            }
        }
        groups.sort_by_key(|&(pp, g, t)| (!pp, g, t));
        let _ = writeln!(s, "| series | grad | thr | case | N + M | method | total s | µs/point |");
        let _ = writeln!(s, "|---|:-:|---:|---|---:|---|---:|---:|");
        let mut fits = Vec::new();
        for &(pp, g, t) in &groups {
            let mut rows: Vec<&Row> = self
                .rows
                .iter()
                .filter(|r| r.tol == tol && r.case.self_targets == pp && r.gradient == g && r.threads == t)
                .collect();
            rows.sort_by_key(|r| (r.case.points(), r.case.n));
            for r in &rows {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {} | {} | {:.3} |",
                    kind(pp),
                    if g { "yes" } else { "no" },
                    t,
                    r.case.label(),
                    fmt_count(r.case.points()),
                    method_name(r.method).0,
                    secs(r.total),
                    r.total / r.case.points() as f64 * 1e6
                );
            }
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| matches!(r.method, MethodUsed::Fmm { .. }))
                .map(|r| (r.case.points() as f64, r.total))
                .collect();
            fits.push((pp, g, t, fit_exponent(&pts), pts.len()));
        }
        let _ = writeln!(s);
        for (pp, g, t, b, n) in fits {
            let _ = writeln!(
                s,
                "- {}, grad {}, {} thread(s): exponent b = {} over {} FMM rows",
                kind(pp),
                if g { "yes" } else { "no" },
                t,
                b.map(|b| format!("{b:.2}")).unwrap_or_else(|| "n/a".into()),
                n
            );
        }
    }

    /// Write results.csv and results.md into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        for (name, text) in [("results.csv", self.to_csv()), ("results.md", self.to_markdown())] {
            let p = dir.join(name);
            std::fs::write(&p, text).map_err(|e| VpmError::io(&p, e))?;
        }
        Ok(())
    }
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().collect::<String>() + c.as_str()).unwrap_or_default()
}

// ---------------------------------------------------------------------------------------
// Machine description

/// `YYYY-MM-DD HH:MM UTC` from seconds since the Unix epoch.
pub fn utc_date(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02} UTC", rem / 3600, rem % 3600 / 60)
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

fn command_line() -> String {
    std::env::args()
        .map(|a| if a.is_empty() || a.contains(char::is_whitespace) { format!("'{a}'") } else { a })
        .collect::<Vec<_>>()
        .join(" ")
}

// ---------------------------------------------------------------------------------------
// Measuring

fn opt_err(name: &'static str, value: impl ToString, reason: impl Into<String>) -> VpmError {
    VpmError::InvalidOption { name, value: value.to_string(), reason: reason.into() }
}

fn pool(threads: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| opt_err("threads", threads, e.to_string()))
}

/// Separate target coordinates (x, y).
type Targets = Option<(Vec<f64>, Vec<f64>)>;

/// The inputs of a case: particles and, unless particle–particle, separate targets.
fn case_inputs(case: Case, seed: u64) -> (Particles, Targets) {
    let p = b::uniform_particles(case.n, seed);
    let t = (!case.self_targets).then(|| b::uniform_points(case.m, seed));
    (p, t)
}

/// The values of `induced` at the sample indices: u, v and the gradient columns.
struct Sampled {
    vel: [Vec<f64>; 2],
    grad: Option<[Vec<f64>; 4]>,
}

fn sample_of(ind: &Induced, idx: &[usize]) -> Sampled {
    let g = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    Sampled {
        vel: [g(&ind.u), g(&ind.v)],
        grad: ind.gradient.as_ref().map(|gr| [g(&gr.dudx), g(&gr.dudy), g(&gr.dvdx), g(&gr.dvdy)]),
    }
}

fn errors(s: &Sampled, reference: &b::Field6) -> (f64, Option<f64>) {
    let grad = s.grad.as_ref().map(|g| [&g[0][..], &g[1][..], &g[2][..], &g[3][..]]);
    b::field_errors([&s.vel[0], &s.vel[1]], grad, reference)
}

struct Timed {
    method: MethodUsed,
    tree: f64,
    evaluate: f64,
    total: f64,
    sampled: Sampled,
}

/// Run `induce` `repeats` times in `pool`; the phase times are those of the median run.
fn time_induce(
    pool: &rayon::ThreadPool,
    p: &Particles,
    tx: &[f64],
    ty: &[f64],
    opts: &EvalOptions,
    repeats: usize,
    idx: &[usize],
) -> Result<Timed> {
    let mut runs = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats.max(1) {
        drop(last.take()); // free the previous output first
        let t0 = Instant::now();
        let ev = pool.install(|| induce(p, tx, ty, opts))?;
        let total = t0.elapsed().as_secs_f64();
        runs.push((total, ev.timings.tree, ev.timings.evaluate, ev.method));
        last = Some(sample_of(&ev.induced, idx));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let totals: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let mid = runs[(runs.len() - 1) / 2];
    Ok(Timed {
        method: mid.3,
        tree: mid.1,
        evaluate: mid.2,
        total: b::median(&totals),
        sampled: last.expect("at least one run"),
    })
}

/// Paths of the .npy files handed to the peer.
struct PeerFiles {
    sources: PathBuf,
    targets: Option<PathBuf>,
    sample: PathBuf,
    reference: PathBuf,
}

impl PeerFiles {
    fn all(&self) -> Vec<&PathBuf> {
        let mut v = vec![&self.sources, &self.sample, &self.reference];
        v.extend(self.targets.iter());
        v
    }
}

fn write_peer_files(
    dir: &Path,
    p: &Particles,
    targets: Option<&(Vec<f64>, Vec<f64>)>,
    idx: &[usize],
    pv: &b::Field6,
) -> Result<PeerFiles> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |e| VpmError::io(path, e)
    };
    let f = PeerFiles {
        sources: dir.join("peer-sources.npy"),
        targets: targets.map(|_| dir.join("peer-targets.npy")),
        sample: dir.join("peer-sample.npy"),
        reference: dir.join("peer-reference.npy"),
    };
    let n = p.len();
    b::write_npy_f64(&f.sources, n, 4, (0..n).flat_map(|i| [p.x[i], p.y[i], p.gamma[i], p.sigma[i]]))
        .map_err(io(&f.sources))?;
    if let (Some(path), Some((tx, ty))) = (&f.targets, targets) {
        b::write_npy_f64(path, tx.len(), 2, tx.iter().zip(ty).flat_map(|(&x, &y)| [x, y])).map_err(io(path))?;
    }
    let ids: Vec<i64> = idx.iter().map(|&i| i as i64).collect();
    b::write_npy_i64(&f.sample, &ids).map_err(io(&f.sample))?;
    b::write_npy_f64(&f.reference, pv.len(), 6, pv.iter().flat_map(|r| r.iter().copied())).map_err(io(&f.reference))?;
    Ok(f)
}

/// Run bench/fmm2d_peer.py once; failures are returned inside the result, not raised.
fn run_peer(
    python: &Path,
    script: &Path,
    files: &PeerFiles,
    tol: f64,
    gradient: bool,
    threads: usize,
    repeats: usize,
) -> (PeerResult, Option<String>) {
    let mut cmd = Command::new(python);
    cmd.arg(script).arg("--sources").arg(&files.sources);
    if let Some(t) = &files.targets {
        cmd.arg("--targets").arg(t);
    }
    cmd.arg("--sample").arg(&files.sample).arg("--reference").arg(&files.reference);
    cmd.arg("--eps").arg(format!("{tol:e}")).arg("--repeats").arg(repeats.to_string());
    if gradient {
        cmd.arg("--gradient");
    }
    let t = threads.to_string();
    cmd.env("OMP_NUM_THREADS", &t)
        .env("OMP_WAIT_POLICY", "PASSIVE")
        .env("OPENBLAS_NUM_THREADS", &t)
        .env("MKL_NUM_THREADS", &t);
    let failed = |msg: String| (PeerResult { error: Some(msg), ..Default::default() }, None);
    let out = match cmd.output() {
        Ok(o) => o,
        Err(e) => return failed(format!("cannot run {}: {e}", python.display())),
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().rev().find(|l| l.trim_start().starts_with('{'));
    let json: Option<serde_json::Value> = line.and_then(|l| serde_json::from_str(l).ok());
    match json {
        Some(v) if v["ok"].as_bool() == Some(true) && out.status.success() => (
            PeerResult {
                seconds: v["seconds"].as_f64().unwrap_or(f64::NAN),
                err_vel: v["err_vel"].as_f64(),
                err_grad: v["err_grad"].as_f64(),
                error: None,
            },
            v["fmm2dpy"].as_str().map(|s| format!("fmm2dpy {s}")),
        ),
        Some(v) => failed(
            v["error"].as_str().map(str::to_string).unwrap_or_else(|| format!("peer exited with {}", out.status)),
        ),
        None => {
            let err = String::from_utf8_lossy(&out.stderr);
            let tail: Vec<&str> = err.lines().rev().take(3).collect();
            failed(format!(
                "peer exited with {} and no JSON: {}",
                out.status,
                tail.into_iter().rev().collect::<Vec<_>>().join(" / ")
            ))
        }
    }
}

fn find_peer_script(given: Option<&PathBuf>) -> Result<PathBuf> {
    if let Some(p) = given {
        return if p.is_file() { Ok(p.clone()) } else { Err(opt_err("peer-script", p.display(), "no such file")) };
    }
    let candidates =
        [PathBuf::from("bench/fmm2d_peer.py"), Path::new(env!("CARGO_MANIFEST_DIR")).join("../bench/fmm2d_peer.py")];
    candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        opt_err(
            "peer-script",
            "bench/fmm2d_peer.py",
            "not found under the current directory or the source tree; pass --peer-script",
        )
    })
}

/// Peak-memory measurement of one case in a child process.
fn run_memory_child(case: Case, tol: f64, method: MethodSel, seed: u64) -> std::result::Result<MemRow, String> {
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    let out = Command::new(exe)
        .args([
            "bench",
            "--single",
            "--sizes",
            &case.spec(),
            "--tols",
            &format!("{tol:e}"),
            "--gradient",
            "on",
            "--thread-counts",
            "1",
        ])
        .args(["--method", method.name(), "--seed", &seed.to_string(), "--repeats", "1"])
        .output()
        .map_err(|e| format!("cannot start the child: {e}"))?;
    if !out.status.success() {
        return Err(format!("child failed ({}): {}", out.status, String::from_utf8_lossy(&out.stderr).trim()));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value =
        stdout.lines().rev().find_map(|l| serde_json::from_str(l).ok()).ok_or("no JSON from the child")?;
    match (v["peak_rss"].as_u64(), v["rss_before"].as_u64()) {
        (Some(peak), Some(before)) => {
            Ok(MemRow { case, tol, gradient: true, peak, before, seconds: v["seconds"].as_f64().unwrap_or(f64::NAN) })
        }
        _ => Err("peak RSS unavailable (needs Linux /proc/self/status)".into()),
    }
}

/// `--single`: one evaluation, then print the peak RSS as JSON.
fn run_single(args: &BenchArgs, case: Case) -> Result<()> {
    let (p, t) = case_inputs(case, args.seed);
    let (tx, ty) = match &t {
        Some((x, y)) => (&x[..], &y[..]),
        None => (&p.x[..], &p.y[..]),
    };
    let gradient = *args.gradient.values().last().expect("non-empty");
    let opts = EvalOptions { tol: args.tols[0], gradient, method: args.method.method() };
    let before = b::peak_rss_bytes();
    let pl = pool(args.threads[0])?;
    let t0 = Instant::now();
    let ev = pl.install(|| induce(&p, tx, ty, &opts))?;
    let seconds = t0.elapsed().as_secs_f64();
    let peak = b::peak_rss_bytes();
    let (m, order) = method_name(ev.method);
    println!(
        "{}",
        serde_json::json!({ "peak_rss": peak, "rss_before": before, "seconds": seconds, "method": m, "order": order, "n": case.n, "m": case.m })
    );
    drop(ev);
    Ok(())
}

/// Run the subcommand.
pub fn run(args: BenchArgs) -> Result<()> {
    let cases: Vec<Case> = if !args.sizes.is_empty() {
        args.sizes.iter().map(|s| parse_case(s)).collect::<Result<_>>()?
    } else if args.quick {
        quick_cases()
    } else {
        full_cases()
    };
    if args.tols.is_empty() {
        return Err(opt_err("tols", "", "give at least one tolerance"));
    }
    for &tol in &args.tols {
        EvalOptions { tol, ..Default::default() }.validate()?;
    }
    if args.threads.is_empty() || args.threads.contains(&0) {
        return Err(opt_err("threads", format!("{:?}", args.threads), "thread counts must be ≥ 1"));
    }
    if args.repeats == 0 {
        return Err(opt_err("repeats", 0, "must be ≥ 1"));
    }
    if args.single {
        return run_single(&args, cases[0]);
    }

    std::fs::create_dir_all(&args.out).map_err(|e| VpmError::io(&args.out, e))?;
    let peer = match &args.peer_python {
        Some(py) => Some((py.clone(), find_peer_script(args.peer_script.as_ref())?)),
        None => None,
    };
    let pools: Vec<(usize, rayon::ThreadPool)> =
        args.threads.iter().map(|&t| pool(t).map(|p| (t, p))).collect::<Result<_>>()?;
    let nproc = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let ref_pool = pool(nproc)?;
    let grads = args.gradient.values();
    let method = args.method.method();

    let mut report = Report {
        header: Header {
            date: utc_date(
                std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0),
            ),
            nproc,
            cpu: cpu_model(),
            command: command_line(),
            version: env!("CARGO_PKG_VERSION").into(),
            repeats: args.repeats,
            sample: args.sample,
            seed: args.seed,
            method: args.method.name().into(),
            peer: peer.as_ref().map(|_| "fmm2dpy".into()),
        },
        ..Default::default()
    };
    let mut written: Vec<PathBuf> = Vec::new();

    for &case in &cases {
        eprintln!("== {} (N = {}, M = {})", case.label(), case.n, case.m);
        let (p, t) = case_inputs(case, args.seed);
        let (tx, ty) = match &t {
            Some((x, y)) => (&x[..], &y[..]),
            None => (&p.x[..], &p.y[..]),
        };
        let idx = b::sample_indices(case.m, args.sample, args.seed);
        let sx: Vec<f64> = idx.iter().map(|&i| tx[i]).collect();
        let sy: Vec<f64> = idx.iter().map(|&i| ty[i]).collect();
        let reference = ref_pool.install(|| b::regularized_reference(&p, &sx, &sy));
        let files = match &peer {
            Some(_) => {
                let pv = ref_pool.install(|| b::point_vortex_reference(&p, &sx, &sy));
                let f = write_peer_files(&args.out, &p, t.as_ref(), &idx, &pv)?;
                written.extend(f.all().into_iter().cloned());
                Some(f)
            }
            None => None,
        };

        for (threads, pl) in &pools {
            for &gradient in &grads {
                for &tol in &args.tols {
                    let opts = EvalOptions { tol, gradient, method };
                    let tm = time_induce(pl, &p, tx, ty, &opts, args.repeats, &idx)?;
                    let (err_vel, err_grad) = errors(&tm.sampled, &reference);
                    let peer_res = match (&peer, &files) {
                        (Some((py, script)), Some(f)) => {
                            let (r, version) = run_peer(py, script, f, tol, gradient, *threads, args.repeats);
                            if let Some(v) = version {
                                report.header.peer = Some(v);
                            }
                            Some(r)
                        }
                        _ => None,
                    };
                    let row = Row {
                        case,
                        tol,
                        gradient,
                        threads: *threads,
                        method: tm.method,
                        err_vel,
                        err_grad,
                        tree: tm.tree,
                        evaluate: tm.evaluate,
                        total: tm.total,
                        peer: peer_res,
                    };
                    eprintln!(
                        "   tol {:.0e} grad {} thr {}: {} err {} / {} total {} s{}",
                        tol,
                        if gradient { "on " } else { "off" },
                        threads,
                        method_name(row.method).0,
                        e1(err_vel),
                        opt(err_grad, e1),
                        secs(row.total),
                        match &row.peer {
                            Some(pr) if pr.error.is_none() => format!(
                                " | fmm2dpy err {} / {} {} s",
                                opt(pr.err_vel, e1),
                                opt(pr.err_grad, e1),
                                secs(pr.seconds)
                            ),
                            Some(pr) => format!(" | fmm2dpy failed: {}", pr.error.as_deref().unwrap_or("")),
                            None => String::new(),
                        }
                    );
                    report.rows.push(row);
                    report.write(&args.out)?;
                }
            }
        }

        let direct_max = args.direct_max.unwrap_or(if args.quick { 1e7 } else { 1e10 });
        if direct_max > 0.0 && case.interactions() <= direct_max {
            let reps = if case.interactions() > 1e9 { 1 } else { args.repeats };
            for (threads, pl) in &pools {
                for &gradient in &grads {
                    let opts = EvalOptions { tol: 1e-6, gradient, method: Method::Direct };
                    let tm = time_induce(pl, &p, tx, ty, &opts, reps, &idx)?;
                    let (err_vel, err_grad) = errors(&tm.sampled, &reference);
                    let d = DirectRow {
                        case,
                        gradient,
                        threads: *threads,
                        repeats: reps,
                        total: tm.total,
                        err_vel,
                        err_grad,
                    };
                    eprintln!(
                        "   direct grad {} thr {}: {} s, {} interactions/s/thread",
                        if gradient { "on " } else { "off" },
                        threads,
                        secs(d.total),
                        e2(d.rate_per_thread())
                    );
                    report.direct.push(d);
                    report.write(&args.out)?;
                }
            }
        }

        if args.memory {
            let tol = args.tols.iter().copied().fold(f64::INFINITY, f64::min);
            match run_memory_child(case, tol, args.method, args.seed) {
                Ok(mrow) => {
                    eprintln!(
                        "   peak RSS {:.1} MiB ({:.0} bytes/point)",
                        mrow.peak as f64 / 1048576.0,
                        mrow.peak as f64 / case.points() as f64
                    );
                    report.memory.push(mrow);
                }
                Err(e) => {
                    eprintln!("   memory: {e}");
                    report.notes.push(format!("memory of {}: {e}", case.label()));
                }
            }
            report.write(&args.out)?;
        }
    }

    if !args.keep_inputs {
        written.sort();
        written.dedup();
        for f in written {
            let _ = std::fs::remove_file(f);
        }
    }
    report.write(&args.out)?;
    eprintln!("wrote {} and {}", args.out.join("results.md").display(), args.out.join("results.csv").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_counts_and_cases() {
        assert_eq!(parse_count("1e4"), Some(10_000));
        assert_eq!(parse_count("10000"), Some(10_000));
        assert_eq!(parse_count("2.5e5"), Some(250_000));
        assert_eq!(parse_count("1_000"), Some(1000));
        assert_eq!(parse_count("0"), None);
        assert_eq!(parse_count("1.5"), None);
        assert_eq!(parse_count("x"), None);
        assert_eq!(parse_case("1e3").unwrap(), Case::pp(1000));
        assert_eq!(parse_case("1e3:self").unwrap(), Case::pp(1000));
        assert_eq!(parse_case("1e4:1e6").unwrap(), Case::st(10_000, 1_000_000));
        assert!(parse_case("1e4:1e6:3").is_err());
        assert!(parse_case("a:b").is_err());
        assert_eq!(fmt_count(1_000_000), "1e6");
        assert_eq!(fmt_count(1), "1");
        assert_eq!(fmt_count(250), "250");
        assert_eq!(fmt_count(1500), "1500");
        assert_eq!(fmt_count(250_000), "2.5e5");
        assert_eq!(fmt_count(1_010_000), "1.01e6");
        assert_eq!(fmt_count(1000), "1e3");
        for c in full_cases().into_iter().chain(quick_cases()) {
            assert_eq!(parse_case(&c.spec()).unwrap(), c);
        }
        assert_eq!(Case::pp(10).points(), 20);
    }

    #[test]
    fn date_formatting() {
        assert_eq!(utc_date(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc_date(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc_date(1_700_000_000), "2023-11-14 22:13 UTC");
    }

    #[test]
    fn exponent_fit() {
        let lin: Vec<(f64, f64)> = [1e3, 1e4, 1e5].iter().map(|&x| (x, 2e-7 * x)).collect();
        assert!((fit_exponent(&lin).unwrap() - 1.0).abs() < 1e-12);
        let quad: Vec<(f64, f64)> = [1e3, 1e4].iter().map(|&x| (x, x * x)).collect();
        assert!((fit_exponent(&quad).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(fit_exponent(&[(1.0, 1.0)]), None);
        assert_eq!(secs(1.234567), "1.23");
        assert_eq!(secs(0.0123456), "0.0123");
        assert_eq!(secs(123.4), "123");
    }

    fn sample_report() -> Report {
        let mut r = Report {
            header: Header {
                repeats: 3,
                sample: 100,
                method: "auto".into(),
                command: "vpm bench".into(),
                ..Default::default()
            },
            ..Default::default()
        };
        for (case, t) in [
            (Case::pp(1000), 0.002),
            (Case::pp(10_000), 0.02),
            (Case::st(10_000, 1_000_000), 1.0),
            (Case::pp(1_000_000), 4.0),
        ] {
            for threads in [1, 2] {
                r.rows.push(Row {
                    case,
                    tol: 1e-6,
                    gradient: true,
                    threads,
                    method: MethodUsed::Fmm { order: 20 },
                    err_vel: 3e-8,
                    err_grad: Some(4e-7),
                    tree: 0.1 * t,
                    evaluate: 0.9 * t,
                    total: t / threads as f64,
                    peer: Some(PeerResult { seconds: 2.0 * t, err_vel: Some(1e-9), err_grad: Some(2e-9), error: None }),
                });
            }
        }
        r.rows.push(Row {
            case: Case::pp(1000),
            tol: 1e-3,
            gradient: false,
            threads: 1,
            method: MethodUsed::Direct,
            err_vel: 1e-16,
            err_grad: None,
            tree: 0.0,
            evaluate: 0.001,
            total: 0.001,
            peer: Some(PeerResult { error: Some("boom".into()), ..Default::default() }),
        });
        r.direct.push(DirectRow {
            case: Case::pp(10_000),
            gradient: false,
            threads: 1,
            repeats: 3,
            total: 0.25,
            err_vel: 0.0,
            err_grad: None,
        });
        r.memory.push(MemRow {
            case: Case::pp(1_000_000),
            tol: 1e-9,
            gradient: true,
            peak: 400 << 20,
            before: 100 << 20,
            seconds: 5.0,
        });
        r
    }

    #[test]
    fn csv_has_one_line_per_measurement() {
        let r = sample_report();
        let csv = r.to_csv();
        let mut rd = csv::Reader::from_reader(csv.as_bytes());
        let head = rd.headers().unwrap().clone();
        assert_eq!(&head[0], "kind");
        let recs: Vec<csv::StringRecord> = rd.records().map(|x| x.unwrap()).collect();
        assert_eq!(recs.len(), r.rows.len() + r.direct.len() + r.memory.len());
        assert!(recs.iter().all(|x| x.len() == head.len()));
        let col = |name: &str| head.iter().position(|h| h == name).unwrap();
        assert_eq!(&recs[0][col("case")], "pp 1e3");
        assert_eq!(&recs[0][col("order")], "20");
        assert_eq!(recs[0][col("peer_over_ours")].parse::<f64>().unwrap(), 2.0);
        let d = &recs[r.rows.len()];
        assert_eq!(&d[col("kind")], "direct");
        assert_eq!(d[col("interactions_per_s_per_thread")].parse::<f64>().unwrap(), 4e8);
        let m = &recs[recs.len() - 1];
        assert_eq!(m[col("peak_rss_bytes")].parse::<u64>().unwrap(), 400 << 20);
        assert_eq!(&recs[r.rows.len() - 1][col("peer_error")], "boom");
    }

    #[test]
    fn markdown_has_all_sections_and_verdicts() {
        let md = sample_report().to_markdown();
        for needle in [
            "# rust-vpm benchmark results",
            "median of 3 repeats",
            "σ = 1/√N",
            "point-vortex",
            "| pp 1e4 | 1e4 | 1e4 | 1e-6 | yes | 1 | fmm | 20 | 3.0e-8 | 4.0e-7 |",
            "## Targets of the issue",
            "1e4→1e6 with gradients, 1 thread",
            "**faster** (2.00×)",
            "2 threads vs 1 at the largest case (pp 1e6): 2.00–2.00× over 1 configurations",
            "## Thread scaling",
            "## Linearity: seconds per point at tol = 1e-6",
            "pp, grad yes, 1 thread(s): exponent b = 1.11 over 3 FMM rows",
            "## Direct summation",
            "4.00e8",
            "## Peak memory",
            "| pp 1e6 | 2e6 | 1e-9 | yes | 400.0 | 100.0 | 300.0 | 210 |",
            "Peer failures",
            "boom",
        ] {
            assert!(md.contains(needle), "missing {needle:?} in\n{md}");
        }
        // Every table row has as many cells as its header.
        let mut cols = 0;
        for line in md.lines().filter(|l| l.starts_with('|')) {
            let n = line.matches('|').count();
            if line.starts_with("|---") || line.starts_with("|:-") {
                assert_eq!(n, cols, "{line}");
            } else if cols == 0 || n != cols {
                cols = n;
            }
        }
    }

    #[test]
    fn report_is_written_to_disk() {
        let dir = tempfile::tempdir().unwrap();
        sample_report().write(dir.path()).unwrap();
        assert!(std::fs::read_to_string(dir.path().join("results.md")).unwrap().contains("Linearity"));
        assert!(std::fs::read_to_string(dir.path().join("results.csv")).unwrap().starts_with("kind,case"));
    }

    #[derive(clap::Parser)]
    struct Wrap {
        #[command(flatten)]
        a: BenchArgs,
    }

    #[test]
    fn end_to_end_small_run_writes_tables() {
        use clap::Parser;
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_str().unwrap();
        let w = Wrap::parse_from([
            "bench",
            "--sizes",
            "300,200:400",
            "--tols",
            "1e-6",
            "--thread-counts",
            "1,2",
            "--repeats",
            "1",
            "--sample",
            "50",
            "--out",
            out,
        ]);
        assert_eq!(w.a.threads, vec![1, 2]);
        run(w.a).unwrap();
        let md = std::fs::read_to_string(dir.path().join("results.md")).unwrap();
        assert!(md.contains("| pp 300 |") && md.contains("| 200→400 |"), "{md}");
        assert!(md.contains("## Direct summation"));
        let csv = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
        // 2 cases × 2 gradient settings × 2 thread counts, main rows and direct rows.
        assert_eq!(csv.lines().count(), 1 + 8 + 8);
        assert!(Wrap::try_parse_from(["bench", "--quick", "--sizes", "10"]).is_err());
    }
}
