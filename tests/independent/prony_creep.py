"""Independent reference for the creep an exported Prony series predicts.

Nothing is imported from ``pdlsym`` (mpmath only).  For a relaxation function R(t) with
R(0+) = 1 and Carson transform p R^(p), the creep compliance under a held unit stress is
E0 J(t) = L^-1[1/(p^2 R^(p))] (the Volterra inverse: int_0^t R(t - s) dJ(s) = 1/E0):

* Rabotnov (paper (2.1)): p R^(p) = 1 - kappa/(1 + (tau p)^gamma), kappa = 1 - relaxed_ratio;
* Prony: p R^(p) = g_inf + sum_i g_i tau_i p/(1 + tau_i p).

The ramp integral I(t) = int_0^t R = L^-1[R^(p)/p].  Both inverses are mpmath's Talbot
rule (``mpmath.invertlaplace``) at ``dps`` digits.
"""

from __future__ import annotations

import mpmath


def rabotnov_carson(gamma: float, tau: float, relaxed_ratio: float):
    kappa = 1 - mpmath.mpf(relaxed_ratio)
    return lambda p: 1 - kappa / (1 + (tau * p) ** gamma)


def prony_carson(moduli, times):
    g_inf = 1 - mpmath.fsum(moduli)
    return lambda p: (
        g_inf + mpmath.fsum(g * t * p / (1 + t * p) for g, t in zip(moduli, times, strict=True))
    )


def creep(carson, t: float, dps: int = 30) -> float:
    """E0 J(t) of the material whose Carson transform p R^(p) is ``carson``."""
    with mpmath.workdps(dps):
        return float(mpmath.invertlaplace(lambda p: 1 / (p * carson(p)), t, method="talbot"))


def ramp(carson, t: float, dps: int = 30) -> float:
    """I(t) = int_0^t R(s) ds."""
    with mpmath.workdps(dps):
        return float(mpmath.invertlaplace(lambda p: carson(p) / p**2, t, method="talbot"))
