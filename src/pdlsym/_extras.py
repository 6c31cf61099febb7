"""Optional dependencies: which extra provides what, and a one-line error when it is missing.

The runtime needs only numpy, scipy and pymittagleffler.  Regeneration and the symbolic audit
(``[derive]``), figures (``[plot]``) and parameter studies (``[sweep]``) import their libraries
through :func:`require`, so a missing one is reported as ``install pdlsym[<extra>]`` rather
than as a bare ``ModuleNotFoundError`` deep in a traceback.
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

#: extra -> the importable modules it provides (pyproject.toml's optional-dependencies)
EXTRAS: dict[str, tuple[str, ...]] = {
    "derive": ("sympy", "flint", "jinja2", "mpmath"),
    "plot": ("matplotlib",),
    "sweep": ("xarray", "netCDF4", "dask", "distributed"),
}


class MissingExtraError(ImportError):
    """An optional dependency is not installed; the message is one line naming the extra."""


def missing(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported here."""
    return [m for m in EXTRAS[extra] if importlib.util.find_spec(m) is None]


def require(extra: str, what: str, modules: tuple[str, ...] | None = None) -> None:
    """Raise :class:`MissingExtraError` if a module of ``extra`` (or of ``modules``) is absent.

    ``what`` names the feature in the message, e.g. ``"pdlsym generate"``.
    """
    if extra not in EXTRAS:
        raise ValueError(f"extra={extra!r} is invalid: need one of {', '.join(EXTRAS)}")
    wanted = EXTRAS[extra] if modules is None else modules
    absent = [m for m in wanted if importlib.util.find_spec(m) is None]
    if absent:
        raise MissingExtraError(
            f"{what} needs {', '.join(absent)} (not installed): install pdlsym[{extra}]"
        )


def load(module: str, extra: str, what: str) -> ModuleType:
    """``import module``, or :class:`MissingExtraError` naming ``extra`` if it is absent."""
    require(extra, what, (module.partition(".")[0],))
    return importlib.import_module(module)
