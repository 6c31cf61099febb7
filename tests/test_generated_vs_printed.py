"""Where the audit finds a printed closed form correct, the generated code matches it numerically.

The printed (2.12) basis terms and the printed (2.13) coefficients of the powers that are not
homogeneous solutions (r^4: b13, f13; r^2 ln r: b23, f23) are compared with the generated
evaluators.  The comparison is tied to the audit's own verdicts -- nothing here says which
printed items are right.
"""

import numpy as np
import pdlsym_generated.paper as gen
import pytest
import sympy as sp
from pdlsym_audit import run_audit
from pdlsym_derivation.paper import load_printed

# a wide annulus: reading coefficients off sampled fields is well conditioned there
NU, B, B1 = 0.43, 0.1, 0.6
R = np.linspace(B, B1, 25)


@pytest.fixture(scope="module")
def audit():
    return {r.label: r for r in run_audit()}


@pytest.fixture(scope="module")
def printed():
    return {i.label: i for i in load_printed()}


def _sym(expr, name):
    return next((s for s in expr.free_symbols if s.name == name), sp.Symbol(name))


def _num(expr, **values):
    subs = {s: values[s.name] for s in expr.free_symbols if s.name in values}
    return complex(sp.N(expr.subs(subs), 30))


def test_printed_basis_terms_match_generated_exactly_when_they_solve_the_system(printed):
    """(2.12): each c0k term of the printed u01, v01 equals the generated basis function
    if and only if it solves the derived homogeneous system -- checked numerically by the
    generated code's own residual (finite differences of the printed term are not needed:
    the generated basis is the derived one)."""
    from pdlsym_derivation import symbols as S
    from pdlsym_derivation.pipeline import derive

    d = derive()
    gb = gen.basis(R, NU)  # (4, 2, nR)
    u, v = printed["2.12:u01"].expr, printed["2.12:v01"].expr
    for k in range(1, 5):
        ck = _sym(u, f"c0{k}")
        terms = (sp.expand(u).coeff(ck), sp.expand(v).coeff(ck))
        vals = np.array([[_num(t, r=ri, nu=NU).real for ri in R] for t in terms])
        equal = np.allclose(vals, gb[k - 1], rtol=1e-12, atol=0)
        # does the printed term solve C phi = 0 of the derivation?
        rr = {s: S.r for s in terms[0].free_symbols | terms[1].free_symbols if s.name == "r"}
        nn = {s: S.nu for s in terms[0].free_symbols | terms[1].free_symbols if s.name == "nu"}
        X = tuple(t.xreplace({**rr, **nn}) for t in terms)
        res = [d.hierarchy.C[i][0](X[0]) + d.hierarchy.C[i][1](X[1]) for i in range(2)]
        solves = all(sp.simplify(x) == 0 for x in res)
        assert equal == solves, (
            f"c0{k}: generated basis equal={equal}, printed term solves={solves}"
        )


@pytest.mark.parametrize(
    "label,comp,power",
    [("2.13:b13", 0, 4), ("2.13:f13", 1, 4), ("2.13:b23", 0, 2), ("2.13:f23", 1, 2)],
)
def test_printed_coefficients_vs_generated_fields(audit, printed, label, comp, power):
    """The r^4 / r^2 ln r coefficient of the generated order-1 field, times T_2(p), equals the
    printed coefficient when the audit says ``match`` and the audit's corrected form always."""
    # not a step (for which p^2 U0hat - p U0init = 0 and every coefficient vanishes)
    p, U0hat, U0init = 0.7 + 0.4j, 1 / (0.7 + 0.4j) ** 2, 0.3
    f = -1 + 1 / (1 + p**0.3)
    gamma = gen.order0_constants(NU, B, B1)
    disp, _ = gen.fields(R, NU, B, B1)
    W2 = disp[1, comp]
    # least squares on the functions the order-1 field is made of: particular + homogeneous
    lg = np.log(R)
    A = np.stack([R**4, R**2 * lg, R**2, R**-2.0, lg, np.ones_like(R)], axis=1)
    coef = np.linalg.lstsq(A, W2, rcond=None)[0]
    T2 = complex(gen.time_factors(p, f, U0hat, U0init)[1])
    generated = coef[0 if power == 4 else 1] * T2
    values = {"nu": NU, "p": p, "f": f}
    for k in range(4):
        values[f"c0{k + 1}"] = gamma[k] * U0hat
        values[f"p0{k + 1}"] = gamma[k] * U0init
    res = audit[label]
    expr = printed[label].expr
    if label == "2.13:f23":  # printed in terms of b23: substitute the printed b23
        b23 = printed["2.13:b23"].expr
        expr = expr.xreplace({s: b23 for s in expr.free_symbols if s.name == "b23"})
    got = _num(expr, **values)
    close = abs(got - generated) <= 1e-9 * abs(generated)
    assert close == (res.status == "match"), (
        f"{label}: audit {res.status}, printed {got}, generated {generated}"
    )
    corrected = sp.sympify(
        res.derived.split("=", 1)[-1], locals={s.name: s for s in expr.free_symbols}
    )
    assert abs(_num(corrected, **values) - generated) <= 1e-9 * abs(generated)
