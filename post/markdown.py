"""REPORT.md's section for a scene: what it is, where the coupled points lie against the
stock curve (one sentence per coupled variant), the plot, the table, the pictures."""

import os

from . import curve, provenance

BETTER = {"lower": "lower is better", "higher": "higher is better", "one": "1 is exact"}


def _f(x, f="%.3g"):
    return "" if x is None else f % x


def _wall(x):
    if x is None:
        return "n/a"
    return "%.2g s" % x if x < 10 else "%.0f s" % x


def verdicts(scene):
    """One comparison per coupled variant: dicts with the variant, curve.compare's result
    and the sentence that says where it lies."""
    key, lab = scene.primary, scene.primary_label
    out = []
    for v in scene.coupled():
        # the curve of the stock runs of the coupled run's own Allrun, when runs.csv says
        # which (a scene that runs two models, the BVI's Euler and RANS, runs them apart);
        # all stock runs otherwise, and then a mixed curve is refused below
        stock_runs = scene.stock()
        if scene.provenance:
            own = [s for s in stock_runs if provenance.same_run(scene.provenance, [v["name"], s["name"]])]
            if own:
                stock_runs = own
        stock = [(s["wall_s"], s[key]) for s in stock_runs]
        by_point = {(s["wall_s"], s[key]): s["name"] for s in stock_runs}
        on_curve = [s["name"] for s in stock_runs if s["wall_s"] is not None and s[key] is not None]
        c = curve.compare(stock, v["wall_s"], v[key])
        w, e = v["wall_s"], v[key]
        pt = f"**{v['name']}** ({lab} {_f(e)} in {_wall(w)})"
        # figures of different runs are never put in one ratio (runs.csv, post/provenance.py)
        mixed = (bool(scene.provenance) and w is not None and e is not None and on_curve
                 and not provenance.same_run(scene.provenance, [v["name"]] + on_curve))
        if mixed:
            c = dict(c, verdict="undetermined", curve_error=None, how="different runs")
            s = (f"{pt}: it and the stock runs of the curve come from different runs "
                 f"(`cases/{scene.name}/runs.csv`), so it is not placed against their curve.")
        elif w is None or e is None:
            what = ("no wall time" if w is None else f"{_wall(w)}") + (f", no {lab}" if e is None else "")
            s = f"**{v['name']}** ({what}): it cannot be placed against the stock curve."
        elif c["how"] == "none":
            s = f"{pt}: the scene has no stock variant with a wall time and an error yet, so there is no stock curve to compare with."
        elif c["how"] == "single":
            (w0, e0) = c["best"]
            rel = {"below": "is below and left of", "above": "is NOT below the stock curve: it is above and right of",
                   "undetermined": "cannot be placed: with one stock point there is no curve, and it is neither faster and more accurate nor slower and less accurate than"}[c["verdict"]]
            only = "the only stock point" if len(curve.points(stock)) == 1 else "the only stock point on the front (every other is slower and no more accurate)"
            s = f"{pt} {rel} {only}, {by_point.get((w0, e0), 'stock')} ({_f(e0)} in {_wall(w0)})."
        else:
            where = {"interpolated": "interpolated between the stock points",
                     "extrapolated-left": "extrapolated: the coupled run is faster than every stock run; the extension falls no faster than wall^-2/3",
                     "extrapolated-right": "extrapolated: the coupled run is slower than every stock run; the extension falls no faster than wall^-2/3, a second-order scheme's rate"}[c["how"]]
            at = f"the stock curve gives {_f(c['curve_error'])} at the same wall time ({where})"
            if c["verdict"] == "below":
                s = f"{pt} lies below the stock curve: {at}, {c['ratio']:.3g}× its error"
            elif c["verdict"] == "on":
                s = f"{pt} lies on the stock curve (within 5 %): {at}"
            else:
                s = (f"{pt} does NOT lie below the stock curve: it lies above it, {at}; the coupled "
                     f"error is {1 / c['ratio']:.3g}× the stock curve's")
            sw = c["stock_wall_at_error"]
            if sw is not None and w:
                s += (f"; stock reaches that error at {_wall(sw)} on its curve, "
                      f"{sw / w:.3g}× the coupled wall time")
            if c["below_all"]:
                bw, be = c["best"]
                s += (f"; it is more accurate than every stock run, the best being "
                      f"{by_point.get((bw, be), 'stock')} ({_f(be)} in {_wall(bw)})")
            s += "."
        out.append(dict(variant=v, cmp=c, sentence=s))
    return out


def _cell(x):
    """A markdown table cell: a '|' in it would split the column."""
    return str(x).replace("|", "\\|")


def table(scene):
    head = ["variant", "kind", "cells", "wall (s)", "t"]
    head += [f"{m['label']} ({BETTER.get(m['better'], m['better'])})" for m in scene.measures]
    head = [_cell(h) for h in head]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * 2 + ["---:"] * (len(head) - 2)) + "|"]
    for v in scene.variants:
        name = v["name"] + (f" ({v['label']})" if v.get("label") else "")
        if v["kind"] == "coupled":
            name = f"**{name}**"
        cells = [name, v["kind"], "{:,}".format(v["cells"]) if v["cells"] is not None else "",
                 _f(v["wall_s"], "%.2f"), _f(v["time"], "%g")]
        cells += [_f(v[m["key"]], m["fmt"]) for m in scene.measures]
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines)


RUNS_LINE = "*Runs: "


def provenance_line(name, rows):
    """The section's line naming the run(s) its figures come from and their date, from the
    scene's runs.csv rows ('' when it has none)."""
    if not rows:
        return ""
    return f"{RUNS_LINE}{provenance.describe(rows)} (`cases/{name}/runs.csv`).*"


def with_provenance(section_md, line):
    """A section's markdown with its runs line: kept if it has one, else `line` inserted
    under its heading (for a scene part written before sections carried it)."""
    if not line or ("\n" + RUNS_LINE) in section_md:
        return section_md
    head, sep, rest = section_md.partition("\n\n")
    return head + "\n\n" + line + "\n\n" + rest if sep else section_md + "\n" + line + "\n"


def section(scene, rel, plot_png=None, pictures_png=None, pictures_info=None, picture_note=None,
            verdict_list=None, animation=None):
    """The markdown of a scene's section; rel(path) gives paths relative to REPORT.md."""
    L = [f"## {scene.title} (`cases/{scene.name}`)", ""]
    line = provenance_line(scene.name, scene.provenance)
    if line:
        L += [line, ""]
    if scene.description:
        L += [scene.description.strip(), ""]
    for n in scene.notes:
        L += [f"- {n}"]
    if scene.notes:
        L += [""]
    if scene.status != "ok":
        L += [f"No results yet: {scene.message}.", ""]
        return "\n".join(L) + "\n"
    vs = verdict_list if verdict_list is not None else verdicts(scene)
    if vs:
        L += [f"Against the stock {scene.primary_label}-versus-wall-time curve:", ""]
        L += [f"- {d['sentence']}" for d in vs]
        L += [""]
    else:
        L += ["No coupled variant yet, so nothing to place against the stock curve.", ""]
    if plot_png:
        L += [f"![{scene.title}: {scene.primary_label} against wall time]({rel(plot_png)})", ""]
        L += [f"*{scene.primary_label} against solver wall time, log-log; stock variants joined "
              "as a curve (dashed: its straight extension in log-log where a coupled point lies "
              "outside the stock runs' times), coupled variants in red.*", ""]
    L += [table(scene), ""]
    src = os.path.relpath(scene.source, scene.dir) if scene.source else "?"
    L += [f"*Measures as `cases/{scene.name}/{src}` defines them; wall time is the solver's "
          "alone on the shared 2-core machine (±20 %).*", ""]
    if pictures_png:
        info = pictures_info or []
        names = ", ".join(d["variant"] for d in info)
        L += [f"![{scene.title}: {names}]({rel(pictures_png)})", ""]
        what = [f"*{names}: the vorticity at the time of the table, zoomed on the vortex, on one "
                "colour scale symmetric about 0 and set by the vortex (the largest |value| where "
                "the vortex is, not an airfoil's boundary layer)."]
        if any(d.get("kind") == "cells" for d in info):
            what.append("Stock: the cells' field read from the OpenFOAM time directories and "
                        "rendered with pyvista, cells flat (no interpolation).")
        if any(d.get("kind") == "total" for d in info):
            what.append("Coupled: the total vorticity the run carries, on the picture's pixels: "
                        "the particles' ω̂ computed by the library (`vpm vorticity`) plus the "
                        "mesh's ω̃ = curl(Ũ) (`vorticity` − `vorticityHat`) interpolated "
                        "linearly from the cells.")
        if any(d.get("kind") == "cells+particles" for d in info):
            what.append("Discs: the coupled run's vortex particles written with that time, "
                        "coloured and sized by their strength Γ, over its `vorticity` cells "
                        "(it wrote no `vorticityHat`, so ω̃ is not known).")
        L += [" ".join(what) + "*", ""]
    if animation:
        gif, frames = animation
        L += [f"![{scene.title}: the vortex passing]({rel(gif)})", ""]
        L += [f"*The vortex passing: the same variants at the coupled run's {frames} written "
              "times, drawn as above on one colour scale for all frames.*", ""]
    if picture_note:
        L += [picture_note, ""]
    return "\n".join(L) + "\n"
