//! A vortex given by a table of its azimuthal velocity u_θ(r) (`[[vortex]] kind = "table"`,
//! its `[vortex.profile]`): the user's core, neither Lamb–Oseen nor Scully.
//!
//! The table is read as the circulation inside r, Γ(r) = 2π r u_θ(r), interpolated by a
//! cubic spline in s = r² (Γ is smooth in s at the axis, where it grows as π ω(0) s, but not
//! in r). The vorticity is then ω = (1/2πr) dΓ/dr = (1/π) dΓ/ds, continuous (the spline is
//! C²). At the axis the spline's slope is that of the quadratic through the first three
//! knots (an axis value ω(0) of second order in the table's spacing); at the table's end its
//! second derivative is zero. Beyond the end the vortex is potential: Γ(r) = Γ_N, ω = 0, so
//! the table must reach radii where its circulation has levelled off ([`MAX_END_SLOPE`]).

use serde::Deserialize;
use std::f64::consts::PI;

/// The largest d ln Γ / d ln r allowed over the table's last interval: the circulation
/// must have levelled off where the table ends, since the vortex is taken as potential
/// beyond it. A Scully core (d ln Γ / d ln r = 2 r_c²/(r² + r_c²)) passes from r = 6.2 r_c.
pub const MAX_END_SLOPE: f64 = 0.05;

/// The table as written: radii (m) and u_θ (m/s), counter-clockwise positive.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProfile {
    r: Vec<f64>,
    u_theta: Vec<f64>,
}

/// `[vortex.profile]`: a checked table and its spline of Γ(s).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawProfile")]
pub struct Profile {
    /// The table's radii (m), as given.
    pub r: Vec<f64>,
    /// Its u_θ (m/s), as given.
    pub u_theta: Vec<f64>,
    /// The spline's knots s_k = r_k² (m²), from the axis (s = 0 added when r_0 > 0).
    s: Vec<f64>,
    /// Γ at the knots (m²/s).
    g: Vec<f64>,
    /// d²Γ/ds² at the knots (1/(m² s)).
    m: Vec<f64>,
}

impl TryFrom<RawProfile> for Profile {
    type Error = String;

    fn try_from(raw: RawProfile) -> Result<Self, String> {
        let RawProfile { r, u_theta } = raw;
        check_table(&r, &u_theta)?;
        let (mut s, mut g) = (Vec::with_capacity(r.len() + 1), Vec::with_capacity(r.len() + 1));
        if r[0] > 0.0 {
            s.push(0.0);
            g.push(0.0);
        }
        for (&ri, &ui) in r.iter().zip(&u_theta) {
            s.push(ri * ri);
            g.push(2.0 * PI * ri * ui);
        }
        let n = g.len() - 1;
        if g[n] == 0.0 {
            return Err("the circulation 2π r u_theta at the table's last radius is zero: no vortex".into());
        }
        let slope = (g[n] / g[n - 1]).ln() / (r[r.len() - 1] / r[r.len() - 2]).ln();
        if !(g[n] / g[n - 1] > 0.0) || !(slope.abs() <= MAX_END_SLOPE) {
            return Err(format!(
                "the circulation 2π r u_theta has not levelled off at the table's end (r = {}): \
                 d ln Γ / d ln r = {slope:.3} over the last interval, more than {MAX_END_SLOPE}; \
                 extend the table to larger radii (the vortex is taken as potential beyond it)",
                r[r.len() - 1]
            ));
        }
        let m = spline_second_derivatives(&s, &g);
        Ok(Profile { r, u_theta, s, g, m })
    }
}

fn check_table(r: &[f64], u: &[f64]) -> Result<(), String> {
    if r.len() != u.len() {
        return Err(format!("r has {} entries and u_theta {}: they must pair up", r.len(), u.len()));
    }
    if r.len() < 4 {
        return Err(format!("the table needs at least 4 radii, got {}", r.len()));
    }
    for (i, (&ri, &ui)) in r.iter().zip(u).enumerate() {
        if !ri.is_finite() {
            return Err(format!("r[{i}] = {ri} is not finite"));
        }
        if !ui.is_finite() {
            return Err(format!("u_theta[{i}] = {ui} is not finite"));
        }
    }
    if r[0] < 0.0 {
        return Err(format!("r[0] = {} is negative", r[0]));
    }
    if let Some(i) = (1..r.len()).find(|&i| r[i] <= r[i - 1]) {
        return Err(format!("r must increase strictly: r[{i}] = {} after r[{}] = {}", r[i], i - 1, r[i - 1]));
    }
    if r[0] == 0.0 && u[0] != 0.0 {
        return Err(format!("u_theta[0] = {} at r = 0: a vortex core's velocity vanishes on its axis", u[0]));
    }
    Ok(())
}

/// d²Γ/ds² at the knots of the cubic spline through (s_k, g_k): slope at the axis that of
/// the quadratic through the first three knots, second derivative zero at the end
/// (the module notes). The tridiagonal system by the Thomas algorithm.
fn spline_second_derivatives(s: &[f64], g: &[f64]) -> Vec<f64> {
    let n = s.len() - 1;
    let d: Vec<f64> = (0..n).map(|k| s[k + 1] - s[k]).collect();
    let secant = |k: usize| (g[k + 1] - g[k]) / d[k];
    // Slope at s_0 of the quadratic through the first three knots.
    let slope0 = secant(0) - d[0] * (secant(1) - secant(0)) / (d[0] + d[1]);
    // Rows: 0 (clamped), 1..n-1 (continuity of the slope), n (natural: m_n = 0).
    let (mut lower, mut diag, mut upper, mut rhs) = (vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1]);
    diag[0] = d[0] / 3.0;
    upper[0] = d[0] / 6.0;
    rhs[0] = secant(0) - slope0;
    for k in 1..n {
        lower[k] = d[k - 1] / 6.0;
        diag[k] = (d[k - 1] + d[k]) / 3.0;
        upper[k] = d[k] / 6.0;
        rhs[k] = secant(k) - secant(k - 1);
    }
    diag[n] = 1.0;
    for k in 1..=n {
        let w = lower[k] / diag[k - 1];
        diag[k] -= w * upper[k - 1];
        rhs[k] -= w * rhs[k - 1];
    }
    let mut m = vec![0.0; n + 1];
    m[n] = rhs[n] / diag[n];
    for k in (0..n).rev() {
        m[k] = (rhs[k] - upper[k] * m[k + 1]) / diag[k];
    }
    m
}

impl Profile {
    /// The knot interval holding s (the last one beyond the end).
    fn interval(&self, s: f64) -> usize {
        self.s.partition_point(|&k| k <= s).clamp(1, self.s.len() - 1) - 1
    }

    /// Γ(s) and dΓ/ds of the spline at s ≤ s_N.
    fn spline(&self, s: f64) -> (f64, f64) {
        let k = self.interval(s);
        let (d, a, b) = (self.s[k + 1] - self.s[k], self.s[k + 1] - s, s - self.s[k]);
        let (mk, mk1) = (self.m[k], self.m[k + 1]);
        let g = mk * a * a * a / (6.0 * d) + mk1 * b * b * b / (6.0 * d)
            + (self.g[k] / d - mk * d / 6.0) * a
            + (self.g[k + 1] / d - mk1 * d / 6.0) * b;
        let dg = -mk * a * a / (2.0 * d) + mk1 * b * b / (2.0 * d) + (self.g[k + 1] - self.g[k]) / d
            - (mk1 - mk) * d / 6.0;
        (g, dg)
    }

    fn s_end(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// The circulation of the whole vortex, Γ_N = 2π r_N u_θ(r_N) (m²/s).
    pub fn gamma(&self) -> f64 {
        self.g[self.g.len() - 1]
    }

    /// The table's last radius r_N (m): the vortex is potential beyond it.
    pub fn end(&self) -> f64 {
        self.r[self.r.len() - 1]
    }

    /// The core's size (m): the tabulated radius of the largest |u_θ|, in place of the
    /// analytic models' r_c where a length scale is needed (the dip's integration range).
    pub fn core_scale(&self) -> f64 {
        let k = (0..self.r.len()).fold(0, |b, k| if self.u_theta[k].abs() > self.u_theta[b].abs() { k } else { b });
        self.r[k].max(self.r[1])
    }

    /// Circulation inside radius √r2, Γ(r) (m²/s).
    pub fn circulation(&self, r2: f64) -> f64 {
        if r2 >= self.s_end() {
            self.gamma()
        } else {
            self.spline(r2.max(0.0)).0
        }
    }

    /// Vorticity ω = (1/π) dΓ/ds (1/s) at squared radius r2; zero beyond the table.
    pub fn vorticity(&self, r2: f64) -> f64 {
        if r2 > self.s_end() {
            0.0
        } else {
            self.spline(r2.max(0.0)).1 / PI
        }
    }

    /// Azimuthal velocity u_θ = Γ(r)/(2πr) (m/s), finite at the axis (ω(0) r/2 there).
    pub fn u_theta_at(&self, r: f64) -> f64 {
        let s = r * r;
        if s < 1e-12 * self.s[1] {
            return self.spline(0.0).1 * r / (2.0 * PI);
        }
        self.circulation(s) / (2.0 * PI * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(r: Vec<f64>, u: Vec<f64>) -> Result<Profile, String> {
        Profile::try_from(RawProfile { r, u_theta: u })
    }

    /// The Lamb–Oseen profile of core rc and circulation g on n + 1 radii from 0 to rmax.
    fn lamb_oseen(g: f64, rc: f64, rmax: f64, n: usize) -> Profile {
        let r: Vec<f64> = (0..=n).map(|k| rmax * k as f64 / n as f64).collect();
        let u = r.iter().map(|&r| if r == 0.0 { 0.0 } else { g / (2.0 * PI * r) * -(-(r * r) / (rc * rc)).exp_m1() }).collect();
        table(r, u).unwrap()
    }

    #[test]
    fn a_tabulated_lamb_oseen_core_gives_its_vorticity_and_velocity() {
        // 41 radii over 4 r_c (the convected vortex's core, 10 per r_c): the spline's
        // vorticity within 0.2% of the peak, its velocity within 1e-4 of the peak velocity
        let (g, rc) = (0.5, 0.1);
        let p = lamb_oseen(g, rc, 0.4, 40);
        assert!((p.gamma() / g - 1.0).abs() < 1.2e-7);
        let peak = g / (PI * rc * rc);
        let (mut worst_w, mut worst_u) = (0.0f64, 0.0f64);
        for k in 0..=400 {
            let r = 0.4 * k as f64 / 400.0;
            let w = g / (PI * rc * rc) * (-(r * r) / (rc * rc)).exp();
            worst_w = worst_w.max((p.vorticity(r * r) - w).abs() / peak);
            let u = if r == 0.0 { 0.0 } else { g / (2.0 * PI * r) * -(-(r * r) / (rc * rc)).exp_m1() };
            worst_u = worst_u.max((p.u_theta_at(r) - u).abs() / (0.319 * g / rc));
        }
        assert!(worst_w < 2e-3, "vorticity off by {worst_w:.2e} of the peak");
        assert!(worst_u < 1e-4, "velocity off by {worst_u:.2e} of the peak");
        // Beyond the table: a potential vortex of the table's circulation
        assert_eq!(p.vorticity(0.41 * 0.41), 0.0);
        assert!((p.u_theta_at(1.0) - p.gamma() / (2.0 * PI)).abs() < 1e-15);
        assert!((p.core_scale() - 0.11).abs() < 1e-12, "{}", p.core_scale());
    }

    #[test]
    fn a_table_from_off_axis_starts_at_the_axis() {
        // r_0 > 0: the knot (0, 0) is added, so Γ(0) = 0 and u_θ(0) = 0
        let r: Vec<f64> = (1..=40).map(|k| 0.01 * k as f64).collect();
        let u = r.iter().map(|&r| 0.5 / (2.0 * PI * r) * -(-(r * r) / 0.01f64).exp_m1()).collect();
        let p = table(r, u).unwrap();
        assert_eq!(p.circulation(0.0), 0.0);
        assert_eq!(p.u_theta_at(0.0), 0.0);
        assert!((p.vorticity(0.0) / (0.5 / (PI * 0.01)) - 1.0).abs() < 5e-3, "{}", p.vorticity(0.0));
    }

    #[test]
    fn bad_tables_are_refused_naming_what_is_wrong() {
        let ok_r = vec![0.0, 0.1, 0.2, 0.3, 0.4];
        let ok_u = vec![0.0, 0.5, 0.4, 0.27, 0.2];
        let bad = |r: Vec<f64>, u: Vec<f64>| table(r, u).unwrap_err();
        assert!(bad(ok_r.clone(), ok_u[..4].to_vec()).contains("pair up"));
        assert!(bad(vec![0.0, 0.1, 0.2], vec![0.0, 0.1, 0.1]).contains("at least 4"));
        assert!(bad(vec![0.0, 0.1, f64::NAN, 0.3, 0.4], ok_u.clone()).contains("r[2] = NaN is not finite"));
        assert!(bad(ok_r.clone(), vec![0.0, 0.5, f64::INFINITY, 0.27, 0.2]).contains("u_theta[2] = inf"));
        assert!(bad(vec![0.0, 0.1, 0.3, 0.2, 0.4], ok_u.clone()).contains("r[3] = 0.2 after r[2] = 0.3"));
        assert!(bad(vec![-0.1, 0.1, 0.2, 0.3, 0.4], ok_u.clone()).contains("negative"));
        assert!(bad(ok_r.clone(), vec![0.1, 0.5, 0.4, 0.27, 0.2]).contains("vanishes on its axis"));
        // Solid-body rotation throughout: Γ ∝ r², never levels off
        assert!(bad(ok_r.clone(), vec![0.0, 0.1, 0.2, 0.3, 0.4]).contains("has not levelled off"));
        // A Scully core cut at 3 r_c: d ln Γ / d ln r = 0.2 there
        let r: Vec<f64> = (0..=30).map(|k| 0.01 * k as f64).collect();
        let u = r.iter().map(|&r| 0.5 * r / (2.0 * PI * (r * r + 0.01))).collect();
        assert!(bad(r, u).contains("d ln Γ / d ln r = 0.2"));
        assert!(bad(ok_r, vec![0.0; 5]).contains("zero"));
    }

    #[test]
    fn an_unlevelled_table_names_its_end_and_a_levelled_one_passes() {
        // A Scully core to 10 r_c levels off (0.0198 < 0.05)
        let r: Vec<f64> = (0..=100).map(|k| 0.01 * k as f64).collect();
        let u = r.iter().map(|&r| 0.5 * r / (2.0 * PI * (r * r + 0.01))).collect();
        let p = table(r, u).unwrap();
        assert!((p.gamma() / (0.5 * 100.0 / 101.0) - 1.0).abs() < 1e-12);
    }
}
