//! The Flatiron FMM2D (`fmm2dpy`) on the same inputs, through `bench/fmm2d_peer.py`.

use crate::cli::bench::measure::opt_err;
use crate::cli::bench::report::PeerResult;
use rust_vpm::bench as b;
use rust_vpm::{Particles, Result, VpmError};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Paths of the .npy files handed to the peer.
pub struct PeerFiles {
    sources: PathBuf,
    targets: Option<PathBuf>,
    sample: PathBuf,
    reference: PathBuf,
}

impl PeerFiles {
    pub fn all(&self) -> Vec<&PathBuf> {
        let mut v = vec![&self.sources, &self.sample, &self.reference];
        v.extend(self.targets.iter());
        v
    }
}

pub fn write_peer_files(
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
pub fn run_peer(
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

pub fn find_peer_script(given: Option<&PathBuf>) -> Result<PathBuf> {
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
