"""pdlsym benchmarks: ``make bench`` = ``python bench/run.py [--quick] [--out FILE] [--profile]``.

Sections (each measured within one run, competitors interleaved repeat by repeat, medians):

1. ``step``  -- sigma_rr(b, 0, t) for a step load at 100 times 1 s .. 10 h: pdlsym vs
   mpmath.invertlaplace (talbot, default precision) of the same Laplace-domain stress vs the
   closed form (elastic field x Mittag-Leffler relaxation); errors against a 30-digit
   reference (Mittag-Leffler series at 30 + guard digits, cross-checked with invertlaplace at
   dps = 30).
2. ``grid``  -- all four stresses on a 200 x 361 x 100 (r, phi, t) grid: wall time, peak
   memory, error on a subsample against mpmath evaluation of the generated fields x R(t).
3. ``ramp``  -- ramp-and-hold (T = 600 s): pdlsym vs invertlaplace with the time-shift split,
   errors against invertlaplace at dps = 30.
4. ``regen`` -- ``pdlsym generate`` cold (--no-cache) and no-op, import time of the generated
   module, and a run-time check that SymPy is never imported.
5. ``fields`` -- accuracy map of the generated unit fields W_k, S_k of every built-in module
   (log10 normwise relative error over nu x b1/b against the closed form in mpmath at 60 digits,
   bench/accuracy.py), and the cost of ``order0_fields`` / ``fields`` (matrix exponential)
   next to the closed form ``_closed_form`` they replaced, per 1,000 points and per 1,000
   parameter sets.
6. ``percall`` -- the cost users feel in loops (issue 19): one call at one time, the cost per
   point at 100 and 10,000 times, ramps and a 20-point history against a step, a fit-like loop
   (a new kernel every call) and first calls (new times every call), a 1e5-sample sweep; each
   next to its baselines measured in the same run: the closed form (elastic field x
   pymittagleffler), a lean NumPy floor (the same hyperbola with everything but the kernel
   precomputed: one exp and one product per node), mpmath.invertlaplace (talbot) per point,
   and the previous pdlsym (``--previous REV``, default the branch point; its ``src/pdlsym``
   and ``generated`` from git, timed in a subprocess by the same script).  Issue 24: every
   row of ``ISSUE24_LIMITS`` times pdlsym with a new input each call (time, amplitude, ramp
   time, r, nu, b and b1, kernel, ...) against a stateless lean NumPy baseline
   (``bench/lean.py``) in the same run, interleaved, with the memo hit (the same call
   repeated) beside it; plus the first call in a fresh process, a 1e5-sample sweep and
   ``Tooth.force`` at 10k slices against their lean baselines, and each baseline's relative
   difference from pdlsym (``lean_rel_diff_*``).  Alone: ``python bench/run.py --only percall``.

Results go to bench/results.json (atomically).  Exit status 1 if any section failed or
produced a non-finite figure (missed targets do not change the exit status).
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import io
import json
import math
import os
import platform
import pstats
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import traceback
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mpmath as mp
import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import accuracy  # noqa: E402
import lean  # noqa: E402
import refs  # noqa: E402

from pdlsym import Model, Ramp, Step, published  # noqa: E402

#: the paper's 1 N step: u0/h (dimensionless), times h
U0_PER_H = published.U0_PER_H_1N
T_END = 36000.0  # 10 h
RAMP_T = 600.0
COMPONENTS = ("rr", "pp", "rp", "zz")
N_SMALL = (
    28  # hyperbola nodes of a cheaper variant (docs/numerics.md quotes 3e-13 for R(t) at N = 28)
)


@dataclass(frozen=True)
class Config:
    quick: bool
    n_times: int  # section 1 and 3 time points
    n_times_large: int  # section 1: per-point cost with the fixed cost per call amortised
    n_mp_times: int  # of which mpmath inverts (all in a full run)
    repeats: int  # repeats of the fast methods
    mp_repeats: int  # passes of mpmath over its points
    inner_time: float  # seconds of calls per timed block of a fast method
    grid: tuple[int, int, int]
    grid_repeats: int
    import_runs: int
    noop_runs: int


FULL = Config(
    quick=False, n_times=100, n_times_large=2004, n_mp_times=100, repeats=9, mp_repeats=3,
    inner_time=0.05, grid=(200, 361, 100), grid_repeats=5, import_runs=7, noop_runs=3,
)  # fmt: skip
QUICK = Config(
    quick=True, n_times=12, n_times_large=50, n_mp_times=6, repeats=2, mp_repeats=1,
    inner_time=0.005, grid=(6, 9, 5), grid_repeats=1, import_runs=1, noop_runs=1,
)  # fmt: skip


# ----------------------------------------------------------------------------- utilities


def model() -> Model:
    return Model()


def times(n: int) -> np.ndarray:
    return np.logspace(0.0, math.log10(T_END), n)


#: the clock of per_call (and so of interleave): wall time, or this process's CPU time
#: (``--timer cpu``: on a machine shared with other jobs, whose load inflates wall times)
TIMER: Callable[[], float] = time.perf_counter


def per_call(fn: Callable[[], Any], n: int) -> float:
    t0 = TIMER()
    for _ in range(n):
        fn()
    return (TIMER() - t0) / n


def calibrate(fn: Callable[[], Any], budget: float) -> int:
    """Calls per timed block so that a block takes about ``budget`` seconds (after warm-up)."""
    fn()
    one = per_call(fn, 3)
    return max(1, int(budget / max(one, 1e-7)))


def interleave(fast: dict[str, Callable[[], Any]], slow: dict[str, Callable[[], Any]], cfg: Config):
    """Median seconds per call of each function; blocks run back to back, repeat by repeat."""
    inner = {k: calibrate(f, cfg.inner_time) for k, f in fast.items()}
    for f in slow.values():
        f()  # warm-up (mpmath caches its Talbot coefficients)
    samples: dict[str, list[float]] = {k: [] for k in (*fast, *slow)}
    for rep in range(max(cfg.repeats, cfg.mp_repeats)):
        if rep < cfg.repeats:
            for k, f in fast.items():
                samples[k].append(per_call(f, inner[k]))
        if rep < cfg.mp_repeats:
            for k, f in slow.items():
                samples[k].append(per_call(f, 1))
        if rep < cfg.repeats:  # again after the slow block: the fast ones bracket it
            for k, f in reversed(fast.items()):
                samples[k].append(per_call(f, inner[k]))
    return {k: statistics.median(v) for k, v in samples.items()}, samples


def max_rel(values: Any, ref: list[Any]) -> float:
    """max |v/ref - 1| in high precision (the reference is mpf)."""
    with mp.workdps(40):
        return float(max(abs(mp.mpf(float(v)) / r - 1) for v, r in zip(values, ref, strict=True)))


def field_scale(m: Model, r: float) -> np.ndarray:
    _, S = m.generated.fields(np.asarray(r / m.h), m.nu, m.b / m.h, m.b1 / m.h)
    return S[0]  # order-0 (rr, pp, rp, zz) at r, per unit E0 and unit u0/h


def profile(fn: Callable[[], Any], top: int = 15) -> str:
    prof = cProfile.Profile()
    prof.enable()
    fn()
    prof.disable()
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(top)
    return buf.getvalue()


# ----------------------------------------------------------------------------- section 1


def bench_step(cfg: Config, ctx: dict) -> dict:
    m = model()
    load = Step(U0_PER_H * m.h)
    k = m.kernel
    t = times(cfg.n_times)
    t_mp = (
        t if cfg.n_mp_times >= t.size else t[np.linspace(0, t.size - 1, cfg.n_mp_times).astype(int)]
    )
    S1 = float(field_scale(m, m.b)[0])
    scale = m.E0 * S1 * load.u0 / m.h  # Pa: sigma_rr(b, 0, t) = scale * R(t)
    F = refs.step_transform(scale, k.gamma, k.tau, k.relaxed_ratio)
    g = m.generated

    def pdlsym() -> np.ndarray:
        return m.stress(m.b, 0.0, t, load).rr

    def closed() -> np.ndarray:
        _, S = g.fields(np.asarray(m.b / m.h), m.nu, m.b / m.h, m.b1 / m.h)
        return m.E0 * S[0, 0] * load.u0 * k.relaxation(t) / m.h

    def pdlsym_factor() -> np.ndarray:  # time factor only (no field, no validation of r)
        return m.stress_time_factor(t, load)

    def closed_factor() -> np.ndarray:
        return load.u0 * k.relaxation(t)

    def mpmath_talbot() -> list:
        return refs.invert(F, t_mp)

    t_big = times(cfg.n_times_large)  # per-point cost once the fixed cost per call is amortised

    def pdlsym_large() -> np.ndarray:
        return m.stress(m.b, 0.0, t_big, load).rr

    def closed_large() -> np.ndarray:
        _, S = g.fields(np.asarray(m.b / m.h), m.nu, m.b / m.h, m.b1 / m.h)
        return m.E0 * S[0, 0] * load.u0 * k.relaxation(t_big) / m.h

    def pdlsym_n28() -> np.ndarray:  # fewer hyperbola nodes: the accuracy/speed trade-off
        return m.stress(m.b, 0.0, t, load, N=N_SMALL).rr

    def fields_only() -> Any:
        return g.fields(np.asarray(m.b / m.h), m.nu, m.b / m.h, m.b1 / m.h)

    fast = {
        "pdlsym": pdlsym,
        "closed": closed,
        "pdlsym_factor": pdlsym_factor,
        "closed_factor": closed_factor,
        "fields": fields_only,
        "pdlsym_n28": pdlsym_n28,
        "pdlsym_large": pdlsym_large,
        "closed_large": closed_large,
    }
    med, _ = interleave(fast, {"mpmath": mpmath_talbot}, cfg)
    ctx["step_profile"] = lambda: profile(lambda: [pdlsym() for _ in range(200)])

    ref = [scale * R for R in refs.rabotnov_R(k.gamma, k.tau, k.relaxed_ratio, t, digits=30)]
    ref_mp = [ref[int(np.searchsorted(t, x))] for x in t_mp]
    mp30 = refs.invert(F, t_mp, dps=30)
    with mp.workdps(40):
        ref_check = float(max(abs(a / b - 1) for a, b in zip(mp30, ref_mp, strict=True)))
    n_of = {
        "mpmath": t_mp.size,
        "pdlsym_large": t_big.size,
        "closed_large": t_big.size,
        "fields": 1,
    }
    us = {key: 1e6 * v / n_of.get(key, t.size) for key, v in med.items()}
    return {
        "n_times": int(t.size),
        "n_mpmath_times": int(t_mp.size),
        "pdlsym_us_per_point": us["pdlsym"],
        "closed_us_per_point": us["closed"],
        "mpmath_us_per_point": us["mpmath"],
        "pdlsym_factor_us_per_point": us["pdlsym_factor"],
        "closed_factor_us_per_point": us["closed_factor"],
        "speedup_vs_mpmath": us["mpmath"] / us["pdlsym"],
        "ratio_pdlsym_over_closed": us["pdlsym"] / us["closed"],
        "ratio_factor_pdlsym_over_closed": us["pdlsym_factor"] / us["closed_factor"],
        "fields_us_per_call": us["fields"],
        "pdlsym_N28_us_per_point": us["pdlsym_n28"],
        "speedup_vs_mpmath_N28": us["mpmath"] / us["pdlsym_n28"],
        "n_times_large": int(t_big.size),
        "pdlsym_us_per_point_large": us["pdlsym_large"],
        "closed_us_per_point_large": us["closed_large"],
        "speedup_vs_mpmath_large": us["mpmath"] / us["pdlsym_large"],
        "ratio_pdlsym_over_closed_large": us["pdlsym_large"] / us["closed_large"],
        "err_pdlsym": max_rel(pdlsym(), ref),
        "err_closed": max_rel(closed(), ref),
        "err_pdlsym_N28": max_rel(pdlsym_n28(), ref),
        "err_mpmath": max_rel([float(v) for v in mpmath_talbot()], ref_mp),
        "reference_check_mp30_vs_series": ref_check,
    }


# ----------------------------------------------------------------------------- section 2


def bench_grid(cfg: Config, ctx: dict) -> dict:
    m = model()
    load = Step(U0_PER_H * m.h)
    nr, nphi, nt = cfg.grid
    r = np.linspace(m.b, m.b1, nr)
    phi = np.linspace(0.0, 2 * np.pi, nphi)
    t = times(nt)
    R, P, T = r[:, None, None], phi[None, :, None], t[None, None, :]
    m.stress(r[:2, None, None], phi[None, :3, None], T, load)  # warm-up: imports, contour design

    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    s = m.stress(R, P, T, load)
    first = time.perf_counter() - t0
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    walls = [first]
    for _ in range(cfg.grid_repeats - 1):
        del s
        t0 = time.perf_counter()
        s = m.stress(R, P, T, load)
        walls.append(time.perf_counter() - t0)
    out_bytes = sum(getattr(s, c).nbytes for c in COMPONENTS)

    # error on a subsample: mpmath evaluation of the generated fields x 30-digit R(t) x angle
    ir = np.unique(np.linspace(0, nr - 1, min(nr, 5)).astype(int))
    ip = np.unique(np.linspace(0, nphi - 1, min(nphi, 9)).astype(int))
    it = np.unique(np.linspace(0, nt - 1, min(nt, 10)).astype(int))
    k = m.kernel
    Rt = refs.rabotnov_R(k.gamma, k.tau, k.relaxed_ratio, t[it], digits=30)
    errs = {}
    with mp.workdps(40):
        for c in COMPONENTS:
            ang_f = mp.sin if c == "rp" else mp.cos
            ref, got = [], []
            for i in ir:
                Sc = refs.mp_fields(m.generated, r[i] / m.h, m.nu, m.b / m.h, m.b1 / m.h)[f"S1_{c}"]
                amp = mp.mpf(m.E0) * Sc * mp.mpf(load.u0) / mp.mpf(m.h)
                for j in ip:
                    a = ang_f(mp.mpf(float(phi[j])))
                    for n, tn in enumerate(it):
                        ref.append(amp * Rt[n] * a)
                        got.append(float(getattr(s, c)[i, j, tn]))
            scale = max(abs(x) for x in ref)
            errs[c] = float(max(abs(mp.mpf(g) - x) for g, x in zip(got, ref, strict=True)) / scale)
    del s

    tracemalloc.start()
    s = m.stress(R, P, T, load)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del s
    ctx["grid_profile"] = lambda: profile(lambda: m.stress(R, P, T, load))
    return {
        "shape": [nr, nphi, nt],
        "n_values": int(4 * nr * nphi * nt),
        "wall_first_s": first,
        "wall_median_s": statistics.median(walls),
        "output_mib": out_bytes / 2**20,
        "tracemalloc_peak_mib": peak / 2**20,
        "maxrss_delta_mib": (rss1 - rss0) / 1024,
        "subsample_points": int(ir.size * ip.size * it.size),
        **{f"err_{c}": errs[c] for c in COMPONENTS},
        "err_max": max(errs.values()),
    }


# ----------------------------------------------------------------------------- section 3


def bench_ramp(cfg: Config, ctx: dict) -> dict:
    m = model()
    load = Ramp(U0_PER_H * m.h, RAMP_T)
    k = m.kernel
    t = times(cfg.n_times)
    t_mp = (
        t if cfg.n_mp_times >= t.size else t[np.linspace(0, t.size - 1, cfg.n_mp_times).astype(int)]
    )
    S1 = float(field_scale(m, m.b)[0])
    # sigma_rr(b, 0, t) = E0 S1 (u0/T)/h [I(t) - I(t - T) H(t - T)],  I = L^-1[(1 - K*)/p^2]
    scale = m.E0 * S1 * (load.u0 / load.T) / m.h
    F = refs.ramp_piece_transform(scale, k.gamma, k.tau, k.relaxed_ratio)

    def split(ts: np.ndarray, dps: int | None) -> list:
        head = refs.invert(F, ts, dps)
        late = [(i, x - load.T) for i, x in enumerate(ts) if x > load.T]
        tail = refs.invert(F, [x for _, x in late], dps)
        out = list(head)
        with mp.workdps(dps or mp.mp.dps):
            for (i, _), v in zip(late, tail, strict=True):
                out[i] = head[i] - v
        return out

    def pdlsym() -> np.ndarray:
        return m.stress(m.b, 0.0, t, load).rr

    def mpmath_split() -> list:
        return split(t_mp, None)

    med, _ = interleave({"pdlsym": pdlsym}, {"mpmath": mpmath_split}, cfg)
    ctx["ramp_profile"] = lambda: profile(lambda: [pdlsym() for _ in range(200)])
    ref = split(t, 30)
    ref_mp = [ref[int(np.searchsorted(t, x))] for x in t_mp]
    # cross-check of the reference: closed form t E_{gamma,2} by its series, same split
    I = refs.rabotnov_int_R(k.gamma, k.tau, k.relaxed_ratio, t, digits=30)
    Is = refs.rabotnov_int_R(k.gamma, k.tau, k.relaxed_ratio, [x - load.T for x in t if x > load.T])
    with mp.workdps(40):
        series = [mp.mpf(scale) * v for v in I]
        late = [i for i, x in enumerate(t) if x > load.T]
        for i, v in zip(late, Is, strict=True):
            series[i] -= mp.mpf(scale) * v
        ref_check = float(max(abs(a / b - 1) for a, b in zip(ref, series, strict=True)))
    us_pd = 1e6 * med["pdlsym"] / t.size
    us_mp = 1e6 * med["mpmath"] / t_mp.size
    return {
        "n_times": int(t.size),
        "n_mpmath_times": int(t_mp.size),
        "pdlsym_us_per_point": us_pd,
        "mpmath_us_per_point": us_mp,
        "speedup_vs_mpmath": us_mp / us_pd,
        "err_pdlsym_vs_mp30": max_rel(pdlsym(), ref),
        "err_mpmath_vs_mp30": max_rel([float(v) for v in mpmath_split()], ref_mp),
        "reference_check_mp30_vs_series": ref_check,
    }


# ----------------------------------------------------------------------------- section 4

_CHANGED = re.compile(r"(\d+) of (\d+) files changed \(([\d.]+) s\)")
_RUNTIME_CHECK = """
import importlib.util, json, sys
from pdlsym import Model, Ramp, Step, published
m = Model()
u0 = published.U0_PER_H_1N * m.h
m.stress(m.b, 0.0, [0.0, 1.0, 3600.0], Step(u0))
m.stress([m.b, m.b1], [0.0, 1.0], 700.0, Ramp(u0, 600.0))
m.displacement(m.b, 0.0, [1.0, 700.0], Ramp(u0, 600.0))
m.reaction_force([1.0, 10.0], Step(1e-6))
roots = {k.split(".")[0] for k in sys.modules}
print(json.dumps({
    "sympy_modules": sum(k.split(".")[0] == "sympy" for k in sys.modules),
    "jinja2_modules": sum(k.split(".")[0] == "jinja2" for k in sys.modules),
    "derivation_modules": sum(k.split(".")[0] == "pdlsym_derivation" for k in sys.modules),
    "sympy_installed": importlib.util.find_spec("sympy") is not None,
}))
"""


@dataclass
class Proc:
    """A finished child: wall and CPU (user + sys, of the child alone via wait4) seconds."""

    wall: float
    cpu: float
    stdout: str
    stderr: str


class _Child:
    """``python *args`` started from the repo root; :meth:`wait` returns a :class:`Proc`.

    Bytecode is never written into the repository: PYTHONDONTWRITEBYTECODE=1 (as in this
    sandbox), or, with ``pycache``, a bytecode cache under that temporary directory.
    """

    def __init__(self, *args: str, pycache: Path | None = None) -> None:
        env = dict(os.environ)
        if pycache is None:
            env["PYTHONDONTWRITEBYTECODE"] = "1"
        else:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = str(pycache)
        self.args = args
        self.out, self.err = tempfile.TemporaryFile("w+"), tempfile.TemporaryFile("w+")
        self.t0 = time.perf_counter()
        self.popen = subprocess.Popen(
            [sys.executable, *args], stdout=self.out, stderr=self.err, cwd=ROOT, env=env
        )

    def wait(self) -> Proc:
        _, status, ru = os.wait4(self.popen.pid, 0)
        wall = time.perf_counter() - self.t0
        self.popen.returncode = os.waitstatus_to_exitcode(status)
        texts = []
        for fh in (self.out, self.err):
            fh.seek(0)
            texts.append(fh.read())
            fh.close()
        if self.popen.returncode != 0:
            cmd = " ".join(self.args)[:120]
            raise RuntimeError(f"{cmd} exited {self.popen.returncode}: {texts[1][-2000:]}")
        return Proc(wall, ru.ru_utime + ru.ru_stime, *texts)


def _python(*args: str, pycache: Path | None = None) -> Proc:
    return _Child(*args, pycache=pycache).wait()


def _generate_start(spec: Path, out: Path, *extra: str) -> _Child:
    return _Child("-m", "pdlsym", "generate", *extra, "--spec", str(spec), "--out", str(out))


def _generate_wait(child: _Child) -> tuple[float, float, int, float]:
    """(wall s, CPU s, files changed, the CLI's own render time s) of ``pdlsym generate``."""
    proc = child.wait()
    found = _CHANGED.search(proc.stderr)
    if not found:
        raise RuntimeError(f"unexpected `pdlsym generate` output: {proc.stderr!r}")
    return proc.wall, proc.cpu, int(found.group(1)), float(found.group(3))


def _generate(spec: Path, out: Path, *extra: str) -> tuple[float, float, int, float]:
    return _generate_wait(_generate_start(spec, out, *extra))


def _snapshot(d: Path) -> dict[str, tuple[int, int, bytes]]:
    return {p.name: (p.stat().st_mtime_ns, p.stat().st_ino, p.read_bytes()) for p in d.iterdir()}


def _importtime(stderr: str, name: str) -> float:
    for line in stderr.splitlines():
        parts = [x.strip() for x in line.split("|")]
        if len(parts) == 3 and parts[2] == name:
            return int(parts[1]) / 1000.0  # cumulative, ms
    raise RuntimeError(f"{name} not in -X importtime output")


def bench_regen(cfg: Config, ctx: dict) -> dict:
    paper_spec = ROOT / "derivation" / "specs" / "paper.toml"
    res: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="pdlsym-bench-") as tmp:
        tmpd = Path(tmp)
        if cfg.quick:
            # The cheapest real derivation (1 eps-order), run in the background while the
            # rest of this section runs, so that the smoke test stays short.
            cold_spec = tmpd / "quick1.toml"
            cold_spec.write_text('harmonic = 1\norders = 1\nplane = "strain"\nboundary = "rigid"\n')
        else:
            cold_spec = paper_spec  # alone on the machine: nothing else runs meanwhile
        cold_out = tmpd / "cold"
        cold_child = _generate_start(cold_spec, cold_out, "--no-cache")
        try:
            cold = None if cfg.quick else _generate_wait(cold_child)
            res.update(_noop_and_imports(cfg, tmpd, paper_spec, cold_out))
            if cold is None:
                cold = _generate_wait(cold_child)
        finally:
            if cold_child.popen.returncode is None:  # a failure above: stop our own child
                cold_child.popen.kill()
                cold_child.popen.wait()
        wall, cpu, changed, inner = cold
        res.update(cold_spec=cold_spec.name, cold_s=wall, cold_cpu_s=cpu, cold_render_s=inner)
        res["cold_files_written"] = changed
        res["cold_output_identical_to_committed"] = (cold_out / "paper.py").exists() and (
            (cold_out / "paper.py").read_bytes() == (ROOT / "generated" / "paper.py").read_bytes()
        )
    ctx["cold_spec"] = None if cfg.quick else cold_spec
    return res


def _noop_and_imports(cfg: Config, tmpd: Path, paper_spec: Path, cold_out: Path) -> dict:
    """No-op regeneration, import times and the no-SymPy run-time check."""
    res: dict[str, Any] = {}
    noop_out = tmpd / "noop" if cfg.quick else cold_out
    # First cached run: renders and fills the render cache when the cache lacks the current
    # input hash (derivation sources edited since the last `make generate`); otherwise it
    # is a no-op already.  Only the runs after it are timed as no-ops.
    wall, _, _, inner = _generate(paper_spec, noop_out)
    res.update(first_cached_run_s=wall, first_cached_run_render_s=inner)
    before = _snapshot(noop_out)
    walls, cpus, inners, rewrites = [], [], [], 0
    for _ in range(cfg.noop_runs):
        wall, cpu, changed, inner = _generate(paper_spec, noop_out)
        walls.append(wall)
        cpus.append(cpu)
        inners.append(inner)
        rewrites += changed
    after = _snapshot(noop_out)
    res["noop_s"] = statistics.median(walls)
    res["noop_cpu_s"] = statistics.median(cpus)
    res["noop_render_s"] = statistics.median(inners)
    res["noop_files_rewritten"] = rewrites + sum(before[k] != after.get(k) for k in before)

    pyc = tmpd / "pycache"
    probe = "import time, {pre}; t0 = time.perf_counter(); import {mod}; print(time.perf_counter() - t0)"
    gen, gen_np, gen_pyc, rt, self_ms, np_ms = [], [], [], [], [], []
    _python("-c", "import pdlsym_generated.paper", pycache=pyc)  # fill the bytecode cache

    def run(pre: str, mod: str, **kw: Any) -> float:
        return float(_python("-c", probe.format(pre=pre, mod=mod), **kw).stdout)

    for _ in range(cfg.import_runs):
        gen.append(run("numpy", "pdlsym_generated.paper"))
        gen_pyc.append(run("numpy", "pdlsym_generated.paper", pycache=pyc))
        gen_np.append(run("sys", "pdlsym_generated.paper"))
        rt.append(run("sys", "pdlsym"))
        proc = _python("-X", "importtime", "-c", "import pdlsym_generated.paper")
        cum, npy = (_importtime(proc.stderr, n) for n in ("pdlsym_generated.paper", "numpy"))
        self_ms.append(cum - npy)
        np_ms.append(npy)
    check = json.loads(_python("-c", _RUNTIME_CHECK).stdout)
    res.update(
        import_generated_ms=1e3 * statistics.median(gen),
        import_generated_pyc_ms=1e3 * statistics.median(gen_pyc),
        import_generated_with_numpy_ms=1e3 * statistics.median(gen_np),
        importtime_generated_excl_numpy_ms=statistics.median(self_ms),
        importtime_numpy_ms=statistics.median(np_ms),
        import_pdlsym_runtime_ms=1e3 * statistics.median(rt),
        **check,
    )
    return res


def _cprofile_cli(*cli: str, top: int = 20) -> str:
    """cProfile a ``python -m pdlsym.cli ...`` subprocess; top entries by cumulative and own time."""
    with tempfile.TemporaryDirectory(prefix="pdlsym-prof-") as tmp:
        prof = Path(tmp) / "cli.prof"
        _python("-m", "cProfile", "-o", str(prof), "-m", "pdlsym", *cli)
        buf = io.StringIO()
        st = pstats.Stats(str(prof), stream=buf)
        st.sort_stats("cumulative").print_stats(top)
        st.sort_stats("tottime").print_stats(top)
    return buf.getvalue()


def regen_profiles(keys: set[str], spec: Path) -> dict[str, str]:
    """Profiles for the missed regen targets: cold / no-op generate, import time."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="pdlsym-prof-") as tmp:
        d = str(Path(tmp) / "out")
        if "cold_s" in keys:
            out["regen_cold"] = _cprofile_cli(
                "generate", "--no-cache", "--spec", str(spec), "--out", d
            )
        if "noop_s" in keys:
            _generate(spec, Path(d))
            out["regen_noop"] = _cprofile_cli("generate", "--spec", str(spec), "--out", d)
            proc = _python(
                "-X", "importtime", "-m", "pdlsym", "generate", "--spec", str(spec), "--out", d
            )
            out["regen_noop_importtime"] = _top_imports(proc.stderr)
    if keys & {"import_generated_ms", "import_generated_with_numpy_ms"}:
        proc = _python("-X", "importtime", "-c", "import pdlsym_generated.paper")
        out["import"] = _top_imports(proc.stderr)
    return out


def _top_imports(stderr: str, n: int = 25) -> str:
    lines = [x for x in stderr.splitlines() if x.startswith("import time:") and "|" in x]
    rows = [x for x in lines if x.split("|")[1].strip().isdigit()]
    rows.sort(key=lambda x: -int(x.split("|")[1]))
    return "import time: self [us] | cumulative | imported package\n" + "\n".join(rows[:n])


# ----------------------------------------------------------------------------- driver


@dataclass(frozen=True)
class Target:
    name: str
    section: str
    key: str
    op: str  # "<=" or ">="
    limit: float
    unit: str


# ----------------------------------------------------------------------------- section 5


def bench_fields(cfg: Config, ctx: dict) -> dict:
    import pdlsym_generated

    res: dict[str, Any] = {}
    nus, ratios = (
        (accuracy.NUS, accuracy.RATIOS) if not cfg.quick else ((0.3, 0.4999), (1.001, 1.2))
    )
    for name in sorted(pdlsym_generated.MODULES):
        g = pdlsym_generated.load(name)
        if getattr(g, "OUTER", "rigid") != "rigid":  # fields of (r, beta): tests/test_bone*
            continue
        amap = accuracy.accuracy_map(g, nus, ratios, n_r=7 if not cfg.quick else 3)
        for key in [k for k in amap if k[0] in "WS"]:
            res[f"{name}_{key}_worst"] = accuracy.worst(amap, key)
        res[f"{name}_map_log10"] = {k: v for k, v in amap.items() if k[0] in "WS"}
    res["map_nu"], res["map_b1_over_b"] = list(nus), list(ratios)
    res["reference_error_worst_cell"] = accuracy.reference_error(
        pdlsym_generated.load("paper"), nus[-1], ratios[0], n_r=3
    )

    g = pdlsym_generated.load("paper")
    b, b1, nu = 0.2122, 0.2298, 0.49
    r = np.linspace(b, b1, 1000)
    nus_ = np.linspace(0.3, 0.49, 1000)
    bs = np.full(1000, b)
    b1s = bs * np.linspace(1.01, 1.5, 1000)

    def closed_order0(*args: Any) -> Any:  # the former body of order0_fields
        r_, nu_, b_, b1_ = g._inputs(*args)
        eta, L1 = g._stable_inputs(nu_, b_, b1_)
        return g._field1(r_, eta, *g._gamma(eta, L1, b_, b1_))

    fast = {
        "order0_1000_points": lambda: g.order0_fields(r, nu, b, b1),
        "order0_1000_sets": lambda: g.order0_fields(bs, nus_, bs, b1s),
        "fields_1000_points": lambda: g.fields(r, nu, b, b1),
        "fields_1000_sets": lambda: g.fields(bs, nus_, bs, b1s),
        # order0_fields then fields on the same sets (what Model and the sweep do)
        "order0_then_fields_1000_sets": lambda: (
            g.order0_fields(bs, nus_, bs, b1s),
            g.fields(bs, nus_, bs, b1s),
        ),
        # the closed forms that order0_fields (W_1 only) and fields evaluated before
        "closed_order0_1000_points": lambda: closed_order0(r, nu, b, b1),
        "closed_order0_1000_sets": lambda: closed_order0(bs, nus_, bs, b1s),
        "closed_form_1000_points": lambda: g._closed_form(r, nu, b, b1),
        "closed_form_1000_sets": lambda: g._closed_form(bs, nus_, bs, b1s),
    }
    med, _ = interleave(fast, {}, cfg)
    for k, v in med.items():
        res[f"{k}_ms"] = v * 1e3
    return res


_PERCALL = r"""
import itertools, json, sys, time
import numpy as np
from pdlsym import History, Model, Rabotnov, Ramp, Step, published

m = Model()
u0 = published.U0_PER_H_1N * m.h
th = np.linspace(0.0, 36000.0, 20)
loads = {
    "step": Step(u0),
    "ramp": Ramp(u0, 600.0),
    "history20": History(th, u0 * np.minimum(1.0, th / 3600.0 + 0.1)),
}
budget = float(sys.argv[1])


def per_call(fn):
    fn()
    t0 = time.perf_counter()
    fn()
    n = max(3, int(budget / max(time.perf_counter() - t0, 1e-7)))
    best = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best.append((time.perf_counter() - t0) / n)
    return float(np.median(best))


out = {}
step = loads["step"]
out["single_us"] = 1e6 * per_call(lambda: m.stress(m.b, 0.0, 3600.0, step))
fit = itertools.cycle([m.replace(kernel=Rabotnov(0.3 + 0.01 * i, 550.0)) for i in range(16)])
out["single_new_kernel_us"] = 1e6 * per_call(lambda: next(fit).stress(m.b, 0.0, 3600.0, step))
fresh = itertools.cycle(3600.0 + np.arange(200.0))  # a new time every call: no reuse
out["single_new_time_us"] = 1e6 * per_call(lambda: m.stress(m.b, 0.0, next(fresh), step))
out["force_single_us"] = 1e6 * per_call(lambda: m.reaction_force(3600.0, step))
for n in (100, 10000):
    t = np.logspace(0.0, np.log10(36000.0), n)
    for name, load in loads.items():
        v = per_call(lambda load=load: m.stress(m.b, 0.0, t, load))
        out[f"{name}_{n}_us_per_point"] = 1e6 * v / n
if len(sys.argv) > 2:  # the random study of tests/test_sweep.py, with its ranges
    from pdlsym.sweep import sweep

    ranges = {
        "nu": (0.28, 0.49), "E0": (1e4, 2e6, "log"), "b": (2.0e-3, 3.5e-3),
        "thickness": (1e-4, 4e-4), "h": (1.0e-2, 1.6e-2), "gamma": (0.6, 1.0),
        "tau": (10.0, 2e3, "log"), "relaxed_ratio": (0.0, 0.05),
    }
    t0 = time.perf_counter()
    sweep("srr_inner_peak", ranges, [900.0, 3600.0, 7200.0, 18000.0], samples=int(sys.argv[2]), seed=1)
    out["sweep_s"] = time.perf_counter() - t0
print(json.dumps(out))
"""


def _previous_tree(rev: str, into: Path) -> Path | None:
    """``src/pdlsym`` and ``generated`` of ``rev`` as importable packages under ``into``."""
    with contextlib.suppress(Exception):
        arch = subprocess.run(
            ["git", "archive", rev, "src/pdlsym", "generated"], cwd=ROOT, capture_output=True,
            check=True,
        ).stdout  # fmt: skip
        subprocess.run(["tar", "-x", "-C", str(into)], input=arch, check=True)
        (into / "src" / "pdlsym").rename(into / "pdlsym")
        (into / "generated").rename(into / "pdlsym_generated")
        return into
    return None


def _percall_child(script: Path, budget: float, samples: int | None, path: Path | None) -> dict:
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    if path is not None:  # the previous version first on the path
        env["PYTHONPATH"] = str(path)
    args = [sys.executable, str(script), str(budget), *([str(samples)] if samples else [])]
    proc = subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _floor_and_closed(cfg: Config) -> dict:
    """Baselines in this process: the closed form and a lean NumPy floor, one point and 100."""
    from pdlsym import engine

    m = model()
    k = m.kernel
    u0 = U0_PER_H * m.h
    S1 = float(field_scale(m, m.b)[0])
    amp = m.E0 * S1 * u0 / m.h
    res: dict[str, float] = {}
    lt, g = math.log(k.tau), k.gamma
    for n in (1, 100):
        t = times(n) if n > 1 else np.array([3600.0])
        plan, _ = engine.plan(Step(1.0), t, t0=m.t0)  # a step: one row per time
        # E0 S1 u0/h w e^{tz} / z on each time's nodes: everything but the kernel
        Q = amp * plan.Q[0] / plan.z
        lz = plan.log_zt0

        def floor(Q=Q, lz=lz) -> np.ndarray:  # 1 - K* on the nodes, one product-sum
            x = np.exp(g * (lt + lz))
            return np.einsum("tn,tn->t", x / (1.0 + x), Q).imag

        def closed(t=t) -> np.ndarray:
            return amp * k.relaxation(t)

        med, _ = interleave({"floor": floor, "closed": closed}, {}, cfg)
        res[f"floor_{n}_us"] = 1e6 * med["floor"]
        res[f"closed_{n}_us"] = 1e6 * med["closed"]
        if n > 1:
            ref = m.stress(m.b, 0.0, t, Step(u0)).rr
            res["floor_rel_diff_from_pdlsym_100"] = float(np.max(np.abs(floor() / ref - 1)))
    return res


# ----------------------------------------------------------------------------- percall, issue 24
#: first call in a fresh process: import, build the model, then time the first stress call
_FIRST_CALL = r"""
import sys, time
sys.path.insert(0, sys.argv[1])
if sys.argv[2] == "lean":
    import lean
    t0 = time.perf_counter()
    lean.lean_stress(2.757716446627535e-3, 0.0, 3600.0, 2.3595e-7, 0.49, 2.757716446627535e-3,
                     2.9867164466275352e-3, 6.8e5, 0.3, 550.0)
else:
    import pdlsym
    m = pdlsym.Model()
    load = pdlsym.Step(2.3595e-7)
    t0 = time.perf_counter()
    m.stress(m.b, 0.0, 3600.0, load)
print(time.perf_counter() - t0)
"""


def _fresh(start: float, step: float) -> Callable[[], float]:
    """A never-repeating sequence start, start + step, ... (no memo or cache can hit)."""
    k = iter(range(1 << 62))
    return lambda: start + step * next(k)


def _rows_new_input(cfg: Config) -> dict[str, tuple[Callable, Callable, Callable]]:
    """Per row of issue 24: (pdlsym with a new input each call, lean with the same new input,
    pdlsym repeating one call: the memo hit)."""
    from pdlsym import Elastic, Rabotnov

    m = model()
    k = m.kernel
    g, tau, E0, nu, b, b1 = k.gamma, k.tau, m.E0, m.nu, m.b, m.b1
    u0 = U0_PER_H * m.h
    step = Step(u0)
    rows: dict[str, tuple[Callable, Callable, Callable]] = {}

    def pair(make: Callable[[], Callable[[float], Any]], lean_of: Callable[[float], Any], seq):
        """pdlsym(x) and lean(x) each with its own never-repeating x sequence."""
        sp, sl = seq(), seq()
        pd = make()
        return (lambda: pd(sp())), (lambda: lean_of(sl()))

    def t_seq() -> Callable[[], float]:
        return _fresh(3600.0, 1e-3)

    rows["new_t"] = (
        *pair(
            lambda: lambda t: m.stress(b, 0.0, t, step).rr,
            lambda t: lean.lean_stress(b, 0.0, t, u0, nu, b, b1, E0, g, tau),
            t_seq,
        ),
        lambda: m.stress(b, 0.0, 3600.0, step).rr,
    )
    rows["new_amplitude"] = (
        *pair(
            lambda: lambda a: m.stress(b, 0.0, 3600.0, Step(a)).rr,
            lambda a: lean.lean_stress(b, 0.0, 3600.0, a, nu, b, b1, E0, g, tau),
            lambda: _fresh(u0, u0 * 1e-9),
        ),
        lambda: m.stress(b, 0.0, 3600.0, Step(u0)).rr,
    )
    rows["new_ramp_T"] = (
        *pair(
            lambda: lambda T: m.stress(b, 0.0, 3600.0, Ramp(u0, T)).rr,
            lambda T: lean.lean_stress_ramp(b, 0.0, 3600.0, u0, T, nu, b, b1, E0, g, tau),
            lambda: _fresh(RAMP_T, 1e-4),
        ),
        lambda: m.stress(b, 0.0, 3600.0, Ramp(u0, RAMP_T)).rr,
    )
    rows["new_r"] = (
        *pair(
            lambda: lambda r: m.stress(r, 0.0, 3600.0, step).rr,
            lambda r: lean.lean_stress(r, 0.0, 3600.0, u0, nu, b, b1, E0, g, tau),
            lambda: _fresh(b * (1 + 1e-3), b * 1e-12),
        ),
        lambda: m.stress(b * (1 + 1e-3), 0.0, 3600.0, step).rr,
    )
    rows["new_nu"] = (  # a Model per nu, as a user writes it: m.replace(nu=...).stress(...)
        *pair(
            lambda: lambda v: m.replace(nu=v).stress(b, 0.0, 3600.0, step).rr,
            lambda v: lean.lean_stress(b, 0.0, 3600.0, u0, v, b, b1, E0, g, tau),
            lambda: _fresh(0.45, 1e-9),
        ),
        lambda: m.stress(b, 0.0, 3600.0, step).rr,
    )
    rows["new_b_b1"] = (
        *pair(
            lambda: lambda x: m.replace(b=x, b1=x + 2.29e-4).stress(x, 0.0, 3600.0, step).rr,
            lambda x: lean.lean_stress(x, 0.0, 3600.0, u0, nu, x, x + 2.29e-4, E0, g, tau),
            lambda: _fresh(2.5e-3, 1e-12),
        ),
        lambda: m.stress(b, 0.0, 3600.0, step).rr,
    )
    rows["new_kernel"] = (
        *pair(
            lambda: lambda x: m.replace(kernel=Rabotnov(x, tau)).stress(b, 0.0, 3600.0, step).rr,
            lambda x: lean.lean_stress(b, 0.0, 3600.0, u0, nu, b, b1, E0, x, tau),
            lambda: _fresh(0.3, 1e-9),
        ),
        lambda: m.stress(b, 0.0, 3600.0, step).rr,
    )
    rm = (b + b1) / 2
    rows["displacement_new_t"] = (
        *pair(
            lambda: lambda t: m.displacement(rm, 0.0, t, step).ur,
            lambda t: lean.lean_displacement(rm, 0.0, t, u0, nu, b, b1)[0],
            t_seq,
        ),
        lambda: m.displacement(rm, 0.0, 3600.0, step).ur,
    )
    rows["reaction_force_new_t"] = (
        *pair(
            lambda: lambda t: m.reaction_force(t, step),
            lambda t: lean.lean_reaction_force(t, u0, nu, b, b1, E0, g, tau),
            t_seq,
        ),
        lambda: m.reaction_force(3600.0, step),
    )
    mr = Model(motion="rotation")
    rows["reaction_moment_new_angle"] = (  # same t, a new angle each call
        *pair(
            lambda: lambda a: mr.reaction_moment(3600.0, Step(a)),
            lambda a: lean.lean_reaction_moment(3600.0, a, mr.nu, mr.b, mr.b1, mr.E0, g, tau),
            lambda: _fresh(1e-3, 1e-12),
        ),
        lambda: mr.reaction_moment(3600.0, Step(1e-3)),
    )
    rows["one_element_arrays_new_t"] = (
        *pair(
            lambda: lambda t: m.stress(np.array([b]), np.array([0.0]), np.array([t]), step).rr,
            lambda t: lean.lean_stress_times(
                np.array([b]), np.array([0.0]), np.array([t]), u0, nu, b, b1, E0, g, tau
            ),
            t_seq,
        ),
        lambda: m.stress(np.array([b]), np.array([0.0]), np.array([3600.0]), step).rr,
    )
    mb = Model(outer="bone")
    rb = (mb.b1 + mb.b2) / 2
    bone = (mb.nu, mb.b, mb.b1, mb.b2, mb.E0, mb.E_bone, mb.nu_bone, g, tau)
    rows["bone_stress_new_t"] = (
        *pair(
            lambda: lambda t: mb.stress(rb, 0.0, t, step).rr,
            lambda t: lean.lean_bone_stress(rb, 0.0, t, u0, *bone),
            t_seq,
        ),
        lambda: mb.stress(rb, 0.0, 3600.0, step).rr,
    )
    ms = m.replace(bulk_kernel=Elastic())  # shear-only relaxation: the coupled transfer
    rows["shear_only_new_t"] = (
        *pair(
            lambda: lambda t: ms.stress(b, 0.0, t, step).rr,
            lambda t: lean.lean_shear_only_stress(b, 0.0, t, u0, nu, b, b1, E0, g, tau),
            t_seq,
        ),
        lambda: ms.stress(b, 0.0, 3600.0, step).rr,
    )
    rows["shear_only_new_kernel"] = (
        *pair(
            lambda: lambda x: ms.replace(kernel=Rabotnov(x, tau)).stress(b, 0.0, 3600.0, step).rr,
            lambda x: lean.lean_shear_only_stress(b, 0.0, 3600.0, u0, nu, b, b1, E0, x, tau),
            lambda: _fresh(0.3, 1e-9),
        ),
        lambda: ms.stress(b, 0.0, 3600.0, step).rr,
    )
    t100 = times(100)
    rows["times_100_new"] = (
        *pair(
            lambda: lambda s: m.stress(b, 0.0, t100 * s, step).rr,
            lambda s: lean.lean_stress_times(b, 0.0, t100 * s, u0, nu, b, b1, E0, g, tau),
            lambda: _fresh(1.0, 1e-9),
        ),
        lambda: m.stress(b, 0.0, t100, step).rr,
    )
    return rows


def _first_call(cfg: Config) -> dict[str, float]:
    """Seconds of the first stress call in a fresh interpreter (after import and Model())."""
    out: dict[str, list[float]] = {"pdlsym": [], "lean": []}
    with tempfile.TemporaryDirectory(prefix="pdlsym-first-") as tmp:
        script = Path(tmp) / "first.py"
        script.write_text(_FIRST_CALL)
        for _ in range(1 if cfg.quick else 3):
            for who in out:  # interleaved
                proc = subprocess.run(
                    [sys.executable, str(script), str(HERE), who],
                    cwd=ROOT, capture_output=True, text=True, check=True,
                )  # fmt: skip
                out[who].append(float(proc.stdout.strip().splitlines()[-1]))
    return {k: statistics.median(v) for k, v in out.items()}


def _sweep_and_tooth(cfg: Config) -> dict[str, Any]:
    """pdlsym.sweep over 1e5 random (nu, b, b1, gamma, tau) at one time, and Tooth.force at
    10k slices, each against its lean baseline, interleaved call by call."""
    from pdlsym import Root, Tooth
    from pdlsym.sweep import sweep

    m = model()
    res: dict[str, Any] = {}
    n = 2000 if cfg.quick else 100_000
    ranges = {
        "nu": (0.28, 0.49), "b": (2.0e-3, 3.5e-3), "thickness": (1e-4, 4e-4),
        "gamma": (0.2, 1.0), "tau": (10.0, 2e3, "log"),
    }  # fmt: skip
    seeds = iter(range(1, 1 << 30))  # a new study every call: new samples
    last: dict[str, Any] = {}

    def pd_sweep() -> None:
        last["ds"] = sweep("srr_inner_peak", ranges, [3600.0], samples=n, seed=next(seeds))

    def lean_inputs(ds: Any) -> tuple:
        b = ds["b"].values
        return (ds["nu"].values, b, b + ds["thickness"].values, ds["gamma"].values,
                ds["tau"].values)  # fmt: skip

    pd_sweep()
    args = lean_inputs(last["ds"])
    u0 = U0_PER_H * m.h

    def lean_sweep() -> Any:
        nu, b, b1, g, tau = args
        return lean.lean_sweep_srr_inner(3600.0, u0, nu, b, b1, m.E0, g, tau)

    ref = last["ds"]["srr_inner_peak"].values[:, 0]
    v = lean_sweep()
    scale = np.abs(m.E0 * u0 * lean._elastic_rr(args[1], args[0], args[1], args[2], closed=True))
    res["sweep_lean_max_rel_diff"] = float(np.max(np.abs(v / ref - 1)))
    res["sweep_lean_max_diff_over_elastic"] = float(np.max(np.abs(v - ref) / scale))
    reps = 1 if cfg.quick else 3
    sp, sl = [], []
    for _ in range(reps):
        t0 = TIMER()
        pd_sweep()
        sp.append(TIMER() - t0)
        args = lean_inputs(last["ds"])  # the lean baseline gets this call's samples
        t0 = TIMER()
        lean_sweep()
        sl.append(TIMER() - t0)
    res["sweep_samples_issue24"] = n
    res["sweep_pdlsym_s"] = statistics.median(sp)
    res["sweep_lean_s"] = statistics.median(sl)
    res["sweep_ratio"] = res["sweep_pdlsym_s"] / res["sweep_lean_s"]

    # Tooth.force at ~10k slices: a table root (cheap Gauss-Legendre rule) of the paraboloid
    par = Root.paraboloid()
    n_panels = 20 if cfg.quick else 313
    zt = np.linspace(0.0, par.length, n_panels + 1)
    tooth = Tooth(m, Root.table(zt, par.radius(zt)), nodes=32)
    zq, wq = tooth.z, tooth.weights
    bz = tooth.root.radius(zq)
    b1z = bz + tooth.root.width(zq)
    k = m.kernel
    ts = _fresh(3600.0, 1e-3)
    tl = _fresh(3600.0, 1e-3)

    def pd_tooth() -> float:
        return float(tooth.force(ts(), Step(u0))[()])

    def lean_tooth() -> float:
        return lean.lean_tooth_force(tl(), u0, wq, bz, b1z, m.nu, m.E0, k.gamma, k.tau)

    ref_t = float(tooth.force(3600.0, Step(u0))[()])
    res["tooth_slices"] = int(zq.size)
    res["tooth_lean_rel_diff"] = abs(
        lean.lean_tooth_force(3600.0, u0, wq, bz, b1z, m.nu, m.E0, k.gamma, k.tau) / ref_t - 1
    )
    med, _ = interleave({"pdlsym": pd_tooth, "lean": lean_tooth}, {}, cfg)
    res["tooth_force_pdlsym_us"] = 1e6 * med["pdlsym"]
    res["tooth_force_lean_us"] = 1e6 * med["lean"]
    res["tooth_force_ratio"] = med["pdlsym"] / med["lean"]
    return res


def _accuracy_issue24() -> dict[str, float]:
    """max |lean / pdlsym - 1| of each lean baseline at a few points (t = 60 s .. 10 h)."""
    m = model()
    k = m.kernel
    g, tau, E0, nu, b, b1 = k.gamma, k.tau, m.E0, m.nu, m.b, m.b1
    u0 = U0_PER_H * m.h
    step = Step(u0)
    rs, ts = (b, (b + b1) / 2, b1), (60.0, 3600.0, T_END)

    def worst(pairs: Any) -> float:
        return float(max(abs(x / y - 1) for x, y in pairs))

    out = {
        "stress": worst(
            (lean.lean_stress(r, 0.3, t, u0, nu, b, b1, E0, g, tau), m.stress(r, 0.3, t, step).rr)
            for r in rs for t in ts
        ),
        "ramp": worst(
            (lean.lean_stress_ramp(b, 0.3, t, u0, RAMP_T, nu, b, b1, E0, g, tau),
             m.stress(b, 0.3, t, Ramp(u0, RAMP_T)).rr)
            for t in ts
        ),
        "displacement": worst(
            (lean.lean_displacement(r, 0.3, t, u0, nu, b, b1)[0],
             m.displacement(r, 0.3, t, step).ur)
            for r in rs[:2] for t in ts
        ),
        "reaction_force": worst(
            (lean.lean_reaction_force(t, u0, nu, b, b1, E0, g, tau), m.reaction_force(t, step))
            for t in ts
        ),
        "times_100": float(np.max(np.abs(
            lean.lean_stress_times(b, 0.0, times(100), u0, nu, b, b1, E0, g, tau)
            / m.stress(b, 0.0, times(100), step).rr - 1
        ))),
    }  # fmt: skip
    mr = Model(motion="rotation")
    out["reaction_moment"] = worst(
        (lean.lean_reaction_moment(t, 1e-3, mr.nu, mr.b, mr.b1, mr.E0, g, tau),
         mr.reaction_moment(t, Step(1e-3)))
        for t in ts
    )  # fmt: skip
    mb = Model(outer="bone")
    bone = (mb.nu, mb.b, mb.b1, mb.b2, mb.E0, mb.E_bone, mb.nu_bone, g, tau)
    out["bone_stress"] = worst(
        (lean.lean_bone_stress(r, 0.3, t, u0, *bone), mb.stress(r, 0.3, t, step).rr)
        for r in (mb.b1, (mb.b1 + mb.b2) / 2)
        for t in ts
    )
    return {f"lean_rel_diff_{k}": v for k, v in out.items()}


#: rows of issue 24 and their limits (pdlsym / lean, same run)
ISSUE24_LIMITS = {
    "new_t": 3.0, "new_amplitude": 3.0, "new_ramp_T": 3.0, "new_r": 3.0, "new_nu": 3.0,
    "new_b_b1": 3.0, "new_kernel": 3.0, "displacement_new_t": 3.0, "reaction_force_new_t": 3.0,
    "reaction_moment_new_angle": 3.0, "one_element_arrays_new_t": 3.0,
    "bone_stress_new_t": 3.0, "times_100_new": 2.0,
}  # fmt: skip


def bench_issue24(cfg: Config) -> dict[str, Any]:
    """Issue 24: pdlsym with a new input every call vs a stateless lean NumPy baseline
    (bench/lean.py), interleaved in this run; the memo hit (the same call repeated) beside."""
    res: dict[str, Any] = _accuracy_issue24()
    for name, (pd, ln, memo) in _rows_new_input(cfg).items():
        med, _ = interleave({"pdlsym": pd, "lean": ln, "memo": memo}, {}, cfg)
        res[f"{name}_pdlsym_us"] = 1e6 * med["pdlsym"]
        res[f"{name}_lean_us"] = 1e6 * med["lean"]
        res[f"{name}_memo_hit_us"] = 1e6 * med["memo"]
        res[f"{name}_ratio"] = med["pdlsym"] / med["lean"]
    first = _first_call(cfg)
    res["first_call_fresh_process_ms"] = 1e3 * first["pdlsym"]
    res["first_call_fresh_process_lean_ms"] = 1e3 * first["lean"]
    res.update(_sweep_and_tooth(cfg))
    return res


def bench_percall(cfg: Config, ctx: dict) -> dict:
    res: dict[str, Any] = _floor_and_closed(cfg)
    res.update(bench_issue24(cfg))
    budget = 0.02 if cfg.quick else 0.2
    samples = 2000 if cfg.quick else 100_000
    with tempfile.TemporaryDirectory(prefix="pdlsym-percall-") as tmp:
        script = Path(tmp) / "percall.py"
        script.write_text(_PERCALL)
        (Path(tmp) / "prev").mkdir()
        # the previous revision is timed beside this one only in a full run (--quick: a smoke)
        prev = (
            None if cfg.quick else _previous_tree(ctx.get("previous", "HEAD"), Path(tmp) / "prev")
        )
        runs = {"now": [], "previous": []}
        for rep in range(1 if cfg.quick else 2):  # interleaved: now, previous, now, previous
            runs["now"].append(_percall_child(script, budget, samples if rep == 0 else None, None))
            if prev is not None:
                runs["previous"].append(
                    _percall_child(script, budget, samples if rep == 0 else None, prev)
                )
    for who, rs in runs.items():
        for key in rs[0] if rs else ():
            vals = [r[key] for r in rs if key in r]
            res[f"{who}_{key}"] = min(vals)
    for n in (100, 10000):
        for name in ("ramp", "history20"):
            res[f"ratio_{name}_over_step_{n}"] = (
                res[f"now_{name}_{n}_us_per_point"] / res[f"now_step_{n}_us_per_point"]
            )
    res["ratio_single_over_closed"] = res["now_single_us"] / res["closed_1_us"]
    res["ratio_single_over_floor"] = res["now_single_us"] / res["floor_1_us"]
    res["ratio_100_over_floor"] = 100 * res["now_step_100_us_per_point"] / res["floor_100_us"]
    res["ratio_100_over_closed"] = 100 * res["now_step_100_us_per_point"] / res["closed_100_us"]
    if "step" in ctx:  # mpmath talbot per point, measured in section step of this run
        mp_us = ctx["step"]["mpmath_us_per_point"]
        res["speedup_vs_mpmath_single"] = mp_us / res["now_single_us"]
        res["speedup_vs_mpmath_100"] = mp_us / res["now_step_100_us_per_point"]
    if runs["previous"]:
        for key in ("single_us", "step_100_us_per_point", "history20_10000_us_per_point"):
            res[f"speedup_vs_previous_{key}"] = res[f"previous_{key}"] / res[f"now_{key}"]
        if "previous_sweep_s" in res:
            res["speedup_vs_previous_sweep"] = res["previous_sweep_s"] / res["now_sweep_s"]
    res["sweep_samples"] = samples
    return res


TARGETS = (
    Target("step: speedup vs mpmath per point", "step", "speedup_vs_mpmath", ">=", 3000.0, "x"),
    Target("step: pdlsym error vs 30-digit ref", "step", "err_pdlsym", "<=", 1e-13, ""),
    Target("percall: one call, one time", "percall", "now_single_us", "<=", 50.0, "us"),
    Target(
        "percall: per point at 100 times", "percall", "now_step_100_us_per_point", "<=", 1.5, "us"
    ),
    *(
        Target(
            f"percall: {name} / step at {n} times",
            "percall",
            f"ratio_{name}_over_step_{n}",
            "<=",
            1.5,
            "x",
        )
        for name in ("ramp", "history20")
        for n in (100, 10000)
    ),  # fmt: skip
    Target("percall: 1e5-sample sweep", "percall", "now_sweep_s", "<=", 2.5, "s"),
    *(
        Target(f"percall: {name} / lean", "percall", f"{name}_ratio", "<=", lim, "x")
        for name, lim in ISSUE24_LIMITS.items()
    ),
    Target(
        "percall: first call, fresh process",
        "percall",
        "first_call_fresh_process_ms",
        "<=",
        50.0,
        "ms",
    ),  # fmt: skip
    Target("percall: 1e5-sample sweep / lean", "percall", "sweep_ratio", "<=", 1.5, "x"),
    Target(
        "percall: Tooth.force 10k slices / lean", "percall", "tooth_force_ratio", "<=", 2.0, "x"
    ),
    Target("step: pdlsym time / closed form", "step", "ratio_pdlsym_over_closed", "<=", 3.0, "x"),
    Target("grid: wall time (first call)", "grid", "wall_first_s", "<", 1.0, "s"),
    Target("grid: wall time (median)", "grid", "wall_median_s", "<", 1.0, "s"),
    Target("regen: cold", "regen", "cold_s", "<", 30.0, "s"),
    Target("regen: no-op", "regen", "noop_s", "<", 3.0, "s"),
    Target("regen: no-op rewrote no file", "regen", "noop_files_rewritten", "<=", 0, ""),
    Target("import generated (numpy loaded)", "regen", "import_generated_ms", "<", 100.0, "ms"),
    Target(
        "import generated incl. numpy", "regen", "import_generated_with_numpy_ms", "<", 100.0, "ms"
    ),
    Target("runtime imports no sympy", "regen", "sympy_modules", "<=", 0, "modules"),
    *(
        Target(f"fields: {name} {key} worst error", "fields", f"{name}_{key}_worst", "<=", lim, "")
        for name in ("as_printed", "harmonic2", "paper", "plane_stress")
        for key, lim in (
            ("W1", 1e-12),
            ("S1", 1e-12),
            ("W1o", 1e-12),
            ("S1o", 1e-12),
            ("W2", 1e-10),
            ("S2", 1e-10),
        )  # fmt: skip
    ),
)


def bench_dynamics(cfg: Config, ctx: dict) -> dict:
    """The tooth as a body (pdlsym.dynamics, pdlsym.frequency), a new input every call:

    * a tap with a new rod mass each call on a two-term Prony ligament, against the stateless
      baseline of the same problem integrated as ODEs (tests/independent/tap.py: SciPy DOP853,
      rtol 1e-13), and their contact times' agreement;
    * ``Model.complex_stiffness`` at a new omega each call, against the lean closed form
      k_el (1 - K*(i omega)) of one kernel (NumPy)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from independent import tap as ref

    from pdlsym import Prony, Root, Tooth, dynamics
    from pdlsym.body import ToothBody

    kernel = Prony((0.3, 0.2), (1e-4, 1e-3))
    root = Root.paraboloid()
    tooth = Tooth(model().replace(kernel=kernel), root, nodes=8 if cfg.quick else 32)
    body = ToothBody.of(root)
    at = -8e-3
    K0, M, e = tooth.stiffness(0.0), body.matrix(tooth.z_ref), np.array([1.0, at - tooth.z_ref])
    mass = _fresh(8.2e-3, 1e-5)
    last: dict[str, float] = {}

    def pdlsym_tap() -> None:
        m_r = mass()
        last["pdlsym"] = dynamics.tap(tooth, mass=m_r, speed=0.2, at=at, body=body).contact_time
        last["mass"] = m_r

    def ode_tap() -> None:
        last["ode"] = ref.tap(M, K0, e, last["mass"], 0.2, kernel.moduli, kernel.times).contact_time

    res: dict[str, Any] = {}
    tp, to = [], []
    for _ in range(2 if cfg.quick else 7):  # the ODE solves the mass pdlsym just solved
        tp.append(per_call(pdlsym_tap, 1))
        to.append(per_call(ode_tap, 1))
        res["tap_contact_time_rel_diff"] = max(
            res.get("tap_contact_time_rel_diff", 0.0), abs(last["pdlsym"] / last["ode"] - 1)
        )
    res["tap_new_mass_ms"] = statistics.median(tp) * 1e3
    res["tap_ode_baseline_ms"] = statistics.median(to) * 1e3
    res["tap_ratio_to_ode"] = res["tap_new_mass_ms"] / res["tap_ode_baseline_ms"]

    m = model()
    k_el = m.stiffness
    omega = _fresh(1.0, 1e-3)
    k = m.kernel

    def pdlsym_k() -> Any:
        return m.complex_stiffness(omega())

    def lean_k() -> Any:  # the correspondence principle with one kernel
        x = np.power(k.tau * 1j * omega(), k.gamma)
        return k_el * (k.relaxed_ratio + x) / (1 + x)

    med, _ = interleave({"complex_stiffness_new_omega": pdlsym_k, "lean": lean_k}, {}, cfg)
    res["complex_stiffness_new_omega_us"] = med["complex_stiffness_new_omega"] * 1e6
    res["complex_stiffness_lean_us"] = med["lean"] * 1e6
    res["complex_stiffness_ratio_to_lean"] = med["complex_stiffness_new_omega"] / med["lean"]
    return res


SECTIONS = {
    "step": bench_step,
    "grid": bench_grid,
    "ramp": bench_ramp,
    "regen": bench_regen,
    "fields": bench_fields,
    "percall": bench_percall,
    "dynamics": bench_dynamics,
}
PROFILE_OF = {"step": "step_profile", "grid": "grid_profile", "ramp": "ramp_profile"}


def _check(t: Target, v: float) -> bool:
    return {"<": v < t.limit, "<=": v <= t.limit, ">=": v >= t.limit}[t.op]


def _numbers(obj: Any, path: str = "") -> list[tuple[str, Any]]:
    if isinstance(obj, dict):
        return [x for k, v in obj.items() for x in _numbers(v, f"{path}.{k}" if path else k)]
    if isinstance(obj, list):
        return [x for i, v in enumerate(obj) for x in _numbers(v, f"{path}[{i}]")]
    return [(path, obj)] if isinstance(obj, int | float) else []


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.3g}" if (v == 0 or 1e-3 <= abs(v) < 1e5) else f"{v:.2e}"
    return str(v)


def write_json(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=2, sort_keys=False)
            fh.write("\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _git(*args: str) -> str:
    with contextlib.suppress(Exception):
        return subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
    return ""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--quick", action="store_true", help="tiny sizes (smoke test; figures meaningless)"
    )
    ap.add_argument("--out", type=Path, default=HERE / "results.json", help="results JSON")
    ap.add_argument(
        "--profile", action="store_true", help="cProfile the sections whose targets miss"
    )
    ap.add_argument(
        "--only", action="append", choices=sorted(SECTIONS), help="run only this section"
    )
    ap.add_argument(
        "--previous", default=None,
        help="git revision timed as 'the previous pdlsym' in section percall "
        "(default: the merge base with main, else HEAD~1)",
    )  # fmt: skip
    ap.add_argument(
        "--timer", choices=("wall", "cpu"), default="wall",
        help="clock of the interleaved per-call timings: wall time (default) or this "
        "process's CPU time (a machine loaded by other jobs)",
    )  # fmt: skip
    args = ap.parse_args(argv)
    global TIMER
    TIMER = time.process_time if args.timer == "cpu" else time.perf_counter
    cfg = QUICK if args.quick else FULL
    t_start = time.perf_counter()
    results: dict[str, Any] = {
        "meta": {
            "quick": cfg.quick,
            "python": platform.python_version(),
            "numpy": np.__version__,
            "mpmath": mp.__version__,
            "machine": platform.machine(),
            "cpus": os.cpu_count(),
            "loadavg_start": list(os.getloadavg()),
            "timer": args.timer,
            "git_head": _git("rev-parse", "HEAD"),
            "git_dirty_files": len(_git("status", "--porcelain").splitlines()),
            "config": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(cfg).items()},
        },
        "errors": [],
    }
    ctx: dict[str, Any] = {
        "previous": args.previous or _git("merge-base", "HEAD", "main") or "HEAD~1"
    }
    results["meta"]["previous"] = ctx["previous"]
    for name, fn in SECTIONS.items():
        if args.only and name not in args.only:
            continue
        print(f"[bench] {name} ...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        try:
            results[name] = fn(cfg, ctx)
            ctx[name] = results[name]
            results[name]["section_wall_s"] = time.perf_counter() - t0
        except Exception:
            results["errors"].append(f"{name}: {traceback.format_exc()}")
            print(traceback.format_exc(), file=sys.stderr)
    for path, v in _numbers({k: v for k, v in results.items() if k != "meta"}):
        if not math.isfinite(v):
            results["errors"].append(f"{path} is not finite: {v!r}")

    rows = []
    active = [t for t in TARGETS if t.key in results.get(t.section, {})]
    for t in active:
        sec = results[t.section]
        v = sec[t.key]
        rows.append({"target": t.name, "section": t.section, "figure": v, "op": t.op,
                     "limit": t.limit, "unit": t.unit, "pass": _check(t, v)})  # fmt: skip
    results["targets"] = rows
    missed = {r["section"] for r in rows if not r["pass"]}
    if args.profile and missed:
        results["profiles"] = {}
        for sec in sorted(missed):
            if sec in PROFILE_OF and PROFILE_OF[sec] in ctx:
                results["profiles"][sec] = ctx[PROFILE_OF[sec]]()
            elif sec == "regen":
                keys = {t.key for t, r in zip(active, rows, strict=True) if not r["pass"]}
                spec = ctx.get("cold_spec") or ROOT / "derivation" / "specs" / "paper.toml"
                results["profiles"].update(regen_profiles(keys, spec))
    results["meta"]["loadavg_end"] = list(os.getloadavg())
    results["meta"]["wall_s"] = time.perf_counter() - t_start
    write_json(args.out, results)
    report(results)
    print(f"\nwrote {args.out}", file=sys.stderr)
    return 1 if results["errors"] else 0


def report(results: dict) -> None:
    print(
        f"pdlsym benchmarks{' (--quick: sizes too small for meaningful figures)' if results['meta']['quick'] else ''}"
    )
    for name in SECTIONS:
        sec = results.get(name)
        if sec is None:
            continue
        print(f"\n[{name}]")
        for k, v in sec.items():
            print(f"  {k:<40} {_fmt(v) if not isinstance(v, list) else v}")
    print("\ntargets")
    for r in results["targets"]:
        unit = f" {r['unit']}" if r["unit"] else ""
        print(f"  {'PASS' if r['pass'] else 'MISS'}  {r['target']:<40} {_fmt(r['figure'])}{unit} "
              f"(target {r['op']} {_fmt(r['limit'])}{unit})")  # fmt: skip
    for sec, text in results.get("profiles", {}).items():
        print(f"\nprofile [{sec}]\n{text}")
    for e in results["errors"]:
        print(f"\nERROR {e}")


if __name__ == "__main__":
    raise SystemExit(main())
