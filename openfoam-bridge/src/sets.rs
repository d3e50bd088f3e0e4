//! Point and segment sets: fixed points (cell and face centres) and segments (owner to
//! neighbour cell centre of every face) that are evaluated together once per particle move,
//! with ∂û/∂t by the chain rule from the particle rates of the last advance (Eqs. 20–22);
//! from them û, the momentum source f = −s_m(û) + ν∇²û and the inviscid acceleration
//! (Eq. 14).

use crate::error::{check_lengths, guard, usage, Error, Failure};
use crate::solver::Solver;
use rust_vpm::coupling::sources::points::PointSet;
use rust_vpm::coupling::sources::segments::SegmentSet;
use rust_vpm::coupling::sources::Wants;

impl Solver {
    fn point_set(&self, id: usize) -> Result<&PointSet, Failure> {
        self.point_sets.get(id).ok_or_else(|| usage(format!("no point set {id} (there are {})", self.point_sets.len())))
    }

    fn segment_set(&self, id: usize) -> Result<&SegmentSet, Failure> {
        self.segment_sets
            .get(id)
            .ok_or_else(|| usage(format!("no segment set {id} (there are {})", self.segment_sets.len())))
    }

    /// Register points evaluated together by `point_set_update`, with ∇û if `gradient`.
    /// Returns the set's id.
    pub fn point_set_create(&mut self, x: &[f64], y: &[f64], gradient: bool) -> Result<usize, Error> {
        guard("point_set_create", || {
            let wants = Wants { gradient, laplacian: false, vorticity: false };
            self.point_sets.push(PointSet::new(x.to_vec(), y.to_vec(), wants)?);
            Ok(self.point_sets.len() - 1)
        })
    }

    /// Evaluate point set `id` at time `time` (s) (zero rates before the first advance).
    pub fn point_set_update(&mut self, id: usize, time: f64) -> Result<(), Error> {
        guard("point_set_update", || {
            self.point_set(id)?;
            let (tol, method) = (self.coupler.config().fmm.tol, self.coupler.config().fmm.method);
            self.point_sets[id].update(self.coupler.particles(), self.coupler.rates(), tol, method, time)?;
            let set = &self.point_sets[id];
            self.counts.add(set.len(), set.wants());
            Ok(())
        })
    }

    /// û, v̂ (m/s) of point set `id` at its latest level.
    pub fn point_set_velocity(&self, id: usize, u: &mut [f64], v: &mut [f64]) -> Result<(), Error> {
        guard("point_set_velocity", || {
            let set = self.point_set(id)?;
            check_lengths(set.len(), &[("point set u", u.len()), ("point set v", v.len())])?;
            if set.time().is_none() {
                return Err(usage(format!("point set {id} has not been updated yet")));
            }
            let (uh, vh) = set.u_hat();
            u.copy_from_slice(uh);
            v.copy_from_slice(vh);
            Ok(())
        })
    }

    /// The inviscid acceleration a = −s_m(û)/ρ (m/s², Eq. 14) at the points of set `id`
    /// (created with the gradient, updated after an advance), with ũ (m/s) at the points.
    pub fn point_set_acceleration(
        &self,
        id: usize,
        u_tilde: &[f64],
        v_tilde: &[f64],
        ax: &mut [f64],
        ay: &mut [f64],
    ) -> Result<(), Error> {
        guard("point_set_acceleration", || Ok(self.point_set(id)?.momentum_source(0.0, u_tilde, v_tilde, ax, ay)?))
    }

    /// Register segments a → b (m). Returns the set's id.
    pub fn segment_set_create(&mut self, ax: &[f64], ay: &[f64], bx: &[f64], by: &[f64]) -> Result<usize, Error> {
        guard("segment_set_create", || {
            let set = SegmentSet::new(ax.to_vec(), ay.to_vec(), bx.to_vec(), by.to_vec(), self.laplacian)?;
            self.segment_sets.push(set);
            Ok(self.segment_sets.len() - 1)
        })
    }

    /// Evaluate segment set `id` at time `time` (s) (see `point_set_update`).
    pub fn segment_set_update(&mut self, id: usize, time: f64) -> Result<(), Error> {
        guard("segment_set_update", || {
            self.segment_set(id)?;
            let (tol, method) = (self.coupler.config().fmm.tol, self.coupler.config().fmm.method);
            self.segment_sets[id].update(self.coupler.particles(), self.coupler.rates(), tol, method, time)?;
            let points = self.segment_sets[id].points();
            self.counts.add(points.len(), points.wants());
            Ok(())
        })
    }

    /// ∫_a^b f·dl (m²/s²) along every segment of set `id`, f = −s_m(û) + ν∇²û (Eq. 14) by
    /// 3-point Gauss, with ũ (m/s) at both ends from the previous level.
    pub fn segment_set_sources(
        &self,
        id: usize,
        u_tilde_a: &[f64],
        v_tilde_a: &[f64],
        u_tilde_b: &[f64],
        v_tilde_b: &[f64],
        out: &mut [f64],
    ) -> Result<(), Error> {
        guard("segment_set_sources", || {
            // ν∇²û only if evaluated (`[sources] laplacian`)
            let nu = if self.laplacian { self.nu } else { 0.0 };
            Ok(self.segment_set(id)?.line_integrals(nu, [u_tilde_a, v_tilde_a], [u_tilde_b, v_tilde_b], out)?)
        })
    }

    /// ∫_a^b a·dl (m²/s²) along every segment of set `id`, a the inviscid acceleration of
    /// `point_set_acceleration`.
    pub fn segment_set_acceleration(
        &self,
        id: usize,
        u_tilde_a: &[f64],
        v_tilde_a: &[f64],
        u_tilde_b: &[f64],
        v_tilde_b: &[f64],
        out: &mut [f64],
    ) -> Result<(), Error> {
        guard("segment_set_acceleration", || {
            Ok(self.segment_set(id)?.line_integrals(0.0, [u_tilde_a, v_tilde_a], [u_tilde_b, v_tilde_b], out)?)
        })
    }

    /// ∫_a^b ∇²û·dl (1/s) along every segment of set `id`, for the viscous part μ∇²û that a
    /// solver with variable viscosity multiplies by its own face μ.
    pub fn segment_set_laplacian(&self, id: usize, out: &mut [f64]) -> Result<(), Error> {
        guard("segment_set_laplacian", || Ok(self.segment_set(id)?.laplacian_integrals(out)?))
    }
}

#[cfg(test)]
mod tests {
    use crate::bridge::Sampler;
    use crate::testing::{solver_from, VORTEX};

    struct Still;

    impl Sampler for Still {
        fn sample(
            &mut self,
            _: &[f64],
            _: &[f64],
            u: &mut [f64],
            v: &mut [f64],
            inside: &mut [u8],
        ) -> Result<(), String> {
            u.fill(0.0);
            v.fill(0.0);
            inside.fill(1);
            Ok(())
        }
    }

    /// The segment-set line integral through the bridge equals the library's.
    #[test]
    fn segment_sources_through_the_bridge() {
        let (mut s, _dir) = solver_from(VORTEX);
        let (ax, ay, bx, by) = ([0.05, -0.1], [0.0, 0.05], [0.15, 0.1], [0.02, 0.05]);
        let id = s.segment_set_create(&ax, &ay, &bx, &by).unwrap();
        s.segment_set_update(id, 0.0).unwrap();
        let z = [0.0; 2];
        let mut out = [0.0; 2];
        let e = s.segment_set_sources(id, &z, &z, &z, &z, &mut out).unwrap_err().to_string();
        assert!(
            e.starts_with("segment_set_sources: ") && e.contains("rates"),
            "no rates before the first advance: {e}"
        );
        s.advance_with(0.0, 0.01, Still).unwrap();
        s.segment_set_update(id, 0.01).unwrap();
        s.segment_set_sources(id, &z, &z, &z, &z, &mut out).unwrap();
        let mut expect = [0.0; 2];
        s.segment_sets[id].line_integrals(1e-4, [&z, &z], [&z, &z], &mut expect).unwrap();
        assert_eq!(out, expect);
        assert!(out[0] > 0.0, "outward radial segment: pressure rises outward");
        let mut lap = [0.0; 2];
        s.segment_set_laplacian(id, &mut lap).unwrap();
        assert!(lap.iter().all(|l| l.is_finite()));
        let e = s.segment_set_update(7, 0.0).unwrap_err().to_string();
        assert!(e.contains("no segment set 7"), "{e}");
    }

    /// û of a point set, and its acceleration once the rates exist; lengths are checked.
    #[test]
    fn point_sets_through_the_bridge() {
        let (mut s, _dir) = solver_from(VORTEX);
        let (x, y) = ([0.05, 0.0, -0.1], [0.0, 0.1, 0.0]);
        let id = s.point_set_create(&x, &y, true).unwrap();
        let (mut u, mut v) = ([0.0; 3], [0.0; 3]);
        let e = s.point_set_velocity(id, &mut u, &mut v).unwrap_err().to_string();
        assert!(e.contains("has not been updated yet"), "{e}");
        s.advance_with(0.0, 0.01, Still).unwrap();
        s.point_set_update(id, 0.01).unwrap();
        s.point_set_velocity(id, &mut u, &mut v).unwrap();
        assert!(v[0] > 0.0 && u[1] < 0.0, "counter-clockwise vortex: {u:?} {v:?}");
        let e = s.point_set_velocity(id, &mut u[..2], &mut v).unwrap_err().to_string();
        assert!(e.starts_with("point_set_velocity: ") && e.contains("point set u"), "{e}");
        let (mut ax, mut ay) = ([0.0; 3], [0.0; 3]);
        s.point_set_acceleration(id, &[0.0; 3], &[0.0; 3], &mut ax, &mut ay).unwrap();
        // a = -s_m/rho: minus the centripetal (u^.grad)u^, outward on both sides
        assert!(ax[0] > 0.0 && ax[2] < 0.0, "{ax:?}");
        assert!(s.counters().starts_with("u^ at 3 points, grad u^ at 3"), "{}", s.counters());
    }
}
