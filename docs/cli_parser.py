"""The command line's full parser for the CLI reference page (docs/cli.rst): every subcommand
loaded, as ``pdlsym SUBCOMMAND --help`` builds it."""

from pdlsym.cli import build_parser


def parser():
    return build_parser("*")
