"""The xdist groups of conftest.py name files that exist (a renamed test file would silently
lose its group, and its expensive fixture would again be built on every worker)."""

from __future__ import annotations

from pathlib import Path

from conftest import FILE_GROUPS, LONG_FILES, PAPER_IN_SHORT_FILES, SLOW_FILES

TESTS = Path(__file__).resolve().parent


def test_every_grouped_and_slow_file_exists():
    missing = sorted(
        n
        for n in {*FILE_GROUPS, *SLOW_FILES, *LONG_FILES, *PAPER_IN_SHORT_FILES}
        if not (TESTS / n).is_file()
    )
    assert not missing, f"tests/conftest.py names files that do not exist: {missing}"
