"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their error measures come from this case's own analysis, results.csv
(written by ./analyse, which ./Allrun runs). If runs/ holds runs that results.csv does
not cover, or that are newer than it (e.g. after `./Allrun --only ...`, whose analysis
covers only the variants it ran), ./analyse is run again over all of runs/ into a
temporary folder and that table is used; this folder's results.csv is left as it is.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")
sys.path.insert(0, os.environ.get("VPM_REPO") or os.path.join(HERE, "..", ".."))
from post import channel_vortex, particles, results  # noqa: E402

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


def _run_dirs():
    return results.run_dirs(RUNS, lambda name, d: os.path.isfile(os.path.join(d, "system", "controlDict")))


def _rows():
    """results.csv's rows, or those of a fresh ./analyse over runs/ when it is stale."""
    return results.analysed(HERE, _run_dirs(), analyse_args=["--no-plot"], notes=_notes)[0]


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
        if kind == "coupled":
            # the run's particles, or, without the run on disk (the committed results
            # alone), the case's own constant/vpmProperties.toml, which Allrun copies
            sp = particles.lattice_spacing(run if os.path.isdir(run) else HERE)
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
    return channel_vortex.view(v["case_dir"] or HERE, v["time"])


def vortex(v, t):
    """Where the vortex is at time t: 1 × 1 (10 r_c) around its exact centre."""
    return channel_vortex.view(v["case_dir"] or HERE, t, half=0.5)


# The animation: the channel from the vortex's start (x = 0) to its end (x = 5 at t = 5)
ANIMATION_VIEW = (-0.8, 5.8, -1.1, 1.1)
