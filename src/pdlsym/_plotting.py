"""Figures without pyplot state and byte-reproducible output files.

Figures are :class:`matplotlib.figure.Figure` objects that no backend owns, so drawing and
saving them never switches or touches the user's backend (matplotlib's "embedding in a web
application server" recipe).  Saved files carry no date and no random ids: SVG and PDF get
``metadata`` without dates, SVG ids a fixed ``svg.hashsalt`` (matplotlib's documented switch
for reproducible SVG output), PNG has no timestamp to begin with.
"""

from __future__ import annotations

import os
from typing import Any

from ._extras import load

#: metadata per format that leaves dates out (other formats: matplotlib's defaults)
_METADATA: dict[str, dict[str, Any]] = {
    "svg": {"Date": None},
    "pdf": {"CreationDate": None, "ModDate": None},
}
#: fixed salt for the ids in SVG files (otherwise a fresh uuid per save)
HASHSALT = "pdlsym"


def new_figure(*, pyplot: bool = False, **kw: Any) -> Any:
    """A Figure (``kw`` as for :class:`matplotlib.figure.Figure`).

    ``pyplot=True`` makes a pyplot figure instead (interactive use: it shows up in notebooks and
    ``plt.show()``); otherwise the figure belongs to no backend.
    """
    if pyplot:
        plt = load("matplotlib.pyplot", "plot", "plotting")
        return plt.figure(**kw)
    return load("matplotlib.figure", "plot", "plotting").Figure(**kw)


def savefig(fig: Any, target: str | os.PathLike, fmt: str, **kw: Any) -> None:
    """``fig.savefig(target, format=fmt, **kw)`` with dateless metadata and fixed SVG ids."""
    matplotlib = load("matplotlib", "plot", "plotting")
    with matplotlib.rc_context({"svg.hashsalt": HASHSALT}):
        fig.savefig(target, format=fmt, metadata=_METADATA.get(fmt), **kw)
