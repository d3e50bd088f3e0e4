"""OpenFOAM files of the project's cases, read and written with foamlib.

One place for what every case script, the report and the tests read from an OpenFOAM
case: the time directories, a field's internal values and a patch's values, dictionary
entries, the mesh's cell count, patches, owner list and points, and the fields the cases'
setupFields write (an initial internalField, an inlet's boundaryData). foamlib parses
the ASCII files Debian's OpenFOAM v1912 writes (`uniform` and `nonuniform List<...>`
values, boundary fields, headerless lists; tests/test_post.py), and binary ones too;
values come back as numpy arrays.

Values written are rounded to a number of significant digits first (10 for initial
fields, 12 for boundary data): that is what the cases' hand-written writer printed, so
the solvers read the same numbers as before, and the runs are the same.
"""

import os
import shutil

import numpy as np
from foamlib import FoamCase, FoamFieldFile, FoamFile

#: Significant digits of the values the cases write into 0/ (initial fields).
FIELD_DIGITS = 10
#: Significant digits of boundary data samples (constant/boundaryData/<patch>/...).
BOUNDARY_DATA_DIGITS = 12


def time_dirs(case, zero=True):
    """The time directories of a case, sorted by time: [(t, name)] (without t = 0 when
    `zero` is false)."""
    return [(d.time, d.name) for d in FoamCase(case) if zero or d.time != 0]


def time_name(case, t, tol=1e-9):
    """The name of the case's time directory within tol (absolute, plus 1e-6 relative) of
    t, or None."""
    for tv, name in time_dirs(case):
        if abs(tv - t) <= tol + 1e-6 * abs(t):
            return name
    return None


def _field(path):
    if not os.path.isfile(path) and not os.path.isfile(path + ".gz"):
        raise FileNotFoundError(f"{path}: no such field file")
    return FoamFieldFile(path if os.path.isfile(path) else path + ".gz")


def _array(value, vector, n, path, what):
    """A foamlib field value as a numpy array: a uniform value (a float, or a 3-vector of a
    vector field) repeated n times, a nonuniform list as it is."""
    a = np.asarray(value, dtype=float)
    uniform = a.ndim == 0 or (vector and a.ndim == 1)
    if not uniform:
        return a
    if n is None:
        raise ValueError(f"{path}: {what} is uniform and its size is not known")
    return np.tile(a, (n, 1)) if vector else np.full(n, float(a))


def _is_vector(f):
    try:
        return "Vector" in f.class_
    except KeyError:
        return False


def read_internal(path, n=None):
    """The internalField of a field file: an array (n,) of a scalar field or (n, 3) of a
    vector field. A `uniform` value is repeated n times (n required then)."""
    f = _field(path)
    return _array(f.internal_field, _is_vector(f), n, path, "internalField")


def read_patch(path, patch, n=None):
    """The `value` of boundaryField/<patch> as an array (face values; a uniform value
    repeated n times), or None when the patch has no value (zeroGradient, empty...)."""
    f = _field(path)
    sub = f.boundary_field[patch]
    if "value" not in sub:
        return None
    return _array(sub["value"], _is_vector(f), n, path, f"patch {patch}'s value")


def patch_entry(path, patch, key):
    """An entry of boundaryField/<patch> (e.g. `value`, `fieldInf`) as foamlib gives it
    (a float for a uniform scalar), or None."""
    sub = _field(path).boundary_field[patch]
    return sub[key] if key in sub else None


def write_internal(path, values, digits=FIELD_DIGITS):
    """Replace the internalField of a field file by `values` ((n,) or (n, 3)), each
    rounded to `digits` significant digits; the rest of the file stays as it is."""
    _field(path).internal_field = rounded(values, digits)


def write_list(path, values, digits=BOUNDARY_DATA_DIGITS):
    """Write a list of vectors (or scalars) as a file of its own, without a FoamFile
    header: OpenFOAM v1912's timeVaryingMapped conditions read constant/boundaryData/
    <patch>/points and <time>/<field> as bare lists (a header there is a read error)."""
    with open(path, "wb") as f:
        f.write(FoamFile.dumps(rounded(values, digits), ensure_header=False))
        f.write(b"\n")


def write_boundary_data(case, patch, points, samples, field):
    """Replace constant/boundaryData/<patch> of a case by the sample points (the patch's
    face centres) and, for each (time name, values) of `samples`, <time>/<field>: the data
    a timeVaryingMappedFixedValue condition on that patch reads."""
    folder = os.path.join(case, "constant", "boundaryData", patch)
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    write_list(os.path.join(folder, "points"), points)
    for name, values in samples.items():
        os.makedirs(os.path.join(folder, name))
        write_list(os.path.join(folder, name, field), values)


def rounded(values, digits):
    """values as a float array, each rounded to `digits` significant digits."""
    a = np.asarray(values, dtype=float)
    return np.array([float("%.*g" % (digits, x)) for x in a.ravel()]).reshape(a.shape)


def entry(path, key):
    """A top-level entry of a dictionary file (controlDict, transportProperties, ...); a
    dimensioned value gives its number. KeyError if absent."""
    v = FoamFile(path)[key]
    return getattr(v, "value", v)


def sub_entry(path, *keys):
    """A nested dictionary entry, e.g. sub_entry(thermo, "mixture", "thermodynamics",
    "Cp"); None if any key along the way is absent."""
    d = FoamFile(path)
    for k in keys:
        if k not in d:
            return None
        d = d[k]
    return getattr(d, "value", d)


def mesh_file(case, name):
    return os.path.join(case, "constant", "polyMesh", name)


def n_cells(case):
    """The mesh's cell count, from the note OpenFOAM writes into polyMesh/owner's header."""
    note = FoamFile(mesh_file(case, "owner"))["FoamFile"]["note"]
    for word in str(note).replace('"', " ").split():
        if word.startswith("nCells:"):
            return int(word.split(":")[1])
    raise ValueError(f"{mesh_file(case, 'owner')}: no nCells in its note")


def owner(case):
    """The owner cell of every face (polyMesh/owner)."""
    return np.asarray(FoamFile(mesh_file(case, "owner"))[None], dtype=int)


def points(case):
    """The mesh points (polyMesh/points), (n, 3)."""
    return np.asarray(FoamFile(mesh_file(case, "points"))[None], dtype=float)


def boundary(case):
    """polyMesh/boundary as [(patch, {type, nFaces, startFace, ...})]."""
    return list(FoamFile(mesh_file(case, "boundary"))[None])


def patches(case):
    """{patch: (startFace, nFaces)} from polyMesh/boundary."""
    return {name: (int(d["startFace"]), int(d["nFaces"])) for name, d in boundary(case)}


def cell_centres(case):
    """The cell centres (n, 3) from the first time directory that has C (written by
    `postProcess -func writeCellCentres`). FileNotFoundError if none has."""
    for _, name in time_dirs(case):
        p = os.path.join(case, name, "C")
        if os.path.isfile(p):
            return read_internal(p)
    raise FileNotFoundError(f"{case}: no cell centres (run there: postProcess -func "
                            "writeCellCentres -time 0)")
