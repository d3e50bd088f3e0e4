"""Blade-vortex interaction (cases/bvi-naca0012), short: the Scully vortex (Γ/(U c) = −0.2,
r_c = 0.05 c, 0.26 c below the chord line) carried at M 0.8 from X_v = −2 to 0.8 chords past
a NACA 0012, inviscid, on the case's very coarse test H-grid (7,296 cells, 0.2 m = 4 r_c on
the vortex path), through the case's own Allrun (--short) and analyse: stock
rhoPimpleFoam and vpmRhoPimpleFoam, each from the precursor flow without the vortex.

The lift response must have the right sign and timing: the clockwise vortex passing below
induces a downwash at the airfoil, so C_l falls (negative) as it approaches, and is at its
lowest with the vortex under the leading edge: the minimum of C_l lies in
X_v ∈ [−0.4, 0.4], C_l at X_v = −1 is less than 0.65 of that minimum (stock fine: 0.52)
and C_l has risen again by the end (X_v = 0.8) by at least 0.3 of it. The coupled run, whose vortex is carried by the particles,
must respond at least as strongly as stock on the same mesh, where the vortex diffuses
(4 core radii per cell). Runs in under 2 minutes on 2 cores.

The circulation kept within 3 r_c of the vortex centre one chord after the start: the
particles keep it within 5% of the analytic vortex's, stock on the same mesh less than half.

The coupled run is also the stability suite's transonic BVI (issue 6): it must complete
with that response, at least as strong as stock's. Until stop 11 it stopped at X_v ~ 0.2
(negative energy in the 0.2 m cells below the airfoil) and the test accepted a stop with a
named cause; with faceFits::reconstructFlux in place of fvc::reconstruct it completes
(C_l minimum -0.188 at X_v = -0.02 against stock's -0.171), so a stop is now a failure.
"""

import csv
import importlib.machinery
import importlib.util
import math
import os
import re
import shutil
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(REPO, "cases", "bvi-naca0012")


def lift(case, variant):
    """(X_v, C_l) of one variant from the case's lift.csv."""
    out = []
    with open(os.path.join(case, "lift.csv")) as f:
        for r in csv.DictReader(f):
            if r.get("Cl_" + variant):
                out.append((float(r["X_v"]), float(r["Cl_" + variant])))
    return out


def load_analyse(case):
    """The case's analyse script as a module (its file has no .py)."""
    loader = importlib.machinery.SourceFileLoader("bvi_analyse", os.path.join(case, "analyse"))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


def at(curve, x):
    return min(curve, key=lambda p: abs(p[0] - x))[1]


class BviShort(unittest.TestCase):
    def check_response(self, curve, name):
        self.assertTrue(curve, f"{name}: no lift history")
        self.assertGreaterEqual(curve[-1][0], 0.79, f"{name}: stopped at X_v = {curve[-1][0]}")
        xmin, clmin = min(curve, key=lambda p: p[1])
        print(f"  {name}: C_l min {clmin:.4f} at X_v = {xmin:.2f}; C_l(-1) {at(curve, -1):.4f}, "
              f"C_l(end) {curve[-1][1]:.4f}")
        self.assertLess(clmin, -0.05, f"{name}: no negative lift response")
        self.assertGreaterEqual(xmin, -0.4, f"{name}: lift minimum too early (X_v = {xmin})")
        self.assertLessEqual(xmin, 0.4, f"{name}: lift minimum too late (X_v = {xmin})")
        self.assertGreater(at(curve, -1.0), 0.65 * clmin, f"{name}: response not growing to X_v = 0")
        self.assertGreater(curve[-1][1], clmin + 0.3 * abs(clmin), f"{name}: no recovery after X_v = 0")
        return clmin

    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("bvi-naca0012")
        tmp = cls._tmp.__enter__()
        # setupFields, analyse and the mesh script are the case's own (on post/)
        cls.case = os.path.join(tmp, "bvi-naca0012")
        shutil.copytree(CASE, cls.case, ignore=shutil.ignore_patterns(
            "runs", "*.png", "lift.csv", "results.*", "__pycache__"))
        # Allrun exits non-zero when a solver stops; the histories say how far it got
        # fields every chord (X_v = -1, 0): analyse's circulation kept by the vortex
        ofcase.run(cls.case, "./Allrun", "--short", "--write-every", "1", log="Allrun",
                   timeout=900, check=False)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def test_stock_lift_response_sign_and_timing(self):
        print()
        self.check_response(lift(self.case, "stock-test"), "stock-test")

    def test_coupled_completes_and_responds_at_least_as_stock(self):
        curve = lift(self.case, "vpm-test")
        log = os.path.join(self.case, "runs", "vpm-test", "log.vpmRhoPimpleFoam")
        with open(log) as f:
            text = f.read()
        i = text.rfind("FOAM FATAL")
        cause = " ".join(text[i:i + 800].split()) if i >= 0 else ""
        self.assertTrue(curve and curve[-1][0] >= 0.79,
                        f"vpm-test stopped at X_v = {curve[-1][0] if curve else '?'}: {cause[:300]}")
        stock = min(c for _, c in lift(self.case, "stock-test"))
        self.assertLessEqual(self.check_response(curve, "vpm-test"), stock,
                             "the coupled response is weaker than stock's")

    def test_the_dip_takes_the_particles_face_values_on_the_uniform_band_only(self):
        """vpmDip uses the particles' face sums only where the face sits in a uniform
        orthogonal lattice (the band of square cells along the vortex path) and the named
        scheme elsewhere (the stretched cells at the airfoil and in the far field); the
        stock run's schemes carry no vpmDip."""
        with open(os.path.join(self.case, "runs", "vpm-test", "log.vpmRhoPimpleFoam")) as f:
            text = f.read()
        for field, rest in (("rho", "cubic"), ("e", "linearUpwind")):
            m = re.search(r"vpmDip " + field + r": the particles' face values on (\d+) of (\d+) "
                          r"internal faces \(a uniform orthogonal lattice\), (\w+) on the rest", text)
            self.assertIsNotNone(m, f"vpmDip {field}: no report of its faces in the log")
            n, total = int(m.group(1)), int(m.group(2))
            print(f"\n  vpmDip {field}: the particles' face values on {n} of {total} faces")
            self.assertEqual(m.group(3), rest)
            self.assertGreater(n, 0.1 * total, "the band of square cells is uniform")
            self.assertLess(n, total, "the airfoil's stretched cells are not")
        with open(os.path.join(self.case, "runs", "stock-test", "system", "fvSchemes")) as f:
            self.assertNotIn("vpmDip", "\n".join(l for l in f.read().splitlines()
                                                   if not l.strip().startswith("//")))

    def test_lift_csv_rows_are_at_their_x_v(self):
        """Each lift.csv row's X_v label is the vortex position of its own times:
        X_v = -2 + U t for the short runs (the labels were once 0.004 c off)."""
        with open(os.path.join(self.case, "lift.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertTrue(rows)
        for r in rows:
            for v in ("stock-test", "vpm-test"):
                if r.get("t_" + v):
                    self.assertAlmostEqual(float(r["X_v"]), -2.0 + 272.25 * float(r["t_" + v]),
                                           places=4, msg=f"{v} at X_v {r['X_v']}")

    def test_the_particles_keep_the_core_where_stock_loses_it(self):
        """The circulation within 3 r_c of the vortex centre over the analytic 0.9 |Gamma|
        (analyse's kept_circulation) at X_v = -1, one chord after the start, before the
        airfoil: the particles carry it within 5% (measured 1.004), while stock on cells
        of 4 r_c has lost more than half (measured 0.35)."""
        kept = {}
        with open(os.path.join(self.case, "results.csv")) as f:
            for r in csv.DictReader(f):
                kept[r["variant"]] = dict(
                    (float(x.split(":")[0].split()[1]), float(x.split(":")[1]))
                    for x in r["kept_circulation"].split(";") if x.strip())
        print(f"\n  kept within 3 r_c at X_v = -1: stock {kept['stock-test'].get(-1.0)}, "
              f"coupled {kept['vpm-test'].get(-1.0)}")
        self.assertIn(-1.0, kept["vpm-test"])
        self.assertIn(-1.0, kept["stock-test"])
        self.assertLess(abs(kept["vpm-test"][-1.0] - 1), 0.05)
        self.assertLess(kept["stock-test"][-1.0], 0.5)

    def test_vorticity_error_measures_what_it_says(self):
        """analyse's vorticity_error, the paper's vorticity comparison at X_v = 0 (its
        numbers for the full run are in the case README): on the coupled short run at
        X_v = -1, against its own field through the nearest-cell lookup the error is zero;
        against its own field plus 0.1 U/c it is 0.1 at every cell (max and RMS), with the
        root of the sum of squares 0.1 sqrt(cells). The wake mask takes the cells near the
        airfoil and behind its trailing edge, and not the vortex."""
        analyse = load_analyse(self.case)
        run = os.path.join(self.case, "runs", "vpm-test")
        v = analyse.vortex_of(run)
        t = (-1.0 - v["x"]) / analyse.U
        window = (-1.6, 1.6, -0.8, 0.5)
        own = analyse.run_reference(run, t, window)
        self.assertIsNotNone(own, "no vorticity written at X_v = -1")
        same = analyse.vorticity_error(run, t, own, window)
        print(f"\n  vorticity_error against itself: {same}")
        self.assertGreater(same["cells"], 100)
        self.assertEqual(same["max"], 0.0)
        shift = 0.1 * analyse.U
        off = analyse.vorticity_error(run, t, lambda x, y: own(x, y) - shift, window)
        self.assertEqual(off["cells"], same["cells"])
        self.assertAlmostEqual(off["max"], 0.1, places=9)
        self.assertAlmostEqual(off["rms"], 0.1, places=9)
        self.assertAlmostEqual(off["l2"], 0.1 * math.sqrt(off["cells"]), places=9)
        surface = analyse.naca0012_surface()
        self.assertTrue(analyse.in_wake(0.5, 0.07, surface))    # 0.017 c above the surface
        self.assertTrue(analyse.in_wake(1.5, 0.0, surface))     # behind the trailing edge
        self.assertFalse(analyse.in_wake(0.5, 0.12, surface))   # 0.067 c above it
        self.assertFalse(analyse.in_wake(-1.0, v["y"], surface))  # the vortex's path
        away = analyse.vorticity_error(run, t, own, window,
                                       keep=lambda x, y: not analyse.in_wake(x, y, surface))
        self.assertLess(away["cells"], same["cells"])

if __name__ == "__main__":
    unittest.main()
