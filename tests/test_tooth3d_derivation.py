"""The Fourier-reduced strain operator: derived and checked by substitution in
derivation/meridional.py, and the runtime's (pdlsym.tooth3d.strain_operator) equal to it."""

from __future__ import annotations

import numpy as np
import pytest

sp = pytest.importorskip("sympy")

from pdlsym_derivation import meridional  # noqa: E402

from pdlsym.tooth3d import strain_operator  # noqa: E402

pytestmark = pytest.mark.slow  # derives symbolically


@pytest.mark.parametrize("parity", [1, -1])
def test_operator_is_the_cartesian_strain(parity) -> None:
    assert all(v == 0 for v in meridional.check(parity).values())


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_runtime_operator_is_the_derived_one(n) -> None:
    B = sp.lambdify((meridional.r, meridional.n), meridional.operator(1), "numpy")
    rng = np.random.default_rng(n)
    r = rng.uniform(1e-3, 5e-3, 5)
    N, dNr, dNz = rng.normal(size=(3, 5, 1))
    got = strain_operator(N, dNr, dNz, r, n)  # (5, 6, 3): one node, columns U, V, W
    for i in range(r.size):
        want = np.array(B(r[i], n), dtype=float)  # (6, 9): U, U_r, U_z, V, V_r, V_z, W, W_r, W_z
        cols = np.array([N[i, 0], dNr[i, 0], dNz[i, 0]])
        expect = np.stack([want[:, 3 * k : 3 * k + 3] @ cols for k in range(3)], axis=1)
        assert np.allclose(got[i], expect, rtol=1e-15, atol=0.0)


def test_check_catches_a_wrong_operator(monkeypatch) -> None:
    # the printed-style slip g_rt = V_r - V/r + n U/r (a sign) leaves a residual
    good = meridional.derive(1)
    wrong = dict(good, rt=good["rt"] + 2 * meridional.n * meridional.U / meridional.r)
    monkeypatch.setattr(meridional, "derive", lambda parity=1: wrong)
    res = meridional.check(1)
    assert res["rt"] != 0 and all(res[k] == 0 for k in res if k != "rt")
