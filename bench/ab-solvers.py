#!/usr/bin/env python3
"""Two builds of the coupled solvers side by side on one scene (issue 18): the scene's own
Allrun for a stock variant and a coupled variant, the coupled one with build A's solvers
and with build B's, alternating (stock, A, B) in a copy of the scene for several repeats;
writes a results table (bench/results/<date>-ab-<scene>.md) with each run's solver wall
time (the Allrun's wallTime: the solver alone), the library's own time and the particle
count from the coupled log, the medians, the ratios of medians measured in this one run
(B / A, A / stock, B / stock), and the coupled variant's accuracy columns of each build
(the scene's results.csv, last time).

    bench/ab-solvers.py --a BIN_A --b BIN_B [--label-a L] [--label-b L]
                        [--scene convected-vortex] [--stock stock-h0.1] [--coupled vpm-h0.1]
                        [--repeats 3] [--extra ARG]... [--out FILE]

BIN_A and BIN_B are directories holding vpmPisoFoam and vpmRhoPimpleFoam (a build's
openfoam-bridge/bin, or VPM_BIN_DIR of scripts/build-openfoam.sh); each is put first on
PATH for its runs. The stock solver is OpenFOAM's. Label each build by the commit it was
made from: the table names the labels.
"""

import argparse
import csv
import datetime
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_variant(case, variant, bin_dir, extra, tag):
    cmd = ["./Allrun", "--only", variant, *extra]
    env = dict(os.environ, VPM_REPO=REPO)
    if bin_dir:
        env["PATH"] = os.path.abspath(bin_dir) + os.pathsep + env["PATH"]
    run = os.path.join(case, "runs", variant)
    shutil.rmtree(run, ignore_errors=True)
    with open(os.path.join(case, f"log.Allrun.{variant}.{tag}"), "w") as log:
        subprocess.run(cmd, cwd=case, env=env, stdout=log, stderr=subprocess.STDOUT, check=True)
    with open(os.path.join(run, "wallTime")) as f:
        wall = float(f.read())
    library, particles = None, None
    for name in os.listdir(run):
        if name.startswith("log.vpm"):
            with open(os.path.join(run, name), errors="replace") as f:
                text = f.read()
            totals = re.findall(r"; total ([0-9.eE+-]+) s\)", text)
            counts = re.findall(r"splitVelocity: particles = (\d+)", text)
            library = float(totals[-1]) if totals else None
            particles = int(counts[-1]) if counts else None
    return wall, library, particles


def last_result(case, variant):
    path = os.path.join(case, "results.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r.get("variant") == variant]
    return rows[-1] if rows else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--a", required=True)
    ap.add_argument("--b", required=True)
    ap.add_argument("--label-a", default="A")
    ap.add_argument("--label-b", default="B")
    ap.add_argument("--scene", default="convected-vortex")
    ap.add_argument("--stock", default="stock-h0.1")
    ap.add_argument("--coupled", default="vpm-h0.1")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--extra", action="append", default=[])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    for b in (a.a, a.b):
        if not os.path.exists(os.path.join(b, "vpmPisoFoam")):
            sys.exit(f"ab-solvers: no vpmPisoFoam in {b}")
    started = datetime.datetime.now(datetime.timezone.utc)
    tmp = tempfile.mkdtemp(prefix="vpm-ab-")
    case = os.path.join(tmp, a.scene)
    shutil.copytree(os.path.join(REPO, "cases", a.scene), case,
                    ignore=shutil.ignore_patterns("runs", "results.*", "runs.csv"))
    walls = {"stock": [], "A": [], "B": []}
    library = {"A": [], "B": []}
    particles = {"A": None, "B": None}
    results = {"A": None, "B": None}
    try:
        for r in range(a.repeats):
            wall, _, _ = run_variant(case, a.stock, None, a.extra, f"stock{r}")
            walls["stock"].append(wall)
            for key, bin_dir in (("A", a.a), ("B", a.b)):
                wall, lib, n = run_variant(case, a.coupled, bin_dir, a.extra, f"{key}{r}")
                walls[key].append(wall)
                library[key].append(lib)
                particles[key] = n
                results[key] = last_result(case, a.coupled)
            print(f"ab-solvers: repeat {r + 1}: stock {walls['stock'][-1]:.2f} s, "
                  f"{a.label_a} {walls['A'][-1]:.2f} s, {a.label_b} {walls['B'][-1]:.2f} s", flush=True)
    except BaseException:
        print(f"ab-solvers: the case is kept in {case}", file=sys.stderr)
        raise
    finished = datetime.datetime.now(datetime.timezone.utc)
    med = {k: statistics.median(v) for k, v in walls.items()}
    out = a.out or os.path.join(REPO, "bench", "results", f"{started:%Y-%m-%d}-ab-{a.scene}.md")
    cmd = (f"bench/ab-solvers.py --a {a.a} --b {a.b} --label-a {a.label_a} --label-b {a.label_b} "
           f"--scene {a.scene} --stock {a.stock} --coupled {a.coupled} --repeats {a.repeats}"
           + "".join(f" --extra {e}" for e in a.extra))
    fmt = lambda xs: ", ".join(f"{x:.2f}" for x in xs)  # noqa: E731
    lib = lambda k: fmt([x for x in library[k] if x is not None]) or "-"  # noqa: E731
    lines = [
        f"# {a.scene}: {a.coupled} with two builds, beside {a.stock}",
        "",
        f"`{cmd}`, {started:%Y-%m-%d %H:%M}–{finished:%H:%M} UTC, on this 2-core machine; "
        f"{a.label_a} = {a.a}, {a.label_b} = {a.b} (the labels name the commits the builds were made from). "
        f"Each repeat runs {a.stock}, then {a.coupled} with {a.label_a}'s solvers, then with "
        f"{a.label_b}'s, in one copy of the scene. Wall: the solver alone (the Allrun's wallTime).",
        "",
        "| run | wall per repeat (s) | median (s) | library per repeat (s) | particles at the end |",
        "|---|---|---:|---|---:|",
        f"| {a.stock} (stock) | {fmt(walls['stock'])} | {med['stock']:.2f} | - | - |",
        f"| {a.coupled}, {a.label_a} | {fmt(walls['A'])} | {med['A']:.2f} | {lib('A')} | {particles['A'] or '-'} |",
        f"| {a.coupled}, {a.label_b} | {fmt(walls['B'])} | {med['B']:.2f} | {lib('B')} | {particles['B'] or '-'} |",
        "",
        f"Ratios of medians: {a.label_b} / {a.label_a} = {med['B'] / med['A']:.2f}; "
        f"{a.label_a} / stock = {med['A'] / med['stock']:.2f}; "
        f"{a.label_b} / stock = {med['B'] / med['stock']:.2f}.",
        "",
    ]
    if results["A"] and results["B"]:
        keys = [k for k in results["A"] if k not in ("variant", "wall_s", "cells", "h")]
        lines += [f"Accuracy of {a.coupled} (results.csv of the scene's analyse, its last row):", "",
                  "| build | " + " | ".join(keys) + " |", "|---|" + "---:|" * len(keys)]
        for key, label in (("A", a.label_a), ("B", a.label_b)):
            lines.append(f"| {label} | " + " | ".join(results[key][k] for k in keys) + " |")
        lines.append("")
    with open(out, "w") as f:
        f.write("\n".join(lines))
    print(f"ab-solvers: wrote {out}")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
