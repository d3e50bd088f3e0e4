//! Where particles are seeded: the spacing h = u_ref Δt (Eq. 26) and N = L/h particle
//! centres along a straight line of any orientation (Eq. 27, with the line's length L in
//! place of y_max − y_min); their cores are σ = h/β (Eq. 28). A seeder's candidate centres
//! are those of its line and of its optional second line (`candidate_points`).

use crate::error::{Result, VpmError};
use std::ops::Range;

/// Particle spacing h = u_ref Δt (m) of Eq. 26.
pub fn spacing(u_ref: f64, dt: f64) -> Result<f64> {
    let h = u_ref * dt;
    if !(h.is_finite() && h > 0.0) {
        return Err(VpmError::InvalidOption {
            name: "seeding spacing",
            value: format!("u_ref = {u_ref}, dt = {dt}"),
            reason: "u_ref·dt must be finite and > 0".into(),
        });
    }
    Ok(h)
}

/// A straight seeding line from `a` to `b` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedingLine {
    pub a: (f64, f64),
    pub b: (f64, f64),
}

impl SeedingLine {
    /// Centres of N = max(1, round(L/h)) equal pieces of the line (Eq. 27), and the actual
    /// spacing L/N (m).
    pub fn points(&self, h: f64) -> Result<(Vec<f64>, Vec<f64>, f64)> {
        let (dx, dy) = (self.b.0 - self.a.0, self.b.1 - self.a.1);
        let length = dx.hypot(dy);
        if !(length.is_finite() && length > 0.0) {
            return Err(VpmError::InvalidOption {
                name: "seeding line",
                value: format!("{:?} -> {:?}", self.a, self.b),
                reason: "the line must have a finite, non-zero length".into(),
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(VpmError::InvalidOption {
                name: "seeding spacing",
                value: h.to_string(),
                reason: "must be finite and > 0".into(),
            });
        }
        // (a line of more than the particle limit's points is not a seeding line but a typo)
        let count = (length / h).round();
        if count > crate::lagrangian::vortices::MAX_PARTICLES as f64 {
            return Err(VpmError::InvalidOption {
                name: "seeding line",
                value: format!("{:?} -> {:?}", self.a, self.b),
                reason: format!(
                    "{length:e} m long at spacing {h:e} m would take {count:e} particles (limit {})",
                    crate::lagrangian::vortices::MAX_PARTICLES
                ),
            });
        }
        let n = (count as usize).max(1);
        let (x, y) = (0..n)
            .map(|k| {
                let s = (k as f64 + 0.5) / n as f64;
                (self.a.0 + s * dx, self.a.1 + s * dy)
            })
            .unzip();
        Ok((x, y, length / n as f64))
    }
}

/// The candidate particle centres of a seeder's lines.
pub(crate) struct Candidates {
    /// Centres (m) on the seeding line at spacing h, then on its `second_line` if any.
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    /// The range of each line in `x`, `y`.
    pub(crate) lines: Vec<Range<usize>>,
    /// The second line's window ⌈(d + 4σ)/h⌉, d the distance between the lines (0 without one).
    pub(crate) second_window: usize,
}

/// The [`Candidates`] of a seeding `line` `[[x0, y0], [x1, y1]]` (m) and its optional
/// `second_line` at spacing `h` for cores `sigma`.
pub(crate) fn candidate_points(
    line: [[f64; 2]; 2],
    second_line: Option<[[f64; 2]; 2]>,
    h: f64,
    sigma: f64,
) -> Result<Candidates> {
    let [[x0, y0], [x1, y1]] = line;
    let (mut x, mut y, _) = SeedingLine { a: (x0, y0), b: (x1, y1) }.points(h)?;
    let mut lines = Vec::with_capacity(2);
    lines.push(0..x.len());
    let mut second_window = 0;
    if let Some(l2 @ [[a0, b0], [a1, b1]]) = second_line {
        // distances of its end points from the first line (through (x0, y0), (x1, y1))
        let (tx, ty, len) = (x1 - x0, y1 - y0, (x1 - x0).hypot(y1 - y0));
        let dist = |px: f64, py: f64| ((px - x0) * ty - (py - y0) * tx).abs() / len;
        let (da, db) = (dist(a0, b0), dist(a1, b1));
        if (da - db).abs() > 0.01 * h || da < h {
            return Err(VpmError::InvalidOption {
                name: "seeding second_line",
                value: format!("{l2:?}"),
                reason: format!(
                    "must be parallel to the first line and at least h = {h:e} m from it (its ends are {da:e} \
                     and {db:e} m from it)"
                ),
            });
        }
        second_window = ((da + 4.0 * sigma) / h - 1e-9).ceil() as usize;
        let (x2, y2, _) = SeedingLine { a: (a0, b0), b: (a1, b1) }.points(h)?;
        lines.push(x.len()..x.len() + x2.len());
        x.extend(x2);
        y.extend(y2);
    }
    Ok(Candidates { x, y, lines, second_window })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_and_line_points() {
        assert_eq!(spacing(2.0, 0.01).unwrap(), 0.02);
        assert!(spacing(1.0, -0.1).is_err());
        let line = SeedingLine { a: (1.0, -0.5), b: (1.0, 0.5) };
        let (x, y, h) = line.points(0.1).unwrap();
        assert_eq!(x.len(), 10);
        assert!((h - 0.1).abs() < 1e-15 && x.iter().all(|&v| v == 1.0));
        assert!((y[0] + 0.45).abs() < 1e-15 && (y[9] - 0.45).abs() < 1e-15);
        // Any orientation: a diagonal line keeps the spacing along itself.
        let (x, y, h) = SeedingLine { a: (0.0, 0.0), b: (0.3, 0.4) }.points(0.05).unwrap();
        assert_eq!(x.len(), 10);
        assert!(((x[1] - x[0]).hypot(y[1] - y[0]) - h).abs() < 1e-15);
    }
}
