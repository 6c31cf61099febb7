"""Runtime tests of ``pdlsym.Model`` (stresses, displacements, reaction force in SI units).

References are independent of the code under test:

* static elastic fields: the Chebyshev/mpmath annulus solver in ``tests/independent``
  (textbook plane elasticity, 40 digits), scaled by E0 and u0/h;
* time dependence: the correspondence principle (a step load relaxes every stress
  component like the kernel's closed-form R(t), checked against 40-digit references in
  ``test_kernels.py``) and, for ramp-and-hold, a direct quadrature of the hereditary
  integral  int_0^t R(t - s) u0'(s) ds  with scipy;
* geometry/boundary data typed from the paper and the issue, not from the code's output.
"""

import dataclasses
import functools
import math
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import pdlsym
from pdlsym import Elastic, History, Model, Prony, Rabotnov, Ramp, Step
from pdlsym.validity import history_max

sys.path.insert(0, str(Path(__file__).parent))
from independent.annulus import reaction_force, solve_chebyshev  # noqa: E402

DPS = 40
U0 = 18.15e-6 * 13e-3  # the paper's root displacement u0 = 18.15e-6 h, m
NUS = (0.30, 0.45, 0.49, 0.4999)
#: (plane, boundary, V(b) per unit U(b) of the independent solver's Dirichlet data)
CONFIGS = (("strain", "rigid", -1), ("strain", "as-printed", +1), ("stress", "rigid", -1))
KERNELS = {
    "rabotnov": Rabotnov(gamma=0.3, tau=550.0),
    "rabotnov-relaxed": Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=0.2),
    "rabotnov-sls": Rabotnov(gamma=1.0, tau=120.0, relaxed_ratio=0.35),
    "prony": Prony(moduli=(0.3, 0.25, 0.2), times=(15.0, 400.0, 9000.0)),
}
T_LOG = np.logspace(0.0, math.log10(36000.0), 60)  # 1 s .. 10 h


def _tol(nu: float) -> float:
    return 1e-8 if nu > 0.499 else 1e-10


@functools.cache
def _reference(nu: float, plane: str, va: int, b: float, b1: float, h: float):
    """Independent static solution for unit U(b) (dimensionless radii r/h)."""
    with mp.workdps(DPS):
        return solve_chebyshev(
            1, mp.mpf(nu), mp.mpf(b / h), mp.mpf(b1 / h), 1, va, plane=plane, N=40, dps=DPS
        )


def _ref_for(model: Model):
    va = dict((c[:2], c[2]) for c in CONFIGS)[(model.plane, model.boundary)]
    return _reference(model.nu, model.plane, va, model.b, model.b1, model.h)


def _unit_stress(sol, model: Model, r: float, phi: float) -> np.ndarray:
    """(rr, pp, rp, zz) of the independent solver for E = 1 and unit dimensionless u0."""
    with mp.workdps(DPS):
        return np.array([float(x) for x in sol.stress(mp.mpf(r / model.h), mp.mpf(phi))])


def _radii(model: Model) -> np.ndarray:
    return model.b + (model.b1 - model.b) * np.array([0.0, 0.13, 0.5, 0.77, 1.0])


def _rel(a, b, scale=None) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    s = np.abs(b) if scale is None else scale
    return float(np.max(np.abs(a - b) / s))


# ------------------------------------------------------------------ correspondence principle


@pytest.mark.parametrize("kernel", KERNELS.values(), ids=KERNELS.keys())
@pytest.mark.parametrize("plane", ["strain", "stress"])
def test_step_response_relaxes_like_closed_form(kernel, plane) -> None:
    m = Model(kernel=kernel, plane=plane)
    t = np.concatenate([[0.0], T_LOG])
    s = m.stress(m.b, 0.0, t, Step(U0))
    assert np.all(np.isfinite(s.rr)) and s.rr[0] != 0.0
    ratio = s.rr[1:] / s.rr[0]
    assert _rel(ratio, kernel.relaxation(T_LOG)) < 1e-12
    # t = 0 is the instantaneous elastic value of the independent solver
    ref = m.E0 * _unit_stress(_ref_for(m), m, m.b, 0.0)[0] * U0 / m.h
    assert _rel(s.rr[0], ref) < 1e-10


@pytest.mark.parametrize("kernel", KERNELS.values(), ids=KERNELS.keys())
def test_every_component_everywhere_scales_by_relaxation(kernel) -> None:
    m = Model(kernel=kernel)
    r, phi = _radii(m)[:, None, None], np.array([0.3, 1.1, 2.5])[None, :, None]
    s0 = m.stress(r, phi, 0.0, Step(U0))
    s = m.stress(r, phi, T_LOG[None, None, ::6], Step(U0))
    R = kernel.relaxation(T_LOG[::6])
    for key in ("rr", "pp", "rp", "zz"):
        a, b = getattr(s, key), getattr(s0, key) * R
        assert _rel(a, b, scale=np.max(np.abs(s0.rr))) < 1e-12, key


def test_elastic_kernel_does_not_relax() -> None:
    m = Model(kernel=Elastic())
    s = m.stress(m.b, 0.4, np.concatenate([[0.0], T_LOG]), Step(U0))
    assert _rel(s.rr, np.full(s.rr.shape, s.rr[0])) < 1e-13


# ------------------------------------------------------------------ stresses vs independent solver


@pytest.mark.parametrize("nu", NUS)
@pytest.mark.parametrize("plane,boundary,va", CONFIGS)
def test_stress_matches_independent_solver(plane, boundary, va, nu) -> None:
    kernel = Rabotnov(gamma=0.3, tau=550.0)
    m = Model(nu=nu, plane=plane, boundary=boundary, kernel=kernel)
    sol = _reference(nu, plane, va, m.b, m.b1, m.h)
    t = np.array([0.0, 1.0, 550.0, 3600.0, 36000.0])
    R = np.concatenate([[1.0], kernel.relaxation(t[1:])])
    phis = (0.0, 0.7, 2.0)
    for r in _radii(m):
        for phi in phis:
            ref = m.E0 * _unit_stress(sol, m, r, phi)[:, None] * (U0 / m.h) * R
            s = m.stress(r, phi, t, Step(U0))
            scale = np.max(np.abs(ref[0]))  # |sigma_rr| at this point, per time
            for i, key in enumerate(("rr", "pp", "zz")):
                got, want = getattr(s, key), ref[(0, 1, 3)[i]]
                if plane == "stress" and key == "zz":
                    assert np.all(np.abs(got) <= 1e-14 * scale)
                elif phi == 0.0 or abs(math.cos(phi)) > 0.3:
                    assert _rel(got, want) < _tol(nu), (key, r, phi)
            amp_rr = m.E0 * abs(float(sol.amplitudes(mp.mpf(r / m.h))[0])) * U0 / m.h * R
            assert _rel(s.rp, ref[2], scale=amp_rr) < _tol(nu), ("rp", r, phi)


def test_stress_matches_independent_solver_wide_annulus() -> None:
    m = Model(b=1.0e-3, b1=3.5e-3, nu=0.42, h=10e-3)
    sol = _reference(m.nu, "strain", -1, m.b, m.b1, m.h)
    for r in _radii(m):
        ref = m.E0 * _unit_stress(sol, m, r, 0.9) * U0 / m.h
        s = m.stress(r, 0.9, 0.0, Step(U0))
        got = np.array([s.rr, s.pp, s.rp, s.zz])
        assert _rel(got, ref, scale=np.max(np.abs(ref))) < 1e-10


# ------------------------------------------------------------------ displacements


@pytest.mark.parametrize("nu", NUS)
@pytest.mark.parametrize("plane,boundary,va", CONFIGS)
@pytest.mark.parametrize("load", [Step(U0), Ramp(U0, 300.0)], ids=["step", "ramp"])
def test_displacement_boundary_values_and_interior(plane, boundary, va, load, nu) -> None:
    m = Model(nu=nu, plane=plane, boundary=boundary)
    tol = _tol(nu) * U0
    phi = np.linspace(-math.pi, math.pi, 13)[:, None]
    t = np.array([0.0, 1.0, 150.0, 300.0, 3600.0, 36000.0])[None, :]
    u0t = load.value(t)
    d = m.displacement(m.b, phi, t, load)
    assert np.max(np.abs(d.ur - u0t * np.cos(phi))) < tol
    assert np.max(np.abs(d.uphi - va * u0t * np.sin(phi))) < tol
    d1 = m.displacement(m.b1, phi, t, load)
    assert np.max(np.abs(d1.ur)) < tol and np.max(np.abs(d1.uphi)) < tol
    sol = _ref_for(m)
    for r in _radii(m)[1:-1]:
        with mp.workdps(DPS):
            U, V = float(sol.U(mp.mpf(r / m.h))), float(sol.V(mp.mpf(r / m.h)))
        d = m.displacement(r, 0.8, t, load)
        assert np.max(np.abs(d.ur - U * u0t * math.cos(0.8))) < tol
        assert np.max(np.abs(d.uphi - V * u0t * math.sin(0.8))) < tol


# ------------------------------------------------------------------ reaction force


@pytest.mark.parametrize("nu", [0.30, 0.49, 0.4999])
@pytest.mark.parametrize("plane,boundary,va", CONFIGS)
def test_reaction_force_matches_independent_solver(plane, boundary, va, nu) -> None:
    kernel = KERNELS["rabotnov-relaxed"]
    m = Model(nu=nu, plane=plane, boundary=boundary, kernel=kernel)
    sol = _reference(nu, plane, va, m.b, m.b1, m.h)
    with mp.workdps(DPS):
        f_unit = float(reaction_force(sol, m.E0))  # N/m per unit dimensionless u0 = u0/h
    t = np.concatenate([[0.0], T_LOG[::5]])
    R = np.concatenate([[1.0], kernel.relaxation(t[1:])])
    want = f_unit * (U0 / m.h) * m.h * R
    got = m.reaction_force(t, Step(U0))
    assert _rel(got, want) < _tol(nu)
    if boundary == "rigid":
        assert np.all(got < 0)  # restoring: the ligament pulls the root back
        assert m.elastic_stiffness() == pytest.approx(abs(want[0]) / U0, rel=_tol(nu))


# ------------------------------------------------------------------ linearity, symmetry

# root displacements in m; below ~1e-250 m the inversion's intermediate products (u0/h times
# contour weights) are subnormal and lose relative precision: IEEE underflow, not linearity
_u = st.floats(-2e-5, 2e-5, allow_nan=False).filter(lambda u: u == 0.0 or abs(u) > 1e-250)
_steps = st.builds(Step, _u)
_ramps = st.builds(Ramp, _u, st.floats(0.5, 5000.0))


@st.composite
def _histories(draw):
    n = draw(st.integers(1, 4))
    gaps = draw(st.lists(st.floats(1.0, 3000.0), min_size=n, max_size=n))
    start = draw(st.sampled_from([0.0, 5.0, 100.0]))
    times = start + np.cumsum([0.0] + gaps[:-1])
    values = draw(st.lists(_u, min_size=n, max_size=n))
    return History(tuple(times), tuple(values))


_loads = st.one_of(_steps, _ramps, _histories())


def _amplitudes(load) -> tuple[float, ...]:
    """The root displacements (m) a load is built from."""
    return tuple(load.values) if isinstance(load, History) else (load.u0,)


_T_LIN = np.array([0.0, 0.7, 5.0, 100.0, 640.0, 3600.0, 20000.0])


class _RIGID:
    """R = 1 (no relaxation): :func:`_piece_sum` is then the size of the load's own pieces."""

    @staticmethod
    def relaxation(s):
        return np.ones_like(s)

    @staticmethod
    def relaxation_integral(s):
        return s


def _piece_sum(kernel, load, t):
    """sum_i |J_i| R(t - t_i) + |S_i| int_0^(t - t_i) R (m): the size of the terms that the
    hereditary response adds up.  A history that rises and falls within seconds is a sum of
    large ramp responses that cancel; its rounding is relative to this sum, not to the result."""
    out = np.zeros_like(t)
    for ti, ji, si in load.pieces():
        s = np.clip(t - ti, 0.0, None)
        on = t >= ti
        out += on * (abs(ji) * kernel.relaxation(s) + abs(si) * kernel.relaxation_integral(s))
    return out


@settings(max_examples=40, deadline=None)
@given(l1=_loads, l2=_loads, a=st.floats(-3.0, 3.0, allow_nan=False))
def test_stress_displacement_force_are_linear_in_the_load(l1, l2, a) -> None:
    # the scaled load a * l1 obeys the same floor as _u (a = 2.2e-313 gave u0 ~ 8e-319 m)
    assume(all(u == 0.0 or abs(a * u) > 1e-250 for u in _amplitudes(l1)))
    m = Model(kernel=KERNELS["rabotnov-relaxed"])
    r = np.array([m.b, 0.5 * (m.b + m.b1), m.b1])[:, None]
    t = _T_LIN[None, :]
    # rounding of the summed piece responses (1e-14 of their size), in Pa per m of load
    _, S1 = m.generated.order0_fields(r / m.h, m.nu, m.b / m.h, m.b1 / m.h)
    pieces = sum(abs(c) * _piece_sum(m.kernel, L, _T_LIN) for c, L in ((a, l1), (1.0, l2)))
    s, s1, s2 = (m.stress(r, 0.6, t, L) for L in (a * l1 + l2, l1, l2))
    for i, key in enumerate(("rr", "pp", "rp", "zz")):
        x1, x2 = a * getattr(s1, key), getattr(s2, key)
        scale = max(np.max(np.abs(x1)), np.max(np.abs(x2)), 1e-300)
        rounding = 1e-14 * m.E0 * np.abs(S1[i]) * pieces / m.h
        assert np.all(np.abs(getattr(s, key) - (x1 + x2)) <= 1e-10 * scale + rounding), key
    d, d1, d2 = (m.displacement(r, 0.6, t, L) for L in (a * l1 + l2, l1, l2))
    # u0(t) of the sum rounds relative to its pieces sum_i |J_i| + |S_i| (t - t_i), not to
    # the result: a history back at zero is a sum of large ramps that cancel (hypothesis found
    # -8.8e-20 m after a 6.3e-6 m history, 1.4e-14 of its peak)
    past = sum(abs(c) * _piece_sum(_RIGID, L, _T_LIN) for c, L in ((a, l1), (1.0, l2)))
    past = np.maximum(past, abs(a) * history_max(l1, _T_LIN) + history_max(l2, _T_LIN))
    for key in ("ur", "uphi"):
        x1, x2 = a * getattr(d1, key), getattr(d2, key)
        scale = max(np.max(np.abs(x1)), np.max(np.abs(x2)), 1e-300)
        assert np.all(np.abs(getattr(d, key) - (x1 + x2)) <= 1e-10 * scale + 1e-14 * past), key
    f, f1, f2 = (m.reaction_force(_T_LIN, L) for L in (a * l1 + l2, l1, l2))
    scale = max(np.max(np.abs(a * f1)), np.max(np.abs(f2)), 1e-300)
    rounding = 1e-14 * m.elastic_stiffness() * pieces
    assert np.all(np.abs(f - (a * f1 + f2)) <= 1e-10 * scale + rounding)


def test_linearity_bound_is_not_vacuous() -> None:
    """The rounding allowance of the linearity test stays far below the signal for a spike."""
    m = Model(kernel=KERNELS["rabotnov-relaxed"])
    spike = History((100.0, 101.0, 102.0), (0.0, 7.7e-7, 0.0))
    g = np.abs(m.stress_time_factor(_T_LIN[4:], spike))
    assert np.all(1e-14 * _piece_sum(m.kernel, spike, _T_LIN[4:]) < 2e-4 * g)


@pytest.mark.parametrize("plane,boundary,va", CONFIGS)
def test_first_harmonic_symmetry_in_phi(plane, boundary, va) -> None:
    m = Model(plane=plane, boundary=boundary)
    r = _radii(m)[:, None, None]
    phi = np.array([0.1, 0.6, 1.3, 2.2, 3.0])[None, :, None]
    t = np.array([0.0, 30.0, 7200.0])[None, None, :]
    load = Ramp(U0, 60.0) + Step(0.3 * U0)
    s, sm, sp = (m.stress(r, p, t, load) for p in (phi, -phi, math.pi - phi))
    scale = np.max(np.abs(s.rr))
    for key in ("rr", "pp", "zz"):  # cos(phi): even, odd about pi/2
        assert np.max(np.abs(getattr(sm, key) - getattr(s, key))) <= 1e-14 * scale
        assert np.max(np.abs(getattr(sp, key) + getattr(s, key))) <= 1e-14 * scale
    assert np.max(np.abs(sm.rp + s.rp)) <= 1e-14 * scale  # sin(phi): odd, even about pi/2
    assert np.max(np.abs(sp.rp - s.rp)) <= 1e-14 * scale
    assert np.max(np.abs(m.stress(r, np.pi / 2, t, load).rr)) <= 1e-15 * scale
    d, dm = (m.displacement(r, p, t, load) for p in (phi, -phi))
    assert np.max(np.abs(dm.ur - d.ur)) <= 1e-15 * U0
    assert np.max(np.abs(dm.uphi + d.uphi)) <= 1e-15 * U0


def test_broadcasting_matches_scalar_calls() -> None:
    # Batched times share contours per decade, so batch and scalar inversions differ by
    # rounding; after a short ramp g = s (int_0^t R - int_0^{t-T} R) cancels ~3e-12.
    m = Model()
    r = np.linspace(m.b, m.b1, 3)
    phi = np.array([0.2, 1.7])
    t = np.array([0.0, 10.0, 4000.0, 30000.0])
    load = Ramp(U0, 20.0)
    s = m.stress(r[:, None, None], phi[None, :, None], t[None, None, :], load)
    d = m.displacement(r[:, None, None], phi[None, :, None], t[None, None, :], load)
    assert s.rr.shape == s.rp.shape == d.ur.shape == (3, 2, 4)
    for i, j, k in np.ndindex(3, 2, 4):
        si = m.stress(r[i], phi[j], t[k], load)
        di = m.displacement(r[i], phi[j], t[k], load)
        for key in ("rr", "pp", "rp", "zz"):
            assert getattr(s, key)[i, j, k] == pytest.approx(float(getattr(si, key)), rel=1e-11)
        # at the wall (r = b1) u = 0: both are rounding of the unit field, ~1e-16 of U0
        assert d.ur[i, j, k] == pytest.approx(float(di.ur), rel=1e-11, abs=1e-15 * U0)
        assert d.uphi[i, j, k] == pytest.approx(float(di.uphi), rel=1e-11, abs=1e-15 * U0)


# ------------------------------------------------------------------ ramp-and-hold vs quadrature


def _hereditary_ramp(kernel, u0: float, T: float, t: float) -> float:
    """int_0^t R(t - s) u0'(s) ds for the ramp u0' = u0/T on (0, T): direct quadrature."""
    if t == 0.0:
        return 0.0
    lo, hi = max(0.0, t - T), t  # substitution x = t - s
    val, err = quad(
        lambda x: float(kernel.relaxation(x)), lo, hi, epsabs=0.0, epsrel=1e-13, limit=400
    )
    assert err <= 1e-12 * abs(val)
    return u0 / T * val


@pytest.mark.parametrize("key", ["rabotnov", "rabotnov-relaxed", "prony"])
@pytest.mark.parametrize("T", [10.0, 600.0])
def test_ramp_and_hold_matches_hereditary_quadrature(key, T) -> None:
    kernel = KERNELS[key]
    m = Model(kernel=kernel)
    sol = _ref_for(m)
    r, phi = m.b + 0.4 * (m.b1 - m.b), 0.5
    S = _unit_stress(sol, m, r, phi)
    ts = np.array([0.0, 0.3, 0.5, 0.9, 1.0, 1.01, 2.0, 6.0, 60.0]) * T
    ts = np.concatenate([ts, [3600.0, 18000.0, 36000.0]])
    g = np.array([_hereditary_ramp(kernel, U0, T, t) for t in ts])
    s = m.stress(r, phi, ts, Ramp(U0, T))
    for i, k in enumerate(("rr", "pp", "rp", "zz")):
        want = m.E0 * S[i] * g / m.h
        got = getattr(s, k)
        assert got[0] == 0.0 and want[0] == 0.0
        assert _rel(got[1:], want[1:]) < 1e-9, k


# ------------------------------------------------------------------ parameters and bad input


def test_paper_defaults() -> None:
    m = Model.paper()
    assert m == Model()
    b = 3.9e-3 / math.sqrt(2)
    assert (m.E0, m.nu, m.h, m.rho, m.t0) == (680e3, 0.49, 13e-3, 1060.0, 3600.0)
    assert m.b == pytest.approx(b, rel=1e-15) and m.b1 == pytest.approx(b + 0.229e-3, rel=1e-15)
    assert m.kernel == Rabotnov(gamma=0.3, tau=550.0, relaxed_ratio=0.0)
    assert (m.boundary, m.orders, m.plane) == ("rigid", 2, "strain")
    eps = 1060.0 * 13e-3**2 * (1 + 0.49) * (1 - 2 * 0.49) / (680e3 * 3600.0**2)
    assert m.eps == pytest.approx(eps, rel=1e-14)


def test_replace_works_and_validates() -> None:
    m = Model()
    m2 = dataclasses.replace(m, nu=0.45)
    assert m2.nu == 0.45 and m2.E0 == m.E0 and m2 != m
    s, s2 = m.stress(m.b, 0.0, 0.0, Step(U0)), m2.stress(m.b, 0.0, 0.0, Step(U0))
    assert s.rr != s2.rr
    assert m.replace(nu=0.45) == m2
    with pytest.raises(ValueError, match=r"nu=0\.5"):
        dataclasses.replace(m, nu=0.5)
    with pytest.raises(ValueError, match="orders=3"):
        m.replace(orders=3)


def test_orders_one_drops_only_the_tiny_correction() -> None:
    m1, m2 = Model(orders=1), Model(orders=2)
    load = Ramp(U0, 5.0)
    r, t = 0.5 * (m1.b + m1.b1), np.array([1.0, 100.0, 3600.0])
    s1, s2 = m1.stress(r, 0.3, t, load), m2.stress(r, 0.3, t, load)
    # the order-eps stress factor is impulses at the kinks: no regular part after them
    assert np.array_equal(s1.rr, s2.rr)
    d1, d2 = m1.displacement(r, 0.3, t, load), m2.displacement(r, 0.3, t, load)
    assert np.max(np.abs(d1.ur - d2.ur)) < 1e-9 * U0


@pytest.mark.parametrize(
    "kwargs,fragment",
    [
        (dict(nu=0.5), r"nu=0\.5.*0\.4999"),
        (dict(nu=0.6), r"nu=0\.6"),
        (dict(nu=-1.0), r"nu=-1\.0"),
        (dict(nu=float("nan")), "nu=nan"),
        (dict(E0=0.0), r"E0=0\.0"),
        (dict(E0=-5.0), r"E0=-5\.0"),
        (dict(E0=float("inf")), "E0=inf"),
        (dict(h=0.0), r"h=0\.0"),
        (dict(rho=-1.0), r"rho=-1\.0"),
        (dict(t0=0.0), r"t0=0\.0"),
        (dict(b=3e-3, b1=3e-3), r"b=0\.003"),
        (dict(b=4e-3, b1=3e-3), r"b=0\.004"),
        (dict(b=0.0), r"b=0\.0"),
        (dict(b=-1e-3), r"b=-0\.001"),
        (dict(boundary="clamped"), "boundary='clamped'"),
        (dict(plane="axisymmetric"), "plane='axisymmetric'"),
        (dict(plane="stress", boundary="as-printed"), "as-printed"),
        (dict(orders=3), "orders=3"),
        (dict(orders=0), "orders=0"),
        (dict(orders=True), "orders=True"),
        (dict(kernel="rabotnov"), "kernel='rabotnov'"),
    ],
)
def test_bad_model_parameters(kwargs, fragment) -> None:
    with pytest.raises(ValueError, match=fragment):
        Model(**kwargs)


@pytest.mark.parametrize(
    "kwargs,fragment",
    [
        (dict(gamma=0.0), r"gamma=0\.0"),
        (dict(gamma=1.5), r"gamma=1\.5"),
        (dict(tau=0.0), r"tau=0\.0"),
        (dict(tau=-3.0), r"tau=-3\.0"),
        (dict(relaxed_ratio=1.0), r"relaxed_ratio=1\.0"),
        (dict(relaxed_ratio=-0.1), r"relaxed_ratio=-0\.1"),
    ],
)
def test_bad_kernel_parameters(kwargs, fragment) -> None:
    with pytest.raises(ValueError, match=fragment):
        Model(kernel=Rabotnov(**kwargs))


@pytest.mark.parametrize("which", ["stress", "displacement"])
@pytest.mark.parametrize(
    "args,fragment",
    [
        (("b", 0.0, -1.0), r"t=-1\.0"),
        (("b", 0.0, [0.0, 5.0, -2.0]), r"t=-2\.0"),
        (("b", 0.0, float("nan")), "t contains non-finite"),
        (("b", 0.0, [1.0, float("inf")]), "t contains non-finite"),
        ((float("nan"), 0.0, 1.0), "r contains non-finite"),
        ((float("-inf"), 0.0, 1.0), "r contains non-finite"),
        (("b", float("nan"), 1.0), "phi contains non-finite"),
        ((1e-3, 0.0, 1.0), r"r=0\.001 m"),
        ((5e-3, 0.0, 1.0), r"r=0\.005 m"),
        (("b-", 0.0, 1.0), r"r=0\.00275"),
        ((("b", "b"), (0.0, 1.0, 2.0), 1.0), r"shapes \(2,\), \(3,\)"),
        (("b", 0.0, "soon"), "t='soon' is not an array of real numbers"),
    ],
)
def test_bad_evaluation_input(which, args, fragment) -> None:
    m = Model()

    def sub(x):
        if isinstance(x, tuple):
            return tuple(sub(v) for v in x)
        return {"b": m.b, "b-": m.b * (1 - 1e-6)}.get(x, x) if isinstance(x, str) else x

    fn = getattr(m, which)
    with pytest.raises(ValueError, match=fragment):
        fn(*sub(args), Step(U0))


def test_bad_load_and_force_times() -> None:
    m = Model()
    with pytest.raises(ValueError, match="load="):
        m.stress(m.b, 0.0, 1.0, U0)
    with pytest.raises(ValueError, match="load="):
        m.displacement(m.b, 0.0, 1.0, "step")
    with pytest.raises(ValueError, match=r"t=-1\.0"):
        m.reaction_force(-1.0, Step(U0))
    with pytest.raises(ValueError, match="t contains non-finite"):
        m.reaction_force(float("nan"), Step(U0))


def test_radius_within_rounding_of_the_edges_is_accepted() -> None:
    m = Model()
    s = m.stress(np.array([m.b * (1 - 1e-15), m.b1 * (1 + 1e-15)]), 0.0, 0.0, Step(U0))
    e = m.stress(np.array([m.b, m.b1]), 0.0, 0.0, Step(U0))
    assert np.array_equal(s.rr, e.rr)


def test_exports() -> None:
    from pdlsym import kernels, loads, model

    for name, mod in [
        ("Model", model),
        ("Rabotnov", kernels),
        ("Prony", kernels),
        ("Elastic", kernels),
        ("Step", loads),
        ("Ramp", loads),
        ("History", loads),
    ]:
        assert getattr(pdlsym, name) is getattr(mod, name)
        assert name in pdlsym.__all__
