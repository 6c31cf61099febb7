"""Code-generation family ``outer = "rigid"``: the ligament in a rigid socket (the paper).

Prints the derivation of :func:`.pipeline.derive` into the template ``model.py.jinja``: the
boundary constants, each order's constants, W_k and S_k in closed form (the reference
``_closed_form``), the Euler form of the unit-field problems (``_system``, evaluated by the
matrix exponential of ``fields``), the basis and the time factors.
"""

from __future__ import annotations

import sympy as sp

from . import symbols as S
from .boundary import boundary_data, conditions, data_comment
from .emitted import MODEL_NUMERICS
from .firstorder import spectrum
from .pipeline import derive, field_constants
from .printing import (
    ETA,
    L1,
    Family,
    PrintSpec,
    basis_desc,
    block,
    euler,
    helper,
    moduli_block,
    numerics,
    rewrite_all,
    stable,
    system_entries,
    system_helper,
)
from .rendercache import MODEL_TEMPLATES
from .spec import Spec
from .stresses import COMPONENTS

#: the component of the Euler-form state z = (U, V, r S_rr, r S_rphi) a condition prescribes
Z_COMPONENT = {"u_r": 0, "u_phi": 1, "t_rr": 2, "t_rphi": 3}


def _gamma_comment(boundary: str, motion: str = "translation") -> list[str]:
    if boundary not in ("rigid", "as-printed"):  # boundary conditions as data
        return data_comment(boundary)
    if motion == "rotation":
        return [
            "boundary constants gamma_k: the root turned by theta about its axis (harmonic 0)",
            "(unit data u1(b) = 0, v1(b) = 1 per unit b theta, u1(b1) = v1(b1) = 0)",
        ]
    if boundary == "rigid":
        return [
            "boundary constants gamma_k: conditions (2.14), corrected for a rigid translation",
            "(unit data u1(b) = 1, v1(b) = -1, u1(b1) = v1(b1) = 0)",
        ]
    return [
        "boundary constants gamma_k: conditions (2.14) as printed, the last one read at r = b1",
        "(unit data u1(b) = 1, v1(b) = +1, u1(b1) = v1(b1) = 0)",
    ]


def _rewritten(spec: Spec) -> list[sp.Expr]:
    """Every expression :func:`build` rewrites with :func:`.printing.stable`, each once."""
    d = derive(spec)
    exprs = list(d.gamma)
    for fld in d.fields:
        exprs += [*(fld.constants if fld.order > 1 else ()), fld.u, fld.v]
        exprs += [fld.stress[c] for c in COMPONENTS]
    exprs += system_entries(spec)[1]
    return list(dict.fromkeys(exprs))


def _inertia(spec: Spec) -> dict | None:
    """The printed coefficients of the exact ligament dynamics (:mod:`.inertia`) for a rigid
    root's translation of the first harmonic in plane strain with a rigid wall (the problem
    :mod:`.inertia` solves; None for any other spec): ``sigma`` of the degenerate pairs and
    the helpers ``inertia_wave_numbers``, ``inertia_columns``, ``inertia_leading``, every
    expression rewritten in eta = 1/2 - nu (:func:`.printing.stable`)."""
    if (spec.harmonic, spec.plane, spec.boundary, spec.motion) != (
        1,
        "strain",
        "rigid",
        "translation",
    ):
        return None
    from . import inertia

    kap, s2 = inertia.KAPPA, inertia.S2
    order = [S.r, kap, s2, ETA]
    docs = {
        "r": ("r", "radius / h, b <= r <= b1"),
        "kappa": ("kappa", "the wave's kappa (units 1/h, complex), ``inertia_wave_numbers``"),
        "s2": ("s2", "-eps p^2 / f = eps p^2 / (1 - K*(p)), p conjugate to t / t0 (complex)"),
        "eta": ("eta", "1/2 - nu"),
    }

    def fn(name, summary, blk, returns, returns_doc):
        h = helper(name, summary, [blk], returns, returns_doc, order)
        h["arg_docs"] = [docs[a] for a in h["args"]]
        return h

    k2 = inertia.wave_numbers_s2()
    names = [f"kappa{w}2" for w in inertia.WAVES]
    waves = fn(
        "inertia_wave_numbers",
        "kappa_L^2, kappa_T^2 of the exact annulus (2.8), u2 = v2 = 0 (wave_numbers_s2).",
        block(
            [
                "the modified Helmholtz equations of the potentials Phi (L) and Psi (T) of (2.8)",
                "with u2 = v2 = 0: kappa = p h / c*, c*^2 = (lambda + 2 mu) g / rho and mu g / rho",
            ],
            "_k",
            names,
            [stable(k2[w]) for w in inertia.WAVES],
        ),
        ", ".join(names),
        "kappa_L^2, kappa_T^2 (units 1/h^2), of the broadcast shape",
    )
    cols = inertia.column_coefficients()
    cnames, cexprs, creturn = [], [], []
    for w in inertia.WAVES:
        parts = []
        for j, part in enumerate(("a", "c")):
            row = [f"{part}{w}_{key}" for key in inertia.KEYS]
            cnames += row
            cexprs += [stable(cols[w, key][j]) for key in inertia.KEYS]
            parts.append(f"({', '.join(row)})")
        creturn.append(f'"{w}": ({", ".join(parts)})')
    columns = fn(
        "inertia_columns",
        "Entries a Z_1(kappa r) + kappa c Zh_0(kappa r) (column_coefficients).",
        block(
            [
                "U, V, s_rr, s_rphi / E0 of Phi = Z_1 cos(phi) (L) and Psi = Z_1 sin(phi) (T),",
                "Z = I or K of kappa r, Zh_0 = I_0 or -K_0: Hooke's law (2.1) of the strains",
                "(2.2), Z_1' = kappa Zh_0 - Z_1 / r",
            ],
            "_c",
            cnames,
            cexprs,
        ),
        "{" + ", ".join(creturn) + "}",
        '``{"L": (a, c), "T": (a, c)}``, a and c each (U, V, rr, rp)',
    )
    lnames, lexprs, lreturn = [], [], []
    for fam in ("I", "K"):
        split = inertia.leading_split(fam)
        per = []
        for w in inertia.WAVES:
            parts = []
            for j in (0, 1):
                row = [f"lead{2 * j}{fam}{w}_{key}" for key in inertia.KEYS]
                lnames += row
                lexprs += [stable(split[w, key][j]) for key in inertia.KEYS]
                parts.append(f"({', '.join(row)})")
            per.append(f'"{w}": ({", ".join(parts)})')
        lreturn.append(f'"{fam}": {{{", ".join(per)}}}')
    leading = fn(
        "inertia_leading",
        "The kappa-polynomial parts lead0 + kappa^2 lead2 of the entries (leading_split).",
        block(
            [
                "what survives kappa -> 0 of the normalised potentials (2/kappa) I_1 (family I):",
                "a r + 2 c, and kappa K_1 (K): a / r; exact polynomials in kappa^2",
            ],
            "_l",
            lnames,
            lexprs,
        ),
        "{" + ", ".join(lreturn) + "}",
        "``{family: {wave: (lead0, lead2)}}``, each (U, V, rr, rp)",
    )
    return {"sigma": repr(inertia.degenerate_pairs()), "helpers": [waves, columns, leading]}


def build(spec: Spec, jobs: int = 1) -> PrintSpec:
    """The print spec of a rigid-wall ``spec``; ``jobs`` processes run the rewriting
    (:func:`.printing.rewrite_all`)."""
    d = derive(spec)
    rewritten = rewrite_all(_rewritten(spec), jobs)

    def lookup(e: sp.Expr) -> sp.Expr:
        return rewritten[e] if e in rewritten else stable(e)

    n_orders = spec.orders
    const_symbols = [c for k in range(1, n_orders + 1) for c in field_constants(k)]
    order = [S.r, ETA, L1, S.b, S.b1, *const_symbols]  # the helpers' argument order
    consts = [str(c) for c in const_symbols]
    comps = [bf.components() for bf in d.homogeneous.basis]

    bnames = [(f"phi{k + 1}_u", f"phi{k + 1}_v") for k in range(4)]
    basis_block = block(
        ["basis functions phi_k = (u, v) of the general solution (2.12)"],
        "_b",
        [n for pair in bnames for n in pair],
        [c for pair in comps for c in pair],
    )
    dnames = [(f"dphi{k + 1}_u", f"dphi{k + 1}_v") for k in range(4)]
    basis_dr_block = block(
        ["d phi_k / dr of the basis of (2.12)"],
        "_d",
        [n for pair in dnames for n in pair],
        [sp.diff(c, S.r) for pair in comps for c in pair],
    )

    gnames = consts[:4]
    helpers = [
        helper(
            "_gamma",
            "Boundary constants gamma_k of W_1 per unit root displacement: conditions (2.14).",
            [
                block(
                    _gamma_comment(spec.boundary, spec.motion),
                    "_g",
                    gnames,
                    [lookup(g) for g in d.gamma],
                )
            ],
            ", ".join(gnames),
            "gamma1, ..., gamma4, each of the broadcast shape of the arguments",
            order,
        )
    ]
    calls = [f"{', '.join(gnames)} = _gamma({', '.join(helpers[0]['args'])})"]
    order0_calls = list(calls)
    comp_names = ("rr", "pp", "rp", "zz")
    for fld in d.fields:
        k = fld.order
        q = [str(c) for c in field_constants(k)]
        if k > 1:
            h = helper(
                f"_constants{k}",
                f"Constants q{k}_j of the homogeneous part of W_{k}.",
                [
                    block(
                        [
                            f"constants of W_{k}: its homogeneous part cancels the particular solution",
                            "at r = b and r = b1 (the higher orders have zero data, cf. (2.14))",
                        ],
                        f"_q{k}_",
                        q,
                        [lookup(c) for c in fld.constants],
                    )
                ],
                ", ".join(q),
                f"{q[0]}, ..., {q[-1]}, each of the broadcast shape of the arguments",
                order,
            )
            helpers.append(h)
            calls.append(f"{', '.join(q)} = _constants{k}({', '.join(h['args'])})")
        if k == 1:
            wcomment = ["order-0 unit field W_1 = sum_k gamma_k phi_k: general solution (2.12)"]
        else:
            wcomment = [
                f"particular solution of C W_{k} = W_{k - 1}: (2.11), (2.13), by undetermined",
                f"coefficients, plus the homogeneous part sum_j q{k}_j phi_j",
            ]
        wnames = [f"W{k}_u", f"W{k}_v"]
        snames = [f"S{k}_{c}" for c in comp_names]
        h = helper(
            f"_field{k}",
            f"The unit field W_{k}(r) and its elastic stresses S_{k}(r) / E0.",
            [
                block(wcomment, f"_w{k}_", wnames, [lookup(e) for e in (fld.u, fld.v)]),
                block(
                    [
                        f"stresses S_{k} / E0 of W_{k}: Hooke's law (2.1) of the strains (2.2), "
                        f"plane {spec.plane}"
                    ],
                    f"_s{k}_",
                    snames,
                    [lookup(fld.stress[c]) for c in comp_names],
                ),
            ],
            f"({', '.join(wnames)}), ({', '.join(snames)})",
            f"(W{k}_u, W{k}_v), (S{k}_rr, S{k}_pp, S{k}_rp, S{k}_zz), each of the broadcast shape",
            order,
        )
        helpers.append(h)
        call = f"W{k}, S{k} = _field{k}({', '.join(h['args'])})"
        calls.append(call)
        if k == 1:
            order0_calls.append(call)

    system = system_helper(spec, lookup)

    tnames = [f"T{k + 1}" for k in range(n_orders)]
    time_block = block(
        [
            "time factors T_k of the eps-series (2.9): T_1 = U0hat, then C W_(k+1) = W_k of (2.11)",
            "moves -p^2 (with the initial data (2.7) at k = 1) and 1/f(p) to the time side",
        ],
        "_t",
        tnames,
        list(d.time_factors),
    )

    basis_latex = [  # one line per component: the docstring stays readable
        line
        for k, c in enumerate(comps)
        for line in (
            rf"\phi_{k + 1} = \left({sp.latex(c[0])},\;",
            rf"    {sp.latex(c[1])}\right)",
        )
    ]
    ctx = {
        "helpers": helpers,
        "system": system,
        # the spec-independent numerics, verbatim (pdlsym_derivation.emitted)
        "numerics": numerics(MODEL_NUMERICS),
        # the angular factor of (u, v) and the stresses, of n phi (n = 0: cos(0) = 1 for all)
        "angular": repr(
            {"u": "cos", "v": "cos" if spec.harmonic == 0 else "sin"}
            | {c: "cos" if c != "rp" or spec.harmonic == 0 else "sin" for c in comp_names}
        ),
        "boundary_data": ", ".join(
            repr(float(x)) for x in boundary_data(spec.boundary, spec.motion)
        ),
        "condition_components": ", ".join(
            str(Z_COMPONENT[q]) for _, q, _ in conditions(spec.boundary, spec.motion)
        ),
        "condition_names": ", ".join(
            f"{s_} {q}" for s_, q, _ in conditions(spec.boundary, spec.motion)
        ),
        # the forcing of order k + 1 by order k carries r^q (the inertia term of (2.11))
        "euler_power": euler(spec).power,
        "spectrum": ", ".join(str(x) for x in spectrum(euler(spec))),
        "gamma_names": gnames,
        "gamma_args": helpers[0]["args"],
        "field_calls": calls,
        "order0_calls": order0_calls,
        "basis_block": {k: basis_block[k] for k in ("comment", "lines")},
        "basis_names": [", ".join(p) for p in bnames],
        "basis_dr_block": {k: basis_dr_block[k] for k in ("comment", "lines")},
        "basis_dr_names": [", ".join(p) for p in dnames],
        "time_block": {k: time_block[k] for k in ("comment", "lines")},
        "time_names": tnames,
        "moduli_block": moduli_block(),
        "basis_desc": basis_desc(d.homogeneous.basis),
        "basis_latex": basis_latex,
        "inertia": _inertia(spec),
    }
    return PrintSpec(MODEL_TEMPLATES[0], MODEL_TEMPLATES, ctx)


FAMILY = Family(
    outer="rigid",
    summary="the ligament in a rigid socket: closed form and Euler-form exponential, eps-orders",
    build=build,
)
