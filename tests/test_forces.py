"""Force control (creep): pdlsym.Force, Model.root_displacement, the core under a force load.

References are independent of the code under test:

* the creep compliance of a Rabotnov kernel in closed form: with E_inf = 0,
  1/(1 - K*) = 1 + (tau p)^-gamma, so J(t) = 1 + (t/tau)^gamma / Gamma(1 + gamma); with
  E_inf/E0 = r > 0, J(t) = 1 + (1 - r)/r (1 - E_gamma(-r (t/tau)^gamma)) (Mittag-Leffler by
  pymittagleffler), which tends to 1/r;
* the order-eps factors of a force step in closed form (regular part for t > 0):
  G_2 = d^2(u0/h)/dtau^2 and T_2 = L^-1[G_2* (1 + (tau' p)^-gamma)];
* equilibrium: the reaction force is minus the applied force (creep convolved with
  relaxation is the identity);
* the instantaneous stiffness from the independent Chebyshev/mpmath annulus solver.
"""

import json
import math
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from pymittagleffler import mittag_leffler

from pdlsym import (
    Elastic,
    Force,
    History,
    Model,
    Prony,
    Rabotnov,
    Ramp,
    Step,
    Superposition,
    timefactors,
)
from pdlsym.cli import main
from pdlsym.quantities import relaxation_time
from pdlsym.sweep import sweep

sys.path.insert(0, str(Path(__file__).parent))
from independent.annulus import reaction_force, solve_chebyshev  # noqa: E402

T = np.concatenate([[0.0], np.logspace(0.0, math.log10(36000.0), 60)])  # 0, 1 s .. 10 h
F1 = 1.0 / 0.013  # 1 N over a 13 mm root, N/m


def _creep_rabotnov(t, gamma, tau, r):
    """J(t) of Rabotnov(gamma, tau, r) in closed form (J(0+) = 1)."""
    t = np.asarray(t, dtype=float)
    if r == 0.0:
        return 1.0 + (t / tau) ** gamma / math.gamma(1.0 + gamma)
    e = np.asarray(mittag_leffler(-r * (t / tau) ** gamma, gamma, 1.0)).real
    return 1.0 + (1.0 - r) / r * (1.0 - e)


@pytest.mark.parametrize("gamma,tau", [(0.3, 550.0), (0.7, 120.0), (1.0, 900.0)])
def test_creep_fluid_rabotnov_closed_form(gamma, tau):
    m = Model(kernel=Rabotnov(gamma, tau, 0.0))
    u = m.root_displacement(T, Force(Step(F1)))
    assert u[0] == pytest.approx(F1 / m.stiffness, rel=1e-15)  # u0(0+) = F/(k_el R(0+))
    err = np.max(np.abs(u / u[0] - _creep_rabotnov(T, gamma, tau, 0.0)))
    assert err <= 1e-10
    # unbounded (fluid-like): no finite limit, u0 - u0(0+) grows like t^gamma
    late = m.root_displacement([1e8, 1e10], Force(Step(F1))) / u[0] - 1.0
    assert late[1] / late[0] == pytest.approx(100.0**gamma, rel=1e-10)


@pytest.mark.parametrize("gamma,r", [(0.3, 0.2), (0.7, 0.5), (1.0, 0.35)])
def test_creep_solid_rabotnov_tends_to_one_over_relaxed_ratio(gamma, r):
    tau = 550.0
    m = Model(kernel=Rabotnov(gamma, tau, r))
    u = m.root_displacement(T, Force(Step(F1)))
    assert np.max(np.abs(u / u[0] - _creep_rabotnov(T, gamma, tau, r))) <= 1e-10
    # the limit: for gamma = 1 (standard linear solid) J = 1/r - (1-r)/r exp(-r t/tau)
    if gamma == 1.0:
        tl = 60.0 * tau / r
        assert abs(m.root_displacement(tl, Force(Step(F1))) / u[0] * r - 1.0) <= 1e-12


LOADS = {
    "step": Force(Step(F1)),
    "ramp": Force(Ramp(3 * F1, 600.0)),
    "creep-recovery": Force(Superposition(((0.0, F1, 0.0), (7200.0, -F1, 0.0)))),
    "history": Force(History((0.0, 100.0, 5000.0), (0.5 * F1, 2 * F1, 0.0))),
}
KERNELS = {
    "rabotnov": Rabotnov(0.3, 550.0),
    "rabotnov-relaxed": Rabotnov(0.5, 300.0, 0.25),
    "prony": Prony((0.3, 0.25, 0.2), (15.0, 400.0, 9000.0)),
    "elastic": Elastic(),
}


@pytest.mark.parametrize("kname", list(KERNELS))
@pytest.mark.parametrize("lname", list(LOADS))
def test_reaction_force_is_minus_the_applied_force(lname, kname):
    """Creep convolved with relaxation is the identity: the order-0 reaction is -F(t)."""
    load = LOADS[lname]
    m = Model(kernel=KERNELS[kname], orders=1)
    t = np.concatenate([T, [100.0, 600.0, 7200.0, 7200.5, 5000.0]])
    got = m.reaction_force(t, load)
    want = -np.asarray(load.value(t))
    assert np.max(np.abs(got - want)) <= 1e-10 * np.max(np.abs(want))


def test_creep_and_recovery_is_the_superposition_of_shifted_creep():
    gamma, tau, Th = 0.3, 550.0, 7200.0
    m = Model(kernel=Rabotnov(gamma, tau))
    u = m.root_displacement(T, LOADS["creep-recovery"])
    J = _creep_rabotnov(T, gamma, tau, 0.0)
    Jd = np.where(T >= Th, _creep_rabotnov(np.maximum(T - Th, 0.0), gamma, tau, 0.0), 0.0)
    want = F1 / m.stiffness * (J - Jd)
    assert np.max(np.abs(u - want)) <= 1e-10 * np.max(np.abs(want))
    # recovery: once the force is removed the root moves back (all of the elastic part at once)
    k = np.searchsorted(T, Th)
    assert u[k] < u[k - 1] - 0.9 * F1 / m.stiffness


def test_fields_under_a_force_follow_the_root_motion():
    m = Model(kernel=Rabotnov(0.3, 550.0), orders=1)
    load = Force(Step(F1))
    r = np.linspace(m.b, m.b1, 5)[:, None, None]
    phi = np.array([0.0, 0.7, 2.0])[None, :, None]
    t = T[None, None, ::6]
    # stresses: the instantaneous distribution of u0 = F/k_el, held (the force is constant)
    s, s0 = m.stress(r, phi, t, load), m.stress(r, phi, 0.0, Step(F1 / m.stiffness))
    for c in ("rr", "pp", "rp", "zz"):
        a, b = getattr(s, c), np.broadcast_to(getattr(s0, c), getattr(s, c).shape)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(s0.rr))
    # displacement at the root surface is the root's motion (u_r(b) = u0 cos phi)
    d = m.displacement(m.b, 0.0, T, load)
    u0 = m.root_displacement(T, load)
    assert np.max(np.abs(d.ur - u0)) <= 1e-12 * np.max(u0)


@pytest.mark.parametrize("gamma", [0.3, 0.7])
def test_order_eps_factors_of_a_force_step_closed_form(gamma):
    """Orders >= 2 under force control: the regular part of G_2 = L[t0^2 u0''] / h and
    T_2 = -G_2/f for t > 0, in closed form for Rabotnov with E_inf = 0."""
    tau = 550.0
    m = Model(kernel=Rabotnov(gamma, tau))
    load = Force(Step(F1))
    t = T[1:]
    c = F1 / (m.h * m.stiffness)  # u0(0+)/h
    s, tk = t / m.t0, tau / m.t0
    G2 = c * gamma * (gamma - 1) * s ** (gamma - 2) / tk**gamma / math.gamma(1 + gamma)
    T2 = c * (
        tk**-gamma * s ** (gamma - 2) / math.gamma(gamma - 1)
        + tk ** (-2 * gamma) * s ** (2 * gamma - 2) / math.gamma(2 * gamma - 1)
    )
    G = m.time_factors(t, load, "stress")
    X = m.time_factors(t, load, "displacement")
    assert np.max(np.abs(G[1] / G2 - 1.0)) <= 1e-10
    assert np.max(np.abs(X[1] / T2 - 1.0)) <= 1e-10
    assert np.max(np.abs(G[0] / c - 1.0)) <= 1e-13  # G_1 = F/(h k_el)


@pytest.mark.parametrize("nu", [0.30, 0.49])
def test_mobility_matches_independent_stiffness(nu):
    kernel = Rabotnov(0.3, 550.0, 0.2)
    m = Model(nu=nu, kernel=kernel)
    with mp.workdps(40):
        sol = solve_chebyshev(
            1, mp.mpf(nu), mp.mpf(m.b / m.h), mp.mpf(m.b1 / m.h), 1, -1, plane="strain", N=40
        )
        # the solver's force is per unit height and per unit u0/h, times h (test_model.py)
        k_ref = -float(reaction_force(sol, m.E0))  # N/m^2: per metre of u0
    assert m.stiffness == pytest.approx(k_ref, rel=1e-10)
    t = T[::10]
    want = _creep_rabotnov(t, 0.3, 550.0, 0.2) / (m.h * k_ref)
    assert np.max(np.abs(m.mobility(t) / want - 1.0)) <= 1e-10


def test_sweep_with_a_force_agrees_with_model():
    load = Force(Ramp(2 * F1, 60.0))
    params = {"nu": [0.3, 0.49], "E0": [1e5, 7e5], "gamma": [0.3, 0.6]}
    t = T[::8]
    for q in ("root_displacement", "reaction_force", "srr_outer"):
        ds = sweep(q, params, t, load=load)
        for idx in [(0, 0, 0), (1, 1, 0), (0, 1, 1)]:
            sel = ds[q].isel(dict(zip(ds[q].dims[:-1], idx, strict=True)))
            pt = {n: float(sel[n]) for n in params}
            m = Model(nu=pt["nu"], E0=pt["E0"], kernel=Rabotnov(gamma=pt["gamma"]))
            ref = {
                "root_displacement": m.root_displacement,
                "reaction_force": m.reaction_force,
                "srr_outer": lambda t, ld, m=m: m.stress(m.b1, 0.0, t, ld).rr,
            }[q](t, load)
            np.testing.assert_allclose(sel.values, ref, rtol=1e-12, atol=1e-300)


def test_force_algebra():
    a, b = Force(Step(2.0)), Force(Ramp(1.0, 10.0))
    t = np.array([0.0, 5.0, 20.0])
    np.testing.assert_array_equal((3 * a - b).value(t), 3 * 2.0 - np.array([0.0, 0.5, 1.0]))
    assert sum([a, b]).value(20.0) == 3.0
    m = Model()
    np.testing.assert_allclose(
        m.root_displacement(T, 2 * a + b),
        2 * m.root_displacement(T, a) + m.root_displacement(T, b),
        rtol=1e-13,
    )


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "make,name",
    [
        (lambda: Force(Force(Step(1.0))), "load="),
        (lambda: Force(3.0), "load="),
        (lambda: Step(1e-6) + Force(Step(1.0)), "load="),
        (lambda: Force(Step(1.0)) + Step(1e-6), "load="),
        (lambda: Step(1e-6) - Force(Step(1.0)), "load="),
        (lambda: Step(Force(Step(1.0))), "u0="),
        (
            lambda: timefactors.time_factors(
                Model().solution, Rabotnov(), Force(Step(1.0)), [1.0], t0=3600.0, h=0.013
            ),
            "stiffness=",
        ),
        (
            lambda: timefactors.time_factors(
                Model().solution,
                Rabotnov(),
                Force(Step(1.0)),
                [1.0],
                t0=3600.0,
                h=0.013,
                stiffness=-1.0,
            ),
            "stiffness=",
        ),
        (lambda: relaxation_time(Model().solution, Rabotnov(), Force(Step(1.0)), 10.0), "load="),
        (lambda: sweep("relax_time", {"nu": [0.3]}, [1.0], load=Force(Step(1.0))), "load="),
        (lambda: sweep("srr_outer", {"u0": [1e-6]}, [1.0], load=Force(Step(1.0))), "u0"),
        (lambda: Model().root_displacement([1.0], 1e-6), "load="),
        (lambda: Model(spec="harmonic2").root_displacement([1.0], Force(Step(1.0))), "spec="),
    ],
)
def test_bad_input_names_the_parameter(make, name):
    with pytest.raises(ValueError, match=name):
        make()


def _cli(argv, capsys):
    rc = main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize(
    "text,load",
    [
        ("force:1N/mm", Force(Step(1e3))),
        ("force:1N", Force(Step(1.0 / 0.013))),
        ("force:50cN:10min", Force(Ramp(0.5 / 0.013, 600.0))),
    ],
)
def test_cli_force_load(text, load, capsys):
    rc, out, err = _cli(
        ["stress", "--t", "0,20min,2h", "--r", "inner", "--load", text, "--format", "json"],
        capsys,
    )
    assert rc == 0 and err == ""
    rows = json.loads(out)
    m = Model()
    want = m.stress(m.b, 0.0, np.array([0.0, 1200.0, 7200.0]), load).rr
    got = np.array([r["sigma_rr_Pa"] for r in rows])
    np.testing.assert_allclose(got, want, rtol=1e-13)


@pytest.mark.parametrize("text", ["step:1N/mm", "ramp:2N:1h", "force:2um", "force:1", "force:"])
def test_cli_bad_force_is_one_line_exit_2(text, capsys):
    rc, out, err = _cli(["stress", "--load", text], capsys)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "force" in err or "load" in err
