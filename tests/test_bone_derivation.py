"""Substitution checks of the two-layer derivation (spec ``bone``), of what the bone family
prints (the Euler form's M and output map, the exponential by Cayley-Hamilton) and of the
generated module against an mpmath evaluation of the symbolic solution.  Symbolic, hence slow.

Residuals are exact: the parameters are rationals, and log b, log b1, log b2, log r are
independent symbols (the derivation never uses a relation between them), so every residual
is a rational function that must cancel to 0.
"""

from pathlib import Path

import mpmath
import numpy as np
import pdlsym_generated.bone as gen
import pytest
import sympy as sp
from pdlsym_derivation import bonegen, families
from pdlsym_derivation import symbols as S
from pdlsym_derivation.bone import derive_bone
from pdlsym_derivation.emitted import verbatim
from pdlsym_derivation.firstorder import EulerSystem, spectrum
from pdlsym_derivation.linop import LinOp
from pdlsym_derivation.pipeline import derive
from pdlsym_derivation.printing import euler
from pdlsym_derivation.spec import OUTERS, SPEC_DIR, Spec, SpecError
from pdlsym_derivation.stresses import stress_amplitudes

SPEC = Spec.from_file(SPEC_DIR / "bone.toml")
LOGS = {sp.log(x): sp.Symbol(f"L_{x}") for x in (S.b, S.b1, S.b2, S.r)}
POINT = {
    S.b: sp.Rational(1, 5),
    S.b1: sp.Rational(6, 25),
    S.b2: sp.Rational(2, 5),
    S.nu: sp.Rational(49, 100),
    S.nu_b: sp.Rational(3, 10),
    S.beta: sp.Rational(1, 7),
}


@pytest.fixture(scope="module")
def solved():
    """The eight constants at POINT, block by block (each value cancelled: rational
    functions of the log symbols), and the layers' basis functions."""
    B = derive_bone(SPEC)
    vals: dict = {}
    for syms, exprs in B.blocks.items():
        for s_, e in zip(syms, exprs, strict=True):
            vals[s_] = sp.cancel(e.xreplace(LOGS).xreplace(POINT).xreplace(vals))
    lig = [sp.cancel(c.xreplace(vals).xreplace(POINT)) for c in B.ligament]
    bone = [sp.cancel(POINT[S.beta] * d.xreplace(vals)) for d in B.bone]
    return B, {"ligament": lig, "bone": bone}


def _field(B, consts, layer, rad=None):
    """(u, v) of ``layer`` at POINT; at r = rad (b, b1 or b2) with log r -> log rad."""
    nu = POINT[S.nu] if layer == "ligament" else POINT[S.nu_b]
    out = []
    for i in range(2):
        e = sum(c * bf[i] for c, bf in zip(consts, B.basis(layer), strict=True))
        e = e.xreplace({S.nu: nu, S.nu_b: nu})
        if rad is not None:
            e = e.xreplace({sp.log(S.r): LOGS[sp.log(rad)]}).xreplace({S.r: POINT[rad]})
        out.append(e)
    return out


def _exact_zero(e) -> bool:
    return sp.cancel(sp.together(sp.expand(e))) == 0


def _tractions_at(B, consts, layer, rad):
    nu = POINT[S.nu] if layer == "ligament" else POINT[S.nu_b]
    u, v = _field(B, consts, layer)
    amp = stress_amplitudes(u, v, 1, "strain")
    return [
        amp[k]
        .xreplace({S.nu: nu})
        .xreplace({sp.log(S.r): LOGS[sp.log(rad)]})
        .xreplace({S.r: POINT[rad]})
        for k in ("rr", "rp")
    ]


def test_equations_hold_in_both_layers(solved):
    """Each layer's field is sum_k c_k phi_k with constants free of r, and C phi_k = 0 for
    every basis function of (2.12) with the layer's own Poisson's ratio (residual 0)."""
    B, consts = solved
    C = derive(SPEC).hierarchy.C
    for layer, nu in (("ligament", POINT[S.nu]), ("bone", POINT[S.nu_b])):
        assert not any(c.has(S.r) for c in consts[layer])
        Cn = [
            [
                LinOp(op.variables, tuple((k, c.xreplace({S.nu: nu})) for k, c in op.coeffs))
                for op in row
            ]
            for row in C
        ]
        for u, v in B.basis(layer):
            u, v = u.xreplace({S.nu: nu, S.nu_b: nu}), v.xreplace({S.nu: nu, S.nu_b: nu})
            for i in range(2):
                assert sp.simplify(Cn[i][0](u) + Cn[i][1](v)) == 0, (layer, i)


def test_root_interface_and_clamp_conditions(solved):
    B, consts = solved
    L, Bo = consts["ligament"], consts["bone"]
    ub, vb = _field(B, L, "ligament", S.b)
    assert _exact_zero(ub - 1) and _exact_zero(vb + 1)
    for i, (a, c) in enumerate(
        zip(_field(B, L, "ligament", S.b1), _field(B, Bo, "bone", S.b1), strict=True)
    ):
        assert _exact_zero(a - c), f"continuity {i}"
    for i, e in enumerate(_field(B, Bo, "bone", S.b2)):
        assert _exact_zero(e), f"clamp {i}"
    tl = _tractions_at(B, L, "ligament", S.b1)
    tb = _tractions_at(B, Bo, "bone", S.b1)
    for i in range(2):
        assert _exact_zero(POINT[S.beta] * tl[i] - tb[i]), f"traction {i}"


def test_orders_above_one_are_refused_with_the_reason():
    with pytest.raises(SpecError, match="orders=2 is out of range for outer='bone'.*inertia"):
        Spec(name="x", orders=2, outer="bone")
    with pytest.raises(SpecError, match="outer='soft' is invalid"):
        Spec(name="x", outer="soft")


def test_generated_fields_against_mpmath_of_the_symbolic_solution():
    """The generated fields (Euler-form exponentials, not this closed form) against the
    derivation's closed-form blocks evaluated in mpmath at 40 digits, block by block (the
    nesting of ``BoneSolution.blocks``), over b1/b = 1.001..5, nu up to 0.499, E_bone/E0 =
    1, 1e9.  Worst relative error, normwise over r (both layers): printed and asserted.  (The
    closed form in double precision lost up to 8e-4 of the displacement here: issue 24.)"""
    B = derive_bone(SPEC)
    geo = (S.b, S.b1, S.b2, S.nu, S.nu_b, S.beta)
    blocks = []
    for syms, exprs in B.blocks.items():
        args = [*geo, *[s_ for prev, _ in blocks for s_ in prev]]
        blocks.append((syms, sp.lambdify(args, list(exprs), "mpmath")))
    comps = {}
    for layer in ("ligament", "bone"):
        row = []
        for u, v in B.basis(layer):
            amp = stress_amplitudes(
                u.xreplace({S.nu_b: S.nu}), v.xreplace({S.nu_b: S.nu}), 1, "strain"
            )
            row.append(
                [u.xreplace({S.nu_b: S.nu}), v.xreplace({S.nu_b: S.nu})]
                + [amp[k] for k in ("rr", "pp", "rp", "zz")]
            )
        comps[layer] = sp.lambdify((S.r, S.nu), row, "mpmath")
    lig = sp.lambdify(
        [s_ for syms, _ in blocks for s_ in syms] + [S.beta], list(B.ligament), "mpmath"
    )
    bon = sp.lambdify([s_ for syms, _ in blocks for s_ in syms], list(B.bone), "mpmath")

    def reference(r, nu, b, b1, beta, nu_b, b2):
        with mpmath.workdps(40):
            g = [mpmath.mpf(x) for x in (b, b1, b2, nu, nu_b, beta)]
            known: list = []
            for _, fn in blocks:
                known += fn(*g, *known)
            c, d = lig(*known, g[5]), bon(*known)
            out = []
            for x in r:
                layer, cc, nn = ("ligament", c, g[3]) if x <= b1 else ("bone", d, g[4])
                rows = comps[layer](mpmath.mpf(x), nn)
                vals = [mpmath.fsum(cc[k] * rows[k][j] for k in range(4)) for j in range(6)]
                if layer == "bone":  # displacement beta * d; stress per unit ligament modulus
                    vals = [g[5] * v for v in vals[:2]] + vals[2:]
                out.append([float(v) for v in vals])
            return np.array(out)

    worst: dict = {}
    by_ratio: dict = {}
    b = 0.21
    # the corners and the middle of the range (the dense map against the independent
    # two-layer solution is tests/test_bone_accuracy.py)
    for thin in (1.001, 1.08, 5.0):
        b1 = b * thin
        b2 = b1 + 0.15
        for nu in (0.3, 0.49, 0.499):
            for q in (1.0, 1e9):
                r = np.concatenate([np.linspace(b, b1, 5), np.linspace(b1, b2, 4)[1:]])
                W, Sg = gen.fields(r, nu, b, b1, 1 / q, 0.3, b2)
                ref = reference(r, nu, b, b1, 1 / q, 0.3, b2)
                eu = np.abs(W[0].T - ref[:, :2]).max() / np.abs(ref[:, :2]).max()
                es = np.abs(Sg[0].T - ref[:, 2:]).max() / np.abs(ref[:, 2:]).max()
                old = worst.get((thin, nu), (0.0, 0.0))
                worst[(thin, nu)] = (max(old[0], es), max(old[1], eu))
                if thin >= 1.08:
                    old = by_ratio.get(q, (0.0, 0.0))
                    by_ratio[q] = (max(old[0], es), max(old[1], eu))
    for (thin, nu), (es, eu) in worst.items():
        print(f"b1/b = {thin:g}, nu = {nu:g}: stress {es:.1e}, displacement {eu:.1e}")
    for (thin, nu), (es, eu) in worst.items():
        assert es <= 1e-13 and eu <= 1e-13, (thin, nu, es, eu)
    for q, (es, eu) in by_ratio.items():
        print(f"E_bone/E0 = {q:g} (b1/b >= 1.08): stress {es:.1e}, displacement {eu:.1e}")


def _printed_matrices(spec):
    """M and Y rebuilt from what the family prints: sum_j f_j C_j (bonegen.decompose)."""
    eu = euler(spec)
    Y = bonegen.output_map(eu.Ot)
    entries = [eu.M[i, j] for i in range(4) for j in range(4)]
    entries += [Y[i, j] for i in range(6) for j in range(4)]
    funcs, table = bonegen.decompose(entries)
    flat = [sum(table[j][k] * funcs[j] for j in range(len(funcs))) for k in range(len(entries))]
    return eu, Y, sp.Matrix(4, 4, flat[:16]), sp.Matrix(6, 4, flat[16:])


@pytest.mark.long
def test_printed_decomposition_is_the_euler_form():
    """sum_j f_j C_j is M and Y of euler_form exactly (residual 0), the generated module's
    _functions/_COEFFS evaluate to them, and Y maps z to (U, V, r S_rr, r S_pp, r S_rp, r S_zz)
    with S_pp, S_zz of Hooke's law (the Ot rows)."""
    eu, Y, M, Yp = _printed_matrices(SPEC)
    assert (M - eu.M).applyfunc(sp.cancel) == sp.zeros(4, 4)
    assert (Yp - Y).applyfunc(sp.cancel) == sp.zeros(6, 4)
    assert Y[3, :] == eu.Ot[0, :] and Y[5, :] == eu.Ot[1, :]
    fM, fY = sp.lambdify(S.nu, eu.M, "mpmath"), sp.lambdify(S.nu, Y, "mpmath")
    for nu in (-0.9, 0.0, 0.3, 0.49, 0.4999):
        Mg, Yg = gen._matrices(np.array([0.5 - nu]))
        want = np.array(fM(mpmath.mpf(nu)).tolist(), dtype=float)
        assert np.abs(Mg[0] - want).max() <= 4e-15 * np.abs(want).max(), nu
        wantY = np.array(fY(mpmath.mpf(nu)).tolist(), dtype=float)
        assert np.abs(Yg[0] - wantY).max() <= 4e-15 * np.abs(wantY).max(), nu


def test_exponential_is_the_rigid_modules_one_with_the_derived_spectrum():
    """The bone module carries the emitted exponential (one implementation with the rigid-wall
    modules) and M's spectrum 2, 0, 0, -2 for every nu; exp(M t) agrees with mpmath's
    40-digit expm to 1e-15 over thin to thick layers and both signs of t (the clamp side
    propagates inward), exp(0) = I exactly."""
    eu = euler(SPEC)
    lam = sp.symbols("lam")
    assert sp.expand(eu.M.charpoly(lam).as_expr() - (lam**4 - 4 * lam**2)) == 0
    assert gen._SPECTRUM == spectrum(eu) == (2, 0, 0, -2)
    assert (
        "def _exp(" in verbatim("expm.py") and verbatim("expm.py") in Path(gen.__file__).read_text()
    )
    for nu in (0.3, 0.4999, -0.5):
        M, _ = gen._matrices(np.array([0.5 - nu]))
        ts = np.array([1e-8, 1e-3, 0.1, 0.2499, 0.2501, 0.7, 2.3, -0.5, -4.6])
        got = gen._exp(np.repeat(M, ts.size, axis=0), ts, gen._SPECTRUM)
        for k, tk in enumerate(ts):
            with mpmath.workdps(40):
                want = np.array(
                    mpmath.expm(mpmath.matrix(M[0].tolist()) * tk).tolist(), dtype=float
                )
            assert np.abs(got[k] - want).max() <= 1e-15 * np.abs(want).max(), (nu, tk)
        assert np.array_equal(gen._exp(M, np.zeros(1), gen._SPECTRUM)[0], np.eye(4))


def test_family_refuses_a_spectrum_that_depends_on_nu(monkeypatch):
    """The exponential needs M's eigenvalues to be integers independent of nu: an Euler matrix
    whose characteristic polynomial depends on nu is refused with the reason."""
    eu = euler(SPEC)
    other = EulerSystem(M=sp.diag(S.nu, 2, 3, 4), G=eu.G, Ot=eu.Ot, power=eu.power)
    monkeypatch.setattr(bonegen, "euler", lambda spec: other)
    with pytest.raises(ValueError, match="characteristic polynomial.*depends on nu"):
        bonegen.build(SPEC)


def test_one_family_per_wall_and_no_family_branch_in_the_framework():
    """Every socket wall of the spec has a registered family and vice versa; the framework
    (codegen, rendercache) and the shared printing pieces never branch on a family nor
    import one (codegen reaches them through the registry only)."""
    assert set(families.FAMILIES) == set(OUTERS)
    assert families.family(SPEC) is bonegen.FAMILY
    here = Path(families.__file__).parent
    for name in ("codegen.py", "rendercache.py", "printing.py"):
        text = (here / name).read_text()
        assert '"bone"' not in text and '"rigid"' not in text, name
        assert "import bonegen" not in text and "from .bonegen" not in text, name
        assert "import rigidgen" not in text and "from .rigidgen" not in text, name
