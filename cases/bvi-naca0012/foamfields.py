"""Minimal reader/writer for OpenFOAM ASCII volume fields (Python 3 stdlib only).

Handles the FoamFile header, `uniform` values and `nonuniform List<scalar>` /
`List<vector>` for the internalField and for a patch's `value` entry. Binary or
compressed fields are rejected with a clear message.
"""

import os
import re

_HEADER = re.compile(r"FoamFile\s*\{(.*?)\}", re.S)
_ENTRY = re.compile(r"(\w+)\s+([^;]*);")


class FoamFileError(Exception):
    pass


def read_text(path):
    if not os.path.isfile(path):
        if os.path.isfile(path + ".gz"):
            raise FoamFileError(f"{path}.gz is compressed: set writeCompression off")
        raise FoamFileError(f"{path}: no such file")
    with open(path, "r") as f:
        return f.read()


def header(text):
    """The FoamFile dictionary as {key: value-string}."""
    m = _HEADER.search(text)
    if not m:
        return {}
    return {k: v.strip().strip('"') for k, v in _ENTRY.findall(m.group(1))}


def _parse_value(text, pos, path):
    """Parse `uniform X` or `nonuniform List<T> N(...)` starting at text[pos:].

    Returns (values, ncomp, uniform): values is a list of floats (ncomp per
    element); for `uniform` it holds one element.
    """
    m = re.compile(r"\s*(uniform|nonuniform)\s*").match(text, pos)
    if not m:
        raise FoamFileError(f"{path}: expected uniform/nonuniform at offset {pos}")
    pos = m.end()
    if m.group(1) == "uniform":
        if text[pos] == "(":
            end = text.index(")", pos)
            vals = [float(v) for v in text[pos + 1:end].split()]
            return vals, len(vals), True
        end = text.index(";", pos)
        return [float(text[pos:end])], 1, True
    m = re.compile(r"List<(scalar|vector)>\s*(\d+)\s*\(").match(text, pos)
    if not m:
        raise FoamFileError(f"{path}: unsupported nonuniform list at offset {pos} "
                            "(only List<scalar>/List<vector>; binary not supported)")
    kind, n, body = m.group(1), int(m.group(2)), m.end()
    if kind == "scalar":
        ncomp = 1
        end = text.index(")", body)
        vals = text[body:end].split()
    else:
        ncomp = 3
        # inside the list, a ')' is followed by '(' (next vector); the first
        # ')' followed by ')' closes the last vector and the list.
        e = re.compile(r"\)\s*\)").search(text, body)
        if n == 0:
            e = re.compile(r"\s*\)").match(text, body)
        if not e:
            raise FoamFileError(f"{path}: unterminated List<vector>")
        end = e.end()
        vals = text[body:end - 1].replace("(", " ").replace(")", " ").split()
    if len(vals) != n * ncomp:
        raise FoamFileError(f"{path}: list announces {n} elements, found "
                            f"{len(vals) / ncomp:g}")
    return [float(v) for v in vals], ncomp, False


def _check_ascii(text, path):
    fmt = header(text).get("format", "ascii")
    if fmt != "ascii":
        raise FoamFileError(f"{path}: format {fmt} not supported (use writeFormat ascii)")


def read_internal(path, ncells=None):
    """internalField of a volScalarField/volVectorField file.

    Returns a list of floats (scalars) or a list of (x, y, z) tuples (vectors).
    A `uniform` value is repeated ncells times (ncells required then).
    """
    text = read_text(path)
    _check_ascii(text, path)
    m = re.search(r"^\s*internalField\b", text, re.M)
    if not m:
        raise FoamFileError(f"{path}: no internalField")
    vals, ncomp, uniform = _parse_value(text, m.end(), path)
    return _shape(vals, ncomp, uniform, ncells, path)


def read_patch_value(path, patch, nfaces=None):
    """The `value` entry of boundaryField/<patch> (e.g. face centres in C)."""
    text = read_text(path)
    _check_ascii(text, path)
    b = re.search(r"^\s*boundaryField\b", text, re.M)
    if not b:
        raise FoamFileError(f"{path}: no boundaryField")
    m = re.compile(r"(?:^|[\s{};])\"?" + re.escape(patch) + r"\"?\s*\{", re.M).search(text, b.end())
    if not m:
        raise FoamFileError(f"{path}: no patch {patch} in boundaryField")
    v = re.compile(r"\bvalue\b").search(text, m.end())
    close = text.find("}", m.end())
    if not v or (close != -1 and v.start() > close):
        raise FoamFileError(f"{path}: patch {patch} has no value entry")
    vals, ncomp, uniform = _parse_value(text, v.end(), path)
    return _shape(vals, ncomp, uniform, nfaces, path)


def _shape(vals, ncomp, uniform, n, path):
    if uniform:
        if n is None:
            raise FoamFileError(f"{path}: uniform field, size unknown")
        return [vals[0]] * n if ncomp == 1 else [tuple(vals)] * n
    if ncomp == 1:
        return vals
    return list(zip(vals[0::3], vals[1::3], vals[2::3]))


def format_vector_list(vectors, fmt="%.10g"):
    """`N\\n(\\n(x y z)\\n...\\n)\\n` as OpenFOAM writes long lists."""
    f3 = "(" + fmt + " " + fmt + " " + fmt + ")"
    lines = [f3 % tuple(v) for v in vectors]
    return "%d\n(\n%s\n)\n" % (len(lines), "\n".join(lines)) if lines else "0\n(\n)\n"


def replace_internal(path, values):
    """Replace the internalField entry of a vector (tuples) or scalar field file in place."""
    text = read_text(path)
    if values and isinstance(values[0], (int, float)):
        body = "%d\n(\n%s\n)\n" % (len(values), "\n".join("%.10g" % v for v in values))
        new = "internalField   nonuniform List<scalar> \n" + body + ";"
    else:
        new = "internalField   nonuniform List<vector> \n" + format_vector_list(values) + ";"
    m = re.search(r"^internalField\b[^;]*;", text, re.M)
    if not m:
        raise FoamFileError(f"{path}: no internalField entry to replace")
    with open(path, "w") as f:
        f.write(text[:m.start()] + new + text[m.end():])


def time_dirs(case):
    """Numeric time directory names of a case, sorted by value: [(t, name)]."""
    out = []
    for name in os.listdir(case):
        if not os.path.isdir(os.path.join(case, name)):
            continue
        try:
            t = float(name)
        except ValueError:
            continue
        out.append((t, name))
    return sorted(out)
