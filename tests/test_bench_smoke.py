"""Smoke test of the benchmarks: ``bench/run.py --quick`` runs every section to completion.

No timing assertions: only that the script exits 0 and reports every measured quantity as a
finite number (a crashed section is missing from the JSON, a broken one reports NaN).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

#: the benchmark scripts are timing code, not the package: their smoke test is `make
#: bench-smoke` (CI runs it after `make test`, which leaves it out: 78 s of a 3-minute suite)
pytestmark = pytest.mark.bench

ROOT = Path(__file__).resolve().parents[1]
RUN = ROOT / "bench" / "run.py"

EXPECTED = {
    "step": (
        "pdlsym_us_per_point",
        "closed_us_per_point",
        "mpmath_us_per_point",
        "pdlsym_factor_us_per_point",
        "closed_factor_us_per_point",
        "speedup_vs_mpmath",
        "ratio_pdlsym_over_closed",
        "ratio_factor_pdlsym_over_closed",
        "fields_us_per_call",
        "pdlsym_N28_us_per_point",
        "err_pdlsym_N28",
        "pdlsym_us_per_point_large",
        "closed_us_per_point_large",
        "speedup_vs_mpmath_large",
        "err_pdlsym",
        "err_closed",
        "err_mpmath",
        "reference_check_mp30_vs_series",
    ),
    "grid": (
        "wall_first_s",
        "wall_median_s",
        "output_mib",
        "tracemalloc_peak_mib",
        "maxrss_delta_mib",
        "err_rr",
        "err_pp",
        "err_rp",
        "err_zz",
        "err_max",
    ),
    "ramp": (
        "pdlsym_us_per_point",
        "mpmath_us_per_point",
        "speedup_vs_mpmath",
        "err_pdlsym_vs_mp30",
        "err_mpmath_vs_mp30",
        "reference_check_mp30_vs_series",
    ),
    "regen": (
        "cold_s",
        "cold_cpu_s",
        "cold_render_s",
        "first_cached_run_s",
        "noop_s",
        "noop_cpu_s",
        "noop_files_rewritten",
        "import_generated_ms",
        "import_generated_pyc_ms",
        "import_generated_with_numpy_ms",
        "importtime_generated_excl_numpy_ms",
        "importtime_numpy_ms",
        "import_pdlsym_runtime_ms",
        "sympy_modules",
    ),
    "percall": (
        "new_t_pdlsym_us",
        "new_t_lean_us",
        "new_t_memo_hit_us",
        "new_t_ratio",
        "bone_stress_new_t_ratio",
        "times_100_new_ratio",
        "first_call_fresh_process_ms",
        "sweep_ratio",
        "tooth_force_ratio",
        "lean_rel_diff_stress",
        "lean_rel_diff_bone_stress",
    ),
}


def _leaves(obj, path=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _leaves(v, f"{path}[{i}]")
    else:
        yield path, obj


@pytest.fixture(scope="module")
def results(tmp_path_factory, request) -> dict:
    # When the session renders every spec anyway (the `rendered` fixture, which stores its
    # renders in the render cache), render first: the benchmark's cached `pdlsym generate` of
    # the paper spec is then a hit, not a second derivation and render of it in a subprocess
    # (conftest.py puts this module in the `rendered` tests' xdist group).
    if any("rendered" in item.fixturenames for item in request.session.items):
        request.getfixturevalue("rendered")
    out = tmp_path_factory.mktemp("bench") / "results.json"
    proc = subprocess.run(
        [sys.executable, str(RUN), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=900,
    )
    assert proc.returncode == 0, f"bench/run.py --quick failed:\n{proc.stdout}\n{proc.stderr}"
    return json.loads(out.read_text())


def test_no_section_failed(results: dict) -> None:
    assert results["errors"] == []
    assert results["meta"]["quick"] is True


@pytest.mark.parametrize("section", sorted(EXPECTED))
def test_every_quantity_is_a_finite_number(results: dict, section: str) -> None:
    assert section in results, f"section {section!r} missing from results.json"
    sec = results[section]
    for key in EXPECTED[section]:
        assert key in sec, f"{section}.{key} missing"
        v = sec[key]
        assert isinstance(v, int | float) and not isinstance(v, bool), f"{section}.{key}={v!r}"
        assert math.isfinite(v), f"{section}.{key}={v!r} is not finite"
    for path, v in _leaves(sec):
        if isinstance(v, int | float):
            assert math.isfinite(v), f"{section}.{path}={v!r} is not finite"


def test_targets_are_reported(results: dict) -> None:
    rows = results["targets"]
    assert rows, "no targets evaluated"
    for row in rows:
        assert isinstance(row["pass"], bool)
        assert math.isfinite(row["figure"])


def test_runtime_never_imports_sympy(results: dict) -> None:
    # a fact, not a timing: the runtime check ran in a fresh interpreter with SymPy installed
    assert results["regen"]["sympy_installed"] is True
    assert results["regen"]["sympy_modules"] == 0
