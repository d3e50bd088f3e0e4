"""The compressible convected vortex (cases/compressible-vortex: M = 0.5, a homentropic
Lamb-Oseen core, inviscid, h = r_c), short: stock rhoPimpleFoam and vpmRhoPimpleFoam on the
coarse mesh for 5 core radii (15 steps), fields written every step, through the case's own
Allrun and analyse.

The coupled run must hold the vortex: L2 vorticity error <= 0.03, peak >= 0.97 of the exact
field at the same cells, centre within 0.005, the core's temperature dip within 10% of the
exact one, vorticity of Utilde alone < 2% of the peak; stock on the same mesh must have lost
it. Conservation (the paper's Section II.C.2): the change of total mass and total energy in
the domain must balance the boundary fluxes every step to the level stock rhoPimpleFoam
reaches on the same case (within 3x of stock's worst step; both are set by the solver
tolerances). The long run (50 core radii) is ./Allrun in the case: see its README.
The same short run with PIMPLE { transonic yes; } (the phid path of the pressure
equation) must hold the vortex and conserve relative to stock on that path.
A restart from a written time reproduces the straight run to round-off.
"""

import csv
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(REPO, "cases", "compressible-vortex")


def rows(case, name):
    with open(os.path.join(case, name)) as f:
        return list(csv.DictReader(f))


def copy_case(tmp):
    """Copy the case into tmp; return the case and the text of its system/fvSchemes."""
    case = ofcase.copy_case(CASE, os.path.join(tmp, "compressible-vortex"))
    with open(os.path.join(case, "system", "fvSchemes")) as f:
        return case, f.read()


def copy_and_run_short(tmp, edit=None):
    """Copy the case into tmp, apply edit(case), run stock and coupled on h = r_c for 5 r_c with
    every step written; return the case and, at the last time, the coupled and stock rows
    of results.csv and the balances by variant."""
    case, _ = copy_case(tmp)
    if edit:
        edit(case)
    ofcase.run(case, "./Allrun", "--only", "stock-h0.1", "--only", "vpm-h0.1",
               "--distance", "0.5", "--every-step", log="Allrun", timeout=600)
    res = rows(case, "results.csv")
    tend = max(float(r["t"]) for r in res)
    last = {r["variant"]: r for r in res if float(r["t"]) == tend}
    bal = {r["variant"]: r for r in rows(case, "balances.csv")}
    return case, last["vpm-h0.1"], last["stock-h0.1"], bal


class CompressibleVortexShort(unittest.TestCase):
    def test_coupled_holds_the_vortex_and_conserves_like_stock(self):
        with ofcase.workdir("compressible-vortex") as tmp:
            case, vpm, stock, bal = copy_and_run_short(tmp)
            print(f"\n  5 r_c, h = r_c: coupled L2 {float(vpm['l2_error']):.4f}, peak "
                  f"{float(vpm['peak_ratio']):.3f}, centre {float(vpm['centre_error']):.4f}, "
                  f"T dip {float(vpm['tdip_ratio']):.3f}; stock L2 "
                  f"{float(stock['l2_error']):.3f}, peak {float(stock['peak_ratio']):.3f}, "
                  f"T dip {float(stock['tdip_ratio']):.3f}")
            for v in ("stock-h0.1", "vpm-h0.1"):
                print(f"  {v}: mass balance max {float(bal[v]['mass_max']):.2e}, energy "
                      f"balance max {float(bal[v]['energy_max']):.2e} (per step, relative "
                      "to what entered)")
            self.assertLessEqual(float(vpm["l2_error"]), 0.03)
            self.assertGreaterEqual(float(vpm["peak_ratio"]), 0.97)
            self.assertLessEqual(float(vpm["centre_error"]), 0.005)
            self.assertLess(abs(float(vpm["tdip_ratio"]) - 1), 0.10)
            self.assertLess(float(vpm["wtilde_ratio"]), 0.02)
            self.assertGreater(float(stock["l2_error"]), 10 * float(vpm["l2_error"]))
            self.assertLess(float(stock["peak_ratio"]), 0.6)
            for what in ("mass_max", "energy_max"):
                self.assertTrue(bal["stock-h0.1"][what] and bal["vpm-h0.1"][what],
                                f"{what}: no balance computed (fields not written every step?)")
                self.assertLessEqual(float(bal["vpm-h0.1"][what]),
                                     3 * float(bal["stock-h0.1"][what]), what)

            with open(os.path.join(case, "runs", "vpm-h0.1", "log.vpmRhoPimpleFoam")) as f:
                log = f.read()
            self.assertIn("splitVelocity: particles = ", log)
            for field in ("Utilde", "Uhat", "vorticity", "T", "rho"):
                self.assertTrue(os.path.isfile(os.path.join(
                    case, "runs", "vpm-h0.1", ofcase.time_dirs(
                        os.path.join(case, "runs", "vpm-h0.1"))[-1], field)), field)

    def test_transonic_path_holds_the_vortex_and_conserves_like_stock(self):
        """PIMPLE { transonic yes; }: the pressure equation convects p with phid, which
        must carry the hat flux (psi_f phi^) and the face force as the non-transonic
        phiHbyA does. Same scene and measures as above; the targets are relative to stock
        on the same mesh, since transonic's upwinded div(phid,p) smears the core's
        pressure dip in both solvers (measured T dip: coupled 0.80, stock 0.53)."""
        def transonic(case):
            ofcase.set_entry(case, "system/fvSolution", "transonic", "yes")
            with open(os.path.join(case, "system", "fvSolution")) as f:
                self.assertRegex(f.read(), r"PIMPLE\s*\{[^}]*\btransonic\s+yes;")
            schemes = os.path.join(case, "system", "fvSchemes")
            with open(schemes) as f:
                text = f.read()
            anchor = "    div(phi,K)      Gauss linear;\n"
            self.assertIn(anchor, text)
            with open(schemes, "w") as f:
                f.write(text.replace(anchor, anchor + "    div(phid,p)     Gauss limitedLinear 1;\n"))

        with ofcase.workdir("compressible-vortex-transonic") as tmp:
            case, vpm, stock, bal = copy_and_run_short(tmp, transonic)
            print(f"\n  transonic, 5 r_c: coupled L2 {float(vpm['l2_error']):.4f}, peak "
                  f"{float(vpm['peak_ratio']):.3f}, T dip {float(vpm['tdip_ratio']):.3f}; "
                  f"stock L2 {float(stock['l2_error']):.3f}, peak "
                  f"{float(stock['peak_ratio']):.3f}, T dip {float(stock['tdip_ratio']):.3f}")
            self.assertGreater(float(stock["l2_error"]), 10 * float(vpm["l2_error"]))
            self.assertGreaterEqual(float(vpm["peak_ratio"]), 0.97)
            self.assertLessEqual(float(vpm["centre_error"]), 0.005)
            self.assertLess(abs(float(vpm["tdip_ratio"]) - 1),
                            abs(float(stock["tdip_ratio"]) - 1))
            for what in ("mass_max", "energy_max"):
                self.assertTrue(bal["stock-h0.1"][what] and bal["vpm-h0.1"][what], what)
                self.assertLessEqual(float(bal["vpm-h0.1"][what]),
                                     3 * float(bal["stock-h0.1"][what]), what)


class ParticleDip(unittest.TestCase):
    def test_the_particles_dip_keeps_the_core_in_step(self):
        """The case interpolates rho and h with vpmDip: the core's dip from the particles,
        the scheme named after it for the rest (docs/coupling.md, "The core's thermodynamic
        dip"). Without it (the same schemes, the dip left to the mesh) the density and
        enthalpy dips lag the particles and the vortex falls behind. 10 r_c on h = r_c, the
        coupled solver with and without vpmDip: with it the L2 error must be under half,
        and the particles' Gamma-weighted centroid within 0.5 mm of the exact centre. The
        same in the e form (vpmDip e: e^ = p h^/(rho c^2)): under 0.6 of the L2 without
        (measured 0.009 against 0.021), and a smaller lag."""
        def run(tmp, dip, energy="h"):
            case, text = copy_case(tmp)
            schemes = os.path.join(case, "system", "fvSchemes")
            self.assertEqual((text.count("vpmDip rho "), text.count("vpmDip h ")), (1, 1))
            if energy == "e":
                # The e form: e^ = p h^/(rho c^2), and the pressure work div(phiv,p)
                text = text.replace("    div(phi,h)      Gauss vpmDip h limitedLinear 1;",
                                    "    div(phi,e)      Gauss vpmDip e limitedLinear 1;\n"
                                    "    div(phiv,p)     Gauss linear;")
                self.assertIn("vpmDip e ", text)
                for name, old, new in (("constant/thermophysicalProperties", "sensibleEnthalpy",
                                        "sensibleInternalEnergy"),
                                       ("system/fvSolution", '"(U|Utilde|h).*"', '"(U|Utilde|e).*"')):
                    path = os.path.join(case, name)
                    with open(path) as f:
                        t = f.read()
                    self.assertIn(old, t)
                    with open(path, "w") as f:
                        f.write(t.replace(old, new))
            if not dip:
                text = text.replace("vpmDip rho ", "").replace("vpmDip h ", "").replace("vpmDip e ", "")
            with open(schemes, "w") as f:
                f.write(text)
            ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--distance", "1.0",
                       log="Allrun", timeout=600)
            res = rows(case, "results.csv")
            tend = max(float(r["t"]) for r in res)
            last = [r for r in res if float(r["t"]) == tend][0]
            run_dir = os.path.join(case, "runs", "vpm-h0.1")
            name = ofcase.time_dirs(run_dir)[-1]
            parts = ofcase.particles.at(run_dir, name)
            P = list(zip(parts["x"].tolist(), parts["gamma"].tolist(),
                         parts.get("h_dip", 0.0 * parts["x"]).tolist()))
            if dip:
                # a uniform mesh: the particles' face values on every internal face
                with open(os.path.join(run_dir, "log.vpmRhoPimpleFoam")) as f:
                    log = f.read()
                for field in ("rho", energy):
                    m = re.search(r"vpmDip " + field + r": the particles' face values on "
                                  r"(\d+) of (\d+) internal faces", log)
                    self.assertIsNotNone(m, f"vpmDip {field}: no report of its faces")
                    self.assertEqual(m.group(1), m.group(2), f"vpmDip {field} on a uniform mesh")
            g = sum(p[1] for p in P)
            lag = sum(p[0] * p[1] for p in P) / g - 173.7 * float(name)
            return float(last["l2_error"]), lag, any(p[2] != 0.0 for p in P)

        with ofcase.workdir("compressible-vortex-dip") as tmp:
            l2_dip, lag_dip, carried = run(os.path.join(tmp, "with"), True)
            l2_mesh, lag_mesh, _ = run(os.path.join(tmp, "without"), False)
            l2_e_dip, lag_e_dip, _ = run(os.path.join(tmp, "e-with"), True, "e")
            l2_e_mesh, lag_e_mesh, _ = run(os.path.join(tmp, "e-without"), False, "e")
        print(f"\n  10 r_c, h = r_c: L2 {l2_dip:.4f} with vpmDip, {l2_mesh:.4f} without; "
              f"particles {1000 * lag_dip:+.2f} mm and {1000 * lag_mesh:+.2f} mm from the exact centre"
              f"\n  the e form: L2 {l2_e_dip:.4f} and {l2_e_mesh:.4f}; particles "
              f"{1000 * lag_e_dip:+.2f} mm and {1000 * lag_e_mesh:+.2f} mm")
        self.assertTrue(carried, "the written particles carry no h_dip")
        self.assertLess(l2_dip, 0.5 * l2_mesh)
        self.assertLess(abs(lag_dip), 5e-4)
        self.assertLess(l2_e_dip, 0.6 * l2_e_mesh)
        self.assertLess(abs(lag_e_dip), abs(lag_e_mesh))


    def test_an_unknown_dip_field_stops_the_run_naming_it(self):
        """vpmDip takes rho, h or e: another word stops the solver at the scheme's
        construction, naming the word and the file, before any time is written."""
        with ofcase.workdir("compressible-vortex-dip-bad") as tmp:
            case, text = copy_case(tmp)
            schemes = os.path.join(case, "system", "fvSchemes")
            with open(schemes, "w") as f:
                f.write(text.replace("vpmDip h ", "vpmDip T "))
            with self.assertRaises(ofcase.CommandFailed):
                ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--distance", "0.1",
                           "--no-analyse", log="Allrun", timeout=300)
            run_dir = os.path.join(case, "runs", "vpm-h0.1")
            with open(os.path.join(run_dir, "log.vpmRhoPimpleFoam")) as f:
                log = f.read()
            self.assertIn("vpmDip: unknown field 'T'", log)
            self.assertRegex(log, r"fvSchemes")
            self.assertEqual(ofcase.time_dirs(run_dir, include_zero=False), [])


class Restart(unittest.TestCase):
    def restart_drift(self, case, variant, solver):
        """Run 30 steps straight through, writing at step 15 with 17 digits (values and
        time names); restart a copy from step 15; return max |straight - restarted| /
        max |straight| at step 30 for U, T, p, rho."""
        ofcase.run(case, "./Allrun", "--only", variant, "--distance", "1.0", "--no-analyse",
                   log=f"Allrun.{variant}", timeout=300)
        straight = os.path.join(case, "runs", variant)
        for t in ofcase.time_dirs(straight, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(straight, t))
        for key, value in (("writePrecision", "17"), ("timePrecision", "17"),
                           ("writeInterval", "15"), ("startFrom", "latestTime")):
            ofcase.set_entry(straight, "system/controlDict", key, value)
        ofcase.run(straight, solver, log=solver, timeout=300)
        mid, last = ofcase.time_dirs(straight, include_zero=False)
        restarted = ofcase.copy_case(straight, os.path.join(case, "runs", variant + "-restarted"))
        ofcase.shutil.rmtree(os.path.join(restarted, last))
        log = ofcase.run(restarted, solver, log=solver + ".restart", timeout=300)
        n = ofcase.n_cells(straight)
        drift = {}
        for field in ("U", "T", "p", "rho"):
            a = ofcase.read_field(os.path.join(straight, last, field), n).internal
            b = ofcase.read_field(os.path.join(restarted, last, field), n).internal
            if isinstance(a[0], (tuple, list)):
                a = [x for v in a for x in v]
                b = [x for v in b for x in v]
            drift[field] = max(abs(x - y) for x, y in zip(a, b)) / max(abs(x) for x in a)
        with open(log) as f:
            return drift, f.read()

    def test_restart_reproduces_the_uninterrupted_run(self):
        """vpmRhoPimpleFoam writes he, K and dpdt with their old times besides Utilde,
        phiTilde (and _0), the particles and vpmState.toml, and reads them back: a restart
        at step 15 of 30 must give U, T, p, rho at step 30 to round-off (<= 1e-12 of their
        maximum; measured 5e-15). Stock rhoPimpleFoam, which rebuilds he from T and K from
        U without old times, drifts by ~1e-4 on the same case (printed for comparison)."""
        with ofcase.workdir("compressible-vortex-restart") as tmp:
            case, _ = copy_case(tmp)
            stock, _ = self.restart_drift(case, "stock-h0.1", "rhoPimpleFoam")
            vpm, log = self.restart_drift(case, "vpm-h0.1", "vpmRhoPimpleFoam")
            for field in vpm:
                print(f"\n  restart at step 15, step 30: max |{field} straight - restarted|/max:"
                      f" coupled {vpm[field]:.1e}, stock {stock[field]:.1e}", end="")
            for what in ("particles read from", "Utilde and phiTilde read from",
                         "h and its old time read from", "K and its old time read from",
                         "dpdt read from"):
                self.assertIn(what, log)
            for field, d in vpm.items():
                self.assertLessEqual(d, 1e-12, field)


if __name__ == "__main__":
    unittest.main(verbosity=2)
