"""The paper's quantitative claims, recomputed with the runtime (no SymPy).

Each function returns plain numbers; :func:`evaluate_claims` pairs them with the paper's
values and a verdict that comes only from comparison: ``reproduced``, ``not reproduced``, or
``reproduced only with the as-printed conditions``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .loads import Step
from .model import Model

HOUR = 3600.0
#: the paper's dimensionless root displacement for 1 N and 5 N (u0/h)
U0_1N = 18.15e-6
U0_5N = 90.75e-6
FIG_TIMES_H = (0.25, 1.0, 2.0, 5.0)
FIG4_NU = (0.49, 0.45, 0.30)
FIG4_DIFF_PAPER = {0.49: 0.7, 0.45: 3.1, 0.30: 9.5}


def step(model: Model, u0_dimensionless: float = U0_1N) -> Step:
    return Step(u0_dimensionless * model.h)


def inner_outer_difference(model: Model, t: float = 2 * HOUR) -> float:
    """(sigma_rr(b, 0, t) - sigma_rr(b1, 0, t)) / sigma_rr(b, 0, t) in percent.

    Independent of t for a step load (correspondence principle: one relaxation function
    multiplies the whole elastic field)."""
    s = model.stress(np.array([model.b, model.b1]), 0.0, t, step(model)).rr
    return float((s[0] - s[1]) / s[0] * 100.0)


def force_newton(model: Model, u0_dimensionless: float = U0_1N) -> float:
    """|F| in N at t = 0+ for the root displaced by u0: force per unit height times h (the 2-D
    section taken as representative of the whole root, as a plane-strain model implies)."""
    return float(abs(model.reaction_force(0.0, step(model, u0_dimensionless))) * model.h)


def b_for(target, fn, model: Model, lo: float = 0.3e-3, hi: float = 3.9e-3) -> float | None:
    """Inner radius b (thickness b1 - b held) at which fn(model) == target, or None."""
    thick = model.b1 - model.b

    def g(b):
        return fn(model.replace(b=b, b1=b + thick)) - target

    grid = np.linspace(lo, hi, 40)
    vals = [g(b) for b in grid]
    for a, c, fa, fc in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
        if np.sign(fa) != np.sign(fc):
            return float(brentq(g, a, c, xtol=1e-12))
    return None


def relaxed_fraction(model: Model, t: float) -> float:
    """sigma(t)/sigma(0+) for a step: the relaxation function R(t)."""
    s = model.stress(model.b, 0.0, np.array([0.0, t]), step(model)).rr
    return float(s[1] / s[0])


def time_to_fraction(model: Model, fraction: float = 0.1, t_max: float = 1e9) -> float | None:
    """Time at which a step-load stress has relaxed to ``fraction`` of its initial value."""

    def g(log_t):
        return relaxed_fraction(model, float(np.exp(log_t))) - fraction

    lo, hi = np.log(1.0), np.log(t_max)
    if g(hi) > 0:
        return None
    return float(np.exp(brentq(g, lo, hi, xtol=1e-10)))


@dataclass
class Claim:
    label: str
    statement: str
    paper: str
    #: computed value per model variant (keys of :func:`variants`)
    values: dict[str, str]
    verdict: str
    note: str = ""


def variants(rigid: Model | None = None) -> dict[str, Model]:
    """The model variants every claim is evaluated with.

    * ``rigid``: the corrected boundary conditions and the default b (centre of the middle third);
    * ``as-printed``: the paper's (2.14) taken literally, same b;
    * ``as-printed, b fitted``: as-printed with b chosen so that u0 = 18.15e-6 <-> 1 N (the paper's
      own number; thickness held at 0.229 mm).
    """
    rigid = rigid or Model.paper()
    printed = rigid.replace(boundary="as-printed")
    b_fit = b_for(1.0, force_newton, printed)
    out = {"rigid": rigid, "as-printed": printed}
    if b_fit is not None:
        out["as-printed, b fitted"] = printed.replace(b=b_fit, b1=b_fit + (printed.b1 - printed.b))
    return out


def _verdict(ok: dict[str, bool]) -> str:
    if ok.get("rigid"):
        return "reproduced"
    if any(v for k, v in ok.items() if k.startswith("as-printed")):
        return "reproduced only with the as-printed conditions"
    return "not reproduced"


def _close(value: float, printed: float, decimals: int) -> bool:
    """Does ``value`` round to the printed number (half a unit of its last digit)?"""
    return abs(value - printed) <= 0.5 * 10.0 ** (-decimals) + 1e-12


def _claim(label, statement, paper, models, compute, fmt, ok, note="", circular=()) -> Claim:
    """Evaluate one claim in every variant; variants in ``circular`` (fitted to this very
    claim) are shown but do not count towards the verdict."""
    vals = {k: compute(m) for k, m in models.items()}
    verdict = _verdict({k: bool(ok(v)) for k, v in vals.items() if k not in circular})
    return Claim(label, statement, paper, {k: fmt(v) for k, v in vals.items()}, verdict, note)


def evaluate_claims(rigid: Model | None = None) -> list[Claim]:
    models = variants(rigid)
    rigid = models["rigid"]
    bfit = models.get("as-printed, b fitted")
    claims = [
        _claim(
            "eps",
            "eps is approximately 6.06e-16 for the stated constants",
            "6.06e-16",
            models,
            lambda m: m.eps,
            lambda v: f"{v:.4e}",
            lambda v: _close(v * 1e16, 6.06, 2),
            "eps depends on rho, h, E0, nu, t0 only",
        ),
        _claim(
            "u0:1N",
            "a 1 N load gives the dimensionless displacement u0 = 18.15e-6",
            "1 N",
            models,
            force_newton,
            lambda v: f"{v:.3f} N",
            lambda v: _close(v, 1.0, 2),
            "force = reaction per unit height x h at t = 0+; the default b = 3.9 mm/sqrt(2) = "
            f"{rigid.b * 1e3:.3f} mm; rigid conditions give 1 N at b = "
            f"{(b_for(1.0, force_newton, rigid) or float('nan')) * 1e3:.3f} mm"
            + (
                f"; 'b fitted' = {bfit.b * 1e3:.3f} mm is fitted to this very claim" if bfit else ""
            ),
            circular=("as-printed, b fitted",),
        ),
        _claim(
            "u0:5N",
            "5 N gives u0 = 90.75e-6, five times the 1 N displacement",
            "5 x (1 N)",
            models,
            lambda m: force_newton(m, U0_5N) / force_newton(m, U0_1N),
            lambda v: f"{v:.6f} x",
            lambda v: _close(v, 5.0, 6),
            "linear model: the ratio holds whatever b is",
        ),
    ]
    for nu in FIG4_NU:
        paper = FIG4_DIFF_PAPER[nu]
        bb = {
            k: b_for(paper, inner_outer_difference, m.replace(nu=nu))
            for k, m in models.items()
            if k != "as-printed, b fitted"
        }
        claims.append(
            _claim(
                f"fig4:diff_nu{nu:.2f}",
                f"inner-to-outer difference of sigma_rr at t = 2 h, nu = {nu}",
                f"{paper} %",
                {k: m.replace(nu=nu) for k, m in models.items()},
                inner_outer_difference,
                lambda v: f"{v:.2f} %",
                lambda v, p=paper: _close(v, p, 1),
                "time-independent for a step load; b reproducing the printed value: "
                + ", ".join(f"{k} {v * 1e3:.3f} mm" if v else f"{k} none" for k, v in bb.items()),
            )
        )

    t90 = time_to_fraction(rigid, 0.1)
    claims.append(
        _claim(
            "relax_hours",
            "stresses relax within about five hours",
            "~5 h",
            models,
            lambda m: relaxed_fraction(m, 5 * HOUR),
            lambda v: f"{v * 100:.1f} % left at 5 h",
            lambda v: v < 0.1,
            (f"90 % relaxation takes {t90 / HOUR:.0f} h" if t90 else "never 90 % relaxed")
            + " with gamma = 0.3, tau = 550 s; the time dependence is the same in every variant",
        )
    )

    t = np.geomspace(1.0, 10 * HOUR, 200)

    def shape_gap(m):
        s1 = m.stress(m.b, 0.0, t, step(m, U0_1N)).rr
        s5 = m.stress(m.b, 0.0, t, step(m, U0_5N)).rr
        return float(np.max(np.abs(s5 / s5[0] - s1 / s1[0])))

    claims.append(
        _claim(
            "fig3:load_slower",
            "the larger the load, the longer the relaxation",
            "5 N relaxes more slowly",
            models,
            shape_gap,
            lambda v: f"max normalised gap {v:.1e}",
            lambda v: v > 1e-3,
            "a linear hereditary model scales the response with the load: its relaxation cannot depend on it",
        )
    )

    def extrema(m):
        return m.stress(m.b, np.array([0.0, np.pi]), 2 * HOUR, step(m)).rr

    claims.append(
        _claim(
            "fig2:extrema",
            "min and max of sigma_rr on the inner surface at phi = 0 and phi = pi",
            "min at 0, max at pi",
            models,
            extrema,
            lambda v: f"{v[0]:.0f} / {v[1]:.0f} Pa",
            lambda v: v[0] < 0 < v[1],
            "t = 2 h; the field is proportional to cos(phi)",
        )
    )

    def hoop(m):
        s = m.stress(np.array([m.b, m.b1]), 0.0, 2 * HOUR, step(m))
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
            abs(float(m.replace(nu=nu).stress(m.b, 0.0, 2 * HOUR, step(m)).rr)) for nu in FIG4_NU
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
            "|sigma_rr(b, 0, 2 h)| for nu = 0.49, 0.45, 0.30 at the same u0",
        )
    )
    claims.append(
        _claim(
            "u0:ratio_nu",
            "u0 changes about four times from nu = 0.30 to 0.49 at the same load [14]",
            "~4",
            models,
            lambda m: (
                m.replace(nu=0.49).elastic_stiffness() / m.replace(nu=0.30).elastic_stiffness()
            ),
            lambda v: f"{v:.2f}",
            lambda v: abs(v - 4) < 0.5,
            "stiffness ratio k(0.49)/k(0.30) = u0(0.30)/u0(0.49) at equal force",
        )
    )
    return claims
