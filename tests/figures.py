"""Where each figure of README.md and the case READMEs comes from (tests/test_published_figures.py).

FIGURES: one entry per figure quoted in the text: `fig(document, phrase, results file,
value)`. The phrase is the text around the figure with `{v}` where the figure is (spaces
match any run of white space, so a phrase may wrap); the value is a function of the
results (`Data`), usually `col(...)`, a column of the row whose columns have the given
values. `variants` names the runs the figure comes from (their Allrun and date must be
named in the document's section), `ratio=True` says that the figure divides or compares
figures of those variants (they must be of one Allrun). `run=(command, date)` is for
results without a runs.csv (the benchmark): the section must name both.

TABLES: one entry per table: `table(document, header line, results file, first cells,
columns)`, the columns after the first as functions of the row's index giving the list of
values the cell prints (None: not a result, not checked; []: empty).

When a results file is replaced by a new run's, the documents' figures and dates change
with it and this test says where.
"""

import csv
import math
import os
import re

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NUM = r"[−-]?\+?\d[\d,]*(?:\.\d+)?(?:e[−-]?\d+)?"


class Data:
    _cache = {}

    @classmethod
    def rows(cls, path):
        if path not in cls._cache:
            with open(os.path.join(REPO, path), newline="", encoding="utf-8") as f:
                cls._cache[path] = list(csv.DictReader(f))
        return cls._cache[path]

    @classmethod
    def text(cls, path):
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            return f.read()


def where(path, **match):
    rows = [r for r in Data.rows(path)
            if all(_eq(r.get(k.replace("__", "-")), v) for k, v in match.items())]
    if not rows:
        raise KeyError(f"{path}: no row with {match}")
    return rows


def _eq(cell, want):
    if isinstance(want, (int, float)) and not isinstance(want, bool):
        try:
            return math.isclose(float(cell), want, rel_tol=1e-9, abs_tol=1e-12)
        except (TypeError, ValueError):
            return False
    return cell == want


def col(path, column, **match):
    """The column's value in the one row with those columns' values."""
    rows = where(path, **match)
    if len(rows) != 1:
        raise KeyError(f"{path}: {len(rows)} rows with {match}")
    return float(rows[0][column])


def colmax(path, column, **match):
    return max(float(r[column]) for r in where(path, **match) if r[column] not in ("", None))


def colmin(path, column, **match):
    return min(float(r[column]) for r in where(path, **match) if r[column] not in ("", None))


def last_t(path, column, variant):
    """The column at the variant's last written time (the channel scenes' results.csv)."""
    rs = where(path, variant=variant)
    return float(max(rs, key=lambda r: float(r["t"]))[column])


def field(path, column, key, variant):
    """A number inside a text cell: 'X_v -2.50: 1.0117; ...' or 'max 2.8997; l2 ...'."""
    cell = where(path, variant=variant)[0][column]
    m = re.search(re.escape(key) + r":? (" + NUM + ")", cell)
    if not m:
        raise KeyError(f"{path}: {variant} {column} has no {key!r}")
    return float(m.group(1))


def md(path, pattern):
    """A number in a markdown results file (group 1 of the pattern)."""
    m = re.search(pattern, Data.text(path))
    if not m:
        raise KeyError(f"{path}: no {pattern!r}")
    return float(m.group(1).replace("−", "-"))


def md_numbers(path, pattern):
    return [float(x) for x in re.findall(pattern, Data.text(path))]


def cl_at(variant, xv):
    """C_l of the variant at X_v = xv (the BVI's lift.csv)."""
    for r in Data.rows("cases/bvi-naca0012/lift.csv"):
        if math.isclose(float(r["X_v"]), xv, abs_tol=1e-9) and r["Cl_" + variant]:
            return float(r["Cl_" + variant])
    raise KeyError(f"lift.csv: no C_l of {variant} at X_v = {xv}")


def lift_diff(variant, against="stock-fine", lo=-2.0, hi=2.0):
    """(the largest |C_l − C_l(against)| for X_v in [lo, hi] with its sign, its X_v), from
    the BVI's lift.csv."""
    best = None
    for r in Data.rows("cases/bvi-naca0012/lift.csv"):
        x = float(r["X_v"])
        a, b = r["Cl_" + variant], r["Cl_" + against]
        if lo <= x <= hi and a and b:
            d = float(a) - float(b)
            if best is None or abs(d) > abs(best[0]):
                best = (d, x)
    return best


class Entry:
    ratio = False

    def what(self):
        return self.label


class Fig(Entry):
    def __init__(self, doc, phrase, file, get, variants=None, ratio=False, run=None):
        self.doc, self.file, self.get, self.variants, self.ratio, self.run = (
            doc, file, get, variants, ratio, run)
        self.label = phrase
        lit = re.escape(" ".join(phrase.split()).replace("{v}", "\0"))
        lit = re.sub(r"(\\ )+", r"\\s+", lit)
        self.pattern = lit.replace("\0", "(?P<v>" + NUM + ")")

    def value(self):
        return self.get()


class Table(Entry):
    def __init__(self, doc, header, file, rows, columns, variants=None, run=None):
        self.doc, self.header, self.file, self.rows, self.columns = doc, header, file, rows, columns
        self.variants, self.run = variants, run
        self.label = f"the table {header[:50]!r}"

    def expected(self, i):
        return [c(i) for c in self.columns]


fig, table = Fig, Table

CV = "cases/convected-vortex/results.csv"
CC = "cases/compressible-vortex/results.csv"
CCB = "cases/compressible-vortex/balances.csv"
EV = "cases/compressible-vortex/every-step/results.csv"
EVB = "cases/compressible-vortex/every-step/balances.csv"
BVI = "cases/bvi-naca0012/results.csv"
BVIMD = "cases/bvi-naca0012/results.md"
NACA = "cases/naca0021-seeding/results.csv"
NACAT = "cases/naca0021-seeding/timeseries.csv"
LARGE = "bench/results/2026-12-13-large.csv"
LARGEMD = "bench/results/2026-12-13-large.md"
ALLMD = "bench/results/2026-12-13.md"
BENCH_LARGE = ("vpm bench --sizes 1e6,1e4:1e6", "2026-12-13")
BENCH_ALL = ("bench/run.sh --tols 1e-3,1e-5,1e-6,1e-9", "2026-12-13")

CHANNEL = ["stock-h0.1", "stock-h0.05", "stock-h0.025", "vpm-h0.1", "vpm-h0.1-dt4", "vpm-h0.05"]
INVISCID = ["stock-coarse", "stock-medium", "stock-fine", "vpm-coarse", "vpm-coarse-dt2",
            "stock-coarseup", "vpm-coarseup"]
RANS = ["rans-stock-coarse", "rans-stock-fine", "rans-vpm-coarse"]
NACA_VARIANTS = ["stock-coarse", "stock-fine", "vpm-coarse", "vpm-coarse-every2"]


def at5(column, variant):
    return lambda: col(CV, column, variant=variant, t=5)


def cc_last(column, variant):
    return lambda: last_t(CC, column, variant)


def wall_ratio(path, num, den, t=None):
    """wall_s of num over wall_s of den (the channel scenes: the same for every t)."""
    if t is None:
        return lambda: last_t(path, "wall_s", num) / last_t(path, "wall_s", den)
    return lambda: col(path, "wall_s", variant=num, t=t) / col(path, "wall_s", variant=den, t=t)


def cells_peak(variant):
    """The NACA 0021 scene's peak 3c at the cell centres: the largest over the written
    times (timeseries.csv, as report.py and analyse's peak3c_cells_max take it)."""
    return colmax(NACAT, "peak3c_cells", variant=variant)


def large(column, case, tol, gradient, threads):
    return col(LARGE, column, case=case, tol=tol, gradient=gradient, threads=threads)


def scaling(column):
    """time(1 thread) / time(2 threads) of every large case, as the benchmark tables it."""
    out = []
    for case in ("pp 1e6", "1e4→1e6"):
        for tol in ("1e-5", "1e-6"):
            for g in ("false", "true"):
                out.append(large(column, case, tol, g, "1") / large(column, case, tol, g, "2"))
    return out


FIGURES = [
    # README.md: the NACA 0021 and BVI lines of "What exists today"
    fig("README.md", "coupled coarse {v}× faster than stock fine", NACA,
        lambda: col(NACA, "speedup_vs_fine", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("README.md", "same cell centres as stock's, {v} of stock fine's", NACA,
        lambda: cells_peak("vpm-coarse") / cells_peak("stock-fine"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("README.md", "(stock coarse {v};", NACA,
        lambda: cells_peak("stock-coarse") / cells_peak("stock-fine"),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("README.md", "; {v} with the particles' own centres)", NACA,
        lambda: col(NACA, "peak3c_max", variant="vpm-coarse") / cells_peak("stock-fine"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("README.md", "circulation within {v}% through the seeding", NACA,
        lambda: 100 * col(NACA, "circ_drift_seeding", variant="vpm-coarse"),
        variants=["vpm-coarse"]),
    fig("README.md", "lift history is within {v} of stock fine's", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("README.md", "X_v ∈ [−2, 2], {v}× faster than stock fine", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("README.md", "Its largest difference, at X_v = {v}, is one", BVI,
        lambda: lift_diff("vpm-coarse")[1], variants=["vpm-coarse", "stock-fine"]),
    fig("README.md", "coarse has too ({v}, at X_v", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarse"),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("README.md", "(0.0196, at X_v = {v})", BVI,
        lambda: lift_diff("stock-coarse")[1], variants=["stock-coarse", "stock-fine"]),
    fig("README.md", "the coupled run is within\n{v} (12.68× faster)", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup"),
        variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("README.md", "within 0.0163 ({v}× faster)", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarseup"),
        variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("README.md", "stock arrives with {v}\nof fine's peak (error", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="stock-coarseup"),
        variants=["stock-coarseup", "stock-fine"], ratio=True),
    fig("README.md", "of fine's peak (error {v}) and", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarseup"),
        variants=["stock-coarseup", "stock-fine"], ratio=True),
    fig("README.md", "the coupled run with {v}.\n", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="vpm-coarseup"),
        variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("README.md", "the coupled vortex keeps {v} of the analytic circulation", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "vpm-coarse"), variants=["vpm-coarse"]),
    fig("README.md", "(stock fine {v}, stock medium", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "stock-fine"), variants=["stock-fine"]),
    fig("README.md", "stock medium {v}, stock coarse", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "stock-medium"), variants=["stock-medium"]),
    fig("README.md", "stock coarse {v})", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "stock-coarse"), variants=["stock-coarse"]),
    fig("README.md", "stock coarse {v} in 22.1 s,", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarse"),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("README.md", "stock coarse 0.0196 in {v} s,", BVI,
        lambda: col(BVI, "wall_s", variant="stock-coarse"), variants=["stock-coarse"]),
    fig("README.md", "stock medium {v} in 40.4 s.", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-medium"),
        variants=["stock-medium", "stock-fine"], ratio=True),
    fig("README.md", "stock medium 0.0144 in {v} s.", BVI,
        lambda: col(BVI, "wall_s", variant="stock-medium"), variants=["stock-medium"]),
    fig("README.md", "Coupled coarse, {v} in 37.2 s", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse"), variants=INVISCID, ratio=True),
    fig("README.md", "Coupled coarse, 0.0151 in {v} s", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarse"), variants=INVISCID, ratio=True),
    fig("README.md", "s, {v}× stock coarse's\n  wall on the same mesh", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarse") / col(BVI, "wall_s", variant="stock-coarse"),
        variants=["vpm-coarse", "stock-coarse"], ratio=True),
    fig("README.md", "coupled coarseup ({v} in 44.7 s) and", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup"), variants=INVISCID, ratio=True),
    fig("README.md", "coarseup (0.0163 in {v} s) and", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarseup"), variants=INVISCID, ratio=True),
    fig("README.md", "(`vpm-coarse-dt2`, the paper's protocol) it is within {v}, 6.82×", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse-dt2"),
        variants=["vpm-coarse-dt2", "stock-fine"], ratio=True),
    fig("README.md", "it is within 0.0155, {v}× faster", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarse-dt2"),
        variants=["vpm-coarse-dt2", "stock-fine"], ratio=True),
    fig("README.md", "keeps the vortex ({v} of its circulation at X_v = −2.5", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "rans-vpm-coarse"), variants=["rans-vpm-coarse"]),
    fig("README.md", "at X_v = −2.5, rans-stock-coarse {v}) but", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "rans-stock-coarse"), variants=["rans-stock-coarse"]),
    fig("README.md", "not the lift, within {v} of rans-stock-fine", BVI,
        lambda: col(BVI, "max_dcl_err", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("README.md", "of rans-stock-fine against rans-stock-coarse's {v}.", BVI,
        lambda: col(BVI, "max_dcl_err", variant="rans-stock-coarse"), variants=RANS, ratio=True),
    fig("README.md", "it is {v}× faster than rans-stock-fine", BVI,
        lambda: col(BVI, "speedup", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("README.md", "and takes {v}× rans-stock-coarse's wall", BVI,
        lambda: col(BVI, "wall_s", variant="rans-vpm-coarse") / col(BVI, "wall_s", variant="rans-stock-coarse"),
        variants=RANS, ratio=True),

    # README.md: the convected vortex
    fig("README.md", "The coupled run holds L2 ≤ {v} and peak", CV,
        lambda: colmax(CV, "l2_error", variant="vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("README.md", "and peak {v}–1.02 at every t", CV,
        lambda: colmin(CV, "peak_ratio", variant="vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("README.md", "and peak 1.00–{v} at every t", CV,
        lambda: colmax(CV, "peak_ratio", variant="vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("README.md", "of Utilde alone below {v}% of the peak", CV,
        lambda: 100 * colmax(CV, "wtilde_ratio", variant="vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("README.md", "In this run it costs {v}× stock on the same mesh", CV,
        lambda: col(CV, "wall_s", variant="vpm-h0.1", t=5) / col(CV, "wall_s", variant="stock-h0.1", t=5),
        variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("README.md", "has L2 {v} in 61 s", CV, at5("l2_error", "stock-h0.025"),
        variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("README.md", "has L2 0.34 in {v} s", CV, at5("wall_s", "stock-h0.025"),
        variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("README.md", "the coupled coarse run is {v}× faster at its own step (h/3)", CV,
        wall_ratio(CV, "stock-h0.025", "vpm-h0.1", t=5), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("README.md", "and {v}× faster at stock h = 0.025's step (h/12,", CV,
        wall_ratio(CV, "stock-h0.025", "vpm-h0.1-dt4", t=5),
        variants=["stock-h0.025", "vpm-h0.1-dt4"], ratio=True),
    fig("README.md", "where its L2 is {v}: the smaller step does not lower it", CV,
        at5("l2_error", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),

    # README.md: the compressible vortex
    fig("README.md", "after 50 core radii\nis met ({v})", CC, cc_last("l2_error", "vpm-h0.1"),
        variants=["vpm-h0.1"]),
    fig("README.md", "Against stock's best, h = 0.025 (L2 {v} in 96 s)", CC,
        cc_last("l2_error", "stock-h0.025"), variants=["stock-h0.025"]),
    fig("README.md", "h = 0.025 (L2 0.32 in {v} s), the coupled", CC,
        cc_last("wall_s", "stock-h0.025"), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("README.md", "the coupled coarse run is {v}× faster at its own step (h/(3 U∞))", CC,
        wall_ratio(CC, "stock-h0.025", "vpm-h0.1"), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("README.md", "and {v}× faster at stock h = 0.025's step (the paper's protocol)", CC,
        wall_ratio(CC, "stock-h0.025", "vpm-h0.1-dt4"), variants=["stock-h0.025", "vpm-h0.1-dt4"], ratio=True),
    fig("README.md", "where its L2 is {v}. On the same mesh", CC,
        cc_last("l2_error", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4"]),
    fig("README.md", "On the same mesh it costs {v}× stock's wall", CC,
        wall_ratio(CC, "vpm-h0.1", "stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("README.md", "mass balance is {v} of what entered coupled", EVB,
        lambda: col(EVB, "mass_max", variant="vpm-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("README.md", "of what entered coupled against {v} stock, its energy", EVB,
        lambda: col(EVB, "mass_max", variant="stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("README.md", "its energy balance {v} against", EVB,
        lambda: col(EVB, "energy_max", variant="vpm-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("README.md", "its energy balance 2.0e-4 against {v}.", EVB,
        lambda: col(EVB, "energy_max", variant="stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),

    # README.md: the benchmark
    fig("README.md", "Two threads run the large cases {v}–", LARGE, lambda: min(scaling("total_s")),
        run=BENCH_LARGE),
    fig("README.md", "1.80–{v}× faster than one", LARGE, lambda: max(scaling("total_s")), run=BENCH_LARGE),
    fig("README.md", "(fmm2dpy: {v}–", LARGE, lambda: min(scaling("peer_s")), run=BENCH_LARGE),
    fig("README.md", "(fmm2dpy: 1.49–{v}×)", LARGE, lambda: max(scaling("peer_s")), run=BENCH_LARGE),
    fig("README.md", "(fitted exponent {v}–", ALLMD,
        lambda: min(md_numbers(ALLMD, r"- pp, grad \w+, \d thread\(s\): exponent b = ([\d.]+)")),
        run=BENCH_ALL),
    fig("README.md", "(fitted exponent 0.96–{v} particle–particle)", ALLMD,
        lambda: max(md_numbers(ALLMD, r"- pp, grad \w+, \d thread\(s\): exponent b = ([\d.]+)")),
        run=BENCH_ALL),
    fig("README.md", "peak memory is\n{v} bytes per point", ALLMD,
        lambda: md(ALLMD, r"Peak memory at pp 1e6: (\d+) bytes per point"), run=BENCH_ALL),
    fig("README.md", "sums {v} (velocity)", ALLMD,
        lambda: md(ALLMD, r"Direct path, velocity: best ([\d.e]+) interactions"), run=BENCH_ALL),
    fig("README.md", "(velocity) and {v}\n(with gradient)", ALLMD,
        lambda: md(ALLMD, r"Direct path, with gradient: best ([\d.e]+) interactions"), run=BENCH_ALL),

    # cases/convected-vortex/README.md
    fig("cases/convected-vortex/README.md", "L2 error at t = 5 is {v} in 1.7 s", CV,
        at5("l2_error", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/convected-vortex/README.md", "L2 error at t = 5 is 0.014 in {v} s", CV,
        at5("wall_s", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/convected-vortex/README.md", "(64,000 cells), has {v} in 60.6 s", CV,
        at5("l2_error", "stock-h0.025"), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "has 0.339 in {v} s.", CV,
        at5("wall_s", "stock-h0.025"), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "Its wall time is {v}× stock's", CV,
        lambda: col(CV, "wall_s", variant="vpm-h0.1", t=5) / col(CV, "wall_s", variant="stock-h0.1", t=5),
        variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "in this run ({v} s against", CV, at5("wall_s", "vpm-h0.1"),
        variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "s against {v} s). The", CV, at5("wall_s", "stock-h0.1"),
        variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "step (h/3, `vpm-h0.1`) {v}×, with L2", CV,
        wall_ratio(CV, "stock-h0.025", "vpm-h0.1", t=5), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/convected-vortex/README.md", "35.0×, with L2 {v} at t = 5; at stock", CV,
        at5("l2_error", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/convected-vortex/README.md", "`vpm-h0.1-dt4`, the paper's protocol) {v}×, with L2", CV,
        wall_ratio(CV, "stock-h0.025", "vpm-h0.1-dt4", t=5),
        variants=["stock-h0.025", "vpm-h0.1-dt4"], ratio=True),
    fig("cases/convected-vortex/README.md", "10.2×, with L2 {v} at t = 5 (5.9 s)", CV,
        at5("l2_error", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4"]),
    fig("cases/convected-vortex/README.md", "with L2 0.020 at t = 5 ({v} s). The", CV,
        at5("wall_s", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4"]),
    fig("cases/convected-vortex/README.md", "coupled error ({v} at t = 5 on h = 0.05)", CV,
        at5("l2_error", "vpm-h0.05"), variants=["vpm-h0.05"]),

    # cases/compressible-vortex/README.md
    fig("cases/compressible-vortex/README.md", "after 50 r_c: L2 {v} ≤ 0.03", CC,
        cc_last("l2_error", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/compressible-vortex/README.md", "peak {v} ≥ 0.97", CC,
        cc_last("peak_ratio", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/compressible-vortex/README.md", "T dip within 10% ({v})", CC,
        cc_last("tdip_ratio", "vpm-h0.1"), variants=["vpm-h0.1"]),
    *[fig("cases/compressible-vortex/README.md", phrase, CC,
          (lambda k=k: float(sorted(where(CC, variant="vpm-h0.1"), key=lambda r: float(r["t"]))[k]["l2_error"])),
          variants=["vpm-h0.1"])
      for k, phrase in enumerate(["its L2 is {v}, 0.0087", "0.0085, {v}, 0.0093",
                                  "0.0087, {v}, 0.013.", "0.0093, {v}.\n"])],
    fig("cases/compressible-vortex/README.md", "it has 1/{v} of the error of stock in", CC,
        lambda: last_t(CC, "l2_error", "stock-h0.025") / last_t(CC, "l2_error", "vpm-h0.1"),
        variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "in 1/{v} of its time", CC,
        lambda: last_t(CC, "wall_s", "stock-h0.025") / last_t(CC, "wall_s", "vpm-h0.1"),
        variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "of its time ({v}× faster)", CC,
        wall_ratio(CC, "stock-h0.025", "vpm-h0.1"), variants=["stock-h0.025", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "it has 1/{v} of stock's error", CC,
        lambda: last_t(CC, "l2_error", "stock-h0.025") / last_t(CC, "l2_error", "vpm-h0.1-dt4"),
        variants=["stock-h0.025", "vpm-h0.1-dt4"], ratio=True),
    fig("cases/compressible-vortex/README.md", "of stock's error (L2 {v}) and is", CC,
        cc_last("l2_error", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4"]),
    fig("cases/compressible-vortex/README.md", "and is {v}× faster.", CC,
        wall_ratio(CC, "stock-h0.025", "vpm-h0.1-dt4"), variants=["stock-h0.025", "vpm-h0.1-dt4"], ratio=True),
    fig("cases/compressible-vortex/README.md", "lowers the coupled error, L2 {v} against", CC,
        cc_last("l2_error", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "L2 0.0075 against {v} and T dip", CC,
        cc_last("l2_error", "vpm-h0.1"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "and T dip {v} against 1.073", CC,
        cc_last("tdip_ratio", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "T dip 1.001 against {v}, for", CC,
        cc_last("tdip_ratio", "vpm-h0.1"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "for {v}× the wall", CC,
        wall_ratio(CC, "vpm-h0.1-dt4", "vpm-h0.1"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "the wall ({v} s against 3.5 s)", CC,
        cc_last("wall_s", "vpm-h0.1-dt4"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "(12.4 s against {v} s)", CC,
        cc_last("wall_s", "vpm-h0.1"), variants=["vpm-h0.1-dt4", "vpm-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "coupled run's wall is {v}× stock's in this run", CC,
        wall_ratio(CC, "vpm-h0.1", "stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "Stock's T dip is {v}–", CC,
        lambda: min(last_t(CC, "tdip_ratio", v) for v in CHANNEL[:3]), variants=CHANNEL[:3]),
    fig("cases/compressible-vortex/README.md", "Stock's T dip is 0.19–{v} of", CC,
        lambda: max(last_t(CC, "tdip_ratio", v) for v in CHANNEL[:3]), variants=CHANNEL[:3]),
    fig("cases/compressible-vortex/README.md", "the coupled L2 is {v} (stock", EV,
        lambda: last_t(EV, "l2_error", "vpm-h0.1"), variants=["vpm-h0.1"]),
    fig("cases/compressible-vortex/README.md", "(stock {v}). The worst", EV,
        lambda: last_t(EV, "l2_error", "stock-h0.1"), variants=["stock-h0.1"]),
    fig("cases/compressible-vortex/README.md", "step: mass {v} coupled", EVB,
        lambda: col(EVB, "mass_max", variant="vpm-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "coupled against {v} stock, energy", EVB,
        lambda: col(EVB, "mass_max", variant="stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "stock, energy {v}\ncoupled", EVB,
        lambda: col(EVB, "energy_max", variant="vpm-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),
    fig("cases/compressible-vortex/README.md", "coupled against {v} stock. The test", EVB,
        lambda: col(EVB, "energy_max", variant="stock-h0.1"), variants=["vpm-h0.1", "stock-h0.1"], ratio=True),

    # cases/naca0021-seeding/README.md
    fig("cases/naca0021-seeding/README.md", "stock coarse keeps {v} of stock fine's peak", NACA,
        lambda: cells_peak("stock-coarse") / cells_peak("stock-fine"),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "(loses {v}%), met", NACA,
        lambda: 100 * (1 - cells_peak("stock-coarse") / cells_peak("stock-fine")),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "the same cell centres is **{v}% below**", NACA,
        lambda: -100 * col(NACA, "peak3c_cells_vs_fine", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "stock fine ({v} against 5.47 1/s)", NACA,
        lambda: cells_peak("vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "(4.87 against {v} 1/s)", NACA,
        lambda: cells_peak("stock-fine"), variants=["stock-fine"]),
    fig("cases/naca0021-seeding/README.md", "**missed\nby {v}%**", NACA,
        lambda: -100 * col(NACA, "peak3c_cells_vs_fine", variant="vpm-coarse") - 10,
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "With its particle centres it is {v}% below", NACA,
        lambda: -100 * col(NACA, "peak3c_vs_fine", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "% below ({v}).", NACA,
        lambda: col(NACA, "peak3c_max", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "through seeding*: {v}%, met", NACA,
        lambda: 100 * col(NACA, "circ_drift_seeding", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "box moves by {v}% (coarse)", NACA,
        lambda: 100 * col(NACA, "circ_drift_seeding", variant="stock-coarse"),
        variants=["stock-coarse", "vpm-coarse"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "(coarse) and {v}% (fine)", NACA,
        lambda: 100 * col(NACA, "circ_drift_seeding", variant="stock-fine"),
        variants=["stock-fine", "vpm-coarse"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "in one run of Allrun*: {v}×", NACA,
        lambda: col(NACA, "speedup_vs_fine", variant="vpm-coarse"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "5.19× ({v} s\nagainst", NACA,
        lambda: col(NACA, "wall_s", variant="vpm-coarse"), variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "against {v} s), met", NACA,
        lambda: col(NACA, "wall_s", variant="stock-fine"), variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/naca0021-seeding/README.md", "reaches the line (t = {v} s), up to", NACA,
        lambda: col(NACA, "seeding_first", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "up to {v}\nparticles a step", NACA,
        lambda: col(NACA, "seeded_max_per_step", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "none after t = {v} s (43 steps", NACA,
        lambda: col(NACA, "seeding_last", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "s ({v} steps; the", NACA,
        lambda: col(NACA, "seeding_steps", variant="vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/naca0021-seeding/README.md", "smooth the peak: {v} of stock fine's at the cell centres", NACA,
        lambda: cells_peak("vpm-coarse-every2") / cells_peak("stock-fine"),
        variants=["vpm-coarse-every2", "stock-fine"], ratio=True),

    # cases/bvi-naca0012/README.md
    *[fig("cases/bvi-naca0012/README.md", phrase, BVIMD,
          (lambda row=row, c=c: -md(BVIMD, r"\| %s \|(?:[^|\n]*\|){%d} \([^)]*\) \[([−+-][\d.]+)\]" % (row, c))),
          variants=[v, "stock-fine"], ratio=True)
      for phrase, row, c, v in [("stock fine's vortex (`results.md`, vortex-centre table): {v},", "-2.50", 7, "vpm-coarse"),
                                ("table): 0.003,\n{v} and", "0.00", 7, "vpm-coarse"),
                                ("0.008 and {v} c at X_v", "2.50", 7, "vpm-coarse"),
                                ("and {v}, 0.015, 0.020 c on", "-2.50", 9, "vpm-coarseup"),
                                ("and 0.004, {v}, 0.020 c on", "0.00", 9, "vpm-coarseup"),
                                ("and 0.004, 0.015, {v} c on", "2.50", 9, "vpm-coarseup")]],
    fig("cases/bvi-naca0012/README.md", "largest error at stock's step, {v}–2.52", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "max", "vpm-coarseup"), variants=["vpm-coarseup"]),
    fig("cases/bvi-naca0012/README.md", "at stock's step, 2.00–{v} (8", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "max", "vpm-coarse"), variants=["vpm-coarse"]),
    fig("cases/bvi-naca0012/README.md", "({v}–10% of that peak)", BVI,
        lambda: 100 * field(BVI, "vorticity_error_xv0", "max", "vpm-coarseup") / 25.46, variants=["vpm-coarseup"]),
    fig("cases/bvi-naca0012/README.md", "(8–{v}% of that peak)", BVI,
        lambda: 100 * field(BVI, "vorticity_error_xv0", "max", "vpm-coarse") / 25.46, variants=["vpm-coarse"]),
    fig("cases/bvi-naca0012/README.md", "At half the step on coarse it is {v} (9%", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "max", "vpm-coarse-dt2"), variants=["vpm-coarse-dt2"]),
    fig("cases/bvi-naca0012/README.md", "it is 2.27 ({v}% of that peak)", BVI,
        lambda: 100 * field(BVI, "vorticity_error_xv0", "max", "vpm-coarse-dt2") / 25.46, variants=["vpm-coarse-dt2"]),
    fig("cases/bvi-naca0012/README.md", "is {v}–0.015 c behind stock fine's there", BVIMD,
        lambda: -md(BVIMD, r"\| 0.00 \|(?:[^|\n]*\|){7} \([^)]*\) \[([−+-][\d.]+)\]"),
        variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "is 0.008–{v} c behind stock fine's there", BVIMD,
        lambda: -md(BVIMD, r"\| 0.00 \|(?:[^|\n]*\|){9} \([^)]*\) \[([−+-][\d.]+)\]"),
        variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "**met on coarse**,\n  {v}, and", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse"), variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "**met on coarseup**, {v} (before", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup"), variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "Half the step on coarse gives {v}.", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse-dt2"), variants=["vpm-coarse-dt2", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "on coarse +{v} at X_v", BVI,
        lambda: lift_diff("vpm-coarse")[0], variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "at X_v = {v}, where stock coarse has its own", BVI,
        lambda: lift_diff("vpm-coarse")[1], variants=["vpm-coarse", "stock-fine"]),
    fig("cases/bvi-naca0012/README.md", "has its own (+{v} at", BVI,
        lambda: lift_diff("stock-coarse")[0], variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "(+0.0196 at {v}):", BVI,
        lambda: lift_diff("stock-coarse")[1], variants=["stock-coarse", "stock-fine"]),
    fig("cases/bvi-naca0012/README.md", "on coarseup {v} at X_v", BVI,
        lambda: lift_diff("vpm-coarseup")[0], variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "at X_v = {v}, where C_l rises fastest", BVI,
        lambda: lift_diff("vpm-coarseup")[1], variants=["vpm-coarseup", "stock-fine"]),
    fig("cases/bvi-naca0012/README.md", "the coupled coarse run, vpm-coarse-dt2, is\n  {v}× faster than stock fine", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarse-dt2"), variants=["vpm-coarse-dt2", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "faster than stock fine, with error {v}.", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse-dt2"), variants=["vpm-coarse-dt2", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "**met**, {v}× (coarse)", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarse"), variants=["vpm-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "(coarse) and {v}×\n  (coarseup)", BVI,
        lambda: col(BVI, "speedup", variant="vpm-coarseup"), variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "run's wall is {v}×\n  stock coarse's", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarse") / col(BVI, "wall_s", variant="stock-coarse"),
        variants=["vpm-coarse", "stock-coarse"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "There stock arrives with {v} of\nfine's peak", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="stock-coarseup"),
        variants=["stock-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "fine's peak and error {v}, and", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarseup"), variants=["stock-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "the coupled run keeps {v}. On coarse", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="vpm-coarseup"),
        variants=["vpm-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "stock keeps {v}: with cells", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="stock-coarse"),
        variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "the stock points are stock coarse, {v} in", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarse"), variants=["stock-coarse", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "stock coarse, 0.0196 in\n  {v} s, and stock medium", BVI,
        lambda: col(BVI, "wall_s", variant="stock-coarse"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "and stock medium, {v} in 40.4 s", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-medium"), variants=["stock-medium", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "and stock medium, 0.0144 in {v} s", BVI,
        lambda: col(BVI, "wall_s", variant="stock-medium"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "the coupled runs take {v}–83.1 s", BVI,
        lambda: min(col(BVI, "wall_s", variant=v) for v in ("vpm-coarse", "vpm-coarse-dt2", "vpm-coarseup")),
        variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "take 37.2–{v} s for", BVI,
        lambda: max(col(BVI, "wall_s", variant=v) for v in ("vpm-coarse", "vpm-coarse-dt2", "vpm-coarseup")),
        variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "s for\n  {v}–0.0163", BVI,
        lambda: min(col(BVI, "max_dcl_err", variant=v) for v in ("vpm-coarse", "vpm-coarse-dt2", "vpm-coarseup")),
        variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "0.0151–{v}, and **none lies", BVI,
        lambda: max(col(BVI, "max_dcl_err", variant=v) for v in ("vpm-coarse", "vpm-coarse-dt2", "vpm-coarseup")),
        variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "  - vpm-coarse, {v} in 37.2 s, lies on it", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "  - vpm-coarse, 0.0151 in {v} s, lies on it", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarse"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "vpm-coarseup, {v} in 44.7 s, is slower", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "vpm-coarseup, 0.0163 in {v} s, is slower", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarseup"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "vpm-coarse-dt2, {v} in 83.1 s, is slower", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarse-dt2"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "vpm-coarse-dt2, 0.0155 in {v} s, is slower", BVI,
        lambda: col(BVI, "wall_s", variant="vpm-coarse-dt2"), variants=INVISCID, ratio=True),
    fig("cases/bvi-naca0012/README.md", "error to {v} of it", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup") / col(BVI, "max_dcl_err", variant="stock-coarseup"),
        variants=["vpm-coarseup", "stock-coarseup", "stock-fine"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "of it ({v}\n    against", BVI,
        lambda: col(BVI, "max_dcl_err", variant="vpm-coarseup"), variants=["vpm-coarseup", "stock-coarseup"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "against {v}). But", BVI,
        lambda: col(BVI, "max_dcl_err", variant="stock-coarseup"), variants=["vpm-coarseup", "stock-coarseup"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "same, {v} s against 24.6 s", BVI,
        lambda: col(BVI, "wall_s", variant="stock-coarse"), variants=["stock-coarse", "stock-coarseup"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "s against {v} s, and gives", BVI,
        lambda: col(BVI, "wall_s", variant="stock-coarseup"), variants=["stock-coarse", "stock-coarseup"], ratio=True),
    fig("cases/bvi-naca0012/README.md", "keeps the vortex, {v} of the analytic circulation", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "rans-vpm-coarse"), variants=["rans-vpm-coarse"]),
    fig("cases/bvi-naca0012/README.md", "against rans-stock-coarse's {v} (table above)", BVI,
        lambda: field(BVI, "kept_circulation", "X_v -2.50", "rans-stock-coarse"), variants=["rans-stock-coarse"]),
    fig("cases/bvi-naca0012/README.md", "closer on lift: {v} against", BVI,
        lambda: col(BVI, "max_dcl_err", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "against rans-stock-coarse's {v}, both far", BVI,
        lambda: col(BVI, "max_dcl_err", variant="rans-stock-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "its peak ΔC_l is {v} of fine's", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "of fine's against rans-stock-coarse's {v}.", BVI,
        lambda: col(BVI, "peak_ratio_to_fine", variant="rans-stock-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "largest difference is at X_v = {v}, the window's end", BVI,
        lambda: lift_diff("rans-vpm-coarse", against="rans-stock-fine")[1], variants=RANS),
    fig("cases/bvi-naca0012/README.md", "largest difference is at X_v = {v}, the window's end", BVI,
        lambda: lift_diff("rans-stock-coarse", against="rans-stock-fine")[1], variants=RANS),
    fig("cases/bvi-naca0012/README.md", "(+{v} coupled, +0.0773 stock", BVI,
        lambda: lift_diff("rans-vpm-coarse", against="rans-stock-fine")[0], variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "coupled, +{v} stock;", BVI,
        lambda: lift_diff("rans-stock-coarse", against="rans-stock-fine")[0], variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "there their C_l is {v} and 0.155", BVI,
        lambda: cl_at("rans-vpm-coarse", 2.0), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "C_l is 0.154 and {v} against", BVI,
        lambda: cl_at("rans-stock-coarse", 2.0), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "against rans-stock-fine's {v}. It is", BVI,
        lambda: cl_at("rans-stock-fine", 2.0), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "only: {v}× coupled", BVI,
        lambda: col(BVI, "speedup", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "coupled, {v}× stock coarse;", BVI,
        lambda: col(BVI, "speedup", variant="rans-stock-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "the coupled run's wall is {v}× rans-stock-coarse's", BVI,
        lambda: col(BVI, "wall_s", variant="rans-vpm-coarse") / col(BVI, "wall_s", variant="rans-stock-coarse"),
        variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "on the same mesh ({v} s, against", BVI,
        lambda: col(BVI, "wall_s", variant="rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "against rans-stock-coarse's {v} s in the same run", BVI,
        lambda: col(BVI, "wall_s", variant="rans-stock-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "away from the wake a largest error of {v} (rans-vpm-coarse)", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "max", "rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "(rans-vpm-coarse) against {v} (rans-stock-coarse)", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "max", "rans-stock-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "relative {v} against 2.70.", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "relative", "rans-vpm-coarse"), variants=RANS, ratio=True),
    fig("cases/bvi-naca0012/README.md", "relative 2.59 against {v}.", BVI,
        lambda: field(BVI, "vorticity_error_xv0", "relative", "rans-stock-coarse"), variants=RANS, ratio=True),
]


CV_ROWS = ["stock-h0.1", "stock-h0.05", "stock-h0.025", "vpm-h0.1", "vpm-h0.1-dt4", "vpm-h0.05"]
CC_ROWS = CV_ROWS


def cv(i, column, t=5):
    return [col(CV, column, variant=CV_ROWS[i], t=t)]


def cc(i, column):
    return [last_t(CC, column, CC_ROWS[i])]


def bvi(i_rows, column):
    return lambda i: [col(BVI, column, variant=i_rows[i])] if where(BVI, variant=i_rows[i])[0][column] else []


BVI_ROWS = ["stock-coarse", "stock-medium", "stock-fine", "vpm-coarse", "vpm-coarse-dt2", "stock-coarseup",
            "vpm-coarseup", "rans-stock-coarse", "rans-stock-fine", "rans-vpm-coarse"]
KEPT = ["stock-coarse", "stock-medium", "stock-coarseup", "stock-fine", "vpm-coarse", "vpm-coarseup",
        "rans-stock-coarse", "rans-stock-fine", "rans-vpm-coarse"]
VORT = ["stock-coarse", "stock-medium", "stock-coarseup", "vpm-coarse", "vpm-coarse-dt2", "vpm-coarseup"]

NACA_ROWS = NACA_VARIANTS


MR = "cases/mesh-robustness/results.csv"
MR_ROWS = [f"{k}-{m}" for m in ("tri", "quad", "graded", "poly") for k in ("stock", "vpm")]


def mr(i, column):
    """The mesh-robustness scene's value at its last time (t = 5)."""
    return [col(MR, column, variant=MR_ROWS[i], t=5)]


def naca(column):
    return lambda i: [col(NACA, column, variant=NACA_ROWS[i])]


def naca_coupled(get):
    return lambda i: get(NACA_ROWS[i]) if NACA_ROWS[i].startswith("vpm") else []


TABLES = [
    table("cases/mesh-robustness/README.md",
          "| variant | mesh | cells | wall (s) | t | L2 | peak | centre err | max ω̃ / peak | bars |",
          MR, MR_ROWS,
          [lambda i: None, lambda i: mr(i, "cells"), lambda i: mr(i, "wall_s"), lambda i: mr(i, "t"),
           lambda i: mr(i, "l2_error"), lambda i: mr(i, "peak_ratio"), lambda i: mr(i, "centre_error"),
           lambda i: ([colmax(MR, "wtilde_ratio", variant=MR_ROWS[i])] if MR_ROWS[i].startswith("vpm") else []),
           lambda i: None],
          variants=MR_ROWS),
    table("cases/naca0021-seeding/README.md",
          "| variant | cells | Δt (s) | wall (s) | peak 3c at the cell centres (1/s) | / stock fine | peak 3c with the particle centres (1/s) | / stock fine's at its cells | speed-up vs stock fine | circulation change through seeding (t 1.5–2.25 s) | particles |",
          NACA, NACA_ROWS,
          [naca("cells"), lambda i: None, naca("wall_s"),
           lambda i: [cells_peak(NACA_ROWS[i]), col(NACA, "peak3c_cells_t", variant=NACA_ROWS[i])],
           lambda i: [cells_peak(NACA_ROWS[i]) / cells_peak("stock-fine")],
           naca_coupled(lambda v: [col(NACA, "peak3c_max", variant=v), col(NACA, "peak3c_t", variant=v)]),
           naca_coupled(lambda v: [col(NACA, "peak3c_max", variant=v) / cells_peak("stock-fine")]),
           naca("speedup_vs_fine"),
           lambda i: [100 * col(NACA, "circ_drift_seeding", variant=NACA_ROWS[i])],
           naca_coupled(lambda v: [col(NACA, k, variant=v) for k in (
               "seeded_total", "seeding_steps", "seeding_first", "seeding_last",
               "seeded_max_per_step", "particles_end")])],
          variants=NACA_VARIANTS),
    table("README.md",
          "| solver | h | cells | wall | peak / exact peak at the same cells | L2 vorticity error | centre error |",
          CV, ["pisoFoam"] * 3 + ["vpmPisoFoam"] * 3,
          [lambda i: None, lambda i: cv(i, "cells"), lambda i: cv(i, "wall_s"),
           lambda i: cv(i, "peak_ratio"), lambda i: cv(i, "l2_error"), lambda i: cv(i, "centre_error")],
          variants=CHANNEL),
    table("README.md",
          "| solver | h | cells | wall | peak | L2 vorticity error | core T dip / exact |",
          CC, ["rhoPimpleFoam"] * 3 + ["vpmRhoPimpleFoam"] * 3,
          [lambda i: None, lambda i: cc(i, "cells"), lambda i: cc(i, "wall_s"),
           lambda i: cc(i, "peak_ratio"), lambda i: cc(i, "l2_error"), lambda i: cc(i, "tdip_ratio")],
          variants=CHANNEL),
    table("README.md",
          "| case (with gradients) | rust-vpm 1 thread | fmm2dpy 1 thread | rust-vpm 2 threads |",
          LARGE, ["N = 1e4 particles → M = 1e6 targets", "N = M = 1e6 particle–particle"],
          [lambda i: [large("total_s", ("1e4→1e6", "pp 1e6")[i], "1e-5", "true", "1")],
           lambda i: [large("peer_s", ("1e4→1e6", "pp 1e6")[i], "1e-5", "true", "1")],
           lambda i: [large("total_s", ("1e4→1e6", "pp 1e6")[i], "1e-5", "true", "2")]],
          run=BENCH_LARGE),
    table("cases/convected-vortex/README.md",
          "| variant | cells | wall (s) | peak t=1 | t=2 | t=3 | t=4 | t=5 | L2 t=1 | t=2 | t=3 | t=4 | t=5 | centre err t=5 | max ω̃ / peak |",
          CV, CV_ROWS,
          [lambda i: cv(i, "cells"), lambda i: cv(i, "wall_s")]
          + [lambda i, t=t: cv(i, "peak_ratio", t) for t in (1, 2, 3, 4, 5)]
          + [lambda i, t=t: cv(i, "l2_error", t) for t in (1, 2, 3, 4, 5)]
          + [lambda i: cv(i, "centre_error"),
             lambda i: ([colmax(CV, "wtilde_ratio", variant=CV_ROWS[i])] if i >= 3 else [])],
          variants=CHANNEL),
    table("cases/compressible-vortex/README.md",
          "| solver | h | cells | wall | peak | L2 | centre error | T dip ratio | mass balance (max) |",
          CC, ["rhoPimpleFoam"] * 3 + ["vpmRhoPimpleFoam"] * 3,
          [lambda i: None, lambda i: cc(i, "cells"), lambda i: cc(i, "wall_s"),
           lambda i: cc(i, "peak_ratio"), lambda i: cc(i, "l2_error"), lambda i: cc(i, "centre_error"),
           lambda i: cc(i, "tdip_ratio"), lambda i: [col(CCB, "mass_max", variant=CC_ROWS[i])]],
          variants=CHANNEL),
    table("cases/bvi-naca0012/README.md",
          "| run | cells | U∞Δt | solver wall | completed | peak ΔC_l (X_v), X_v ∈ [−2, 2] | peak / fine | max \\|ΔC_l − fine\\|, X_v ∈ [−2, 2] | speedup vs fine |",
          BVI, BVI_ROWS,
          [bvi(BVI_ROWS, "cells"), lambda i: None, bvi(BVI_ROWS, "wall_s"), lambda i: None,
           lambda i: [col(BVI, "peak_dcl", variant=BVI_ROWS[i]), col(BVI, "peak_xv", variant=BVI_ROWS[i])],
           bvi(BVI_ROWS, "peak_ratio_to_fine"), bvi(BVI_ROWS, "max_dcl_err"), bvi(BVI_ROWS, "speedup")],
          variants=INVISCID + RANS),
    table("cases/bvi-naca0012/README.md",
          "| X_v | " + " | ".join(KEPT) + " |", BVI, ["−2.5", "0", "2.5"],
          [lambda i, v=v: [field(BVI, "kept_circulation", ("X_v -2.50", "X_v 0.00", "X_v 2.50")[i], v)]
           for v in KEPT],
          variants=INVISCID + RANS),
    table("cases/bvi-naca0012/README.md",
          "| run | max, away from the wake | √Σ | relative | max, with the wake | relative |",
          BVI, VORT,
          [lambda i: [field(BVI, "vorticity_error_xv0", "max", VORT[i])],
           lambda i: [field(BVI, "vorticity_error_xv0", "l2", VORT[i])],
           lambda i: [field(BVI, "vorticity_error_xv0", "relative", VORT[i])],
           lambda i: [field(BVI, "vorticity_error_xv0_with_wake", "max", VORT[i])],
           lambda i: [field(BVI, "vorticity_error_xv0_with_wake", "relative", VORT[i])]],
          variants=INVISCID),
]
