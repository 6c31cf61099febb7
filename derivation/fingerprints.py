"""Numeric fingerprints of every derived quantity (after NRPy's trusted values).

A fingerprint is the value of one derived *symbolic* quantity at fixed, seeded parameter points,
to :data:`DIGITS` significant digits: operators applied to fixed test functions, the Laplace
coefficients B_ij, the characteristic polynomial and basis functions, the particular-solution
coefficients of (2.13), the constants gamma_k and the higher-order constants, the unit fields
W_k, the stress amplitudes S_k and the time factors T_k of :mod:`pdlsym_derivation.pipeline`.
They are read from the :class:`~pdlsym_derivation.pipeline.Derivation`, never from the generated
NumPy code, so a change of code representation leaves them alone while a model edit changes
exactly the quantities it reaches.  Each quantity records the step 1-8 it belongs to.

The higher-order constants are evaluated nested, as they are defined: gamma_k first, then the
constants of W_2 with the numbers of gamma_k, and so on (equal to the resolved expressions, at
:data:`WORK_DPS` working digits, without building them).

``python -m pdlsym_derivation.fingerprints --update DIR`` (``make fingerprints``) rewrites the
committed files ``DIR/<spec>.json``; nothing else writes them.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import re
import sys
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import mpmath as mp
import sympy as sp

from . import symbols as S
from .motion import lame
from .pipeline import Derivation, field_constants
from .stresses import COMPONENTS

#: significant digits stored and compared
DIGITS = 30
#: working precision of the evaluation (the boundary-value problem loses ~5 digits near nu = 1/2)
WORK_DPS = 60
#: relative agreement two fingerprints must reach to count as equal
RTOL = mp.mpf(10) ** (5 - DIGITS)
SEED = 18
N_POINTS = 2
FORMAT = 1

#: fixed smooth test functions the operators are applied to
W_RPHI = sp.exp(S.r / 3) * sp.cos(S.phi + sp.Rational(1, 5)) + S.r**3 * sp.sin(2 * S.phi)
W_R = (sp.exp(S.r / 3), S.r ** sp.Rational(5, 2) * sp.log(S.r + 1))

STEP_TITLES = {
    1: "constitutive law, strains, equations of motion, dimensionless form (2.1)-(2.4)",
    2: "separation of the angle (2.5)-(2.6)",
    3: "Laplace transform (2.7)-(2.8)",
    4: "eps-expansion and hierarchy (2.9)-(2.11), time factors",
    5: "characteristic polynomial and basis (2.12)",
    6: "particular solutions (2.13)",
    7: "boundary conditions (2.14) and constants",
    8: "stresses",
}


def _rational(rng: random.Random, lo: float, hi: float) -> sp.Rational:
    return sp.Rational(rng.randint(round(lo * 10**4), round(hi * 10**4)), 10**4)


def points(seed: int = SEED, n: int = N_POINTS) -> list[dict[sp.Symbol, sp.Expr]]:
    """``n`` seeded parameter points (exact rationals; p, f and the load complex)."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        b = _rational(rng, 0.1, 0.3)
        b1 = b + _rational(rng, 0.01, 0.1)
        pt = {
            S.nu: _rational(rng, 0.2, 0.49),
            S.b: b,
            S.b1: b1,
            S.r: b + (b1 - b) * _rational(rng, 0.1, 0.9),
            S.phi: _rational(rng, 0.1, 1.4),
            S.p: _rational(rng, -2, 2) + sp.I * _rational(rng, 0.5, 3),
            S.f: _rational(rng, -1, -0.2) + sp.I * _rational(rng, -0.5, 0.5),
            S.U0hat: _rational(rng, 0.5, 2) + sp.I * _rational(rng, -1, 1),
            S.U0init: _rational(rng, 0.1, 1),
            S.eps: _rational(rng, 0.1, 1),
            S.E0: _rational(rng, 0.5, 2),
            S.rho: _rational(rng, 0.5, 2),
            S.h: _rational(rng, 0.5, 2),
            S.t0: _rational(rng, 0.5, 2),
        }
        for k in range(1, 5):  # the symbolic constants of (2.12)-(2.13), gamma_k as symbols
            pt[S.c(0, k)] = _rational(rng, -1, 1) + sp.I * _rational(rng, -1, 1)
            pt[S.pconst(k)] = _rational(rng, -1, 1)
        for order in range(1, 5):  # stand-ins for the constants of W_order in step 6
            for s_ in field_constants(order):
                pt[s_] = _rational(rng, -1, 1)
        out.append(pt)
    return out


@dataclass(frozen=True)
class Quantity:
    """A derived quantity and its step.

    ``nested``: the field constants in ``expr`` take their derived values (steps 7-8), not the
    seeded numbers that stand for them upstream (the particular parts of step 6).
    """

    name: str
    step: int
    expr: sp.Expr
    nested: bool = False


def probe_index(fn) -> int:
    """The fixed index of an unknown function's test function, read from its *name*.

    u0k, v0k (the unknowns of the eps-order k) get 2k - 2, 2k - 1 for k = 1, 2 and 2k, 2k + 1
    from k = 3 on; the initial displacements u2, v2 get 4, 5.  The index of a function never
    depends on which other functions are present, so adding an eps-order leaves the
    fingerprints of the existing orders alone (an index by position shifted u2, v2 onto other
    test functions and reported the unchanged hierarchy eps^1 as changed).  For orders <= 2
    the indices are those of the earlier positional scheme, so the committed values hold.
    """
    name = fn.__name__
    if name in ("u2", "v2"):
        return 4 + (name == "v2")
    m = re.fullmatch(r"([uv])0(\d+)", name)
    if m is None:
        raise ValueError(f"no test function for the unknown {name!r}")
    k, comp = int(m.group(2)), int(m.group(1) == "v")
    return 2 * k - 2 + comp if k <= 2 else 2 * k + comp


#: the test functions of u2, v2 in the Laplace coefficients B_ij (step 3), fixed by name
_B_INDEX = {S.u2: 0, S.v2: 1}


def _functions_to_tests(expr: sp.Expr, funcs: Iterable, index=None) -> sp.Expr:
    """Replace unknown functions of r by the fixed test functions (then evaluate derivatives);
    each function's test function follows from its name (:func:`probe_index`, or ``index``)."""
    index = index or probe_index
    tests = [W_R[0], W_R[1], W_R[0] * S.r, W_R[1] / S.r]
    sub = {fn(S.r): tests[i % len(tests)] * (1 + i) for fn in funcs for i in [index(fn)]}
    return sp.sympify(expr).subs(sub).doit()


def quantities(d: Derivation) -> list[Quantity]:
    """Every fingerprinted quantity of ``d``, in derivation order."""
    q: list[Quantity] = []

    def add(name: str, step: int, expr: sp.Expr, nested: bool = False) -> None:
        q.append(Quantity(name, step, sp.sympify(expr), nested))

    # step 1
    lam, mu = lame(d.spec.plane)
    add("lame_lambda", 1, lam)
    add("lame_mu", 1, mu)
    for i in range(2):
        for j in range(2):
            add(f"a{i + 1}{j + 1}[w]", 1, d.motion.a[i][j](W_RPHI))
    add("inertia", 1, d.motion.inertia)
    add("eps_definition", 1, d.motion.eps_definition)
    # step 2
    for i in range(2):
        for j in range(2):
            add(f"A{i + 1}{j + 1}[w]", 2, d.separated.A[i][j](W_R[0]))
    # step 3
    for i in range(2):
        for k, c in d.laplace.B[i].items():
            add(f"B{i + 1}{k}", 3, _functions_to_tests(c, (S.u2, S.v2), _B_INDEX.__getitem__))
    # step 4
    for i in range(2):
        for j in range(2):
            add(f"C{i + 1}{j + 1}[w]", 4, d.hierarchy.C[i][j](W_R[1]))
    funcs = [fn for pair in d.hierarchy.unknowns for fn in pair] + [S.u2, S.v2]
    for k, eqs in enumerate(d.hierarchy.equations):
        for i, e in enumerate(eqs):
            add(f"hierarchy eps^{k}:eq{i + 1}", 4, _functions_to_tests(e, funcs))
    for k, T in enumerate(d.time_factors, start=1):
        add(f"T{k}", 4, T)
    # step 5
    k_ = sp.Symbol("k")
    for kv in (sp.Rational(7, 3), sp.Rational(-5, 2)):
        add(f"charpoly(k={kv})", 5, d.homogeneous.charpoly.subs(k_, kv))
    for j, bf in enumerate(d.homogeneous.basis, start=1):
        u, v = bf.components()
        add(f"basis{j}_u", 5, u)
        add(f"basis{j}_v", 5, v)
    add("(2.12) u01", 5, d.general[0])  # with the seeded c0k
    add("(2.12) v01", 5, d.general[1])
    # step 6
    for comp, coeffs in d.coefficients2().items():
        letter = "b" if comp == "u" else "f"
        for (m, j), c in coeffs.items():
            add(f"(2.13) {letter}[r^{m} ln^{j} r]", 6, c)
    for fld in d.fields[1:]:  # particular parts, with the previous constants as symbols
        add(f"P{fld.order}_u", 6, fld.particular[0])
        add(f"P{fld.order}_v", 6, fld.particular[1])
    # step 7: the boundary system, one condition per name: the condition's left-hand side on
    # the general solution (2.12) (seeded c0k) minus its order-0 unit data
    for name, row, data in d.boundary:
        add(name, 7, row - data)
    # steps 7 and 8: nested numeric constants
    for fld in d.fields:
        for s_, c in zip(field_constants(fld.order), fld.constants, strict=True):
            add(s_.name, 7, c, nested=True)
        add(f"W{fld.order}_u", 7, fld.u, nested=True)
        add(f"W{fld.order}_v", 7, fld.v, nested=True)
    for fld in d.fields:
        for key in COMPONENTS:
            add(f"S{fld.order}_{key}", 8, fld.stress[key], nested=True)
    return q


def nested_point(d: Derivation, pt: dict) -> dict:
    """``pt`` with every field constant replaced by its number, computed order by order."""
    consts = {s_ for k in range(1, 5) for s_ in field_constants(k)}
    num = {k: v for k, v in pt.items() if k not in consts}
    for fld in d.fields:
        for s_, c in zip(field_constants(fld.order), fld.constants, strict=True):
            num[s_] = sp.sympify(c).xreplace(num).evalf(WORK_DPS)
    return num


def _number(x: sp.Expr) -> str | list[str]:
    with mp.workdps(WORK_DPS):
        z = mp.mpc(complex(0)) if x == 0 else mp.mpmathify(sp.N(x, WORK_DPS))
        if isinstance(z, mp.mpc) and z.imag == 0:
            z = z.real
        if isinstance(z, mp.mpc):
            return [
                mp.nstr(z.real, DIGITS, strip_zeros=False),
                mp.nstr(z.imag, DIGITS, strip_zeros=False),
            ]
        return mp.nstr(z, DIGITS, strip_zeros=False)


def _float_point(pt: dict) -> dict:
    return {k: sp.N(v, WORK_DPS) for k, v in pt.items()}


def compute(d: Derivation, seed: int = SEED) -> dict:
    """The fingerprint record of ``d``: {spec, digits, points, quantities: name -> step, values}."""
    pts = points(seed)
    fpts = [_float_point(pt) for pt in pts]
    npts = [nested_point(d, pt) for pt in fpts]
    out: dict = {}
    for qty in quantities(d):
        vals = []
        for pt in npts if qty.nested else fpts:
            e = qty.expr.xreplace(pt)
            if e.free_symbols:
                raise AssertionError(
                    f"fingerprint {qty.name}: unevaluated {sorted(map(str, e.free_symbols))}"
                )
            vals.append(_number(e))
        if qty.name in out:
            raise AssertionError(f"duplicate fingerprint name {qty.name}")
        out[qty.name] = {"step": qty.step, "values": vals}
    return {
        "format": FORMAT,
        "spec": d.spec.as_dict(),
        "digits": DIGITS,
        "seed": seed,
        "points": [{str(k): str(v) for k, v in pt.items()} for pt in pts],
        "quantities": out,
    }


def _mp(v: str | list[str]) -> mp.mpc:
    with mp.workdps(WORK_DPS):
        return mp.mpc(mp.mpf(v[0]), mp.mpf(v[1])) if isinstance(v, list) else mp.mpc(mp.mpf(v))


def same_value(a: str | list[str], b: str | list[str]) -> bool:
    x, y = _mp(a), _mp(b)
    with mp.workdps(WORK_DPS):
        scale = max(abs(x), abs(y))
        return abs(x - y) <= RTOL * scale or scale < mp.mpf(10) ** (-WORK_DPS + 10)


def changed(old: dict, new: dict) -> dict[str, list[str]]:
    """Names of the quantities that differ: {"changed", "added", "removed"} -> sorted names."""
    oq, nq = old["quantities"], new["quantities"]
    diff = [
        n
        for n in oq
        if n in nq
        and (
            len(oq[n]["values"]) != len(nq[n]["values"])
            or not all(map(same_value, oq[n]["values"], nq[n]["values"]))
        )
    ]
    return {
        "changed": sorted(diff),
        "added": sorted(set(nq) - set(oq)),
        "removed": sorted(set(oq) - set(nq)),
    }


def step_digest(record: dict, step: int, digits: int = 20) -> str:
    """A short hash of one step's fingerprints (values rounded to ``digits``)."""
    h = hashlib.sha256()
    for name, q in record["quantities"].items():
        if q["step"] != step:
            continue
        h.update(name.encode())
        for v in q["values"]:
            z = _mp(v)
            with mp.workdps(WORK_DPS):
                h.update(f"{mp.nstr(z.real, digits)},{mp.nstr(z.imag, digits)};".encode())
    return h.hexdigest()[:12]


def dumps(record: dict) -> str:
    return json.dumps(record, indent=1, ensure_ascii=False) + "\n"


def write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    from .pipeline import derive
    from .spec import builtin_specs

    ap = argparse.ArgumentParser(prog="python -m pdlsym_derivation.fingerprints")
    ap.add_argument("--update", metavar="DIR", required=True, help="write DIR/<spec>.json")
    args = ap.parse_args(argv)
    for spec in builtin_specs():
        if spec.outer != "rigid":  # a two-layer wall: derived by .bone, not fingerprinted here
            continue
        path = Path(args.update) / f"{spec.name}.json"
        new = compute(derive(spec))
        if path.is_file():
            diff = changed(json.loads(path.read_text()), new)
            summary = "; ".join(f"{k}: {', '.join(v)}" for k, v in diff.items() if v) or "unchanged"
        else:
            summary = "new"
        write_atomic(path, dumps(new))
        print(f"{path}: {len(new['quantities'])} quantities ({summary})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
