"""Prony series for FE codes: a non-negative exponential approximation of a kernel's
relaxation function, with its maximum error, and writers for FEBio and Abaqus.

FE codes have no fractional (Mittag-Leffler) kernel.  :func:`prony` approximates the
relaxation function R(t) of any pdlsym kernel on a time range by

    R_P(t) = g_inf + sum_i g_i exp(-t/tau_i),   g_i >= 0,  g_inf >= 0,  g_inf + sum g_i = 1

(so R_P(0) = R(0+) = 1: the FE elastic modulus is the instantaneous one, E0).  The times are
optimised by variable projection (the moduli are a non-negative linear least-squares problem
for given times, :func:`scipy.optimize.nnls`, the times a smooth least-squares problem,
:func:`scipy.optimize.least_squares`); the moduli are then the exact minimax solution for
those times, a linear programme (:func:`scipy.optimize.linprog`), so ``max_error`` is the
smallest ``max abs(R - R_P)`` on the sampled range that these times allow.

Writers:

* FEBio ``<material type="viscoelastic">``: G(t) = g0 + sum_i g_i exp(-t/t_i) multiplies the
  stress of the nested elastic material; FEBio holds at most 6 terms (g1..g6, t1..t6).
* Abaqus ``*VISCOELASTIC, TIME=PRONY``: lines g_i, k_i, tau_i with
  g_R(t) = 1 - sum g_i (1 - exp(-t/tau_i)); the PDL law (2.1) relaxes E at constant nu, so
  k_i = g_i; use ``*ELASTIC, MODULI=INSTANTANEOUS`` with E0.
* CSV: ``term,g,tau_s`` with the equilibrium as term 0 (tau = inf).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from ._atomic import save_figure, write_text
from ._plotting import PALETTE, new_figure
from .inversion import invert
from .kernels import Kernel, Prony

__all__ = ["FEBIO_MAX_TERMS", "FORMATS", "PronySeries", "prony", "read_abaqus", "read_febio"]

#: FEBio's viscoelastic material holds g1..g6, t1..t6
FEBIO_MAX_TERMS = 6
FORMATS = ("febio", "abaqus", "csv")
#: default range: 1 s to 5 h (the duration of the longest PDL creep curves)
DEFAULT_RANGE = (1.0, 5 * 3600.0)


def _relaxation(kernel: Kernel, t: NDArray[np.float64]) -> NDArray[np.float64]:
    try:
        return np.asarray(kernel.relaxation(t), dtype=float)
    except NotImplementedError:  # no closed form: invert (1 - K*)/p on the contour
        return np.asarray(invert(kernel.relaxation_transform, t), dtype=float)


@dataclass(frozen=True)
class PronySeries:
    """A non-negative Prony series approximating ``source`` on ``t_range``.

    Attributes
    ----------
    moduli, times : tuple of float
        g_i (fractions of E0) and tau_i (s), sorted by time.
    equilibrium : float
        g_inf = 1 - sum g_i.
    max_error : float
        ``max abs(R - R_P)`` over the sampled range (R(0+) = 1, so also relative to E0).
    t_range : (float, float)
        The range in s.
    source : str
        repr of the approximated kernel.
    t_check, error : ndarray
        The sample times (log-spaced) and R - R_P there.
    """

    moduli: tuple[float, ...]
    times: tuple[float, ...]
    equilibrium: float
    max_error: float
    t_range: tuple[float, float]
    source: str
    t_check: NDArray[np.float64]
    error: NDArray[np.float64]

    @property
    def terms(self) -> int:
        return len(self.moduli)

    def kernel(self) -> Prony:
        """The series as a pdlsym :class:`~pdlsym.Prony` kernel."""
        return Prony(self.moduli, self.times)

    def relaxation(self, t: ArrayLike) -> Any:
        """R_P(t) = g_inf + sum g_i exp(-t/tau_i)."""
        x = _v.times(t)
        out = np.full(x.shape, self.equilibrium)
        for g, tau in zip(self.moduli, self.times, strict=True):
            out = out + g * np.exp(-x / tau)
        return out

    # ------------------------------------------------------------------ writers
    def _header(self, lead: str) -> list[str]:
        a, b = self.t_range
        return [
            f"{lead} pdlsym Prony series ({self.terms} terms) of {self.source}",
            f"{lead} on {a:g} s .. {b:g} s: max |R - R_Prony| = {self.max_error:.3e} "
            "(R(0+) = 1, normalised: equilibrium + sum of moduli = 1)",
        ]

    def to_febio(
        self, E0: float | None = None, nu: float | None = None, name: str = "PDL", mat_id: int = 1
    ) -> str:
        """FEBio ``<material type="viscoelastic">`` block (<= 6 terms).

        With ``E0`` (Pa) and ``nu`` an ``isotropic elastic`` material is nested (the
        instantaneous response: g0 + sum g_i = 1); otherwise a placeholder comment.
        """
        if self.terms > FEBIO_MAX_TERMS:
            raise ValueError(
                f"terms={self.terms} is out of range for FEBio: need terms <= {FEBIO_MAX_TERMS} "
                "(its viscoelastic material holds g1..g6, t1..t6)"
            )
        lines = [f"<!--{h[4:]} -->" for h in self._header("    ")]
        lines.append(
            "<!-- FEBio: G(t) = g0 + sum g_i exp(-t/t_i) scales the elastic stress; t_i in s -->"
        )
        lines.append(f'<material id="{int(mat_id)}" name="{name}" type="viscoelastic">')
        lines.append(f"\t<g0>{self.equilibrium!r}</g0>")
        for i, (g, tau) in enumerate(zip(self.moduli, self.times, strict=True), 1):
            lines.append(f"\t<g{i}>{g!r}</g{i}>")
            lines.append(f"\t<t{i}>{tau!r}</t{i}>")
        if E0 is not None and nu is not None:
            lines.append('\t<elastic type="isotropic elastic">')
            lines.append(f"\t\t<E>{_v.real('E0', E0)!r}</E>")
            lines.append(f"\t\t<v>{_v.real('nu', nu)!r}</v>")
            lines.append("\t</elastic>")
        else:
            lines.append("\t<!-- nest the elastic material here, with E = E0 (instantaneous) -->")
        lines.append("</material>")
        return "\n".join(lines) + "\n"

    def to_abaqus(self) -> str:
        """Abaqus ``*VISCOELASTIC, TIME=PRONY`` table: g_i, k_i = g_i, tau_i per line."""
        lines = self._header("**")
        lines.append("** with *ELASTIC, MODULI=INSTANTANEOUS (E = E0); k_i = g_i (nu constant)")
        lines.append("*VISCOELASTIC, TIME=PRONY")
        for g, tau in zip(self.moduli, self.times, strict=True):
            lines.append(f"{g!r}, {g!r}, {tau!r}")
        return "\n".join(lines) + "\n"

    def to_csv(self) -> str:
        """``term,g,tau_s``: term 0 is the equilibrium (tau = inf)."""
        lines = self._header("#")
        lines.append("term,g,tau_s")
        lines.append(f"0,{self.equilibrium!r},inf")
        for i, (g, tau) in enumerate(zip(self.moduli, self.times, strict=True), 1):
            lines.append(f"{i},{g!r},{tau!r}")
        return "\n".join(lines) + "\n"

    def format(self, fmt: str, **kw: Any) -> str:
        if fmt not in FORMATS:
            raise ValueError(f"format={fmt!r} is invalid: need one of {', '.join(FORMATS)}")
        return {"febio": self.to_febio, "abaqus": self.to_abaqus, "csv": self.to_csv}[fmt](**kw)

    def write(self, path, fmt: str, **kw: Any) -> None:
        """Write ``format(fmt)`` to ``path`` atomically."""
        write_text(path, self.format(fmt, **kw))

    def plot(self, path=None, ax=None):
        """The error curve R - R_P against log time (saved atomically if ``path``)."""
        if ax is None:
            ax = new_figure(figsize=(6.4, 3.6), pyplot=path is None).subplots()
        fig = ax.figure
        ax.semilogx(self.t_check, self.error, "-", color=PALETTE[0])
        ax.axhline(0.0, color="k", lw=0.5)
        for s in (-1, 1):
            ax.axhline(s * self.max_error, color=PALETTE[1], lw=0.5, ls="--")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("R - R_Prony")
        ax.set_title(f"{self.terms}-term Prony series: max error {self.max_error:.2e}", fontsize=9)
        fig.tight_layout()
        if path is not None:
            save_figure(fig, path)
        return fig


def prony(
    kernel: Kernel,
    terms: int = 6,
    t_range: tuple[float, float] = DEFAULT_RANGE,
    *,
    points: int = 400,
) -> PronySeries:
    """Non-negative Prony series of ``kernel``'s relaxation function on ``t_range`` (s).

    Parameters
    ----------
    kernel : Kernel
        Any pdlsym kernel (closed-form relaxation where it has one, else the contour).
    terms : int
        Number of exponentials, 1 <= terms <= 30.
    t_range : (t_min, t_max)
        Range in s, 0 < t_min < t_max; the error is measured on ``points`` log-spaced times.
    points : int
        Number of those times (default 400).

    Returns
    -------
    PronySeries
    """
    from scipy import optimize  # imported when used: `pdlsym prony --help` stays fast

    if not isinstance(kernel, Kernel):
        raise ValueError(f"kernel={kernel!r} is invalid: need a pdlsym Kernel")
    if isinstance(terms, bool) or not isinstance(terms, int | np.integer) or not 1 <= terms <= 30:
        raise ValueError(f"terms={terms!r} is out of range: need an integer 1 <= terms <= 30")
    try:
        a, b = (float(x) for x in t_range)
    except (TypeError, ValueError):
        raise ValueError(f"t_range={t_range!r} is invalid: need (t_min, t_max) in s") from None
    if not (math.isfinite(a) and math.isfinite(b) and 0 < a < b):
        raise ValueError(f"t_range={t_range!r} is out of range: need 0 < t_min < t_max < inf")
    if isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 4 * terms:
        raise ValueError(f"points={points!r} is out of range: need an integer >= 4*terms")
    t = np.geomspace(a, b, int(points))
    R = _relaxation(kernel, t)
    target = R - 1.0  # R_P - 1 = sum g_i (exp(-t/tau_i) - 1)

    def design(logtau):
        return np.expm1(-t[:, None] / np.exp(logtau)[None, :])

    def varpro(logtau):
        A = design(logtau)
        g, _ = optimize.nnls(A, target)
        return A @ g - target

    # times from well below t_min (absorbing the fast initial drop) to above t_max
    lo, hi = math.log(a) - math.log(100.0), math.log(b) + math.log(100.0)
    x0 = np.linspace(math.log(a), math.log(b), int(terms))
    best = optimize.least_squares(varpro, x0, bounds=(lo, hi), x_scale=1.0, max_nfev=400)
    logtau = np.sort(best.x)
    g, err = _minimax(design(logtau), target)
    order = np.argsort(logtau)
    keep = g[order] > 0
    moduli = tuple(float(v) for v in g[order][keep])
    times = tuple(float(v) for v in np.exp(logtau[order])[keep])
    if not moduli:  # an elastic kernel: one term of zero modulus is not a series
        moduli, times = (0.0,), (float(math.sqrt(a * b)),)
    eq = max(0.0, 1.0 - math.fsum(moduli))
    Rp = eq + sum(gi * np.exp(-t / ti) for gi, ti in zip(moduli, times, strict=True))
    e = R - Rp
    return PronySeries(
        moduli=moduli,
        times=times,
        equilibrium=eq,
        max_error=float(np.max(np.abs(e))),
        t_range=(a, b),
        source=repr(kernel),
        t_check=t,
        error=e,
    )


def _minimax(A: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """min_g max_j |A g - b|, g >= 0, sum g <= 1: a linear programme in (g, e)."""
    from scipy import optimize

    m, n = A.shape
    c = np.zeros(n + 1)
    c[-1] = 1.0
    ones = np.ones((m, 1))
    A_ub = np.vstack(
        [np.hstack([A, -ones]), np.hstack([-A, -ones]), np.hstack([np.ones((1, n)), [[0.0]]])]
    )
    b_ub = np.concatenate([b, -b, [1.0]])
    res = optimize.linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=[(0, None)] * (n + 1), method="highs")
    if not res.success:  # pragma: no cover - the LP is always feasible (g = 0)
        raise RuntimeError(f"minimax Prony moduli: {res.message}")
    x = np.asarray(res.x)
    return np.maximum(x[:n], 0.0), float(x[-1])


# --------------------------------------------------------------------------- readers


def read_febio(text: str) -> tuple[float, tuple[float, ...], tuple[float, ...]]:
    """(g0, moduli, times) from a FEBio viscoelastic ``<material>`` block (the XML parser)."""
    root = ET.fromstring(text)
    mat = root if root.tag == "material" else root.find(".//material")
    if mat is None or mat.get("type") != "viscoelastic":
        raise ValueError("text has no <material type='viscoelastic'> element")
    g0 = float(mat.findtext("g0", "1"))
    g, tau = [], []
    for i in range(1, FEBIO_MAX_TERMS + 1):
        gi, ti = mat.findtext(f"g{i}"), mat.findtext(f"t{i}")
        if gi is None:
            break
        if ti is None:
            raise ValueError(f"<g{i}> has no <t{i}>: every FEBio term needs its time")
        g.append(float(gi))
        tau.append(float(ti))
    return g0, tuple(g), tuple(tau)


def read_abaqus(text: str) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """(g, k, tau) from the data lines after ``*VISCOELASTIC, TIME=PRONY``."""
    lines = [ln.strip() for ln in text.splitlines()]
    try:
        start = next(
            i
            for i, ln in enumerate(lines)
            if re.match(r"^\*viscoelastic\s*,.*time\s*=\s*prony", ln, re.I)
        )
    except StopIteration:
        raise ValueError("text has no *VISCOELASTIC, TIME=PRONY keyword line") from None
    g, k, tau = [], [], []
    for ln in lines[start + 1 :]:
        if not ln or ln.startswith("**"):
            continue
        if ln.startswith("*"):
            break
        a, b, c = (float(x) for x in ln.split(",")[:3])
        g.append(a)
        k.append(b)
        tau.append(c)
    return tuple(g), tuple(k), tuple(tau)
