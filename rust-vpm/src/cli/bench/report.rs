//! What `vpm bench` measured, and the CSV table of it (`results.csv`); the markdown report
//! is in `markdown.rs`, and both are written by `Report::write` in `mod.rs`.

use crate::cli::bench::cases::Case;
use rust_vpm::MethodUsed;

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
    pub fn points_per_s(&self) -> f64 {
        self.case.points() as f64 / self.total
    }
    pub fn peer_ok(&self) -> Option<&PeerResult> {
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
    pub fn rate_per_thread(&self) -> f64 {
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

/// A number with two significant digits, "—" if not finite.
pub fn e1(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "—".into()
    }
}

/// A number with three significant digits, "—" if not finite.
pub fn e2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "—".into()
    }
}

/// Seconds with three significant digits.
pub fn secs(x: f64) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = (2 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{x:.digits$}")
}

/// `f(x)`, "—" without a value.
pub fn opt(x: Option<f64>, f: fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "—".into())
}

/// The method's name and expansion order (empty for direct summation).
pub fn method_name(m: MethodUsed) -> (&'static str, String) {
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

/// The columns of `results.csv`.
const CSV_COLUMNS: [&str; 25] = [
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

/// A CSV number: shortest round-trip exponent form.
fn sci(x: f64) -> String {
    format!("{x:e}")
}

/// [`sci`], or an empty cell without a value.
fn opt_sci(x: Option<f64>) -> String {
    x.map(sci).unwrap_or_default()
}

impl Report {
    /// The tolerance used for the linearity section: the measured one closest to 1e-6.
    pub fn linearity_tol(&self) -> Option<f64> {
        self.rows.iter().map(|r| r.tol).min_by(|a, b| (a.log10() + 6.0).abs().total_cmp(&(b.log10() + 6.0).abs()))
    }

    /// The results as CSV: one line per measurement, `kind` = auto|fmm (main rows),
    /// direct, or memory; empty cells where a column does not apply.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(CSV_COLUMNS).expect("in-memory csv");
        for r in &self.rows {
            w.write_record(self.main_record(r)).expect("in-memory csv");
        }
        for d in &self.direct {
            w.write_record(direct_record(d)).expect("in-memory csv");
        }
        for mrow in &self.memory {
            w.write_record(self.memory_record(mrow)).expect("in-memory csv");
        }
        String::from_utf8(w.into_inner().expect("in-memory csv")).expect("utf-8 csv")
    }

    /// The CSV record of a main row (ours, with the peer's results).
    fn main_record(&self, r: &Row) -> Vec<String> {
        let (m, order) = method_name(r.method);
        let p = r.peer_ok();
        vec![
            self.header.method.clone(),
            r.case.label(),
            r.case.n.to_string(),
            r.case.m.to_string(),
            r.case.self_targets.to_string(),
            sci(r.tol),
            r.gradient.to_string(),
            r.threads.to_string(),
            m.to_string(),
            order,
            sci(r.err_vel),
            opt_sci(r.err_grad),
            sci(r.tree),
            sci(r.evaluate),
            sci(r.total),
            sci(r.points_per_s()),
            String::new(),
            opt_sci(p.and_then(|p| p.err_vel)),
            opt_sci(p.and_then(|p| p.err_grad)),
            opt_sci(p.map(|p| p.seconds)),
            opt_sci(p.map(|p| p.seconds / r.total)),
            r.peer.as_ref().and_then(|p| p.error.clone()).unwrap_or_default(),
            String::new(),
            String::new(),
            self.header.repeats.to_string(),
        ]
    }

    /// The CSV record of a peak-memory measurement.
    fn memory_record(&self, mrow: &MemRow) -> Vec<String> {
        let mut rec = vec![
            "memory".to_string(),
            mrow.case.label(),
            mrow.case.n.to_string(),
            mrow.case.m.to_string(),
            mrow.case.self_targets.to_string(),
            sci(mrow.tol),
            mrow.gradient.to_string(),
            "1".into(),
            self.header.method.clone(),
        ];
        rec.extend(std::iter::repeat_n(String::new(), 5));
        rec.push(sci(mrow.seconds));
        rec.extend(std::iter::repeat_n(String::new(), 7));
        rec.extend([mrow.peak.to_string(), mrow.before.to_string(), "1".into()]);
        rec
    }
}

/// The CSV record of a direct-summation timing.
fn direct_record(d: &DirectRow) -> Vec<String> {
    let mut rec = vec![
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
        sci(d.err_vel),
        opt_sci(d.err_grad),
        String::new(),
        sci(d.total),
        sci(d.total),
        sci(d.case.points() as f64 / d.total),
        sci(d.rate_per_thread()),
    ];
    rec.extend(std::iter::repeat_n(String::new(), 7));
    rec.push(d.repeats.to_string());
    rec
}

/// A report with every kind of row, for the tests of the tables.
#[cfg(test)]
pub mod fixtures {
    use super::*;

    pub fn sample_report() -> Report {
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
}

#[cfg(test)]
mod tests {
    use super::fixtures::sample_report;
    use super::*;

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
}
