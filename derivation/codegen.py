"""Render the derivation into NumPy modules under ``generated/`` (SymForce-style pipeline).

derive(spec) -> context of plain strings (printer + CSE) -> Jinja2 templates -> files.
Templates never see a SymPy object.  Output is byte-stable: CSE temporaries come from a counter,
outputs are emitted in a fixed order, floats round-trip, and the header carries a hash of the
inputs (spec, templates, derivation sources, SymPy version) instead of a timestamp.  Files are
rendered in memory first and written atomically, only when their content changes.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import os
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import jinja2
import sympy as sp

from . import symbols as S
from .pipeline import GAMMA, derive, field_constants
from .printer import cse_blocks
from .spec import Spec, builtin_specs

HERE = Path(__file__).parent
TEMPLATES = HERE / "templates"
DEFAULT_OUT = HERE.parent / "generated"
CACHE_DIR = HERE.parent / ".cache" / "generate"
#: derivation modules the generated code does not depend on (kept out of the input hash)
NOT_INPUTS = {"audit.py"}
L1 = sp.Symbol("L1")  # log(b1) - log(b), printed as np.log1p((b1 - b)/b)
ETA = sp.Symbol("eta")  # 1/2 - nu, exact in floating point for 1/4 <= nu < 1/2 (Sterbenz)


@functools.lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def input_hash(spec: Spec | None) -> str:
    """sha256 of everything the output depends on."""
    h = hashlib.sha256()
    h.update(sp.__version__.encode())
    if spec is not None:
        h.update(spec.to_toml().encode())
    sources = [p for p in sorted(HERE.glob("*.py")) if p.name not in NOT_INPUTS]
    for path in sorted(TEMPLATES.glob("*.jinja")) + sources:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _factored_coefficients(p: sp.Expr) -> sp.Expr:
    """Write a polynomial as sum(monomial * factor(coefficient in eta))."""
    p = sp.expand(p)
    if p == 0:
        return p
    gens = sorted(p.free_symbols - {ETA}, key=str)
    gens += sorted((a for a in p.atoms(sp.log)), key=str)
    if not gens:
        return sp.factor(p)
    poly = sp.Poly(p, *gens)
    return sp.Add(
        *[
            sp.factor(c) * sp.Mul(*[g**k for g, k in zip(gens, m, strict=True)])
            for m, c in poly.terms()
        ]
    )


def _stable(e: sp.Expr) -> sp.Expr:
    """Rewrite for accuracy in double precision (thin ligament, near incompressibility).

    * log(b1) -> log(b) + L1 with L1 = log1p((b1 - b)/b), cancelling the log(b) terms: the
      difference of logs loses ~1.3 digits for b1/b = 1.08;
    * nu -> 1/2 - eta with eta = 0.5 - nu computed exactly, and every coefficient factored as a
      polynomial in eta: expanded polynomials in nu such as 16 nu^2 - 24 nu + 9 = (1 + 4 eta)^2
      cancel near nu = 1/2 (measured: 4e-8 relative error of sigma_rr at nu = 0.4999 before).
    """
    e = e.subs(sp.log(S.b1), sp.log(S.b) + L1).subs(S.nu, sp.Rational(1, 2) - ETA)
    num, den = sp.fraction(sp.together(e))
    return _factored_coefficients(num) / _factored_coefficients(den)


def _basis_desc(d) -> str:
    return repr(tuple((int(bf.exponent), bf.log_power) for bf in d.homogeneous.basis))


def context(spec: Spec) -> dict:
    d = derive(spec)
    gnames = [str(g) for g in GAMMA]
    gamma_lines = cse_blocks([(gnames, [_stable(g) for g in d.gamma])])

    comps = [bf.components() for bf in d.homogeneous.basis]
    bnames = [(f"phi{k + 1}_u", f"phi{k + 1}_v") for k in range(4)]
    basis_lines = cse_blocks(
        [([n for pair in bnames for n in pair], [c for pair in comps for c in pair])]
    )
    dnames = [(f"dphi{k + 1}_u", f"dphi{k + 1}_v") for k in range(4)]
    dcomps = [sp.diff(c, S.r) for pair in comps for c in pair]
    basis_dr_lines = cse_blocks([([n for pair in dnames for n in pair], dcomps)])

    blocks = [(gnames, [_stable(g) for g in d.gamma])]
    for fld in d.fields[1:]:
        qn = [str(q) for q in field_constants(fld.order)]
        blocks.append((qn, [_stable(c) for c in fld.constants]))
    names, exprs = [], []
    for fld in d.fields:
        k = fld.order
        names += [f"W{k}_u", f"W{k}_v"] + [f"S{k}_{c}" for c in ("rr", "pp", "rp", "zz")]
        exprs += [fld.u, fld.v] + [fld.stress[c] for c in ("rr", "pp", "rp", "zz")]
    blocks.append((names, [_stable(e) for e in exprs]))
    field_lines = cse_blocks(blocks)

    f0 = d.fields[0]
    order0_lines = cse_blocks(
        [
            (gnames, [_stable(g) for g in d.gamma]),
            (
                ["W1_u", "W1_v", "S1_rr", "S1_pp", "S1_rp", "S1_zz"],
                [
                    _stable(e)
                    for e in (
                        f0.u,
                        f0.v,
                        f0.stress["rr"],
                        f0.stress["pp"],
                        f0.stress["rp"],
                        f0.stress["zz"],
                    )
                ],
            ),
        ]
    )

    tnames = [f"T{k + 1}" for k in range(spec.orders)]
    time_lines = cse_blocks([(tnames, list(d.time_factors))])

    basis_latex = r",\quad ".join(
        rf"\phi_{k + 1} = \left({sp.latex(c[0])},\; {sp.latex(c[1])}\right)"
        for k, c in enumerate(comps)
    )
    return {
        "spec": spec,
        "spec_dict": repr(spec.as_dict()),
        "spec_line": " ".join(f"{k}={v}" for k, v in spec.as_dict().items()),
        "sympy_version": sp.__version__,
        "input_hash": input_hash(spec),
        "template": "model.py.jinja",
        "gamma_lines": gamma_lines,
        "gamma_names": gnames,
        "basis_lines": basis_lines,
        "basis_names": [", ".join(p) for p in bnames],
        "basis_dr_lines": basis_dr_lines,
        "basis_dr_names": [", ".join(p) for p in dnames],
        "field_lines": field_lines,
        "order0_lines": order0_lines,
        "time_lines": time_lines,
        "time_names": tnames,
        "basis_desc": _basis_desc(d),
        "basis_latex": basis_latex,
    }


def render_spec(spec: Spec, use_cache: bool = True) -> str:
    key = input_hash(spec)
    cached = CACHE_DIR / f"{spec.name}-{key}.py"
    if use_cache and cached.exists():
        return cached.read_text()
    text = environment().get_template("model.py.jinja").render(**context(spec))
    if use_cache:
        _atomic_write(cached, text)
    return text


def _render_one(args):
    spec, use_cache = args
    return spec.name + ".py", render_spec(spec, use_cache)


def render_all(
    specs: list[Spec] | None = None, *, use_cache: bool = True, jobs: int = 2
) -> dict[str, str]:
    """{filename: text} for every spec and the package __init__, rendered in memory."""
    specs = specs if specs is not None else builtin_specs()
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError(f"spec names must be unique: {names}")
    if jobs > 1 and len(specs) > 1:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            files = dict(pool.map(_render_one, [(s, use_cache) for s in specs]))
    else:
        files = dict(map(_render_one, [(s, use_cache) for s in specs]))
    files["__init__.py"] = (
        environment()
        .get_template("__init__.py.jinja")
        .render(
            template="__init__.py.jinja",
            sympy_version=sp.__version__,
            input_hash=hashlib.sha256("".join(input_hash(s) for s in specs).encode()).hexdigest(),
            names=sorted(names),
        )
    )
    return dict(sorted(files.items()))


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; generated files are ordinary sources
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def stale(files: dict[str, str], out: Path) -> list[str]:
    """Unified diffs between the rendered files and ``out`` (empty when up to date)."""
    diffs = []
    present = {p.name for p in out.glob("*.py")} if out.exists() else set()
    for name in sorted(set(files) | present):
        new = files.get(name, "")
        old = (out / name).read_text() if (out / name).exists() else ""
        if new != old:
            diffs.append(
                "".join(
                    difflib.unified_diff(
                        old.splitlines(keepends=True),
                        new.splitlines(keepends=True),
                        fromfile=f"{out.name}/{name} (committed)",
                        tofile=f"{out.name}/{name} (regenerated)",
                    )
                )
                or f"{name}: differs\n"
            )
    return diffs


def write(files: dict[str, str], out: Path) -> list[str]:
    """Write changed files atomically; remove generated modules no spec produces. Returns changed names."""
    out.mkdir(parents=True, exist_ok=True)
    changed = []
    for name, text in files.items():
        target = out / name
        if not target.exists() or target.read_text() != text:
            _atomic_write(target, text)
            changed.append(name)
    for p in out.glob("*.py"):
        if p.name not in files and p.read_text().startswith("# Generated by pdlsym_derivation"):
            p.unlink()
            changed.append(p.name)
    return changed
