//! The split-velocity sources at fixed points (cell or face centres): û, ∇û (Eq. 25),
//! ∇²û and ∂û/∂t by the chain rule (Eqs. 20–22), and from them the momentum source
//! f = −s_m(û) + ν∇²û (Eq. 14); see [`super`] for the derivation.

use crate::coupling::sources::{ParticleRates, Wants};
use crate::error::{Result, VpmError};
use crate::lagrangian::vorticity::{laplacian_at, vorticity_at};
use crate::particles::Particles;
use crate::velocity::evaluate::{induce, induce_many, validate_targets, Strength};
use crate::velocity::options::{EvalOptions, Method};
use crate::velocity::result::{Evaluation, Gradient, Induced};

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

    pub(super) fn not_a_source_set(&self, needs: &str) -> VpmError {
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

/// û with ∇û, and ∂û/∂t by the chain rule (module notes), at the targets: two strength
/// sets of the same particles on one FMM tree, Γ with the gradient and the rate set of
/// `velocity::rate`, whose expansions are the time derivatives of Γ's.
fn field_and_chain_rule_ddt(
    particles: &Particles,
    r: ParticleRates,
    tx: &[f64],
    ty: &[f64],
    tol: f64,
    method: Method,
) -> Result<FieldAndDdt> {
    let g = &particles.gamma;
    let sets =
        [Strength::Field { gamma: g, gradient: true }, Strength::Rate { gamma: g, dgamma: r.dgamma, u: r.u, v: r.v }];
    let [field, rate]: [Evaluation; 2] = induce_many(particles, &sets, tx, ty, tol, method)?
        .try_into()
        .map_err(|_| VpmError::InvalidOption { name: "strength sets", value: "2".into(), reason: "internal".into() })?;
    Ok((field.induced, (rate.induced.u, rate.induced.v)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::sources::test_vortex::vortex_at;
    use crate::lagrangian::vortices::lamb_oseen_velocity;
    use std::f64::consts::PI;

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
}
