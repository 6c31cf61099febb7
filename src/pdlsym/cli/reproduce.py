"""``pdlsym reproduce``: the paper's figures and numbers into a directory (:mod:`pdlsym.report`)."""

from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser(
        "reproduce", help="reproduce the paper's figures and numbers into a directory"
    )
    p.add_argument("--out", default="out", help="output directory (default: out/)")
    p.add_argument(
        "--no-audit", action="store_true", help="skip the symbolic audit (needs SymPy; ~20 s)"
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from .._extras import require

    require("plot", "pdlsym reproduce")
    from ..report.reproduce import reproduce
    from .paths import output_dir

    reproduce(output_dir(args.out, "--out"), audit=not args.no_audit)
    return 0
