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

#: Okabe & Ito, "Color Universal Design" (2008; Wong, Nature Methods 8:441, 2011): eight
#: colours told apart under the common colour-vision deficiencies
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky blue": "#56B4E9",
    "bluish green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish purple": "#CC79A7",
}
#: the order series take: the strongest contrasts first, yellow (faint on white) last
PALETTE = tuple(
    OKABE_ITO[c]
    for c in (
        "blue", "vermillion", "bluish green", "orange", "reddish purple", "sky blue", "black",
        "yellow",
    )
)  # fmt: skip
#: markers paired with PALETTE, so that a series is told by its marker without colour as well
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
#: line styles for a second distinction (e.g. boundary conditions), also without colour
LINESTYLES = ("-", "--", ":", "-.")


def series_style(i: int, n_points: int = 0, linestyle: str = "-") -> dict[str, Any]:
    """Keyword arguments of ``Axes.plot`` for series ``i``: colour, marker (about ten per
    curve of ``n_points`` points) and ``linestyle``."""
    return {
        "color": PALETTE[i % len(PALETTE)],
        "marker": MARKERS[i % len(MARKERS)],
        "markevery": max(1, n_points // 10),
        "markersize": 4,
        "linestyle": linestyle,
    }


def target(fig: Any, **kw: Any) -> Any:
    """``fig`` if given (a Figure or SubFigure to draw into), else a new Figure (``kw``)."""
    return new_figure(**kw) if fig is None else fig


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
