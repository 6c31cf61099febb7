"""The paper's quantitative claims, recomputed with the runtime (no SymPy).

Every printed number comes from :mod:`pdlsym.published` (the transcription), every verdict from
a comparison, in the vocabulary of :mod:`pdlsym.verdicts` -- the same words, and for quoted
numbers the same rounding rule, as the symbolic audit (:mod:`pdlsym_audit`).  A claim is
evaluated in each model variant of :func:`variants` and gets one verdict per variant; a
variant fitted to the very number it is judged on gets ``not-checked``.  Where a label is also
audited, the rigid value and verdict must equal the audit's (:func:`disagreements`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq

from .. import published
from ..loads import Step
from ..model import Model
from ..relaxation_time import FRACTION, relaxation_time
from ..verdicts import AGREEMENT_RTOL, NOT_CHECKED, rounds_to_printed, verdict

HOUR = 3600.0
FITTED = "as-printed, b fitted"


def step(model: Model, u0_per_h: float = published.U0_PER_H_1N) -> Step:
    """A step of the root by u0 = (u0/h) h, the paper's dimensionless displacement."""
    return Step(u0_per_h * model.h)


def inner_outer_difference(model: Model, t: float = published.FIG4_TIME) -> float:
    """(sigma_rr(b, 0, t) - sigma_rr(b1, 0, t)) / sigma_rr(b, 0, t) in percent (Fig. 4).

    Independent of t for a step load (correspondence principle: one relaxation function
    multiplies the whole elastic field)."""
    s = model.stress(np.array([model.b, model.b1]), 0.0, t, step(model)).rr
    return float((s[0] - s[1]) / s[0] * 100.0)


def force_newton(model: Model, u0_per_h: float = published.U0_PER_H_1N) -> float:
    """``abs(F)`` in N at t = 0+ for the root displaced by u0: force per unit height times h (the 2-D
    section taken as representative of the whole root, as a plane-strain model implies)."""
    return float(abs(model.reaction_force(0.0, step(model, u0_per_h))) * model.h)


def u0_per_h_for_load(model: Model, load: float) -> float:
    """The dimensionless displacement u0/h a load (N) produces at t = 0+ (the model is linear)."""
    return load * published.U0_PER_H_1N / force_newton(model, published.U0_PER_H_1N)


def b_for(target, fn, model: Model, lo: float = 0.3e-3, hi: float | None = None) -> float | None:
    """Inner radius b (thickness b1 - b held) at which fn(model) == target, or None."""
    thick = model.b1 - model.b
    hi = published.CREST_RADIUS if hi is None else hi

    def g(b):
        return fn(model.replace(b=b, b1=b + thick)) - target

    grid = np.linspace(lo, hi, 40)
    vals = [g(b) for b in grid]
    for a, c, fa, fc in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
        if np.sign(fa) != np.sign(fc):
            return float(brentq(g, a, c, xtol=1e-12))
    return None


def relaxed_fraction(model: Model, t: float) -> float:
    """``abs(sigma_rr(b, 0, t))`` / ``abs(sigma_rr(b, 0, 0+))`` for a step: the relaxation function R(t)."""
    s = model.stress(model.b, 0.0, np.array([0.0, t]), step(model)).rr
    return float(abs(s[1]) / abs(s[0]))


def time_to_fraction(model: Model, fraction: float = FRACTION) -> float | None:
    """The relaxation time of :mod:`pdlsym.relaxation_time`: first t with
    ``abs(sigma(t))`` <= fraction ``abs(sigma(0+))`` for a step load, or None within its window."""
    return relaxation_time(lambda t: relaxed_fraction(model, t), fraction)


@dataclass
class Claim:
    """One claim of the paper, evaluated in every model variant."""

    label: str
    statement: str
    paper: str
    #: computed value per model variant (keys of :func:`variants`)
    values: dict[str, Any]
    #: the values as shown in the report
    shown: dict[str, str]
    #: one verdict of :data:`pdlsym.verdicts.VERDICTS` per variant
    verdicts: dict[str, str]
    note: str = ""
    #: the printed number, when the claim is a quoted number of the transcription
    printed: float | None = field(default=None)


def variants(rigid: Model | None = None) -> dict[str, Model]:
    """The model variants every claim is evaluated with.

    * ``rigid``: the corrected boundary conditions and the default b (centre of the middle third);
    * ``as-printed``: the paper's (2.14) taken literally, same b;
    * ``as-printed, b fitted``: as-printed with b chosen so that the printed u0/h gives 1 N
      (the paper's own number; thickness held).
    """
    rigid = rigid or Model.paper()
    printed = rigid.replace(boundary="as-printed")
    b_fit = b_for(published.LOAD_1N, force_newton, printed)
    out = {"rigid": rigid, "as-printed": printed}
    if b_fit is not None:
        out[FITTED] = printed.replace(b=b_fit, b1=b_fit + (printed.b1 - printed.b))
    return out


def _claim(
    label: str,
    statement: str,
    paper: str,
    models: dict[str, Model],
    compute: Callable[[Model], Any],
    fmt: Callable[[Any], str],
    ok: Callable[[Any], bool],
    note: str = "",
    circular: Iterable[str] = (),
    printed: float | None = None,
) -> Claim:
    """Evaluate one claim in every variant; variants in ``circular`` (fitted to this very
    claim) are shown but not judged."""
    vals = {k: compute(m) for k, m in models.items()}
    circular = set(circular)
    verdicts = {k: NOT_CHECKED if k in circular else verdict(bool(ok(v))) for k, v in vals.items()}
    shown = {k: fmt(v) for k, v in vals.items()}
    return Claim(label, statement, paper, vals, shown, verdicts, note, printed)


def _number_claim(label: str, statement: str, models, compute, fmt, note="", circular=()):
    """A quoted number of the transcription: matches when it rounds to the printed digits."""
    printed = published.number(label)
    unit = published.item(label)["unit"]
    paper = f"{printed / HOUR:g} h" if unit == "s" else f"{printed:g}"
    return _claim(
        label,
        statement,
        paper + ("" if unit in ("1", "s") else f" {unit}"),
        models,
        compute,
        fmt,
        lambda v: rounds_to_printed(v, printed),
        note,
        circular,
        printed,
    )


def evaluate_claims(rigid: Model | None = None) -> list[Claim]:
    models = variants(rigid)
    rigid = models["rigid"]
    bfit = models.get(FITTED)
    fitted_note = f"; '{FITTED}' (b = {bfit.b * 1e3:.3f} mm) is fitted to u0:1N" if bfit else ""
    b_rigid = b_for(published.LOAD_1N, force_newton, rigid)
    claims = [
        _number_claim(
            "eps",
            "eps of (2.4) for the stated constants",
            models,
            lambda m: m.eps,
            lambda v: f"{v:.4e}",
            "eps depends on rho, h, E0, nu, t0 only",
        ),
        _number_claim(
            "u0:1N",
            f"a {published.LOAD_1N:g} N load gives the dimensionless displacement u0/h",
            models,
            lambda m: u0_per_h_for_load(m, published.LOAD_1N),
            lambda v: f"{v:.4g}",
            "force = reaction per unit height x h at t = 0+; default b = crest radius/sqrt(2) = "
            f"{rigid.b * 1e3:.3f} mm; rigid conditions reproduce it at b = "
            f"{(b_rigid or float('nan')) * 1e3:.3f} mm" + fitted_note,
            circular=(FITTED,),
        ),
        _number_claim(
            "u0:5N",
            f"a {published.LOAD_5N:g} N load gives the dimensionless displacement u0/h",
            models,
            lambda m: u0_per_h_for_load(m, published.LOAD_5N),
            lambda v: f"{v:.4g}",
            "linear model: 5 x the 1 N value whatever b is, so the fitted variant is not a test"
            + fitted_note,
            circular=(FITTED,),
        ),
    ]
    for nu, label in published.FIG4_DIFF_LABELS.items():
        bb = {
            k: b_for(published.FIG4_DIFF[nu], inner_outer_difference, m.replace(nu=nu))
            for k, m in models.items()
            if k != FITTED
        }
        claims.append(
            _number_claim(
                label,
                f"inner-to-outer difference of sigma_rr at t = {published.FIG4_TIME / HOUR:g} h, "
                f"nu = {nu}",
                {k: m.replace(nu=nu) for k, m in models.items()},
                inner_outer_difference,
                lambda v: f"{v:.2f} %",
                "time-independent for a step load; b reproducing the printed value: "
                + ", ".join(f"{k} {v * 1e3:.3f} mm" if v else f"{k} none" for k, v in bb.items()),
            )
        )

    claims.append(
        _number_claim(
            "relax_hours",
            "the time of the stress relaxation is about five hours",
            models,
            lambda m: time_to_fraction(m) or math.inf,
            lambda v: f"{v / HOUR:.1f} h",
            f"relaxation time = first t with |sigma(t)| <= {FRACTION:g} |sigma(0+)| "
            f"({100 * (1 - FRACTION):g} % relaxed); {100 * relaxed_fraction(rigid, 5 * HOUR):.1f} % "
            f"of the stress is left at 5 h with gamma = {published.GAMMA:g}, "
            f"tau = {published.TAU:g} s; the time dependence is the same in every variant",
        )
    )

    t = np.geomspace(1.0, 10 * HOUR, 200)

    def shape_gap(m):
        s1 = m.stress(m.b, 0.0, t, step(m, published.U0_PER_H_1N)).rr
        s5 = m.stress(m.b, 0.0, t, step(m, published.U0_PER_H_5N)).rr
        return float(np.max(np.abs(s5 / s5[0] - s1 / s1[0])))

    claims.append(
        _claim(
            "fig3:load_slower",
            "the larger the load, the longer the relaxation",
            f"{published.LOAD_5N:g} N relaxes more slowly",
            models,
            shape_gap,
            lambda v: f"max normalised gap {v:.1e}",
            lambda v: v > 1e-3,
            "a linear hereditary model scales the response with the load: its relaxation cannot "
            "depend on it",
        )
    )

    t_fig = published.FIG4_TIME

    def extrema(m):
        return m.stress(m.b, np.array([0.0, np.pi]), t_fig, step(m)).rr

    claims.append(
        _claim(
            "fig2:extrema",
            "min and max of sigma_rr on the inner surface at phi = 0 and phi = pi",
            "min at 0, max at pi",
            models,
            extrema,
            lambda v: f"{v[0]:.0f} / {v[1]:.0f} Pa",
            lambda v: v[0] < 0 < v[1],
            f"t = {t_fig / HOUR:g} h; the field is proportional to cos(phi)",
        )
    )

    def hoop(m):
        s = m.stress(np.array([m.b, m.b1]), 0.0, t_fig, step(m))
        return float(abs(s.pp[1] / s.rr[0]))

    claims.append(
        _claim(
            "fig2:outer_hoop",
            "the circular stresses at the outer surface are almost zero",
            "~0",
            models,
            hoop,
            lambda v: f"|s_pp(b1)/s_rr(b)| = {v:.3f}",
            lambda v: v < 0.05,
            "at a bonded surface e_pp = 0 but sigma_pp = lambda e_rr, large near nu = 1/2",
        )
    )

    def magnitudes(m):
        return [
            abs(float(m.replace(nu=nu).stress(m.b, 0.0, t_fig, step(m)).rr))
            for nu in published.FIG4_NU
        ]

    claims.append(
        _claim(
            "fig4:magnitude",
            "the lower Poisson's ratio, the smaller the stress magnitude",
            "decreasing",
            models,
            magnitudes,
            lambda v: " > ".join(f"{x:.0f}" for x in v) + " Pa",
            lambda v: bool(np.all(np.diff(v) < 0)),
            f"|sigma_rr(b, 0, {t_fig / HOUR:g} h)| for nu = "
            + ", ".join(f"{nu:g}" for nu in published.FIG4_NU)
            + " at the same u0",
        )
    )
    nu_low = published.number("nu:alt0.30")
    claims.append(
        _number_claim(
            "u0:ratio_nu",
            f"u0 changes about four times from nu = {nu_low:g} to {published.NU:g} at the same "
            "load [14]",
            models,
            lambda m: (
                m.replace(nu=published.NU).elastic_stiffness()
                / m.replace(nu=nu_low).elastic_stiffness()
            ),
            lambda v: f"{v:.2f}",
            f"stiffness ratio k({published.NU:g})/k({nu_low:g}) = u0({nu_low:g})/u0({published.NU:g})"
            " at equal force",
        )
    )
    return claims


def disagreements(
    claims: Sequence[Claim], audit_results: Sequence[Any], rtol: float = AGREEMENT_RTOL
) -> list[str]:
    """Where the claims (rigid variant) and the audit judge the same quoted number differently.

    ``audit_results`` are :class:`pdlsym_audit.AuditResult` (``label``, ``status``,
    ``derived_form``, ``kind``).  Every quoted number the audit recomputes must be a claim,
    every number claim must be audited, and each shared label must have the same value to
    ``rtol`` and the same verdict.  Returns one line per disagreement (empty: they agree).
    """
    numbers = {c.label: c for c in claims if c.printed is not None}
    audited = {r.label: r for r in audit_results if r.kind == "number" and r.status != NOT_CHECKED}
    out = [
        f"{lab}: recomputed by the audit, not a claim"
        for lab in sorted(set(audited) - set(numbers))
    ]
    out += [
        f"{lab}: a claim the audit does not check" for lab in sorted(set(numbers) - set(audited))
    ]
    for lab in sorted(set(numbers) & set(audited)):
        c, r = numbers[lab], audited[lab]
        value, derived = float(c.values["rigid"]), float(r.derived_form)
        if not math.isclose(value, derived, rel_tol=rtol):
            out.append(f"{lab}: claims {value!r}, audit {derived!r} (rtol {rtol:g})")
        if c.verdicts["rigid"] != r.status:
            out.append(f"{lab}: claims say {c.verdicts['rigid']!r}, the audit {r.status!r}")
    return out
