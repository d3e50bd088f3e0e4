"""Helpers for the OpenFOAM integration tests (run in <repo>/.venv: tests/run.sh).

- ``workdir(name)``: a temporary directory, removed on success, kept (path printed) on failure.
- ``copy_case(src, dst)``: copy a case, decompressing ``*.gz`` files (Debian's tutorials).
- ``run(case, *cmd)``: run a command in a case with the environment of
  ``scripts/openfoam-env.sh`` and a timeout; output goes to ``log.<app>``.
- ``set_entry(case, 'system/controlDict', 'endTime', '3')``: set a dictionary entry.
- ``compare_trees(a, b)``: byte-for-byte comparison of two case folders.
- ``read_field(path)``: an OpenFOAM field (volScalarField, volVectorField, ...) read with
  post/foam.py: ``f.internal`` is a list of floats (scalars) or of lists (vectors, tensors).
- ``time_dirs(case)``, ``n_cells(case)``, ``cell_centres(case, time)``.
"""

import contextlib
import gzip
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)
from post import foam, particles  # noqa: E402

# A case copied into a test folder finds the toolkit (post/), RunFunctions, the solvers
# and .venv through VPM_REPO (cases/RunFunctions)
os.environ.setdefault("VPM_REPO", REPO)
ENV_SCRIPT = os.path.join(REPO, "scripts", "openfoam-env.sh")
TUTORIALS = "/usr/share/doc/openfoam-examples/examples"

_env_cache = None


def of_env():
    """The environment after sourcing scripts/openfoam-env.sh (computed once)."""
    global _env_cache
    if _env_cache is None:
        out = subprocess.run(
            ["bash", "-c", '. "$1" && env -0', "bash", ENV_SCRIPT],
            check=True, stdout=subprocess.PIPE).stdout
        env = {}
        for item in out.split(b"\0"):
            if b"=" in item:
                k, v = item.split(b"=", 1)
                env[k.decode()] = v.decode()
        _env_cache = env
    return dict(_env_cache)


# ---------------------------------------------------------------------------------------------
# Temporary folders and cases

@contextlib.contextmanager
def workdir(name):
    """A fresh temporary folder (under $VPM_TEST_TMP if set) that is deleted when the block
    succeeds (or is skipped) and kept, with its path printed, when it raises. Set
    VPM_KEEP_TMP=1 to keep it always."""
    import unittest
    base = os.environ.get("VPM_TEST_TMP") or None
    if base:
        os.makedirs(base, exist_ok=True)
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", name)[-80:]
    d = tempfile.mkdtemp(prefix=f"vpm-{safe}-", dir=base)
    try:
        yield d
    except unittest.SkipTest:
        shutil.rmtree(d, ignore_errors=True)
        raise
    except BaseException:
        print(f"\n[ofcase] test folder kept: {d}", file=sys.stderr, flush=True)
        raise
    else:
        if os.environ.get("VPM_KEEP_TMP") == "1":
            print(f"\n[ofcase] test folder kept (VPM_KEEP_TMP=1): {d}", file=sys.stderr)
        else:
            shutil.rmtree(d, ignore_errors=True)


def copy_case(src, dst):
    """Copy the case folder src to dst (which must not exist); files named *.gz are written
    decompressed (OpenFOAM reads both, but byte comparisons and sed need plain text)."""
    if not os.path.isdir(src):
        raise FileNotFoundError(f"case folder not found: {src}")
    for root, dirs, files in os.walk(src):
        rel = os.path.relpath(root, src)
        out = os.path.normpath(os.path.join(dst, rel))
        os.makedirs(out, exist_ok=True)
        for f in files:
            s = os.path.join(root, f)
            if f.endswith(".gz"):
                with gzip.open(s, "rb") as fi, open(os.path.join(out, f[:-3]), "wb") as fo:
                    shutil.copyfileobj(fi, fo)
            else:
                shutil.copyfile(s, os.path.join(out, f))
                shutil.copymode(s, os.path.join(out, f))
    return dst


def tutorial(*parts):
    """Path of a tutorial of Debian's openfoam-examples, e.g. tutorial('incompressible',
    'pisoFoam', 'RAS', 'cavity')."""
    return os.path.join(TUTORIALS, *parts)


class CommandFailed(AssertionError):
    pass


last_returncode = None  # of the last run(): an int, or a string for a timeout


def run(case, *cmd, log=None, timeout=300, env=None, check=True):
    """Run cmd in the case folder with the OpenFOAM environment; stdout+stderr go to
    case/log.<name> (name: log, or the application; 'mpirun -np 2 app' gives app.parallel).
    Raises CommandFailed (with the log's tail) on a non-zero exit or a timeout.
    Returns the path of the log."""
    cmd = [str(c) for c in cmd]
    if log is None:
        app, i = cmd[0], 0
        if os.path.basename(cmd[0]) == "mpirun":
            i = 1
            while i < len(cmd) and cmd[i].startswith("-"):
                i += 2 if cmd[i] in ("-np", "-n", "-c", "--host", "-H") else 1
            app = (cmd[i] if i < len(cmd) else "mpirun") + ".parallel"
        log = os.path.basename(app)
    log_path = os.path.join(case, f"log.{log}")
    full_env = of_env()
    if env:
        full_env.update(env)
    with open(log_path, "wb") as fo:
        try:
            p = subprocess.run(cmd, cwd=case, env=full_env, stdout=fo,
                               stderr=subprocess.STDOUT, timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = f"timeout after {timeout} s"
        except FileNotFoundError:
            rc = "command not found (is it built? scripts/build-openfoam.sh)"
    global last_returncode
    last_returncode = rc
    if check and rc != 0:
        with open(log_path, "rb") as fi:
            tail = fi.read()[-3000:].decode(errors="replace")
        raise CommandFailed(f"{' '.join(cmd)} in {case}: {rc}\n--- tail of {log_path}:\n{tail}")
    return log_path


def set_entry(case, dict_rel, key, value):
    """Set a top-level entry 'key value;' of a dictionary file (appended if missing)."""
    path = os.path.join(case, dict_rel)
    with open(path) as f:
        text = f.read()
    pat = re.compile(rf"^(\s*{re.escape(key)}\s+)[^;]*;", re.M)
    if pat.search(text):
        text = pat.sub(lambda m: f"{m.group(1)}{value};", text, count=1)
    else:
        text += f"\n{key} {value};\n"
    with open(path, "w") as f:
        f.write(text)


def write_file(case, rel, text):
    path = os.path.join(case, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    return path


def time_dirs(case, include_zero=True):
    """Names of the time folders of a case, sorted by time value (post/foam.py)."""
    return [name for _, name in foam.time_dirs(case, zero=include_zero)]


# ---------------------------------------------------------------------------------------------
# Comparing results

def list_files(root, skip=lambda rel: False):
    """Relative paths of all files under root (sorted), except those skip(rel) accepts."""
    out = []
    for r, dirs, files in os.walk(root):
        dirs.sort()
        for f in sorted(files):
            rel = os.path.relpath(os.path.join(r, f), root)
            if not skip(rel):
                out.append(rel)
    return out


def compare_trees(ref, other, skip=lambda rel: False, allowed_extra=lambda rel: False):
    """Compare every file of ref with the same file of other, byte for byte.

    Returns (missing, different, extra): files of ref absent from other, files whose bytes
    differ, and files only in other. Extra files for which allowed_extra(rel) is true are
    returned in a fourth list instead of counting as extra."""
    a = set(list_files(ref, skip))
    b = set(list_files(other, skip))
    missing = sorted(a - b)
    different = []
    for rel in sorted(a & b):
        with open(os.path.join(ref, rel), "rb") as fa, open(os.path.join(other, rel), "rb") as fb:
            if fa.read() != fb.read():
                different.append(rel)
    only_b = sorted(b - a)
    allowed = [r for r in only_b if allowed_extra(r)]
    extra = [r for r in only_b if not allowed_extra(r)]
    return missing, different, extra, allowed


def first_difference(path_a, path_b, context=2):
    """A short description of where two text files first differ (for failure messages)."""
    with open(path_a, errors="replace") as fa, open(path_b, errors="replace") as fb:
        la, lb = fa.read().splitlines(), fb.read().splitlines()
    for i in range(max(len(la), len(lb))):
        x = la[i] if i < len(la) else "<EOF>"
        y = lb[i] if i < len(lb) else "<EOF>"
        if x != y:
            return f"line {i + 1}:\n  - {x[:200]}\n  + {y[:200]}"
    return "identical text"


# ---------------------------------------------------------------------------------------------
# Reading OpenFOAM files: the project's reader, post/foam.py (foamlib)

class Field:
    """An OpenFOAM field file's internalField: internal is a list of floats (scalar fields)
    or of lists (vectors, tensors)."""

    def __init__(self, internal):
        self.internal = internal

    def __len__(self):
        return len(self.internal)


def read_field(path, n=None):
    """An OpenFOAM field file (volScalarField, volVectorField, ..., also *.gz) read with
    post/foam.py. A uniform internalField is expanded to n values (one without n)."""
    return Field(foam.read_internal(path, 1 if n is None else n).tolist())


def n_cells(case):
    """Number of cells of the case's mesh (from the note in constant/polyMesh/owner)."""
    return foam.n_cells(case)


def cell_centres(case, time):
    """Cell centres (list of (x, y, z)) of the case's mesh, written for the given time by
    `postProcess -func writeCellCentres` (the file <time>/C is created if missing)."""
    path = os.path.join(case, str(time), "C")
    if not os.path.exists(path):
        run(case, "postProcess", "-func", "writeCellCentres", "-time", str(time),
            log="postProcess.writeCellCentres")
    return read_field(path).internal
