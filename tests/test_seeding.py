"""Seeding particles from the mesh vorticity in vpmPisoFoam (issue 5, Eqs. 26-33).

The convected Lamb-Oseen vortex of cases/convected-vortex, but with no particles at the
start: the vortex is on the mesh (h = 0.1) and a seeding line at x = 0.4 (y from -0.5 to
0.5, h_p = u_ref dt = 1/30, conditional at 5% of the peak seen) takes it over as it crosses
(t = 0 ... 1; the run goes on to t = 1.5). Checks:

- the line reads only the cells next to it (< 3% of the mesh);
- particles are seeded while the vortex crosses and not once it has passed (conditional
  seeding), and the log reports the count each step;
- the transfer leaves u unchanged: max|Utilde + Uhat - U| / max|U| after each seeding is at
  round-off level;
- the total circulation in the domain, mesh (sum of curl(Utilde) dA) plus particles (sum of
  Gamma), stays within 1% of the vortex's 0.5 at every written time, through the seeding
  and after it (stock pisoFoam keeps it to 2e-4 on this case);
- by t = 1 the particles carry > 95% of the vortex;
- a seeding line outside the mesh stops the solver with a message naming the point, before
  any time directory is written.
"""

import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
CASE = os.path.join(REPO, "cases", "convected-vortex")

SEEDING = """[particles]
spacing = 0.0333333333333333   # h = u_ref dt (Eq. 26), dt = 1/30
overlap = 1.0
[free_stream]
u = 1.0
[seeding]
line = [[{x}, -0.5], [{x}, 0.5]]
relative_threshold = 0.05
u_ref = 1.0
"""


def circulation(run, name, ncells, xs, x0=-2.0, x1=8.0):
    """(mesh, particles) over x0 < x < x1: sum of curl(Utilde) dA over the cells there, sum
    of the Gamma of the particles there."""
    w = ofcase.read_field(os.path.join(run, name, "vorticity"), ncells)
    wh = ofcase.read_field(os.path.join(run, name, "vorticityHat"), ncells)
    area = 40.0 / ncells
    mesh = sum(a[2] - b[2] for a, b, x in zip(w.internal, wh.internal, xs) if x0 < x < x1) * area
    parts = ofcase.particles.at(run, name)
    particles = sum(g for x, g in zip(parts["x"].tolist(), parts["gamma"].tolist()) if x0 < x < x1)
    return mesh, particles


class Seeding(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("seeding")
        tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
        # Mesh and exact initial and inlet fields from the case's own Allrun (stock, 1 step)
        ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--end-time", "0.0333333333333333",
                   "--no-analyse", log="Allrun", timeout=300)
        cls.run_dir = os.path.join(case, "runs", "stock-h0.1")
        for name in ofcase.time_dirs(cls.run_dir, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(cls.run_dir, name))
        # The exact inlet data through the whole run (Allrun made it for one step only)
        ofcase.run(cls.run_dir, sys.executable, os.path.join(case, "setupFields"), ".",
                   "--end-time", "1.6", log="setupFields", timeout=300)
        cls.ncells = ofcase.n_cells(cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def test_seeding_takes_the_vortex_over_and_conserves_circulation(self):
        run = self.run_dir
        ofcase.write_file(run, "constant/vpmProperties.toml", SEEDING.format(x=0.4))
        ofcase.set_entry(run, "system/controlDict", "endTime", "1.5")
        ofcase.set_entry(run, "system/controlDict", "writeInterval", "3")
        log = ofcase.run(run, "vpmPisoFoam", log="vpmPisoFoam.seeding", timeout=600)
        with open(log) as f:
            text = f.read()
        band = int(re.search(r"seeding line reads the vorticity of (\d+) cells", text).group(1))
        self.assertLess(band, 0.03 * self.ncells)
        seeded = [int(m) for m in re.findall(r"splitVelocity: seeded = (\d+)", text)]
        self.assertEqual(len(seeded), 45, "a seeding report every step")
        self.assertGreater(max(seeded), 10)
        self.assertEqual(seeded[-3:], [0, 0, 0], "no seeding once the vortex has passed")
        errors = [float(m) for m in re.findall(r"max\|Utilde \+ Uhat - U\|/max\|U\| = (\S+)", text)]
        self.assertTrue(errors, "no transfer reported")
        self.assertLess(max(errors), 1e-12, "the transfer changed u")
        xs = [c[0] for c in ofcase.cell_centres(run, 0)]
        for name in ofcase.time_dirs(run, include_zero=False):
            mesh, particles = circulation(run, name, self.ncells, xs)
            total = mesh + particles
            print(f"\n  t = {name}: circulation mesh {mesh:.5f} + particles {particles:.5f} = {total:.5f}",
                  end="")
            # 0.5: the vortex's circulation, which stock pisoFoam keeps to 1e-4 here
            self.assertLess(abs(total - 0.5) / 0.5, 0.01, f"t = {name}")
        self.assertGreater(particles / 0.5, 0.95, "the particles carry the vortex")

    def test_a_line_outside_the_mesh_is_an_error(self):
        run = self.run_dir
        ofcase.write_file(run, "constant/vpmProperties.toml",
                          SEEDING.format(x=0.4).replace("[[0.4, -0.5], [0.4, 0.5]]",
                                                        "[[0.4, 1.5], [0.4, 2.5]]"))
        for name in ofcase.time_dirs(run, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(run, name))
        with self.assertRaises(ofcase.CommandFailed) as cm:
            ofcase.run(run, "vpmPisoFoam", timeout=120)
        self.assertIn("outside the mesh", str(cm.exception))
        self.assertRegex(str(cm.exception), r"its point \d+ at \(0\.400000, 2\.0\d+\)")
        self.assertEqual(ofcase.time_dirs(run, include_zero=False), [])


if __name__ == "__main__":
    unittest.main(verbosity=2)
