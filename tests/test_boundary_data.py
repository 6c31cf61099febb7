"""Boundary conditions as data (spec tables ``[boundary.inner]``, ``[boundary.outer]``).

Spec checks need no SymPy and run fast.  The derivations of the examples in
derivation/specs/examples/ are slow: each derived field is substituted back into the
hierarchy and into its boundary conditions at exact rational points (residual 0 to 60
digits), and its root stress is compared with the closed-form elastic annulus of
tests/independent/annulus.py solved with the same conditions.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath
import pytest
import sympy as sp
from pdlsym_derivation.spec import SPEC_DIR, BoundaryError, Spec, SpecError

EXAMPLES = SPEC_DIR / "examples"
FP_DIR = Path(__file__).parent / "fingerprints"
SLIDING = "inner: u_r = 1, u_phi = -1; outer: u_r = 0, t_rphi = 0"


def test_tables_become_one_canonical_text_and_round_trip():
    s = Spec.from_file(EXAMPLES / "sliding.toml")
    assert s.boundary == SLIDING and s.is_data
    swapped = {"outer": {"t_rphi": 0, "u_r": 0}, "inner": {"u_phi": -1, "u_r": 1}}
    assert Spec(name="sliding", boundary=swapped) == s  # order of keys and tables is free
    assert Spec(name="sliding", boundary=SLIDING) == s
    again = Spec.from_dict(
        __import__("tomllib").loads(s.to_toml()) | {"name": "sliding"}, source="round trip"
    )
    assert again == s and hash(again) == hash(s)
    assert not Spec().is_data and Spec().as_dict()["boundary"] == "rigid"


@pytest.mark.parametrize(
    ("tables", "match"),
    [
        ({"inner": {"u_r": 1, "u_phi": -1}}, "boundary.outer has 0 condition"),
        ({"inner": {"u_r": 1}, "outer": {"u_r": 0, "u_phi": 0}}, "boundary.inner has 1"),
        (
            {"inner": {"u_r": 1, "u_phi": -1, "t_rr": 0}, "outer": {"u_r": 0, "u_phi": 0}},
            "boundary.inner has 3",
        ),
        ({"inner": {"u_r": 1, "t_rr": 0}, "outer": {"u_r": 0, "u_phi": 0}}, "both radial"),
        ({"inner": {"u_r": 1, "u_phi": -1}, "outer": {"u_r": 0, "s_rp": 0}}, "outer.s_rp"),
        ({"inner": {"u_r": 1, "u_phi": "a"}, "outer": {"u_r": 0, "u_phi": 0}}, "inner.u_phi"),
        ({"root": {"u_r": 1, "u_phi": -1}, "outer": {"u_r": 0, "u_phi": 0}}, "boundary.root"),
    ],
)
def test_ill_posed_tables_are_refused_by_name(tables, match):
    with pytest.raises(BoundaryError, match=match):
        Spec(boundary=tables)


def test_boundary_data_and_the_bone_wall_are_refused_together():
    with pytest.raises(SpecError, match="outer='bone'"):
        Spec(boundary=SLIDING, outer="bone", orders=1)


# ----------------------------------------------------------------------------- derivations

#: exact rational points (nu, b, b1, r); nu near 1/2 as in the paper
POINTS = [
    (sp.Rational(49, 100), sp.Rational(1, 5), sp.Rational(6, 25), sp.Rational(11, 50)),
    (sp.Rational(3, 10), sp.Rational(3, 20), sp.Rational(1, 4), sp.Rational(1, 5)),
]


def _numbers(d, pt) -> dict:
    """The point's values of nu, b, b1, r and of every field constant, computed order by
    order from their derived expressions (nested, as defined), exact rationals -> 60 digits."""
    from pdlsym_derivation import symbols as S
    from pdlsym_derivation.pipeline import field_constants

    nu, b, b1, r = pt
    num = {S.nu: nu, S.b: b, S.b1: b1, S.r: r}
    for f in d.fields:
        for s_, c in zip(field_constants(f.order), f.constants, strict=True):
            num[s_] = sp.N(sp.sympify(c).xreplace(num), 60)
    return num


def _check_fields(d, conds):
    """Every W_k solves its hierarchy equation (C W_1 = 0, C W_k = W_(k-1)) and meets the
    conditions (data for W_1, zero beyond), at the exact points: the operators and conditions
    are applied to the fields symbolically (constants as symbols), then evaluated."""
    from pdlsym_derivation.boundary import condition_value
    from pdlsym_derivation.homogeneous import apply_C

    W = [(f.u, f.v) for f in d.fields]
    for pt in POINTS:
        num = _numbers(d, pt)

        def at(e, num=num):
            return abs(complex(sp.N(sp.sympify(e).xreplace(num), 50)))

        for k, X in enumerate(W):
            CX = apply_C(d.hierarchy.C, X)
            rhs = W[k - 1] if k else (0, 0)
            scale = max(at(X[0]), at(X[1]), 1.0)
            for i in range(2):
                res = at(CX[i] - rhs[i])
                assert res < 1e-40 * scale, f"C W_{k + 1} - W_{k}: residual {res} at {pt}"
            for c in conds:
                res = at(condition_value(X, c, d.n, d.spec.plane) - (c[2] if k == 0 else 0))
                assert res < 1e-40 * scale, f"W_{k + 1} at {c}: residual {res} at {pt}"


@pytest.mark.slow
@pytest.mark.parametrize(
    "example", ["sliding", pytest.param("root_traction", marks=pytest.mark.long)]
)
def test_example_fields_solve_their_problem_and_match_the_closed_form(example):
    """The sliding interface and the prescribed root traction, from TOML only: substitution
    residuals 0, and sigma_rr(b)/E0 of W_1 equal to the independent closed form's."""
    from independent.annulus import solve_exact_conditions
    from pdlsym_derivation import symbols as S
    from pdlsym_derivation.boundary import conditions
    from pdlsym_derivation.pipeline import derive

    spec = Spec.from_file(EXAMPLES / f"{example}.toml")
    d = derive(spec)
    conds = conditions(spec.boundary)
    _check_fields(d, conds)
    for pt in POINTS:
        nu, b, b1, _ = pt
        num = _numbers(d, pt) | {S.r: b}
        got = sp.N(d.fields[0].stress["rr"].xreplace(num), 40)
        with mpmath.workdps(40):
            q = [mpmath.mpf(x.p) / x.q for x in (nu, b, b1)]
            ref = solve_exact_conditions(1, *q, conds).amplitudes(q[1])[0]
            err = abs(mpmath.mpf(str(got)) - ref) / abs(ref)
        assert err < 1e-25, (example, got, ref)


@pytest.mark.long  # derives the as-printed set written as data (~10 CPU-s)
def test_the_as_printed_set_written_as_data_is_the_built_in_as_printed_model():
    """Fingerprints of derivation/specs/examples/as_printed_data.toml equal the committed
    as_printed ones quantity by quantity: data and the named set are one mechanism."""
    from pdlsym_derivation import diff
    from pdlsym_derivation import fingerprints as F
    from pdlsym_derivation.pipeline import derive

    d = derive(Spec.from_file(EXAMPLES / "as_printed_data.toml"))
    cmp = diff.compare(json.loads((FP_DIR / "as_printed.json").read_text()), F.compute(d))
    assert cmp.names("changed") == [] and not cmp.names("added") and not cmp.names("removed")


@pytest.mark.long
def test_a_free_annulus_is_refused_as_singular():
    """Tractions at both surfaces leave the rigid translation free: refused, naming the set."""
    from pdlsym_derivation.pipeline import derive

    free = {"inner": {"t_rr": 1, "t_rphi": -1}, "outer": {"t_rr": 0, "t_rphi": 0}}
    with pytest.raises(BoundaryError, match="singular.*rigid-body"):
        derive(Spec(name="free", boundary=free, orders=1))


# ----------------------------------------------------------------------------- the audit


@pytest.mark.long  # an audit of each data spec (~10-15 CPU-s each)
@pytest.mark.parametrize(
    ("example", "tractions"),
    [("sliding", {"boundary.outer.t_rphi = 0"}), ("root_traction", None)],
)
def test_the_audit_of_a_data_spec_pairs_displacements_and_names_tractions(example, tractions):
    """(2.14) prints four displacement conditions.  The audit pairs the spec's displacement
    conditions with them (the same pairing as for the named sets: a printed condition equal to
    a derived one is a match) and gives each printed condition left over "no printed
    counterpart", naming the traction the spec prescribes in its place."""
    from pdlsym_audit import run_audit
    from pdlsym_derivation.boundary import conditions
    from pdlsym_derivation.paper import load_printed
    from pdlsym_derivation.pipeline import derive

    from pdlsym.verdicts import MATCH, NOT_CHECKED

    spec = Spec.from_file(EXAMPLES / f"{example}.toml")
    conds = conditions(spec.boundary)
    want = {f"boundary.{s_}.{q} = {v}" for s_, q, v in conds if q.startswith("t_")}
    if tractions is not None:
        assert want == tractions
    items = [it for it in load_printed() if it.label.startswith("2.14:")]
    res = {r.label: r for r in run_audit(items, derive(spec), use_cache=False)}
    left = [r for r in res.values() if "no printed counterpart" in r.note]
    assert len(left) == len(want)  # one printed condition per traction, no more
    assert {r.status for r in left} == {NOT_CHECKED}
    assert {next(t for t in want if t in r.note) for r in left} == want
    assert not any("could not be compared" in r.note for r in res.values())
    # a printed condition the spec shares is judged as for the paper's model: u1(b1) = 0
    printed = {lab: it for lab, it in ((it.label, it) for it in items)}
    shared = [lab for lab, it in printed.items() if str(it.lhs) == "u1(b1, 0)"]
    assert shared and all(res[lab].status == MATCH for lab in shared)
