"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their measures come from this case's results.csv, written by ./analyse
(which ./Allrun runs). When runs/ holds runs that results.csv does not cover, or that are
newer than it, ./analyse is run again over all of runs/ into a temporary folder (seconds)
and the report says so; this folder's results.csv is left alone.

Primary error: the loss of the peak total vorticity 3 c downstream of the seeding line
against the vortex's own initial peak, |1 - peak3c / (Gamma/(pi r_c^2))|. The issue's
measure, the peak against stock on the fine mesh, is in the table too, but it is zero for
the stock fine run itself and so cannot be the log-log curve's error; the vortex's own
peak is an absolute reference (nu = 1e-5 spreads the core by 2% in r_c^2 over the run).
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")
sys.path.insert(0, os.environ.get("VPM_REPO") or os.path.join(HERE, "..", ".."))
from post import results  # noqa: E402

TITLE = "NACA 0021 with a passing vortex, seeded onto particles (incompressible)"
DESCRIPTION = ("A Lamb-Oseen vortex (Γ = 0.2 m²/s, r_c = 0.1 c) put into the initial field "
               "0.6 c upstream of a NACA 0021 at zero incidence (slip wall, U∞ = 1, "
               "ν = 1e-5) passes 3.4 core radii below it; stock pisoFoam on a coarse and a "
               "fine H-grid, vpmPisoFoam on the coarse one seeding particles on a line "
               "0.3 c behind the trailing edge (β = 0.5, every step, conditional; and every "
               "other step with particles twice as far apart, vpm-coarse-every2). Peak "
               "total |ω_z| 3 c downstream of the line (`cases/naca0021-seeding/README.md`).")
MEASURES = [
    dict(key="peak_loss", label="peak 3c loss vs the initial peak", fmt="%.3f", better="lower"),
    dict(key="peak_vs_fine", label="peak 3c / stock fine", fmt="%.3f", better="one"),
    dict(key="circ_drift", label="circulation drift through seeding", fmt="%.1e", better="lower"),
]
PRIMARY = "peak_loss"
FIELD = "vorticity"
FIELD_LABEL = "ω_z (1/s)"

_notes = []


def _rows():
    """results.csv's rows (not the test mesh's), or a fresh ./analyse's when it is stale."""
    runs = results.run_dirs(RUNS, lambda name, d: os.path.isfile(os.path.join(d, "vortex.json"))
                            and not name.endswith("-test"))
    return [r for r in results.analysed(HERE, runs, analyse_args=["--no-pictures"],
                                        notes=_notes)[0]
            if not r["variant"].endswith("-test")]


def _num(r, k):
    return float(r[k]) if r.get(k) not in (None, "") else None


def variants():
    del _notes[:]
    out = []
    for r in _rows():
        name = r["variant"]
        run = os.path.join(RUNS, name)
        peak, peak0 = _num(r, "peak3c_max"), _num(r, "peak0")
        vs = _num(r, "peak3c_vs_fine")
        out.append(dict(
            name=name, kind=r["kind"], cells=int(r["cells"]), wall_s=_num(r, "wall_s"),
            time=_num(r, "peak3c_t"), case_dir=run if os.path.isdir(run) else None,
            label="%s mesh" % r["mesh"] + (
                ", seeding every %s steps" % name.split("-every")[1] if "-every" in name else ""),
            peak_loss=abs(1.0 - peak / peak0) if peak is not None and peak0 else None,
            peak_vs_fine=None if vs is None else 1.0 + vs,
            circ_drift=_num(r, "circ_drift_seeding")))
    return out


def notes():
    return list(_notes) + [
        "Each variant is drawn at the written time of its largest peak in the window "
        "x ∈ [3.8, 4.8] (every 0.25 s). Circulation drift: mesh plus particles over "
        "x ∈ [-2, 7], y ∈ [-2, -0.2], its largest change from the last written time before "
        "the coupled run's first seeding (1.5 s) to the first after its last (2.25 s), "
        "relative, the same interval for every run."]


def view(v):
    """2 c × 1.3 c around the vortex (vortex()) at the variant's time: each variant is drawn
    at the time of its largest peak in the measurement window x in [3.8, 4.8]."""
    xmin, xmax, _, _ = vortex(v, v["time"] or 0.0)
    x = 0.5 * (xmin + xmax)
    return (x - 1.0, x + 1.0, -1.1, 0.2)


def vortex(v, t):
    """Where the vortex is at time t: 1.2 c wide around x = x0 + U t (x0 from the run's
    vortex.json, -0.6 without one; it moves at about U = 1), below y = -0.25, clear of the
    airfoil's surface vorticity and wake (y > -0.2)."""
    x0 = -0.6
    path = os.path.join(v["case_dir"] or "", "vortex.json")
    if os.path.isfile(path):
        with open(path) as f:
            x0 = float(json.load(f)["x0"])
    x = x0 + t
    return (x - 0.6, x + 0.6, -1.2, -0.25)


# The animation: from the vortex's start, under the airfoil, past the seeding line (x = 1.3)
# to the measurement window
ANIMATION_VIEW = (-1.0, 5.2, -1.1, 0.5)
