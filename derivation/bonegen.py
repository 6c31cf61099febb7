"""Code-generation family ``outer = "bone"``: the ligament on compliant alveolar bone.

Prints into the template ``bone.py.jinja`` what its evaluators need from the Euler form of
the unit-field problem (:func:`.firstorder.euler_form`, the one the rigid-wall modules
print as ``_system``): in t = log r, for z = (U, V, r T_r, r T_phi), dz/dt = M z and
r (S_pp, S_zz) = Ot z, which hold in each layer with the layer's own Poisson's ratio (the
bone's M is the ligament's with nu -> nu_b: one derivation, evaluated twice).  M and the map
Y from z to the six outputs (U, V, S_rr, S_pp, S_rp, S_zz, times r for the stresses) are
printed as sum_j f_j(eta) C_j: a few scalar functions f_j of eta = 1/2 - nu (``_functions``,
rewritten for double precision by :func:`.printing.stable`) and constant matrices C_j
(``_COEFFS``), so that the module builds every M by one matrix product.

The exponential exp(M t) is the rigid-wall modules' one (:mod:`.emitted.expm`, emitted
verbatim: Cayley-Hamilton with the spectrum of M, which :func:`.firstorder.spectrum` derives
and checks to be the same integers for every nu).  The
two-layer problem itself (two propagators, the clamp, the interface) is solved in the
template's ``fields`` (docs/numerics.md, "Compliant bone"); :mod:`.bone` keeps its closed
form as the symbolic reference the tests substitute into.
"""

from __future__ import annotations

import sympy as sp

from .boundary import boundary_data
from .firstorder import spectrum
from .pipeline import derive
from .printing import (
    ETA,
    Family,
    PrintSpec,
    basis_desc,
    block,
    euler,
    helper,
    moduli_block,
    numerics,
    stable,
)
from .spec import Spec

#: the template of a bone module (with the macros of the rigid-wall template)
BONE_TEMPLATES = ("bone.py.jinja", "_macros.jinja")


def output_map(Ot: sp.Matrix) -> sp.Matrix:
    """Y (6 x 4): r-scaled outputs (U, V, r S_rr, r S_pp, r S_rp, r S_zz) = Y z."""
    e = sp.eye(4)
    return sp.Matrix.vstack(e[0, :], e[1, :], e[2, :], Ot[0, :], e[3, :], Ot[1, :])


def decompose(entries: list[sp.Expr]) -> tuple[list[sp.Expr], list[list[sp.Rational]]]:
    """``entries`` as sum_j c_ij f_j with f_0 = 1: the distinct non-constant entries up to a
    rational factor (in order of appearance) and the rational coefficients c (rows j)."""
    funcs: list[sp.Expr] = [sp.Integer(1)]
    coeffs: list[dict[int, sp.Rational]] = []
    for e in entries:
        e = sp.factor(sp.cancel(e))
        for j, f in enumerate(funcs):
            ratio = sp.cancel(e / f) if e != 0 else sp.Integer(0)
            if ratio.is_Rational:
                coeffs.append({j: ratio})
                break
        else:
            funcs.append(e)
            coeffs.append({len(funcs) - 1: sp.Integer(1)})
    table = [[c.get(j, sp.Integer(0)) for c in coeffs] for j in range(len(funcs))]
    return funcs, table


def _literal(c: sp.Rational) -> str:
    """A rational as a float literal, exact when it is dyadic (else correctly rounded)."""
    return repr(float(c))


def _nested(values, ncols: int) -> str:
    """A flat row-major matrix as nested tuple literals, ``ncols`` per row."""
    rows = [values[i : i + ncols] for i in range(0, len(values), ncols)]
    return "(" + ", ".join("(" + ", ".join(_literal(c) for c in r) + ")" for r in rows) + ")"


def build(spec: Spec, jobs: int = 1) -> PrintSpec:
    """The print spec of a bone ``spec`` (small blocks: ``jobs`` is not needed)."""
    d = derive(spec)
    eu = euler(spec)
    Y = output_map(eu.Ot)
    entries = [eu.M[i, j] for i in range(4) for j in range(4)]
    entries += [Y[i, j] for i in range(6) for j in range(4)]
    funcs, table = decompose(entries)
    names = [f"f{j}" for j in range(1, len(funcs))]
    fblock = block(
        [
            "the non-constant entries of M and Y (Euler form of (2.10): dz/dt = M z, r-scaled",
            "outputs Y z), up to rational factors; M, Y = sum_j f_j C_j with f_0 = 1 (_COEFFS)",
        ],
        "_e",
        names,
        [stable(f) for f in funcs[1:]],
    )
    functions = helper(
        "_functions",
        "The scalar functions f_1 .. f_J of M and Y (see ``_COEFFS``).",
        [fblock],
        ", ".join(names),
        "f_1 .. f_J, each of the shape of eta",
        [ETA],
    )
    ctx = {
        "functions": functions,
        "m_coeffs": [_nested(row[:16], 4) for row in table],
        "y_coeffs": [_nested(row[16:], 4) for row in table],
        "boundary_data": ", ".join(repr(float(x)) for x in boundary_data(spec.boundary)[:2]),
        "basis_desc": basis_desc(d.homogeneous.basis),
        "moduli_block": moduli_block(),
        "spectrum": ", ".join(str(x) for x in spectrum(eu)),
        # the exponential, verbatim (pdlsym_derivation.emitted): the rigid-wall modules' one
        "numerics": numerics(("expm.py",)),
    }
    return PrintSpec(BONE_TEMPLATES[0], BONE_TEMPLATES, ctx)


FAMILY = Family(
    outer="bone",
    summary="the ligament bonded to an elastic bone layer clamped outside: quasi-static, "
    "Euler-form propagators of both layers, rational in beta",
    build=build,
)
