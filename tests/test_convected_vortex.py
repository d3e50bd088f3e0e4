"""The convected Lamb-Oseen vortex (cases/convected-vortex), short: stock pisoFoam and
vpmPisoFoam on the coarse mesh h = 0.1 to t = 1 (30 steps), through the case's own Allrun
and analyse. The coupled run must hold the vortex (issue 3's figures, there for t = 1...5):
L2 vorticity error <= 0.03, peak >= 0.97 of the exact field at the same cells, centre within
0.005, vorticity of Utilde alone < 2% of the peak. Stock on the same mesh must have lost it
(the comparison that makes the coupled numbers mean something).

Bad input: an unknown key in constant/vpmProperties.toml, and a velocity condition the split
velocity does not support, must stop vpmPisoFoam with a message naming where, and leave
no time directory behind.
"""

import csv
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(REPO, "cases", "convected-vortex")


def results(case):
    with open(os.path.join(case, "results.csv")) as f:
        return list(csv.DictReader(f))


class ConvectedVortexShort(unittest.TestCase):
    def test_coupled_holds_the_vortex_that_stock_loses(self):
        with ofcase.workdir("convected-vortex") as tmp:
            case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
            ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--only", "vpm-h0.1",
                       "--end-time", "1", log="Allrun", timeout=600)
            rows = results(case)
            by = {(r["variant"], float(r["t"])): r for r in rows}
            vpm, stock = by[("vpm-h0.1", 1.0)], by[("stock-h0.1", 1.0)]
            print(f"\n  t = 1, h = 0.1: coupled L2 {float(vpm['l2_error']):.4f}, peak "
                  f"{float(vpm['peak_ratio']):.3f}, centre {float(vpm['centre_error']):.4f}, "
                  f"|omega~|/peak {float(vpm['wtilde_ratio']):.4f}; stock L2 "
                  f"{float(stock['l2_error']):.3f}, peak {float(stock['peak_ratio']):.3f}")
            self.assertLessEqual(float(vpm["l2_error"]), 0.03)
            self.assertGreaterEqual(float(vpm["peak_ratio"]), 0.97)
            self.assertLessEqual(float(vpm["centre_error"]), 0.005)
            self.assertLess(float(vpm["wtilde_ratio"]), 0.02)
            self.assertGreater(float(stock["l2_error"]), 10 * float(vpm["l2_error"]))
            self.assertLess(float(stock["peak_ratio"]), 0.6)

            # The log names the components and reports each step.
            with open(os.path.join(case, "runs", "vpm-h0.1", "log.vpmPisoFoam")) as f:
                log = f.read()
            self.assertIn("PSE diffusion on", log)
            self.assertIn("splitVelocity: particles = ", log)
            self.assertIn("library time = ", log)
            # Particles are written with the fields, for restarts.
            self.assertTrue(os.path.isfile(os.path.join(case, "runs", "vpm-h0.1", "1", "uniform",
                                                        "vpmParticles.csv")))


class Restart(unittest.TestCase):
    def test_restart_reads_the_particles_and_keeps_the_vortex(self):
        """Run to t = 0.5, restart from the written time to t = 1: the particles come from
        0.5/uniform/vpmParticles.csv and the vortex is as good as without the restart."""
        with ofcase.workdir("convected-vortex-restart") as tmp:
            case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
            ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.5", "--no-analyse",
                       log="Allrun", timeout=300)
            run = os.path.join(case, "runs", "vpm-h0.1")
            self.assertTrue(os.path.isfile(os.path.join(run, "0.5", "uniform", "vpmParticles.csv")))
            ofcase.set_entry(run, "system/controlDict", "startFrom", "latestTime")
            ofcase.set_entry(run, "system/controlDict", "endTime", "1")
            log = ofcase.run(run, "vpmPisoFoam", log="vpmPisoFoam.restart", timeout=300)
            with open(log) as f:
                text = f.read()
            self.assertIn("particles read from", text)
            self.assertTrue(os.path.isdir(os.path.join(run, "1")))
            ofcase.run(case, sys.executable, os.path.join(case, "analyse"), run, "--out", case,
                       "--no-plot", log="analyse")
            rows = {float(r["t"]): r for r in results(case)}
            self.assertLessEqual(float(rows[1.0]["l2_error"]), 0.03)
            self.assertLessEqual(float(rows[1.0]["centre_error"]), 0.005)


class BadInput(unittest.TestCase):
    def prepared(self, tmp):
        """The coarse case meshed and initialised by Allrun (stock, to t = 0.1), ready to run."""
        case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
        ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--end-time", "0.1", "--no-analyse",
                   log="Allrun", timeout=300)
        run = os.path.join(case, "runs", "stock-h0.1")
        for name in os.listdir(run):
            if name not in ("0", "constant", "system") and name[0].isdigit():
                ofcase.shutil.rmtree(os.path.join(run, name))
        return run

    def run_fails(self, run, *expected):
        with self.assertRaises(ofcase.CommandFailed) as cm:
            ofcase.run(run, "vpmPisoFoam", timeout=120)
        for text in expected:
            self.assertIn(text, str(cm.exception))
        written = [d for d in os.listdir(run) if d[0].isdigit() and d != "0"]
        self.assertEqual(written, [], "no time directory may be written by a failed start")

    def test_unknown_key_and_unsupported_condition(self):
        with ofcase.workdir("convected-vortex-bad") as tmp:
            run = self.prepared(tmp)
            toml = os.path.join(run, "constant", "vpmProperties.toml")
            with open(toml) as f:
                good = f.read()
            with open(toml, "w") as f:
                f.write(good.replace("overlap = 1.0", "overlapp = 1.0"))
            self.run_fails(run, "vpmProperties.toml:5:1", "unknown field `overlapp`",
                           "did you mean `overlap`")
            with open(toml, "w") as f:
                f.write(good)
            u = os.path.join(run, "0", "U")
            with open(u) as f:
                text = f.read()
            i = text.index("outlet")
            j = text.index("}", i)
            with open(u, "w") as f:
                f.write(text[:i] + "outlet\n    {\n        type inletOutlet;\n"
                        "        inletValue uniform (0 0 0);\n        value uniform (1 0 0);\n    "
                        + text[j:])
            self.run_fails(run, "patch outlet", "inletOutlet", "not supported by the split-velocity")


if __name__ == "__main__":
    unittest.main(verbosity=2)
