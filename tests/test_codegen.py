"""Generated code provably up to date, reproducible, self-contained and equal to the derivation.

* generated/*.py are byte for byte what the derivation renders now (without the render cache),
  independently of PYTHONHASHSEED;
* the ``pdlsym generate`` command checks, writes and rejects bad specs as documented;
* the generated NumPy modules agree with the symbolic ``displacement_hat`` / ``stress_hat``
  evaluated with mpmath at 30 digits, broadcast like NumPy, import only numpy and the standard
  library, and carry a header without timestamps or machine paths.

Slow parts (rendering ~1 min on 2 cores, a fresh-interpreter render of the paper spec with
another hash seed) run once: the ``rendered`` session fixture (conftest.py) and the
``hashseed_render`` subprocess of the hash-seed test.  The CLI tests use the render cache in
the user cache directory, where the ``rendered`` fixture stores its fresh renders.
"""

from __future__ import annotations

import ast
import importlib
import os
import random
import re
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from pdlsym_derivation import codegen, emitted, rendercache
from pdlsym_derivation import symbols as S
from pdlsym_derivation.spec import SPEC_DIR, Spec, builtin_specs

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
SPECS = {s.name: s for s in builtin_specs()}
NAMES = sorted(SPECS)
#: the separated rigid-wall modules (a bone module, outer = "bone", has fields of (r, beta):
#: tests/test_bone.py, tests/test_bone_derivation.py)
RIGID = [n for n in NAMES if SPECS[n].outer == "rigid"]
COMPONENTS = ("rr", "pp", "rp", "zz")
HAT_ARGS = (S.r, S.p, S.nu, S.b, S.b1, S.f, S.U0hat, S.U0init, S.eps)


def module(name):
    return importlib.import_module(f"pdlsym_generated.{name}")


def pdlsym(*args, cwd):
    exe = Path(sys.executable).with_name("pdlsym")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "pdlsym.cli"]
    return subprocess.run(
        [*cmd, *args], cwd=cwd, capture_output=True, text=True, timeout=900, check=False
    )


# ---------------------------------------------------------------------------------------
# Background: render the paper spec in a fresh interpreter with another hash seed than this
# process's (whose render of it, in the ``rendered`` fixture, is the one compared with)
# ---------------------------------------------------------------------------------------
RENDER_PAPER = (
    "import sys\n"
    "from pdlsym_derivation import codegen\n"
    "from pdlsym_derivation.spec import Spec\n"
    "sys.stdout.buffer.write(codegen.render_spec(Spec(), use_cache=False).encode())\n"
)


def other_hash_seed() -> str:
    """A PYTHONHASHSEED that differs from this process's: "1" when hashing here is randomised
    (PYTHONHASHSEED unset or ``random``: a random 64-bit secret), else the next seed (seed 0,
    randomisation off, becomes seed 1)."""
    here = os.environ.get("PYTHONHASHSEED", "random")
    return "1" if here == "random" else str((int(here) + 1) % 2**32)


@pytest.fixture
def hashseed_render(tmp_path_factory):
    """The fresh-interpreter render, started when the test needs it (under pytest-xdist a module
    fixture would start it on every worker that runs a test of this module)."""
    cwd = tmp_path_factory.mktemp("hashseed")
    seed = other_hash_seed()
    proc = subprocess.Popen(
        [sys.executable, "-c", RENDER_PAPER],
        cwd=cwd,
        env=dict(os.environ, PYTHONHASHSEED=seed),
        preexec_fn=(lambda: os.nice(5)) if hasattr(os, "nice") else None,  # yield to pytest
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )

    def collect():
        out, err = proc.communicate(timeout=900)
        return seed, proc.returncode, out, err.decode(errors="replace")

    yield collect
    if proc.poll() is None:
        proc.kill()
        proc.communicate()


# ---------------------------------------------------------------------------------------
# Generated modules vs the symbolic derivation (mpmath, 30 digits)
# ---------------------------------------------------------------------------------------
#: Weideman-Trefethen-like hyperbola p = mu (1 + sin(i u - alpha)), plus points left of the axis
HYPERBOLA = [5 * (1 + np.sin(1j * u - 1.1)) for u in np.linspace(-3, 3, 7)]
LEFT = [-0.8 + 1.7j, -2.5 - 0.4j, -0.3 - 6.0j]
#: loads: a step (T_2 = 0 exactly) and u0 = exp(-0.7 t), for which the eps-term matters
LOADS = {"step": (lambda p: 1 / p, 1.0), "exp": (lambda p: 1 / (p + 0.7), 1.0)}
EPS = 1e-3
#: corners of the parameter box of test_generated_matches_symbolic: nu in (0.25, 0.49),
#: b in (0.1, 0.3), b1 / b in (1.02, 1.2) -- thin ligaments, nearly incompressible
CORNERS = [(nu, b, q) for nu in (0.25, 0.49) for b in (0.1, 0.3) for q in (1.02, 1.2)]
#: the unit fields are well conditioned (a 1-ulp change of nu, b or b1 changes them by
#: ~1e-13 relative), so double precision can reach ~1e-13; 1e-10 is generous
FIELD_TOL = 1e-10


def _samples(name):
    """Two random admissible parameter sets, each with r in [b, b1] and a set of complex p."""
    rng = random.Random(f"generated-vs-symbolic-{name}")
    out = []
    for _ in range(2):
        nu = rng.uniform(0.25, 0.49)
        b = rng.uniform(0.1, 0.3)
        b1 = b * rng.uniform(1.02, 1.2)
        r = np.array([b, *sorted(rng.uniform(b, b1) for _ in range(3)), b1])
        p = np.array(
            HYPERBOLA
            + LEFT
            + [complex(rng.uniform(0.1, 5), rng.uniform(-30, 30)) for _ in range(2)]
        )
        out.append((nu, b, b1, r, p))
    return out


def _mp(x):
    return mpmath.mpc(x) if isinstance(x, complex) else mpmath.mpf(x)


def _normwise_error(got, ref, what):
    """max over r of |got - ref| / max over r of |ref|, per component and per p (axis 2)."""
    worst = 0.0
    for c in range(got.shape[0]):
        for j in range(got.shape[2]):
            size = np.max(np.abs(ref[c, :, j]))
            err = np.max(np.abs(got[c, :, j] - ref[c, :, j]))
            if size == 0:
                assert err == 0, f"{what} component {c}: expected exactly 0"
                continue
            worst = max(worst, err / size)
    return worst


#: (spec, index of its random parameter set): the first set in `make test` for the paper and
#: the rotation (the two families of equations); the second set, and the other specs (the
#: paper's equations with other constants, boundary signs or harmonic), in `make test-long`
SHORT_SYMBOLIC = {"paper", "rotation"}
SYMBOLIC_CASES = [
    pytest.param(name, k, marks=() if k == 0 and name in SHORT_SYMBOLIC else pytest.mark.long)
    for name in RIGID
    for k in range(2)
]
_STRESS_FNS: dict = {}


@pytest.mark.parametrize(("name", "sample"), SYMBOLIC_CASES)
def test_generated_matches_symbolic(derived, name, sample):
    """g.displacement_hat / g.stress_hat vs d.displacement_hat() / stress_hat (30 digits):
    <= 1e-12 relative, normwise over r per component and per p.

    Random admissible parameters (``sample``: one of two sets per spec, 5 r times 12 p each);
    p on the hyperbola, left of the imaginary axis and random;
    f = -1 + 1/(1 + p^0.3); eps = 1e-3.  Two loads: the step U0hat = 1/p, U0init = 1 (for
    which T_2 = -(p^2 U0hat - p U0init)/f vanishes identically, so the eps-term is not seen)
    and u0 = exp(-0.7 t), U0hat = 1/(p + 0.7), which exercises the second order.  The stress
    reference is the stress_hat assembly (``derived.stress_hat_assembled``), checked against
    ``Derivation.stress_hat()`` in test_stress_hat_is_the_documented_assembly.
    """
    g = module(name)
    if name not in _STRESS_FNS:
        st = derived.stress_hat_assembled(name)
        _STRESS_FNS[name] = sp.lambdify(
            HAT_ARGS, [st[c] for c in COMPONENTS], modules="mpmath", cse=True
        )
    stress_fn = _STRESS_FNS[name]
    disp_fn = derived.displacement_hat_mp(name)
    worst = 0.0
    for nu, b, b1, r, p in _samples(name)[sample : sample + 1]:
        f = -1 + 1 / (1 + p**0.3)
        for U0hat_of, U0init in LOADS.values():
            U0hat = U0hat_of(p)
            args = (r[:, None], p[None, :], nu, b, b1, f[None, :], U0hat[None, :], U0init, EPS)
            gd, gs = g.displacement_hat(*args), g.stress_hat(*args)
            assert gd.shape == (2, r.size, p.size) and gs.shape == (4, r.size, p.size)
            rd = np.empty(gd.shape, complex)
            rs = np.empty(gs.shape, complex)
            with mpmath.workdps(30):
                for i, ri in enumerate(r):
                    for j, pj in enumerate(p):
                        vals = [_mp(x) for x in (ri, pj, nu, b, b1, f[j], U0hat[j], U0init, EPS)]
                        rd[:, i, j] = [complex(x) for x in disp_fn(*vals)]
                        rs[:, i, j] = [complex(x) for x in stress_fn(*vals)]
            worst = max(worst, _normwise_error(gd, rd, "displacement"))
            worst = max(worst, _normwise_error(gs, rs, "stress"))
    print(f"{name} (set {sample}): generated vs symbolic, max normwise relative error {worst:.1e}")
    assert worst <= 1e-12


#: plane_stress and as_printed (the paper's fields with other constants or boundary signs, ~20
#: CPU-s together) in make test-long
FIELD_CASES = [
    pytest.param(name, order, marks=pytest.mark.long)
    if name in ("plane_stress", "as_printed")
    else (name, order)
    for name in RIGID
    for order in range(1, SPECS[name].orders + 1)
]
_FIELD_FNS: dict = {}


@pytest.mark.parametrize(("name", "order"), FIELD_CASES)
def test_generated_unit_fields_are_accurate(derived, name, order):
    """g.fields: each order's W_k and S_k vs the symbolic fields (constants resolved, 30 digits)
    at the corners of the parameter box, normwise over r per component, <= FIELD_TOL.
    """
    g = module(name)
    if name not in _FIELD_FNS:
        d, cv = derived(name), derived.constant_values(name)
        exprs = [
            e.xreplace(cv)
            for fld in d.fields
            for e in (fld.u, fld.v, *(fld.stress[c] for c in COMPONENTS))
        ]
        _FIELD_FNS[name] = sp.lambdify((S.r, S.nu, S.b, S.b1), exprs, modules="mpmath", cse=True)
    fn = _FIELD_FNS[name]
    worst = 0.0
    for nu, b, q in CORNERS:
        b1 = b * q
        r = np.linspace(b, b1, 7)
        r[-1] = b1
        disp, stress = g.fields(r, nu, b, b1)
        got = np.concatenate([disp[order - 1], stress[order - 1]])  # (6, r)
        with mpmath.workdps(30):
            ref = np.array(
                [[float(x) for x in fn(*(mpmath.mpf(v) for v in (ri, nu, b, b1)))] for ri in r]
            ).T[6 * (order - 1) : 6 * order]
        for c in range(6):
            size = np.max(np.abs(ref[c]))
            err = np.max(np.abs(got[c] - ref[c]))
            if size == 0:
                assert err == 0
                continue
            worst = max(worst, err / size)
    print(f"{name} W_{order}, S_{order}: max normwise relative error {worst:.1e} at the corners")
    assert worst <= FIELD_TOL


def test_stress_hat_is_the_documented_assembly(derived):
    """Derivation.stress_hat() itself (slow) equals the assembly used above, at 30 digits."""
    name = "paper"
    slow = derived.stress_hat(name)
    fast = derived.stress_hat_assembled(name)
    assert set(slow) == set(fast) == set(COMPONENTS)
    fn = sp.lambdify(
        HAT_ARGS,
        [*(slow[c] for c in COMPONENTS), *(fast[c] for c in COMPONENTS)],
        modules="mpmath",
        cse=True,
    )
    rng = random.Random("stress-hat")
    with mpmath.workdps(30):
        for _ in range(5):
            b = mpmath.mpf(rng.uniform(0.1, 0.3))
            b1 = b * mpmath.mpf(rng.uniform(1.02, 1.2))
            p = mpmath.mpc(rng.uniform(-3, 5), rng.uniform(-20, 20))
            vals = (
                b + (b1 - b) * mpmath.mpf(rng.random()),
                p,
                mpmath.mpf(rng.uniform(0.25, 0.49)),
                b,
                b1,
                -1 + 1 / (1 + p ** mpmath.mpf("0.3")),
                1 / (p + 1),
                mpmath.mpf(1),
                mpmath.mpf("1e-3"),
            )
            out = fn(*vals)
            for c in range(4):
                assert abs(out[c] - out[4 + c]) <= mpmath.mpf("1e-25") * (abs(out[4 + c]) + 1e-30)


# ---------------------------------------------------------------------------------------
# Broadcasting: batched == loop over scalars
# ---------------------------------------------------------------------------------------
def _close(batched, scalar, where):
    """Equal up to rounding: per (order/component) row, relative to the row's largest value.

    Vectorised and scalar NumPy kernels may differ in the last bit; the eps^1 fields are
    formed with cancellation (~1e2), hence the normwise 1e-12.
    """
    lead = int(np.prod(batched.shape[: batched.ndim - 2]))  # (orders, components) or components
    rows_b, rows_s = batched.reshape(lead, -1), scalar.reshape(lead, -1)
    for k, (x, y) in enumerate(zip(rows_b, rows_s, strict=True)):
        assert np.max(np.abs(x - y)) <= 1e-12 * np.max(np.abs(y)), f"{where}, row {k}"


@pytest.mark.parametrize("name", RIGID)
def test_batched_equals_scalar_loop(name):
    """Outputs take the broadcast shape and equal a loop over scalars."""
    g = module(name)
    b, b1 = 0.2122, 0.2298
    r = np.linspace(b, b1, 5).reshape(5, 1)
    nu = np.array([[0.3, 0.45, 0.49]])
    disp, stress = g.fields(r, nu, b, b1)
    assert disp.shape == (g.ORDERS, 2, 5, 3)
    assert stress.shape == (g.ORDERS, 4, 5, 3)
    loop_d = np.empty_like(disp)
    loop_s = np.empty_like(stress)
    for i in range(5):
        for j in range(3):
            d1, s1 = g.fields(r[i, 0], nu[0, j], b, b1)
            assert d1.shape == (g.ORDERS, 2) and s1.shape == (g.ORDERS, 4)
            loop_d[:, :, i, j], loop_s[:, :, i, j] = d1, s1
    _close(disp, loop_d, "fields: displacement")
    _close(stress, loop_s, "fields: stress")  # an all-zero row must be exactly zero
    if g.PLANE == "stress":  # a constant output still has the broadcast shape
        assert np.all(stress[:, 3] == 0)

    # complex p, broadcast against r; and the time factors, incl. the constant T_1 = U0hat
    p = np.array([[2.0 + 1.0j, -0.5 + 3.0j, 7.0 - 2.0j, 0.3 + 0.0j]])
    f = -1 + 1 / (1 + p**0.3)
    rr = r[:, :1]
    dh = g.displacement_hat(rr, p, 0.45, b, b1, f, 1 / (p + 0.7), 1.0, 1e-3)
    sh = g.stress_hat(rr, p, 0.45, b, b1, f, 1 / (p + 0.7), 1.0, 1e-3)
    assert dh.shape == (2, 5, 4) and sh.shape == (4, 5, 4)
    assert np.iscomplexobj(dh) and np.iscomplexobj(sh)
    loop_dh = np.empty_like(dh)
    loop_sh = np.empty_like(sh)
    for i in range(5):
        for j in range(4):
            pj, fj = p[0, j], f[0, j]
            loop_dh[:, i, j] = g.displacement_hat(
                rr[i, 0], pj, 0.45, b, b1, fj, 1 / (pj + 0.7), 1.0, 1e-3
            )
            loop_sh[:, i, j] = g.stress_hat(
                rr[i, 0], pj, 0.45, b, b1, fj, 1 / (pj + 0.7), 1.0, 1e-3
            )
    _close(dh, loop_dh, "displacement_hat")
    _close(sh, loop_sh, "stress_hat")
    if g.PLANE == "stress":
        assert np.all(sh[3] == 0)
    T = g.time_factors(p.reshape(4, 1), f.reshape(4, 1), 2.5, np.array([[0.0, 1.0, 2.0]]))
    assert T.shape == (g.ORDERS, 4, 3)
    assert np.all(T[0] == 2.5)  # T_1 = U0hat, a constant, broadcast
    assert g.time_factors(p.ravel(), -0.5, 1.0, 1.0).shape == (g.ORDERS, 4)
    assert g.order0_constants(np.array([0.3, 0.4, 0.45]), np.array([[0.2], [0.25]]), 0.3).shape == (
        4,
        2,
        3,
    )
    assert g.basis(r, nu).shape == (4, 2, 5, 3)
    assert g.basis_dr(r, nu).shape == (4, 2, 5, 3)


# ---------------------------------------------------------------------------------------
# Self-contained modules, reproducible headers
# ---------------------------------------------------------------------------------------
IMPORT_PROBE = """
import sys
before = set(sys.modules)
import pdlsym_generated
for mod in sorted(pdlsym_generated.MODULES.values()):
    __import__(mod)
m = pdlsym_generated.load("paper")
m.stress_hat(0.22, 1.0 + 1.0j, 0.3, 0.21, 0.23, -0.5, 1.0, 1.0, 1e-3)
print("\\n".join(sorted(set(sys.modules) - before)))
"""


def test_generated_modules_import_only_numpy_and_stdlib(tmp_path):
    res = subprocess.run(
        [sys.executable, "-c", IMPORT_PROBE],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    new = set(res.stdout.split())
    assert "pdlsym_generated.paper" in new  # the probe really imported the modules
    tops = {m.split(".")[0] for m in new}
    assert "sympy" not in tops and "jinja2" not in tops and "pdlsym_derivation" not in tops
    foreign = sorted(
        t
        for t in tops
        if t not in sys.stdlib_module_names
        and t not in {"numpy", "pdlsym_generated"}
        and not t.startswith("_")
    )
    assert not foreign, f"generated modules pulled in {foreign}"


@pytest.mark.parametrize("name", RIGID)
def test_generated_modules_carry_the_numerics_verbatim(name):
    """Each rigid-wall module holds the emitted part of every file of derivation/emitted/ once,
    byte for byte (the generated module is ruff-formatted as a whole: the sources are already
    formatted, with the same line length), and that part imports nothing."""
    text = (GENERATED / f"{name}.py").read_text()
    for file in emitted.MODEL_NUMERICS:
        body = emitted.verbatim(file)
        assert text.count(body) == 1, f"{name}.py lacks the verbatim text of emitted/{file}"
        tree = ast.parse(body)
        assert not [n for n in ast.walk(tree) if isinstance(n, ast.Import | ast.ImportFrom)]
    # the names the numerics call are the module's own (printed from the derivation)
    g = module(name)
    for attr in (
        "_system",
        "_SYSTEM_CONSTANT",
        "_SYSTEM_VARIABLE",
        "_DATA",
        "_POWER",
        "_closed_form",
    ):
        assert hasattr(g, attr), attr
    assert len(g._SYSTEM_CONSTANT) == 32 and len(g._system(np.array([0.1]))) == len(
        g._SYSTEM_VARIABLE
    )


def test_verbatim_needs_the_mark_once(tmp_path, monkeypatch):
    monkeypatch.setattr(emitted, "HERE", tmp_path)
    (tmp_path / "none.py").write_text("x = 1\n")
    (tmp_path / "two.py").write_text(emitted.MARK * 2)
    (tmp_path / "ok.py").write_text(f"import numpy as np\n\n{emitted.MARK}\n\nx = np.pi\n\n")
    for bad in ("none.py", "two.py"):
        with pytest.raises(ValueError, match="exactly once"):
            emitted.verbatim(bad)
    assert emitted.verbatim("ok.py") == "x = np.pi\n"


@pytest.mark.parametrize("path", sorted(GENERATED.glob("*.py")), ids=lambda p: p.name)
def test_generated_source_imports(path):
    tree = ast.parse(path.read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            imported.add((node.module or "").split(".")[0])
    assert imported <= {"numpy", "importlib"}, imported


DATE_LIKE = re.compile(
    r"\b(19|20)\d\d[-/.](0[1-9]|1[0-2])[-/.]\d\d\b|\b\d\d?:\d\d(:\d\d)?\b"
    r"|\b(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)[a-z]* \d{1,2}\b"
)


@pytest.mark.parametrize("path", sorted(GENERATED.glob("*.py")), ids=lambda p: p.name)
def test_header_is_reproducible_and_names_its_inputs(path):
    text = path.read_text()
    header = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        header.append(line)
    head = "\n".join(header)
    assert len(header) >= 3, "no header"
    for needle in ("/work", str(ROOT), "/tmp/", "/Users/", "C:\\"):
        assert needle not in text, f"machine path {needle!r} in {path.name}"
    assert "home" not in head.lower()
    assert not DATE_LIKE.search(head), f"timestamp-like text in header: {DATE_LIKE.search(head)}"
    m = re.search(r"from template (\S+)", head)
    assert m and (codegen.TEMPLATES / m.group(1)).exists(), head
    assert re.search(rf"^# sympy: {re.escape(sp.__version__)}$", head, re.M), head
    assert re.search(r"^# inputs-sha256: [0-9a-f]{64}$", head, re.M), head
    if path.name == "__init__.py":
        return
    m = re.search(r"^# spec: (.*)$", head, re.M)
    assert m, head
    fields = dict(item.split("=", 1) for item in m.group(1).split())
    spec = SPECS[path.stem]
    assert fields == {k: str(v) for k, v in spec.as_dict().items()}


# ---------------------------------------------------------------------------------------
# The committed files are what the derivation renders now
# ---------------------------------------------------------------------------------------
def test_generated_files_are_up_to_date(rendered):
    committed = sorted(p.name for p in GENERATED.glob("*.py"))
    assert sorted(rendered) == committed, (
        f"generated/ holds {committed}, the specs render {sorted(rendered)}: run `make generate`"
    )
    stale = [n for n, text in rendered.items() if text.encode() != (GENERATED / n).read_bytes()]
    if stale:
        diffs = "".join(codegen.stale(rendered, GENERATED))
        pytest.fail(f"generated/ is stale ({', '.join(stale)}): run `make generate`\n{diffs}")


@pytest.mark.long  # a second derivation of the paper spec, in another interpreter (~20 CPU-s)
def test_render_is_independent_of_hash_seed(hashseed_render, rendered):
    """The paper module rendered (without the cache) in a fresh interpreter with another
    PYTHONHASHSEED is byte for byte this process's fresh render of it."""
    seed, rc, out, err = hashseed_render()
    assert rc == 0, f"PYTHONHASHSEED={seed}: {err[-3000:]}"
    here = os.environ.get("PYTHONHASHSEED", "random")
    assert seed != here
    a, b = rendered["paper.py"].encode(), out
    assert b.startswith(b"# Generated by pdlsym_derivation")
    if a != b:
        import difflib

        diff = "".join(
            difflib.unified_diff(
                a.decode().splitlines(keepends=True),
                b.decode().splitlines(keepends=True),
                fromfile=f"PYTHONHASHSEED={here} (this process)",
                tofile=f"PYTHONHASHSEED={seed}",
            )
        )
        pytest.fail(f"rendering depends on the hash seed:\n{diff}")


# ---------------------------------------------------------------------------------------
# pdlsym generate
# ---------------------------------------------------------------------------------------
def test_generate_check_detects_a_modified_file(rendered, tmp_path):
    out = tmp_path / "generated"
    out.mkdir()
    for name, text in rendered.items():
        (out / name).write_text(text)
    ok = pdlsym("generate", "--check", "--out", str(out), cwd=tmp_path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    target = out / "paper.py"
    lines = target.read_text().splitlines(keepends=True)
    original = lines[40]
    lines[40] = "# edited by hand\n"
    edited = "".join(lines)
    target.write_text(edited)
    res = pdlsym("generate", "--check", "--out", str(out), cwd=tmp_path)
    assert res.returncode == 1, res.stdout + res.stderr
    assert re.search(r"^--- .*paper\.py", res.stdout, re.M)
    assert re.search(r"^\+\+\+ .*paper\.py", res.stdout, re.M)
    assert re.search(r"^@@ ", res.stdout, re.M)
    assert "-# edited by hand\n" in res.stdout and f"+{original}" in res.stdout
    others = [n for n in rendered if n != "paper.py"]
    assert not any(re.search(rf"^--- .*{re.escape(n)}", res.stdout, re.M) for n in others)
    assert "make generate" in res.stderr
    assert "Traceback" not in res.stderr
    assert target.read_text() == edited  # --check never writes


def test_generate_writes_files_atomically(rendered, tmp_path):
    out = tmp_path / "new"
    out.mkdir()
    (out / "old_spec.py").write_text("# Generated by pdlsym_derivation.codegen -- gone\n")
    (out / "notes.py").write_text("# not generated\n")
    res = pdlsym("generate", "--out", str(out), cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    entries = sorted(p.name for p in out.iterdir())
    assert entries == sorted([*rendered, "notes.py"])  # no temp files, stale module removed
    for name, text in rendered.items():
        assert (out / name).read_text() == text
    stamps = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    again = pdlsym("generate", "--out", str(out), cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == stamps  # unchanged: untouched


@pytest.mark.parametrize(
    ("toml", "key"),
    [("harmonik = 1\n", "harmonik"), ("orders = 0\n", "orders")],
    ids=["unknown-key", "bad-value"],
)
def test_generate_rejects_a_bad_spec(tmp_path, toml, key):
    spec = tmp_path / "bad.toml"
    spec.write_text(toml)
    out = tmp_path / "out"
    res = pdlsym("generate", "--spec", str(spec), "--out", str(out), cwd=tmp_path)
    assert res.returncode == 2, res.stdout + res.stderr
    lines = [line for line in res.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, res.stderr
    assert key in lines[0]
    assert "Traceback" not in res.stderr + res.stdout
    assert not out.exists()


def test_orders_up_to_six_are_accepted_and_seven_refused_by_name():
    """Issue 30: orders 1..6 generate (bench/regen.py times them; README's regeneration table)."""
    assert [Spec(orders=k).orders for k in range(1, 7)] == list(range(1, 7))
    for bad in (0, 7):
        with pytest.raises(ValueError, match=rf"orders={bad} is out of range: .*1 <= orders <= 6"):
            Spec(orders=bad)


def test_builtin_specs_are_the_spec_files():
    """The byte comparison above covers every spec file (and nothing else)."""
    assert sorted(SPECS) == sorted(p.stem for p in SPEC_DIR.glob("*.toml"))
    assert SPECS["paper"] == Spec()


# ---------------------------------------------------------------------------------------
# pdlsym generate --spec: adds its module, never removes or overwrites what it did not produce
# ---------------------------------------------------------------------------------------
#: a small spec that is not built in (one order: cheap to derive and render)
EXTRA_TOML = 'harmonic = 1\norders = 1\nplane = "strain"\nboundary = "rigid"\n'
FIELDS_PROBE = (
    "import importlib, sys\n"
    "sys.path.insert(0, sys.argv[1])\n"
    "pkg = importlib.import_module(sys.argv[2])\n"
    "m = pkg.load('extra')\n"
    "assert m.__file__.startswith(sys.argv[1]), m.__file__\n"
    "disp, stress = m.fields(0.22, 0.45, 0.21, 0.23)\n"
    "assert disp.shape == (1, 2) and stress.shape == (1, 4)\n"
    "print(' '.join(sorted(pkg.MODULES)))\n"
)


#: the tests of the "extra" spec on the worker of the ``rendered`` fixture: there the paper
#: spec is derived already (the extra spec shares its steps 1-6, ``pipeline._operator_steps``),
#: and the full ``generate --check`` finds every built-in module in the render cache
EXTRA_GROUP = pytest.mark.xdist_group(name="render_all")


@pytest.fixture(scope="module")
def extra_spec(tmp_path_factory):
    path = tmp_path_factory.mktemp("specs") / "extra.toml"
    path.write_text(EXTRA_TOML)
    return path


def _snapshot(directory):
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())}


@EXTRA_GROUP
def test_generate_spec_into_generated_adds_only_its_module(
    rendered, extra_spec, tmp_path, monkeypatch
):
    """Without --out, --spec X writes X's module into generated/ and lists it in MODULES next
    to the modules already there (the old behaviour deleted every other module)."""
    from pdlsym import cli

    gen = tmp_path / "pdlsym_generated"
    gen.mkdir()
    for path in GENERATED.glob("*.py"):
        (gen / path.name).write_bytes(path.read_bytes())
    before = _snapshot(gen)
    monkeypatch.setattr(rendercache, "DEFAULT_OUT", gen)
    assert cli.main(["generate", "--spec", str(extra_spec)]) == 0
    after = _snapshot(gen)
    assert set(after) == set(before) | {"extra.py"}
    assert all(after[n] == before[n] for n in before if n != "__init__.py")
    res = subprocess.run(
        [sys.executable, "-c", FIELDS_PROBE, str(tmp_path), "pdlsym_generated"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == sorted([*NAMES, "extra"])
    # --check of that spec alone is happy; the full check reports the foreign module
    assert cli.main(["generate", "--check", "--spec", str(extra_spec)]) == 0
    assert cli.main(["generate", "--check"]) == 1


def test_generate_spec_refuses_to_replace_a_builtin_module(tmp_path, monkeypatch, capsys):
    from pdlsym import cli

    gen = tmp_path / "generated"
    gen.mkdir()
    (gen / "paper.py").write_bytes((GENERATED / "paper.py").read_bytes())
    monkeypatch.setattr(rendercache, "DEFAULT_OUT", gen)
    spec = tmp_path / "paper.toml"
    spec.write_text("harmonic = 2\n")  # named like the built-in spec, but another model
    assert cli.main(["generate", "--spec", str(spec)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "paper" in err[0] and "--out" in err[0], err
    assert _snapshot(gen) == {"paper.py": (GENERATED / "paper.py").read_bytes()}


@EXTRA_GROUP
def test_generate_out_dir_is_a_package_of_its_own(extra_spec, tmp_path):
    """--out DIR: the modules load from DIR (not from pdlsym_generated), a second --spec run
    keeps the first one's module, and a file pdlsym did not write is never overwritten."""
    out = tmp_path / "mygen"
    res = pdlsym("generate", "--spec", str(extra_spec), "--out", str(out), cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["__init__.py", "extra.py"]
    probe = subprocess.run(
        [sys.executable, "-c", FIELDS_PROBE, str(tmp_path), "mygen"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.split() == ["extra"]

    # another spec into the same directory: added, the first module kept and still listed
    other = tmp_path / "paper.toml"
    other.write_text((SPEC_DIR / "paper.toml").read_text())
    res = pdlsym("generate", "--spec", str(other), "--out", str(out), cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["__init__.py", "extra.py", "paper.py"]
    assert 'f"{__name__}.extra"' in (out / "__init__.py").read_text()
    assert (out / "paper.py").read_text() == (GENERATED / "paper.py").read_text()

    # a hand-written __init__.py is not replaced
    (out / "__init__.py").write_text("# my package\n")
    res = pdlsym("generate", "--spec", str(extra_spec), "--out", str(out), cwd=tmp_path)
    assert res.returncode == 2, res.stdout + res.stderr
    assert "not generated by pdlsym" in res.stderr and "Traceback" not in res.stderr
    assert (out / "__init__.py").read_text() == "# my package\n"


@EXTRA_GROUP
def test_render_without_ruff_is_unformatted_valid_and_says_so(monkeypatch):
    """Without the pinned ruff the output is left unformatted, deterministically, and its
    header says so; the code is the same (the formatter only moves whitespace)."""
    spec = Spec.from_dict(
        {"name": "extra", "harmonic": 1, "orders": 1, "plane": "strain", "boundary": "rigid"}
    )
    formatted = codegen.render_spec(spec, use_cache=False)
    monkeypatch.setattr(codegen, "formatter", lambda: None)
    plain = codegen.render_spec(spec, use_cache=False)
    assert plain == codegen.render_spec(spec, use_cache=False)
    assert "# format: none (ruff==" in plain and "# format: ruff " in formatted
    assert ast.dump(ast.parse(plain)) == ast.dump(ast.parse(formatted))
