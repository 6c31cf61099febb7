"""Boundary data with tractions, generated and run: derivation/specs/examples/root_traction.toml
(a uniform traction along x on the root, the wall clamped) and sliding.toml (a wall that holds
the ligament radially and lets it slide), from TOML only, through ``Model(spec=...)``.

The generated modules solve the root state of the Euler-form system for any mix of
displacement and traction data (derivation/emitted/propagation.py, ``_root_state``).  Checked
here, over the accepted range of nu and of the ligament's thickness b1/b:

* W_1 (U, V, S_rr, S_rphi) against the elastic annulus solved in 40 digits with the same
  conditions (tests/independent/annulus.py, imports nothing from pdlsym);
* W_1 and W_2 against the derivation's own fields evaluated in mpmath (the constants solved
  symbolically, :func:`pdlsym_derivation.pipeline.derive`);
* through ``Model``: the displacement of the root and the stress at the wall in SI units
  against the same annulus, and the wall's reaction against the root's load, by equilibrium
  of the annulus (written here: the x-force of the tractions at b and at b1 is the same).

The substitution residuals (every W_k in its hierarchy equation and its conditions, 0 to
1e-40 at exact points) are in tests/test_boundary_data.py.  Generating each example takes
~40 s (the derivation runs; the render cache keeps it), hence slow.
"""

from __future__ import annotations

import warnings

import mpmath
import numpy as np
import pytest
import sympy as sp
from independent.annulus import solve_exact_conditions
from pdlsym_derivation.spec import SPEC_DIR, Spec

from pdlsym import Model, Step
from pdlsym.kernels import Elastic
from pdlsym.solution import bind
from pdlsym.validity import OrdersWarning

#: every test here derives or generates a data spec: make test-long (CI runs it); make test
#: keeps one data edit end to end (tests/test_boundary_data.py, the sliding interface)
pytestmark = [pytest.mark.slow, pytest.mark.long]

EXAMPLES = SPEC_DIR / "examples"
NAMES = ("root_traction", "sliding")
#: the accepted Poisson ratios (-1 < nu < 1/2) up to near incompressibility, and b1/b from
#: the thinnest accepted ligament ((b1 - b)/b >= 1e-3) through the paper's (1.0587) to thick
#: ones (b1/b > 4 takes the closed form in the generated module)
NUS = (-0.5, 0.0, 0.25, 0.3, 0.45, 0.49, 0.499, 0.4999, 0.49999)
RATIOS = (1.001, 1.01, 1.0587, 1.3, 2.0, 3.9, 4.1, 10.0, 100.0)


def _model(name: str, **kw) -> Model:
    with warnings.catch_warnings():  # orders = 2 at the paper's eps: warned, irrelevant here
        warnings.simplefilter("ignore", OrdersWarning)
        return Model(spec=EXAMPLES / f"{name}.toml", **kw)


@pytest.fixture(scope="module")
def models() -> dict[str, Model]:
    return {name: _model(name) for name in NAMES}


def _conditions(name: str):
    from pdlsym_derivation.boundary import conditions

    return conditions(Spec.from_file(EXAMPLES / f"{name}.toml").boundary)


def _reference(name: str, nu: float, b: float, b1: float, r: np.ndarray) -> np.ndarray:
    """(U, V, S_rr, S_rphi) of the annulus with the spec's conditions at r, shape (4, r)."""
    with mpmath.workdps(40):
        ref = solve_exact_conditions(1, nu, b, b1, _conditions(name))
        rows = []
        for x in r:
            a = ref.amplitudes(x)
            rows.append([float(ref.U(x)), float(ref.V(x)), float(a[0]), float(a[2])])
    return np.array(rows).T


@pytest.mark.parametrize("name", NAMES)
def test_unit_field_equals_the_annulus_over_nu_and_thickness(models, name):
    """W_1 of the generated module vs the 40-digit annulus, normwise over five radii per
    component, every (nu, b1/b) of the map: measured <= 9.6e-15 (root traction) and
    3.2e-15 (sliding)."""
    g = models[name].generated
    worst = 0.0
    for nu in NUS:
        for ratio in RATIOS:
            b = 0.2
            b1 = b * ratio
            r = b + (b1 - b) * np.array([0.0, 0.1, 0.5, 0.9, 1.0])
            disp, stress = g.fields(r, nu, b, b1)
            got = np.vstack([disp[0], stress[0][[0, 2]]])
            want = _reference(name, nu, b, b1, r)
            err = np.abs(got - want).max(axis=1) / np.abs(want).max(axis=1)
            assert err.max() < 5e-14, (name, nu, ratio, err)
            worst = max(worst, err.max())
    print(f"{name}: W_1 vs the annulus, worst normwise {worst:.1e}")


def _symbolic_fields(spec: Spec):
    """The derivation's W_k (u, v, S_rr, S_rphi), k = 1, 2, as mpmath functions of
    (r, nu, b, b1): the constants of each order from their derived expressions, in turn."""
    from pdlsym_derivation import symbols as S
    from pdlsym_derivation.pipeline import derive, field_constants

    d = derive(spec)
    consts = [c for f in d.fields for c in field_constants(f.order)]
    args = [S.r, S.nu, S.b, S.b1, *consts]
    const_fns = [
        sp.lambdify([S.nu, S.b, S.b1, *consts], list(f.constants), "mpmath") for f in d.fields
    ]
    field_fns = [
        sp.lambdify(args, [f.u, f.v, f.stress["rr"], f.stress["rp"]], "mpmath") for f in d.fields
    ]

    def evaluate(r, nu, b, b1):
        vals = [mpmath.mpf(0)] * len(consts)
        for k, fn in enumerate(const_fns):
            vals[4 * k : 4 * k + 4] = fn(nu, b, b1, *vals)
        return [[fn(x, nu, b, b1, *vals) for x in r] for fn in field_fns]

    return evaluate


@pytest.mark.parametrize("name", NAMES)
def test_generated_fields_equal_the_derivation_to_both_orders(models, name):
    """W_1 and W_2 (displacements and tractions) of the generated module vs the derivation's
    closed form in 40 digits: the root-state solve takes the same conditions as the symbolic
    one, for the order with data and for the one with zero data.  Measured, normwise over
    (U, V) and over (S_rr, S_rphi): <= 2.1e-14 (root traction), 3.0e-13 (sliding: W_2's
    S_rr at b1/b = 1.001, a component ~1e-2 of S_rphi)."""
    g = models[name].generated
    assert g.ORDERS == 2
    evaluate = _symbolic_fields(Spec.from_file(EXAMPLES / f"{name}.toml"))
    worst = 0.0
    for nu in (0.3, 0.45, 0.49, 0.4999):
        for ratio in (1.001, 1.0587, 2.0, 10.0):
            b = 0.2
            b1 = b * ratio
            r = b + (b1 - b) * np.array([0.0, 0.3, 0.8, 1.0])
            disp, stress = g.fields(r, nu, b, b1)
            with mpmath.workdps(40):
                ref = evaluate([mpmath.mpf(x) for x in r], *(mpmath.mpf(x) for x in (nu, b, b1)))
            for k in range(2):
                got = np.vstack([disp[k], stress[k][[0, 2]]])
                want = np.array([[float(x) for x in row] for row in ref[k]]).T  # (4, r)
                # normwise over (U, V) and over (S_rr, S_rphi): the sliding wall's W_2 has a
                # radial part ~1e-2 of its tangential one, which carries the solve's error
                err = [
                    np.abs(got[i] - want[i]).max() / np.abs(want[i]).max()
                    for i in (slice(0, 2), slice(2, 4))
                ]
                assert max(err) < 1e-12, (name, k + 1, nu, ratio, err)
                worst = max(worst, *err)
    print(f"{name}: W_1, W_2 vs the derivation, worst normwise {worst:.1e}")


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.4999])
def test_root_traction_model_against_the_annulus_and_equilibrium(nu):
    """``Model(spec=root_traction.toml)`` with an elastic ligament: a traction T = E0 u0/h
    along x on the root (sigma_rr = T cos phi, sigma_rphi = -T sin phi at r = b).  The root
    moves by u0 U(b) (U of the annulus with unit traction), the wall carries
    E0 u0/h S_rr(b1) cos phi; and the wall's x-force pi b1 (A_rr - A_rphi)(b1) balances the
    root's 2 pi b T (no body force: the annulus is in equilibrium)."""
    m = _model("root_traction", kernel=Elastic(), nu=nu)
    u0 = 1e-6
    t = np.array([0.0, 60.0, 3600.0])
    load = Step(u0)
    ref = _reference("root_traction", nu, m.b / m.h, m.b1 / m.h, np.array([m.b, m.b1]) / m.h)
    ur = m.displacement(m.b, 0.0, t, load).ur
    assert np.abs(ur / (u0 * ref[0, 0]) - 1).max() < 1e-12
    T = m.E0 * u0 / m.h
    at_b, at_b1 = m.stress(m.b, 0.0, t, load), m.stress(m.b1, 0.0, t, load)
    assert np.abs(at_b.rr / T - 1).max() < 1e-13  # the data
    assert np.abs(at_b1.rr / (T * ref[2, 1]) - 1).max() < 1e-12
    quarter = m.stress(m.b1, np.pi / 2, t, load).rp  # sigma_rphi = A_rphi sin(phi)
    wall = np.pi * m.b1 * (at_b1.rr - quarter)
    assert np.abs(wall / (2 * np.pi * m.b * T) - 1).max() < 1e-11


def test_root_traction_relaxes_with_the_kernel(models):
    """With the paper's kernel the prescribed traction is E0 H[u0](t)/h, the load relaxed by
    the kernel ((2.1); docs/model_edits.md): sigma_rr(b, 0, t) equals E0 g(t)/h with
    g = ``stress_time_factor``, while the root's displacement stays u0 U(b) (order 1)."""
    m = models["root_traction"]
    u0 = 1e-6
    t = np.array([1.0, 60.0, 3600.0, 18000.0])
    load = Step(u0)
    g = m.stress_time_factor(t, load)
    assert np.abs(g / u0 - 1).max() > 0.1  # the kernel relaxes: not the elastic traction
    srr = m.stress(m.b, 0.0, t, load).rr
    assert np.abs(srr / (m.E0 * g / m.h) - 1).max() < 1e-12
    ref = _reference("root_traction", m.nu, m.b / m.h, m.b1 / m.h, np.array([m.b]) / m.h)
    ur = m.displacement(m.b, 0.0, t, load).ur
    assert np.abs(ur / (u0 * ref[0, 0]) - 1).max() < 1e-10


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.4999])
def test_sliding_model_against_the_annulus(nu):
    """``Model(spec=sliding.toml)`` with an elastic ligament: the root's reaction force
    pi b (A_rr - A_rphi)(b) and the slip u_phi(b1) of the ligament along the wall against the
    annulus solved with u_r(b1) = 0, S_rphi(b1) = 0."""
    m = _model("sliding", kernel=Elastic(), nu=nu)
    u0 = 1e-6
    t = np.array([0.0, 3600.0])
    load = Step(u0)
    ref = _reference("sliding", nu, m.b / m.h, m.b1 / m.h, np.array([m.b, m.b1]) / m.h)
    want = np.pi * m.b * m.E0 * u0 / m.h * (ref[2, 0] - ref[3, 0])
    assert np.abs(m.reaction_force(t, load) / want - 1).max() < 1e-12
    slip = m.displacement(m.b1, np.pi / 2, t, load).uphi
    assert abs(ref[1, 1]) > 1e-3  # the wall lets it slide
    assert np.abs(slip / (u0 * ref[1, 1]) - 1).max() < 1e-11
    assert np.all(m.displacement(m.b1, 0.0, t, load).ur == 0.0)  # held radially, exactly


# ------------------------------------------------------- a combined translation + rotation


def _torsion(nu: float, b: float, b1: float, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The elastic annulus twisted by a unit b theta at r = b and clamped at b1 (harmonic 0,
    written here): u_phi = A r + B/r (u_r = 0; the Navier equation's homogeneous solutions),
    u_phi(b) = 1, u_phi(b1) = 0; sigma_rphi / E = mu (du_phi/dr - u_phi/r) = -2 mu B / r^2,
    mu = 1 / (2 (1 + nu)).  Returns (u_phi, sigma_rphi / E) at r."""
    with mpmath.workdps(40):
        b, b1 = mpmath.mpf(b), mpmath.mpf(b1)
        B = 1 / (1 / b - b / b1**2)
        A = -B / b1**2
        mu = 1 / (2 * (1 + mpmath.mpf(nu)))
        u = [float(A * x + B / x) for x in map(mpmath.mpf, r)]
        s = [float(-2 * mu * B / mpmath.mpf(x) ** 2) for x in r]
    return np.array(u), np.array(s)


@pytest.mark.parametrize("orders", [2, 1])
def test_combined_translation_and_rotation_is_the_sum_of_two_closed_forms(orders, tmp_path):
    """derivation/specs/examples/translation_rotation.toml: the root translated by u0 along
    x and turned by theta = u0/b at once, two load cases superposed: ``Model(spec=file)``
    returns ``superpose(file)``'s :class:`Superposition`.  With an
    elastic ligament its stress and displacement at every (r, phi) equal the translation's
    annulus (n = 1, tests/independent/annulus.py) plus the torsion's closed form (above), its
    reaction force the translation's and its moment the torsion's 2 pi b^2 sigma_rphi(b).
    Orders 2: the cases are the built-in paper and rotation specs but for their names, so
    the committed modules are bound; orders 1: both cases are generated (~30 s)."""
    from pdlsym.solution import Superposition, superpose

    path = EXAMPLES / "translation_rotation.toml"
    if orders == 1:
        text = path.read_text().replace("orders = 2", "orders = 1")
        path = tmp_path / "combined1.toml"
        path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OrdersWarning)
        for nu in (0.3, 0.45, 0.49, 0.4999) if orders == 2 else (0.49,):
            sup = Model(spec=path, kernel=Elastic(), nu=nu)
            assert isinstance(sup, Superposition)
            direct = superpose(path, kernel=Elastic(), nu=nu)
            assert [c._solution.source for c in direct.models] == [
                c._solution.source for c in sup.models
            ]
            assert sup.names == ("translation", "rotation") and sup.scales == (1.0, 1.0)
            assert [c.orders for c in sup.models] == [orders, orders]
            m = sup.models[0]
            assert [c.motion for c in sup.models] == ["translation", "rotation"]
            u0 = 1e-6
            load = Step(u0)
            b, b1 = m.b / m.h, m.b1 / m.h
            rs = np.linspace(m.b, m.b1, 4)
            phi = np.array([0.0, 0.4, np.pi / 2, 2.5])
            t = np.array([0.0, 3600.0])
            r_, p_, t_ = rs[:, None, None], phi[None, :, None], t[None, None, :]
            s = sup.stress(r_, p_, t_, load)
            d = sup.displacement(r_, p_, t_, load)
            with mpmath.workdps(40):
                tr = solve_exact_conditions(
                    1,
                    nu,
                    b,
                    b1,
                    [("inner", "u_r", 1), ("inner", "u_phi", -1)]
                    + [("outer", "u_r", 0), ("outer", "u_phi", 0)],
                )
                S = np.array([[float(a) for a in tr.amplitudes(x / m.h)] for x in rs]).T
                UV = np.array([[float(tr.U(x / m.h)), float(tr.V(x / m.h))] for x in rs]).T
            tu, ts = _torsion(nu, b, b1, rs / m.h)
            E = m.E0 * u0 / m.h
            c, sn = np.cos(phi)[None, :, None], np.sin(phi)[None, :, None]
            want = {
                "rr": E * S[0][:, None, None] * c,
                "pp": E * S[1][:, None, None] * c,
                "rp": E * (S[2][:, None, None] * sn + ts[:, None, None]),
                "zz": E * S[3][:, None, None] * c,
            }
            scale = E * np.abs(S).max()
            for k, w in want.items():
                err = np.abs(getattr(s, k) - w).max() / scale  # w: the same at both times
                assert getattr(s, k).shape == (4, 4, 2) and err < 1e-12, (nu, k, err)
            ur = u0 * UV[0][:, None, None] * c
            uphi = u0 * (UV[1][:, None, None] * sn + tu[:, None, None])
            assert np.abs(d.ur - ur).max() < 1e-12 * u0
            assert np.abs(d.uphi - uphi).max() < 1e-12 * u0
            force = np.pi * m.b * E * (S[0][0] - S[2][0])
            moment = 2 * np.pi * m.b**2 * E * ts[0]
            assert np.abs(sup.reaction_force(t, load) / force - 1).max() < 1e-12
            assert np.abs(sup.reaction_moment(t, load) / moment - 1).max() < 1e-12


def test_load_cases_are_refused_by_name(tmp_path):
    from pdlsym_derivation.spec import SpecError, load_cases

    from pdlsym.solution import superpose

    bad = {
        "harmonic = 1\n[[case]]\nharmonic = 1\n": "key 'harmonic' beside the load cases",
        "[[case]]\nname = 'a'\n[[case]]\nname = 'a'\n": r"case\[1\].name='a'",
        "[[case]]\nscale = 0\n": r"case\[0\].scale=0 is invalid",
        "[[case]]\norders = 9\n": r"case\[0\]: orders=9 is out of range",
        "[[case]]\n[[case]]\nplane = 'stress'\nname = 'b'\n": r"case\[1\].plane='stress'",
    }
    for i, (text, match) in enumerate(bad.items()):
        path = tmp_path / f"cases{i}.toml"
        path.write_text(text)
        with pytest.raises(SpecError, match=match):
            load_cases(path)
        with pytest.raises(ValueError, match=match):
            superpose(path)
        with pytest.raises(ValueError, match=match):  # Model(spec=) is superpose for them
            Model(spec=path)
    with pytest.raises(SpecError, match="holds load cases"):
        Spec.from_file(EXAMPLES / "translation_rotation.toml")
    with pytest.raises(ValueError, match="holds load cases"):
        bind(EXAMPLES / "translation_rotation.toml")  # one module cannot hold two cases
    # options a superposition cannot take are refused by the case's Model, by name
    with pytest.raises(ValueError, match="plane='stress' conflicts"):
        Model(spec=EXAMPLES / "translation_rotation.toml", plane="stress")
