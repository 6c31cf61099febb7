"""Step 8: stresses in the Laplace domain.

By (2.1) the stress is Hooke's law applied to the strains of H[u]; in the Laplace domain
H -> (1 - K*) = -f, so sigma_hat = -f E0 s[X_hat] with s the dimensionless elastic stress of the
displacement amplitudes (strains are scale-free: e_rr = du_r/dr0 = du/dr).  For the harmonic n,
sigma_rr, sigma_phiphi, sigma_zz carry cos(n phi) and sigma_rphi carries sin(n phi); for n = 0 (torsion) all factors are 1.
"""

from __future__ import annotations

import sympy as sp

from . import symbols as S
from .motion import angular_factors, hooke, strains

COMPONENTS = ("rr", "pp", "rp", "zz")


def stress_amplitudes(Uf: sp.Expr, Vf: sp.Expr, n: int, plane: str) -> dict[str, sp.Expr]:
    """Amplitudes s_ij(r) / E0 of the elastic stress of u = U cos(n phi), v = V sin(n phi)."""
    au, av = angular_factors(n)
    ur = Uf * au
    up = Vf * av
    sig = hooke(strains(ur, up, S.r), plane)
    ang = {"rr": au, "pp": au, "zz": au, "rp": av}
    # Read the amplitude off where the angular factor is 1, then check the separation at a
    # second angle (cheaper than simplifying the quotient, which is large for higher orders).
    # xreplace, not subs, where no derivative of an undefined function is present: the same
    # exact values without subs' pattern matching over every node (15x faster on the fields
    # of three orders).
    at = {"cos": sp.Integer(0), "sin": sp.pi / (2 * n) if n else sp.Integer(0)}
    probe = sp.Rational(3, 7)
    out = {}
    for key in COMPONENTS:
        kind = "sin" if key == "rp" else "cos"
        amp = sp.expand(sig[key].xreplace({S.phi: at[kind]}) / S.E0)
        gap = (sig[key] / S.E0 - amp * ang[key]).xreplace({S.phi: probe})
        free = sorted(gap.free_symbols, key=str)
        point = {s_: sp.Rational(17 + 3 * i, 97 + 5 * i) for i, s_ in enumerate(free)}
        at_point = gap.subs(point) if gap.has(sp.Derivative) else gap.xreplace(point)
        if abs(sp.N(at_point, 30)) > 1e-20:
            raise AssertionError(f"stress {key} does not separate")
        out[key] = amp
    return out
