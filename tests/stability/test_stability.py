"""Stability on stiff and extreme cases (issue 6, part 2).

Each case runs the coupled solver on the convected-vortex mesh (h = 0.1, dt = 1/30 unless
said) and must end either **stable** (exit 0, the health check passed every step: U, Utilde
and p finite and within 100x their scale at the start; the invariants of the last step,
circulation, kinetic energy and particle count, are reported) or **stopped with a named
cause** (non-zero exit and a message naming the field and cell, or the particle, and the
last good time written). A silent NaN cannot pass the health check; a hang is caught by the
timeout; a crash without a message (a signal, or no FOAM FATAL / vpm_ message) fails.

The table of outcomes is written to report/stability/section.md (scripts/report.py appends
it to REPORT.md). Cases:

  strong          Gamma 5, 10x the convected-vortex scene
  small-core      r_c = 0.025, a quarter of the mesh spacing
  particle-cfl    dt = 0.1: particle CFL |u| dt / h_p = 5, mesh CFL 1.5
  leave-inlet-wall  the vortex's particles start across the inlet and the top slip wall
  leave-outlet    the vortex leaves through the outlet (fixed pressure)
  many-particles  1e5 particles (r_c = 0.3, h_p = 0.0062) over 10 steps
  seed-beta-0.95, seed-beta-0.3   seeding with overlap ratio close to 1 and 0.3
  seed-no-vorticity  a seeding line that meets no vorticity
(The head-on and transonic blade-vortex cases belong to cases/bvi-naca0012.)
"""

import os
import re
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import ofcase  # noqa: E402

REPO = ofcase.REPO
sys.path.insert(0, REPO)
from post import provenance  # noqa: E402
CASE = os.path.join(REPO, "cases", "convected-vortex")

VORTEX = """[particles]
spacing = {spacing}
overlap = 1.0
[fmm]
tol = 1e-4
[free_stream]
u = 1.0
[[vortex]]
kind = "lamb-oseen"
x = {x}
y = {y}
gamma = {gamma}
core_radius = {rc}
"""

SEEDING = """[particles]
spacing = 0.0333333333333333
overlap = {beta}
[free_stream]
u = 1.0
[seeding]
line = [[0.4, {y0}], [0.4, {y1}]]
relative_threshold = 0.05
u_ref = 1.0
"""

CASES = [
    # name, vpmProperties.toml, endTime, deltaT (None: the case's 1/30)
    ("strong", VORTEX.format(spacing=0.03, x=0, y=0, gamma=5.0, rc=0.1), 1.0, None),
    ("small-core", VORTEX.format(spacing=0.0075, x=0, y=0, gamma=0.5, rc=0.025), 1.0, None),
    ("particle-cfl", VORTEX.format(spacing=0.03, x=0, y=0, gamma=0.5, rc=0.1), 1.0, 0.1),
    ("leave-inlet-wall", VORTEX.format(spacing=0.03, x=-1.85, y=1.8, gamma=0.5, rc=0.1), 0.5, None),
    ("leave-outlet", VORTEX.format(spacing=0.03, x=7.7, y=0, gamma=0.5, rc=0.1), 1.0, None),
    ("many-particles", VORTEX.format(spacing=0.0062, x=0, y=0, gamma=0.5, rc=0.3),
     0.3333333333333333, None),
    ("seed-beta-0.95", SEEDING.format(beta=0.95, y0=-0.5, y1=0.5), 0.6, None),
    ("seed-beta-0.3", SEEDING.format(beta=0.3, y0=-0.5, y1=0.5), 0.6, None),
    ("seed-no-vorticity", SEEDING.format(beta=0.5, y0=1.2, y1=1.8), 0.5, None),
]

NAMED = (r"not finite|beyond the blow-up bound|went wrong|outside the mesh|"
         r"FOAM FATAL (IO )?ERROR")


def outcome(rc, text):
    """('stable', invariants) or ('stopped', cause); AssertionError for anything else."""
    inv = re.findall(r"invariants: circulation particles (\S+) \+ mesh (\S+) = (\S+) m2/s, "
                     r"kinetic energy (\S+) \S+, particles (\d+)", text)
    if rc == 0:
        if not inv:
            raise AssertionError("exit 0 but no invariants reported")
        g_p, g_m, g, ke, n = inv[-1]
        return "stable", dict(circulation=float(g), particles=int(n), kinetic=float(ke),
                              steps=len(inv))
    m = re.search(NAMED, text)
    if rc < 0 or rc > 128 or not m:
        raise AssertionError(f"exit {rc} without a named cause:\n{text[-1500:]}")
    i = text.rfind("FOAM FATAL")
    cause = " ".join(text[i:i + 600].split()) if i >= 0 else m.group(0)
    return "stopped", dict(cause=cause, steps=len(inv))


class Stability(unittest.TestCase):
    results = []

    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("stability")
        tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
        ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--end-time", "0.0333333333333333",
                   "--no-analyse", log="Allrun", timeout=300)
        cls.base = os.path.join(case, "runs", "stock-h0.1")
        for t in ofcase.time_dirs(cls.base, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(cls.base, t))
        # The exact inlet data through the longest run (Allrun made it for one step only)
        ofcase.run(cls.base, sys.executable, os.path.join(case, "setupFields"), ".",
                   "--end-time", "1.2", log="setupFields", timeout=300)
        cls.tmp = tmp

    @classmethod
    def tearDownClass(cls):
        out = os.path.join(REPO, "report", "stability")
        os.makedirs(out, exist_ok=True)
        lines = ["## Stability on stiff and extreme cases", "",
                 "Written by `tests/stability/test_stability.py` (run by `scripts/run-tests.sh`; "
                 f"this table: its run of {provenance.test_stamp(REPO)}), on the convected-vortex mesh (h = 0.1) with vpmPisoFoam. Stable: the health "
                 "check (U, Utilde, p finite and within 100x their start scale) passed every "
                 "step; invariants of the last step. Stopped: the named cause.", "",
                 "| case | outcome | steps | circulation (m²/s) | kinetic energy | particles | "
                 "wall (s) | cause |", "|---|---|---:|---:|---:|---:|---:|---|"]
        for name, kind, info, wall in sorted(cls.results):
            if kind == "stable":
                lines.append(f"| {name} | stable | {info['steps']} | {info['circulation']:.5f} | "
                             f"{info['kinetic']:.4g} | {info['particles']:,} | {wall:.1f} | |")
            else:
                lines.append(f"| {name} | stopped | {info['steps']} | | | | {wall:.1f} | "
                             f"{info['cause'][:300].replace('|', '/')} |")
        with open(os.path.join(out, "section.md"), "w") as f:
            f.write("\n".join(lines) + "\n")
        cls._tmp.__exit__(None, None, None)

    def run_case(self, name, toml, end, dt):
        run = ofcase.copy_case(self.base, os.path.join(self.tmp, name))
        ofcase.write_file(run, "constant/vpmProperties.toml", toml)
        ofcase.set_entry(run, "system/controlDict", "endTime", repr(end))
        ofcase.set_entry(run, "system/controlDict", "writeInterval", "1000")
        if dt:
            ofcase.set_entry(run, "system/controlDict", "deltaT", repr(dt))
        if "[[vortex]]" in toml:
            # The initial and inlet fields of this case's vortex (setupFields reads it from
            # vpmProperties.toml), so that u~ = u - u^ starts near uniform
            ofcase.run(run, sys.executable, os.path.join(self.tmp, "convected-vortex", "setupFields"),
                       ".", "--end-time", repr(end + 0.1), log="setupFields", timeout=300)
        t0 = time.time()
        log = ofcase.run(run, "vpmPisoFoam", log="vpmPisoFoam", timeout=900, check=False)
        wall = time.time() - t0
        with open(log) as f:
            text = f.read()
        rc = ofcase.last_returncode
        if not isinstance(rc, int):
            raise AssertionError(f"{name}: {rc} (a hang?)")
        kind, info = outcome(rc, text)
        self.results.append((name, kind, info, wall))
        print(f"\n  {name}: {kind} {info}", end="")
        return kind, info, text

    def test_cases(self):
        for name, toml, end, dt in CASES:
            with self.subTest(case=name):
                kind, info, text = self.run_case(name, toml, end, dt)
                if name.startswith("leave"):
                    removed = [int(m) for m in re.findall(r"\(removed (\d+),", text)]
                    self.assertTrue(removed and removed[-1] > 0, "particles left and were counted")
                if name == "seed-no-vorticity":
                    self.assertEqual((kind, info["particles"]), ("stable", 0))
                if name == "many-particles" and kind == "stable":
                    self.assertGreater(info["particles"], 90000)

    def test_a_blow_up_stops_with_the_field_cell_and_last_good_time(self):
        """Inlet data that jump to 1e4 m/s from t = 0.2 on (a broken boundary file): the
        step that takes them in must stop the run, naming U (or Utilde), the cell, the time
        and the last time written (0.1), and write nothing of that step."""
        run = ofcase.copy_case(self.base, os.path.join(self.tmp, "blow-up"))
        ofcase.write_file(run, "constant/vpmProperties.toml",
                          VORTEX.format(spacing=0.03, x=0, y=0, gamma=0.5, rc=0.1))
        ofcase.set_entry(run, "system/controlDict", "endTime", "0.5")
        ofcase.set_entry(run, "system/controlDict", "writeInterval", "3")
        inlet = os.path.join(run, "constant", "boundaryData", "inlet")
        for name in os.listdir(inlet):
            if name != "points" and float(name) >= 0.2 - 1e-9:
                path = os.path.join(inlet, name, "U")
                with open(path) as f:
                    text = f.read()
                # Any number format (setupFields writes "0.0" for the z component)
                num = r"([-+0-9.eE]+)"
                text, n = re.subn(r"\(%s %s %s\)" % (num, num, num),
                                  lambda m: "(%g %s %s)" % (1e4 * float(m.group(1)),
                                                            m.group(2), m.group(3)), text)
                self.assertGreater(n, 0, f"no vectors changed in {path}")
                with open(path, "w") as f:
                    f.write(text)
        log = ofcase.run(run, "vpmPisoFoam", log="vpmPisoFoam", timeout=300, check=False)
        with open(log) as f:
            text = f.read()
        self.assertNotEqual(ofcase.last_returncode, 0)
        kind, info = outcome(ofcase.last_returncode, text)
        self.results.append(("blow-up (inlet data x 1e4 from t = 0.2)", kind, info, 0.0))
        self.assertEqual(kind, "stopped")
        self.assertRegex(info["cause"], r"(U|Utilde) in cell \d+ at \(")
        self.assertIn("beyond the blow-up bound", info["cause"])
        self.assertIn("last good time written: 0.1", info["cause"])
        written = ofcase.time_dirs(run, include_zero=False)
        self.assertEqual(written, ["0.1"], "nothing of the bad step is written")


if __name__ == "__main__":
    unittest.main(verbosity=2)
