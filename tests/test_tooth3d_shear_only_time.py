"""The shear-only tooth in time: Tooth3D with a relaxing shear modulus and an elastic bulk
modulus (``Model(kernel=Rabotnov(...), bulk_kernel=Elastic())``, the engine's coupled
transfer) against the independent 3-D reference (tests/independent/tooth3d.py, nothing of
pdlsym) solved with complex moduli mu0 g_s(p), K0 on a fixed Talbot contour written here, at
three times spanning the kernel's relaxation (10 s, 1 h, 10 h): the creep of the crest under
a held 1 N crest force (the mobility) and the force holding a bodily translation within
0.5 %, the centre of resistance within 0.002 L: nu = 0.49 on the paraboloid (fast), and
(long) the map nu in {0.3, 0.45, 0.49, 0.499, 0.4999}, two ligament thicknesses and two root
shapes.

The Talbot inversion is checked on its own against closed forms and mpmath over the
kernel's range (gamma from 0.1 to 1, t/tau over six decades)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pdlsym import Elastic, Model, Rabotnov, Root, Step
from pdlsym.tooth3d import Tooth3D

pytest.importorskip("skfem")
from independent import tooth3d as ref  # noqa: E402

E0 = 680e3
GAMMA, TAU = 0.3, 550.0
TIMES = np.array([10.0, 3600.0, 36000.0])
#: Talbot nodes per time: the contour's error is about 10^(-0.6 M) (Abate & Valko 2004)
M_TALBOT = 12


def g_shear(p, gamma=GAMMA, tau=TAU):
    """1 - K*(p) of the Rabotnov kernel with relaxed ratio 0: (tau p)^gamma / (1 + (tau p)^gamma)."""
    x = (tau * np.asarray(p, complex)) ** gamma
    return x / (1.0 + x)


def talbot(t: float, M: int = M_TALBOT):
    """Nodes p (M,) and weights w (M,) of the fixed Talbot contour, f(t) = Re sum w F(p)
    (Abate & Valko, Int. J. Numer. Meth. Eng. 60 (2004) 979, eq. (23)): r = 2M/(5t),
    p(theta) = r theta (cot theta + i), theta_k = k pi / M."""
    r = 2.0 * M / (5.0 * t)
    th = np.pi * np.arange(1, M) / M
    cot = 1.0 / np.tan(th)
    p = np.concatenate([[r + 0j], r * th * (cot + 1j)])
    sigma = th + (th * cot - 1.0) * cot
    w = np.concatenate([[0.5 * np.exp(r * t)], np.exp(t * p[1:]) * (1.0 + 1j * sigma)]) * r / M
    return p, w


def invert(F, t: float, M: int = M_TALBOT) -> float:
    p, w = talbot(t, M)
    return float(np.real(w @ F(p)))


def test_talbot_against_closed_forms_and_mpmath() -> None:
    # creep compliance of the kernel: L^-1[1/(p g)] = 1 + (t/tau)^gamma / Gamma(1 + gamma);
    # relaxation L^-1[g/p] = E_gamma(-(t/tau)^gamma) (mpmath's Talbot at 20 digits; R <= 1,
    # so its absolute error: e^(-t/tau) at gamma = 1 is below any relative reach)
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 20
    worst_creep = worst_relax = 0.0
    for gamma in (0.1, 0.3, 0.6, 1.0):
        for s in np.logspace(-3, 3, 7):
            t = s * TAU
            J = invert(lambda p, g=gamma: 1.0 / (p * g_shear(p, g)), t)
            exact = 1.0 + (t / TAU) ** gamma / math.gamma(1.0 + gamma)
            worst_creep = max(worst_creep, abs(J / exact - 1.0))
            R = invert(lambda p, g=gamma: g_shear(p, g) / p, t)
            Fm = lambda p, g=gamma: (TAU * p) ** g / (p * (1 + (TAU * p) ** g))  # noqa: E731
            Rm = float(mpmath.invertlaplace(Fm, t, method="talbot"))
            worst_relax = max(worst_relax, abs(R - Rm))  # R(0+) = 1: absolute
    assert worst_creep <= 1e-6
    assert worst_relax <= 1e-6


def _root(shape: str, delta: float) -> Root:
    if shape == "paraboloid":
        return Root.paraboloid(thickness=delta)
    return Root.cone(3.9e-3, 13e-3, delta, apex_radius=1.0e-3)


def _depths(root: Root) -> np.ndarray:
    """Root-stress depths: 1 mm from the crest and from the cut end (the corners)."""
    return np.linspace(1e-3, root.end - 1e-3, 9)


def _reference(nu: float, root: Root, stress: bool = False):
    """At TIMES: the crest mobility (m/N) under a held 1 N, the force (N per m) holding a
    bodily translation and the centre of resistance (m) under step motions, from the
    reference's Laplace-domain stiffness K*(p) at complex moduli mu0 g_s(p), K0; with
    ``stress`` also sigma_rr (Pa per m) on the root at :func:`_depths` under the step
    translation, (len(z), len(TIMES))."""
    mu0, K0 = E0 / (2 * (1 + nu)), E0 / (3 * (1 - 2 * nu))
    lay = ref.slice_layer(root.radius, root.width, root.end, across=4)
    nodes = [talbot(t) for t in TIMES]
    p = np.concatenate([n[0] for n in nodes])
    Kp = ref.laplace_tooth(lay, mu0 * g_shear(p), K0, stress_z=_depths(root) if stress else None)
    if stress:
        Kp, Sp = Kp
        Sp = Sp.reshape(TIMES.size, M_TALBOT, -1)
        sig = np.array(
            [np.real(w @ (S / pk[:, None])) for (pk, w), S in zip(nodes, Sp, strict=True)]
        ).T
    Kp = Kp.reshape(TIMES.size, M_TALBOT, 2, 2)
    e = np.array([1.0, 0.0])  # the force at the crest (z = 0 = z_ref): no couple
    mobility, force, cr = [], [], []
    for (pk, w), K in zip(nodes, Kp, strict=True):
        u = np.linalg.solve(K, np.broadcast_to(e, (M_TALBOT, 2))[..., None])[:, 0, 0]  # K*^-1 e
        mobility.append(float(np.real(w @ (u / pk))))
        Kt = np.real(np.einsum("k,kij->ij", w, K / pk[:, None, None]))  # K(t) of step motions
        force.append(Kt[0, 0])
        cr.append(Kt[0, 1] / Kt[0, 0])
    if stress:
        return np.array(mobility), np.array(force), np.array(cr), sig
    return np.array(mobility), np.array(force), np.array(cr)


def _errors(nu: float, shape: str = "paraboloid", delta: float = 0.229e-3, one_kernel=False):
    """Relative errors of the mobility and the force, and the centre of resistance's error
    in units of L, at TIMES (``one_kernel``: the model without the elastic bulk kernel, for contrast)."""
    root = _root(shape, delta)
    model = Model(
        E0=E0,
        nu=nu,
        kernel=Rabotnov(gamma=GAMMA, tau=TAU),
        bulk_kernel=None if one_kernel else Elastic(),
    )
    tooth = Tooth3D(model, root)
    mob, force = tooth.mobility(0.0, t=TIMES), tooth.force(TIMES, Step(1.0))
    cr = np.array([tooth.centre_of_resistance(t) for t in TIMES])
    mob_ref, force_ref, cr_ref = _reference(nu, root)
    return (
        np.abs(mob / mob_ref - 1.0),
        np.abs(force / force_ref - 1.0),
        np.abs(cr - cr_ref) / root.length,
    )


def _check(errors) -> None:
    err_mobility, err_force, err_cr = errors
    assert np.all(err_mobility <= 5e-3), err_mobility
    assert np.all(err_force <= 5e-3), err_force
    assert np.all(err_cr <= 2e-3), err_cr


def test_shear_only_creep_and_relaxation_against_the_reference() -> None:
    _check(_errors(0.49))


def _stress_error(nu: float, shape: str = "paraboloid", delta: float = 0.229e-3) -> float:
    """Worst relative error of sigma_rr on the root (1 mm from the corners) under a held
    translation at TIMES, the shear-only model against the reference."""
    root = _root(shape, delta)
    model = Model(E0=E0, nu=nu, kernel=Rabotnov(gamma=GAMMA, tau=TAU), bulk_kernel=Elastic())
    z = _depths(root)
    s = Tooth3D(model, root).surface_stress(z, [0.0], TIMES, Step(1.0))[:, 0, :]
    s_ref = _reference(nu, root, stress=True)[3]
    return float(np.max(np.abs(s / s_ref - 1.0)))


@pytest.mark.long
@pytest.mark.parametrize("shape", ["paraboloid", "cone"])
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_shear_only_root_stress_in_time(shape, delta, nu) -> None:
    # sigma_rr versus depth at 10 s, 1 h, 10 h under a held translation: <= 1 % outside the
    # crest and end corners (the t = 0+ target)
    assert _stress_error(nu, shape, delta) <= 1e-2


@pytest.mark.long
def test_one_kernel_model_is_not_the_shear_only_reference() -> None:
    # the comparison resolves the separate kernels: the one-kernel model (the correspondence
    # shortcut, nu fixed in time) misses the shear-only reference by far more than 0.5 %
    err_mobility, err_force, _ = _errors(0.49, one_kernel=True)
    assert np.all(err_mobility >= 0.1) and np.all(err_force >= 0.1)


@pytest.mark.long
@pytest.mark.parametrize("shape", ["paraboloid", "cone"])
@pytest.mark.parametrize("delta", [0.229e-3, 0.4e-3])
@pytest.mark.parametrize("nu", [0.3, 0.45, 0.49, 0.499, 0.4999])
def test_shear_only_in_time_map(shape, delta, nu) -> None:
    if (shape, delta, nu) == ("paraboloid", 0.229e-3, 0.49):
        pytest.skip("the fast test's case")
    _check(_errors(nu, shape, delta))


def test_complex_reference_at_real_moduli_is_the_elastic_reference() -> None:
    # the split assembly recombined at real moduli reproduces the reference's own solve (a
    # coarse mesh: the identity is mesh-independent)
    root = Root.paraboloid(thickness=0.229e-3)
    lay = ref.slice_layer(root.radius, root.width, root.end, across=2, h=2e-3)
    E, nu = 300e3, 0.499
    lam, mu = ref.lame(E, nu)
    K = ref.laplace_tooth(lay, mu, lam + 2 * mu / 3)[0]
    K_ref = ref.tooth(lay, E, nu)["K"]
    assert np.max(np.abs(K.imag)) == 0.0
    assert np.max(np.abs(K.real / K_ref - 1.0)) <= 1e-9
