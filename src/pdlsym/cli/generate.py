"""``pdlsym generate``: regenerate generated/ from the derivation (needs SymPy and Jinja2).

Without ``--spec`` the run owns the output directory: it writes every built-in spec and removes
generated modules that no spec produces.  With ``--spec`` it writes only those specs' modules
(and an ``__init__.py`` listing every generated module in the directory) and removes nothing;
into generated/ it refuses a spec that would replace a built-in module by a different model.
Files that pdlsym did not generate are never overwritten.  A write holds a lock on the
directory DIR itself (``flock``; no lock file is left) and builds ``__init__.py`` from the
modules in the directory, so concurrent generates of different specs into one directory list
all of them.

Render-cache entries record the sha256 of their text and are used only if it matches: a
truncated or damaged entry is discarded (a note on stderr) and rendered again.

With ``--spec``, a written module whose highest eps-order is below double precision at the
paper's constants gets one warning line (:func:`pdlsym.validity.orders_warning`).

``--check`` on a warm render cache compares the cached texts without importing SymPy or
Jinja2 (:mod:`pdlsym_derivation.rendercache`): the same files, so the same verdict, in a
fraction of the time; on any miss it renders as usual.
"""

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
    p.add_argument(
        "--out",
        metavar="DIR",
        help="output directory (default: the source tree's generated/; required when pdlsym "
        "is installed from a wheel)",
    )
    p.add_argument(
        "--check", action="store_true", help="never write; exit 1 with a diff when stale"
    )
    p.add_argument(
        "--no-cache",
        action="store_true",
        help="ignore the render cache (in the user cache directory)",
    )
    p.set_defaults(func=run)


def default_out(check: bool) -> Path:
    """generated/ of the source tree; for ``--check`` on an installed wheel the imported
    ``pdlsym_generated`` package.  Writing into an installation is refused (one line)."""
    from pdlsym_derivation import rendercache

    if rendercache.DEFAULT_OUT is not None:
        return rendercache.DEFAULT_OUT
    if check:
        import pdlsym_generated

        return Path(pdlsym_generated.__file__).parent
    raise ValueError(
        "--out is required: pdlsym is not run from its source tree, and generate never "
        "writes into the installation"
    )


def run(args) -> int:
    from .._extras import require

    require("derive", "pdlsym generate")
    from pdlsym_derivation import rendercache
    from pdlsym_derivation.spec import Spec, builtin_specs

    from .paths import output_dir

    if args.out is not None and not args.check:
        output_dir(args.out, "--out")
    partial = bool(args.spec)  # regenerate some modules among others: add, never remove
    specs = [Spec.from_file(f) for f in args.spec] if partial else builtin_specs()
    out = Path(args.out) if args.out else default_out(args.check)
    if partial and args.out is None:
        builtin = {s.name: s for s in builtin_specs()}
        for s in specs:
            if s.name in builtin and s != builtin[s.name]:
                raise rendercache.GenerateError(
                    f"spec {s.name!r} differs from the built-in spec of that name and would "
                    f"replace generated/{s.name}.py; rename it or pass --out DIR"
                )
    t0 = time.perf_counter()
    keep = [n for n in rendercache.generated_modules(out) if n not in {s.name for s in specs}]
    keep = keep if partial else []
    # --check on a warm cache needs neither SymPy nor Jinja2: the cached files are the render
    files = rendercache.cached_files(specs, keep) if args.check and not args.no_cache else None
    if files is None:
        from pdlsym_derivation import codegen

        files = codegen.render_all(specs, use_cache=not args.no_cache, keep=keep)
    if args.check:
        diffs = rendercache.stale(files, out, prune=not partial)
        if diffs:
            sys.stdout.write("".join(diffs))
            print(
                f"{out.name}/ is stale ({len(diffs)} file(s)); run `make generate`",
                file=sys.stderr,
            )
            return 1
        print(
            f"{out}: up to date ({len(files)} files, {time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
        )
        return 0
    from pdlsym_derivation import codegen

    changed = codegen.write(files, out, prune=not partial)
    print(
        f"{out}: {len(changed)} of {len(files)} files changed ({time.perf_counter() - t0:.1f} s)",
        file=sys.stderr,
    )
    if partial:
        for spec in specs:
            warn_orders(out / f"{spec.name}.py")
    return 0


def warn_orders(path: Path) -> None:
    """One line on stderr when the module's highest eps-orders cannot change a result at the
    paper's constants (:func:`pdlsym.validity.orders_warning`)."""
    from .. import Model, validity
    from ..solution import bind

    sol = bind(str(path))
    if sol.orders < 2 or sol.outer != "rigid":
        return
    m = Model.paper()
    msg = validity.orders_warning(sol, sol.orders, m.eps, m.t0, m.nu, m.b / m.h, m.b1 / m.h)
    if msg:
        print(f"pdlsym generate: warning: {msg} (the paper's constants)", file=sys.stderr)
