"""Substitution checks of the rotation spec's derivation (harmonic 0, torsion), symbolic.

Every derived field is put back into the equation it claims to solve and must leave residual 0
exactly: the textbook torsion equilibrium d sigma_rphi/dr + 2 sigma_rphi/r = 0 with
sigma_rphi = mu (v' - v/r) (written here, not imported), the hierarchy C W_1 = 0,
C W_2 = W_1, the boundary data (u1, v1) = (0, 1) at b per unit b theta and 0 at b1, the
Laplace system (2.8) to the order of the expansion, and Hooke's law of the stresses.
"""

from __future__ import annotations

import pytest
import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.pipeline import derive, residual
from pdlsym_derivation.spec import SPEC_DIR, Spec

pytestmark = pytest.mark.slow
r, nu = S.r, S.nu


@pytest.fixture(scope="module")
def d():
    return derive(Spec.from_file(SPEC_DIR / "rotation.toml"))


def _zero(e) -> bool:
    return sp.simplify(sp.together(sp.expand(e))) == 0


def test_spec_is_the_rotation(d):
    assert d.spec.motion == "rotation" and d.spec.harmonic == 0
    assert d.homogeneous.roots == {1: 2, -1: 2}
    assert {(bf.exponent, bf.log_power) for bf in d.homogeneous.basis} == {(1, 0), (-1, 0)}


def test_fields_satisfy_the_hierarchy_and_the_boundary_data(d):
    vals = d.constant_values()
    fields = [(f.u.xreplace(vals), f.v.xreplace(vals)) for f in d.fields]
    prev = (0, 0)
    for k, (U, V) in enumerate(fields, start=1):
        assert all(_zero(x) for x in residual(d, (U, V), prev)), f"C W_{k} != W_{k - 1}"
        data = (0, 1) if k == 1 else (0, 0)  # per unit b theta; zero data beyond order 0
        assert _zero(U) and _zero(V.subs(r, S.b) - data[1]) and _zero(V.subs(r, S.b1))
        prev = (U, V)


def test_W1_is_the_textbook_torsion_field(d):
    V = d.fields[0].v.xreplace(d.constant_values())
    mu = S.E0 / (2 * (1 + nu))
    tau = mu * (sp.diff(V, r) - V / r)
    assert _zero(sp.diff(tau, r) + 2 * tau / r)  # equilibrium of a torsion field
    assert _zero(V - S.b * (S.b1**2 - r**2) / (r * (S.b1**2 - S.b**2)))


def test_stresses_are_hookes_law_of_the_fields(d):
    vals = d.constant_values()
    for f in d.fields:
        V = f.v.xreplace(vals)
        mu = 1 / (2 * (1 + nu))  # per unit E0
        assert _zero(f.stress["rp"].xreplace(vals) - mu * (sp.diff(V, r) - V / r))
        for key in ("rr", "pp", "zz"):
            assert _zero(f.stress[key].xreplace(vals)), key


def test_displacement_hat_solves_the_laplace_system_to_the_order(d):
    """(2.8) with U = 0, V = displacement_hat and the initial data v2 = U0init W_1: the
    residual is O(eps^orders) (the first neglected term)."""
    _, V = d.displacement_hat()
    v2 = S.U0init * d.fields[0].v.xreplace(d.constant_values())
    eq = d.laplace.equations[1]
    res = eq.subs({S.V(r): V, S.U(r): 0, S.v2(r): v2, S.u2(r): 0}).doit()
    lead = sp.expand(sp.simplify(res)).coeff(S.eps, 0)
    first = sp.expand(sp.simplify(res)).coeff(S.eps, 1)
    assert _zero(lead) and _zero(first)


def test_particular_solution_of_2_13(d):
    general = d.general
    init = tuple(g.subs({S.c(0, k): S.pconst(k) for k in range(1, 5)}) for g in general)
    forcing = tuple(-(S.p**2 * general[i] - S.p * init[i]) / S.f for i in range(2))
    assert all(_zero(x) for x in residual(d, d.particular2, forcing))
