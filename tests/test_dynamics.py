"""The tooth as a body (pdlsym.dynamics, pdlsym.body): modes, receptance and a tap.

Against references that import nothing from pdlsym (tests/independent/tap.py):
* a Prony (and elastic) ligament: the equations of motion with internal variables integrated
  by SciPy's DOP853 (contact time, peak force and deflection, rebound speed);
* a Rabotnov ligament: mpmath's Talbot inversion of the contact force at 50 digits and its
  zero;
* the undamped modes: the eigenvalues of the mass-normalised stiffness;
and closed forms: the massless tooth's oscillator pi sqrt(m/k_crown), the energy of an
elastic tap, the mass properties of a paraboloid.  The tooth's K(0+) and M are pdlsym's
(checked elsewhere); what is tested here is the dynamics and the inversion with poles.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from independent import tap as ref

from pdlsym import (
    CrownForce,
    Elastic,
    History,
    Model,
    Prony,
    Rabotnov,
    Ramp,
    Root,
    Step,
    Tooth,
    dynamics,
)
from pdlsym.body import DENTINE_DENSITY, ToothBody

ROD = 8.2e-3  # kg: a Periotest head
V0 = 0.2  # m/s
ROOT = Root.paraboloid()
BODY = ToothBody.of(ROOT)


def _tooth(kernel, **kw) -> Tooth:
    return Tooth(Model.paper().replace(kernel=kernel), ROOT, nodes=8, **kw)


def _rel(a, b):
    return abs(a / b - 1.0)


def _reference(tooth, at, kernel, mass=ROD, body=BODY):
    K0 = tooth.stiffness(0.0) / kernel.initial
    e = np.array([1.0, at - tooth.z_ref])
    g = getattr(kernel, "moduli", ())
    taus = getattr(kernel, "times", ())
    return ref.tap(body.matrix(tooth.z_ref), K0, e, mass, V0, g, taus), K0, e


# ------------------------------------------------------------------ closed forms


@pytest.mark.parametrize("at", [-8e-3, 0.0, 4e-3])
@pytest.mark.parametrize("mass", [1e-3, 8.2e-3, 0.1])
def test_massless_tooth_on_an_elastic_ligament_is_the_oscillator(at, mass):
    """Contact time pi sqrt(m / k_crown), k_crown = 1/mobility(at); the rod leaves with its
    speed (no loss) and the energy (1/2) m v0^2 is kept."""
    tooth = _tooth(Elastic())
    tap = dynamics.tap(tooth, mass=mass, speed=V0, at=at, body="massless")
    want = math.pi * math.sqrt(mass * tooth.mobility(at=at))
    assert _rel(tap.contact_time, want) <= 1e-12
    assert _rel(tap.restitution, 1.0) <= 1e-12
    assert tap.impact_loss == 0.0
    assert np.max(np.abs(tap.energy / (0.5 * mass * V0**2) - 1.0)) <= 1e-12
    # the peak deflection of the oscillator v0 sqrt(m / k)
    assert _rel(tap.peak_deflection, V0 * math.sqrt(mass * tooth.mobility(at=at))) <= 1e-6


@pytest.mark.parametrize("at", [-8e-3, 2e-3])
def test_elastic_tap_energy_balance(at):
    """Kinetic energy after the plastic impact = kinetic + elastic energy through the contact
    (<= 1e-10), and the loss of the impact is the closed form (1/2) m v0^2 - (1/2) P0' M^-1 P0."""
    tooth = _tooth(Elastic())
    tap = dynamics.tap(tooth, mass=ROD, speed=V0, at=at, body=BODY)
    e = np.array([1.0, at - tooth.z_ref])
    M = BODY.matrix(tooth.z_ref) + ROD * np.outer(e, e)
    P0 = ROD * V0 * e
    after = 0.5 * P0 @ np.linalg.solve(M, P0)
    assert _rel(tap.impact_loss, 0.5 * ROD * V0**2 - after) <= 1e-12
    assert np.max(np.abs(tap.energy / after - 1.0)) <= 1e-10
    assert 0.0 < tap.restitution < 1.0  # the tooth keeps moving: the rod leaves slower


def test_paraboloid_mass_properties():
    """A paraboloid root alone: m = rho pi R^2 L/2, z_c = L/3, J_c = rho pi R^2 L (R^2/12 +
    L^2/36) (integrals of discs of radius R sqrt(1 - z/L))."""
    R, L = 3.9e-3, 13e-3
    b = ToothBody.of(Root.paraboloid(R, L), crown_length=0.0)
    rho = DENTINE_DENSITY
    assert _rel(b.mass, rho * math.pi * R**2 * L / 2) <= 1e-14
    assert _rel(b.centre, L / 3) <= 1e-14
    assert _rel(b.inertia, rho * math.pi * R**2 * L * (R**2 / 12 + L**2 / 36)) <= 1e-13
    # a crown moves the centre of mass up and adds its mass
    full = ToothBody.of(Root.paraboloid(R, L))
    assert full.mass > b.mass and full.centre < b.centre


def test_cylinder_with_a_cylindrical_crown():
    """incisal_ratio 1: one cylinder of length L + H; z_c at its middle, J_c = m (R^2/4 +
    (L + H)^2/12)."""
    R, L, H = 3e-3, 12e-3, 9e-3
    b = ToothBody.of(Root.cylinder(R, L, 2e-4), crown_length=H, incisal_ratio=1.0)
    m = DENTINE_DENSITY * math.pi * R**2 * (L + H)
    assert _rel(b.mass, m) <= 1e-14
    assert _rel(b.centre, (L - H) / 2) <= 1e-13
    assert _rel(b.inertia, m * (R**2 / 4 + (L + H) ** 2 / 12)) <= 1e-13


# ------------------------------------------------------------------ independent references


@pytest.mark.parametrize(("at", "mass"), [(-8e-3, ROD), (3e-3, ROD)])
@pytest.mark.parametrize(
    "kernel",
    [Elastic(), Prony((0.3, 0.2), (1e-4, 1e-3))],
    ids=["elastic", "prony"],
)
def test_tap_matches_the_ode_reference(kernel, at, mass):
    tooth = _tooth(kernel)
    tap = dynamics.tap(tooth, mass=mass, speed=V0, at=at, body=BODY)
    want, _, _ = _reference(tooth, at, kernel, mass=mass)
    for name in ("contact_time", "peak_force", "rebound_speed"):
        assert _rel(getattr(tap, name), getattr(want, name)) <= 1e-10, name
    # the whole force history: the reference's dense output at the same times
    Fr = np.interp(tap.t, want.t * (tap.contact_time / want.contact_time), want.force)
    assert np.max(np.abs(tap.force - Fr)) <= 2e-3 * tap.peak_force  # interpolation error only
    assert _rel(tap.peak_deflection, want.peak_deflection) <= 1e-6  # on the sample grids


def test_no_pole_is_found_twice():
    """Two Newton seeds once converged to one pole (3 found, 2 counted by the argument
    principle): this tooth and tap (default quadrature) against the ODE reference."""
    tooth = Tooth(Model.paper().replace(kernel=Elastic()), ROOT)
    for mass, at in ((9.02e-3, -7e-3), (ROD, -8e-3)):  # the second: on the rounding's edge
        tap = dynamics.tap(tooth, mass=mass, speed=V0, at=at, body=BODY)
        want, _, _ = _reference(tooth, at, Elastic(), mass=mass)
        assert _rel(tap.contact_time, want.contact_time) <= 1e-10


@pytest.mark.long
@pytest.mark.parametrize("mass", [1e-3, 0.05])
@pytest.mark.parametrize("at", [-1e-2, 0.0, 6e-3])
@pytest.mark.parametrize(
    "kernel",
    [
        Prony((0.5,), (3e-5,)),
        Prony((0.2, 0.3, 0.4), (1e-5, 1e-3, 10.0)),
        Prony((0.9,), (1e-4,)),
        Prony((0.1,), (1e3,)),
    ],
    ids=["one fast term", "three terms", "strong damping", "slow term"],
)
def test_tap_map_against_the_ode_reference(kernel, at, mass):
    tooth = _tooth(kernel)
    tap = dynamics.tap(tooth, mass=mass, speed=V0, at=at, body=BODY)
    want, _, _ = _reference(tooth, at, kernel, mass=mass)
    for name in ("contact_time", "peak_force", "rebound_speed"):
        assert _rel(getattr(tap, name), getattr(want, name)) <= 1e-9, name


@pytest.mark.parametrize(
    ("kernel", "at"),
    [
        (Rabotnov(0.3, 1e-3), -8e-3),
        *(
            pytest.param(k, 2e-3, marks=pytest.mark.long)
            for k in (
                Rabotnov(0.7, 1e-4, 0.3),
                Rabotnov(0.3, 550.0),
                Rabotnov(0.1, 1e-2),
                Rabotnov(1.0, 3e-4),
            )
        ),
    ],
)
def test_tap_on_a_fractional_ligament_matches_talbot(kernel, at):
    """Contact time and force (at 1/4, 1/2, 3/4 of the contact) against the 50-digit Talbot
    inversion of the contact force (gamma 0.1 ... 1, tau 1e-4 ... 550 s in the long runs)."""
    tooth = _tooth(kernel)
    tap = dynamics.tap(tooth, mass=ROD, speed=V0, at=at, body=BODY)
    K0 = tooth.stiffness(0.0) / kernel.initial
    e = np.array([1.0, at - tooth.z_ref])
    rab = (kernel.gamma, kernel.tau, kernel.relaxed_ratio)
    M = BODY.matrix(tooth.z_ref)
    tc = ref.tap_contact_time_talbot(
        M, K0, e, ROD, V0, rab, (0.9 * tap.contact_time, 1.1 * tap.contact_time)
    )
    assert _rel(tap.contact_time, float(tc)) <= 1e-11
    for i in (tap.t.size // 4, tap.t.size // 2, 3 * tap.t.size // 4):
        F = float(ref.tap_force_talbot(M, K0, e, ROD, V0, rab, tap.t[i]))
        assert _rel(tap.force[i], F) <= 1e-11


@pytest.mark.parametrize(
    "load",
    [
        pytest.param(Step(1.0), marks=pytest.mark.long, id="step"),
        pytest.param(Ramp(1.0, 5e-4), marks=pytest.mark.long, id="ramp"),
        pytest.param(
            History([0.0, 2e-4, 1e-3, 2e-3], [0.0, 1.0, 1.0, 0.2]), id="history"
        ),  # its pieces: a ramp up, a hold, a ramp down
    ],
)
@pytest.mark.parametrize(
    "kernel",
    [Elastic(), pytest.param(Prony((0.3, 0.2), (1e-4, 1e-3)), marks=pytest.mark.long)],
    ids=["elastic", "prony"],
)
def test_forced_motion_matches_the_ode_reference(kernel, load):
    """The tooth with its mass under a crown force history (kinks at and between the
    times): u and theta against the equations of motion integrated between the kinks."""
    tooth = _tooth(kernel)
    at = -8e-3
    T = np.array([0.0, 2e-5, 2e-4, 3e-4, 1e-3, 2e-3, 3e-3, 1e-2])
    mo = dynamics.motion(tooth, T, CrownForce(load, at=at), BODY)
    K0 = tooth.stiffness(0.0) / kernel.initial
    q = ref.forced(
        BODY.matrix(tooth.z_ref), K0, np.array([1.0, at - tooth.z_ref]), load.pieces(), T,
        getattr(kernel, "moduli", ()), getattr(kernel, "times", ()),
    )  # fmt: skip
    for got, want in ((mo.u, q[0]), (mo.theta, q[1])):
        assert np.max(np.abs(got - want)) <= 1e-11 * np.max(np.abs(want))


def test_forced_motion_tends_to_the_quasi_static_creep():
    """A force ramped over 1 s (the modes' periods are 0.2 ms): the inertia's share is
    ~(1/(omega T))^2 ~ 1e-9; at later times the motion is Tooth.motion's creep."""
    tooth = _tooth(Rabotnov(0.3, 550.0))
    f = CrownForce(Ramp(1.0, 1.0), at=-8e-3)
    T = np.array([0.5, 1.0, 2.0, 60.0, 3600.0])
    dyn, qs = dynamics.motion(tooth, T, f, BODY), tooth.motion(T, f)
    assert np.max(np.abs(dyn.u / qs.u - 1)) <= 1e-8
    assert np.max(np.abs(dyn.theta / qs.theta - 1)) <= 1e-8


def test_undamped_modes_are_the_eigenfrequencies():
    tooth = _tooth(Elastic())
    modes = dynamics.modes(tooth, BODY)
    want = ref.modal_frequencies(BODY.matrix(tooth.z_ref), tooth.stiffness(0.0))
    got = np.array([m.pole.imag for m in modes])
    assert np.max(np.abs(got / want - 1.0)) <= 1e-12
    assert all(m.damping_ratio == 0.0 and m.pole.real == 0.0 for m in modes)
    assert [m.frequency for m in modes] == sorted(m.frequency for m in modes)


@pytest.mark.parametrize("kernel", [Rabotnov(0.3, 1e-3), Rabotnov(0.5, 1e-4, 0.2)])
def test_damped_modes_are_zeros_of_the_mpmath_determinant(kernel):
    """det(p^2 M + K(0+) (1 - K*(p))/R(0+)) at the modes, in mpmath with the kernel's closed
    form, is zero to rounding: |det| <= 1e-12 det-scale."""
    tooth = _tooth(kernel)
    K0 = tooth.stiffness(0.0) / kernel.initial
    M = BODY.matrix(tooth.z_ref)
    for mode in dynamics.modes(tooth, BODY):
        with mp.workdps(30):
            p = mp.mpc(mode.pole)
            x = mp.power(mp.mpf(kernel.tau) * p, mp.mpf(kernel.gamma))
            g = (mp.mpf(kernel.relaxed_ratio) + x) / (1 + x)
            D = mp.matrix((p**2) * mp.matrix(M.tolist()) + g * mp.matrix(K0.tolist()))
            scale = abs(D[0, 0] * D[1, 1]) + abs(D[0, 1] * D[1, 0])
            assert abs(mp.det(D)) <= 1e-12 * scale
        assert 0.0 < mode.damping_ratio < 1.0


def test_receptance_between_creep_and_mass_lines():
    """Far below the modes the crown's dynamic compliance is the massless quasi-static
    e' K*(i omega)^-1 e (the tooth's inertia ~ (omega/omega_1)^2); far above, -1/(omega^2
    m_eff) with m_eff = 1/(e' M^-1 e)."""
    kernel = Rabotnov(0.3, 550.0)
    tooth = _tooth(kernel)
    at = -8e-3
    e = np.array([1.0, at - tooth.z_ref])
    low = 1e-3
    K = tooth.complex_stiffness(low)
    quasi = e @ np.linalg.solve(K, e)
    assert _rel(dynamics.receptance(tooth, low, at=at, body=BODY), quasi) <= 1e-12
    high = 1e8
    m_eff = 1.0 / (e @ np.linalg.solve(BODY.matrix(tooth.z_ref), e))
    assert _rel(dynamics.receptance(tooth, high, at=at, body=BODY), -1 / (high**2 * m_eff)) < 1e-5


# ------------------------------------------------------------------ refusals


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"mass": 0.0}, "mass=0.0 kg"),
        ({"mass": -1.0}, "mass=-1.0 kg"),
        ({"speed": 0.0}, "speed=0.0"),
        ({"samples": 1}, "samples=1"),
        ({"body": "heavy"}, "body='heavy'"),
        ({"at": float("nan")}, "at=nan"),
        ({"depths": [1.0]}, "z"),
    ],
)
def test_bad_tap_input_is_refused_by_name(kw, match):
    args = {"mass": ROD, "speed": V0, "at": -8e-3, **kw}
    with pytest.raises(ValueError, match=match):
        dynamics.tap(_tooth(Elastic()), **args)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"mass": 0.0}, "mass=0.0 kg"),
        ({"inertia": -1.0}, "inertia=-1.0"),
        ({"centre": float("inf")}, "centre=inf"),
    ],
)
def test_bad_body_is_refused_by_name(kw, match):
    with pytest.raises(ValueError, match=match):
        ToothBody(**{"mass": 1e-3, "centre": 0.0, "inertia": 1e-8, **kw})
    with pytest.raises(ValueError, match="density=0.0"):
        ToothBody.of(ROOT, density=0.0)
    with pytest.raises(ValueError, match="incisal_ratio=2.0"):
        ToothBody.of(ROOT, incisal_ratio=2.0)
