"""The transcription of the paper's printed formulas (src/pdlsym/data/printed.toml)."""

from __future__ import annotations

import math
import textwrap
import tomllib

import pytest
import sympy as sp
from pdlsym_derivation.paper import (
    DEFAULT_PATH,
    EQUATION_KINDS,
    KINDS,
    VOCAB,
    VOCAB_FUNCTIONS,
    VOCAB_SYMBOLS,
    PrintedItem,
    PrintedParseError,
    load_printed,
    parse_printed_expr,
)
from sympy.core.function import AppliedUndef

REQUIRED_LABELS = (
    ["2.1:srr", "2.1:srp", "2.1:spp", "2.2:err", "2.2:epp", "2.2:erp", "2.3:r", "2.3:phi"]
    + ["2.4:a11", "2.4:a12", "2.4:a21", "2.4:a22", "2.4:eps", "2.4:eq1", "2.4:eq2", "2.5"]
    + ["2.6:A11", "2.6:A12", "2.6:A21", "2.6:A22"]
    + [f"2.8:B1{k}" for k in range(6)]
    + [f"2.8:B2{k}" for k in range(6)]
    + ["2.8:f", "2.8:eq1", "2.8:eq2", "2.9:u", "2.9:v", "2.10:eq1", "2.10:eq2"]
    + ["2.11:eq1", "2.11:eq2", "2.11:C11", "2.11:C12", "2.11:C21", "2.11:C22"]
    + ["2.12:u01", "2.12:v01", "2.13:u02", "2.13:v02"]
    + ["2.13:b13", "2.13:f13", "2.13:b33", "2.13:f33", "2.13:b23", "2.13:f23", "2.13:b43"]
    + ["2.13:f43", "2.14:1", "2.14:2", "2.14:3", "2.14:4", "rabotnov", "rabotnov:laplace"]
    + ["eps", "u0:1N", "u0:5N", "fig4:diff_nu0.49", "fig4:diff_nu0.45", "fig4:diff_nu0.30"]
    + ["relax_hours"]
)

#: label -> (value, unit) of quoted numbers, SI
NUMBERS = {
    "eps": (6.06e-16, "1"),
    "u0:1N": (18.15e-6, "1"),
    "u0:5N": (90.75e-6, "1"),
    "fig4:diff_nu0.49": (0.7, "%"),
    "fig4:diff_nu0.45": (3.1, "%"),
    "fig4:diff_nu0.30": (9.5, "%"),
    "relax_hours": (5 * 3600.0, "s"),
    "gamma": (0.3, "1"),
    "tau_eps": (550.0, "s"),
    "E0": (680e3, "Pa"),
    "nu": (0.49, "1"),
    "h": (13.0e-3, "m"),
    "thickness": (0.229e-3, "m"),
    "crest_radius": (3.9e-3, "m"),
    "rho": (1060.0, "kg/m^3"),
    "t0": (3600.0, "s"),
    "t1": (0.25 * 3600, "s"),
    "t2": (3600.0, "s"),
    "t3": (2 * 3600.0, "s"),
    "t4": (5 * 3600.0, "s"),
}

V = VOCAB


@pytest.fixture(scope="module")
def items() -> list[PrintedItem]:
    return load_printed()


@pytest.fixture(scope="module")
def by_label(items) -> dict[str, PrintedItem]:
    return {item.label: item for item in items}


def _write(tmp_path, body: str):
    path = tmp_path / "printed.toml"
    path.write_text(textwrap.dedent(body), encoding="utf-8")
    return path


GOOD_ITEM = """
[[item]]
label = "ok"
kind = "expression"
expr = "r*nu"
printed = "r\\\\nu"
page_context = "test"
"""


# --------------------------------------------------------------------------- the data file
def test_default_path_is_packaged_file():
    assert DEFAULT_PATH.name == "printed.toml"
    assert DEFAULT_PATH.is_file()


def test_every_entry_parses(items):
    assert len(items) >= len(REQUIRED_LABELS)
    for item in items:
        assert item.kind in KINDS
        assert item.printed.strip() and item.page_context.strip()
        if item.kind == "number":
            assert isinstance(item.value, float) and math.isfinite(item.value)
            assert item.unit and item.conditions
        elif item.kind in EQUATION_KINDS:
            assert isinstance(item.lhs, sp.Expr) and isinstance(item.rhs, sp.Expr)
            assert isinstance(item.equation, sp.Eq)
        elif item.status_hint == "not-printed":
            assert item.expr is None
        else:
            assert isinstance(item.expr, sp.Expr), item.label


def test_labels_unique_in_raw_file():
    with open(DEFAULT_PATH, "rb") as fh:
        labels = [t["label"] for t in tomllib.load(fh)["item"]]
    assert len(labels) == len(set(labels)), sorted({x for x in labels if labels.count(x) > 1})


def test_required_labels_present(by_label):
    missing = [label for label in REQUIRED_LABELS if label not in by_label]
    assert not missing
    assert any(label.startswith("2.7:") for label in by_label)


def test_symbols_and_functions_in_vocab(items):
    allowed_symbols = set(VOCAB_SYMBOLS.values())
    allowed_functions = set(VOCAB_FUNCTIONS.values())
    for item in items:
        for e in (item.expr, item.lhs, item.rhs):
            if e is None:
                continue
            assert e.free_symbols <= allowed_symbols, item.label
            assert e.atoms(sp.Symbol) <= allowed_symbols, item.label  # bound ones too
            assert {a.func for a in e.atoms(AppliedUndef)} <= allowed_functions, item.label


def test_operators_act_on_w(items):
    w = V["w"]
    for item in items:
        if item.kind == "operator":
            calls = [a for a in item.expr.atoms(AppliedUndef) if a.func == w]
            assert calls, item.label
            expected = (V["r"], V["phi"]) if item.label.startswith("2.4:") else (V["r"],)
            assert {c.args for c in calls} == {expected}, item.label


def test_quoted_numbers(by_label):
    for label, (value, unit) in NUMBERS.items():
        item = by_label[label]
        assert item.kind == "number"
        assert item.unit == unit, label
        assert item.value == pytest.approx(value, rel=1e-12), label


def test_rabotnov_laplace_not_printed(by_label):
    item = by_label["rabotnov:laplace"]
    assert item.status_hint == "not-printed"
    assert item.expr is None and item.raw_expr == ""


def test_rabotnov_as_printed(by_label):
    t, g, te, n = V["t"], V["gamma"], V["tau_eps"], V["n"]
    expected = (
        t ** (g - 1)
        / te**g
        * sp.Sum((-1) ** n * (t / te) ** (g * n) / sp.gamma(g * (n + 1)), (n, 0, sp.oo))
    )
    assert by_label["rabotnov"].expr == expected


# ------------------------------------------- misprints must stay as printed (no "corrections")
def test_misprints_kept(by_label):
    r, b, nu, c02, p = V["r"], V["b"], V["nu"], V["c02"], V["p"]
    u1, v1, e_pp, K = V["u1"], V["v1"], V["e_pp"], V["K"]
    # (2.14): fourth condition printed at b, not b1
    assert by_label["2.14:4"].lhs == v1(b, 0)
    # (2.12): c02/r
    assert sp.simplify(by_label["2.12:u01"].expr.coeff(c02) - 1 / r) == 0
    # (2.8): B10 is a factor containing u1(r)
    assert by_label["2.8:B10"].expr == -p * V["eps"] * u1(r)
    assert u1(r) in by_label["2.8:eq1"].lhs.atoms(AppliedUndef)
    # (2.1): integrand has t, not the dummy
    s, t, r0, phi = V["s"], V["t"], V["r0"], V["phi"]
    integral = sp.Integral(K(t - s) * e_pp(r0, phi, t), (s, 0, t))
    assert integral in by_label["2.1:srr"].rhs.atoms(sp.Integral)
    # (2.13): b23 has (c03 - p03), not (p*c03 - p03)
    rest = sp.cancel(by_label["2.13:b23"].expr / (V["c03"] - V["p03"]))
    assert not rest.free_symbols & {V["c03"], V["p03"]}
    # (2.2): d/dr of u_r(r0, ...)
    assert by_label["2.2:err"].rhs == sp.Derivative(V["u_r"](r0, phi, t), r)
    assert nu in by_label["2.4:eps"].rhs.free_symbols


# --------------------------------------------------------------------------- the parser
def test_unparsable_entry_names_label(tmp_path):
    path = _write(
        tmp_path,
        GOOD_ITEM
        + """
        [[item]]
        label = "2.99:broken"
        kind = "expression"
        expr = "r*(1 - nu"
        printed = "x"
        page_context = "test"
        """,
    )
    with pytest.raises(PrintedParseError) as info:
        load_printed(path)
    assert info.value.label == "2.99:broken"
    assert "2.99:broken" in str(info.value)
    assert "r*(1 - nu" in str(info.value)


def test_implicit_multiplication_is_an_error():
    with pytest.raises(PrintedParseError):
        parse_printed_expr("2r", "x")


@pytest.mark.parametrize(
    "bad",
    [
        "nuu*r",  # misspelled symbol
        "epsilon*r",  # right name of the eps symbol, but not a VOCAB key (no assumptions)
        "lambda_*r",
        "sqr(r)",  # unknown function
        "U2(r)",
        "gamma(r)",  # gamma is a symbol; the Gamma function is Gamma
    ],
)
def test_unknown_names_rejected(bad):
    with pytest.raises(PrintedParseError) as info:
        parse_printed_expr(bad, "lbl")
    assert info.value.label == "lbl"


def test_unknown_symbol_in_file_rejected(tmp_path):
    path = _write(
        tmp_path,
        """
        [[item]]
        label = "2.99:typo"
        kind = "equation"
        lhs = "u1(b, 0)"
        rhs = "u00"
        printed = "x"
        page_context = "test"
        """,
    )
    with pytest.raises(PrintedParseError, match="u00") as info:
        load_printed(path)
    assert info.value.label == "2.99:typo"


def test_vocab_names_resolve_to_vocab_objects():
    e = parse_printed_expr("lam + eps + Gamma(gamma) + log(r) + Kstar", "x")
    assert e == V["lam"] + V["eps"] + sp.gamma(V["gamma"]) + sp.log(V["r"]) + V["Kstar"]
    assert V["eps"].is_positive and V["r"].is_positive and V["nu"].is_real
    assert V["p"].is_positive is None and V["f"].is_real is None
    for name in ("Integral", "Sum", "Derivative", "diff", "exp", "oo", "cos", "sin", "pi", "Eq"):
        assert name in V


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        (GOOD_ITEM + GOOD_ITEM, "duplicate"),
        (GOOD_ITEM.replace('"expression"', '"formula"'), "unknown kind"),
        (GOOD_ITEM.replace('expr = "r*nu"\n', ""), "expr"),
        (GOOD_ITEM.replace('page_context = "test"\n', ""), "page_context"),
        (GOOD_ITEM.replace('expr = "r*nu"', 'expr = "r*nu"\nexpression = "r"'), "unexpected"),
        (
            GOOD_ITEM.replace('"expression"', '"number"').replace('expr = "r*nu"', 'unit = "1"'),
            "value",
        ),
        (GOOD_ITEM.replace('"expression"', '"equation"').replace("expr", "lhs"), "rhs"),
        (GOOD_ITEM.replace('"expression"', '"operator"'), "w("),
        (GOOD_ITEM.replace('"r*nu"', '""'), "empty"),
    ],
)
def test_malformed_entries_rejected(tmp_path, body, fragment):
    with pytest.raises(PrintedParseError) as info:
        load_printed(_write(tmp_path, body))
    assert info.value.label == "ok"
    assert fragment in str(info.value)


def test_good_minimal_file(tmp_path):
    (item,) = load_printed(_write(tmp_path, GOOD_ITEM))
    assert item.expr == V["r"] * V["nu"] and item.raw_expr == "r*nu"
