"""Tooth3D against the independent 3-D reference (tests/independent/tooth3d.py: scikit-fem
Taylor-Hood triangles, nothing of pdlsym) on the same layer b(z) <= r <= b(z) + width(z) with a
free crest and a free cut end: force (K11), intrusion and torsion stiffness, crest mobility <= 0.5 %, centre of resistance
<= 0.002 L, sigma_rr on the root versus depth <= 1 % outside the corners (1 mm from the crest
and from the cut end), over nu in {0.3, 0.45, 0.49, 0.499, 0.4999}, two ligament thicknesses
and two root shapes (the map: ``long``); the shear-only tooth in the Laplace domain at three
real p against the reference's elastic solution at mu*(p), K*(p) (the correspondence
principle), which is what the engine inverts; the closed apex (the layer wrapping a
paraboloid's apex down to the axis) over the same nu and thicknesses (long)."""

from __future__ import annotations

import numpy as np
import pytest

from pdlsym import Elastic, Model, Rabotnov, Root, Step, engine
from pdlsym.tooth3d import Tooth3D

pytest.importorskip("skfem")
from independent import tooth3d as ref  # noqa: E402

E0 = 680e3


def _root(shape: str, delta: float) -> Root:
    if shape == "paraboloid":
        return Root.paraboloid(thickness=delta)
    return Root.cone(3.9e-3, 13e-3, delta, apex_radius=1.0e-3)


def _compare(root: Root, E: float, nu: float, tooth: Tooth3D) -> dict[str, float]:
    if tooth.apex == "closed":  # the reference refined: its apex converges more slowly
        d = root.thickness
        lay = ref.paraboloid_layer(root.crest_radius, root.length, d, across=8, h=d / 2)
    else:
        lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
    out = ref.tooth(lay, E, nu, axial=True)
    K4 = tooth.rigid_stiffness(0.0)
    K = K4[:2, :2]
    z = np.linspace(1e-3, (root.length if tooth.apex == "closed" else root.end) - 1e-3, 9)
    s_ref = out["solution"].root_stress("translation", z)
    s = tooth.surface_stress(z, [0.0], [0.0], Step(1.0))[:, 0, 0]
    s_nn = tooth.surface_stress(z, [0.0], [0.0], Step(1.0), component="nn")[:, 0, 0]
    return {
        "force": abs(K[0, 0] / out["K"][0, 0] - 1.0),
        "axial": abs(K4[2, 2] / out["axial"] - 1.0),
        "torsion": abs(K4[3, 3] / out["torsion"] - 1.0),
        "mobility": abs(tooth.mobility(0.0) / out["mobility"] - 1.0),
        "cr": abs(tooth.centre_of_resistance() - out["cr"]) / root.length,
        "stress": float(np.max(np.abs(s / s_ref["rr"] - 1.0))),
        "normal stress": float(np.max(np.abs(s_nn / s_ref["nn"] - 1.0))),
    }


def _check(err: dict[str, float]) -> None:
    assert err["force"] <= 5e-3
    assert err["axial"] <= 5e-3
    assert err["torsion"] <= 5e-3
    assert err["mobility"] <= 5e-3
    assert err["cr"] <= 2e-3
    assert err["stress"] <= 1e-2
    assert err["normal stress"] <= 1e-2


def test_paraboloid_against_the_reference() -> None:
    root = _root("paraboloid", 0.229e-3)
    nu = 0.49
    _check(_compare(root, E0, nu, Tooth3D(Model(E0=E0, nu=nu, kernel=Elastic()), root)))


@pytest.mark.long
@pytest.mark.parametrize("shape", ["paraboloid", "cone"])
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_map_against_the_reference(shape, delta, nu) -> None:
    root = _root(shape, delta)
    _check(_compare(root, E0, nu, Tooth3D(Model(E0=E0, nu=nu, kernel=Elastic()), root)))


@pytest.mark.long
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_closed_apex_against_the_reference(delta, nu) -> None:
    # the layer of constant thickness along the normal wrapping the paraboloid's apex
    root = _root("paraboloid", delta)
    tooth = Tooth3D(Model(E0=E0, nu=nu, kernel=Elastic()), root, apex="closed")
    _check(_compare(root, E0, nu, tooth))


@pytest.mark.long
@pytest.mark.parametrize("nu0", [0.45, 0.4999])
def test_shear_only_in_the_laplace_domain_against_the_reference(nu0) -> None:
    # K*(p) of the shear-only tooth at real p is the elastic tooth at mu0 g_s(p), K0: three
    # p spanning the kernel's relaxation (g_s from 0.93 to 0.35)
    kernel = Rabotnov(gamma=0.3, tau=550.0)
    root = _root("paraboloid", 0.229e-3)
    tooth = Tooth3D(Model(E0=E0, nu=nu0, kernel=kernel, bulk_kernel=Elastic()), root)
    p = np.array([1.0, 1.0 / 550.0, 1.0 / 36000.0])
    Kp = np.real(tooth._k_star(engine.Points(p))[0])
    mu0, K0 = E0 / (2 * (1 + nu0)), E0 / (3 * (1 - 2 * nu0))
    for i, pi in enumerate(p):
        g = float(np.real(1.0 - kernel.K_star(pi)))
        mu = mu0 * g
        E, nu = 9 * K0 * mu / (3 * K0 + mu), (3 * K0 - 2 * mu) / (2 * (3 * K0 + mu))
        lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
        out = ref.tooth(lay, E, nu)
        K = Kp[i]
        v = np.array([1.0, 0.0])
        assert abs(K[0, 0] / out["K"][0, 0] - 1.0) <= 5e-3
        assert abs((v @ np.linalg.solve(K, v)) / out["mobility"] - 1.0) <= 5e-3
        assert abs(K[0, 1] / K[0, 0] - out["cr"]) <= 2e-3 * root.length
