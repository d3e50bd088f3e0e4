//! Vortex particles: position x (m), strength Γ (m²/s, counter-clockwise positive) and
//! core radius σ (m) of the Gaussian blob of Eqs. 4–6, and a second strength q (J/kg·m²)
//! for the enthalpy dip of the core (`crate::coupling::dip`; zero unless the particles came from an
//! analytic vortex of a coupled compressible solver). Stored as structure-of-arrays so the
//! summation kernels stream through contiguous memory.

use crate::error::{Result, VpmError};

/// A set of 2D vortex particles (Eq. 4): ω(x) = Σ Γ_i ζ_σi(x − x_i).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// x position (m).
    pub x: Vec<f64>,
    /// y position (m).
    pub y: Vec<f64>,
    /// Circulation Γ (m²/s), counter-clockwise positive.
    pub gamma: Vec<f64>,
    /// Gaussian core radius σ (m), Eq. 5.
    pub sigma: Vec<f64>,
    /// Enthalpy-dip strength q (J/kg·m²): ĥ(x) = Σ q_i ζ_σi(x − x_i), the homentropic
    /// core's enthalpy dip carried with the vortex (`crate::coupling::dip`).
    pub h_dip: Vec<f64>,
}

impl Particles {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set with room for `n` particles.
    pub fn with_capacity(n: usize) -> Self {
        Particles {
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            gamma: Vec::with_capacity(n),
            sigma: Vec::with_capacity(n),
            h_dip: Vec::with_capacity(n),
        }
    }

    /// Build from columns, checking lengths and values.
    pub fn from_columns(x: Vec<f64>, y: Vec<f64>, gamma: Vec<f64>, sigma: Vec<f64>) -> Result<Self> {
        let n = x.len();
        for (what, len) in [("y", y.len()), ("gamma", gamma.len()), ("sigma", sigma.len())] {
            if len != n {
                return Err(VpmError::LengthMismatch { what, got: len, expected: n });
            }
        }
        let h_dip = vec![0.0; n];
        let p = Particles { x, y, gamma, sigma, h_dip };
        p.validate()?;
        Ok(p)
    }

    /// The same particles carrying the enthalpy-dip strengths `h_dip` (J/kg·m²).
    pub fn with_h_dip(mut self, h_dip: Vec<f64>) -> Result<Self> {
        if h_dip.len() != self.len() {
            return Err(VpmError::LengthMismatch { what: "h_dip", got: h_dip.len(), expected: self.len() });
        }
        self.h_dip = h_dip;
        self.validate()?;
        Ok(self)
    }

    /// Do any particles carry an enthalpy dip?
    pub fn has_h_dip(&self) -> bool {
        self.h_dip.iter().any(|&q| q != 0.0)
    }

    /// Append one particle without an enthalpy dip (not validated; call
    /// [`Particles::validate`]).
    pub fn push(&mut self, x: f64, y: f64, gamma: f64, sigma: f64) {
        self.push_with_h_dip(x, y, gamma, sigma, 0.0);
    }

    /// Append one particle with enthalpy-dip strength `h_dip` (J/kg·m²).
    pub fn push_with_h_dip(&mut self, x: f64, y: f64, gamma: f64, sigma: f64, h_dip: f64) {
        self.x.push(x);
        self.y.push(y);
        self.gamma.push(gamma);
        self.sigma.push(sigma);
        self.h_dip.push(h_dip);
    }

    /// Append all of `other`.
    pub fn extend(&mut self, other: &Particles) {
        self.x.extend_from_slice(&other.x);
        self.y.extend_from_slice(&other.y);
        self.gamma.extend_from_slice(&other.gamma);
        self.sigma.extend_from_slice(&other.sigma);
        self.h_dip.extend_from_slice(&other.h_dip);
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Check that all values are finite and every core is positive, naming the first
    /// offending particle.
    pub fn validate(&self) -> Result<()> {
        if self.h_dip.len() != self.len() {
            return Err(VpmError::LengthMismatch { what: "h_dip", got: self.h_dip.len(), expected: self.len() });
        }
        for i in 0..self.len() {
            for (field, value) in
                [("x", self.x[i]), ("y", self.y[i]), ("gamma", self.gamma[i]), ("h_dip", self.h_dip[i])]
            {
                if !value.is_finite() {
                    return Err(VpmError::InvalidParticle { index: i, field, value, reason: "not finite" });
                }
            }
            let s = self.sigma[i];
            if !s.is_finite() || s <= 0.0 {
                return Err(VpmError::InvalidParticle {
                    index: i,
                    field: "sigma",
                    value: s,
                    reason: "the core radius must be finite and positive",
                });
            }
        }
        Ok(())
    }

    /// Largest core radius σ_max (m); 0 for an empty set.
    pub fn sigma_max(&self) -> f64 {
        self.sigma.iter().copied().fold(0.0, f64::max)
    }

    /// Bounding box [x_min, y_min, x_max, y_max] (m); infinities for an empty set.
    pub fn bounding_box(&self) -> [f64; 4] {
        self.x
            .iter()
            .zip(&self.y)
            .fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, (&x, &y)| {
                [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)]
            })
    }

    /// Total circulation Σ Γ_i (m²/s): conserved by convection and by PSE diffusion.
    pub fn total_circulation(&self) -> f64 {
        self.gamma.iter().sum()
    }

    /// Linear impulse I = Σ Γ_i (y_i, −x_i) (m³/s): conserved by an unbounded inviscid flow.
    pub fn linear_impulse(&self) -> [f64; 2] {
        self.linear_impulse_about((0.0, 0.0))
    }

    /// I with positions measured from `origin` (m): I(0) − Γ_total (o_y, −o_x).
    pub fn linear_impulse_about(&self, origin: (f64, f64)) -> [f64; 2] {
        let mut ix = 0.0;
        let mut iy = 0.0;
        for i in 0..self.len() {
            ix += self.gamma[i] * (self.y[i] - origin.1);
            iy -= self.gamma[i] * (self.x[i] - origin.0);
        }
        [ix, iy]
    }

    /// Angular impulse A = Σ Γ_i |x_i|² (m⁴/s): conserved by inviscid self-induced motion;
    /// grows by 4νΓ_total per unit time under viscous diffusion.
    pub fn angular_impulse(&self) -> f64 {
        self.angular_impulse_about((0.0, 0.0))
    }

    /// A with positions measured from `origin` (m), summed directly: far from the origin
    /// the shifted form A(0) − 2o·ΣΓx + |o|²Γ would cancel most of its digits.
    pub fn angular_impulse_about(&self, origin: (f64, f64)) -> f64 {
        (0..self.len())
            .map(|i| {
                let (x, y) = (self.x[i] - origin.0, self.y[i] - origin.1);
                self.gamma[i] * (x * x + y * y)
            })
            .sum()
    }
}
