"""Atomic file output (figures, reports, fits, exports): write a temporary file in the
target's directory, then rename it over the target (a reader never sees half a file)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def write_with(path: str | os.PathLike, writer: Callable[[str], None]) -> Path:
    """Call ``writer(tmp_path)``, then rename the temporary file to ``path``."""
    p = Path(path)
    if p.parent and not p.parent.is_dir():
        raise ValueError(f"path={str(p)!r} is invalid: directory {str(p.parent)!r} does not exist")
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=p.suffix or ".tmp")
    os.close(fd)
    try:
        writer(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""

    def w(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)

    return write_with(path, w)


def save_figure(fig, path: str | os.PathLike, dpi: int = 150) -> Path:
    """``fig.savefig`` atomically (format from the suffix)."""
    fmt = Path(path).suffix.lstrip(".") or "png"
    from ._plotting import savefig

    return write_with(path, lambda tmp: savefig(fig, tmp, fmt, dpi=dpi))
