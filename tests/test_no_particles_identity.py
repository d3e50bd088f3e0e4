"""With no particles, vpmPisoFoam must reproduce stock pisoFoam bit for bit.

Debian's pisoFoam RAS cavity tutorial (k-epsilon), shortened to END_TIME, is run with stock
`pisoFoam` and with `vpmPisoFoam` on two copies of the same meshed case; every file the
stock solver writes (U, p, phi, k, epsilon, nut, uniform/time, ...) must be byte-identical.
The coupled solver may write extra fields (EXTRA_FIELDS) and anything under a time's
uniform/ folder; those are listed, not compared. Variants: (a) no
constant/vpmProperties.toml, (b) a vpmProperties.toml that seeds no particles, (c) (b) on
2 MPI ranks (decomposePar simple, mpirun --oversubscribe, reconstructPar), (d) stock
rhoPimpleFoam against vpmRhoPimpleFoam on rhoPimpleFoam's RAS cavity.
"""

import os
import shutil
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ofcase  # noqa: E402

CAVITY = ofcase.tutorial("incompressible", "pisoFoam", "RAS", "cavity")
RHO_CAVITY = ofcase.tutorial("compressible", "rhoPimpleFoam", "RAS", "cavity")
RHO_END_TIME = "0.3"    # 30 steps of 0.01 s, written every 0.1 s
END_TIME = "3"          # 600 steps of 0.005 s, written every 0.5 s: ~2 s per run
TIMEOUT = 180
# Fields the coupled solver may write that stock pisoFoam does not.
EXTRA_FIELDS = {"Utilde", "Uhat", "vorticity", "vorticityHat"}
NO_PARTICLES_TOML = "[particles]\nspacing = 0.01\n"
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
    n           (2 1 1);
}
"""


def is_log(rel):
    return os.path.basename(rel).startswith("log.")


def allowed_extra(rel):
    parts = rel.split(os.sep)
    if parts[0].startswith("processor"):
        parts = parts[1:]
    if len(parts) < 2:
        return False
    try:
        float(parts[0])
    except ValueError:
        return False
    return parts[1] == "uniform" or (len(parts) == 2 and parts[1] in EXTRA_FIELDS)


class NoParticlesIdentity(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.isdir(CAVITY):
            raise AssertionError(f"{CAVITY} not found: install the Debian package "
                                 "openfoam-examples (scripts/install-openfoam.sh)")
        path = ofcase.of_env()["PATH"]
        if not shutil.which("vpmPisoFoam", path=path):
            raise AssertionError("vpmPisoFoam not on PATH: run scripts/build-openfoam.sh")

    def run_pair(self, name, toml=None, parallel=False, tutorial=CAVITY, stock="pisoFoam",
                 coupled="vpmPisoFoam", end_time=END_TIME):
        t0 = time.time()
        with ofcase.workdir(f"identity-{name}") as d:
            base = ofcase.copy_case(tutorial, os.path.join(d, "base"))
            ofcase.set_entry(base, "system/controlDict", "endTime", end_time)
            if toml is not None:
                ofcase.write_file(base, "constant/vpmProperties.toml", toml)
            ofcase.run(base, "blockMesh", timeout=TIMEOUT)
            if parallel:
                ofcase.write_file(base, "system/decomposeParDict", DECOMPOSE_PAR_DICT)
                ofcase.run(base, "decomposePar", timeout=TIMEOUT)
            cases = {}
            for solver in (stock, coupled):
                case = os.path.join(d, solver)
                shutil.copytree(base, case)
                if parallel:
                    log = ofcase.run(case, "mpirun", "-np", "2", "--oversubscribe", solver,
                                     "-parallel", timeout=TIMEOUT)
                    ofcase.run(case, "reconstructPar", timeout=TIMEOUT)
                else:
                    log = ofcase.run(case, solver, timeout=TIMEOUT)
                with open(log, errors="replace") as f:
                    text = f.read()
                self.assertIn("\nEnd\n", text, f"{solver} did not reach End ({log})")
                if parallel:
                    self.assertRegex(text, r"nProcs\s*:\s*2\b", f"{solver} did not run on 2 ranks")
                cases[solver] = case
            ref, vpm = cases[stock], cases[coupled]

            times = ofcase.time_dirs(ref, include_zero=False)
            self.assertEqual(times[-1:], [end_time], f"stock {stock} wrote times {times}")
            self.assertGreaterEqual(len(times), 2)
            missing, different, extra, allowed = ofcase.compare_trees(
                ref, vpm, skip=is_log, allowed_extra=allowed_extra)
            n = len(ofcase.list_files(ref, skip=is_log))
            if allowed:
                print(f"\n  [{name}] extra files of {coupled}, not compared: "
                      f"{', '.join(allowed)}", file=sys.stderr)
            problems = []
            if missing:
                problems.append(f"written by {stock}, not by {coupled}: " + ", ".join(missing))
            if extra:
                problems.append(f"unexpected files written by {coupled}: " + ", ".join(extra))
            for rel in different[:5]:
                problems.append(f"differs: {rel}, " + ofcase.first_difference(
                    os.path.join(ref, rel), os.path.join(vpm, rel)))
            if len(different) > 5:
                problems.append(f"... and {len(different) - 5} more differing files: "
                                + ", ".join(different[5:]))
            if problems:
                self.fail(f"[{name}] {coupled} is not identical to {stock} "
                          f"({len(different)} of {n} files differ):\n  " + "\n  ".join(problems))
            print(f"\n  [{name}] {n} files identical over times {' '.join(times)} "
                  f"({time.time() - t0:.1f} s)", file=sys.stderr)

    def test_a_no_vpm_properties(self):
        self.run_pair("a-no-toml")

    def test_b_toml_without_particles(self):
        self.run_pair("b-no-particles", toml=NO_PARTICLES_TOML)

    def test_c_parallel_two_ranks(self):
        self.run_pair("c-parallel", toml=NO_PARTICLES_TOML, parallel=True)

    def test_d_compressible_copy(self):
        """vpmRhoPimpleFoam is, for now, the unchanged copy of stock rhoPimpleFoam that the
        compressible coupling (issue 4) will be diffed against: this guards its build
        (flags, libraries, the Rust library linked in) and, later, its no-particle path."""
        path = ofcase.of_env()["PATH"]
        if not shutil.which("vpmRhoPimpleFoam", path=path):
            raise AssertionError("vpmRhoPimpleFoam not on PATH: run scripts/build-openfoam.sh")
        self.run_pair("d-rhoPimpleFoam", tutorial=RHO_CAVITY, stock="rhoPimpleFoam",
                      coupled="vpmRhoPimpleFoam", end_time=RHO_END_TIME)


if __name__ == "__main__":
    unittest.main(verbosity=2)
