"""The NumPy printer: printed code evaluates to the expression, for random expressions."""

import math

import numpy as np
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from pdlsym_derivation.printer import cse_block, print_expr

r, nu, b = sp.symbols("r nu b", positive=True)
LEAVES = [r, nu, b, sp.Integer(3), sp.Rational(1, 3), sp.Float(0.1)]


def exprs():
    leaf = st.sampled_from(LEAVES)

    def extend(children):
        return st.one_of(
            st.tuples(children, children).map(lambda ab: ab[0] + ab[1]),
            st.tuples(children, children).map(lambda ab: ab[0] * ab[1]),
            st.tuples(children, children).map(lambda ab: ab[0] / (ab[1] + 2)),
            st.tuples(children, st.integers(-4, 4)).map(lambda ae: ae[0] ** ae[1]),
            children.map(lambda a: sp.log(a + 1)),
        )

    return st.recursive(leaf, extend, max_leaves=8)


def _eval(code: str, env: dict) -> float:
    return float(eval(code, {"np": np}, dict(env)))  # noqa: S307 -- our own printed code


# derandomized: the same 200 examples every run (a CI run never meets a new ill-conditioned one)
@settings(max_examples=200, deadline=None, derandomize=True)
@given(exprs())
def test_printed_code_evaluates_to_the_expression(e):
    env = {"r": 0.37, "nu": 0.29, "b": 1.7}
    want = complex(e.subs({r: env["r"], nu: env["nu"], b: env["b"]}).evalf(30))
    if not math.isfinite(abs(want)) or want.imag != 0:
        return
    got = _eval(print_expr(e), env)
    assert math.isclose(got, want.real, rel_tol=1e-12, abs_tol=1e-12)


def test_floats_round_trip():
    x = sp.Float(0.1) * r
    assert "0.1" in print_expr(x) and eval(print_expr(sp.Float(2.0) / 3), {"np": np}) == 2.0 / 3


def test_cse_is_deterministic_and_correct():
    es = [(r + nu) ** 2 / (r + nu + 1), sp.log(r + nu) * (r + nu) ** 2]
    a = cse_block(["y0", "y1"], es, "_x")
    assert a == cse_block(["y0", "y1"], es, "_x")
    env = {"r": 0.3, "nu": 0.2, "b": 1.0, "np": np}
    for target, code in a:
        env[target] = eval(code, {"np": np}, env)  # noqa: S307
    for name, e in zip(["y0", "y1"], es, strict=True):
        assert math.isclose(env[name], float(e.subs({r: 0.3, nu: 0.2})), rel_tol=1e-14)


def test_log_of_a_rational_near_one_keeps_its_digits():
    # np.log(6562/6561) would round the ratio first: 7e-13 relative, 3e-12 in the 4th power
    e = sp.log(sp.Rational(6562, 6561)) ** -4
    got = eval(print_expr(e), {"np": np})  # noqa: S307 -- our own printed code
    assert math.isclose(got, float(e.evalf(30)), rel_tol=4e-16)
    assert print_expr(sp.log(r + 1)) == "np.log(r + 1)"
