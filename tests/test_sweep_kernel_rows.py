"""The sweep's distinct kernel rows (``pdlsym.sweep.study._unique_rows``): the rows, their
order and the inverse of ``np.unique(axis=0, return_inverse=True)``, which it replaces for
speed (one lexsort of the columns instead of a sort of the rows as records)."""

from __future__ import annotations

import numpy as np
import pytest

from pdlsym.sweep.study import _unique_rows


@pytest.mark.parametrize("n", [0, 1, 2, 7, 1000])
def test_distinct_rows_and_inverse_equal_numpys(n) -> None:
    rng = np.random.default_rng(n)
    # few distinct values per column, so rows repeat and ties are broken by later columns;
    # a signed zero equals zero (as for np.unique)
    a = rng.choice([-0.0, 0.0, 0.25, 1e-300, 3.0, 1e300], size=(n, 3))
    uniq, inv = _unique_rows(a)
    want_u, want_inv = np.unique(a, axis=0, return_inverse=True)
    assert np.array_equal(uniq, want_u)
    assert np.array_equal(inv, want_inv.ravel())
    assert np.array_equal(uniq[inv], a)
