"""The convected Lamb-Oseen vortex (cases/convected-vortex), short: stock pisoFoam and
vpmPisoFoam on the coarse mesh h = 0.1 to t = 1 (30 steps), through the case's own Allrun
and analyse. The coupled run must hold the vortex (issue 3's figures, there for t = 1...5):
L2 vorticity error <= 0.03, peak >= 0.97 of the exact field at the same cells, centre within
0.005, vorticity of Utilde alone < 2% of the peak. Stock on the same mesh must have lost it
(the comparison that makes the coupled numbers mean something).

A restart from a written time reproduces the uninterrupted run to round-off.

A tabulated core ([[vortex]] kind = "table", the scene's Lamb-Oseen u_theta at 41 radii to
4 r_c) gives the analytic core's accuracy (issue 21: L2 within 1.5x; here within 1.05x).

Bad input: an unknown key in constant/vpmProperties.toml, and a velocity condition the split
velocity does not support, must stop vpmPisoFoam with a message naming where, and leave
no time directory behind.
"""

import csv
import math
import os
import re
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


def tabulate_the_core(case, n=40, r_end=0.4):
    """Replace the case's [[vortex]] by a table of its own Lamb-Oseen u_theta."""
    path = os.path.join(case, "constant", "vpmProperties.toml")
    with open(path) as f:
        text = f.read()
    gamma, rc = 0.5, 0.1
    assert 'gamma = 0.5' in text and 'core_radius = 0.1' in text, "the scene's vortex changed"
    r = [r_end * k / n for k in range(n + 1)]
    u = [0.0 if x == 0 else gamma / (2 * math.pi * x) * -math.expm1(-x * x / rc ** 2) for x in r]
    table = ('[[vortex]]\nkind = "table"\nx = 0.0\ny = 0.0\n[vortex.profile]\n'
             f'r = [{", ".join(repr(x) for x in r)}]\n'
             f'u_theta = [{", ".join(repr(x) for x in u)}]\n')
    with open(path, "w") as f:
        f.write(text[:text.index("[[vortex]]")] + table)


class TabulatedCore(unittest.TestCase):
    def test_a_tabulated_core_is_as_accurate_as_the_analytic_one(self):
        with ofcase.workdir("convected-vortex-table") as tmp:
            l2, peak = {}, {}
            for kind in ("lamb-oseen", "table"):
                case = ofcase.copy_case(CASE, os.path.join(tmp, kind))
                if kind == "table":
                    tabulate_the_core(case)
                ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "1", "--no-analyse",
                           log="Allrun", timeout=600)
                ofcase.run(case, "./analyse", "--no-plot", log="analyse", timeout=300)
                row = {float(r["t"]): r for r in results(case)}[1.0]
                l2[kind], peak[kind] = float(row["l2_error"]), float(row["peak_ratio"])
            print(f"\n  t = 1: tabulated core L2 {l2['table']:.5f}, peak {peak['table']:.4f}; "
                  f"analytic L2 {l2['lamb-oseen']:.5f}, peak {peak['lamb-oseen']:.4f}")
            self.assertLessEqual(l2["table"], 1.05 * l2["lamb-oseen"])
            self.assertLessEqual(l2["table"], 0.03)
            self.assertAlmostEqual(peak["table"], peak["lamb-oseen"], delta=0.005)


class Restart(unittest.TestCase):
    def test_restart_reproduces_the_uninterrupted_run(self):
        """Run 0 -> 1 straight, writing at 0.5; then restart a copy from 0.5 -> 1: it reads
        the particles (0.5/uniform/vpmParticles.csv), the remeshing clock and counters
        (vpmState.toml), Utilde and phiTilde with their old times (Utilde_0, phiTilde_0),
        and must give the same fields and particles at t = 1 to round-off: written with 17
        digits, within 1e-12 of each field's largest value and 1e-12 in the particles'
        columns (what the test prints is the measured difference). Remeshing happens on
        both sides of t = 0.5."""
        with ofcase.workdir("convected-vortex-restart") as tmp:
            case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
            ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.0333333333333333",
                       "--no-analyse", log="Allrun", timeout=300)
            straight = os.path.join(case, "runs", "vpm-h0.1")
            for t in ofcase.time_dirs(straight, include_zero=False):
                ofcase.shutil.rmtree(os.path.join(straight, t))
            for key, value in (("writePrecision", "17"), ("writeInterval", "15"), ("endTime", "1.0"),
                               ("startFrom", "latestTime")):
                ofcase.set_entry(straight, "system/controlDict", key, value)
            log1 = ofcase.run(straight, "vpmPisoFoam", log="vpmPisoFoam", timeout=300)
            for f in ("vpmParticles.csv", "vpmState.toml"):
                self.assertTrue(os.path.isfile(os.path.join(straight, "0.5", "uniform", f)), f)
            for f in ("Utilde_0", "phiTilde_0"):
                self.assertTrue(os.path.isfile(os.path.join(straight, "0.5", f)), f)
            split = ofcase.copy_case(straight, os.path.join(case, "runs", "restarted"))
            ofcase.shutil.rmtree(os.path.join(split, "1"))
            log2 = ofcase.run(split, "vpmPisoFoam", log="vpmPisoFoam.restart", timeout=300)
            with open(log2) as f:
                text = f.read()
            self.assertIn("particles read from", text)
            self.assertIn("Utilde and phiTilde read from 0.5", text)
            with open(log1) as f:
                counts = [int(m) for m in re.findall(r"remeshes (\d+)", f.read())]
            self.assertGreater(counts[14], 0, "a remesh before t = 0.5")
            self.assertGreater(counts[-1], counts[14], "and after")
            n = ofcase.n_cells(split)
            for field in ("U", "Utilde", "p"):
                a = ofcase.read_field(os.path.join(straight, "1", field), n).internal
                b = ofcase.read_field(os.path.join(split, "1", field), n).internal
                flat = (lambda v: [x for t in v for x in t]) if isinstance(a[0], (tuple, list)) \
                    else (lambda v: list(v))
                fa, fb = flat(a), flat(b)
                scale = max(abs(x) for x in fa)
                diff = max(abs(x - y) for x, y in zip(fa, fb))
                print(f"\n  restart at 0.5, t = 1: max |{field} straight - restarted| = {diff:.2e}"
                      f" (of max {scale:.3g})", end="")
                self.assertLessEqual(diff, 1e-12 * scale, field)
            pa, pb = ofcase.particles.at(straight, "1"), ofcase.particles.at(split, "1")
            self.assertEqual(len(pa["x"]), len(pb["x"]))
            worst = max(float(abs(pa[c] - pb[c]).max()) for c in pa)
            self.assertLessEqual(worst, 1e-12)


class BadInput(unittest.TestCase):
    def prepared(self, tmp):
        """The coarse case meshed and initialised by Allrun (stock, to t = 0.1), ready to run."""
        case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
        ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--end-time", "0.1", "--no-analyse",
                   log="Allrun", timeout=300)
        run = os.path.join(case, "runs", "stock-h0.1")
        for name in ofcase.time_dirs(run, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(run, name))
        return run

    def run_fails(self, run, *expected):
        with self.assertRaises(ofcase.CommandFailed) as cm:
            ofcase.run(run, "vpmPisoFoam", timeout=120)
        for text in expected:
            self.assertIn(text, str(cm.exception))
        written = ofcase.time_dirs(run, include_zero=False)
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
                f.write(text[:i] + "outlet\n    {\n        type fixedGradient;\n"
                        "        gradient uniform (0 0 0);\n        value uniform (1 0 0);\n    "
                        + text[j:])
            self.run_fails(run, "patch outlet", "fixedGradient", "not supported by the split-velocity")


if __name__ == "__main__":
    unittest.main(verbosity=2)
