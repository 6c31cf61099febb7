"""``pdlsym diff A B``: what a model edit changes, step by step, and by how much.

Usage::

    pdlsym diff A B [--out diff.md] [--html diff.html] [--no-numbers]

``A`` and ``B`` are built-in spec names (``paper``, ``plane_stress``, ...) or spec TOML files.
Both are derived (SymPy, ``pdlsym[derive]``) and their derived quantities compared *by name*
through the numeric fingerprints (:mod:`pdlsym_derivation.diff`): per step of the paper's
Section 2 the quantities that changed, were added or removed, side by side.  Adding an
eps-order lists only the new order's quantities.  The numeric effect is the stress of both
models at a default point: the paper's constants (:meth:`pdlsym.Model.paper`), a step of the root
surface by 1 um (a rotation by 1 um / b), sigma_rr at r = b, phi = 0 and sigma_rphi at r = b,
phi = pi/4, at t = 0+ and t = 1 h, with the relative change B/A - 1; a model whose highest
eps-order cannot matter at these constants gets a note (:func:`pdlsym.validity.orders_warning`).
A spec TOML is generated for this on first use (the render cache, :mod:`pdlsym.solution`).

The Markdown goes to ``--out`` (written atomically) or to stdout; ``--html`` writes the same
report as one self-contained HTML page, A and B side by side, the rows coloured by status
(atomically; with ``--html`` and no ``--out`` the Markdown is not printed).  A summary line
goes to stderr.  A bad spec or an unusable ``--out`` or ``--html`` exits 2 with one line,
before any deriving.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser(
        "diff", help="what changes between two specs: derived quantities and the stresses"
    )
    p.add_argument("a", metavar="A", help="built-in spec name or spec TOML file")
    p.add_argument("b", metavar="B", help="built-in spec name or spec TOML file")
    p.add_argument("--out", metavar="FILE", help="write the Markdown here (default: stdout)")
    p.add_argument(
        "--html", metavar="FILE", help="also write the report as HTML, A and B side by side"
    )
    p.add_argument(
        "--no-numbers",
        action="store_true",
        help="leave out the numeric effect (no module is generated for a spec TOML)",
    )
    p.set_defaults(func=run)


def _spec(text: str, option: str):
    """The Spec of a built-in name or TOML file; ValueError naming the argument."""
    from pdlsym_derivation.spec import Spec, builtin_specs

    builtin = {s.name: s for s in builtin_specs()}
    if text in builtin:
        spec = builtin[text]
    elif Path(text).suffix == ".toml" and Path(text).is_file():
        spec = Spec.from_file(text)
    else:
        raise ValueError(
            f"{option}={text!r} is invalid: need a built-in spec name "
            f"({', '.join(sorted(builtin))}) or a spec TOML file"
        )
    if spec.outer != "rigid":
        raise ValueError(
            f"{option}={text!r} is invalid: outer={spec.outer!r} is derived by its own two-layer "
            "solution, which has no fingerprints; need a spec with the rigid wall"
        )
    return spec


#: the default point of the numeric effect: t in s, and (component, phi, label)
TIMES = (0.0, 3600.0)
POINTS = (("rr", 0.0, "phi = 0"), ("rp", math.pi / 4, "phi = pi/4"))
U0 = 1e-6  # m at the root surface
#: the OrdersWarnings of the models bound by numeric_effect (shown as notes)
NOTES: list[str] = []


def numeric_effect(a: str, b: str) -> list[dict]:
    """Rows {quantity, where, a, b, rel} of the stresses of the specs ``a``, ``b`` (names or
    TOML files, bound through :class:`pdlsym.Model`) at the default point (module docstring)."""
    import warnings

    from .. import Model, Step, validity

    rows = []
    vals = []
    for ref in (a, b):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", validity.OrdersWarning)
            m = Model(spec=ref)
        for w in caught:  # one line each (the Markdown's notes), not a Python warning
            if issubclass(w.category, validity.OrdersWarning):
                NOTES.append(str(w.message))
            else:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        load = Step(U0 / m.b if m.motion == "rotation" else U0)
        s = m.stress(m.b, [[p] for _, p, _ in POINTS], TIMES, load)
        vals.append({key: getattr(s, key)[i] for i, (key, _, _) in enumerate(POINTS)})
    for key, _, where in POINTS:
        for j, t in enumerate(TIMES):
            va, vb = float(vals[0][key][j]), float(vals[1][key][j])
            rel = vb / va - 1 if va != 0 else (0.0 if vb == 0 else math.inf)
            when = "t = 0+" if t == 0 else f"t = {t / 3600:g} h"
            rows.append(
                {
                    "quantity": f"sigma_{key} [Pa]",
                    "where": f"r = b, {where}, {when}",
                    "a": va,
                    "b": vb,
                    "rel": rel,
                }
            )
    return rows


def run(args) -> int:
    from .._extras import require

    require("derive", "pdlsym diff")
    from .paths import output_file

    for option in ("out", "html"):
        if getattr(args, option) is not None:
            output_file(getattr(args, option), f"--{option}")
    spec_a, spec_b = _spec(args.a, "A"), _spec(args.b, "B")
    from pdlsym_derivation import diff, fingerprints
    from pdlsym_derivation.pipeline import derive

    t0 = time.perf_counter()
    rec = [fingerprints.compute(derive(s)) for s in (spec_a, spec_b)]
    cmp = diff.compare(*rec)
    NOTES.clear()
    effect = None if args.no_numbers else numeric_effect(args.a, args.b)
    text = diff.render_markdown(cmp, effect, NOTES)
    for note in NOTES:
        print(f"pdlsym diff: note: {note}", file=sys.stderr)
    if args.html is not None:
        fingerprints.write_atomic(Path(args.html), diff.render_html(cmp, effect, NOTES))
    if args.out is not None:
        fingerprints.write_atomic(Path(args.out), text)
    elif args.html is None:
        sys.stdout.write(text)
    counts = ", ".join(f"{len(cmp.names(s))} {s}" for s in diff.STATUSES)
    where = "".join(f" -> {f}" for f in (args.out, args.html) if f)
    print(
        f"pdlsym diff {spec_a.name} {spec_b.name}: {counts} ({time.perf_counter() - t0:.1f} s)"
        f"{where}",
        file=sys.stderr,
    )
    return 0
