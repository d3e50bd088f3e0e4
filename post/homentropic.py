"""The homentropic core of a compressible vortex in cyclostrophic balance (Lamb-Oseen
here; cases/bvi-naca0012's setupFields derives the Scully profile from it), used by
cases/compressible-vortex and cases/bvi-naca0012.

A steady inviscid vortex of u_theta(r) = Gamma/(2 pi r) (1 - exp(-r^2/r_c^2)) is in
cyclostrophic balance, dp/dr = rho u_theta^2/r; homentropic (p/rho^gamma uniform), so
dh = dp/rho and

    T(r) = T_inf - (1/c_p) I(r),   I(r) = int_r^inf u_theta(s)^2 / s ds,
    p(r) = p_inf (T/T_inf)^(gamma/(gamma-1)),   rho = p/(R T).

Translated with the free stream, it is an exact solution of the Euler equations (the
images in the channel walls change the far field velocity by O(1%) and the core
pressure by less; they are ignored in T and p). I(r) is tabulated once by Simpson's
rule on r in [0, 30 r_c] with the tail (Gamma/2 pi)^2/(2 r^2) beyond.
"""

import bisect
import math

from . import foam


def thermo_constants(path):
    """(Cp, R) from constant/thermophysicalProperties (hConst, perfectGas)."""
    cp = foam.sub_entry(path, "mixture", "thermodynamics", "Cp")
    mw = foam.sub_entry(path, "mixture", "specie", "molWeight")
    if cp is None or mw is None:
        raise SystemExit(f"{path}: expected hConst thermodynamics (Cp) and molWeight")
    return float(cp), 8314.47 / float(mw)


class Core:
    def __init__(self, gamma_circ, rc, cp, R, T_inf, p_inf, n=6000):
        self.G, self.rc, self.cp, self.R = gamma_circ, rc, cp, R
        self.T_inf, self.p_inf = T_inf, p_inf
        self.kappa = cp / (cp - R)
        self.rmax = 30.0 * rc
        dr = self.rmax / n
        self.r = [k * dr for k in range(n + 1)]
        f = [self._integrand(r) for r in self.r]
        # I(r_k) = tail + Simpson over [r_k, rmax] (pairs of intervals; trapezoid for
        # an odd remainder next to r_k)
        tail = (self.G / (2 * math.pi)) ** 2 / (2 * self.rmax ** 2)
        I = [0.0] * (n + 1)
        I[n] = tail
        for k in range(n - 1, -1, -1):
            if (n - k) % 2 == 0:
                I[k] = I[k + 2] + dr / 3 * (f[k] + 4 * f[k + 1] + f[k + 2])
            else:
                I[k] = I[k + 1] + dr / 2 * (f[k] + f[k + 1])
        self.I = I

    def u_theta(self, r):
        if r < 1e-12 * self.rc:
            return 0.0
        return self.G / (2 * math.pi * r) * (1.0 - math.exp(-r * r / self.rc ** 2))

    def _integrand(self, r):
        if r < 1e-9 * self.rc:
            # u_theta ~ G r/(2 pi rc^2), so u^2/r -> 0 linearly
            return 0.0
        return self.u_theta(r) ** 2 / r

    def integral(self, r):
        if r >= self.rmax:
            return (self.G / (2 * math.pi)) ** 2 / (2 * r * r)
        k = min(bisect.bisect_right(self.r, r) - 1, len(self.r) - 2)
        w = (r - self.r[k]) / (self.r[k + 1] - self.r[k])
        return (1 - w) * self.I[k] + w * self.I[k + 1]

    def T(self, r):
        return self.T_inf - self.integral(r) / self.cp

    def p(self, r):
        return self.p_inf * (self.T(r) / self.T_inf) ** (self.kappa / (self.kappa - 1.0))
