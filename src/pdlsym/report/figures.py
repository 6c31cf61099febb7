"""Figures 2-4 of the paper, recomputed: each as PNG + SVG with the data behind it as CSV.

Every figure function draws into ``fig`` (a Figure or SubFigure; default a new Figure that no
backend owns), writes ``<stem>.png``, ``.svg`` and ``.csv`` into ``out`` if given, and returns
the figure.  Colours are the colour-blind-safe Okabe-Ito palette, and each series also has its
own marker; boundary conditions differ by line style (:mod:`pdlsym._plotting`).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .. import published
from .._atomic import write_with
from .._plotting import LINESTYLES, savefig, series_style, target
from ..model import Model
from .claims import HOUR, step

#: line style per boundary condition (the colour and marker tell the other parameter)
STYLE = {"rigid": LINESTYLES[0], "as-printed": LINESTYLES[1]}


def _atomic(path: Path, writer) -> None:
    write_with(path, writer)


def save(fig, out: Path, stem: str) -> list[Path]:
    """PNG and SVG of ``fig`` (a SubFigure: its whole figure) as ``out/stem.*``, atomically."""
    fig = getattr(fig, "figure", fig)  # a SubFigure's root Figure (a Figure's is itself)
    # Lay the figure out once and freeze it: both formats then share one layout, and neither
    # solves the constrained layout again nor draws a second time for a tight bounding box (the
    # constrained layout already fits every label, legend and title inside the figure).  This
    # halves the drawing, which is most of `pdlsym reproduce`'s figure time.
    fig.draw_without_rendering()
    engine = fig.get_layout_engine()
    fig.set_layout_engine("none")
    paths = []
    try:
        for ext in ("png", "svg"):
            p = out / f"{stem}.{ext}"
            _atomic(p, lambda tmp, ext=ext: savefig(fig, tmp, ext, dpi=150))
            paths.append(p)
    finally:
        fig.set_layout_engine(engine)
    return paths


def write_csv(out: Path, stem: str, header: list[str], rows) -> Path:
    p = out / f"{stem}.csv"

    def w(tmp):
        with open(tmp, "w", newline="") as fh:
            wr = csv.writer(fh, lineterminator="\n")
            wr.writerow(header)
            for row in rows:
                wr.writerow([f"{x:.10g}" if isinstance(x, float) else x for x in row])

    _atomic(p, w)
    return p


def figure2(models: dict[str, Model], out: Path | None = None, *, fig=None):
    """sigma_rr over -pi/2 <= phi <= pi/2 and across the thickness at 0.25, 1, 2, 5 h (1 N).

    The paper's Fig. 2: ``models["rigid"]`` in the maps, every model of :data:`STYLE` in the
    line panels.  Returns the figure; writes fig2.png/.svg/.csv into ``out`` if given.
    """
    m = models["rigid"]
    phi = np.linspace(-np.pi / 2, np.pi / 2, 91)
    r = np.linspace(m.b, m.b1, 31)
    t = np.array(published.FIG_TIMES)
    s = m.stress(r[:, None, None], phi[None, :, None], t[None, None, :], step(m)).rr / 1e3
    fig = target(fig, figsize=(13, 7.5), layout="constrained")
    gs = fig.add_gridspec(2, 4, height_ratios=[1.1, 1])
    lim = float(np.max(np.abs(s)))
    axes = [fig.add_subplot(gs[0, k]) for k in range(4)]
    for k, ax in enumerate(axes):
        # phi in [-pi/2, pi/2] is the compressive side for a root pushed in +x: sigma_rr <= 0
        pc = ax.pcolormesh(
            np.degrees(phi),
            (r - m.b) * 1e6,
            s[:, :, k],
            cmap="Blues_r",
            vmin=-lim,
            vmax=0.0,
            shading="auto",
            rasterized=True,
        )
        ax.set_title(f"t = {t[k] / HOUR:g} h")
        ax.set_xlabel("polar angle φ (deg)")
        ax.set_xticks([-90, -45, 0, 45, 90])
        if k == 0:
            ax.set_ylabel("distance from root surface r − b (µm)")
    fig.colorbar(pc, ax=axes, label="σ_rr (kPa)", shrink=0.9)
    ax1 = fig.add_subplot(gs[1, :2])
    ax2 = fig.add_subplot(gs[1, 2:])
    for name, mm in models.items():
        if name not in STYLE:
            continue
        sb = mm.stress(mm.b, phi[:, None], t[None, :], step(mm)).rr / 1e3
        rr = np.linspace(mm.b, mm.b1, 31)
        sr = mm.stress(rr[:, None], 0.0, t[None, :], step(mm)).rr / 1e3
        for k in range(len(t)):
            lab = f"{t[k] / HOUR:g} h, {name}"
            ax1.plot(np.degrees(phi), sb[:, k], label=lab, **series_style(k, phi.size, STYLE[name]))
            ax2.plot(
                (rr - mm.b) * 1e6, sr[:, k], label=lab, **series_style(k, rr.size, STYLE[name])
            )
    ax1.set(
        xlabel="polar angle φ (deg)",
        ylabel="σ_rr(b, φ, t) (kPa)",
        title="on the root surface r = b",
    )
    ax2.set(
        xlabel="distance from root surface r − b (µm)",
        ylabel="σ_rr(r, 0, t) (kPa)",
        title="across the ligament at φ = 0",
    )
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    # one legend for both line panels, below them, so that it hides no curve
    handles, labels = ax2.get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncol=4,
        fontsize=8,
        title="solid: rigid translation, dashed: as-printed (2.14)",
        title_fontsize=8,
    )
    fig.suptitle(
        f"Fig. 2 — radial stress σ_rr for a {published.LOAD_1N:g} N load (u0/h = {published.U0_PER_H_1N:g}), ν = {m.nu}, b = {m.b * 1e3:.3f} mm"
    )
    if out is None:
        return fig
    save(fig, out, "fig2")
    rows = [
        (float(t[k] / HOUR), float(r[i]), float(phi[j]), float(s[i, j, k] * 1e3))
        for k in range(len(t))
        for i in range(len(r))
        for j in range(len(phi))
    ]
    write_csv(out, "fig2", ["t_h", "r_m", "phi_rad", "sigma_rr_Pa"], rows)
    return fig


def figure3(models: dict[str, Model], out: Path | None = None, *, fig=None):
    """sigma_rr(b, 0, t) against time for u0/h = 18.15e-6 (1 N) and 90.75e-6 (5 N).

    The paper's Fig. 3, absolute and normalised.  Returns the figure; writes
    fig3.png/.svg/.csv into ``out`` if given.
    """
    t = np.concatenate([[0.0], np.geomspace(1.0, 10 * HOUR, 300)])
    fig = target(fig, figsize=(12, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    header, cols = ["t_h"], [t / HOUR]
    for name, mm in models.items():
        if name not in STYLE:
            continue
        for i, (u0, lab) in enumerate(
            (
                (published.U0_PER_H_1N, f"{published.LOAD_1N:g} N"),
                (published.U0_PER_H_5N, f"{published.LOAD_5N:g} N"),
            )
        ):
            s = mm.stress(mm.b, 0.0, t, step(mm, u0)).rr
            st = series_style(i, t.size, STYLE[name])
            ax1.plot(t / HOUR, s / 1e3, label=f"u0/h = {u0:g} ({lab}), {name}", **st)
            ax2.plot(t[1:] / HOUR, s[1:] / s[0], label=f"{lab}, {name}", **st)
            header.append(f"sigma_rr_Pa_{lab.replace(' ', '')}_{name}")
            cols.append(s)
    ax1.set(
        xlabel="time t (h)",
        ylabel="σ_rr(b, 0, t) (kPa)",
        title="radial stress on the root surface at φ = 0",
    )
    ax2.set(
        xlabel="time t (h, log scale)",
        ylabel="σ_rr(t) / σ_rr(0)",
        xscale="log",
        title="normalised: all four curves coincide (linear model)",
    )
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.axvline(5, color="grey", lw=0.8, ls=":")
    ax1.text(5.1, ax1.get_ylim()[0] * 0.95, "5 h", color="grey")
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    fig.suptitle(
        f"Fig. 3 — stress relaxation for {published.LOAD_1N:g} N and {published.LOAD_5N:g} N "
        f"(Rabotnov kernel γ = {published.GAMMA:g}, τ = {published.TAU:g} s)"
    )
    if out is not None:
        save(fig, out, "fig3")
        write_csv(out, "fig3", header, zip(*[list(map(float, c)) for c in cols], strict=True))
    return fig


def figure4(models: dict[str, Model], out: Path | None = None, *, fig=None):
    """sigma_rr at t = 2 h for nu = 0.49, 0.45, 0.30 (the paper's Fig. 4).

    Each nu has its own colour and marker, each boundary condition its line style.  Returns
    the figure; writes fig4.png/.svg/.csv into ``out`` if given.
    """
    t = published.FIG4_TIME
    phi = np.linspace(-np.pi / 2, np.pi / 2, 91)
    fig = target(fig, figsize=(12, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    rows = []
    for name, base in models.items():
        if name not in STYLE:
            continue
        for i, nu in enumerate(published.FIG4_NU):
            mm = base.replace(nu=nu)
            r = np.linspace(mm.b, mm.b1, 31)
            sr = mm.stress(r, 0.0, t, step(mm)).rr
            sp_ = mm.stress(mm.b, phi, t, step(mm)).rr
            diff = (sr[0] - sr[-1]) / sr[0] * 100
            ax1.plot(
                (r - mm.b) * 1e6,
                sr / sr[0],
                label=f"ν = {nu}, {name}: {diff:.2f} %",
                **series_style(i, r.size, STYLE[name]),
            )
            ax2.plot(
                np.degrees(phi),
                sp_ / 1e3,
                label=f"ν = {nu}, {name}",
                **series_style(i, phi.size, STYLE[name]),
            )
            rows += [(name, nu, float(ri), 0.0, float(si)) for ri, si in zip(r, sr, strict=True)]
            rows += [
                (name, nu, float(mm.b), float(pj), float(sj))
                for pj, sj in zip(phi, sp_, strict=True)
            ]
    ax1.set(
        xlabel="distance from root surface r − b (µm)",
        ylabel="σ_rr(r, 0) / σ_rr(b, 0)",
        title="across the ligament at φ = 0 (legend: inner-to-outer difference)",
    )
    ax2.set(xlabel="polar angle φ (deg)", ylabel="σ_rr(b, φ) (kPa)", title="on the root surface")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Fig. 4 — effect of Poisson's ratio on σ_rr at t = 2 h (1 N displacement)")
    if out is not None:
        save(fig, out, "fig4")
        write_csv(out, "fig4", ["boundary", "nu", "r_m", "phi_rad", "sigma_rr_Pa"], rows)
    return fig
