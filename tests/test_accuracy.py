"""Accuracy of the generated unit fields where the closed form cancels (issue 12).

A short version of the accuracy map of ``make bench`` (bench/accuracy.py): at the corners of
nu in [0.28, 0.49999] x b1/b in [1.001, 5], every built-in module, W_k and S_k of ``fields``
(Chebyshev collocation) against

* the derivation's closed form evaluated in mpmath at 60 digits (``bench/refs.mp_fields``;
  its terms cancel by up to ~1e27, which 60 digits absorb), and
* for order 1, the independent Michell-type solution of tests/independent (40 digits),

normwise over r: W_1, S_1 <= 1e-12 and W_k, S_k (k >= 2) <= 1e-10, the targets of the issue.
``Model.stress`` / ``Model.displacement`` of a step on an elastic material are E0 S_1 u0/h and
W_1 u0 exactly (T_2 = 0): checked at nu = 0.4999, b1/b = 1.01 against the reference to 1e-12.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mpmath
import numpy as np
import pdlsym_generated
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import accuracy  # noqa: E402
from independent.annulus import solve_exact  # noqa: E402

from pdlsym import Elastic, Model, Step  # noqa: E402

#: the separated rigid-wall modules (the bone module's closed form: tests/test_bone_derivation.py)
NAMES = sorted(
    n
    for n in pdlsym_generated.MODULES
    if getattr(pdlsym_generated.load(n), "OUTER", "rigid") == "rigid"
)
#: where the closed form loses most (thin and incompressible), and the thick, compressible end
CORNERS = [(0.49999, 1.001), (0.4999, 1.01), (0.49, 1.083), (0.28, 1.001), (0.45, 5.0)]
TOL = {1: 1e-12}  # order 1; higher orders 1e-10
#: u1(b) = 1 and v1(b) = -1 for a rigid translation (+1 for the paper's printed (2.14))
V_AT_B = {"rigid": -1, "as-printed": +1}


@pytest.mark.parametrize("name", NAMES)
def test_fields_match_closed_form_in_high_precision(name):
    g = pdlsym_generated.load(name)
    for nu, q in CORNERS:
        errs = accuracy.cell(g, nu, q, n_r=5, dps=60)
        for k in range(g.ORDERS):
            tol = TOL.get(k + 1, 1e-10)
            assert errs["W"][k] <= tol, f"{name} W_{k + 1} at nu={nu}, b1/b={q}: {errs['W'][k]:.1e}"
            assert errs["S"][k] <= tol, f"{name} S_{k + 1} at nu={nu}, b1/b={q}: {errs['S'][k]:.1e}"
        for kind in ("W0", "S0"):  # order0_fields: order 1 by its own (LU) solve
            assert errs[kind] <= TOL[1], (
                f"{name} order0 {kind} at nu={nu}, b1/b={q}: {errs[kind]:.1e}"
            )


@pytest.mark.parametrize("name", NAMES)
def test_thick_ligaments_match_closed_form_in_high_precision(name):
    """b1/b = 10 and 1000 (the Model accepts b1/h up to 1e6): shooting across a thick
    ligament is conditioned like (b1/b)^(2 (n + 1)) (1e-4 for harmonic 2 at 1000), so the
    fields switch to the closed form there; W_k, S_k <= 1e-12 normwise."""
    g = pdlsym_generated.load(name)
    for nu, q in ((0.28, 10.0), (0.49, 1000.0), (0.4999, 1000.0)):
        errs = accuracy.cell(g, nu, q, n_r=5, dps=60)
        for kind in ("W", "S"):
            for k, err in enumerate(errs[kind]):
                assert err <= 1e-12, f"{name} {kind}_{k + 1} at nu={nu}, b1/b={q}: {err:.1e}"


@pytest.mark.parametrize(
    "name",
    # the annulus solver has one harmonic n >= 1; the rotation (n = 0) has its own
    # independent solver (tests/test_independent_torsion.py) and closed forms (test_rotation.py)
    [n for n in NAMES if pdlsym_generated.load(n).HARMONIC >= 1],
)
def test_order1_matches_independent_solver(name):
    g = pdlsym_generated.load(name)
    b = accuracy.B
    for nu, q in CORNERS:
        b1 = b * q
        r = accuracy.radii(b, b1, 5)
        sol = solve_exact(g.HARMONIC, nu, b, b1, 1, V_AT_B[g.BOUNDARY], plane=g.PLANE, dps=40)
        with mpmath.workdps(40):
            ref = np.array([[sol.U(x), sol.V(x), *sol.amplitudes(x)] for x in r], dtype=object).T
        disp, stress = g.order0_fields(r, nu, b, b1)
        got = np.concatenate([disp, stress])
        err = accuracy.normwise(got, ref)
        assert err <= 1e-12, f"{name} W_1, S_1 at nu={nu}, b1/b={q}: {err:.1e}"


def test_model_matches_reference_field_times_exact_factor():
    """Elastic kernel, step u0: sigma = E0 S_1(r/h) u0/h cos/sin(n phi), u = W_1 u0 (T_2 = 0)."""
    base = Model()
    m = base.replace(nu=0.4999, b1=base.b * 1.01, kernel=Elastic())
    u0 = 2e-7
    r = np.linspace(m.b, m.b1, 5)
    r[-1] = m.b1
    t = np.array([1.0, 60.0, 3600.0])
    phi = np.pi / 4  # cos and sin both nonzero
    s = m.stress(r[:, None], phi, t[None, :], Step(u0))
    d = m.displacement(r[:, None], phi, t[None, :], Step(u0))
    g = m.generated
    ref = accuracy.reference(g, r / m.h, m.nu, m.b / m.h, m.b1 / m.h, dps=60)[0]
    c, sn = np.cos(g.HARMONIC * phi), np.sin(g.HARMONIC * phi)
    ang = {"u": c, "v": sn, "rr": c, "pp": c, "rp": sn, "zz": c}
    want = {
        "ur": (ref[0], m.h * ang["u"]),
        "uphi": (ref[1], m.h * ang["v"]),
        **{k: (ref[2 + i], m.E0 * ang[k]) for i, k in enumerate(g.STRESS_COMPONENTS)},
    }
    for key, (field, scale) in want.items():
        got = getattr(d if key in ("ur", "uphi") else s, key)
        exact = np.array([float(x) * scale * u0 / m.h for x in field])
        err = np.max(np.abs(got - exact[:, None])) / np.max(np.abs(exact))
        assert err <= 1e-12, f"{key}: {err:.1e}"
