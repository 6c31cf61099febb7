"""The audit of the printed formulas (package pdlsym_audit, audit/) and its CLI (pdlsym.cli.audit).

No verdict is typed in here: the expectations are built from the derivation itself.
(1) A corrected transcription -- every printed formula replaced by the derived form, every
number by its recomputed value -- must give ``match`` for every checkable item.
(2) A fresh error in one entry of that corrected transcription must make exactly that entry a
mismatch.  (3) The CLI's JSON, exit codes and error messages.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pdlsym_audit as audit
import pytest
import sympy as sp
from pdlsym_derivation.paper import VOCAB, PrintedItem, load_printed, parse_printed_expr
from pdlsym_derivation.pipeline import derive
from pdlsym_derivation.spec import Spec

from pdlsym.cli import audit as audit_cli

w, r, phi = VOCAB["w"], VOCAB["r"], VOCAB["phi"]


@pytest.fixture(scope="session")
def derivation():
    return derive(Spec())


@pytest.fixture(scope="session")
def printed() -> list[PrintedItem]:
    return load_printed()


@pytest.fixture(scope="session")
def real(printed, derivation) -> list[audit.AuditResult]:
    return audit.run_audit(printed, derivation)


def _from_derivation(item: PrintedItem, d) -> PrintedItem | None:
    """The corrected entry built straight from the derivation objects, where one maps."""
    lab = item.label
    fam = {
        "2.4:a": (d.motion.a, (r, phi)),
        "2.6:A": (d.separated.A, (r,)),
        "2.11:C": (d.hierarchy.C, (r,)),
    }
    for prefix, (ops, args) in fam.items():
        if lab.startswith(prefix):
            i, j = int(lab[-2]) - 1, int(lab[-1]) - 1
            return dataclasses.replace(item, expr=ops[i][j](w(*args)))
    if lab.startswith("2.8:B"):
        return dataclasses.replace(item, expr=d.laplace.B[int(lab[5]) - 1][int(lab[6])])
    if lab in ("2.12:u01", "2.12:v01"):
        return dataclasses.replace(item, expr=d.general[lab.endswith("v01")])
    if lab.startswith(("2.10:eq", "2.11:eq", "2.8:eq")):
        row = int(lab[-1]) - 1
        lhs = (
            d.laplace.equations[row]
            if lab.startswith("2.8")
            else d.hierarchy.equations[0 if lab.startswith("2.10") else 1][row]
        )
        return dataclasses.replace(item, lhs=lhs, rhs=sp.Integer(0))
    return None


def _corrected(item: PrintedItem, result: audit.AuditResult, d) -> PrintedItem:
    direct = _from_derivation(item, d)
    if direct is not None:
        return direct
    form = result.derived_form
    if form is None:
        return item
    if item.kind == "number":
        return dataclasses.replace(item, value=float(form))
    if isinstance(form, tuple):
        return dataclasses.replace(item, lhs=form[0], rhs=form[1])
    return dataclasses.replace(item, expr=form)


@pytest.fixture(scope="session")
def corrected(printed, real, derivation) -> list[PrintedItem]:
    return [_corrected(it, res, derivation) for it, res in zip(printed, real, strict=True)]


@pytest.fixture(scope="session")
def corrected_results(corrected, derivation) -> list[audit.AuditResult]:
    return audit.run_audit(corrected, derivation)


# --------------------------------------------------------------------------------------------
# The real transcription
# --------------------------------------------------------------------------------------------
def test_one_result_per_item_with_known_status(printed, real):
    assert [r.label for r in real] == [it.label for it in printed]
    assert {r.status for r in real} <= set(audit.STATUSES)
    for r in real:
        assert r.note, r.label
        if r.status == "mismatch":
            assert r.derived and r.derived_latex, f"{r.label}: a mismatch needs the corrected form"


def test_derived_forms_are_valid_transcription_syntax(real):
    """A derived form can be pasted back into printed.toml: it parses to the same object."""
    for r in real:
        form = r.derived_form
        if form is None or isinstance(form, float):
            continue
        parts = form if isinstance(form, tuple) else (form,)
        for part in parts:
            back = parse_printed_expr(audit.to_vocab_source(part), r.label)
            assert back == part or sp.expand(back.doit() - part.doit()) == 0, r.label


def test_the_paper_has_mismatches_and_matches(real):
    statuses = {r.status for r in real}
    assert {"match", "mismatch", "not-checked"} <= statuses


# --------------------------------------------------------------------------------------------
# (1) corrected transcription -> match everywhere it can be checked
# --------------------------------------------------------------------------------------------
def test_corrected_transcription_matches(real, corrected_results):
    bad = [
        (c.label, c.status, c.note)
        for r, c in zip(real, corrected_results, strict=True)
        if r.status != "not-checked" and c.status != "match"
    ]
    assert not bad, bad
    # what could not be checked stays not checked (a reason, not an accident of the data)
    for r, c in zip(real, corrected_results, strict=True):
        if r.status == "not-checked":
            assert c.status == "not-checked", c.label


# --------------------------------------------------------------------------------------------
# (2) one fresh error -> exactly that entry is a mismatch
# --------------------------------------------------------------------------------------------
def _flip(expr: sp.Expr, containing=None) -> sp.Expr:
    """Flip the sign of one term (the first containing ``containing``)."""
    terms = list(sp.Add.make_args(expr))
    for k, term in enumerate(terms):
        if containing is None or term.has(containing):
            terms[k] = -term
            return sp.Add(*terms)
    raise AssertionError(f"no term with {containing} in {expr}")


def _three_to_five(expr: sp.Expr) -> sp.Expr:
    """Scale the expression by 5/3 (a coefficient 3 -> 5)."""
    return sp.Rational(5, 3) * expr


R4 = r**4
SAMPLES = {
    # operators
    "2.4:a11": lambda e: _flip(e, sp.Derivative),
    "2.6:A22": _three_to_five,
    "2.11:C12": lambda e: _flip(e, w(r)),
    # coefficients
    "2.8:B13": _three_to_five,
    "2.13:b13": _three_to_five,
    "2.13:f23": lambda e: -e,
    # solutions
    "2.12:u01": lambda e: _flip(e, VOCAB["c01"]),
    "2.13:u02": lambda e: _flip(e, R4),
}
EQUATION_SAMPLES = {
    # conditions (rhs) and equations (lhs)
    "2.14:1": ("rhs", lambda e: -e),
    "2.7:u1": ("rhs", _three_to_five),
    "2.10:eq1": ("lhs", lambda e: _flip(e, sp.Derivative)),
    "2.1:lam": ("rhs", _three_to_five),
}
NUMBER_SAMPLES = {"eps": 1.1, "fig4:diff_nu0.45": 0.8, "relax_hours": 1.1}


def _with_error(corrected, label):
    out = []
    for it in corrected:
        if it.label != label:
            out.append(it)
        elif label in SAMPLES:
            out.append(dataclasses.replace(it, expr=SAMPLES[label](it.expr)))
        elif label in EQUATION_SAMPLES:
            side, fn = EQUATION_SAMPLES[label]
            out.append(dataclasses.replace(it, **{side: fn(getattr(it, side))}))
        else:
            out.append(dataclasses.replace(it, value=it.value * NUMBER_SAMPLES[label]))
    return out


@pytest.mark.parametrize("label", [*SAMPLES, *EQUATION_SAMPLES, *NUMBER_SAMPLES])
def test_fresh_error_is_flagged_alone(label, corrected, corrected_results, derivation):
    broken = _with_error(corrected, label)
    assert sum(a != b for a, b in zip(broken, corrected, strict=True)) == 1
    results = audit.run_audit(broken, derivation)
    changed = {
        new.label: new.status
        for old, new in zip(corrected_results, results, strict=True)
        if old.status != new.status
    }
    assert changed == {label: "mismatch"}, changed


def test_error_in_a_free_coefficient_is_flagged_with_its_partner(
    corrected, corrected_results, derivation
):
    """b43 is free on the solution space of (2.11) (homogeneous r^2 part): a wrong b43 is only
    detectable together with f43, so both are flagged and nothing else changes."""
    broken = [
        dataclasses.replace(it, expr=_three_to_five(it.expr)) if it.label == "2.13:b43" else it
        for it in corrected
    ]
    results = audit.run_audit(broken, derivation)
    changed = {
        new.label
        for old, new in zip(corrected_results, results, strict=True)
        if old.status != new.status
    }
    assert "2.13:b43" in changed and changed <= {"2.13:b43", "2.13:f43", "2.13:u02", "2.13:v02"}


def test_unknown_label_is_an_input_error(printed, derivation):
    odd = dataclasses.replace(printed[0], label="2.99:nonsense")
    with pytest.raises(audit.AuditInputError) as exc:
        audit.run_audit([odd], derivation)
    assert exc.value.label == "2.99:nonsense"


# --------------------------------------------------------------------------------------------
# (3) CLI
# --------------------------------------------------------------------------------------------
def test_cli_json(real, capsys):
    assert audit_cli.main(["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert isinstance(data, list) and len(data) == len(real)
    for obj, res in zip(data, real, strict=True):
        assert set(obj) == {"label", "status", "printed", "derived", "note"}
        assert obj["label"] == res.label and obj["status"] == res.status


def test_cli_spec_paper_is_the_default_audit(real, capsys):
    assert audit_cli.main(["--spec", "paper", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [(o["label"], o["status"]) for o in data] == [(r.label, r.status) for r in real]


def test_cli_bad_spec_exits_2_with_one_line(capsys):
    assert audit_cli.main(["--spec", "no_such_spec"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--spec='no_such_spec'" in err and "paper" in err


@pytest.mark.long  # derives and audits the sliding interface (~15 CPU-s)
def test_cli_audits_a_data_spec(capsys):
    from pdlsym_derivation.spec import SPEC_DIR

    sliding = SPEC_DIR / "examples" / "sliding.toml"
    assert audit_cli.main(["--spec", str(sliding), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    notes = [o["note"] for o in data if "no printed counterpart" in o["note"]]
    assert notes and all("boundary.outer.t_rphi" in n for n in notes)


def test_cli_table_and_markdown(real, tmp_path, capsys):
    md = tmp_path / "report" / "audit.md"
    assert audit_cli.main(["--markdown", str(md)]) == 0
    table = capsys.readouterr().out
    text = md.read_text()
    for res in real:
        assert res.label in table
        assert f"`{res.label}`" in text
    assert "$$" in text
    assert sorted(p.name for p in md.parent.iterdir()) == ["audit.md"]  # no temp file left


def test_cli_strict_on_real_transcription(real):
    expected = 1 if any(r.status == "mismatch" for r in real) else 0
    assert expected == 1  # the paper has mismatches (which ones: see the results)
    assert audit_cli.main(["--strict"]) == expected


def _bad_toml(tmp_path: Path) -> Path:
    path = tmp_path / "bad.toml"
    path.write_text(
        textwrap.dedent(
            """\
            [[item]]
            label = "2.6:A12"
            kind = "operator"
            expr = "1/2*Derivative(w(r), r) - (3 - 4*nu/2*(1/r)*w(r)"
            printed = "A_{12}"
            page_context = "test"
            """
        )
    )
    return path


def test_cli_unparsable_entry_exits_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "pdlsym.cli.audit", "--printed", str(_bad_toml(tmp_path))],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    err = proc.stderr.strip()
    assert len(err.splitlines()) == 1 and "2.6:A12" in err
    assert "Traceback" not in proc.stderr


def test_cli_unknown_label_exits_2(tmp_path, capsys):
    path = tmp_path / "unknown.toml"
    path.write_text(
        textwrap.dedent(
            """\
            [[item]]
            label = "9.9:zz"
            kind = "equation"
            lhs = "r"
            rhs = "r0/h"
            printed = "r = r_0/h"
            page_context = "test"
            """
        )
    )
    assert audit_cli.main(["--printed", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "9.9:zz" in err
