//! The momentum source integrated along straight segments (between the two cell centres
//! of each face): 3-point Gauss–Legendre near the particles, the midpoint rule far from
//! them; a finite-volume solver turns the integral into a face-normal force balanced
//! against snGrad(p).

use crate::coupling::sources::points::PointSet;
use crate::coupling::sources::{ParticleRates, Wants};
use crate::error::{Result, VpmError};
use crate::particles::Particles;
use crate::velocity::options::Method;

/// 3-point Gauss–Legendre nodes on [0, 1] and weights.
pub const GAUSS3_NODES: [f64; 3] = [0.112_701_665_379_258_3, 0.5, 0.887_298_334_620_741_7];
pub const GAUSS3_WEIGHTS: [f64; 3] = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];

/// Segments farther than this many of their own lengths from every particle take the
/// midpoint rule: the source varies there on the scale of the distance d, so the rule errs
/// by (L/d)²/24 ≤ 4e-4 of the local f, and a typical mesh has most of its faces that far out.
pub const MIDPOINT_DISTANCE: f64 = 10.0;

/// Straight segments a_k → b_k along which the momentum source is integrated: by 3-point
/// Gauss–Legendre near the particles, by the midpoint rule far from them
/// ([`MIDPOINT_DISTANCE`]).
#[derive(Debug, Clone)]
pub struct SegmentSet {
    ax: Vec<f64>,
    ay: Vec<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
    /// Index of each segment's first quadrature point, and (last entry) the point count.
    first: Vec<usize>,
    /// The quadrature points of the latest update, segment by segment.
    points: PointSet,
    /// What is evaluated at them.
    wants: Wants,
}

impl SegmentSet {
    /// Segments from (ax, ay) to (bx, by) (m), with ∇²û along them only if `laplacian`
    /// (the viscous term; an inviscid case skips its evaluation).
    pub fn new(ax: Vec<f64>, ay: Vec<f64>, bx: Vec<f64>, by: Vec<f64>, laplacian: bool) -> Result<Self> {
        let n = ax.len();
        for (what, len) in [("segment ay", ay.len()), ("segment bx", bx.len()), ("segment by", by.len())] {
            if len != n {
                return Err(VpmError::LengthMismatch { what, got: len, expected: n });
            }
        }
        for (what, c) in [("ax", &ax), ("ay", &ay), ("bx", &bx), ("by", &by)] {
            if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                return Err(VpmError::InvalidTarget { index: i, field: what, value: c[i] });
            }
        }
        let wants = Wants { laplacian, ..Wants::SOURCE };
        let points = PointSet::new(Vec::new(), Vec::new(), wants)?;
        Ok(SegmentSet { ax, ay, bx, by, first: vec![0; n + 1], points, wants })
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.ax.len()
    }

    /// True if there are no segments.
    pub fn is_empty(&self) -> bool {
        self.ax.is_empty()
    }

    /// The quadrature points of the latest update.
    pub fn points(&self) -> &PointSet {
        &self.points
    }

    /// Nodes and weights of segment `k`'s rule.
    fn rule(&self, k: usize) -> (&'static [f64], &'static [f64]) {
        if self.first[k + 1] - self.first[k] == 3 {
            (&GAUSS3_NODES, &GAUSS3_WEIGHTS)
        } else {
            (&[0.5], &[1.0])
        }
    }

    /// Choose each segment's rule from its distance to the particles' bounding box, then
    /// evaluate the particle field at the quadrature points (see [`PointSet::update`]).
    pub fn update(
        &mut self,
        particles: &Particles,
        rates: Option<ParticleRates>,
        tol: f64,
        method: Method,
        time: f64,
    ) -> Result<()> {
        let bbox = particles.bounding_box();
        let n = self.len();
        let (mut gx, mut gy) = (Vec::with_capacity(3 * n), Vec::with_capacity(3 * n));
        for k in 0..n {
            self.first[k] = gx.len();
            let (dx, dy) = (self.bx[k] - self.ax[k], self.by[k] - self.ay[k]);
            let (mx, my) = (self.ax[k] + 0.5 * dx, self.ay[k] + 0.5 * dy);
            let ox = (bbox[0] - mx).max(mx - bbox[2]).max(0.0);
            let oy = (bbox[1] - my).max(my - bbox[3]).max(0.0);
            let far = ox * ox + oy * oy > (MIDPOINT_DISTANCE * MIDPOINT_DISTANCE) * (dx * dx + dy * dy);
            let nodes: &[f64] = if far { &[0.5] } else { &GAUSS3_NODES };
            for &s in nodes {
                gx.push(self.ax[k] + s * dx);
                gy.push(self.ay[k] + s * dy);
            }
        }
        self.first[n] = gx.len();
        self.points = PointSet::new(gx, gy, self.wants)?;
        self.points.update(particles, rates, tol, method, time)
    }

    /// ∫_a^b ∇²û·dl (1/s) along every segment, by the rule of [`SegmentSet::line_integrals`]:
    /// the viscous part of the source per unit viscosity, for solvers whose viscosity varies
    /// in space (compressible, turbulent) and multiply it by their own face value.
    pub fn laplacian_integrals(&self, out: &mut [f64]) -> Result<()> {
        let n = self.len();
        if out.len() != n {
            return Err(VpmError::LengthMismatch { what: "laplacian integrals", got: out.len(), expected: n });
        }
        let Some((lx, ly)) = self.points.laplacian() else {
            return Err(self.points.not_a_source_set("∇²û"));
        };
        if lx.len() != self.first[n] {
            return Err(VpmError::InvalidOption {
                name: "segment set",
                value: format!("{} points", lx.len()),
                reason: "line integrals need an update first".into(),
            });
        }
        for (k, o) in out.iter_mut().enumerate() {
            let (dx, dy) = (self.bx[k] - self.ax[k], self.by[k] - self.ay[k]);
            let w = self.rule(k).1;
            let j = self.first[k];
            *o = (0..w.len()).map(|s| w[s] * (lx[j + s] * dx + ly[j + s] * dy)).sum();
        }
        Ok(())
    }

    /// ∫_a^b f·dl (m²/s²) along every segment, f the momentum source of
    /// [`PointSet::momentum_source`], with ũ given at both ends (previous time level) and
    /// taken linear in between.
    pub fn line_integrals(
        &self,
        nu: f64,
        u_tilde_a: [&[f64]; 2],
        u_tilde_b: [&[f64]; 2],
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.len();
        for (what, len) in [
            ("u_tilde at a", u_tilde_a[0].len()),
            ("v_tilde at a", u_tilde_a[1].len()),
            ("u_tilde at b", u_tilde_b[0].len()),
            ("v_tilde at b", u_tilde_b[1].len()),
            ("line integrals", out.len()),
        ] {
            if len != n {
                return Err(VpmError::LengthMismatch { what, got: len, expected: n });
            }
        }
        let m = self.points.len();
        let (mut ut, mut vt) = (Vec::with_capacity(m), Vec::with_capacity(m));
        for k in 0..n {
            for &s in self.rule(k).0 {
                ut.push(u_tilde_a[0][k] + s * (u_tilde_b[0][k] - u_tilde_a[0][k]));
                vt.push(u_tilde_a[1][k] + s * (u_tilde_b[1][k] - u_tilde_a[1][k]));
            }
        }
        if ut.len() != m {
            return Err(VpmError::InvalidOption {
                name: "segment set",
                value: format!("{m} points"),
                reason: "line integrals need an update first".into(),
            });
        }
        let mut fx = vec![0.0; m];
        let mut fy = vec![0.0; m];
        let first = &self.first;
        self.points.momentum_source(nu, &ut, &vt, &mut fx, &mut fy).map_err(|e| match e {
            // Name the segment, not the quadrature point.
            VpmError::InvalidTarget { index, field, value } => {
                VpmError::InvalidTarget { index: first.partition_point(|&f| f <= index) - 1, field, value }
            }
            e => e,
        })?;
        for k in 0..n {
            let (dx, dy) = (self.bx[k] - self.ax[k], self.by[k] - self.ay[k]);
            let w = self.rule(k).1;
            let j = self.first[k];
            out[k] = (0..w.len()).map(|s| w[s] * (fx[j + s] * dx + fy[j + s] * dy)).sum();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::sources::test_vortex::vortex_at;
    use crate::lagrangian::vortices::lamb_oseen_velocity;
    use std::f64::consts::PI;

    /// ∇²û = −∇×(ω ẑ) = (−∂ω/∂y, ∂ω/∂x) for the Biot–Savart field of a Gaussian blob, so
    /// along a vertical segment ∫∇²û·dl = ∫∂ω/∂x dy; and the viscous part of the line integral is
    /// ν times it.
    #[test]
    fn laplacian_integrals_are_the_viscous_part_of_the_source() {
        let (gamma, sigma) = (0.5, 0.05);
        let p = vortex_at(0.0, 0.0, gamma, sigma);
        let (x0, ya, yb) = (0.03, -0.02, 0.025);
        let mut set = SegmentSet::new(vec![x0, 0.0], vec![ya, 0.01], vec![x0, 0.04], vec![yb, 0.03], true).unwrap();
        let rates = ParticleRates { u: &[0.0], v: &[0.0], dgamma: &[0.0] };
        set.update(&p, Some(rates), 1e-14, Method::Direct, 0.0).unwrap();
        let mut lap = [0.0; 2];
        set.laplacian_integrals(&mut lap).unwrap();
        let omega =
            |x: f64, y: f64| gamma / (2.0 * PI * sigma * sigma) * (-(x * x + y * y) / (2.0 * sigma * sigma)).exp();
        let n = 20_000;
        let dy = (yb - ya) / n as f64;
        let exact: f64 = (0..n)
            .map(|k| {
                let y = ya + (k as f64 + 0.5) * dy;
                -x0 / (sigma * sigma) * omega(x0, y) * dy
            })
            .sum();
        assert!((lap[0] - exact).abs() < 1e-4 * exact.abs(), "{} vs {exact}", lap[0]);
        let nu = 2e-3;
        let zero = [0.0; 2];
        let (mut inviscid, mut viscous) = ([0.0; 2], [0.0; 2]);
        set.line_integrals(0.0, [&zero, &zero], [&zero, &zero], &mut inviscid).unwrap();
        set.line_integrals(nu, [&zero, &zero], [&zero, &zero], &mut viscous).unwrap();
        for k in 0..2 {
            let expected = inviscid[k] + nu * lap[k];
            assert!((viscous[k] - expected).abs() < 1e-12 * expected.abs().max(1e-3), "segment {k}");
        }
    }

    /// The line integral of f = ∇p̂ between two points is p̂(b) − p̂(a): for a steady vortex
    /// (ũ = 0, particles at rest) f = −(û·∇)û is a gradient, so the integrals around a
    /// closed triangle (3-point Gauss throughout) sum to zero and a radial line gives
    /// ∫ u_θ²/r dr.
    #[test]
    fn line_integrals_of_the_cyclostrophic_source_are_pressure_differences() {
        let (gamma, sigma) = (0.5, 0.05);
        let rc2 = 2.0 * sigma * sigma;
        let p = vortex_at(0.0, 0.0, gamma, sigma);
        // A triangle around the core and a radial line from r = 0.02 to 0.3, each cut into
        // pieces of 0.02 (a fifth of the core) so 3-point Gauss is accurate.
        let corners = [(0.1, 0.0), (-0.05, 0.09), (-0.05, -0.09), (0.1, 0.0)];
        let lines: Vec<((f64, f64), (f64, f64))> =
            corners.windows(2).map(|w| (w[0], w[1])).chain([((0.02, 0.0), (0.3, 0.0))]).collect();
        let (mut ax, mut ay, mut bx, mut by, mut owner) = (vec![], vec![], vec![], vec![], vec![]);
        for (l, &((x0, y0), (x1, y1))) in lines.iter().enumerate() {
            let pieces = ((x1 - x0).hypot(y1 - y0) / 0.02).ceil() as usize;
            for k in 0..pieces {
                let (s0, s1) = (k as f64 / pieces as f64, (k + 1) as f64 / pieces as f64);
                ax.push(x0 + s0 * (x1 - x0));
                ay.push(y0 + s0 * (y1 - y0));
                bx.push(x0 + s1 * (x1 - x0));
                by.push(y0 + s1 * (y1 - y0));
                owner.push(l);
            }
        }
        let n = ax.len();
        let mut seg = SegmentSet::new(ax, ay, bx, by, true).unwrap();
        let rest = ParticleRates { u: &[0.0], v: &[0.0], dgamma: &[0.0] };
        seg.update(&p, Some(rest), 1e-13, Method::Direct, 0.0).unwrap();
        let zero = vec![0.0; n];
        let mut out = vec![0.0; n];
        seg.line_integrals(0.0, [&zero, &zero], [&zero, &zero], &mut out).unwrap();
        let sum_of = |l: usize| (0..n).filter(|&k| owner[k] == l).map(|k| out[k]).sum::<f64>();
        let circuit = sum_of(0) + sum_of(1) + sum_of(2);
        let radial = sum_of(3);
        // ∫ u_θ²/r dr by a fine midpoint rule.
        let m = 200_000;
        let exact: f64 = (0..m)
            .map(|k| {
                let r = 0.02 + (k as f64 + 0.5) * 0.28 / m as f64;
                let (_, v) = lamb_oseen_velocity(gamma, rc2, r, 0.0);
                v * v / r * 0.28 / m as f64
            })
            .sum();
        assert!(circuit.abs() < 1e-6 * exact, "closed circuit gives {circuit:.3e} (radial {exact:.3e})");
        // Beyond r = 10 × 0.02 the radial pieces take the midpoint rule, which errs by at
        // most (L/d)²/24 = 4e-4 of the local source.
        assert!(seg.points().len() < 3 * n, "far pieces take one point");
        assert!((radial - exact).abs() < 4e-4 * exact, "radial integral {radial} vs {exact}");
    }
}
