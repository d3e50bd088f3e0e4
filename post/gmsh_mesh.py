"""Unstructured meshes of the channel scenes' domain by gmsh, for OpenFOAM (issue 21).

    python -m post.gmsh_mesh CASE --size 0.14 [--kind tri|quad]

writes CASE/constant/polyMesh: the convected vortex's domain [-2, 8] x [-2, 2], one cell
thick (z in [-0.05, 0.05]), meshed in x-y by gmsh's frontal-Delaunay triangles (`tri`) or
its frontal-Delaunay triangles recombined into quads by Blossom (`quad`, quad-dominant:
irregular quads, a few triangles may remain), extruded by
one layer, converted by gmshToFoam, with the scene's patches: inlet (x = -2), outlet
(x = 8), top and bottom (symmetryPlane), frontAndBack (empty). The blockMesh grid of
spacing h has 40/h^2 cells; a triangle mesh of element size s has about 80/s^2
(s = 0.14 gives ~4,900 against the h = 0.1 grid's 4,000).
"""

import argparse
import os
import re
import subprocess
import sys

DOMAIN = (-2.0, 8.0, -2.0, 2.0)
THICKNESS = 0.1
# gmsh's curves in the order the loop visits them, and the scene's patch on each
SIDES = ("bottom", "outlet", "top", "inlet")
PATCH_TYPES = {"top": "symmetryPlane", "bottom": "symmetryPlane", "frontAndBack": "empty"}


def write_msh(path, size, kind="tri"):
    """The extruded mesh as a gmsh 2.2 file (what gmshToFoam reads)."""
    import gmsh

    if kind not in ("tri", "quad"):
        raise ValueError(f"gmsh_mesh: kind must be 'tri' or 'quad', not {kind!r}")
    if not size > 0:
        raise ValueError(f"gmsh_mesh: size must be > 0, not {size!r}")
    x0, x1, y0, y1 = DOMAIN
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("channel")
        geo = gmsh.model.geo
        z0 = -THICKNESS / 2
        p = [geo.addPoint(x, y, z0, size) for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]
        lines = [geo.addLine(p[i], p[(i + 1) % 4]) for i in range(4)]
        surface = geo.addPlaneSurface([geo.addCurveLoop(lines)])
        if kind == "quad":
            geo.mesh.setRecombine(2, surface)
        # [back surface, volume, the four lateral surfaces in the loop's order]
        out = geo.extrude([(2, surface)], 0, 0, THICKNESS, numElements=[1], recombine=True)
        geo.synchronize()
        gmsh.model.addPhysicalGroup(3, [out[1][1]], name="internal")
        gmsh.model.addPhysicalGroup(2, [surface, out[0][1]], name="frontAndBack")
        for name, (_, tag) in zip(SIDES, out[2:]):
            gmsh.model.addPhysicalGroup(2, [tag], name=name)
        # frontal-Delaunay triangles (6), for quads recombined by Blossom (1): irregular
        # quads (gmsh's "frontal-Delaunay for quads", 8, gives a near-uniform grid on a
        # rectangle, which would test nothing the blockMesh grid does not)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
        gmsh.model.mesh.generate(3)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.write(path)
    finally:
        gmsh.finalize()


def set_patch_types(case):
    """gmshToFoam writes every patch as `patch`: the scene's types instead."""
    path = os.path.join(case, "constant", "polyMesh", "boundary")
    with open(path) as f:
        text = f.read()
    for name, kind in PATCH_TYPES.items():
        text, n = re.subn(r"(\n\s*%s\s*\{[^}]*?type\s+)\w+;" % name, r"\g<1>%s;" % kind, text)
        if n != 1:
            raise SystemExit(f"gmsh_mesh: no patch {name} in {path}")
    text = re.sub(r"\n\s*physicalType\s+\w+;", "", text)
    with open(path, "w") as f:
        f.write(text)


def make_case_mesh(case, size, kind="tri", env=None):
    """CASE/constant/polyMesh from gmsh (gmshToFoam must be on PATH, in env if given: the
    OpenFOAM environment); returns the .msh path."""
    msh = os.path.join(case, f"channel-{kind}.msh")
    write_msh(msh, size, kind)
    with open(os.path.join(case, "log.gmshToFoam"), "w") as log:
        subprocess.run(["gmshToFoam", "-case", case, msh], stdout=log, stderr=subprocess.STDOUT,
                       check=True, env=env)
    set_patch_types(case)
    return msh


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case")
    ap.add_argument("--size", type=float, required=True, help="element size (m)")
    ap.add_argument("--kind", choices=("tri", "quad"), default="tri")
    a = ap.parse_args()
    try:
        make_case_mesh(a.case, a.size, a.kind)
    except (subprocess.CalledProcessError, ValueError) as e:
        sys.exit(f"gmsh_mesh: {e}")


if __name__ == "__main__":
    main()
