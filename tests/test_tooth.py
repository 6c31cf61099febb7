"""The whole tooth (pdlsym.root, pdlsym.tooth, pdlsym.creep) against closed forms and
independent numerics.

* the slice stiffness against the closed-form plane-strain stiffness of a rigid disc in a fixed
  annulus, K = 8 pi mu (1-nu)(3-4nu)(b^2+b1^2) / [(3-4nu)^2 (b^2+b1^2) ln(b1/b) - (b1^2-b^2)];
* a cylinder root: force = height x the 2-D force per unit height, moments by integration
  (k L^2/2, k L^3/3), CR at mid height;
* a paraboloid: the Gauss-Legendre stack against scipy quadrature of the closed-form K(z);
* relaxation of K(t) against R(t) (Mittag-Leffler), creep against its closed form, and the
  creeping motion fed back through the core giving the prescribed force.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pymittagleffler import mittag_leffler
from scipy.integrate import quad

from pdlsym import CrownForce, History, Model, Rabotnov, Ramp, Root, Step, Tooth, published
from pdlsym.creep import creep_response
from pdlsym.solution import bind
from pdlsym.tooth import apex_sensitivity

U0 = published.U0_PER_H_1N * published.ROOT_HEIGHT
T_CHECK = np.array([0.0, 1.0, 900.0, 3600.0, 7200.0, 18000.0])


def k_closed(E0, nu, b, b1):
    """Closed-form plane-strain stiffness (N/m^2) of a rigid disc b in an annulus fixed at b1."""
    mu = E0 / (2 * (1 + nu))
    k = 3 - 4 * nu
    s = b * b + b1 * b1
    return 8 * math.pi * mu * (1 - nu) * k * s / (k * k * s * math.log(b1 / b) - (b1 * b1 - b * b))


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ------------------------------------------------------------------ slice stiffness


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49])
def test_slice_stiffness_is_the_closed_form_rigid_disc(nu) -> None:
    m = Model(nu=nu)
    tooth = Tooth(m, Root.paraboloid())
    z = np.linspace(0.0, tooth.root.end, 7)
    b = tooth.root.radius(z)
    want = [k_closed(m.E0, nu, bi, bi + wi) for bi, wi in zip(b, tooth.root.width(z), strict=True)]
    assert _rel(tooth.slice_stiffness(z), want) < 1e-12


def test_as_printed_slices_are_not_the_rigid_disc() -> None:
    """The closed form is the rigid translation; the as-printed conditions differ from it
    (so the comparison above can fail)."""
    m = Model(boundary="as-printed")
    tooth = Tooth(m, Root.cylinder(m.b, m.h, published.THICKNESS))
    got = tooth.slice_stiffness(0.0)[0]
    assert abs(got / k_closed(m.E0, m.nu, m.b, m.b1) - 1) > 0.05


# ------------------------------------------------------------------ cylinder


@pytest.mark.parametrize("boundary", ["rigid", "as-printed"])
def test_cylinder_force_is_height_times_slice_force(boundary) -> None:
    m = Model(boundary=boundary)
    L = 11e-3
    tooth = Tooth(m, Root.cylinder(m.b, L, m.b1 - m.b))
    for load in (Step(U0), Ramp(U0, 600.0)):
        want = -m.reaction_force(T_CHECK, load) * L
        assert _rel(tooth.force(T_CHECK, load), want) < 1e-12
    assert abs(tooth.centre_of_resistance() - L / 2) <= 1e-14 * L


def test_cylinder_tipping_moments_by_integration() -> None:
    """k const: F = k theta L^2/2 and M = k theta L^3/3 about the crest; about z_ref = L/2
    a pure tipping gives no force and M = k theta L^3/12."""
    m = Model()
    L, th = 13e-3, 1e-4
    root = Root.cylinder(m.b, L, m.b1 - m.b)
    k = m.elastic_stiffness()
    crest = Tooth(m, root)
    assert _rel(crest.force(T_CHECK[:1], None, Step(th)), [k * th * L**2 / 2]) < 1e-12
    assert _rel(crest.moment(T_CHECK[:1], None, Step(th)), [k * th * L**3 / 3]) < 1e-12
    K = crest.stiffness(0.0)
    assert _rel(K, [[k * L, k * L**2 / 2], [k * L**2 / 2, k * L**3 / 3]]) < 1e-12
    mid = Tooth(m, root, z_ref=L / 2)
    assert abs(mid.force(0.0, None, Step(th))) < 1e-12 * k * th * L**2
    assert _rel(mid.moment(0.0, None, Step(th)), k * th * L**3 / 12) < 1e-12


# ------------------------------------------------------------------ paraboloid, quadrature


@pytest.mark.parametrize(
    "along,cutoff",
    [
        ("normal", None),
        ("horizontal", None),
        # expensive (the apex cut-off): in `make test`, not in `make test-fast`
        pytest.param("normal", 1e-6, marks=pytest.mark.slow),
    ],
)
def test_paraboloid_stack_against_scipy_quadrature_of_the_closed_form(along, cutoff) -> None:
    """scipy's adaptive Gauss-Kronrod (QUADPACK) on the closed-form K(z); at a cut-off of
    1 um the integrand is nearly singular (b ~ sqrt(L - z)), which the graded panels absorb."""
    m = Model()
    root = Root.paraboloid(thickness_along=along, apex_cutoff=cutoff)
    tooth = Tooth(m, root)

    def k(z):
        b = float(root.radius(z))
        return k_closed(m.E0, m.nu, b, b + float(root.width(z)))

    ints = [
        quad(lambda z, p=p: k(z) * z**p, 0.0, root.end, epsabs=0.0, epsrel=1e-13, limit=200)[0]
        for p in (0, 1, 2)
    ]
    want = np.array([[ints[0], ints[1]], [ints[1], ints[2]]])
    assert _rel(tooth.stiffness(0.0), want) < 1e-11
    assert abs(tooth.centre_of_resistance() - ints[1] / ints[0]) < 1e-11 * root.length
    assert tooth.quadrature_error() < 1e-12


def test_stiffness_relaxes_with_the_kernel() -> None:
    """One kernel: K(t) = K(0+) R(t), R(t) = E_gamma(-(t/tau)^gamma) (Mittag-Leffler)."""
    kern = Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=0.1)
    tooth = Tooth(Model(kernel=kern), Root.paraboloid())
    K = tooth.stiffness(T_CHECK)
    R = np.concatenate([[1.0], kern.relaxation(T_CHECK[1:])])
    assert _rel(K, tooth.stiffness(0.0)[None] * R[:, None, None]) < 1e-12


def test_default_cutoff_is_where_the_surface_reaches_45_degrees() -> None:
    r = Root.paraboloid()
    assert abs(abs(float(r.slope(r.end))) - 1.0) < 1e-12
    assert r.apex_cutoff == pytest.approx(r.crest_radius**2 / (4 * r.length), rel=1e-15)
    cone = Root.cone(3.9e-3, 13e-3, published.THICKNESS)
    assert float(cone.radius(cone.end)) == pytest.approx(published.THICKNESS, rel=1e-12)
    assert Root.cylinder(3e-3, 13e-3, 0.2e-3).apex_cutoff == 0.0


def test_apex_cutoff_changes_the_force_a_little() -> None:
    """A shorter loaded root carries less force (the sensitivity is measured in the report)."""
    rows = apex_sensitivity(Model(), Root.paraboloid(), [1e-5, 2.925e-4, 1e-3, 2e-3], U0)
    f = [r["force_N"] for r in rows]
    assert all(a > b for a, b in zip(f, f[1:], strict=False))
    assert f[0] / f[-1] - 1 < 0.1


# ------------------------------------------------------------------ shapes


def test_table_of_a_cone_is_the_cone_and_normal_width_is_converted() -> None:
    m = Model()
    R, L, a, d = 3.9e-3, 13e-3, 1.2e-3, published.THICKNESS
    cone = Root.cone(R, L, d, apex_radius=a)
    z = np.linspace(0.0, L, 5)  # collinear points: the table is the same straight profile
    table = Root.table(z, R + (a - R) * z / L, d)
    Kc, Kt = Tooth(m, cone).stiffness(0.0), Tooth(m, table).stiffness(0.0)
    assert _rel(Kt, Kc) < 1e-13
    slope = (R - a) / L
    horiz = Root.cone(R, L, d * math.hypot(1.0, slope), apex_radius=a, thickness_along="horizontal")
    assert _rel(Tooth(m, horiz).stiffness(0.0), Kc) < 1e-13


def test_from_csv(tmp_path) -> None:
    p = tmp_path / "root.csv"
    p.write_text("z_m,b_m\n0,0.0039\n0.006,0.003\n0.013,0.0008\n")
    r = Root.from_csv(p)
    assert r.length == 0.013 and float(r.radius(0.006)) == 0.003
    assert list(r.breakpoints()[:2]) == [0.0, 0.006]


# ------------------------------------------------------------------ force control, creep


@pytest.mark.parametrize("r", [0.0, 0.2])
@pytest.mark.parametrize("g", [0.3, 0.7])
def test_creep_function_closed_form(r, g) -> None:
    k = Rabotnov(gamma=g, tau=550.0, relaxed_ratio=r)
    t = np.concatenate([[0.0], np.logspace(0, math.log10(36000.0), 60)])
    x = (t / 550.0) ** g
    if r == 0.0:
        J = 1 + x / math.gamma(1 + g)
    else:
        J = 1 + (1 - r) / r * (1 - np.asarray(mittag_leffler(-r * x, g, 1.0)).real)
    assert _rel(creep_response(bind("paper"), k, Step(1.0), t) / J, np.ones_like(J)) < 1e-13


def test_creeping_motion_fed_back_gives_the_force() -> None:
    """The motion under a held 1 N force, as a dense History through the core, gives 1 N and
    no moment back (the History interpolates the creep linearly: error ~ 1e-6)."""
    tooth = Tooth(Model(), Root.paraboloid())
    t = np.concatenate([[0.0], np.logspace(-7, math.log10(18000.0), 4000)])
    mo = tooth.motion(t, CrownForce(1.0, at=-2e-3))
    u, th = History(tuple(t), tuple(mo.u)), History(tuple(t), tuple(mo.theta))
    tc = T_CHECK[1:]
    assert np.max(np.abs(tooth.force(tc, u, th) - 1.0)) < 2e-6
    assert np.max(np.abs(tooth.moment(tc, u, th) - (-2e-3))) < 2e-6 * 13e-3
    assert np.all(np.diff(mo.u) >= 0)  # creep: the crest keeps moving


def test_force_through_the_centre_of_resistance_translates() -> None:
    tooth = Tooth(Model(), Root.paraboloid())
    zc = tooth.centre_of_resistance()
    mo = tooth.motion(T_CHECK, CrownForce(1.0, at=zc))
    assert np.max(np.abs(mo.theta)) < 1e-12 * np.max(np.abs(mo.u)) / tooth.root.length
    assert mo.u[0] == pytest.approx(1.0 / tooth.stiffness(0.0)[0, 0], rel=1e-12)
    assert tooth.mobility(zc) == pytest.approx(1.0 / tooth.stiffness(0.0)[0, 0], rel=1e-12)
    # bodily movement with the force at the crest needs the couple F (z_CR - 0)
    ratio = tooth.moment_to_force_ratio(0.0)
    mo2 = tooth.motion(T_CHECK, CrownForce(1.0, at=0.0, couple=ratio))
    assert np.max(np.abs(mo2.theta)) < 1e-12 * np.max(np.abs(mo2.u)) / tooth.root.length


def test_surface_stress_of_a_cylinder_is_the_slice_stress() -> None:
    m = Model()
    L = 13e-3
    tooth = Tooth(m, Root.cylinder(m.b, L, m.b1 - m.b))
    phi = np.array([0.0, 0.7, math.pi])
    s = tooth.surface_stress([1e-3, 6e-3], phi, T_CHECK, Step(U0))
    want = m.stress(m.b, phi[:, None], T_CHECK[None, :], Step(U0)).rr
    assert _rel(s, np.broadcast_to(want, s.shape)) < 1e-13
    # a held force through the CR: the elastic stress of u = F / K11(E0), not relaxing
    F = CrownForce(0.5, at=L / 2)
    sf = tooth.surface_stress([1e-3], [0.0], T_CHECK, force=F)[0, 0]
    u_e = 0.5 / (m.elastic_stiffness() * L)
    assert _rel(sf, np.full(T_CHECK.size, m.stress(m.b, 0.0, 0.0, Step(u_e)).rr)) < 1e-12


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "make,fragment",
    [
        (lambda: Root.paraboloid(thickness=-1e-4), "thickness="),
        (lambda: Root.paraboloid(apex_cutoff=0.0), "apex_cutoff="),
        (lambda: Root.paraboloid(apex_cutoff=0.02), "apex_cutoff="),
        (lambda: Root.paraboloid(thickness_along="slanted"), "thickness_along="),
        (lambda: Root.cone(3e-3, 13e-3, 2e-4, apex_radius=4e-3), "apex_radius="),
        (lambda: Root.table([0.0, 0.01, 0.005], [3e-3, 2e-3, 1e-3]), "z[2]="),
        (lambda: Root.table([0.001, 0.01], [3e-3, 2e-3]), "z[0]="),
        (lambda: Tooth(Model(), Root.paraboloid(), nodes=1), "nodes="),
        (lambda: Tooth(Model(), Root.paraboloid(), z_ref=0.5), "z_ref="),
        (lambda: CrownForce("x"), "history="),
        (lambda: Root.paraboloid().radius(0.02), "z="),
    ],
)
def test_bad_input_names_the_parameter(make, fragment) -> None:
    with pytest.raises(ValueError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        make()


@pytest.mark.slow  # expensive: in `make test`, not in `make test-fast`
def test_report_section_states_the_whole_root_numbers() -> None:
    from pdlsym.report.tooth import section
    from pdlsym.verdicts import rounds_to_printed, verdict

    models = {"rigid": Model(), "as-printed": Model(boundary="as-printed")}
    md = section(models)
    for mode, m in models.items():
        F = float(Tooth(m, Root.paraboloid()).force(0.0, Step(U0)))
        u1 = published.U0_PER_H_1N / F
        v = verdict(rounds_to_printed(u1, published.U0_PER_H_1N))
        assert f"| {mode} | {F:.4f} | {u1:.4g} — **{v}** |" in md
    # the 3-D rows: the same root in Tooth3D, and the slices' difference from the closed apex
    from pdlsym import Tooth3D

    m = models["rigid"]
    closed = Tooth3D(m, Root.paraboloid(), apex="closed")
    F3 = float(closed.force(0.0, Step(U0)))
    assert f"| 3-D, closed apex | {F3:.4f} |" in md
    F = float(Tooth(m, Root.paraboloid()).force(0.0, Step(U0)))
    assert f"force {(F / F3 - 1) * 100:+.1f} %" in md
