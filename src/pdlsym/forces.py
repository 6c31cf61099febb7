"""Force-controlled loading: an applied force per unit root height F(t), N/m (creep tests).

Orthodontic and in-vivo experiments apply a force (a spring, a weight) and watch the tooth
creep (e.g. 50/100/300 cN held 5 h on beagle premolars: S. H. Jonsdottir, E. B. W. Giesen,
J. C. Maltha, Eur J Orthod 28 (2006)).  :class:`Force` wraps a :class:`pdlsym.loads.Load` --
a Step, Ramp, History or a sum of them -- whose values are read as a force per unit root
height in N/m, pushing the root in +x.  The root is massless and in quasi-static equilibrium with the ligament: the order-0
reaction force of the ligament is -k_el (1 - K*(p)) u0*(p) (paper (2.9)-(2.13) with
:func:`pdlsym.quantities.reaction_force_factor`), so in the Laplace domain

    u0*(p) = F*(p) / k*(p),   k*(p) = k_el (1 - K*(p)),   k_el = -E0 F_1(b) / h  [N/m^2],

and everything else (stresses, displacements, reaction force) follows from that root motion
through the evaluation core (:mod:`pdlsym.timefactors`).  u0(t) is the force history convolved
with the creep compliance J(t) = L^-1[1/(p (1 - K*(p)))], the inverse of the relaxation
function in the Volterra sense (R * dJ = H).  For a Rabotnov kernel with E_inf = 0,
J(t) = 1 + (t/tau)^gamma / Gamma(1 + gamma): the creep is unbounded (the ligament is
fluid-like); with E_inf/E0 = r > 0 it tends to 1/r.
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Real
from typing import Any

from numpy.typing import ArrayLike

from .loads import Load, Piece, scale_factor

__all__ = ["Force", "check_displacement"]


@dataclass(frozen=True)
class Force:
    """Applied force per unit root height F(t) in N/m, +x, with the time course of ``load``.

    Parameters
    ----------
    load : Load
        A Step, Ramp, History (or a sum of them) whose values are read as N/m, not m: e.g.
        ``Force(Step(1.0 / 0.013))`` is 1 N spread uniformly over a 13 mm root, held;
        ``Force(History((0, 3600, 3600.001), (F, F, 0)))`` is creep and recovery.

    For a rotation model (``Model(motion="rotation")``) the values are a moment per unit
    root height about the root's axis in N m/m (= N), turning the root by theta > 0, and the
    root turns by theta*(p) = M*(p)/(k (1 - K*(p))), k in N m/m per rad.

    Accepted wherever a load is (``Model.stress``, ``displacement``, ``reaction_force``,
    ``root_displacement``, :func:`pdlsym.timefactors.time_factors`); forces form a vector
    space like loads (``2 * Force(a) + Force(b)``), but a force plus a displacement is an
    error (mixed control is not a load).
    """

    load: Load

    def __post_init__(self) -> None:
        if isinstance(self.load, Force):
            raise ValueError(
                f"load={self.load!r} is already a Force: Force(load) wraps a Step, Ramp or "
                "History whose values are N/m"
            )
        if not isinstance(self.load, Load):
            raise ValueError(
                f"load={self.load!r} is invalid: need a pdlsym load (Step, Ramp, History) "
                "whose values are a force per unit root height in N/m"
            )

    # NumPy must not broadcast ``array * force`` element-wise: make it raise TypeError.
    __array_ufunc__ = None

    def pieces(self) -> tuple[Piece, ...]:
        """(t_i, jump_i, slope_i) of F(t): jumps in N/m, slopes in N/(m s)."""
        return self.load.pieces()

    def value(self, t: ArrayLike) -> Any:
        """F(t) in N/m (right-continuous; 0 for t < 0).

        Parameters
        ----------
        t : array_like of float
            Times in s.

        Returns
        -------
        float or ndarray
            The force per unit root height in N/m, the shape of ``t``.
        """
        return self.load.value(t)

    def transform(self, p: ArrayLike) -> Any:
        """Laplace transform F*(p) in N s/m.

        Parameters
        ----------
        p : array_like of complex
            Laplace variable in 1/s.

        Returns
        -------
        complex or ndarray of complex
            F*(p), the shape of ``p``.
        """
        return self.load.transform(p)

    @property
    def initial(self) -> float:
        """F(0+) in N/m."""
        return self.load.initial

    @property
    def kinks(self) -> tuple[float, ...]:
        return self.load.kinks

    # -- linear structure (forces only) -----------------------------------------------

    def scaled(self, c: float) -> Force:
        """``c * self``: the wrapped load scaled by ``c``.

        Parameters
        ----------
        c : float
            Finite factor.

        Returns
        -------
        Force
            The force times ``c``.
        """
        return Force(self.load.scaled(c))

    def __add__(self, other: Any) -> Force:
        if isinstance(other, Force):
            return Force(self.load + other.load)
        if isinstance(other, Load):
            raise ValueError(
                f"load={other!r} is a displacement (m) and cannot be added to a Force (N/m): "
                "a load is either force- or displacement-controlled"
            )
        if isinstance(other, Real) and not isinstance(other, bool) and other == 0:
            return self  # lets sum([...]) start from 0
        return NotImplemented

    __radd__ = __add__

    def __mul__(self, c: Any) -> Force:
        f = scale_factor(c)
        if f is None:
            return NotImplemented
        return self.scaled(f)

    __rmul__ = __mul__

    def __neg__(self) -> Force:
        return self.scaled(-1.0)

    def __sub__(self, other: Any) -> Force:
        if not isinstance(other, Force | Load):
            return NotImplemented
        return self + (-other)

    def __rsub__(self, other: Any) -> Force:
        if not isinstance(other, Load):
            return NotImplemented
        return (-self) + other  # a displacement minus a force: the error of __add__


def check_displacement(name: str, load: Any) -> Load:
    """``load`` if it is a displacement load; a ValueError naming ``name`` for a Force.

    Parameters
    ----------
    name : str
        The parameter's name, for the message.
    load : Load or Force
        The load to check.

    Returns
    -------
    Load
        ``load``.

    Raises
    ------
    ValueError
        ``load`` is a :class:`Force` (a displacement is needed here).
    """
    if isinstance(load, Force):
        raise ValueError(
            f"{name}={load!r} is a Force (N/m) but a root displacement (m) is needed here: "
            "pass a Step, Ramp or History of u0 in m"
        )
    if not isinstance(load, Load):
        raise ValueError(f"{name}={load!r} is invalid: need a pdlsym load (Step, Ramp, History)")
    return load
