"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their error measures come from this case's own analysis, results.csv
(written by ./analyse, which ./Allrun runs). If runs/ holds runs that results.csv does
not cover, or that are newer than it (e.g. after `./Allrun --only ...`, whose analysis
covers only the variants it ran), ./analyse is run again over all of runs/ into a
temporary folder and that table is used; this folder's results.csv is left as it is.
"""

import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")

TITLE = "Convected Lamb-Oseen vortex"
DESCRIPTION = ("A Lamb-Oseen vortex (Γ = 0.5, r_c = 0.1, ν = 1e-4) carried by the free stream "
               "(1, 0) for 50 core radii through a slip-wall channel; stock pisoFoam on uniform "
               "meshes of spacing h against vpmPisoFoam, the vortex on particles, on the coarse "
               "mesh. Measures over the cells within r < 1 of the analytic centre, against the "
               "exact vorticity at the same cells (`cases/convected-vortex/README.md`).")
MEASURES = [
    dict(key="l2_error", label="L2 vorticity error", fmt="%.3f", better="lower"),
    dict(key="peak_ratio", label="peak vorticity ratio", fmt="%.3f", better="one"),
    dict(key="centre_error", label="centre error", fmt="%.4f", better="lower"),
    dict(key="wtilde_ratio", label="max |ω̃| / peak", fmt="%.4f", better="lower"),
]
PRIMARY = "l2_error"
FIELD = "vorticity"
FIELD_LABEL = "ω_z"

_notes = []


class NoResults(Exception):
    pass


def _run_dirs():
    if not os.path.isdir(RUNS):
        return {}
    return {d: os.path.join(RUNS, d) for d in sorted(os.listdir(RUNS))
            if os.path.isfile(os.path.join(RUNS, d, "system", "controlDict"))
            and os.path.isfile(os.path.join(RUNS, d, "wallTime"))}


def _read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _rows():
    """results.csv's rows, or those of a fresh ./analyse over runs/ when it is stale."""
    res = os.path.join(HERE, "results.csv")
    runs = _run_dirs()
    rows = _read(res) if os.path.isfile(res) else []
    have = {r["variant"] for r in rows}
    missing = [n for n in runs if n not in have]
    newer = []
    if rows:
        t_res = os.path.getmtime(res)
        newer = [n for n, d in runs.items() if n in have
                 and os.path.getmtime(os.path.join(d, "wallTime")) > t_res]
    if not missing and not newer:
        if not rows:
            raise NoResults("no results.csv and no runs (run cases/convected-vortex/Allrun)")
        return rows
    with tempfile.TemporaryDirectory(prefix="vpm-report-cv-") as tmp:
        p = subprocess.run([sys.executable, os.path.join(HERE, "analyse"), "--out", tmp,
                            "--no-plot"] + list(runs.values()),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError("./analyse over runs/ failed:\n" + p.stdout[-2000:])
        new = _read(os.path.join(tmp, "results.csv"))
    why = []
    if missing:
        why.append("does not cover " + ", ".join(missing))
    if newer:
        why.append("is older than the runs of " + ", ".join(newer))
    _notes.append("This case's results.csv " + " and ".join(why) + " in runs/: the table "
                  "comes from `./analyse` rerun over every run in runs/.")
    return new


def _spacing(run):
    """The particles' lattice spacing of a coupled run (constant/vpmProperties.toml)."""
    p = os.path.join(run, "constant", "vpmProperties.toml")
    try:
        import tomllib
        with open(p, "rb") as f:
            return float(tomllib.load(f)["particles"]["spacing"])
    except Exception:
        return None


def variants():
    del _notes[:]
    rows = _rows()
    by = {}
    for r in rows:
        by.setdefault(r["variant"], []).append(r)
    # the latest time every variant has (t = 0 is the initial field, not a result)
    common = None
    for rs in by.values():
        ts = {float(r["t"]) for r in rs if float(r["t"]) > 0}
        common = ts if common is None else common & ts
    t_rep = max(common) if common else None
    if t_rep is None:
        _notes.append("The variants share no written time: each is shown at its last one.")
    ends = {max(float(r["t"]) for r in rs) for rs in by.values()}
    if len(ends) > 1:
        _notes.append("The runs end at different times (%s): wall times are for the whole "
                      "runs, the errors at t = %g." % (", ".join("%g" % t for t in sorted(ends)),
                                                        t_rep if t_rep is not None else float("nan")))
    out = []
    for name, rs in by.items():
        at = {float(r["t"]): r for r in rs}
        t = t_rep if t_rep is not None else max(at)
        r = at[t]
        kind = "stock" if name.startswith("stock") else "coupled"
        run = os.path.join(RUNS, name)
        label = "h = %g" % float(r["h"])
        if kind == "coupled" and os.path.isdir(run):
            sp = _spacing(run)
            if sp:
                label += ", particles %g" % sp
        wt = [float(x["wtilde_ratio"]) for x in rs if x.get("wtilde_ratio")]

        def num(k):
            return float(r[k]) if r.get(k) not in (None, "") else None
        out.append(dict(name=name, kind=kind, cells=int(r["cells"]), wall_s=num("wall_s"), time=t,
                        case_dir=run if os.path.isdir(run) else None, label=label,
                        l2_error=num("l2_error"), peak_ratio=num("peak_ratio"),
                        centre_error=num("centre_error"), wtilde_ratio=max(wt) if wt else None))
    return out


def notes():
    return list(_notes) + ["max |ω̃| / peak (coupled): the largest |vorticity| of Utilde alone "
                           "(vorticity − vorticityHat), anywhere and at any written time, over the "
                           "exact peak."]


def view(v):
    """1.4 × 1.4 around the exact vortex centre at the variant's time."""
    sys.path.insert(0, HERE)
    import scene
    xc, yc = scene.Exact(scene.load(v["case_dir"] or HERE)).centre(v["time"] or 0.0)
    return (xc - 0.7, xc + 0.7, yc - 0.7, yc + 0.7)
