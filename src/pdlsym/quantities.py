"""The evaluation core: stresses, displacements, forces and named quantities, one definition each.

Everything here works on *parameter columns*: 1-D arrays (one entry per parameter point) of
E0, nu, h, b, b1 and eps, plus the time factors of :mod:`pdlsym.timefactors`.  A single
:class:`pdlsym.Model` is one column; a parameter study (:mod:`pdlsym.sweep`) is many.  The
Model, the sweep, the claims, the figures and the CLI all evaluate through these functions.

Units: SI throughout (Pa, m, N/m, s; rad and N m/m for a rotation).  The unit fields are
dimensionless (radii / h, stress / E0, displacement per unit root-surface displacement); the
time factors are dimensionless: u0/h for a translation, b theta/h for a rotation about the
root's axis (:func:`load_length`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import engine, timefactors
from .forces import Force, check_displacement
from .kernels import Kernel
from .loads import Load
from .relaxation_time import FRACTION
from .solution import Solution

__all__ = [
    "QUANTITIES",
    "Columns",
    "Quantity",
    "elastic_stiffness",
    "eps",
    "evaluate",
    "field_sum",
    "load_length",
    "reaction_force_factor",
    "reaction_moment_factor",
    "relaxation_time",
]


def eps(rho, h, nu, E0, t0):
    """eps = rho h^2 (1 + nu)(1 - 2 nu) / (E0 t0^2): the small parameter after (2.4).

    Computed as rho (1+nu)(1-2nu) (h/t0)^2 / E0 in float64: h^2 or t0^2 alone overflows for
    h, t0 ~ 1e200 (inf, not an OverflowError: :func:`pdlsym.validity.check_eps` names it)."""
    with np.errstate(over="ignore", under="ignore"):
        ratio = np.asarray(h, dtype=np.float64) / np.asarray(t0, dtype=np.float64)
        return rho * (1 + nu) * (1 - 2 * nu) * (ratio * ratio / E0)


def field_sum(
    scale, eps_, fields: NDArray[Any], factors: NDArray[Any], angular: Any = None
) -> NDArray[Any]:
    """sum_k scale eps^(k-1) F_k(r) X_k(t): the eps-series (2.9) in the time domain.

    ``fields`` has a leading order axis (then components, then r's shape); ``factors`` has a
    leading order axis (then t's shape); the remaining axes must broadcast against each other
    (e.g. r[:, None] against t[None, :]).  Order 1 is multiplied first (it is the result for
    the paper's eps ~ 6e-16); higher orders are added as corrections.  ``angular``, if given,
    multiplies the sum (the cos/sin factors of the components, broadcasting against it).
    """
    with np.errstate(over="ignore", invalid="ignore"):  # callers refuse non-finite results
        out = fields[0] * (scale * factors[0])
        for k in range(1, min(fields.shape[0], factors.shape[0])):
            out = out + fields[k] * (scale * eps_**k * factors[k])
        if angular is not None:
            out = out * angular
    return out


def load_length(solution: Solution, h, b):
    """The length a load value is divided by to give the generated modules' U0 (m).

    Translation: h (U0 = u0/h, u0 in m).  Rotation by theta (rad) about the root's axis: the
    unit fields are per unit root-surface displacement b theta (boundary data u_phi(b) =
    b theta), so U0 = b theta / h and the length is h / b.  Broadcasts over columns."""
    if solution.motion == "rotation":
        return np.asarray(h, dtype=float) / np.asarray(b, dtype=float)
    return np.asarray(h, dtype=float)


def reaction_force_factor(solution: Solution, b, S_at_b: NDArray[Any]) -> NDArray[Any]:
    """F_x / (E0 G) per unit root height: b int_0^{2 pi} (S_rr cos phi - S_rphi sin phi) dphi.

    With sigma_rr = A_rr a_rr(n phi) and sigma_rphi = A_rp a_rp(n phi) (a = cos or sin, from
    the module's manifest) the integral is pi b (A_rr [a_rr = cos] - A_rp [a_rp = sin]) for
    n = 1 and zero otherwise.  ``S_at_b`` has the component axis first.  Negative for a root
    pushed in +x: the ligament pulls it back.  A rotation has no net force (ValueError naming
    the motion: see :func:`reaction_moment_factor`).
    """
    if solution.motion != "translation":
        raise ValueError(
            f"motion={solution.motion!r} (spec {solution.name!r}) exerts no net force on the "
            "root: reaction_force needs motion='translation'; use reaction_moment"
        )
    if solution.harmonic != 1:
        raise ValueError(
            f"reaction_force needs the first harmonic (n = 1): spec {solution.name!r} has "
            f"n = {solution.harmonic}, whose net force is zero"
        )
    comps = solution.components
    rr = S_at_b[comps.index("rr")] if solution.angular["rr"] == "cos" else 0.0
    rp = S_at_b[comps.index("rp")] if solution.angular["rp"] == "sin" else 0.0
    return math.pi * b * (rr - rp)


def reaction_moment_factor(solution: Solution, b, S_at_b: NDArray[Any]) -> NDArray[Any]:
    """M_z / (E0 G) per unit root height: b^2 int_0^{2 pi} S_rphi dphi = 2 pi b^2 S_rphi(b).

    The moment about the root's axis of the ligament's shear traction on the root surface
    r = b (b in m, so the factor is in m^2); the torsion field (harmonic 0) has no angular
    factor.  ``S_at_b`` has the component axis first.  Negative for a root turned by
    theta > 0: the ligament turns it back.  A translation has no moment about the axis
    (ValueError naming the motion).
    """
    if solution.motion != "rotation":
        raise ValueError(
            f"motion={solution.motion!r} (spec {solution.name!r}) exerts no moment about the "
            "root's axis: reaction_moment needs motion='rotation'; use reaction_force"
        )
    return 2.0 * math.pi * np.asarray(b) ** 2 * S_at_b[solution.components.index("rp")]


def _reaction_factor(solution: Solution, b, S_at_b: NDArray[Any]) -> NDArray[Any]:
    """The reaction conjugate to the root's motion: force (translation) or moment (rotation)."""
    if solution.motion == "rotation":
        return reaction_moment_factor(solution, b, S_at_b)
    return reaction_force_factor(solution, b, S_at_b)


def elastic_stiffness(solution: Solution, E0, nu, h, b, b1, *, restoring: bool = True):
    """k_el = -E0 F_1(b) / h: the instantaneous reaction per unit root height per unit root
    motion, from the order-0 field (:func:`reaction_force_factor`).

    Translation: force per unit height per metre of u0, N/m^2.  Rotation: moment per unit
    height per radian of theta, N m/m/rad = N, -E0 M_1(b) b / h (:func:`reaction_moment_factor`,
    :func:`load_length`); for plane strain it is 4 pi mu b^2 b1^2 / (b1^2 - b^2).
    Positive: the ligament pulls a root pushed in +x (turned by theta > 0) back (its reaction
    is -k_el u0 at t = 0+).  The stiffness of force control, k*(p) = k_el (1 - K*(p))
    (:mod:`pdlsym.forces`).  Broadcasts over parameter columns.  A model whose k_el is not
    positive cannot be force-controlled: ValueError (``restoring=False`` returns it whatever
    its sign).
    """
    if solution.motion == "translation" and solution.harmonic != 1:
        raise ValueError(
            f"spec={solution.name!r} has harmonic n = {solution.harmonic}, whose net force is "
            "zero: force control (a Force load) needs the first harmonic, n = 1"
        )
    h = np.asarray(h, dtype=float)
    _, S = solution.unit_fields(np.asarray(b) / h, nu, np.asarray(b) / h, np.asarray(b1) / h, 1)
    react = _reaction_factor(solution, np.asarray(b), S[0])
    k = -np.asarray(E0) * react / load_length(solution, h, b)
    if restoring and not np.all(k > 0):
        unit = "N (N m/m per rad)" if solution.motion == "rotation" else "N/m^2"
        raise ValueError(
            f"stiffness={k!r} {unit} is out of range: force control needs k_el > 0 "
            f"(spec {solution.name!r})"
        )
    return k


@dataclass(frozen=True)
class Columns:
    """Parameter columns of n points (SI units), all 1-D of length n.

    ``kernels`` are the unique kernels and ``kernel_index[i]`` the kernel of point i, so that
    the time factors are inverted once per unique kernel.  ``amplitude[i]`` scales the study's
    reference load at point i (linearity).  ``t0`` is common to all points.
    """

    E0: NDArray[np.float64]
    nu: NDArray[np.float64]
    h: NDArray[np.float64]
    b: NDArray[np.float64]
    b1: NDArray[np.float64]
    eps: NDArray[np.float64]
    kernels: tuple[Kernel, ...]
    kernel_index: NDArray[np.intp]
    amplitude: NDArray[np.float64]
    t0: float

    @property
    def n(self) -> int:
        return int(self.E0.size)


def _factors(solution: Solution, cols: Columns, load: Load | Force, t, orders: int, **opts: Any):
    """G_k(t) per point, (orders, n, T), for the reference load scaled by the amplitudes.

    A Force is inverted once per kernel for unit k_el and divided by each point's h k_el
    (u0*/h = F*/(h k_el (1 - K*)) is linear in 1/(h k_el)); for a rotation h is
    :func:`load_length`, h / b."""
    length = load_length(solution, cols.h, cols.b)
    if isinstance(load, Force):
        opts["stiffness"] = 1.0
        scale = length * elastic_stiffness(solution, cols.E0, cols.nu, cols.h, cols.b, cols.b1)
    else:
        scale = length
    G = timefactors.time_factors(
        solution, cols.kernels, load, t, t0=cols.t0, h=1.0, orders=orders, **opts
    )
    return timefactors.trim(G)[:, cols.kernel_index] * (cols.amplitude / scale)[None, :, None]


def _stress_rr(solution, cols, r, G, orders):
    orders = G.shape[0]
    _, S = solution.unit_fields(r / cols.h, cols.nu, cols.b / cols.h, cols.b1 / cols.h, orders)
    rr = solution.components.index("rr")
    # sigma_rr(r, 0, t): cos(0) = 1 (sin(0) = 0 would make it vanish)
    ang = 1.0 if solution.angular["rr"] == "cos" else 0.0
    return ang * field_sum(cols.E0[:, None], cols.eps[:, None], S[:, rr, :, None], G)


def _q_inner(solution, cols, load, t, orders, **opts):
    return _stress_rr(
        solution, cols, cols.b, _factors(solution, cols, load, t, orders, **opts), orders
    )


def _q_outer(solution, cols, load, t, orders, **opts):
    return _stress_rr(
        solution, cols, cols.b1, _factors(solution, cols, load, t, orders, **opts), orders
    )


def _q_diff(solution, cols, load, t, orders, **opts):
    G = _factors(solution, cols, load, t, orders, **opts)
    s_in = _stress_rr(solution, cols, cols.b, G, orders)
    s_out = _stress_rr(solution, cols, cols.b1, G, orders)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (s_in - s_out) / s_in


def _q_force(solution, cols, load, t, orders, **opts):
    reaction_force_factor(solution, cols.b, np.zeros((4, 1)))  # refuse a rotation first
    G = _factors(solution, cols, load, t, orders, **opts)
    _, S = solution.unit_fields(
        cols.b / cols.h, cols.nu, cols.b / cols.h, cols.b1 / cols.h, G.shape[0]
    )
    F = reaction_force_factor(solution, cols.b[None, :], np.moveaxis(S, 1, 0))  # (orders, n)
    return field_sum(cols.E0[:, None], cols.eps[:, None], F[:, :, None], G)


def _q_moment(solution, cols, load, t, orders, **opts):
    reaction_moment_factor(solution, cols.b, np.zeros((4, 1)))  # refuse a translation first
    G = _factors(solution, cols, load, t, orders, **opts)
    _, S = solution.unit_fields(
        cols.b / cols.h, cols.nu, cols.b / cols.h, cols.b1 / cols.h, G.shape[0]
    )
    M = reaction_moment_factor(solution, cols.b[None, :], np.moveaxis(S, 1, 0))  # (orders, n)
    return field_sum(cols.E0[:, None], cols.eps[:, None], M[:, :, None], G)


def _q_root(solution, cols, load, t, orders, **opts):
    # u0(t) = h T_1(t) (theta = h T_1 / b): the load itself, or the creep under a Force
    T1 = _factors(solution, cols, load, t, 1, kind="displacement", **opts)[0]
    return load_length(solution, cols.h, cols.b)[:, None] * T1


def _q_relax(solution, cols, load, t, orders, *, threshold: float = FRACTION, **opts):
    horizon = float(np.max(t))
    rt = relaxation_time(solution, cols.kernels, load, horizon, threshold, t0=cols.t0, **opts)
    out = rt[cols.kernel_index]
    out[cols.amplitude == 0.0] = np.nan
    return out


@dataclass(frozen=True)
class Quantity:
    """A named result: units, definition, whether it has a time axis, and its evaluator.

    ``motion_units`` gives the units where the root's motion changes them (a rotation's
    root displacement is theta in rad); :meth:`units_for` reads it.
    """

    units: str
    description: str
    timed: bool
    evaluate: Callable[..., NDArray[np.float64]]
    motion_units: tuple[tuple[str, str], ...] = ()

    def units_for(self, motion: str) -> str:
        """The units of this quantity for a model with this root motion."""
        return dict(self.motion_units).get(motion, self.units)


#: the named quantities of the runtime (sweep, CLI, reports); one definition each
QUANTITIES: dict[str, Quantity] = {
    "srr_inner_peak": Quantity("Pa", "sigma_rr(b, 0, t)", True, _q_inner),
    "srr_outer": Quantity("Pa", "sigma_rr(b1, 0, t)", True, _q_outer),
    "inner_outer_diff": Quantity(
        "1", "(sigma_rr(b, 0, t) - sigma_rr(b1, 0, t)) / sigma_rr(b, 0, t)", True, _q_diff
    ),
    "reaction_force": Quantity(
        "N/m", "x-force per unit root height exerted on the root", True, _q_force
    ),
    "reaction_moment": Quantity(
        "N m/m",
        "moment per unit root height about the root's axis exerted on the root (rotation)",
        True,
        _q_moment,
    ),
    "root_displacement": Quantity(
        "m",
        "root displacement u0(t) (+x; rad: theta(t) for a rotation; the creep under a Force)",
        True,
        _q_root,
        motion_units=(("rotation", "rad"),),
    ),
    "relax_time": Quantity(
        "s",
        "first time |sigma_rr(b, 0, t)| <= threshold * |sigma_rr(b, 0, 0+)| (NaN: not within max(t))",
        False,
        _q_relax,
    ),
}


def evaluate(
    quantity: str,
    solution: Solution,
    cols: Columns,
    load: Load | Force,
    t: ArrayLike,
    *,
    orders: int | None = None,
    **options: Any,
) -> NDArray[np.float64]:
    """Named ``quantity`` at every point: shape (n, T), or (n,) for untimed quantities."""
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity={quantity!r} is invalid: need one of {', '.join(QUANTITIES)}")
    T = np.atleast_1d(np.asarray(t, dtype=float))
    k = solution.orders if orders is None else orders
    return QUANTITIES[quantity].evaluate(solution, cols, load, T, k, **options)


# ---------------------------------------------------------------------- relaxation time

#: bracketing grid below the horizon: decades and points per decade
_RELAX_DECADES, _RELAX_PER_DECADE = 9, 8


def _illinois(f: Callable, lo, hi, flo, fhi, rtol: float = 1e-13, maxiter: int = 200):
    """Vectorised Illinois (modified regula falsi) for f(active, x) with flo > 0 > fhi."""
    lo, hi, flo, fhi = (np.array(a, dtype=float) for a in (lo, hi, flo, fhi))
    x = hi.copy()
    side = np.zeros(lo.size, dtype=int)
    active = np.arange(lo.size)
    for _ in range(maxiter):
        if not active.size:
            break
        a, b, fa, fb = lo[active], hi[active], flo[active], fhi[active]
        c = b - fb * (b - a) / (fb - fa)
        bad = ~((c > a) & (c < b))
        c[bad] = 0.5 * (a[bad] + b[bad])
        fc = np.asarray(f(active, c), dtype=float)
        x[active] = c
        neg, pos = fc < 0, fc > 0
        ia, ib = active[pos], active[neg]
        # new point on the positive side: lo moves; if it moved last time too, halve f(hi)
        lo[ia], flo[ia] = c[pos], fc[pos]
        fhi[ia[side[ia] == 1]] *= 0.5
        side[ia] = 1
        hi[ib], fhi[ib] = c[neg], fc[neg]
        flo[ib[side[ib] == -1]] *= 0.5
        side[ib] = -1
        done = ~(neg | pos) | (hi[active] - lo[active] <= rtol * hi[active])
        active = active[~done]
    return x


def relaxation_time(
    solution: Solution,
    kernels: Kernel | Sequence[Kernel],
    load: Load,
    horizon: float,
    threshold: float = FRACTION,
    *,
    t0: float = 3600.0,
    **options: Any,
) -> NDArray[np.float64]:
    """Relaxation time of each kernel: the first t in (0, horizon] with
    ``abs(G_1(t))`` <= threshold ``abs(G_1(0+))`` (s); NaN where none is found.

    The definition is :mod:`pdlsym.relaxation_time`'s (used by the claims and the audit, one
    ratio at a time); this is its vectorised form over many kernels, for parameter studies.

    G_1 is the order-0 stress factor, so this is the first time ``abs(sigma(r, phi, t))`` falls below
    ``threshold`` times its instantaneous value at every point (the order-eps correction
    vanishes between kinks).  The crossing is bracketed on a log grid (8 points per decade over
    9 decades below the horizon, and [0, first point]), then refined by vectorised Illinois
    iteration on the inverted factor to ~1e-13 relative.  A dip between grid points that
    recovers before the next one is missed.
    """
    check_displacement("load", load)  # under force control the order-0 stress does not relax
    ks = (kernels,) if isinstance(kernels, Kernel) else tuple(kernels)
    thr = float(threshold)
    if not 0.0 < thr < 1.0:
        raise ValueError(f"threshold={threshold!r} is out of range: need 0 < threshold < 1")
    horizon = float(horizon)
    if not (math.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon={horizon!r} is out of range: need max(t) > 0")
    j0 = math.fsum(j for ti, j, _ in load.pieces() if ti == 0.0)
    if j0 == 0.0:
        raise ValueError(
            f"relax_time needs a load with a jump at t = 0: sigma(0+) = 0 for load={load!r}"
        )
    g0 = j0 * np.array([k.initial for k in ks])
    n, window, delta = engine.check_options(
        options.get("N"), options.get("window", engine.DEFAULT_WINDOW),
        options.get("delta", engine.DEFAULT_DELTA),
    )  # fmt: skip
    opts = {"N": n, "window": window, "delta": delta}
    grid = horizon * np.logspace(-_RELAX_DECADES, 0.0, _RELAX_DECADES * _RELAX_PER_DECADE + 1)
    grid[-1] = horizon
    K = len(ks)
    out = np.full(K, np.nan)
    step = max(1, 20_000 // grid.size)
    for k0 in range(0, K, step):
        sl = slice(k0, min(K, k0 + step))
        kk = ks[sl]
        G = timefactors.time_factors(solution, kk, load, grid, t0=t0, h=1.0, orders=1, **options)
        fgrid = np.abs(G[0] / g0[sl, None]) - thr
        below = fgrid <= 0.0
        has = np.nonzero(below.any(axis=1))[0]
        if not has.size:
            continue
        first = np.argmax(below[has], axis=1)
        lo = np.where(first > 0, grid[np.maximum(first - 1, 0)], 0.0)
        flo = np.where(first > 0, fgrid[has, np.maximum(first - 1, 0)], 1.0 - thr)
        hi = grid[first]
        fhi = fgrid[has, first]
        sub = [kk[i] for i in has]
        gsub = g0[sl][has]

        def f(active, x, sub=sub, gsub=gsub):
            v = timefactors.evaluate(
                solution, tuple(sub[i] for i in active), load, np.asarray(x, dtype=float),
                t0=t0, h=1.0, scale=1.0, kind="stress", orders=1, own_times=True, **opts,
            )[0]  # fmt: skip
            return np.abs(v / gsub[active]) - thr

        out[np.arange(sl.start, sl.stop)[has]] = _illinois(f, lo, hi, flo, fhi)
    return out
