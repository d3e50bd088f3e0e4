"""faceFits::cellForce, the cell-centred force of `splitPressureGradient gauss`
(openfoam-bridge/splitVelocity): a least-squares fit of the face force's line integrals
along the owner -> neighbour segments, which replaced fvc::reconstruct of the face force
when reconstruct amplified it 1e4-fold on the BVI airfoil's sliver cells.

Two claims, on the compressible convected vortex (cases/compressible-vortex, M = 0.5,
vpmRhoPimpleFoam, three steps, DebugSwitches { splitVelocity 1; } so that cellForce
writes vpmCellForce, vpmCellForceReconstruct (reconstructFlux of the same face force) and
rho a at the cell centres from the particles, vpmCellRhoA):

- on the uniform Cartesian mesh it IS fvc::reconstruct, to round-off, at every cell off
  the boundary (at a wall or an inlet the two differ by design: a face without a segment
  says nothing about the force, where reconstruct reads a zero normal force);
- on a mesh of parallelograms skewed by 27 degrees it stays an approximation of rho a at
  the cell centres (within 3 r_c of the vortex, below 25% of max |rho a|, at h = r_c/2),
  better than the reconstruction of the same face force, and the run holds the vortex
  (the particles move with faceFits::reconstructFlux of the mass flux: OpenFOAM's
  fvc::reconstruct, whose 2D inverse is decided from the first cell, was wrong at every
  other cell of this mesh and the particles left the vortex in one step).
"""

import math
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(REPO, "cases", "compressible-vortex")


def run_case(tmp, name, skew):
    """The compressible vortex, vpm-h0.05, six steps with every step written, gauss mode,
    cellForce's debug fields; skew: x shift of the top edge (m) over the height of 4 m."""
    root = os.path.join(tmp, name)
    os.makedirs(root)
    case = ofcase.copy_case(CASE, os.path.join(root, "compressible-vortex"))
    with open(os.path.join(case, "system", "fvSolution")) as f:
        text = f.read()
    text, n = re.subn(r"(\nPIMPLE\s*\{)", r"\1\n    splitPressureGradient gauss;", text, count=1)
    assert n == 1, "no PIMPLE dictionary in system/fvSolution"
    with open(os.path.join(case, "system", "fvSolution"), "w") as f:
        f.write(text)
    with open(os.path.join(case, "system", "controlDict"), "a") as f:
        f.write("\nDebugSwitches\n{\n    splitVelocity 1;\n}\n")
    if skew:
        bmd = os.path.join(case, "system", "blockMeshDict")
        with open(bmd) as f:
            text = f.read()
        # bottom edge moved by -skew/2, top by +skew/2: the vortex at (0, 0) stays 2 m
        # from the inlet
        for y, dx in (("-2", -skew / 2), ("2", skew / 2)):
            for x in ("8", "-2"):
                for z in ("-0.05", "0.05"):
                    old = "(%2s %2s %5s)" % (x, y, z)
                    assert old in text, old
                    text = text.replace(old, "(%g %s %s)" % (float(x) + dx, y, z))
        with open(bmd, "w") as f:
            f.write(text)
    ofcase.run(case, "./Allrun", "--only", "vpm-h0.05", "--distance", "0.1", "--every-step",
               "--no-analyse", log="Allrun", timeout=300)
    return os.path.join(case, "runs", "vpm-h0.05")


def boundary_cells(run):
    """Cells with a face on a non-empty patch (from constant/polyMesh)."""
    owner = ofcase.foam.owner(run).tolist()
    cells = set()
    for name, patch in ofcase.foam.boundary(run):
        if patch["type"] == "empty":
            continue
        start, n = int(patch["startFace"]), int(patch["nFaces"])
        cells.update(owner[i] for i in range(start, start + n))
    return cells


def fields(run):
    t = ofcase.time_dirs(run)[-1]
    d = os.path.join(run, t)
    for name in ("vpmCellForce", "vpmCellForceReconstruct", "vpmCellRhoA"):
        if not os.path.isfile(os.path.join(d, name)):
            raise AssertionError(f"{d}/{name} not written: did the debug switch work? "
                                 f"see {run}/log.vpmRhoPimpleFoam")
    F = ofcase.read_field(os.path.join(d, "vpmCellForce")).internal
    R = ofcase.read_field(os.path.join(d, "vpmCellForceReconstruct")).internal
    A = ofcase.read_field(os.path.join(d, "vpmCellRhoA")).internal
    return t, F, R, A


def mag(v):
    return math.hypot(v[0], v[1])


class CellForce(unittest.TestCase):
    def test_equals_reconstruct_on_orthogonal_cells(self):
        with ofcase.workdir("cell-force-uniform") as tmp:
            run = run_case(tmp, "uniform", skew=0)
            t, F, R, A = fields(run)
            edge = boundary_cells(run)
            scale = max(mag(a) for a in A)
            inner = [i for i in range(len(F)) if i not in edge]
            diff = max(mag((F[i][0] - R[i][0], F[i][1] - R[i][1])) for i in inner) / scale
            at_edge = max(mag((F[i][0] - R[i][0], F[i][1] - R[i][1])) for i in edge) / scale
            print(f"\n  uniform mesh, t = {t}: max |cellForce - reconstruct| / max |rho a| = "
                  f"{diff:.1e} over {len(inner)} inner cells ({at_edge:.1e} at the "
                  f"{len(edge)} boundary cells)")
            self.assertLess(diff, 1e-9)
            self.assertGreater(scale, 1e3)  # the vortex is there: rho a ~ 3e4 N/m3

    def test_approximates_rho_a_on_skewed_cells(self):
        with ofcase.workdir("cell-force-skewed") as tmp:
            run = run_case(tmp, "skewed", skew=2.0)   # parallelograms, 27 degrees
            t, F, R, A = fields(run)
            C = ofcase.cell_centres(run, "0")
            # the vortex region: r < 0.3 m (3 r_c) around the exact centre
            xc = 173.7 * float(t)
            core = [i for i, c in enumerate(C) if (c[0] - xc) ** 2 + c[1] ** 2 < 0.09]
            scale = max(mag(A[i]) for i in core)
            err_f = max(mag((F[i][0] - A[i][0], F[i][1] - A[i][1])) for i in core) / scale
            err_r = max(mag((R[i][0] - A[i][0], R[i][1] - A[i][1])) for i in core) / scale
            # the particles moved with reconstructFlux(phi~/rho_f): fvc::reconstruct made
            # it v ~ 8,600 m/s at every other cell of this mesh and they left the vortex
            U = ofcase.read_field(os.path.join(run, t, "U"), len(C)).internal
            du = max(math.hypot(u[0] - 173.7, u[1]) for u in U)
            print(f"\n  27-degree mesh, t = {t}, {len(core)} cells within 3 r_c: max |F - rho a| /"
                  f" max |rho a|: cellForce {err_f:.3f}, reconstruct {err_r:.3f}; max |U - U_inf| "
                  f"{du:.1f} m/s (u_theta,max 53)")
            self.assertLess(du, 70.0)
            self.assertLess(err_f, 0.25)
            self.assertLess(err_f, err_r)


if __name__ == "__main__":
    unittest.main(verbosity=2)
