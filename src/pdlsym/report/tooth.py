"""The whole tooth in the reproduction report: the paper's "1 N <-> u0/h = 18.15e-6" recomputed
from the stack of slices of the paper's paraboloid root (:mod:`pdlsym.tooth`), the centre of
resistance, the mobility, the apex and thickness sensitivities, and the figure ``tooth``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import bone, published
from ..loads import Step
from ..model import Model
from ..root import Root
from ..tooth import CrownForce, Tooth, apex_sensitivity
from ..verdicts import rounds_to_printed, verdict

HOUR = 3600.0
#: boundary modes recomputed (keys of pdlsym.report.claims.variants)
MODES = ("rigid", "as-printed")
#: apex cut-offs (m) of the sensitivity table, besides the default
CUTOFFS = (1e-6, 0.5e-3, 1e-3, 2e-3)
#: where the figure's 1 N crown force acts: at the level of the alveolar crest, no couple
FORCE_DEPTH = 0.0


@dataclass
class ToothNumbers:
    """What the report prints for one boundary mode (SI units)."""

    mode: str
    force_1N_u0: float  # N at t = 0+ for bodily translation u0/h = 18.15e-6
    u0_per_h_1N: float
    u0_per_h_5N: float
    verdict_1N: str
    verdict_5N: str
    quadrature_error: float
    cr_depth: float
    cr_fraction: float
    mobility_translation: float  # m/N
    mobility_crest: float  # m/N, force at the crest
    mf_crest: float  # m
    sensitivity: list[dict[str, float]]
    horizontal_force: float  # N, thickness taken horizontally
    nodes: int  # quadrature nodes over the root


def numbers(model: Model, mode: str, root: Root | None = None) -> ToothNumbers:
    root = root or Root.paraboloid()
    tooth = Tooth(model, root)
    u0 = published.U0_PER_H_1N * model.h
    F = float(tooth.force(0.0, Step(u0)))
    u1 = published.U0_PER_H_1N * published.LOAD_1N / F
    u5 = published.U0_PER_H_1N * published.LOAD_5N / F
    cuts = sorted({root.cutoff, *CUTOFFS})
    horiz = Tooth(model, root.replace(thickness_along="horizontal"))
    return ToothNumbers(
        mode=mode,
        force_1N_u0=F,
        u0_per_h_1N=u1,
        u0_per_h_5N=u5,
        verdict_1N=verdict(rounds_to_printed(u1, published.U0_PER_H_1N)),
        verdict_5N=verdict(rounds_to_printed(u5, published.U0_PER_H_5N)),
        quadrature_error=tooth.quadrature_error(),
        cr_depth=tooth.centre_of_resistance(),
        cr_fraction=tooth.centre_of_resistance() / root.length,
        mobility_translation=1.0 / float(tooth.stiffness(0.0)[0, 0]),
        mobility_crest=tooth.mobility(0.0),
        mf_crest=tooth.moment_to_force_ratio(0.0),
        sensitivity=apex_sensitivity(model, root, cuts, u0),
        horizontal_force=float(horiz.force(0.0, Step(u0))),
        nodes=int(tooth.z.size),
    )


def three_d(model: Model, root: Root) -> list[str]:
    """Markdown rows: the slice stack against the 3-D tooth (:class:`pdlsym.Tooth3D`, the same
    root and layer, cut and closed apex) at t = 0+, and the difference."""
    from ..tooth3d import Tooth3D

    u0 = published.U0_PER_H_1N * model.h
    cases = [("slices", Tooth(model, root))]
    cases += [(f"3-D, {a} apex", Tooth3D(model, root, apex=a)) for a in ("cut", "closed")]
    rows = []
    for name, tooth in cases:
        rows.append(
            (
                name,
                float(tooth.force(0.0, Step(u0))),
                tooth.centre_of_resistance() / root.length,
                tooth.mobility(0.0) * 1e6,
                tooth.moment_to_force_ratio(0.0) * 1e3,
            )
        )
    ref = rows[2]  # the closed apex: the ligament wraps the apex, as around a real root
    lines = [
        "| model | force for u0/h = "
        f"{published.U0_PER_H_1N:g} (N) | CR / L | mobility at crest (µm/N) | M/F (mm) |",
        "|---|---|---|---|---|",
    ]
    for name, F, cr, mob, mf in rows:
        lines.append(f"| {name} | {F:.4f} | {cr:.4f} | {mob:.4f} | {mf:.3f} |")
    sl = rows[0]
    lines += [
        "",
        f"Slices against the 3-D tooth with the closed apex: force {(sl[1] / ref[1] - 1) * 100:+.1f} %, "
        f"CR {sl[2] - ref[2]:+.4f} L, crest mobility {(sl[3] / ref[3] - 1) * 100:+.1f} %, "
        f"M/F {(sl[4] / ref[4] - 1) * 100:+.1f} % (ν = {model.nu}; docs/tooth3d.md maps the "
        "difference over ν, layer thickness and root shape: it grows steeply toward ν = ½).",
    ]
    return lines


def section(models: dict[str, Model]) -> str:
    """Markdown section 'The whole tooth' for the report."""
    root = Root.paraboloid()
    rows = [numbers(models[k], k, root) for k in MODES if k in models]
    m = models["rigid"]
    lines = [
        "## The whole tooth: the paraboloid root as a stack of slices and in 3-D",
        "",
        f"The root is the paper's paraboloid b(z) = R √(1 − z/L), R = {root.crest_radius * 1e3:g} mm "
        f"at the crest, L = {root.length * 1e3:g} mm (z: depth below the alveolar crest), with a "
        f"ligament {root.thickness * 1e3:g} mm thick along the normal, i.e. b1 − b = "
        "δ √(1 + b′²) in each horizontal slice. Each slice is the 2-D plane-strain model with its "
        "own b, b1; the root moves rigidly (translation plus tipping about a horizontal axis); "
        f"the last {root.cutoff * 1e3:.3f} mm at the apex, where the surface is steeper than "
        "45°, are excluded. Quadrature: Gauss–Legendre on panels graded toward the apex, "
        f"{rows[0].nodes} nodes in all; the error column compares with twice as many. Force = "
        "the force applied to hold a bodily translation u0 = (u0/h)·h at t = 0+.",
        "",
        "| boundary | force for u0/h = "
        f"{published.U0_PER_H_1N:g} (N) | u0/h for {published.LOAD_1N:g} N | u0/h for "
        f"{published.LOAD_5N:g} N | quadrature error | CR below crest | "
        "mobility, force through CR | mobility, force at crest | M/F for bodily movement, "
        "force at crest |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.mode} | {r.force_1N_u0:.4f} | {r.u0_per_h_1N:.4g} — **{r.verdict_1N}** | "
            f"{r.u0_per_h_5N:.4g} — **{r.verdict_5N}** | {r.quadrature_error:.1e} | "
            f"{r.cr_depth * 1e3:.3f} mm ({r.cr_fraction:.3f} L) | "
            f"{r.mobility_translation * 1e6:.4f} µm/N | {r.mobility_crest * 1e6:.4f} µm/N | "
            f"{r.mf_crest * 1e3:.3f} mm |"
        )
    rig = rows[0]
    lines += [
        "",
        f"Verdict: the whole root gives {rig.force_1N_u0:.3f} N (rigid) and "
        + (f"{rows[1].force_1N_u0:.3f} N (as-printed) " if len(rows) > 1 else "")
        + f"for u0/h = {published.U0_PER_H_1N:g}, not {published.LOAD_1N:g} N: the paper's "
        "number (taken from a 3-D model, its ref. [14]) is not reproduced by the stack of its own "
        "slices either; 5 N gives exactly 5× the displacement (linear model). The centre of "
        f"resistance lies {rig.cr_fraction:.3f} of the root length below the crest — inside the "
        "classical third to two fifths (Burstone & Pryputniewicz 1980) — and does not depend on "
        "time (one relaxation function for every slice). Mobility: displacement of the point "
        f"of application per newton at t = 0+, for E0 = {m.E0 / 1e3:g} kPa and ν = {m.nu}; "
        "it creeps as J(t) under a held force. Assumptions: plane-strain horizontal slices, no "
        "vertical or rotational resistance of a tipped slice, rigid root, fixed alveolar wall.",
        "",
        "Apex cut-off (excluded length at the apex) and the thickness convention, rigid:",
        "",
        "| apex cut-off (mm) | force (N) | change | CR / L | mobility at crest (µm/N) | "
        "quadrature error |",
        "|---|---|---|---|---|---|",
    ]
    base = rig.force_1N_u0
    for s in rig.sensitivity:
        lines.append(
            f"| {s['cutoff_m'] * 1e3:.3g} | {s['force_N']:.5f} | "
            f"{(s['force_N'] / base - 1) * 100:+.2f} % | {s['cr_m'] / root.length:.4f} | "
            f"{s['mobility_um_per_N']:.4f} | {s['quadrature_error']:.1e} |"
        )
    lines += [
        "",
        f"Thickness taken horizontally (b1 − b = δ in every slice) instead of along the normal: "
        f"{rig.horizontal_force:.4f} N ({(rig.horizontal_force / base - 1) * 100:+.2f} %).",
        "",
        "The same root in 3-D (pdlsym.Tooth3D: the ligament as a body of revolution, "
        "Fourier-reduced mixed finite elements, free crest; no slice assumptions), rigid, t = 0+:",
        "",
        *three_d(m, root),
        "",
        'With a compliant bone wall (`outer="bone"`: an elastic layer, E_bone '
        f"{bone.E_BONE / 1e9:g} GPa, ν_bone {bone.NU_BONE:g}, {bone.BONE_THICKNESS * 1e3:g} mm "
        "thick, clamped outside), slices and 3-D alike (docs/tooth3d.md, 'A compliant bone "
        "wall'):",
        "",
        *three_d(m.replace(outer="bone"), root),
        "",
        "![whole tooth](tooth.png)",
        "",
    ]
    return "\n".join(lines)


def figure(model: Model, out: Path | None = None, *, fig=None):
    """sigma_rr on the root surface, unrolled (z x phi) at the paper's times and as a 3-D
    surface, for a 1 N crown force at the crest: the motion 1 N gives at t = 0+ held (the
    paper's protocol: stress relaxes) and, right, the creep of the motion under 1 N held.

    Draws into ``fig`` (default a new Figure); writes tooth.png/.svg/.csv into ``out`` if
    given.  Returns the figure.
    """
    from matplotlib import colormaps

    from .._plotting import series_style, target
    from .figures import save, write_csv

    tooth = Tooth(model, Root.paraboloid())
    root = tooth.root
    q = np.linalg.solve(tooth.stiffness(0.0), [published.LOAD_1N, published.LOAD_1N * FORCE_DEPTH])
    u, th = Step(float(q[0])), Step(float(q[1]))
    z = np.linspace(0.0, root.end, 80)
    phi = np.linspace(-np.pi, np.pi, 121)
    t = np.array(published.FIG_TIMES)
    s = tooth.surface_stress(z, phi, t, u, th) / 1e3  # kPa, (z, phi, t)
    lim = float(np.max(np.abs(s)))
    fig = target(fig, figsize=(14, 8.5), layout="constrained")
    gs = fig.add_gridspec(2, 4)
    for k in range(t.size):
        ax = fig.add_subplot(gs[0, k])
        pc = ax.pcolormesh(
            np.degrees(phi), z * 1e3, s[:, :, k], cmap="RdBu_r", vmin=-lim, vmax=lim,
            shading="auto", rasterized=True,
        )  # fmt: skip
        ax.set_title(f"t = {t[k] / HOUR:g} h")
        ax.invert_yaxis()
        ax.set_xlabel("polar angle φ (deg)")
        ax.set_xticks([-180, -90, 0, 90, 180])
        if k == 0:
            ax.set_ylabel("depth below alveolar crest z (mm)")
        ax.axhline(tooth.centre_of_resistance() * 1e3, color="k", lw=0.6, ls=":")
    fig.colorbar(pc, ax=fig.axes[: t.size], label="σ_rr on the root surface (kPa)", shrink=0.9)
    ax3 = fig.add_subplot(gs[1, :2], projection="3d")
    Z, P = np.meshgrid(z, phi, indexing="ij")
    B = root.radius(Z)
    colours = colormaps["RdBu_r"]((s[:, :, 0] / lim + 1) / 2)
    ax3.plot_surface(
        B * np.cos(P) * 1e3, B * np.sin(P) * 1e3, -Z * 1e3, facecolors=colours,
        rstride=2, cstride=2, linewidth=0, antialiased=False, shade=False,
    )  # fmt: skip
    ax3.set(xlabel="x (mm)", ylabel="y (mm)", zlabel="−z (mm)")
    ax3.set_title(f"t = {t[0] / HOUR:g} h, force along +x", fontsize=9)
    ax3.set_box_aspect((1, 1, root.length / (2 * root.crest_radius)))
    ax4 = fig.add_subplot(gs[1, 2:])
    tc = np.concatenate([[0.0], np.geomspace(1.0, 10 * HOUR, 200)])
    mo = tooth.motion(tc, CrownForce(published.LOAD_1N, at=FORCE_DEPTH))
    ax4.plot(tc / HOUR, mo.u * 1e6, label="crest", **series_style(0, tc.size))
    ax4.plot(
        tc / HOUR, mo.displacement(root.length) * 1e6, label="apex", **series_style(1, tc.size)
    )
    for ti in t:
        ax4.axvline(ti / HOUR, color="grey", lw=0.6, ls=":")
    ax4.set(
        xlabel="time t (h)",
        ylabel="displacement (µm)",
        title=f"creep under {published.LOAD_1N:g} N held (stresses stay constant)",
    )
    ax4.grid(alpha=0.3)
    ax4.legend(fontsize=8)
    fig.suptitle(
        f"Whole tooth — σ_rr on the paraboloid root, {published.LOAD_1N:g} N at the crest "
        f"(motion held from t = 0+), boundary {model.boundary}; dotted: centre of resistance"
    )
    if out is None:
        return fig
    save(fig, out, "tooth")
    rows = [
        (float(t[k] / HOUR), float(z[i]), float(phi[j]), float(s[i, j, k] * 1e3))
        for k in range(t.size)
        for i in range(z.size)
        for j in range(phi.size)
    ]
    write_csv(out, "tooth", ["t_h", "z_m", "phi_rad", "sigma_rr_Pa"], rows)
    return fig
