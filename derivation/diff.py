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


@dataclass(frozen=True)
class _Table:
    """A table of the report: a header row and body rows of cells (None: no value); ``status``
    per body row (changed, added, ...; "" for none) for the HTML's row classes."""

    header: list[str]
    rows: list[list[str | None]]
    status: list[str] = field(default_factory=list)
    code: tuple[int, ...] = ()  # columns holding values (code font, "—" for None)


def _blocks(cmp: Comparison, effect: list[dict] | None, notes: list[str] | None) -> list:
    """The report in order, independent of the format: ("h1" | "h2" | "p" | "specs", text or
    pairs) and :class:`_Table` blocks.  :func:`render_markdown` and :func:`render_html` write
    the same blocks."""
    na, nb = cmp.spec_a.get("name", "A"), cmp.spec_b.get("name", "B")
    out: list = [
        ("h1", f"pdlsym diff: {na} → {nb}"),
        ("specs", [("A", na, _spec_text(cmp.spec_a)), ("B", nb, _spec_text(cmp.spec_b))]),
        (
            "p",
            "Derived quantities compared by name through their numeric fingerprints (values at "
            "seeded parameter points; the value shown is the first one at the first point).",
        ),
    ]
    steps = cmp.by_step()
    out.append(
        _Table(
            ["step", *STATUSES],
            [
                [str(s_), *(str(sum(r.status == st for r in rows)) for st in STATUSES)]
                for s_, rows in steps.items()
            ],
        )
    )
    for s_, rows in steps.items():
        shown = [r for r in rows if r.status != "unchanged"]
        out.append(("h2", f"Step {s_}: {STEP_TITLES.get(s_, '')}"))
        if not shown:
            out.append(("p", f"Unchanged ({len(rows)} quantities)."))
            continue
        out.append(
            _Table(
                ["quantity", na, nb, ""],
                [[r.name, r.a, r.b, r.status] for r in shown],
                [r.status for r in shown],
                code=(1, 2),
            )
        )
        rest = len(rows) - len(shown)
        if rest:
            out.append(("p", f"{rest} other quantities of this step are unchanged."))
    if effect:
        out.append(("h2", "Numeric effect"))
        out.append(
            _Table(
                ["quantity", "where", na, nb, "relative change"],
                [
                    [e["quantity"], e["where"], f"{e['a']:.6g}", f"{e['b']:.6g}", f"{e['rel']:.3g}"]
                    for e in effect
                ],
            )
        )
        out += [("p", f"Note: {n}") for n in notes or ()]
    return out


def render_markdown(
    cmp: Comparison, effect: list[dict] | None = None, notes: list[str] | None = None
) -> str:
    """The comparison as Markdown: per step the quantities that differ, side by side (value at
    the first seeded point), and a count of those that do not; ``effect`` (rows with keys
    quantity, where, a, b, rel = b/a - 1) is the numeric effect at a default point, ``notes``
    lines below it."""
    lines: list[str] = []
    for blk in _blocks(cmp, effect, notes):
        if isinstance(blk, _Table):
            lines += [
                "|" + "|".join(f" {h} " if h else " " for h in blk.header) + "|",
                "|" + "---|" * len(blk.header),
            ]
            for row in blk.rows:
                cells = [_cell(c) if i in blk.code else str(c) for i, c in enumerate(row)]
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
        elif blk[0] == "specs":
            lines += [f"* **{k}** `{name}`: {text}" for k, name, text in blk[1]] + [""]
        else:
            prefix = {"h1": "# ", "h2": "## ", "p": ""}[blk[0]]
            lines += [prefix + blk[1], ""]
    return "\n".join(lines).rstrip("\n") + "\n"


_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }
td.code { font-family: ui-monospace, monospace; }
.specs { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; }
.specs div { border: 1px solid #ccc; padding: 0.5em; }
tr.changed { background: #fff4d6; } tr.added { background: #e3f6e3; }
tr.removed { background: #fbe3e3; }
"""


def render_html(
    cmp: Comparison, effect: list[dict] | None = None, notes: list[str] | None = None
) -> str:
    """The same report as :func:`render_markdown`, as one self-contained HTML page: A and B
    side by side, the rows coloured by status (changed, added, removed)."""
    from html import escape

    body: list[str] = []
    title = ""
    for blk in _blocks(cmp, effect, notes):
        if isinstance(blk, _Table):
            body.append("<table>")
            body.append("<tr>" + "".join(f"<th>{escape(h)}</th>" for h in blk.header) + "</tr>")
            for j, row in enumerate(blk.rows):
                cls = f' class="{blk.status[j]}"' if blk.status else ""
                cells = []
                for i, c in enumerate(row):
                    if i in blk.code:
                        text = "—" if c is None else escape(c)
                        cells.append(f'<td class="code">{text}</td>')
                    else:
                        cells.append(f"<td>{escape(str(c))}</td>")
                body.append(f"<tr{cls}>" + "".join(cells) + "</tr>")
            body.append("</table>")
        elif blk[0] == "specs":
            body.append('<div class="specs">')
            for k, name, text in blk[1]:
                body.append(f"<div><b>{k}</b> <code>{escape(name)}</code><br>{escape(text)}</div>")
            body.append("</div>")
        else:
            tag = blk[0]
            if tag == "h1":
                title = blk[1]
            body.append(f"<{tag}>{escape(blk[1])}</{tag}>")
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{escape(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )
