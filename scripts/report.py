#!/usr/bin/env python3
"""The error-against-run-time report: REPORT.md and its pictures under report/.

    scripts/report.py [--scene NAME]... [--cases DIR] [--out DIR] [--no-pictures]

For every scene under cases/ that provides its results (cases/<scene>/report.py or
report.csv, see docs/report.md and post/scenes.py): a log-log plot of the scene's error
against solver wall time (report/<scene>/error-vs-wall.png), the scene's error measures in
a table, side-by-side pictures of the vorticity zoomed on the vortex (report/<scene>/
vorticity.png: stock's cells rendered off-screen with pyvista from the OpenFOAM time
directories, the coupled run's total vorticity, its particles' omega^ from `vpm vorticity`
plus the mesh's omega~, on one colour scale set by the vortex), an animation of the vortex
passing (report/<scene>/vortex.gif), and a sentence per coupled variant saying whether it
lies below the stock curve. Scenes without results are listed as such.

--scene NAME   redo only that scene's part (repeatable); the other scenes' parts are
               taken from their last run (report/<scene>/section.md) if they had results
               then and their report.py/report.csv has not changed since, else redone

Each scene's part names the runs its figures come from, with their dates (the scene's
runs.csv, post/provenance.py); a coupled point from another run than the stock curve's is
not placed against it.
--cases DIR    where the scenes are (default: <repo>/cases)
--out DIR      where REPORT.md and report/ go (default: the repository root)
--no-pictures  skip the pictures and the animation (table and plot only)

Runs in <repo>/.venv (scripts/install-deps.sh post): started with another Python that
lacks pyvista or matplotlib, it restarts itself with <repo>/.venv/bin/python.
Exit status 1 if a scene's results could not be read or its pictures not drawn.
"""

import argparse
import json
import os
import shutil
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def animate(sc, chosen, out_gif, label, render):
    """The scene's animation of the vortex passing: the picture variants stacked, in the
    scene's ANIMATION_VIEW, at the written times of the coupled run (of the first variant
    without one). Returns (path, frames), or None when there is no time to show."""
    lead = next((v for v in chosen if v["kind"] == "coupled"), chosen[0])
    times = render.frame_times(lead["case_dir"], sc.field)
    if not times:
        return None
    rows = [dict(variant=v["name"], case_dir=v["case_dir"], field=sc.field,
                 bounds=sc.animation_view,
                 vortex=(lambda t, v=v: sc.vortex(v, t)) if sc.vortex else None)
            for v in chosen]
    n = render.animation(rows, times, out_gif, label, title=sc.title)
    return out_gif, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", action="append", default=[])
    ap.add_argument("--cases", default=os.path.join(REPO, "cases"))
    ap.add_argument("--out", default=REPO)
    ap.add_argument("--no-pictures", action="store_true")
    a = ap.parse_args()
    sys.path.insert(0, REPO)
    import post
    post.require_venv(["matplotlib", "numpy", "foamlib"] + ([] if a.no_pictures else ["pyvista"]))
    from post import markdown, plot, scenes

    t0 = time.time()
    out = os.path.abspath(a.out)
    pic_root = os.path.join(out, "report")
    os.makedirs(pic_root, exist_ok=True)
    found = scenes.discover(a.cases)
    names = [n for n, _ in found]
    for s in a.scene:
        if s not in names:
            sys.exit(f"report: no scene {s!r} under {a.cases} (scenes: {', '.join(names) or 'none'})")

    def rel(p):
        return os.path.relpath(p, out).replace(os.sep, "/")

    failed = []
    summaries = []
    for name, folder in found:
        sdir = os.path.join(pic_root, name)
        cached_md, cached_js = os.path.join(sdir, "section.md"), os.path.join(sdir, "summary.json")
        if a.scene and name not in a.scene and os.path.isfile(cached_md) and os.path.isfile(cached_js):
            # keep another scene's last part, unless it had no results then (cheap to look
            # again) or its report.py / report.csv changed since
            with open(cached_js) as f:
                cached = json.load(f)
            provs = [os.path.join(folder, x) for x in ("report.py", "report.csv")]
            newer = any(os.path.isfile(x) and os.path.getmtime(x) > os.path.getmtime(cached_js)
                        for x in provs)
            if cached.get("status") == "ok" and not newer:
                # a part written before sections named their runs gets the line now, from
                # the scene's runs.csv (post/provenance.py)
                from post import provenance
                with open(cached_md) as f:
                    md = markdown.with_provenance(f.read(), markdown.provenance_line(
                        name, provenance.read(folder)))
                summaries.append(dict(cached, section=md))
                continue
        t1 = time.time()
        sc = scenes.load_scene(name, folder)
        if os.path.isdir(sdir):
            shutil.rmtree(sdir)
        os.makedirs(sdir)
        plot_png = pics_png = info = gif = None
        note = None
        vs = []
        if sc.status == "error":
            failed.append(f"{name}: {sc.message}")
            print(getattr(sc, "traceback", ""), file=sys.stderr)
        if sc.status == "ok":
            vs = markdown.verdicts(sc)
            plot_png = plot.error_vs_wall(sc, os.path.join(sdir, "error-vs-wall.png"))
            chosen = scenes.picture_variants(sc)
            if a.no_pictures:
                note = "*(Pictures skipped: `--no-pictures`.)*"
            elif not chosen:
                note = ("*No pictures: none of the variants' OpenFOAM results are on disk "
                        f"(run `cases/{name}/Allrun`).*")
            else:
                from post import render
                panels = []
                for v in chosen:
                    sub = f"{v['kind']}, {v['cells']:,} cells" if v["cells"] else v["kind"]
                    if v[sc.primary] is not None:
                        sub += f", {sc.primary_label} {v[sc.primary]:.3g}"
                    panels.append(dict(variant=v["name"], case_dir=v["case_dir"], time=v["time"],
                                       field=sc.field, subtitle=sub,
                                       bounds=sc.view(v) if sc.view else None,
                                       vortex=sc.vortex(v, v["time"]) if sc.vortex else None))
                lab = sc.field_label or ("ω_z" if sc.field == "vorticity" else sc.field)
                try:
                    pics_png = os.path.join(sdir, "vorticity.png")
                    info = render.side_by_side(panels, pics_png, lab)
                    gif = animate(sc, chosen, os.path.join(sdir, "vortex.gif"), lab, render)
                except Exception as e:
                    import traceback
                    traceback.print_exc()
                    pics_png = None
                    note = f"*Pictures failed: {type(e).__name__}: {e}.*"
                    failed.append(f"{name}: pictures: {e}")
        md = markdown.section(sc, rel, plot_png, pics_png, info, note, vs, gif)
        summ = dict(scene=name, title=sc.title, status=sc.status, message=sc.message,
                    primary=sc.primary_label,
                    coupled=[dict(variant=d["variant"]["name"], wall_s=d["variant"]["wall_s"],
                                  error=d["variant"][sc.primary], verdict=d["cmp"]["verdict"],
                                  curve_error=d["cmp"]["curve_error"], how=d["cmp"]["how"])
                             for d in vs],
                    seconds=round(time.time() - t1, 1))
        with open(cached_md, "w") as f:
            f.write(md)
        with open(cached_js, "w") as f:
            json.dump(summ, f, indent=1)
        summaries.append(dict(summ, section=md))
        print(f"report: {name}: {sc.status}"
              + (f" ({sc.message})" if sc.message else "")
              + "".join(f"; {c['variant']} {c['verdict']} the stock curve" for c in summ["coupled"])
              + f" [{summ['seconds']} s]")

    # stale parts of scenes that are gone
    for d in os.listdir(pic_root):
        if d not in names and os.path.isfile(os.path.join(pic_root, d, "summary.json")):
            shutil.rmtree(os.path.join(pic_root, d))

    L = ["# Error against run time: coupled against stock", "",
         "Written by `scripts/report.py` (see `docs/report.md`); do not edit by hand. For each "
         "scene: its error against the solver's wall time, stock OpenFOAM on each mesh and "
         "the coupled vortex-particle solver, the scene's own error measures, and the "
         "vorticity side by side.", ""]
    rows = []
    for s in summaries:
        for c in s["coupled"]:
            v = {"below": "below the stock curve", "on": "on the stock curve",
                 "above": "**above the stock curve**", "undetermined": "undetermined"}[c["verdict"]]
            ce = "" if c["curve_error"] is None else "%.3g" % c["curve_error"]
            if c["how"].startswith("extrapolated"):
                ce += " (extrapolated)"
            rows.append(f"| {s['title']} | {c['variant']} | {s['primary']} | "
                        f"{'' if c['error'] is None else '%.3g' % c['error']} | "
                        f"{'' if c['wall_s'] is None else '%.3g' % c['wall_s']} | {ce} | {v} |")
    if rows:
        L += ["| scene | coupled variant | error measure | coupled error | coupled wall (s) | stock curve at that wall time | verdict |",
              "|---|---|---|---:|---:|---:|---|"] + rows + [""]
    above = [f"{s['title']}: {c['variant']} ({c['verdict']})" for s in summaries
             for c in s["coupled"] if c["verdict"] not in ("below", "on")]
    if above:
        L += ["Not on or below the stock curve: " + "; ".join(above) + ".", ""]
    elif rows:
        L += ["Every coupled point lies on or below its scene's stock curve.", ""]
    empty = [s for s in summaries if s["status"] in ("no-results", "no-provider")]
    if empty:
        L += ["Scenes with no results yet: " + "; ".join(
            f"`cases/{s['scene']}` ({s['message']})" for s in empty) + ".", ""]
    bad = [s for s in summaries if s["status"] == "error"]
    if bad:
        L += ["Scenes whose results could not be read: " + "; ".join(
            f"`cases/{s['scene']}` ({s['message']})" for s in bad) + ".", ""]
    if not summaries:
        L += [f"No scene folder under `{a.cases}`.", ""]
    for s in summaries:
        if s["status"] in ("ok", "error"):
            L += [s["section"]]
    # The stability suite's section (tests/stability/test_stability.py writes it)
    for part in ("section.md", "bvi-section.md"):
        stability = os.path.join(pic_root, "stability", part)
        if os.path.isfile(stability):
            with open(stability) as f:
                L += [f.read()]
    report = os.path.join(out, "REPORT.md")
    with open(report, "w") as f:
        f.write("\n".join(L).rstrip() + "\n")
    print(f"report: wrote {report} and {rel(pic_root)}/ in {time.time() - t0:.1f} s")
    if failed:
        print("report: FAILED: " + "; ".join(failed), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
