"""Command-line interface: ``pdlsym {reproduce,stress,sweep,audit,generate,derivation,tooth,tap,fit,prony,diff}``.

Subcommands are registered lazily: ``pdlsym stress ...`` imports only :mod:`pdlsym.cli.stress`.
A subcommand whose module fails to import is reported as an error (exit 2), never dropped.
Bad arguments print one line to stderr and exit 2, without a traceback; Ctrl-C prints one line
and exits 130.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from .. import __version__
from .._extras import MissingExtraError

#: subcommand -> (module, one-line help); each module defines add_parser(sub) and run(args)
COMMANDS: dict[str, tuple[str, str]] = {
    "reproduce": (
        "pdlsym.cli.reproduce",
        "reproduce the paper's figures and numbers into a directory",
    ),
    "stress": ("pdlsym.cli.stress", "evaluate stresses at given times, radii and angles"),
    "sweep": (
        "pdlsym.cli.sweep",
        "parameter study over material/geometry ranges, written to NetCDF",
    ),
    "audit": ("pdlsym.cli.audit", "compare the paper's printed formulas with the rederivation"),
    "generate": ("pdlsym.cli.generate", "regenerate the NumPy evaluators from the derivation"),
    "derivation": (
        "pdlsym.cli.derivation",
        "write the derivation as a document (Markdown and HTML with MathML)",
    ),
    "tooth": (
        "pdlsym.cli.tooth",
        "whole tooth under a crown force: displacement, tipping, centre of resistance",
    ),
    "tap": ("pdlsym.cli.tap", "a tap on the crown: contact time, peak force, the modes"),
    "fit": ("pdlsym.cli.fit", "fit a relaxation kernel to a measured curve (CSV)"),
    "prony": (
        "pdlsym.cli.prony",
        "Prony series of the kernel for FE codes (FEBio, Abaqus, ANSYS)",
    ),
    "diff": (
        "pdlsym.cli.diff",
        "what changes between two specs: derived quantities and the stresses",
    ),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        print(f"pdlsym: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _command(argv: Sequence[str]) -> str | None:
    """The subcommand named in argv (the first argument that is one), if any."""
    return next((a for a in argv if a in COMMANDS), None)


def load(name: str):
    """The module of subcommand ``name``; an import failure is a one-line error, exit 2."""
    module, _ = COMMANDS[name]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        print(f"pdlsym {name}: error: the subcommand cannot be loaded: {exc}", file=sys.stderr)
        raise SystemExit(2) from None


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; only ``command``'s module is imported (all of them if ``command="*"``)."""
    parser = _Parser(prog="pdlsym", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"pdlsym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (_, help_text) in COMMANDS.items():
        if command in (name, "*"):
            load(name).add_parser(sub)
        else:
            sub.add_parser(name, help=help_text, add_help=False)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_command(argv))
    args = parser.parse_args(argv)
    args.argv = ["pdlsym", *argv]  # the command line, for the NetCDF history attribute
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # e.g. `pdlsym audit --json | head`: stop quietly (Python docs' recipe)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except KeyboardInterrupt as exc:  # Ctrl-C: one line, the shell's status for SIGINT
        why = f": {exc}" if str(exc) else ""
        print(f"pdlsym {args.command}: interrupted{why}", file=sys.stderr)
        return 130
    except MissingExtraError as exc:  # an optional dependency: "install pdlsym[<extra>]"
        print(f"pdlsym {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, TypeError, KeyError, OSError) as exc:
        # every expected failure (bad values and types, spec/audit/generate errors -- all
        # ValueErrors --, unusable files) is one line and exit 2; anything else is a bug
        print(f"pdlsym {args.command}: error: {_message(exc)}", file=sys.stderr)
        return 2


def _message(exc: BaseException) -> str:
    """One line for ``exc``: an OSError names its file, other errors their first line."""
    if isinstance(exc, OSError) and exc.strerror:
        name = exc.filename if exc.filename is not None else ""
        return f"{exc.strerror}: {name}" if name else exc.strerror
    text = str(exc).strip()
    return " ".join(text.split()) if text else type(exc).__name__


if __name__ == "__main__":
    raise SystemExit(main())
