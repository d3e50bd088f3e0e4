//! Inverse-distance weighting (Eqs. 29–30): the CFD vorticity at the particle centres from
//! the k nearest cell centres, found by an R*-tree.

use crate::error::{Result, VpmError};
use crate::velocity::evaluate::validate_targets;
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Inverse-distance weighting of values given at scattered points (Eqs. 29–30).
#[derive(Debug, Clone)]
pub struct Idw {
    tree: RTree<GeomWithData<[f64; 2], u32>>,
    values: Vec<f64>,
    power: f64,
    neighbours: usize,
}

impl Idw {
    /// Values `w` at points (x, y) (CFD cell centres), weights d^(−power) over the
    /// `neighbours` nearest points.
    pub fn new(x: &[f64], y: &[f64], w: &[f64], power: f64, neighbours: usize) -> Result<Self> {
        for (what, len) in [("y", y.len()), ("values", w.len())] {
            if len != x.len() {
                return Err(VpmError::LengthMismatch { what, got: len, expected: x.len() });
            }
        }
        validate_targets(x, y)?;
        if let Some(i) = w.iter().position(|v| !v.is_finite()) {
            return Err(VpmError::InvalidTarget { index: i, field: "value", value: w[i] });
        }
        if !(power.is_finite() && power > 0.0) || neighbours == 0 || x.is_empty() {
            return Err(VpmError::InvalidOption {
                name: "inverse distance weighting",
                value: format!("power {power}, {neighbours} neighbours, {} points", x.len()),
                reason: "needs power > 0, at least one neighbour and one point".into(),
            });
        }
        let points = x
            .iter()
            .zip(y)
            .enumerate()
            .map(|(i, (&xi, &yi))| GeomWithData::new([xi, yi], u32::try_from(i).expect("more than u32::MAX points")))
            .collect();
        Ok(Idw { tree: RTree::bulk_load(points), values: w.to_vec(), power, neighbours })
    }

    /// The weighted value at (x, y): the value of a coincident point if there is one.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for p in self.tree.nearest_neighbor_iter(&[x, y]).take(self.neighbours) {
            let [px, py] = *p.geom();
            let d2 = (x - px) * (x - px) + (y - py) * (y - py);
            let value = self.values[p.data as usize];
            if d2 == 0.0 {
                return value;
            }
            let s = d2.powf(-0.5 * self.power);
            num += s * value;
            den += s;
        }
        num / den
    }
}

impl Idw {
    /// Replace the values (same points, same order).
    pub fn set_values(&mut self, w: &[f64]) -> Result<()> {
        if w.len() != self.values.len() {
            return Err(VpmError::LengthMismatch { what: "values", got: w.len(), expected: self.values.len() });
        }
        if let Some(i) = w.iter().position(|v| !v.is_finite()) {
            return Err(VpmError::InvalidTarget { index: i, field: "value", value: w[i] });
        }
        self.values.copy_from_slice(w);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::vortices::lamb_oseen_vorticity;

    /// IDW gives node values at nodes and converges to a smooth field as the cloud refines.
    #[test]
    fn idw_reproduces_a_smooth_field() {
        let field = |x: f64, y: f64| lamb_oseen_vorticity(0.5, 0.01, x * x + y * y);
        let error = |h: f64| {
            let n = (1.0 / h) as i32;
            let (mut x, mut y, mut w) = (vec![], vec![], vec![]);
            for i in -n..=n {
                for j in -n..=n {
                    let (a, b) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                    x.push(a);
                    y.push(b);
                    w.push(field(a, b));
                }
            }
            let idw = Idw::new(&x, &y, &w, 7.0, 8).unwrap();
            assert_eq!(idw.at(x[5], y[5]), w[5]);
            let probes: Vec<(f64, f64)> = (0..50).map(|k| (-0.3 + 0.012 * k as f64, 0.013 * k as f64 - 0.2)).collect();
            let peak = field(0.0, 0.0);
            probes.iter().map(|&(a, b)| (idw.at(a, b) - field(a, b)).abs() / peak).fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(0.05), error(0.0125));
        assert!(fine < 0.35 * coarse, "IDW error {coarse:.3e} -> {fine:.3e} on refining 4x");
        assert!(fine < 0.05, "IDW error {fine:.3e} of the peak on h = r_c/8");
    }
}
