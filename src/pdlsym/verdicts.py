"""One vocabulary of verdicts, shared by the audit (symbolic) and the claims (runtime).

A printed item or a claim of the paper gets exactly one of :data:`VERDICTS` per model variant:

* ``match`` -- the value recomputed here agrees with the printed one (for a quoted number:
  it rounds to the printed digits, :func:`rounds_to_printed`);
* ``mismatch`` -- it does not;
* ``not-checked`` -- nothing decides it (a literature input, a plot time, or a model variant
  fitted to this very number, which would make the comparison circular).

Standard library only: the runtime and the SymPy-side audit import the same words and the same
rounding rule, so the same label cannot be judged with two vocabularies.
"""

from __future__ import annotations

__all__ = [
    "AGREEMENT_RTOL",
    "MATCH",
    "MISMATCH",
    "NOT_CHECKED",
    "VERDICTS",
    "printed_tolerance",
    "rounds_to_printed",
    "verdict",
]

MATCH = "match"
MISMATCH = "mismatch"
NOT_CHECKED = "not-checked"
VERDICTS = (MATCH, MISMATCH, NOT_CHECKED)

#: relative agreement required between a number the audit recomputes (mpmath, 30-40 digits)
#: and the same number from the runtime (double precision, numerical Laplace inversion ~1e-13,
#: root finding): far below every printed precision, far above the runtime's error
AGREEMENT_RTOL = 1e-8


def verdict(ok: bool) -> str:
    """``match`` or ``mismatch``."""
    return MATCH if ok else MISMATCH


def printed_tolerance(value: float) -> float:
    """Half a unit in the last printed digit of ``value`` (trailing zeros are not significant).

    6.06e-16 -> 5e-19, 0.7 -> 0.05, 18000.0 ("about five hours", 5 h) -> 500.
    """
    text = repr(float(value))
    mant, _, ex = text.lower().partition("e")
    exp10 = int(ex) if ex else 0
    digits = mant.replace("-", "")
    whole, _, frac = digits.partition(".")
    frac = frac.rstrip("0")
    if frac:
        last = -len(frac)
    else:
        last = len(whole) - len(whole.rstrip("0"))
    return 0.5 * 10.0 ** (last + exp10)


def rounds_to_printed(value: float, printed: float) -> bool:
    """Does ``value`` round to ``printed`` at its printed number of digits?"""
    return abs(float(value) - printed) <= printed_tolerance(printed) * (1 + 1e-12)
