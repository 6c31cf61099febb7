"""Parameter studies of :class:`pdlsym.Model`: grids and seeded random samples, locally or on Dask.

>>> from pdlsym.sweep import sweep
>>> ds = sweep("srr_inner_peak", {"nu": [0.3, 0.4, 0.49], "E0": [1e5, 6.8e5]}, [900.0, 3600.0])
>>> ds["srr_inner_peak"].dims
('nu', 'E0', 't')

How it is fast: the solution separates, sigma(r, phi, t) = E0 sum_k eps^(k-1) S_k(r; nu, b, b1)
G_k(t) cos(phi), so a chunk of parameter points costs one call of the generated fields on arrays
of (nu, b/h, b1/h) plus one contour inversion of the time factors per *unique* kernel, all
kernels on one set of nodes -- the evaluation core (:mod:`pdlsym.quantities`,
:mod:`pdlsym.timefactors`) that :class:`pdlsym.Model` uses too.

Parameters that can be swept (SI units): ``nu``, ``E0`` (Pa), ``b``, ``b1`` or ``thickness``
(= b1 - b), ``h`` (m), ``gamma``, ``tau`` (s), ``relaxed_ratio`` (Rabotnov kernel; needs a
Rabotnov base kernel) and ``u0`` (load amplitude, m).  Unswept ones come from ``base``.
Sweeping ``b`` alone keeps ``b1`` fixed; sweep ``thickness`` to keep the thickness instead.

Loads: by default each point gets ``Step(18.15e-6 * h)`` (the paper's load, scaling with its own
h), or ``Step(u0)`` when ``u0`` is swept.  With an explicit ``load`` every point gets that load,
or ``load`` scaled to the amplitude ``u0`` (its held value after its last kink) when ``u0`` is
swept.

Storage: with ``store="study.nc"`` each chunk is written (atomically: temp file, then rename)
to ``study.nc.parts/<hash>-<chunk>.nc``, where ``<hash>`` is a hash of the whole study definition;
a rerun of the same study skips the chunks whose parts exist, so an interrupted sweep resumes.
The parts are concatenated sequentially into ``study.nc`` (again temp then rename) and removed.
On Dask the parts directory must be on a file system shared with the workers.
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
import math
import os
import sys
import time
import uuid
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import inversion, quantities
from .kernels import Rabotnov
from .loads import Load, Step
from .model import Model

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "DEFAULT_U0_PER_H",
    "PARAMETERS",
    "QUANTITIES",
    "sweep",
]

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
#: default load: Step(DEFAULT_U0_PER_H * h) (the paper's 18.15 um for h = 1 m, i.e. u0/h)
DEFAULT_U0_PER_H = 18.15e-6

_KERNEL_PARAMS = ("gamma", "tau", "relaxed_ratio")
_FORMAT = "pdlsym-sweep/1"
# kernel-batch size for the vectorised inversion: kernels x nodes per batch
_BATCH_NODES = 1 << 19


# =========================================================================== study definition


@dataclass(frozen=True)
class _Study:
    quantity: str
    mode: str  # "grid" | "samples"
    names: tuple[str, ...]  # swept parameters, in dimension / column order
    axes: tuple[np.ndarray, ...]  # grid: one value array per name
    values: np.ndarray | None  # samples: (N, len(names))
    ranges: tuple[tuple[float, float, str], ...]  # samples: (low, high, scale) per name
    fixed: tuple[tuple[str, float], ...]
    t: np.ndarray
    base: Model
    load: Load | None  # None: Step(DEFAULT_U0_PER_H * h) per point
    amplitude: float  # held value of ``load`` (u0 scaling), 1.0 for the default load
    threshold: float
    chunk_size: int
    seed: int | None
    key: str = ""

    @property
    def shape(self) -> tuple[int, ...]:
        if self.mode == "grid":
            return tuple(a.size for a in self.axes)
        return (self.values.shape[0],)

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
    def load_ref(self) -> Load:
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
            P = {name: self.values[start:stop, j] for j, name in enumerate(self.names)}
        for name, v in self.fixed:
            P[name] = np.full(n, v)
        return P, n


def _model_for(base: Model, values: Mapping[str, float]) -> Model:
    """The Model at one parameter point (raises Model's / Rabotnov's ValueError)."""
    kw: dict[str, Any] = {k: values[k] for k in ("nu", "E0", "b", "h") if k in values}
    if "b1" in values:
        kw["b1"] = values["b1"]
    elif "thickness" in values:
        kw["b1"] = values.get("b", base.b) + values["thickness"]
    if any(k in values for k in _KERNEL_PARAMS):
        k = base.kernel
        kw["kernel"] = Rabotnov(
            gamma=values.get("gamma", k.gamma),
            tau=values.get("tau", k.tau),
            relaxed_ratio=values.get("relaxed_ratio", k.relaxed_ratio),
        )
    return base.replace(**kw) if kw else base


def _point_load(study: _Study, values: Mapping[str, float], h: float) -> Load:
    """The load Model evaluation gets at one point (for tests and docs)."""
    if study.load is None:
        return Step(values["u0"]) if "u0" in values else Step(DEFAULT_U0_PER_H * h)
    if "u0" in values:
        return study.load.scaled(values["u0"] / study.amplitude)
    return study.load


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
            _model_for(base, point)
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


def _build_study(quantity, params, t, load, base, samples, seed, chunk_size, threshold) -> _Study:
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity={quantity!r} is invalid: need one of {', '.join(QUANTITIES)}")
    base = Model() if base is None else base
    if not isinstance(base, Model):
        raise ValueError(f"base={base!r} is invalid: need a pdlsym.Model")
    if load is not None and not isinstance(load, Load):
        raise ValueError(f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History)")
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
            seed = int(np.random.SeedSequence().entropy)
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
    study = _Study(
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
    object.__setattr__(study, "key", _study_hash(study))
    return study


def _study_hash(study: _Study) -> str:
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
    feed(study.t, repr(study.base), study.load.pieces() if study.load else "default")
    feed(study.amplitude, study.threshold, study.chunk_size)
    feed(inversion.DEFAULT_N, inversion.DEFAULT_WINDOW, inversion.DEFAULT_DELTA)
    src = (
        Path(gen.__file__).read_bytes()
        if getattr(gen, "__file__", None)
        else repr(gen.SPEC).encode()
    )
    feed(hashlib.sha256(src).hexdigest())  # regenerated fields invalidate old parts
    return h.hexdigest()


# =========================================================================== evaluation


def _compute_chunk(study: _Study, i: int) -> np.ndarray:
    """Values of chunk ``i``: shape (points, t) or (points,) for relax_time."""
    P, n = study.chunk_params(i)
    return _evaluate(study, P, n)


def _evaluate(study: _Study, P: Mapping[str, np.ndarray], n: int) -> np.ndarray:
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
        uniq, inv = np.unique(kp, axis=0, return_inverse=True)
        kernels = tuple(Rabotnov(*row) for row in uniq)
        index = inv.ravel()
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
    )
    opts = {"threshold": study.threshold} if study.quantity == "relax_time" else {}
    return quantities.evaluate(
        study.quantity, base.solution, cols, study.load_ref, study.t, orders=base.orders, **opts
    )


# =========================================================================== parts and stores


def _part_path(parts_dir: Path, study: _Study, i: int) -> Path:
    return parts_dir / f"{study.key[:16]}-{i:06d}.nc"


def _write_atomic(ds, path: Path, engine: str) -> None:
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    try:
        ds.to_netcdf(tmp, engine=engine)
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def _write_part(path: Path, study: _Study, i: int, values: np.ndarray) -> None:
    import xarray as xr

    start, stop = study.bounds(i)
    dims = ("point", "t") if values.ndim == 2 else ("point",)
    attrs = {"study_hash": study.key, "chunk": i, "start": start, "stop": stop}
    # NetCDF3 via scipy: pure Python, so parts can be written from threads without HDF5 locks
    _write_atomic(xr.Dataset({"values": (dims, values)}, attrs=attrs), path, "scipy")


def _read_part(path: Path, study: _Study, i: int, values: bool = True) -> Any:
    """The part's values (or True if ``values`` is false), None if missing/foreign/unreadable."""
    import xarray as xr

    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path, engine="scipy") as ds:
            start, stop = study.bounds(i)
            if ds.attrs.get("study_hash") != study.key or ds.sizes.get("point") != stop - start:
                return None
            return ds["values"].values.copy() if values else True
    except Exception:  # a damaged file is simply recomputed
        return None


def _chunk_task(study: _Study, i: int, parts_dir: str | None) -> np.ndarray | None:
    """Compute chunk ``i``; with a parts directory write it there and return None."""
    values = _compute_chunk(study, i)
    if parts_dir is None:
        return values
    _write_part(_part_path(Path(parts_dir), study, i), study, i, values)
    return None


class _Bar:
    """A minimal stderr progress bar for the local loop."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.done, self.enabled = total, done, enabled
        self.t0 = time.perf_counter()
        self.draw()

    def draw(self) -> None:
        if not self.enabled:
            return
        frac = self.done / self.total if self.total else 1.0
        bar = "#" * int(30 * frac)
        sys.stderr.write(
            f"\rsweep [{bar:<30}] {self.done}/{self.total} chunks {time.perf_counter() - self.t0:.1f} s"
        )
        sys.stderr.flush()

    def step(self) -> None:
        self.done += 1
        self.draw()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _run_local(study, todo, parts_dir, results, bar) -> None:
    for i in todo:
        out = _chunk_task(study, i, None if parts_dir is None else str(parts_dir))
        if out is not None:
            results[i] = out
        bar.step()


def _client(scheduler):
    """(client, objects to close) for an address, "local-cluster", a Client or a cluster."""
    from distributed import Client, LocalCluster

    if isinstance(scheduler, Client):
        return scheduler, []
    if isinstance(scheduler, str) and scheduler in ("local-cluster", "local"):
        cluster = LocalCluster(threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
        return client, [client, cluster]
    if isinstance(scheduler, str) or hasattr(scheduler, "scheduler_address"):
        try:
            client = Client(scheduler, timeout="20s")
            return client, [client]
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"cannot connect to the Dask scheduler {scheduler!r}: {exc}") from None
    raise ValueError(
        f"scheduler={scheduler!r} is invalid: need None (local), 'local-cluster', an address "
        "or a dask.distributed Client"
    )


def _run_dask(study, todo, parts_dir, results, scheduler, progress) -> None:
    from distributed import as_completed
    from distributed import progress as dask_progress

    client, owned = _client(scheduler)
    futures = []
    try:
        if not todo:
            return
        [study_f] = client.scatter([study], broadcast=True, hash=False)
        token = uuid.uuid4().hex[:8]
        pdir = None if parts_dir is None else str(parts_dir)
        futures = [
            client.submit(
                _chunk_task, study_f, i, pdir, key=f"pdlsym-sweep-{token}-{i}", pure=False
            )
            for i in todo
        ]
        index = {f.key: i for f, i in zip(futures, todo, strict=True)}
        if progress:
            with contextlib.redirect_stdout(sys.stderr):
                dask_progress(futures)
                sys.stderr.write("\n")
        for fut in as_completed(futures):
            out = fut.result()
            if out is not None:
                results[index[fut.key]] = out
    except BaseException:
        if futures:
            client.cancel(futures)
        raise
    finally:
        for obj in owned:
            obj.close()


def _dataset(study: _Study, values: np.ndarray):
    import xarray as xr

    units, long_name, timed = QUANTITIES[study.quantity]

    def pattrs(name: str) -> dict[str, str]:
        u, desc = PARAMETERS[name]
        return {"units": u, "long_name": desc}

    coords: dict[str, Any] = {}
    if study.mode == "grid":
        dims = study.names
        for name, ax in zip(study.names, study.axes, strict=True):
            coords[name] = (name, ax, pattrs(name))
    else:
        dims = ("sample",)
        coords["sample"] = ("sample", np.arange(study.n_points), {"long_name": "sample index"})
        for j, (name, (lo, hi, scale)) in enumerate(zip(study.names, study.ranges, strict=True)):
            kind = "log-uniform" if scale == "log" else "uniform"
            coords[name] = (
                "sample",
                study.values[:, j],
                {**pattrs(name), "sampling": f"{kind} in [{lo!r}, {hi!r}]"},
            )
    for name, v in study.fixed:
        coords[name] = ((), v, pattrs(name))
    shape = study.shape
    if timed:
        dims = (*dims, "t")
        shape = (*shape, study.t.size)
        coords["t"] = ("t", study.t, {"units": "s", "long_name": "time"})
    import pdlsym

    attrs: dict[str, Any] = {
        "title": "pdlsym parameter study",
        "quantity": study.quantity,
        "mode": study.mode,
        "parameters": " ".join(study.names),
        "base_model": repr(study.base),
        "load": "Step(18.15e-6 * h) per point" if study.load is None else repr(study.load),
        "chunk_size": study.chunk_size,
        "study_hash": study.key,
        "pdlsym_version": pdlsym.__version__,
    }
    if "u0" in study.names or "u0" in dict(study.fixed):
        attrs["load"] = (
            "Step(u0)" if study.load is None else f"{study.load!r} * u0 / {study.amplitude!r}"
        )
    if study.mode == "samples":
        attrs["samples"] = study.n_points
        attrs["seed"] = str(study.seed)
    if not timed:
        attrs["threshold"] = study.threshold
        attrs["horizon_s"] = float(study.t.max())
    var = (dims, values.reshape(shape), {"units": units, "long_name": long_name})
    return xr.Dataset({study.quantity: var}, coords=coords, attrs=attrs)


# =========================================================================== public API


def sweep(
    quantity: str,
    params: Mapping[str, Any],
    t: ArrayLike,
    *,
    load: Load | None = None,
    base: Model | None = None,
    samples: int | None = None,
    seed: int | None = None,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    scheduler: Any = None,
    store: str | os.PathLike | None = None,
    progress: bool = False,
    threshold: float = 0.1,
    keep_parts: bool = False,
):
    """Evaluate ``quantity`` over a parameter grid or random samples; return an xarray Dataset.

    Parameters
    ----------
    quantity : str
        ``"srr_inner_peak"`` (sigma_rr(b, 0, t), Pa), ``"srr_outer"`` (sigma_rr(b1, 0, t), Pa),
        ``"inner_outer_diff"`` ((sigma_rr(b) - sigma_rr(b1))/sigma_rr(b) at phi = 0, "1"),
        ``"reaction_force"`` (N/m) or ``"relax_time"`` (s: first t <= max(t) with
        |sigma_rr(b, 0, t)| < threshold |sigma_rr(b, 0, 0)|, NaN if none; no t dimension).
    params : mapping
        Parameter name (see :data:`PARAMETERS`) -> values, SI units.  Grid (``samples=None``):
        1-D arrays, combined as a cartesian product in the mapping's order.  Samples:
        ``(low, high)`` or ``(low, high, "lin"|"log")``, uniform resp. log-uniform.  A plain
        number is a fixed value in both modes (a scalar coordinate).
    t : array_like
        Times in s (>= 0), 1-D.
    load : Load, optional
        Default ``Step(18.15e-6 * h)`` per point (see the module docstring for ``u0``).
    base : Model, optional
        Values of the parameters not swept, and plane/boundary; default ``Model()``.
    samples, seed : int, optional
        Random study of ``samples`` points from ``numpy.random.default_rng(seed)``; without a
        seed one is drawn and recorded in ``attrs["seed"]``.
    chunk_size : int
        Parameter points per chunk (task).
    scheduler : None, "local-cluster", address, Client or cluster
        None: in-process loop.  Otherwise chunks are dask.distributed futures.
    store : path, optional
        NetCDF file to write (atomically); enables per-chunk parts and resume.
    progress : bool
        Progress bar on stderr (Dask: ``distributed.progress``, redirected to stderr).
    threshold : float
        relax_time threshold fraction, 0 < threshold < 1.
    keep_parts : bool
        Keep ``<store>.parts/`` after assembly (default: remove this study's parts).

    Returns
    -------
    xarray.Dataset
        Variable ``quantity``; grid dims = parameter names (+ ``"t"``), samples dims =
        ``"sample"`` (+ ``"t"``) with the parameters as coordinates; units in attrs.

    Raises
    ------
    ValueError
        Bad quantity/parameter/range (Model's message for the offending parameter).
    """
    study = _build_study(quantity, params, t, load, base, samples, seed, chunk_size, threshold)
    try:
        import xarray  # noqa: F401
    except ImportError:
        raise ImportError(
            "pdlsym.sweep needs the 'sweep' extra: pip install 'pdlsym[sweep]'"
        ) from None
    parts_dir = None
    results: dict[int, np.ndarray] = {}
    if store is not None:
        store = Path(store).absolute()
        store.parent.mkdir(parents=True, exist_ok=True)
        parts_dir = store.with_name(store.name + ".parts")
        parts_dir.mkdir(exist_ok=True)
        todo = []
        for i in range(study.n_chunks):
            if _read_part(_part_path(parts_dir, study, i), study, i, values=False) is None:
                todo.append(i)
    else:
        todo = list(range(study.n_chunks))
    if scheduler is None:
        bar = _Bar(study.n_chunks, study.n_chunks - len(todo), progress)
        try:
            _run_local(study, todo, parts_dir, results, bar)
        finally:
            bar.close()
    else:
        _run_dask(study, todo, parts_dir, results, scheduler, progress)

    timed = study.timed
    values = np.empty((study.n_points, study.t.size) if timed else (study.n_points,))
    for i in range(study.n_chunks):
        start, stop = study.bounds(i)
        v = (
            results.pop(i)
            if i in results
            else _read_part(_part_path(parts_dir, study, i), study, i)
        )
        if v is None:
            raise RuntimeError(f"part {i} of the study is missing from {parts_dir}")
        values[start:stop] = v
    ds = _dataset(study, values)
    if store is not None:
        _write_atomic(ds, store, "netcdf4")
        if not keep_parts:
            for i in range(study.n_chunks):
                with contextlib.suppress(FileNotFoundError):
                    _part_path(parts_dir, study, i).unlink()
            with contextlib.suppress(OSError):
                parts_dir.rmdir()  # only if empty: other studies' parts stay
    return ds
