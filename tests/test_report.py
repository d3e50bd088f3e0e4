"""The error-against-run-time report (scripts/report.py, post/): on a tree of made-up scenes
whose OpenFOAM results are tiny blockMesh cases with a written vorticity field (and
particles for the coupled one), it must write REPORT.md with each scene's table, its plot
and its side-by-side pictures (PNG, < 300 kB, particles drawn), say of a coupled point that
lies above the stock curve that it does NOT lie below it (and of one below that it does),
list the scenes that have no results yet, keep the other scenes' parts with --scene, and
exit non-zero on a scene whose results cannot be read. The stock-curve comparison itself
(post/curve.py, stdlib only) is checked directly. cases/convected-vortex/report.py is run on
a made-up results.csv.

The report needs <repo>/.venv (matplotlib, pyvista); setUpClass makes it with
scripts/install-deps.sh post (idempotent: a second run only checks).
"""

import math
import os
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
sys.path.insert(0, REPO)
from post import curve  # noqa: E402

PY = os.path.join(REPO, ".venv", "bin", "python")
REPORT = os.path.join(REPO, "scripts", "report.py")

BLOCKMESH = """FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
convertToMeters 1;
vertices ((0 0 0) (2 0 0) (2 1 0) (0 1 0) (0 0 0.1) (2 0 0.1) (2 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) (NX NY 1) simpleGrading (1 1 1));
boundary
(
    sides { type patch; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
"""
CONTROLDICT = """FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application pisoFoam; startFrom latestTime; startTime 0; stopAt endTime; endTime 1;
deltaT 0.1; writeControl timeStep; writeInterval 10; writeFormat ascii;
"""


def gauss(x, y, t):
    """The made-up vortex at time t: centred at (0.5 + t, 0.5)."""
    return 10.0 * math.exp(-((x - 0.5 - t) ** 2 + (y - 0.5) ** 2) / 0.02)


def make_case(folder, nx, ny, particles=False):
    """A blockMesh case on [0, 2] x [0, 1] with a vorticity field at t = 1 (and particles)."""
    os.makedirs(os.path.join(folder, "system"))
    ofcase.write_file(folder, "system/controlDict", CONTROLDICT)
    ofcase.write_file(folder, "system/blockMeshDict",
                      BLOCKMESH.replace("NX", str(nx)).replace("NY", str(ny)))
    ofcase.run(folder, "blockMesh", timeout=60)
    hx, hy = 2.0 / nx, 1.0 / ny
    w = [gauss((i + 0.5) * hx, (j + 0.5) * hy, 1.0) for j in range(ny) for i in range(nx)]
    ofcase.write_file(folder, "1/vorticity",
                      "FoamFile { version 2.0; format ascii; class volVectorField; object vorticity; }\n"
                      "dimensions [0 0 -1 0 0 0 0];\n"
                      f"internalField nonuniform List<vector> {len(w)}\n(\n"
                      + "\n".join(f"(0 0 {x:.6g})" for x in w) + "\n);\n"
                      "boundaryField\n{\n    sides { type calculated; value uniform (0 0 0); }\n"
                      "    frontAndBack { type empty; }\n}\n")
    if particles:
        rows = ["x,y,gamma,sigma"]
        for i in range(-4, 5):
            for j in range(-4, 5):
                x, y = 1.5 + 0.03 * i, 0.5 + 0.03 * j
                rows.append(f"{x},{y},{gauss(x, y, 1.0) * 0.03 ** 2:.6g},0.03")
        ofcase.write_file(folder, "1/uniform/vpmParticles.csv", "\n".join(rows) + "\n")


SCENE_ABOVE = '''
TITLE = "Made-up scene, coupled above"
MEASURES = [dict(key="err", label="L2 error", fmt="%.3f"),
            dict(key="peak", label="peak ratio", fmt="%.2f", better="one")]
PRIMARY = "err"

def variants():
    return [
        dict(name="stock-coarse", kind="stock", cells=50, wall_s=1.0, time=1, err=0.8, peak=0.3,
             case_dir="runs/coarse"),
        dict(name="stock-mid", kind="stock", cells=200, wall_s=10.0, time=1, err=0.5, peak=0.6),
        dict(name="stock-fine", kind="stock", cells=800, wall_s=100.0, time=1, err=0.2, peak=0.9,
             case_dir="runs/fine"),
        dict(name="vpm-coarse", kind="coupled", cells=50, wall_s=5.0, time=1, err=0.9, peak=0.95,
             case_dir="runs/vpm"),
    ]

def view(v):
    return (1.0, 2.0, 0.0, 1.0)
'''

SCENE_CSV = """# title: Made-up scene from a CSV
name,kind,cells,wall_s,time,case_dir,lift_error,circulation_drift
stock-a,stock,100,2,1,,0.4,0.1
stock-b,stock,400,20,1,,0.1,0.05
vpm-a,coupled,100,4,1,,0.05,0.01
"""

SCENE_NOT_RUN = '''
TITLE = "Not run yet"
MEASURES = [dict(key="err", label="error")]
class NoResults(Exception):
    pass
def variants():
    raise NoResults("its Allrun has not run")
'''

CV_RESULTS = """variant,cells,h,wall_s,t,peak_ratio,l2_error,centre_error,wtilde_ratio
stock-h0.1,4000,0.1,1.5,0,0.78,0.25,0,
stock-h0.1,4000,0.1,1.5,1,0.42,0.73,0.06,
stock-h0.05,16000,0.05,11,1,0.57,0.54,0.036,
vpm-h0.1,4000,0.1,4.2,1,1.02,0.012,0.0006,0.0029
"""


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


class Curve(unittest.TestCase):
    stock = [(1.0, 0.8), (10.0, 0.5), (100.0, 0.2)]

    def test_interpolated_in_log_log(self):
        e, how = curve.curve_at(self.stock, math.sqrt(10.0))
        self.assertEqual(how, "interpolated")
        self.assertAlmostEqual(e, math.sqrt(0.8 * 0.5), places=12)
        self.assertEqual(curve.compare(self.stock, 5.0, 0.9)["verdict"], "above")
        self.assertEqual(curve.compare(self.stock, 5.0, 0.05)["verdict"], "below")
        on = curve.curve_at(self.stock, 5.0)[0] * 1.01
        self.assertEqual(curve.compare(self.stock, 5.0, on)["verdict"], "on")

    def test_extrapolated_and_single_point(self):
        c = curve.compare(self.stock, 0.5, 0.85)
        self.assertEqual(c["how"], "extrapolated-left")
        self.assertEqual(c["verdict"], "below")   # the curve rises to the left: 0.8 * 1.6^... > 0.85
        self.assertTrue(c["left_of_all"])
        self.assertEqual(curve.compare(self.stock, 1000.0, 0.15)["how"], "extrapolated-right")
        self.assertEqual(curve.compare([(2.0, 0.5)], 1.0, 0.1)["verdict"], "below")
        self.assertEqual(curve.compare([(2.0, 0.5)], 3.0, 0.6)["verdict"], "above")
        self.assertEqual(curve.compare([(2.0, 0.5)], 1.0, 0.6)["verdict"], "undetermined")
        self.assertEqual(curve.compare([], 1.0, 0.6)["verdict"], "undetermined")

    def test_a_dominated_stock_point_is_off_the_curve(self):
        # The BVI's stock runs: coarse (24.9 s, 0.0215) and coarseup (26.0 s, 0.0462), slower
        # and less accurate. A curve through both would rise and be extended upward, putting
        # a coupled run at (84.9 s, 0.0235) "below" it; against coarse alone it is above.
        stock = [(24.9, 0.0215), (26.0, 0.0462)]
        c = curve.compare(stock, 84.9, 0.0235)
        self.assertEqual((c["how"], c["verdict"]), ("single", "above"))
        self.assertAlmostEqual(c["best"][0], 24.9)
        self.assertAlmostEqual(c["best"][1], 0.0215)
        self.assertEqual(curve.compare(stock, 20.0, 0.01)["verdict"], "below")
        self.assertIsNone(curve.wall_at(stock, 0.03))
        front = [(1.0, 0.8), (2.0, 0.9), (10.0, 0.5)]   # the middle point is off the front
        self.assertAlmostEqual(curve.curve_at(front, math.sqrt(10.0))[0], math.sqrt(0.8 * 0.5))

    def test_an_extension_falls_no_faster_than_second_order(self):
        # The BVI's stock runs of stop 13: coarseup (26.9 s, 0.0462) ran faster than coarse
        # (29.8 s, 0.0215), so both are on the front, with a log-log slope of -7.4 between
        # them. Extended to the coupled run's 116.7 s that gave 9e-7; limited to the slope
        # -2/3 of a second-order scheme it gives 0.0215 (116.7/29.8)^(-2/3).
        stock = [(26.9, 0.0462), (29.8, 0.0215)]
        e, how = curve.curve_at(stock, 116.7)
        self.assertEqual(how, "extrapolated-right")
        self.assertAlmostEqual(e, 0.0215 * (116.7 / 29.8) ** (-2.0 / 3.0), places=12)
        self.assertEqual(curve.compare(stock, 116.7, 0.0211)["verdict"], "above")
        self.assertEqual(curve.compare(stock, 116.7, 0.005)["verdict"], "below")
        e, how = curve.curve_at(stock, 10.0)
        self.assertEqual(how, "extrapolated-left")
        self.assertAlmostEqual(e, 0.0462 * (10.0 / 26.9) ** (-2.0 / 3.0), places=12)
        # a shallower segment is extended with its own slope
        e, _ = curve.curve_at(self.stock, 1000.0)
        self.assertAlmostEqual(e, 0.2 * (0.2 / 0.5) ** 1.0, places=12)

    def test_wall_at_error(self):
        self.assertAlmostEqual(curve.wall_at(self.stock, math.sqrt(0.8 * 0.5)), math.sqrt(10.0))
        self.assertIsNone(curve.wall_at(self.stock, 0.1))   # below every stock error: no guess


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        p = subprocess.run(["bash", os.path.join(REPO, "scripts", "install-deps.sh"), "post"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise AssertionError("scripts/install-deps.sh post failed:\n" + p.stdout[-3000:])

    def report(self, *args, check=True):
        env = dict(os.environ)
        env.pop("DISPLAY", None)   # off-screen, as on CI
        p = subprocess.run([PY, REPORT] + list(args), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, env=env, timeout=300)
        if check and p.returncode != 0:
            raise AssertionError(f"report {' '.join(args)} failed ({p.returncode}):\n{p.stdout[-4000:]}")
        return p

    def test_report_of_made_up_scenes(self):
        with ofcase.workdir("report") as tmp:
            cases, out = os.path.join(tmp, "cases"), os.path.join(tmp, "out")
            above = os.path.join(cases, "above")
            make_case(os.path.join(above, "runs", "coarse"), 10, 5)
            make_case(os.path.join(above, "runs", "fine"), 40, 20)
            make_case(os.path.join(above, "runs", "vpm"), 10, 5, particles=True)
            ofcase.write_file(above, "report.py", SCENE_ABOVE)
            ofcase.write_file(cases, "fromcsv/report.csv", SCENE_CSV)
            ofcase.write_file(cases, "notrun/report.py", SCENE_NOT_RUN)
            ofcase.write_file(cases, "empty/Allrun", "#!/bin/sh\n")
            cv = os.path.join(cases, "convected-vortex")
            os.makedirs(cv)
            for f in ("report.py", "analyse"):
                shutil.copy(os.path.join(REPO, "cases", "convected-vortex", f), cv)
            ofcase.write_file(cv, "results.csv", CV_RESULTS)

            p = self.report("--cases", cases, "--out", out)
            print("\n" + p.stdout.strip())
            with open(os.path.join(out, "REPORT.md")) as f:
                md = f.read()

            # the scene whose coupled point is above the curve says so, in its section and
            # in the summary
            self.assertIn("**vpm-coarse** (L2 error 0.9 in 5 s) does NOT lie below the stock "
                          "curve: it lies above it", md)
            self.assertIn("Not on or below the stock curve: Made-up scene, coupled above: vpm-coarse (above)", md)
            self.assertNotIn("Every coupled point lies on or below", md)
            # the one below says that
            self.assertIn("**vpm-a** (lift_error 0.05 in 4 s) lies below the stock curve", md)
            self.assertIn("**vpm-h0.1** (L2 vorticity error 0.012 in 4.2 s) lies below the stock curve", md)
            # tables with every variant and the scene's own measures
            self.assertIn("| variant | kind | cells | wall (s) | t | L2 error (lower is better) | "
                          "peak ratio (1 is exact) |", md)
            self.assertIn("| stock-mid | stock | 200 | 10.00 | 1 | 0.500 | 0.60 |", md)
            self.assertIn("| **vpm-coarse** | coupled | 50 | 5.00 | 1 | 0.900 | 0.95 |", md)
            self.assertIn("lift_error (lower is better) | circulation_drift (lower is better) |", md)
            self.assertIn("| **vpm-h0.1 (h = 0.1)** | coupled | 4,000 | 4.20 | 1 | 0.012 | 1.020 |", md)
            # scenes without results are listed
            self.assertIn("Scenes with no results yet:", md)
            self.assertIn("`cases/empty` (it provides neither report.py nor report.csv yet)", md)
            self.assertIn("`cases/notrun` (its Allrun has not run)", md)
            # pictures: plots for every scene with results, the side-by-side view where the
            # OpenFOAM results are on disk, and a note where they are not
            for scene in ("above", "fromcsv", "convected-vortex"):
                self.assertIn(f"](report/{scene}/error-vs-wall.png)", md)
            self.assertIn("](report/above/vorticity.png)", md)
            self.assertIn("No pictures: none of the variants' OpenFOAM results are on disk", md)
            pngs = [os.path.join(out, "report", s, "error-vs-wall.png")
                    for s in ("above", "fromcsv", "convected-vortex")]
            pngs.append(os.path.join(out, "report", "above", "vorticity.png"))
            for png in pngs:
                w, h = png_size(png)
                self.assertGreater(w * h, 200 * 200, png)
                self.assertLess(os.path.getsize(png), 300_000, png)
            # the side-by-side picture: three panels, the field and the particles drawn
            # (the strongest particle is the top of viridis, yellow; the field's peak dark red)
            chk = subprocess.run([PY, "-c", """
import sys, numpy as np, matplotlib.image as mi
a = (mi.imread(sys.argv[1])[..., :3] * 255).astype(int)
def n(rgb, tol=40): return int((np.abs(a - np.array(rgb)).sum(axis=2) < tol).sum())
print(n((253, 231, 37)), n((103, 0, 31), 60), a.shape[1], a.shape[0])
""", pngs[-1]], stdout=subprocess.PIPE, text=True, check=True)
            yellow, red, w, h = map(int, chk.stdout.split())
            self.assertGreater(yellow, 20, "no particle drawn in full strength colour")
            self.assertGreater(red, 100, "no field at its peak colour")
            self.assertGreater(w, 2.5 * h, "expected three panels side by side")
            self.assertIn("stock-coarse, stock-fine, vpm-coarse", md)

            # --scene: redo one scene, keep the others' parts
            before = md
            self.report("--cases", cases, "--out", out, "--scene", "fromcsv", "--no-pictures")
            with open(os.path.join(out, "REPORT.md")) as f:
                md = f.read()
            self.assertIn("](report/above/vorticity.png)", md)
            self.assertEqual(before.count("## "), md.count("## "))

    def test_unreadable_scene_fails(self):
        with ofcase.workdir("report-bad") as tmp:
            cases, out = os.path.join(tmp, "cases"), os.path.join(tmp, "out")
            ofcase.write_file(cases, "bad/report.py",
                              "MEASURES = [dict(key='e')]\ndef variants():\n"
                              "    return [dict(name='x', kind='stok', e=1)]\n")
            p = self.report("--cases", cases, "--out", out, check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("kind must be 'stock' or 'coupled'", p.stdout)
            with open(os.path.join(out, "REPORT.md")) as f:
                self.assertIn("Scenes whose results could not be read: `cases/bad`", f.read())


if __name__ == "__main__":
    unittest.main(verbosity=2)
