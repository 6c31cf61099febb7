"""Measured curves from CSV: a header row, a time column and a value column, units in the
header (``t [s]``, ``time (min)``, ``t [d]``, ``F_N``, ``stress [kPa]``, ``u [µm]``) or given
explicitly; the units are those of the one table of the package
(:data:`pdlsym.cli.units.UNITS`, also the command line's and :data:`pdlsym.fit.UNITS`).

The delimiter is detected (comma, semicolon or tab: the one that splits the header and
every data row into the same number of cells); with a semicolon or tab delimiter a decimal
comma (``1,5``, as spreadsheets write in many locales) is read as a decimal point.

Errors name the column and the row: non-monotone time, NaN or empty cells, too few points,
a unit that does not fit the kind of curve.

Sample files for the how-tos (:func:`sample`, :data:`SAMPLES`) ship with the package; they
are synthetic, made by :func:`make_sample` (``tests/test_howto_docs.py`` remakes them and
compares), not measurements.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .cli.units import UNITS as _TABLE
from .fit import FREQUENCY_KINDS, UNITS

__all__ = ["SAMPLES", "Curve", "make_sample", "read_curve", "sample"]

#: the first column of a time curve: the time units of the one table (s, ms, min, h, d)
TIME_UNITS = _TABLE["time"]
#: the first column of a frequency curve (DMA; fit.FREQUENCY_KINDS): angular frequency, rad/s
FREQUENCY_UNITS = _TABLE["frequency"]
_BRACKET = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*)\s*[\])]\s*$")
_SUFFIX = re.compile(r"^(.*?)_([A-Za-z0-9/\u00b5\u03bc]+)$")
#: spellings accepted in headers -> canonical unit
_ALIASES = {"": "1", "-": "1", "1": "1", "%": "%", "sec": "s", "hr": "h", "day": "d"}
#: candidate delimiters, in order of preference (a comma may be a decimal comma)
_DELIMITERS = (";", "\t", ",")
_DECIMAL_COMMA = re.compile(r"^[-+]?(\d+,\d*|,\d+)([eE][-+]?\d+)?$")


@dataclass(frozen=True)
class Curve:
    """A measured curve: times in s, values in ``unit`` (as read), the column names."""

    t: np.ndarray
    y: np.ndarray
    unit: str
    time_column: str
    value_column: str


def _split_unit(name: str) -> tuple[str, str | None]:
    m = _BRACKET.match(name)
    if m:
        return m.group(1).strip(), m.group(2).strip()
    m = _SUFFIX.match(name)
    if m:
        return m.group(1), m.group(2)
    return name.strip(), None


def _delimiter(lines: list[str]) -> str:
    """The delimiter that splits the header and every data row (quotes aside) into the same
    number (> 1) of cells: semicolon, then tab, then comma; a comma if none does (the
    reader's errors then name the row)."""
    for d in _DELIMITERS:
        counts = {len(r) for r in csv.reader(lines, delimiter=d) if r}
        if len(counts) == 1 and counts.pop() > 1:
            return d
    return ","


def read_curve(
    path: str | Path,
    kind: str = "relaxation",
    *,
    time_column: str | None = None,
    value_column: str | None = None,
    time_unit: str | None = None,
    value_unit: str | None = None,
    min_points: int = 5,
) -> Curve:
    """Read a curve for :func:`pdlsym.fit.fit_kernel` from a CSV file with a header.

    Default columns: the first (time) and the second (value).  Units come from the header
    (``name [unit]``, ``name (unit)`` or ``name_unit``) unless given; the time unit must be
    one of s, ms, min, h, d (the frequency kinds: rad/s, Hz, kHz) and the value unit one
    that ``kind`` accepts (see :data:`pdlsym.fit.UNITS`: ``u [µm]``, ``F [N/mm]``, ...;
    "%" is read as a dimensionless fraction / 100).  Values keep their unit
    (:attr:`Curve.unit`); times come back in s (omega in rad/s).  Comma-, semicolon- and
    tab-separated files are read, with decimal commas where the delimiter is not a comma.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no such file")
    with open(p, newline="", encoding="utf-8-sig") as fh:
        lines = [ln for ln in fh.read().splitlines() if ln.strip()]
    lines = [ln for ln in lines if not ln.lstrip().startswith("#")]
    if not lines:
        raise ValueError(f"{p}: the file is empty: need a header row and data rows")
    delim = _delimiter(lines)
    rows = [r for r in csv.reader(lines, delimiter=delim) if r]
    decimal_comma = delim != ","
    header = [h.strip() for h in rows[0]]
    data = rows[1:]

    def col(name: str | None, default: int, what: str) -> int:
        if name is None:
            if len(header) <= default:
                raise ValueError(
                    f"{p}: the header has {len(header)} column(s): need a {what} column"
                )
            return default
        names = [_split_unit(h)[0] for h in header]
        for i, h in enumerate(header):
            if name in (h, names[i]):
                return i
        raise ValueError(f"{what}_column={name!r} is not in the header {header!r}")

    it, iv = col(time_column, 0, "time"), col(value_column, 1, "value")
    tname, tu = _split_unit(header[it])
    vname, vu = _split_unit(header[iv])
    freq = kind in FREQUENCY_KINDS
    x_units = FREQUENCY_UNITS if freq else TIME_UNITS
    tu = time_unit or tu or ("rad/s" if freq else "s")
    tu = _ALIASES.get(tu, tu)
    vu = value_unit or vu
    vu = _ALIASES.get(vu, vu) if vu is not None else "1"
    if tu not in x_units:
        raise ValueError(
            f"column {header[it]!r} has {'frequency' if freq else 'time'} unit {tu!r}: need "
            f"one of {', '.join(x_units)}"
        )
    allowed = dict(UNITS.get(kind, {}))
    if kind in ("relaxation", "creep"):
        allowed["%"] = 0.01
    if vu not in allowed:
        raise ValueError(
            f"column {header[iv]!r} has unit {vu!r}, which does not fit kind={kind!r}: need one "
            f"of {', '.join(allowed)}"
        )
    t = np.empty(len(data))
    y = np.empty(len(data))
    for r, row in enumerate(data, start=2):
        for arr, i, name in ((t, it, header[it]), (y, iv, header[iv])):
            cell = row[i].strip() if i < len(row) else ""
            try:
                x = float(cell)
            except ValueError:
                if not (decimal_comma and _DECIMAL_COMMA.match(cell)):
                    raise ValueError(
                        f"column {name!r}, row {r}: {cell!r} is not a number"
                    ) from None
                x = float(cell.replace(",", "."))
            if not math.isfinite(x):
                raise ValueError(
                    f"column {name!r}, row {r}: {cell!r} is out of range: need a finite number"
                )
            arr[r - 2] = x
    if t.size < min_points:
        raise ValueError(f"{p}: {t.size} data row(s) is too few points: need at least {min_points}")
    bad = np.nonzero(np.diff(t) <= 0)[0]
    if bad.size:
        r = int(bad[0]) + 3
        raise ValueError(
            f"column {header[it]!r}, row {r}: {'frequency' if freq else 'time'} "
            f"{float(t[r - 2])!r} is not after {float(t[r - 3])!r}: need strictly increasing "
            "values"
        )
    t = t * x_units[tu]
    unit = vu
    if vu == "%":
        y, unit = y * 0.01, "1"
    return Curve(t=t, y=y, unit=unit, time_column=header[it], value_column=header[iv])


#: the sample files shipped in pdlsym/data: name -> what it holds (all synthetic)
SAMPLES = {
    "relaxation_kpa.csv": (
        "a stress-relaxation curve as a spreadsheet in a decimal-comma locale writes it "
        "(semicolons, decimal commas, minutes, kPa): the paper's kernel (gamma 0.3, tau 550 s, "
        "E0 680 kPa) at 30 log-spaced times on 1 min .. 5 h with 1 % Gaussian noise (seed 1)"
    ),
    "root_profile.csv": (
        "a root outline (z_m, b_m: depth below the crest, radius, in m): 13 mm long, radius "
        "3.2 mm at the crest narrowing to 0.3 mm at the apex, an illustrative tapered root, "
        "not a measured tooth"
    ),
}


def sample(name: str) -> Path:
    """The path of a sample file shipped with pdlsym (:data:`SAMPLES`).

    Parameters
    ----------
    name : str
        A key of :data:`SAMPLES`.

    Returns
    -------
    pathlib.Path
    """
    if name not in SAMPLES:
        raise ValueError(f"sample={name!r} is unknown: need one of {', '.join(SAMPLES)}")
    return Path(str(resources.files(__package__).joinpath("data", name)))


def make_sample(name: str) -> str:
    """The text of sample ``name``, made from its recipe (:data:`SAMPLES`).

    Parameters
    ----------
    name : str
        A key of :data:`SAMPLES`.

    Returns
    -------
    str
    """
    if name == "relaxation_kpa.csv":
        from .kernels import Rabotnov

        t = np.geomspace(60.0, 5 * 3600.0, 30)
        E = 680.0 * np.asarray(Rabotnov(0.3, 550.0).relaxation(t))  # kPa
        E = E * (1 + 0.01 * np.random.default_rng(1).standard_normal(t.size))
        rows = "".join(
            f"{a / 60:.4f};{b:.3f}\n".replace(".", ",") for a, b in zip(t, E, strict=True)
        )
        return "time (min);E [kPa]\n" + rows
    if name == "root_profile.csv":
        z = np.linspace(0.0, 13e-3, 14)
        # a taper steeper towards the apex: b = b_crest (1 - (z/L)^2)^0.8, b(L) = 0.3 mm
        b = 0.3e-3 + (3.2e-3 - 0.3e-3) * (1 - (z / z[-1]) ** 2) ** 0.8
        return "z_m,b_m\n" + "".join(f"{a:.4e},{c:.4e}\n" for a, c in zip(z, b, strict=True))
    raise ValueError(f"sample={name!r} is unknown: need one of {', '.join(SAMPLES)}")
