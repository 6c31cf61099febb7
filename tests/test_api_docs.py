"""The documentation site is complete: every public module of pdlsym is on an API page
(docs/api/*.rst, the unit table on docs/cli.rst), every subcommand on the CLI reference, and
the site's cross-references to NumPy, SciPy, xarray and Python have an inventory to resolve
against (docs/conf.py)."""

from __future__ import annotations

import pkgutil
import re
from pathlib import Path

import pdlsym
from pdlsym.cli import COMMANDS, build_parser

DOCS = Path(__file__).resolve().parents[1] / "docs"
#: implementation modules documented through their package (the subcommands through the CLI
#: reference page, the sweep's runners and store through pdlsym.sweep.sweep)
INTERNAL = ("pdlsym.cli.", "pdlsym.sweep.")


def _public_modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(pdlsym.__path__, "pdlsym."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts):
            continue
        if info.name.startswith(INTERNAL) and info.name != "pdlsym.cli.units":
            continue
        names.append(info.name)
    return names


def _documented() -> set[str]:
    pages = [*DOCS.glob("api/*.rst"), DOCS / "cli.rst"]
    text = "\n".join(p.read_text(encoding="utf-8") for p in pages)
    return set(re.findall(r"^\.\. automodule:: (\S+)", text, re.M))


def test_every_public_module_has_an_api_page() -> None:
    modules = _public_modules()
    assert {"pdlsym.measured", "pdlsym.published", "pdlsym.creep", "pdlsym.report"} <= set(modules)
    missing = sorted(set(modules) - _documented())
    assert not missing, f"modules without an API page: {missing}"


def test_the_cli_reference_covers_every_subcommand() -> None:
    """docs/cli.rst renders the parser of docs/cli_parser.py: it must be the full one."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("cli_parser", DOCS / "cli_parser.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    full, lazy = mod.parser(), build_parser()
    sub = next(a for a in full._actions if a.dest == "command")
    assert set(sub.choices) == set(COMMANDS)
    for name, p in sub.choices.items():
        options = [o for a in p._actions for o in a.option_strings]
        assert "--help" in options or "-h" in options, name  # the real parser, not the stub
    stub = next(a for a in lazy._actions if a.dest == "command").choices["fit"]
    assert not any(a.option_strings for a in stub._actions)  # why the page needs "*"


def test_intersphinx_inventories_are_shipped_for_offline_builds() -> None:
    text = (DOCS / "conf.py").read_text(encoding="utf-8")
    for name in ("python", "scipy", "xarray", "numpy"):
        assert f'"{name}"' in text, name
    for inv in ("python", "scipy", "xarray"):
        data = (DOCS / "_intersphinx" / f"{inv}.inv").read_bytes()
        assert data.startswith(b"# Sphinx inventory version 2"), inv
