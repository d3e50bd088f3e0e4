//! `vpm bench`: time rust-vpm's `induce` (FMM / cost-model auto) and its direct path on
//! seeded uniform inputs, measure the achieved error against direct summation on a sample
//! of targets, and run the Flatiron FMM2D (`fmm2dpy`, through `bench/fmm2d_peer.py`) on the
//! very same inputs, side by side. Writes `results.csv` and `results.md` into `--out`
//! (rewritten after every measurement, so an interrupted run keeps what it measured).
//!
//! Inputs and error definitions are in [`rust_vpm::bench`]; `bench/README.md` explains the
//! columns. Peak memory (`--memory`) is measured in a child `vpm bench --single` process
//! that reads its own `VmHWM` from /proc/self/status after one evaluation.
//!
//! `args.rs` is the command line, `cases.rs` the cases, `measure.rs` the timing, `peer.rs`
//! the peer, `memory.rs` the child process, `report.rs` (CSV) and `markdown.rs` the tables.

pub mod args;
pub mod cases;
pub mod coupled;
pub mod machine;
pub mod markdown;
pub mod measure;
pub mod memory;
pub mod peer;
pub mod report;

use crate::cli::bench::args::BenchArgs;
use crate::cli::bench::cases::{full_cases, parse_case, quick_cases, Case};
use crate::cli::bench::machine::{command_line, cpu_model, utc_date};
use crate::cli::bench::measure::{case_inputs, errors, opt_err, pool, time_induce, Targets};
use crate::cli::bench::memory::{run_memory_child, run_single};
use crate::cli::bench::peer::{find_peer_script, run_peer, write_peer_files, PeerFiles};
use crate::cli::bench::report::{e1, e2, method_name, opt, secs, DirectRow, Header, Report, Row};
use rust_vpm::bench as b;
use rust_vpm::{EvalOptions, Method, Particles, Result, VpmError};
use std::path::{Path, PathBuf};

/// The peer's interpreter and driver script.
type Peer = (PathBuf, PathBuf);

/// Run the subcommand.
pub fn run(args: BenchArgs) -> Result<()> {
    if args.coupled {
        return coupled::run(&args);
    }
    let cases = checked_cases(&args)?;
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
    let mut report = Report { header: header(&args, nproc, peer.is_some()), ..Default::default() };
    let mut written: Vec<PathBuf> = Vec::new();

    for &case in &cases {
        eprintln!("== {} (N = {}, M = {})", case.label(), case.n, case.m);
        let inputs = CaseInputs::new(&args, case, &ref_pool, peer.as_ref(), &mut written)?;
        main_rows(&args, &inputs, &pools, peer.as_ref(), &mut report)?;
        direct_rows(&args, &inputs, &pools, &mut report)?;
        if args.memory {
            memory_row(&args, case, &mut report)?;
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

impl Report {
    /// Write results.csv and results.md into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        for (name, text) in [("results.csv", self.to_csv()), ("results.md", self.to_markdown())] {
            let p = dir.join(name);
            std::fs::write(&p, text).map_err(|e| VpmError::io(&p, e))?;
        }
        Ok(())
    }
}

/// The cases to run, after checking the other arguments.
fn checked_cases(args: &BenchArgs) -> Result<Vec<Case>> {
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
    Ok(cases)
}

/// The report's header for this invocation on `nproc` CPUs.
fn header(args: &BenchArgs, nproc: usize, with_peer: bool) -> Header {
    Header {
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
        peer: with_peer.then(|| "fmm2dpy".into()),
    }
}

/// A case's inputs, error sample and reference values, and the peer's files of them.
struct CaseInputs {
    case: Case,
    p: Particles,
    t: Targets,
    idx: Vec<usize>,
    reference: b::Field6,
    files: Option<PeerFiles>,
}

impl CaseInputs {
    /// The inputs of `case`; the reference sums run in `ref_pool`. With a peer, its input
    /// files are written and added to `written`.
    fn new(
        args: &BenchArgs,
        case: Case,
        ref_pool: &rayon::ThreadPool,
        peer: Option<&Peer>,
        written: &mut Vec<PathBuf>,
    ) -> Result<Self> {
        let (p, t) = case_inputs(case, args.seed);
        let (tx, ty) = targets(&p, &t);
        let idx = b::sample_indices(case.m, args.sample, args.seed);
        let sx: Vec<f64> = idx.iter().map(|&i| tx[i]).collect();
        let sy: Vec<f64> = idx.iter().map(|&i| ty[i]).collect();
        let reference = ref_pool.install(|| b::regularized_reference(&p, &sx, &sy));
        let files = match peer {
            Some(_) => {
                let pv = ref_pool.install(|| b::point_vortex_reference(&p, &sx, &sy));
                let f = write_peer_files(&args.out, &p, t.as_ref(), &idx, &pv)?;
                written.extend(f.all().into_iter().cloned());
                Some(f)
            }
            None => None,
        };
        Ok(CaseInputs { case, p, t, idx, reference, files })
    }
}

/// The target coordinates of a case: its own targets, or the particles themselves.
fn targets<'a>(p: &'a Particles, t: &'a Targets) -> (&'a [f64], &'a [f64]) {
    match t {
        Some((x, y)) => (&x[..], &y[..]),
        None => (&p.x[..], &p.y[..]),
    }
}

/// The main rows of a case: every thread count, gradient setting and tolerance, ours and
/// the peer's; the report is rewritten after each.
fn main_rows(
    args: &BenchArgs,
    inputs: &CaseInputs,
    pools: &[(usize, rayon::ThreadPool)],
    peer: Option<&Peer>,
    report: &mut Report,
) -> Result<()> {
    let (tx, ty) = targets(&inputs.p, &inputs.t);
    for (threads, pl) in pools {
        for &gradient in &args.gradient.values() {
            for &tol in &args.tols {
                let opts = EvalOptions { tol, gradient, method: args.method.method() };
                let tm = time_induce(pl, &inputs.p, tx, ty, &opts, args.repeats, &inputs.idx)?;
                let (err_vel, err_grad) = errors(&tm.sampled, &inputs.reference);
                let peer_res = match (peer, &inputs.files) {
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
                    case: inputs.case,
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
                log_row(&row);
                report.rows.push(row);
                report.write(&args.out)?;
            }
        }
    }
    Ok(())
}

/// One line of progress on stderr for a main row.
fn log_row(row: &Row) {
    eprintln!(
        "   tol {:.0e} grad {} thr {}: {} err {} / {} total {} s{}",
        row.tol,
        if row.gradient { "on " } else { "off" },
        row.threads,
        method_name(row.method).0,
        e1(row.err_vel),
        opt(row.err_grad, e1),
        secs(row.total),
        match &row.peer {
            Some(pr) if pr.error.is_none() => {
                format!(" | fmm2dpy err {} / {} {} s", opt(pr.err_vel, e1), opt(pr.err_grad, e1), secs(pr.seconds))
            }
            Some(pr) => format!(" | fmm2dpy failed: {}", pr.error.as_deref().unwrap_or("")),
            None => String::new(),
        }
    );
}

/// The direct path of a case, for cases up to `--direct-max` interactions (timed once
/// above 1e9).
fn direct_rows(
    args: &BenchArgs,
    inputs: &CaseInputs,
    pools: &[(usize, rayon::ThreadPool)],
    report: &mut Report,
) -> Result<()> {
    let case = inputs.case;
    let direct_max = args.direct_max.unwrap_or(if args.quick { 1e7 } else { 1e10 });
    if !(direct_max > 0.0 && case.interactions() <= direct_max) {
        return Ok(());
    }
    let (tx, ty) = targets(&inputs.p, &inputs.t);
    let reps = if case.interactions() > 1e9 { 1 } else { args.repeats };
    for (threads, pl) in pools {
        for &gradient in &args.gradient.values() {
            let opts = EvalOptions { tol: 1e-6, gradient, method: Method::Direct };
            let tm = time_induce(pl, &inputs.p, tx, ty, &opts, reps, &inputs.idx)?;
            let (err_vel, err_grad) = errors(&tm.sampled, &inputs.reference);
            let d = DirectRow { case, gradient, threads: *threads, repeats: reps, total: tm.total, err_vel, err_grad };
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
    Ok(())
}

/// The peak memory of `case` at the tightest tolerance, in a child process; a failure is
/// a note in the report.
fn memory_row(args: &BenchArgs, case: Case, report: &mut Report) -> Result<()> {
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
    report.write(&args.out)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn report_is_written_to_disk() {
        let dir = tempfile::tempdir().unwrap();
        crate::cli::bench::report::fixtures::sample_report().write(dir.path()).unwrap();
        assert!(std::fs::read_to_string(dir.path().join("results.md")).unwrap().contains("Linearity"));
        assert!(std::fs::read_to_string(dir.path().join("results.csv")).unwrap().starts_with("kind,case"));
    }
}
