"""What a model edit changes in the derivation: two specs' fingerprints compared by name.

:func:`compare` reads the fingerprint records of :mod:`.fingerprints` (every derived quantity
keyed by its *name* -- a_ij, the hierarchy equation of each eps-order, the general solution
(2.12), the particular coefficients b_ij, f_ij of (2.13) and the particular parts P_k of each
order, the boundary conditions by surface and component, the constants, unit fields W_k and
stresses S_k) and sorts each quantity into changed, added, removed or unchanged, step by step
(steps 1-8 of the paper's Section 2).  Adding an eps-order therefore adds exactly the new
order's quantities and changes none of the others.  :func:`render_markdown` writes the
comparison side by side; ``pdlsym diff`` (:mod:`pdlsym.cli.diff`) adds the numeric effect of the
edit on the stresses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mpmath as mp

from .fingerprints import STEP_TITLES, WORK_DPS, _mp, same_value

STATUSES = ("changed", "added", "removed", "unchanged")


@dataclass(frozen=True)
class Row:
    """One derived quantity in both derivations: its first value at the first seeded point
    (None where the quantity does not exist)."""

    name: str
    step: int
    status: str
    a: str | None
    b: str | None


@dataclass
class Comparison:
    """The rows of two fingerprint records, with the specs they came from."""

    spec_a: dict
    spec_b: dict
    rows: list[Row] = field(default_factory=list)

    def names(self, status: str) -> list[str]:
        """Names of the quantities with ``status`` (changed, added, removed, unchanged)."""
        return [r.name for r in self.rows if r.status == status]

    def by_step(self) -> dict[int, list[Row]]:
        out: dict[int, list[Row]] = {}
        for r in self.rows:
            out.setdefault(r.step, []).append(r)
        return dict(sorted(out.items()))


def _short(value, digits: int = 8) -> str:
    """A stored fingerprint value (real or [re, im]) to ``digits`` significant digits."""
    z = _mp(value)
    with mp.workdps(WORK_DPS):
        re_, im_ = mp.nstr(z.real, digits), mp.nstr(abs(z.imag), digits)
        if z.imag == 0:
            return re_
        return f"{re_} {'-' if z.imag < 0 else '+'} {im_}i"


def compare(a: dict, b: dict) -> Comparison:
    """The quantities of records ``a`` and ``b`` (:func:`.fingerprints.compute`), in the order of
    ``a`` followed by those only ``b`` has.  Equal means equal to the fingerprints' tolerance at
    every seeded point (:func:`.fingerprints.same_value`)."""
    if a.get("points") != b.get("points"):
        raise ValueError("the fingerprint records were computed at different points")
    qa, qb = a["quantities"], b["quantities"]
    out = Comparison(a["spec"], b["spec"])
    for name, q in qa.items():
        if name not in qb:
            out.rows.append(Row(name, q["step"], "removed", _short(q["values"][0]), None))
            continue
        va, vb = q["values"], qb[name]["values"]
        same = len(va) == len(vb) and all(map(same_value, va, vb))
        status = "unchanged" if same else "changed"
        out.rows.append(Row(name, q["step"], status, _short(va[0]), _short(vb[0])))
    for name, q in qb.items():
        if name not in qa:
            out.rows.append(Row(name, q["step"], "added", None, _short(q["values"][0])))
    return out


def _spec_text(spec: dict) -> str:
    return ", ".join(f"{k} = {v!r}" for k, v in spec.items() if k != "name")


def _cell(text: str | None) -> str:
    return "—" if text is None else f"`{text}`"


def render_markdown(
    cmp: Comparison, effect: list[dict] | None = None, notes: list[str] | None = None
) -> str:
    """The comparison as Markdown: per step the quantities that differ, side by side (value at
    the first seeded point), and a count of those that do not; ``effect`` (rows with keys
    quantity, where, a, b, rel = b/a - 1) is the numeric effect at a default point, ``notes``
    lines below it."""
    na, nb = cmp.spec_a.get("name", "A"), cmp.spec_b.get("name", "B")
    lines = [
        f"# pdlsym diff: {na} → {nb}",
        "",
        f"* **A** `{na}`: {_spec_text(cmp.spec_a)}",
        f"* **B** `{nb}`: {_spec_text(cmp.spec_b)}",
        "",
        "Derived quantities compared by name through their numeric fingerprints (values at "
        "seeded parameter points; the value shown is the first one at the first point).",
        "",
        "| step | changed | added | removed | unchanged |",
        "|---|---|---|---|---|",
    ]
    steps = cmp.by_step()
    for s, rows in steps.items():
        counts = [sum(r.status == st for r in rows) for st in STATUSES]
        lines.append(f"| {s} | " + " | ".join(map(str, counts)) + " |")
    for s, rows in steps.items():
        shown = [r for r in rows if r.status != "unchanged"]
        lines += ["", f"## Step {s}: {STEP_TITLES.get(s, '')}", ""]
        if not shown:
            lines.append(f"Unchanged ({len(rows)} quantities).")
            continue
        lines += [f"| quantity | {na} | {nb} | |", "|---|---|---|---|"]
        for r in shown:
            lines.append(f"| {r.name} | {_cell(r.a)} | {_cell(r.b)} | {r.status} |")
        rest = len(rows) - len(shown)
        if rest:
            lines += ["", f"{rest} other quantities of this step are unchanged."]
    if effect:
        lines += [
            "",
            "## Numeric effect",
            "",
            f"| quantity | where | {na} | {nb} | relative change |",
            "|---|---|---|---|---|",
        ]
        for e in effect:
            lines.append(
                f"| {e['quantity']} | {e['where']} | {e['a']:.6g} | {e['b']:.6g} | {e['rel']:.3g} |"
            )
        for n in notes or ():
            lines += ["", f"Note: {n}"]
    return "\n".join(lines) + "\n"
