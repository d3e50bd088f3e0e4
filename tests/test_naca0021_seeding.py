"""The short version of cases/naca0021-seeding (issue 5, part 5): seeding a passing vortex.

`cases/naca0021-seeding/Allrun --short`: vpmPisoFoam (and stock pisoFoam) on the scene's test mesh (9,936
cells, near-field cells 0.025 = r_c/4), the Lamb-Oseen vortex (Gamma = 0.2, r_c = 0.1)
starting at (0.8, -0.45), under the airfoil's rear, so that it reaches the seeding line
x = 1.3 after ~10 steps; dt = 0.02 (h = u_ref dt = 0.02, beta = 0.5, sigma = 0.04), 60
steps (t = 1.2 s), fields every 0.1 s. ~20 s. Checks:

- a seeding report every step; nothing seeded before the vortex's edge (|omega| = 5% of
  its peak, r = 1.73 r_c) can have reached the line; particles seeded while it crosses
  (> 10 in one step), and none in the last 10 steps (conditional seeding stops once it
  has passed);
- the transfer leaves u unchanged (max|Utilde + Uhat - U|/max|U| < 1e-12);
- circulation, mesh (sum of curl Utilde dA) plus particles (sum of Gamma), over
  x in [-2, 7], y in [-2, -0.2] (the vortex, not the airfoil's surface vorticity), within
  1% of stock pisoFoam's (curl U, same mesh, same box; `Allrun --short --only
  stock-test`) at every written time from the last before the first seeding to the first
  after the last one. The box's own budget moves by 1-2% as the vortex passes the
  airfoil's rear on this coarse mesh, in the stock run as much as in the coupled one;
  after the seeding the two part (the coupled run's mesh keeps only ~10% of the vortex
  there, stock's all of it) and are not compared;
- the particles end up carrying the vortex: their circulation within 15% of the box's
  (0.197 of 0.200 with the scene's second line, here at x = 1.4; 0.179 with the first line
  alone; without `overlap_correction` they carried 1.38 times it, the mesh the negative
  rest)
  and their centroid on the vortex path (y within 0.1 of -0.45);
- the peak of the total vorticity downstream of the line at the end is above 70% of the
  vortex's initial peak Gamma/(pi r_c^2) (it arrives at the line with ~78% of it on these
  r_c/4 cells) and 1.3 times stock's on the same mesh (measured 5.21 and 3.34 1/s, 4.94
  with the first line alone, the vortex 0.7 c past the line, where the cells grow from
  0.025 to 0.15).
"""

import csv
import json
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
CASE = os.path.join(REPO, "cases", "naca0021-seeding")


class NacaSeedingShort(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("naca0021-seeding")
        tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(CASE, os.path.join(tmp, "naca0021-seeding"))
        ofcase.shutil.rmtree(os.path.join(case, "runs"), ignore_errors=True)
        py = os.path.join(REPO, ".venv", "bin", "python")
        # vpm-test and, for the box's own circulation budget, stock-test (same mesh, same
        # initial field, stock pisoFoam)
        ofcase.run(case, "./Allrun", "--short", "--only", "stock-test", "--no-analyse",
                   log="Allrun", timeout=300)
        cls.run_dir = os.path.join(case, "runs", "vpm-test")
        cls.stock_dir = os.path.join(case, "runs", "stock-test")
        with open(os.path.join(cls.run_dir, "log.vpmPisoFoam")) as f:
            cls.log = f.read()
        cls.py = py if os.path.exists(py) else sys.executable
        cls.case = case

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def test_seeding_starts_with_the_vortex_and_stops_after_it(self):
        steps = [int(m) for m in re.findall(r"splitVelocity: seeded = (\d+)", self.log)]
        self.assertEqual(len(steps), 60, "a seeding report every step")
        with open(os.path.join(self.run_dir, "vortex.json")) as f:
            v = json.load(f)
        # the vortex's 5% edge reaches x = 1.3 at t = (1.3 - 1.73 r_c - x0) / U_inf, minus
        # the speed-up of the flow under the airfoil (< 30% here): no seeding well before
        t_edge = (1.3 - 1.73 * v["rc"] - v["x0"]) / v["u_inf"] / 1.3
        first = next(i for i, n in enumerate(steps) if n > 0)
        self.assertGreaterEqual((first + 1) * 0.02, t_edge - 1e-9,
                                f"seeding at step {first + 1}, before the vortex arrived")
        self.assertGreater(max(steps), 10, "particles seeded while the vortex crosses")
        self.assertEqual(steps[-10:], [0] * 10, "no seeding once the vortex has passed")
        errors = [float(m) for m in re.findall(r"max\|Utilde \+ Uhat - U\|/max\|U\| = (\S+)", self.log)]
        self.assertTrue(errors, "no transfer reported")
        self.assertLess(max(errors), 1e-12, "the transfer changed u")

    def test_circulation_is_conserved_and_the_particles_carry_the_vortex(self):
        out = os.path.join(self.case, "analysis")
        ofcase.run(self.case, self.py, "analyse", "--out", out, "--no-pictures", self.stock_dir,
                   self.run_dir, log="analyse", timeout=300)
        with open(os.path.join(out, "timeseries.csv")) as f:
            table = list(csv.DictReader(f))
        rows = [r for r in table if r["variant"] == "vpm-test"]
        stock = {r["t"]: float(r["circ_total"]) for r in table if r["variant"] == "stock-test"}
        g0 = float(rows[0]["circ_total"])
        self.assertGreater(g0, 0.19, "the box holds the vortex (0.2) at the start")
        # the seeding interval: the last written time before the first seeding, the first
        # after the last one
        steps = [int(m) for m in re.findall(r"splitVelocity: seeded = (\d+)", self.log)]
        t_first = 0.02 * (next(i for i, n in enumerate(steps) if n > 0) + 1)
        t_last = 0.02 * (max(i for i, n in enumerate(steps) if n > 0) + 1)
        ts = [float(r["t"]) for r in rows]
        ta = max(t for t in ts if t <= t_first + 1e-9)
        tb = min(t for t in ts if t >= t_last - 1e-9)
        for r in rows:
            t, total = float(r["t"]), float(r["circ_total"])
            ref = stock[r["t"]]
            print(f"\n  t = {r['t']}: circulation mesh {float(r['circ_mesh']):.5f} + particles "
                  f"{float(r['circ_particles']):.5f} = {total:.5f} (stock {ref:.5f})", end="")
            if ta <= t <= tb:
                # through the seeding: mesh + particles as stock's mesh alone, within 1%;
                # the box's own budget (the vortex passing the airfoil, 1-2% here) is
                # stock's too
                self.assertLess(abs(total - ref) / ref, 0.01, f"t = {r['t']}")
        self.assertGreater(tb, ta)
        last = rows[-1]
        part = float(last["circ_particles"])
        self.assertLess(abs(part - g0) / g0, 0.15, "the particles carry the vortex's circulation")
        P = []
        t = [d for d in ofcase.time_dirs(self.run_dir) if d != "0"][-1]
        parts = ofcase.particles.at(self.run_dir, t)
        P = list(zip(parts["x"].tolist(), parts["y"].tolist(), parts["gamma"].tolist()))
        yc = sum(y * g for _, y, g in P) / sum(g for _, _, g in P)
        self.assertLess(abs(yc + 0.45), 0.1, "the particles' centroid is on the vortex path")
        peak0 = 0.2 / (3.141592653589793 * 0.01)
        peak = float(last["peakDown"])
        peak_stock = [float(r["peakDown"]) for r in table if r["variant"] == "stock-test"][-1]
        print(f"\n  peak downstream of the line at t = {last['t']}: coupled {peak:.3f}, stock "
              f"{peak_stock:.3f}, initial {peak0:.3f} 1/s", end="")
        self.assertGreater(peak, 0.7 * peak0, "the particles keep the peak")
        self.assertGreater(peak, 1.3 * peak_stock, "stock loses it on the coarse cells")

if __name__ == "__main__":
    unittest.main(verbosity=2)
