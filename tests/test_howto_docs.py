"""The how-tos of docs/howto/ run as written: each page's Python blocks in order, each in a
fresh interpreter, in one empty directory, then the command lines of its shell blocks (which
read the files the Python made); the output is checked for what the page says it shows.  The
shipped sample files are what their recipes make (pdlsym.measured.make_sample)."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from pdlsym.measured import SAMPLES, make_sample, sample

HOWTO = Path(__file__).resolve().parents[1] / "docs" / "howto"


def blocks(page: str) -> list[tuple[str, str]]:
    """The page's python and sh blocks, in order: (language, text)."""
    text = (HOWTO / page).read_text(encoding="utf-8")
    return re.findall(r"^```(python|sh)\n(.*?)^```", text, re.M | re.S)


def run_page(page: str, cwd: Path) -> tuple[str, str]:
    """Run the page's blocks in order (a shell block: its ``pdlsym`` lines); the stdout of
    all and the stderr of the commands."""
    found = blocks(page)
    assert any(lang == "python" for lang, _ in found), page
    env = {**os.environ, "MPLBACKEND": "Agg"}
    out, err = [], []
    for lang, code in found:
        if lang == "python":
            argvs = [[sys.executable, "-c", code]]
        else:
            argvs = [
                [sys.executable, "-m", "pdlsym", *shlex.split(line)[1:]]
                for line in code.splitlines()
                if line.startswith("pdlsym ")
            ]
        for argv in argvs:
            res = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True)
            assert res.returncode == 0, (argv[-1][:200], res.stderr[-3000:])
            out.append(res.stdout)
            if lang == "sh":
                err.append(res.stderr)
    return "".join(out), "".join(err)


def test_every_page_is_run_here() -> None:
    pages = sorted(p.name for p in HOWTO.glob("*.md"))
    assert pages == sorted(["fit_to_febio.md", "tooth_mobility.md", "edit_a_spec.md"])


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_the_shipped_samples_are_their_recipes(name) -> None:
    assert sample(name).read_text(encoding="utf-8") == make_sample(name)


def test_fit_to_febio(tmp_path) -> None:
    out, err = run_page("fit_to_febio.md", tmp_path)
    assert "rms residual" in out and "95 % interval" in out
    tau = re.search(r"tau = (\d+) s, 95 % interval \[(\d+), (\d+)\] s", out)
    assert tau and int(tau[2]) <= 550 <= int(tau[3])  # the truth of the synthetic curve
    assert "<E>" in (tmp_path / "pdl.feb").read_text()
    assert "check against the fit" in err


def test_tooth_mobility(tmp_path) -> None:
    out, _ = run_page("tooth_mobility.md", tmp_path)
    assert "centre of resistance" in out and "mobility" in out


@pytest.mark.long  # derives a new spec from scratch in fresh interpreters (~1 min)
def test_edit_a_spec(tmp_path) -> None:
    out, _ = run_page("edit_a_spec.md", tmp_path)
    assert (tmp_path / "gen" / "my_model.py").is_file()
    md = (tmp_path / "diff.md").read_text(encoding="utf-8")
    assert "| lame_lambda |" in md and "changed" in md and "ratio 0.09" in out
