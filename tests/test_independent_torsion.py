"""The rotation spec against the independent torsion solver (tests/independent/torsion.py).

The reference imports nothing from pdlsym: scipy solve_bvp of the static and the
Laplace-domain torsion problems (with inertia and the Rabotnov kernel, written there from
the textbook transform of the Mittag-Leffler function), fixed-Talbot inversion.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from pdlsym import Force, Model, Rabotnov, Step

sys.path.insert(0, str(Path(__file__).resolve().parent))
from independent.torsion import (  # noqa: E402
    laplace_moment,
    rabotnov_one_minus_K,
    static_moment,
    talbot,
)

pytestmark = pytest.mark.slow  # solve_bvp at every contour node
TH = math.radians(0.5)


@pytest.mark.parametrize("nu", [0.3, 0.49])
@pytest.mark.parametrize("ratio", [1.02, 1.083, 3.0])
def test_static_moment_matches_solve_bvp(nu, ratio):
    m = Model(motion="rotation", nu=nu)
    m = m.replace(b1=m.b * ratio)
    ref = static_moment(m.b, m.b1, TH, m.E0, m.nu)
    assert abs(m.reaction_moment(0.0, Step(TH))[()] / ref - 1) <= 1e-9


@pytest.mark.parametrize("gamma, tau", [(0.3, 550.0), (0.7, 30.0)])
def test_relaxing_moment_matches_the_laplace_domain_solver(gamma, tau):
    m = Model(motion="rotation", kernel=Rabotnov(gamma=gamma, tau=tau))
    for t in (10.0, 3600.0, 18000.0):

        def F(p):
            omk = rabotnov_one_minus_K(p, gamma, tau)
            return laplace_moment(p, m.b, m.b1, m.E0, m.nu, m.rho, TH / p, TH, omk)

        ref = talbot(F, t)
        assert abs(m.reaction_moment(t, Step(TH))[()] / ref - 1) <= 1e-9, t


def test_creep_under_a_held_moment_matches_the_independent_compliance():
    gamma, tau = 0.3, 550.0
    m = Model(motion="rotation", kernel=Rabotnov(gamma=gamma, tau=tau))
    M = 1.0 / m.h  # N m/m
    k = -static_moment(m.b, m.b1, 1.0, m.E0, m.nu)  # N m/m per rad
    for t in (1.0, 600.0, 3600.0, 36000.0):
        ref = talbot(lambda p: M / (p * k * rabotnov_one_minus_K(p, gamma, tau)), t)
        got = m.root_displacement(t, Force(Step(M)))
        assert abs(np.asarray(got)[()] / ref - 1) <= 1e-9, t
