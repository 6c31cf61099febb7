"""Input validation shared by the runtime: every error names the parameter, its value and the
valid range, as a ValueError.

Wrong types (None, a bool, a complex number, a string or a date where a real number is
expected, in a scalar or as an element of a sequence) and unknown parameter names raise :class:`ParameterError`, which is both a ValueError (the
runtime's one convention) and a TypeError (Python's), so either ``except`` catches it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


class ParameterError(ValueError, TypeError):
    """A parameter of the wrong type, or an unknown parameter name."""


def is_quantity(value: Any) -> bool:
    """Whether ``value`` is a number with units (a pint ``Quantity`` or anything shaped like
    one: ``.magnitude``, ``.units`` and ``.to``).  ``np.asarray`` of such a value would drop
    its units silently (1 hour read as 1 s)."""
    return (
        hasattr(value, "magnitude")
        and hasattr(value, "units")
        and callable(getattr(value, "to", None))
    )


#: SI units a quantity can be converted to where the runtime knows what a number means
#: (the ``unit`` suffix of :func:`array`: " s" -> "s"); pint's spellings
SI_UNITS = ("s", "m", "rad", "rad/s", "Pa", "1/Pa", "N", "N/m", "kg")


def magnitude(name: str, value: Any, si: str | None) -> Any:
    """The magnitude of ``value`` in the SI unit ``si`` if it is a quantity with units
    (:func:`is_quantity`), else ``value`` unchanged.

    Raises
    ------
    ParameterError
        A quantity where no unit is known (``si=None``: pass a plain number in SI units), or
        one whose units do not convert to ``si`` (the message names both).
    """
    if not is_quantity(value):
        return value
    if si is None:
        raise ParameterError(
            f"{name}={_show(value)} carries units ({value.units}): need a plain number in SI "
            f"units here (e.g. {name}=q.to_base_units().magnitude)"
        )
    if si == "rad/s" and "hertz" in str(value.units).lower():
        raise ParameterError(
            f"{name}={_show(value)} is in cycles per second ({value.units}), which pint converts "
            "to rad/s by 1, not 2 pi: need an angular frequency, e.g. "
            f"{name}=2 * math.pi * f.to('Hz').magnitude"
        )
    try:
        out = value.to(si).magnitude
    except Exception as exc:  # pint's DimensionalityError, or whatever a duck type raises
        raise ParameterError(
            f"{name}={_show(value)} has units {value.units} that do not convert to {si}: "
            f"need a quantity in {si} (or a plain number in {si})"
        ) from exc
    return np.asarray(out, dtype=np.float64) if np.ndim(out) else float(out)


def _wrong_type(value: Any) -> str | None:
    """Why ``value`` is not a real number by type (None if its type is acceptable)."""
    if value is None:
        return "is None, not a real number"
    if is_quantity(value):
        return f"carries units ({value.units}): need a plain number in SI units"
    if isinstance(value, str | bytes | np.str_ | np.bytes_):  # float("1e3") would accept it
        return "is a string, not a real number"
    if isinstance(value, bool | np.bool_):
        return "is a bool, not a real number"
    dtype = getattr(value, "dtype", None)
    kind = dtype.kind if isinstance(dtype, np.dtype) else None
    if isinstance(value, complex | np.complexfloating) or kind == "c":
        return "is complex: need a real number (the imaginary part would be dropped)"
    if kind == "b":
        return "is a bool array, not real numbers"
    if kind in ("M", "m"):  # float(np.datetime64(...)) is a count of days or seconds
        return "is a date or duration (numpy datetime64/timedelta64): need a number of seconds"
    if kind in ("U", "S"):
        return "holds strings, not real numbers"
    return None


def _show(value: Any, limit: int = 72) -> str:
    """``repr(value)`` on one line, shortened to about ``limit`` characters (a long array)."""
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else f"{text[: limit - 5]} ...{text[-1]}"


def _check_type(name: str, value: Any, what: str) -> None:
    if isinstance(value, str | bytes):
        raise ParameterError(f"{name}={_show(value)} is not {what}")
    magnitude(name, value, None)  # a quantity with units: refused by name (never stripped)
    why = _wrong_type(value)
    dtype = getattr(value, "dtype", None)
    if why is None and (
        (isinstance(value, list | tuple) and value)
        or (isinstance(dtype, np.dtype) and dtype.kind == "O" and np.size(value))
    ):
        # sequences (and object arrays): reject None, string, complex, bool and date elements
        # too (np.asarray would silently cast them)
        arr = np.asarray(value, dtype=object).ravel()
        why = next((w for w in map(_wrong_type, arr) if w is not None), None)
        if why is not None:
            why = f"has an element that {why}"
    if why is not None:
        raise ParameterError(f"{name}={_show(value)} {why}")


def real_array(name: str, value: Any) -> NDArray[np.float64]:
    """``value`` as a float64 array, refusing by name what is not real numbers by type (None,
    strings, bools, complex numbers, dates); finiteness and shape are the caller's."""
    _check_type(name, value, "an array of real numbers")
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={_show(value)} is not an array of real numbers") from None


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
    si: str | None = None,
) -> NDArray[np.float64]:
    """A float array of finite values, optionally >= lower (> lower if ``strict``).

    A quantity with units (pint, :func:`is_quantity`) is converted to the SI unit ``si``
    (default: ``unit`` stripped when it is one of :data:`SI_UNITS`, " s" -> "s"), or refused
    by name where no unit is known; never stripped."""
    if type(value) is float and math.isfinite(value):  # the common scalar: no array checks
        if lower is None or (value > lower if strict else value >= lower):
            return np.asarray(value)
    if type(value) is np.ndarray and value.dtype == np.float64:  # reals by type already
        x = value
    else:
        if si is None and unit.strip() in SI_UNITS:
            si = unit.strip()
        x = real_array(name, magnitude(name, value, si))
    if not np.isfinite(x).all() or (
        lower is not None and ((x <= lower).any() if strict else (x < lower).any())
    ):
        bound = "" if lower is None else f" {name} {'>' if strict else '>='} {lower:g}"
        if not np.isfinite(x).all():
            raise ValueError(f"{name} contains non-finite values: need finite{bound or ' ' + name}")
        raise ValueError(f"{name}={float(x.min())!r}{unit} is out of range: need{bound}{hint}")
    return x


def times(t: ArrayLike, *, strict: bool = False, hint: str = "") -> NDArray[np.float64]:
    """Times t >= 0 (t > 0 if ``strict``), finite; a quantity with units (pint) in s."""
    return array("t", t, lower=0.0, strict=strict, hint=hint, si="s")


def complex_p(p: ArrayLike) -> NDArray[np.complex128]:
    """Cast the Laplace variable to complex128 (real dtype would give NaN for p**gamma, p < 0)."""
    z = np.asarray(p, dtype=np.complex128)
    if not np.all(np.isfinite(z)):
        raise ValueError("p contains non-finite values: need finite complex p")
    return z
