"""Relaxation kernels of the hereditary (Boltzmann–Volterra) PDL model.

The stress relaxation law is written with a kernel :math:`K(t)`,

.. math:: \\sigma(t) = E_0\\Big[\\varepsilon(t) - \\int_0^t K(t-s)\\,\\varepsilon(s)\\,ds\\Big],

so the dimensionless relaxation function is :math:`R(t) = 1 - \\int_0^t K`, and in the
Laplace domain :math:`\\hat R(p) = (1 - K^*(p))/p`. Time is in seconds and ``p`` in 1/s.

All transforms are vectorised over complex NumPy arrays and use the principal branch of
complex powers (cut on the negative real axis), which is what left-going Bromwich contours
require (see ``docs/numerics.md``).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pymittagleffler import mittag_leffler

from . import _validate as _v
from . import published

__all__ = [
    "Kernel",
    "Rabotnov",
    "Prony",
    "Elastic",
    "one_minus_K_star",
    "one_minus_K_star_rows",
    "one_minus_K_star_unchecked",
    "rabotnov_one_minus_K_star",
]


# --------------------------------------------------------------------------- helpers


_real = _v.real
_as_complex = _v.complex_p
_as_times = _v.times


def _scalar(x: NDArray[Any]) -> Any:
    """Return a NumPy scalar for 0-d results, the array otherwise."""
    return x[()] if x.ndim == 0 else x


# --------------------------------------------------------------------------- base


class Kernel(ABC):
    """Relaxation kernel :math:`K(t)` of a linear hereditary material.

    Subclasses implement :meth:`K_star` (or the cancellation-free complement
    :meth:`_one_minus_K_star`), :attr:`initial` and :attr:`relaxed`; where a closed form of
    the relaxation function exists they implement :meth:`relaxation` too.
    """

    @abstractmethod
    def K_star(self, p: ArrayLike) -> Any:
        """Laplace transform :math:`K^*(p)` of the kernel.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s (any shape, finite). Real input is cast to complex.

        Returns
        -------
        ndarray of complex128
            :math:`K^*(p)` with the shape of ``p``.
        """

    def _one_minus_K_star(self, p: NDArray[np.complex128]) -> NDArray[np.complex128]:
        # Default; subclasses override it with a form free of cancellation at small p.
        return 1.0 - np.asarray(self.K_star(p), dtype=np.complex128)

    def relaxation_transform(self, p: ArrayLike) -> Any:
        """Transform of the relaxation function, :math:`\\hat R(p) = (1 - K^*(p))/p`.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s, finite and nonzero (``p = 0`` is a pole).

        Returns
        -------
        ndarray of complex128
        """
        z = _as_complex(p)
        if np.any(z == 0):
            raise ValueError("p=0 is out of range: (1 - K*(p))/p has a pole at p = 0")
        return _scalar(self._one_minus_K_star(z) / z)

    def relaxation(self, t: ArrayLike) -> Any:
        """Closed-form relaxation function :math:`R(t) = 1 - \\int_0^t K(s)\\,ds`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Raises
        ------
        NotImplementedError
            If the kernel has no closed form.
        """
        raise NotImplementedError(f"{type(self).__name__} has no closed-form relaxation")

    def relaxation_integral(self, t: ArrayLike) -> Any:
        """:math:`\\int_0^t R(s)\\,ds` (units of s).

        The default integrates :meth:`relaxation` with adaptive quadrature
        (``scipy.integrate.quad``, slow: reference use only); kernels with a closed form
        override it.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            The integral in s, the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        from scipy.integrate import quad

        x = _as_times(t)
        out = np.empty(x.shape)
        for i, ti in np.ndenumerate(x):
            if ti == 0.0:
                out[i] = 0.0
                continue
            val, _ = quad(
                lambda s: float(self.relaxation(s)), 0.0, ti, epsabs=0.0, epsrel=1e-13, limit=200
            )
            out[i] = val
        return _scalar(out)

    @property
    @abstractmethod
    def initial(self) -> float:
        """Instantaneous value :math:`R(0^+) = \\lim_{p\\to\\infty} (1 - K^*(p))`."""

    @property
    @abstractmethod
    def relaxed(self) -> float:
        """Long-time value :math:`R(\\infty) = 1 - K^*(0)`."""


# --------------------------------------------------------------------------- Rabotnov


def _rabotnov_in_range(gamma: Any, tau: Any, relaxed_ratio: Any) -> Any:
    """0 < gamma <= 1, 0 < tau < inf, 0 <= relaxed_ratio < 1 (floats or arrays; False for NaN)."""
    return (
        (0.0 < gamma) & (gamma <= 1.0) & (0.0 < tau) & (tau < math.inf)
        & (0.0 <= relaxed_ratio) & (relaxed_ratio < 1.0)
    )  # fmt: skip


@dataclass(frozen=True)
class Rabotnov(Kernel):
    """Rabotnov fractional-exponential kernel.

    .. math:: K(t) = (1 - E_\\infty/E_0)\\,Э_\\gamma(-t/\\tau),\\qquad
              K^*(p) = \\frac{1 - E_\\infty/E_0}{1 + (\\tau p)^\\gamma},

    with Rabotnov's normalisation
    :math:`Э_\\gamma(-t/\\tau) = t^{\\gamma-1}\\tau^{-\\gamma}\\sum_n (-1)^n (t/\\tau)^{\\gamma n}
    /\\Gamma(\\gamma(n+1))`. The relaxation function is
    :math:`R(t) = 1 - (1 - E_\\infty/E_0)\\,(1 - E_\\gamma(-(t/\\tau)^\\gamma))`.
    ``gamma = 1`` is the standard linear solid (Maxwell element in parallel with a spring).

    Parameters
    ----------
    gamma : float
        Fractional order, ``0 < gamma <= 1``.
    tau : float
        Relaxation time in s, ``tau > 0``.
    relaxed_ratio : float
        :math:`E_\\infty/E_0`, ``0 <= relaxed_ratio < 1``.
    """

    gamma: float = published.GAMMA  # the paper's kernel (from [19])
    tau: float = published.TAU
    relaxed_ratio: float = 0.0

    def __post_init__(self) -> None:
        g = _real("gamma", self.gamma)
        tau = _real("tau", self.tau)
        r = _real("relaxed_ratio", self.relaxed_ratio)
        if _rabotnov_in_range(g, tau, r):  # the one range test (also of :meth:`many`)
            object.__setattr__(self, "gamma", g)
            object.__setattr__(self, "tau", tau)
            object.__setattr__(self, "relaxed_ratio", r)
            return
        if not 0.0 < g <= 1.0:
            raise ValueError(f"gamma={g!r} is out of range: need 0 < gamma <= 1")
        if not tau > 0.0:
            raise ValueError(f"tau={tau!r} is out of range: need 0 < tau < inf")
        if not 0.0 <= r < 1.0:
            raise ValueError(f"relaxed_ratio={r!r} is out of range: need 0 <= relaxed_ratio < 1")
        raise ValueError(f"tau={tau!r} is out of range: need 0 < tau < inf")

    @classmethod
    def many(
        cls, gamma: ArrayLike, tau: ArrayLike, relaxed_ratio: ArrayLike
    ) -> tuple[Rabotnov, ...]:
        """One kernel per element of the parameter arrays (broadcast), the ranges checked once
        for all of them (a sweep's kernels; measured on a 1e5-sample sweep: 1.07x faster than
        the constructor one by one).  The first element out of range raises the constructor's
        error.

        Parameters
        ----------
        gamma, tau, relaxed_ratio : array_like of float
            As for the constructor, broadcast against each other.

        Returns
        -------
        tuple of Rabotnov
            One kernel per element, in C order.

        Examples
        --------
        >>> from pdlsym import Rabotnov
        >>> Rabotnov.many([0.3, 0.5], 20.0, 0.0)[1] == Rabotnov(0.5, 20.0)
        True
        """
        g, t, r = np.broadcast_arrays(
            *(np.asarray(x, dtype=float) for x in (gamma, tau, relaxed_ratio))
        )
        ok = _rabotnov_in_range(g, t, r)
        if not np.all(ok):
            i = int(np.flatnonzero(~np.ravel(ok))[0])
            cls(float(g.flat[i]), float(t.flat[i]), float(r.flat[i]))  # raises, naming it
        out = []
        new, put = object.__new__, object.__setattr__
        for gi, ti, ri in zip(
            g.ravel().tolist(), t.ravel().tolist(), r.ravel().tolist(), strict=True
        ):
            k = new(cls)  # plain floats, in range: what __post_init__ would store
            put(k, "gamma", gi)
            put(k, "tau", ti)
            put(k, "relaxed_ratio", ri)
            out.append(k)
        return tuple(out)

    def _x(self, p: NDArray[np.complex128]) -> NDArray[np.complex128]:
        # Principal branch of (tau p)^gamma; never rewrite as (p*p)**(g/2) etc. (moves the cut).
        return np.power(self.tau * p, self.gamma)

    def K_star(self, p: ArrayLike) -> Any:
        """:math:`K^*(p) = (1 - E_\\infty/E_0)/(1 + (\\tau p)^\\gamma)`, vectorised.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s (any shape, finite).

        Returns
        -------
        complex or ndarray of complex
            K*(p), the shape of ``p``.
        """
        z = _as_complex(p)
        return _scalar((1.0 - self.relaxed_ratio) / (1.0 + self._x(z)))

    def _one_minus_K_star(self, p: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return rabotnov_one_minus_K_star(self.gamma, self.tau, self.relaxed_ratio, p)

    def relaxation(self, t: ArrayLike) -> Any:
        """:math:`R(t) = E_\\infty/E_0 + (1 - E_\\infty/E_0)\\,E_\\gamma(-(t/\\tau)^\\gamma)`.

        :math:`E_\\gamma` is evaluated with ``pymittagleffler`` (Garrappa's algorithm).

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            R(t) (dimensionless, R(0) = 1), the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        e = np.asarray(mittag_leffler(-((x / self.tau) ** self.gamma), self.gamma, 1.0)).real
        r = self.relaxed_ratio
        return _scalar(r + (1.0 - r) * e)

    def relaxation_integral(self, t: ArrayLike) -> Any:
        """:math:`\\int_0^t R = (E_\\infty/E_0)\\,t + (1 - E_\\infty/E_0)\\,t\\,
        E_{\\gamma,2}(-(t/\\tau)^\\gamma)`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            The integral in s, the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        e2 = np.asarray(mittag_leffler(-((x / self.tau) ** self.gamma), self.gamma, 2.0)).real
        r = self.relaxed_ratio
        return _scalar(x * (r + (1.0 - r) * e2))

    @property
    def initial(self) -> float:
        """:math:`R(0^+) = 1` (the kernel is integrable)."""
        return 1.0

    @property
    def relaxed(self) -> float:
        """:math:`R(\\infty) = E_\\infty/E_0`."""
        return self.relaxed_ratio


def rabotnov_one_minus_K_star(
    gamma: ArrayLike,
    tau: ArrayLike,
    relaxed_ratio: ArrayLike,
    p: ArrayLike | None,
    log_p: NDArray[np.complex128] | None = None,
    log_p_real_max: float | None = None,
):
    """Rabotnov :math:`1 - K^*(p) = (r + x)/(1 + x)`, :math:`x = (\\tau p)^\\gamma`, batched.

    ``gamma``, ``tau``, ``relaxed_ratio`` and ``p`` broadcast (e.g. kernel parameters of shape
    ``(K, 1)`` against nodes of shape ``(n,)``), so many kernels share one ``log p``.  The power
    is the principal branch, ``exp(gamma (log tau + log p))`` (never ``(p*p)**(gamma/2)``: that
    moves the branch cut).  ``(r + x)/(1 + x)`` avoids the cancellation of
    ``1 - (1 - r)/(1 + x)`` at small ``|x|`` and is accurate to a few ulps for large ``|x|``;
    where ``|x|`` overflows the limit 1 is used.  No validation: :class:`Rabotnov` validates
    its parameters.  ``log_p``, if given, is ``log(p)`` (principal branch), e.g. of contour
    nodes shared by many calls.  ``log_p_real_max``, if given, bounds ``log_p.real`` from
    above: for one kernel with ``gamma (log tau + log_p_real_max) < 700`` no power can
    overflow, and the overflow guard (an error-state context and a finiteness scan, most of
    the cost of a few dozen nodes) is skipped; the values are the same.

    Parameters
    ----------
    gamma, tau, relaxed_ratio : array_like of float
        Rabotnov parameters (exponent, relaxation time in s, E_inf/E0), broadcasting together
        with ``p``.
    p : array_like of complex, or None
        Laplace variable in 1/s (not read when ``log_p`` is given: None will do).
    log_p : array_like of complex, optional
        ``log(p)`` if already known.
    log_p_real_max : float, optional
        An upper bound of ``log_p.real`` (with ``log_p``).

    Returns
    -------
    ndarray of complex
        1 - K*(p), the broadcast shape.
    """
    x: Any
    if log_p is None:
        log_p = np.log(np.asarray(p, dtype=np.complex128))
    elif (
        log_p_real_max is not None
        and type(gamma) is float
        and type(tau) is float
        and gamma * ((lt := math.log(tau)) + log_p_real_max) < _EXP_SAFE
    ):  # |x| <= e^700: finite, (r + x)/(1 + x) too -- the guard below has nothing to do
        x = np.exp(gamma * (lt + log_p))
        return (x if relaxed_ratio == 0.0 else relaxed_ratio + x) / (1.0 + x)  # (0 + x = x)
    with np.errstate(over="ignore", invalid="ignore"):
        if isinstance(gamma, float) and isinstance(tau, float):  # one kernel: scalar algebra
            x = np.exp(gamma * (math.log(tau) + log_p))
        else:
            g, ta = (np.asarray(a, dtype=np.float64) for a in (gamma, tau))
            lz = log_p
            x = np.exp(g * (np.log(ta) + lz.real) + 1j * (g * lz.imag))
        out = (relaxed_ratio + x) / (1.0 + x)
    bad = ~np.isfinite(out)
    if np.any(bad):  # |x| overflowed: inf/inf; the limit is 1 - (1 - r)/(1 + x) = 1
        out[bad] = 1.0
    return out


#: exponents below which exp() is finite with a margin (log of the largest double: 709.78)
_EXP_SAFE = 700.0


def one_minus_K_star(kernels: Kernel | Sequence[Kernel], p: ArrayLike) -> NDArray[np.complex128]:
    """:math:`1 - K^*(p)` of several kernels at once: shape ``(len(kernels), *p.shape)``.

    The batched form used by the evaluation core (one call for every unique kernel of a
    parameter study).  Rabotnov kernels are evaluated together with
    :func:`rabotnov_one_minus_K_star`; other kernels one by one.  ``p`` in 1/s.

    Parameters
    ----------
    kernels : Kernel or sequence of Kernel
        The kernels (a single kernel counts as one).
    p : array_like of complex
        Laplace variable in 1/s, any shape.

    Returns
    -------
    ndarray of complex, shape ``(len(kernels), *p.shape)``
        Row ``j``: 1 - K*(p) of ``kernels[j]``.

    Raises
    ------
    ValueError
        An element of ``kernels`` is not a :class:`Kernel`.

    Examples
    --------
    >>> from pdlsym.kernels import Elastic, Rabotnov, one_minus_K_star
    >>> one_minus_K_star([Rabotnov(0.3, 550.0), Elastic()], [1e-3, 1.0]).shape
    (2, 2)
    """
    ks = (kernels,) if isinstance(kernels, Kernel) else tuple(kernels)
    for i, k in enumerate(ks):
        if not isinstance(k, Kernel):
            raise ValueError(f"kernels[{i}]={k!r} is invalid: need a pdlsym Kernel")
    return one_minus_K_star_unchecked(ks, _as_complex(p))


def one_minus_K_star_unchecked(
    ks: tuple[Kernel, ...],
    z: NDArray[np.complex128],
    log_z: NDArray[np.complex128] | None = None,
    log_z_real_max: float | None = None,
) -> NDArray[np.complex128]:
    """:func:`one_minus_K_star` without checks, for the evaluation core's own contour nodes.

    Parameters
    ----------
    ks : tuple of Kernel
        The kernels.
    z : ndarray of complex
        Laplace variable in 1/s, finite.
    log_z : ndarray of complex, optional
        ``log(z)`` (principal branch) if already known.
    log_z_real_max : float, optional
        An upper bound of ``log_z.real``: lets one Rabotnov kernel skip its overflow guard
        (:func:`rabotnov_one_minus_K_star`).

    Returns
    -------
    ndarray of complex, shape ``(len(ks), *z.shape)``
        1 - K*(z) of each kernel.
    """
    if len(ks) == 1:  # one kernel (a Model): no gathering of parameters
        k = ks[0]
        if isinstance(k, Rabotnov):
            return rabotnov_one_minus_K_star(
                k.gamma, k.tau, k.relaxed_ratio, z, log_z, log_z_real_max
            )[None]
        return k._one_minus_K_star(z)[None]
    out = np.empty((len(ks), *z.shape), dtype=np.complex128)
    rab = [i for i, k in enumerate(ks) if isinstance(k, Rabotnov)]
    if rab:
        pad = (slice(None),) + (None,) * z.ndim
        par = np.array([(k.gamma, k.tau, k.relaxed_ratio) for k in ks if isinstance(k, Rabotnov)])
        out[rab] = rabotnov_one_minus_K_star(
            par[:, 0][pad], par[:, 1][pad], par[:, 2][pad], z, log_z
        )
    for i, k in enumerate(ks):
        if not isinstance(k, Rabotnov):
            out[i] = k._one_minus_K_star(z)
    return out


def one_minus_K_star_nodes(ks: tuple[Kernel, ...], nodes: Any) -> NDArray[np.complex128]:
    """:func:`one_minus_K_star_unchecked` at an engine's nodes (a ``pdlsym.engine.Plan`` or
    ``Points``), shape ``(len(ks), R, N)``.

    A plan's rows are the unit contour scaled, log(z/t0) = ``log_row[:, None] + log_unit``,
    so a Rabotnov kernel's power is a product: (tau z/t0)^gamma = e^(gamma (log tau +
    log_row)) e^(gamma log_unit), a real exponential per row times a complex one per node
    (instead of a complex exponential per row and node; no digits of the row's log are lost
    in the sum).  ``zt0`` is read only where a kernel needs it."""
    rows = getattr(nodes, "log_row", None)
    one = len(ks) == 1 and type(ks[0]) is Rabotnov
    if rows is not None and (one or all(type(k) is Rabotnov for k in ks)):
        if one:
            k: Rabotnov = ks[0]  # type: ignore[assignment]
            g1, lt1, r1 = k.gamma, math.log(k.tau), k.relaxed_ratio
            # |x| and the row factor are below e^700: finite, nothing to guard
            if g1 * (lt1 + nodes.log_zt0_real_max - min(nodes.log_unit_real_max, 0.0)) < _EXP_SAFE:
                x = np.exp(g1 * (lt1 + rows))[:, None] * np.exp(g1 * nodes.log_unit)
                return ((x if r1 == 0.0 else r1 + x) / (1.0 + x))[None]
        rks = cast("tuple[Rabotnov, ...]", ks)
        par = np.array([(k.gamma, k.tau, k.relaxed_ratio) for k in rks])
        g, lt, r = par[:, 0, None], np.log(par[:, 1])[:, None], par[:, 2, None, None]
        with np.errstate(over="ignore", invalid="ignore", under="ignore"):
            u = np.exp(g * nodes.log_unit)  # (K, N)
            x = np.exp(g * (lt + rows))[:, :, None] * u[:, None, :]
            out = (r + x) / (1.0 + x)
        umax = min(nodes.log_unit_real_max, 0.0)
        if np.max(g * (lt + nodes.log_zt0_real_max - umax)) >= _EXP_SAFE:  # may overflow:
            bad = ~np.isfinite(out)  # inf/inf, whose limit is 1
            out[bad] = 1.0
        return out
    return one_minus_K_star_unchecked(ks, nodes.zt0, nodes.log_zt0, nodes.log_zt0_real_max)


def one_minus_K_star_rows(
    kernels: Sequence[Kernel], owner: ArrayLike, p: ArrayLike
) -> NDArray[np.complex128]:
    """:math:`1 - K^*` of kernel ``kernels[owner[i]]`` at the row ``p[i]`` (shape of ``p``).

    For root finding over many kernels, where every kernel has its own nodes.  Rabotnov
    kernels are gathered into parameter columns (one vectorised call); others by kernel.

    Parameters
    ----------
    kernels : sequence of Kernel
        The kernels.
    owner : array_like of int, shape (n,)
        Row ``i`` belongs to ``kernels[owner[i]]``.
    p : array_like of complex, shape (n, ...)
        Laplace variable in 1/s, one row per owner entry.

    Returns
    -------
    ndarray of complex
        1 - K*(p), the shape of ``p``.
    """
    ks = tuple(kernels)
    idx = np.asarray(owner, dtype=np.intp)
    z = _as_complex(p)
    out = np.empty(z.shape, dtype=np.complex128)
    is_rab = np.array([isinstance(k, Rabotnov) for k in ks])
    rows = is_rab[idx]
    if np.any(rows):
        par = np.array(
            [
                (k.gamma, k.tau, k.relaxed_ratio) if isinstance(k, Rabotnov) else (1, 1, 0)
                for k in ks
            ]
        )
        pr = par[idx[rows]].reshape(-1, 3, *([1] * (z.ndim - 1)))
        out[rows] = rabotnov_one_minus_K_star(pr[:, 0], pr[:, 1], pr[:, 2], z[rows])
    for k in np.unique(idx[~rows]):
        m = idx == k
        out[m] = ks[k]._one_minus_K_star(z[m])
    return out


# --------------------------------------------------------------------------- Prony


@dataclass(frozen=True)
class Prony(Kernel):
    """Generalised Maxwell (Prony series) kernel.

    .. math:: R(t) = 1 - \\sum_i g_i\\,(1 - e^{-t/\\tau_i}),\\qquad
              K^*(p) = \\sum_i \\frac{g_i}{1 + \\tau_i p}.

    Parameters
    ----------
    moduli : sequence of float
        :math:`g_i`, fractions of :math:`E_0` (dimensionless): ``g_i >= 0`` and
        ``0 < sum(g_i) <= 1`` (a rounding excess of a few ulps over 1 is accepted).
    times : sequence of float
        :math:`\\tau_i > 0` in s, same length as ``moduli`` (at least one term).
    """

    moduli: tuple[float, ...]
    times: tuple[float, ...]

    def __post_init__(self) -> None:
        g = self._vector("moduli", self.moduli)
        tau = self._vector("times", self.times)
        if len(g) != len(tau):
            raise ValueError(
                f"moduli has length {len(g)} but times has length {len(tau)}: need equal lengths"
            )
        for i, gi in enumerate(g):
            if gi < 0.0:
                raise ValueError(f"moduli[{i}]={gi!r} is out of range: need moduli[i] >= 0")
        for i, ti in enumerate(tau):
            if not ti > 0.0:
                raise ValueError(f"times[{i}]={ti!r} is out of range: need 0 < times[i] < inf")
        total = math.fsum(g)
        if not 0.0 < total <= 1.0 + 4 * len(g) * np.finfo(float).eps:
            raise ValueError(f"sum(moduli)={total!r} is out of range: need 0 < sum(moduli) <= 1")
        # Tuples of floats make the frozen dataclass hashable.
        object.__setattr__(self, "moduli", g)
        object.__setattr__(self, "times", tau)

    _vector = staticmethod(_v.vector)

    def K_star(self, p: ArrayLike) -> Any:
        """:math:`K^*(p) = \\sum_i g_i/(1 + \\tau_i p)`, vectorised.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s (any shape, finite).

        Returns
        -------
        complex or ndarray of complex
            K*(p), the shape of ``p``.
        """
        z = _as_complex(p)
        out = np.zeros(z.shape, dtype=np.complex128)
        for gi, ti in zip(self.moduli, self.times, strict=True):
            out += gi / (1.0 + ti * z)
        return _scalar(out)

    def _one_minus_K_star(self, p: NDArray[np.complex128]) -> NDArray[np.complex128]:
        # 1 - sum g_i/(1 + tau_i p) = (1 - sum g) + sum g_i tau_i p/(1 + tau_i p): no cancellation.
        out = np.full(p.shape, self.relaxed, dtype=np.complex128)
        for gi, ti in zip(self.moduli, self.times, strict=True):
            tp = ti * p
            out += gi * tp / (1.0 + tp)
        return out

    def relaxation(self, t: ArrayLike) -> Any:
        """:math:`R(t) = 1 - \\sum_i g_i (1 - e^{-t/\\tau_i})`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            R(t) (dimensionless, R(0) = 1), the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        out = np.full(x.shape, self.relaxed)
        for gi, ti in zip(self.moduli, self.times, strict=True):
            out += gi * np.exp(-x / ti)
        return _scalar(out)

    def relaxation_integral(self, t: ArrayLike) -> Any:
        """:math:`\\int_0^t R = (1 - \\sum g_i)\\,t + \\sum_i g_i\\tau_i(1 - e^{-t/\\tau_i})`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            The integral in s, the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        out = self.relaxed * x
        for gi, ti in zip(self.moduli, self.times, strict=True):
            out = out - gi * ti * np.expm1(-x / ti)
        return _scalar(np.asarray(out, dtype=np.float64))

    @property
    def initial(self) -> float:
        """:math:`R(0^+) = 1`."""
        return 1.0

    @property
    def relaxed(self) -> float:
        """:math:`R(\\infty) = 1 - \\sum_i g_i` (clipped at 0 against rounding)."""
        return max(0.0, 1.0 - math.fsum(self.moduli))


# --------------------------------------------------------------------------- Elastic


@dataclass(frozen=True)
class Elastic(Kernel):
    """Purely elastic material: :math:`K = 0`, :math:`R = 1`."""

    def K_star(self, p: ArrayLike) -> Any:
        """:math:`K^*(p) = 0`.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s (any shape, finite).

        Returns
        -------
        complex or ndarray of complex
            K*(p), the shape of ``p``.
        """
        z = _as_complex(p)
        return _scalar(np.zeros(z.shape, dtype=np.complex128))

    def _one_minus_K_star(self, p: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return np.ones(p.shape, dtype=np.complex128)

    def relaxation(self, t: ArrayLike) -> Any:
        """:math:`R(t) = 1`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            R(t) (dimensionless, R(0) = 1), the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        return _scalar(np.ones(x.shape))

    def relaxation_integral(self, t: ArrayLike) -> Any:
        """:math:`\\int_0^t R = t`.

        Parameters
        ----------
        t : array_like of float
            Times in s, finite and ``>= 0``.

        Returns
        -------
        float or ndarray
            The integral in s, the shape of ``t``.

        Raises
        ------
        ValueError
            ``t`` negative or not finite.
        """
        x = _as_times(t)
        return _scalar(x.copy())

    @property
    def initial(self) -> float:
        """:math:`R(0^+) = 1`."""
        return 1.0

    @property
    def relaxed(self) -> float:
        """:math:`R(\\infty) = 1`."""
        return 1.0
