//! Test fixtures shared by the file tests.

use crate::particles::Particles;
use npyz::WriterBuilder;
use std::fs::{self, File};
use std::path::PathBuf;

/// Values whose decimal forms are long or extreme, to catch lossy formatting.
pub(super) const TRICKY: [f64; 6] = [0.1 + 0.2, 1.0 / 3.0, 1e-300, 6.02214076e23, f64::MAX / 16.0, 5e-324];

pub(super) fn file(dir: &tempfile::TempDir, name: &str, contents: &str) -> PathBuf {
    let path = dir.path().join(name);
    fs::write(&path, contents).unwrap();
    path
}

pub(super) fn npy_file<T: npyz::AutoSerialize + Copy>(
    dir: &tempfile::TempDir,
    name: &str,
    shape: &[u64],
    order: npyz::Order,
    data: &[T],
) -> PathBuf {
    let path = dir.path().join(name);
    let options = npyz::WriteOptions::new().default_dtype().shape(shape).order(order);
    let mut w = options.writer(File::create(&path).unwrap()).begin_nd().unwrap();
    w.extend(data.iter().copied()).unwrap();
    w.finish().unwrap();
    path
}

pub(super) fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

pub(super) fn sample_particles() -> Particles {
    let mut p = Particles::new();
    for (i, &v) in TRICKY.iter().enumerate() {
        p.push(v, -v, v * (i as f64 - 2.5), v);
    }
    p.push(-0.0, 0.0, -1.5, 0.05);
    p
}
