//! The markdown report of `vpm bench` (`results.md`).

use crate::cli::bench::cases::{fmt_count, Case};
use crate::cli::bench::report::{e1, e2, fit_exponent, method_name, opt, secs, Report, Row};
use rust_vpm::bench as b;
use rust_vpm::MethodUsed;
use std::fmt::Write as _;

impl Report {
    /// The results as a markdown report.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        self.write_header(&mut s);
        self.write_main_table(&mut s);
        self.write_peer_failures(&mut s);
        self.write_targets(&mut s);
        self.write_scaling(&mut s);
        self.write_linearity(&mut s);
        self.write_direct(&mut s);
        self.write_memory(&mut s);
        s
    }

    /// Date, machine, command, inputs and how everything was measured.
    fn write_header(&self, s: &mut String) {
        let h = &self.header;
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
    }

    /// Ours against fmm2dpy, one line per configuration.
    fn write_main_table(&self, s: &mut String) {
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
    }

    /// The configurations where the peer failed, and why.
    fn write_peer_failures(&self, s: &mut String) {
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
    }

    /// The direct path's rates, if it was timed.
    fn write_direct(&self, s: &mut String) {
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
    }

    /// The peak memory of the child processes, if measured.
    fn write_memory(&self, s: &mut String) {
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
    }

    /// The targets, evaluated on what was measured.
    fn write_targets(&self, s: &mut String) {
        let mut lines = self.accuracy_targets();
        lines.extend(self.speedup_target());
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

    /// For the two target cases, the fastest configuration of ours and of the peer with
    /// achieved error ≤ 1e-6 (gradients, 1 thread).
    fn accuracy_targets(&self) -> Vec<String> {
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
        lines
    }

    /// The thread speed-up (ours) over the configurations of the largest measured case.
    fn speedup_target(&self) -> Option<String> {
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
        let case = self
            .rows
            .iter()
            .filter(|r| max_t > 1 && !speedups(r.case).is_empty())
            .map(|r| r.case)
            .max_by_key(|c| (c.points(), c.n))?;
        let sp = speedups(case);
        let lo = sp.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = sp.iter().copied().fold(0.0, f64::max);
        Some(format!(
                "- {max_t} threads vs 1 at the largest case ({}): {lo:.2}–{hi:.2}× over {} configurations (target ≥ 1.8×; see the scaling table)",
                case.label(),
                sp.len()
        ))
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
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().collect::<String>() + c.as_str()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use crate::cli::bench::report::fixtures::sample_report;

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
}
