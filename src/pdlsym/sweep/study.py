"""A parameter study: its definition, validation, hash and the evaluation of one chunk.

Every chunk is evaluated by the core (:func:`pdlsym.quantities.evaluate`): parameter columns,
one inversion per unique kernel.
"""

from __future__ import annotations

import hashlib
import itertools
import math
import secrets
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import engine, published, quantities, transfer
from ..forces import Force
from ..kernels import Kernel, Rabotnov
from ..loads import Load, Step
from ..model import Model

#: parameter -> (units, description)
PARAMETERS: dict[str, tuple[str, str]] = {
    "nu": ("1", "Poisson's ratio"),
    "E0": ("Pa", "instantaneous Young's modulus"),
    "b": ("m", "inner (root) radius"),
    "b1": ("m", "outer (alveolar) radius"),
    "thickness": ("m", "ligament thickness b1 - b"),
    "h": ("m", "root height"),
    "gamma": ("1", "Rabotnov fractional order"),
    "tau": ("s", "Rabotnov relaxation time"),
    "relaxed_ratio": ("1", "relaxed-to-instantaneous modulus ratio E_inf/E0"),
    "u0": ("m", "load amplitude"),
}
#: quantity -> (units, description, has a time dimension), from :data:`pdlsym.quantities.QUANTITIES`
QUANTITIES: dict[str, tuple[str, str, bool]] = {
    k: (q.units, q.description, q.timed) for k, q in quantities.QUANTITIES.items()
}
#: parameter points per chunk
DEFAULT_CHUNK_SIZE = 10_000
#: most values a study may hold in memory (samples x (parameters + times), or grid points x
#: times): 2**28 float64 = 2 GiB; a larger study is refused before anything is allocated
MAX_VALUES = 2**28
#: default load: Step(DEFAULT_U0_PER_H * h) (the paper's 18.15 um for h = 1 m, i.e. u0/h)
DEFAULT_U0_PER_H = published.U0_PER_H_1N

_KERNEL_PARAMS = ("gamma", "tau", "relaxed_ratio")
_FORMAT = "pdlsym-sweep/2"  # 2: parts record and check their chunk index


@dataclass(frozen=True)
class Study:
    quantity: str
    mode: str  # "grid" | "samples"
    names: tuple[str, ...]  # swept parameters, in dimension / column order
    axes: tuple[np.ndarray, ...]  # grid: one value array per name
    values: np.ndarray | None  # samples: (N, len(names))
    ranges: tuple[tuple[float, float, str], ...]  # samples: (low, high, scale) per name
    fixed: tuple[tuple[str, float], ...]
    t: np.ndarray
    base: Model
    load: Load | Force | None  # None: Step(DEFAULT_U0_PER_H * h) per point
    amplitude: float  # held value of ``load`` (u0 scaling), 1.0 for the default load
    threshold: float
    chunk_size: int
    seed: int | None
    key: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        if self.mode == "grid":
            return tuple(a.size for a in self.axes)
        return (self.sample_values.shape[0],)

    @property
    def sample_values(self) -> np.ndarray:
        """The samples, shape (N, len(names)) (mode "samples" only)."""
        if self.values is None:
            raise ValueError(f"a study of mode {self.mode!r} has no sample values")
        return self.values

    @property
    def n_points(self) -> int:
        return math.prod(self.shape)

    @property
    def n_chunks(self) -> int:
        return -(-self.n_points // self.chunk_size)

    @property
    def timed(self) -> bool:
        return QUANTITIES[self.quantity][2]

    @property
    def load_ref(self) -> Load | Force:
        return Step(1.0) if self.load is None else self.load

    def bounds(self, i: int) -> tuple[int, int]:
        return i * self.chunk_size, min(self.n_points, (i + 1) * self.chunk_size)

    def chunk_params(self, i: int) -> tuple[dict[str, np.ndarray], int]:
        start, stop = self.bounds(i)
        n = stop - start
        if self.mode == "grid":
            idx = np.unravel_index(np.arange(start, stop), self.shape) if self.names else ()
            P = {name: ax[k] for name, ax, k in zip(self.names, self.axes, idx, strict=True)}
        else:
            P = {name: self.sample_values[start:stop, j] for j, name in enumerate(self.names)}
        for name, v in self.fixed:
            P[name] = np.full(n, v)
        return P, n


def model_for(base: Model, values: Mapping[str, float]) -> Model:
    """The Model at one parameter point (raises Model's / Rabotnov's ValueError)."""
    kw: dict[str, Any] = {k: values[k] for k in ("nu", "E0", "b", "h") if k in values}
    if "b1" in values:
        kw["b1"] = values["b1"]
    elif "thickness" in values:
        kw["b1"] = values.get("b", base.b) + values["thickness"]
    if any(k in values for k in _KERNEL_PARAMS):
        k = base.kernel
        if not isinstance(k, Rabotnov):
            raise ValueError(
                f"parameters {', '.join(_KERNEL_PARAMS)} need a Rabotnov base kernel, not {k!r}"
            )
        kw["kernel"] = Rabotnov(
            gamma=values.get("gamma", k.gamma),
            tau=values.get("tau", k.tau),
            relaxed_ratio=values.get("relaxed_ratio", k.relaxed_ratio),
        )
    return base.replace(**kw) if kw else base


def _fmt(values: Mapping[str, float]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in values.items())


def _validate_points(base: Model, extremes: dict[str, tuple[float, ...]]) -> None:
    """Check every corner of the parameter box through Model (the constraints are convex)."""
    if "thickness" in extremes and min(extremes["thickness"]) <= 0:
        raise ValueError(
            f"thickness={min(extremes['thickness'])!r} is out of range: need thickness > 0 "
            "(b1 = b + thickness)"
        )
    names = list(extremes)
    for combo in itertools.product(*(extremes[k] for k in names)):
        point = dict(zip(names, combo, strict=True))
        try:
            model_for(base, point)
        except ValueError as exc:
            msg = str(exc).splitlines()[0]
            where = f" (at sweep point {_fmt(point)})" if len(names) > 1 else ""
            raise ValueError(f"{msg}{where}") from None


def _finite_array(name: str, value: Any) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is invalid: need real numbers") from None
    if a.size and not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains non-finite values: need finite numbers")
    return a


def _positive_int(name: str, value: Any, lo: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < lo:
        raise ValueError(f"{name}={value!r} is out of range: need an integer {name} >= {lo}")
    return int(value)


def _check_size(mode: str, samples: int | None, names, axes, n_t: int) -> None:
    """Refuse a study larger than MAX_VALUES before its samples or results are allocated."""
    if mode == "samples":
        assert samples is not None
        per_point = len(names) + n_t  # the sample values and the results
        bound = max(1, MAX_VALUES // per_point)
        if samples > bound:
            raise ValueError(
                f"samples={samples} is out of range: need 1 <= samples <= {bound} (with "
                f"{len(names)} parameter(s) and {n_t} time(s) a study holds at most "
                f"{MAX_VALUES} values, 2 GiB, in memory; split it into studies of other seeds)"
            )
        return
    points = math.prod(a.size for a in axes)
    if points * n_t > MAX_VALUES:
        raise ValueError(
            f"the grid has {points} points x {n_t} time(s) = {points * n_t} values: out of "
            f"range, need at most {MAX_VALUES} values (2 GiB in memory); use fewer points or "
            "split the grid"
        )


def build_study(quantity, params, t, load, base, samples, seed, chunk_size, threshold) -> Study:
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity={quantity!r} is invalid: need one of {', '.join(QUANTITIES)}")
    base = Model() if base is None else base
    if not isinstance(base, Model):
        raise ValueError(f"base={base!r} is invalid: need a pdlsym.Model")
    if load is not None and not isinstance(load, Load | Force):
        raise ValueError(
            f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History) or a Force"
        )
    if isinstance(load, Force):
        if "u0" in params:
            raise ValueError(
                f"parameter u0 (a root displacement, m) cannot scale load={load!r}, a Force "
                "(N/m): sweep the force by passing scaled Force loads"
            )
        if quantity == "relax_time":
            raise ValueError(
                f"relax_time needs a displacement load, not load={load!r}: under a Force the "
                "order-0 stress follows the force and does not relax"
            )
    if not isinstance(params, Mapping):
        raise ValueError(f"params={params!r} is invalid: need a mapping name -> values")
    chunk_size = _positive_int("chunk_size", chunk_size)
    thr = float(threshold)
    if not 0.0 < thr < 1.0:
        raise ValueError(f"threshold={threshold!r} is out of range: need 0 < threshold < 1")
    T = _finite_array("t", t)
    if T.ndim > 1:
        raise ValueError(f"t has shape {T.shape}: need a scalar or 1-D array of times")
    T = np.atleast_1d(T).copy()
    if T.size == 0:
        raise ValueError("t is empty: need at least one time")
    if np.any(T < 0):
        raise ValueError(f"t={float(T.min())!r} s is out of range: need t >= 0")
    unknown = [k for k in params if k not in PARAMETERS]
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r}: need one of {', '.join(PARAMETERS)}")
    if "b1" in params and "thickness" in params:
        raise ValueError("parameters b1 and thickness are exclusive (thickness = b1 - b)")
    if any(k in params for k in _KERNEL_PARAMS) and not isinstance(base.kernel, Rabotnov):
        raise ValueError(
            f"parameters {', '.join(_KERNEL_PARAMS)} need a Rabotnov base kernel, "
            f"base.kernel is {base.kernel!r}"
        )
    amplitude = 1.0
    if load is not None and "u0" in params:
        kinks = load.kinks
        amplitude = float(load.value(max(kinks))) if kinks else 0.0
        if amplitude == 0.0:
            raise ValueError(f"u0 cannot scale load={load!r}: its held value is 0")
    if quantity == "relax_time":
        quantities.check_relax_time(base.solution, base._columns())  # before any output
        if not any(
            j != 0.0 for ti, j, _ in (Step(1.0) if load is None else load).pieces() if ti == 0.0
        ):
            raise ValueError(
                f"relax_time needs a load with a jump at t = 0 (sigma_rr(b, 0, 0) = 0 for {load!r})"
            )
        if not T.max() > 0:
            raise ValueError("relax_time needs max(t) > 0: it is the search horizon")
    if samples is None:
        mode = "grid"
        if seed is not None:
            raise ValueError("seed needs samples=N (a grid is not random)")
    else:
        mode = "samples"
        samples = _positive_int("samples", samples)
        if seed is None:
            seed = secrets.randbits(128)  # what numpy.random.SeedSequence() draws
        else:
            seed = _positive_int("seed", seed, 0)

    names: list[str] = []
    axes: list[np.ndarray] = []
    ranges: list[tuple[float, float, str]] = []
    fixed: list[tuple[str, float]] = []
    extremes: dict[str, tuple[float, ...]] = {}
    for name, spec in params.items():
        if mode == "samples" and isinstance(spec, tuple | list):
            if len(spec) not in (2, 3):
                raise ValueError(
                    f"params[{name!r}]={spec!r} is invalid: need (low, high[, 'lin'|'log'])"
                )
            scale = spec[2] if len(spec) == 3 else "lin"
            if scale not in ("lin", "log"):
                raise ValueError(
                    f"params[{name!r}] scale={scale!r} is invalid: need 'lin' or 'log'"
                )
            lo, hi = (float(x) for x in _finite_array(name, spec[:2]))
            if not lo <= hi:
                raise ValueError(f"params[{name!r}]=({lo!r}, {hi!r}) is invalid: need low <= high")
            if scale == "log" and not lo > 0:
                raise ValueError(f"params[{name!r}]: a log range needs low > 0, got {lo!r}")
            names.append(name)
            ranges.append((lo, hi, scale))
            extremes[name] = (lo,) if lo == hi else (lo, hi)
            continue
        a = _finite_array(name, spec)
        if a.ndim == 0:
            fixed.append((name, float(a)))
            extremes[name] = (float(a),)
        elif a.ndim == 1 and a.size and mode == "grid":
            names.append(name)
            axes.append(a.copy())
            lo, hi = float(a.min()), float(a.max())
            extremes[name] = (lo,) if lo == hi else (lo, hi)
        elif mode == "samples":
            raise ValueError(
                f"params[{name!r}]={spec!r} is invalid with samples: need a number or "
                "(low, high[, 'lin'|'log'])"
            )
        else:
            raise ValueError(
                f"params[{name!r}] has shape {a.shape}: need a number or non-empty 1-D values"
            )
    # u0 is not a Model parameter: any finite amplitude (checked above) is valid
    model_extremes = {k: v for k, v in extremes.items() if k != "u0"}
    _validate_points(base, model_extremes)
    if mode == "samples" and not names:
        raise ValueError("samples need at least one parameter range (low, high)")
    _check_size(mode, samples, names, axes, T.size)

    values = None
    if mode == "samples":
        rng = np.random.default_rng(seed)
        u = rng.random((samples, len(names)))
        values = np.empty_like(u)
        for j, (lo, hi, scale) in enumerate(ranges):
            if scale == "log":
                x = np.exp(math.log(lo) + (math.log(hi) - math.log(lo)) * u[:, j])
            else:
                x = lo + (hi - lo) * u[:, j]
            values[:, j] = np.clip(x, lo, hi)
    study = Study(
        quantity=quantity,
        mode=mode,
        names=tuple(names),
        axes=tuple(axes),
        values=values,
        ranges=tuple(ranges),
        fixed=tuple(fixed),
        t=T,
        base=base,
        load=load,
        amplitude=amplitude,
        threshold=thr,
        chunk_size=chunk_size,
        seed=seed,
    )
    object.__setattr__(study, "key", study_hash(study))
    return study


def study_hash(study: Study) -> str:
    import pdlsym

    h = hashlib.sha256()

    def feed(*items: Any) -> None:
        for item in items:
            if isinstance(item, np.ndarray):
                a = np.ascontiguousarray(item, dtype=float)
                h.update(repr(a.shape).encode())
                h.update(a.tobytes())
            else:
                h.update(repr(item).encode())
            h.update(b"\x00")

    gen = study.base.generated
    feed(_FORMAT, pdlsym.__version__, study.quantity, study.mode, study.names, study.fixed)
    feed(*study.axes)
    feed(study.values if study.values is not None else "-", study.ranges, study.seed)
    if isinstance(study.load, Force):
        feed(study.t, repr(study.base), "force", study.load.pieces())
    else:
        feed(study.t, repr(study.base), study.load.pieces() if study.load else "default")
    feed(study.amplitude, study.threshold, study.chunk_size)
    feed(engine.DEFAULT_N, engine.DEFAULT_WINDOW, engine.DEFAULT_DELTA)
    src = (
        Path(gen.__file__).read_bytes()
        if getattr(gen, "__file__", None)
        else repr(gen.SPEC).encode()
    )
    feed(hashlib.sha256(src).hexdigest())  # regenerated fields invalidate old parts
    return h.hexdigest()


def compute_chunk(study: Study, i: int) -> np.ndarray:
    """Values of chunk ``i``: shape (points, t) or (points,) for relax_time."""
    P, n = study.chunk_params(i)
    return evaluate_chunk(study, P, n)


def _unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(a, axis=0, return_inverse=True)`` of a float array (n, k): the same
    rows in the same (lexicographic) order and inverse, by one ``np.lexsort`` of the columns
    (``np.unique`` with an axis sorts a void view of the rows: 3x slower on 1e5 kernels)."""
    if not a.shape[0]:
        return a, np.zeros(0, dtype=np.intp)
    order = np.lexsort(a.T[::-1])
    rows = a[order]
    new = np.empty(a.shape[0], dtype=bool)
    new[0] = True
    np.any(rows[1:] != rows[:-1], axis=1, out=new[1:])
    inverse = np.empty(a.shape[0], dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return rows[new], inverse


def evaluate_chunk(study: Study, P: Mapping[str, np.ndarray], n: int) -> np.ndarray:
    """The chunk's parameter columns, evaluated by the core (:func:`pdlsym.quantities.evaluate`)."""
    base = study.base

    def col(name: str, default: float) -> np.ndarray:
        v = P.get(name)
        return np.full(n, float(default)) if v is None else np.asarray(v, dtype=float)

    nu, E0, h, b = col("nu", base.nu), col("E0", base.E0), col("h", base.h), col("b", base.b)
    if "b1" in P:
        b1 = col("b1", base.b1)
    elif "thickness" in P:
        b1 = b + col("thickness", 0.0)
    else:
        b1 = np.full(n, base.b1)
    if study.load is None:
        amp = col("u0", 0.0) if "u0" in P else DEFAULT_U0_PER_H * h
    else:
        amp = col("u0", 0.0) / study.amplitude if "u0" in P else np.ones(n)
    kernel = base.kernel
    if isinstance(kernel, Rabotnov) and any(k in P for k in _KERNEL_PARAMS):
        kp = np.column_stack(
            [
                col("gamma", kernel.gamma),
                col("tau", kernel.tau),
                col("relaxed_ratio", kernel.relaxed_ratio),
            ]
        )
        uniq, index = _unique_rows(kp)
        kernels: tuple[Kernel, ...] = Rabotnov.many(uniq[:, 0], uniq[:, 1], uniq[:, 2])
    else:
        kernels, index = (kernel,), np.zeros(n, dtype=np.intp)
    cols = quantities.Columns(
        E0=E0,
        nu=nu,
        h=h,
        b=b,
        b1=b1,
        eps=quantities.eps(base.rho, h, nu, E0, base.t0),
        kernels=kernels,
        kernel_index=index,
        amplitude=amp,
        t0=base.t0,
        bulk=None if base.bulk_kernel is None else (base.bulk_kernel,) * len(kernels),
        **transfer.layer_columns(base, b1),
    )
    opts = {"threshold": study.threshold} if study.quantity == "relax_time" else {}
    return quantities.evaluate(
        study.quantity, base.solution, cols, study.load_ref, study.t, orders=base.orders, **opts
    )
