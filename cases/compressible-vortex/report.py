"""This scene's part of the project report (scripts/report.py; schema: docs/report.md).

The variants and their measures come from this case's results.csv and balances.csv,
written by ./analyse (which ./Allrun runs); when runs/ holds runs they do not cover, or that
are newer, ./analyse is run again over all of runs/ into a temporary folder (stdlib only,
seconds). The view is post/channel_vortex.py's, as for the incompressible scene.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")
sys.path.insert(0, os.environ.get("VPM_REPO") or os.path.join(HERE, "..", ".."))
from post import channel_vortex, particles, results  # noqa: E402

TITLE = "Compressible convected vortex (M = 0.5)"
DESCRIPTION = ("A homentropic Lamb-Oseen vortex (Γ = 3 U∞ r_c, r_c = 0.1 m, inviscid) carried at "
               "M = 0.5 for 50 core radii through a slip-wall channel; stock rhoPimpleFoam on "
               "uniform meshes of spacing h against vpmRhoPimpleFoam on the coarse one (h = r_c). "
               "Measures over the cells within r < 1 m of the analytic centre "
               "(`cases/compressible-vortex/README.md`).")
MEASURES = [
    dict(key="l2_error", label="L2 vorticity error", fmt="%.3f", better="lower"),
    dict(key="peak_ratio", label="peak vorticity ratio", fmt="%.3f", better="one"),
    dict(key="centre_error", label="centre error (m)", fmt="%.4f", better="lower"),
    dict(key="tdip_ratio", label="core T dip ratio", fmt="%.3f", better="one"),
    dict(key="mass_max", label="worst mass balance", fmt="%.1e", better="lower"),
]
PRIMARY = "l2_error"
FIELD = "vorticity"
FIELD_LABEL = "ω_z (1/s)"

_notes = []


def _analysed():
    """results.csv and balances.csv, or a fresh ./analyse over runs/ when they are stale."""
    return results.analysed(HERE, results.run_dirs(RUNS), ("results.csv", "balances.csv"),
                            notes=_notes)


def variants():
    del _notes[:]
    rows, bal = _analysed()
    mass = {r["variant"]: r["mass_max"] for r in bal}
    by = {}
    for r in rows:
        by.setdefault(r["variant"], []).append(r)
    t_rep = max(float(r["t"]) for r in rows)
    out = []
    for name, rs in by.items():
        at = {float(r["t"]): r for r in rs}
        t = t_rep if t_rep in at else max(at)
        if t != t_rep:
            _notes.append(f"{name} ends at t = {t:g} s, before the others (t = {t_rep:g} s).")
        r = at[t]
        kind = "stock" if name.startswith("stock") else "coupled"
        run = os.path.join(RUNS, name)
        label = "h = " + name.split("-h", 1)[-1]
        if kind == "coupled":
            # the run's particles, or, without the run on disk (the committed results
            # alone), the case's own constant/vpmProperties.toml, which Allrun copies
            sp = particles.lattice_spacing(run if os.path.isdir(run) else HERE)
            if sp:
                label += ", particles %g" % sp
        out.append(dict(name=name, kind=kind, cells=int(r["cells"]),
                        wall_s=float(r["wall_s"]) if r["wall_s"] else None, time=t,
                        case_dir=run if os.path.isdir(run) else None, label=label,
                        l2_error=float(r["l2_error"]), peak_ratio=float(r["peak_ratio"]),
                        centre_error=float(r["centre_error"]), tdip_ratio=float(r["tdip_ratio"]),
                        mass_max=float(mass[name]) if mass.get(name) else None))
    return out


def notes():
    return list(_notes) + ["core T dip ratio: (T∞ − min T) over the same for the exact "
                           "homentropic core at the same cells. Worst mass balance: the largest "
                           "per-step |change of mass − boundary flux|, relative to the mass that "
                           "entered in the step."]


def view(v):
    """1.4 m × 1.4 m around the exact vortex centre at the variant's time."""
    return channel_vortex.view(v["case_dir"] or HERE, v["time"])


def vortex(v, t):
    """Where the vortex is at time t: 1 m × 1 m (10 r_c) around its exact centre."""
    return channel_vortex.view(v["case_dir"] or HERE, t, half=0.5)


# The animation: the channel from the vortex's start (x = 0) to its end (x = 5 at t = 5)
ANIMATION_VIEW = (-0.8, 5.8, -1.1, 1.1)
