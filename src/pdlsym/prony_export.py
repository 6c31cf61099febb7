"""Prony series for FE codes: a non-negative exponential approximation of a kernel's
relaxation function, with its maximum error, and writers and readers for FEBio, Abaqus and
ANSYS.

FE codes have no fractional (Mittag-Leffler) kernel.  :func:`prony` approximates the
relaxation function R(t) of any pdlsym kernel on a time range by

    R_P(t) = g_inf + sum_i g_i exp(-t/tau_i),   g_i >= 0,  g_inf >= 0,  g_inf + sum g_i = 1

(so R_P(0) = R(0+) = 1: the FE elastic modulus is the instantaneous one, E0).  The times are
optimised by variable projection (the moduli are a non-negative linear least-squares problem
for given times, :func:`scipy.optimize.nnls`, the times a smooth least-squares problem,
:func:`scipy.optimize.least_squares`); the moduli are then the exact minimax solution for
those times, a linear programme (:func:`scipy.optimize.linprog`).

Besides R on the range, the series matches the ramp integral I(t) = int_0^t R(s) ds there
(the stress of a strain ramp from t = 0, over E0 times the strain rate), as the relative
error weighted by ``ramp_weight``: the relaxation samples see R on the range only, but an FE
model starts at t = 0, and its creep under a held force depends on R before the range too
(through the Volterra inverse of R).  A series fitted to R alone on 60 s .. 5 h matched the
relaxation to 7e-5 and mispredicted the creep by 1.4e-2, because how it fell from 1 to
R(60 s) was left free; with the ramp rows (weight 0.1) 1.1e-4 and 4.0e-4 (docs/fitting.md).
``max_error`` is the relaxation error, ``ramp_error`` the largest relative error of I.

Shear and bulk.  E0 and nu are the instantaneous (t = 0+) Young's modulus and Poisson's
ratio, ``mu0 = E0/(2(1+nu))`` and ``K0 = E0/(3(1-2nu))``; the shear modulus relaxes as
``mu(t) = mu0 R_shear(t)``, the bulk modulus as ``K(t) = K0 R_bulk(t)``.  Every FE writer
takes ``bulk``:

* ``"same"`` (default): one kernel, ``R_bulk = R_shear`` -- the whole modulus E(t) relaxes at
  constant nu, the PDL law (2.1) of the paper;
* ``"elastic"``: ``R_bulk = 1``, shear-only relaxation (what FE codes usually do);
* a :class:`PronySeries` (or :class:`PronyTerms`): its own bulk series.

Writers (each block starts with comment lines naming the source kernel, the error, the bulk
choice and which modulus the elastic block holds -- always the instantaneous one):

* FEBio (FEBio User's Manual, sections "Viscoelastic" and "Uncoupled Viscoelastic"):
  ``"same"`` gives ``<material type="viscoelastic">``, G(t) = g0 + sum_i g_i exp(-t/t_i)
  multiplying the stress of a nested ``isotropic elastic`` material (E = E0, v = nu);
  ``"elastic"`` gives ``<material type="uncoupled viscoelastic">``, G(t) multiplying the
  deviatoric stress only, with a nested ``Mooney-Rivlin`` material ``c1 = mu0/2, c2 = 0,
  k = K0`` (its small-strain shear modulus is 2(c1 + c2), its volumetric energy
  U(J) = k/2 (ln J)^2, bulk modulus k); a separate bulk series cannot be expressed (a
  ValueError).  FEBio holds at most 6 terms (g1..g6, t1..t6).  Here g0 = g_inf, so
  g0 + sum g_i = 1 and the nested modulus is the instantaneous one.  FEBio's default is
  g0 = 1: a user who keeps g0 = 1 and copies only the g_i makes G(0) = 1 + sum g_i, i.e.
  the nested modulus becomes the equilibrium one and the response is too stiff by the
  factor (1 + sum g_i) if E0 is nested.
* Abaqus (Abaqus Analysis User's Guide, "Time domain viscoelasticity"):
  ``*VISCOELASTIC, TIME=PRONY`` lines g_i, k_i, tau_i with
  g_R(t) = 1 - sum g_i (1 - exp(-t/tau_i)), k_R(t) likewise with k_i; ``"same"`` writes
  k_i = g_i, ``"elastic"`` k_i = 0, a bulk series the union of both time sets with a zero
  where a term is absent; with E0 and nu ``*ELASTIC, MODULI=INSTANTANEOUS`` (Abaqus's default,
  LONG TERM, would read E as the equilibrium modulus).
* ANSYS (Mechanical APDL Material Reference, "Viscoelasticity", Prony series):
  ``TB,PRONY,mat,,n,SHEAR`` and ``TB,PRONY,mat,,n,BULK`` tables of ``TBDATA`` pairs
  (a_i, tau_i), G(t) = G0 (a_inf + sum a_i exp(-t/tau_i)) with a_inf = 1 - sum a_i, and
  likewise K(t); G0 and K0 are the instantaneous moduli from ``MP,EX`` and ``MP,PRXY``;
  ``"elastic"`` writes no BULK table (the bulk response stays elastic).
* CSV: ``term,g,tau_s`` with the equilibrium as term 0 (tau = inf).

An equilibrium fraction g_inf below 1e-3 gives an :class:`EquilibriumWarning` (FE codes need a
solid equilibrium modulus).  E0 and nu are checked: 0 < E0 < inf and -1 < nu < 0.5 (the
compressible isotropic range, as :class:`pdlsym.Model` requires; nu = 0.5 makes K0
infinite).  Readers (:func:`read_febio`, :func:`read_abaqus`, :func:`read_ansys`) parse the
blocks back into an :class:`FEMaterial`.
"""

from __future__ import annotations

import math
import re
import reprlib
import unicodedata
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from ._atomic import save_figure, write_text
from ._plotting import PALETTE, new_figure
from .inversion import invert
from .kernels import Kernel, Prony

__all__ = [
    "ANSYS_MAX_TERMS",
    "BULK_CHOICES",
    "EQUILIBRIUM_MIN",
    "FEBIO_MAX_TERMS",
    "FORMATS",
    "RAMP_WEIGHT",
    "EquilibriumWarning",
    "FEMaterial",
    "PronySeries",
    "PronyTerms",
    "check_terms",
    "elastic_moduli",
    "prony",
    "read_abaqus",
    "read_ansys",
    "read_febio",
]

#: FEBio's viscoelastic materials hold g1..g6, t1..t6
FEBIO_MAX_TERMS = 6
#: ANSYS's TB,PRONY holds at most 100 pairs
ANSYS_MAX_TERMS = 100
FORMATS = ("febio", "abaqus", "ansys", "csv")
#: the named bulk responses of the FE writers (or a PronyTerms of its own)
BULK_CHOICES = ("same", "elastic")
#: below this equilibrium fraction g_inf the FE writers warn (EquilibriumWarning)
EQUILIBRIUM_MIN = 1e-3
#: default range: 1 s to 5 h (the duration of the longest PDL creep curves)
DEFAULT_RANGE = (1.0, 5 * 3600.0)
#: weight of the ramp integral's relative error against the relaxation error in the minimax
#: (0: the relaxation alone); 0.1 keeps the relaxation error within 1.4x of its optimum on
#: the cases of docs/fitting.md and brings the predicted creep to ~3x the relaxation error
RAMP_WEIGHT = 0.1
_NU_RANGE = "-1 < nu < 0.5"


class EquilibriumWarning(UserWarning):
    """A series whose equilibrium fraction g_inf is below :data:`EQUILIBRIUM_MIN`: the FE
    material has (almost) no equilibrium modulus, which FE codes need for a solid."""


def _relaxation(kernel: Kernel, t: NDArray[np.float64]) -> NDArray[np.float64]:
    try:
        return np.asarray(kernel.relaxation(t), dtype=float)
    except NotImplementedError:  # no closed form: invert (1 - K*)/p on the contour
        return np.asarray(invert(kernel.relaxation_transform, t), dtype=float)


def _equilibrium(moduli: tuple[float, ...]) -> float:
    """g_inf = 1 - sum g_i (fsum, floored at 0): one formula for the fit and the readers."""
    return max(0.0, 1.0 - math.fsum(moduli))


def elastic_moduli(E0: float, nu: float) -> tuple[float, float]:
    """The instantaneous shear and bulk moduli of ``E0`` and ``nu``, after checking them.

    Parameters
    ----------
    E0 : float
        Instantaneous (t = 0+) Young's modulus, ``0 < E0 < inf`` (Pa in pdlsym; the FE
        blocks carry it as given).
    nu : float
        Instantaneous Poisson's ratio, ``-1 < nu < 0.5`` (the compressible isotropic range,
        as :class:`pdlsym.Model`; nu = 0.5 is incompressible, K0 infinite).

    Returns
    -------
    (mu0, K0) : tuple of float
        ``E0/(2(1+nu))`` and ``E0/(3(1-2nu))``.

    Raises
    ------
    ValueError
        ``E0`` or ``nu`` not a finite real number or out of range; the message names the
        parameter, its value and the valid range.
    """
    E = _v.real("E0", E0)
    if not E > 0.0:
        raise ValueError(f"E0={E!r} is out of range: need 0 < E0 < inf (an FE elastic modulus)")
    v = _v.real("nu", nu)
    if not -1.0 < v < 0.5:
        hint = (
            " (nu = 0.5 is incompressible: K0 = E0/(3(1-2nu)) is infinite; use e.g. 0.4999)"
            if v == 0.5
            else " (FE codes' compressible isotropic range)"
        )
        raise ValueError(f"nu={v!r} is out of range: need {_NU_RANGE}{hint}")
    return E / (2.0 * (1.0 + v)), E / (3.0 * (1.0 - 2.0 * v))


def check_terms(fmt: str, terms: int, what: str = "terms") -> None:
    """Raise a ValueError if format ``fmt`` cannot hold ``terms`` exponentials.

    FEBio's viscoelastic materials hold at most :data:`FEBIO_MAX_TERMS` (g1..g6, t1..t6),
    ANSYS's ``TB,PRONY`` at most :data:`ANSYS_MAX_TERMS` pairs; Abaqus and CSV have no limit.
    The command line calls this before the fit.
    """
    limit = {"febio": FEBIO_MAX_TERMS, "ansys": ANSYS_MAX_TERMS}.get(fmt)
    if limit is not None and terms > limit:
        held = "g1..g6, t1..t6" if fmt == "febio" else f"{limit} TBDATA pairs"
        raise ValueError(
            f"{what}={terms} is out of range for {'FEBio' if fmt == 'febio' else 'ANSYS'}: "
            f"need {what} <= {limit} (its viscoelastic material holds {held})"
        )


def _young_poisson(mu: float, K: float) -> tuple[float, float]:
    """(E, nu) of shear modulus ``mu`` and bulk modulus ``K`` (to rounding)."""
    return 9.0 * K * mu / (3.0 * K + mu), (3.0 * K - 2.0 * mu) / (2.0 * (3.0 * K + mu))


@dataclass(frozen=True)
class PronyTerms:
    """A normalised Prony series ``R(t) = equilibrium + sum_i moduli[i] exp(-t/times[i])``.

    The base of :class:`PronySeries` (which adds how well it fits a kernel), and what the
    readers return for a series read from an FE file.

    Attributes
    ----------
    moduli, times : tuple of float
        g_i (fractions of the instantaneous modulus) and tau_i (s).
    equilibrium : float
        g_inf (``1 - sum g_i`` for a normalised series).
    """

    moduli: tuple[float, ...]
    times: tuple[float, ...]
    equilibrium: float

    def __post_init__(self) -> None:
        g = tuple(float(x) for x in self.moduli)
        tau = tuple(float(x) for x in self.times)
        if len(g) != len(tau):
            raise ValueError(
                f"moduli has length {len(g)} but times has length {len(tau)}: need equal lengths"
            )
        for i, gi in enumerate(g):
            if not 0.0 <= gi < math.inf:
                raise ValueError(f"moduli[{i}]={gi!r} is out of range: need 0 <= moduli[i] < inf")
        for i, ti in enumerate(tau):
            if not 0.0 < ti < math.inf:
                raise ValueError(f"times[{i}]={ti!r} is out of range: need 0 < times[i] < inf")
        eq = float(self.equilibrium)
        if not 0.0 <= eq < math.inf:
            raise ValueError(f"equilibrium={eq!r} is out of range: need 0 <= equilibrium < inf")
        object.__setattr__(self, "moduli", g)
        object.__setattr__(self, "times", tau)
        object.__setattr__(self, "equilibrium", eq)

    @property
    def terms(self) -> int:
        """The number of exponentials."""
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


#: the elastic bulk response as a series: R = 1
_ELASTIC = PronyTerms((), (), 1.0)

#: comment syntax per format: (lead, trail)
_COMMENT = {
    "febio": ("<!-- ", " -->"),
    "abaqus": ("** ", ""),
    "ansys": ("! ", ""),
    "csv": ("# ", ""),
}


def _comments(fmt: str, lines: list[str]) -> list[str]:
    """``lines`` as comment lines of ``fmt`` (the one writer of every header)."""
    lead, trail = _COMMENT[fmt]
    if fmt == "febio":  # "--" may not occur inside an XML comment
        lines = [re.sub(r"-(?=-)", "- ", ln) for ln in lines]
    return [f"{lead}{ln}{trail}" for ln in lines]


def _check_name(name: Any, fmt: str) -> str:
    if not isinstance(name, str) or not name or name != name.strip():
        raise ValueError(f"name={name!r} is invalid: need a non-empty string without edge spaces")
    if any(unicodedata.category(c) == "Cc" for c in name):
        raise ValueError(f"name={name!r} is invalid: need printable characters (no newline)")
    if fmt == "abaqus" and not re.fullmatch(r"[A-Za-z][A-Za-z0-9_.\-]{0,79}", name):
        raise ValueError(
            f"name={name!r} is invalid for Abaqus: need a letter then letters, digits, "
            "'_', '.', '-' (at most 80 characters: the *MATERIAL, NAME= label)"
        )
    return name


def _check_mat_id(mat_id: Any) -> int:
    if isinstance(mat_id, bool) or not isinstance(mat_id, int | np.integer) or mat_id < 1:
        raise ValueError(f"mat_id={mat_id!r} is out of range: need an integer >= 1")
    return int(mat_id)


def _short(bulk: Any) -> str:
    """A one-line name of a writer's ``bulk`` for messages (a series' repr holds arrays)."""
    if isinstance(bulk, PronyTerms):
        source = getattr(bulk, "source", None)
        of = f" of {source}" if source else ""
        return f"<{type(bulk).__name__}{of}, {bulk.terms} terms>"
    return reprlib.repr(bulk)


def _check_bulk(bulk: Any) -> tuple[str, PronyTerms]:
    """("same" | "elastic" | "series", the bulk series) of the writers' ``bulk``."""
    if isinstance(bulk, PronyTerms):
        if not bulk.terms:
            raise ValueError("bulk has no terms: need at least one (or bulk='elastic')")
        return "series", bulk
    if isinstance(bulk, str) and bulk in BULK_CHOICES:
        return bulk, _ELASTIC  # "same": the caller's own series
    raise ValueError(
        f"bulk={_short(bulk)} is invalid: need 'same' (one kernel), 'elastic' (bulk stays elastic) "
        "or a PronySeries (its own bulk series)"
    )


def _check_material(E0: Any, nu: Any) -> tuple[float, float, float, float] | None:
    """(E0, nu, mu0, K0), or None without both; one of them alone is an error."""
    if E0 is None and nu is None:
        return None
    if E0 is None or nu is None:
        missing = "E0" if E0 is None else "nu"
        raise ValueError(
            f"{missing}=None is invalid: E0 and nu go together (the instantaneous elastic "
            "moduli of the FE block), give both or neither"
        )
    mu0, K0 = elastic_moduli(E0, nu)
    return float(E0), float(nu), mu0, K0


def _describe(s: PronyTerms, what: str = "") -> list[str]:
    """What a series is: its source and error for a fit, its terms otherwise."""
    if isinstance(s, PronySeries):
        a, b = s.t_range
        return [
            f"{what}pdlsym Prony series ({s.terms} terms) of {s.source}",
            f"{what}on {a:g} s .. {b:g} s: max |R - R_Prony| = {s.max_error:.3e} "
            "(R(0+) = 1, normalised: equilibrium + sum of moduli = 1)",
        ]
    return [f"{what}Prony series ({s.terms} terms), equilibrium g_inf = {s.equilibrium!r}"]


@dataclass(frozen=True)
class PronySeries(PronyTerms):
    """A non-negative Prony series approximating ``source`` on ``t_range``.

    Attributes
    ----------
    moduli, times : tuple of float
        g_i (fractions of E0) and tau_i (s), sorted by time.
    equilibrium : float
        g_inf = 1 - sum g_i.
    max_error : float
        ``max abs(R - R_P)`` over the sampled range (R(0+) = 1, so also relative to E0).
    ramp_error : float
        ``max abs(I_P/I - 1)`` of the ramp integrals I(t) = int_0^t R over the same times.
    t_range : (float, float)
        The range in s.
    source : str
        repr of the approximated kernel.
    t_check, error : ndarray
        The sample times (log-spaced) and R - R_P there.
    """

    max_error: float
    t_range: tuple[float, float]
    source: str
    t_check: NDArray[np.float64]
    error: NDArray[np.float64]
    ramp_error: float = math.nan

    # ------------------------------------------------------------------ writers
    def _prepare(
        self, fmt: str, E0: Any, nu: Any, bulk: Any, name: Any
    ) -> tuple[str, PronyTerms, tuple[float, float, float, float] | None, list[str]]:
        """Check the writer's arguments; (bulk kind, bulk series, material, header lines)."""
        kind, bulk_s = _check_bulk(bulk)
        if kind == "same":
            bulk_s = self
        mat = _check_material(E0, nu)
        _check_name(name, fmt)
        head = _describe(self)
        head.append(
            {
                "same": "bulk: the same series (one kernel: E(t) = E0 R(t) at constant nu)",
                "elastic": "bulk: elastic, K(t) = K0 (shear-only relaxation: mu(t) = mu0 R(t))",
                "series": "bulk: its own series, K(t) = K0 R_bulk(t); shear mu(t) = mu0 R(t)",
            }[kind]
        )
        if kind == "series":
            head += _describe(bulk_s, "bulk ")
        if mat is None:
            head.append(
                "the elastic block must hold the instantaneous (t = 0+) moduli E0, nu, "
                "not the equilibrium ones"
            )
        else:
            head.append(
                "the elastic block holds the instantaneous (t = 0+) moduli, not the "
                f"equilibrium ones: E0 = {mat[0]!r}, nu = {mat[1]!r} "
                f"(mu0 = {mat[2]!r}, K0 = {mat[3]!r}); times in s"
            )
        return kind, bulk_s, mat, head

    def _warn(self, kind: str, bulk: PronyTerms) -> None:
        """An EquilibriumWarning for each relaxing series with g_inf < EQUILIBRIUM_MIN."""
        pairs: list[tuple[str, PronyTerms]] = [
            ("shear" if kind != "same" else "shear and bulk", self)
        ]
        if kind == "series":
            pairs.append(("bulk", bulk))
        for what, s in pairs:
            if s.equilibrium < EQUILIBRIUM_MIN:
                warnings.warn(
                    f"{what} equilibrium fraction g_inf={s.equilibrium!r} is below "
                    f"{EQUILIBRIUM_MIN:g}: the FE material has almost no equilibrium modulus "
                    "(FE codes need a solid one); fit a kernel with relaxed_ratio > 0 or a "
                    "shorter t_range",
                    EquilibriumWarning,
                    stacklevel=3,
                )

    def to_febio(
        self,
        E0: float | None = None,
        nu: float | None = None,
        *,
        bulk: str | PronyTerms = "same",
        name: str = "PDL",
        mat_id: int = 1,
    ) -> str:
        """FEBio ``<material>`` block (at most 6 terms).

        Parameters
        ----------
        E0, nu : float, optional
            Instantaneous Young's modulus (``0 < E0``, in the FE model's stress unit) and
            Poisson's ratio (``-1 < nu < 0.5``), both or neither; without them a comment
            marks where the elastic material goes.
        bulk : {"same", "elastic"}
            ``"same"``: ``type="viscoelastic"`` with a nested ``isotropic elastic`` material
            (E = E0, v = nu): G(t) = g0 + sum g_i exp(-t/t_i) scales the whole stress.
            ``"elastic"``: ``type="uncoupled viscoelastic"``, G(t) scales the deviatoric
            stress only, with a nested ``Mooney-Rivlin`` material c1 = mu0/2, c2 = 0,
            k = K0 (FEBio User's Manual: uncoupled materials have
            W = c1 (I1~ - 3) + c2 (I2~ - 3) + k/2 (ln J)^2, small-strain shear modulus
            2 (c1 + c2) and bulk modulus k; the uncoupled viscoelastic material adds its own
            k, here left at its default 0).  A bulk series is refused: FEBio's viscoelastic
            materials have one relaxation function.
        name : str
            The material's name attribute (XML-escaped).
        mat_id : int
            The material id, >= 1.

        Returns
        -------
        str
            The block, with comment lines first.  g0 = g_inf, so g0 + sum g_i = 1 and the
            nested modulus is the instantaneous one; keeping FEBio's default g0 = 1 and
            copying only the g_i would make it the equilibrium one (too stiff by the factor
            1 + sum g_i).

        Raises
        ------
        ValueError
            More than 6 terms, a bulk series, invalid E0, nu, name or mat_id.

        Warns
        -----
        EquilibriumWarning
            g_inf < :data:`EQUILIBRIUM_MIN`.
        """
        kind, bulk_s, mat, head = self._prepare("febio", E0, nu, bulk, name)
        mat_id = _check_mat_id(mat_id)
        if kind == "series":
            raise ValueError(
                f"bulk={_short(bulk)} is invalid for FEBio: its viscoelastic materials have one "
                "relaxation function (need bulk='same' or bulk='elastic'; a separate bulk "
                "series: format 'abaqus' or 'ansys')"
            )
        check_terms("febio", self.terms)
        self._warn(kind, bulk_s)
        scale = 1.0 + math.fsum(self.moduli)
        if kind == "same":
            typ = "viscoelastic"
            head.append(
                "FEBio viscoelastic: G(t) = g0 + sum g_i exp(-t/t_i) multiplies the stress "
                "of the nested elastic material"
            )
        else:
            typ = "uncoupled viscoelastic"
            head += [
                "FEBio uncoupled viscoelastic: G(t) = g0 + sum g_i exp(-t/t_i) multiplies "
                "the deviatoric stress only; the volumetric stress (bulk modulus k) is elastic",
                "nested Mooney-Rivlin c1 = mu0/2, c2 = 0, k = K0: small-strain shear modulus "
                "2(c1 + c2) = mu0, bulk modulus k = K0 (U(J) = k/2 (ln J)^2)",
            ]
        head.append(
            "g0 + sum g_i = 1: the nested modulus is the instantaneous one; FEBio's default "
            f"g0 = 1 with only the g_i copied would make it the equilibrium one, "
            f"too stiff by 1 + sum g_i = {scale:.6g}"
        )
        lines = _comments("febio", head)
        attr = escape(name, {'"': "&quot;"})
        lines.append(f'<material id="{mat_id}" name="{attr}" type="{typ}">')
        lines.append(f"\t<g0>{self.equilibrium!r}</g0>")
        for i, (g, tau) in enumerate(zip(self.moduli, self.times, strict=True), 1):
            lines.append(f"\t<g{i}>{g!r}</g{i}>")
            lines.append(f"\t<t{i}>{tau!r}</t{i}>")
        if mat is None:
            what = (
                "isotropic elastic with E = E0, v = nu"
                if kind == "same"
                else "Mooney-Rivlin with c1 = mu0/2, c2 = 0, k = K0"
            )
            lines.append(f"\t<!-- nest the elastic material here: {what} (instantaneous) -->")
        elif kind == "same":
            lines.append('\t<elastic type="isotropic elastic">')
            lines.append(f"\t\t<E>{mat[0]!r}</E>")
            lines.append(f"\t\t<v>{mat[1]!r}</v>")
            lines.append("\t</elastic>")
        else:
            lines.append('\t<elastic type="Mooney-Rivlin">')
            lines.append(f"\t\t<c1>{mat[2] / 2.0!r}</c1>")
            lines.append("\t\t<c2>0.0</c2>")
            lines.append(f"\t\t<k>{mat[3]!r}</k>")
            lines.append("\t</elastic>")
        lines.append("</material>")
        return "\n".join(lines) + "\n"

    def to_abaqus(
        self,
        E0: float | None = None,
        nu: float | None = None,
        *,
        bulk: str | PronyTerms = "same",
        name: str = "PDL",
    ) -> str:
        """Abaqus ``*VISCOELASTIC, TIME=PRONY`` table: g_i, k_i, tau_i per line.

        Abaqus: g_R(t) = 1 - sum g_i (1 - exp(-t/tau_i)) for the shear modulus and
        k_R(t) = 1 - sum k_i (1 - exp(-t/tau_i)) for the bulk modulus (Abaqus Analysis
        User's Guide, "Time domain viscoelasticity").

        Parameters
        ----------
        E0, nu : float, optional
            Instantaneous Young's modulus (``0 < E0``) and Poisson's ratio
            (``-1 < nu < 0.5``), both or neither: with them ``*MATERIAL, NAME=name`` and
            ``*ELASTIC, MODULI=INSTANTANEOUS`` with E0, nu come first (Abaqus's default,
            MODULI=LONG TERM, would read them as the equilibrium moduli).
        bulk : {"same", "elastic"} or PronyTerms
            ``"same"``: k_i = g_i (one kernel); ``"elastic"``: k_i = 0; a series: the union
            of the shear and bulk times, g_i = 0 or k_i = 0 where a series has no term.
        name : str
            The material name: a letter, then letters, digits, ``_ . -`` (80 at most).

        Returns
        -------
        str
            The block, with ``**`` comment lines first.

        Raises
        ------
        ValueError
            Invalid bulk, E0, nu or name.

        Warns
        -----
        EquilibriumWarning
            g_inf < :data:`EQUILIBRIUM_MIN` (shear or bulk).
        """
        kind, bulk_s, mat, head = self._prepare("abaqus", E0, nu, bulk, name)
        self._warn(kind, bulk_s)
        head.append(
            "Abaqus: g_R(t) = 1 - sum g_i (1 - exp(-t/tau_i)), k_R(t) = 1 - sum k_i "
            "(1 - exp(-t/tau_i)); lines g_i, k_i, tau_i"
        )
        head.append(
            {
                "same": "k_i = g_i (one kernel, nu constant)",
                "elastic": "k_i = 0: the bulk modulus stays K0",
                "series": "the union of the shear and bulk times; 0 where a series has no term",
            }[kind]
        )
        if mat is None:
            head.append("add *ELASTIC, MODULI=INSTANTANEOUS with E = E0, nu to the *MATERIAL")
        else:
            head.append("*ELASTIC, MODULI=INSTANTANEOUS: E = E0, nu (not LONG TERM)")
        lines = _comments("abaqus", head)
        if mat is not None:
            lines += [f"*MATERIAL, NAME={name}", "*ELASTIC, MODULI=INSTANTANEOUS"]
            lines.append(f"{mat[0]!r}, {mat[1]!r}")
        lines.append("*VISCOELASTIC, TIME=PRONY")
        lines += [f"{g!r}, {k!r}, {tau!r}" for g, k, tau in _abaqus_rows(self, kind, bulk_s)]
        return "\n".join(lines) + "\n"

    def to_ansys(
        self,
        E0: float | None = None,
        nu: float | None = None,
        *,
        bulk: str | PronyTerms = "same",
        name: str = "PDL",
        mat_id: int = 1,
    ) -> str:
        """ANSYS Mechanical APDL ``MP`` and ``TB,PRONY`` commands.

        ANSYS (Mechanical APDL Material Reference, "Viscoelasticity"): the shear modulus
        G(t) = G0 (a_inf + sum a_i exp(-t/tau_i)) with a_inf = 1 - sum a_i, from
        ``TB,PRONY,mat,,n,SHEAR`` and ``TBDATA`` pairs (a_i, tau_i); the bulk modulus
        likewise from ``TB,PRONY,mat,,n,BULK``; G0 and K0 are the instantaneous moduli of
        ``MP,EX`` and ``MP,PRXY``.

        Parameters
        ----------
        E0, nu : float, optional
            Instantaneous Young's modulus (``0 < E0``) and Poisson's ratio
            (``-1 < nu < 0.5``), both or neither: ``MP,EX`` and ``MP,PRXY``.
        bulk : {"same", "elastic"} or PronyTerms
            ``"same"``: the BULK table repeats the SHEAR table; ``"elastic"``: no BULK table
            (the bulk response stays elastic); a series: its own BULK table.
        name : str
            Named in a comment only (APDL materials are numbered).
        mat_id : int
            The material number, >= 1.

        Returns
        -------
        str
            The commands, with ``!`` comment lines first.

        Raises
        ------
        ValueError
            Invalid bulk, E0, nu, name or mat_id; more than 100 terms (ANSYS's limit).

        Warns
        -----
        EquilibriumWarning
            g_inf < :data:`EQUILIBRIUM_MIN` (shear or bulk).
        """
        kind, bulk_s, mat, head = self._prepare("ansys", E0, nu, bulk, name)
        mat_id = _check_mat_id(mat_id)
        check_terms("ansys", self.terms)
        check_terms("ansys", bulk_s.terms, "bulk terms")
        self._warn(kind, bulk_s)
        head.append(
            f"ANSYS material {mat_id} ({name}): G(t) = G0 (a_inf + sum a_i exp(-t/tau_i)), "
            "a_inf = 1 - sum a_i; TBDATA pairs a_i, tau_i"
        )
        head.append(
            {
                "same": "BULK table = SHEAR table (one kernel, nu constant)",
                "elastic": "no BULK table: the bulk modulus stays K0",
                "series": "BULK table: the bulk series",
            }[kind]
        )
        lines = _comments("ansys", head)
        if mat is None:
            lines += _comments(
                "ansys", [f"MP,EX,{mat_id},<E0> and MP,PRXY,{mat_id},<nu>: instantaneous"]
            )
        else:
            lines += [f"MP,EX,{mat_id},{mat[0]!r}", f"MP,PRXY,{mat_id},{mat[1]!r}"]
        tables = [("SHEAR", self)] + ([] if kind == "elastic" else [("BULK", bulk_s)])
        for opt, s in tables:
            lines.append(f"TB,PRONY,{mat_id},,{s.terms},{opt}")
            for i, (a, tau) in enumerate(zip(s.moduli, s.times, strict=True)):
                lines.append(f"TBDATA,{2 * i + 1},{a!r},{tau!r}")
        return "\n".join(lines) + "\n"

    def to_csv(self) -> str:
        """``term,g,tau_s``: term 0 is the equilibrium (tau = inf)."""
        lines = _comments("csv", _describe(self))
        lines.append("term,g,tau_s")
        lines.append(f"0,{self.equilibrium!r},inf")
        for i, (g, tau) in enumerate(zip(self.moduli, self.times, strict=True), 1):
            lines.append(f"{i},{g!r},{tau!r}")
        return "\n".join(lines) + "\n"

    def format(self, fmt: str, **kw: Any) -> str:
        """The block of format ``fmt`` (one of :data:`FORMATS`); ``kw`` go to its writer."""
        if fmt not in FORMATS:
            raise ValueError(f"format={fmt!r} is invalid: need one of {', '.join(FORMATS)}")
        writer = {
            "febio": self.to_febio,
            "abaqus": self.to_abaqus,
            "ansys": self.to_ansys,
            "csv": self.to_csv,
        }[fmt]
        return writer(**kw)

    def write(self, path, fmt: str, **kw: Any) -> None:
        """Write ``format(fmt, **kw)`` to ``path`` atomically (nothing written on an error)."""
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


def _abaqus_rows(
    shear: PronyTerms, kind: str, bulk: PronyTerms
) -> list[tuple[float, float, float]]:
    """(g_i, k_i, tau_i) lines: k = g, k = 0, or the union of both time sets."""
    if kind == "same":
        return [(g, g, tau) for g, tau in zip(shear.moduli, shear.times, strict=True)]
    if kind == "elastic":
        return [(g, 0.0, tau) for g, tau in zip(shear.moduli, shear.times, strict=True)]
    rows: dict[float, list[float]] = {}
    for col, s in ((0, shear), (1, bulk)):
        for g, tau in zip(s.moduli, s.times, strict=True):
            rows.setdefault(tau, [0.0, 0.0])[col] += g
    return [(g, k, tau) for tau, (g, k) in sorted(rows.items())]


def prony(
    kernel: Kernel,
    terms: int = 6,
    t_range: tuple[float, float] = DEFAULT_RANGE,
    *,
    points: int = 400,
    ramp_weight: float = RAMP_WEIGHT,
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
    ramp_weight : float
        Weight w >= 0 of the ramp integral's relative error: the moduli minimise
        max(max abs(R - R_P), w max abs(I_P/I - 1)) with I(t) = int_0^t R (module
        docstring); 0 fits the relaxation alone.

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
    w = _v.real("ramp_weight", ramp_weight)
    if not 0.0 <= w < math.inf:
        raise ValueError(
            f"ramp_weight={ramp_weight!r} is out of range: need 0 <= ramp_weight < inf"
        )
    t = np.geomspace(a, b, int(points))
    R = _relaxation(kernel, t)
    # I(t) = int_0^t R = L^-1[R^(p)/p]; I_P - t = sum g_i (tau_i (1 - exp(-t/tau_i)) - t)
    I = np.real(invert(lambda p: kernel.relaxation_transform(p) / p, t))
    target = R - 1.0  # R_P - 1 = sum g_i (exp(-t/tau_i) - 1)
    if w:
        target = np.concatenate([target, w * (I - t) / I])

    def design(logtau):
        tau = np.exp(logtau)[None, :]
        x = -t[:, None] / tau
        if not w:
            return np.expm1(x)
        return np.vstack([np.expm1(x), w * (-tau * np.expm1(x) - t[:, None]) / I[:, None]])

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
    Ip = eq * t + sum(gi * ti * -np.expm1(-t / ti) for gi, ti in zip(moduli, times, strict=True))
    ramp = float(np.max(np.abs(Ip / I - 1.0)))
    return PronySeries(
        moduli=moduli,
        times=times,
        equilibrium=eq,
        max_error=float(np.max(np.abs(e))),
        t_range=(a, b),
        source=repr(kernel),
        t_check=t,
        error=e,
        ramp_error=ramp,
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


@dataclass(frozen=True)
class FEMaterial:
    """A viscoelastic material read back from an FE block.

    Attributes
    ----------
    format : str
        ``"febio"``, ``"abaqus"`` or ``"ansys"``.
    shear : PronyTerms
        The shear relaxation (FEBio: g0 as the equilibrium, as written).
    bulk : PronyTerms
        The bulk relaxation: ``shear`` itself for one kernel, ``R = 1`` (no terms,
        equilibrium 1) for an elastic bulk.
    bulk_kind : str
        ``"same"``, ``"elastic"`` or ``"series"``, as the writers' ``bulk``.
    E0, nu, mu, K : float or None
        Instantaneous Young's modulus, Poisson's ratio, shear and bulk moduli; the ones the
        block holds are exact, the others derived from them (to rounding); None without an
        elastic block.
    name : str or None
        The material's name where the block has one.
    """

    format: str
    shear: PronyTerms
    bulk: PronyTerms
    bulk_kind: str
    E0: float | None = None
    nu: float | None = None
    mu: float | None = None
    K: float | None = None
    name: str | None = None


def _from_young(E0: float, nu: float) -> dict[str, float]:
    mu, K = elastic_moduli(E0, nu)
    return {"E0": E0, "nu": nu, "mu": mu, "K": K}


def _from_shear_bulk(mu: float, K: float) -> dict[str, float]:
    E0, nu = _young_poisson(mu, K)
    return {"E0": E0, "nu": nu, "mu": mu, "K": K}


def _febio_value(el: ET.Element, tag: str, default: str) -> float:
    value = _febio_float(el, tag, default)
    assert value is not None  # a default is given
    return value


def _febio_float(el: ET.Element, tag: str, default: str | None = None) -> float | None:
    text = el.findtext(tag, default)
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"<{tag}>{text}</{tag}> is invalid: need a number") from None


def read_febio(text: str) -> FEMaterial:
    """The material of a FEBio ``viscoelastic`` or ``uncoupled viscoelastic`` block.

    Parameters
    ----------
    text : str
        The block of :meth:`PronySeries.to_febio`, or any FEBio XML holding such a
        ``<material>`` (the first one is read).

    Returns
    -------
    FEMaterial
        ``viscoelastic``: bulk ``"same"``, E0 and nu from a nested element with ``<E>`` and
        ``<v>``; ``uncoupled viscoelastic``: bulk ``"elastic"``, mu = 2 (c1 + c2) and
        K = k (the nested k plus the material's own, as FEBio adds them) from a nested
        ``Mooney-Rivlin``.  The shear series is G(t) as written: g0 is its equilibrium.

    Raises
    ------
    ValueError
        Not well-formed XML (the :class:`xml.etree.ElementTree.ParseError` chained), no
        viscoelastic material, a term without its time, a value that is not a number.
    """
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ValueError(f"text is not a FEBio XML block: {exc}") from exc
    types = ("viscoelastic", "uncoupled viscoelastic")
    mats = [root] if root.tag == "material" else []
    mats += root.findall(".//material")
    mat = next((m for m in mats if m.get("type") in types), None)
    if mat is None:
        raise ValueError(
            "text has no <material type='viscoelastic'> or <material type='uncoupled "
            "viscoelastic'> element"
        )
    g0 = _febio_value(mat, "g0", "1")
    g, tau = [], []
    for i in range(1, FEBIO_MAX_TERMS + 1):
        gi = _febio_float(mat, f"g{i}")
        if gi is None:
            break
        ti = _febio_float(mat, f"t{i}")
        if ti is None:
            raise ValueError(f"<g{i}> has no <t{i}>: every FEBio term needs its time")
        g.append(gi)
        tau.append(ti)
    shear = PronyTerms(tuple(g), tuple(tau), g0)
    uncoupled = mat.get("type") == "uncoupled viscoelastic"
    el = mat.find("elastic")
    mod: dict[str, Any] = {}
    if el is not None:
        if uncoupled:
            c1, k = _febio_float(el, "c1"), _febio_float(el, "k")
            if c1 is not None and k is not None:
                c2 = _febio_value(el, "c2", "0")
                mod = _from_shear_bulk(2.0 * (c1 + c2), k + _febio_value(mat, "k", "0"))
        else:
            E, v = _febio_float(el, "E"), _febio_float(el, "v")
            if E is not None and v is not None:
                mod = _from_young(E, v)
    return FEMaterial(
        format="febio",
        shear=shear,
        bulk=_ELASTIC if uncoupled else shear,
        bulk_kind="elastic" if uncoupled else "same",
        name=mat.get("name"),
        **mod,
    )


def _numbers(line: str, lineno: int, fields: list[str], what: str) -> list[float]:
    try:
        return [float(x) for x in fields]
    except ValueError:
        raise ValueError(f"line {lineno}: {line.strip()!r} is invalid: need {what}") from None


def _split_bulk(
    g: list[float], k: list[float], tau: list[float]
) -> tuple[PronyTerms, PronyTerms, str]:
    """Shear and bulk series of (g, k, tau) columns: same, elastic, or a union."""
    shear = PronyTerms(tuple(g), tuple(tau), _equilibrium(tuple(g)))
    if k == g:
        return shear, shear, "same"
    if not any(k):
        return shear, _ELASTIC, "elastic"
    sg = tuple((a, t) for a, t in zip(g, tau, strict=True) if a != 0.0)
    sk = tuple((b, t) for b, t in zip(k, tau, strict=True) if b != 0.0)

    def terms(pairs):
        m = tuple(p[0] for p in pairs)
        return PronyTerms(m, tuple(p[1] for p in pairs), _equilibrium(m))

    return terms(sg), terms(sk), "series"


def read_abaqus(text: str) -> FEMaterial:
    """The material of an Abaqus ``*VISCOELASTIC, TIME=PRONY`` block (and its ``*ELASTIC``).

    Parameters
    ----------
    text : str
        The block of :meth:`PronySeries.to_abaqus`, or an input file holding one.

    Returns
    -------
    FEMaterial
        Shear series g_i, bulk series k_i (``"same"`` if k_i = g_i, ``"elastic"`` if all
        k_i = 0, else ``"series"``: the terms of non-zero modulus of each column), the
        equilibria 1 - sum; E0 and nu from an isotropic ``*ELASTIC`` data line, converted to
        the instantaneous moduli if it is ``MODULI=LONG TERM`` (Abaqus's default).

    Raises
    ------
    ValueError
        No ``*VISCOELASTIC, TIME=PRONY`` keyword line, or a data line that is not three
        numbers (``*ELASTIC``: two); the message quotes the line and its number.
    """
    lines = text.splitlines()
    visco: int | None = None
    elastic: tuple[int, str] | None = None
    name = None
    for i, raw in enumerate(lines):
        ln = raw.strip()
        if re.match(r"^\*viscoelastic\s*,.*time\s*=\s*prony", ln, re.I) and visco is None:
            visco = i
        elif re.match(r"^\*elastic\b", ln, re.I) and elastic is None:
            elastic = (i, ln)
        elif (m := re.match(r"^\*material\s*,.*name\s*=\s*([^,\s]+)", ln, re.I)) and not name:
            name = m.group(1)
    if visco is None:
        raise ValueError("text has no *VISCOELASTIC, TIME=PRONY keyword line")

    def data(start: int):  # (line number, line) of the data lines after keyword line start
        for j in range(start + 1, len(lines)):
            ln = lines[j].strip()
            if not ln or ln.startswith("**"):
                continue
            if ln.startswith("*"):
                return
            yield j + 1, lines[j]

    g, k, tau = [], [], []
    for no, ln in data(visco):
        fields = [f for f in ln.split(",") if f.strip()]
        if len(fields) < 3:
            raise ValueError(f"line {no}: {ln.strip()!r} is invalid: need g_i, k_i, tau_i")
        a, b, c = _numbers(ln, no, fields[:3], "three numbers g_i, k_i, tau_i")
        g.append(a)
        k.append(b)
        tau.append(c)
    shear, bulk, kind = _split_bulk(g, k, tau)
    mod: dict[str, Any] = {}
    if elastic is not None:
        row = next(data(elastic[0]), None)
        if row is not None:
            no, ln = row
            fields = [f for f in ln.split(",") if f.strip()]
            if len(fields) < 2:
                raise ValueError(f"line {no}: {ln.strip()!r} is invalid: need E, nu")
            E, v = _numbers(ln, no, fields[:2], "two numbers E, nu")
            mod = _from_young(E, v)
            if not re.search(r"moduli\s*=\s*instantaneous", elastic[1], re.I):
                # LONG TERM: the equilibrium moduli, mu_inf = g_inf mu0, K_inf = k_inf K0
                if not (shear.equilibrium > 0.0 and bulk.equilibrium > 0.0):
                    raise ValueError(
                        f"line {elastic[0] + 1}: {elastic[1]!r} gives long-term moduli but the "
                        "series relax to zero: need MODULI=INSTANTANEOUS"
                    )
                mod = _from_shear_bulk(mod["mu"] / shear.equilibrium, mod["K"] / bulk.equilibrium)
    return FEMaterial(format="abaqus", shear=shear, bulk=bulk, bulk_kind=kind, name=name, **mod)


def read_ansys(text: str, mat_id: int | None = None) -> FEMaterial:
    """The material of ANSYS ``MP,EX``/``MP,PRXY`` and ``TB,PRONY`` commands.

    Parameters
    ----------
    text : str
        The commands of :meth:`PronySeries.to_ansys`, or an APDL file holding them
        (``!`` starts a comment).
    mat_id : int, optional
        The material number; by default the one of the first ``TB,PRONY``.

    Returns
    -------
    FEMaterial
        Shear series from the SHEAR table, bulk series from the BULK table (``"same"`` if
        it equals the SHEAR table, ``"elastic"`` without one), the equilibria 1 - sum a_i;
        E0 and nu from ``MP,EX`` and ``MP,PRXY``.

    Raises
    ------
    ValueError
        No SHEAR table for the material, a ``TBDATA`` outside a table, a value that is not
        a number, a table whose pair count differs from its ``TB`` line; the message quotes
        the line and its number.
    """
    tables: dict[str, dict[int, float]] = {}
    declared: dict[str, tuple[int, int, str]] = {}
    mp: dict[str, float] = {}
    current: str | None = None
    for no, raw in enumerate(text.splitlines(), 1):
        ln = raw.split("!", 1)[0].strip()
        if not ln:
            continue
        f = [x.strip() for x in ln.split(",")]
        cmd = f[0].upper()
        if cmd == "TB":
            current = None
            if len(f) >= 2 and f[1].upper() == "PRONY":
                if len(f) < 6:
                    raise ValueError(
                        f"line {no}: {raw.strip()!r} is invalid: need TB,PRONY,mat,,n,SHEAR|BULK"
                    )
                (m_id,) = _numbers(raw, no, [f[2] or "1"], "an integer material number")
                (n,) = _numbers(raw, no, [f[4]], "an integer number of pairs")
                if mat_id is None:
                    mat_id = int(m_id)
                opt = f[5].upper()
                if int(m_id) == mat_id and opt in ("SHEAR", "BULK"):
                    current = opt
                    tables[opt] = {}
                    declared[opt] = (no, int(n), raw.strip())
        elif cmd == "TBDATA":
            if current is None:
                continue  # another table or material
            start = int(_numbers(raw, no, [f[1] or "1"], "a start location")[0])
            vals = _numbers(raw, no, [x for x in f[2:] if x], "numbers")
            for j, val in enumerate(vals):
                tables[current][start + j] = val
        elif cmd == "MP" and len(f) >= 4 and f[1].upper() in ("EX", "PRXY"):
            (m_id,) = _numbers(raw, no, [f[2] or "1"], "an integer material number")
            mp[f"{f[1].upper()}:{int(m_id)}"] = _numbers(raw, no, [f[3]], "a number")[0]
    if "SHEAR" not in tables:
        raise ValueError(f"text has no TB,PRONY,{mat_id or 'mat'},,n,SHEAR table")

    def series(opt: str) -> PronyTerms:
        no, n, line = declared[opt]
        vals = tables[opt]
        if sorted(vals) != list(range(1, 2 * n + 1)):
            raise ValueError(
                f"line {no}: {line!r} declares {n} pairs but its TBDATA give {len(vals)} "
                f"values: need {2 * n}"
            )
        m = tuple(vals[2 * i + 1] for i in range(n))
        return PronyTerms(m, tuple(vals[2 * i + 2] for i in range(n)), _equilibrium(m))

    shear = series("SHEAR")
    bulk: PronyTerms
    if "BULK" not in tables:
        bulk, kind = _ELASTIC, "elastic"
    else:
        bulk = series("BULK")
        kind = "same" if (bulk.moduli, bulk.times) == (shear.moduli, shear.times) else "series"
        bulk = shear if kind == "same" else bulk
    mod: dict[str, Any] = {}
    E, v = mp.get(f"EX:{mat_id}"), mp.get(f"PRXY:{mat_id}")
    if E is not None and v is not None:
        mod = _from_young(E, v)
    return FEMaterial(format="ansys", shear=shear, bulk=bulk, bulk_kind=kind, **mod)
