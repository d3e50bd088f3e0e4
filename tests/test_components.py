"""Pay only for what a scene uses (issue 6, part 3): the components of the coupling are
switched in constant/vpmProperties.toml ([sources] laplacian and energy, [output]
particles, [seeding], [diffusion], [fmm] method), the solver's log lists the active ones at
the start, and one that is off costs nothing: the library's evaluation counters, printed at
every write ("evaluated since the start: u^ at N points, grad u^ at N, Lap u^ at N, omega^
at N"), show no evaluation for it, and its files are not written.

On the compressible convected vortex (inviscid, 6 steps) and the incompressible one (nu > 0,
3 steps).
"""

import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO


def counters(log_text):
    m = re.findall(r"evaluated since the start: u\^ at (\d+) points, grad u\^ at (\d+), "
                   r"Lap u\^ at (\d+), omega\^ at (\d+)", log_text)
    if not m:
        raise AssertionError("no counters in the log")
    return dict(zip(("velocity", "gradient", "laplacian", "vorticity"), map(int, m[-1])))


class Components(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("components")
        tmp = cls._tmp.__enter__()
        for name in ("convected-vortex", "compressible-vortex"):
            ofcase.copy_case(os.path.join(REPO, "cases", name), os.path.join(tmp, name))
        cls.cvx = os.path.join(tmp, "compressible-vortex")
        cls.cv = os.path.join(tmp, "convected-vortex")
        ofcase.run(cls.cvx, "./Allrun", "--only", "vpm-h0.1", "--distance", "0.2",
                   "--no-analyse", log="Allrun", timeout=300)
        ofcase.run(cls.cv, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.1",
                   "--no-analyse", log="Allrun", timeout=300)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def rerun(self, case, solver, extra, remesh=True):
        """Rerun the prepared variant with `extra` appended to its vpmProperties.toml
        (and, with remesh=False, its [remesh] rotation set to 0: never)."""
        run = os.path.join(case, "runs", "vpm-h0.1")
        toml = os.path.join(run, "constant", "vpmProperties.toml")
        if not os.path.exists(toml + ".orig"):
            os.rename(toml, toml + ".orig")
        with open(toml + ".orig") as f:
            text = f.read()
        if not remesh:
            text, n = re.subn(r"(?m)^rotation\s*=.*$", "rotation = 0", text)
            self.assertEqual(n, 1, "no [remesh] rotation in " + toml)
        ofcase.write_file(run, "constant/vpmProperties.toml", text + "\n" + extra)
        for name in ofcase.time_dirs(run, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(run, name))
        log = ofcase.run(run, solver, log=solver + ".components", timeout=300)
        with open(log) as f:
            return run, f.read()

    def test_inviscid_compressible_evaluates_no_laplacian(self):
        run, text = self.rerun(self.cvx, "vpmRhoPimpleFoam", "")
        self.assertIn("Laplacian of u^ off, energy source on", text)
        self.assertIn("PSE diffusion off", text)
        self.assertIn("seeding off", text)
        c = counters(text)
        self.assertEqual(c["laplacian"], 0)
        self.assertGreater(c["gradient"], 0)
        # Forced on, the Laplacian is evaluated (and adds nothing with mu = 0)
        _, text = self.rerun(self.cvx, "vpmRhoPimpleFoam", '[sources]\nlaplacian = "on"\n')
        self.assertIn("Laplacian of u^ on", text)
        self.assertGreater(counters(text)["laplacian"], 0)

    def test_energy_source_off_skips_the_cell_gradient(self):
        # Without remeshing: the source changes the flow, and a remesh can then keep a
        # node or two more or fewer near drop_below, whose evaluations would differ too
        _, on = self.rerun(self.cvx, "vpmRhoPimpleFoam", "", remesh=False)
        _, off = self.rerun(self.cvx, "vpmRhoPimpleFoam", '[sources]\nenergy = "off"\n',
                            remesh=False)
        self.assertIn("energy source off", off)
        c_on, c_off = counters(on), counters(off)
        # The cell set with the gradient (4,000 cells, once per step and outer corrector
        # update) is gone, nothing else changes
        self.assertEqual(c_on["gradient"] - c_off["gradient"], c_on["velocity"] - c_off["velocity"])
        self.assertGreater(c_on["gradient"] - c_off["gradient"], 0)
        self.assertEqual((c_on["gradient"] - c_off["gradient"]) % 4000, 0)

    def test_particle_output_off_writes_no_particles(self):
        run, text = self.rerun(self.cvx, "vpmRhoPimpleFoam", "[output]\nparticles = false\n")
        self.assertIn("particle output off", text)
        last = ofcase.time_dirs(run)[-1]
        self.assertTrue(os.path.isfile(os.path.join(run, last, "Utilde")))
        self.assertFalse(os.path.exists(os.path.join(run, last, "uniform", "vpmParticles.csv")))

    def test_viscous_incompressible_evaluates_the_laplacian_unless_off(self):
        _, text = self.rerun(self.cv, "vpmPisoFoam", "")
        self.assertIn("Laplacian of u^ on", text)
        self.assertIn("PSE diffusion on", text)
        self.assertGreater(counters(text)["laplacian"], 0)
        _, text = self.rerun(self.cv, "vpmPisoFoam", '[sources]\nlaplacian = "off"\n')
        self.assertIn("Laplacian of u^ off", text)
        self.assertEqual(counters(text)["laplacian"], 0)

    def test_a_misspelt_component_names_the_nearest_key(self):
        run = os.path.join(self.cvx, "runs", "vpm-h0.1")
        with self.assertRaises(ofcase.CommandFailed) as cm:
            self.rerun(self.cvx, "vpmRhoPimpleFoam", '[sources]\nlaplacain = "on"\n')
        self.assertIn("unknown field `laplacain`", str(cm.exception))
        self.assertIn("laplacian", str(cm.exception))
        self.assertEqual(ofcase.time_dirs(run, include_zero=False), [])


if __name__ == "__main__":
    unittest.main(verbosity=2)
