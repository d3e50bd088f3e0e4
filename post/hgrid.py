"""The airfoil scenes' structured H-grid for blockMesh: a NACA 00xx airfoil (chord 1 m,
leading edge at (0, 0), zero incidence, closed trailing edge: last coefficient -0.1036) in
a rectangular far field, one cell of SPAN in z (`front`, `back`: empty), with the two
scenes' parameters: cases/bvi-naca0012 (NACA 0012, `bvi`) and cases/naca0021-seeding
(NACA 0021, `naca0021`). Each case's mesh/makeMesh calls main() with its scene.

Why an H-grid and not gmsh: the particles' face force (docs/coupling.md) on the triangles
and irregular quads of a gmsh mesh near the vortex gave a spurious source of ~1e7 m/s^2
(cases/bvi-naca0012/README.md, "What was found"); on smooth structured cells it is at the
level of the uniform-mesh case. (Since 2026-12-25 the particles' face flux off a uniform
lattice takes three Gauss points, which fixed the convected vortex on gmsh triangles,
cases/mesh-robustness; the airfoil scenes were not tried on gmsh meshes again.)

Blocks: 8 columns between the 9 x-stations and 6 rows between the 7 y-stations of a
scene; row 3 is the chord line, the airfoil between x = 0 and x = 1 (stations 3 to 5, the
airfoil split at x = 0.5, station 4). The airfoil's edges are polyLines through its
surface, cosine-clustered. Each block's cells go from a start size to an end size along
x and y (cells() gives the count and the grading).

bvi (NACA 0012; patch `inlet`: left, top and bottom; `outlet`: right): columns at
x = -8, -5.6, -0.4, 0, 0.5, 1, 1.4, 4.2, 10 and rows at y = -8, -0.6, -0.15, 0, 0.15, 0.6,
8. The vortex path (y = -0.26 +- 0.34, x from -5.6 to 4.2) has square cells of BAND; the
airfoil surface spacing is the same on every mesh (LE 0.004, mid-chord 0.02, TE 0.006,
wall-normal 0.004); far cells grow to 0.5.

  coarse: BAND 0.1 (2 r_c) below and above the chord line (symmetric about y = 0);
  medium: BAND 0.05 (r_c): stock's point between coarse and fine on its error-against-run-
          time curve;
  coarseup: as coarse from x = -0.4 on; upstream of it the band's columns grow along -x
          to 0.3 (6 r_c) at x = -5.6, where the vortex starts: the vortex crosses 5 c of
          coarse cells before it meets the airfoil, whose surroundings are as on coarse;
  fine:   BAND 0.0125 (r_c / 4) below and above;
  test:   BAND 0.2 (the integration test's very coarse mesh).

naca0021 (NACA 0021; patches `inlet` left, `outlet` right, `top`, `bottom`:
symmetryPlane): columns at x = -5, -1.0, -0.4, 0, 0.5, 1, 1.45, XB, 8 and rows at
y = -4, -0.9, -0.15, 0, 0.15, 0.6, 4. The vortex (r_c = 0.1, starting at (-0.6, -0.45))
passes below the airfoil in the band y in [-0.9, -0.15] (+-4.5 r_c around its path), with
square cells of NEAR from x = -1.0 to the seeding line (x = 1.3) and 0.15 past it; the
airfoil surface spacing (LE 0.02, mid-chord and TE 0.0125) and the upper side (0.04) are
the same on every mesh; far cells grow to 0.5. Every cell of the vortex path and
downstream is a rectangle; the non-orthogonal cells are those near the airfoil (up to ~50
degrees at the nose). The LE spacing is an arc length along the near-vertical nose: its
first column of cells is x = (s/0.312)^2 = 0.004 wide. With s = 0.008 they were 0.0007
wide and the first step ran at Courant 14 there (pisoFoam with LUST stopped on a
floating-point exception). The block edges from the leading edge to y = +-0.15 go to
x = -0.15 (45 degrees): along x = 0 they were tangent to the nose, the cells there
degenerate (potentialFoam gave 550 m/s).

  coarse: NEAR = 0.0125 (r_c/8) up to x = 1.45, then the cells grow to 0.15 (1.5 r_c)
          by x = 2.2 and to 0.5 at the outlet;
  fine:   NEAR = 0.00833 (r_c/12) on the whole vortex path, x from -1.0 to 5.0
          (the measurement window is x = 4.3 +- 0.5);
  test:   NEAR = 0.025 up to x = 1.45, then 0.15, and the airfoil surface and the upper
          side twice as coarse (the integration test's mesh).
"""

import math
import os
import subprocess
import sys

SPAN = 0.1        # z thickness (m): the BVI's forceCoeffs Aref = SPAN * chord
SFAR = 0.5        # far-field cell size


def bvi(kind):
    """The BVI grid of a mesh kind: coarse, medium, coarseup, fine, test."""
    sle, smid, ste, sw = 0.004, 0.02, 0.006, 0.004
    # band size below, above the chord line (and, coarseup, upstream at x = -5.6)
    below, above, *up = {"coarse": (0.1, 0.1), "medium": (0.05, 0.05), "coarseup": (0.1, 0.1, 0.3),
                         "fine": (0.0125, 0.0125), "test": (0.2, 0.2)}[kind]
    up = up[0] if up else below
    band = below
    return dict(
        title="// NACA 0012 BVI H-grid (%s), written by mesh/makeMesh" % kind,
        thickness=0.12, le_shift=None, far_field="inlet",
        xs=[-8.0, -5.6, -0.4, 0.0, 0.5, 1.0, 1.4, 4.2, 10.0],
        ys=[-8.0, -0.6, -0.15, 0.0, 0.15, 0.6, 8.0],
        # (start size, end size) along +x per column, along +y per row
        cols=[(SFAR, up), (up, band), (band, sle), (sle, smid), (smid, ste),
              (ste, band), (band, band), (band, SFAR)],
        rows=[(SFAR, below), (below, below), (below, sw), (sw, above), (above, above),
              (above, SFAR)])


def naca0021(kind):
    """The NACA 0021 seeding scene's grid of a mesh kind: coarse, fine, test."""
    sle, smid, ste, above = 0.02, 0.0125, 0.0125, 0.04
    # near-field size, x where the path band ends (XB), cell size reached at XB (None:
    # NEAR all the way to XB), the surface coarsening factor
    near, xb, down, f = {"coarse": (0.0125, 2.2, 0.15, 1.0),
                         "fine": (0.0083333333, 5.0, None, 1.0),
                         "test": (0.025, 2.2, 0.15, 2.0)}[kind]
    down = down or near
    smid, ste = f * smid, f * ste   # sle: an arc length, see the module's docstring
    return dict(
        title="// NACA 0021 seeding-scene H-grid (%s), written by mesh/makeMesh" % kind,
        thickness=0.21, le_shift=-0.15, far_field="walls",
        xs=[-5.0, -1.0, -0.4, 0.0, 0.5, 1.0, 1.45, xb, 8.0],
        ys=[-4.0, -0.9, -0.15, 0.0, 0.15, 0.6, 4.0],
        cols=[(SFAR, near), (near, near), (near, sle), (sle, smid), (smid, ste),
              (ste, near), (near, down), (down, SFAR)],
        # below the chord line the band is NEAR (the vortex path); above it ABOVE
        rows=[(SFAR, near), (near, near), (near, min(near, ste)), (min(near, ste), f * above),
              (f * above, f * above), (f * above, SFAR)])


SCENES = {"bvi": (bvi, ("coarse", "medium", "coarseup", "fine", "test")),
          "naca0021": (naca0021, ("coarse", "fine", "test"))}


def naca00xx(x, thickness):
    """Half-thickness of a NACA 00xx airfoil of chord 1 at x (clipped to [0, 1])."""
    x = min(max(x, 0.0), 1.0)
    return 5.0 * thickness * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2
                              + 0.2843 * x ** 3 - 0.1036 * x ** 4)


def cells(L, s0, s1):
    """(n, grading) for a length L from cell size s0 to s1."""
    n = max(1, int(round(2.0 * L / (s0 + s1))))
    return n, s1 / s0


def block_mesh_dict(grid):
    """(blockMeshDict text, cell count) of a grid (bvi(kind), naca0021(kind))."""
    XS, YS, th, shift = grid["xs"], grid["ys"], grid["thickness"], grid["le_shift"]
    cols = [cells(XS[i + 1] - XS[i], *s) for i, s in enumerate(grid["cols"])]
    rows = [cells(YS[j + 1] - YS[j], *s) for j, s in enumerate(grid["rows"])]
    # vertices: (i, j) grid; at j = 3 (y = 0) and i = 4 (x = 0.5) two vertices, on the
    # lower and the upper surface
    verts, index = [], {}

    def vid(i, j, side=None):
        key = (i, j, side)
        if key not in index:
            x, y = XS[i], YS[j]
            if shift is not None and i == 3 and j in (2, 4):
                # the block edge from the leading edge runs at 45 degrees, not along the
                # (vertical) nose: else the first cells there are slivers
                x = shift
            if j == 3 and 3 <= i <= 5:
                y = -naca00xx(x, th) if side == "lower" else naca00xx(x, th)
            index[key] = len(verts)
            verts.append((x, y))
        return index[key]

    def v(i, j, row):
        # the vertex (i, j) as seen from row `row` (the airfoil splits j = 3, i = 4)
        if j == 3 and i == 4:
            return vid(i, j, "lower" if row == 2 else "upper")
        return vid(i, j)

    blocks = []
    for j in range(6):
        for i in range(8):
            q = [v(i, j, j), v(i + 1, j, j), v(i + 1, j + 1, j), v(i, j + 1, j)]
            blocks.append((q, cols[i], rows[j]))
    n2d = len(verts)
    L = [grid["title"],
         "FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }",
         "scale 1;", "vertices\n("]
    for z in (0.0, SPAN):
        for x, y in verts:
            L.append("    (%.10g %.10g %g)" % (x, y, z))
    L.append(");")
    L.append("blocks\n(")
    for q, (nx, gx), (ny, gy) in blocks:
        h = q + [k + n2d for k in q]
        L.append("    hex (%s) (%d %d 1) simpleGrading (%.8g %.8g 1)"
                 % (" ".join(map(str, h)), nx, ny, gx, gy))
    L.append(");")
    # airfoil edges: polyLines through the surface, cosine-clustered
    L.append("edges\n(")
    for side, sgn in (("lower", -1.0), ("upper", 1.0)):
        for a, b in ((0.0, 0.5), (0.5, 1.0)):
            ia, ib = (3, 4) if a == 0.0 else (4, 5)
            n = 60
            pts = []
            for k in range(1, n):
                t = k / n
                x = a + (b - a) * 0.5 * (1 - math.cos(math.pi * t))
                pts.append((x, sgn * naca00xx(x, th)))
            for z, off in ((0.0, 0), (SPAN, n2d)):
                va = vid(ia, 3, side if ia == 4 else None) + off
                vb = vid(ib, 3, side if ib == 4 else None) + off
                L.append("    polyLine %d %d (%s)" % (va, vb, " ".join(
                    "(%.10g %.10g %g)" % (x, y, z) for x, y in pts)))
    L.append(");")

    def face(a, b):
        return "(%d %d %d %d)" % (a, b, b + n2d, a + n2d)

    inlet = [face(vid(0, j + 1), vid(0, j)) for j in range(6)]
    bottom = [face(v(i, 0, 0), v(i + 1, 0, 0)) for i in range(8)]
    top = [face(v(i + 1, 6, 5), v(i, 6, 5)) for i in range(8)]
    outlet = [face(vid(8, j), vid(8, j + 1)) for j in range(6)]
    airfoil = [face(v(i + 1, 3, 2), v(i, 3, 2)) for i in (3, 4)]
    airfoil += [face(v(i, 3, 3), v(i + 1, 3, 3)) for i in (3, 4)]
    back = ["(%s)" % " ".join(map(str, reversed(q))) for q, _, _ in blocks]
    front = ["(%s)" % " ".join(str(k + n2d) for k in q) for q, _, _ in blocks]
    if grid["far_field"] == "inlet":
        # the top and bottom are far-field inlets (the BVI's free stream)
        patches = [("inlet", "patch", inlet + bottom + top), ("outlet", "patch", outlet)]
    else:
        patches = [("inlet", "patch", inlet), ("outlet", "patch", outlet),
                   ("top", "symmetryPlane", top), ("bottom", "symmetryPlane", bottom)]
    patches += [("airfoil", "wall", airfoil), ("front", "empty", front), ("back", "empty", back)]
    L.append("boundary\n(")
    for name, typ, faces in patches:
        L.append("    %s { type %s; faces (%s); }" % (name, typ, " ".join(faces)))
    L.append(");")
    L.append("mergePatchPairs ();")
    ncells = sum(c[0] * r[0] for _, c, r in blocks)
    return "\n".join(L) + "\n", ncells


def main(scene, argv=None, usage=__doc__):
    """makeMesh KIND CASE_DIR [--print]: write CASE_DIR/system/blockMeshDict of the scene's
    mesh KIND and run blockMesh and checkMesh in CASE_DIR (logs there); --print only prints
    the cell count."""
    make, kinds = SCENES[scene]
    argv = sys.argv[1:] if argv is None else argv
    args = [a for a in argv if a != "--print"]
    printing = "--print" in argv
    if not args or args[0] not in kinds or (len(args) != 2 and not printing):
        raise SystemExit(usage)
    kind = args[0]
    text, n = block_mesh_dict(make(kind))
    if printing:
        print("%s: %d cells" % (kind, n))
        return
    case = args[1]
    with open(os.path.join(case, "system", "blockMeshDict"), "w") as f:
        f.write(text)
    for exe in ("blockMesh", "checkMesh"):
        with open(os.path.join(case, "log." + exe), "w") as log:
            r = subprocess.run([exe], cwd=case, stdout=log, stderr=subprocess.STDOUT)
        if r.returncode != 0:
            raise SystemExit("makeMesh: %s failed, see %s/log.%s" % (exe, case, exe))
    print("makeMesh: %s H-grid, %d cells, in %s/constant/polyMesh" % (kind, n, case))
