"""The root turning about its long axis (spec ``rotation``, harmonic 0): figure + report.

A step rotation theta held in time: the ligament's moment per unit root height about the axis
relaxes, M(t) = -k theta R(t), with the torsional stiffness k = 4 pi mu b^2 b1^2/(b1^2 - b^2)
(plane strain, any nu) and the relaxation function R(t) of the kernel -- the same R(t) as the
translation's force, since the correspondence principle puts the kernel into every field as
the one factor 1 - K*(p).  Everything is evaluated by the model (no closed form is plotted);
the closed form is quoted next to it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._plotting import new_figure
from ..forces import Force
from ..loads import Step
from ..model import Model
from .claims import HOUR
from .figures import save, write_csv

#: the rotation shown: 0.5 degrees, held
THETA = math.radians(0.5)
#: times at which the report quotes the moment (s)
QUOTED = (HOUR, 5 * HOUR)
#: the held total moment of the creep numbers, N m (10 N mm, spread over the root height)
MOMENT = 10e-3


def torsional_stiffness(model: Model) -> float:
    """4 pi mu b^2 b1^2 / (b1^2 - b^2), N m/m per rad: the closed form of the elastic torsion
    of the annulus (u_phi = A r + B/r), for comparison with the model's value."""
    mu = model.E0 / (2 * (1 + model.nu))
    b, b1 = model.b, model.b1
    return 4 * math.pi * mu * b**2 * b1**2 / (b1**2 - b**2)


def figure_rotation(translation: Model, out: Path) -> tuple[list[Path], dict]:
    """Moment per unit height (N·mm/mm) after a 0.5° step rotation, and its normalised time
    function against that of the translation's force, for the paper's geometry and kernel.

    Returns the paths written and the numbers quoted in the report.
    """
    rot = translation.replace(motion="rotation")
    t = np.concatenate([[0.0], np.geomspace(1.0, 10 * HOUR, 400)])
    M = rot.reaction_moment(t, Step(THETA))  # N m/m = N mm/mm
    F = translation.reaction_force(t, Step(1e-6))
    m_rel, f_rel = M / M[0], F / F[0]
    closed = torsional_stiffness(rot)
    held = Force(Step(MOMENT / rot.h))  # N m/m
    creep_rot = rot.root_displacement(t, held)
    creep_tr = translation.root_displacement(t, Force(Step(1.0 / translation.h)))
    numbers = {
        "k": rot.stiffness,
        "k_closed": closed,
        "k_err": abs(rot.stiffness / closed - 1),
        "M0": float(M[0]),
        "M_quoted": {s: float(rot.reaction_moment(s, Step(THETA))) for s in QUOTED},
        "ratio_err": float(np.max(np.abs(m_rel / f_rel - 1))),
        "creep_err": float(np.max(np.abs(creep_rot / creep_rot[0] - creep_tr / creep_tr[0]))),
        "mobility0": float(rot.mobility(0.0)),  # rad/(N m)
        "theta0": float(creep_rot[0]),
        "theta_5h": float(rot.root_displacement(5 * HOUR, held)),
    }
    fig = new_figure(figsize=(12, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(t / HOUR, -M, color="C0")
    ax1.axhline(closed * THETA, color="grey", lw=0.8, ls=":")
    ax1.set(
        xlabel="time t (h)",
        ylabel="moment per unit root height −M (N·mm/mm)",
        title=f"step rotation θ = {math.degrees(THETA):g}°, held; dotted: k θ at t = 0+",
    )
    ax1.grid(alpha=0.3)
    ax2.plot(t / HOUR, m_rel, color="C0", label="rotation: M(t)/M(0+)")
    ax2.plot(t / HOUR, f_rel, color="C3", ls="--", label="translation: F(t)/F(0+)")
    ax2.set(
        xlabel="time t (h)",
        ylabel="normalised reaction",
        title=f"the same time function: max |ratio − 1| = {numbers['ratio_err']:.1e}",
    )
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle(
        f"Root rotation about its axis (harmonic 0, torsion): b = {rot.b * 1e3:.3f} mm, "
        f"b1 − b = {(rot.b1 - rot.b) * 1e3:.3f} mm, ν = {rot.nu}, E0 = {rot.E0 / 1e3:g} kPa, "
        f"kernel {rot.kernel}"
    )
    paths = save(fig, out, "fig_rotation")
    rows = zip(
        *[list(map(float, c)) for c in (t / HOUR, -M, m_rel, f_rel)],
        strict=True,
    )
    head = ["t_h", "minus_M_Nmm_per_mm", "M_over_M0", "F_over_F0_translation"]
    paths.append(write_csv(out, "fig_rotation", head, rows))
    return paths, numbers


def section(numbers: dict) -> str:
    """The report's section on the root rotation (every number computed by this run)."""
    deg = math.degrees(THETA)
    quoted = ", ".join(
        f"{-v:.4g} N·mm/mm at {s / HOUR:g} h" for s, v in numbers["M_quoted"].items()
    )
    lines = [
        "## Root rotation",
        "",
        'Clinicians also rotate teeth. Spec `rotation` (`Model(motion="rotation")`) is the root '
        "turning by θ(t) about its long axis: harmonic 0 (torsion), u_r = 0, u_φ(b) = b θ, "
        "u = 0 at b1, rederived by the same SymPy pipeline (only σ_rφ is nonzero). "
        f"The torsional stiffness per unit root height is k = {numbers['k']:.6g} N·mm/mm per "
        f"rad; the closed form 4πμ b² b1²/(b1² − b²) gives {numbers['k_closed']:.6g} "
        f"({numbers['k_err']:.1e} relative).",
        "",
        f"After a {deg:g}° step rotation held in time the ligament's moment per unit height is "
        f"{-numbers['M0']:.4g} N·mm/mm at t = 0+ and relaxes to {quoted}. Normalised, it is the "
        "translation's force relaxation: max |(M/M(0+)) / (F/F(0+)) − 1| = "
        f"{numbers['ratio_err']:.1e} over 0 – 10 h (the kernel enters every field as the one "
        "factor 1 − K*(p)). Under a held moment (force control, `pdlsym.Force` of N·m/m) the "
        "root creeps like the translated one (normalised curves differ by at most "
        f"{numbers['creep_err']:.1e}): a total moment of {MOMENT * 1e3:g} N·mm spread over the "
        f"root turns it by {numbers['theta0'] * 1e3:.4g} mrad "
        f"({math.degrees(numbers['theta0']):.3g}°) at t = 0+ and "
        f"{numbers['theta_5h'] * 1e3:.4g} mrad after 5 h (torsional mobility "
        f"{numbers['mobility0']:.4g} mrad/(N·mm) at t = 0+).",
        "",
        "![Root rotation](fig_rotation.png)",
        "",
    ]
    return "\n".join(lines)
