"""Stock cases run as they are, with only constant/vpmProperties.toml added (issue 21,
part 4).

- Utilde's numerics default to U's: the stock tutorials below have no Utilde entry in
  fvSchemes or fvSolution (before, the coupled solver stopped with "Entry
  'div((nuEff*dev2(T(grad(Utilde)))))' not found"); the convected-vortex scene with its
  Utilde entries removed writes the same files, byte for byte, as with them.
- A case that starts from rest (the pisoFoam RAS cavity: U = 0 inside, the lid at 1 m/s)
  passes the health check (before, its scale was the largest initial internal |U|, zero,
  and the first step stopped on 0.0012 m/s).
- The velocity conditions of the stock tutorials: pressureInletOutletVelocity (the
  porousBlockage outlet) and inletOutlet (the convected vortex's outlet changed to it:
  with outflow everywhere it must give what zeroGradient gives).
- With a vortex of negligible strength the coupled run of each tutorial matches the stock
  solver to solver tolerance, its fvOptions (porousBlockage's explicitPorositySource)
  included.
- [initial] vortex = "auto": a [[vortex]] added to a case whose U has none is superposed
  on its flow, one already in U (the scenes' setupFields) is not added twice, and a U that
  holds half of it is an error naming the key.
"""

import math
import os
import re
import shutil
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
CASES = os.path.join(REPO, "cases")

VORTEX = """[particles]
spacing = {spacing}
overlap = 1.0
[[vortex]]
kind = "lamb-oseen"
x = {x}
y = {y}
gamma = {gamma}
core_radius = {rc}
"""


def vectors(run_dir, time, name):
    return ofcase.read_field(os.path.join(run_dir, time, name), n=ofcase.n_cells(run_dir)).internal


def max_difference(a, b):
    return max(max(abs(x - y) for x, y in zip(u, v)) for u, v in zip(a, b))


def max_magnitude(a):
    return max(math.sqrt(sum(x * x for x in u)) for u in a)


def read(path):
    with open(path) as f:
        return f.read()


def last_time(run_dir):
    return ofcase.time_dirs(run_dir, include_zero=False)[-1]


class StockTutorials(unittest.TestCase):
    """Tutorials of openfoam-examples, unchanged but for a vortex of negligible strength in
    constant/vpmProperties.toml, run by the stock and the coupled solver."""

    def pair(self, tmp, tutorial, toml, end_time, write_steps, utilities,
             solvers=("pisoFoam", "vpmPisoFoam")):
        runs = {}
        for solver in solvers:
            case = ofcase.copy_case(ofcase.tutorial(*tutorial), os.path.join(tmp, solver))
            ofcase.set_entry(case, "system/controlDict", "endTime", repr(end_time))
            ofcase.set_entry(case, "system/controlDict", "writeControl", "timeStep")
            ofcase.set_entry(case, "system/controlDict", "writeInterval", str(write_steps))
            ofcase.set_entry(case, "system/controlDict", "writePrecision", "12")
            for u in utilities:
                ofcase.run(case, u)
            if solver.startswith("vpm"):
                ofcase.write_file(case, "constant/vpmProperties.toml", toml)
            log = ofcase.run(case, solver, timeout=600)
            runs[solver] = (case, read(log))
        return runs

    def compare(self, runs, fields, solvers=("pisoFoam", "vpmPisoFoam"), tol=1e-6):
        (stock, _), (vpm, text) = runs[solvers[0]], runs[solvers[1]]
        self.assertNotIn("no vpmProperties.toml", text)
        self.assertRegex(text, r"Utilde takes U's numerics where the case gives it none")
        t = last_time(stock)
        self.assertEqual(last_time(vpm), t)
        U0 = vectors(stock, "0", "U")
        Us, Uv = vectors(stock, t, "U"), vectors(vpm, t, "U")
        flow = max_difference(Us, U0)
        diff = max_difference(Us, Uv)
        print(f"\n  t = {t}: stock U changed by up to {flow:.4g} from the start; coupled - "
              f"stock {diff:.3g}", end="")
        self.assertGreater(flow, 0.1 * max_magnitude(Us), "the tutorial's flow develops")
        self.assertLess(diff, tol * flow)
        for name in fields:
            a, b = (ofcase.read_field(os.path.join(d, t, name), n=ofcase.n_cells(d)).internal
                    for d in (stock, vpm))
            scale = max(abs(x) for x in a)
            d = max(abs(x - y) for x, y in zip(a, b))
            print(f"; {name} {d:.3g} of {scale:.3g}", end="")
            self.assertLess(d, tol * scale, name)
        return text

    def test_cavity_from_rest(self):
        # kEpsilon, U = 0 inside and the lid at 1 m/s; 20 x 20 cells of 0.005 m
        toml = VORTEX.format(spacing=0.003, x=0.05, y=0.05, gamma=1e-10, rc=0.01)
        with ofcase.workdir("stock-cavity") as tmp:
            runs = self.pair(tmp, ("incompressible", "pisoFoam", "RAS", "cavity"), toml,
                             0.1, 20, ["blockMesh"])
            text = self.compare(runs, ["k", "epsilon"])
            self.assertRegex(text, r"the vortex is added to the case's U")
            self.assertNotIn("blow-up bound", text)

    def test_compressible_cavity_from_rest(self):
        # rhoPimpleFoam RAS cavity (kOmegaSST, air at rest, the lid at 1 m/s): its
        # fvSchemes have no div(devRhoReff), which the coupled energy source takes from the
        # momentum equation's viscous term. [initial] vortex is set: the lid's wall
        # vorticity lies around the particles, and auto stops saying it cannot tell
        toml = (VORTEX.format(spacing=0.003, x=0.05, y=0.05, gamma=1e-10, rc=0.01)
                + '[initial]\nvortex = "superposed"\n')
        solvers = ("rhoPimpleFoam", "vpmRhoPimpleFoam")
        with ofcase.workdir("stock-rho-cavity") as tmp:
            runs = self.pair(tmp, ("compressible", "rhoPimpleFoam", "RAS", "cavity"), toml,
                             0.2, 20, ["blockMesh"], solvers=solvers)
            # the compressible split differs from stock by ~1e-5 of a disturbance even
            # without particles (test_case_habits): 1e-4 of the flow's change
            text = self.compare(runs, ["T"], solvers=solvers, tol=1e-4)
            self.assertIn("divSchemes/div(devRhoReff)", text)

    def test_porous_blockage_outlet_and_porosity(self):
        # pressureInletOutletVelocity at the outlet, explicitPorositySource on U in a
        # cell zone; the vortex upstream of the blockage
        toml = VORTEX.format(spacing=0.04, x=-0.8, y=0.5, gamma=1e-10, rc=0.2) + "[free_stream]\nu = 1.0\n"
        with ofcase.workdir("stock-porous") as tmp:
            runs = self.pair(tmp, ("incompressible", "pisoFoam", "laminar", "porousBlockage"),
                             toml, 2.0, 40, ["blockMesh", "topoSet"])
            self.compare(runs, [])
            vpm = runs["vpmPisoFoam"][0]
            self.assertRegex(read(os.path.join(vpm, last_time(vpm), "Utilde")),
                             r"outlet\s*\{\s*type\s+directionMixed;")


class SceneDictionaries(unittest.TestCase):
    """The convected-vortex scene (vpmPisoFoam, h = 0.1)."""

    def scene_run(self, tmp, name, end_time="0.2", edit=None, variant="vpm-h0.1"):
        case = ofcase.copy_case(os.path.join(CASES, "convected-vortex"), os.path.join(tmp, name))
        if edit:
            edit(case)
        ofcase.run(case, "./Allrun", "--only", variant, "--end-time", end_time,
                   "--no-analyse", log="Allrun", timeout=300)
        return os.path.join(case, "runs", variant)

    def test_no_utilde_entries_same_result(self):
        def strip_utilde(case):
            for rel in ("system/fvSchemes", "system/fvSolution"):
                path = os.path.join(case, rel)
                text = read(path)
                text = re.sub(r"^.*Utilde.*\)\s*[^;\n]*;\s*$\n", "", text, flags=re.M)
                text = text.replace('"(U|Utilde)"', "U")
                self.assertNotIn("Utilde", re.sub(r"//.*", "", text), rel)
                with open(path, "w") as f:
                    f.write(text)

        with ofcase.workdir("scene-no-utilde") as tmp:
            ref = self.scene_run(tmp, "with")
            bare = self.scene_run(tmp, "without", edit=strip_utilde)
            log = read(os.path.join(bare, "log.vpmPisoFoam"))
            self.assertRegex(log, r"Utilde takes U's numerics.*divSchemes/div\(phi,Utilde\)")
            self.assertNotRegex(read(os.path.join(ref, "log.vpmPisoFoam")),
                                r"Utilde takes U's numerics")
            times = ofcase.time_dirs(ref, include_zero=False)
            self.assertEqual(ofcase.time_dirs(bare, include_zero=False), times)
            for t in times:
                for name in ("U", "Utilde", "p"):
                    self.assertEqual(read(os.path.join(ref, t, name)),
                                     read(os.path.join(bare, t, name)), f"{t}/{name}")

    def test_inlet_outlet_is_zero_gradient_where_all_flows_out(self):
        def inlet_outlet(case):
            path = os.path.join(case, "0.orig", "U")
            text = read(path)
            text, n = re.subn(r"(outlet\s*\{\s*type\s+)zeroGradient;",
                              r"\1inletOutlet;\n        inletValue      uniform (0 0 0);\n"
                              r"        value           uniform (1 0 0);", text)
            self.assertEqual(n, 1)
            with open(path, "w") as f:
                f.write(text)

        # Not equal even for stock pisoFoam: inletOutlet fixesValue() (as mixed does),
        # which takes the outlet out of ddtCorr. The coupled runs must differ as stock's do
        with ofcase.workdir("scene-inlet-outlet") as tmp:
            diff = {}
            for v in ("vpm-h0.1", "stock-h0.1"):
                ref = self.scene_run(tmp, f"{v}-zeroGradient", variant=v)
                mixed = self.scene_run(tmp, f"{v}-inletOutlet", edit=inlet_outlet, variant=v)
                t = last_time(ref)
                a, b = vectors(ref, t, "U"), vectors(mixed, t, "U")
                diff[v] = max_difference(a, b)
            self.assertRegex(read(os.path.join(mixed.replace("stock", "vpm"), t, "Utilde")),
                             r"outlet\s*\{\s*type\s+mixed;")
            print(f"\n  inletOutlet - zeroGradient at t = {t}: coupled {diff['vpm-h0.1']:.3g}, "
                  f"stock {diff['stock-h0.1']:.3g}", end="")
            self.assertLess(diff["vpm-h0.1"], 1e-4 * max_magnitude(a))
            self.assertLess(diff["vpm-h0.1"], 3 * diff["stock-h0.1"] + 1e-9)


class InitialVortex(unittest.TestCase):
    """[initial] vortex on the convected-vortex scene (h = 0.1, Lamb-Oseen Gamma 0.5,
    r_c 0.1, free stream 1 m/s)."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("initial-vortex")
        cls.tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(os.path.join(CASES, "convected-vortex"),
                                os.path.join(cls.tmp, "scene"))
        ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.5",
                   "--no-analyse", log="Allrun", timeout=300)
        cls.scene = os.path.join(case, "runs", "vpm-h0.1")

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def start(self, name, uniform_u, toml_edit=None, check=True):
        """A copy of the scene's run from its start, U uniform (1 0 0) if asked; the log."""
        run = os.path.join(self.tmp, name)
        shutil.copytree(self.scene, run)
        for t in ofcase.time_dirs(run, include_zero=False):
            shutil.rmtree(os.path.join(run, t))
        if uniform_u:
            path = os.path.join(run, "0", "U")
            text = read(path)
            text = re.sub(r"internalField\s+nonuniform[^;]*;", "internalField   uniform (1 0 0);",
                          text, flags=re.S)
            with open(path, "w") as f:
                f.write(text)
        if toml_edit:
            path = os.path.join(run, "constant", "vpmProperties.toml")
            text = toml_edit(read(path))
            with open(path, "w") as f:
                f.write(text)
        log = ofcase.run(run, "vpmPisoFoam", timeout=300, check=check)
        return run, read(log)

    def test_a_vortex_in_u_is_not_added_twice(self):
        text = read(os.path.join(self.scene, "log.vpmPisoFoam"))
        m = re.search(r"\[initial\] vortex = \"auto\": around the particles, U's circulation is "
                      r"\S+ m2/s against theirs \S+ \(ratio (\S+)\): the case's U holds", text)
        self.assertTrue(m, "auto found the vortex in U")
        self.assertAlmostEqual(float(m.group(1)), 1.0, delta=0.05)

    def test_a_vortex_on_a_uniform_flow_is_superposed(self):
        run, text = self.start("superposed", uniform_u=True)
        self.assertRegex(text, r"\(ratio -?0(\.0\d*)?(e-\d+)?\): the vortex is added")
        t = last_time(self.scene)
        a, b = vectors(self.scene, t, "U"), vectors(run, t, "U")
        uhat = max_magnitude(vectors(self.scene, t, "Uhat"))
        d = max_difference(a, b)
        print(f"\n  superposed on U = (1 0 0) - the scene's (vortex in U) at t = {t}: "
              f"{d:.3g} (max |Uhat| {uhat:.3g})", end="")
        # the two starts differ by the image vortices of the channel's slip walls, which
        # the scene's exact field holds and a free vortex added to a uniform flow does
        # not (their velocity at the vortex, ~Gamma/(8 pi H) = 0.02 at H = 2, and the
        # start's transient); a vortex cancelled (u~ = U - u^ on U = (1 0 0)) would
        # differ by all of u^
        self.assertGreater(uhat, 0.3)
        self.assertLess(d, 0.1 * uhat)

    def test_half_a_vortex_in_u_is_an_error_naming_the_key(self):
        run, text = self.start("ambiguous", uniform_u=False, check=False,
                               toml_edit=lambda s: re.sub(r"^gamma\s*=.*$", "gamma = 1.0", s,
                                                          flags=re.M))
        self.assertNotEqual(ofcase.last_returncode, 0)
        self.assertIn("cannot tell whether the case's initial U holds", text)
        self.assertIn('[initial] vortex = "superposed"', text)
        self.assertIn("vpmProperties.toml", text)

    def test_explicit_choice_is_logged(self):
        run, text = self.start("explicit", uniform_u=False,
                               toml_edit=lambda s: s + '\n[initial]\nvortex = "in-u"\n')
        self.assertIn('[initial] vortex = "in-u": the case\'s U holds', text)
        t = last_time(self.scene)
        for name in ("U", "Utilde"):
            self.assertEqual(read(os.path.join(self.scene, t, name)),
                             read(os.path.join(run, t, name)), name)


if __name__ == "__main__":
    unittest.main(verbosity=2)
