//! Legacy ASCII VTK polydata of the particles, for viewing in ParaView.

use crate::error::Result;
use crate::io::columns::{check_lengths, particle_columns};
use crate::io::write::{write_atomic, Num};
use crate::particles::Particles;
use std::path::Path;

/// Write particles as legacy ASCII VTK polydata (one vertex per particle, z = 0) with point
/// scalars gamma and sigma and a TIME field, which ParaView uses to order a file series.
pub fn write_particles_vtk(path: &Path, p: &Particles, time: f64) -> Result<()> {
    check_lengths(&particle_columns(p))?;
    let n = p.len();
    write_atomic(path, |w| {
        write!(w, "# vtk DataFile Version 3.0\nrust-vpm particles, t = {}\nASCII\nDATASET POLYDATA\n", Num(time))?;
        writeln!(w, "FIELD FieldData 1\nTIME 1 1 double\n{}", Num(time))?;
        writeln!(w, "POINTS {n} double")?;
        for i in 0..n {
            writeln!(w, "{} {} 0", Num(p.x[i]), Num(p.y[i]))?;
        }
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        writeln!(w, "POINT_DATA {n}")?;
        for (name, values) in [("gamma", &p.gamma), ("sigma", &p.sigma)] {
            writeln!(w, "SCALARS {name} double 1\nLOOKUP_TABLE default")?;
            for &v in values {
                writeln!(w, "{}", Num(v))?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::fixtures::{bits, sample_particles};
    use std::fs;

    /// A legacy-VTK polydata file as a minimal reader sees it.
    #[derive(Debug, Default)]
    struct Vtk {
        time: f64,
        points: Vec<[f64; 3]>,
        vertices: Vec<Vec<usize>>,
        scalars: Vec<(String, Vec<f64>)>,
    }

    /// Parse the subset of legacy ASCII VTK that `write_particles_vtk` emits, checking
    /// every count against the data that follows.
    fn parse_vtk(text: &str) -> Vtk {
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("# vtk DataFile Version 3.0"));
        assert!(lines.next().unwrap().len() <= 256, "title line too long");
        let mut tok = lines.flat_map(str::split_whitespace);
        let mut word = || tok.next().expect("unexpected end of file");
        assert_eq!([word(), word(), word()], ["ASCII", "DATASET", "POLYDATA"]);
        let mut vtk = Vtk::default();
        let mut n_points = 0;
        while let Some(section) = tok.next() {
            let mut word = || tok.next().expect("unexpected end of file");
            let num = |w: &str| w.parse::<f64>().unwrap();
            let int = |w: &str| w.parse::<usize>().unwrap();
            match section {
                "FIELD" => {
                    assert_eq!([word(), word()], ["FieldData", "1"]);
                    assert_eq!([word(), word(), word(), word()], ["TIME", "1", "1", "double"]);
                    vtk.time = num(word());
                }
                "POINTS" => {
                    n_points = int(word());
                    assert_eq!(word(), "double");
                    vtk.points = (0..n_points).map(|_| [num(word()), num(word()), num(word())]).collect();
                }
                "VERTICES" => {
                    let (cells, size) = (int(word()), int(word()));
                    vtk.vertices = (0..cells).map(|_| (0..int(word())).map(|_| int(word())).collect()).collect();
                    assert_eq!(size, vtk.vertices.iter().map(|c| c.len() + 1).sum::<usize>());
                }
                "POINT_DATA" => assert_eq!(int(word()), n_points),
                "SCALARS" => {
                    let name = word().to_string();
                    assert_eq!([word(), word(), word(), word()], ["double", "1", "LOOKUP_TABLE", "default"]);
                    vtk.scalars.push((name, (0..n_points).map(|_| num(word())).collect()));
                }
                other => panic!("unexpected section {other}"),
            }
        }
        vtk
    }

    #[test]
    fn vtk_is_legacy_polydata_with_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.vtk");
        let p = sample_particles();
        write_particles_vtk(&path, &p, 0.125).unwrap();
        let vtk = parse_vtk(&fs::read_to_string(&path).unwrap());
        assert_eq!(vtk.time, 0.125);
        let xyz: Vec<[u64; 3]> = (0..p.len()).map(|i| [p.x[i].to_bits(), p.y[i].to_bits(), 0]).collect();
        assert_eq!(vtk.points.iter().map(|q| q.map(f64::to_bits)).collect::<Vec<_>>(), xyz);
        assert_eq!(vtk.vertices, (0..p.len()).map(|i| vec![i]).collect::<Vec<_>>());
        assert_eq!(vtk.scalars.len(), 2);
        assert_eq!((vtk.scalars[0].0.as_str(), bits(&vtk.scalars[0].1)), ("gamma", bits(&p.gamma)));
        assert_eq!((vtk.scalars[1].0.as_str(), bits(&vtk.scalars[1].1)), ("sigma", bits(&p.sigma)));
    }
}
