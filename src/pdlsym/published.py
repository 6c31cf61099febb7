"""The paper's quoted numbers, read from the transcription (standard library only).

``data/printed.toml`` (packaged with this module) is the one home of everything Bosiakov,
Mikhasev & Rogosin print; its ``kind = "number"`` items carry the quoted numbers in SI units
(``value``, ``unit``).  This module reads them with :mod:`tomllib` -- no SymPy, no NumPy -- so
the runtime, the reports, the benchmarks and the audit take the same numbers from the same
file.  The formulas of the same file are parsed by :mod:`pdlsym_derivation.paper` (SymPy).

Public API: :func:`number`, :func:`item`, :func:`labels`, :data:`PRINTED_PATH` and the
constants below (SI units).  Section and equation numbers are the paper's.
"""

from __future__ import annotations

import difflib
import re
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = [
    "CREST_RADIUS",
    "DENSITY",
    "E0",
    "EPS",
    "FIG4_DIFF",
    "FIG4_DIFF_LABELS",
    "FIG4_NU",
    "FIG4_TIME",
    "FIG_TIMES",
    "GAMMA",
    "LOAD_1N",
    "LOAD_5N",
    "NU",
    "PRINTED_PATH",
    "RELAXATION_TIME",
    "ROOT_HEIGHT",
    "T0",
    "TAU",
    "THICKNESS",
    "U0_PER_H_1N",
    "U0_PER_H_5N",
    "U0_RATIO_NU",
    "item",
    "labels",
    "number",
]

#: the transcription, packaged with the runtime (read here, parsed by pdlsym_derivation.paper)
PRINTED_PATH = Path(str(resources.files(__package__).joinpath("data", "printed.toml")))


def _load(path: Path) -> dict[str, dict[str, Any]]:
    with open(path, "rb") as fh:
        tables = tomllib.load(fh)["item"]
    return {t["label"]: t for t in tables}


_ITEMS = _load(PRINTED_PATH)


def labels(prefix: str = "") -> list[str]:
    """Labels of the transcription starting with ``prefix``, in the order of the file."""
    return [lab for lab in _ITEMS if lab.startswith(prefix)]


def item(label: str) -> dict[str, Any]:
    """The transcribed item ``label`` as its TOML table (a copy)."""
    try:
        return dict(_ITEMS[label])
    except KeyError:
        close = difflib.get_close_matches(label, list(_ITEMS), n=5, cutoff=0.5)
        hint = f"; close labels: {', '.join(close)}" if close else ""
        raise KeyError(f"no printed item {label!r} in {PRINTED_PATH.name}{hint}") from None


def number(label: str) -> float:
    """The quoted number ``label`` (SI units, as transcribed); KeyError names close labels."""
    table = item(label)
    if table.get("kind") != "number":
        raise TypeError(f"printed item {label!r} is a {table.get('kind')!r}, not a number")
    return float(table["value"])


def _si(label: str, unit: str) -> float:
    """number(label), checking the transcription states it in ``unit`` (a guard against mm)."""
    got = item(label).get("unit")
    if got != unit:
        raise ValueError(f"printed item {label!r} has unit {got!r}; this module expects {unit!r}")
    return number(label)


# --- Sec. 2, paragraph after (2.9), and Sec. 2.1: material and geometry --------------------
#: instantaneous Young's modulus E0, Pa (680 kPa)
E0 = _si("E0", "Pa")
#: Poisson's ratio of Figs. 2, 3 (0.49)
NU = _si("nu", "1")
#: tooth root height h, m (13.0 mm): the length scale r = r0/h of (2.4)
ROOT_HEIGHT = _si("h", "m")
#: radius of the root at the alveolar crest, m (3.9 mm)
CREST_RADIUS = _si("crest_radius", "m")
#: ligament thickness along the normal to the root, m (0.229 mm)
THICKNESS = _si("thickness", "m")
#: density of the ligament, kg/m^3 (1.06 g/cm^3)
DENSITY = _si("rho", "kg/m^3")
#: characteristic time t0 of (2.4), s (1 h)
T0 = _si("t0", "s")
#: the small parameter eps of (2.4), as quoted (6.06e-16)
EPS = _si("eps", "1")

# --- Sec. 2, after the Rabotnov function: the kernel --------------------------------------
#: fractional parameter gamma (0.3)
GAMMA = _si("gamma", "1")
#: retardation time tau_eps, s (550 s)
TAU = _si("tau_eps", "s")
#: "the time of the stress relaxation ... about five hours", s
RELAXATION_TIME = _si("relax_hours", "s")

# --- Sec. 2.1 and Fig. 3: loads and the displacements quoted for them ----------------------
#: loads of Fig. 3, N
LOAD_1N = _si("load:1N", "N")
LOAD_5N = _si("load:5N", "N")
#: dimensionless displacement u0 (= u0/h in metres per metre) for 1 N and for 5 N
U0_PER_H_1N = _si("u0:1N", "1")
U0_PER_H_5N = _si("u0:5N", "1")
#: change of u0 from nu = 0.30 to 0.49 quoted from [14] ("about four times")
U0_RATIO_NU = _si("u0:ratio_nu", "1")

# --- Figs. 2 and 4 ------------------------------------------------------------------------
#: times t1 < t2 < t3 < t4 of Fig. 2, s (0.25, 1, 2, 5 h); t0 is the time scale, not a plot time
FIG_TIMES: tuple[float, ...] = tuple(
    _si(lab, "s")
    for lab in sorted(
        (lab for lab in _ITEMS if re.fullmatch(r"t[1-9]\d*", lab)), key=lambda s: int(s[1:])
    )
)
#: time of Fig. 4, s (t3 = 2 h)
FIG4_TIME = _si("fig4:t3", "s")
#: Poisson's ratio -> label of the quoted inner-to-outer difference of sigma_rr (Sec. 2.2)
FIG4_DIFF_LABELS: dict[float, str] = {
    float(lab.removeprefix("fig4:diff_nu")): lab for lab in labels("fig4:diff_nu")
}
#: Poisson's ratio -> quoted inner-to-outer difference of sigma_rr at t = 2 h, percent
FIG4_DIFF: dict[float, float] = {nu: _si(lab, "%") for nu, lab in FIG4_DIFF_LABELS.items()}
#: Poisson's ratios of Fig. 4, in the order the paper quotes them
FIG4_NU: tuple[float, ...] = tuple(FIG4_DIFF)
