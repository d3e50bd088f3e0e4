//! `vpm bench --coupled`: the library's cost of one coupled step (no OpenFOAM), per mesh
//! point and per particle, for several particle counts, grid sizes and thread counts
//! (rust_vpm::bench::coupled describes the step). Writes `coupled.csv` and `coupled.md`
//! into `--out`; peak memory with `--memory` (a child process per case, 1 thread).

use crate::cli::bench::args::BenchArgs;
use crate::cli::bench::cases::{fmt_count, parse_case, Case};
use crate::cli::bench::machine::{command_line, cpu_model, utc_date};
use crate::cli::bench::measure::{opt_err, pool};
use rust_vpm::bench::coupled::{CoupledStep, StepTimes};
use rust_vpm::bench::{current_rss_bytes, median, peak_rss_bytes};
use rust_vpm::{Result, VpmError};
use std::fmt::Write as _;
use std::process::Command;

/// One case at one thread count: medians over the repeats of each run's median step.
struct Row {
    particles: usize,
    cells: usize,
    points: usize,
    threads: usize,
    step: StepTimes,
}

impl Row {
    fn per_point_us(&self) -> f64 {
        self.step.total() / self.points as f64 * 1e6
    }
    /// (advance + rates) over particles and RK4 stages (four per step; the rates are the
    /// next step's first stage).
    fn per_particle_stage_us(&self) -> f64 {
        (self.step.advance + self.step.rates) / (4.0 * self.particles as f64) * 1e6
    }
}

/// Peak and growth of the resident set in a child run of one case.
struct Memory {
    case: Case,
    particles: usize,
    points: usize,
    before: u64,
    peak: u64,
    after_first: u64,
    after_last: u64,
    steps: usize,
}

/// Run the coupled benchmark.
pub fn run(args: &BenchArgs) -> Result<()> {
    let cases = coupled_cases(args)?;
    if args.single {
        return single(args, cases[0]);
    }
    std::fs::create_dir_all(&args.out).map_err(|e| VpmError::io(&args.out, e))?;
    let mut rows = Vec::new();
    let mut memory = Vec::new();
    for &case in &cases {
        for &threads in &args.threads {
            eprintln!("== coupled {} particles, {} cells, {threads} thread(s)", fmt_count(case.n), fmt_count(case.m));
            rows.push(measure(args, case, threads)?);
        }
        if args.memory {
            memory.push(child_memory(args, case)?);
        }
        write(args, &rows, &memory)?;
    }
    eprintln!("wrote {} and {}", args.out.join("coupled.md").display(), args.out.join("coupled.csv").display());
    Ok(())
}

fn coupled_cases(args: &BenchArgs) -> Result<Vec<Case>> {
    let cases: Vec<Case> = if args.sizes.is_empty() {
        let ns = [500, 2_000, 10_000, 100_000];
        let ms = [4_000, 40_000, 400_000, 1_000_000];
        ns.iter().flat_map(|&n| ms.iter().map(move |&m| Case::st(n, m))).collect()
    } else {
        args.sizes.iter().map(|s| parse_case(s)).collect::<Result<_>>()?
    };
    if let Some(c) = cases.iter().find(|c| c.self_targets) {
        return Err(opt_err("sizes", c.spec(), "--coupled takes N:M, N particles and M grid cells"));
    }
    if args.threads.is_empty() || args.threads.contains(&0) {
        return Err(opt_err("threads", format!("{:?}", args.threads), "thread counts must be ≥ 1"));
    }
    if args.repeats == 0 || args.steps == 0 {
        return Err(opt_err("repeats/steps", format!("{}/{}", args.repeats, args.steps), "must be ≥ 1"));
    }
    Ok(cases)
}

/// `repeats` fresh runs of one untimed and `steps` timed steps each, in a pool of `threads`.
fn measure(args: &BenchArgs, case: Case, threads: usize) -> Result<Row> {
    let pl = pool(threads)?;
    let mut runs: Vec<(StepTimes, usize, usize)> = Vec::new();
    let (mut particles, mut cells) = (0, 0);
    for _ in 0..args.repeats {
        let mut s = CoupledStep::new(case.n, case.m, args.compressible)?;
        let steps: Vec<StepTimes> = pl.install(|| -> Result<Vec<StepTimes>> {
            s.step()?;
            (0..args.steps).map(|_| s.step()).collect()
        })?;
        (particles, cells) = (s.particles(), s.cells());
        runs.push((median_step(&steps), s.points(), s.particles()));
    }
    let step = median_step(&runs.iter().map(|r| r.0).collect::<Vec<_>>());
    let points = runs[0].1;
    Ok(Row { particles, cells, points, threads, step })
}

/// The median of each part, and of the total as the sum of the medians.
fn median_step(steps: &[StepTimes]) -> StepTimes {
    let part = |k: usize| median(&steps.iter().map(|s| s.parts()[k]).collect::<Vec<_>>());
    StepTimes { advance: part(0), rates: part(1), centres: part(2), segments: part(3), cells: part(4) }
}

/// `--single`: one run of the first case on 1 thread; print the resident set as JSON.
fn single(args: &BenchArgs, case: Case) -> Result<()> {
    let before = current_rss_bytes();
    let mut s = CoupledStep::new(case.n, case.m, args.compressible)?;
    let pl = pool(1)?;
    let (first, last) = pl.install(|| -> Result<(Option<u64>, Option<u64>)> {
        s.step()?;
        let first = current_rss_bytes();
        for _ in 0..args.steps {
            s.step()?;
        }
        Ok((first, current_rss_bytes()))
    })?;
    let json = serde_json::json!({
        "before": before, "peak": peak_rss_bytes(), "after_first": first, "after_last": last,
        "particles": s.particles(), "points": s.points(),
    });
    println!("{json}");
    Ok(())
}

fn child_memory(args: &BenchArgs, case: Case) -> Result<Memory> {
    let exe = std::env::current_exe().map_err(|e| opt_err("memory", "current_exe", e.to_string()))?;
    let mut cmd = Command::new(exe);
    cmd.args(["bench", "--coupled", "--single", "--sizes", &case.spec(), "--steps", &args.steps.to_string()]);
    if args.compressible {
        cmd.arg("--compressible");
    }
    let out = cmd.output().map_err(|e| opt_err("memory", "child", e.to_string()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = text
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .ok_or_else(|| opt_err("memory", "child", String::from_utf8_lossy(&out.stderr).trim().to_string()))?;
    let get = |k: &str| v[k].as_u64().ok_or_else(|| opt_err("memory", k, "unavailable (needs /proc/self/status)"));
    Ok(Memory {
        case,
        particles: get("particles")? as usize,
        points: get("points")? as usize,
        before: get("before")?,
        peak: get("peak")?,
        after_first: get("after_first")?,
        after_last: get("after_last")?,
        steps: args.steps,
    })
}

fn write(args: &BenchArgs, rows: &[Row], memory: &[Memory]) -> Result<()> {
    let mut csv = String::from(
        "particles,cells,points,threads,step_ms,us_per_point,us_per_particle_stage,advance_ms,rates_ms,centres_ms,segments_ms,cells_ms\n",
    );
    for r in rows {
        let [a, b, c, d, e] = r.step.parts().map(|x| x * 1e3);
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.4},{:.5},{:.5},{a:.4},{b:.4},{c:.4},{d:.4},{e:.4}",
            r.particles,
            r.cells,
            r.points,
            r.threads,
            r.step.total() * 1e3,
            r.per_point_us(),
            r.per_particle_stage_us()
        );
    }
    let path = args.out.join("coupled.csv");
    std::fs::write(&path, csv).map_err(|e| VpmError::io(&path, e))?;
    let path = args.out.join("coupled.md");
    std::fs::write(&path, markdown(args, rows, memory)).map_err(|e| VpmError::io(&path, e))
}

fn markdown(args: &BenchArgs, rows: &[Row], memory: &[Memory]) -> String {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let mut md = format!(
        "# One coupled step, library only (`vpm bench --coupled`)\n\n`{}`, {} on {} ({} CPUs).\n\n\
         A Lamb–Oseen core (Γ 0.5 m²/s, r_c 0.1 m, ν 1e-4) on particles, σ = spacing, FMM tol 1e-4, in the\n\
         convected-vortex channel (10 m × 4 m) on a uniform grid; ũ = (1, 0); Δt = h/3. A step: advance (RK4 with\n\
         PSE, remeshing when due), rates (û_p, Γ̇), centres (û at cell and face centres), segments (û, ∇û, ∂û/∂t,\n\
         ∇²û at the face segments' quadrature points and the source's line integrals){}. Medians of {} runs of\n\
         {} steps each; points = mesh points evaluated per step.\n\n\
         | particles | cells | points | threads | step (ms) | µs / point | µs / particle / RK stage | advance | rates | centres | segments | cells | 2 threads vs 1 |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        command_line(),
        utc_date(now),
        cpu_model(),
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        if args.compressible { ", cells (û, ∇û, ∂û/∂t and the acceleration at the cell centres)" } else { "" },
        args.repeats,
        args.steps,
    );
    for r in rows {
        let one = rows.iter().find(|o| o.threads == 1 && o.particles == r.particles && o.cells == r.cells);
        let speedup = match one {
            Some(o) if r.threads > 1 => format!("{:.2}×", o.step.total() / r.step.total()),
            _ => String::new(),
        };
        let [a, b, c, d, e] = r.step.parts().map(|x| x * 1e3);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.2} | {:.3} | {:.3} | {a:.2} | {b:.2} | {c:.2} | {d:.2} | {e:.2} | {speedup} |",
            r.particles,
            r.cells,
            r.points,
            r.threads,
            r.step.total() * 1e3,
            r.per_point_us(),
            r.per_particle_stage_us()
        );
    }
    if !memory.is_empty() {
        md += "\nResident memory of one run (1 thread, a child process per case): peak over the run, and the \
               growth between the first and the last step.\n\n| particles | cells | points | peak (MiB) | \
               bytes / (particle + point) | growth over the steps (KiB) |\n|---:|---:|---:|---:|---:|---:|\n";
        for m in memory {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.1} | {:.0} | {} over {} steps |",
                m.particles,
                fmt_count(m.case.m),
                m.points,
                m.peak as f64 / 1048576.0,
                m.peak.saturating_sub(m.before) as f64 / (m.particles + m.points) as f64,
                (m.after_last as i64 - m.after_first as i64) / 1024,
                m.steps
            );
        }
    }
    md
}
