"""Bad input to the coupled solvers (issue 6, part 4): each must stop with a non-zero exit
and a message naming what and where, before any time directory is written.

- a malformed vpmProperties.toml (a missing bracket): file, line and column;
- an FMM tolerance out of range: the key, its line and column, and the valid range;
- NaN in an initial field (0/U): OpenFOAM's reader refuses the token, naming file and line;
- a field with a patch missing (0/p without the outlet): OpenFOAM names the patch;
- a 3D mesh (symmetry instead of empty front and back): the coupling names the
  mesh's solved directions (the particles are 2D, in the x-y plane);
- (unknown keys with the nearest valid one, unsupported velocity conditions: in
  test_convected_vortex.py; a seeding line outside the mesh: test_seeding.py.)
"""

import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

REPO = ofcase.REPO
CASE = os.path.join(REPO, "cases", "convected-vortex")


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = ofcase.workdir("bad-input")
        tmp = cls._tmp.__enter__()
        case = ofcase.copy_case(CASE, os.path.join(tmp, "convected-vortex"))
        ofcase.run(case, "./Allrun", "--only", "vpm-h0.1", "--end-time", "0.0333333333333333",
                   "--no-analyse", log="Allrun", timeout=300)
        cls.run_dir = os.path.join(case, "runs", "vpm-h0.1")
        cls.good = {}
        for rel in ("constant/vpmProperties.toml", "0/U", "0/p"):
            with open(os.path.join(cls.run_dir, rel)) as f:
                cls.good[rel] = f.read()

    @classmethod
    def tearDownClass(cls):
        cls._tmp.__exit__(None, None, None)

    def setUp(self):
        for rel, text in self.good.items():
            ofcase.write_file(self.run_dir, rel, text)
        for name in ofcase.time_dirs(self.run_dir, include_zero=False):
            ofcase.shutil.rmtree(os.path.join(self.run_dir, name))

    def fails(self, *expected):
        with self.assertRaises(ofcase.CommandFailed) as cm:
            ofcase.run(self.run_dir, "vpmPisoFoam", timeout=120)
        for text in expected:
            self.assertRegex(str(cm.exception), text)
        self.assertEqual(ofcase.time_dirs(self.run_dir, include_zero=False), [],
                         "a failed start must not write a time directory")

    def edit(self, rel, old, new, count=1):
        text = self.good[rel]
        self.assertIn(old, text)
        ofcase.write_file(self.run_dir, rel, text.replace(old, new, count))

    def test_malformed_toml(self):
        self.edit("constant/vpmProperties.toml", "[fmm]", "[fmm")
        self.fails(r"vpmProperties\.toml:\d+:\d+")

    def test_fmm_tolerance_out_of_range(self):
        text = self.good["constant/vpmProperties.toml"]
        line = re.search(r"^tol\s*=.*$", text, re.M)
        self.assertIsNotNone(line, "the case sets [fmm] tol")
        self.edit("constant/vpmProperties.toml", line.group(0), "tol = 2.0")
        n = text[:line.start()].count("\n") + 1
        self.fails(rf"vpmProperties\.toml:{n}:\d+", r"fmm\.tol", r"\[1e-15, 1\)")

    def test_nan_in_an_initial_field(self):
        text = self.good["0/U"]
        m = re.search(r"nonuniform List<vector>\s*\d+\s*\(\s*\(", text)
        self.assertIsNotNone(m)
        start = m.end() - 1
        end = text.index(")", start) + 1
        line = text[:start].count("\n") + 1
        ofcase.write_file(self.run_dir, "0/U", text[:start] + "(nan 0 0)" + text[end:])
        self.fails(r"found on line %d: word 'nan'" % line, r"0/U")

    def test_a_missing_patch(self):
        text = self.good["0/p"]
        m = re.search(r"\n\s*outlet\s*\{[^}]*\}", text)
        self.assertIsNotNone(m)
        ofcase.write_file(self.run_dir, "0/p", text[:m.start()] + text[m.end():])
        self.fails(r"outlet")

    def test_a_3d_mesh(self):
        # The same cells with symmetry instead of empty front and back patches: OpenFOAM
        # then solves in z too, which the 2D particles cannot couple to
        mesh = os.path.join(self.run_dir, "constant", "polyMesh")
        saved = mesh + ".2d"
        ofcase.shutil.copytree(mesh, saved)
        try:
            with open(os.path.join(mesh, "boundary")) as f:
                boundary = f.read()
            m = re.search(r"(frontAndBack\s*\{\s*type\s+)empty;\s*inGroups[^;]*;", boundary)
            self.assertIsNotNone(m, "the case's mesh has an empty frontAndBack patch")
            ofcase.write_file(self.run_dir, "constant/polyMesh/boundary",
                              boundary[:m.start()] + m.group(1) + "symmetry;"
                              + boundary[m.end():])
            for rel in ("0/U", "0/p"):
                self.edit(rel, "type            empty;", "type            symmetry;")
            self.fails(r"2D mesh in the x-y plane", r"solves in 3 directions")
        finally:
            ofcase.shutil.rmtree(mesh)
            ofcase.shutil.move(saved, mesh)


if __name__ == "__main__":
    unittest.main(verbosity=2)
