"""The 3-D tooth (pdlsym.tooth3d): where the plane-strain slice is exact, mesh convergence, the
correspondence principle in time, the coupled (separate shear and bulk kernels) path, refusals.

Against the independent 3-D reference: tests/test_tooth3d_reference.py."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pdlsym import CrownForce, Elastic, Model, Prony, Rabotnov, Root, Step, Tooth, engine
from pdlsym.cli import main
from pdlsym.tooth3d import Tooth3D

R_CYL, DELTA, L = 3.9e-3 / math.sqrt(2), 0.229e-3, 13e-3
#: a coarse mesh for what does not depend on the resolution along the root
COARSE = {"thickness": 2, "refine": 0.5}


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
@pytest.mark.parametrize("delta, across", [(DELTA, 4), (2.0e-3, 8)])
def test_sliding_cylinder_is_the_plane_strain_slice(nu, delta, across) -> None:
    # u_z = 0 with no shear at both ends: the 3-D solution is the plane-strain annulus at
    # every height, so K11 / L is the 2-D model's reaction per unit height
    m = Model(nu=nu, kernel=Elastic(), b=R_CYL, b1=R_CYL + delta)
    per_height = -float(m.reaction_force(0.0, Step(1.0)))
    tooth = Tooth3D(
        m,
        Root.cylinder(R_CYL, L, delta),
        crest="sliding",
        end="sliding",
        thickness=across,
        refine=0.5,
    )
    K = tooth.stiffness(0.0)
    assert abs(K[0, 0] / L / per_height - 1.0) <= 1e-4
    # and the tipping is the slices' integral of the same stiffness: K12 = k L^2/2 (z_ref = 0)
    assert abs(K[0, 1] / (per_height * L**2 / 2) - 1.0) <= 1e-3


def test_free_crest_softens_a_nearly_incompressible_cylinder() -> None:
    # with a free crest the pressure vanishes there: the slice stack is too stiff, by more
    # the closer nu is to 1/2 (issue 26)
    ratios = []
    for nu in (0.3, 0.49, 0.4999):
        m = Model(nu=nu, kernel=Elastic(), b=R_CYL, b1=R_CYL + DELTA)
        root = Root.cylinder(R_CYL, L, DELTA)
        k3 = Tooth3D(m, root, end="sliding", **COARSE).stiffness(0.0)[0, 0]
        ks = Tooth(m, root).stiffness(0.0)[0, 0]
        ratios.append(k3 / ks)
    assert ratios[0] > ratios[1] > ratios[2]
    assert ratios[2] < 0.9


@pytest.mark.parametrize("nu", [0.3, 0.4999])
def test_torsion_of_a_cylinder_is_the_closed_form(nu) -> None:
    # rotation about the axis: u_phi = omega r, div u = 0; the annulus' 4 pi mu b^2 b1^2 /
    # (b1^2 - b^2) per unit height (docs/rotation.md), exact for any end condition
    m = Model(nu=nu, kernel=Elastic())
    b1 = R_CYL + DELTA
    k = 4 * math.pi * m.E0 / (2 * (1 + nu)) * R_CYL**2 * b1**2 / (b1**2 - R_CYL**2)
    tooth = Tooth3D(m, Root.cylinder(R_CYL, L, DELTA), **COARSE)
    assert abs(tooth.rigid_stiffness(0.0)[3, 3] / (k * L) - 1.0) <= 1e-6


def test_rigid_stiffness_blocks_and_axial_creep() -> None:
    kernel = Rabotnov(gamma=0.3, tau=550.0)
    tooth = Tooth3D(Model(kernel=kernel), Root.paraboloid(), **COARSE)
    t = np.array([0.0, 60.0, 3600.0])
    K = tooth.rigid_stiffness(t)
    assert K.shape == (3, 4, 4)
    assert np.array_equal(K[:, :2, :2], tooth.stiffness(t))
    assert np.all(K[:, :2, 2:] == 0) and K[0, 2, 3] == 0 and np.all(K[:, [2, 3], [2, 3]] > 0)
    # one kernel: held intrusion and rotation relax with R, held force and moment creep with J
    R = kernel.relaxation(t[1:])
    assert np.max(np.abs(tooth.axial_force(t, Step(1e-6))[1:] / (K[0, 2, 2] * 1e-6) - R)) <= 1e-12
    assert np.max(np.abs(tooth.torque(t, Step(1e-3))[1:] / (K[0, 3, 3] * 1e-3) - R)) <= 1e-12
    J = 1.0 + (t[1:] / 550.0) ** 0.3 / math.gamma(1.3)
    w = tooth.intrusion(t, 1.0)
    assert abs(w[0] * K[0, 2, 2] - 1.0) <= 1e-12
    assert np.max(np.abs(w[1:] / w[0] - J)) <= 1e-11
    om = tooth.twist(t, 1e-3)
    assert np.max(np.abs(om[1:] / om[0] - J)) <= 1e-11


@pytest.mark.long
def test_mesh_convergence() -> None:
    m, root = Model(nu=0.49, kernel=Elastic()), Root.paraboloid()
    fine = Tooth3D(m, root, thickness=8, refine=4.0)
    Kf, cf = fine.stiffness(0.0), fine.centre_of_resistance()
    errors = []
    for th, rf in ((2, 0.5), (4, 1.0), (8, 2.0)):
        t = Tooth3D(m, root, thickness=th, refine=rf)
        K = t.stiffness(0.0)
        errors.append(np.max(np.abs(K - Kf) / np.abs(Kf)))
        assert abs(t.centre_of_resistance() - cf) <= 2e-4 * root.length
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] <= 1e-3  # the default mesh
    assert Tooth3D(m, root).quadrature_error() <= 1e-3


def test_correspondence_principle_one_kernel() -> None:
    # one kernel at constant nu: K(t) = K_el R(t), the crown force's creep u(t) = u(0+) J(t)
    kernel = Rabotnov(gamma=0.3, tau=550.0)
    tooth = Tooth3D(Model(kernel=kernel), Root.paraboloid(), **COARSE)
    t = np.array([1.0, 60.0, 3600.0, 36000.0])
    K0 = tooth.stiffness(0.0)
    Kt = tooth.stiffness(t)
    R = kernel.relaxation(t)
    assert np.max(np.abs(Kt / K0 - R[:, None, None])) <= 1e-12
    mo = tooth.motion(np.concatenate([[0.0], t]), CrownForce(1.0, at=-2e-3))
    J = 1.0 + (t / 550.0) ** 0.3 / math.gamma(1.3)  # E_inf = 0 (README, force control)
    assert np.max(np.abs(mo.u[1:] / mo.u[0] - J)) <= 1e-11
    assert np.max(np.abs(mo.theta[1:] / mo.theta[0] - J)) <= 1e-11
    # under a held force the stresses do not relax; under a held motion they relax with R
    z = np.array([1e-3, 5e-3])
    s_f = tooth.surface_stress(z, [0.0], [0.0, *t], force=CrownForce(1.0, at=-2e-3))[:, 0]
    assert np.max(np.abs(s_f[:, 1:] / s_f[:, :1] - 1.0)) <= 1e-11
    s_u = tooth.surface_stress(z, [0.0], [0.0, *t], Step(1e-6))[:, 0]
    assert np.max(np.abs(s_u[:, 1:] / s_u[:, :1] - R)) <= 1e-12


def test_coupled_path_with_equal_kernels_is_the_one_kernel_path() -> None:
    kernel = Rabotnov(gamma=0.3, tau=550.0)
    one = Tooth3D(Model(kernel=kernel), Root.paraboloid(), **COARSE)
    two = Tooth3D(Model(kernel=kernel, bulk_kernel=kernel), Root.paraboloid(), **COARSE)
    t = np.array([1.0, 3600.0, 36000.0])
    assert np.max(np.abs(two.stiffness(t) / one.stiffness(t) - 1.0)) <= 1e-12
    f = CrownForce(1.0, at=-2e-3)
    a, b = one.motion(t, f), two.motion(t, f)
    assert np.max(np.abs(b.u / a.u - 1.0)) <= 1e-12
    assert np.max(np.abs(b.theta / a.theta - 1.0)) <= 1e-12
    z = np.array([1e-3, 5e-3])
    sa = one.surface_stress(z, [0.0], t, force=f)
    sb = two.surface_stress(z, [0.0], t, force=f)
    assert np.max(np.abs(sb / sa - 1.0)) <= 1e-12


def test_shear_only_relaxation_tends_to_the_elastic_solution_of_the_relaxed_shear() -> None:
    # a Prony shear kernel relaxing to g mu0 with an elastic bulk modulus: at t >> tau the
    # stiffness is the elastic one at (g mu0, K0) -- the ratio c = mu/K enters, not mu alone
    E0, nu0, g = 680e3, 0.49, 0.2
    mu0, K0 = E0 / (2 * (1 + nu0)), E0 / (3 * (1 - 2 * nu0))
    kernel = Prony((1.0 - g,), (100.0,))
    tooth = Tooth3D(Model(E0=E0, nu=nu0, kernel=kernel, bulk_kernel=Elastic()), Root.paraboloid(),
                    **COARSE)  # fmt: skip
    mu, K = g * mu0, K0
    E, nu = 9 * K * mu / (3 * K + mu), (3 * K - 2 * mu) / (2 * (3 * K + mu))
    relaxed = Tooth3D(Model(E0=E, nu=nu, kernel=Elastic()), Root.paraboloid(), **COARSE)
    Kt = tooth.stiffness(60.0 * 100.0 / g)  # it relaxes over tau/g (docs/constitutive.md)
    Kr = relaxed.stiffness(0.0)
    assert np.max(np.abs(Kt / Kr - 1.0)) <= 1e-10
    # the relaxed-shear (effective nu -> 1/2) tooth is not the one-kernel tooth scaled
    one = Tooth3D(Model(E0=E0, nu=nu0, kernel=Elastic()), Root.paraboloid(), **COARSE)
    K1 = one.stiffness(0.0) * g
    assert abs(Kt[0, 0] / K1[0, 0] - 1.0) > 0.05


def test_copies_and_pickles_keep_the_operator() -> None:
    import copy
    import pickle

    tooth = Tooth3D(Model(), Root.paraboloid(), **COARSE)
    K = tooth.stiffness(0.0)
    for other in (copy.copy(tooth), copy.deepcopy(tooth), pickle.loads(pickle.dumps(tooth))):
        assert other._ops and np.array_equal(other.stiffness(0.0), K)
    assert tooth.with_kernel(Elastic())._ops is tooth._ops


def test_complex_stiffness_is_k_star_at_i_omega() -> None:
    tooth = Tooth3D(Model(bulk_kernel=Elastic()), Root.paraboloid(), **COARSE)
    w = np.array([1e-3, 1.0])
    Kw = tooth.complex_stiffness(w)
    Kp = tooth._k_star(engine.Points(1j * w))[0]
    assert np.array_equal(Kw, Kp)
    assert np.all(Kw[:, 0, 0].imag > 0)  # a loss


def test_centre_of_resistance_translates() -> None:
    tooth = Tooth3D(Model(nu=0.45, kernel=Elastic()), Root.paraboloid(), **COARSE)
    cr = tooth.centre_of_resistance()
    mo = tooth.motion([0.0], CrownForce(1.0, at=cr))
    assert abs(mo.theta[0]) * tooth.root.length <= 1e-10 * abs(mo.u[0])
    assert tooth.moment_to_force_ratio(-2e-3) == pytest.approx(cr + 2e-3, rel=1e-14)


@pytest.mark.parametrize(
    "make, fragment",
    [
        (lambda: Tooth3D(Model(boundary="as-printed"), Root.paraboloid()), "boundary="),
        (lambda: Tooth3D(Model(), Root.paraboloid(), thickness=0), "thickness=0"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), thickness=2.5), "thickness=2.5"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), refine=0.0), "refine=0.0"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), crest="glued"), "crest='glued'"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), end="closed"), "end='closed'"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), apex="open"), "apex='open'"),
        (lambda: Tooth3D(Model(), Root.cone(3e-3, 13e-3, 2e-4), apex="closed"), "cone root"),
        (
            lambda: Tooth3D(Model(), Root.paraboloid(thickness_along="horizontal"), apex="closed"),
            "along the horizontal",
        ),
        (
            lambda: Tooth3D(Model(), Root.paraboloid(), apex="closed", end="sliding"),
            "end='sliding'",
        ),
        (lambda: Tooth3D(Model(), Root.paraboloid(), z_ref=1.0), "z_ref=1.0"),
        (lambda: Tooth3D(Model(), Root.paraboloid()).slice_stiffness(), "slice_stiffness"),
        (lambda: Tooth3D(Model(), Root.paraboloid(), **COARSE).intrusion(0.0, "1N"), "force="),
        (lambda: Tooth3D(Model(), Root.paraboloid(), **COARSE).torque(0.0, 1.0), "load=1.0"),
    ],
)
def test_bad_input_names_the_parameter(make, fragment) -> None:
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(").replace(".", r"\.")):
        make()


@pytest.mark.parametrize(
    "kw, fragment",
    [
        ({"component": "xy"}, "component='xy'"),
        ({"side": "crest"}, "side='crest'"),
        ({"z": [13e-3]}, "z=0.013"),
    ],
)
def test_surface_stress_refusals(kw, fragment) -> None:
    tooth = Tooth3D(Model(), Root.paraboloid(), **COARSE)
    args = {"z": [1e-3], "phi": [0.0], "t": [0.0], "load": Step(1e-6)}
    args.update(kw)
    with pytest.raises(ValueError, match=fragment):
        tooth.surface_stress(**args)


def test_cli_tooth_model_3d(capsys) -> None:
    assert main(["tooth", "--model", "3d", "--elements", "2", "--t", "1h", "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["summary"]["model"] == "3d"
    # the bone wall in 3-D (tests/test_tooth3d_bone.py): softer than the rigid socket
    args = ["tooth", "--model", "3d", "--elements", "2", "--format", "json"]
    assert main([*args, "--outer", "bone", "--E-bone", "1MPa"]) == 0
    bone = json.loads(capsys.readouterr().out)
    assert main(args) == 0
    rigid = json.loads(capsys.readouterr().out)
    key = next(k for k in rigid["summary"] if k.startswith("mobility"))
    assert bone["summary"][key] > 1.5 * rigid["summary"][key]
    assert main(["tooth", "--model", "3d", "--outer", "bone", "--bone-elements", "0"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "bone_elements=0" in err
    assert main(["tooth", "--apex", "closed"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "apex='closed'" in err


@pytest.mark.long  # ~3 s: a fit of four parameters with three starts
def test_tooth_creep_fit_through_the_3d_model() -> None:
    # fit_kernel(kind="tooth-creep") takes a Tooth3D (its with_kernel shares the operator):
    # a crest creep curve made by the 3-D model with the true kernel, fitted from the paper's
    from pdlsym import fit_kernel

    true = Rabotnov(0.5, 200.0, 0.3)
    force = CrownForce(Step(1.0), at=-2e-3)
    t = np.geomspace(1.0, 5 * 3600.0, 40)
    root = Root.paraboloid()
    y = Tooth3D(Model(kernel=true, E0=5e5), root, **COARSE).motion(t, force).displacement(0.0)
    base = Tooth3D(Model(), root, **COARSE)
    r = fit_kernel(t, y * 1e6, kind="tooth-creep", unit="um", tooth=base, force=force, warn=False)
    for k, v in {"gamma": 0.5, "tau": 200.0, "relaxed_ratio": 0.3, "E0": 5e5}.items():
        assert r.params[k] == pytest.approx(v, rel=1e-6), k
