"""Global-fit study: ``python bench/fit_global.py [--repeats 200] [--out FILE]``.

Seeded synthetic data for :func:`pdlsym.fit.fit_curves` (issue 27): four stress-relaxation
curves at the displacement levels of Komatsu et al. 2007 (35, 55, 75, 95 um), each read as
the relaxation modulus sigma_k(t)/eps_k at 30 log-spaced times on 1 s .. 5 h, with seeded
Gaussian noise of 1 % or 5 % of E0 (the stress noise of each level divided by its strain).

* linear data: one Rabotnov kernel (gamma 0.5, tau 100 s, relaxed_ratio 0.3, E0 680 kPa) for
  every level; the global fit shares all four parameters.  Measured: coverage of the 95 %
  Wald intervals of each shared parameter (target 0.93-0.97) and the rejection rate of the
  linearity F test at 5 % (target ~0.05);
* strain-dependent data (the power of the test): the same kernel with relaxed_ratio rising
  linearly with the level -- less relaxation at larger deformation, as Komatsu 2007 report --
  "strong" 0.20 -> 0.40 and "mild" 0.27 -> 0.33 from 35 to 95 um.

Each repeat fits the four curves alone and jointly (fit_curves, 3 starts); the time of one
repeat is recorded, and for the linear data the estimates' standard deviation over the
repeats against the mean standard error the fits report (``sd_over_mean_se``: above 1 the
Wald intervals are too short) and the estimates' bias in standard deviations.  Seeds are
0 .. repeats-1, so a larger ``--repeats`` extends a smaller study.  ``--profile N``:
instead, profile-likelihood intervals of the shared parameters on N repeats of the linear
data (and the same fits' Wald intervals, paired).  ``--noise`` and ``--models`` select
rows.  Results go to bench/fit_global_results.json (atomically; ``--out`` elsewhere).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from pdlsym import Rabotnov
from pdlsym._atomic import write_text
from pdlsym.fit import fit_curves

HERE = Path(__file__).resolve().parent
LEVELS_UM = (35.0, 55.0, 75.0, 95.0)
TRUE = {"gamma": 0.5, "tau": 100.0, "relaxed_ratio": 0.3, "E0": 680e3}
T = np.geomspace(1.0, 5 * 3600.0, 30)
#: relaxed_ratio at the lowest and the highest level
DEPENDENCE = {"linear": (0.3, 0.3), "mild": (0.27, 0.33), "strong": (0.2, 0.4)}


def curves(model: str, noise: float, seed: int) -> list[dict]:
    lo, hi = DEPENDENCE[model]
    rng = np.random.default_rng(seed)
    out = []
    for u in LEVELS_UM:
        rr = lo + (hi - lo) * (u - LEVELS_UM[0]) / (LEVELS_UM[-1] - LEVELS_UM[0])
        k = Rabotnov(TRUE["gamma"], TRUE["tau"], rr)
        y = TRUE["E0"] * (np.asarray(k.relaxation(T)) + noise * rng.standard_normal(T.size))
        out.append({"t": T, "y": y, "unit": "Pa"})
    return out


def _wald(g, name: str, level: float = 0.95) -> tuple[float, float]:
    """The Wald interval of ``name`` (in log for tau, E0) from the fit's standard error: the
    default method's interval beside a profile one of the same fit."""
    from scipy import stats

    q = float(stats.t.ppf(0.5 + level / 2, g.dof))
    x, se = g.params[name], g.stderr[name]
    if name in ("tau", "E0"):
        return x * np.exp(-q * se / x), x * np.exp(q * se / x)
    return x - q * se, x + q * se


def study(model: str, noise: float, repeats: int, interval: str = "wald") -> dict:
    hits = {k: 0 for k in TRUE}
    wald_hits = {k: 0 for k in TRUE}
    est: dict[str, list[float]] = {k: [] for k in TRUE}
    ses: dict[str, list[float]] = {k: [] for k in TRUE}
    joint = rejected = fails = 0
    times, ps = [], []
    for seed in range(repeats):
        cs = curves(model, noise, seed)
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                g = fit_curves(cs, warn=False, interval=interval)
            except Exception:  # noqa: BLE001 - counted
                fails += 1
                continue
        times.append(time.perf_counter() - t0)
        ok = True
        for k, v in TRUE.items():
            lo, hi = g.intervals[k]
            inside = lo <= v <= hi
            hits[k] += inside
            ok &= inside
            a, b = _wald(g, k)
            wald_hits[k] += a <= v <= b
            est[k].append(g.params[k])
            ses[k].append(g.stderr[k])
        joint += ok
        assert g.linearity is not None
        rejected += g.linearity.rejected
        ps.append(g.linearity.p_value)
    n = repeats - fails
    out = {
        "model": model,
        "interval": interval,
        "relaxed_ratio_range": DEPENDENCE[model],
        "noise": noise,
        "repeats": repeats,
        "failures": fails,
        "rejection_rate": rejected / n,
        "median_p": float(np.median(ps)),
        "seconds_per_repeat_median": statistics.median(times),
    }
    if model == "linear":
        out["coverage"] = {k: h / n for k, h in hits.items()}
        out["joint_coverage"] = joint / n
        if interval != "wald":  # the same fits' Wald intervals, paired
            out["wald_coverage"] = {k: h / n for k, h in wald_hits.items()}
        # why a Wald interval misses: the estimates' spread over the repeats against the
        # mean standard error the fits report (1: calibrated), and their bias in sds
        out["sd_over_mean_se"] = {k: float(np.std(est[k]) / np.mean(ses[k])) for k in TRUE}
        out["bias_in_sd"] = {k: float((np.mean(est[k]) - TRUE[k]) / np.std(est[k])) for k in TRUE}
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--out", default=str(HERE / "fit_global_results.json"))
    ap.add_argument(
        "--profile",
        type=int,
        default=0,
        metavar="REPEATS",
        help="instead: profile-likelihood coverage on linear data, REPEATS repeats (and the "
        "same fits' Wald coverage)",
    )
    ap.add_argument("--noise", default="0.01,0.05", help="noise levels, comma-separated")
    ap.add_argument("--models", default="linear,mild,strong", help="data models to run")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    rows = []
    noises = [float(x) for x in args.noise.split(",")]
    plan = [(m, n, args.repeats, "wald") for m in args.models.split(",") for n in noises]
    if args.profile:
        plan = [("linear", n, args.profile, "profile") for n in noises]
    for model, noise, repeats, interval in plan:
        row = study(model, noise, repeats, interval)
        rows.append(row)
        print(json.dumps(row), flush=True)
    report = {
        "design": {
            "levels_um": LEVELS_UM,
            "times": "30 log-spaced, 1 s .. 5 h",
            "true": TRUE,
            "noise": "Gaussian, fraction of E0 per point",
            "alpha": 0.05,
            "level": 0.95,
        },  # fmt: skip
        "rows": rows,
        "total_seconds": time.perf_counter() - t0,
        "python": sys.version.split()[0],
        "machine": platform.machine(),
    }
    write_text(args.out, json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
