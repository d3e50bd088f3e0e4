#!/usr/bin/env python3
"""A long coupled run (issue 22, part 4): vpmPisoFoam for STEPS steps (default 20,000) on
the convected-vortex mesh (h = 0.1, dt = 1/30 s), with the vortex held in place: no free
stream: a closed box, the inlet and the outlet slip walls like the top and bottom, the
pressure fixed at a reference cell), the Lamb-Oseen core of
the scene (Gamma 0.5 m2/s, r_c 0.1 m) at the centre of the channel, added to a flow at rest
by [initial] vortex = "superposed", and nu = 1e-6 m2/s (the core widens by 1.3% over the
run, so the particle count has little reason to change). Every SAMPLE steps it records the
solver's resident memory (VmRSS of /proc/<pid>/status), the particle count, the invariants
of the log (circulation of the particles, of the mesh and their sum; kinetic energy) and the
library's time per step, and writes

    bench/results/<date>-long-run.csv   the samples
    bench/results/<date>-long-run.md    the table, the drifts, the command and the date

    bench/long-run.py [--steps N] [--sample N] [--drop-below F] [--tag T] [--h H] [--out DIR]

--drop-below sets [remesh] drop_below (the library's default when not given); --tag T
names the files <date>-long-run-T.*; --h takes the scene's mesh of that spacing (dt = h/3).

It is a benchmark, not a test: ~20,000 x 15 ms, about 5-10 minutes on this machine.
"""

import argparse
import csv
import datetime
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tests"))
import ofcase  # noqa: E402

TOML = """[particles]
spacing = 0.03
overlap = 1.0
[fmm]
tol = 1e-4
[free_stream]
u = 0.0
[initial]
vortex = "superposed"
[[vortex]]
kind = "lamb-oseen"
x = 3.0
y = 0.0
gamma = 0.5
core_radius = 0.1
"""

INVARIANTS = re.compile(r"invariants: circulation particles (\S+) \+ mesh (\S+) = (\S+) m2/s, "
                        r"kinetic energy (\S+) \S+, particles (\d+)")
LIBRARY = re.compile(r"library time = (\S+) s")


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def prepare(tmp, steps, drop_below=None, h=0.1):
    """The closed box on the scene's mesh of spacing h (m), dt = h/3 s (the scene's)."""
    case = ofcase.copy_case(os.path.join(REPO, "cases", "convected-vortex"), os.path.join(tmp, "scene"))
    variant = f"stock-h{h:g}"
    ofcase.run(case, "./Allrun", "--only", variant, "--end-time", repr(h / 3.0),
               "--no-analyse", log="Allrun", timeout=600)
    run = os.path.join(case, "runs", variant)
    for t in ofcase.time_dirs(run, include_zero=False):
        shutil.rmtree(os.path.join(run, t))
    path = os.path.join(run, "0", "U")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"internalField\s+nonuniform.*?\)\s*;", "internalField   uniform (0 0 0);", text,
                  flags=re.S)
    text = re.sub(r"internalField\s+uniform\s*\([^)]*\)\s*;", "internalField   uniform (0 0 0);", text)
    for patch in ("inlet", "outlet"):
        text = re.sub(r"(%s\s*\{).*?(\n    \})" % patch, r"\1\n        type            slip;\2",
                      text, count=1, flags=re.S)
    with open(path, "w") as f:
        f.write(text)
    # a closed box: the pressure fixed by a reference cell instead of the outlet
    path = os.path.join(run, "0", "p")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"(outlet\s*\{).*?(\n    \})", r"\1\n        type            zeroGradient;\2",
                  text, count=1, flags=re.S)
    with open(path, "w") as f:
        f.write(text)
    path = os.path.join(run, "system", "fvSolution")
    with open(path) as f:
        text = f.read()
    text = text.replace("nNonOrthogonalCorrectors 0;", "nNonOrthogonalCorrectors 0;\n    pRefCell 0;\n    pRefValue 0;")
    with open(path, "w") as f:
        f.write(text)
    toml = TOML if drop_below is None else TOML + f"[remesh]\ndrop_below = {drop_below!r}\n"
    ofcase.write_file(run, "constant/vpmProperties.toml", toml)
    tp = os.path.join(run, "constant", "transportProperties")
    with open(tp) as f:
        text = f.read()
    with open(tp, "w") as f:
        f.write(re.sub(r"(nu\s+\[[^\]]*\]\s*)[0-9.eE+-]+", r"\g<1>1e-6", text))
    dt = h / 3.0
    ofcase.set_entry(run, "system/controlDict", "endTime", repr(steps * dt))
    ofcase.set_entry(run, "system/controlDict", "writeInterval", str(max(steps // 4, 1)))
    return run


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--sample", type=int, default=1000)
    ap.add_argument("--drop-below", type=float, default=None)
    ap.add_argument("--tag", default=None)
    ap.add_argument("--h", type=float, default=0.1)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    started = datetime.datetime.now(datetime.timezone.utc)
    commit = ofcase_commit()  # of the start: the solver on PATH is the one built then
    tmp = tempfile.mkdtemp(prefix="vpm-long-run-")
    try:
        run = prepare(tmp, a.steps, a.drop_below, a.h)
        log_path = os.path.join(run, "log.vpmPisoFoam")
        samples = []
        t0 = time.time()
        with open(log_path, "wb") as log:
            p = subprocess.Popen(["vpmPisoFoam"], cwd=run, env=ofcase.of_env(), stdout=log,
                                 stderr=subprocess.STDOUT)
            done = 0
            rss_peak = 0
            while True:
                rc = p.poll()
                rss = rss_kib(p.pid) if rc is None else None
                if rss:
                    rss_peak = max(rss_peak, rss)
                with open(log_path, errors="replace") as f:
                    text = f.read()
                inv = INVARIANTS.findall(text)
                lib = [float(x) for x in LIBRARY.findall(text)]
                due = [(done + 1) * a.sample] if len(inv) >= (done + 1) * a.sample else []
                if rc is not None and len(inv) > done * a.sample and not due:
                    due = [len(inv)]
                for k in due:
                    g_p, g_m, g, ke, n = inv[k - 1]
                    window = lib[max(0, k - a.sample):k]
                    samples.append(dict(step=k, wall_s="%.1f" % (time.time() - t0),
                                        rss_mib="%.1f" % ((rss or rss_peak) / 1024.0),
                                        particles=int(n), circulation_particles=g_p,
                                        circulation_mesh=g_m, circulation=g, kinetic_energy=ke,
                                        library_ms_per_step="%.2f" % (1e3 * sum(window) / max(len(window), 1))))
                    print(f"long-run: step {k}: {samples[-1]}", flush=True)
                    done = k // a.sample if k % a.sample == 0 else done + 1
                if due and rc is None:
                    continue
                if rc is not None:
                    break
                time.sleep(2.0)
        if p.returncode != 0:
            sys.exit(f"long-run: vpmPisoFoam failed ({p.returncode}); log in {log_path}")
    except BaseException:
        print(f"long-run: the case is kept in {tmp}", file=sys.stderr)
        raise
    finished = datetime.datetime.now(datetime.timezone.utc)
    os.makedirs(a.out, exist_ok=True)
    stem = os.path.join(a.out, f"{started:%Y-%m-%d}-long-run" + (f"-{a.tag}" if a.tag else ""))
    with open(stem + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(samples[0].keys()))
        w.writeheader()
        w.writerows(samples)
    first, last = samples[0], samples[-1]
    rel = lambda k: (float(last[k]) - float(first[k])) / abs(float(first[k]))  # noqa: E731
    rss = [float(s["rss_mib"]) for s in samples]
    lines = [
        f"# Long coupled run: {last['step']:,} steps of vpmPisoFoam",
        "",
        f"`bench/long-run.py --steps {a.steps} --sample {a.sample}"
        + (f" --drop-below {a.drop_below!r}" if a.drop_below is not None else "")
        + (f" --tag {a.tag}" if a.tag else "") + (f" --h {a.h:g}" if a.h != 0.1 else "") + "`, "
        f"{started:%Y-%m-%d %H:%M}–{finished:%H:%M} UTC, commit {commit} (at the start): the convected-vortex "
        f"mesh (h = {a.h:g} m, dt = h/3 s) with the scene's core held at rest in a closed slip box "
        "(nu = 1e-6 m2/s; the script's docstring). One sample every "
        f"{a.sample} steps: the solver's resident memory, the log's invariants and the library's "
        "mean time per step over the samples' window.",
        "",
        "| step | wall (s) | RSS (MiB) | particles | Γ particles | Γ mesh | Γ total | kinetic energy | library (ms/step) |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in samples:
        lines.append(f"| {s['step']:,} | {s['wall_s']} | {s['rss_mib']} | {s['particles']:,} | "
                     f"{float(s['circulation_particles']):.7f} | {float(s['circulation_mesh']):.3e} | "
                     f"{float(s['circulation']):.7f} | {float(s['kinetic_energy']):.6g} | "
                     f"{s['library_ms_per_step']} |")
    lines += [
        "",
        f"From step {first['step']:,} to {last['step']:,}: resident memory {rss[0]:.1f} → "
        f"{rss[-1]:.1f} MiB (largest {max(rss):.1f}); particles {first['particles']:,} → "
        f"{last['particles']:,}; total circulation changed by {rel('circulation'):.2e} of itself; "
        f"kinetic energy by {rel('kinetic_energy'):.2e}.",
        "",
    ]
    with open(stem + ".md", "w") as f:
        f.write("\n".join(lines))
    print(f"long-run: wrote {stem}.md and .csv")
    shutil.rmtree(tmp, ignore_errors=True)


def ofcase_commit():
    try:
        out = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               stdout=subprocess.PIPE, text=True).stdout.strip()
        return out + ("+modified" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


if __name__ == "__main__":
    main()
