//! The core's thermodynamic dip carried by the particles (`rust_vpm::coupling::dip`;
//! docs/coupling.md, "The core's thermodynamic dip"), for the vpmDip interpolation scheme.

use crate::error::{check_lengths, guard, Error};
use crate::solver::Solver;
use rust_vpm::coupling::dip;

impl Solver {
    /// Whether the particles carry an enthalpy dip.
    pub fn has_enthalpy_dip(&self) -> bool {
        self.coupler.particles().has_h_dip()
    }

    /// The particles' enthalpy dip ĥ (J/kg) at the points (x, y) (m).
    pub fn enthalpy_dip(&self, x: &[f64], y: &[f64], out: &mut [f64]) -> Result<(), Error> {
        guard("enthalpy_dip", || {
            check_lengths(x.len(), &[("y", y.len()), ("out", out.len())])?;
            out.copy_from_slice(&dip::enthalpy_dip_at(self.coupler.particles(), x, y)?);
            Ok(())
        })
    }

    /// The face value of the particles' enthalpy dip (J/kg) at faces: centre (x, y) (m), unit
    /// normal (nx, ny), distance h (m) between the face's two cell centres along the normal.
    pub fn face_enthalpy_dip(
        &self,
        x: &[f64],
        y: &[f64],
        nx: &[f64],
        ny: &[f64],
        h: &[f64],
        out: &mut [f64],
    ) -> Result<(), Error> {
        guard("face_enthalpy_dip", || {
            check_lengths(x.len(), &[("out", out.len())])?;
            out.copy_from_slice(&dip::face_enthalpy_dip(self.coupler.particles(), x, y, nx, ny, h)?);
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::{solver_from, VORTEX};

    /// The Lamb–Oseen core carries its dip, deepest at the centre; lengths are checked.
    #[test]
    fn the_dip_through_the_bridge() {
        let (s, _dir) = solver_from(VORTEX);
        assert!(s.has_enthalpy_dip());
        let mut out = [0.0; 2];
        s.enthalpy_dip(&[0.0, 0.2], &[0.0, 0.0], &mut out).unwrap();
        assert!(out[0].abs() > out[1].abs() && out[0] != 0.0, "{out:?}");
        let e = s.enthalpy_dip(&[0.0, 0.1], &[0.0, 0.0], &mut out[..1]).unwrap_err().to_string();
        assert!(e.starts_with("enthalpy_dip: ") && e.contains("out"), "{e}");
        s.face_enthalpy_dip(&[0.01], &[0.0], &[1.0], &[0.0], &[0.02], &mut out[..1]).unwrap();
        assert!(out[0].is_finite() && out[0] != 0.0, "{out:?}");
        let e = s.face_enthalpy_dip(&[0.01], &[0.0], &[1.0], &[0.0], &[0.0], &mut out[..1]).unwrap_err();
        assert!(e.to_string().starts_with("face_enthalpy_dip: "), "{e}");
    }
}
