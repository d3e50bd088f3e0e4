"""OpenFOAM habits that must keep the coupling on (issue 22, part 1; issue 21, part 4).

- ``-case DIR`` from another working directory: both coupled solvers find
  DIR/constant/vpmProperties.toml and write the same fields as a run inside DIR (before the
  fix they looked for ./constant/vpmProperties.toml and ran as the stock solvers).
- The case's fvOptions on U act on the total velocity u = Utilde + Uhat of the equation the
  coupled solver solves (before, optionList skipped them: the equation's field is Utilde):
  - a source, vectorSemiImplicitSource Sp = -k everywhere: du/dt = -k u damps the
    vortex's circulation as exp(-k t) (Kelvin; the pressure gradient that keeps the
    channel's flux adds none), coupled and stock on the same mesh;
  - a correction, limitVelocity: max |U| of the coupled run stays at the limit although
    the vortex's own velocity, carried by the particles, would exceed it;
  - a source and a constraint (vectorSemiImplicitSource, vectorFixedValueConstraint at
    chosen points) with a vortex of negligible strength: coupled and stock agree to
    solver tolerance (incompressible: 1e-9 of the options' effect) or to the compressible
    coupling's own difference from stock on a disturbed flow (1.5e-4).
"""

import math
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
CASES = os.path.join(REPO, "cases")

FV_OPTIONS_HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    location    "system";
    object      fvOptions;
}
"""


def write_fv_options(case, body):
    ofcase.write_file(case, os.path.join("system", "fvOptions"), FV_OPTIONS_HEADER + body)


def set_vortex_gamma(case, gamma):
    path = os.path.join(case, "constant", "vpmProperties.toml")
    with open(path) as f:
        text = f.read()
    text, n = re.subn(r"^gamma\s*=\s*[-+0-9.eE]+", f"gamma = {gamma!r}", text, flags=re.M)
    assert n == 1, f"{path}: expected one vortex gamma"
    # setupFields writes this vortex into U, but one of negligible strength is below the
    # written precision of a flow at 174 m/s: [initial] vortex = "auto" cannot tell
    # whether U holds it (and stops saying so), so the test says
    text += '\n[initial]\nvortex = "in-u"\n'
    with open(path, "w") as f:
        f.write(text)


def last_time(run_dir):
    return ofcase.time_dirs(run_dir, include_zero=False)[-1]


def vectors(run_dir, time, name):
    return ofcase.read_field(os.path.join(run_dir, time, name), n=ofcase.n_cells(run_dir)).internal


def circulation(run_dir, time, centre, radius, area):
    """Sum of the z vorticity (the coupled solvers' total 'vorticity', stock's curl U)
    times the cell area over the cells whose centre is within radius of centre."""
    w = vectors(run_dir, time, "vorticity")
    c = ofcase.cell_centres(run_dir, time)
    return sum(wi[2] * area for wi, ci in zip(w, c)
               if math.hypot(ci[0] - centre[0], ci[1] - centre[1]) < radius)


def max_difference(a, b):
    return max(max(abs(x - y) for x, y in zip(u, v)) for u, v in zip(a, b))


class CaseOption(unittest.TestCase):
    """vpm...Foam -case DIR run from elsewhere gives the coupled result of a run in DIR."""

    def check(self, scene, variant, allrun_args, solver):
        with ofcase.workdir(f"case-option-{scene}") as tmp:
            case = ofcase.copy_case(os.path.join(CASES, scene), os.path.join(tmp, scene))
            ofcase.run(case, "./Allrun", "--only", variant, *allrun_args, "--no-analyse",
                       log="Allrun", timeout=300)
            here = os.path.join(case, "runs", variant)
            times = ofcase.time_dirs(here, include_zero=False)
            self.assertTrue(times, "the in-place run wrote no time")
            # the same start in a second folder, run with -case from the temporary root
            there = os.path.join(tmp, "elsewhere", "run")
            ofcase.shutil.copytree(here, there)
            for t in times:
                ofcase.shutil.rmtree(os.path.join(there, t))
            log = ofcase.run(tmp, solver, "-case", there, log=f"{solver}.case")
            with open(log) as f:
                text = f.read()
            self.assertNotIn("no vpmProperties.toml", text)
            self.assertRegex(text, r"splitVelocity: .*particles")
            self.assertEqual(ofcase.time_dirs(there, include_zero=False), times)
            for t in times:
                for name in ("U", "Utilde", "Uhat", "p"):
                    with open(os.path.join(here, t, name), "rb") as a, \
                            open(os.path.join(there, t, name), "rb") as b:
                        self.assertEqual(a.read(), b.read(), f"{t}/{name} differs under -case")

    def test_vpmPisoFoam(self):
        self.check("convected-vortex", "vpm-h0.1", ["--end-time", "0.1"], "vpmPisoFoam")

    def test_vpmRhoPimpleFoam(self):
        self.check("compressible-vortex", "vpm-h0.1", ["--distance", "0.2"],
                   "vpmRhoPimpleFoam")


class MomentumOptions(unittest.TestCase):
    """fvOptions on U in the coupled solvers (the convected vortex, h = 0.1, and the
    compressible vortex, h = r_c)."""

    def run_variants(self, tmp, scene, variants, allrun_args, options, gamma=None):
        case = ofcase.copy_case(os.path.join(CASES, scene), os.path.join(tmp, scene))
        write_fv_options(case, options)
        if gamma is not None:
            set_vortex_gamma(case, gamma)
        args = []
        for v in variants:
            args += ["--only", v]
        ofcase.run(case, "./Allrun", *args, *allrun_args, "--no-analyse", log="Allrun",
                   timeout=600)
        runs = {v: os.path.join(case, "runs", v) for v in variants}
        for v, d in runs.items():
            solver_log = [f for f in os.listdir(d) if f.startswith("log.") and "Foam" in f]
            with open(os.path.join(d, solver_log[0])) as f:
                text = f.read()
            self.assertFalse("but never used" in text,
                             f"{v}: an fvOption was not applied (OpenFOAM's warning in "
                             f"{solver_log[0]})")
        return runs

    def test_source_damps_the_total_vortex(self):
        # du/dt = -k u everywhere: the circulation within r < 1 of the vortex decays as
        # exp(-k t); ~0.1% of it diffuses out of the disc at nu = 1e-4 in 0.5 s
        k, t_end = 2.0, 0.5
        options = f"""
damping
{{
    type            vectorSemiImplicitSource;
    selectionMode   all;
    volumeMode      specific;
    injectionRateSuSp
    {{
        U           ((0 0 0) {-k});
    }}
}}
"""
        with ofcase.workdir("fvoptions-damping") as tmp:
            runs = self.run_variants(tmp, "convected-vortex", ["vpm-h0.1", "stock-h0.1"],
                                     ["--end-time", str(t_end)], options)
            expected = 0.5 * math.exp(-k * t_end)
            g = {v: circulation(d, last_time(d), (t_end, 0.0), 1.0, 0.01)
                 for v, d in runs.items()}
            print(f"\ncirculation within r < 1 at t = {t_end}: coupled {g['vpm-h0.1']:.5f}, "
                  f"stock {g['stock-h0.1']:.5f}, exp(-k t) Gamma_0 = {expected:.5f}")
            # PISO's splitting error is first order in the step with a source this stiff
            # (stock: 0.1705, 0.1776, 0.1809 at dt = h/3, h/6, h/12): the coupled run
            # must match stock on the same step, and both the decay; without the option
            # the coupled vortex would keep 0.5
            self.assertAlmostEqual(g["vpm-h0.1"] / g["stock-h0.1"], 1.0, delta=0.015)
            for v in runs:
                self.assertAlmostEqual(g[v] / expected, 1.0, delta=0.1, msg=v)

    def test_correction_limits_the_total_velocity(self):
        # the vortex adds ~0.51 to the free stream's 1 above its core
        limit = 1.3
        options = f"""
limitU
{{
    type            limitVelocity;
    selectionMode   all;
    max             {limit};
}}
"""
        with ofcase.workdir("fvoptions-limit") as tmp:
            runs = self.run_variants(tmp, "convected-vortex", ["vpm-h0.1"],
                                     ["--end-time", "0.2"], options)
            d = runs["vpm-h0.1"]
            t = last_time(d)
            u_max = max(math.hypot(u[0], u[1]) for u in vectors(d, t, "U"))
            ut_max = max(math.hypot(u[0], u[1]) for u in vectors(d, t, "Uhat"))
            print(f"\nmax |U| {u_max:.6f} (limit {limit}), max |Uhat| {ut_max:.3f}")
            self.assertGreater(ut_max, 0.4, "the particles carry the vortex")
            self.assertLessEqual(u_max, limit * (1 + 1e-9))

    def negligible_vortex_matches_stock(self, scene, variants, allrun_args, points, value,
                                        force, tol):
        options = f"""
push
{{
    type            vectorSemiImplicitSource;
    selectionMode   points;
    points          ({points[0]});
    volumeMode      specific;
    injectionRateSuSp
    {{
        U           ({force} 0);
    }}
}}

hold
{{
    type            vectorFixedValueConstraint;
    selectionMode   points;
    points          ({points[1]});
    fieldValues
    {{
        U           {value};
    }}
}}
"""
        with ofcase.workdir(f"fvoptions-{scene}") as tmp:
            runs = self.run_variants(tmp, scene, variants, allrun_args, options, gamma=1e-9)
            vpm, stock = (runs[v] for v in variants)
            t = last_time(stock)
            self.assertEqual(last_time(vpm), t)
            U_vpm, U_stock = vectors(vpm, t, "U"), vectors(stock, t, "U")
            U_free = vectors(stock, "0", "U")
            effect = max_difference(U_stock, U_free)
            diff = max_difference(U_vpm, U_stock)
            scale = max(math.hypot(u[0], u[1]) for u in U_stock)
            print(f"\n{scene}: the options change stock's U by up to {effect:.4g}; "
                  f"coupled - stock: {diff:.3g} (max |U| {scale:.4g})")
            self.assertGreater(effect, 0.05 * scale, "the options act on the stock run")
            self.assertLess(diff, tol * effect)

    def test_negligible_vortex_matches_stock_incompressible(self):
        self.negligible_vortex_matches_stock(
            "convected-vortex", ["vpm-h0.1", "stock-h0.1"], ["--end-time", "0.3"],
            ["(1.05 0.35 0)", "(2.05 -0.45 0)"], "(0.2 0.3 0)", "(0 3 0)", 1e-6)

    def test_negligible_vortex_matches_stock_compressible(self):
        # vpmRhoPimpleFoam is not stock rhoPimpleFoam on a disturbed flow even without
        # particles' strength or options: a start with one cell set to (150 30 0) gave
        # 5e-4 m/s of difference after 15 steps (1.7e-5 of the disturbance; its split
        # energy and pressure equations reduce to stock's only to round-off when u^ = 0
        # everywhere and the flow is uniform). With the options: 3.8e-3 (1.5e-4 of their
        # effect); dropped, they would differ by all of it
        self.negligible_vortex_matches_stock(
            "compressible-vortex", ["vpm-h0.1", "stock-h0.1"], ["--distance", "0.5"],
            ["(1.05 0.35 0)", "(2.05 -0.45 0)"], "(150 30 0)", "(0 5e4 0)", 1e-3)


if __name__ == "__main__":
    unittest.main()
