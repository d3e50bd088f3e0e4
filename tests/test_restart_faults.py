"""Faults that lose nothing (issue 22, part 4), on the convected vortex (vpmPisoFoam, h = 0.1).

- kill -9 during a run that writes every step: the restart from the latest time either
  runs or stops naming that time as not completely written (and the latest complete
  one); from the latest complete time the run ends as the uninterrupted run does, to
  within 1e-12 of each field's largest value (the restart bound of
  tests/test_convected_vortex.py).
- A time marked as being written (uniform/vpmWriting: the solver writes it before a
  time's fields and removes it after its particles), and a time with Utilde but without
  its particles, are errors naming the time and the latest complete earlier one.
- A particle file cut short, or holding a NaN, is an error naming the file and the line.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
END = 1.0


def read(path):
    with open(path) as f:
        return f.read()


def fields(run, t, name):
    return ofcase.read_field(os.path.join(run, t, name), n=ofcase.n_cells(run)).internal


def max_relative_difference(a, b):
    """max |a - b| over max |a|, for scalar or vector fields."""
    def flat(f):
        return [x for u in f for x in (u if isinstance(u, (list, tuple)) else [u])]
    a, b = flat(a), flat(b)
    return max(abs(x - y) for x, y in zip(a, b)) / max(abs(x) for x in a)


class RestartFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("restart-faults")
        cls.tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(os.path.join(REPO, "cases", "convected-vortex"),
                                os.path.join(cls.tmp, "scene"))
        ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", repr(END),
                   "--no-analyse", log="Allrun", timeout=300)
        base = os.path.join(case, "runs", "vpm-h0.1")
        for t in ofcase.time_dirs(base, include_zero=False):
            shutil.rmtree(os.path.join(base, t))
        for f in os.listdir(base):
            if f.startswith("log."):
                os.remove(os.path.join(base, f))
        for key, value in (("endTime", repr(END)), ("writeControl", "timeStep"),
                           ("writeInterval", "1"), ("writePrecision", "17"),
                           ("timePrecision", "17"), ("startFrom", "latestTime")):
            ofcase.set_entry(base, "system/controlDict", key, value)
        cls.base = base
        cls.straight = shutil.copytree(base, os.path.join(cls.tmp, "straight"))
        ofcase.run(cls.straight, "vpmPisoFoam", timeout=300)
        cls.times = ofcase.time_dirs(cls.straight, include_zero=False)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def restart(self, run, check=True):
        log = ofcase.run(run, "vpmPisoFoam", log="vpmPisoFoam.restart", timeout=300,
                         check=check)
        return read(log)

    def assert_matches_straight(self, run):
        t = self.times[-1]
        self.assertEqual(ofcase.time_dirs(run, include_zero=False)[-1], t)
        for name in ("U", "Utilde", "p"):
            d = max_relative_difference(fields(self.straight, t, name), fields(run, t, name))
            self.assertLess(d, 1e-12, f"{t}/{name}")

    def test_kill_9_while_writing_every_step(self):
        run = shutil.copytree(self.base, os.path.join(self.tmp, "killed"))
        env = ofcase.of_env()
        with open(os.path.join(run, "log.vpmPisoFoam"), "wb") as log:
            p = subprocess.Popen(["vpmPisoFoam"], cwd=run, env=env, stdout=log,
                                 stderr=subprocess.STDOUT)
            # kill as soon as a third of the times are there: the newest is then being
            # written (the poll sees its folder as soon as OpenFOAM creates it), the
            # fault a write-every-step run is most exposed to
            deadline = time.time() + 120
            while time.time() < deadline and p.poll() is None:
                if len(ofcase.time_dirs(run, include_zero=False)) >= len(self.times) // 3:
                    break
                time.sleep(0.005)
            p.send_signal(signal.SIGKILL)
            p.wait()
        self.assertEqual(p.returncode, -signal.SIGKILL, "the run was killed, not finished")
        latest = ofcase.time_dirs(run, include_zero=False)[-1]
        text = self.restart(run, check=False)
        outcome = "ran"
        if ofcase.last_returncode != 0:
            m = re.search(r"time (\S+) was not completely written.*?the latest complete one: "
                          r"(\S+)\)", " ".join(text.split()))
            self.assertTrue(m, f"the restart failed without naming the time:\n{text[-2000:]}")
            self.assertEqual(m.group(1), latest)
            shutil.rmtree(os.path.join(run, latest))
            self.assertEqual(m.group(2), ofcase.time_dirs(run, include_zero=False)[-1])
            self.restart(run)
            outcome = "stopped naming the incomplete time; ran from the one before"
        print(f"\n  killed with {latest} the latest time: the restart {outcome}", end="")
        self.assert_matches_straight(run)

    def test_a_time_marked_as_being_written_is_not_restarted_from(self):
        run = shutil.copytree(self.straight, os.path.join(self.tmp, "marked"))
        last, previous = self.times[-1], self.times[-2]
        ofcase.write_file(run, os.path.join(last, "uniform", "vpmWriting"), "")
        text = self.restart(run, check=False)
        self.assertNotEqual(ofcase.last_returncode, 0)
        flat = " ".join(text.split())
        self.assertIn(f"time {last} was not completely written", flat)
        self.assertIn(f"the latest complete one: {previous})", flat)
        self.assertIn("vpmWriting is still there", flat)

    def test_a_coupled_time_without_its_particles_is_not_restarted_from(self):
        run = shutil.copytree(self.straight, os.path.join(self.tmp, "orphan"))
        last, previous = self.times[-1], self.times[-2]
        os.remove(os.path.join(run, last, "uniform", "vpmParticles.csv"))
        text = self.restart(run, check=False)
        self.assertNotEqual(ofcase.last_returncode, 0)
        flat = " ".join(text.split())
        self.assertIn(f"time {last} was not completely written", flat)
        self.assertIn("has Utilde", flat)
        self.assertIn(f"the latest complete one: {previous})", flat)

    def test_a_particle_file_cut_short_or_with_a_nan_names_file_and_line(self):
        last = self.times[-1]
        for name, edit, line_of in (
                ("truncated", lambda rows: rows[:-1] + [rows[-1].split(",")[0]], -1),
                ("nan", lambda rows: rows[:5] + [re.sub(r"^[^,]+", "nan", rows[5])] + rows[6:], 5)):
            with self.subTest(name):
                run = shutil.copytree(self.straight, os.path.join(self.tmp, name))
                path = os.path.join(run, last, "uniform", "vpmParticles.csv")
                rows = read(path).rstrip("\n").split("\n")
                rows = edit(rows)
                with open(path, "w") as f:
                    f.write("\n".join(rows) + "\n")
                line = (len(rows) if line_of < 0 else line_of + 1)
                text = self.restart(run, check=False)
                self.assertNotEqual(ofcase.last_returncode, 0)
                flat = " ".join(text.split())
                self.assertRegex(flat, re.escape(f"{last}/uniform/vpmParticles.csv:{line}:"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
