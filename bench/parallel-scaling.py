#!/usr/bin/env python3
"""Strong scaling of a scene's runs on MPI ranks (issue 19): the scene's own Allrun with
--np 1 and --np N, alternating, several repeats, in a copy of the scene; writes a results
table (bench/results/<date>-parallel-scaling.md) with each run's solver wall time (the
Allrun's wallTime: the solver alone, not decomposePar/reconstructPar), the library's own
time from the coupled log (rank 0's), and per repeat the ratio 1 rank / N ranks measured
back to back, with the median over the repeats.

    bench/parallel-scaling.py [--scene bvi-naca0012] [--variants stock-coarse,vpm-coarse]
                              [--np 2] [--repeats 3] [--extra ARG]... [--out FILE]
"""

import argparse
import datetime
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_variant(case, variant, np_, extra):
    cmd = ["./Allrun", "--only", variant, "--np", str(np_), "--no-analyse", *extra]
    env = dict(os.environ, VPM_REPO=REPO)
    with open(os.path.join(case, f"log.Allrun.{variant}.np{np_}"), "w") as log:
        subprocess.run(cmd, cwd=case, env=env, stdout=log, stderr=subprocess.STDOUT, check=True)
    run = os.path.join(case, "runs", variant)
    with open(os.path.join(run, "wallTime")) as f:
        wall = float(f.read())
    library = None
    for name in os.listdir(run):
        if name.startswith("log.vpm"):
            with open(os.path.join(run, name), errors="replace") as f:
                totals = re.findall(r"; total ([0-9.eE+-]+) s\)", f.read())
            library = float(totals[-1]) if totals else None
    return wall, library


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default="bvi-naca0012")
    ap.add_argument("--variants", default="stock-coarse,vpm-coarse")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--extra", action="append", default=[], help="more Allrun arguments")
    ap.add_argument("--out")
    a = ap.parse_args()
    started = datetime.datetime.now(datetime.timezone.utc)
    commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    work = tempfile.mkdtemp(prefix="vpm-scaling-")
    case = os.path.join(work, a.scene)
    shutil.copytree(os.path.join(REPO, "cases", a.scene), case,
                    ignore=shutil.ignore_patterns("runs", "*.png", "*.gif"))
    rows = []
    for variant in a.variants.split(","):
        for rep in range(a.repeats):
            one = run_variant(case, variant, 1, a.extra)
            many = run_variant(case, variant, a.np, a.extra)
            rows.append((variant, rep + 1, one, many))
            print(f"{variant} repeat {rep + 1}: 1 rank {one[0]:.1f} s, {a.np} ranks {many[0]:.1f} s "
                  f"({one[0] / many[0]:.2f}x)", flush=True)
    finished = datetime.datetime.now(datetime.timezone.utc)
    out = a.out or os.path.join(REPO, "bench", "results", f"{started:%Y-%m-%d}-parallel-scaling.md")
    cmd = " ".join(["bench/parallel-scaling.py", *sys.argv[1:]])
    lines = [f"# Strong scaling of `cases/{a.scene}` on {a.np} MPI ranks", "",
             f"- Command: `{cmd}` ({started:%Y-%m-%d %H:%M}–{finished:%H:%M} UTC, commit {commit}, "
             f"{os.cpu_count()} cores, the shared machine)",
             f"- Each repeat runs `./Allrun --only <variant> --np 1` then `--np {a.np}` back to back; "
             "wall: the solver alone (wallTime); library: the coupled solver's own time in the "
             "particle library (rank 0's log, all steps)", "",
             f"| variant | repeat | 1 rank wall (s) | {a.np} ranks wall (s) | speedup | "
             f"1 rank library (s) | {a.np} ranks library (s) |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for variant, rep, one, many in rows:
        lib = [f"{x:.1f}" if x is not None else "" for x in (one[1], many[1])]
        lines.append(f"| {variant} | {rep} | {one[0]:.1f} | {many[0]:.1f} | {one[0] / many[0]:.2f} | "
                     f"{lib[0]} | {lib[1]} |")
    lines += ["", "Median speedup over the repeats:", ""]
    for variant in a.variants.split(","):
        ratios = [one[0] / many[0] for v, _, one, many in rows if v == variant]
        lines.append(f"- {variant}: {statistics.median(ratios):.2f}× "
                     f"(range {min(ratios):.2f}–{max(ratios):.2f})")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {out}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
