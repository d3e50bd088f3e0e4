//! Split-velocity sources (Eqs. 13–15, 20–25) at fixed points of a CFD mesh.
//!
//! With u = ũ + û (Eq. 10) and û the particle velocity, the incompressible momentum
//! equation for ũ per unit mass reads
//!
//!   ∂ũ/∂t + ∇·((ũ + û) ũ) = −∇p + ν∇²ũ + f,   f = −s_m(û) + ν∇²û,
//!   s_m(û) = ∂û/∂t + ((ũ + û)·∇)û                                   (Eq. 14, ρ = 1)
//!
//! (∇·û = 0 for particle velocities, so ∇·((ũ+û)û) = ((ũ+û)·∇)û). The ν∇²û term puts the
//! viscous stress on the total velocity, the paper's remark after Eq. 15. ∇û and ∇²û come
//! from the particles (Eq. 25 and the Laplacian kernel), never from the mesh.
//!
//! ∂û/∂t at a fixed point follows from the particles by the chain rule (Eqs. 20–22):
//! û(x) = Σ_i Γ_i K(x − x_i), so
//!
//!   ∂û/∂t(x) = Σ_i Γ̇_i K(x − x_i) − Σ_i Γ_i (u_i·∇) K(x − x_i)
//!            = û[Γ̇](x) − ∂_x û[Γu](x) − ∂_y û[Γv](x),
//!
//! where û[q] is the velocity induced by the particles carrying strengths q_i instead of Γ_i,
//! u_i = dx_i/dt the particle velocity (Eq. 21) and Γ̇_i the PSE rate (Eq. 8). The paper
//! takes the strength term by a backward difference in Γ (Eqs. 23–24); with the PSE rate at
//! hand it is exact. A backward difference of û itself at fixed points, the alternative,
//! errs by O((UΔt/r_c)²) for a vortex crossing a third of its core per step; that error is
//! not a gradient, so the pressure cannot absorb it and it turned into spurious ũ vorticity
//! (3% of the peak after the first, Euler, step of the convected-vortex scene, growing after).
//!
//! A [`PointSet`] holds the points (cell centres, face centres), their û history and the
//! latest evaluation; a [`SegmentSet`] integrates f along straight segments (between the two
//! cell centres of each face) by 3-point Gauss–Legendre quadrature, which a finite-volume
//! solver turns into a face-normal force balanced against snGrad(p).

use crate::error::{Result, VpmError};
use crate::lagrangian::vorticity::{laplacian_at, vorticity_at};
use crate::velocity::evaluate::{induce, induce_many, validate_targets};
use crate::velocity::options::{EvalOptions, Method};
use crate::velocity::result::{Evaluation, Gradient, Induced};
use crate::Particles;

/// What a [`PointSet`] evaluates besides û.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Wants {
    /// ∇û (Eq. 25), needed by the source.
    pub gradient: bool,
    /// ∇²û, needed by the source's viscous term.
    pub laplacian: bool,
    /// ω̂, for output.
    pub vorticity: bool,
}

impl Wants {
    /// Everything the momentum source needs.
    pub const SOURCE: Wants = Wants { gradient: true, laplacian: true, vorticity: false };
}

/// How the particles change: dx_i/dt (m/s, Eq. 21) and dΓ_i/dt (m²/s², Eq. 8).
#[derive(Debug, Clone, Copy)]
pub struct ParticleRates<'a> {
    pub u: &'a [f64],
    pub v: &'a [f64],
    pub dgamma: &'a [f64],
}

/// Fixed points with the particle field evaluated at the latest time.
#[derive(Debug, Clone)]
pub struct PointSet {
    x: Vec<f64>,
    y: Vec<f64>,
    wants: Wants,
    /// Time (s) of the latest evaluation, if any.
    time: Option<f64>,
    /// û, v̂ (m/s).
    u: Vec<f64>,
    v: Vec<f64>,
    gradient: Option<Gradient>,
    laplacian: Option<(Vec<f64>, Vec<f64>)>,
    vorticity: Option<Vec<f64>>,
    /// ∂û/∂t, ∂v̂/∂t (m/s²) by the chain rule (with the source).
    ddt: Option<(Vec<f64>, Vec<f64>)>,
}

impl PointSet {
    /// Points (x, y) (m), all finite.
    pub fn new(x: Vec<f64>, y: Vec<f64>, wants: Wants) -> Result<Self> {
        if x.len() != y.len() {
            return Err(VpmError::LengthMismatch { what: "point y", got: y.len(), expected: x.len() });
        }
        validate_targets(&x, &y)?;
        Ok(PointSet {
            x,
            y,
            wants,
            time: None,
            u: Vec::new(),
            v: Vec::new(),
            gradient: None,
            laplacian: None,
            vorticity: None,
            ddt: None,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True if there are no points.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// What the set evaluates.
    pub fn wants(&self) -> Wants {
        self.wants
    }

    /// The points' x and y (m).
    pub fn points(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.y)
    }

    /// Evaluate the particle field at time `time` (s). With `rates` (needed for the source:
    /// `Wants::SOURCE`), also ∂û/∂t by the chain rule; without, ∂û/∂t is taken as zero.
    pub fn update(
        &mut self,
        particles: &Particles,
        rates: Option<ParticleRates>,
        tol: f64,
        method: Method,
        time: f64,
    ) -> Result<()> {
        if !time.is_finite() {
            return Err(VpmError::InvalidOption {
                name: "time",
                value: time.to_string(),
                reason: "must be finite".into(),
            });
        }
        match (self.wants.gradient, rates) {
            (true, Some(r)) => {
                let (ind, ddt) = field_and_chain_rule_ddt(particles, r, &self.x, &self.y, tol, method)?;
                (self.u, self.v, self.gradient, self.ddt) = (ind.u, ind.v, ind.gradient, Some(ddt));
            }
            _ => {
                let opts = EvalOptions { tol, gradient: self.wants.gradient, method };
                let ind = induce(particles, &self.x, &self.y, &opts)?.induced;
                (self.u, self.v, self.gradient, self.ddt) = (ind.u, ind.v, ind.gradient, None);
            }
        }
        self.laplacian =
            if self.wants.laplacian { Some(laplacian_at(particles, &self.x, &self.y, tol)?) } else { None };
        self.vorticity =
            if self.wants.vorticity { Some(vorticity_at(particles, &self.x, &self.y, tol)?) } else { None };
        self.time = Some(time);
        Ok(())
    }

    /// Time (s) of the latest evaluation.
    pub fn time(&self) -> Option<f64> {
        self.time
    }

    /// û and v̂ (m/s) at the latest level (empty before the first [`PointSet::update`]).
    pub fn u_hat(&self) -> (&[f64], &[f64]) {
        (&self.u, &self.v)
    }

    /// ∇û (1/s) at the latest level, if wanted.
    pub fn gradient(&self) -> Option<&Gradient> {
        self.gradient.as_ref()
    }

    /// ∇²û (1/(m s)) at the latest level, if wanted.
    pub fn laplacian(&self) -> Option<(&[f64], &[f64])> {
        self.laplacian.as_ref().map(|(a, b)| (a.as_slice(), b.as_slice()))
    }

    /// ω̂ (1/s) at the latest level, if wanted.
    pub fn vorticity(&self) -> Option<&[f64]> {
        self.vorticity.as_deref()
    }

    /// ∂û/∂t, ∂v̂/∂t (m/s²) at the latest evaluation (zero if it had no rates).
    pub fn ddt(&self) -> (Vec<f64>, Vec<f64>) {
        self.ddt.clone().unwrap_or_else(|| (vec![0.0; self.len()], vec![0.0; self.len()]))
    }

    /// The momentum source f = −s_m(û) + ν∇²û (m/s², Eq. 14 with ρ = 1) at every point,
    /// with ũ (m/s) at the points from the previous time level. Needs `Wants::SOURCE` and
    /// an update with rates.
    pub fn momentum_source(
        &self,
        nu: f64,
        u_tilde: &[f64],
        v_tilde: &[f64],
        fx: &mut [f64],
        fy: &mut [f64],
    ) -> Result<()> {
        let n = self.len();
        for (what, len) in [("u_tilde", u_tilde.len()), ("v_tilde", v_tilde.len()), ("fx", fx.len()), ("fy", fy.len())]
        {
            if len != n {
                return Err(VpmError::LengthMismatch { what, got: len, expected: n });
            }
        }
        if !(nu.is_finite() && nu >= 0.0) {
            return Err(VpmError::InvalidOption {
                name: "nu",
                value: nu.to_string(),
                reason: "must be finite and >= 0".into(),
            });
        }
        // ∇²û only matters with ν > 0: the inviscid acceleration needs ∇û and ∂û/∂t alone.
        let laplacian = match (nu > 0.0, self.laplacian.as_ref()) {
            (false, _) => None,
            (true, Some(l)) => Some(l),
            (true, None) => return Err(self.not_a_source_set("∇²û (with nu > 0)")),
        };
        let (Some(g), Some((dudt, dvdt))) = (self.gradient.as_ref(), self.ddt.as_ref()) else {
            return Err(self.not_a_source_set("∇û and ∂û/∂t"));
        };
        for i in 0..n {
            let (ut, vt) = (u_tilde[i], v_tilde[i]);
            if !(ut.is_finite() && vt.is_finite()) {
                return Err(VpmError::InvalidTarget {
                    index: i,
                    field: "u_tilde",
                    value: if ut.is_finite() { vt } else { ut },
                });
            }
            // Convecting velocity ũ + û (Eq. 14).
            let (cu, cv) = (ut + self.u[i], vt + self.v[i]);
            fx[i] = -(dudt[i] + cu * g.dudx[i] + cv * g.dudy[i]);
            fy[i] = -(dvdt[i] + cu * g.dvdx[i] + cv * g.dvdy[i]);
            if let Some((lx, ly)) = laplacian {
                fx[i] += nu * lx[i];
                fy[i] += nu * ly[i];
            }
        }
        Ok(())
    }

    fn not_a_source_set(&self, needs: &str) -> VpmError {
        VpmError::InvalidOption {
            name: "point set",
            value: format!("{:?}", self.wants),
            reason: format!(
                "the source needs {needs}: build the set with the gradient (and the Laplacian for nu > 0) and \
                 update it with the particle rates first"
            ),
        }
    }
}

/// û with ∇û, and (∂û/∂t, ∂v̂/∂t).
type FieldAndDdt = (Induced, (Vec<f64>, Vec<f64>));

/// û with ∇û, and ∂û/∂t by the chain rule (module notes), at the targets: four strength
/// sets of the same particles, Γ and Γu, Γv (with gradients) and Γ̇, on one FMM tree.
fn field_and_chain_rule_ddt(
    particles: &Particles,
    r: ParticleRates,
    tx: &[f64],
    ty: &[f64],
    tol: f64,
    method: Method,
) -> Result<FieldAndDdt> {
    let n = particles.len();
    for (what, len) in [("particle u", r.u.len()), ("particle v", r.v.len()), ("particle dgamma", r.dgamma.len())] {
        if len != n {
            return Err(VpmError::LengthMismatch { what, got: len, expected: n });
        }
    }
    let g = &particles.gamma;
    let gu: Vec<f64> = (0..n).map(|i| g[i] * r.u[i]).collect();
    let gv: Vec<f64> = (0..n).map(|i| g[i] * r.v[i]).collect();
    let sets: [(&[f64], bool); 4] = [(g, true), (&gu, true), (&gv, true), (r.dgamma, false)];
    let [base, a, b, c]: [Evaluation; 4] = induce_many(particles, &sets, tx, ty, tol, method)?
        .try_into()
        .map_err(|_| VpmError::InvalidOption { name: "strength sets", value: "4".into(), reason: "internal".into() })?;
    let (ga, gb) = (a.induced.gradient.unwrap_or_default(), b.induced.gradient.unwrap_or_default());
    let c = c.induced;
    let dudt = (0..tx.len()).map(|k| c.u[k] - ga.dudx[k] - gb.dudy[k]).collect();
    let dvdt = (0..tx.len()).map(|k| c.v[k] - ga.dvdx[k] - gb.dvdy[k]).collect();
    Ok((base.induced, (dudt, dvdt)))
}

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
    use crate::lagrangian::vortices::lamb_oseen_velocity;
    use std::f64::consts::PI;

    /// One Gaussian particle is exactly a Lamb–Oseen vortex of core r_c = √2 σ (Eqs. 5, 9).
    fn vortex_at(x: f64, y: f64, gamma: f64, sigma: f64) -> Particles {
        Particles::from_columns(vec![x], vec![y], vec![gamma], vec![sigma]).unwrap()
    }

    /// A vortex carried by a uniform ũ = U: ∂û/∂t = −(U·∇)û, so the source is
    /// f = −(û·∇)û = (u_θ²/r) r̂, the cyclostrophic pressure gradient ∇p̂.
    #[test]
    fn source_of_a_translating_vortex_is_the_cyclostrophic_balance() {
        let (gamma, sigma, speed) = (0.5, 0.1 / 2f64.sqrt(), 1.0);
        let rc2 = 2.0 * sigma * sigma;
        let xs: Vec<f64> = (0..40).map(|k| 0.02 + 0.01 * k as f64).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 0.3 * x).collect();
        let mut set = PointSet::new(xs.clone(), ys.clone(), Wants::SOURCE).unwrap();
        let rates = ParticleRates { u: &[speed], v: &[0.0], dgamma: &[0.0] };
        set.update(&vortex_at(0.0, 0.0, gamma, sigma), Some(rates), 1e-12, Method::Direct, 0.0).unwrap();
        let n = xs.len();
        let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
        set.momentum_source(0.0, &vec![speed; n], &vec![0.0; n], &mut fx, &mut fy).unwrap();
        let peak = (gamma / (2.0 * PI)).powi(2) / rc2.powf(1.5);
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let (dx, dy) = (xs[i], ys[i]);
            let r = dx.hypot(dy);
            let (u, v) = lamb_oseen_velocity(gamma, rc2, dx, dy);
            let ut2 = u * u + v * v;
            worst = worst.max((fx[i] - ut2 / r * dx / r).hypot(fy[i] - ut2 / r * dy / r) / peak);
        }
        assert!(worst < 1e-9, "source differs from u_θ²/r by {worst:.3e} of the peak");
    }

    /// The chain-rule ∂û/∂t equals the time derivative of û as the particles move and
    /// exchange strength (central difference of the moved cloud).
    #[test]
    fn chain_rule_ddt_is_the_time_derivative_of_the_moving_cloud() {
        let p = Particles::from_columns(
            vec![0.0, 0.03, -0.02, 0.05],
            vec![0.0, 0.01, 0.04, -0.03],
            vec![0.3, -0.1, 0.2, 0.05],
            vec![0.02, 0.025, 0.02, 0.03],
        )
        .unwrap();
        let (u, v, dg) = ([1.0, 0.7, -0.4, 0.2], [0.1, -0.5, 0.3, 0.9], [0.01, -0.02, 0.005, 0.03]);
        let xs = vec![0.01, 0.2, -0.05, 0.04, 0.5];
        let ys = vec![0.02, -0.1, 0.0, -0.02, 0.3];
        let mut set = PointSet::new(xs.clone(), ys.clone(), Wants::SOURCE).unwrap();
        set.update(&p, Some(ParticleRates { u: &u, v: &v, dgamma: &dg }), 1e-14, Method::Direct, 0.0).unwrap();
        let (dudt, dvdt) = set.ddt();
        let moved = |e: f64| {
            let mut q = p.clone();
            for i in 0..q.len() {
                q.x[i] += e * u[i];
                q.y[i] += e * v[i];
                q.gamma[i] += e * dg[i];
            }
            induce(&q, &xs, &ys, &EvalOptions { tol: 1e-14, gradient: false, method: Method::Direct }).unwrap().induced
        };
        let e = 1e-5;
        let (a, b) = (moved(e), moved(-e));
        for k in 0..xs.len() {
            let (fu, fv) = ((a.u[k] - b.u[k]) / (2.0 * e), (a.v[k] - b.v[k]) / (2.0 * e));
            let scale = fu.abs().max(fv.abs()).max(1.0);
            assert!(
                (dudt[k] - fu).abs() < 1e-6 * scale && (dvdt[k] - fv).abs() < 1e-6 * scale,
                "point {k}: chain rule ({}, {}) vs difference ({fu}, {fv})",
                dudt[k],
                dvdt[k]
            );
        }
    }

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

    /// An inviscid source needs no Laplacian; a viscous one says it is missing.
    #[test]
    fn the_inviscid_source_needs_only_the_gradient() {
        let p = vortex_at(0.0, 0.0, 0.5, 0.05);
        let rates = ParticleRates { u: &[0.0], v: &[0.0], dgamma: &[0.0] };
        let wants = Wants { gradient: true, laplacian: false, vorticity: false };
        let mut set = PointSet::new(vec![0.1], vec![0.0], wants).unwrap();
        set.update(&p, Some(rates), 1e-12, Method::Direct, 0.0).unwrap();
        let (mut fx, mut fy) = ([0.0], [0.0]);
        set.momentum_source(0.0, &[0.0], &[0.0], &mut fx, &mut fy).unwrap();
        // Particles at rest: f = −(û·∇)û = u_θ²/r outwards, what −∇p̂ balances.
        let (u, v) = set.u_hat();
        let u_theta2 = u[0] * u[0] + v[0] * v[0];
        assert!((fx[0] - u_theta2 / 0.1).abs() < 1e-10 * fx[0] && fy[0].abs() < 1e-10, "{fx:?} {fy:?}");
        let e = set.momentum_source(1e-3, &[0.0], &[0.0], &mut fx, &mut fy).unwrap_err().to_string();
        assert!(e.contains("Laplacian") || e.contains("∇²û"), "{e}");
    }

    #[test]
    fn the_source_needs_the_rates() {
        let mut set = PointSet::new(vec![0.1], vec![0.0], Wants::SOURCE).unwrap();
        set.update(&vortex_at(0.0, 0.0, 0.5, 0.05), None, 1e-10, Method::Direct, 0.0).unwrap();
        let e = set.momentum_source(0.0, &[0.0], &[0.0], &mut [0.0], &mut [0.0]).unwrap_err().to_string();
        assert!(e.contains("rates"), "{e}");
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
