"""Where a coupled point lies against the stock error-versus-wall-time curve.

The stock curve is the piecewise-linear interpolation, in log(wall time)-log(error), of
the stock points sorted by wall time that are on the front: a stock point slower than
another and no more accurate (a mesh that costs more and gains nothing, say a differently
coarsened one) is not what stock can reach in its time, and a curve through it would rise
and then be extended upward. A coupled point (w, e) is compared with the curve at
its own wall time w: inside the stock points' range by interpolation, outside it by
extending the nearest segment (flagged as an extrapolation) with its log-log slope limited
to MAX_RATE. A stock scheme of second order on a 2D transient run pays h^-3 in cells and
steps for an error of h^2, so its error falls no faster than wall^(-2/3); a steeper
segment between two runs of nearly the same cost is noise, and extending it would put a
stock error of 1e-6 at four times the cost (the BVI's stock coarse and coarseup, 27 and
30 s). With a single stock point
there is no curve: the point is 'below' if it is both faster and more accurate, 'above' if
both slower and less accurate, else 'undetermined'. Python stdlib only.
"""

import math

# |log(e / e_curve)| below this counts as "on" the curve (5 %).
ON_TOLERANCE = math.log(1.05)

# The steepest log-log slope an extension of the stock curve may have: a second-order
# scheme's error h^2 against the h^-3 cost of a 2D transient run.
MAX_RATE = 2.0 / 3.0


def _clean(points):
    pts = sorted((float(w), float(e)) for w, e in points
                 if w is not None and e is not None and w > 0 and e > 0)
    # average points that share a wall time (log-mean of their errors)
    out = []
    for w, e in pts:
        if out and out[-1][0] == w:
            out[-1][1].append(e)
        else:
            out.append((w, [e]))
    return [(w, es[0] if len(es) == 1 else math.exp(sum(math.log(x) for x in es) / len(es)))
            for w, es in out]


def points(stock):
    """The usable stock points (a wall time and an error, both positive), sorted."""
    return _clean(stock)


def front(stock):
    """The cleaned stock points each more accurate than every faster one: the curve's
    points."""
    out = []
    for w, e in _clean(stock):
        if not out or e < out[-1][1]:
            out.append((w, e))
    return out


def curve_at(stock, wall):
    """The stock curve's error at wall time `wall`: (error, how), how one of
    'interpolated', 'extrapolated-left', 'extrapolated-right', or (None, 'single'/'none')
    when there are fewer than two stock points on the front."""
    pts = front(stock)
    if len(pts) < 2:
        return None, ("single" if pts else "none")
    lw = math.log(wall)
    if wall < pts[0][0] or wall > pts[-1][0]:
        left = wall < pts[0][0]
        (w0, e0), (w1, e1) = (pts[0], pts[1]) if left else (pts[-2], pts[-1])
        slope = max((math.log(e1) - math.log(e0)) / (math.log(w1) - math.log(w0)), -MAX_RATE)
        wa, ea = (w0, e0) if left else (w1, e1)
        return (math.exp(math.log(ea) + slope * (lw - math.log(wa))),
                "extrapolated-left" if left else "extrapolated-right")
    for (w0, e0), (w1, e1) in zip(pts, pts[1:]):
        if w0 <= wall <= w1:
            break
    a = (lw - math.log(w0)) / (math.log(w1) - math.log(w0))
    return math.exp((1 - a) * math.log(e0) + a * math.log(e1)), "interpolated"


def wall_at(stock, error):
    """The wall time at which the stock curve reaches `error`, interpolated in log-log
    between two stock points whose errors bracket it (None when no segment does, so no
    extrapolation), on the first such segment of the front."""
    pts = front(stock)
    if error is None or error <= 0:
        return None
    for (w0, e0), (w1, e1) in zip(pts, pts[1:]):
        if min(e0, e1) <= error <= max(e0, e1) and e0 != e1:
            a = (math.log(error) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp((1 - a) * math.log(w0) + a * math.log(w1))
    return None


def compare(stock, wall, error, tol=ON_TOLERANCE):
    """Compare the coupled point (wall, error) with the stock points [(wall, error), ...].

    Returns a dict: verdict ('below', 'on', 'above', 'undetermined'), curve_error and how
    (see curve_at), ratio = curve_error / error (> 1: the coupled point is more accurate),
    left_of_all / below_all (faster / more accurate than every stock point), and the best
    (most accurate) stock point as best = (wall, error), stock_wall_at_error (wall_at)."""
    pts = _clean(stock)
    res = dict(verdict="undetermined", curve_error=None, how="none", ratio=None,
               stock_wall_at_error=wall_at(pts, error),
               left_of_all=bool(pts) and wall is not None and all(wall < w for w, _ in pts),
               below_all=bool(pts) and error is not None and all(error < e for _, e in pts),
               best=min(pts, key=lambda p: p[1]) if pts else None)
    if wall is None or error is None or wall <= 0 or error <= 0:
        return res
    ce, how = curve_at(pts, wall)
    res["how"] = how
    if ce is None:
        fr = front(pts)
        if len(fr) == 1:
            w0, e0 = fr[0]
            if wall <= w0 and error <= e0:
                res["verdict"] = "below"
            elif wall >= w0 and error >= e0:
                res["verdict"] = "above"
        return res
    res["curve_error"], res["ratio"] = ce, ce / error
    d = math.log(error / ce)
    res["verdict"] = "on" if abs(d) <= tol else ("below" if d < 0 else "above")
    return res
