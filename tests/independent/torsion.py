"""Independent reference for a root turning about its axis: torsion of an annulus.

Derived here from textbook elasticity only; nothing is imported from ``pdlsym`` or
``pdlsym_derivation``.

Annulus b <= r <= b1 (metres), displacement u_r = 0, u_phi = V(r, t) (no angular dependence).
The only strain is e_rphi = (V' - V/r)/2, so the only stress is sigma_rphi = mu (V' - V/r)
(mu = E/(2(1 + nu)), plane strain or stress alike), and the phi-equation of motion is

    d sigma_rphi/dr + 2 sigma_rphi / r = rho d^2 V/dt^2,

with V(b, t) = b theta(t) (rigid root turned by theta) and V(b1, t) = 0 (bonded socket).  The
moment per unit height the ligament exerts on the root is M = 2 pi b^2 sigma_rphi(b).

Viscoelastic ligament (hereditary law sigma = (1 - K*) [elastic stress], Laplace transform in
time, p in 1/s): with T = sigma*_rphi and the initial data V(r, 0+) = V0(r), V_t(r, 0) = 0,

    V' = V/r + T / (mu (1 - K*(p))),     T' = -2 T / r + rho (p^2 V - p V0),

V(b) = b theta*(p), V(b1) = 0.  Both the static (p-free, rho = 0) and the Laplace-domain
problems are solved as first-order systems by ``scipy.integrate.solve_bvp`` (complex for the
latter); the time domain by the fixed Talbot contour (J. Abate, P. P. Valko, Int. J. Numer.
Meth. Eng. 60 (2004) 979-993).  The Rabotnov relaxation function R(t) = E_gamma(-(t/tau)^gamma)
(relaxed ratio 0) has p L[R](p) = 1 - K*(p) = x / (1 + x), x = (tau p)^gamma (the Laplace
transform of the Mittag-Leffler function).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_bvp

__all__ = ["laplace_moment", "rabotnov_one_minus_K", "solve_static", "static_moment", "talbot"]


def shear_modulus(E: float, nu: float) -> float:
    return E / (2 * (1 + nu))


def _solve(b, b1, theta_b, ratio, inertia, V0, tol):
    """solve_bvp in x = r/b for z = (V/b, sigma_rphi/mu) (both O(theta)):

    z1' = z1/x + ratio z2,  z2' = -2 z2/x + inertia (z1 - V0/b),  z1(1) = theta_b,
    z1(b1/b) = 0, with ratio = mu/(mu (1 - K*)) and inertia = rho b^2 p^2/mu (0 if static).
    Complex coefficients are solved as the real system of (Re z, Im z).  Returns z(x) as a
    complex callable."""
    x1 = b1 / b
    ratio, inertia, theta_b = complex(ratio), complex(inertia), complex(theta_b)

    def rhs(x, y):
        z1, z2 = y[0] + 1j * y[2], y[1] + 1j * y[3]
        src = V0(b * x) / b if V0 is not None else 0.0
        d1 = z1 / x + ratio * z2
        d2 = -2 * z2 / x + inertia * (z1 - src)
        return np.vstack([d1.real, d2.real, d1.imag, d2.imag])

    def bc(ya, yb):
        return np.array([ya[0] - theta_b.real, ya[2] - theta_b.imag, yb[0], yb[2]])

    x = np.linspace(1.0, x1, 41)
    g1 = theta_b * (x1 - x) / (x1 - 1)
    g2 = -theta_b / (x1 - 1) * np.ones_like(x)
    y0 = np.vstack([g1.real, g2.real, g1.imag, g2.imag])
    sol = solve_bvp(rhs, bc, x, y0, tol=tol, max_nodes=200_000)
    if not sol.success:
        raise RuntimeError(sol.message)

    def z(xx):
        y = sol.sol(xx)
        return np.array([y[0] + 1j * y[2], y[1] + 1j * y[3]])

    return z


def solve_static(b, b1, theta, E, nu, tol=1e-10):
    """solve_bvp of the static torsion problem: z(x) = (V/b, sigma_rphi/mu) at x = r/b."""
    return _solve(b, b1, theta, 1.0, 0.0, None, tol)


def static_moment(b, b1, theta, E, nu) -> float:
    """M = 2 pi b^2 sigma_rphi(b) of the static problem, N m/m."""
    sol = solve_static(b, b1, theta, E, nu)
    return float(2 * math.pi * b**2 * shear_modulus(E, nu) * sol(1.0)[1].real)


def rabotnov_one_minus_K(p, gamma, tau):
    """1 - K*(p) = p L[R](p) of R(t) = E_gamma(-(t/tau)^gamma): x/(1 + x), x = (tau p)^gamma."""
    x = np.exp(gamma * (np.log(tau) + np.log(np.asarray(p, dtype=complex))))
    return x / (1 + x)


def laplace_moment(p, b, b1, E, nu, rho, theta_hat, theta0, one_minus_K, tol=1e-10) -> complex:
    """M*(p) = 2 pi b^2 sigma*_rphi(b, p) of the Laplace-domain problem with inertia.

    ``theta_hat``: theta*(p); ``theta0``: theta(0+) (the initial field is the static one).
    The equation of motion divided by mu (1 - K*): V0 enters as p V0 / p^2 relative to V."""
    mu = shear_modulus(E, nu)
    static = solve_static(b, b1, theta0, E, nu, tol=tol) if theta0 else None

    def V0(r):  # p V0 = p^2 (V0 / p): the source term of z1 - V0/(b p)
        return b * static(r / b)[0].real / p if static is not None else 0.0 * r

    sol = _solve(b, b1, theta_hat, 1.0 / one_minus_K, rho * b**2 * p**2 / mu, V0, tol)
    return complex(2 * math.pi * b**2 * mu * sol(1.0)[1])


def talbot(F, t: float, M: int = 24) -> float:
    """f(t) from F(p) on the fixed Talbot contour (Abate and Valko 2004), M nodes."""
    r = 2 * M / (5 * t)
    total = 0.5 * (F(r) * np.exp(r * t)).real
    for k in range(1, M):
        th = k * math.pi / M
        cot = math.cos(th) / math.sin(th)
        s = r * th * (cot + 1j)
        sigma = th + (th * cot - 1) * cot
        total += (np.exp(t * s) * F(s) * (1 + 1j * sigma)).real
    return float(r / M * total)
