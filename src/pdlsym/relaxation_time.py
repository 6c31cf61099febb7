"""The relaxation time: the first t with ``abs(sigma(t))`` <= fraction * ``abs(sigma(0+))``.

One definition for the claims (runtime, double precision) and the audit (mpmath): both pass
their own ratio ``abs(sigma(t))`` / ``abs(sigma(0+))`` for a step load to :func:`relaxation_time`.  The
paper ("the time of the stress relaxation in the PDL is about five hours", Sec. 2) names no
fraction; :data:`FRACTION` = 0.1 (90 % relaxed) is this package's reading.  Parameter studies
use the vectorised form of the same definition over many kernels,
:func:`pdlsym.quantities.relaxation_time` (``pdlsym sweep --quantity relax_time --threshold``).

Standard library only.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["FRACTION", "T_MAX", "T_MIN", "relaxation_time"]

#: stress fraction left at the relaxation time (90 % relaxed)
FRACTION = 0.1
#: search window, s (1 s .. about 30 years)
T_MIN = 1.0
T_MAX = 1e9


def relaxation_time(
    ratio: Callable[[float], float],
    fraction: float = FRACTION,
    t_min: float = T_MIN,
    t_max: float = T_MAX,
    points_per_decade: int = 2,
    rtol: float = 1e-12,
) -> float | None:
    """First t in [t_min, t_max] with ratio(t) <= fraction, or None if there is none.

    ``ratio(t)`` is ``abs(sigma(t))`` / ``abs(sigma(0+))`` (any real-valued callable, float or mpmath).
    A log-spaced scan finds the first grid point at or below ``fraction``; the crossing in the
    bracket before it is refined in log t by the Illinois (modified regula falsi) method to
    relative accuracy ``rtol``.
    """
    if not 0 < fraction < 1:
        raise ValueError(f"fraction={fraction!r} is out of range: need 0 < fraction < 1")
    n = max(2, math.ceil(points_per_decade * math.log10(t_max / t_min)) + 1)
    grid = [t_min * (t_max / t_min) ** (k / (n - 1)) for k in range(n)]

    def g(x: float) -> float:
        return float(ratio(math.exp(x))) - fraction

    lo, g_lo = math.log(grid[0]), g(math.log(grid[0]))
    if g_lo <= 0:
        return grid[0]
    for t in grid[1:]:
        hi, g_hi = math.log(t), g(math.log(t))
        if g_hi <= 0:
            break
        lo, g_lo = hi, g_hi
    else:
        return None
    side = 0
    for _ in range(200):  # Illinois converges superlinearly; the cap only guards a bad ratio
        if hi - lo <= rtol:
            break
        x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        gx = g(x)
        if gx <= 0:
            hi, g_hi = x, gx
            if side == -1:
                g_lo /= 2
            side = -1
        else:
            lo, g_lo = x, gx
            if side == 1:
                g_hi /= 2
            side = 1
        if gx == 0:
            break
    return math.exp(hi)
