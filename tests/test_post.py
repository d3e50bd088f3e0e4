"""The project's Python toolkit (post/) on small files it writes itself, no solver run:

- post/foam.py reads a Debian OpenFOAM v1912 field as written by writeCellCentres
  (`nonuniform List<vector>` internal field and patch values) and a `uniform` field
  (expanded to the cell count), writes an internalField rounded to 10 significant digits
  that reads back as those digits, and writes boundary data as a bare list (OpenFOAM v1912
  rejects a FoamFile header there);
- post/particles.py reads a particle file, takes ω̂ from the library (`vpm vorticity`),
  which for one particle is Γ exp(−r²/(2σ²))/(2πσ²), and writes a ParaView series whose
  .vtu files hold the particles;
- post/hgrid.py gives both airfoil scenes' meshes (cell counts of the test meshes).
"""

import json
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

from post import channel_vortex, foam, hgrid, particles  # noqa: E402

HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    location    "0";
    object      %s;
}
"""

CENTRES = HEADER % ("volVectorField", "C") + """
dimensions      [0 1 0 0 0 0 0];

internalField   nonuniform List<vector> 
3
(
(-1.95 -1.95 0)
(-1.85 -1.95 1.177564026e-18)
(-1.75 -1.95 0)
)
;

boundaryField
{
    inlet
    {
        type            calculated;
        value           nonuniform List<vector> 
2
(
(-2 -1.95 0)
(-2 -1.85 0)
)
;
    }
    outlet
    {
        type            zeroGradient;
    }
    frontAndBack
    {
        type            empty;
    }
}
"""

UNIFORM = HEADER % ("volScalarField", "p") + """
dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    inlet { type zeroGradient; }
    outlet { type fixedValue; value uniform 1e5; }
}
"""


class Foam(unittest.TestCase):
    def test_fields_read_written_and_boundary_data(self):
        with ofcase.workdir("post-foam") as tmp:
            c = ofcase.write_file(tmp, "0/C", CENTRES)
            p = ofcase.write_file(tmp, "0/p", UNIFORM)
            C = foam.read_internal(c)
            self.assertEqual(C.shape, (3, 3))
            self.assertEqual(C[1].tolist(), [-1.85, -1.95, 1.177564026e-18])
            self.assertEqual(foam.read_patch(c, "inlet").tolist(), [[-2, -1.95, 0], [-2, -1.85, 0]])
            self.assertIsNone(foam.read_patch(c, "outlet"))
            self.assertEqual(foam.read_internal(p, 3).tolist(), [0.0, 0.0, 0.0])
            self.assertEqual(foam.patch_entry(p, "outlet", "value"), 1e5)
            self.assertEqual([name for _, name in foam.time_dirs(tmp)], ["0"])
            foam.write_internal(p, [1 / 3, 2 / 3, 1.0])
            self.assertEqual(foam.read_internal(p).tolist(), [0.3333333333, 0.6666666667, 1.0])
            self.assertEqual(foam.patch_entry(p, "outlet", "value"), 1e5, "the rest is kept")
            foam.write_boundary_data(tmp, "inlet", [(-2, -1.95, 0), (-2, -1.85, 0)],
                                     {"0": [(1 / 3, 0, 0), (1, 0, 0)]}, "U")
            folder = os.path.join(tmp, "constant", "boundaryData", "inlet")
            with open(os.path.join(folder, "points")) as f:
                text = f.read()
            self.assertNotIn("FoamFile", text)
            self.assertTrue(text.lstrip().startswith("("), text[:80])
            with open(os.path.join(folder, "0", "U")) as f:
                self.assertIn("0.333333333333", f.read())


class Particles(unittest.TestCase):
    def test_reader_library_vorticity_and_series(self):
        with ofcase.workdir("post-particles") as tmp:
            run = os.path.join(tmp, "run")
            ofcase.write_file(run, "0/U", "")
            ofcase.write_file(run, "1/uniform/vpmParticles.csv",
                              "x,y,gamma,sigma\n0.5,0.25,0.02,0.1\n")
            ofcase.write_file(run, "2/uniform/vpmParticles.csv",
                              "x,y,gamma,sigma\n0.6,0.25,0.02,0.1\n0.6,0.45,-0.01,0.1\n")
            P = particles.at(run, "2")
            self.assertEqual(P["gamma"].tolist(), [0.02, -0.01])
            self.assertIsNone(particles.at(run, "0"))
            pts = [(0.5, 0.25), (0.6, 0.25), (0.5, 0.45)]
            om = particles.vorticity(particles.path_at(run, "1"), pts)
            for (x, y), w in zip(pts, om):
                r2 = (x - 0.5) ** 2 + (y - 0.25) ** 2
                exact = 0.02 * math.exp(-r2 / (2 * 0.01)) / (2 * math.pi * 0.01)
                self.assertAlmostEqual(w, exact, delta=1e-12 * 0.02 / (2 * math.pi * 0.01))
            index = particles.write_series(run)
            with open(index) as f:
                series = json.load(f)
            self.assertEqual([s["time"] for s in series["files"]], [1.0, 2.0])
            import meshio
            m = meshio.read(os.path.join(run, series["files"][1]["name"]))
            self.assertEqual(m.points[:, :2].tolist(), [[0.6, 0.25], [0.6, 0.45]])
            self.assertEqual(m.point_data["gamma"].tolist(), [0.02, -0.01])


class HGrid(unittest.TestCase):
    def test_both_scenes(self):
        text, n = hgrid.block_mesh_dict(hgrid.bvi("test"))
        self.assertEqual(n, 7296)   # the BVI test mesh (tests/test_bvi_naca0012.py)
        self.assertIn("inlet { type patch;", text)
        text, n = hgrid.block_mesh_dict(hgrid.naca0021("test"))
        self.assertEqual(n, 9936)   # the seeding scene's test mesh
        self.assertIn("top { type symmetryPlane;", text)
        # the medium BVI mesh between coarse and fine
        _, n = hgrid.block_mesh_dict(hgrid.bvi("medium"))
        self.assertEqual(n, 25116)


class ChannelVortexTable(unittest.TestCase):
    """The channel scenes' exact solution is Lamb-Oseen's: a tabulated core passes only when
    it is the scene's core."""

    def test_only_the_scenes_own_core_passes(self):
        gamma, rc = 0.5, 0.1
        r = [0.01 * k for k in range(41)]
        u = [0.0 if x == 0 else gamma / (2 * math.pi * x) * -math.expm1(-x * x / rc ** 2) for x in r]
        channel_vortex.check_lamb_oseen_table("p.toml", {"r": r, "u_theta": u}, gamma, rc)
        wider = [0.0 if x == 0 else gamma / (2 * math.pi * x) * -math.expm1(-x * x / 0.12 ** 2) for x in r]
        with self.assertRaises(SystemExit) as e:
            channel_vortex.check_lamb_oseen_table("p.toml", {"r": r, "u_theta": wider}, gamma, rc)
        self.assertIn("p.toml: the tabulated u_theta at r = 0.01", str(e.exception))
        with self.assertRaises(SystemExit):
            channel_vortex.check_lamb_oseen_table("p.toml", {"r": r}, gamma, rc)


if __name__ == "__main__":
    unittest.main(verbosity=2)
