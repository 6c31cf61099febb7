"""Prototype: hyperbola contours anchored at each evaluation time (issue 24).

pdlsym's runtime groups the sorted shifted times into windows of ratio Lambda that share one
contour, so the value at t depends on which other times are in the call.  Here every
evaluation time tau = t/t0 has its own windows

    [tau/Lambda^(j+1), tau/Lambda^j]   (place="top": the piece at t_i = 0 at a window's top)
    [tau/Lambda^j, tau/Lambda^(j-1)]   (place="bottom": at a window's bottom)

and each shifted time s_i = (t - t_i)/t0 uses the W&T hyperbola of its window j (the design of
``pdlsym.inversion._hyperbola_design``, N nodes, strip angle delta).  The pieces that share a
window are summed on its nodes as one load factor, without cancellation:

    sum_i w_i e^(s_i z) = e^(s_top z) [sum_i w_i + sum_i w_i expm1(-(s_top - s_i) z)]

(sum_i w_i by math.fsum: for a ramp it is S - S = 0 exactly, and the rest is
-S expm1(-T z) ~ S T z -- no Taylor truncation, no difference of large responses).  So a
time's value depends only on t, the load and (N, Lambda, delta); the cost is N nodes per
window that holds a piece, times the kernel evaluations on them.

Run: ``.venv/bin/python bench/anchored_contour.py`` (compares against
tests/independent/timefactors.py; ~2-3 min).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from pdlsym import Elastic, History, Prony, Rabotnov, Ramp
from pdlsym.inversion import _hyperbola_design
from pdlsym.kernels import one_minus_K_star

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "bench"))
from independent import timefactors as ref  # noqa: E402

T0 = 3600.0
NAMES = ("G1", "T2", "T3", "T4", "G3", "G4")


def unit_transforms(z, D, jump: bool, K=None) -> dict:
    """The factors of the unit jump/slope on the nodes (p conjugate to tau, D = 1 - K*).

    With ``K`` (K* on the nodes, computed directly, not as 1 - D) the leading polynomial
    p^n of each factor p^n / D^m (n = 2(k-2), R(0+) = 1) is removed before the contour:
    p^n (D^-m - 1) with D^-1 - 1 = K*/D, free of cancellation.  Its inverse is an impulse at
    the kink, so the regular part is unchanged, but its rounding no longer reaches the sum."""
    if jump:
        return {"G1": D / z}
    z2 = z * z
    if K is None:
        q = z2 / D
        return {"G1": D / z2, "T2": 1 / D, "T3": q / D, "T4": q * q / D, "G3": q, "G4": q * q}
    a = K / D  # 1/D - 1

    def rest(m):  # D^-m - 1 = (1 + a)^m - 1
        return sum(math.comb(m, j) * a**j for j in range(1, m + 1))

    z4 = z2 * z2
    return {"G1": D / z2, "T2": rest(1), "T3": z2 * rest(2), "T4": z4 * rest(3),
            "G3": z2 * rest(1), "G4": z4 * rest(2)}  # fmt: skip


def anchored(
    kernel, pieces, t, *, N=40, window=10.0, delta=0.25, place="top", t0=T0, subtract=False
):
    """Factors (dict name -> (len(t),)) of a load by anchored contours; and the nodes per time."""
    alpha, h, mu_t0 = _hyperbola_design(N, window, delta)
    u = (np.arange(N) + 0.5) * h
    z_unit = 1.0 + np.sin(1j * u - alpha)
    dz_unit = 1j * np.cos(1j * u - alpha) * (h / math.pi)
    out = {n: np.zeros(len(t)) for n in NAMES}
    nodes = np.zeros(len(t), dtype=int)
    lw = math.log(window)
    for it, ti in enumerate(t):
        tau = ti / t0
        groups: dict[int, list] = {}
        for tk, jk, sk in pieces:
            if ti <= tk:
                continue
            s = (ti - tk) / t0
            j = int(math.floor(math.log(tau / s) / lw + 1e-12))  # 0 <= j: s in window j
            groups.setdefault(j, []).append((s, jk, sk * t0))
        for j, grp in groups.items():
            lo = tau / window ** (j + 1) if place == "top" else tau / window**j
            mu = mu_t0 / lo
            z = mu * z_unit
            wts = mu * dz_unit
            D = one_minus_K_star([kernel], z / t0)[0]
            K = np.asarray(kernel.K_star(z / t0), dtype=complex) if subtract else None
            s_top = max(s for s, _, _ in grp)
            e_top = np.exp(s_top * z)
            for jump in (True, False):
                w = [(s, (jk if jump else sk)) for s, jk, sk in grp]
                w = [(s, x) for s, x in w if x != 0.0]
                if not w:
                    continue
                W0 = math.fsum(x for _, x in w)
                L = W0 + sum(x * np.expm1(-(s_top - s) * z) for s, x in w if s != s_top)
                for name, F in unit_transforms(z, D, jump, K).items():
                    out[name][it] += np.sum(F * e_top * L * wts).imag
            nodes[it] += N
    return out, nodes


def kernel_pairs():
    out = []
    for g in (0.1, 0.3, 0.7, 1.0):
        for tau in (10.0, 550.0, 1e4):
            for r in (0.0, 0.2):
                out.append((Rabotnov(g, tau, r), ref.rabotnov(g, tau, r)))
    out.append((Elastic(), ref.elastic()))
    out.append((Prony((0.3, 0.4), (30.0, 2000.0)), ref.prony((0.3, 0.4), (30.0, 2000.0))))
    return out


LOADS = {
    "ramp": Ramp(1.0, 20.0),
    "history": History((0.0, 20.0, 200.0, 2000.0, 9000.0), (0.2, 1.0, 0.7, 0.9, 0.4)),
}


def probe_times(load, n_log=25):
    kinks = [ti for ti, _, _ in load.pieces()]
    t = set(np.geomspace(1.0, 36000.0, n_log).tolist())
    t.update(k + d for k in kinks for d in (1.0, 10.0))
    return np.array(sorted(x for x in t if x not in kinks and 1.0 <= x <= 36000.0))


def build_reference(pairs, loads, n_log):
    R = {}
    for lname, load in loads.items():
        t = probe_times(load, n_log)
        for j, (_, rk) in enumerate(pairs):
            vals, sizes = ref.factors_of_load(rk, load.pieces(), t.tolist(), t0=T0, sizes=True)
            R[lname, j] = (t, np.array(vals).T, np.array(sizes).T)
    return R


def worst(pairs, loads, R, **opts):
    """Worst pointwise relative error per factor (|X| >= 1e-3 max |X| of the curve), worst
    absolute error of vanishing factors, and mean nodes per time."""
    res = {n: 0.0 for n in NAMES}
    nodes = []
    for lname, load in loads.items():
        for j, (k, _) in enumerate(pairs):
            t, vals, sizes = R[lname, j]
            got, nn = anchored(k, load.pieces(), t, **opts)
            nodes.append(nn.mean())
            for n in NAMES:
                want = vals[ref.FACTORS.index(n)]
                size = sizes[ref.FACTORS.index(n)]
                scale = np.max(np.abs(want))
                if scale <= 1e-28 * np.max(size):
                    continue  # no regular part (reported separately by the accuracy bench)
                m = np.abs(want) >= 1e-3 * scale
                res[n] = max(res[n], float(np.max(np.abs(got[n][m] - want[m]) / np.abs(want[m]))))
    return res, float(np.mean(nodes))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    pairs = kernel_pairs()
    if args.quick:
        pairs = pairs[::3]
    c0 = time.perf_counter()
    R = build_reference(pairs, LOADS, 12 if args.quick else 25)
    print(f"reference: {time.perf_counter() - c0:.0f} s, {len(pairs)} kernels")
    print("| N | Lambda | delta | place | G1 | T2 | T3 | T4 | G3 | G4 | nodes/time |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    grid = [
        (N, lam, dl, pl)
        for N in (24, 32, 40, 48)
        for lam in (2.0, 4.0, 10.0)
        for dl in (0.1, 0.25, 0.4)
        for pl in ("top", "bottom")
    ]
    if args.quick:
        grid = [g for g in grid if g[2] == 0.25]
    for N, lam, dl, pl in grid:
        res, nodes = worst(pairs, LOADS, R, N=N, window=lam, delta=dl, place=pl)
        cells = " | ".join(f"{res[n]:.1e}" for n in NAMES)
        print(f"| {N} | {lam:g} | {dl} | {pl} | {cells} | {nodes:.0f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
