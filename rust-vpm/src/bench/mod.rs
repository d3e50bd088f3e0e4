//! Benchmark inputs and measurements shared by `vpm bench` and the criterion benches.
//!
//! Inputs are deterministic (ChaCha8 seeded from a `u64`, one stream per kind of draw):
//!
//! * **uniform particles** ([`uniform_particles`]): positions uniform in the unit square
//!   [0, 1)², circulations Γ uniform in [−1, 1) (mixed signs), core σ = 1/√N, the mean
//!   particle spacing. Drawn as (x, y, Γ) per particle from stream 1, so the first n
//!   particles of a larger set equal the set of size n.
//! * **uniform targets** ([`uniform_points`]): uniform in the unit square, from stream 2,
//!   independent of the sources.
//! * **error sample** ([`sample_indices`]): `k` distinct target indices from stream 3, sorted.
//!
//! Errors are relative L2 norms over the sample ([`rel_l2`]), against direct summation of
//! the regularized kernel ([`regularized_reference`]) for rust-vpm, and against the direct
//! point-vortex sum ([`point_vortex_reference`]) for point-vortex codes such as fmm2d.

pub mod coupled;

use crate::particles::Particles;
use crate::velocity::direct::{self, Sources};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// One-line description of the inputs, for table headers.
pub const INPUT_DESCRIPTION: &str = "uniform: x, y uniform in the unit square, Γ uniform in [−1, 1) (mixed signs), \
     σ = 1/√N (the mean particle spacing); targets (N→M cases) uniform in the unit square, independent of the sources";

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// `n` particles uniform in the unit square with Γ ∈ [−1, 1) and σ = 1/√n (see module docs).
pub fn uniform_particles(n: usize, seed: u64) -> Particles {
    let mut r = rng(seed, 1);
    let sigma = 1.0 / (n.max(1) as f64).sqrt();
    let mut p = Particles::with_capacity(n);
    for _ in 0..n {
        let x: f64 = r.gen();
        let y: f64 = r.gen();
        let g: f64 = r.gen_range(-1.0..1.0);
        p.push(x, y, g, sigma);
    }
    p
}

/// `m` points uniform in the unit square, independent of [`uniform_particles`] with the same seed.
pub fn uniform_points(m: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut r = rng(seed, 2);
    let mut x = Vec::with_capacity(m);
    let mut y = Vec::with_capacity(m);
    for _ in 0..m {
        x.push(r.gen::<f64>());
        y.push(r.gen::<f64>());
    }
    (x, y)
}

/// `min(k, m)` distinct indices in 0..m, sorted ascending, chosen uniformly at random.
pub fn sample_indices(m: usize, k: usize, seed: u64) -> Vec<usize> {
    if k >= m {
        return (0..m).collect();
    }
    let mut r = rng(seed, 3);
    let mut idx = rand::seq::index::sample(&mut r, m, k).into_vec();
    idx.sort_unstable();
    idx
}

/// Relative L2 error ‖a − e‖ / ‖e‖ over several components taken together (e.g. u and v).
/// Returns the absolute norm when the exact values are all zero.
pub fn rel_l2(approx: &[&[f64]], exact: &[&[f64]]) -> f64 {
    assert_eq!(approx.len(), exact.len());
    let (mut num, mut den) = (0.0, 0.0);
    for (a, e) in approx.iter().zip(exact) {
        assert_eq!(a.len(), e.len());
        for (x, y) in a.iter().zip(e.iter()) {
            num += (x - y) * (x - y);
            den += y * y;
        }
    }
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        num.sqrt()
    }
}

/// Velocity and gradient at sample points: per point (u, v, ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y).
pub type Field6 = Vec<[f64; 6]>;

/// Direct summation of the regularized kernel (Eq. 9) with gradient at the points.
pub fn regularized_reference(p: &Particles, tx: &[f64], ty: &[f64]) -> Field6 {
    let src = Sources::from_particles(p);
    let vals = direct::direct_sum(&src, tx, ty, true);
    vals.chunks_exact(6).map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]]).collect()
}

/// Direct sum of *point* vortices (no core) with gradient at the points; a source at
/// distance 0 from a target is skipped (as fmm2d drops the self term).
/// u = −k dy/r², v = k dx/r², k = Γ/(2π).
pub fn point_vortex_reference(p: &Particles, tx: &[f64], ty: &[f64]) -> Field6 {
    let k: Vec<f64> = p.gamma.iter().map(|g| g * crate::velocity::kernel::INV_2PI).collect();
    tx.par_iter()
        .zip(ty.par_iter())
        .map(|(&x, &y)| {
            let mut acc = [0.0; 6];
            for ((&xj, &yj), &kj) in p.x.iter().zip(&p.y).zip(&k) {
                let (dx, dy) = (x - xj, y - yj);
                let r2 = dx * dx + dy * dy;
                if r2 == 0.0 {
                    continue;
                }
                let inv = 1.0 / r2;
                let f = kj * inv;
                let f2 = f * inv;
                acc[0] -= dy * f;
                acc[1] += dx * f;
                acc[2] += 2.0 * dx * dy * f2;
                acc[3] -= (dx * dx - dy * dy) * f2;
                acc[4] += (dy * dy - dx * dx) * f2;
                acc[5] -= 2.0 * dx * dy * f2;
            }
            acc
        })
        .collect()
}

/// Achieved relative L2 errors (velocity, gradient) of `got` against `reference` at the
/// sample; the gradient error only when `got` has gradient columns.
pub fn field_errors(got_vel: [&[f64]; 2], got_grad: Option<[&[f64]; 4]>, reference: &Field6) -> (f64, Option<f64>) {
    let col = |c: usize| reference.iter().map(|r| r[c]).collect::<Vec<f64>>();
    let (ru, rv) = (col(0), col(1));
    let ev = rel_l2(&got_vel, &[&ru, &rv]);
    let eg = got_grad.map(|g| {
        let rg: Vec<Vec<f64>> = (2..6).map(col).collect();
        rel_l2(&g, &[&rg[0], &rg[1], &rg[2], &rg[3]])
    });
    (ev, eg)
}

/// Median of the values (mean of the middle two for an even count); NaN when empty.
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let h = s.len() / 2;
    if s.len() % 2 == 1 {
        s[h]
    } else {
        0.5 * (s[h - 1] + s[h])
    }
}

/// Peak resident set size of this process in bytes (`VmHWM` of /proc/self/status; Linux
/// only, None elsewhere).
pub fn peak_rss_bytes() -> Option<u64> {
    proc_status_kib("VmHWM:").map(|k| k * 1024)
}

/// Current resident set size of this process in bytes (`VmRSS`; Linux only).
pub fn current_rss_bytes() -> Option<u64> {
    proc_status_kib("VmRSS:").map(|k| k * 1024)
}

fn proc_status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_status_kib(&s, key)
}

/// Value in kB of a `/proc/<pid>/status` line such as `VmHWM:    1234 kB`.
pub fn parse_status_kib(status: &str, key: &str) -> Option<u64> {
    status
        .lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l[key.len()..].split_whitespace().next())
        .and_then(|v| v.parse().ok())
}

/// Write a row-major `rows × cols` float64 matrix as a C-ordered .npy file.
pub fn write_npy_f64(
    path: &Path,
    rows: usize,
    cols: usize,
    data: impl IntoIterator<Item = f64>,
) -> std::io::Result<()> {
    use npyz::WriterBuilder;
    let f = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut w =
        npyz::WriteOptions::<f64>::new().default_dtype().shape(&[rows as u64, cols as u64]).writer(f).begin_nd()?;
    let mut count = 0usize;
    for x in data {
        w.push(&x)?;
        count += 1;
    }
    if count != rows * cols {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{count} values for a {rows}×{cols} matrix"),
        ));
    }
    w.finish()
}

/// Write integers as a 1-D int64 .npy file.
pub fn write_npy_i64(path: &Path, data: &[i64]) -> std::io::Result<()> {
    use npyz::WriterBuilder;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    {
        let mut w =
            npyz::WriteOptions::<i64>::new().default_dtype().shape(&[data.len() as u64]).writer(&mut f).begin_nd()?;
        w.extend(data.iter().copied())?;
        w.finish()?;
    }
    f.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_deterministic_and_documented() {
        let a = uniform_particles(1000, 7);
        let b = uniform_particles(1000, 7);
        assert_eq!(a, b);
        assert_ne!(a, uniform_particles(1000, 8));
        // Prefix property: the first 100 of 1000 equal the set of 100, apart from σ.
        let c = uniform_particles(100, 7);
        assert_eq!(&a.x[..100], &c.x[..]);
        assert_eq!(&a.gamma[..100], &c.gamma[..]);
        assert!(a.sigma.iter().all(|&s| (s - 1.0 / 1000f64.sqrt()).abs() < 1e-15));
        assert!(a.x.iter().chain(&a.y).all(|&v| (0.0..1.0).contains(&v)));
        assert!(a.gamma.iter().all(|&g| (-1.0..1.0).contains(&g)));
        assert!(a.gamma.iter().any(|&g| g < 0.0) && a.gamma.iter().any(|&g| g > 0.0));
        let mean_x: f64 = a.x.iter().sum::<f64>() / 1000.0;
        assert!((mean_x - 0.5).abs() < 0.05);
        // Targets: deterministic and independent of the sources.
        let (tx, ty) = uniform_points(1000, 7);
        assert_eq!((tx.clone(), ty.clone()), uniform_points(1000, 7));
        assert_ne!(tx, a.x);
        assert!(tx.iter().chain(&ty).all(|&v| (0.0..1.0).contains(&v)));
    }

    #[test]
    fn sample_is_sorted_distinct_and_deterministic() {
        let s = sample_indices(10_000, 1000, 3);
        assert_eq!(s.len(), 1000);
        assert!(s.windows(2).all(|w| w[0] < w[1]));
        assert!(*s.last().unwrap() < 10_000);
        assert_eq!(s, sample_indices(10_000, 1000, 3));
        assert_eq!(sample_indices(5, 1000, 3), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn errors_and_median() {
        assert_eq!(rel_l2(&[&[1.0, 2.0]], &[&[1.0, 2.0]]), 0.0);
        let e = rel_l2(&[&[1.1], &[0.0]], &[&[1.0], &[0.0]]);
        assert!((e - 0.1).abs() < 1e-12);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn point_vortex_reference_matches_regularized_far_away() {
        // Far from every core the regularized kernel is the point vortex to e^(-r²/2σ²).
        let p = uniform_particles(50, 1);
        let tx = [3.0, -2.0];
        let ty = [0.5, 4.0];
        let a = point_vortex_reference(&p, &tx, &ty);
        let b = regularized_reference(&p, &tx, &ty);
        for (ra, rb) in a.iter().zip(&b) {
            for c in 0..6 {
                assert!((ra[c] - rb[c]).abs() < 1e-13 * (1.0 + rb[c].abs()), "{c}: {} {}", ra[c], rb[c]);
            }
        }
        // The self term is skipped, not infinite.
        let s = point_vortex_reference(&p, &p.x[..1], &p.y[..1]);
        assert!(s[0].iter().all(|v| v.is_finite()));
    }

    #[test]
    fn status_parsing_and_npy_writing() {
        let st = "Name:\tvpm\nVmHWM:\t  123456 kB\nVmRSS:\t   1000 kB\n";
        assert_eq!(parse_status_kib(st, "VmHWM:"), Some(123456));
        assert_eq!(parse_status_kib(st, "VmRSS:"), Some(1000));
        assert_eq!(parse_status_kib(st, "VmPeak:"), None);
        if cfg!(target_os = "linux") {
            assert!(peak_rss_bytes().unwrap() >= current_rss_bytes().unwrap() / 2);
        }
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("m.npy");
        write_npy_f64(&f, 2, 3, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[2, 3]);
        assert_eq!(npy.into_vec::<f64>().unwrap(), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert!(write_npy_f64(&f, 2, 2, [1.0]).is_err());
        let g = dir.path().join("i.npy");
        write_npy_i64(&g, &[3, 1, 4]).unwrap();
        let bytes = std::fs::read(&g).unwrap();
        assert_eq!(npyz::NpyFile::new(&bytes[..]).unwrap().into_vec::<i64>().unwrap(), vec![3, 1, 4]);
    }
}
