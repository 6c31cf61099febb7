"""The registry of code-generation families: one entry per socket wall (spec key ``outer``).

Each family is a :class:`.printing.Family` whose ``build(spec, jobs)`` yields a complete
:class:`.printing.PrintSpec` (template, hashed templates, context); the framework
(:mod:`.codegen`) looks the family up by ``spec.outer`` and renders whatever it gets, with no
knowledge of the family itself.  A new wall is a new module with a ``FAMILY`` listed here
(and its key in :data:`.spec.OUTERS`).
"""

from __future__ import annotations

from . import bonegen, rigidgen
from .printing import Family
from .spec import Spec

#: every family, by the ``outer`` of the specs it prints
FAMILIES: dict[str, Family] = {f.outer: f for f in (rigidgen.FAMILY, bonegen.FAMILY)}


def family(spec: Spec) -> Family:
    """The family that prints ``spec`` (the spec's ``outer`` is validated against the same
    keys, :data:`.spec.OUTERS`)."""
    try:
        return FAMILIES[spec.outer]
    except KeyError:
        raise ValueError(
            f"outer={spec.outer!r} has no code-generation family: need one of {', '.join(FAMILIES)}"
        ) from None
