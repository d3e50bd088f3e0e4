"""Parallel runs with particles (issue 19): decomposePar (simple, 2 ranks), `mpirun -np 2
vpm...Foam -parallel`, reconstructPar, against the serial run of the same case.

The decomposition splits the mesh at y = 0, through the vortex's centre: the core
straddles the processor faces for the whole run, and its particles, turning with it,
cross them every step (a particle that leaves one rank's cells must be found on the
other's, not removed). Every rank holds the whole particle set; the checks:

- the particle files the two ranks write are identical to the byte, and their particles
  are the serial run's to round-off: 95% paired by position within 1e-5 m (1e-4 m at the
  BVI's M 0.8), strengths within 1e-4 of the largest (1e-3 in the scenes' runs, whose
  remeshing and seeding carry the round-off further), total circulation within 1e-4, and
  any particle without a pair
  negligible (remeshing drops nodes below a relative strength, which round-off can
  cross);
- the fields are as near the serial run's as OpenFOAM's own parallel runs are: the stock
  solver on the same case and decomposition is measured beside it, and the coupled
  difference must stay within 10x stock's (the particles integrate the round-off of the
  parallel linear solvers; the test prints both);
- vpmPisoFoam (convected vortex) and vpmRhoPimpleFoam (compressible vortex) alike;
- a parallel restart reproduces the uninterrupted parallel run (1e-12), and a time
  reconstructed by reconstructPar restarts serially;
- an Allrun with `--np 2` whose particles all lie in one rank's cells gives the serial
  figures; the short BVI and NACA 0021 Allruns with `--np 2` are as near their `--np 1`
  runs as stock's (lift, fields, the seeding's counts);
- a seeding line whose cells lie on both ranks seeds what the serial run seeds;
- with the linear solvers converged to round-off and direct sums for û, parallel is
  serial to the digits written (both solvers).
"""

import csv
import os
import re
import shutil
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
from post import foam  # noqa: E402

CONVECTED = os.path.join(REPO, "cases", "convected-vortex")
COMPRESSIBLE = os.path.join(REPO, "cases", "compressible-vortex")
TIMEOUT = 600

# y split at the vortex's centre (the meshes are symmetric about y = 0)
DECOMPOSE_PAR_DICT = """FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      decomposeParDict;
}

numberOfSubdomains 2;

method          simple;

simpleCoeffs
{
    n           (1 2 1);
}
"""


def particles(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def last_time(run):
    return ofcase.time_dirs(run, include_zero=False)[-1]


def decomposed_copy(run, dst, keep=("0",)):
    """A copy of a serial run folder without its results (times other than keep), with
    the decomposition written and decomposePar run."""
    shutil.copytree(run, dst)
    for t in ofcase.time_dirs(dst, include_zero=True):
        if t not in keep:
            shutil.rmtree(os.path.join(dst, t))
    for name in os.listdir(dst):
        if name.startswith("vpmParticles"):
            p = os.path.join(dst, name)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    ofcase.write_file(dst, "system/decomposeParDict", DECOMPOSE_PAR_DICT)
    ofcase.run(dst, "decomposePar", timeout=TIMEOUT)
    return dst


def run_parallel(case, app, check=True):
    # (a rank left waiting on another fails the test at the timeout, not CI's)
    log = ofcase.run(case, "mpirun", "-np", "2", "--oversubscribe", app, "-parallel",
                     timeout=300, check=check)
    with open(log, errors="replace") as f:
        return f.read()


def max_difference(a, b, time, field):
    x = np.asarray(foam.read_internal(os.path.join(a, time, field)), dtype=float)
    y = np.asarray(foam.read_internal(os.path.join(b, time, field)), dtype=float)
    return float(np.abs(x - y).max()), float(np.abs(y).max())


class ParticleChecks:
    def assertParticlesMatch(self, what, end, cols, p, s, near_m=1e-5, gamma_rel=1e-4):
        """Particles p (parallel) against s (serial), paired by position: remeshing drops
        nodes below a relative strength, and round-off can take a node across it, so an
        unpaired particle must be negligible."""
        x, y, g = cols.index("x"), cols.index("y"), cols.index("gamma")
        dist = np.hypot(p[:, None, x] - s[None, :, x], p[:, None, y] - s[None, :, y])
        near = dist.argmin(axis=1)
        paired = dist[np.arange(len(p)), near] <= near_m
        gmax = np.abs(s[:, g]).max()
        lone_p = np.abs(p[~paired, g]).max(initial=0) / gmax
        lone_s = np.abs(np.delete(s[:, g], near[paired])).max(initial=0) / gmax
        dp = np.abs(p[paired] - s[near[paired]]).max(axis=0)
        print(f"\n  {what}, t = {end}: {len(p)} particles parallel, {len(s)} serial, "
              f"{paired.sum()} paired (max |dx| {dp[x]:.2e}, |dy| {dp[y]:.2e}, |dgamma|/max "
              f"{dp[g] / gmax:.2e}); unpaired at most {max(lone_p, lone_s):.1e} of the largest "
              f"|gamma|; total circulation {p[:, g].sum():.8f} against {s[:, g].sum():.8f}")
        self.assertGreaterEqual(paired.sum(), 0.95 * len(s))
        self.assertLessEqual(max(lone_p, lone_s), 1e-6)
        self.assertLessEqual(dp[g], gamma_rel * gmax)
        self.assertLessEqual(abs(p[:, g].sum() - s[:, g].sum()), 1e-4 * np.abs(s[:, g]).sum())


class ParallelAgainstSerial(ParticleChecks, unittest.TestCase):
    def check_scene(self, scene, allrun_args, coupled, stock, fields):
        with ofcase.workdir(f"parallel-{os.path.basename(scene)}") as tmp:
            case = ofcase.copy_case(scene, os.path.join(tmp, "case"))
            ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--only", "vpm-h0.1",
                       *allrun_args, "--no-analyse", log="Allrun", timeout=TIMEOUT)
            serial = {v: os.path.join(case, "runs", v) for v in ("stock-h0.1", "vpm-h0.1")}
            end = last_time(serial["vpm-h0.1"])
            par = {}
            for variant, app in (("stock-h0.1", stock), ("vpm-h0.1", coupled)):
                par[variant] = decomposed_copy(serial[variant], os.path.join(tmp, variant + "-par"))
                log = run_parallel(par[variant], app)
                self.assertIn("\nEnd\n", log, f"{app} -parallel did not reach End")
                self.assertRegex(log, r"nProcs\s*:\s*2\b")
                ofcase.run(par[variant], "reconstructPar", timeout=TIMEOUT)
            self.assertIn("2 ranks, each with the whole particle set", log)
            removed = re.findall(r"removed (\d+)", log)
            self.assertTrue(removed and all(r == "0" for r in removed), "particles removed")

            # The ranks' particles: one set, the serial run's to round-off
            vpm_par = par["vpm-h0.1"]
            files = [os.path.join(vpm_par, f"processor{i}", end, "uniform", "vpmParticles.csv")
                     for i in (0, 1)]
            with open(files[0], "rb") as f0, open(files[1], "rb") as f1:
                self.assertEqual(f0.read(), f1.read(), "the ranks' particles differ")
            cols, p = particles(os.path.join(vpm_par, end, "uniform", "vpmParticles.csv"))
            _, s = particles(os.path.join(serial["vpm-h0.1"], end, "uniform", "vpmParticles.csv"))
            self.assertParticlesMatch(os.path.basename(scene), end, cols, p, s)

            # The fields: as near serial as stock's own parallel run
            for field in fields:
                d_stock, ref = max_difference(par["stock-h0.1"], serial["stock-h0.1"], end, field)
                d_vpm, ref_vpm = max_difference(vpm_par, serial["vpm-h0.1"], end, field)
                print(f"  {field}: max |parallel - serial| coupled {d_vpm:.2e} "
                      f"(of max {ref_vpm:.3g}), stock {d_stock:.2e} (of max {ref:.3g})")
                self.assertLessEqual(d_vpm, max(10 * d_stock, 1e-12 * ref_vpm), field)

    def test_piso_convected_vortex(self):
        self.check_scene(CONVECTED, ["--end-time", "0.5"], "vpmPisoFoam", "pisoFoam",
                         ["U", "p"])

    def test_rho_pimple_compressible_vortex(self):
        self.check_scene(COMPRESSIBLE, ["--distance", "0.5"], "vpmRhoPimpleFoam",
                         "rhoPimpleFoam", ["U", "p", "T", "rho"])


def converged_solvers(case):
    """Every linear solver of system/fvSolution to round-off: tolerance 1e-15, relTol 0
    (the scenes' own tolerances leave differences of 1e-7 to 1e-5 between decompositions)."""
    path = os.path.join(case, "system", "fvSolution")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"^(\s*)tolerance\s+[^;\n]+;", r"\1tolerance 1e-15; maxIter 2000;", text,
                  flags=re.M)
    text = re.sub(r"^(\s*)relTol\s+[^;\n]+;", r"\1relTol 0;", text, flags=re.M)
    with open(path, "w") as f:
        f.write(text)


class ExactInParallel(unittest.TestCase):
    """Parallel equals serial once the linear solvers converge to round-off and û is summed
    directly ([fmm] method = "direct"): the coupling's own parallel work (the particles'
    ũ from the rank holding them, the processor faces' sources, the sums of the invariants)
    adds nothing, so what ParallelAgainstSerial measures at the scenes' tolerances is the
    linear solvers' round-off, which the particles carry along (docs/coupling.md, "Parallel
    runs"). With the FMM instead of direct sums the parallel run differs by ~1e-6 of the
    largest |U|: each rank builds its tree over its own targets."""

    def check_exact(self, scene, allrun_args, app, fields):
        with ofcase.workdir(f"parallel-exact-{os.path.basename(scene)}") as tmp:
            case = ofcase.copy_case(scene, os.path.join(tmp, "case"))
            converged_solvers(case)
            toml = os.path.join(case, "constant", "vpmProperties.toml")
            with open(toml) as f:
                text = f.read()
            self.assertIn("[fmm]\n", text)
            with open(toml, "w") as f:
                f.write(text.replace("[fmm]\n", '[fmm]\nmethod = "direct"\n', 1))
            ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", *allrun_args, "--no-analyse",
                       log="Allrun", timeout=TIMEOUT)
            serial = os.path.join(case, "runs", "vpm-h0.1")
            end = last_time(serial)
            par = decomposed_copy(serial, os.path.join(tmp, "vpm-h0.1-par"))
            log = run_parallel(par, app)
            self.assertIn("(Direct)", log)
            ofcase.run(par, "reconstructPar", timeout=TIMEOUT)
            for field in fields:
                d, ref = max_difference(par, serial, end, field)
                print(f"\n  {os.path.basename(scene)} {field}, t = {end}: max |parallel - serial| "
                      f"{d:.2e} of max {ref:.3g} (converged solvers, direct sums)")
                # 10 significant digits written: 1e-9 of the largest value is the last one
                self.assertLessEqual(d, 1e-8 * ref, field)

    def test_piso_convected_vortex(self):
        self.check_exact(CONVECTED, ["--end-time", "0.5"], "vpmPisoFoam", ["U", "Utilde", "p"])

    def test_rho_pimple_compressible_vortex(self):
        self.check_exact(COMPRESSIBLE, ["--distance", "0.5"], "vpmRhoPimpleFoam",
                         ["U", "Utilde", "p", "T", "rho"])


BVI = os.path.join(REPO, "cases", "bvi-naca0012")
NACA0021 = os.path.join(REPO, "cases", "naca0021-seeding")


def force_coefficient(run, name="Cl"):
    import glob
    path = sorted(glob.glob(os.path.join(run, "postProcessing", "*", "*", "coefficient*.dat")))[0]
    with open(path) as f:
        lines = f.readlines()
    header = [line for line in lines if line.startswith("#")][-1].split()[1:]
    rows = np.array([line.split() for line in lines if not line.startswith("#")], dtype=float)
    return rows[:, header.index(name)]


class ParallelScenes(ParticleChecks, unittest.TestCase):
    """The short BVI (M 0.8, the mesh split in x through the airfoil) and NACA 0021
    (seeding) runs of the scenes' own Allruns, `--np 2` against `--np 1`, stock and
    coupled: the coupled difference within 10x stock's own."""

    def scene_pair(self, scene, args, tmp):
        runs = {}
        for np_ in ("1", "2"):
            case = ofcase.copy_case(scene, os.path.join(tmp, f"np{np_}"))
            ofcase.run(case, "./Allrun", *args, "--np", np_, "--no-analyse", log="Allrun",
                       timeout=TIMEOUT)
            runs[np_] = os.path.join(case, "runs")
        return runs

    def assertFieldsNear(self, runs, variants, fields):
        for field in fields:
            d = {}
            for v in variants:
                end = last_time(os.path.join(runs["1"], v))
                d[v] = max_difference(os.path.join(runs["2"], v), os.path.join(runs["1"], v), end, field)
            (stock, ref), (vpm, ref_vpm) = d[variants[0]], d[variants[1]]
            print(f"  {field}: max |2 ranks - 1| coupled {vpm:.2e} (of {ref_vpm:.3g}), stock {stock:.2e}")
            self.assertLessEqual(vpm, 10 * stock, field)

    def test_bvi_short(self):
        with ofcase.workdir("parallel-bvi") as tmp:
            runs = self.scene_pair(BVI, ["--short", "--only", "stock-coarse", "--only", "vpm-coarse"], tmp)
            dcl = {}
            for v in ("stock-coarse", "vpm-coarse"):
                a, b = (force_coefficient(os.path.join(runs[n], v)) for n in ("1", "2"))
                self.assertEqual(len(a), len(b))
                dcl[v] = float(np.abs(a - b).max())
            print(f"\n  BVI short: lift max |2 ranks - 1| coupled {dcl['vpm-coarse']:.2e}, "
                  f"stock {dcl['stock-coarse']:.2e}")
            self.assertLessEqual(dcl["vpm-coarse"], 10 * dcl["stock-coarse"])
            self.assertFieldsNear(runs, ("stock-coarse", "vpm-coarse"), ["U", "p", "T"])
            end = last_time(os.path.join(runs["1"], "vpm-coarse"))
            cols, s = particles(os.path.join(runs["1"], "vpm-coarse", end, "uniform", "vpmParticles.csv"))
            _, p = particles(os.path.join(runs["2"], "vpm-coarse", end, "uniform", "vpmParticles.csv"))
            self.assertParticlesMatch("BVI short", end, cols, p, s, near_m=1e-4, gamma_rel=1e-3)

    def test_naca0021_short(self):
        with ofcase.workdir("parallel-naca0021") as tmp:
            runs = self.scene_pair(NACA0021, ["--short", "--only", "stock-coarse", "--only", "vpm-coarse"], tmp)
            logs = []
            for n in ("1", "2"):
                with open(os.path.join(runs[n], "vpm-coarse", "log.vpmPisoFoam")) as f:
                    logs.append([int(m) for m in re.findall(r"splitVelocity: seeded = (\d+)", f.read())])
            print(f"\n  NACA 0021 short: seeded {sum(logs[0])} serially, {sum(logs[1])} on 2 ranks")
            self.assertGreater(sum(logs[0]), 100)
            self.assertEqual(logs[0], logs[1])
            self.assertFieldsNear(runs, ("stock-coarse", "vpm-coarse"), ["U", "p"])
            end = last_time(os.path.join(runs["1"], "vpm-coarse"))
            cols, s = particles(os.path.join(runs["1"], "vpm-coarse", end, "uniform", "vpmParticles.csv"))
            _, p = particles(os.path.join(runs["2"], "vpm-coarse", end, "uniform", "vpmParticles.csv"))
            self.assertParticlesMatch("NACA 0021 short", end, cols, p, s, gamma_rel=1e-3)


class AllrunRanks(unittest.TestCase):
    def test_allrun_np_2_with_every_particle_on_one_rank(self):
        """`./Allrun --np 2` (decomposePar simple along x: the vortex and all its particles
        in rank 0's half, rank 1 has none) runs through and gives the serial figures. A
        rank whose cells hold no particle must still join every collective call of the
        sampling (it once waited forever in the tetrahedra's base points)."""
        with ofcase.workdir("parallel-allrun") as tmp:
            figures = {}
            for np_ in ("1", "2"):
                case = ofcase.copy_case(CONVECTED, os.path.join(tmp, f"np{np_}"))
                ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.2",
                           "--np", np_, log="Allrun", timeout=300)
                with open(os.path.join(case, "results.csv")) as f:
                    rows = [r for r in csv.DictReader(f) if float(r["t"]) > 0]
                figures[np_] = {k: float(rows[-1][k]) for k in ("l2_error", "peak_ratio", "centre_error")}
                with open(os.path.join(case, "runs", "vpm-h0.1", "log.vpmPisoFoam")) as f:
                    log = f.read()
                if np_ == "2":
                    self.assertIn("2 ranks, each with the whole particle set", log)
                    self.assertFalse(os.path.exists(os.path.join(case, "runs", "vpm-h0.1", "processor0")))
            print(f"\n  t = 0.2, serial {figures['1']}, 2 ranks {figures['2']}")
            for k in figures["1"]:
                self.assertAlmostEqual(figures["2"][k], figures["1"][k], delta=1e-5, msg=k)


class ParallelRestart(unittest.TestCase):
    def test_parallel_restart_and_serial_continuation(self):
        """Parallel 0 -> 0.4 writing at 0.2 (17 digits); a parallel restart from 0.2 gives
        the straight run's 0.4 within 1e-12; 0.2 reconstructed (reconstructPar copies the
        particles in uniform/) continues serially as near the parallel run as a parallel
        run is to a serial one (U within 1e-4, p within 2e-3 of its largest value: stock
        pisoFoam's own parallel p differs by ~7e-4 on this case)."""
        with ofcase.workdir("parallel-restart") as tmp:
            case = ofcase.copy_case(CONVECTED, os.path.join(tmp, "case"))
            ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.0333333333333333",
                       "--no-analyse", log="Allrun", timeout=TIMEOUT)
            run = os.path.join(case, "runs", "vpm-h0.1")
            for key, value in (("writePrecision", "17"), ("writeInterval", "6"),
                               ("endTime", "0.4")):
                ofcase.set_entry(run, "system/controlDict", key, value)
            straight = decomposed_copy(run, os.path.join(tmp, "straight"))
            run_parallel(straight, "vpmPisoFoam")
            times = ofcase.time_dirs(os.path.join(straight, "processor0"), include_zero=False)
            self.assertEqual(len(times), 2, times)
            mid, end = times

            restarted = os.path.join(tmp, "restarted")
            shutil.copytree(straight, restarted)
            for i in (0, 1):
                shutil.rmtree(os.path.join(restarted, f"processor{i}", end))
            ofcase.set_entry(restarted, "system/controlDict", "startFrom", "latestTime")
            log = run_parallel(restarted, "vpmPisoFoam")
            self.assertIn("particles read from", log)
            for i in (0, 1):
                for field in ("U", "Utilde", "p"):
                    d, ref = max_difference(os.path.join(restarted, f"processor{i}"),
                                            os.path.join(straight, f"processor{i}"), end, field)
                    self.assertLessEqual(d, 1e-12 * ref, f"processor{i} {field}")
                with open(os.path.join(restarted, f"processor{i}", end, "uniform",
                                       "vpmParticles.csv")) as a, \
                        open(os.path.join(straight, f"processor{i}", end, "uniform",
                                          "vpmParticles.csv")) as b:
                    pa, pb = np.loadtxt(a, delimiter=",", skiprows=1), np.loadtxt(b, delimiter=",", skiprows=1)
                self.assertEqual(pa.shape, pb.shape)
                self.assertLessEqual(np.abs(pa - pb).max(), 1e-12)

            ofcase.run(straight, "reconstructPar", timeout=TIMEOUT)
            serial = os.path.join(tmp, "serial")
            shutil.copytree(straight, serial, ignore=shutil.ignore_patterns("processor*"))
            shutil.rmtree(os.path.join(serial, end))
            self.assertTrue(os.path.isfile(os.path.join(serial, mid, "uniform", "vpmParticles.csv")))
            ofcase.set_entry(serial, "system/controlDict", "startFrom", "latestTime")
            ofcase.run(serial, "vpmPisoFoam", timeout=TIMEOUT)
            for field, tol in (("U", 1e-4), ("p", 2e-3)):
                d, ref = max_difference(serial, straight, end, field)
                print(f"\n  serial continuation of the reconstructed t = {mid}: {field} "
                      f"max |d| {d:.2e} of {ref:.3g}")
                self.assertLessEqual(d, tol * ref, field)


SEEDING = """[particles]
spacing = 0.0333333333333333   # h = u_ref dt (Eq. 26), dt = 1/30
overlap = 1.0
[free_stream]
u = 1.0
v = 0.0
[seeding]
line = [[0.4, -0.5], [0.4, 0.5]]
relative_threshold = 0.05
u_ref = 1.0
"""


class ParallelSeeding(ParticleChecks, unittest.TestCase):
    def test_a_line_across_the_ranks_seeds_as_serial(self):
        """tests/test_seeding.py's case (the vortex on the mesh, no particles at the start, a
        seeding line at x = 0.4 from y = -0.5 to 0.5) to t = 1, serially and on 2 ranks
        split at y = 0: the line's band lies on both ranks. Every step seeds as many
        particles as the serial run, and the particles at t = 1 are the serial run's to
        round-off (the seeded strengths follow the mesh vorticity, whose parallel round-off
        they carry)."""
        with ofcase.workdir("parallel-seeding") as tmp:
            case = ofcase.copy_case(CONVECTED, os.path.join(tmp, "case"))
            ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--end-time", "0.0333333333333333",
                       "--no-analyse", log="Allrun", timeout=TIMEOUT)
            run = os.path.join(case, "runs", "stock-h0.1")
            for name in ofcase.time_dirs(run, include_zero=False):
                shutil.rmtree(os.path.join(run, name))
            ofcase.run(run, sys.executable, os.path.join(case, "setupFields"), ".",
                       "--end-time", "1.1", log="setupFields", timeout=TIMEOUT)
            ofcase.write_file(run, "constant/vpmProperties.toml", SEEDING)
            ofcase.set_entry(run, "system/controlDict", "endTime", "1.0")
            par = decomposed_copy(run, os.path.join(tmp, "par"))
            with open(ofcase.run(run, "vpmPisoFoam", timeout=TIMEOUT)) as f:
                serial_log = f.read()
            par_log = run_parallel(par, "vpmPisoFoam")
            ofcase.run(par, "reconstructPar", timeout=TIMEOUT)
            counts = [[int(m) for m in re.findall(r"splitVelocity: seeded = (\d+)", log)]
                      for log in (serial_log, par_log)]
            print(f"\n  seeded per step, serial {sum(counts[0])} in all, parallel {sum(counts[1])}")
            self.assertGreater(sum(counts[0]), 100)
            self.assertEqual(counts[0], counts[1])
            band = [re.search(r"seeding line reads the vorticity of (\d+) cells", log).group(1)
                    for log in (serial_log, par_log)]
            self.assertEqual(band[0], band[1])
            end = last_time(run)
            cols, s = particles(os.path.join(run, end, "uniform", "vpmParticles.csv"))
            _, p = particles(os.path.join(par, end, "uniform", "vpmParticles.csv"))
            self.assertParticlesMatch("seeding", end, cols, p, s)

if __name__ == "__main__":
    unittest.main(verbosity=2)
