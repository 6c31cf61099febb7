"""Creep of the tooth under a held force (force control, :mod:`pdlsym.forces`): figure + report.

The experiment modelled is that of Jonsdottir, Giesen & Maltha (Eur J Orthod 28, 2006):
forces of 0.5, 1 and 3 N held for 5 h.  The plane model needs a force per unit root height;
the total force F is taken as spread uniformly over the root height h (F/h in N/m), so the
mobility is u0/F = J(t)/(h k_el).  The paper's own relation (1 N <-> u0/h = 18.15e-6 at
t = 0+) is quoted next to it, not used.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import published
from .._plotting import series_style, target
from ..forces import Force
from ..kernels import Rabotnov
from ..loads import Superposition
from ..model import Model
from .claims import HOUR
from .figures import save, write_csv

#: forces held (N) and the hold time (s), as in Jonsdottir et al. (2006)
FORCES = (0.5, 1.0, 3.0)
HOLD = 5 * HOUR
#: relaxed ratios E_inf/E0 compared with the paper's fluid-like kernel (E_inf = 0)
RELAXED = (0.2, 0.5)


def creep_and_recovery(model: Model, force_N: float, hold: float = HOLD) -> Force:
    """``force_N`` (total, spread over the root height) applied at 0, removed at ``hold``."""
    F = force_N / model.h
    return Force(Superposition(((0.0, F, 0.0), (hold, -F, 0.0))))


def _creep_closed_form(t: np.ndarray, k: Rabotnov) -> np.ndarray:
    """J(t) = 1 + (t/tau)^gamma / Gamma(1 + gamma) of a Rabotnov kernel with E_inf = 0."""
    return 1.0 + (t / k.tau) ** k.gamma / math.gamma(1.0 + k.gamma)


def _kernel_text(k) -> str:
    if isinstance(k, Rabotnov):
        return f"γ = {k.gamma:g}, τ = {k.tau:g} s, E∞/E0 = {k.relaxed_ratio:g}"
    return repr(k)


def figure_creep(model: Model, out: Path | None = None, *, fig=None) -> tuple[Any, dict]:
    """Creep and recovery in µm under 0.5/1/3 N held 5 h, and the mobility in µm/N over
    1 s .. 1000 h for the paper's kernel (unbounded) and relaxed kernels (bounded).

    Draws into ``fig`` (default a new Figure); writes fig_creep.png/.svg/.csv and
    fig_creep_mobility.csv into ``out`` if given.  Returns the figure and the numbers quoted
    in the report.
    """
    t = np.concatenate([[0.0], np.linspace(1.0, 10 * HOUR, 600)])
    t = np.unique(np.concatenate([t, [HOLD]]))
    fig = target(fig, figsize=(12, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    header, cols = ["t_h"], [t / HOUR]
    numbers: dict = {"u0_5h_um": {}, "u0_10h_um": {}}
    for i, F in enumerate(FORCES):
        u = model.root_displacement(t, creep_and_recovery(model, F)) * 1e6
        ax1.plot(t / HOUR, u, label=f"{F:g} N", **series_style(i, t.size))
        header.append(f"u0_um_{F:g}N")
        cols.append(u)
        # at t = 5 h the force is still on (the removal is right-continuous: not yet felt)
        held = Force(Superposition(((0.0, F / model.h, 0.0),)))
        numbers["u0_5h_um"][F] = float(model.root_displacement(HOLD, held)) * 1e6
        numbers["u0_10h_um"][F] = float(u[-1])
    ax1.axvline(HOLD / HOUR, color="grey", lw=0.8, ls=":")
    ax1.set(
        xlabel="time t (h)",
        ylabel="root displacement u0 (µm)",
        title=f"force held {HOLD / HOUR:g} h, then removed ({_kernel_text(model.kernel)})",
    )
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=8, title="total force (spread over h)", title_fontsize=8)
    tl = np.geomspace(1.0, 1000 * HOUR, 400)
    rows = [tl / HOUR]
    mob_head = ["t_h"]
    m0 = float(model.mobility(0.0)) * 1e6
    numbers["mobility0_um_per_N"] = m0
    numbers["mobility5h_um_per_N"] = float(model.mobility(HOLD)) * 1e6
    k = model.kernel
    kernels = (
        [k] + [Rabotnov(k.gamma, k.tau, r) for r in RELAXED] if isinstance(k, Rabotnov) else [k]
    )
    for i, kk in enumerate(kernels):
        st = series_style(i, tl.size)
        mm = model.replace(kernel=kk)
        mob = mm.mobility(tl) * 1e6
        r = getattr(kk, "relaxed_ratio", None)
        lab = f"E∞/E0 = {r:g}" + (" (fluid: unbounded)" if r == 0 else "")
        ax2.plot(tl / HOUR, mob, label=lab, **st)
        if r:
            ax2.axhline(m0 / r, color=st["color"], lw=0.8, ls="--")
        mob_head.append(f"mobility_um_per_N_relaxed_{r:g}")
        rows.append(mob)
    if isinstance(k, Rabotnov) and k.relaxed_ratio == 0.0:
        ref = _creep_closed_form(tl, k) * m0
        numbers["closed_form_err"] = float(np.max(np.abs(rows[1] / ref - 1.0)))
    ax2.set(
        xlabel="time t (h, log scale)",
        ylabel="mobility u0(t)/F (µm/N)",
        xscale="log",
        yscale="log",
        title="creep compliance; dashed: the limits 1/(E∞/E0) × u0(0+)/F",
    )
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    fig.suptitle(
        f"Creep under a held force (force control): b = {model.b * 1e3:.3f} mm, ν = {model.nu}, "
        f"E0 = {model.E0 / 1e3:g} kPa, h = {model.h * 1e3:g} mm; F/h per unit root height"
    )
    if out is not None:
        save(fig, out, "fig_creep")
        write_csv(out, "fig_creep", header, zip(*[list(map(float, c)) for c in cols], strict=True))
        write_csv(
            out,
            "fig_creep_mobility",
            mob_head,
            zip(*[list(map(float, c)) for c in rows], strict=True),
        )
    return fig, numbers


def section(model: Model, numbers: dict) -> str:
    """The report's section on force control (every number computed by this run)."""
    k = model.kernel
    u5 = ", ".join(f"{v:.3g} µm at {F:g} N" for F, v in numbers["u0_5h_um"].items())
    u10 = ", ".join(f"{v:.3g} µm" for v in numbers["u0_10h_um"].values())
    m0, m5 = numbers["mobility0_um_per_N"], numbers["mobility5h_um_per_N"]
    paper = published.U0_PER_H_1N * model.h * 1e6
    lines = [
        "## Force control: creep of the tooth under a held force",
        "",
        "Experiments apply a force and watch the tooth creep (0.5/1/3 N held 5 h on beagle "
        "premolars, Jónsdóttir, Giesen & Maltha, Eur J Orthod 2006). With `pdlsym.Force` the "
        "root's motion follows from its equilibrium with the ligament, "
        "u0*(p) = F*(p) / (k_el (1 − K*(p))), and stresses, displacements and forces from the "
        "same evaluation core. The total force is spread uniformly over the root height "
        f"(F/h per unit height). Instantaneous mobility u0(0+)/F = {m0:.4g} µm/N "
        f"(k_el = {model.stiffness:.4g} N/m²; the paper's relation 1 N ↔ u0/h = "
        f"{published.U0_PER_H_1N:g} would give {paper:.4g} µm/N); after 5 h {m5:.4g} µm/N.",
        "",
        f"After 5 h: {u5}; 5 h after removal (t = 10 h): {u10} remain (slow recovery).",
        "",
    ]
    if isinstance(k, Rabotnov) and k.relaxed_ratio == 0.0:
        lines += [
            f"The paper's kernel has E∞ = 0: the ligament is **fluid-like** and the creep is "
            f"**unbounded**, u0(t)/u0(0+) = 1 + (t/τ)^γ/Γ(1+γ) (γ = {k.gamma:g}, τ = {k.tau:g} s; "
            f"computed curve against this closed form over 1 s – 1000 h: "
            f"{numbers['closed_form_err']:.1e} relative). A kernel with E∞/E0 = r > 0 creeps to "
            "u0(0+)/r (dashed lines).",
            "",
        ]
    lines += ["![Creep under a held force](fig_creep.png)", ""]
    return "\n".join(lines)
