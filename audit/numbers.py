"""Checkers of the quoted numbers: recomputed from the paper's constants (eps of (2.4),
u0 for 1 N and 5 N, the Fig. 4 differences), inputs stated as not derivable.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mpmath as mp
import sympy as sp
from pdlsym_derivation import symbols as S
from pdlsym_derivation.paper import PrintedItem

from pdlsym import published
from pdlsym.relaxation_time import FRACTION, relaxation_time
from pdlsym.verdicts import NOT_CHECKED, printed_tolerance, rounds_to_printed, verdict

from .rabotnov import kernel_transform
from .references import Context
from .results import AuditResult, make_result
from .vocab import Kstar, gamma_, latex_of, p, tau_eps, to_vocab_source

#: the paper's quoted inputs (SI) used to recompute the quoted numbers, read from the
#: transcription by pdlsym.published (the same numbers the runtime uses)
PAPER_CONSTANTS: dict[str, float] = {
    "E0": published.E0,
    "nu": published.NU,
    "h": published.ROOT_HEIGHT,  # length scale of (2.4)
    "rho": published.DENSITY,
    "t0": published.T0,  # characteristic time of (2.4)
    "thickness": published.THICKNESS,  # b1 - b (dimensional)
    "crest_radius": published.CREST_RADIUS,  # root radius at the alveolar crest
    "load_1N": published.LOAD_1N,
    "load_5N": published.LOAD_5N,
    "gamma": published.GAMMA,  # kernel after the Rabotnov function
    "tau_eps": published.TAU,
}


def default_inner_radius() -> float:
    """Dimensionless inner radius b: circular paraboloid r(z) = R sqrt(z/H) at z = H/2."""
    c = PAPER_CONSTANTS
    return c["crest_radius"] * math.sqrt(0.5) / c["h"]


class _Elastic:
    """Order-0 (elastic) annulus fields for unit dimensionless u0, evaluated with mpmath."""

    def __init__(self, d: Any):
        cv = d.constant_values()
        g = {k: v for k, v in cv.items() if str(k).startswith("gamma")}
        st = d.fields[0].stress
        self.fn = {
            key: sp.lambdify((S.r, S.b, S.b1, S.nu), st[key].subs(g), "mpmath")
            for key in ("rr", "rp")
        }

    def stress(self, key: str, rad: Any, bv: Any, nuv: Any) -> Any:
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            bb = mp.mpf(bv)
            return self.fn[key](mp.mpf(rad), bb, bb + mp.mpf(c["thickness"]) / c["h"], mp.mpf(nuv))

    def u0_for_load(self, load: float, bv: Any, nuv: float) -> Any:
        """u0 = F / stiffness, total force F = F' h, F' = -int (s_rr cos - s_rp sin) b0 dphi."""
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            srr = self.stress("rr", bv, bv, nuv)
            srp = self.stress("rp", bv, bv, nuv)
            stiffness = -mp.pi * c["E0"] * (srr - srp) * mp.mpf(bv) * c["h"] ** 2
            return load / stiffness

    def rel_difference(self, bv: Any, nuv: float) -> Any:
        c = PAPER_CONSTANTS
        with mp.workdps(40):
            b1v = mp.mpf(bv) + mp.mpf(c["thickness"]) / c["h"]
            inner = self.stress("rr", bv, bv, nuv)
            outer = self.stress("rr", b1v, bv, nuv)
            return (inner - outer) / inner * 100


def _elastic(ctx: Context) -> _Elastic:
    return ctx.refs.cached("elastic", lambda: _Elastic(ctx.d))


def _solve_b(
    fn: Callable[[Any], Any], target: float, lo: float = 0.002, hi: float = 2.0
) -> list[float]:
    """Radii b in [lo, hi] (log grid, then a bracketed secant) with fn(b) = target."""
    grid = [lo * (hi / lo) ** (k / 24) for k in range(25)]
    vals = [float(fn(x)) - target for x in grid]
    roots = []
    for k in range(24):
        if vals[k] == 0 or vals[k] * vals[k + 1] < 0:
            with mp.workdps(20):
                root = mp.findroot(
                    lambda x: fn(x) - target, (grid[k], grid[k + 1]), solver="anderson"
                )
            roots.append(float(root))
    return roots


def _b_text(roots: list[float]) -> str:
    h_mm = PAPER_CONSTANTS["h"] * 1e3
    if not roots:
        return "no inner radius b in [0.002, 2] (dimensionless) reproduces it"
    return "reproduced with b = " + ", ".join(f"{x:.4g} (b0 = {x * h_mm:.3g} mm)" for x in roots)


def _number_result(item: PrintedItem, value: float, note: str) -> AuditResult:
    tol = printed_tolerance(item.value)
    status = verdict(rounds_to_printed(value, item.value))
    unit = "" if item.unit in ("1", "", None) else f" {item.unit}"
    note = f"recomputed {value:.6g}{unit} (printed {item.value!r}{unit} ± {tol:.2g}); " + note
    return make_result(item, status, note, float(value), derived_latex=latex_of(sp.Float(value, 6)))


def check_eps(ctx: Context, item: PrintedItem) -> AuditResult:
    c = PAPER_CONSTANTS
    vals = {S.rho: c["rho"], S.h: c["h"], S.E0: c["E0"], S.t0: c["t0"], S.nu: c["nu"]}
    with mp.workdps(30):
        value = float(sp.N(ctx.d.motion.eps_definition.subs(vals), 30))
    return _number_result(
        item,
        value,
        "derived eps = rho h^2 (1+nu)(1-2nu)/(E0 t0^2) with "
        f"rho = {c['rho']:g} kg/m^3, h = {c['h'] * 1e3:g} mm, E0 = {c['E0'] / 1e3:g} kPa, "
        f"nu = {c['nu']:g}, t0 = {c['t0'] / 3600:g} h",
    )


def check_u0(ctx: Context, item: PrintedItem, load: float) -> AuditResult:
    el = _elastic(ctx)
    c = PAPER_CONSTANTS
    bdef = default_inner_radius()
    value = float(el.u0_for_load(load, bdef, c["nu"]))
    roots = _solve_b(lambda x: el.u0_for_load(load, x, c["nu"]), item.value)
    note = (
        f"elastic order-0 annulus, plane strain, nu = {c['nu']}, b = {bdef:.4g} "
        f"({c['crest_radius'] * 1e3:g} mm sqrt(1/2): paraboloid, middle of the root), "
        f"b1 = b + {c['thickness'] * 1e3:g} mm/h; reaction force per unit height "
        f"F' = -int (sigma_rr cos - sigma_rphi sin) b0 dphi at the root, total force assumed F' h "
        f"(load {load:g} N); printed value {_b_text(roots)}"
    )
    return _number_result(item, value, note)


def check_u0_ratio(ctx: Context, item: PrintedItem) -> AuditResult:
    el = _elastic(ctx)
    bdef = default_inner_radius()
    lo, hi = published.number("nu:alt0.30"), PAPER_CONSTANTS["nu"]  # "from 0.30 to 0.49"
    value = float(el.u0_for_load(1.0, bdef, lo) / el.u0_for_load(1.0, bdef, hi))
    return _number_result(
        item,
        value,
        f"u0(nu = {lo:g})/u0(nu = {hi:g}) at equal load, same 2-D model and b = {bdef:.4g} "
        "(independent of E0 and of the F' h assumption); the print quotes [14]",
    )


def check_difference(ctx: Context, item: PrintedItem, nuv: float) -> AuditResult:
    el = _elastic(ctx)
    bdef = default_inner_radius()
    value = float(el.rel_difference(bdef, nuv))
    roots = _solve_b(lambda x: el.rel_difference(x, nuv), item.value)
    note = (
        f"(sigma_rr(b) - sigma_rr(b1))/sigma_rr(b) at phi = 0, nu = {nuv}, b = {bdef:.4g}, "
        f"b1 = b + {PAPER_CONSTANTS['thickness'] * 1e3:g} mm/h; at order eps^0 sigma = E0 S1(r) g(t), so the ratio does not depend "
        f"on t (correspondence principle; O(eps) ~ 1e-16 corrections); printed value {_b_text(roots)}"
    )
    return _number_result(item, value, note)


def _relaxation_ratio(ctx: Context) -> Callable[[float], Any]:
    """|sigma(t)| / |sigma(0+)| for a step load, by inverting the derived Laplace factor.

    At order eps^0 the stress is E0 S1(r) g(t) with g* = -f(p) u0*(p) (Sec. 2, (2.8): the
    hereditary bracket transforms to -f W), u0* = 1/p for a step, and K*(p) that of the
    runtime's kernel with the paper's gamma and tau; sigma(0+) is lim p g*(p) as p -> oo.
    """
    f_sym, f_def = ctx.refs.f_definition()
    c = PAPER_CONSTANTS
    vals = {gamma_: sp.nsimplify(c["gamma"]), tau_eps: sp.nsimplify(c["tau_eps"])}
    g_hat = (-f_def / p).subs(Kstar, kernel_transform()).subs(vals)
    g0 = sp.limit(p * g_hat, p, sp.oo)
    fn = sp.lambdify(p, g_hat / g0, "mpmath")

    def ratio(t: float) -> Any:
        with mp.workdps(30):
            return abs(mp.invertlaplace(fn, t, method="talbot"))

    return ratio


def check_relaxation_time(ctx: Context, item: PrintedItem) -> AuditResult:
    ratio = _relaxation_ratio(ctx)
    value = relaxation_time(ratio)
    if value is None:
        return make_result(item, NOT_CHECKED, f"|sigma(t)| stays above {FRACTION:g} |sigma(0+)|")
    c = PAPER_CONSTANTS
    return _number_result(
        item,
        value,
        f"relaxation time = first t with |sigma(t)| <= {FRACTION:g} |sigma(0+)| for a step "
        f"({value / 3600:.1f} h; {100 * float(ratio(item.value)):.1f} % left at "
        f"{item.value / 3600:g} h): order eps^0 stress ~ L^-1[-f(p)/p], K*(p) = "
        f"{to_vocab_source(kernel_transform())}, gamma = {c['gamma']:g}, "
        f"tau_eps = {c['tau_eps']:g} s, by mpmath (Talbot, 30 digits)",
    )


INPUT_REASONS = {
    "gamma": "kernel parameter quoted from [19], not derivable",
    "tau_eps": "kernel parameter quoted from [19], not derivable",
    "E0": "material input (literature value), not derivable",
    "nu": "material input (literature value), not derivable",
    "E:sec2.1": "material input (repeats E0), not derivable",
    "nu:sec2.1": "material input (repeats nu), not derivable",
    "rho": "material input quoted from [28], not derivable",
    "h": "geometric input, not derivable",
    "h:sec2.1": "geometric input (repeats h), not derivable",
    "thickness": "geometric input quoted from [15], not derivable",
    "thickness:sec2.1": "geometric input (repeats thickness), not derivable",
    "crest_radius": "geometric input quoted from [15], not derivable",
    "crest_radius:sec2.1": "geometric input (repeats crest_radius), not derivable",
    "t0": "choice of the time scale, not derivable",
    "t1": "plot time of Fig. 2, a choice",
    "t2": "plot time of Fig. 2, a choice",
    "t3": "plot time of Fig. 2, a choice",
    "t4": "plot time of Fig. 2, a choice",
    "fig4:t3": "plot time of Fig. 4, a choice",
    "load:1N": "load value, an input (used by the u0 recomputation)",
    "load:5N": "load value, an input (used by the u0 recomputation)",
    "nu:lowest": "literature range quoted from [1, 22-24], not derivable",
    "E:lowest": "literature range quoted from [1, 22-24], not derivable",
    "nu:alt0.30": "Poisson's ratio chosen for Fig. 4, an input",
    "nu:alt0.45": "Poisson's ratio chosen for Fig. 4, an input",
}

_INPUT_CONSTANT = {
    "E0": "E0",
    "E:sec2.1": "E0",
    "nu": "nu",
    "nu:sec2.1": "nu",
    "rho": "rho",
    "h": "h",
    "h:sec2.1": "h",
    "thickness": "thickness",
    "thickness:sec2.1": "thickness",
    "crest_radius": "crest_radius",
    "crest_radius:sec2.1": "crest_radius",
    "t0": "t0",
    "load:1N": "load_1N",
    "load:5N": "load_5N",
}


def check_input(ctx: Context, item: PrintedItem) -> AuditResult:
    note = INPUT_REASONS[item.label]
    key = _INPUT_CONSTANT.get(item.label)
    if key is not None:
        used = PAPER_CONSTANTS[key]
        if item.kind == "number" and not math.isclose(item.value, used, rel_tol=1e-12):
            note += (
                f"; NOTE the audit's recomputations use {used!r}, not the printed {item.value!r}"
            )
        else:
            note += "; the audit's recomputations use this value"
    return make_result(item, NOT_CHECKED, note, None)


def not_printed(ctx: Context, item: PrintedItem) -> AuditResult:
    return make_result(
        item,
        NOT_CHECKED,
        "not printed in the paper: nothing to compare (the kernel transform used by the "
        f"runtime is K*(p) = {to_vocab_source(kernel_transform())})",
        None,
    )
