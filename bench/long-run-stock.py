#!/usr/bin/env python3
"""The long run's closed box (bench/long-run.py) with stock pisoFoam, for comparison: the
same mesh, time step, viscosity and Lamb-Oseen core (Gamma 0.5 m2/s, r_c 0.1 m, at rest),
the core's exact velocity written into U at the cell centres. At each written time (every
SAMPLE steps) it records the total circulation sum(omega_z V)/depth of the mesh (OpenFOAM's
vorticity function object), the part of it within 0.5 m of the walls, and the kinetic
energy, and writes

    bench/results/<date>-long-run-stock[-h<h>].csv and .md

    bench/long-run-stock.py [--steps N] [--sample N] [--h 0.1] [--out DIR]

A closed slip box keeps its total circulation (Kelvin; nu = 1e-6 m2/s diffuses next to
nothing to the walls), so this is what the coupled run's "mesh" circulation is to be
read against.
"""

import argparse
import csv
import datetime
import importlib.util
import math
import os
import shutil
import sys
import tempfile

import numpy as np
from foamlib import FoamFile

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("long_run", os.path.join(HERE, "long-run.py"))
long_run = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(long_run)
ofcase = long_run.ofcase

GAMMA, RC, X0, Y0 = 0.5, 0.1, 3.0, 0.0


def field(run, time, name):
    return np.asarray(FoamFile(os.path.join(run, time, name))["internalField"], dtype=float)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--sample", type=int, default=1000)
    ap.add_argument("--h", type=float, default=0.1)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    started = datetime.datetime.now(datetime.timezone.utc)
    commit = long_run.ofcase_commit()
    tmp = tempfile.mkdtemp(prefix="vpm-long-run-stock-")
    try:
        run = long_run.prepare(tmp, a.steps, None, a.h)
        os.remove(os.path.join(run, "constant", "vpmProperties.toml"))
        ofcase.set_entry(run, "system/controlDict", "writeInterval", str(a.sample))
        c = field(run, "0", "C")
        dx, dy = c[:, 0] - X0, c[:, 1] - Y0
        r2 = np.maximum(dx * dx + dy * dy, 1e-300)
        u_theta_over_r = GAMMA / (2.0 * math.pi * r2) * (1.0 - np.exp(-r2 / RC**2))
        u = FoamFile(os.path.join(run, "0", "U"))
        u["internalField"] = np.stack([-u_theta_over_r * dy, u_theta_over_r * dx, 0.0 * dx], axis=1)
        ofcase.run(run, "pisoFoam", log="pisoFoam", timeout=7200)
        ofcase.run(run, "postProcess", "-func", "vorticity", log="vorticity", timeout=1800)
        ofcase.run(run, "postProcess", "-func", "writeCellVolumes", "-time", "0", log="volumes", timeout=600)
        vol = field(run, "0", "V")
        depth = float(np.median(vol)) / a.h**2  # the scene's mesh is uniform: V = h^2 depth
        x, y = c[:, 0], c[:, 1]
        to_wall = np.minimum.reduce([x - x.min(), x.max() - x, y - y.min(), y.max() - y])
        dt = a.h / 3.0
        samples = []
        for t in ofcase.time_dirs(run, include_zero=False):
            w = field(run, t, "vorticity")[:, 2]
            uu = field(run, t, "U")
            samples.append(dict(step=int(round(float(t) / dt)),
                                circulation=f"{(w * vol).sum() / depth:.7g}",
                                circulation_walls=f"{(w * vol)[to_wall < 0.5].sum() / depth:.4e}",
                                kinetic_energy=f"{0.5 * ((uu**2).sum(axis=1) * vol).sum() / depth:.6g}"))
    except BaseException:
        print(f"long-run-stock: the case is kept in {tmp}", file=sys.stderr)
        raise
    finished = datetime.datetime.now(datetime.timezone.utc)
    os.makedirs(a.out, exist_ok=True)
    tag = "" if a.h == 0.1 else f"-h{a.h:g}"
    stem = os.path.join(a.out, f"{started:%Y-%m-%d}-long-run-stock{tag}")
    with open(stem + ".csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(samples[0].keys()))
        wr.writeheader()
        wr.writerows(samples)
    first, last = samples[0], samples[-1]
    rel = lambda k: (float(last[k]) - float(first[k])) / abs(float(first[k]))  # noqa: E731
    lines = [
        f"# The long run's closed box with stock pisoFoam: {last['step']:,} steps",
        "",
        f"`bench/long-run-stock.py --steps {a.steps} --sample {a.sample} --h {a.h:g}`, "
        f"{started:%Y-%m-%d %H:%M}–{finished:%H:%M} UTC, commit {commit} (at the start): "
        f"bench/long-run.py's box (h = {a.h:g} m, dt = h/3 s, nu = 1e-6 m2/s) with the core's "
        "exact velocity in U and no particles. Circulation: sum(omega_z V)/depth over the mesh; "
        "walls: the cells within 0.5 m of a wall.",
        "",
        "| step | Γ total | Γ within 0.5 m of the walls | kinetic energy |",
        "|---:|---:|---:|---:|",
    ]
    for s in samples:
        lines.append(f"| {s['step']:,} | {float(s['circulation']):.7f} | "
                     f"{float(s['circulation_walls']):.3e} | {float(s['kinetic_energy']):.6g} |")
    lines += ["", f"From step {first['step']:,} to {last['step']:,}: total circulation changed by "
              f"{rel('circulation'):.2e} of itself; kinetic energy by {rel('kinetic_energy'):.2e}.", ""]
    with open(stem + ".md", "w") as f:
        f.write("\n".join(lines))
    print(f"long-run-stock: wrote {stem}.md and .csv")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
