//! Peak memory of one evaluation, measured in a child `vpm bench --single` process.

use crate::cli::bench::args::{BenchArgs, MethodSel};
use crate::cli::bench::cases::Case;
use crate::cli::bench::measure::{case_inputs, pool};
use crate::cli::bench::report::{method_name, MemRow};
use rust_vpm::bench as b;
use rust_vpm::{induce, EvalOptions, Result};
use std::process::Command;
use std::time::Instant;

/// Peak-memory measurement of one case in a child process.
pub fn run_memory_child(case: Case, tol: f64, method: MethodSel, seed: u64) -> std::result::Result<MemRow, String> {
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
pub fn run_single(args: &BenchArgs, case: Case) -> Result<()> {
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
