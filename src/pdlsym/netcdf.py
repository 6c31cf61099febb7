"""NetCDF output following the CF conventions (CF-1.10, section 2.6 "Attributes").

Every NetCDF file pdlsym writes (sweeps, stress grids) gets the CF global attributes
``Conventions``, ``title``, ``history`` (the command line), ``source`` (the pdlsym
version) and ``references`` (the paper); data variables are zlib-compressed, and coordinates
carry no ``_FillValue`` (CF 2.5.1: coordinate values must not be missing).
"""

from __future__ import annotations

import os
import shlex
import sys
from pathlib import Path
from typing import Any

from ._atomic import write_with

#: CF version the attributes follow
CONVENTIONS = "CF-1.10"
#: the model's source, for ``references``
REFERENCES = (
    "S. M. Bosiakov, G. I. Mikhasev, S. V. Rogosin: Viscoelastic behavior of periodontal "
    "ligament: stresses relaxation during continuing translational displacement of tooth root"
)
#: zlib level of the data variables (4: most of the gain of 9 at a fraction of the time)
COMPLEVEL = 4


def command_line(argv: list[str] | None = None) -> str:
    """The command line of this process, shell-quoted (program name without its directory).

    Parameters
    ----------
    argv : list of str, optional
        The arguments, program first; default ``sys.argv``.

    Returns
    -------
    str
        E.g. ``"pdlsym sweep --param nu=0.3:0.49:5 ..."``.
    """
    args = list(sys.argv if argv is None else argv)
    if args:
        args[0] = Path(args[0]).name
    return shlex.join(args)


def global_attributes(title: str, history: str | None = None) -> dict[str, str]:
    """CF global attributes: ``Conventions``, ``title``, ``history``, ``source``, ``references``.

    Parameters
    ----------
    title : str
        What the file holds (CF ``title``).
    history : str, optional
        The command that made the file; default :func:`command_line`.  Without the date CF
        suggests: a rerun of the same command gives an identical dataset (sweeps resume and are
        compared by value).

    Returns
    -------
    dict
        Attribute name -> value, to merge into ``Dataset.attrs``.
    """
    import pdlsym

    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "history": command_line() if history is None else history,
        "source": f"pdlsym {pdlsym.__version__}",
        "references": REFERENCES,
    }


def encoding(ds: Any) -> dict[str, dict[str, Any]]:
    """netCDF4 encoding: zlib compression of the data variables, no ``_FillValue`` on the
    coordinates.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset to be written.

    Returns
    -------
    dict
        Variable name -> netCDF4 encoding (``Dataset.to_netcdf(encoding=...)``).
    """
    enc: dict[str, dict[str, Any]] = {}
    for name, var in ds.data_vars.items():
        enc[name] = {"zlib": True, "complevel": COMPLEVEL} if var.ndim else {}
    for name in ds.coords:
        enc[name] = {"_FillValue": None}
    return enc


def write(ds: Any, path: str | os.PathLike) -> Path:
    """Write ``ds`` to ``path`` (netCDF4, :func:`encoding`), atomically: temp file, then rename.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset; its attributes are written as they are (see :func:`global_attributes`).
    path : str or path-like
        Target file; its directory must exist.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        The directory of ``path`` does not exist.
    """
    return write_with(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding(ds)))
