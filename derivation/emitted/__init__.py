"""Numerics that every generated module carries verbatim, as real (linted, type-checked) sources.

Each module here is ordinary Python: ruff checks and formats it, mypy checks it
(pyproject.toml), and tests import and exercise it directly.  The code generator copies the
part of each file below the line :data:`MARK` into the generated modules byte for byte (the
``numerics`` of :func:`pdlsym_derivation.codegen.context`), so that the generated modules
stay standalone: the emitted part uses only ``np`` (the generated module's
``import numpy as np``) and the names defined above it in the generated module.

* :mod:`.expm` -- the matrix exponential of a stack whose spectrum is known (Cayley-Hamilton
  with the spectrum the derivation proves, docs/numerics.md "Unit fields") and a per-matrix
  linear solve of stacks; the spectrum is an argument.
* :mod:`.propagation` -- the unit fields W_k, S_k as the exponential of the orders'
  constant-coefficient system (docs/numerics.md, "Unit fields"); calls the spec-dependent
  names of :mod:`.interface`, which each generated module prints.

Above the mark each file imports what the generated module provides in its place (numpy,
:mod:`.expm`'s functions, :mod:`.interface`'s declarations); those lines are not emitted.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent
#: the line after which a file of this package is emitted verbatim (the line itself is not)
MARK = "# ---- emitted verbatim into the generated modules below this line ----\n"
#: the files emitted into every rigid-wall model module, in this order
MODEL_NUMERICS = ("expm.py", "propagation.py")


def verbatim(name: str) -> str:
    """The emitted text of ``name`` (a file of this package): everything after :data:`MARK`,
    without the blank lines that separate it from the mark and with one final newline."""
    text = (HERE / name).read_text(encoding="utf-8")
    head, mark, body = text.partition(MARK)
    if not mark or MARK in body:
        raise ValueError(f"{name}: expected the mark {MARK.strip()!r} exactly once")
    return body.strip("\n") + "\n"
