"""The convected Lamb-Oseen vortex in the slip-wall channel: parameters and the
exact solution used by setupFields (velocity) and analyse (vorticity).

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

# Domain (system/blockMeshDict): x in [-2, 8], y in [Y_LO, Y_HI].
Y_LO, Y_HI = -2.0, 2.0

DEFAULTS = dict(gamma=0.5, core_radius=0.1, x=0.0, y=0.0, u=1.0, v=0.0, nu=1e-4)


def load(case):
    """Scene parameters: nu from constant/transportProperties (0 for an inviscid
    compressible case with constant/thermophysicalProperties), the vortex and the
    free stream from constant/vpmProperties.toml (if tomllib exists, Python >= 3.11),
    else the defaults (which are the values in those files)."""
    p = dict(DEFAULTS)
    tp = os.path.join(case, "constant", "transportProperties")
    thermo = os.path.join(case, "constant", "thermophysicalProperties")
    if not os.path.isfile(tp) and os.path.isfile(thermo):
        # A compressible scene (cases/compressible-vortex): the exact solution is the
        # inviscid one, so mu must be 0
        m = re.search(r"^\s*mu\s+([-+0-9.eE]+)\s*;", open(thermo).read(), re.M)
        if not m or float(m.group(1)) != 0.0:
            raise SystemExit(f"{thermo}: the exact compressible vortex is inviscid: set mu 0")
        p["nu"] = 0.0
    if os.path.isfile(tp):
        m = re.search(r"^\s*nu\s+(?:\[[^\]]*\]\s*)?([-+0-9.eE]+)\s*;", open(tp).read(), re.M)
        if m:
            p["nu"] = float(m.group(1))
    toml_path = os.path.join(case, "constant", "vpmProperties.toml")
    try:
        import tomllib
    except ImportError:
        tomllib = None
    if tomllib and os.path.isfile(toml_path):
        with open(toml_path, "rb") as f:
            d = tomllib.load(f)
        vortices = d.get("vortex", [])
        if len(vortices) != 1:
            raise SystemExit(f"{toml_path}: expected exactly one [[vortex]]")
        for k in ("gamma", "core_radius", "x", "y"):
            p[k] = float(vortices[0][k])
        fs = d.get("free_stream", {})
        p["u"] = float(fs.get("u", p["u"]))
        p["v"] = float(fs.get("v", p["v"]))
    return p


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
