"""A scene's vorticity pictures: the variants side by side at the table's time
(report/<scene>/vorticity.png) and a short animation of the vortex passing
(report/<scene>/vortex.gif).

What a panel shows:

- a stock run (or any run without particles): its cells' z-vorticity, read from the
  OpenFOAM time directory (pyvista.POpenFOAMReader) and rendered off-screen with pyvista,
  cells flat (no interpolation);
- a coupled run: the total vorticity the run carries, on a raster of the panel's pixels:
  the particles' omega^ computed by the library (`vpm vorticity`, post/particles.py) plus
  the mesh's omega~ = curl(Utilde) (the solver's `vorticity` minus `vorticityHat`)
  interpolated linearly from the cells; the coarse cells alone would show the particles'
  vortex smeared over them;
- a coupled run that wrote no vorticityHat (omega~ unknown): its `vorticity` cells with
  the particles over them as discs coloured by their strength Gamma.

All panels share one colour scale, symmetric about 0 and set by the vortex: the largest
|omega_z| inside the box where the scene says the vortex is (report.py's vortex(), default
the panel's view), not by an airfoil's boundary layer. pyvista draws each cell panel into
an image of exactly the view's extent (parallel projection); matplotlib lays the panels
out with axes, titles and the colour bars, and writes the GIF (PillowWriter).
"""

import os

import numpy as np

from . import foam, particles

# Without an X display VTK falls back to EGL after a warning; ask for EGL directly (Mesa's
# surfaceless EGL platform renders on the CPU: Debian's libegl1, libegl-mesa0,
# libgl1-mesa-dri). An explicit VTK_DEFAULT_OPENGL_WINDOW wins.
if not os.environ.get("DISPLAY") and "VTK_DEFAULT_OPENGL_WINDOW" not in os.environ:
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"

import pyvista as pv  # noqa: E402

pv.OFF_SCREEN = True

PANEL_PX = 520          # panel height in pixels (rendered image and raster)
CMAP = "RdBu_r"


def _reader(case_dir):
    cd = os.path.join(case_dir, "system", "controlDict")
    if not os.path.isfile(cd):
        raise FileNotFoundError(f"{case_dir}: no system/controlDict")
    r = pv.POpenFOAMReader(cd)
    if os.path.isdir(os.path.join(case_dir, "processor0")):
        # a parallel run: read the decomposed case if it has later times than the root
        d = pv.POpenFOAMReader(cd)
        d.case_type = "decomposed"
        if _times(d) and (not _times(r) or max(_times(d)) > max(_times(r))):
            r = d
    r.cell_to_point_creation = False
    return r


def _times(r):
    try:
        return list(r.time_values)
    except Exception:
        return []


def read_field(case_dir, t, fields):
    """(internal mesh, {field: values at cells}, time read) at the time nearest to t (the
    latest if t is None); a vector field gives its z-component. A field missing at that
    time is left out of the dict, except the first, which must be there."""
    r = _reader(case_dir)
    times = list(r.time_values)
    if not times:
        raise ValueError(f"{case_dir}: the reader finds no time directory")
    tt = times[-1] if t is None else min(times, key=lambda x: abs(x - t))
    r.set_active_time_value(tt)
    have = list(r.cell_array_names)
    if fields[0] not in have:
        raise ValueError(f"{case_dir}: no field '{fields[0]}' at t = {tt:g} "
                         f"(fields: {', '.join(have)})")
    r.disable_all_cell_arrays()
    for f in fields:
        if f in have:
            r.enable_cell_array(f)
    r.disable_all_patch_arrays()
    r.enable_patch_array("internalMesh")
    mesh = r.read()["internalMesh"]
    vals = {}
    for f in fields:
        if f in mesh.cell_data:
            v = np.asarray(mesh.cell_data[f])
            vals[f] = v[:, 2] if v.ndim == 2 else v
    return mesh, vals, tt


def _inside(x, y, box):
    return (x >= box[0]) & (x <= box[1]) & (y >= box[2]) & (y <= box[3])


def _extreme(values, mask):
    """The value of largest magnitude among values[mask] (all of them if mask is empty),
    ignoring NaN; 0 for none."""
    v = values[mask] if mask.any() else values
    v = v[np.isfinite(v)]
    return float(v[np.argmax(np.abs(v))]) if len(v) else 0.0


def _pixels(bounds, px):
    """(width, height) in pixels of a panel px pixels high."""
    xmin, xmax, ymin, ymax = bounds
    return max(64, int(round(px * (xmax - xmin) / (ymax - ymin)))), px


def _raster_points(bounds, z, px):
    """The centres of the panel's pixels, (ny * nx, 3), row by row from the bottom."""
    (nx, ny), (xmin, xmax, ymin, ymax) = _pixels(bounds, px), bounds
    x = xmin + (np.arange(nx) + 0.5) * (xmax - xmin) / nx
    y = ymin + (np.arange(ny) + 0.5) * (ymax - ymin) / ny
    X, Y = np.meshgrid(x, y)
    return np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z)]), (ny, nx)


def total_vorticity(mesh, omega_tilde, particles_csv, bounds, px=PANEL_PX):
    """The total vorticity omega^ + omega~ on the panel's raster, (ny, nx), NaN outside the
    mesh (an airfoil): omega^ of the particles by `vpm vorticity`, omega~ interpolated
    linearly from the cells (cell values averaged to the points, then probed)."""
    zmid = 0.5 * (mesh.bounds[4] + mesh.bounds[5])
    pts, shape = _raster_points(bounds, zmid, px)
    m = mesh.copy(deep=False)
    m.cell_data["_wt"] = omega_tilde
    probed = pv.PolyData(pts).sample(m.cell_data_to_point_data())
    wt = np.asarray(probed.point_data["_wt"], dtype=float)
    valid = np.asarray(probed.point_data["vtkValidPointMask"]).astype(bool)
    total = np.where(valid, wt, np.nan)
    if particles_csv is not None:
        total[valid] += particles.vorticity(particles_csv, pts[valid])
    return total.reshape(shape)


def _render_cells(mesh, vals, bounds, clim, parts=None, pclim=None, pcmap=None, px=PANEL_PX):
    """A pyvista screenshot of the cells (flat) in the view, with particle discs."""
    xmin, xmax, ymin, ymax = bounds
    w, h = _pixels(bounds, px)
    m = mesh.copy(deep=False)
    m.cell_data["_f"] = vals
    m.set_active_scalars("_f", preference="cell")
    pl = pv.Plotter(off_screen=True, window_size=(w, h))
    pl.set_background((0.75, 0.75, 0.75))   # outside the mesh (an airfoil), as the rasters
    pl.add_mesh(m, scalars="_f", preference="cell", cmap=CMAP, clim=clim, lighting=False,
                show_scalar_bar=False)
    ztop = mesh.bounds[5]
    if parts is not None and particles.count(parts):
        # discs of radius 0.15..0.5 sigma, growing with sqrt(|gamma| / max |gamma|)
        g = parts["gamma"]
        gm = float(np.max(np.abs(g))) or 1.0
        r = parts["sigma"] * (0.15 + 0.35 * np.sqrt(np.abs(g) / gm))
        poly = pv.PolyData(np.column_stack([parts["x"], parts["y"], np.full(len(g), ztop + 1e-3)]))
        poly.point_data["_r"] = r
        poly.point_data["_g"] = g
        discs = poly.glyph(geom=pv.Disc(inner=0.0, outer=1.0, c_res=12), scale="_r",
                           orient=False, factor=1.0)
        pl.add_mesh(discs, scalars="_g", cmap=pcmap, clim=pclim, lighting=False,
                    show_scalar_bar=False)
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    cam = pl.camera
    cam.parallel_projection = True
    cam.focal_point = (cx, cy, 0.0)
    cam.position = (cx, cy, ztop + 10.0)
    cam.up = (0.0, 1.0, 0.0)
    cam.parallel_scale = 0.5 * (ymax - ymin)
    pl.renderer.ResetCameraClippingRange()
    img = pl.screenshot(return_img=True)
    pl.close()
    return img


def load_panel(p, px=PANEL_PX):
    """Read what a panel px pixels high shows. p: {variant, case_dir, time, field, bounds
    (or None), vortex (box or None), subtitle}. Adds mesh, t, bounds, vortex, kind ("cells",
    "total" or "cells+particles"), values (the cells' field; omega~ for "total"), raster
    ("total": omega^ + omega~ on the panel's pixels), parts (particles in view), n_particles
    and peak (the vortex's signed extreme value)."""
    mesh, vals, tt = read_field(p["case_dir"], p["time"], [p["field"], "vorticityHat"])
    b = p.get("bounds") or tuple(mesh.bounds[:4])
    box = p.get("vortex") or b
    name = foam.time_name(p["case_dir"], tt)
    parts = particles.at(p["case_dir"], name) if name else None
    d = dict(p, mesh=mesh, t=tt, bounds=b, vortex=box, parts=None, px=px,
             n_particles=particles.count(parts) if parts is not None else None)
    if parts is not None and "vorticityHat" in vals and p["field"] == "vorticity":
        d["kind"] = "total"
        d["values"] = vals["vorticity"] - vals["vorticityHat"]
        d["raster"] = total_vorticity(mesh, d["values"], particles.path_at(p["case_dir"], name), b, px)
        ny, nx = d["raster"].shape
        x = b[0] + (np.arange(nx) + 0.5) * (b[1] - b[0]) / nx
        y = b[2] + (np.arange(ny) + 0.5) * (b[3] - b[2]) / ny
        X, Y = np.meshgrid(x, y)
        d["peak"] = _extreme(d["raster"], _inside(X, Y, box))
    else:
        d["kind"] = "cells" if parts is None else "cells+particles"
        d["values"] = vals[p["field"]]
        cc = mesh.cell_centers().points
        d["peak"] = _extreme(d["values"], _inside(cc[:, 0], cc[:, 1], box))
        if parts is not None:
            d["parts"] = particles.inside(parts, b)
    return d


def _particle_scale(loaded):
    gam = [d["parts"]["gamma"] for d in loaded if d["parts"] is not None and particles.count(d["parts"])]
    if not gam:
        return None, None
    g = np.concatenate(gam)
    gmax, gmin = float(np.max(g)), float(np.min(g))
    if gmin >= -0.05 * abs(gmax):
        return "viridis", (0.0, gmax if gmax > 0 else 1.0)
    a = max(abs(gmin), abs(gmax))
    return "PiYG", (-a, a)


def _draw(ax, d, clim, pcmap, pclim):
    """Draw a loaded panel into a matplotlib axes; returns the image artist."""
    b = d["bounds"]
    if d["kind"] == "total":
        import matplotlib
        cmap = matplotlib.colormaps[CMAP].copy()
        cmap.set_bad("0.75")   # outside the mesh (an airfoil)
        im = ax.imshow(d["raster"], extent=b, origin="lower", cmap=cmap, vmin=clim[0],
                       vmax=clim[1], interpolation="nearest")
    else:
        img = _render_cells(d["mesh"], d["values"], b, clim, d["parts"], pclim, pcmap, d["px"])
        im = ax.imshow(img, extent=b, origin="upper", interpolation="nearest")
    ax.set_xlim(b[0], b[1])
    ax.set_ylim(b[2], b[3])
    ax.set_aspect("equal")
    return im


def _what(d):
    """What a panel draws, in a few words."""
    n = d["n_particles"]
    return {"total": f"total ω_z: {n} particles' ω̂ (vpm vorticity) + mesh's ω̃",
            "cells": "the cells' ω_z",
            "cells+particles": f"the cells' ω_z, {n} particles as discs"}[d["kind"]]


def _save_small(fig, out_png, limit=300_000):
    for dpi in (100, 80, 64, 50):   # keep the picture under 300 kB
        fig.savefig(out_png, dpi=dpi, pil_kwargs={"optimize": True})
        if os.path.getsize(out_png) < limit:
            break


def colour_limit(loaded):
    """The shared symmetric colour limit: the largest |peak| of the panels' vortices."""
    return max(abs(d["peak"]) for d in loaded) or 1.0


def side_by_side(panels, out_png, field_label, title=None):
    """panels: list of dicts {variant, case_dir, time, field, bounds, vortex, subtitle}
    (load_panel). Writes one PNG with the panels side by side on the vortex's symmetric
    colour scale and, if a panel draws particles, one colour scale for their strength.
    Returns [{variant, t, peak, particles, kind}]."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    loaded = [load_panel(p) for p in panels]
    m = colour_limit(loaded)
    clim = (-m, m)
    pcmap, pclim = _particle_scale(loaded)
    n = len(loaded)
    aspect = max((d["bounds"][1] - d["bounds"][0]) / (d["bounds"][3] - d["bounds"][2]) for d in loaded)
    pw = 3.6 * min(max(aspect, 0.6), 2.5)
    fig, axes = plt.subplots(1, n, figsize=(pw * n + 1.6 + (1.0 if pcmap else 0), 4.5),
                             squeeze=False, constrained_layout=True)
    for ax, d in zip(axes[0], loaded):
        _draw(ax, d, clim, pcmap, pclim)
        ax.set_xlabel("x")
        sub = d.get("subtitle") or ""
        line2 = f"t = {d['t']:g}, vortex peak {field_label} = {d['peak']:.3g}"
        lines = [d["variant"]] + ([sub] if sub else []) + [line2, _what(d)]
        ax.set_title("\n".join(lines), fontsize=8)
    axes[0][0].set_ylabel("y")
    if pcmap:
        cb2 = fig.colorbar(ScalarMappable(Normalize(*pclim), pcmap), ax=axes[0].tolist(),
                           shrink=0.85, pad=0.01)
        cb2.set_label("particle strength Γ (discs, size ∝ √|Γ|)")
    cb = fig.colorbar(ScalarMappable(Normalize(*clim), CMAP), ax=axes[0].tolist(), shrink=0.85,
                      pad=0.01)
    cb.set_label(field_label + " (one scale, set by the vortex)")
    if title:
        fig.suptitle(title, fontsize=11)
    _save_small(fig, out_png)
    plt.close(fig)
    return [dict(variant=d["variant"], t=d["t"], peak=d["peak"], particles=d["n_particles"],
                 kind=d["kind"]) for d in loaded]


def frame_times(case_dir, field="vorticity"):
    """The written times of a run that have `field`."""
    return [t for t, name in foam.time_dirs(case_dir)
            if os.path.isfile(os.path.join(case_dir, name, field))]


def animation(rows, times, out_gif, field_label, title=None, seconds_per_frame=0.6, px=240):
    """A GIF of the vortex passing: one row per variant (stacked; the view is wide), one
    frame per time of `times`. rows: list of dicts {variant, case_dir, field, bounds,
    vortex(t) -> box or None}; each frame shows every row at its time nearest to t. The
    colour scale is the vortex's over all frames and rows. Returns the frame count."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    frames = []
    for t in times:
        frames.append([load_panel(dict(r, time=t, vortex=r["vortex"](t) if r.get("vortex") else None), px)
                       for r in rows])
    m = max(colour_limit(f) for f in frames)
    clim = (-m, m)
    pcmap, pclim = _particle_scale([d for f in frames for d in f])
    b = frames[0][0]["bounds"]
    aspect = (b[1] - b[0]) / (b[3] - b[2])
    w = 7.5
    fig, axes = plt.subplots(len(rows), 1, figsize=(w, len(rows) * w / aspect * 0.95 + 1.0),
                             squeeze=False, constrained_layout=True)
    fig.colorbar(ScalarMappable(Normalize(*clim), CMAP), ax=axes[:, 0].tolist(), shrink=0.8,
                 pad=0.01).set_label(field_label)
    writer = PillowWriter(fps=1.0 / seconds_per_frame)
    with writer.saving(fig, out_gif, dpi=72):
        for f in frames:
            for ax, d in zip(axes[:, 0], f):
                ax.clear()
                _draw(ax, d, clim, pcmap, pclim)
                ax.set_title(f"{d['variant']}, t = {d['t']:g}: {_what(d)}", fontsize=8)
                ax.tick_params(labelsize=7)
            if title:
                fig.suptitle(title, fontsize=9)
            writer.grab_frame()
    plt.close(fig)
    return len(frames)
