"""The independent 3-D whole-tooth reference (tests/independent/tooth3d.py) verified on its own:
no pdlsym import here.

* the harmonic strain operator against the Cartesian strain of the 3-D field;
* manufactured solutions (body force -div sigma computed in Cartesian coordinates) converging
  at the Taylor-Hood rate, at nu = 0.3 and nu = 0.4999 alike (no locking);
* a cylinder with sliding ends, where the plane-strain annulus is exact: the closed-form
  harmonic-1 stiffness and the mpmath annulus (tests/independent/annulus.py), root stress
  included, over nu in {0.3, 0.45, 0.49, 0.499, 0.4999}; axial (antiplane) and torsional
  stiffness of the same cylinder against their closed forms;
* reciprocity (K12 = K21 from two independent solves);
* mesh convergence of force, crest mobility, centre of resistance and root stress on the
  paraboloid and the cylinder (two refinements; dense map ``long``);
* a full 3-D hexahedral Taylor-Hood solve of a cone-frustum layer (``long``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from independent import annulus
from independent import tooth3d as ref

E = 680e3
R, L, DELTA = 3.9e-3, 13e-3, 0.229e-3
NUS = (0.3, 0.45, 0.49, 0.499, 0.4999)


def _cylinder(across, delta=DELTA, height=DELTA):
    return ref.slice_layer(
        lambda z: R + 0 * z, lambda z: delta + 0 * z, height, across=across, h=delta / 2
    )


# ------------------------------------------------------------------ the operator


@pytest.mark.parametrize(("n", "torsion"), [(0, False), (1, False), (2, False), (0, True)])
def test_strain_operator_is_the_cartesian_strain(n, torsion) -> None:
    assert ref.cartesian_check(n, torsion) < 1e-8


@pytest.mark.parametrize(
    ("n", "torsion", "nu"),
    [
        (1, False, 0.3),
        (1, False, 0.4999),
        pytest.param(0, False, 0.3, marks=pytest.mark.long),
        pytest.param(0, False, 0.4999, marks=pytest.mark.long),
        pytest.param(0, True, 0.4999, marks=pytest.mark.long),
    ],
)
def test_manufactured_solution_converges_without_locking(n, torsion, nu) -> None:
    (h0, e0), (h1, e1) = ref.manufactured(n, nu, levels=(2, 4), torsion=torsion)
    rate = math.log(e0 / e1) / math.log(h0 / h1)
    assert rate > 2.3  # P2: 3 in the maximum nodal error; measured 2.5-2.9 from h = 1/2 to 1/4
    assert e1 < 1e-3


@pytest.mark.long
@pytest.mark.parametrize("nu", NUS)
@pytest.mark.parametrize("n", [0, 1, 2])
def test_manufactured_map(n, nu) -> None:
    res = ref.manufactured(n, nu, levels=(2, 4, 8))
    errs = [e for _, e in res]
    assert errs[2] < errs[1] / 5 < errs[0] / 25
    assert errs[2] < 1e-4


# ------------------------------------------------------------------ exact cases


@pytest.mark.parametrize(
    "nu", [0.3, 0.4999, *(pytest.param(nu, marks=pytest.mark.long) for nu in (0.45, 0.49, 0.499))]
)
def test_cylinder_with_sliding_ends_is_the_plane_strain_annulus(nu) -> None:
    want = ref.annulus_force_closed(E, nu, R, R + DELTA)
    exact = annulus.solve_exact(1, repr(nu), R, R + DELTA, 1, -1)
    assert abs(-float(annulus.reaction_force(exact, E=E)) / want - 1) < 1e-10
    errs = []
    for across in (2, 4):
        s = ref.solve(_cylinder(across), E, nu, ("translation",), crest="sliding", end="sliding")
        errs.append(abs(s.K[0, 0] / DELTA / want - 1))
    assert errs[1] <= 1e-4
    assert errs[1] < errs[0]  # converging (measured ~h^4: 1e-8 ... 9e-6 -> 7e-10 ... 5e-7)
    # the root stress sigma_rr(b), per unit translation, against the mpmath annulus
    srr = float(exact.amplitudes(R)[0]) * E
    got = s.root_stress("translation", [0.25 * DELTA, 0.5 * DELTA, 0.75 * DELTA])
    assert np.max(np.abs(got["rr"] / srr - 1)) < 1e-4
    assert np.max(np.abs(got["nn"] / srr - 1)) < 1e-4  # the normal is e_r


@pytest.mark.parametrize("nu", [0.3, 0.4999])
def test_axial_and_torsional_cylinder_against_closed_forms(nu) -> None:
    """Antiplane shear W(r) = ln(r/b1)/ln(b/b1) (ends: u_r = 0, u_z free) and torsion
    V = A r + B/r (ends free): F/h = 2 pi mu / ln(b1/b), T/h = 4 pi mu b^2 b1^2/(b1^2 - b^2)."""
    _, mu = ref.lame(E, nu)
    b, b1 = R, R + DELTA
    lay = _cylinder(4)
    a = ref.solve(lay, E, nu, ("intrusion",), harmonic=0, crest="radial", end="radial")
    t = ref.solve(lay, E, nu, ("torsion",), harmonic=0, torsion=True)
    assert abs(a.K[0, 0] / DELTA / (2 * math.pi * mu / math.log(b1 / b)) - 1) < 1e-8
    assert (
        abs(t.K[0, 0] / DELTA / (4 * math.pi * mu * b * b * b1 * b1 / (b1 * b1 - b * b)) - 1) < 1e-8
    )


def test_sliding_ends_matter() -> None:
    """Free ends are not the annulus (so the comparison above can fail)."""
    nu = 0.49
    want = ref.annulus_force_closed(E, nu, R, R + DELTA)
    s = ref.solve(_cylinder(4, height=10 * DELTA), E, nu, ("translation",))
    assert s.K[0, 0] / (10 * DELTA) / want - 1 < -0.05


# ------------------------------------------------------------------ the tooth


def test_paraboloid_reciprocity_and_free_crest() -> None:
    """K12 from the translation solve equals K21 from the tipping solve; the pressure vanishes
    at the free crest (what the slices miss); the centre of resistance is the classical third
    to two fifths of the root (Burstone & Pryputniewicz 1980)."""
    o = ref.tooth(ref.layer("paraboloid-closed", R, L, DELTA, 0), E, 0.49)
    assert o["solution"].fields["asymmetry"] < 1e-8
    s = o["solution"].root_stress("translation", [0.05e-3, 1e-3, 6.5e-3])["rr"]
    assert abs(s[0]) < 0.25 * abs(s[1]) < 0.25 * abs(s[2])
    assert 0.33 < o["cr"] / L < 0.40


@pytest.mark.long
def test_paraboloid_two_levels_agree() -> None:
    """Levels 0 and 1 of the closed paraboloid agree to the stated error."""
    a, b = (ref.tooth(ref.layer("paraboloid-closed", R, L, DELTA, lev), E, 0.49) for lev in (0, 1))
    assert abs(a["K"][0, 0] / b["K"][0, 0] - 1) < 1e-4
    assert abs(a["mobility"] / b["mobility"] - 1) < 5e-4
    assert abs(a["cr"] - b["cr"]) / L < 2e-4


def _quantities(shape, delta, nu, lev):
    o = ref.tooth(ref.layer(shape, R, L, delta, lev), E, nu)
    s = o["solution"].root_stress("translation", [0.5e-3, 1e-3, 6.5e-3, 12e-3])["rr"]
    return np.array([o["K"][0, 0], o["mobility"], o["cr"] / L]), s


@pytest.mark.long
@pytest.mark.parametrize("nu", NUS)
@pytest.mark.parametrize(("shape", "delta"), [("paraboloid-closed", DELTA), ("cylinder", 0.35e-3)])
def test_mesh_convergence_map(shape, delta, nu) -> None:
    """Two refinements: the level-1/level-2 differences (the error estimate of level 1, and
    a bound on level 2's) are within the stated figures: K11 1e-4, crest mobility 5e-4,
    centre of resistance 2e-4 L, root stress from 0.5 mm below the crest 3e-3."""
    q = [_quantities(shape, delta, nu, lev) for lev in (0, 1, 2)]
    (a0, s0), (a1, s1), (a2, s2) = q
    d1 = np.abs(a1 - a2)
    d1[:2] /= np.abs(a2[:2])
    assert d1[0] < 1e-4 and d1[1] < 5e-4 and d1[2] < 2e-4
    assert np.max(np.abs(s1 / s2 - 1)) < 3e-3
    assert abs(a1[0] - a2[0]) <= abs(a0[0] - a1[0]) + 1e-9 * abs(a2[0])


@pytest.mark.long
def test_full_3d_hexahedral_solve_agrees() -> None:
    """A cone-frustum layer (b = 2 -> 1.6 mm over 3 mm, horizontal width 0.5 mm, free crest
    and end, nu = 0.45) solved in 3-D (27-node hexahedra, Q2/Q1, half the layer) and by the
    Fourier reduction.  The uniform 3-D meshes converge like h^1.2-1.5 (the root-crest corner
    singularity); their Richardson value with order 1.5 agrees with the Fourier reduction in
    K11, crest mobility and centre of resistance (docs/tooth3d_accuracy.md)."""
    end, nu = 3e-3, 0.45

    def radius(z):
        return 2e-3 - 0.4e-3 * z / end

    def width(z):
        return 0.5e-3 + 0 * z

    def q(K):
        v = np.array([1.0, 0.0])
        return np.array([K[0, 0], v @ np.linalg.solve(K, v), K[0, 1] / K[0, 0] / end])

    axi = q(
        ref.solve(ref.layer("slices", 0, 0, 0, 3, radius=radius, width=width, end=end), E, nu).K
    )
    coarse = q(ref.solve_3d(radius, width, end, E, nu, across=2, around=24, along=12).K)
    fine = q(ref.solve_3d(radius, width, end, E, nu, across=3, around=36, along=18).K)
    assert np.all(np.abs(fine - axi) < np.abs(coarse - axi))  # the 3-D solve converges to it
    rich = fine + (fine - coarse) / (1.5**1.5 - 1)
    assert abs(rich[0] / axi[0] - 1) < 5e-4
    assert abs(rich[1] / axi[1] - 1) < 5e-4
    assert abs(rich[2] - axi[2]) < 5e-4
