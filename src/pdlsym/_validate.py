"""Input validation shared by the runtime: every error names the parameter, its value and the
valid range, as a ValueError.

Wrong types (a bool, a complex number or a string where a real number is expected) and
unknown parameter names raise :class:`ParameterError`, which is both a ValueError (the
runtime's one convention) and a TypeError (Python's), so either ``except`` catches it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


class ParameterError(ValueError, TypeError):
    """A parameter of the wrong type, or an unknown parameter name."""


def _wrong_type(value: Any) -> str | None:
    """Why ``value`` is not a real number by type (None if its type is acceptable)."""
    if isinstance(value, bool | np.bool_):
        return "is a bool, not a real number"
    dtype = getattr(value, "dtype", None)
    if isinstance(value, complex) or (dtype is not None and dtype.kind == "c"):
        return "is complex: need a real number (the imaginary part would be dropped)"
    if dtype is not None and dtype.kind == "b":
        return "is a bool array, not real numbers"
    return None


def _check_type(name: str, value: Any, what: str) -> None:
    if isinstance(value, str | bytes):  # float("1e3") would accept it
        raise ParameterError(f"{name}={value!r} is not {what}")
    why = _wrong_type(value)
    if why is None and isinstance(value, list | tuple) and value:
        # sequences: reject complex/bool elements too (np.asarray would silently cast them)
        arr = np.asarray(value, dtype=object).ravel()
        why = next((w for w in map(_wrong_type, arr) if w is not None), None)
    if why is not None:
        raise ParameterError(f"{name}={value!r} {why}")


def real(name: str, value: Any) -> float:
    """A finite float, or a ValueError naming ``name`` (ParameterError for a wrong type)."""
    if type(value) is float:  # exactly a float: only finiteness to check (sweeps build 1e5)
        x = value
    else:
        _check_type(name, value, "a real number")
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name}={value!r} is not a real number") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}={x!r} is out of range: need a finite value")
    return x


def vector(name: str, value: Any) -> tuple[float, ...]:
    """A non-empty 1-D sequence of finite floats, as a tuple (hashable, for frozen dataclasses)."""
    _check_type(name, value, "a sequence of real numbers")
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
    if type(value) is float and math.isfinite(value):  # the common scalar: no array checks
        if lower is None or (value > lower if strict else value >= lower):
            return np.asarray(value)
    _check_type(name, value, "an array of real numbers")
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
