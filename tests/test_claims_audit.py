"""The claims (runtime, double precision) and the audit (symbolic, mpmath) judge the paper's
quoted numbers with one vocabulary and agree where both recompute the same label.

Nothing here types a value or a verdict: both sides are computed, and the agreement test is
shown to fail on perturbed copies of them.
"""

from __future__ import annotations

import dataclasses
import math

import pdlsym_audit
import pytest

from pdlsym import Elastic, Model, published, verdicts
from pdlsym.relaxation_time import FRACTION, relaxation_time
from pdlsym.report import claims


@pytest.fixture(scope="module")
def evaluated() -> list[claims.Claim]:
    return claims.evaluate_claims()


@pytest.fixture(scope="module")
def audited() -> list[pdlsym_audit.AuditResult]:
    return pdlsym_audit.run_audit()


def _shared(evaluated, audited) -> list[str]:
    numbers = {c.label for c in evaluated if c.printed is not None}
    return sorted(numbers & {r.label for r in audited if r.status != verdicts.NOT_CHECKED})


# --------------------------------------------------------------------------- one vocabulary
def test_one_vocabulary(evaluated, audited):
    assert pdlsym_audit.STATUSES == verdicts.VERDICTS
    assert {r.status for r in audited} <= set(verdicts.VERDICTS)
    for c in evaluated:
        assert set(c.verdicts) == set(c.values) == set(c.shown), c.label  # one per variant
        assert set(c.verdicts.values()) <= set(verdicts.VERDICTS), c.label


def test_printed_numbers_come_from_the_transcription(evaluated):
    for c in evaluated:
        if c.printed is not None:
            assert c.printed == published.number(c.label)


# --------------------------------------------------------------------------- agreement
def test_claims_and_audit_agree(evaluated, audited):
    shared = _shared(evaluated, audited)
    audited_numbers = {
        r.label for r in audited if r.kind == "number" and r.status != verdicts.NOT_CHECKED
    }
    assert shared and set(shared) == audited_numbers
    assert claims.disagreements(evaluated, audited) == []


def _perturbed_claim(evaluated, label, **change):
    out = []
    for c in evaluated:
        if c.label == label:
            c = dataclasses.replace(c, **change)
        out.append(c)
    return out


@pytest.mark.parametrize("how", ["value", "verdict", "audit verdict", "missing claim"])
def test_a_disagreement_is_flagged(evaluated, audited, how):
    label = _shared(evaluated, audited)[0]
    claim = next(c for c in evaluated if c.label == label)
    results = list(audited)
    cl = list(evaluated)
    if how == "value":
        bumped = claim.values["rigid"] * (1 + 100 * verdicts.AGREEMENT_RTOL)
        cl = _perturbed_claim(evaluated, label, values={**claim.values, "rigid": bumped})
    elif how == "verdict":
        other = verdicts.MISMATCH if claim.verdicts["rigid"] == verdicts.MATCH else verdicts.MATCH
        cl = _perturbed_claim(evaluated, label, verdicts={**claim.verdicts, "rigid": other})
    elif how == "audit verdict":
        results = [
            dataclasses.replace(
                r,
                status=verdicts.MISMATCH if r.status == verdicts.MATCH else verdicts.MATCH,
            )
            if r.label == label
            else r
            for r in audited
        ]
    else:
        cl = [c for c in evaluated if c.label != label]
    found = claims.disagreements(cl, results)
    assert len(found) == 1 and found[0].startswith(label), found


def test_agreement_tolerance_is_the_stated_one(evaluated, audited):
    label = _shared(evaluated, audited)[0]
    claim = next(c for c in evaluated if c.label == label)
    derived = next(float(r.derived_form) for r in audited if r.label == label)
    within = derived * (1 + verdicts.AGREEMENT_RTOL / 10)
    cl = _perturbed_claim(evaluated, label, values={**claim.values, "rigid": within})
    assert claims.disagreements(cl, audited) == []


def test_the_measured_agreement(evaluated, audited):
    """How close the two sides actually are (reported, and far inside the stated tolerance)."""
    shared = _shared(evaluated, audited)
    derived = {r.label: float(r.derived_form) for r in audited if r.label in shared}
    worst = max(
        abs(float(c.values["rigid"]) / derived[c.label] - 1) for c in evaluated if c.label in shared
    )
    print(f"worst relative difference claims vs audit: {worst:.1e}")
    assert worst < verdicts.AGREEMENT_RTOL


# --------------------------------------------------------------------------- printed digits
def test_rounding_to_the_printed_digits():
    for label in published.labels():
        if published.item(label)["kind"] != "number":
            continue
        x = published.number(label)
        tol = verdicts.printed_tolerance(x)
        assert 0 < tol <= abs(x), label
        assert verdicts.rounds_to_printed(x, x)
        assert verdicts.rounds_to_printed(x + 0.99 * tol, x) and verdicts.rounds_to_printed(
            x - 0.99 * tol, x
        )
        assert not verdicts.rounds_to_printed(x + 1.01 * tol, x), label


# --------------------------------------------------------------------------- relaxation time
def test_relaxation_time_of_an_exponential():
    tau = 123.0
    got = relaxation_time(lambda t: math.exp(-t / tau), 0.2)
    assert math.isclose(got, tau * math.log(1 / 0.2), rel_tol=1e-10)


def test_relaxation_time_is_the_first_crossing():
    """A ratio dipping below the fraction twice: the first crossing counts."""

    def ratio(t):
        return 0.5 + 0.45 * math.cos(math.log(t))

    got = relaxation_time(ratio, FRACTION, t_min=1.0, t_max=1e6)
    assert math.isclose(math.log(got), math.acos((FRACTION - 0.5) / 0.45), rel_tol=1e-10)


def test_no_relaxation_time_without_relaxation():
    assert relaxation_time(lambda t: 1.0) is None
    assert claims.time_to_fraction(Model(kernel=Elastic())) is None
