"""Accuracy map of the generated unit fields W_k, S_k (issue 12), against high precision.

For every cell (nu, b1/b) of a grid and every order k: the normwise relative error over r,
max_r |got - ref| / max_r |ref| per component, the worst over the components of W_k (u, v) and,
separately, of S_k (rr, pp, rp, zz).  The reference is the derivation's closed form executed in
mpmath (:func:`refs.mp_fields`, ``dps`` digits; the closed form cancels by up to ~1e27 in the
thinnest cells, so its own error is estimated by repeating the cells at ``dps + 20`` digits).
The generated ``fields`` solve the same problems by a matrix exponential of their
constant-coefficient form in log r, so they share no code path with the reference -- except for
b1/b > 4, where they evaluate the same closed form in double precision (the cells there check
its rounding; the independent solver of tests/independent checks order 1 at b1/b = 5).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

try:  # as a script (bench/run.py) and as a module (tests)
    import refs
except ImportError:  # pragma: no cover
    from bench import refs

NUS = (0.28, 0.3, 0.4, 0.45, 0.49, 0.499, 0.4999, 0.49999)
RATIOS = (1.001, 1.01, 1.02, 1.05, 1.083, 1.2, 1.5, 2.0, 5.0)
B = 0.2122  # the paper's root radius / h: the fields depend on r/b and b1/b only
COMPONENTS = ("u", "v", "rr", "pp", "rp", "zz")


def radii(b: float, b1: float, n: int) -> np.ndarray:
    """n radii from b to b1 inclusive (both ends exact: the boundary stresses matter most)."""
    r = b + (b1 - b) * np.linspace(0.0, 1.0, n)
    r[0], r[-1] = b, b1
    return r


def reference(module: Any, r: np.ndarray, nu: float, b: float, b1: float, dps: int) -> np.ndarray:
    """(orders, 6, len(r)) of mpf: W_k (u, v) and S_k (rr, pp, rp, zz) from the closed form."""
    out = np.empty((module.ORDERS, 6, len(r)), dtype=object)
    for i, ri in enumerate(r):
        vals = refs.mp_fields(module, float(ri), nu, b, b1, dps=dps)
        for k in range(module.ORDERS):
            names = (f"W{k + 1}_u", f"W{k + 1}_v") + tuple(
                f"S{k + 1}_{c}" for c in module.STRESS_COMPONENTS
            )
            out[k, :, i] = [vals.get(nm, 0) for nm in names]
    return out


def normwise(got: np.ndarray, ref: np.ndarray) -> float:
    """max over components of max_r |got - ref| / max_r |ref|; an all-zero reference row must
    be reproduced exactly (else inf)."""
    worst = 0.0
    for g, rf in zip(got, ref, strict=True):
        size = max(abs(float(x)) for x in rf)
        err = max(abs(float(gi - x)) for gi, x in zip(g, rf, strict=True))
        if size == 0:
            worst = max(worst, 0.0 if err == 0 else math.inf)
        else:
            worst = max(worst, err / size)
    return worst


def cell(module: Any, nu: float, ratio: float, *, n_r: int = 7, dps: int = 60) -> dict:
    """Errors of W_k and S_k for one (nu, b1/b) cell: {"W": [..per order], "S": [...]}."""
    b = B
    b1 = b * ratio
    r = radii(b, b1, n_r)
    disp, stress = module.fields(r, nu, b, b1)
    got = np.concatenate([disp, stress], axis=1)  # (orders, 6, r)
    ref = reference(module, r, nu, b, b1, dps)
    d0, s0 = module.order0_fields(r, nu, b, b1)  # order 1 alone: its own (4 x 4) propagator
    return {
        "W": [normwise(got[k, :2], ref[k, :2]) for k in range(module.ORDERS)],
        "S": [normwise(got[k, 2:], ref[k, 2:]) for k in range(module.ORDERS)],
        "W0": normwise(d0, ref[0, :2]),
        "S0": normwise(s0, ref[0, 2:]),
    }


def reference_error(module: Any, nu: float, ratio: float, *, n_r: int = 7, dps: int = 60):
    """Normwise difference of the reference at dps and dps + 20 digits (its own error)."""
    b = B
    b1 = b * ratio
    r = radii(b, b1, n_r)
    lo, hi = reference(module, r, nu, b, b1, dps), reference(module, r, nu, b, b1, dps + 20)
    return max(normwise(lo[k], hi[k]) for k in range(module.ORDERS))


def accuracy_map(module: Any, nus=NUS, ratios=RATIOS, *, n_r: int = 7, dps: int = 60) -> dict:
    """log10 of the normwise relative errors over the grid: {"W1": [[..nu..] per ratio], ...}."""
    cells = {(nu, q): cell(module, nu, q, n_r=n_r, dps=dps) for q in ratios for nu in nus}
    out: dict[str, Any] = {"nu": list(nus), "b1_over_b": list(ratios)}
    for k in range(module.ORDERS):
        for kind in ("W", "S"):
            out[f"{kind}{k + 1}"] = [
                [round(math.log10(max(cells[(nu, q)][kind][k], 1e-17)), 2) for nu in nus]
                for q in ratios
            ]
    for kind in ("W", "S"):  # order0_fields, named W1o/S1o
        out[f"{kind}1o"] = [
            [round(math.log10(max(cells[(nu, q)][f"{kind}0"], 1e-17)), 2) for nu in nus]
            for q in ratios
        ]
    return out


def worst(amap: dict, key: str) -> float:
    """The largest error (not its log) of one field over the map."""
    return 10.0 ** max(max(row) for row in amap[key])
