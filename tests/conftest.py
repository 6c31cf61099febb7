"""Session fixtures shared by tests/test_derivation.py and tests/test_codegen.py.

The derivation of one spec takes ~10-15 s, so every expensive symbolic object is computed at
most once per session and cached here:

* ``derived`` -- ``derived(name)`` is the :class:`Derivation` of the built-in spec ``name``
  (``derive`` is ``lru_cache``-d as well, so any code calling ``derive`` directly shares it);
  ``derived.displacement_hat(name)``, ``derived.stress_hat(name)``,
  ``derived.stress_hat_assembled(name)`` and ``derived.constant_values(name)`` cache the
  (slow) resolved expressions;
  ``derived.timings`` records the wall time of each first derivation.
* ``rendered`` -- ``codegen.render_all(use_cache=False)``: all built-in specs regenerated
  from the derivation, bypassing the render cache (user cache directory) (~1 min on 2 cores),
  in forked workers that inherit this process's derivations; the results are then stored in
  the render cache (they are its entries for the current inputs).

Measured wall times are printed in the terminal summary (timing belongs to benchmarks; the
tests never assert on it).
"""

from __future__ import annotations

import os

# One OpenBLAS thread per process, set before NumPy loads it (subprocesses inherit it): the
# suite runs one pytest-xdist worker per core, and OpenBLAS's own threads on small linear
# solves then only wait for each other (tests/test_tooth.py: 8.4 -> 3.1 CPU-s, measured with
# the earlier Chebyshev collocation of the unit fields).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402
from pdlsym_derivation import symbols as S
from pdlsym_derivation.pipeline import derive
from pdlsym_derivation.spec import builtin_specs

TESTS_DIR = Path(__file__).resolve().parent
if str(TESTS_DIR) not in sys.path:  # for ``independent.annulus``
    sys.path.insert(0, str(TESTS_DIR))

#: the built-in specs by name (derivation/specs/*.toml)
SPECS = {s.name: s for s in builtin_specs()}

#: arguments of the Laplace-domain amplitudes, in the order of the generated modules
HAT_ARGS = (S.r, S.p, S.nu, S.b, S.b1, S.f, S.U0hat, S.U0init, S.eps)
#: label -> wall time (s), shown in the terminal summary
TIMINGS: dict[str, float] = {}


class DerivationCache:
    """Lazily derives each built-in spec once and caches the slow resolved expressions."""

    def __init__(self) -> None:
        self._d: dict = {}
        self._disp: dict = {}
        self._stress: dict = {}
        self._consts: dict = {}
        self._assembled: dict = {}
        self._disp_fn: dict = {}
        self.timings = TIMINGS

    def __call__(self, name: str):
        if name not in self._d:
            spec = SPECS[name]
            before = derive.cache_info().hits
            t0 = time.perf_counter()
            d = derive(spec)
            dt = time.perf_counter() - t0
            if derive.cache_info().hits == before:  # a real derivation, not an lru hit
                self.timings[f"derive({name})"] = dt
            self._d[name] = d
        return self._d[name]

    def constant_values(self, name: str):
        if name not in self._consts:
            self._consts[name] = self(name).constant_values()
        return self._consts[name]

    def displacement_hat(self, name: str):
        if name not in self._disp:
            t0 = time.perf_counter()
            self._disp[name] = self(name).displacement_hat()
            self.timings[f"displacement_hat({name})"] = time.perf_counter() - t0
        return self._disp[name]

    def displacement_hat_mp(self, name: str):
        """displacement_hat() lambdified for mpmath: f(r, p, nu, b, b1, f, U0hat, U0init, eps)."""
        if name not in self._disp_fn:
            import sympy as sp

            self._disp_fn[name] = sp.lambdify(
                HAT_ARGS, list(self.displacement_hat(name)), modules="mpmath", cse=True
            )
        return self._disp_fn[name]

    def stress_hat(self, name: str):
        """``Derivation.stress_hat()`` itself (~12 s per spec: ``.subs`` of the huge constants)."""
        if name not in self._stress:
            t0 = time.perf_counter()
            self._stress[name] = self(name).stress_hat()
            self.timings[f"stress_hat({name})"] = time.perf_counter() - t0
        return self._stress[name]

    def stress_hat_assembled(self, name: str):
        """The documented assembly of ``stress_hat`` (pipeline module docstring),

        sigma_hat / E0 = sum_k eps^(k-1) (-f T_k) S_k with the constants resolved, built here
        with ``xreplace`` (milliseconds instead of ~12 s).  Checked against
        ``Derivation.stress_hat()`` itself for the paper spec in test_codegen.py.
        """
        if name not in self._assembled:
            d = self(name)
            cv = self.constant_values(name)
            self._assembled[name] = {
                key: sum(
                    S.eps ** (f.order - 1) * (-S.f * d.time_factors[f.order - 1]) * f.stress[key]
                    for f in d.fields
                ).xreplace(cv)
                for key in d.fields[0].stress
            }
        return self._assembled[name]


@pytest.fixture(scope="session")
def derived() -> DerivationCache:
    return DerivationCache()


@pytest.fixture(scope="session")
def spec_names() -> list[str]:
    return sorted(SPECS)


@pytest.fixture(scope="session")
def rendered(derived) -> dict[str, str]:
    """{filename: text} of every built-in spec (and __init__.py), rendered without the cache.

    Every spec is derived here first, in this process, where the symbolic tests need the
    derivations anyway; the render workers (``jobs=2``, forked on Linux) inherit them, so each
    spec is derived once per run, not once here and once in a worker.
    """
    from pdlsym_derivation import codegen, rendercache

    for name in SPECS:
        derived(name)
    t0 = time.perf_counter()
    files = codegen.render_all(use_cache=False)
    TIMINGS["render_all(use_cache=False)"] = time.perf_counter() - t0
    # the fresh renders are what the render cache holds under their keys: store them, so that
    # the CLI tests (`pdlsym generate`, `--check`) hit instead of rendering once more
    # (an unwritable cache only costs the CLI tests their speed)
    for spec in SPECS.values():
        rendercache.write_entry(rendercache.spec_entry(spec), files[f"{spec.name}.py"])
    rendercache.write_entry(rendercache.init_entry(SPECS), files["__init__.py"])
    return files


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory, derived):
    """``pdlsym reproduce --out DIR`` with the audit and the derivation document, run once per
    session: (exit code, DIR, its stderr).  Every test of the reproduce output reads this one
    run (~20 s); it is in the audit's xdist group, whose derivation and audit of the paper spec
    it reuses (``derive`` is cached, ``run_audit`` memoised per derivation)."""
    import contextlib
    import io

    from pdlsym.cli import main

    derived("paper")  # the session's derivation of the paper spec (derive is cached)
    out = tmp_path_factory.mktemp("reproduce")
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = main(["reproduce", "--out", str(out)])
    return rc, out, err.getvalue()


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if TIMINGS:
        terminalreporter.section("pdlsym derivation timings (wall, not asserted)")
        for label, dt in TIMINGS.items():
            terminalreporter.write_line(f"{label:45s} {dt:8.2f} s")


#: test files that run the symbolic derivation, the code generator or the benchmarks; with
#: tests marked ``slow`` they are left out of ``make test-fast`` (``pytest -m "not slow"``)
SLOW_FILES = {
    "test_audit.py",
    "test_bone_derivation.py",
    "test_bench_smoke.py",
    "test_claims_audit.py",
    "test_codegen.py",
    "test_derivation.py",
    "test_generated_vs_printed.py",
    "test_independent_solver.py",
    "test_printed_data.py",
}


#: xdist groups (``make test`` runs ``--dist loadgroup``): a session or module fixture is built
#: once per worker that runs one of its tests, so the tests sharing an expensive one go to the
#: same worker.  The audit files share the in-process audit of the paper spec (``run_audit``
#: memoises per derivation object), the ``rendered`` users and the benchmark smoke test (whose
#: ``pdlsym generate`` of the paper spec then hits the render cache) share ``render_all``.
FILE_GROUPS = {
    "test_audit.py": "audit:paper",
    "test_claims_audit.py": "audit:paper",
    "test_derivation_document.py": "audit:paper",
    "test_devloop_caches.py": "audit:paper",  # its fresh audit of the paper spec (12 CPU-s)
    "test_generated_vs_printed.py": "audit:paper",
    "test_bench_smoke.py": "render_all",
    # specs that share steps 1-6 (``pipeline._operator_steps``) with a built-in one, derived on
    # the ``rendered`` worker: the edits (the second harmonic shares harmonic2's) and the
    # boundary-data examples (the paper's); the README's orders-3 block reads the `edits`
    # fixture's render cache, so it goes with the edits
    "test_model_edits.py": "render_all",
    "test_readme_examples.py": "render_all",
    "test_boundary_data.py": "render_all",
    "test_bone_derivation.py": "spec:bone",
    "test_rotation_derivation.py": "spec:rotation",
    "test_sweep.py": "sweep",  # the module's dask cluster
}


def xdist_group(item) -> str | None:
    """The xdist group of ``item``: by file, else ``render_all`` for the ``rendered`` fixture
    and for a test of one built-in spec through ``derived``: ``rendered`` derives every
    built-in spec on its worker anyway, so each is derived once per run, not once per worker
    (cold cache, 2 workers, one run each: 362 -> 321 CPU-s for the suite against one group
    per spec)."""
    if item.path.name in FILE_GROUPS:
        return FILE_GROUPS[item.path.name]
    if "reproduced" in item.fixturenames:  # the audit of the paper spec, in the same process
        return "audit:paper"
    if "rendered" in item.fixturenames:
        return "render_all"
    callspec = getattr(item, "callspec", None)
    name = callspec.params.get("name") if callspec is not None else None
    if "derived" in item.fixturenames and isinstance(name, str) and name in SPECS:
        return "render_all"
    return None


#: test files whose symbolic checks run for the paper spec in ``make test`` and for the other
#: built-in specs (the paper's equations with other constants, boundary signs or harmonic) in
#: ``make test-long`` (CI runs both)
PAPER_IN_SHORT_FILES = {"test_derivation.py"}
#: test files that run in ``make test-long`` only: the independent solver's self-verification
#: (the runtime's comparisons with it stay in the fast suite), the exact derivation checks of
#: the rotation and bone families beyond their generated modules, the printed-vs-generated and
#: two-worker render cross-checks
LONG_FILES = {
    "test_independent_solver.py",
    # the other independent references' self-verification (against closed forms, in more
    # digits, at finer meshes); the runtime's comparisons with them stay in make test
    "test_shear_bulk_reference.py",
    "test_tooth3d_reference.py",
    "test_timefactors_reference.py",
    "test_rotation_derivation.py",
    "test_bone_derivation.py",
    "test_generated_vs_printed.py",
}


def _long_by_layout(item) -> bool:
    if item.path.name in LONG_FILES:
        return True
    if item.path.name in PAPER_IN_SHORT_FILES:
        callspec = getattr(item, "callspec", None)
        name = callspec.params.get("name") if callspec is not None else None
        return isinstance(name, str) and name in SPECS and name != "paper"
    return False


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name in SLOW_FILES:
            item.add_marker(pytest.mark.slow)
        if _long_by_layout(item):
            item.add_marker(pytest.mark.long)
        group = xdist_group(item)
        if group is not None and item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(name=group))
