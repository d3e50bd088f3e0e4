"""The log-log plot of a scene's primary error against solver wall time: the stock
variants joined as a curve (its extension beyond the stock points dashed, where a coupled
point needs it), each coupled variant as a distinct marker."""

import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import curve  # noqa: E402


def error_vs_wall(scene, out_png):
    key = scene.primary
    stock = [v for v in scene.stock() if v["wall_s"] and v[key]]
    coupled = [v for v in scene.coupled() if v["wall_s"] and v[key]]
    fig, ax = plt.subplots(figsize=(6.0, 4.3))
    pts = sorted((v["wall_s"], v[key], v["name"]) for v in stock)
    if pts:
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", color="C0", lw=1.5,
                  label="stock (OpenFOAM)")
        for w, e, n in pts:
            ax.annotate(n, (w, e), textcoords="offset points", xytext=(5, 4), fontsize=8,
                        color="C0")
    # dashed extensions of the stock curve out to the coupled wall times
    # (from the ends of the curve's front, with curve_at's limited slope)
    sp = [(p[0], p[1]) for p in pts]
    fr = curve.front(sp)
    if len(fr) >= 2:
        lo = [v["wall_s"] for v in coupled if v["wall_s"] < fr[0][0]]
        hi = [v["wall_s"] for v in coupled if v["wall_s"] > fr[-1][0]]
        if lo:
            w = min(lo) / 1.3
            ax.loglog([w, fr[0][0]], [curve.curve_at(sp, w)[0], fr[0][1]], "--", color="C0",
                      lw=1, alpha=0.6, label="stock curve extended")
        if hi:
            w = max(hi) * 1.3
            ax.loglog([fr[-1][0], w], [fr[-1][1], curve.curve_at(sp, w)[0]], "--", color="C0",
                      lw=1, alpha=0.6, label=None if lo else "stock curve extended")
    markers = ["s", "D", "^", "v", "P", "X", "*"]
    for i, v in enumerate(coupled):
        ax.loglog(v["wall_s"], v[key], markers[i % len(markers)], color="C3", ms=8,
                  label="coupled (vpm)" if i == 0 else None)
        ax.annotate(v["name"], (v["wall_s"], v[key]), textcoords="offset points",
                    xytext=(6, -10), fontsize=8, color="C3")
    ax.set_xlabel("solver wall time (s)")
    t = sorted({v["time"] for v in scene.variants if v["time"] is not None})
    tl = (" at t = " + "/".join("%g" % x for x in t)) if t else ""
    ax.set_ylabel(scene.primary_label + tl)
    # long scene titles wrap instead of running off the figure
    ax.set_title(textwrap.fill(scene.title + ": error against wall time", 70), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if pts or coupled:
        ax.legend(fontsize=8, loc="best")
        # keep the labels inside
        ws = [p[0] for p in pts] + [v["wall_s"] for v in coupled]
        es = [p[1] for p in pts] + [v[key] for v in coupled]
        ax.set_xlim(min(ws) / 2.0, max(ws) * 3.0)
        ax.set_ylim(min(es) / 2.0, max(es) * 2.0)
    else:
        ax.text(0.5, 0.5, "no variant with a wall time and an error", ha="center",
                transform=ax.transAxes)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110, pil_kwargs={"optimize": True})
    plt.close(fig)
    return out_png


def fmt(x, f="%.3g"):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f % x
