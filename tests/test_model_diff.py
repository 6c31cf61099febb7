"""``pdlsym diff`` and the name-based fingerprints it compares (derivation/diff.py), and the
warning for eps-orders that cannot change a result (pdlsym.validity.orders_warning).

The committed fingerprints (tests/fingerprints/) give the paper vs plane-stress comparison
without deriving; adding an order derives once (slow).  The numeric effect the command
reports is checked against the closed-form elastic annulus of tests/independent/annulus.py.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import mpmath
import numpy as np
import pytest
from conftest import SPECS
from independent.annulus import solve_exact

FP_DIR = Path(__file__).parent / "fingerprints"


def committed(name: str) -> dict:
    return json.loads((FP_DIR / f"{name}.json").read_text())


def test_paper_vs_plane_stress_changes_what_lambda_reaches_and_nothing_else():
    """Plane stress replaces lambda by 2 lambda mu/(lambda + 2 mu) and keeps mu, the inertia
    term and eps: those three stay, lambda and every operator, basis, boundary row and stress
    change, and no quantity appears or disappears."""
    from pdlsym_derivation import diff

    cmp = diff.compare(committed("paper"), committed("plane_stress"))
    same, changed = set(cmp.names("unchanged")), set(cmp.names("changed"))
    assert not cmp.names("added") and not cmp.names("removed")
    assert {"lame_mu", "inertia", "eps_definition"} <= same
    ops = {f"{x}{i}{j}[w]" for x in "aAC" for i in (1, 2) for j in (1, 2)}
    stresses = {f"S{k}_{c}" for k in (1, 2) for c in ("rr", "pp", "rp")}
    assert {"lame_lambda", *ops, *stresses, "gamma1", "W1_u"} <= changed
    # sigma_zz = 0 in plane stress: its stored values are zero there, and nonzero in plane strain
    q = committed("plane_stress")["quantities"]
    assert all(v == "0" or float(v) == 0 for v in q["S1_zz"]["values"])
    assert "S1_zz" in changed
    md = diff.render_markdown(cmp)
    assert "| lame_lambda |" in md and "| lame_mu |" not in md  # only what differs is listed


def test_compare_refuses_records_at_different_points():
    from pdlsym_derivation import diff

    a, b = committed("paper"), committed("plane_stress")
    b = {**b, "points": b["points"][:1]}
    with pytest.raises(ValueError, match="different points"):
        diff.compare(a, b)


def test_diff_refuses_an_unknown_spec_in_one_line(capsys):
    from pdlsym.cli import main

    assert main(["diff", "paper", "no_such_spec"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "B='no_such_spec'" in err and "plane_stress" in err


@pytest.mark.long  # derives the paper spec at orders 3 (~20 CPU-s)
def test_adding_an_order_adds_only_the_new_orders_quantities(derived):
    """orders 2 -> 3: the eps^2 hierarchy equations, T3, P3, the constants q3_k, W3 and S3 are
    added; nothing else changes.  (With test functions assigned by position the unknowns u2, v2
    moved to other test functions and hierarchy eps^1 was reported as changed.)"""
    from dataclasses import replace

    from pdlsym_derivation import diff
    from pdlsym_derivation import fingerprints as F
    from pdlsym_derivation.pipeline import derive

    three = derive(replace(SPECS["paper"], name="paper3", orders=3))
    cmp = diff.compare(F.compute(derived("paper")), F.compute(three))
    assert cmp.names("changed") == [] and cmp.names("removed") == []
    new = {"hierarchy eps^2:eq1", "hierarchy eps^2:eq2", "T3", "P3_u", "P3_v", "W3_u", "W3_v"}
    new |= {f"q3_{k}" for k in range(1, 5)} | {f"S3_{c}" for c in ("rr", "pp", "rp", "zz")}
    assert set(cmp.names("added")) == new


def _elastic_srr(spec: str, E0: float, nu: float, b: float, b1: float, h: float, u0: float):
    """sigma_rr(b, phi = 0) at t = 0+ of a step u0: the elastic annulus with the root
    translated by u0 (u_r = u0 cos phi, u_phi = -u0 sin phi at b, clamped at b1)."""
    plane = "stress" if spec == "plane_stress" else "strain"
    sol = solve_exact(1, mpmath.mpf(nu), b / h, b1 / h, u0 / h, -u0 / h, plane=plane)
    return float(sol.amplitudes(b / h)[0]) * E0


@pytest.mark.slow
@pytest.mark.xdist_group(name="render_all")  # where both specs are derived anyway
def test_diff_paper_plane_stress_writes_markdown_with_the_numeric_effect(derived, tmp_path):
    from pdlsym import Model
    from pdlsym.cli import diff as cli_diff
    from pdlsym.cli import main

    derived("paper"), derived("plane_stress")  # the session's derivations (derive is cached)
    out = tmp_path / "diff.md"
    assert main(["diff", "paper", "plane_stress", "--out", str(out)]) == 0
    text = out.read_text()
    assert "| lame_lambda |" in text and "## Numeric effect" in text
    rows = cli_diff.numeric_effect("paper", "plane_stress")
    m = Model.paper()
    ref = [
        _elastic_srr(s, m.E0, m.nu, m.b, m.b1, m.h, cli_diff.U0) for s in ("paper", "plane_stress")
    ]
    first = rows[0]  # sigma_rr at r = b, phi = 0, t = 0+
    assert first["where"] == "r = b, phi = 0, t = 0+"
    np.testing.assert_allclose([first["a"], first["b"]], ref, rtol=1e-9)
    np.testing.assert_allclose(first["rel"], ref[1] / ref[0] - 1, rtol=1e-8)
    assert f"{first['a']:.6g}" in text and f"{first['rel']:.3g}" in text


def test_orders_warning_names_eps_and_holds_at_the_papers_constants():
    """The paper's module bound from its file (an edited model's path): at eps = 6.1e-16 the
    eps^1 term is below double precision, the warning says so, and the displacement under a
    force -- whose eps-term does not vanish between kinks -- equals orders = 1's to 1 ulp."""
    import pdlsym_generated.paper as mod

    from pdlsym import Force, Model, Step, validity

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = Model(spec=mod.__file__)
    msgs = [str(w.message) for w in caught if issubclass(w.category, validity.OrdersWarning)]
    assert len(msgs) == 1, msgs
    assert f"eps={m.eps:.3g}" in msgs[0] and "orders = 1" in msgs[0]
    size = validity.order_sizes(m.solution, m.eps, m.nu, m.b / m.h, m.b1 / m.h)
    assert size[0] == 1 and size[1] < validity.ORDER_NEGLIGIBLE and f"{size[1]:.2g}" in msgs[0]
    t = np.array([600.0, 3600.0, 18000.0])
    load = Force(Step(1.0 / m.h))  # 1 N over the root height
    u2 = m.root_displacement(t, load)
    u1 = m.replace(orders=1).root_displacement(t, load)
    np.testing.assert_allclose(u2, u1, rtol=4e-16, atol=0)
    # a light, fast model (eps = 1e-3): the eps-term matters and nothing is said
    with warnings.catch_warnings():
        warnings.simplefilter("error", validity.OrdersWarning)
        fast = Model(spec=mod.__file__, t0=m.t0 * np.sqrt(m.eps / 1e-3))
    assert abs(fast.eps - 1e-3) < 1e-12
    assert validity.order_sizes(fast.solution, fast.eps, m.nu, m.b / m.h, m.b1 / m.h)[1] > 1e-8


class _Rows:
    """The table rows of an HTML page: (row class, [cell texts]), by html.parser (stdlib)."""

    def __init__(self, text: str):
        from html.parser import HTMLParser

        self.rows: list[tuple[str, list[str]]] = []
        rows = self.rows

        class P(HTMLParser):
            cell: list[str] | None = None

            def handle_starttag(self, tag, attrs):
                if tag == "tr":
                    rows.append((dict(attrs).get("class", ""), []))
                elif tag in ("td", "th"):
                    self.cell = []

            def handle_endtag(self, tag):
                if tag in ("td", "th") and self.cell is not None:
                    rows[-1][1].append("".join(self.cell))
                    self.cell = None

            def handle_data(self, data):
                if self.cell is not None:
                    self.cell.append(data)

        P().feed(text)


def test_html_report_lists_the_comparison_side_by_side():
    """render_html (the page of ``pdlsym diff --html``): one row per quantity that differs,
    classed by its status, with A's and B's values in two columns; the per-step counts of the
    summary; the numeric effect's rows; the same quantities as the Markdown."""
    from pdlsym_derivation import diff

    cmp = diff.compare(committed("paper"), committed("plane_stress"))
    effect = [{"quantity": "sigma_rr [Pa]", "where": "r = b", "a": -2.0, "b": -1.0, "rel": -0.5}]
    page = diff.render_html(cmp, effect, ["a <note> & more"])
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    rows = _Rows(page).rows
    listed = {cells[0]: (cls, cells) for cls, cells in rows if cls}
    differ = [r for r in cmp.rows if r.status != "unchanged"]
    assert len(listed) == len(differ) > 0
    for r in differ:
        cls, cells = listed[r.name]
        assert cls == r.status and cells[1:] == [r.a or "—", r.b or "—", r.status]
    counts = {cells[0]: cells[1:] for _, cells in rows if len(cells) == 5 and cells[0].isdigit()}
    for step, step_rows in cmp.by_step().items():
        assert counts[str(step)] == [
            str(sum(x.status == s for x in step_rows)) for s in diff.STATUSES
        ]
    assert ["sigma_rr [Pa]", "r = b", "-2", "-1", "-0.5"] in [c for _, c in rows]
    assert "a &lt;note&gt; &amp; more" in page  # escaped
    md = diff.render_markdown(cmp, effect)
    assert all(f"| {name} |" in md for name in listed)


@pytest.mark.slow
@pytest.mark.xdist_group(name="render_all")  # where both specs are derived anyway
def test_diff_html_paper_vs_plane_stress_is_written_atomically(derived, tmp_path, capsys):
    from pdlsym_derivation import diff

    from pdlsym.cli import main

    derived("paper"), derived("plane_stress")  # the session's derivations (derive is cached)
    out = tmp_path / "diff.html"
    out.write_text("old")
    capsys.readouterr()
    assert main(["diff", "paper", "plane_stress", "--html", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and f"-> {out}" in captured.err  # the page only, no Markdown
    assert [p.name for p in tmp_path.iterdir()] == ["diff.html"]  # no temporary left
    rows = _Rows(out.read_text()).rows
    cmp = diff.compare(committed("paper"), committed("plane_stress"))
    assert {c[0] for cls, c in rows if cls} == {r.name for r in cmp.rows if r.status != "unchanged"}
    assert any(c[:2] == ["sigma_rr [Pa]", "r = b, phi = 0, t = 0+"] for _, c in rows)
    assert main(["diff", "paper", "plane_stress", "--html", str(tmp_path)]) == 2
    assert "--html=" in capsys.readouterr().err
