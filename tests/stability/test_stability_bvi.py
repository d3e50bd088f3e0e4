"""Stability (issue 6, part 2): the blade-vortex interaction with the vortex hitting the
NACA 0012 head-on (miss distance 0: the particles reach the wall), on cases/bvi-naca0012's
very coarse test mesh at M 0.8 (shocks), coupled, X_v from -2 to 0.8. Like every stability
case it must end stable (health checks passed, invariants reported) or stop with a named
cause: the field or energy, the cell and where, and the last good time written. With the
particles' dip in the case's schemes (vpmDip rho, vpmDip e) it must end stable: with the
dip's face sums used off the uniform lattice too (on the airfoil's stretched cells) it
stopped at step 219 of 224, e negative near the trailing edge. The
transonic BVI at the paper's miss distance is tests/test_bvi_naca0012.py. The outcome joins
report/stability/bvi-section.md.
"""

import os
import re
import shutil
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import ofcase  # noqa: E402

REPO = ofcase.REPO
sys.path.insert(0, REPO)
from post import provenance  # noqa: E402
CASE = os.path.join(REPO, "cases", "bvi-naca0012")


class HeadOnBvi(unittest.TestCase):
    def test_head_on_vortex_ends_stable_or_named(self):
        with ofcase.workdir("stability-bvi") as tmp:
            case = os.path.join(tmp, "bvi-naca0012")
            shutil.copytree(CASE, case, ignore=shutil.ignore_patterns(
                "runs", "*.png", "lift.csv", "results.*", "__pycache__"))
            toml = os.path.join(case, "constant", "vpmProperties.toml")
            with open(toml) as f:
                text = f.read()
            text, k = re.subn(r"^y = -0\.26\b", "y = 0.0", text, flags=re.M)
            self.assertEqual(k, 1, "the case's vortex y")
            with open(toml, "w") as f:
                f.write(text)
            ofcase.run(case, "./Allrun", "--short", "--only", "vpm-test", log="Allrun",
                       timeout=900, check=False)
            log = os.path.join(case, "runs", "vpm-test", "log.vpmRhoPimpleFoam")
            with open(log) as f:
                text = f.read()
            removed = [int(m) for m in re.findall(r"\(removed (\d+),", text)]
            inv = re.findall(r"invariants: circulation particles (\S+) \+ mesh (\S+) = (\S+) m2/s, "
                             r"kinetic energy (\S+) \S+, particles (\d+)", text)
            i = text.rfind("FOAM FATAL")
            if i < 0:
                self.assertIn("\nEnd\n", text, "neither finished nor stopped with a message")
                outcome = (f"stable: {len(inv)} steps, circulation {inv[-1][2]}, particles "
                           f"{inv[-1][4]}, removed at the wall {removed[-1] if removed else 0}")
            else:
                cause = " ".join(text[i:i + 800].split())
                self.assertRegex(cause, r"in cell \d+ at \(", "the stop must name the cell")
                self.assertIn("last good time written", cause)
                outcome = (f"stopped after {len(inv)} steps (removed at the wall "
                           f"{removed[-1] if removed else 0}): {cause[:400]}")
            print("\n  head-on BVI: " + outcome)
            with open(os.path.join(case, "system", "fvSchemes")) as f:
                schemes = f.read()
            self.assertIn("vpmDip rho", schemes)
            self.assertIn("vpmDip e", schemes)
            out = os.path.join(REPO, "report", "stability")
            os.makedirs(out, exist_ok=True)
            with open(os.path.join(out, "bvi-section.md"), "w") as f:
                f.write("Head-on BVI (miss distance 0, M 0.8, the BVI test mesh, "
                        "`tests/stability/test_stability_bvi.py`, its run of "
                        f"{provenance.test_stamp(REPO)}): " + outcome.replace("|", "/") + "\n")
            self.assertLess(i, 0, "the head-on run with the particles' dip stopped: " + outcome)


if __name__ == "__main__":
    unittest.main(verbosity=2)
