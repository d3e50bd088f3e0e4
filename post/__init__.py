"""The project's Python toolkit: OpenFOAM files, particles, the scenes' shared physics,
meshes, pictures and the error-against-run-time report (scripts/report.py;
docs/report.md). The cases' scripts find it at the repository root ($VPM_REPO, else
two folders above the case) and run in <repo>/.venv (scripts/install-deps.sh post).

- ``post.foam``: OpenFOAM files (foamlib): time directories, fields, dictionaries, mesh.
- ``post.particles``: the particle files, their vorticity from the library
  (``vpm vorticity``), the ParaView series (meshio).
- ``post.channel_vortex``: the convected Lamb-Oseen vortex in the slip-wall channel (exact
  solution, initial and inlet fields, accuracy measures).
- ``post.homentropic``: the homentropic core of a compressible vortex (T, p).
- ``post.hgrid``: the airfoil scenes' structured H-grid (blockMeshDict).
- ``post.scenes``: finds the scenes under cases/ and loads what each provides (its
  ``report.py`` module or its ``report.csv``) into one schema.
- ``post.results``: a scene's analysed tables, rerun over runs/ when stale.
- ``post.curve``: where a coupled point lies against the stock error-versus-time curve
  (Python stdlib only, so the tests can import it without the virtual environment).
- ``post.plot``: the log-log error-versus-wall-time plot (matplotlib).
- ``post.render``: the vorticity pictures and the animation (pyvista, matplotlib).
- ``post.markdown``: the scene's section of REPORT.md.
"""

import importlib.util
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV_PYTHON = os.path.join(REPO, ".venv", "bin", "python")


def require_venv(modules=("numpy", "foamlib")):
    """Restart the running script with <repo>/.venv/bin/python when one of `modules` is not
    importable here and that Python exists (a case script started by hand with the
    system's python3); exit with a hint when it does not."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if not missing:
        return
    here = os.path.realpath(sys.prefix) == os.path.realpath(os.path.join(REPO, ".venv"))
    if os.path.isfile(VENV_PYTHON) and not here:
        os.execv(VENV_PYTHON, [VENV_PYTHON, os.path.abspath(sys.argv[0])] + sys.argv[1:])
    sys.exit(f"{os.path.basename(sys.argv[0])}: {', '.join(missing)} not importable; run "
             f"scripts/install-deps.sh post (it makes {os.path.join(REPO, '.venv')})")
