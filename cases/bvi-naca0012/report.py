"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their measures come from this case's results.csv, written by ./analyse
(which ./Allrun runs). When runs/ holds runs that results.csv does not cover, or that are
newer, ./analyse is run again over all of runs/ into a temporary folder (no pictures,
seconds) and that table is used, as ../compressible-vortex/report.py does.

Primary error: the lift error against stock rhoPimpleFoam on the fine mesh, max |ΔC_l −
ΔC_l(stock fine)| for the vortex at X_v in [−2, 2] chords. Stock fine is the reference
(its error is not plotted). A run that stopped before X_v = 2 has no lift error.
"""

import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")
sys.path.insert(0, os.environ.get("VPM_REPO") or os.path.join(HERE, "..", ".."))
from post import results  # noqa: E402
from post.scenes import NoResults  # noqa: E402
U = 272.25

TITLE = "Blade-vortex interaction, NACA 0012, M 0.8"
DESCRIPTION = ("A Scully vortex (Γ/(U∞c) = −0.2, r_c = 0.05c) carried at M∞ = 0.8 from 5c "
               "upstream, 0.26c below the chord line, past a NACA 0012 at zero incidence "
               "(Euler; `--rans`: Re 3.6e6, Spalart–Allmaras). Stock rhoPimpleFoam on a coarse, "
               "a medium and a fine H-grid (refined along the vortex path) against vpmRhoPimpleFoam, the "
               "vortex on particles, on the coarse one at stock's time step and at half of it. Lift error against stock fine for the "
               "vortex between 2c upstream and 2c downstream of the leading edge "
               "(`cases/bvi-naca0012/README.md`).")
MEASURES = [
    dict(key="lift_error", label="lift error vs stock fine (max abs ΔC_l diff.)", fmt="%.4f", better="lower"),
    dict(key="peak_dcl", label="peak ΔC_l (X_v in [−2, 2])", fmt="%.4f", better="one"),
    dict(key="peak_ratio", label="peak ΔC_l / fine", fmt="%.3f", better="one"),
]
PRIMARY = "lift_error"
FIELD = "vorticity"
FIELD_LABEL = "ω_z (1/s)"

_notes = []


def _rows():
    """results.csv's rows, or those of a fresh ./analyse over runs/ when it is stale."""
    runs = results.run_dirs(RUNS, lambda name, d: not name.startswith(("precursor-", "mesh-")))
    return results.analysed(HERE, runs, analyse_args=["--no-pictures"], notes=_notes)[0]


def _start_x(run):
    """The vortex's start x0 of a run (its vortex.toml), -5 without one."""
    toml = os.path.join(run, "vortex.toml")
    if not os.path.isfile(toml):
        return -5.0
    with open(toml, "rb") as f:
        return float(tomllib.load(f)["vortex"][0]["x"])


def _f(r, k):
    v = r.get(k)
    return float(v) if v not in (None, "") else None


def variants():
    del _notes[:]
    out = []
    for r in _rows():
        name = r["variant"]
        if name.endswith("-test"):
            continue
        kind = "coupled" if "vpm-" in name else "stock"
        run = os.path.join(RUNS, name)
        x0 = _start_x(run)
        err = _f(r, "max_dcl_err")
        if r.get("complete") != "True":
            _notes.append("**%s stopped at X_v = %s** (did not run to completion); its lift "
                          "error is over the part of X_v in [−2, 2] it covered, its wall time "
                          "that of the part it ran." % (name, r.get("xv_end") or "?"))
            if err is None and kind == "coupled":
                err = _f(r, "max_dcl_err_partial")
        if kind == "coupled" and err is None:
            _notes.append("%s has no lift error (no stock fine run of its model): its peak "
                          "ΔC_l and wall time are in the table, not on the plot." % name)
        out.append(dict(name=name, kind=kind, cells=int(r["cells"]) if r.get("cells") else None,
                        wall_s=_f(r, "wall_s"), time=(0.0 - x0) / U,
                        case_dir=run if os.path.isdir(run) else None,
                        label=name.replace("rans-", "RANS ").replace("-", " "),
                        lift_error=err, peak_dcl=_f(r, "peak_dcl"),
                        peak_ratio=_f(r, "peak_ratio_to_fine")))
    if not out:
        raise NoResults("no BVI runs in results.csv")
    return out


def notes():
    return list(_notes) + ["ΔC_l = C_l: the meshes are symmetric about the chord line, and "
                           "the precursor without the vortex has |C_l| < 1e-4. Pictures at "
                           "X_v = 0 (the vortex under the leading edge)."]


def view(v):
    """1.4 c × 1.0 c around the vortex under the leading edge at X_v = 0 (the pictures'
    time), with the front half of the airfoil."""
    return (-0.7, 0.7, -0.75, 0.25)


def vortex(v, t):
    """Where the vortex is at time t: 3 r_c (0.15 c) either side of its nominal centre
    (x0 + U t, -0.26), up to y = -0.14, below the airfoil's surface vorticity."""
    x = _start_x(v["case_dir"] or "") + U * t
    return (x - 0.15, x + 0.15, -0.41, -0.14)


# The animation: the vortex's path from X_v = -5 past the airfoil to X_v = 2.5
ANIMATION_VIEW = (-5.5, 3.0, -1.0, 0.6)


def pictures(vs):
    names = [v["name"] for v in vs]
    want = [n for n in ("stock-coarse", "stock-fine", "vpm-coarse") if n in names]
    return want or names[:3]
