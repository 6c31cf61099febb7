"""The derivation as a document an auditor reads: steps 1-8 of the paper's Section 2.

:func:`build` reads a :class:`~pdlsym_derivation.pipeline.Derivation` (and, when given, the audit
of the paper's printed items against it and the numeric fingerprints of
:mod:`pdlsym_derivation.fingerprints`) and returns a :class:`Document`: for every step its
derived equations with the paper's equation numbers, the printed items beside their derived form
and audit status, the checks this build ran with their results, and the step's fingerprint.
:func:`render_markdown` (GitHub: ``$...$`` / ``$$...$$``) and :func:`render_html` (MathML, no
network, no script) write it.

Long expressions are shown through named sub-expressions: ell = ln(b1/b) for the logarithms of
the radii, the common denominator Delta of the constants gamma_k, the basis r^m ln^j r of the
fields with factored coefficients, and the defining linear system of the higher-order constants
instead of their expansion.  The checks are substitution residuals at the seeded parameter
points of the fingerprints (working precision 60 digits), so every number they report is
measured by the build.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mpmath as mp
import sympy as sp

from . import symbols as S
from .boundary import (
    V_SIGN,
    basis_matrix,
    boundary_data,
    condition_rows,
    condition_value,
    conditions,
)
from .fingerprints import STEP_TITLES, WORK_DPS, nested_point, points, step_digest
from .homogeneous import apply_C
from .motion import angular_factors, equilibrium, lame, strains
from .particular import collect_basis
from .pipeline import Derivation, field_constants
from .stresses import COMPONENTS

TEMPLATES = Path(__file__).parent / "templates"
#: a residual counts as zero below this (relative to the size of the terms)
RESIDUAL_TOL = 1e-40
#: LaTeX longer than this is rewritten with common sub-expressions
LONG = 1200

ELL = sp.Symbol(r"\ell", positive=True)  # ln(b1/b)
DELTA = sp.Symbol(r"\Delta")

#: printed item label prefix -> step
_STEP_OF_PREFIX = {
    "2.1:": 1,
    "2.2:": 1,
    "2.3:": 1,
    "pre2.4:": 1,
    "2.4:": 1,
    "2.5": 2,
    "2.6:": 2,
    "2.7:": 3,
    "2.8:": 3,
    "rabotnov": 3,
    "2.9:": 4,
    "2.10:": 4,
    "2.11:": 4,
    "2.12:": 5,
    "2.13:": 6,
    "2.14:": 7,
}
_TAG = re.compile(r"\\tag\{[^}]*\}|\\qquad\s*\(\d+\.\d+\)|\(\d+\.\d+\)\s*$")


@dataclass
class Math:
    """One displayed equation: ``latex`` (a whole relation), the paper's number if any."""

    latex: str
    eqno: str = ""
    caption: str = ""


@dataclass
class Item:
    """A printed item of the paper beside the derived form and the audit's verdict."""

    label: str
    status: str
    printed: str  # LaTeX as printed
    derived: str  # LaTeX, "" when shown above (too long) or absent
    note: str
    kind: str


@dataclass
class Check:
    what: str
    result: str
    passed: bool


@dataclass
class Step:
    number: int
    title: str
    equations: str
    text: str
    math: list[Math] = field(default_factory=list)
    where: list[Math] = field(default_factory=list)  # named sub-expressions
    items: list[Item] = field(default_factory=list)
    checks: list[Check] = field(default_factory=list)
    digest: str = ""
    fingerprints: list[tuple[str, str]] = field(default_factory=list)  # (name, first value)


@dataclass
class Document:
    spec: Any
    steps: list[Step]
    numbers: list[Item]
    audit_summary: str
    fingerprint_note: str

    @property
    def equations(self) -> list[str]:
        """Every LaTeX formula the document displays (derived, sub-expressions, printed items)."""
        out = []
        for st in self.steps:
            out += [m.latex for m in st.math + st.where]
            out += [x for it in st.items for x in (it.printed, it.derived) if x]
        return out


# --------------------------------------------------------------------------------------------
# Formatting of expressions
# --------------------------------------------------------------------------------------------
def tex(e: Any) -> str:
    return sp.latex(e)


def with_ell(e: sp.Expr) -> sp.Expr:
    """ln b1 -> ln b + ell: constants depend on the radii through ln(b1/b) mostly."""
    e = sp.expand_log(sp.sympify(e), force=True)
    return e.xreplace({sp.log(S.b1): sp.log(S.b) + ELL})


# The display forms below are pure functions of immutable SymPy expressions, cached: they are
# most of a document's build (factoring every basis coefficient), and `pdlsym reproduce` builds
# the paper's document in a process that may have built it already (or another spec's, whose
# steps 1-6 are the paper's: ``pipeline._operator_steps``).
@functools.lru_cache(maxsize=4096)
def tidy(e: sp.Expr) -> sp.Expr:
    """The shortest of a few equivalent forms (factored, collected in ell and log r)."""
    e = sp.sympify(e)
    forms = [e, sp.factor(e)]
    try:
        ex = sp.expand(e)
        for var in (ELL, sp.log(S.r), S.p):
            if ex.has(var):
                forms.append(sp.collect(ex, var, sp.factor))
    except Exception:  # noqa: BLE001 - a form SymPy cannot build: keep the others
        pass
    return min(forms, key=lambda x: len(tex(x)))


def _basis_tex(m: sp.Expr, j: int) -> str:
    parts = []
    if m != 0:
        parts.append(tex(S.r**m))
    if j:
        parts.append(r"\ln" + (f"^{{{j}}}" if j > 1 else "") + " r")
    return r"\,".join(parts)


def basis_math(name: str, e: sp.Expr, prefix: str) -> tuple[str, list[Math]]:
    """``name = sum (coefficient) r^m ln^j r`` in LaTeX, coefficients factored; when long, the
    coefficients' common sub-expressions are named ``prefix``_i."""
    line, where = _basis_latex(name, e, prefix)
    return line, [Math(w) for w in where]


@functools.lru_cache(maxsize=256)
def _basis_latex(name: str, e: sp.Expr, prefix: str) -> tuple[str, tuple[str, ...]]:
    items = sorted(collect_basis(e).items(), key=lambda t: (-t[0][0], -t[0][1]))
    coeffs = [tidy(c) for _, c in items]
    where: tuple[str, ...] = ()
    if sum(len(tex(c)) for c in coeffs) > LONG:
        reps, coeffs = sp.cse(coeffs, symbols=sp.numbered_symbols(prefix), optimizations="basic")
        where = tuple(f"{tex(s_)} = {tex(tidy(v))}" for s_, v in reps)
    terms = []
    for ((m, j), _), c in zip(items, coeffs, strict=True):
        basis = _basis_tex(m, j)
        c_tex = tex(c)
        if not basis:
            terms.append(c_tex)
        elif c == 1:
            terms.append(basis)
        else:
            wrap = isinstance(c, sp.Add)
            terms.append((rf"\left({c_tex}\right)" if wrap else c_tex) + r"\," + basis)
    body = " + ".join(terms).replace("+ -", "- ") if terms else "0"
    return f"{name} = {body}", where


def _strip_tag(latex: str) -> str:
    return _TAG.sub("", latex).strip().rstrip(",.;").strip()


# --------------------------------------------------------------------------------------------
# Checks: residuals at the seeded points
# --------------------------------------------------------------------------------------------
def _num(e: sp.Expr) -> mp.mpc:
    with mp.workdps(WORK_DPS):
        return mp.mpc(complex(0)) if e == 0 else mp.mpmathify(sp.N(e, WORK_DPS))


class Residuals:
    """Evaluates residual expressions at the fingerprints' seeded points (nested constants)."""

    def __init__(self, d: Derivation):
        self.d = d
        self.points = [{k: sp.N(v, WORK_DPS) for k, v in pt.items()} for pt in points()]
        self.nested = [nested_point(d, pt) for pt in self.points]

    def worst(self, pairs: list[tuple[sp.Expr, sp.Expr]], nested: bool = False) -> float:
        """max |lhs - rhs| / max(|lhs|, |rhs|, 1) over ``pairs`` and the points."""
        worst = mp.mpf(0)
        with mp.workdps(WORK_DPS):
            for pt in self.nested if nested else self.points:
                for lhs, rhs in pairs:
                    a = _num(sp.sympify(lhs).xreplace(pt).doit())
                    b = _num(sp.sympify(rhs).xreplace(pt).doit())
                    worst = max(worst, abs(a - b) / max(abs(a), abs(b), 1))
        return float(worst)


def _check(what: str, worst: float) -> Check:
    ok = worst < RESIDUAL_TOL
    return Check(
        what,
        f"largest relative residual {worst:.1e} at {len(points())} seeded points, "
        f"{WORK_DPS} digits ({'zero' if ok else 'NOT ZERO'})",
        ok,
    )


# --------------------------------------------------------------------------------------------
# The steps
# --------------------------------------------------------------------------------------------
def _ops_tex(ops, name: str) -> list[Math]:
    return [
        Math(rf"{name}_{{{i + 1}{j + 1}}} = {ops[i][j].latex()}")
        for i in range(2)
        for j in range(2)
    ]


def _step1(d: Derivation, res: Residuals) -> Step:
    plane = d.spec.plane
    st = Step(1, STEP_TITLES[1], "(2.1)–(2.4)", "")
    st.text = (
        "Hereditary law: the stresses are Hooke's law applied to the relaxed strains "
        "H[e] = e − ∫₀ᵗ K(t−s) e(s) ds; since H is linear and commutes with spatial "
        "derivatives this is Hooke's law of the relaxed displacements H[u_r], H[u_φ]. "
        + ("Plane strain (e_zz = 0)." if plane == "strain" else "Plane stress: λ* = 2λμ/(λ+2μ).")
        + " Scales: r₀ = h r, u_r = h u, u_φ = h v, t_dim = t₀ t; the equations of motion are "
        "multiplied by the normalisation N below."
    )
    lam, mu = lame(plane)
    st.math.append(
        Math(
            r"\sigma = \lambda\,\operatorname{tr}(H[e])\,I + 2\mu\,H[e],\qquad "
            r"H[w](t) = w(t) - \int_0^t K(t-s)\,w(s)\,ds",
            "(2.1)",
        )
    )
    st.math.append(Math(rf"\lambda = {tex(lam)},\qquad \mu = {tex(mu)}", "(2.1)"))
    ur, up = sp.Function("u_r")(S.r0, S.phi), sp.Function(r"u_\varphi")(S.r0, S.phi)
    e = strains(ur, up, S.r0)
    for key, lab in (("rr", "rr"), ("pp", r"\varphi\varphi"), ("rp", r"r\varphi")):
        st.math.append(Math(rf"e_{{{lab}}} = {tex(e[key])}", "(2.2)"))
    sig = {k: sp.Function(rf"\sigma_{{{lab}}}")(S.r0, S.phi) for k, lab in _SIG.items()}
    eq = equilibrium(sig, S.r0)
    st.math.append(Math(rf"{tex(eq[0])} = \rho\,\ddot u_r", "(2.3)"))
    st.math.append(Math(rf"{tex(eq[1])} = \rho\,\ddot u_\varphi", "(2.3)"))
    st.math.append(
        Math(
            rf"N = {tex(d.motion.normalisation)},\qquad \varepsilon = {tex(d.motion.eps_definition)}",
            "(2.4)",
        )
    )
    st.math.append(
        Math(
            r"a_{11} H[u] + a_{12} H[v] = "
            + tex(d.motion.inertia)
            + r"\,\frac{\partial^2 u}{\partial t^2},\qquad a_{21} H[u] + a_{22} H[v] = "
            + tex(d.motion.inertia)
            + r"\,\frac{\partial^2 v}{\partial t^2}",
            "(2.4)",
        )
    )
    st.math += _ops_tex(d.motion.a, "a")
    # rigid motions carry no stress: translation along x (u, v) = (cos, -sin), rotation (0, r)
    a = d.motion.a
    pairs = [
        (a[i][0](u_) + a[i][1](v_), 0)
        for u_, v_ in ((sp.cos(S.phi), -sp.sin(S.phi)), (sp.Integer(0), S.r))
        for i in range(2)
    ]
    st.checks.append(
        _check("rigid translation and rotation: a_i1 u + a_i2 v = 0", res.worst(pairs))
    )
    return st


_SIG = {"rr": "rr", "pp": r"\varphi\varphi", "rp": r"r\varphi"}


def _step2(d: Derivation, res: Residuals) -> Step:
    n = d.spec.harmonic
    st = Step(2, STEP_TITLES[2], "(2.5)–(2.6)", f"Ansatz of the harmonic n = {n}.")
    ansatz = rf"u = u_1(r,t)\cos({n}\varphi),\qquad v = v_1(r,t)\sin({n}\varphi)".replace(
        "(1\\varphi)", "\\varphi"
    )
    if n == 0:  # axisymmetric: radial and torsional parts decouple
        ansatz = r"u = u_1(r,t),\qquad v = v_1(r,t)"
    st.math.append(Math(ansatz, "(2.5)"))
    st.math.append(
        Math(
            r"A_{i1} H[u_1] + A_{i2} H[v_1] = "
            + tex(d.separated.inertia)
            + r"\,\frac{\partial^2}{\partial t^2}(u_1, v_1)_i",
            "(2.6)",
        )
    )
    st.math += _ops_tex(d.separated.A, "A")
    w = sp.exp(S.r / 3) + S.r**3
    ang = angular_factors(n)
    pairs = [
        (d.motion.a[i][j](w * ang[j]) / ang[i], d.separated.A[i][j](w))
        for i in range(2)
        for j in range(2)
    ]
    st.checks.append(
        _check(
            "A_ij w = a_ij (w · angular factor) / angular factor, w = e^{r/3} + r³",
            res.worst(pairs),
        )
    )
    return st


def _step3(d: Derivation, res: Residuals) -> Step:
    st = Step(
        3,
        STEP_TITLES[3],
        "(2.7)–(2.8)",
        "Initial conditions u₁(r,0) = u₂(r), v₁(r,0) = v₂(r), zero initial velocity (2.7); "
        "H → −f with f = −1 + K*(p) by the convolution theorem; the transformed equations are "
        "divided by the factor below, so that the coefficient of U'' is f(1−ν) as printed.",
    )
    st.math.append(
        Math(rf"f = -1 + K^*(p),\qquad \text{{factor}} = {tex(d.laplace.normalisation)}", "(2.8)")
    )
    st.math.append(
        Math(
            r"B_{i0} + (B_{i1} + B_{i2}\partial_r + B_{i3}\partial_r^2)X_i"
            r" + (B_{i4} + B_{i5}\partial_r)X_{3-i} = 0,\quad (X_1, X_2) = (U, V)",
            "(2.8)",
        )
    )
    for i in range(2):
        for k, c in d.laplace.B[i].items():
            st.math.append(Math(rf"B_{{{i + 1}{k}}} = {tex(c)}", "(2.8)"))
    Ur, Vr = S.U(S.r), S.V(S.r)
    tests = {Ur: sp.exp(S.r / 3), Vr: S.r**3 * sp.log(S.r), S.u2(S.r): S.r**2, S.v2(S.r): 1 / S.r}
    pairs = []
    for i in range(2):
        own, oth = (Ur, Vr) if i == 0 else (Vr, Ur)
        B = d.laplace.B[i]
        form = (
            B[0]
            + B[1] * own
            + B[2] * sp.diff(own, S.r)
            + B[3] * sp.diff(own, S.r, 2)
            + B[4] * oth
            + B[5] * sp.diff(oth, S.r)
        )
        pairs.append((form.subs(tests).doit(), d.laplace.equations[i].subs(tests).doit()))
    st.checks.append(
        _check("the B-form reproduces the transformed equations (test functions)", res.worst(pairs))
    )
    return st


def _step4(d: Derivation, res: Residuals) -> Step:
    K = d.spec.orders
    st = Step(
        4,
        STEP_TITLES[4],
        "(2.9)–(2.11)",
        f"U = Σ_k ε^(k−1) u_0k(r), V = Σ_k ε^(k−1) v_0k(r) (k = 1..{max(K, 2)}); powers of ε "
        "collected.  For a rigid-translation load the p-dependence separates: "
        "X̂ = Σ_k ε^(k−1) T_k(p) W_k(r), with W_1 the unit order-0 field and C W_(k+1) = W_k.",
    )
    st.math.append(
        Math(
            r"U = \sum_k \varepsilon^{k-1} u_{0k}(r),\quad V = \sum_k \varepsilon^{k-1} v_{0k}(r)",
            "(2.9)",
        )
    )
    for k, eqs in enumerate(d.hierarchy.equations):
        for _i, e in enumerate(eqs):
            st.math.append(
                Math(
                    rf"{tex(sp.collect(e, S.f))} = 0",
                    "(2.10)" if k == 0 else "(2.11)" if k == 1 else "",
                )
            )
    st.math += _ops_tex(d.hierarchy.C, "C")
    for k, T in enumerate(d.time_factors, start=1):
        st.math.append(Math(rf"T_{{{k}}}(p) = {tex(T)}", caption="time factor"))
    # check: the order-0 equations are f C X
    u01, v01 = (fn(S.r) for fn in d.hierarchy.unknowns[0])
    tests = {u01: sp.exp(S.r / 3), v01: S.r**3 * sp.log(S.r)}
    CX = apply_C(d.hierarchy.C, (tests[u01], tests[v01]))
    pairs = [(d.hierarchy.equations[0][i].subs(tests).doit(), S.f * CX[i]) for i in range(2)]
    st.checks.append(
        _check("order ε⁰ equations = f · C (u01, v01) (test functions)", res.worst(pairs))
    )
    return st


def _step5(d: Derivation, res: Residuals) -> Step:
    hom = d.homogeneous
    roots = ", ".join(
        f"{tex(r_)}" + (f"\\ (\\times {m})" if m > 1 else "") for r_, m in hom.roots.items()
    )
    st = Step(
        5,
        STEP_TITLES[5],
        "(2.12)",
        "C (u, v) = 0 is of Euler type: C_ij r^k = r^(k−2) M_ij(k).  A root of multiplicity m "
        "contributes a Jordan chain r^k (w_j ln^j r + … + w_0).",
    )
    st.math.append(Math(rf"M(k) = {tex(hom.M)}"))
    st.math.append(Math(rf"\det M(k) = {tex(hom.charpoly)},\qquad k \in \{{{roots}\}}"))
    for j, bf in enumerate(hom.basis, start=1):
        u, v = bf.components()
        st.math.append(Math(rf"\varphi_{{{j}}}(r) = \left({tex(u)},\ {tex(v)}\right)"))
    st.math.append(
        Math(rf"u_{{01}} = {tex(d.general[0])},\quad v_{{01}} = {tex(d.general[1])}", "(2.12)")
    )
    pairs = []
    for bf in hom.basis:
        CX = apply_C(d.hierarchy.C, bf.components())
        pairs += [(CX[0], 0), (CX[1], 0)]
    st.checks.append(
        _check("C φ_j = 0 for the four basis functions (substitution)", res.worst(pairs))
    )
    with mp.workdps(WORK_DPS):
        M = basis_matrix(hom)
        dets = [abs(_num(M.xreplace(pt).det())) for pt in res.points]
    ok = min(dets) > 1e-20
    st.checks.append(
        Check(
            "linear independence: |det| of the basis matrix at (b, b1)",
            f"min {float(min(dets)):.3e} at {len(dets)} seeded points ({'nonzero' if ok else 'SINGULAR'})",
            ok,
        )
    )
    return st


def _step6(d: Derivation, res: Residuals) -> Step:
    st = Step(
        6,
        STEP_TITLES[6],
        "(2.13)",
        "Undetermined coefficients: the forcing of each power r^m is met by r^(m+2) times a "
        "polynomial in ln r, one degree higher where m+2 is a characteristic root; the "
        "homogeneous part is removed by orthogonality to the resonant basis vectors.  Below: "
        "(2.13) for the paper's forcing with symbolic c0k, p0k (u2, v2 = (2.12) with c0k → p0k), "
        "then the particular parts P_k of the unit fields W_k, in terms of the previous "
        "field's constants.",
    )
    for i, name in enumerate(("u_{02}", "v_{02}")):
        line, where = basis_math(name, d.particular2[i], rf"\beta_{{{name[0]}}}")
        st.math.append(Math(line, "(2.13)"))
        st.where += where
    for fld in d.fields[1:]:
        for i, c in enumerate("uv"):
            line, where = basis_math(
                rf"P_{{{fld.order},{c}}}", fld.particular[i], rf"\xi_{{{fld.order}{c}}}"
            )
            st.math.append(Math(line))
            st.where += where
    # checks
    gen = d.general
    init = tuple(g.subs({S.c(0, k): S.pconst(k) for k in range(1, 5)}) for g in gen)
    forcing = tuple(-(S.p**2 * gen[i] - S.p * init[i]) / S.f for i in range(2))
    CX = apply_C(d.hierarchy.C, d.particular2)
    st.checks.append(
        _check(
            "C (u02, v02) = −(p² (u01, v01) − p (u2, v2)) / f (substitution)",
            res.worst(list(zip(CX, forcing, strict=True))),
        )
    )
    pairs = []
    for prev, fld in zip(d.fields, d.fields[1:], strict=False):
        CP = apply_C(d.hierarchy.C, fld.particular)
        pairs += [(CP[0], prev.u), (CP[1], prev.v)]
    if pairs:
        st.checks.append(
            _check("C P_k = W_(k−1) (substitution, seeded constants)", res.worst(pairs))
        )
    return st


def _step7(d: Derivation, res: Residuals) -> Step:
    hom = d.homogeneous
    conds = conditions(d.spec.boundary, d.spec.motion)
    sign = V_SIGN.get(d.spec.boundary, 0)
    rows = "rows u(b), v(b), u(b₁), v(b₁)"
    if d.spec.is_data:
        which = (
            f"Boundary conditions as data: {d.spec.boundary} (displacements per unit u₀, "
            "tractions per unit E₀ H[u₀]/h)"
        )
        rows = "rows: " + ", ".join(f"{q}({'b' if s_ == 'inner' else 'b₁'})" for s_, q, _ in conds)
    elif d.spec.motion == "rotation":
        which = (
            "Root turned by θ about its axis: u₁(b) = 0, v₁(b) = b θ, u₁(b₁) = v₁(b₁) = 0; per "
            "unit b θ the order-0 data are (0, 1, 0, 0)"
        )
    else:
        which = (
            f"Boundary set '{d.spec.boundary}': u₁(b) = u₀, v₁(b) = {'−' if sign < 0 else '+'}u₀, "
            f"u₁(b₁) = v₁(b₁) = 0; per unit u₀ the order-0 data are (1, {sign}, 0, 0)"
        )
    st = Step(
        7,
        STEP_TITLES[7],
        "(2.14)",
        which + " and every higher order has zero data.  The constants solve "
        f"M_bc c = data, with M_bc the basis functions at b and b₁ ({rows}).",
    )
    unit_data = tuple(boundary_data(d.spec.boundary, d.spec.motion))
    M = basis_matrix(hom, rows=condition_rows(hom, conds, d.n, d.spec.plane))
    st.math.append(Math(rf"M_{{bc}} = {tex(M)}"))
    st.math.append(Math(r"\ell = \ln(b_1/b)", caption="named sub-expression"))
    gam = [with_ell(g) for g in d.gamma]
    dens = [set(f for f, _ in sp.factor_list(sp.denom(sp.together(g)))[1]) for g in gam]
    common = set.intersection(*dens) if dens else set()
    common = {c for c in common if c.has(ELL)}
    sub = {}
    if common:
        D = max(common, key=sp.count_ops)
        st.where.append(Math(rf"{tex(DELTA)} = {tex(tidy(D))}"))
        sub = {D: DELTA, -D: -DELTA}
    for k, g in enumerate(gam, start=1):
        shown = sp.factor(g).xreplace(sub) if sub else tidy(g)
        st.math.append(Math(rf"\gamma_{{{k}}} = {tex(shown)}"))
    st.math.append(Math(r"W_1 = \sum_{j=1}^{4} \gamma_j \varphi_j(r)"))
    for fld in d.fields[1:]:
        q = field_constants(fld.order)
        qv = ",".join(tex(s_) for s_ in q)
        k = fld.order
        st.math.append(
            Math(
                rf"W_{{{k}}} = P_{{{k}}} + \sum_j q_{{{k},j}} \varphi_j,\qquad ({qv})^T = "
                rf"-M_{{bc}}^{{-1}} \left(P_{{{k}}}(b), P_{{{k}}}(b_1)\right)^T",
                caption=f"{sum(sp.count_ops(c) for c in fld.constants)} operations when expanded; "
                "values in the fingerprints",
            )
        )
    pairs = []
    for fld in d.fields:
        for c, data in zip(conds, unit_data, strict=True):
            value = condition_value((fld.u, fld.v), c, d.n, d.spec.plane)
            pairs.append((value, data if fld.order == 1 else 0))
    st.checks.append(
        _check(
            "W_k at b and b₁ against the boundary data (derived constants)",
            res.worst(pairs, nested=True),
        )
    )
    pairs = []
    for prev, fld in zip(d.fields, d.fields[1:], strict=False):
        CW = apply_C(d.hierarchy.C, (fld.u, fld.v))
        pairs += [(CW[0], prev.u), (CW[1], prev.v)]
    CW = apply_C(d.hierarchy.C, (d.fields[0].u, d.fields[0].v))
    pairs += [(CW[0], 0), (CW[1], 0)]
    st.checks.append(
        _check(
            "C W_1 = 0, C W_k = W_(k−1) with the derived constants", res.worst(pairs, nested=True)
        )
    )
    return st


def _step8(d: Derivation, res: Residuals) -> Step:
    n = d.spec.harmonic
    st = Step(
        8,
        STEP_TITLES[8],
        "",
        "σ̂ = −f E₀ s[X̂]: Hooke's law (2.1) of the displacement amplitudes, H → −f.  Per unit "
        "field: σ̂/E₀ = Σ_k ε^(k−1) G_k(p) S_k(r) with G_k = −f T_k; "
        + (
            "no angular factors (harmonic 0)"
            if n == 0
            else f"σ_rr, σ_φφ, σ_zz carry cos({_n(n)}φ), σ_rφ carries sin({_n(n)}φ)"
        )
        + ".  S_k below in the basis r^m ln^j r, with the "
        "constants of step 7 as symbols.",
    )
    names = {"rr": "rr", "pp": r"\varphi\varphi", "rp": r"r\varphi", "zz": "zz"}
    for fld in d.fields:
        for key in COMPONENTS:
            line, where = basis_math(
                rf"S_{{{fld.order},{names[key]}}}", fld.stress[key], rf"\zeta_{{{fld.order}{key}}}"
            )
            st.math.append(Math(line))
            st.where += where
    # equilibrium: div s[W_k] = C W_k / ((1+nu)(1-2nu)) = W_(k-1) / ((1+nu)(1-2nu))
    au, av = angular_factors(n)
    ang = {"rr": au, "pp": au, "rp": av}
    scale = 1 / ((1 + S.nu) * (1 - 2 * S.nu))
    pairs = []
    prev = (sp.Integer(0), sp.Integer(0))
    for fld in d.fields:
        sig = {k: fld.stress[k] * ang[k] for k in ang}
        div = equilibrium(sig, S.r)
        pairs += [(div[0] / ang["rr"], scale * prev[0]), (div[1] / ang["rp"], scale * prev[1])]
        prev = (fld.u, fld.v)
    st.checks.append(
        _check(
            "equilibrium of the stress amplitudes: div S_1 = 0, div S_k = W_(k−1)/((1+ν)(1−2ν))",
            res.worst(pairs, nested=True),
        )
    )
    return st


def _n(n: int) -> str:
    return "" if n == 1 else str(n)


STEPS = (_step1, _step2, _step3, _step4, _step5, _step6, _step7, _step8)


def _step_of(label: str) -> int | None:
    for prefix, step in _STEP_OF_PREFIX.items():
        if label.startswith(prefix):
            return step
    return None


def build(d: Derivation, audit: list | None = None, fingerprints: dict | None = None) -> Document:
    """The document of ``d``; ``audit``: AuditResults of the paper's items against ``d``."""
    res = Residuals(d)
    steps = [fn(d, res) for fn in STEPS]
    numbers: list[Item] = []
    for r in audit or ():
        item = Item(
            r.label,
            r.status,
            _strip_tag(r.printed_latex),
            _strip_tag(r.derived_latex) if len(r.derived_latex) <= LONG else "",
            r.note,
            r.kind,
        )
        step = _step_of(r.label)
        if r.kind == "number" or step is None:
            if r.status != "not-checked":
                numbers.append(item)
            continue
        if r.printed_latex and "not printed" not in r.printed.lower():
            steps[step - 1].items.append(item)
    if fingerprints is not None:
        for st in steps:
            st.digest = step_digest(fingerprints, st.number)
            st.fingerprints = [
                (name, _first(q["values"][0]))
                for name, q in fingerprints["quantities"].items()
                if q["step"] == st.number
            ]
    if audit is None:
        summary = "Audit not run."
    else:
        counts: dict[str, int] = {}
        for r in audit:
            counts[r.status] = counts.get(r.status, 0) + 1
        summary = (
            f"{len(audit)} printed items of the paper compared with this derivation: "
            + ", ".join(f"{v} {k}" for k, v in counts.items())
            + ".  Operators by their action on an arbitrary w, equations up to a nonzero factor "
            "term by term; each difference confirmed by a 30-digit numeric second opinion (pdlsym audit)."
        )
    fp_note = (
        "Fingerprints not computed."
        if fingerprints is None
        else f"Values at {len(fingerprints['points'])} seeded parameter points "
        f"(seed {fingerprints['seed']}), {fingerprints['digits']} digits; the first point is "
        "listed, the step hash covers all points (20 digits)."
    )
    return Document(d.spec, steps, numbers, summary, fp_note)


def _first(v: Any) -> str:
    if isinstance(v, list):
        im = v[1] if v[1].startswith("-") else "+" + v[1]
        return f"{v[0]} {im[0]} {im[1:]} i"
    return v


# --------------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------------
def _env():
    import jinja2

    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=jinja2.select_autoescape(["html"]),
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
    )


def render_markdown(doc: Document) -> str:
    return _env().get_template("derivation.md.jinja").render(doc=doc)


def mathml(latex: str, display: bool = True) -> str:
    """LaTeX -> presentation MathML (latex2mathml), for the self-contained HTML."""
    from latex2mathml.converter import convert

    return convert(latex, display="block" if display else "inline")


def render_html(doc: Document) -> str:
    from markupsafe import Markup

    env = _env()
    env.filters["mathml"] = lambda s, display=True: Markup(mathml(s, display))
    return env.get_template("derivation.html.jinja").render(doc=doc)
