"""The README's Python examples run as written (each block in a fresh interpreter, in an empty
directory, with a non-interactive matplotlib backend); blocks that generate a model from a spec
file are slow (SymPy)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```", README.read_text(encoding="utf-8"), re.M | re.S)


def _params():
    for i, code in enumerate(BLOCKS):
        first = next(line for line in code.splitlines() if line.strip())
        # a block that generates a spec (the orders-3 edit, ~20-50 CPU-s) runs in make test-long
        marks = [pytest.mark.long] if re.search(r"Model\(spec=\"[^\"]+\.toml\"", code) else []
        yield pytest.param(code, id=f"block{i}-{first[:40]}", marks=marks)


def test_readme_has_examples():
    assert len(BLOCKS) >= 4  # the regex still finds the blocks


@pytest.mark.parametrize("code", list(_params()))
def test_readme_example_runs(code, tmp_path):
    if "matplotlib" in code:
        pytest.importorskip("matplotlib")
    # the user cache (as a reader's): the orders-3 block finds the module test_model_edits
    # rendered, same name and text (the render cache `pdlsym generate` and Model(spec=) share)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    res = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert res.returncode == 0, res.stderr[-3000:]
