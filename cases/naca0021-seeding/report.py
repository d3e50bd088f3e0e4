"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their measures come from this case's results.csv and timeseries.csv,
written by one ./analyse (which ./Allrun runs). When runs/ holds runs that results.csv
does not cover, or that are newer than it, ./analyse is run again over all of runs/ into a
temporary folder (seconds) and the report says so; this folder's tables are left alone.

Primary error: the loss of the peak total vorticity 3 c downstream of the seeding line
against the vortex's own initial peak, |1 - peak3c / (Gamma/(pi r_c^2))|, with peak3c taken
the same way for every run: the largest |omega_z| at the cell centres in the window over
the written times (timeseries.csv's peak3c_cells; the coupled run's `vorticity` at a cell
centre is curl Utilde + omega^ there). The coupled run's peak with its particle centres
(omega^ + the nearest cell's omega~) is in the table as a separate column: stock runs have
no such points, so it is not compared with them. The issue's measure, the peak against
stock on the fine mesh, is in the table too, but it is zero for the stock fine run itself
and so cannot be the log-log curve's error; the vortex's own peak is an absolute reference
(nu = 1e-5 spreads the core by 2% in r_c^2 over the run).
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
               "total |ω_z| 3 c downstream of the line, at the cell centres for every run "
               "(`cases/naca0021-seeding/README.md`).")
MEASURES = [
    dict(key="peak_loss", label="peak 3c loss at the cell centres vs the initial peak",
         fmt="%.3f", better="lower"),
    dict(key="peak_vs_fine", label="peak 3c at the cell centres / stock fine", fmt="%.3f",
         better="one"),
    dict(key="peak_particles_vs_fine",
         label="coupled: peak 3c with its particle centres / stock fine's at its cells",
         fmt="%.3f", better="one"),
    dict(key="circ_drift", label="circulation drift through seeding", fmt="%.1e", better="lower"),
]
PRIMARY = "peak_loss"
FIELD = "vorticity"
FIELD_LABEL = "ω_z (1/s)"

_notes = []


def _tables():
    """results.csv's and timeseries.csv's rows (not the test mesh's), from one ./analyse:
    the case's own, or a fresh one's when they are stale."""
    runs = results.run_dirs(RUNS, lambda name, d: os.path.isfile(os.path.join(d, "vortex.json"))
                            and not name.endswith("-test"))
    rows, series = results.analysed(HERE, runs, tables=("results.csv", "timeseries.csv"),
                                    analyse_args=["--no-pictures"], notes=_notes)
    keep = lambda r: not r["variant"].endswith("-test")  # noqa: E731
    return [r for r in rows if keep(r)], [r for r in series if keep(r)]


def _num(r, k):
    return float(r[k]) if r.get(k) not in (None, "") else None


def _cells_peak(series, name):
    """(the largest peak3c_cells over the written times, its time) of a variant."""
    best = max((r for r in series if r["variant"] == name),
               key=lambda r: float(r["peak3c_cells"]), default=None)
    return (None, None) if best is None else (float(best["peak3c_cells"]), float(best["t"]))


def variants():
    del _notes[:]
    rows, series = _tables()
    fine = _cells_peak(series, "stock-fine")[0]
    out = []
    for r in rows:
        name = r["variant"]
        run = os.path.join(RUNS, name)
        peak, t = _cells_peak(series, name)
        peak0 = _num(r, "peak0")
        particles = _num(r, "peak3c_max") if r["kind"] == "coupled" else None
        out.append(dict(
            name=name, kind=r["kind"], cells=int(r["cells"]), wall_s=_num(r, "wall_s"),
            time=t, case_dir=run if os.path.isdir(run) else None,
            label="%s mesh" % r["mesh"] + (
                ", seeding every %s steps" % name.split("-every")[1] if "-every" in name else ""),
            peak_loss=abs(1.0 - peak / peak0) if peak is not None and peak0 else None,
            peak_vs_fine=peak / fine if peak is not None and fine else None,
            peak_particles_vs_fine=particles / fine if particles is not None and fine else None,
            circ_drift=_num(r, "circ_drift_seeding")))
    return out


def notes():
    return list(_notes) + [
        "Peak 3c: the largest |ω_z| at the cell centres in the window x ∈ [3.8, 4.8], "
        "y ∈ [-1.2, -0.25] over the written times (every 0.25 s), the same measure for every "
        "run; each variant is drawn at the written time of that peak. The coupled runs' peak "
        "with their particle centres (ω̂ + the nearest cell's ω̃: the particles are not bound "
        "to the coarse cells, 0.3 c wide in x there) is its own column, against stock fine's "
        "at its cells; stock has no such points. Circulation drift: mesh plus particles over "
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
