"""The figures that README.md, the case READMEs and REPORT.md publish are the committed
results' (issue 22).

For every figure they quote from a run, `figures.py` beside this file says where it comes
from: the document, the text around the figure (a regular expression whose group `v` is the
figure as printed), the committed results file and how the value is taken from it (a
column of a row; a ratio, maximum or range over rows). Tables are checked cell by cell the
same way. Each check asserts that

- the document shows the file's value at the precision it prints (a printed 0.014 matches
  0.0135 to 0.0145; ties either way),
- the document names the run the value came from and its date, in the same section (the
  text between two headings): for a scene, each Allrun command and its date from the
  results' `runs.csv` (post/provenance.py), for the benchmark the date and file named in
  the entry,
- a ratio, or a comparison printed as one, takes its figures from one file and from
  variants of one Allrun (runs.csv): wall times of different runs on a shared machine are
  not comparable.

REPORT.md is checked by making it again: scripts/report.py runs on copies of the scenes'
committed files alone (no runs/, --no-pictures) and every line but the pictures must be
REPORT.md's. docs/notes/README.md must list every record in docs/notes/.

Not checked, since they are no run's results: the scenes' parameters (Γ, r_c, meshes, time
steps, cell counts of a mesh), the issues' targets and the paper's figures, the bounds the
tests assert, and the estimates of how long a command takes; docs/ (the reference) and
docs/notes/ (dated records, whose figures are the day's).
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, REPO)
import figures  # noqa: E402
from post import provenance  # noqa: E402

NUMBER = re.compile(r"[−-]?\d[\d,]*(?:\.\d+)?(?:e[−+-]?\d+)?")


def parse(printed):
    """(value, half of its last digit's unit) of a number as a document prints it."""
    t = printed.replace("−", "-").replace(",", "").strip()
    if "e" in t:
        mant, exp = t.split("e")
        dec = len(mant.split(".")[1]) if "." in mant else 0
        unit = 10.0 ** (int(exp) - dec)
    else:
        dec = len(t.split(".")[1]) if "." in t else 0
        unit = 10.0 ** -dec
    return float(t), unit / 2


def agrees(printed, value):
    p, half = parse(printed)
    return abs(p - value) <= half * (1 + 1e-9) + 1e-15 * max(1.0, abs(value))


def read(path):
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        return f.read()


def section_of(text, pos):
    """The text between the heading before pos and the next heading."""
    starts = [m.start() for m in re.finditer(r"^#{1,6} ", text, re.M)]
    a = max([s for s in starts if s <= pos], default=0)
    b = min([s for s in starts if s > pos], default=len(text))
    return text[a:b]


def run_names(entry):
    """[(command, date)] the section quoting the entry must name."""
    if entry.run:
        return [entry.run]
    rows = provenance.read(os.path.join(REPO, os.path.dirname(entry.file)))
    if not rows:
        raise AssertionError(f"{entry.file}: no runs.csv beside it (post/provenance.py)")
    used = [r for r in rows if entry.variants is None or r["variant"] in entry.variants]
    if entry.variants is not None:
        missing = set(entry.variants) - {r["variant"] for r in used}
        if missing:
            raise AssertionError(f"{entry.file}: runs.csv has no row for {sorted(missing)}")
    return sorted({(c, s[:10]) for c, s, _ in provenance.invocations(used)})


class PublishedFigures(unittest.TestCase):
    longMessage = False
    def check_provenance(self, entry, text, pos):
        sec = section_of(text, pos)
        for command, date in run_names(entry):
            self.assertIn(f"`{command}", sec, f"{entry.doc}: the section quoting "
                          f"{entry.what()} does not name the run `{command}`")
            self.assertIn(date, sec, f"{entry.doc}: the section quoting {entry.what()} "
                          f"does not give the run's date {date}")
        if entry.ratio:
            rows = provenance.read(os.path.join(REPO, os.path.dirname(entry.file)))
            self.assertTrue(provenance.same_run(rows, entry.variants),
                            f"{entry.doc}: {entry.what()} is a ratio of variants "
                            f"{entry.variants} that are not of one Allrun ({entry.file})")

    def test_figures(self):
        checked = 0
        for e in figures.FIGURES:
            with self.subTest(doc=e.doc, figure=e.pattern[:60]):
                text = read(e.doc)
                found = list(re.finditer(e.pattern, text, re.S))
                self.assertEqual(len(found), 1, f"{e.doc}: {e.pattern!r} found {len(found)} "
                                 "times (once expected)")
                m = found[0]
                value = e.value()
                self.assertTrue(agrees(m.group("v"), value),
                                f"{e.doc}: prints {m.group('v')} for {e.what()}, "
                                f"{e.file} gives {value:.6g}")
                self.check_provenance(e, text, m.start())
                checked += 1
        print(f"\n  {checked} figures checked", end="")

    def test_tables(self):
        cells = 0
        for t in figures.TABLES:
            with self.subTest(doc=t.doc, table=t.header[:50]):
                text = read(t.doc)
                pos = text.find(t.header + "\n")
                self.assertGreaterEqual(pos, 0, f"{t.doc}: no table with the header {t.header!r}")
                lines = text[pos:].split("\n")
                body = []
                for ln in lines[2:]:
                    if not ln.startswith("|"):
                        break
                    body.append([c.strip() for c in re.split(r"(?<!\\)\|", ln)[1:-1]])
                keys = [row[0].replace("**", "") for row in body]
                self.assertEqual(keys, list(t.rows), f"{t.doc}: the table's rows")
                for i, row in enumerate(body):
                    key = row[0].replace("**", "")
                    want = t.expected(i)
                    self.assertEqual(len(row) - 1, len(want), f"{t.doc}: row {key}: columns")
                    for col, (cell, values) in enumerate(zip(row[1:], want), 1):
                        if values is None:
                            continue
                        got = NUMBER.findall(cell.replace("**", ""))
                        if values == []:
                            self.assertIn(cell.replace("**", ""), ("", "–"),
                                          f"{t.doc}: row {key}, column {col}: expected empty")
                            continue
                        self.assertEqual(len(got), len(values),
                                         f"{t.doc}: row {key}, column {col}: {cell!r}")
                        for g, v in zip(got, values):
                            self.assertTrue(agrees(g, v), f"{t.doc}: row {key}, column "
                                            f"{col}: prints {g}, {t.file} gives {v:.6g}")
                        cells += 1
                self.check_provenance(t, text, pos)
        print(f"\n  {cells} table cells checked", end="")

    def test_the_notes_index_lists_every_record(self):
        notes = os.path.join(REPO, "docs", "notes")
        index = read("docs/notes/README.md")
        files = sorted(f for f in os.listdir(notes) if f.endswith(".md") and f != "README.md")
        for f in files:
            self.assertRegex(f, r"^\d{4}-\d\d-\d\d-[a-z0-9-]+\.md$", "docs/notes/<date>-<topic>.md")
            self.assertIn(f"]({f})", index, f"docs/notes/README.md does not list {f}")
        for f in re.findall(r"\]\(([^)]+\.md)\)", index):
            self.assertIn(f, files, f"docs/notes/README.md lists {f}, which is not there")


def strip_pictures(md):
    """REPORT.md without its pictures: the image lines, the caption after each, and the
    notes on skipped pictures (the rest depends on the results alone)."""
    out, lines, i = [], md.split("\n"), 0
    while i < len(lines):
        ln = lines[i]
        if ln.startswith("!["):
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            if i < len(lines) and lines[i].startswith("*"):
                i += 1
            continue
        if ln.startswith(("*(Pictures skipped", "*No pictures:", "*Pictures failed")):
            i += 1
            continue
        out.append(ln)
        i += 1
    return re.sub(r"\n{3,}", "\n\n", "\n".join(out)).strip() + "\n"


def tracked(folder):
    """The files of folder that git tracks (the committed ones), relative to it."""
    p = subprocess.run(["git", "-C", REPO, "ls-files", "--", folder], stdout=subprocess.PIPE,
                       text=True, check=True)
    return [os.path.relpath(os.path.join(REPO, f), os.path.join(REPO, folder))
            for f in p.stdout.split("\n") if f]


class ReportFromCommittedResults(unittest.TestCase):
    def test_report_md_is_what_the_committed_results_give(self):
        py = os.path.join(REPO, ".venv", "bin", "python")
        if not os.path.isfile(py):
            py = sys.executable
        with tempfile.TemporaryDirectory(prefix="vpm-published-") as tmp:
            cases = os.path.join(tmp, "cases")
            for scene in sorted(os.listdir(os.path.join(REPO, "cases"))):
                src = os.path.join("cases", scene)
                if not os.path.isdir(os.path.join(REPO, src)):
                    continue
                for f in tracked(src):
                    dst = os.path.join(cases, scene, f)
                    os.makedirs(os.path.dirname(dst), exist_ok=True)
                    shutil.copy2(os.path.join(REPO, src, f), dst)
            out = os.path.join(tmp, "out")
            shutil.copytree(os.path.join(REPO, "report", "stability"),
                            os.path.join(out, "report", "stability"))
            env = dict(os.environ, VPM_REPO=REPO)
            env.pop("DISPLAY", None)
            p = subprocess.run([py, os.path.join(REPO, "scripts", "report.py"), "--cases", cases,
                                "--out", out, "--no-pictures"], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 0, p.stdout[-3000:])
            with open(os.path.join(out, "REPORT.md"), encoding="utf-8") as f:
                made = strip_pictures(f.read())
        have = strip_pictures(read("REPORT.md"))
        if made != have:
            import difflib
            diff = "\n".join(difflib.unified_diff(have.split("\n"), made.split("\n"),
                                                  "REPORT.md", "from the committed results",
                                                  lineterm="", n=1))
            self.fail("REPORT.md is not what scripts/report.py makes of the committed "
                      "results (run it with --scene for the scenes named):\n" + diff[:6000])
        scenes = re.findall(r"^## .* \(`cases/([^`]+)`\)$", have, re.M)
        runs = re.findall(r"^\*Runs: .*`cases/([^/]+)/runs.csv`\)\.\*$", have, re.M)
        self.assertEqual(scenes, runs, "each scene's part of REPORT.md names its runs")


if __name__ == "__main__":
    unittest.main(verbosity=2)
