"""``pdlsym audit``: the paper's printed formulas and numbers against the rederivation.

Usage::

    pdlsym audit [--spec NAME|FILE] [--printed FILE] [--json] [--markdown FILE] [--strict]
    python -m pdlsym.cli.audit [same options]

``--spec`` audits another spec's derivation (a built-in name or a TOML file; default the
paper's): a printed condition whose place the spec's boundary data give to a traction is "not
checked" with "no printed counterpart".  Default output is a readable table (label, status,
note).  ``--json`` prints a list of
``{"label", "status", "printed", "derived", "note"}`` objects instead; ``--markdown FILE`` also
writes a GitHub-readable report with every item's printed and derived forms in LaTeX (written
atomically).  Exit status: 0 when the audit ran, 1 with ``--strict`` if any item is a mismatch,
2 (one line on stderr) when the input cannot be used: an unparsable entry of the printed file,
or a label the audit does not know.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import tempfile
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..verdicts import MISMATCH, VERDICTS
from . import jsonout

__all__ = ["add_arguments", "add_parser", "main", "render_markdown", "render_table", "run"]

PROG = "pdlsym audit"
DESCRIPTION = "Compare the paper's printed formulas and quoted numbers with the SymPy rederivation."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--spec",
        metavar="NAME|FILE",
        default=None,
        help="the derivation to audit: a built-in spec or a spec TOML file (default: the paper)",
    )
    parser.add_argument(
        "--printed",
        metavar="FILE",
        default=None,
        help="transcription to audit (default: the packaged printed.toml)",
    )
    parser.add_argument(
        "--json", action="store_true", help="print the results as a JSON list instead of a table"
    )
    parser.add_argument(
        "--markdown",
        metavar="FILE",
        default=None,
        help="also write a GitHub-readable report (printed and derived forms in LaTeX)",
    )
    parser.add_argument(
        "--strict", action="store_true", help="exit with status 1 if any item is a mismatch"
    )


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``audit`` on the main CLI's subparsers (sets ``func=run``)."""
    parser = subparsers.add_parser("audit", help=DESCRIPTION, description=DESCRIPTION)
    add_arguments(parser)
    parser.set_defaults(func=run)
    return parser


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _fail(message: str) -> int:
    print(f"{PROG}: error: {_one_line(message)}", file=sys.stderr)
    return 2


def run(args: argparse.Namespace) -> int:
    from pdlsym_audit import AuditInputError, run_audit, validate_items
    from pdlsym_derivation.paper import PrintedParseError, load_printed

    source = args.printed if args.printed is not None else "printed.toml"
    if args.markdown:  # before the audit runs: a bad path must not waste the run
        from .paths import output_file

        try:
            output_file(args.markdown, "--markdown")
        except ValueError as exc:
            return _fail(str(exc))
    derivation = None
    if args.spec is not None:  # resolved before the audit: a bad spec must not waste the run
        from pdlsym_derivation.spec import SpecError

        from .derivation import resolve_spec

        try:
            spec = resolve_spec(args.spec)
        except (SpecError, ValueError) as exc:
            return _fail(str(exc))
    try:
        items = load_printed(args.printed)
        validate_items(items)
    except PrintedParseError as exc:
        if exc.label:
            return _fail(f"unparsable entry {exc.label!r}: {exc.message}")
        return _fail(f"unparsable input: {exc.message}")
    except AuditInputError as exc:
        return _fail(f"entry {exc.label!r}: {exc.message}")
    except OSError as exc:
        return _fail(f"cannot read {source}: {exc.strerror or exc}")

    if args.spec is not None:
        from pdlsym_derivation.pipeline import derive

        try:
            derivation = derive(spec)
        except ValueError as exc:  # an ill-posed boundary table, named by the derivation
            return _fail(f"--spec={args.spec!r}: {exc}")
    results = run_audit(items, derivation=derivation, use_cache=True)  # derive(spec): cacheable

    if args.json:
        jsonout.dump([r.as_dict() for r in results], sys.stdout, indent=2, ensure_ascii=False)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(render_table(results))
    if args.markdown:
        _write_atomic(Path(args.markdown), render_markdown(results, source=str(source)))
    if args.strict and any(r.status == MISMATCH for r in results):
        return 1
    return 0


# --------------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------------
def _summary(results: Sequence[Any]) -> str:
    counts = Counter(r.status for r in results)
    parts = ", ".join(f"{counts.get(k, 0)} {k}" for k in VERDICTS)
    return f"{len(results)} items: {parts}"


def render_table(results: Sequence[Any], width: int | None = None) -> str:
    """A plain-text table: label, status, note (truncated to the terminal width)."""
    width = width or shutil.get_terminal_size((120, 24)).columns
    lw = max([len("label")] + [len(r.label) for r in results])
    sw = max(*map(len, VERDICTS), len("status"))
    room = max(20, width - lw - sw - 4)
    lines = [f"{'label':<{lw}}  {'status':<{sw}}  note", f"{'-' * lw}  {'-' * sw}  {'-' * 4}"]
    for r in results:
        note = _one_line(r.note)
        if len(note) > room:
            note = note[: room - 1] + "…"
        lines.append(f"{r.label:<{lw}}  {r.status:<{sw}}  {note}")
    lines.append("")
    lines.append(_summary(results))
    return "\n".join(lines) + "\n"


_TAG = re.compile(r"\\tag\{[^}]*\}|\\qquad\s*\(\d+\.\d+\)|\(\d+\.\d+\)\s*$")


def _math(latex: str) -> str:
    """LaTeX as a GitHub display-math block (equation tags removed: not valid inline)."""
    body = _TAG.sub("", latex).strip().rstrip(",.").strip()
    return f"$$\n{body}\n$$"


def _md_cell(text: str) -> str:
    return _one_line(text).replace("|", "\\|")


def render_markdown(results: Sequence[Any], source: str = "printed.toml") -> str:
    """The audit as a GitHub-readable Markdown report."""
    out = [
        "# Audit of the printed formulas",
        "",
        f"Transcription: `{source}`. {_summary(results)}.",
        "",
        "Each printed item is compared with the SymPy rederivation; for a mismatch the derived "
        "column holds the corrected form.",
        "",
        "| label | status | note |",
        "|---|---|---|",
    ]
    for r in results:
        out.append(f"| [`{r.label}`](#{_anchor(r.label)}) | {r.status} | {_md_cell(r.note)} |")
    out += ["", "## Items", ""]
    for r in results:
        out.append(f'<a id="{_anchor(r.label)}"></a>')
        out.append(f"### `{r.label}` — {r.status}")
        out.append("")
        if r.note:
            out.append(_one_line(r.note))
            out.append("")
        if r.kind == "number" or r.printed == "(not printed)":
            out.append(f"Printed: {_one_line(r.printed_latex)}")
            out.append("")
            if r.derived_latex:
                out.append(f"Derived: ${r.derived_latex}$")
                out.append("")
        else:
            out.append("Printed:")
            out.append("")
            out.append(_math(r.printed_latex))
            out.append("")
            if r.derived_latex:
                out.append("Derived:" if r.status != MISMATCH else "Derived (corrected):")
                out.append("")
                out.append(_math(r.derived_latex))
                out.append("")
    return "\n".join(out) + "\n"


def _anchor(label: str) -> str:
    return "item-" + re.sub(r"[^a-z0-9]+", "-", label.lower()).strip("-")


def _write_atomic(path: Path, text: str) -> None:
    """Write via a temporary file in the same directory, then os.replace."""
    directory = path.parent if str(path.parent) else Path(".")
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual permissions
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION)
    add_arguments(parser)
    args = parser.parse_args(argv)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
