"""Root rotation about its long axis (issue 13, part 2): harmonic 0, torsion.

u_r = 0, u_phi = v(r), v(b) = b theta, v(b1) = 0.  The references are closed forms derived
here by hand (not read from the generated module):

* static torsion field v = b theta (b1^2/r - r) b / (b1^2 - b^2) / b, i.e. per unit b theta
  W_1 = b (b1^2 - r^2) / (r (b1^2 - b^2)), S_rphi / E0 = -b b1^2 / ((1 + nu) r^2 (b1^2 - b^2));
* its moment per unit height per radian 4 pi mu b^2 b1^2 / (b1^2 - b^2) (any nu, plane strain);
* the order-eps field W_2: (1/2 - nu)(v'' + v'/r - v/r^2) = W_1 with zero data, whose
  particular solution is beta r^3/8 + alpha r ln(r)/2 for W_1 = alpha/r + beta r,
  evaluated in mpmath at 40 digits.
"""

from __future__ import annotations

import math
import subprocess

import mpmath as mp
import numpy as np
import pytest

from pdlsym import Force, Model, Prony, Rabotnov, Ramp, Step
from pdlsym.solution import bind

ROT = Model(motion="rotation")
TH = math.radians(0.5)


def torsional_stiffness(m: Model) -> float:
    mu = m.E0 / (2 * (1 + m.nu))
    return 4 * math.pi * mu * m.b**2 * m.b1**2 / (m.b1**2 - m.b**2)


# ------------------------------------------------------------------ binding and validation


def test_rotation_binds_the_rotation_module_by_its_manifest():
    assert ROT.solution.name == "rotation" and ROT.solution.motion == "rotation"
    assert ROT.harmonic == 0 and ROT.motion == "rotation"
    assert Model().motion == "translation" and Model().solution.name == "paper"
    assert ROT.replace(motion="translation").solution.name == "paper"
    assert Model().replace(motion="rotation").solution.name == "rotation"
    assert Model(spec="rotation").motion == "rotation"
    assert bind("rotation").module.MOTION == "rotation"


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"motion": "twist"}, "motion='twist'"),
        ({"motion": "rotation", "spec": "paper"}, "motion='rotation' conflicts"),
        (
            {"motion": "rotation", "boundary": "as-printed"},
            "plane='strain' with boundary='as-printed'",
        ),
        ({"motion": 1}, "motion=1"),
    ],
)
def test_bad_motion_is_a_value_error_naming_it(kwargs, needle):
    with pytest.raises(ValueError, match="^" + needle.replace("(", r"\(")):
        Model(**kwargs)


def test_reaction_of_the_wrong_motion_names_the_motion():
    with pytest.raises(ValueError, match="^motion='rotation'.*reaction_force"):
        ROT.reaction_force(1.0, Step(TH))
    with pytest.raises(ValueError, match="^motion='translation'.*reaction_moment"):
        Model().reaction_moment(1.0, Step(1e-6))


def test_spec_motion_key():
    from pdlsym_derivation.spec import Spec, SpecError

    assert Spec(motion="rotation").harmonic == 0 and Spec().harmonic == 1
    assert "motion" not in Spec().as_dict() and Spec(motion="rotation").as_dict()["motion"]
    for kwargs, key in (
        ({"motion": "spin"}, "motion="),
        ({"motion": "rotation", "harmonic": 1}, "harmonic=1"),
        ({"harmonic": 0}, "harmonic=0"),
        ({"motion": "rotation", "boundary": "as-printed"}, "boundary="),
    ):
        with pytest.raises(SpecError, match="^" + key):
            Spec(**kwargs)
    with pytest.raises(SpecError, match="motion='spin'"):
        Spec.from_dict({"motion": "spin"}, source="x.toml")


# ------------------------------------------------------------------ closed forms


@pytest.mark.parametrize("nu", [-0.5, 0.0, 0.3, 0.45, 0.49, 0.4999])
@pytest.mark.parametrize("ratio", [1.0011, 1.01, 1.083, 1.5, 2.0, 5.0])
def test_moment_over_theta_at_0plus_is_the_closed_form(nu, ratio):
    m = ROT.replace(nu=nu, b1=ROT.b * ratio)
    M0 = m.reaction_moment(0.0, Step(TH))
    k = torsional_stiffness(m)
    assert abs(-M0 / TH / k - 1) <= 1e-12
    assert abs(m.stiffness / k - 1) <= 1e-12


def _w1_w2_reference(r, nu, b, b1):
    """W_1, S_1rphi and W_2 (per unit b theta) in mpmath, from the hand-derived closed form."""
    mp.mp.dps = 40
    r, nu, b, b1 = (mp.mpf(x) for x in (r, nu, b, b1))
    D = b1**2 - b**2
    alpha, beta = b * b1**2 / D, -b / D
    w1 = alpha / r + beta * r
    s1 = -b * b1**2 / ((1 + nu) * r**2 * D)

    def part(x):
        return beta * x**3 / 8 + alpha * x * mp.log(x) / 2

    # C r + D'/r cancels the particular part at b and b1
    A = mp.matrix([[b, 1 / b], [b1, 1 / b1]])
    c = mp.lu_solve(A, mp.matrix([-part(b), -part(b1)]))
    w2 = (part(r) + c[0] * r + c[1] / r) / (mp.mpf(1) / 2 - nu)
    return float(w1), float(s1), float(w2)


@pytest.mark.parametrize("nu", [0.3, 0.49, 0.4999])
@pytest.mark.parametrize("ratio", [1.001, 1.083, 2.0, 5.0])
def test_generated_fields_against_mpmath_closed_form(nu, ratio):
    mod = bind("rotation").module
    b = 0.2
    b1 = b * ratio
    r = np.linspace(b, b1, 9)
    W, S = mod.fields(r, nu, b, b1)
    W0, S0 = mod.order0_fields(r, nu, b, b1)
    ref = np.array([_w1_w2_reference(x, nu, b, b1) for x in r])
    # normwise over r: the fields vanish at b1
    assert np.max(np.abs(W[0, 1] - ref[:, 0])) <= 1e-13 * np.max(np.abs(ref[:, 0]))
    assert np.max(np.abs(W0[1] - ref[:, 0])) <= 1e-13 * np.max(np.abs(ref[:, 0]))
    assert np.max(np.abs(S[0, 2] - ref[:, 1])) <= 1e-13 * np.max(np.abs(ref[:, 1]))
    assert np.max(np.abs(W[1, 1] - ref[:, 2])) <= 1e-12 * np.max(np.abs(ref[:, 2]))
    # the radial part and every other stress vanish: the root only turns
    assert np.max(np.abs(W[:, 0])) <= 1e-15 * np.max(np.abs(ref[:, 0]))
    assert np.max(np.abs(S[:, [0, 1, 3]])) <= 1e-15 * np.max(np.abs(ref[:, 1]))


def test_displacement_is_the_rigid_rotation_at_the_root_and_zero_at_the_wall():
    d = ROT.replace(orders=1).displacement([ROT.b, ROT.b1], [0.0, 1.0], [[0.0], [3600.0]], Step(TH))
    assert np.allclose(d.uphi[..., 0], ROT.b * TH, rtol=1e-14, atol=0)
    assert np.max(np.abs(d.uphi[..., 1])) <= 1e-14 * ROT.b * TH
    assert np.max(np.abs(d.ur)) <= 1e-14 * ROT.b * TH
    assert ROT.root_displacement(5.0, Step(TH)) == TH


# ------------------------------------------------------------------ the same time function


@pytest.mark.parametrize(
    "kernel",
    [Rabotnov(), Rabotnov(gamma=0.6, tau=60.0, relaxed_ratio=0.2), Prony((0.5, 0.3), (10.0, 1e3))],
)
@pytest.mark.parametrize("load", [Step(1.0), Ramp(1.0, 600.0)])
def test_moment_relaxes_with_the_translations_time_function(kernel, load):
    t = np.concatenate([[0.0], np.geomspace(1.0, 10 * 3600, 40)])
    if isinstance(load, Ramp):
        t = t[1:]
    rot = ROT.replace(kernel=kernel)
    tr = Model(kernel=kernel)
    M = rot.reaction_moment(t, load * TH)
    F = tr.reaction_force(t, load * 1e-6)
    ratio = (M / (-rot.stiffness * TH)) / (F / (-tr.stiffness * 1e-6))
    assert np.max(np.abs(ratio - 1)) <= 1e-12
    srp = rot.stress(rot.b, 0.0, t, load * TH).rp
    assert np.max(np.abs(2 * math.pi * rot.b**2 * srp / M - 1)) <= 1e-13


def test_force_controlled_rotation_creeps_like_the_translation():
    g, tau = 0.3, 550.0
    t = np.concatenate([[0.0], np.geomspace(1.0, 10 * 3600, 30)])
    M = 1.0 / ROT.h  # 1 N m about the axis spread over the root, N m/m
    theta = ROT.root_displacement(t, Force(Step(M)))
    u0 = Model().root_displacement(t, Force(Step(1.0 / ROT.h)))
    closed = 1 + (t / tau) ** g / math.gamma(1 + g)
    assert abs(theta[0] * ROT.stiffness / M - 1) <= 1e-12
    assert np.max(np.abs(theta / theta[0] - closed)) <= 1e-10 * np.max(closed)
    assert np.max(np.abs(theta / theta[0] - u0 / u0[0])) <= 1e-12 * np.max(closed)
    # equilibrium: the ligament's moment balances the applied one (order 0)
    react = ROT.replace(orders=1).reaction_moment(t, Force(Step(M)))
    assert np.max(np.abs(react / M + 1)) <= 1e-10
    mob = ROT.mobility(t)  # rad/(N m)
    assert np.allclose(mob, theta, rtol=1e-13, atol=0)


# ------------------------------------------------------------------ command line


@pytest.fixture
def _cli(capsys):
    """``pdlsym stress ARGS`` in-process: (returncode, stdout, stderr)."""
    from pdlsym.cli import main

    def run(*args):
        rc = main(["stress", *args])
        out = capsys.readouterr()
        return subprocess.CompletedProcess(args, rc, out.out, out.err)

    return run


def test_cli_rotation_stress_is_the_models(_cli):
    res = _cli("--motion", "rotation", "--load", "step:0.5deg", "--t", "0,1h", "--r", "inner")
    assert res.returncode == 0, res.stderr
    rows = [line.split(",") for line in res.stdout.splitlines()]
    col = rows[0].index("sigma_rphi_Pa")
    got = [float(r[col]) for r in rows[1:]]
    want = ROT.stress(ROT.b, 0.0, [0.0, 3600.0], Step(TH)).rp
    assert np.allclose(got, want, rtol=1e-15, atol=0)
    m = _cli("--motion", "rotation", "--load", "step:8.726646259971648mrad", "--t", "0")
    assert m.returncode == 0, m.stderr
    assert abs(float(m.stdout.splitlines()[1].split(",")[col]) / got[0] - 1) <= 1e-15


def test_cli_rotation_moment_load(_cli):
    res = _cli("--motion", "rotation", "--load", "force:1Nmm/mm", "--t", "0", "--r", "inner")
    assert res.returncode == 0, res.stderr
    srp = float(res.stdout.splitlines()[1].split(",")[5])
    # the ligament carries the applied moment: 2 pi b^2 sigma_rphi = -M
    assert abs(2 * math.pi * ROT.b**2 * srp / 1.0 + 1) <= 1e-10


@pytest.mark.parametrize(
    "args, needle",
    [
        (("--motion", "twist", "--load", "step:1deg"), "motion='twist'"),
        (("--motion", "rotation", "--load", "step:1um"), "load amplitude='1um'"),
        (("--motion", "rotation", "--load", "force:1N/mm"), "force='1N/mm'"),
        (
            (
                "--motion",
                "rotation",
            ),
            "load is needed",
        ),
    ],
)
def test_cli_rotation_errors_are_one_line_exit_2(_cli, args, needle):
    res = _cli(*args)
    assert res.returncode == 2 and res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], res.stderr


@pytest.mark.slow  # draws and saves the figure (PNG and SVG)
def test_report_section_numbers_and_csv_are_the_models(tmp_path):
    pytest.importorskip("matplotlib")
    from pdlsym.report import rotation

    paths, numbers = rotation.figure_rotation(Model(), tmp_path)
    assert {p.name for p in paths} == {"fig_rotation.png", "fig_rotation.svg", "fig_rotation.csv"}
    assert numbers["k_err"] <= 1e-12 and numbers["ratio_err"] <= 1e-12
    rows = np.loadtxt(tmp_path / "fig_rotation.csv", delimiter=",", skiprows=1)
    k = torsional_stiffness(ROT)
    # the CSV keeps 10 significant digits
    assert abs(rows[0, 1] / (k * rotation.THETA) - 1) <= 1e-9  # -M(0+) = k theta
    assert np.max(np.abs(rows[:, 2] / rows[:, 3] - 1)) <= 1e-9
    text = rotation.section(numbers)
    assert text.startswith("## Root rotation") and f"{numbers['k']:.6g}" in text
