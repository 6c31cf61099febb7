"""The ligament on compliant alveolar bone (spec ``outer = "bone"``), in the time domain.

A bone module (``OUTER = "bone"``, e.g. the built-in spec ``bone``) gives the Laplace-domain
unit field W(r; beta), S(r; beta) of the two-layer wall, beta = E0 (1 - K*(p)) / E_bone:

    u*(r, p) / h = (u0*(p) / h) W(r; beta(p)),
    sigma*(r, p) / E0 = (1 - K*(p)) (u0*(p) / h) S(r; beta(p))     (both layers)

The p-dependence is not separated from r: this is the engine's *coupled transfer*
(:mod:`pdlsym.engine`).  Instead of the factors T_k(t), G_k(t) of :mod:`pdlsym.timefactors`
the whole transform is evaluated at every radius on the plan's nodes (the radii as leading
axes) and inverted by the same contraction, with the same load pieces (t = t_i itself by the
initial-value theorem, p -> oo: 1 - K* -> R(0+)).

Under a :class:`pdlsym.forces.Force` the root is in quasi-static equilibrium with the wall,
u0*(p) = F*(p) / k*(p), k*(p) = -E0 (1 - K*(p)) F_S(b; beta(p)) / h with F_S the reaction
factor of the unit stresses at the root (:func:`pdlsym.quantities.reaction_force_factor`):
springs in series, ligament and bone; k*(p) is not k_el (1 - K*) any more.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import engine, quantities
from .engine import DEFAULT_DELTA, DEFAULT_WINDOW
from .forces import Force
from .kernels import Kernel, one_minus_K_star_unchecked
from .loads import Load
from .solution import Solution

__all__ = ["Wall", "response", "stiffness"]

#: Young's modulus of alveolar (cortical) bone, Pa: 10-20 GPa (Rho, Ashman & Turner, J. Biomech.
#: 26 (1993) 111-119; the PDL finite-element literature uses 13.7 GPa, e.g. Dorow et al.,
#: J. Orofac. Orthop. 63 (2002) 94-104)
E_BONE = 15e9
#: Poisson's ratio of bone (Rho, Ashman & Turner 1993: ~0.3)
NU_BONE = 0.3
#: thickness of the bone layer b2 - b1, m (issue 13: a 2 mm layer)
BONE_THICKNESS = 2e-3


class Wall:
    """The parameters of one ligament-on-bone point in SI units (what the fields need)."""

    def __init__(
        self,
        solution: Solution,
        kernel: Kernel,
        *,
        E0: float,
        nu: float,
        h: float,
        b: float,
        b1: float,
        t0: float,
        E_bone: float,
        nu_bone: float,
        b2: float,
    ) -> None:
        if getattr(solution.module, "OUTER", "rigid") != "bone":
            raise ValueError(f"spec={solution.source!r} is not a bone module (OUTER != 'bone')")
        self.solution, self.kernel = solution, kernel
        self.E0, self.nu, self.h, self.b, self.b1, self.t0 = E0, nu, h, b, b1, t0
        self.E_bone, self.nu_bone, self.b2 = E_bone, nu_bone, b2

    def fields(self, r: NDArray[Any], one_minus_K: NDArray[Any]):
        """W, S at radii r (m, leading axes) for 1 - K* values (trailing axes)."""
        beta = self.E0 * one_minus_K / self.E_bone
        rr = np.asarray(r, dtype=float).reshape(np.shape(r) + (1,) * np.ndim(one_minus_K))
        W, S = self.solution.module.fields(
            rr / self.h,
            self.nu,
            self.b / self.h,
            self.b1 / self.h,
            beta,
            self.nu_bone,
            self.b2 / self.h,
        )
        return np.asarray(W)[0], np.asarray(S)[0]

    def stiffness(self, one_minus_K: NDArray[Any]) -> NDArray[Any]:
        """k*(p) = -E0 (1 - K*) F_S(b; beta) / h in N/m^2 at the given 1 - K* values."""
        _, S = self.fields(np.asarray(self.b), one_minus_K)
        F = quantities.reaction_force_factor(self.solution, self.b, S)
        return -self.E0 * one_minus_K * F / self.h


def stiffness(wall: Wall) -> float:
    """Instantaneous stiffness k*(p -> oo) with 1 - K* = 1 (N/m^2): the elastic k_el of the
    ligament on bone (for the kernel's own R(0+) multiply by it)."""
    return float(np.real(wall.stiffness(np.array(1.0 + 0j))))


def _transfer(wall: Wall, r, g, kind: str, force: bool) -> NDArray[np.complex128]:
    """Transform per unit transform of the load (m, or N/m under force control), at radii r
    (leading axes) and 1 - K* = g (trailing axes), components first.

    ``"stress"``: sigma/E0 = g (u0*/h) S; ``"displacement"``: u/h = (u0*/h) W; ``"reaction"``:
    the ligament's force on the root per unit height, F_x = -k* u0* (N/m).  Under a force
    u0* = F*/k*."""
    if kind == "reaction":
        k = wall.stiffness(g)
        return (-np.ones_like(k) if force else -k)[None]
    W, S = wall.fields(r, g)
    X = g * S if kind == "stress" else W
    return X / (wall.stiffness(g) * wall.h if force else wall.h)


def response(
    wall: Wall,
    load: Load | Force,
    r: NDArray[Any],
    t: NDArray[Any],
    kind: str,
    *,
    N: int | None = None,
    window: float = DEFAULT_WINDOW,
    delta: float = DEFAULT_DELTA,
) -> NDArray[np.float64]:
    """sigma/E0 (``kind="stress"``, 4 components), u/h (``"displacement"``, 2) or the
    reaction force per unit height in N/m (``"reaction"``, 1) at radii r (m) and times t (s):
    the coupled transfer on the engine's plan (:func:`pdlsym.engine.contract`).

    Returns shape ``(components, *r.shape, *t.shape)`` (``"reaction"``: ``(1, *t.shape)``).
    """
    force = isinstance(load, Force)
    R = np.asarray(r, dtype=float) if kind != "reaction" else np.zeros(())
    T = np.asarray(t, dtype=float)
    flat = T.ravel()
    N, window, delta = engine.check_options(N, window, delta)
    plan, amplitude = engine.plan(load, flat, t0=wall.t0, N=N, window=window, delta=delta)
    ncomp = {"stress": 4, "displacement": 2, "reaction": 1}[kind]
    out = np.zeros((ncomp, R.size, flat.size))
    if plan.any_jump0:  # t = t_i: the limit p -> oo of p (1/p) Phi(p), 1 - K* -> R(0+)
        g_inf = np.array(complex(wall.kernel.initial))
        at0 = np.real(_transfer(wall, R, g_inf, kind, force)).reshape(ncomp, R.size, 1)
        out += at0 * (plan.jump0 * amplitude)
    if plan.size:
        z = plan.z  # (rows, N), in 1/tau
        g = one_minus_K_star_unchecked((wall.kernel,), plan.zt0, plan.log_zt0)[0]
        phi = _transfer(wall, R, g, kind, force).reshape(ncomp, R.size, 1, *z.shape)
        units = [1.0 / z if u == 0 else 1.0 / (z * z) for u in plan.units]
        H = phi * np.stack(units)  # (ncomp, R, units, rows, N)
        out += engine.contract(plan, H) * amplitude
    shape = (ncomp,) + (() if kind == "reaction" else R.shape) + T.shape
    return out.reshape(shape)
