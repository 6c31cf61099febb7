"""Render the derivation into NumPy modules under ``generated/`` (SymForce-style pipeline).

derive(spec) -> context of plain strings (printer + CSE) -> Jinja2 templates -> ruff format
-> files.  Templates never see a SymPy object.  Output is byte-stable and reads as a diff:

* every logical block (boundary constants gamma_k, each order's constants q_k, each W_k, each
  S_k, ...) has its own CSE counter and prefix, so a model edit in one block leaves the
  temporaries of the others alone; blocks used twice (gamma_k, W_1/S_1) are private helper
  functions emitted once;
* the output goes through the pinned ruff formatter (``RUFF_VERSION``, line length 100), with
  long right-hand sides parenthesised so that ruff can break them at operators.  Without that
  ruff the text is left unformatted, deterministically, and the header says so;
* the spec-independent numerics (the matrix exponential and the propagation of the unit
  fields) are not template text but the sources of :mod:`.emitted`, linted and type-checked,
  whose text the templates include verbatim (context key ``numerics``);
* the header carries no timestamp but ``inputs-sha256``: a hash of what determines the output
  (spec, template sources, rendered context, SymPy version, formatter).  The render cache (the user
  cache directory, :func:`render_cache_dir`) is keyed by a wider hash that includes the
  derivation sources.

Files are rendered in memory first and written atomically, only when their content changes.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import jinja2
import sympy as sp
from sympy.core.mul import _keep_coeff
from sympy.polys.orderings import lex
from sympy.polys.rings import PolyRing

from . import symbols as S
from .boundary import boundary_data
from .emitted import MODEL_NUMERICS, verbatim
from .firstorder import euler_form, first_order_system
from .pipeline import derive, field_constants
from .printer import cse_block
from .rendercache import (
    DEFAULT_OUT,
    INIT_TEMPLATES,
    LINE_LENGTH,
    MARK,
    MODEL_TEMPLATES,
    NOT_INPUTS,
    RUFF_VERSION,
    GenerateError,
    cache_key,
    describe_format,
    formatter,
    generated_modules,
    init_entry,
    render_cache_dir,
    source_generated,
    spec_entry,
    stale,
)
from .rendercache import is_generated as _is_generated
from .spec import Spec, builtin_specs
from .stresses import COMPONENTS

__all__ = [  # the cache and comparison helpers are re-exported from .rendercache
    "DEFAULT_OUT",
    "GenerateError",
    "INIT_TEMPLATES",
    "LINE_LENGTH",
    "MARK",
    "MODEL_TEMPLATES",
    "NOT_INPUTS",
    "RUFF_VERSION",
    "cache_key",
    "format_line",
    "formatter",
    "generated_modules",
    "render_cache_dir",
    "source_generated",
    "stale",
]

HERE = Path(__file__).parent
TEMPLATES = HERE / "templates"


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


def format_source(text: str) -> str:
    """``text`` formatted by the pinned ruff with a fixed configuration (no config files)."""
    res = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "--isolated", "--no-cache"]
        + [f"--line-length={LINE_LENGTH}", "--target-version=py311", "-"],
        input=text,
        capture_output=True,
        text=True,
        check=False,
    )
    if res.returncode != 0:  # a template or printer bug: never write unparsable code
        raise RuntimeError(f"ruff format failed on generated code: {res.stderr.strip()}")
    return res.stdout


def format_line() -> str:
    """The header's statement of how the file was formatted, by this module's
    :func:`formatter` (which a test may replace)."""
    return describe_format(formatter())


def _template_sources(names) -> list[bytes]:
    return [n.encode() + b"\0" + (TEMPLATES / n).read_bytes() for n in names]


def header_context(spec: Spec, template: str) -> dict:
    """The context every module template's header reads: the spec, versions, template name."""
    return {
        "spec": spec,
        # one key per line (exploded by the trailing comma): a changed value is a one-line diff
        "spec_items": [(k, json.dumps(v)) for k, v in spec.as_dict().items()],
        "spec_line": " ".join(f"{k}={v}" for k, v in spec.as_dict().items()),
        "sympy_version": sp.__version__,
        "format_line": format_line(),
        "template": template,
    }


def output_hash(*, templates, context: dict) -> str:
    """sha256 of what determines a file: templates, rendered context, SymPy, formatter.

    The context holds the spec and every printed expression, so edits of the derivation that
    do not change the output (comments, refactoring) do not change the hash."""
    h = hashlib.sha256()
    for part in (sp.__version__, format_line(), *_template_sources(templates)):
        h.update(part if isinstance(part, bytes) else part.encode())
        h.update(b"\0")
    h.update(repr(sorted(context.items())).encode())
    return h.hexdigest()


@functools.cache
def _factor_in_eta(coeffs: tuple[tuple[int, sp.Rational], ...]) -> sp.Expr:
    """``sp.factor`` of the polynomial sum(c eta^k) over (k, c) in ``coeffs``.

    The expression ``sp.factor`` builds (content times the irreducible factors; SymPy is pinned),
    from ``Poly.factor_list`` directly: ``factor`` on an expression first re-parses it with
    ``together`` and a domain search, which was ~4x the factorisation itself.  Cached: the same
    coefficient recurs across the components of a block."""
    poly = sp.Poly.from_dict({(k,): c for k, c in coeffs}, ETA, domain=sp.QQ)
    content, factors = poly.factor_list()
    return _keep_coeff(sp.sympify(content), sp.Mul(*[f.as_expr() ** k for f, k in factors]))


def _factored_coefficients(p: sp.Expr) -> sp.Expr:
    """Write a polynomial as sum(monomial * factor(coefficient in eta)).

    ``p`` (a numerator or denominator from ``together``, unexpanded) is multiplied out in a
    sparse polynomial ring over QQ in its symbols, its logarithms and eta -- not by
    ``sp.expand``, which builds every intermediate product as a SymPy expression and was most
    of the cost of regeneration at three or more orders."""
    gens = sorted(p.free_symbols - {ETA}, key=str)
    gens += sorted((a for a in p.atoms(sp.log)), key=str)
    if not gens:
        p = sp.expand(p)
        return p if p == 0 else sp.factor(p)
    ring = PolyRing([*gens, ETA], sp.QQ, lex)
    poly = ring.from_expr(p)
    if not poly:
        return sp.Integer(0)
    coeffs: dict[tuple[int, ...], list[tuple[int, sp.Rational]]] = {}
    for monom, c in poly.terms():
        coeffs.setdefault(monom[:-1], []).append(
            (monom[-1], sp.Rational(c.numerator, c.denominator))
        )
    return sp.Add(
        *[
            _factor_in_eta(tuple(cs)) * sp.Mul(*[g**k for g, k in zip(gens, m, strict=True)])
            for m, cs in coeffs.items()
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


#: descriptions of the helpers' arguments (dimensionless throughout)
ARG_DOC = {
    "r": "radius / h, b <= r <= b1",
    "eta": "1/2 - nu (exact in floating point for 1/4 <= nu < 1/2)",
    "L1": "log(b1 / b), computed as log1p((b1 - b) / b)",
    "b": "inner radius (root surface) / h",
    "b1": "outer radius (socket wall) / h",
}
#: RHS longer than this is parenthesised, so that ruff may break it at its operators
WRAP = 40


def _block(comment: list[str], prefix: str, names: list[str], exprs) -> dict:
    """One logical block: its own CSE counter ``prefix``, the paper equation it realises."""
    exprs = list(exprs)
    lines = [
        (target, f"({code})" if len(code) > WRAP else code)
        for target, code in cse_block(names, exprs, prefix)
    ]
    free = set().union(*(sp.sympify(e).free_symbols for e in exprs))
    return {"comment": comment, "lines": lines, "free": free, "names": names}


def _helper(name: str, summary: str, blocks: list[dict], returns: str, returns_doc: str, order):
    """A private function computing ``blocks``; its arguments are the blocks' free symbols."""
    free = set().union(*(b["free"] for b in blocks))
    args = [s_ for s_ in order if s_ in free]
    unknown = free - set(args)
    if unknown:
        raise ValueError(f"{name}: unexpected symbols {sorted(map(str, unknown))}")
    args = [str(s_) for s_ in args]
    docs = [(a, ARG_DOC[a]) for a in args if a in ARG_DOC]
    if "gamma1" in args:
        docs.append(("gamma1 .. gamma4", "boundary constants of W_1 (from ``_gamma``)"))
    for k in sorted({int(a[1:].split("_")[0]) for a in args if a.startswith("q")}):
        group = [a for a in args if a.startswith(f"q{k}_")]
        if group:
            docs.append((f"{group[0]} .. {group[-1]}", f"constants of W_{k} (``_constants{k}``)"))
    return {
        "name": name,
        "args": args,
        "summary": summary,
        "arg_docs": docs,
        "blocks": [{k: b[k] for k in ("comment", "lines")} for b in blocks],
        "returns": returns,
        "returns_doc": returns_doc,
    }


@functools.cache
def _euler(spec: Spec):
    """The Euler form (:func:`.firstorder.euler_form`) of the spec's unit-field problems."""
    d = derive(spec)
    return euler_form(first_order_system(d.hierarchy.C, d.spec.harmonic, d.spec.plane))


@functools.cache
def _system_entries(spec: Spec) -> tuple[tuple[str, ...], tuple[sp.Expr, ...]]:
    """Names and entries (before :func:`_stable`) of M, G and Ot of :func:`.firstorder.euler_form`."""
    eu = _euler(spec)
    exprs, names = [], []
    for label, M in (("M", eu.M), ("G", eu.G), ("O", eu.Ot)):
        for i in range(M.rows):
            for j in range(M.cols):
                names.append(f"{label}{i + 1}_{j + 1}")
                exprs.append(sp.factor(sp.cancel(M[i, j])))
    return tuple(names), tuple(exprs)


def _system_helper(d, stable=None) -> dict:
    """``_system(eta)``: the unit-field problems in Euler form (:func:`.firstorder.euler_form`).

    M (4 x 4), G (4 x 2) and Ot (2 x 4): dz/dt = M z + r^q G w in t = log r for
    z = (U, V, r T_r, r T_phi), and r (S_pp, S_zz) = Ot z.  Their entries, row by row and one
    matrix after the other, split into the constant ones (``constant``, 0 in place of the
    others, printed as the literal ``_SYSTEM_CONSTANT``) and those that depend on eta, which
    ``_system`` returns (their positions: ``variable``, printed as ``_SYSTEM_VARIABLE``): the
    verbatim numerics assemble the matrices of many parameter sets in three array operations
    (pdlsym_derivation/emitted/interface.py).  ``stable`` is :func:`_stable` or a lookup of its
    precomputed results.
    """
    stable = stable or _stable
    names_, entries = _system_entries(d.spec)
    names = list(names_)
    exprs = [stable(e) for e in entries]
    variable = [i for i, e in enumerate(exprs) if e.free_symbols]
    if not variable:  # a model without eta in its Euler form would need no _system at all
        raise ValueError("_system: no coefficient of the Euler form depends on nu")
    block = _block(
        [
            "the unit-field problems in t = log r for z = (U, V, r T_r, r T_phi), T = tractions",
            "S_rr, S_rphi: dz/dt = M z + r^q G w (w = (U, V) of the previous order, C W_k = W_(k-1)",
            "of (2.11)); r (S_pp, S_zz) = Ot z (Hooke's law (2.1) of the strains (2.2), U', V'",
            "eliminated); M, G, Ot do not depend on r (equidimensional operators)",
        ],
        "_a",
        [names[i] for i in variable],
        [exprs[i] for i in variable],
    )
    h = _helper(
        "_system",
        "Coefficients of the unit-field problems in Euler form that depend on eta (see ``fields``).",
        [block],
        ", ".join(names[i] for i in variable) + ("," if len(variable) == 1 else ""),
        "the entries of M, G and Ot at the positions ``_SYSTEM_VARIABLE``, in that order",
        [ETA],  # the Euler form depends on nu only; any other symbol is an error
    )
    h["args"] = ["eta"]  # the signature the verbatim numerics call (emitted/interface.py)
    h["arg_docs"] = [("eta", ARG_DOC["eta"])]
    h["constant"] = ", ".join(
        "0.0" if i in variable else repr(float(e)) for i, e in enumerate(exprs)
    )
    h["variable"] = ", ".join(map(str, variable))
    return h


def numerics(files) -> list[dict[str, str]]:
    """The emitted part of each file of :mod:`.emitted` (its module name, file name, text)."""
    return [
        {
            "module": f"pdlsym_derivation.emitted.{f.removesuffix('.py')}",
            "file": f,
            "text": verbatim(f),
        }
        for f in files
    ]


def _gamma_comment(boundary: str, motion: str = "translation") -> list[str]:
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


def _stable_inputs(spec: Spec) -> list[sp.Expr]:
    """Every expression :func:`context` rewrites with :func:`_stable`, each once."""
    d = derive(spec)
    exprs = list(d.gamma)
    for fld in d.fields:
        exprs += [*(fld.constants if fld.order > 1 else ()), fld.u, fld.v]
        exprs += [fld.stress[c] for c in COMPONENTS]
    exprs += _system_entries(spec)[1]
    return list(dict.fromkeys(exprs))


def rewrite_all(exprs: list[sp.Expr], jobs: int = 1) -> dict[sp.Expr, sp.Expr]:
    """{e: _stable(e)} for ``exprs`` (in their order), on ``jobs`` processes.

    The blocks are independent, and :func:`_stable` is a pure function of its argument, so the
    result does not depend on the number of workers or on the order they finish in.  The last
    expressions (the highest order's fields and constants) are the largest: submitted first,
    they do not leave one worker running alone at the end."""
    if jobs <= 1 or len(exprs) < 2:
        return {e: _stable(e) for e in exprs}
    with ProcessPoolExecutor(
        max_workers=jobs, initializer=_die_with_parent, initargs=(os.getpid(),)
    ) as pool:
        done = list(pool.map(_stable, exprs[::-1]))
    return dict(zip(exprs, done[::-1], strict=True))


def context(spec: Spec, jobs: int = 1) -> dict:
    """The template context of ``spec``; ``jobs`` processes run the rewriting :func:`_stable`."""
    d = derive(spec)
    rewritten = rewrite_all(_stable_inputs(spec), jobs)

    def stable(e: sp.Expr) -> sp.Expr:
        return rewritten[e] if e in rewritten else _stable(e)

    n_orders = spec.orders
    const_symbols = [c for k in range(1, n_orders + 1) for c in field_constants(k)]
    order = [S.r, ETA, L1, S.b, S.b1, *const_symbols]  # the helpers' argument order
    consts = [str(c) for c in const_symbols]
    comps = [bf.components() for bf in d.homogeneous.basis]

    bnames = [(f"phi{k + 1}_u", f"phi{k + 1}_v") for k in range(4)]
    basis_block = _block(
        ["basis functions phi_k = (u, v) of the general solution (2.12)"],
        "_b",
        [n for pair in bnames for n in pair],
        [c for pair in comps for c in pair],
    )
    dnames = [(f"dphi{k + 1}_u", f"dphi{k + 1}_v") for k in range(4)]
    basis_dr_block = _block(
        ["d phi_k / dr of the basis of (2.12)"],
        "_d",
        [n for pair in dnames for n in pair],
        [sp.diff(c, S.r) for pair in comps for c in pair],
    )

    gnames = consts[:4]
    helpers = [
        _helper(
            "_gamma",
            "Boundary constants gamma_k of W_1 per unit root displacement: conditions (2.14).",
            [
                _block(
                    _gamma_comment(spec.boundary, spec.motion),
                    "_g",
                    gnames,
                    [stable(g) for g in d.gamma],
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
            h = _helper(
                f"_constants{k}",
                f"Constants q{k}_j of the homogeneous part of W_{k}.",
                [
                    _block(
                        [
                            f"constants of W_{k}: its homogeneous part cancels the particular solution",
                            "at r = b and r = b1 (the higher orders have zero data, cf. (2.14))",
                        ],
                        f"_q{k}_",
                        q,
                        [stable(c) for c in fld.constants],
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
        h = _helper(
            f"_field{k}",
            f"The unit field W_{k}(r) and its elastic stresses S_{k}(r) / E0.",
            [
                _block(wcomment, f"_w{k}_", wnames, [stable(e) for e in (fld.u, fld.v)]),
                _block(
                    [
                        f"stresses S_{k} / E0 of W_{k}: Hooke's law (2.1) of the strains (2.2), "
                        f"plane {spec.plane}"
                    ],
                    f"_s{k}_",
                    snames,
                    [stable(fld.stress[c]) for c in comp_names],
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

    system = _system_helper(d, stable)

    tnames = [f"T{k + 1}" for k in range(n_orders)]
    time_block = _block(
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
        **header_context(spec, MODEL_TEMPLATES[0]),
        "helpers": helpers,
        "system": system,
        # the angular factor of (u, v) and the stresses, of n phi (n = 0: cos(0) = 1 for all)
        "angular": repr(
            {"u": "cos", "v": "cos" if spec.harmonic == 0 else "sin"}
            | {c: "cos" if c != "rp" or spec.harmonic == 0 else "sin" for c in comp_names}
        ),
        "boundary_data": ", ".join(
            repr(float(x)) for x in boundary_data(spec.boundary, spec.motion)
        ),
        # the forcing of order k + 1 by order k carries r^q (the inertia term of (2.11))
        "euler_power": _euler(spec).power,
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
        "basis_desc": _basis_desc(d),
        "basis_latex": basis_latex,
        # the spec-independent numerics, verbatim (pdlsym_derivation.emitted)
        "numerics": numerics(MODEL_NUMERICS),
    }
    ctx["input_hash"] = output_hash(templates=MODEL_TEMPLATES, context=ctx)
    return ctx


def _finish(text: str) -> str:
    return format_source(text) if formatter() is not None else text


def render_spec(spec: Spec, use_cache: bool = True, jobs: int = 1) -> str:
    """The module text of ``spec`` (formatted; from the render cache when ``use_cache``).

    ``jobs``: processes for the rewriting of its blocks (:func:`rewrite_all`); the text is the
    same for any number."""
    cached = spec_entry(spec)
    if use_cache and cached.exists():
        return cached.read_text()
    if spec.outer == "bone":  # two layers: its own template (pdlsym_derivation.bonegen)
        from .bonegen import BONE_TEMPLATES
        from .bonegen import context as bone_context

        template, ctx = BONE_TEMPLATES[0], bone_context(spec)
    else:
        template, ctx = MODEL_TEMPLATES[0], context(spec, jobs)
    text = _finish(environment().get_template(template).render(**ctx))
    if use_cache:
        _cache_write(cached, text)
    return text


def render_init(names, use_cache: bool = True) -> str:
    """The package ``__init__.py`` listing the modules ``names`` (cached like the modules, so
    that ``generate --check`` can compare without rendering: :mod:`.rendercache`)."""
    cached = init_entry(names)
    if use_cache and cached.exists():
        return cached.read_text()
    ctx = {
        "template": INIT_TEMPLATES[0],
        "sympy_version": sp.__version__,
        "format_line": format_line(),
        "names": sorted(set(names)),
    }
    ctx["input_hash"] = output_hash(templates=INIT_TEMPLATES, context=ctx)
    text = _finish(environment().get_template(INIT_TEMPLATES[0]).render(**ctx))
    if use_cache:
        _cache_write(cached, text)
    return text


def _die_with_parent(parent: int) -> None:
    """Worker initializer: exit when the parent process is gone (killed `pdlsym generate`).

    A SIGKILLed parent cannot shut its pool down, and a worker in the middle of a SymPy
    render would run on for minutes; a daemon thread polls the parent pid and ends the worker.
    """
    import threading

    def watch() -> None:
        while True:
            time.sleep(0.2)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True, name="die-with-parent").start()


def _render_one(args):
    spec, use_cache, jobs = args
    return spec.name + ".py", render_spec(spec, use_cache, jobs)


def render_all(
    specs: list[Spec] | None = None,
    *,
    use_cache: bool = True,
    jobs: int = 2,
    keep: tuple[str, ...] | list[str] = (),
) -> dict[str, str]:
    """{filename: text} for every spec and the package __init__, rendered in memory.

    ``keep``: names of modules already in the output directory that the __init__'s
    ``MODULES`` must list besides the rendered ones (regenerating one spec among others).
    """
    specs = specs if specs is not None else builtin_specs()
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError(f"spec names must be unique: {names}")
    if "__init__" in names:
        raise GenerateError("spec name '__init__' is reserved for the package file")
    if jobs > 1 and len(specs) > 1:
        with ProcessPoolExecutor(
            max_workers=jobs, initializer=_die_with_parent, initargs=(os.getpid(),)
        ) as pool:
            files = dict(pool.map(_render_one, [(s, use_cache, 1) for s in specs]))
    else:  # one spec: its blocks share the workers instead
        files = dict(map(_render_one, [(s, use_cache, jobs) for s in specs]))
    files["__init__.py"] = render_init([*names, *keep], use_cache)
    return dict(sorted(files.items()))


def _cache_write(path: Path, text: str) -> None:
    try:
        _atomic_write(path, text)
    except OSError:  # an unwritable cache only costs the next run its speed
        pass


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


def write(files: dict[str, str], out: Path, *, prune: bool = True) -> list[str]:
    """Write changed files atomically; returns the changed names.

    Never overwrites a file that pdlsym did not generate (raises :class:`GenerateError` before
    writing anything).  With ``prune`` (a full regeneration) generated modules that no spec
    produces are removed; without it nothing is removed."""
    foreign = [n for n in files if (out / n).exists() and not _is_generated(out / n)]
    if foreign:
        raise GenerateError(
            f"{out / foreign[0]} exists and was not generated by pdlsym; refusing to overwrite it"
        )
    out.mkdir(parents=True, exist_ok=True)
    changed = []
    for name, text in files.items():
        target = out / name
        if not target.exists() or target.read_text() != text:
            _atomic_write(target, text)
            changed.append(name)
    if prune:
        for p in sorted(out.glob("*.py")):
            if p.name not in files and _is_generated(p):
                p.unlink()
                changed.append(p.name)
    return changed
