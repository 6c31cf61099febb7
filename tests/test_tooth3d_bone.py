"""Tooth3D with a compliant bone wall (``Model(outer="bone", E_bone=, nu_bone=, b2=)``): an
elastic bone layer b1 <= r <= b1 + (b2 - b1) bonded to the viscoelastic ligament, clamped
outside, against the independent 3-D reference (tests/independent/tooth3d.py, nothing of
pdlsym: the bone as its own scikit-fem mesh and mixed system glued at the socket wall).

* The reference's closed-form two-layer plane-strain annulus against the one-layer annulus
  (one material, and a rigid bone), the reference's sliding-ends cylinder with bone and the
  model's against it (there the 3-D layer is plane strain).
* E_bone -> huge recovers the rigid socket (model).
* Model against reference: force, crest mobility <= 0.5 %, centre of resistance <= 0.002 L,
  sigma_rr on the root versus depth <= 1 % (1 mm from the corners) over nu in {0.3, 0.45,
  0.49, 0.499, 0.4999} x E_bone/E0 in {1, 1e3, 1e6} x two ligament thicknesses x paraboloid
  and cone (``long``), one case fast.
* In time, one kernel: the bone is elastic, so the correspondence principle does not hold
  for the whole tooth; the model against the reference's complex-moduli solve inverted on
  the Talbot contour of tests/test_tooth3d_shear_only_time.py at three times.
"""

from __future__ import annotations

import numpy as np
import pytest

from pdlsym import Elastic, Model, Rabotnov, Root, Step
from pdlsym.tooth3d import Tooth3D

pytest.importorskip("skfem")
from independent import tooth3d as ref  # noqa: E402
from test_tooth3d_shear_only_time import M_TALBOT, TIMES, g_shear, talbot  # noqa: E402

E0 = 680e3
NU_BONE = 0.3
BONE = 2e-3  # b2 - b1, the Model's default
RATIOS = (1.0, 1e3, 1e6)  # E_bone / E0
R_CYL, L_CYL, DELTA = 3e-3, 4e-3, 0.229e-3


def _model(nu: float, ratio: float, kernel=None, **kw) -> Model:
    return Model(
        E0=E0, nu=nu, kernel=Elastic() if kernel is None else kernel, outer="bone",
        E_bone=ratio * E0, nu_bone=NU_BONE, **kw,
    )  # fmt: skip


def _root(shape: str, delta: float) -> Root:
    if shape == "paraboloid":
        return Root.paraboloid(thickness=delta)
    return Root.cone(3.9e-3, 13e-3, delta, apex_radius=1.0e-3)


# ---------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("nu", [0.3, 0.45, 0.4999])
def test_two_layer_annulus_closed_form_reduces_to_one_layer(nu) -> None:
    b, b1, b2 = 3e-3, 3.229e-3, 5.229e-3
    # one material in both layers: the one-layer annulus b..b2; a rigid bone: b..b1
    same = ref.annulus_force_bonded(E0, nu, b, b1, E0, nu, b2)
    assert abs(same / ref.annulus_force_closed(E0, nu, b, b2) - 1.0) <= 1e-10
    rigid = ref.annulus_force_bonded(E0, nu, b, b1, 1e13 * E0, NU_BONE, b2)
    assert abs(rigid / ref.annulus_force_closed(E0, nu, b, b1) - 1.0) <= 1e-7
    # and the bone matters at a soft bone: the force falls well below the rigid socket's
    soft = ref.annulus_force_bonded(E0, nu, b, b1, E0, NU_BONE, b2)
    assert soft < 0.5 * rigid


def _cylinder_k(nu: float, ratio: float) -> float:
    k = ref.annulus_force_bonded(
        E0, nu, R_CYL, R_CYL + DELTA, ratio * E0, NU_BONE, R_CYL + DELTA + BONE
    )
    return k * L_CYL


def _model_cylinder(nu: float, ratio: float) -> float:
    m = _model(nu, ratio, b=R_CYL, b1=R_CYL + DELTA, b2=R_CYL + DELTA + BONE)
    tooth = Tooth3D(m, Root.cylinder(R_CYL, L_CYL, DELTA), crest="sliding", end="sliding")
    return float(tooth.stiffness(0.0)[0, 0])


def test_sliding_cylinder_with_bone_is_the_two_layer_annulus() -> None:
    nu, ratio = 0.49, 1.0
    assert abs(_model_cylinder(nu, ratio) / _cylinder_k(nu, ratio) - 1.0) <= 5e-5


@pytest.mark.long
@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_sliding_cylinder_with_bone_map(nu, ratio) -> None:
    # the model (measured <= 1.1e-5) and the reference (<= 2.5e-6) against the closed form
    k = _cylinder_k(nu, ratio)
    assert abs(_model_cylinder(nu, ratio) / k - 1.0) <= 5e-5
    lay = ref.layer("cylinder", R_CYL, L_CYL, DELTA, level=0)
    bone = ref.Bone(ref.bone_layer(lay, BONE), ratio * E0, NU_BONE)
    out = ref.tooth(lay, E0, nu, crest="sliding", end="sliding", bone=bone)
    assert abs(out["K"][0, 0] / k - 1.0) <= 1e-5


@pytest.mark.long
@pytest.mark.parametrize("apex", ["cut", "closed"])
def test_stiff_bone_is_the_rigid_socket(apex) -> None:
    root = Root.paraboloid()
    rigid = Tooth3D(Model(E0=E0, nu=0.49, kernel=Elastic()), root, apex=apex)
    stiff = Tooth3D(_model(0.49, 1e12), root, apex=apex)
    K, K0 = stiff.stiffness(0.0), rigid.stiffness(0.0)
    assert np.max(np.abs(K / K0 - 1.0)) <= 1e-6
    # and a soft bone is measurably softer (the test can fail)
    soft = Tooth3D(_model(0.49, 1e3), root, apex=apex).stiffness(0.0)
    assert soft[0, 0] < (1.0 - 1e-2) * K0[0, 0]


# ---------------------------------------------------------------------------- vs reference


def _compare(shape: str, delta: float, nu: float, ratio: float, apex: str = "cut"):
    root = _root(shape, delta)
    if apex == "closed":
        lay = ref.paraboloid_layer(root.crest_radius, root.length, delta, across=8, h=delta / 2)
    else:
        lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
    bone = ref.Bone(ref.bone_layer(lay, BONE), ratio * E0, NU_BONE)
    out = ref.tooth(lay, E0, nu, bone=bone)
    tooth = Tooth3D(_model(nu, ratio), root, apex=apex)
    K = tooth.stiffness(0.0)
    z = np.linspace(1e-3, (root.length if apex == "closed" else root.end) - 1e-3, 9)
    s_ref = out["solution"].root_stress("translation", z)["rr"]
    s = tooth.surface_stress(z, [0.0], [0.0], Step(1.0))[:, 0, 0]
    return {
        "force": abs(K[0, 0] / out["K"][0, 0] - 1.0),
        "mobility": abs(tooth.mobility(0.0) / out["mobility"] - 1.0),
        "cr": abs(tooth.centre_of_resistance() - out["cr"]) / root.length,
        "stress": float(np.max(np.abs(s / s_ref - 1.0))),
    }


def _check(err) -> None:
    assert err["force"] <= 5e-3, err
    assert err["mobility"] <= 5e-3, err
    assert err["cr"] <= 2e-3, err
    assert err["stress"] <= 1e-2, err


def test_free_cylinder_with_bone_against_the_reference() -> None:
    # the cheap representative (0.6 s CPU): a cylinder with a free crest and a free end
    # (measured: force 8.4e-4, crest mobility 1.7e-3); the paraboloid and cone are the map's
    nu, ratio = 0.49, 1e3
    lay = ref.slice_layer(lambda z: R_CYL + 0 * z, lambda z: DELTA + 0 * z, L_CYL, across=4)
    out = ref.tooth(lay, E0, nu, bone=ref.Bone(ref.bone_layer(lay, BONE), ratio * E0, NU_BONE))
    tooth = Tooth3D(_model(nu, ratio), Root.cylinder(R_CYL, L_CYL, DELTA))
    assert abs(tooth.stiffness(0.0)[0, 0] / out["K"][0, 0] - 1.0) <= 5e-3
    assert abs(tooth.mobility(0.0) / out["mobility"] - 1.0) <= 5e-3


@pytest.mark.long
@pytest.mark.parametrize("shape", ["paraboloid", "cone"])
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_bone_map_against_the_reference(shape, delta, ratio, nu) -> None:
    _check(_compare(shape, delta, nu, ratio))


@pytest.mark.long
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("nu", [0.3, 0.49, 0.4999])
def test_closed_apex_with_bone_against_the_reference(delta, ratio, nu) -> None:
    _check(_compare("paraboloid", delta, nu, ratio, apex="closed"))


@pytest.mark.long
@pytest.mark.parametrize("apex", ["cut", "closed"])
@pytest.mark.parametrize("ratio", [1.0, 1e3])
@pytest.mark.parametrize("nu", [0.3, 0.4999])
def test_intrusion_and_torsion_with_bone_against_the_reference(nu, ratio, apex) -> None:
    # harmonic 0 with the bone (measured <= 9.1e-4 intrusion, 1.4e-5 torsion)
    root = Root.paraboloid()
    d = root.thickness
    if apex == "closed":
        lay = ref.paraboloid_layer(root.crest_radius, root.length, d, across=8, h=d / 2)
    else:
        lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
    bone = ref.Bone(ref.bone_layer(lay, BONE), ratio * E0, NU_BONE)
    out = ref.tooth(lay, E0, nu, axial=True, bone=bone)
    K4 = Tooth3D(_model(nu, ratio), root, apex=apex).rigid_stiffness(0.0)
    assert abs(K4[2, 2] / out["axial"] - 1.0) <= 5e-3
    assert abs(K4[3, 3] / out["torsion"] - 1.0) <= 5e-3


# ---------------------------------------------------------------------------- in time

GAMMA, TAU = 0.3, 550.0


def _time_errors(
    nu: float, ratio: float, shape: str = "paraboloid", delta: float = 0.229e-3,
    shear_only: bool = False,
):  # fmt: skip
    """Relative errors of the crest creep under a held 1 N and of the force holding a step
    translation, and the centre of resistance's error in L, at TIMES: the one-kernel model
    against the reference at mu0 g(p), K0 g(p) with the elastic bone (``shear_only``: an
    elastic bulk modulus, K0)."""
    root = _root(shape, delta)
    bulk = Elastic() if shear_only else None
    kernel = Rabotnov(gamma=GAMMA, tau=TAU)
    tooth = Tooth3D(_model(nu, ratio, kernel=kernel, bulk_kernel=bulk), root)
    mob, force = tooth.mobility(0.0, t=TIMES), tooth.force(TIMES, Step(1.0))
    cr = np.array([tooth.centre_of_resistance(t) for t in TIMES])
    mu0, K0 = E0 / (2 * (1 + nu)), E0 / (3 * (1 - 2 * nu))
    lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
    bone = ref.Bone(ref.bone_layer(lay, BONE), ratio * E0, NU_BONE)
    nodes = [talbot(t) for t in TIMES]
    p = np.concatenate([n[0] for n in nodes])
    g = g_shear(p, GAMMA, TAU)
    Kp = ref.laplace_tooth(lay, mu0 * g, K0 * (1.0 if shear_only else g), bone=bone)
    Kp = Kp.reshape(TIMES.size, M_TALBOT, 2, 2)
    e = np.array([1.0, 0.0])
    mob_ref, force_ref, cr_ref = [], [], []
    for (pk, w), K in zip(nodes, Kp, strict=True):
        u = np.linalg.solve(K, np.broadcast_to(e, (M_TALBOT, 2))[..., None])[:, 0, 0]
        mob_ref.append(float(np.real(w @ (u / pk))))
        Kt = np.real(np.einsum("k,kij->ij", w, K / pk[:, None, None]))
        force_ref.append(Kt[0, 0])
        cr_ref.append(Kt[0, 1] / Kt[0, 0])
    return (
        np.abs(mob / np.array(mob_ref) - 1.0),
        np.abs(force / np.array(force_ref) - 1.0),
        np.abs(cr - np.array(cr_ref)) / root.length,
        force,
        tooth,
    )


@pytest.mark.long
@pytest.mark.parametrize("ratio", [1.0, 1e3])
@pytest.mark.parametrize("nu", [0.3, 0.49, 0.4999])
def test_one_kernel_with_bone_in_time_against_the_reference(nu, ratio) -> None:
    err_mob, err_force, err_cr, force, tooth = _time_errors(nu, ratio)
    assert np.all(err_mob <= 5e-3), err_mob
    assert np.all(err_force <= 5e-3), err_force
    assert np.all(err_cr <= 2e-3), err_cr
    if ratio == 1.0:  # the elastic bone breaks the correspondence: F(t)/F(0+) is not R(t)
        kern = tooth.model.kernel
        R = np.array([float(kern.relaxation(t)) for t in TIMES]) / kern.initial
        shortcut = float(tooth.force(0.0, Step(1.0))) * R
        assert np.all(np.abs(force / shortcut - 1.0) >= 1e-2)


@pytest.mark.long
@pytest.mark.parametrize("ratio", [1.0, 1e3])
@pytest.mark.parametrize("nu", [0.3, 0.49, 0.4999])
def test_shear_only_with_bone_in_time_against_the_reference(nu, ratio) -> None:
    err_mob, err_force, err_cr, _, _ = _time_errors(nu, ratio, shear_only=True)
    assert np.all(err_mob <= 5e-3), err_mob
    assert np.all(err_force <= 5e-3), err_force
    assert np.all(err_cr <= 2e-3), err_cr


def test_reduced_interface_basis_is_the_exact_solve(monkeypatch) -> None:
    # separate kernels at many nodes go through the certified reduced basis of the interface;
    # against the dense solve at every node (the same plan) of force and crest creep
    import pdlsym.tooth3d as t3

    m = _model(0.49, 1.0, kernel=Rabotnov(gamma=GAMMA, tau=TAU), bulk_kernel=Elastic())
    tooth = Tooth3D(m, Root.cylinder(R_CYL, L_CYL, DELTA), thickness=1, refine=0.5)
    T = np.array([60.0, 36000.0])  # 80 nodes: above _RB_MIN
    F, u = tooth.force(T, Step(1.0)), tooth.mobility(0.0, t=T)
    assert tooth._ops["lateral"]._basis is not None
    monkeypatch.setattr(t3, "_RB_MIN", 10**9)
    assert np.max(np.abs(F / tooth.force(T, Step(1.0)) - 1.0)) <= 1e-9
    assert np.max(np.abs(u / tooth.mobility(0.0, t=T) - 1.0)) <= 1e-9


def test_separate_kernels_path_is_the_one_kernel_spectral_form() -> None:
    # the per-node interface solve (bulk_kernel given) against the pencil's modes (one kernel)
    # with the same kernel twice, at complex points of the frequency axis
    k = Rabotnov(gamma=GAMMA, tau=TAU)
    root = Root.cylinder(R_CYL, L_CYL, DELTA)
    one = Tooth3D(_model(0.49, 10.0, kernel=k), root, thickness=1, refine=0.5)
    two = Tooth3D(_model(0.49, 10.0, kernel=k, bulk_kernel=k), root, thickness=1, refine=0.5)
    two._ops = one._ops  # the same operators: only the solve path differs
    w = np.array([1e-4, 1e-2, 1.0])
    K1, K2 = one.complex_stiffness(w), two.complex_stiffness(w)
    assert np.max(np.abs(K2 - K1)) <= 1e-9 * np.max(np.abs(K1))


@pytest.mark.long  # ~10 s: a fit of four parameters
def test_tooth_creep_fit_through_the_3d_model_with_bone() -> None:
    # the bone does not scale with E0: the fit evaluates the 3-D tooth at each E0 (a crest
    # creep curve made with the true kernel is fitted back from the paper's)
    from pdlsym import CrownForce, fit_kernel

    true = Rabotnov(0.5, 200.0, 0.3)
    force = CrownForce(Step(1.0), at=-2e-3)
    t = np.geomspace(1.0, 5 * 3600.0, 40)
    root, coarse = Root.paraboloid(), {"thickness": 2, "refine": 0.5}
    m = Model(kernel=true, E0=5e5, outer="bone", E_bone=5e6)
    y = Tooth3D(m, root, **coarse).motion(t, force).displacement(0.0)
    base = Tooth3D(Model(outer="bone", E_bone=5e6), root, **coarse)
    r = fit_kernel(t, y * 1e6, kind="tooth-creep", unit="um", tooth=base, force=force, warn=False)
    for k, v in {"gamma": 0.5, "tau": 200.0, "relaxed_ratio": 0.3, "E0": 5e5}.items():
        assert r.params[k] == pytest.approx(v, rel=1e-6), k


@pytest.mark.long  # ~9 s (loaded): a fit of four parameters, columns rebuilt per E0
def test_tooth_creep_fit_through_the_slices_with_bone() -> None:
    # the slice stack with a bone wall is evaluated at each E0 as well (its columns rebuilt):
    # its own creep curve at the true kernel and modulus is fitted back from the paper's
    from pdlsym import CrownForce, Tooth, fit_kernel

    true = Rabotnov(0.5, 200.0, 0.3)
    force = CrownForce(Step(1.0), at=-2e-3)
    t = np.geomspace(1.0, 5 * 3600.0, 30)
    root = Root.paraboloid()
    y = Tooth(Model(kernel=true, E0=5e5, outer="bone", E_bone=5e6), root, nodes=8)
    y = y.motion(t, force).displacement(0.0)
    base = Tooth(Model(outer="bone", E_bone=5e6), root, nodes=8)
    r = fit_kernel(t, y * 1e6, kind="tooth-creep", unit="um", tooth=base, force=force, warn=False)
    for k, v in {"gamma": 0.5, "tau": 200.0, "relaxed_ratio": 0.3, "E0": 5e5}.items():
        assert r.params[k] == pytest.approx(v, rel=1e-6), k


def test_bone_elements_is_validated() -> None:
    for bad, frag in ((0, "bone_elements=0"), (2.5, "bone_elements=2.5"), (True, "True")):
        with pytest.raises(ValueError, match=frag):
            Tooth3D(_model(0.49, 1e3), Root.paraboloid(), bone_elements=bad)
