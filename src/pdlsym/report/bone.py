"""Compliant alveolar bone (``Model(outer="bone")``, :mod:`pdlsym.bone`): figure + report.

Left: relative difference of the root-surface stress sigma_rr(b, 0) and of the mobility
(µm/N) from the rigid wall against E_bone/E0 on log-log axes, for an elastic ligament, with
the slope -1 of springs in series.  Right: with the paper's Rabotnov kernel, how much the
root stress under a held displacement is below the rigid wall's as it relaxes, for cortical
bone (15 GPa) and a soft woven bone (1 GPa): the relaxing ligament softens relative to the bone.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._plotting import new_figure
from ..bone import BONE_THICKNESS, E_BONE
from ..kernels import Elastic
from ..loads import Step
from ..model import Model
from .claims import HOUR
from .figures import save, write_csv

#: E_bone / E0 of the left panel
RATIOS = np.geomspace(1.0, 1e9, 19)
#: bone moduli of the right panel, Pa: cortical, and soft (woven) bone
MODULI = (E_BONE, 1e9)


def figure_bone(model: Model, out: Path) -> tuple[list[Path], dict]:
    """The figure ``fig_bone`` (PNG, SVG, two CSVs) and the numbers the section quotes."""
    load = Step(1e-6)
    rigid_el = model.replace(kernel=Elastic())
    s0 = float(rigid_el.stress(model.b, 0.0, 1.0, load).rr)
    mob0 = float(rigid_el.mobility(0.0))
    ds, dm = [], []
    for q in RATIOS:
        m = model.replace(outer="bone", E_bone=q * model.E0, kernel=Elastic())
        ds.append(abs(float(m.stress(model.b, 0.0, 1.0, load).rr) / s0 - 1))
        dm.append(float(m.mobility(0.0)) / mob0 - 1)
    ds_a, dm_a = np.array(ds), np.array(dm)
    sel = RATIOS >= 1e3
    slope = float(np.polyfit(np.log(RATIOS[sel]), np.log(ds_a[sel]), 1)[0])
    fig = new_figure(figsize=(12, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.loglog(RATIOS, ds_a, "o-", ms=3, label="root stress σ_rr(b, 0)")
    ax1.loglog(RATIOS, dm_a, "s--", ms=3, label="mobility u0/F")
    ax1.loglog(RATIOS, ds_a[-1] * RATIOS[-1] / RATIOS, ":", color="grey", label="∝ E0/E_bone")
    ax1.axvline(E_BONE / model.E0, color="C3", lw=0.8, label=f"{E_BONE / 1e9:g} GPa")
    ax1.set(
        xlabel="E_bone / E0",
        ylabel="relative difference from the rigid wall",
        title=f"elastic ligament, bone layer b2 − b1 = {BONE_THICKNESS * 1e3:g} mm",
    )
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=8)
    t = np.concatenate([[0.0], np.geomspace(1.0, 10 * HOUR, 200)])
    sr = model.stress(model.b, 0.0, t, load).rr
    cols, head = [t / HOUR, sr / 1e3], ["t_h", "srr_kPa_rigid"]
    numbers: dict = {
        "slope": slope,
        "ratios": RATIOS,
        "stress_diff": ds_a,
        "mobility_diff": dm_a,
        "rigid_kPa": (float(sr[0]) / 1e3, float(np.interp(5 * HOUR, t, sr)) / 1e3),
        "bone_kPa": {},
    }
    for E, c in zip(MODULI, ("C0", "C1"), strict=True):
        mb = model.replace(outer="bone", E_bone=E)
        sb = mb.stress(model.b, 0.0, t, load).rr
        ax2.loglog(t[1:] / HOUR, 1 - sb[1:] / sr[1:], color=c, label=f"E_bone = {E / 1e9:g} GPa")
        ax2.plot(t[1] / HOUR, 1 - sb[0] / sr[0], "o", color=c, ms=4)
        cols.append(sb / 1e3)
        head.append(f"srr_kPa_bone_{E / 1e9:g}GPa")
        numbers["bone_kPa"][E] = (float(sb[0]) / 1e3, float(np.interp(5 * HOUR, t, sb)) / 1e3)
    ax2.set(
        xlabel="time t (h, log scale; dots: t = 0+)",
        ylabel="1 − σ_rr,bone / σ_rr,rigid at r = b",
        title=f"relaxation under a held u0 (Rabotnov γ = {getattr(model.kernel, 'gamma', '-')})",
    )
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    fig.suptitle(
        f"Compliant alveolar bone: ν = {model.nu}, E0 = {model.E0 / 1e3:g} kPa, "
        f"b = {model.b * 1e3:.3f} mm, b1 − b = {(model.b1 - model.b) * 1e3:g} mm, ν_bone = 0.3"
    )
    paths = save(fig, out, "fig_bone")
    rows = zip(RATIOS, ds_a, dm_a, strict=True)
    paths.append(
        write_csv(out, "fig_bone_ratio", ["E_bone_over_E0", "stress_diff", "mobility_diff"], rows)
    )
    paths.append(
        write_csv(
            out, "fig_bone_relaxation", head, zip(*[list(map(float, c)) for c in cols], strict=True)
        )
    )
    return paths, numbers


def section(model: Model, numbers: dict) -> str:
    """The report's section on the compliant wall (every number computed by this run)."""
    q, ds, dm = numbers["ratios"], numbers["stress_diff"], numbers["mobility_diff"]

    def at(x: float, arr: np.ndarray) -> float:
        return float(np.exp(np.interp(np.log(x), np.log(q), np.log(arr))))

    r0, r5 = numbers["rigid_kPa"]
    bone = "; ".join(
        f"E_bone = {E / 1e9:g} GPa: {a:.4g} kPa at 0+ and {b:.4g} kPa after 5 h"
        for E, (a, b) in numbers["bone_kPa"].items()
    )
    cort = E_BONE / model.E0
    return "\n".join(
        [
            "## Compliant alveolar bone",
            "",
            '`Model(outer="bone")` bonds the ligament at r = b1 to an elastic bone layer '
            f"b1 ≤ r ≤ b2 = b1 + {BONE_THICKNESS * 1e3:g} mm clamped at b2 (spec `bone`: eight "
            "constants, displacement and traction continuous at b1). In the Laplace domain the "
            "ligament's modulus E0 (1 − K*(p)) meets the bone's E_bone, so the field depends on p "
            "through their ratio and is inverted as a whole.",
            "",
            "With an elastic ligament the difference of the root stress from the rigid wall falls "
            f"like E0/E_bone (fitted slope {numbers['slope']:.4f} over E_bone/E0 = 1e3 … 1e9): "
            f"{at(1e6, ds):.3g} at 1e6, {ds[-1]:.3g} at 1e9; the mobility rises by "
            f"{at(1e6, dm):.3g} at 1e6 (springs in series). For cortical bone "
            f"(E_bone = {E_BONE / 1e9:g} GPa = {cort:.3g} E0) the root stress is lower by "
            f"{at(cort, ds):.3g} and the mobility higher by {at(cort, dm):.3g}.",
            "",
            f"With the paper's Rabotnov kernel the root stress relaxes from {r0:.4g} kPa (0+) "
            f"to {r5:.4g} kPa after 5 h on the rigid wall; {bone}. The relaxing ligament "
            "becomes ever softer relative to the bone, so the bone's effect fades with time.",
            "",
            "![Compliant alveolar bone](fig_bone.png)",
            "",
        ]
    )
