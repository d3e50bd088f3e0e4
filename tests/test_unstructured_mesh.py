"""The coupling on unstructured meshes (issue 21 part 1): gmsh triangles
(post/gmsh_mesh.py) of the convected vortex's domain, about the h = 0.1 grid's cell count.

The particles' face flux phi^ must be divergence-free face by face: the face centre's u^
(the midpoint rule) errs by (L/r_c)^2/24 of a face's flux in the core, and on triangles
these errors do not cancel between opposite faces as on a uniform lattice, so the pressure
put their divergence into u~ as vorticity: 2.4% of the peak after one step of a vortex at
rest, the convected vortex's L2 0.060 at t = 1 (0.088 at t = 5). The faces off a uniform
orthogonal lattice now take u^ at three Gauss points along their edge
(splitVelocity/faceFluxPoints.C); lattice faces keep the face centre, so the blockMesh
scenes are unchanged to the bit.

- A Lamb-Oseen vortex at rest in a closed slip box (exact answer u~ = 0 but for the walls'
  potential flow): the vorticity of u~ in the core after three steps, rms below 0.1% of
  the peak on triangles (0.9% with the face centres), and the log's face count (all faces
  three-point on triangles, none on the blockMesh grid).
- The convected vortex on triangles to t = 1 (30 steps at the scene's h/3 step): L2 within
  0.02 (0.011 measured; the blockMesh grid's 0.0087), peak within 3%, centre within 0.005,
  vorticity of u~ alone below 1% of the peak (4.0% with the face centres).
"""

import math
import os
import re
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
from post import channel_vortex, foam, gmsh_mesh  # noqa: E402

CONVECTED = os.path.join(REPO, "cases", "convected-vortex")
SIZE = 0.14  # ~4,900 triangles
DT = 0.1 / 3  # the h = 0.1 grid's step
PEAK = 0.5 / (math.pi * 0.1 ** 2)  # Lamb-Oseen Gamma 0.5, r_c 0.1

BOX_TOML = """[particles]
spacing = 0.03
overlap = 1.0
[fmm]
tol = 1e-4
[free_stream]
u = 0.0
[initial]
vortex = "superposed"
[[vortex]]
kind = "lamb-oseen"
x = 3.0
y = 0.0
gamma = 0.5
core_radius = 0.1
"""

GAUSS_FACES = re.compile(r"face flux by 3-point Gauss on (\d+) of (\d+) faces")


def triangle_case(dst):
    case = ofcase.copy_case(CONVECTED, dst)
    os.rename(os.path.join(case, "0.orig"), os.path.join(case, "0"))
    gmsh_mesh.make_case_mesh(case, SIZE, "tri", env=ofcase.of_env())
    ofcase.run(case, "postProcess", "-func", "writeCellCentres", "-time", "0")
    return case


def make_box(case):
    """The convected vortex's case made a closed slip box with the vortex at rest."""
    path = os.path.join(case, "0", "U")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"internalField\s+uniform\s*\([^)]*\)\s*;", "internalField   uniform (0 0 0);", text)
    for patch in ("inlet", "outlet"):
        text = re.sub(r"(%s\s*\{).*?(\n    \})" % patch, r"\1\n        type            slip;\2",
                      text, count=1, flags=re.S)
    ofcase.write_file(case, "0/U", text)
    path = os.path.join(case, "0", "p")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"(outlet\s*\{).*?(\n    \})", r"\1\n        type            zeroGradient;\2",
                  text, count=1, flags=re.S)
    ofcase.write_file(case, "0/p", text)
    path = os.path.join(case, "system", "fvSolution")
    with open(path) as f:
        text = f.read()
    ofcase.write_file(case, "system/fvSolution", text.replace(
        "nNonOrthogonalCorrectors 0;", "nNonOrthogonalCorrectors 0;\n    pRefCell 0;\n    pRefValue 0;"))
    ofcase.write_file(case, "constant/vpmProperties.toml", BOX_TOML)
    for key, value in (("application", "vpmPisoFoam"), ("deltaT", repr(DT)),
                       ("endTime", repr(3 * DT)), ("writeInterval", "3")):
        ofcase.set_entry(case, "system/controlDict", key, value)


def utilde_vorticity(case, time, centre):
    """The vorticity of u~ alone (vorticity - vorticityHat) over the exact peak; r from centre."""
    C = np.asarray(foam.cell_centres(case))[:, :2]
    w = np.asarray(foam.read_internal(os.path.join(case, time, "vorticity"), len(C)))[:, 2]
    wh = np.asarray(foam.read_internal(os.path.join(case, time, "vorticityHat"), len(C)))[:, 2]
    return (w - wh) / PEAK, np.hypot(C[:, 0] - centre[0], C[:, 1] - centre[1])


def gauss_faces(log_path):
    with open(log_path) as f:
        m = GAUSS_FACES.search(f.read())
    if not m:
        raise AssertionError(f"{log_path}: no face-flux line")
    return int(m.group(1)), int(m.group(2))


class VortexAtRestInABox(unittest.TestCase):
    def test_triangles_keep_u_tilde_irrotational(self):
        with ofcase.workdir("unstructured-box") as tmp:
            case = triangle_case(os.path.join(tmp, "tri"))
            make_box(case)
            log = ofcase.run(case, "vpmPisoFoam")
            n3, n = gauss_faces(log)
            self.assertEqual(n3, n, "every triangle face off a lattice")
            end = ofcase.time_dirs(case, include_zero=False)[-1]
            wt, r = utilde_vorticity(case, end, (3.0, 0.0))
            rms = float(np.sqrt(np.mean(wt[r < 0.3] ** 2)))
            print(f"\n  triangles ({len(r)} cells), vortex at rest, t = {end}: vorticity of u~ "
                  f"rms {rms:.2e} of the peak in r < 0.3, max {np.abs(wt).max():.2e}")
            self.assertLess(rms, 1e-3)
            self.assertLess(float(np.abs(wt).max()), 1e-2)

    def test_a_uniform_grid_keeps_the_face_centres(self):
        """On the blockMesh grid every face is on the lattice: the face centre, as before."""
        with ofcase.workdir("unstructured-grid") as tmp:
            case = ofcase.copy_case(CONVECTED, os.path.join(tmp, "grid"))
            os.rename(os.path.join(case, "0.orig"), os.path.join(case, "0"))
            for key, value in (("nx", "100"), ("ny", "40")):
                ofcase.set_entry(case, "system/blockMeshDict", key, value)
            ofcase.run(case, "blockMesh")
            make_box(case)
            ofcase.set_entry(case, "system/controlDict", "endTime", repr(DT))
            log = ofcase.run(case, "vpmPisoFoam")
            n3, n = gauss_faces(log)
            self.assertEqual(n3, 0)
            self.assertEqual(n, 100 * 39 + 99 * 40 + 2 * 40 + 2 * 100)


class ConvectedVortexOnTriangles(unittest.TestCase):
    def test_to_t_1(self):
        with ofcase.workdir("unstructured-convected") as tmp:
            case = triangle_case(os.path.join(tmp, "tri"))
            ofcase.run(case, os.path.join(case, "setupFields"), ".", "--end-time", "1")
            for key, value in (("application", "vpmPisoFoam"), ("deltaT", repr(DT)),
                               ("endTime", "1"), ("writeInterval", "30")):
                ofcase.set_entry(case, "system/controlDict", key, value)
            ofcase.run(case, "vpmPisoFoam")
            acc = channel_vortex.accuracy(case)
            row = [r for r in acc["rows"] if abs(r["t"] - 1) < 1e-6][0]
            print(f"\n  convected vortex on {acc['cells']} triangles, t = 1: L2 {row['l2']:.4f}, "
                  f"peak {row['peak']:.3f}, centre {row['centre']:.4f}, "
                  f"vorticity of u~ {row['wtilde']:.4f} of the peak")
            self.assertLessEqual(row["l2"], 0.02)
            self.assertLess(abs(row["peak"] - 1), 0.03)
            self.assertLessEqual(row["centre"], 0.005)
            self.assertLess(row["wtilde"], 0.01)


class MeshRobustnessScene(unittest.TestCase):
    def test_allrun_runs_every_mesh(self):
        """cases/mesh-robustness/Allrun, short: every mesh made, both solvers run, the
        analysis written (the scene's figures are from its full run, results.csv)."""
        scene = os.path.join(REPO, "cases", "mesh-robustness")
        with ofcase.workdir("mesh-robustness") as tmp:
            case = ofcase.copy_case(scene, os.path.join(tmp, "case"))
            for f in ("results.md", "results.csv", "report.csv", "runs.csv"):
                if os.path.exists(os.path.join(case, f)):
                    os.remove(os.path.join(case, f))
            args = []
            for v in ("stock-tri", "vpm-tri", "vpm-quad", "vpm-graded", "vpm-poly"):
                args += ["--only", v]
            ofcase.run(case, "./Allrun", *args, "--end-time", "0.2", log="Allrun", timeout=600)
            with open(os.path.join(case, "results.csv")) as f:
                rows = f.read().splitlines()[1:]
            variants = {r.split(",")[0] for r in rows}
            self.assertEqual(variants, {"stock-tri", "vpm-tri", "vpm-quad", "vpm-graded", "vpm-poly"})
            counts = {}
            for v in ("vpm-tri", "vpm-quad", "vpm-graded", "vpm-poly"):
                counts[v] = gauss_faces(os.path.join(case, "runs", v, "log.vpmPisoFoam"))
            print("\n  three-point faces: " + ", ".join(f"{v} {a} of {b}" for v, (a, b) in counts.items()))
            self.assertEqual(counts["vpm-tri"][0], counts["vpm-tri"][1])
            self.assertGreater(counts["vpm-quad"][0], 0)
            self.assertGreater(counts["vpm-poly"][0], 0)
            # its faces along y (neighbours 3.7% apart) off the lattice, along x (0.7%) on it
            self.assertGreater(counts["vpm-graded"][0], 0)
            self.assertLess(counts["vpm-graded"][0], counts["vpm-graded"][1])


if __name__ == "__main__":
    unittest.main()
