"""The vortex particles a coupled run writes: read them, evaluate their vorticity with the
library, and write them for ParaView.

- ``read(path)`` / ``at(run, name)``: the library's particle file
  (``<time>/uniform/vpmParticles.csv``, header ``x,y,gamma,sigma`` and ``h_dip`` when the
  particles carry an enthalpy dip) as numpy columns; the one reader of the project.
- ``vorticity(particles_csv, points)``: the particles' vorticity ω̂ (Eqs. 4-6 of
  docs/vpm-physics.md) at points, computed by the library itself (``vpm vorticity``), so
  that pictures and measures show what the run carries and not a copy of the kernel.
- ``write_series(run)``: the particles of every written time as ``.vtu`` files with a
  ``.vtu.series`` index beside the time directories (meshio), which ParaView opens as one
  time series next to the case's ``.foam`` file.
"""

import csv
import json
import os
import subprocess
import tempfile

import numpy as np

from . import foam

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILE = os.path.join("uniform", "vpmParticles.csv")
COLUMNS = ("x", "y", "gamma", "sigma")
SERIES_DIR = "vpmParticles"


def read(path):
    """The particles of one file: {column: array} with at least x, y, gamma, sigma (empty
    arrays for a file with a header only). FileNotFoundError when there is no file."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{path}: empty (expected the header {','.join(COLUMNS)})")
    head = [h.strip() for h in rows[0]]
    missing = [c for c in COLUMNS if c not in head]
    if missing:
        raise ValueError(f"{path}: no column {', '.join(missing)} (header {rows[0]})")
    data = np.array(rows[1:], dtype=float).reshape(-1, len(head))
    return {h: data[:, i] for i, h in enumerate(head)}


def path_at(run, name):
    """The particle file written with time directory `name` of a run (may not exist)."""
    return os.path.join(run, name, FILE)


def at(run, name):
    """The particles written with time directory `name`, or None when it has none (a stock
    run, or a time without particles)."""
    p = path_at(run, name)
    return read(p) if os.path.isfile(p) else None


def count(parts):
    return 0 if parts is None else len(parts["x"])


def inside(parts, box):
    """The particles inside box = (xmin, xmax, ymin, ymax), same columns."""
    x, y = parts["x"], parts["y"]
    k = (x >= box[0]) & (x <= box[1]) & (y >= box[2]) & (y <= box[3])
    return {c: v[k] for c, v in parts.items()}


def vpm_executable():
    """The library's command-line tool: $VPM_BIN, else `vpm` on PATH, else
    <cargo target dir>/release/vpm, built there (cargo build --release -p rust-vpm) if
    missing."""
    if os.environ.get("VPM_BIN"):
        return os.environ["VPM_BIN"]
    from shutil import which
    if which("vpm"):
        return which("vpm")
    target = os.environ.get("CARGO_TARGET_DIR") or os.path.join(REPO, "target")
    if not os.path.isabs(target):
        target = os.path.join(REPO, target)
    exe = os.path.join(target, "release", "vpm")
    if not os.path.isfile(exe):
        cargo = which("cargo") or os.path.expanduser("~/.cargo/bin/cargo")
        subprocess.run([cargo, "build", "--release", "--quiet", "-p", "rust-vpm", "--bin", "vpm"],
                       cwd=REPO, check=True, env=dict(os.environ, CARGO_TARGET_DIR=target))
    return exe


def vorticity(particles_csv, points, tol=1e-12):
    """ω̂ (1/s) of the particles in `particles_csv` at points (m, 2): `vpm vorticity`,
    which skips a particle whose Gaussian is below tol times its peak at a point."""
    pts = np.ascontiguousarray(np.asarray(points, dtype=float)[:, :2])
    if len(pts) == 0:
        return np.zeros(0)
    with tempfile.TemporaryDirectory(prefix="vpm-vorticity-") as tmp:
        targets, out = os.path.join(tmp, "targets.npy"), os.path.join(tmp, "omega.npy")
        np.save(targets, pts)
        p = subprocess.run([vpm_executable(), "vorticity", "--particles", particles_csv,
                            "--targets", targets, "--out", out, "--tol", repr(tol)],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"vpm vorticity --particles {particles_csv} failed:\n{p.stdout}")
        return np.load(out)[:, 2]


def write_series(run):
    """Write the particles of every time directory of `run` that has them as
    <run>/vpmParticles/vpmParticles_<time>.vtu (vertices with point data gamma, sigma and
    h_dip when present) and the index <run>/vpmParticles.vtu.series, which ParaView reads as
    one time series. A time without particles gives a .vtu of no points (VTK, so ParaView,
    reads it; meshio's own reader does not). Returns the index's path, or None when the run
    wrote no particle file."""
    import meshio

    series = []
    folder = os.path.join(run, SERIES_DIR)
    for t, name in foam.time_dirs(run):
        parts = at(run, name)
        if parts is None:
            continue
        os.makedirs(folder, exist_ok=True)
        n = count(parts)
        pts = np.column_stack([parts["x"], parts["y"], np.zeros(n)])
        data = {c: v for c, v in parts.items() if c not in ("x", "y")}
        mesh = meshio.Mesh(pts, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)
        rel = os.path.join(SERIES_DIR, f"vpmParticles_{name}.vtu")
        mesh.write(os.path.join(run, rel))
        series.append(dict(name=rel, time=t))
    if not series:
        return None
    index = os.path.join(run, SERIES_DIR + ".vtu.series")
    with open(index, "w") as f:
        json.dump({"file-series-version": "1.0", "files": series}, f, indent=1)
    return index


def lattice_spacing(run):
    """The particles' lattice spacing h of a coupled run (constant/vpmProperties.toml,
    [particles] spacing), or None."""
    import tomllib
    try:
        with open(os.path.join(run, "constant", "vpmProperties.toml"), "rb") as f:
            return float(tomllib.load(f)["particles"]["spacing"])
    except (OSError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return None


def main(argv=None):
    """python -m post.particles RUN...: write each run's ParaView particle series."""
    import argparse
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("runs", nargs="+")
    for run in ap.parse_args(argv).runs:
        index = write_series(run)
        print(f"particles: {run}: " + (f"wrote {os.path.relpath(index, run)}" if index
                                       else "no particles written"))


if __name__ == "__main__":
    main()
