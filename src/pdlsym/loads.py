"""Prescribed root displacements :math:`u_0(t)` (metres, time in seconds).

Every load is piecewise linear and is represented by its *pieces*

.. math:: u_0(t) = \\sum_i J_i\\,H(t - t_i) + S_i\\,(t - t_i)_+ ,

a sum of delayed steps (jumps :math:`J_i`) and delayed ramps (slope changes :math:`S_i`).
The hereditary response is then a sum of shifted step and ramp responses (time-shift
theorem), so no delay factor :math:`e^{-p t_i}` is ever handed to a contour inversion
(docs/numerics.md). Loads are right-continuous: ``value(t_i)`` is the value just after ``t_i``.
Loads are causal: ``value(t) = 0`` for ``t < 0``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Iterable
from dataclasses import dataclass
from numbers import Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v

__all__ = ["Load", "Step", "Ramp", "History", "Superposition"]

Piece = tuple[float, float, float]


_real = _v.real


def _times(t: ArrayLike) -> NDArray[np.float64]:
    return _v.array("t", t)


def _laplace(p: ArrayLike) -> NDArray[np.complex128]:
    z = _v.complex_p(p)
    if np.any(z == 0):
        raise ValueError("p=0 is out of range: the transform of a held load has a pole at 0")
    return z


def _scalar(x: NDArray[Any]) -> Any:
    return x[()] if x.ndim == 0 else x


def values(load: Load, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """u0 at validated times ``x`` (a float array), as an array: a built-in load's value
    without its argument's check; a user's subclass through its (maybe overridden)
    :meth:`Load.value`."""
    if type(load) in _BUILT_IN:
        return load._value(x)
    return np.asarray(load.value(x), dtype=float)


def _canonical(pieces: Iterable[Piece]) -> tuple[Piece, ...]:
    """Sort pieces by time, merge equal times, drop pieces that are exactly zero."""
    merged: dict[float, list[float]] = {}
    for ti, ji, si in pieces:
        acc = merged.setdefault(float(ti), [0.0, 0.0])
        acc[0] += float(ji)
        acc[1] += float(si)
    return tuple((ti, j, s) for ti, (j, s) in sorted(merged.items()) if j != 0.0 or s != 0.0)


def scale_factor(c: Any) -> float | None:
    """Scalar factor for ``__mul__``; None means 'not a scalar' (-> NotImplemented)."""
    if isinstance(c, bool) or not isinstance(c, Real | np.integer | np.floating):
        return None
    return _real("factor", c)


class Load(ABC):
    """Base class of prescribed displacement histories :math:`u_0(t)`.

    Subclasses only have to provide :meth:`pieces`; ``value``, ``transform``, ``initial``
    and ``kinks`` follow from it (subclasses may override ``value`` for accuracy).
    Loads form a vector space: ``a * L1 + L2`` is again a load.
    """

    @abstractmethod
    def pieces(self) -> tuple[Piece, ...]:
        """Decomposition into delayed steps and ramps.

        Returns
        -------
        tuple of (t_i, jump_i, slope_i)
            Sorted by ``t_i >= 0`` (s), with ``jump_i`` in m and ``slope_i`` in m/s such that
            :math:`u_0(t) = \\sum_i J_i H(t - t_i) + S_i (t - t_i)_+`.
        """

    # NumPy must not broadcast ``array * load`` element-wise: make it raise TypeError.
    __array_ufunc__ = None

    def value(self, t: ArrayLike) -> Any:
        """Displacement :math:`u_0(t)` in m (vectorised; right-continuous; 0 for t < 0).

        Parameters
        ----------
        t : array_like of float
            Times in s (finite).
        """
        return _scalar(self._value(_times(t)))

    def _value(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`value` at validated times ``x`` (a float array), as an array."""
        pieces = self.pieces()
        if not pieces:
            return np.zeros(x.shape)
        tk, jk, sk = (np.array(c, dtype=np.float64) for c in zip(*pieces, strict=True))
        # Evaluate segment by segment (value and slope at each kink) rather than summing
        # all pieces: the sum cancels like slope * t / value after a hold.
        slope = np.cumsum(sk)
        noise = 8 * np.finfo(np.float64).eps * np.cumsum(np.abs(sk))
        slope[np.abs(slope) <= noise] = 0.0  # a held load has exactly zero slope
        start = np.empty_like(tk)
        start[0] = jk[0]
        size = np.empty_like(tk)  # sum of the magnitudes that start[k] accumulates
        size[0] = abs(jk[0])
        for k in range(1, tk.size):
            rise = slope[k - 1] * (tk[k] - tk[k - 1])
            start[k] = start[k - 1] + rise + jk[k]
            size[k] = size[k - 1] + abs(rise) + abs(jk[k])
        # a load that returns to zero is exactly zero there (not 1e-16 of its past values)
        start[np.abs(start) <= 8 * np.finfo(np.float64).eps * size] = 0.0
        seg = np.searchsorted(tk, x, side="right") - 1  # the piece each x lies in
        kc = np.maximum(seg, 0)
        return np.where(seg >= 0, start[kc] + slope[kc] * (x - tk[kc]), 0.0)

    def transform(self, p: ArrayLike) -> Any:
        """Laplace transform :math:`\\hat u_0(p) = \\sum_i e^{-p t_i}(J_i/p + S_i/p^2)`.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s (finite, nonzero).

        Returns
        -------
        ndarray of complex128
            In m·s.
        """
        z = _laplace(p)
        out = np.zeros(z.shape, dtype=np.complex128)
        for ti, ji, si in self.pieces():
            term = (ji + si / z) / z
            out += term if ti == 0.0 else np.exp(-ti * z) * term
        return _scalar(out)

    @property
    def initial(self) -> float:
        """:math:`u_0(0^+)` in m: the sum of the jumps at ``t = 0``."""
        return math.fsum(j for ti, j, _ in self.pieces() if ti == 0.0)

    @property
    def kinks(self) -> tuple[float, ...]:
        """Times (s) where :math:`u_0` jumps or its slope changes."""
        return tuple(ti for ti, _, _ in self.pieces())

    # -- linear structure ---------------------------------------------------------------

    def scaled(self, c: float) -> Load:
        """``c * self``; subclasses return their own type where possible.

        Parameters
        ----------
        c : float
            Finite factor.

        Returns
        -------
        Load
            The load times ``c`` (metres scale with it).

        Raises
        ------
        ValueError
            ``c`` not a finite real number.
        """
        c = _real("factor", c)
        return Superposition(tuple((ti, c * j, c * s) for ti, j, s in self.pieces()))

    def __add__(self, other: Any) -> Load:
        if isinstance(other, Load):
            return Superposition(self.pieces() + other.pieces())
        if isinstance(other, Real) and not isinstance(other, bool) and other == 0:
            return self  # lets sum([...]) start from 0
        return NotImplemented

    __radd__ = __add__

    def __mul__(self, c: Any) -> Load:
        f = scale_factor(c)
        if f is None:
            return NotImplemented
        return self.scaled(f)

    __rmul__ = __mul__

    def __neg__(self) -> Load:
        return self.scaled(-1.0)

    def __sub__(self, other: Any) -> Load:
        if not isinstance(other, Load):
            return NotImplemented
        return self + (-other)


@dataclass(frozen=True)
class Step(Load):
    """Displacement ``u0`` applied at ``t = 0`` and held.

    Parameters
    ----------
    u0 : float
        Displacement in m (finite).
    """

    u0: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "u0", _real("u0", self.u0))

    def pieces(self) -> tuple[Piece, ...]:
        return _canonical([(0.0, self.u0, 0.0)])

    def value(self, t: ArrayLike) -> Any:
        return _scalar(self._value(_times(t)))

    def _value(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.where(x >= 0.0, self.u0, 0.0)

    def scaled(self, c: float) -> Step:
        return Step(_real("factor", c) * self.u0)


@dataclass(frozen=True)
class Ramp(Load):
    """Linear rise from 0 to ``u0`` over ``[0, T]``, then held.

    Parameters
    ----------
    u0 : float
        Final displacement in m (finite).
    T : float
        Rise time in s, ``T > 0``.
    """

    u0: float
    T: float

    def __post_init__(self) -> None:
        u0 = _real("u0", self.u0)
        T = _real("T", self.T)
        if not T > 0.0:
            raise ValueError(f"T={T!r} is out of range: need 0 < T < inf")
        if not math.isfinite(u0 / T):
            raise ValueError(
                f"T={T!r} is out of range for u0={u0!r}: the slope u0/T overflows; need "
                f"T >= |u0| / 1.8e308 (or Step(u0) for an instantaneous load)"
            )
        object.__setattr__(self, "u0", u0)
        object.__setattr__(self, "T", T)

    def pieces(self) -> tuple[Piece, ...]:
        s = self.u0 / self.T
        return _canonical([(0.0, 0.0, s), (self.T, 0.0, -s)])

    def value(self, t: ArrayLike) -> Any:
        return _scalar(self._value(_times(t)))

    def _value(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.u0 * np.clip(x / self.T, 0.0, 1.0)

    def scaled(self, c: float) -> Ramp:
        return Ramp(_real("factor", c) * self.u0, self.T)


#: a History segment shorter than this times its end time is a jump (History's docstring)
JUMP_RATIO = 1e-9


@dataclass(frozen=True)
class History(Load):
    """Piecewise-linear history through the points ``(times[k], values[k])``.

    ``u0 = 0`` before ``times[0]`` (so a nonzero ``values[0]`` is a jump at ``times[0]``,
    at ``0+`` if ``times[0] == 0``), linear between points, held at ``values[-1]`` after.

    Parameters
    ----------
    times : sequence of float
        Strictly increasing times in s, ``times[0] >= 0``.
    values : sequence of float
        Displacements in m, same length (at least one point).

    A segment shorter than :data:`JUMP_RATIO` times its end time is evaluated as a jump at
    its end (:meth:`pieces`): its slope would exceed its neighbours' by more than 1e9, and
    the slope changes that represent it would round theirs away (a 3e-19 s segment at
    5e-4 s left a slope of -48/s forever: -5e3 times the response at 100 s).  The jump
    differs from the ramp only inside the segment (``value`` interpolates there).
    """

    times: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        t = self._vector("times", self.times)
        v = self._vector("values", self.values)
        if len(t) != len(v):
            raise ValueError(
                f"times has length {len(t)} but values has length {len(v)}: need equal lengths"
            )
        if t[0] < 0.0:
            raise ValueError(f"times[0]={t[0]!r} is out of range: need times[0] >= 0")
        for k in range(1, len(t)):
            if not t[k] > t[k - 1]:
                raise ValueError(
                    f"times[{k}]={t[k]!r} is out of range: need times[{k}] > "
                    f"times[{k - 1}]={t[k - 1]!r} (strictly increasing)"
                )
        for k in range(1, len(t)):
            if not math.isfinite((v[k] - v[k - 1]) / (t[k] - t[k - 1])):
                raise ValueError(
                    f"times[{k}]={t[k]!r} is out of range: the slope from times[{k - 1}]="
                    f"{t[k - 1]!r} overflows; need |values[k] - values[k-1]| / "
                    "(times[k] - times[k-1]) <= 1.8e308"
                )
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "values", v)

    _vector = staticmethod(_v.vector)

    def pieces(self) -> tuple[Piece, ...]:
        t, v = self.times, self.values
        jump = [t[k + 1] - t[k] <= JUMP_RATIO * t[k + 1] for k in range(len(t) - 1)]
        slopes = [
            0.0 if jump[k] else (v[k + 1] - v[k]) / (t[k + 1] - t[k]) for k in range(len(t) - 1)
        ]
        out: list[Piece] = []
        prev = 0.0
        for k, tk in enumerate(t):
            s = slopes[k] if k < len(slopes) else 0.0
            j = v[0] if k == 0 else (v[k] - v[k - 1] if jump[k - 1] else 0.0)
            out.append((tk, j, s - prev))
            prev = s
        return _canonical(out)

    def value(self, t: ArrayLike) -> Any:
        return _scalar(self._value(_times(t)))

    def _value(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        # np.interp is exact piecewise-linear interpolation (no cancellation of pieces).
        out = np.interp(x, self.times, self.values)
        return np.where(x < self.times[0], 0.0, out)

    def scaled(self, c: float) -> History:
        c = _real("factor", c)
        return History(self.times, tuple(c * v for v in self.values))


@dataclass(frozen=True)
class Superposition(Load):
    """General piecewise-linear load given directly by its pieces.

    This is what sums of loads return (a sum can have jumps at ``t > 0``, which a
    :class:`History` cannot express).

    Parameters
    ----------
    pieces_ : sequence of (t_i, jump_i, slope_i)
        Delayed steps and ramps, ``t_i >= 0`` in s, finite; stored sorted, with equal
        times merged and zero pieces dropped.
    """

    pieces_: tuple[Piece, ...] = ()

    def __post_init__(self) -> None:
        checked: list[Piece] = []
        for k, item in enumerate(self.pieces_):
            try:
                ti, ji, si = item
            except (TypeError, ValueError):
                raise ValueError(
                    f"pieces_[{k}]={item!r} is not a (t_i, jump_i, slope_i) triple"
                ) from None
            ti = _real(f"pieces_[{k}].t_i", ti)
            if ti < 0.0:
                raise ValueError(f"pieces_[{k}].t_i={ti!r} is out of range: need t_i >= 0")
            checked.append((ti, _real(f"pieces_[{k}].jump", ji), _real(f"pieces_[{k}].slope", si)))
        object.__setattr__(self, "pieces_", _canonical(checked))

    def pieces(self) -> tuple[Piece, ...]:
        return self.pieces_


#: the built-in loads (frozen, by value), whose ``_value`` is their ``value``
_BUILT_IN = (Step, Ramp, History, Superposition)
