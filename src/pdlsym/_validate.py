"""Input validation shared by the runtime: every error names the parameter, its value and the
valid range, as a ValueError."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


def real(name: str, value: Any) -> float:
    """A finite float, or a ValueError naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is not a real number") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}={x!r} is out of range: need a finite value")
    return x


def vector(name: str, value: Any) -> tuple[float, ...]:
    """A non-empty 1-D sequence of finite floats, as a tuple (hashable, for frozen dataclasses)."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is not a sequence of real numbers") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}={value!r} is out of range: need a non-empty 1-D sequence")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}={value!r} is out of range: need finite values")
    return tuple(float(v) for v in arr)


def array(
    name: str,
    value: ArrayLike,
    *,
    lower: float | None = None,
    strict: bool = False,
    unit: str = "",
    hint: str = "",
) -> NDArray[np.float64]:
    """A float array of finite values, optionally >= lower (> lower if ``strict``)."""
    try:
        x = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is not an array of real numbers") from None
    bound = "" if lower is None else f" {name} {'>' if strict else '>='} {lower:g}"
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} contains non-finite values: need finite{bound or ' ' + name}")
    if lower is not None and (np.any(x <= lower) if strict else np.any(x < lower)):
        raise ValueError(f"{name}={float(x.min())!r}{unit} is out of range: need{bound}{hint}")
    return x


def times(t: ArrayLike, *, strict: bool = False, hint: str = "") -> NDArray[np.float64]:
    """Times t >= 0 (t > 0 if ``strict``), finite."""
    return array("t", t, lower=0.0, strict=strict, hint=hint)


def complex_p(p: ArrayLike) -> NDArray[np.complex128]:
    """Cast the Laplace variable to complex128 (real dtype would give NaN for p**gamma, p < 0)."""
    z = np.asarray(p, dtype=np.complex128)
    if not np.all(np.isfinite(z)):
        raise ValueError("p contains non-finite values: need finite complex p")
    return z
