"""Compliant alveolar bone (spec ``bone``, ``Model(outer="bone")``): limits, the independent
two-layer solver, force control and validation.

Each comparison is against something computed another way: the rigid-wall and single-annulus
modules (other generated code, collocation), the independent 40-digit two-layer solution of
tests/independent/layered.py (Michell basis, 8 x 8 mpmath solve) and scipy's solve_bvp.
"""

import math

import mpmath
import numpy as np
import pytest
from independent import layered

from pdlsym import Elastic, Force, Model, Rabotnov, Step
from pdlsym.solution import bind

RATIOS = [1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9]


def _bone(**kw):
    kw.setdefault("kernel", Elastic())
    return Model(outer="bone", **kw)


def test_bone_module_manifest():
    sol = bind("bone")
    assert sol.outer == "bone" and sol.orders == 1 and sol.module.OUTER == "bone"
    assert bind("paper").outer == "rigid"
    assert Model(outer="bone").spec == "bone"


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49])
def test_difference_from_rigid_wall_falls_like_one_over_E_bone(nu):
    """Springs in series: sigma_bone - sigma_rigid ~ E0/E_bone (1 + O(E0/E_bone)).  The local
    slope on log-log axes is -1 to 5e-3 from 1e4 on, its deviation (the beta^2 term) falls
    tenfold per decade, and the difference is <= 1e-6 at 1e9 (issue 13)."""
    rigid = Model(nu=nu, kernel=Elastic())
    load = Step(1e-6)
    s0 = rigid.stress(rigid.b, 0.0, 1.0, load).rr
    diffs = []
    for q in RATIOS:
        m = _bone(nu=nu, E_bone=q * rigid.E0)
        diffs.append(abs(m.stress(m.b, 0.0, 1.0, load).rr / s0 - 1))
    dev = np.abs(np.diff(np.log(diffs)) / np.diff(np.log(RATIOS)) + 1)
    assert np.all(dev[1:] < 5e-3), dev
    ratio = dev[1:4] / dev[:3]
    assert np.all((0.08 < ratio) & (ratio < 0.12)), ratio
    assert diffs[-1] <= 1e-6


def test_equal_moduli_give_the_single_annulus():
    """E_bone = E0, nu_bone = nu: one annulus b <= r <= b2 (the rigid-wall module with b1 = b2,
    collocation) to 1e-12 in stress and displacement, in both layers."""
    for nu in (0.3, 0.49):
        m = _bone(nu=nu, E_bone=Model().E0, nu_bone=nu)
        one = Model(nu=nu, b1=m.b2, kernel=Elastic())
        r = np.linspace(m.b, m.b2, 23)
        load = Step(1e-6)
        s, s1 = m.stress(r, 0.3, 1.0, load), one.stress(r, 0.3, 1.0, load)
        top = max(np.abs(getattr(s1, k)).max() for k in ("rr", "pp", "rp", "zz"))
        for k in ("rr", "pp", "rp", "zz"):
            assert np.abs(getattr(s, k) - getattr(s1, k)).max() <= 1e-12 * top, k
        u, u1 = m.displacement(r, 0.3, 1.0, load), one.displacement(r, 0.3, 1.0, load)
        assert np.abs(u.ur - u1.ur).max() <= 1e-12 * 1e-6
        assert np.abs(u.uphi - u1.uphi).max() <= 1e-12 * 1e-6


@pytest.mark.parametrize(
    "nu, nu_b, ratio, thick",
    [(0.49, 0.3, 15e9 / 680e3, 2e-3), (0.45, 0.25, 10.0, 1e-3), (0.3, 0.4, 1.0, 5e-3)],
)
def test_against_independent_two_layer_solver(nu, nu_b, ratio, thick):
    """Stresses and displacements in both layers against the 40-digit independent solution,
    and the displacement against solve_bvp (double precision, tol 1e-10)."""
    m = _bone(nu=nu, nu_bone=nu_b, E_bone=ratio * 680e3)
    m = m.replace(b2=m.b1 + thick)
    h = m.h
    with mpmath.workdps(40):
        ref = layered.solve_exact(1, nu, nu_b, ratio, m.b / h, m.b1 / h, m.b2 / h)
        r = np.concatenate([np.linspace(m.b, m.b1, 6), np.linspace(m.b1, m.b2, 6)[1:]])
        s = m.stress(r, 0.0, 0.0, Step(h))  # unit root displacement u0/h = 1
        sp_ = m.stress(r, math.pi / 2, 0.0, Step(h)).rp
        u = m.displacement(r, 0.0, 0.0, Step(h)).ur
        v = m.displacement(r, math.pi / 2, 0.0, Step(h)).uphi
        want = np.array([[float(x) for x in ref.amplitudes(x / h)] for x in r])
        wu = np.array([[float(ref.U(x / h)), float(ref.V(x / h))] for x in r])
    E0 = m.E0
    scale = np.abs(want).max()
    assert np.abs(s.rr / E0 - want[:, 0]).max() <= 1e-10 * scale
    assert np.abs(s.pp / E0 - want[:, 1]).max() <= 1e-10 * scale
    assert np.abs(sp_ / E0 - want[:, 2]).max() <= 1e-10 * scale
    assert np.abs(s.zz / E0 - want[:, 3]).max() <= 1e-10 * scale
    assert np.abs(u / h - wu[:, 0]).max() <= 1e-11
    assert np.abs(v / h - wu[:, 1]).max() <= 1e-11
    # stiffness = -(reaction per unit displacement), ligament and bone in series
    assert m.stiffness == pytest.approx(-float(ref.reaction_force()) * E0, rel=1e-10)
    bvp = layered.solve_scipy(1, nu, nu_b, ratio, m.b / h, m.b1 / h, m.b2 / h)
    got = np.array([bvp(x / h) for x in r])
    assert np.abs(got - wu).max() <= 1e-7


def test_bone_softens_the_tooth_and_relaxation_with_rabotnov():
    """With the paper's Rabotnov kernel the compliant wall lowers the root stress most at
    t = 0+ (stiffest ligament) and its effect fades as the ligament relaxes: the ratio to the
    rigid wall rises monotonically towards 1; E_bone -> oo gives the rigid wall."""
    t = np.array([0.0, 1.0, 60.0, 3600.0, 5 * 3600.0])
    rigid, m = Model(), Model(outer="bone")
    load = Step(1e-6)
    q = m.stress(m.b, 0.0, t, load).rr / rigid.stress(rigid.b, 0.0, t, load).rr
    assert np.all(q < 1) and np.all(np.diff(q) > 0)
    stiff = Model(outer="bone", E_bone=1e9 * rigid.E0)
    q = stiff.stress(m.b, 0.0, t, load).rr / rigid.stress(rigid.b, 0.0, t, load).rr
    assert np.abs(q - 1).max() <= 2e-7


def test_force_control_on_bone():
    """u0 = F/k for an elastic ligament (k the two-layer stiffness, which the independent
    solver checks above); the reaction is -F; with a Rabotnov kernel the creep is larger than
    on the rigid wall and tends to it for a stiff bone."""
    m = _bone()
    F = Force(Step(1.0 / m.h))
    t = np.array([0.0, 10.0, 3600.0])
    assert np.allclose(m.root_displacement(t, F), (1.0 / m.h) / m.stiffness, rtol=1e-12)
    assert np.allclose(m.reaction_force(t, F), -1.0 / m.h, rtol=1e-12)
    assert np.allclose(m.mobility(t), 1.0 / (m.h * m.stiffness), rtol=1e-12)
    rig, bon = Model(), Model(outer="bone")
    assert np.all(bon.root_displacement(t, F) > rig.root_displacement(t, F))
    stiff = Model(outer="bone", E_bone=1e9 * rig.E0)
    ratio = stiff.root_displacement(t, F) / rig.root_displacement(t, F)
    assert np.abs(ratio - 1).max() <= 2e-7


def test_replace_and_defaults():
    m = Model(outer="bone")
    assert m.E_bone == 15e9 and m.nu_bone == 0.3 and m.b2 == pytest.approx(m.b1 + 2e-3)
    m2 = m.replace(E_bone=20e9)
    assert m2.outer == "bone" and m2.E_bone == 20e9 and m2.b2 == m.b2
    r = m.replace(outer="rigid")
    assert r.outer == "rigid" and r.E_bone is None and r.spec == "paper"
    assert Model().replace(outer="bone").E_bone == 15e9


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"outer": "bone", "b2": 2.9e-3}, "b2"),
        ({"outer": "bone", "E_bone": 0.0}, "E_bone"),
        ({"outer": "bone", "E_bone": -1e9}, "E_bone"),
        ({"outer": "bone", "nu_bone": 0.5}, "nu_bone"),
        ({"outer": "bone", "nu_bone": -1.0}, "nu_bone"),
        ({"E_bone": 15e9}, "E_bone"),
        ({"b2": 5e-3}, "b2"),
        ({"nu_bone": 0.3, "outer": "rigid"}, "nu_bone"),
        ({"outer": "soft"}, "outer"),
        ({"outer": "bone", "spec": "paper"}, "outer"),
    ],
)
def test_bad_bone_input(kw, name):
    with pytest.raises(ValueError, match=rf"^{name}="):
        Model(**kw)


def test_bone_has_no_separated_time_factors():
    with pytest.raises(ValueError, match="has no separated time factors"):
        Model(outer="bone").time_factors(1.0, Step(1e-6))


def test_radius_range_reaches_b2():
    m = Model(outer="bone")
    m.stress(m.b2, 0.0, 1.0, Step(1e-6))
    with pytest.raises(ValueError, match="^r="):
        m.stress(m.b2 * 1.01, 0.0, 1.0, Step(1e-6))


def test_rabotnov_bone_matches_elastic_at_zero_plus():
    """At t = 0+ the Rabotnov ligament answers with E0 R(0+) = E0 (initial-value theorem):
    the same stress as an elastic ligament (an independent path: jump0, no contour)."""
    load = Step(1e-6)
    a = Model(outer="bone", kernel=Rabotnov()).stress(2.9e-3, 0.2, 0.0, load)
    b = Model(outer="bone", kernel=Elastic()).stress(2.9e-3, 0.2, 1.0, load)
    assert a.rr == pytest.approx(b.rr, rel=1e-12)


def test_cli_bone_values_and_errors(capsys):
    """`pdlsym stress --outer bone` prints the Model's values (units through the unit table);
    bad bone input exits 2 with one line naming the parameter."""
    import csv
    import io

    from pdlsym.cli import main

    rc = main(
        ["stress", "--outer", "bone", "--E-bone", "10GPa", "--nu-bone", "0.25"]
        + ["--b2", "5mm", "--r", "inner,b2", "--t", "0,1h", "--load", "step:1um"]
    )
    assert rc == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    m = Model(outer="bone", E_bone=10e9, nu_bone=0.25, b2=5e-3)
    want = m.stress(np.array([m.b, m.b2])[:, None], 0.0, np.array([0.0, 3600.0]), Step(1e-6)).rr
    got = np.array([float(r["sigma_rr_Pa"]) for r in rows]).reshape(2, 2)
    assert np.allclose(got, want, rtol=1e-12)
    for argv, name in (
        (["--E-bone", "15GPa"], "E_bone"),
        (["--outer", "bone", "--b2", "2mm"], "b2"),
        (["--outer", "bone", "--E-bone", "15mm"], "E_bone"),
        (["--outer", "bone", "--nu-bone", "0.7"], "nu_bone"),
    ):
        assert main(["stress", *argv]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and f"error: {name}=" in err[0], err


def test_ramps_and_creep_recovery_follow_the_load_for_an_elastic_ligament():
    """With an elastic ligament the two-layer wall answers instantly: sigma(t) = sigma_unit
    u0(t) for a ramp (the slope pieces and the moments of close kinks on the contour), and a
    force applied then removed gives u0 = F/k, then 0."""
    from pdlsym import Ramp
    from pdlsym.loads import Superposition

    m = _bone()
    unit = m.stress(m.b, 0.0, 1.0, Step(1.0)).rr
    t = np.array([0.5, 30.0, 59.0, 60.0, 61.0, 600.0])
    for T in (60.0, 1e-9):
        ramp = Ramp(1e-6, T)
        got = m.stress(m.b, 0.0, t, ramp).rr
        assert np.allclose(got, unit * ramp.value(t), rtol=1e-10, atol=1e-10 * abs(unit) * 1e-6)
    F = 1.0 / m.h
    cr = Force(Superposition(((0.0, F, 0.0), (100.0, -F, 0.0))))
    u = m.root_displacement(np.array([50.0, 150.0]), cr)
    assert u[0] == pytest.approx(F / m.stiffness, rel=1e-10)
    assert abs(u[1]) <= 1e-10 * u[0]
