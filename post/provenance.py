"""Which run made a scene's results: the Allrun command, its date and the commit.

cases/RunFunctions writes `runInfo` into every run folder when the solver has run
(`vpmRunSolver`): the Allrun's command line, the time the Allrun started (which names the
invocation: variants of one `./Allrun` share it), the solver's start and end (UTC) and the
commit of the repository (`+modified` when the code that makes results, rust-vpm/,
openfoam-bridge/, post/ or the cases' scripts and templates, differed from it). Each
scene's ./analyse copies them into `runs.csv` beside its results (`record`), one row per
variant it analysed, so that a committed results file names the run it came from.

`read` gives those rows, `describe` the markdown line the documents print ("`./Allrun`,
2026-12-22 01:15–01:17 UTC, at 5a71793"), `invocations` the variants grouped by the run
(one Allrun) they came from: figures from different groups are never put in one ratio.
Rows that a person wrote from an older record (before runInfo existed) say so in `note`.
"""

import csv
import os

COLUMNS = ["variant", "command", "allrun_started", "started", "finished", "commit", "note"]


def run_info(run):
    """The key=value lines of <run>/runInfo as a dict ({} when there is none)."""
    path = os.path.join(run, "runInfo")
    out = {}
    if os.path.isfile(path):
        with open(path) as f:
            for line in f:
                k, sep, v = line.rstrip("\n").partition("=")
                if sep:
                    out[k.strip()] = v.strip()
    return out


def record(out_dir, runs):
    """Write out_dir/runs.csv: one row per run folder in `runs` (its folder name is the
    variant), from its runInfo; a run without one gets a note saying so."""
    rows = []
    for run in runs:
        info = run_info(run)
        row = {k: info.get(k, "") for k in COLUMNS}
        row["variant"] = os.path.basename(os.path.normpath(run))
        if not info:
            row["note"] = "no runInfo in the run folder (run before cases/RunFunctions wrote it)"
        rows.append(row)
    rows.sort(key=lambda r: r["variant"])
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS)
        w.writeheader()
        w.writerows(rows)
    return rows


def read(folder, name="runs.csv"):
    """The rows of folder/runs.csv ([] when there is none)."""
    path = os.path.join(folder, name)
    if not os.path.isfile(path):
        return []
    with open(path, newline="") as f:
        return [{k: (r.get(k) or "") for k in COLUMNS} for r in csv.DictReader(f)]


def _day_time(stamp):
    """'2026-12-22T01:15:03Z' -> ('2026-12-22', '01:15'); anything else -> (stamp, '')."""
    if len(stamp) >= 16 and stamp[10] == "T":
        return stamp[:10], stamp[11:16]
    return stamp, ""


def invocations(rows):
    """[(command, allrun_started, [rows])] in order of their start: one entry per Allrun."""
    groups = {}
    for r in rows:
        groups.setdefault((r["command"], r["allrun_started"]), []).append(r)
    return sorted(((c, s, g) for (c, s), g in groups.items()), key=lambda x: (x[1], x[0]))


def same_run(rows, variants):
    """True when every variant in `variants` has a row and all came from one Allrun."""
    by = {r["variant"]: (r["command"], r["allrun_started"]) for r in rows}
    keys = {by.get(v) for v in variants}
    return None not in keys and len(keys) == 1


def describe_one(command, rows):
    """'`./Allrun`, 2026-12-22 01:15–01:17 UTC, at 5a71793' for the rows of one Allrun."""
    starts = sorted(r["started"] or r["allrun_started"] for r in rows)
    ends = sorted(r["finished"] for r in rows if r["finished"])
    d0, t0 = _day_time(starts[0]) if starts else ("", "")
    d1, t1 = _day_time(ends[-1]) if ends else ("", "")
    when = d0
    if t0:
        when += f" {t0}" + (f"–{t1}" if t1 and d1 == d0 else (f"–{d1} {t1}" if t1 else "")) + " UTC"
    commits = sorted({r["commit"] for r in rows if r["commit"]})
    s = f"`{command}`" + (f", {when}" if when else "")
    if commits:
        s += ", at " + ", ".join(commits)
    return s


def describe(rows):
    """The markdown the documents print for a results file's runs: each Allrun with its
    date (and its variants when the file holds more than one Allrun); '' for no rows."""
    groups = invocations(rows)
    if not groups:
        return ""
    if len(groups) == 1:
        return describe_one(groups[0][0], groups[0][2])
    return "; ".join(describe_one(c, g) + " (" + ", ".join(r["variant"] for r in g) + ")"
                     for c, _, g in groups)


def test_stamp(repo):
    """'2026-12-22 14:50 UTC at e919152' (the commit, +modified when the code differs from
    it): the run line of a section a test writes (tests/stability/)."""
    import subprocess
    import time

    def git(*args):
        return subprocess.run(["git", "-C", repo] + list(args), stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    head = git("rev-parse", "--short", "HEAD")
    commit = head.stdout.strip() if head.returncode == 0 else "unknown"
    if commit != "unknown" and git("diff", "--quiet", "HEAD", "--", "rust-vpm",
                                   "openfoam-bridge", "post", "cases", "tests").returncode:
        commit += "+modified"
    return time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()) + " at " + commit
