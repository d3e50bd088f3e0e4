"""The convected Lamb-Oseen vortex in the slip-wall channel (cases/convected-vortex and,
at M = 0.5, cases/compressible-vortex): the scene's parameters, its exact solution, the
initial field and inlet data setupFields writes from it, and the accuracy measures each
case's analyse reports.

Free stream (U, V) plus a Lamb-Oseen vortex of circulation gamma starting at
(x0, y0), core radius^2 s2(t) = rc^2 + 4 nu t, centred at (x0 + U t, y0 + V t),
plus its images in the slip walls y = Y_LO, Y_HI (all with the same core).
The image sum is done in closed form: a row of vortices of period L = 2 H on a
vertical line sums to (pi/L) coth(pi z/L) in complex velocity, so the vortex
and all its images are

    u - i v = U - i V + gamma/(2 pi i) * [ (pi/L) coth(pi (z - z0)/L)
                                         - (pi/L) coth(pi (z - z1)/L)
                                         - exp(-r^2/s2) / (z - z0) ]

with z0 the vortex, z1 its mirror image in y = Y_HI (opposite sign) and the
last term the core of the real vortex. The cores of the images (at distance
>= 2 from any point of the domain) contribute exp(-4/s2) < 1e-140 and are
dropped. direct_image_sum() is the plain
truncated sum of the images, kept to check this (see setupFields --check).
"""

import cmath
import math
import os
import re
import tomllib

from . import foam

# Domain (system/blockMeshDict): x in [-2, 8], y in [Y_LO, Y_HI].
Y_LO, Y_HI = -2.0, 2.0

DEFAULTS = dict(gamma=0.5, core_radius=0.1, x=0.0, y=0.0, u=1.0, v=0.0, nu=1e-4)


def load(case):
    """Scene parameters: nu from constant/transportProperties (0 for an inviscid
    compressible case with constant/thermophysicalProperties), the vortex and the
    free stream from constant/vpmProperties.toml, else the defaults (which are the
    values in those files). A kind = "table" vortex is accepted only when it tabulates
    the defaults' Lamb-Oseen core (check_lamb_oseen_table): the exact solution here
    is Lamb-Oseen's."""
    p = dict(DEFAULTS)
    tp = os.path.join(case, "constant", "transportProperties")
    thermo = os.path.join(case, "constant", "thermophysicalProperties")
    if not os.path.isfile(tp) and os.path.isfile(thermo):
        # A compressible scene (cases/compressible-vortex): the exact solution is the
        # inviscid one, so mu must be 0
        mu = foam.sub_entry(thermo, "mixture", "transport", "mu")
        if mu is None or float(mu) != 0.0:
            raise SystemExit(f"{thermo}: the exact compressible vortex is inviscid: set mu 0")
        p["nu"] = 0.0
    if os.path.isfile(tp):
        try:
            p["nu"] = float(foam.entry(tp, "nu"))
        except KeyError:
            pass
    toml_path = os.path.join(case, "constant", "vpmProperties.toml")
    if os.path.isfile(toml_path):
        with open(toml_path, "rb") as f:
            d = tomllib.load(f)
        vortices = d.get("vortex", [])
        if len(vortices) != 1:
            raise SystemExit(f"{toml_path}: expected exactly one [[vortex]]")
        v = vortices[0]
        if v.get("kind") == "table":
            # The exact solution is Lamb-Oseen's: a table is accepted when it tabulates
            # the scene's own core (DEFAULTS), the test of a tabulated profile
            check_lamb_oseen_table(toml_path, v.get("profile", {}), p["gamma"], p["core_radius"])
            keys = ("x", "y")
        else:
            keys = ("gamma", "core_radius", "x", "y")
        for k in keys:
            p[k] = float(v[k])
        fs = d.get("free_stream", {})
        p["u"] = float(fs.get("u", p["u"]))
        p["v"] = float(fs.get("v", p["v"]))
    return p


def check_lamb_oseen_table(path, profile, gamma, rc):
    """A [vortex.profile] table must be the Lamb-Oseen core (gamma, rc) to 1e-6 of its
    peak velocity: the exact solution here knows no other core."""
    r = [float(x) for x in profile.get("r", [])]
    u = [float(x) for x in profile.get("u_theta", [])]
    if not r or len(r) != len(u):
        raise SystemExit(f"{path}: [vortex.profile] needs r and u_theta of one length")
    peak = 0.319 * abs(gamma) / rc
    for ri, ui in zip(r, u):
        exact = 0.0 if ri == 0 else gamma / (2 * math.pi * ri) * -math.expm1(-ri * ri / rc ** 2)
        if abs(ui - exact) > 1e-6 * peak:
            raise SystemExit(
                f"{path}: the tabulated u_theta at r = {ri} is {ui}, the Lamb-Oseen core of "
                f"gamma {gamma}, core_radius {rc} has {exact}: the exact solution of this "
                "scene is that core, so a table must tabulate it")


class Exact:
    def __init__(self, p):
        self.gamma = p["gamma"]
        self.rc = p["core_radius"]
        self.x0, self.y0 = p["x"], p["y"]
        self.U, self.V = p["u"], p["v"]
        self.nu = p["nu"]
        if abs(self.V) > 0:
            raise ValueError("images assume a free stream parallel to the walls")

    def s2(self, t):
        return self.rc ** 2 + 4.0 * self.nu * t

    def centre(self, t):
        return self.x0 + self.U * t, self.y0 + self.V * t

    def velocity(self, pts, t):
        """Exact (u, v) at the points [(x, y, ...)] at time t."""
        xc, yc = self.centre(t)
        s2 = self.s2(t)
        L = 2.0 * (Y_HI - Y_LO)
        k = math.pi / L
        z0 = complex(xc, yc)
        z1 = complex(xc, 2.0 * Y_HI - yc)
        c = self.gamma / (2j * math.pi)
        coth = lambda w: 1.0 / cmath.tanh(w)
        # limit of k coth(k d) - 1/d as d -> 0 is 0
        out = []
        for p in pts:
            z = complex(p[0], p[1])
            d = z - z0
            r2 = d.real * d.real + d.imag * d.imag
            if r2 < 1e-24:
                w = c * (-k * coth(k * (z - z1)))
            else:
                w = c * (k * coth(k * d) - k * coth(k * (z - z1)) - math.exp(-r2 / s2) / d)
            out.append((self.U + w.real, self.V - w.imag))
        return out

    def direct_image_sum(self, pts, t, mmax):
        """Truncated sum: the vortex and images at y = 4m (sign (-1)^m), |m| <= mmax,
        each a Lamb-Oseen vortex with core s2(t) (valid for y0 = 0, walls at +-2)."""
        xc, yc = self.centre(t)
        s2 = self.s2(t)
        H = Y_HI - Y_LO
        out = []
        for p in pts:
            u, v = self.U, self.V
            for m in range(-mmax, mmax + 1):
                g = self.gamma * (-1) ** m
                dx, dy = p[0] - xc, p[1] - (yc + H * m)
                r2 = dx * dx + dy * dy
                if r2 < 1e-24:
                    continue
                f = g / (2 * math.pi * r2) * (1.0 - math.exp(-r2 / s2))
                u -= f * dy
                v += f * dx
            out.append((u, v))
        return out

    def vorticity(self, pts, t):
        """Exact omega_z of the real vortex (images lie outside the domain)."""
        xc, yc = self.centre(t)
        s2 = self.s2(t)
        a = self.gamma / (math.pi * s2)
        return [a * math.exp(-((p[0] - xc) ** 2 + (p[1] - yc) ** 2) / s2) for p in pts]


def write_initial_velocity(case, ex, inlet_dt, t_end):
    """Write the exact velocity into a case prepared by Allrun (0/U from 0.orig, 0/C from
    writeCellCentres): 0/U's internalField at t = 0 at the cell centres, and the inlet's
    boundaryData (constant/boundaryData/inlet: its face centres and the exact velocity there
    at t = 0, inlet_dt, 2 inlet_dt, ... to one sample past t_end). Returns (cells, inlet
    faces, samples, the last sample's time) for setupFields' report line."""
    cfile = os.path.join(case, "0", "C")
    C = foam.read_internal(cfile).tolist()
    faces = foam.read_patch(cfile, "inlet").tolist()
    foam.write_internal(os.path.join(case, "0", "U"), [(u, v, 0.0) for u, v in ex.velocity(C, 0.0)])
    nt = int(math.ceil(t_end / inlet_dt - 1e-9)) + 1  # one sample past the end
    samples = {}
    for i in range(nt + 1):
        t = i * inlet_dt
        samples["%.6g" % t] = [(u, v, 0.0) for u, v in ex.velocity(faces, t)]
    foam.write_boundary_data(case, "inlet", faces, samples, "U")
    return C, faces, nt + 1, nt * inlet_dt


def wall_time(run):
    """The solver's wall time of a run: RUN/wallTime (written by Allrun), else the last
    ClockTime in RUN/log.*Foam, else None."""
    p = os.path.join(run, "wallTime")
    if os.path.isfile(p):
        with open(p) as f:
            return float(f.read().split()[0])
    for name in sorted(os.listdir(run)):
        if name.startswith("log.") and name.endswith("Foam"):
            with open(os.path.join(run, name)) as f:
                m = re.findall(r"ClockTime = ([0-9.eE+-]+)", f.read())
            if m:
                return float(m[-1])
    return None


def accuracy(run):
    """The vortex's accuracy in one run at every written time t that has a `vorticity`
    field (t = 0 too if present: it measures the initial field), over the cells with r < 1
    from the analytic centre (x0 + U t, y0):

      peak   = max omega_num / max omega_exact (omega_exact at the same cells);
      l2     = sqrt(sum (omega_num - omega_exact)^2 / sum omega_exact^2);
      centre = distance from the analytic centre of the omega-weighted centroid of the
               cells (r < 1) with omega_num > 0.1 max omega_num;
      wtilde (coupled runs, with vorticityHat) = max |vorticity - vorticityHat| anywhere
               over max omega_exact: the vorticity of Utilde alone.

    Returns dict(variant, cells, h, wall, rows=[dict(t, peak, l2, centre, wtilde)]);
    SystemExit naming what is missing."""
    ex = Exact(load(run))
    times = []
    for t, name in foam.time_dirs(run):
        d = os.path.join(run, name)
        has_w = os.path.isfile(os.path.join(d, "vorticity"))
        if not has_w and (t > 0 or not os.path.isfile(os.path.join(d, "U"))):
            if os.path.isfile(os.path.join(d, "U")):
                raise SystemExit(f"analyse: {d} has U but no vorticity (run there: "
                                 "postProcess -func vorticity)")
            continue
        if has_w:
            times.append((t, name))
    if not any(t > 0 for t, _ in times):
        raise SystemExit(f"analyse: {run}: no time > 0 with a vorticity field (did the run "
                         "fail? see its log.*)")
    try:
        C = foam.cell_centres(run).tolist()
    except FileNotFoundError as e:
        raise SystemExit(f"analyse: {e}")
    rows = []
    for t, name in times:
        w = foam.read_internal(os.path.join(run, name, "vorticity"), len(C))
        if len(w) != len(C):
            raise SystemExit(f"analyse: {run}/{name}/vorticity has {len(w)} cells, C has {len(C)}")
        wz = w[:, 2].tolist()
        xc, yc = ex.centre(t)
        idx = [i for i, p in enumerate(C) if (p[0] - xc) ** 2 + (p[1] - yc) ** 2 < 1.0]
        pts = [C[i] for i in idx]
        wn = [wz[i] for i in idx]
        we = ex.vorticity(pts, t)
        peak = max(wn) / max(we)
        l2 = math.sqrt(sum((a - b) ** 2 for a, b in zip(wn, we)) / sum(b * b for b in we))
        thr = 0.1 * max(wn)
        sel = [(p, a) for p, a in zip(pts, wn) if a > thr]
        sw = sum(a for _, a in sel)
        cx = sum(p[0] * a for p, a in sel) / sw
        cy = sum(p[1] * a for p, a in sel) / sw
        # Coupled runs: the vorticity of Utilde alone (vorticity - vorticityHat), anywhere
        wtilde = None
        hat = os.path.join(run, name, "vorticityHat")
        if os.path.isfile(hat):
            wh = foam.read_internal(hat, len(C))[:, 2].tolist()
            wtilde = max(abs(a - b) for a, b in zip(wz, wh)) / max(we)
        rows.append(dict(t=t, peak=peak, l2=l2, centre=math.hypot(cx - xc, cy - yc), wtilde=wtilde))
    return dict(variant=os.path.basename(os.path.normpath(run)), cells=len(C),
                h=math.sqrt(40.0 / len(C)), wall=wall_time(run), rows=rows)


def view(case, t, half=0.7):
    """The square of side 2 half around the exact vortex centre of `case` at time t: the
    scenes' pictures."""
    xc, yc = Exact(load(case)).centre(t or 0.0)
    return (xc - half, xc + half, yc - half, yc + half)
