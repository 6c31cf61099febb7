"""pdlsym_audit: every printed formula and quoted number of the paper against the rederivation.

``run_audit()`` takes the literal transcription (:mod:`pdlsym_derivation.paper`,
``printed.toml``) and the SymPy rederivation (:func:`pdlsym_derivation.pipeline.derive`) and
returns one :class:`AuditResult` per printed item.  No verdict is typed in anywhere: each status
comes from a comparison, and for a mismatch ``derived`` holds the corrected form.

How each kind is compared
-------------------------
* **operators** -- by their action on an arbitrary function ``w``: the two actions are split
  into terms (derivatives of ``w`` times coefficients) whose coefficients must agree exactly;
  second opinion: both actions evaluated at random points for a random smooth ``w`` with
  mpmath at 30 digits.
* **equations, conditions** -- up to a nonzero factor: ``lhs - rhs`` of the print must equal
  ``lambda * (lhs - rhs)`` of the derivation for one ``lambda != 0`` free of the unknown
  functions (matched term by term over the unknown-function terms; hereditary integrals are
  terms of their own).  Second opinion: random test functions for every unknown function and
  the kernel, hereditary integrals by mpmath quadrature.
* **coefficients** -- exact equality with the derived coefficient; for (2.13), the set of
  coefficient 8-tuples of the printed ansatz that solve the *derived* (2.11) is an affine space
  (a particular solution is fixed only up to homogeneous solutions) and a coefficient is judged
  on that space (a coordinate fixed on it must equal its value there; a free one together with
  the coordinates it is tied to).
* **solutions** -- by substitution into the derived equations (and, for (2.12), linear
  independence of the four basis functions).
* **Rabotnov's function** -- its Laplace transform term by term against the kernel
  ``K*(p) = 1/(1 + (tau p)^gamma)``.
* **numbers** -- recomputed from the paper's constants (see :data:`PAPER_CONSTANTS`); a printed
  number matches when the recomputed value rounds to it at the printed number of digits.

The second opinions are asked only where the symbolic comparison is inconclusive: an equality
it proves (exact arithmetic, ``expand``/``cancel``/``simplify`` to zero) stands; a difference it
finds may be a failure to simplify, so it is confirmed numerically, and a numeric "equal" turns
the verdict into ``not-checked``.  Verdicts are cached on disk (:mod:`.cache`), keyed by
everything they depend on.

Modules: :mod:`.comparison` (zero tests, canonical forms, term-by-term comparison),
:mod:`.numeric` (the numeric second opinion), :mod:`.references` (the derived form of every
printed item, read from the Derivation), the checkers :mod:`.checks`, :mod:`.solutions`,
:mod:`.conditions`, :mod:`.rabotnov`, :mod:`.numbers`, the :mod:`.registry` (label -> checker)
and :mod:`.run` (the entry point).  The package lives outside ``pdlsym_derivation``, so it is
outside the input hash of the generated code by construction.

Items that nothing in the derivation determines (literature inputs, plot times, ...) are
``not-checked`` with the reason.  Public API: :func:`run_audit`, :class:`AuditResult`,
:class:`AuditInputError`, :data:`KNOWN_LABELS`, :data:`STATUSES`, :func:`to_vocab_source`.
"""

from pdlsym._extras import require as _require

_require("derive", "pdlsym_audit (the symbolic audit)")

from .numbers import PAPER_CONSTANTS, default_inner_radius
from .registry import KNOWN_LABELS
from .results import STATUSES, AuditInputError, AuditResult
from .run import run_audit, validate_items
from .vocab import to_vocab_source

__all__ = [
    "PAPER_CONSTANTS",
    "KNOWN_LABELS",
    "STATUSES",
    "AuditInputError",
    "AuditResult",
    "default_inner_radius",
    "run_audit",
    "to_vocab_source",
    "validate_items",
]
