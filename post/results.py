"""A scene's analysed results for its part of the report (docs/report.md).

Each scene's ./analyse writes its tables (results.csv, and for some scenes more) into the
case folder. After `./Allrun --only V`, whose analysis covers only V, or after a run made
since, those tables no longer describe runs/: the report then reruns ./analyse over every
run in runs/ into a temporary folder and uses that, leaving the case's own tables alone,
and says so in a note.
"""

import csv
import os
import subprocess
import sys
import tempfile

from . import provenance
from .scenes import NoResults

# {case folder (absolute): runs.csv rows of the last rerun of its ./analyse}: the report
# takes the provenance of what it shows from there when analysed() had to rerun
RERUN_PROVENANCE = {}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_dirs(runs_dir, keep=lambda name, path: True):
    """{variant: folder} of the runs in runs_dir that finished (they have a wallTime)."""
    if not os.path.isdir(runs_dir):
        return {}
    return {d: os.path.join(runs_dir, d) for d in sorted(os.listdir(runs_dir))
            if os.path.isfile(os.path.join(runs_dir, d, "wallTime"))
            and keep(d, os.path.join(runs_dir, d))}


def analysed(case_dir, runs, tables=("results.csv",), analyse_args=(), notes=None):
    """The rows of each of `tables` (csv files ./analyse writes, the first one with a
    "variant" column), from the case folder when they cover every run in `runs`
    ({variant: folder}) and are newer than each run's wallTime, else from ./analyse rerun
    over all of `runs` (with `analyse_args`, e.g. no pictures) into a temporary folder.
    A note on the rerun is appended to `notes`. NoResults when there is neither."""
    own = [os.path.join(case_dir, t) for t in tables]
    rows = read_csv(own[0]) if all(os.path.isfile(p) for p in own) else []
    have = {r["variant"] for r in rows}
    missing = [n for n in runs if n not in have]
    newer = [n for n, d in runs.items() if n in have
             and os.path.getmtime(os.path.join(d, "wallTime")) > os.path.getmtime(own[0])]
    if not missing and not newer:
        if not rows:
            raise NoResults("no %s and no runs (run cases/%s/Allrun)"
                            % (tables[0], os.path.basename(os.path.normpath(case_dir))))
        return [rows] + [read_csv(p) for p in own[1:]]
    with tempfile.TemporaryDirectory(prefix="vpm-report-") as tmp:
        p = subprocess.run([sys.executable, os.path.join(case_dir, "analyse"), "--out", tmp]
                           + list(analyse_args) + list(runs.values()),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError("./analyse over runs/ failed:\n" + p.stdout[-2000:])
        fresh = [read_csv(os.path.join(tmp, t)) for t in tables]
        RERUN_PROVENANCE[os.path.abspath(case_dir)] = provenance.read(tmp)
    if notes is not None:
        why = []
        if missing:
            why.append("does not cover " + ", ".join(missing))
        if newer:
            why.append("is older than the runs of " + ", ".join(newer))
        notes.append("This case's %s %s in runs/: the table comes from `./analyse` rerun "
                     "over every run in runs/." % (tables[0], " and ".join(why)))
    return fresh
