"""The compliant-bone model (``Model(outer="bone")``) through the runtime's features -- the
Model's reaction and force control, ``pdlsym.sweep.sweep``, ``pdlsym.Tooth`` and
``pdlsym.fit.fit_kernel(kind="force-relaxation")`` -- each against an independent reference.

The reference (tests/independent/layered_time.py, nothing from pdlsym) solves the two-layer
elastic problem of tests/independent/layered.py (Michell basis, 8 x 8 mpmath solve) at the
complex Laplace-domain modulus ratio E_bone/E_l(p), E_l(p) = E0 (1 - K*(p)) of a Rabotnov
ligament, and inverts with mpmath's fixed Talbot method at 20 digits (working precision 34,
47 nodes; it agrees with 40 digits to the last bit of a double, checked in the slow map):
F(t) = L^-1[(u0/p) E_l R] under a displacement step, u0(t) = L^-1[F/(p k*)], k* = -E_l R,
under a force step.  pdlsym's values are read only from the public API; the model's geometry
and kernel parameters enter the reference as plain numbers.

Measured: reaction and creep against the reference <= 5e-15 relative over E_bone/E0 = 1,
1e3, 1e6, nu = 0.3, 0.49, t = 1 s, 100 s, 1 h (the stiffness and t = 0+ <= 1.2e-14, at
E_bone = E0, nu = 0.49); the sweep the same (<= 5e-15); the tooth's force and moment <= 6e-16
(elastic) and 2.4e-15 (Rabotnov); fit_kernel recovers gamma, tau, E0 to <= 5e-14 from exact
reference data.  The tolerance is 1e-13 (fit: 1e-8, the optimiser's termination).
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pytest
from independent import layered_time as lt

from pdlsym import Elastic, Force, Model, Rabotnov, Root, Step, Tooth
from pdlsym.fit import fit_kernel
from pdlsym.sweep import DEFAULT_U0_PER_H, sweep

#: the ligament's kernel of the comparisons: gamma, tau (s), relaxed_ratio (E_inf/E0 > 0, so
#: that the convention of relaxed_ratio is exercised too)
KERNEL = (0.4, 300.0, 0.2)
TIMES = (1.0, 100.0, 3600.0)
RATIOS = (1.0, 1e3, 1e6)
NUS = (0.3, 0.49)
DPS = 20
#: relative tolerance against the reference (measured <= 5e-15)
TOL = 1e-13

_BASE = Model(outer="bone")
E0, NU_B = _BASE.E0, _BASE.nu_bone
B, B1, B2 = _BASE.b, _BASE.b1, _BASE.b2

# the reference values are shared by the Model, sweep and fit tests: keep them on one worker
shared = pytest.mark.xdist_group(name="bone_features")


def _model(nu, ratio, kernel=KERNEL, **kw) -> Model:
    k = Elastic() if kernel is None else Rabotnov(*kernel)
    return Model(outer="bone", nu=nu, E_bone=ratio * E0, kernel=k, **kw)


def _layers(nu, ratio, kernel=KERNEL, E0_=E0, b=B, b1=B1, b2=B2) -> lt.Layers:
    gamma, tau, rr = (None, 1.0, 0.0) if kernel is None else kernel
    return lt.Layers(E0_, nu, b, b1, b2, ratio * E0, NU_B, gamma, tau, rr)


@functools.cache
def ref_reaction(nu, ratio, t, kernel=KERNEL, dps=DPS) -> float:
    """The ligament's force on the root per unit height and unit root displacement (N/m^2)
    at t under a step (the default geometry and bone, E0 = 680 kPa)."""
    return lt.reaction_force(_layers(nu, ratio, kernel), t, 1.0, dps=dps)


@functools.cache
def ref_creep(nu, ratio, t, kernel=KERNEL, dps=DPS) -> float:
    """The root displacement (m) at t per unit force step per unit height (N/m)."""
    return lt.creep(_layers(nu, ratio, kernel), t, 1.0, dps=dps)


def _rel(got, want) -> float:
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    return float(np.max(np.abs(got / want - 1.0)))


# ------------------------------------------------------------------ 1. Model


@shared
@pytest.mark.parametrize("ratio, nu", list(itertools.product(RATIOS, NUS)))
def test_reaction_and_creep_against_the_talbot_reference(ratio, nu):
    """reaction_force under Step(u0), root_displacement under Force(Step(F)) and mobility at
    t = 1 s, 100 s, 1 h; at t = 0+ the elastic two-layer values (initial-value theorem), and
    the stiffness is k* at 1 - K* = 1."""
    m = _model(nu, ratio)
    T = np.array(TIMES)
    u0, F = 18.15e-6 * m.h, 0.5 / m.h
    f = m.reaction_force(T, Step(u0))
    u = m.root_displacement(T, Force(Step(F)))
    assert _rel(f, [u0 * ref_reaction(nu, ratio, t) for t in TIMES]) <= TOL
    assert _rel(u, [F * ref_creep(nu, ratio, t) for t in TIMES]) <= TOL
    assert _rel(m.mobility(T), [ref_creep(nu, ratio, t) / m.h for t in TIMES]) <= TOL
    # t = 0+: E_l(p -> oo) = E0, the elastic bonded layers; stiffness = k*(1 - K* = 1)
    k_el = -ref_reaction(nu, ratio, 1.0, kernel=None)
    assert m.stiffness == pytest.approx(k_el, rel=TOL)
    assert float(m.reaction_force(0.0, Step(u0))) == pytest.approx(-u0 * k_el, rel=TOL)
    assert float(m.root_displacement(0.0, Force(Step(F)))) == pytest.approx(F / k_el, rel=TOL)
    # the root is in equilibrium with the applied force; the ligament relaxes, the root creeps
    assert np.allclose(m.reaction_force(T, Force(Step(F))), -F, rtol=1e-12, atol=0)
    assert np.all(np.diff(-f) < 0) and np.all(np.diff(u) > 0)


def test_the_reference_depends_on_what_it_should():
    """Sanity of the comparison: the compliant bone changes the reaction by more than the
    tolerance at every ratio used (so a rigid-wall answer would fail), and the viscoelastic
    one differs from the elastic one."""
    rigid = Model(nu=0.49, kernel=Rabotnov(*KERNEL))
    for ratio in RATIOS:
        got = float(_model(0.49, ratio).reaction_force(100.0, Step(1.0)))
        assert abs(got / float(rigid.reaction_force(100.0, Step(1.0))) - 1) > 1e3 * TOL
    assert abs(ref_reaction(0.49, 1e3, 100.0) / ref_reaction(0.49, 1e3, 1.0, None) - 1) > 0.1


# ------------------------------------------------------------------ 2. sweep


@shared
def test_sweep_reaction_force_and_root_displacement():
    """sweep over nu and E0 (E_bone fixed in the base, so E_bone/E0 = 1e3 and 1e6): the
    default load Step(18.15e-6 h) per point, and a Force; the reference at E0' follows from
    the one at E0 by scaling (reaction ~ E0, creep ~ 1/E0 at a fixed ratio)."""
    base = _model(0.49, 1e3)  # E_bone = 680 MPa
    E0s = [E0, E0 * 1e-3]
    params = {"nu": list(NUS), "E0": E0s}
    ds = sweep("reaction_force", params, list(TIMES), base=base)
    da = ds["reaction_force"]
    assert da.dims == ("nu", "E0", "t")
    u0 = DEFAULT_U0_PER_H * base.h
    assert DEFAULT_U0_PER_H == 18.15e-6
    F = 0.5 / base.h
    dr = sweep("root_displacement", params, list(TIMES), base=base, load=Force(Step(F)))
    dr = dr["root_displacement"]
    for (i, nu), (j, e0) in itertools.product(enumerate(NUS), enumerate(E0s)):
        ratio = base.E_bone / e0
        s = e0 / E0
        want = [u0 * s * ref_reaction(nu, ratio, t) for t in TIMES]
        assert _rel(da.values[i, j], want) <= TOL, (nu, e0)
        want = [F / s * ref_creep(nu, ratio, t) for t in TIMES]
        assert _rel(dr.values[i, j], want) <= TOL, (nu, e0)


def test_relax_time_on_bone_is_refused():
    with pytest.raises(ValueError, match="relax_time"):
        sweep("relax_time", {"nu": [0.3, 0.49]}, [0.0, 3600.0], base=Model(outer="bone"))


# ------------------------------------------------------------------ 3. Tooth


def _slices(tooth: Tooth, nu, ratio, kernel):
    """The reference slices at the tooth's own nodes: b(z), b1 = b + width(z), the bone's
    thickness b2 - b1 of the model kept."""
    b = tooth.root.radius(tooth.z)
    b1 = b + tooth.root.width(tooth.z)
    b2 = b1 + (tooth.model.b2 - tooth.model.b1)
    return [
        _layers(nu, ratio, kernel, b=float(x), b1=float(y), b2=float(w))
        for x, y, w in zip(b, b1, b2, strict=True)
    ]


def test_tooth_force_and_moment_elastic_ligament():
    """Force and moment of a paraboloid root on bone (E_bone = 10 E0, so that the bone's
    thickness per slice matters) with an elastic ligament: -sum_i w_i f_i over the tooth's
    quadrature nodes of the reference slice reactions f_i, at any t."""
    nu, ratio = 0.45, 10.0
    tooth = Tooth(_model(nu, ratio, kernel=None), Root.paraboloid(), nodes=8)
    # k*(1 - K* = 1) per slice: the slice's stiffness (N/m^2), f_i = -k_i u_i
    k = np.array([lt.k_star(s, 1).real for s in _slices(tooth, nu, ratio, None)], dtype=float)
    u0, th = 1e-6, 1e-4
    lever = tooth.z - tooth.z_ref
    t = np.array([0.0, 10.0, 3600.0])
    assert _rel(tooth.force(t, Step(u0)), np.full(3, u0 * (tooth.weights @ k))) <= TOL
    want = th * (tooth.weights * lever**2) @ k
    assert _rel(tooth.moment(t, None, tipping=Step(th)), np.full(3, want)) <= TOL
    assert _rel(tooth.slice_stiffness(), k) <= TOL
    # b2 = b1(z) + (model.b2 - model.b1), not model.b2: a fixed b2 would differ by far more
    b, w = float(tooth.root.radius(tooth.z[-1])), float(tooth.root.width(tooth.z[-1]))
    fixed = _layers(nu, ratio, None, b=b, b1=b + w, b2=B2)
    assert abs(float(lt.k_star(fixed, 1).real) / k[-1] - 1) > 1e3 * TOL


def _tooth_rabotnov(nodes, times):
    nu, ratio = 0.49, 10.0
    tooth = Tooth(_model(nu, ratio), Root.paraboloid(), nodes=nodes)
    u0 = 1e-6
    got = tooth.force(np.array(times), Step(u0))
    slices = _slices(tooth, nu, ratio, KERNEL)
    want = [
        -u0
        * sum(
            w * lt.reaction_force(s, t, 1.0, dps=DPS)
            for w, s in zip(tooth.weights, slices, strict=True)
        )
        for t in times
    ]
    return got, want


def test_tooth_force_rabotnov_ligament():
    """The relaxing tooth force (Rabotnov ligament) at t = 100 s, 2 nodes per panel."""
    got, want = _tooth_rabotnov(2, [100.0])
    assert _rel(got, want) <= TOL


@pytest.mark.long
def test_tooth_force_rabotnov_ligament_more_times():
    got, want = _tooth_rabotnov(3, [1.0, 3600.0])
    assert _rel(got, want) <= TOL


# ------------------------------------------------------------------ 4. fit


@shared
def test_fit_force_relaxation_on_bone_recovers_the_kernel():
    """Force-relaxation data from the reference (the applied force -F_x, N/m) on a bone model
    (E_bone/E0 = 1e3, nu = 0.49): gamma, tau and E0 fitted (relaxed_ratio held), recovered to
    1e-8 from exact data (measured 5e-14)."""
    nu, ratio = 0.49, 1e3
    times = (1.0, 10.0, 100.0, 600.0, 3600.0, 18000.0)
    u0 = 2.4e-7
    y = np.array([-u0 * ref_reaction(nu, ratio, t) for t in times])
    model = _model(nu, ratio, kernel=(0.7, 50.0, KERNEL[2]))  # its kernel and E0 are replaced
    res = fit_kernel(
        np.array(times), y, kind="force-relaxation", unit="N/m", model=model, load=Step(u0),
        relaxed_ratio=KERNEL[2], warn=False,
    )  # fmt: skip
    assert res.params["gamma"] == pytest.approx(KERNEL[0], rel=1e-8)
    assert res.params["tau"] == pytest.approx(KERNEL[1], rel=1e-8)
    assert res.params["E0"] == pytest.approx(E0, rel=1e-8)
    # unit N is per unit height x h
    res = fit_kernel(
        np.array(times), y * model.h, kind="force-relaxation", model=model, load=Step(u0), unit="N",
        relaxed_ratio=KERNEL[2], warn=False,
    )  # fmt: skip
    assert res.params["gamma"] == pytest.approx(KERNEL[0], rel=1e-8)
    assert res.params["tau"] == pytest.approx(KERNEL[1], rel=1e-8)


# ------------------------------------------------------------------ the denser map (slow)

DENSE_RATIOS = (10.0, 1e4, 1e9)
DENSE_NUS = (0.3, 0.45, 0.49)
DENSE_KERNELS = ((1.0, 50.0, 0.0), (0.1, 5000.0, 0.0), KERNEL)
DENSE_TIMES = (0.01, 10.0, 86400.0)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("ratio", "kernel", "nus"),
    # each ratio, kernel and Poisson's ratio once, every time (the product is the default
    # suite's test above for one kernel)
    [(DENSE_RATIOS[i], DENSE_KERNELS[i], (DENSE_NUS[i],)) for i in range(3)],
)
def test_dense_map_against_the_reference(ratio, kernel, nus):
    """Relative error <= TOL, with a floor of 1e-16 of the force at t = 0+: the standard
    linear solid (gamma = 1, tau = 50 s, E_inf = 0) has relaxed to e^-1728 at one day, where
    the double-precision contour leaves <= 2.7e-18 k_el (measured; elsewhere <= 5.4e-15)."""
    T = np.array(DENSE_TIMES)
    for nu in nus:
        m = _model(nu, ratio, kernel=kernel)
        f = m.reaction_force(T, Step(1.0))
        u = m.root_displacement(T, Force(Step(1.0)))
        want = np.array([ref_reaction(nu, ratio, t, kernel) for t in DENSE_TIMES])
        floor = 1e-16 * m.stiffness
        assert np.all(np.abs(f - want) <= TOL * np.abs(want) + floor), (nu, f, want)
        assert _rel(u, [ref_creep(nu, ratio, t, kernel) for t in DENSE_TIMES]) <= TOL, nu


@pytest.mark.long  # the reference's own convergence in digits (its self-verification)
def test_reference_precision_is_enough():
    """The reference at 20 digits against 40 digits (Talbot's degree and working precision
    follow the digits)."""
    for t in (0.01, 3600.0):
        a, b = ref_reaction(0.49, 1e3, t), ref_reaction(0.49, 1e3, t, dps=40)
        assert abs(a / b - 1) <= 1e-15
        a, b = ref_creep(0.49, 1e3, t), ref_creep(0.49, 1e3, t, dps=40)
        assert abs(a / b - 1) <= 1e-15
