//! Criterion benches of the direct kernel and of `induce` (run: `cargo bench -p rust-vpm`).
//!
//! Inputs are the seeded uniform particles of `rust_vpm::bench` (unit square, Γ ∈ [−1, 1),
//! σ = 1/√N); particle–particle, targets = particles. Small sample sizes keep the whole
//! run to a couple of minutes. Rayon uses its global pool (all cores, or RAYON_NUM_THREADS).
//! For the full comparison with fmm2dpy, errors and tables use `vpm bench` (bench/run.sh).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rust_vpm::bench::uniform_particles;
use rust_vpm::velocity::direct::{direct_sum, Sources};
use rust_vpm::{induce, EvalOptions, Method};
use std::hint::black_box;
use std::time::Duration;

fn direct_kernel(c: &mut Criterion) {
    let n = 1_000;
    let p = uniform_particles(n, 1);
    let src = Sources::from_particles(&p);
    let mut g = c.benchmark_group("direct_1e3x1e3");
    g.sample_size(20).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    // Throughput in kernel interactions (N·M): criterion prints interactions per second.
    g.throughput(Throughput::Elements((n * n) as u64));
    for gradient in [false, true] {
        let name = if gradient { "velocity+gradient" } else { "velocity" };
        g.bench_function(name, |b| b.iter(|| black_box(direct_sum(&src, black_box(&p.x), black_box(&p.y), gradient))));
    }
    g.finish();
}

fn induce_fmm(c: &mut Criterion) {
    for (n, secs) in [(10_000usize, 3u64), (100_000, 8)] {
        let p = uniform_particles(n, 1);
        let mut g = c.benchmark_group(format!("induce_pp_{n}_tol1e-6"));
        g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(secs));
        // Throughput in points N + M, as in `vpm bench`'s points/s.
        g.throughput(Throughput::Elements((2 * n) as u64));
        for gradient in [false, true] {
            let opts = EvalOptions { tol: 1e-6, gradient, method: Method::Auto };
            let id = BenchmarkId::from_parameter(if gradient { "velocity+gradient" } else { "velocity" });
            g.bench_function(id, |b| b.iter(|| black_box(induce(&p, &p.x, &p.y, &opts).expect("valid inputs"))));
        }
        g.finish();
    }
}

criterion_group!(benches, direct_kernel, induce_fmm);
criterion_main!(benches);
