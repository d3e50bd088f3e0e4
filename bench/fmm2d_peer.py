#!/usr/bin/env python3
"""Run the Flatiron FMM2D (PyPI `fmm2dpy`) on the inputs written by `vpm bench`.

Reads sources (N, 4: x, y, gamma, sigma) and optionally targets (M, 2) from .npy files,
evaluates the point-vortex velocity (and with --gradient its gradient) with
`fmm2dpy.cfmm2d` (Cauchy kernel, complex charges gamma / (2*pi*i)), times the cfmm2d call
only (time.perf_counter, median of --repeats calls in this process), and measures the
achieved relative L2 error on the sample targets against the direct *point-vortex* sum
(fmm2d's own kernel: no core regularization, self term dropped). The reference is read
from --reference (S, 6: u, v, dudx, dudy, dvdx, dvdy, as written by `vpm bench`) or, when
that is absent, computed here with numpy.

Prints one JSON line on stdout:
  {"ok": true, "seconds": median, "all_seconds": [...], "err_vel": ..., "err_grad": ...,
   "ier": 0, "eps": ..., "n": N, "m": M, "threads": "$OMP_NUM_THREADS", "fmm2dpy": version}
On failure: {"ok": false, "error": "..."} and exit status 1.

Conversions (fmm2d's cfmm2d with charges c_j computes grad = sum c_j / (z - z_j) and
hess = d(grad)/dz): with c_j = gamma_j / (2*pi*i), grad is the conjugate velocity
w = u - i v, and hess = dw/dz gives du/dx = Re, du/dy = -Im, dv/dx = -Im, dv/dy = -Re.
"""
import argparse
import json
import os
import statistics
import sys
import time


def fail(msg):
    print(json.dumps({"ok": False, "error": msg}))
    sys.stdout.flush()
    sys.exit(1)


def point_vortex_reference(np, src, tx, ty, gradient, chunk_elems=4_000_000):
    """Direct point-vortex sum at (tx, ty) in blocks; coincident points (r = 0) are skipped."""
    x, y, k = src[:, 0], src[:, 1], src[:, 2] / (2.0 * np.pi)
    out = np.zeros((tx.size, 6))
    step = max(1, chunk_elems // max(1, x.size))
    for s in range(0, tx.size, step):
        e = min(tx.size, s + step)
        dx = tx[s:e, None] - x[None, :]
        dy = ty[s:e, None] - y[None, :]
        r2 = dx * dx + dy * dy
        with np.errstate(divide="ignore"):
            inv = np.where(r2 > 0.0, 1.0 / np.where(r2 > 0.0, r2, 1.0), 0.0)
        f = k[None, :] * inv
        out[s:e, 0] = -(dy * f).sum(axis=1)
        out[s:e, 1] = (dx * f).sum(axis=1)
        if gradient:
            f2 = f * inv
            out[s:e, 2] = (2.0 * dx * dy * f2).sum(axis=1)
            out[s:e, 3] = -((dx * dx - dy * dy) * f2).sum(axis=1)
            out[s:e, 4] = ((dy * dy - dx * dx) * f2).sum(axis=1)
            out[s:e, 5] = -(2.0 * dx * dy * f2).sum(axis=1)
    return out


def fmm2dpy_version():
    try:
        from importlib.metadata import version
        return version("fmm2dpy")
    except Exception:  # noqa: BLE001
        return "unknown"


def rel_l2(np, approx, exact):
    den = float(np.sum(exact * exact))
    num = float(np.sum((approx - exact) ** 2))
    if den == 0.0:
        return num ** 0.5
    return (num / den) ** 0.5


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sources", required=True, help=".npy, float64 (N, 4): x, y, gamma, sigma")
    ap.add_argument("--targets", help=".npy, float64 (M, 2); omit for particle-to-particle (targets = sources)")
    ap.add_argument("--sample", help=".npy, int64 indices into the targets (or sources) for the error")
    ap.add_argument("--reference", help=".npy, float64 (S, 6) point-vortex reference at the sample")
    ap.add_argument("--eps", type=float, required=True, help="requested precision (cfmm2d eps)")
    ap.add_argument("--gradient", action="store_true", help="also compute the velocity gradient (hessian)")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()

    try:
        import numpy as np
        import fmm2dpy
    except Exception as e:  # noqa: BLE001
        fail(f"import failed: {e!r}")

    src = np.load(a.sources)
    if src.ndim != 2 or src.shape[1] != 4:
        fail(f"sources must have shape (N, 4), got {src.shape}")
    n = src.shape[0]
    S = np.asfortranarray(src[:, :2].T, dtype=np.float64)
    charges = (src[:, 2] / (2j * np.pi)).astype(np.complex128)
    pp = a.targets is None
    if pp:
        tx, ty = src[:, 0], src[:, 1]
        T = None
    else:
        tgt = np.load(a.targets)
        if tgt.ndim != 2 or tgt.shape[1] != 2:
            fail(f"targets must have shape (M, 2), got {tgt.shape}")
        tx, ty = tgt[:, 0], tgt[:, 1]
        T = np.asfortranarray(tgt.T, dtype=np.float64)
    m = tx.size
    flag = 3 if a.gradient else 2

    times = []
    out = None
    for _ in range(max(1, a.repeats)):
        out = None  # free the previous result before the next call
        t0 = time.perf_counter()
        if pp:
            out = fmm2dpy.cfmm2d(eps=a.eps, sources=S, charges=charges, pg=flag)
        else:
            out = fmm2dpy.cfmm2d(eps=a.eps, sources=S, charges=charges, targets=T, pgt=flag)
        times.append(time.perf_counter() - t0)
        if out.ier != 0:
            fail(f"cfmm2d returned ier = {out.ier}")

    w = np.asarray(out.grad if pp else out.gradtarg).reshape(-1)
    res = {
        "ok": True,
        "seconds": statistics.median(times),
        "all_seconds": times,
        "ier": int(out.ier),
        "eps": a.eps,
        "n": int(n),
        "m": int(m),
        "gradient": bool(a.gradient),
        "threads": os.environ.get("OMP_NUM_THREADS", ""),
        "fmm2dpy": fmm2dpy_version(),
    }
    if a.sample:
        idx = np.load(a.sample).astype(np.int64).reshape(-1)
        if idx.size and (idx.min() < 0 or idx.max() >= m):
            fail("sample index out of range")
        mine = np.zeros((idx.size, 6))
        mine[:, 0] = w[idx].real
        mine[:, 1] = -w[idx].imag
        if a.gradient:
            h = np.asarray(out.hess if pp else out.hesstarg).reshape(-1)[idx]
            mine[:, 2] = h.real
            mine[:, 3] = -h.imag
            mine[:, 4] = -h.imag
            mine[:, 5] = -h.real
        if a.reference:
            ref = np.load(a.reference)
            if ref.shape != (idx.size, 6):
                fail(f"reference must have shape ({idx.size}, 6), got {ref.shape}")
            res["reference"] = "file"
        else:
            ref = point_vortex_reference(np, src, tx[idx], ty[idx], a.gradient)
            res["reference"] = "numpy"
        res["err_vel"] = rel_l2(np, mine[:, :2], ref[:, :2])
        res["err_grad"] = rel_l2(np, mine[:, 2:], ref[:, 2:]) if a.gradient else None
        res["sample"] = int(idx.size)
    print(json.dumps(res))


if __name__ == "__main__":
    main()
