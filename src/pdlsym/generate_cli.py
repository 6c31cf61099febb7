"""``pdlsym generate``: regenerate generated/ from the derivation (needs SymPy and Jinja2)."""

from __future__ import annotations

import sys
import time
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("generate", help="regenerate the NumPy evaluators from the derivation")
    p.add_argument(
        "--spec",
        action="append",
        metavar="FILE",
        help="spec TOML (repeatable); default: the built-in specs",
    )
    p.add_argument("--out", metavar="DIR", help="output directory (default: generated/)")
    p.add_argument(
        "--check", action="store_true", help="never write; exit 1 with a diff when stale"
    )
    p.add_argument("--no-cache", action="store_true", help="ignore the render cache in .cache/")
    p.set_defaults(func=run)


def run(args) -> int:
    from pdlsym_derivation import codegen
    from pdlsym_derivation.spec import Spec, builtin_specs

    specs = [Spec.from_file(f) for f in args.spec] if args.spec else builtin_specs()
    out = Path(args.out) if args.out else codegen.DEFAULT_OUT
    t0 = time.perf_counter()
    files = codegen.render_all(specs, use_cache=not args.no_cache)
    if args.check:
        diffs = codegen.stale(files, out)
        if diffs:
            sys.stdout.write("".join(diffs))
            print(
                f"generated/ is stale ({len(diffs)} file(s)); run `make generate`", file=sys.stderr
            )
            return 1
        print(
            f"{out}: up to date ({len(files)} files, {time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
        )
        return 0
    changed = codegen.write(files, out)
    print(
        f"{out}: {len(changed)} of {len(files)} files changed ({time.perf_counter() - t0:.1f} s)",
        file=sys.stderr,
    )
    return 0
