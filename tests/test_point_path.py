"""The single-point path (issue 19): ``Model.stress`` and ``Model.reaction_force`` at one
(r, phi, t) of floats memoise everything but the kernel per call inputs
(``Model._points``, ``timefactors.Point``).  The memo changes the cost, not the values:

* a memoised call equals, bit for bit, the general path of a fresh Model with no plans, and
  agrees with the multi-time path (another summation order) and the closed form;
* it never hands out a result for other inputs (another load, time, radius, angle, sign of
  zero, kernel), nor an array a caller can change the next call with;
* validation stays at the public boundary, with the general path's messages;
* a load of a user's mutable Load subclass is never memoised (neither are its plans).
"""

from __future__ import annotations

import numpy as np
import pytest

from pdlsym import Elastic, History, Model, Prony, Rabotnov, Ramp, Step, timefactors
from pdlsym.kernels import rabotnov_one_minus_K_star
from pdlsym.loads import Load, Superposition

LOADS = {
    "step": Step(2e-7),
    "ramp": Ramp(2e-7, 600.0),
    "history": History([0.0, 30.0, 900.0, 4000.0], [0.0, 1e-7, 2e-7, 1.5e-7]),
    "sum": Superposition(((0.0, 1e-7, 0.0), (1200.0, 5e-8, 1e-10))),
}
KERNELS = (Rabotnov(), Rabotnov(0.7, 80.0, 0.1), Prony((0.3, 0.4), (20.0, 900.0)), Elastic())
TIMES = (1.0, 30.0, 600.0, 3600.0, 5.0e4)
COMPONENTS = ("rr", "pp", "rp", "zz")


def _fresh(spec: str, kernel, r, phi, t, load):
    """The general path with nothing memoised: a new Model, no plans, array arguments."""
    timefactors._PLANS.clear()
    m = Model(spec=spec, kernel=kernel)
    s = m.stress(np.array(r), np.array(phi), np.array([t]), load)
    return {c: getattr(s, c)[0] for c in COMPONENTS}


@pytest.mark.parametrize("spec", ["paper", "as_printed", "harmonic2", "rotation"])
def test_memoised_point_equals_a_fresh_general_evaluation(spec):
    for kernel in KERNELS:
        m = Model(spec=spec, kernel=kernel)
        for load in LOADS.values():
            for t in (1.0, 600.0, 1200.0, 5.0e4):  # around and at kinks (a jump at 1200 s)
                for r, phi in ((m.b, 0.0), (0.5 * (m.b + m.b1), 0.4), (m.b1, -2.0)):
                    first = m.stress(r, phi, t, load)  # builds the memo entry
                    again = m.stress(r, phi, t, load)  # a hit
                    want = _fresh(spec, kernel, r, phi, t, load)
                    for c in COMPONENTS:
                        assert getattr(first, c) == want[c], (spec, kernel, load, t, c)
                        assert getattr(again, c) == want[c], (spec, kernel, load, t, c)
        assert m._calls, "the single-point path was not taken"


def test_point_agrees_with_the_multi_time_path_and_the_closed_form():
    """The multi-time path shares contour windows between the times (other nodes, another
    summation): the inversion's accuracy apart; the closed form of a step is
    E0 S_1(b) u0/h R(t), R by pymittagleffler."""
    t = np.array(TIMES)
    for kernel in KERNELS[:3]:
        m = Model(kernel=kernel)
        for load in LOADS.values():
            many = m.stress(m.b, 0.3, t, load)
            force = m.reaction_force(t, load)
            scale = np.max(np.abs(many.rr))
            for i, ti in enumerate(TIMES):
                one = m.stress(m.b, 0.3, ti, load)
                assert abs(one.rr - many.rr[i]) <= 1e-14 * scale
                assert abs(m.reaction_force(ti, load) - force[i]) <= 1e-14 * np.max(np.abs(force))
        u0 = LOADS["step"].u0
        _, S = m.solution.unit_fields(np.asarray(m.b / m.h), m.nu, m.b / m.h, m.b1 / m.h, 1)
        for ti in TIMES:
            want = m.E0 * S[0, 0] * u0 / m.h * kernel.relaxation(ti)
            assert abs(m.stress(m.b, 0.0, ti, LOADS["step"]).rr / want - 1) <= 1e-13


def test_the_memo_never_answers_for_other_inputs():
    m = Model()
    other = m.replace(kernel=Rabotnov(0.6, 100.0))
    t = 3600.0
    calls = [
        (m.b, 0.0, t, Step(2e-7)),
        (m.b, 0.0, t, Step(3e-7)),  # another amplitude
        (m.b, 0.0, t, Ramp(2e-7, 600.0)),  # another load type
        (m.b, 0.0, float(np.nextafter(t, np.inf)), Step(2e-7)),  # the next double
        (m.b1, 0.0, t, Step(2e-7)),  # another radius
        (m.b, 0.7, t, Step(2e-7)),  # another angle
        (m.b, -0.0, t, Step(2e-7)),  # sin(-0.0) = -0.0: its own entry
        (m.b, np.float64(0.7), np.float64(t), Step(2e-7)),  # NumPy scalars: same values
    ]
    got = {}
    for _ in range(2):  # every call twice, interleaved: each entry is reused once
        for model in (m, other):
            for i, args in enumerate(calls):
                s = model.stress(*args)
                got.setdefault((id(model), i), []).append(
                    [getattr(s, c) for c in COMPONENTS] + [model.reaction_force(*args[2:])]
                )
    for model in (m, other):
        for i, (r, phi, ti, load) in enumerate(calls):
            want = _fresh("paper", model.kernel, r, phi, ti, load)
            timefactors._PLANS.clear()
            want_f = Model(kernel=model.kernel).reaction_force(np.array([ti]), load)[0]
            for vals in got[id(model), i]:
                assert vals == [want[c] for c in COMPONENTS] + [want_f]
    # the inputs are told apart by the values (so a mix-up would show): the sign of zero of
    # sigma_rphi at phi = -0.0, and every other change but the next double of t
    assert np.signbit(got[id(m), 6][0][2]) and not np.signbit(got[id(m), 0][0][2])
    for i in (1, 2, 4, 5):
        assert got[id(m), i][0] != got[id(m), 0][0]
    assert got[id(other), 0][0] != got[id(m), 0][0]
    assert got[id(m), 7][0] == got[id(m), 5][0]


def test_only_a_new_kernel_shares_the_memo():
    """replace(kernel=...) shares the memo (a fit's loop); any other change starts afresh,
    and every copy gives what a fresh Model with its parameters gives."""
    m = Model()
    load = Ramp(2e-7, 600.0)
    args = (m.b, 0.2, 3600.0, load)
    m.stress(*args), m.reaction_force(3600.0, load)
    changes = [
        {"kernel": Rabotnov(0.5, 40.0, 0.05)},
        {"kernel": Prony((0.6,), (300.0,))},
        {"nu": 0.45},
        {"E0": 1.2e6},
        {"b1": m.b1 * 1.1},
        {"h": 0.015},
        {"t0": 60.0},  # only the contour's unit: the same values up to its rounding
        {"rho": 2000.0},  # only in eps: the order-1 stress does not change
        {"spec": "as_printed"},
    ]
    for change in changes:
        c = m.replace(**change)
        assert (c._calls is m._calls) == ("kernel" in change)
        s, f = c.stress(*args), c.reaction_force(3600.0, load)
        timefactors._PLANS.clear()
        fresh = Model(**{"kernel": m.kernel, **change})
        want = fresh.stress(np.array(m.b), np.array(0.2), np.array([3600.0]), load)
        assert [getattr(s, k) for k in COMPONENTS] == [getattr(want, k)[0] for k in COMPONENTS]
        assert f == fresh.reaction_force(np.array([3600.0]), load)[0]
        if change.keys() - {"t0", "rho"}:  # the change shows in the values
            assert s.rr != m.stress(*args).rr


def test_results_are_fresh_and_arrays_are_not_memoised():
    m = Model()
    load = Step(2e-7)
    s = m.stress(m.b, 0.3, 3600.0, load)
    s.r[()] = 0.0  # the points a caller gets are its own
    s.t[()] = -1.0
    again = m.stress(m.b, 0.3, 3600.0, load)
    assert again.r is not s.r and float(again.r) == m.b and float(again.t) == 3600.0
    assert again.rr == s.rr
    r = np.array(m.b)  # a 0-d array goes the general path: mutating it changes the answer
    before = m.stress(r, 0.0, 3600.0, load).rr
    r[()] = m.b1
    assert m.stress(r, 0.0, 3600.0, load).rr == m.stress(m.b1, 0.0, 3600.0, load).rr != before


def test_a_mutable_user_load_is_never_memoised():
    class Mine(Load):  # hashes by identity, changes in place
        def __init__(self, u0: float) -> None:
            self.u0 = u0

        def pieces(self):
            return ((0.0, self.u0, 0.0),)

    m = Model()
    load = Mine(2e-7)
    a = m.stress(m.b, 0.0, 3600.0, load).rr
    f = m.reaction_force(3600.0, load)
    load.u0 = 4e-7
    assert m.stress(m.b, 0.0, 3600.0, load).rr == m.stress(m.b, 0.0, 3600.0, Step(4e-7)).rr
    assert m.reaction_force(3600.0, load) == m.reaction_force(3600.0, Step(4e-7))
    assert m.stress(m.b, 0.0, 3600.0, Step(2e-7)).rr == a
    assert m.reaction_force(3600.0, Step(2e-7)) == f


@pytest.mark.parametrize(
    "r, phi, t, match",
    [
        (0.003, 0.0, 3600.0, r"r=0\.003 m is out of range: need b <= r <= b1"),
        (0.0027, 0.0, 3600.0, r"r=0\.0027 m is out of range: need b <= r <= b1"),
        (None, float("nan"), 3600.0, r"phi contains non-finite values"),
        (None, 0.0, -1.0, r"t=-1\.0 s is out of range: need t >= 0"),
        (None, 0.0, float("inf"), r"t contains non-finite values"),
        (None, 0.0, 1e160, r"t=1e\+160 s is out of range: need t <= 3\.6e\+153 s"),
    ],
)
def test_validation_stays_at_the_public_boundary(r, phi, t, match):
    """The same messages for floats as for arrays (the general path checks both)."""
    m = Model()
    r = m.b if r is None else r
    for load in (Step(2e-7), Ramp(2e-7, 600.0)):
        m.stress(m.b, 0.0, 3600.0, load)  # memo entries exist for valid inputs
        m.reaction_force(3600.0, load)
        for a in ((r, phi, t), tuple(np.array([x]) for x in (r, phi, t))):
            with pytest.raises(ValueError, match=match):
                m.stress(*a, load)
        if match.startswith("t"):
            for tt in (t, np.array([t])):
                with pytest.raises(ValueError, match=match):
                    m.reaction_force(tt, load)
    # within 1e-12 b1 outside the annulus: clipped to b1, as for arrays
    s = m.stress(m.b1 * (1 + 1e-13), 0.3, 3600.0, Step(2e-7))
    assert s.rr == m.stress(m.b1, 0.3, 3600.0, Step(2e-7)).rr


@pytest.mark.filterwarnings("error")  # refused without a RuntimeWarning, as for arrays
def test_non_finite_results_and_other_motions_are_refused_as_before():
    m = Model()
    with pytest.raises(ValueError, match=r"stress .*load=Step\(u0=1e\+300\)"):
        m.stress(m.b, 0.0, 3600.0, Step(1e300))
    with pytest.raises(ValueError, match=r"reaction force .*load=Step\(u0=1e\+303\)"):
        m.reaction_force(3600.0, Step(1e303))  # (1e300 gives -1.45e308 N/m: finite)
    rot = Model(motion="rotation")
    for _ in range(2):  # refused on the miss and not memoised as a success
        with pytest.raises(ValueError, match="exerts no net force"):
            rot.reaction_force(3600.0, Step(1e-3))
    with pytest.raises(ValueError, match="first harmonic"):
        Model(spec="harmonic2").reaction_force(3600.0, Step(2e-7))


def test_bone_points_take_the_general_path():
    m = Model(outer="bone")
    load = Step(2e-7)
    for r in (m.b, m.b1, 0.5 * (m.b1 + m.b2)):
        one = m.stress(r, 0.3, 3600.0, load)
        many = m.stress(np.array([r]), 0.3, np.array([3600.0]), load)
        assert [getattr(one, c) for c in COMPONENTS] == [getattr(many, c)[0] for c in COMPONENTS]
    assert not m._calls
    assert m.reaction_force(3600.0, load) == m.reaction_force(np.array([3600.0]), load)[0]


def test_rabotnov_bound_skips_only_a_guard_with_nothing_to_do():
    """With log_p_real_max the values are the guarded ones bit for bit; a bound that allows
    overflow takes the guard (|x| = inf gives the limit 1)."""
    rng = np.random.default_rng(7)
    p = (rng.uniform(-5, 5, 200) + 1j * rng.uniform(-5, 5, 200)) * 10.0 ** rng.uniform(-8, 8, 200)
    lp = np.log(p)
    for g, tau, rr in ((0.3, 550.0, 0.0), (1.0, 1e-3, 0.2), (0.05, 1e30, 0.5)):
        guarded = rabotnov_one_minus_K_star(g, tau, rr, p, lp)
        bounded = rabotnov_one_minus_K_star(g, tau, rr, p, lp, float(lp.real.max()))
        np.testing.assert_array_equal(bounded, guarded)
    huge = np.array([1e200 + 1e200j, 1.0 + 1.0j])
    with np.errstate(all="raise"):  # the guard's own errstate hides the overflow
        out = rabotnov_one_minus_K_star(1.0, 1e300, 0.0, huge, np.log(huge), 461.0)
    assert out[0] == 1.0 and np.isfinite(out[1])


def test_threads_share_one_memo():
    """Many threads on one Model (a threaded study): more distinct calls than the memo keeps,
    so entries are evicted while others look them up; every answer is the sequential one."""
    from concurrent.futures import ThreadPoolExecutor

    m = Model()
    load = Ramp(2e-7, 600.0)
    times = [float(t) for t in np.linspace(700.0, 9000.0, 97)]
    want = {t: m.replace(nu=m.nu).stress(m.b, 0.1, t, load).rr for t in times}  # own memo
    calls = times * 6
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda t: (t, m.stress(m.b, 0.1, t, load).rr), calls))
    assert all(v == want[t] for t, v in got)
    assert len(m._calls) <= 64 + 4  # bounded (a racing thread may add one before it evicts)
