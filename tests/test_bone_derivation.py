"""Substitution checks of the two-layer derivation (spec ``bone``) and the generated module
against an mpmath evaluation of the same symbolic solution.  Symbolic, hence slow.

Residuals are exact: the parameters are rationals, and log b, log b1, log b2, log r are
independent symbols (the derivation never uses a relation between them), so every residual
is a rational function that must cancel to 0.
"""

import mpmath
import numpy as np
import pdlsym_generated.bone as gen
import pytest
import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.bone import derive_bone
from pdlsym_derivation.linop import LinOp
from pdlsym_derivation.pipeline import derive
from pdlsym_derivation.spec import SPEC_DIR, Spec, SpecError
from pdlsym_derivation.stresses import stress_amplitudes

SPEC = Spec.from_file(SPEC_DIR / "bone.toml")
LOGS = {sp.log(x): sp.Symbol(f"L_{x}") for x in (S.b, S.b1, S.b2, S.r)}
POINT = {
    S.b: sp.Rational(1, 5),
    S.b1: sp.Rational(6, 25),
    S.b2: sp.Rational(2, 5),
    S.nu: sp.Rational(49, 100),
    S.nu_b: sp.Rational(3, 10),
    S.beta: sp.Rational(1, 7),
}


@pytest.fixture(scope="module")
def solved():
    B = derive_bone(SPEC)
    C = derive(SPEC).hierarchy.C
    fields = {}
    for layer in ("ligament", "bone"):
        fields[layer] = tuple(e.xreplace(LOGS).xreplace(POINT) for e in B.field(layer))
    return B, C, fields


def _exact_zero(e) -> bool:
    return sp.cancel(sp.together(sp.expand(e))) == 0


def _on(e, rad):
    """e at r = rad (rad one of b, b1, b2), log r becoming log rad."""
    return e.xreplace({LOGS[sp.log(S.r)]: LOGS[sp.log(rad)]}).xreplace({S.r: POINT[rad]})


def _operator(C, nu):
    return [
        [
            LinOp(op.variables, tuple((k, c.xreplace({S.nu: nu})) for k, c in op.coeffs))
            for op in row
        ]
        for row in C
    ]


def _plain_log(X):
    """Put log r back (for differentiation), keeping the other logs as symbols."""
    return tuple(e.xreplace({LOGS[sp.log(S.r)]: sp.log(S.r)}) for e in X)


def _tractions(X, nu):
    amp = stress_amplitudes(X[0], X[1], 1, "strain")
    return [amp[k].xreplace({S.nu: nu}).xreplace(LOGS) for k in ("rr", "rp")]


def test_equations_hold_in_both_layers(solved):
    B, C, fields = solved
    for layer, nu in (("ligament", POINT[S.nu]), ("bone", POINT[S.nu_b])):
        X = _plain_log(fields[layer])
        Cn = _operator(C, nu)
        for i in range(2):
            assert _exact_zero((Cn[i][0](X[0]) + Cn[i][1](X[1])).xreplace(LOGS)), (layer, i)


def test_root_interface_and_clamp_conditions(solved):
    B, C, fields = solved
    L, Bo = fields["ligament"], fields["bone"]
    assert _exact_zero(_on(L[0], S.b) - 1) and _exact_zero(_on(L[1], S.b) + 1)
    for i in range(2):
        assert _exact_zero(_on(L[i] - Bo[i], S.b1)), f"u/v continuity {i}"
        assert _exact_zero(_on(Bo[i], S.b2)), f"clamp {i}"
    tl = _tractions(_plain_log(L), POINT[S.nu])
    tb = _tractions(_plain_log(Bo), POINT[S.nu_b])
    for i in range(2):
        assert _exact_zero(_on(POINT[S.beta] * tl[i] - tb[i], S.b1)), f"traction {i}"


def test_orders_above_one_are_refused_with_the_reason():
    with pytest.raises(SpecError, match="orders=2 is out of range for outer='bone'.*inertia"):
        Spec(name="x", orders=2, outer="bone")
    with pytest.raises(SpecError, match="outer='soft' is invalid"):
        Spec(name="x", outer="soft")


def test_generated_fields_against_mpmath_of_the_symbolic_solution():
    """The generated closed form against the derivation's constants evaluated at 40 digits,
    over b1/b = 1.001..5, nu up to 0.499, E_bone/E0 = 1..1e9.  Measured worst relative error
    (stress normwise over r, displacement normwise): asserted below with the digits lost."""
    B = derive_bone(SPEC)
    args = (S.r, S.nu, S.b, S.b1, S.beta, S.nu_b, S.b2)
    exprs = []
    for layer in ("ligament", "bone"):
        u, v = B.field(layer)
        amp = stress_amplitudes(u, v, 1, "strain")
        if layer == "bone":  # the bone's stress per unit ligament modulus: over beta
            amp = {k: e.xreplace({S.nu: S.nu_b}) / S.beta for k, e in amp.items()}
        exprs.append([u, v] + [amp[k] for k in ("rr", "pp", "rp", "zz")])
    fns = [sp.lambdify(args, e, "mpmath") for e in exprs]
    worst_s = worst_u = 0.0
    b = 0.21
    for thin in (1.001, 1.01, 1.08, 2.0, 5.0):
        b1 = b * thin
        b2 = b1 + 0.15
        for nu in (0.3, 0.45, 0.49, 0.499):
            for q in (1.0, 1e3, 1e6, 1e9):
                beta = 1 / q
                r = np.concatenate([np.linspace(b, b1, 5), np.linspace(b1, b2, 4)[1:]])
                W, Sg = gen.fields(r, nu, b, b1, beta, 0.3, b2)
                with mpmath.workdps(40):
                    ref = np.array(
                        [
                            [
                                float(x)
                                for x in fns[0 if x <= b1 else 1](x, nu, b, b1, beta, 0.3, b2)
                            ]
                            for x in r
                        ]
                    )
                worst_u = max(worst_u, np.abs(W[0].T - ref[:, :2]).max() / np.abs(ref[:, :2]).max())
                worst_s = max(
                    worst_s, np.abs(Sg[0].T - ref[:, 2:]).max() / np.abs(ref[:, 2:]).max()
                )
    print(f"bone fields vs mpmath: stress {worst_s:.2e}, displacement {worst_u:.2e}")
    assert worst_s <= 1e-9
    assert worst_u <= 1e-5
