"""Side-by-side pictures of a scene's field (z-vorticity), rendered off-screen with pyvista
from the OpenFOAM time directories (pyvista.POpenFOAMReader), with the vortex particles of
coupled runs (<time>/uniform/vpmParticles.csv) drawn over the field as points coloured by
their strength. pyvista draws each panel into an image of exactly the view's extent
(parallel projection); matplotlib lays the panels out with axes, titles and one shared
colour bar per quantity.
"""

import csv
import os

import numpy as np

# Without an X display VTK falls back to EGL after a warning; ask for EGL directly (Mesa's
# surfaceless EGL platform renders on the CPU: Debian's libegl1, libegl-mesa0,
# libgl1-mesa-dri). An explicit VTK_DEFAULT_OPENGL_WINDOW wins.
if not os.environ.get("DISPLAY") and "VTK_DEFAULT_OPENGL_WINDOW" not in os.environ:
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"

import pyvista as pv  # noqa: E402

pv.OFF_SCREEN = True

PANEL_PX = 520          # panel height in pixels (rendered image)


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


def time_dir(case_dir, t):
    """The name of the time directory of case_dir nearest to t (the latest if t is None)."""
    best = None
    for name in os.listdir(case_dir):
        try:
            v = float(name)
        except ValueError:
            continue
        if not os.path.isdir(os.path.join(case_dir, name)):
            continue
        key = -v if t is None else abs(v - t)
        if best is None or key < best[0]:
            best = (key, name, v)
    return (best[1], best[2]) if best else (None, None)


def read_field(case_dir, t, field):
    """(mesh, values at cells, time read) of the internal mesh at the time nearest to t;
    a vector field gives its z-component."""
    r = _reader(case_dir)
    times = list(r.time_values)
    if not times:
        raise ValueError(f"{case_dir}: the reader finds no time directory")
    tt = times[-1] if t is None else min(times, key=lambda x: abs(x - t))
    r.set_active_time_value(tt)
    if field not in r.cell_array_names:
        raise ValueError(f"{case_dir}: no field '{field}' at t = {tt:g} "
                         f"(fields: {', '.join(r.cell_array_names)})")
    r.disable_all_cell_arrays()
    r.enable_cell_array(field)
    r.disable_all_patch_arrays()
    r.enable_patch_array("internalMesh")
    data = r.read()
    mesh = data["internalMesh"]
    vals = np.asarray(mesh.cell_data[field])
    if vals.ndim == 2:
        vals = vals[:, 2]
    return mesh, vals, tt


def read_particles(case_dir, t):
    """Particles written with the time directory nearest to t: dict of arrays x, y, gamma
    (and sigma), or None. The file is the library's CSV (header x,y,gamma,sigma)."""
    name, _ = time_dir(case_dir, t)
    if name is None:
        return None
    p = os.path.join(case_dir, name, "uniform", "vpmParticles.csv")
    if not os.path.isfile(p):
        return None
    with open(p, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    head = [h.strip() for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float).reshape(-1, len(head))
    out = {h: data[:, i] for i, h in enumerate(head)}
    if "x" not in out or "y" not in out:
        return None
    out.setdefault("gamma", np.ones(len(out["x"])))
    return out


def _render_panel(mesh, vals, bounds, cmap, clim, parts, pcmap, pclim):
    xmin, xmax, ymin, ymax = bounds
    h = PANEL_PX
    w = max(64, int(round(h * (xmax - xmin) / (ymax - ymin))))
    m = mesh.copy(deep=False)
    m.cell_data["_f"] = vals
    m.set_active_scalars("_f", preference="cell")
    pl = pv.Plotter(off_screen=True, window_size=(w, h))
    pl.set_background("white")
    pl.add_mesh(m, scalars="_f", preference="cell", cmap=cmap, clim=clim, lighting=False,
                show_scalar_bar=False)
    ztop = mesh.bounds[5]
    if parts is not None and len(parts["x"]):
        # discs of radius 0.15..0.5 sigma, growing with sqrt(|gamma| / max |gamma|)
        g = parts["gamma"]
        gm = float(np.max(np.abs(g))) or 1.0
        sig = parts.get("sigma")
        if sig is None:
            sig = np.full(len(g), 0.01 * (ymax - ymin))
        r = sig * (0.15 + 0.35 * np.sqrt(np.abs(g) / gm))
        pts = np.column_stack([parts["x"], parts["y"], np.full(len(g), ztop + 1e-3)])
        poly = pv.PolyData(pts)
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


def side_by_side(panels, out_png, field_label, title=None):
    """panels: list of dicts {variant, case_dir, time, field, bounds (or None), subtitle}.
    Renders each with pyvista and writes one PNG with the panels side by side, the field's
    colour scale shared (symmetric about 0, the largest |value| over the panels' views)
    and, if any panel has particles, one colour scale for their strength."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    loaded = []
    for p in panels:
        mesh, vals, tt = read_field(p["case_dir"], p["time"], p["field"])
        b = p.get("bounds") or tuple(mesh.bounds[:4])
        parts = read_particles(p["case_dir"], tt)
        # the largest |value| among the cells whose centres are in view
        cc = mesh.cell_centers().points
        inside = ((cc[:, 0] >= b[0]) & (cc[:, 0] <= b[1]) & (cc[:, 1] >= b[2]) & (cc[:, 1] <= b[3]))
        vmax = float(np.max(np.abs(vals[inside]))) if inside.any() else float(np.max(np.abs(vals)))
        peak = float(np.max(vals[inside])) if inside.any() else float(np.max(vals))
        if parts is not None:
            k = ((parts["x"] >= b[0]) & (parts["x"] <= b[1]) & (parts["y"] >= b[2]) & (parts["y"] <= b[3]))
            parts = {key: a[k] for key, a in parts.items()} | {"n_total": len(k)}
        loaded.append(dict(p, mesh=mesh, vals=vals, t=tt, bounds=b, parts=parts, vmax=vmax, peak=peak))
    m = max(d["vmax"] for d in loaded) or 1.0
    cmap, clim = "RdBu_r", (-m, m)
    gam = [d["parts"]["gamma"] for d in loaded if d["parts"] is not None and len(d["parts"]["gamma"])]
    pcmap = pclim = None
    if gam:
        g = np.concatenate(gam)
        gmax, gmin = float(np.max(g)), float(np.min(g))
        if gmin >= -0.05 * abs(gmax):
            pcmap, pclim = "viridis", (0.0, gmax if gmax > 0 else 1.0)
        else:
            a = max(abs(gmin), abs(gmax))
            pcmap, pclim = "PiYG", (-a, a)
    for d in loaded:
        d["img"] = _render_panel(d["mesh"], d["vals"], d["bounds"], cmap, clim, d["parts"],
                                 pcmap, pclim)

    n = len(loaded)
    aspect = max((d["bounds"][1] - d["bounds"][0]) / (d["bounds"][3] - d["bounds"][2]) for d in loaded)
    pw = 3.6 * min(max(aspect, 0.6), 2.5)
    fig, axes = plt.subplots(1, n, figsize=(pw * n + 1.6 + (1.0 if gam else 0), 4.3),
                             squeeze=False, constrained_layout=True)
    for ax, d in zip(axes[0], loaded):
        b = d["bounds"]
        ax.imshow(d["img"], extent=(b[0], b[1], b[2], b[3]), origin="upper", interpolation="nearest")
        ax.set_xlim(b[0], b[1])
        ax.set_ylim(b[2], b[3])
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        sub = d.get("subtitle") or ""
        line2 = f"t = {d['t']:g}, max {field_label} = {d['peak']:.3g}"
        if d["parts"] is not None:
            line2 += f", {d['parts']['n_total']} particles"
        ax.set_title(f"{d['variant']}\n{sub}\n{line2}" if sub else f"{d['variant']}\n{line2}",
                     fontsize=9)
    axes[0][0].set_ylabel("y")
    if gam:
        cb2 = fig.colorbar(ScalarMappable(Normalize(*pclim), pcmap), ax=axes[0].tolist(),
                           shrink=0.85, pad=0.01)
        cb2.set_label("particle strength Γ (discs, size ∝ √|Γ|)")
    cb = fig.colorbar(ScalarMappable(Normalize(*clim), cmap), ax=axes[0].tolist(), shrink=0.85,
                      pad=0.01)
    cb.set_label(field_label + " (one scale for all panels)")
    if title:
        fig.suptitle(title, fontsize=11)
    for dpi in (100, 80, 64, 50):   # keep the picture under 300 kB
        fig.savefig(out_png, dpi=dpi, pil_kwargs={"optimize": True})
        if os.path.getsize(out_png) < 300_000:
            break
    plt.close(fig)
    return [dict(variant=d["variant"], t=d["t"], peak=d["peak"],
                 particles=(d["parts"]["n_total"] if d["parts"] is not None else None))
            for d in loaded]
