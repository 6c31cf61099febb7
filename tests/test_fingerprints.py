"""Numeric fingerprints of the derived quantities (tests/fingerprints/<spec>.json).

Recomputed from the derivation and compared at 25 of the 30 stored digits; a failure names the
quantities that changed, by step.  ``make fingerprints`` rewrites the files after an intended
model edit (nothing else writes them).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import SPECS
from pdlsym_derivation import fingerprints as F
from pdlsym_derivation import pipeline

pytestmark = pytest.mark.slow

FP_DIR = Path(__file__).parent / "fingerprints"


def committed(name: str) -> dict:
    path = FP_DIR / f"{name}.json"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make fingerprints`")
    return json.loads(path.read_text())


def by_step(record: dict, names) -> str:
    steps: dict[int, list[str]] = {}
    for n in names:
        steps.setdefault(record["quantities"][n]["step"], []).append(n)
    return "; ".join(f"step {s}: {', '.join(v)}" for s, v in sorted(steps.items()))


@pytest.mark.parametrize(
    "name",
    [
        n if n in ("paper", "rotation") else pytest.param(n, marks=pytest.mark.long)
        for n in sorted(n for n in SPECS if SPECS[n].outer == "rigid")
    ],
)
def test_fingerprints_unchanged(derived, name):
    old, new = committed(name), F.compute(derived(name))
    assert old["spec"] == new["spec"] and old["points"] == new["points"]
    diff = F.changed(old, new)
    assert not diff["changed"], f"{name}: changed quantities: {by_step(old, diff['changed'])}"
    assert not diff["added"] and not diff["removed"], f"{name}: {diff} (run `make fingerprints`)"


@pytest.mark.long  # derives the paper spec with one sign changed (~10 CPU-s)
def test_one_sign_change_in_the_boundary_data_changes_exactly_steps_7_and_8(derived, monkeypatch):
    """Flip v1(b) = -u0 to +u0 in the paper's boundary data: that condition, the constants,
    fields and stresses change (steps 7-8), the other three conditions and everything upstream
    do not -- and the result is the as-printed model's."""
    paper = committed("paper")

    def flipped(*args: str):
        data = F_boundary_data(*args)
        data[1] = -data[1]
        return data

    F_boundary_data = pipeline.boundary_data
    monkeypatch.setattr(pipeline, "boundary_data", flipped)
    d = pipeline.derive.__wrapped__(SPECS["paper"])  # bypass the cache: a new derivation
    new = F.compute(d)
    diff = F.changed(paper, new)
    other_conditions = {"BC inner: u_r", "BC outer: u_r", "BC outer: u_phi"}
    downstream = sorted(
        n for n, q in paper["quantities"].items() if q["step"] >= 7 and n not in other_conditions
    )
    assert other_conditions < set(paper["quantities"]) and "BC inner: u_phi" in downstream
    assert diff["changed"] == downstream, by_step(paper, diff["changed"])
    assert not diff["added"] and not diff["removed"]
    # the flipped data are the as-printed set: same numbers there, at every point
    printed = committed("as_printed")["quantities"]
    for n in downstream:
        assert all(map(F.same_value, new["quantities"][n]["values"], printed[n]["values"])), n


def test_fingerprints_of_a_model_edit_differ_where_the_edit_reaches():
    """The second harmonic leaves step 1 (the 2-D operators a_ij) alone and changes the rest."""
    paper, h2 = committed("paper"), committed("harmonic2")
    digests = [(F.step_digest(paper, s), F.step_digest(h2, s)) for s in range(1, 9)]
    assert digests[0][0] == digests[0][1]
    assert all(a != b for a, b in digests[1:]), digests
