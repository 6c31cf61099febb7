"""Accuracy of pdlsym's time factors T_k, G_k (orders 2-4) against the mpmath reference.

The reference is ``tests/independent/timefactors.py`` (fixed Talbot at 72 digits on the
time-shifted pieces, summed at that precision; checked against closed forms in
tests/test_timefactors_reference.py).  Orders 3 and 4 need a spec with four eps-terms:
``bench/specs/orders4.toml``, generated into the user cache on first use (~60 s).

For each load (Step, Ramp(1, 20 s), a 5-piece History), kind (stress G_k, displacement T_k)
and order, over probe times 1 s ... 10 h (a log grid and times 1 s and 10 s after every kink),
every probe time t is evaluated by ``pdlsym.timefactors.time_factors``

* ``alone``: in a call with t only,
* ``grid11``: in a call with t and 10 other times (log-spaced 1 s ... 10 h),
* ``grid1000``: in a call with t and 999 other times,

and compared with the reference.  Two measures, worst over the kernels and probe times:

* ``curve``: |error| / max_t |X| (max over the probe times of that load, kernel, kind, order);
* ``point``: |error| / |X(t)| where |X(t)| >= POINT_FLOOR max_t |X| (pointwise relative).

A factor that vanishes identically for a kernel (max_t |X| below 1e-28 of the reference's
Talbot sizes, e.g. T_3 of a ramp
for a Maxwell kernel: a polynomial in p) is reported by its absolute error (``abs``).

Run: ``.venv/bin/python bench/timefactors_accuracy.py [--quick]`` (~2-4 min; --quick: fewer
kernels and times).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from pdlsym import Elastic, History, Prony, Rabotnov, Ramp, Step
from pdlsym.solution import bind
from pdlsym.timefactors import time_factors

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from independent import timefactors as ref  # noqa: E402

T0 = 3600.0
SPEC = ROOT / "bench" / "specs" / "orders4.toml"
POINT_FLOOR = 1e-3
GAMMAS = (0.1, 0.3, 0.7, 1.0)
TAUS = (10.0, 550.0, 1e4)
RATIOS = (0.0, 0.2)
PRONY = ((0.3, 0.4), (30.0, 2000.0))

LOADS = {
    "step": Step(1.0),
    "ramp": Ramp(1.0, 20.0),
    "history": History((0.0, 20.0, 200.0, 2000.0, 9000.0), (0.2, 1.0, 0.7, 0.9, 0.4)),
}


def kernel_pairs(quick: bool = False):
    """(label, pdlsym kernel, reference kernel) for the map."""
    out = []
    gammas, taus, ratios = (
        ((0.3, 1.0), (10.0, 550.0), (0.0, 0.2)) if quick else (GAMMAS, TAUS, RATIOS)
    )
    for g in gammas:
        for tau in taus:
            for r in ratios:
                out.append(
                    (f"R(g={g},tau={tau:g},r={r})", Rabotnov(g, tau, r), ref.rabotnov(g, tau, r))
                )
    out.append(("Elastic", Elastic(), ref.elastic()))
    out.append(("Prony", Prony(*PRONY), ref.prony(*PRONY)))
    return out


def probe_times(load, n_log: int = 25) -> np.ndarray:
    """A log grid 1 s ... 10 h plus 1 s and 10 s after every kink (not the kinks themselves)."""
    kinks = [ti for ti, _, _ in load.pieces()]
    t = set(np.geomspace(1.0, 36000.0, n_log).tolist())
    t.update(k + d for k in kinks for d in (1.0, 10.0))
    t = {x for x in t if x not in kinks and 1.0 <= x <= 36000.0}
    return np.array(sorted(t))


def company(t: float, n: int) -> np.ndarray:
    """t first, then n - 1 other log-spaced times 1 s ... 10 h (none equal to t)."""
    if n == 1:
        return np.array([t])
    others = np.geomspace(1.0, 36000.0, n - 1) * (1.0 + 1e-9)
    return np.concatenate([[t], others])


def engine(sol, kernels, load, t, kind, n_company, **opts):
    """pdlsym's factors (orders 4, K, len(t)) with every t in its own call of n_company times."""
    out = np.empty((sol.orders, len(kernels), t.size))
    for i, ti in enumerate(t):
        X = time_factors(
            sol, kernels, load, company(ti, n_company), t0=T0, h=1.0, kind=kind, **opts
        )
        out[:, :, i] = X[:, :, 0]
    return out


def reference(ref_kernels, load, t):
    """Reference factors and the scale of their absolute error, each (8 names, K, len(t)) in
    ref.FACTORS order."""
    out = np.empty((2, len(ref.FACTORS), len(ref_kernels), t.size))
    for j, rk in enumerate(ref_kernels):
        vals, sizes = ref.factors_of_load(rk, load.pieces(), t.tolist(), t0=T0, sizes=True)
        out[0, :, j, :], out[1, :, j, :] = np.array(vals).T, np.array(sizes).T
    return out


#: a factor whose reference stays below VANISH x the Talbot sizes has no regular part
VANISH = 1e-28


def errors(got, want, sizes):
    """(curve, point, absolute) worst errors over kernels and times for one factor: got, want,
    sizes of shape (K, T).  Kernels whose factor vanishes go to ``absolute``."""
    scale = np.max(np.abs(want), axis=1)
    live = scale > VANISH * np.max(sizes, axis=1)
    err = np.abs(got - want)
    curve = np.max(err[live] / scale[live, None]) if live.any() else np.nan
    mask = live[:, None] & (np.abs(want) >= POINT_FLOOR * scale[:, None])
    point = np.max(err[mask] / np.abs(want[mask])) if mask.any() else np.nan
    absolute = np.max(err[~live]) if (~live).any() else np.nan
    return curve, point, absolute


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer kernels and probe times")
    args = ap.parse_args(argv)
    sol = bind(SPEC)
    pairs = kernel_pairs(args.quick)
    kernels = [k for _, k, _ in pairs]
    rks = [r for _, _, r in pairs]
    companies = {"alone": 1, "grid11": 11, "grid1000": 1000}
    print(f"{len(pairs)} kernels; spec {sol.name!r} with {sol.orders} orders; t0 = {T0:g} s")
    for lname, load in LOADS.items():
        t = probe_times(load, 12 if args.quick else 25)
        c0 = time.perf_counter()
        R = reference(rks, load, t)
        print(f"\n## {lname}: {t.size} probe times; reference {time.perf_counter() - c0:.1f} s")
        print("| kind | order | " + " | ".join(f"{c} curve / point" for c in companies) + " |")
        print("|---|---|" + "---|" * len(companies))
        for kind, letter in (("stress", "G"), ("displacement", "T")):
            E = {c: engine(sol, kernels, load, t, kind, n) for c, n in companies.items()}
            for k in range(1, 5):
                want, sizes = R[:, ref.FACTORS.index(f"{letter}{k}")]
                cells = []
                for c in companies:
                    cu, po, ab = errors(E[c][k - 1], want, sizes)
                    cell = f"{cu:.1e} / {po:.1e}"
                    if not np.isnan(ab):
                        cell += f" (abs {ab:.0e})"
                    cells.append(cell)
                print(f"| {letter}_{k} | {k} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
