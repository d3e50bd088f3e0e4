"""Scenes and their variants, in the report's common schema.

A scene is a folder cases/<scene>/. It takes part in the report by providing either

1. ``report.py``, a module with
   - ``TITLE`` (str), optional ``DESCRIPTION`` (str, markdown);
   - ``MEASURES``: the scene's error measures in table order, a list of dicts
     ``{key, label, fmt}`` (fmt a %-format such as "%.3f"; optional ``better``:
     "lower" (default), "higher" or "one" (1 is perfect), shown in the table header);
   - ``PRIMARY``: the key of the measure plotted against wall time (lower is better);
   - ``variants()`` -> list of dicts, one per variant:
       name (str), kind ("stock" or "coupled"), wall_s (solver wall time, s),
       cells (int), time (the flow time the measures and pictures are taken at),
       case_dir (the OpenFOAM case folder of the run, or None), one entry per
       MEASURES key (float or None), optional label (str, e.g. "h = 0.1").
     It raises ``NoResults("why")`` (or returns []) when the scene has not run yet;
   - optional ``FIELD`` (default "vorticity": a volVectorField, its z-component is shown,
     or a volScalarField), ``FIELD_LABEL``;
   - optional ``view(variant)`` -> (xmin, xmax, ymin, ymax), the region the pictures show
     (default: the whole mesh);
   - optional ``vortex(variant, t)`` -> (xmin, xmax, ymin, ymax), where the vortex is at
     time t: the pictures' colour scale is the largest |value| inside it (default: the
     view), not an airfoil's boundary layer;
   - optional ``ANIMATION_VIEW`` = (xmin, xmax, ymin, ymax), the fixed region of the
     animation of the vortex passing (report/<scene>/vortex.gif; default: the whole mesh),
     whose frames are the coupled run's written times;
   - optional ``pictures(variants)`` -> the variant names to show side by side
     (default: stock coarsest, stock finest, coupled coarsest, see default_pictures);
   - optional ``notes()`` -> list of markdown strings printed under the scene's heading.
2. or ``report.csv``: one row per variant with the columns
   ``name,kind,cells,wall_s,time,case_dir`` then one column per error measure (the first
   is PRIMARY; the column names are the labels; case_dir relative to the scene folder, may
   be empty). An optional first line ``# title: ...`` gives the title.

Anything else under cases/ is listed in the report as a scene without results yet.

The run each result came from is the scene folder's runs.csv (post/provenance.py, written
by its ./analyse), or, when post/results.py had to rerun ./analyse over runs/, that
rerun's: ``Scene.provenance`` holds its rows.
"""

import csv
import importlib.util
import math
import os
import sys


class NoResults(Exception):
    """Raised by a scene's variants() when there is nothing to report yet."""


class Scene:
    def __init__(self, name, folder):
        self.name, self.dir = name, folder
        self.title = name
        self.description = ""
        self.measures = []          # [{key, label, fmt, better}]
        self.primary = None
        self.variants = []
        self.notes = []
        self.field, self.field_label = "vorticity", None
        self.view = None            # callable(variant) -> bounds, or None
        self.vortex = None          # callable(variant, t) -> bounds, or None
        self.animation_view = None  # bounds, or None (the whole mesh)
        self.pick = None            # callable(variants) -> names, or None
        self.status = "ok"          # ok | no-results | no-provider | error
        self.message = ""
        self.source = None          # the file the scene's results came from
        self.provenance = []        # runs.csv's rows: the Allrun and date of each variant

    def measure(self, key):
        for m in self.measures:
            if m["key"] == key:
                return m
        return None

    @property
    def primary_label(self):
        m = self.measure(self.primary)
        return m["label"] if m else self.primary

    def stock(self):
        return [v for v in self.variants if v["kind"] == "stock"]

    def coupled(self):
        return [v for v in self.variants if v["kind"] == "coupled"]


def _float(x):
    if x is None:
        return None
    if isinstance(x, str):
        x = x.strip()
        if not x:
            return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _normalise(scene, raw):
    out = []
    for i, v in enumerate(raw):
        if not isinstance(v, dict):
            raise ValueError(f"variant {i}: expected a dict, got {type(v).__name__}")
        for k in ("name", "kind"):
            if not v.get(k):
                raise ValueError(f"variant {i}: missing '{k}'")
        kind = str(v["kind"]).lower()
        if kind not in ("stock", "coupled"):
            raise ValueError(f"variant {v['name']}: kind must be 'stock' or 'coupled', "
                             f"not {v['kind']!r}")
        d = dict(v)
        d["name"], d["kind"] = str(v["name"]), kind
        d["wall_s"] = _float(v.get("wall_s"))
        cells = _float(v.get("cells"))
        d["cells"] = int(cells) if cells is not None else None
        d["time"] = _float(v.get("time"))
        cd = v.get("case_dir")
        if cd:
            cd = str(cd)
            if not os.path.isabs(cd):
                cd = os.path.join(scene.dir, cd)
            d["case_dir"] = cd if os.path.isdir(cd) else None
        else:
            d["case_dir"] = None
        for m in scene.measures:
            d[m["key"]] = _float(v.get(m["key"]))
        d.setdefault("label", "")
        out.append(d)
    names = [d["name"] for d in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError("duplicate variant names: " + ", ".join(sorted(dup)))
    # stock by size, then coupled by size
    out.sort(key=lambda d: (d["kind"] != "stock", d["cells"] or 0, d["wall_s"] or 0, d["name"]))
    return out


def _load_module(scene, path):
    modname = "vpm_scene_report_" + "".join(c if c.isalnum() else "_" for c in scene.name)
    spec = importlib.util.spec_from_file_location(modname, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[modname] = mod
    # (a scene's shared code is in post/, which the module imports; no scene folder goes
    # on sys.path)
    spec.loader.exec_module(mod)
    return mod


def _from_module(scene, path):
    scene.source = path
    mod = _load_module(scene, path)
    scene.title = getattr(mod, "TITLE", scene.name)
    scene.description = getattr(mod, "DESCRIPTION", "")
    scene.measures = [dict(key=m["key"], label=m.get("label", m["key"]), fmt=m.get("fmt", "%.4g"),
                           better=m.get("better", "lower")) for m in getattr(mod, "MEASURES", [])]
    scene.primary = getattr(mod, "PRIMARY", scene.measures[0]["key"] if scene.measures else None)
    if scene.primary is None or not scene.measure(scene.primary):
        raise ValueError(f"{path}: PRIMARY {scene.primary!r} is not one of MEASURES")
    scene.field = getattr(mod, "FIELD", "vorticity")
    scene.field_label = getattr(mod, "FIELD_LABEL", None)
    scene.view = getattr(mod, "view", None)
    scene.vortex = getattr(mod, "vortex", None)
    scene.animation_view = getattr(mod, "ANIMATION_VIEW", None)
    scene.pick = getattr(mod, "pictures", None)
    try:
        raw = mod.variants()
    except NoResults as e:
        scene.status, scene.message = "no-results", str(e)
        return
    except Exception as e:  # the module's own NoResults (it may not import ours)
        if type(e).__name__ == "NoResults":
            scene.status, scene.message = "no-results", str(e)
            return
        raise
    if hasattr(mod, "notes"):
        scene.notes = list(mod.notes())
    scene.variants = _normalise(scene, raw or [])
    if not scene.variants:
        scene.status, scene.message = "no-results", "its report.py lists no variants yet"


FIXED = ["name", "kind", "cells", "wall_s", "time", "case_dir"]


def _from_csv(scene, path):
    scene.source = path
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    body = []
    for ln in lines:
        if ln.startswith("#"):
            if ln[1:].strip().lower().startswith("title:"):
                scene.title = ln[1:].strip()[6:].strip()
            continue
        if ln.strip():
            body.append(ln)
    rows = list(csv.DictReader(body))
    if not body:
        scene.status, scene.message = "no-results", "its report.csv has no rows yet"
        return
    cols = next(csv.reader(body[:1]))
    missing = [c for c in FIXED if c not in cols]
    if missing:
        raise ValueError(f"{path}: missing columns {', '.join(missing)} "
                         f"(expected {','.join(FIXED)},<measures...>)")
    extra = [c for c in cols if c not in FIXED]
    if not extra:
        raise ValueError(f"{path}: no error-measure column after {','.join(FIXED)}")
    scene.measures = [dict(key=c, label=c, fmt="%.4g", better="lower") for c in extra]
    scene.primary = extra[0]
    scene.variants = _normalise(scene, rows)
    if not scene.variants:
        scene.status, scene.message = "no-results", "its report.csv has no rows yet"


def load_scene(name, folder):
    from . import provenance, results
    scene = Scene(name, folder)
    mod = os.path.join(folder, "report.py")
    tab = os.path.join(folder, "report.csv")
    key = os.path.abspath(folder)
    results.RERUN_PROVENANCE.pop(key, None)
    try:
        if os.path.isfile(mod):
            _from_module(scene, mod)
        elif os.path.isfile(tab):
            _from_csv(scene, tab)
        else:
            scene.status = "no-provider"
            scene.message = "it provides neither report.py nor report.csv yet"
        scene.provenance = results.RERUN_PROVENANCE.pop(key, None) or provenance.read(folder)
    except Exception as e:  # reported in REPORT.md and by the exit status
        import traceback
        scene.status = "error"
        scene.message = f"{type(e).__name__}: {e}"
        scene.traceback = traceback.format_exc()
    return scene


def discover(cases_dir):
    """Every folder under cases_dir (sorted): [(name, path)]."""
    if not os.path.isdir(cases_dir):
        return []
    return [(n, os.path.join(cases_dir, n)) for n in sorted(os.listdir(cases_dir))
            if os.path.isdir(os.path.join(cases_dir, n)) and not n.startswith((".", "_"))]


def default_pictures(scene):
    """Stock on its coarsest and finest mesh and the coarsest coupled run, among the
    variants whose OpenFOAM results are on disk."""
    have = [v for v in scene.variants if v["case_dir"]]
    stock = sorted((v for v in have if v["kind"] == "stock"), key=lambda v: v["cells"] or 0)
    coupled = sorted((v for v in have if v["kind"] == "coupled"), key=lambda v: v["cells"] or 0)
    out = []
    if stock:
        out.append(stock[0])
        if len(stock) > 1:
            out.append(stock[-1])
    if coupled:
        out.append(coupled[0])
    return out


def picture_variants(scene):
    if scene.pick:
        names = list(scene.pick(scene.variants))
        by = {v["name"]: v for v in scene.variants}
        return [by[n] for n in names if n in by and by[n]["case_dir"]]
    return default_pictures(scene)
