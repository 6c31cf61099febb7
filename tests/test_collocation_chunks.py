"""The collocation solves its parameter sets in chunks (a few MB of matrices each, see
``_collocation`` in derivation/templates/model.py.jinja): a set's value must not depend on
the chunk it lands in nor on its neighbours, because no product mixes sets."""

from __future__ import annotations

import numpy as np
from pdlsym_generated import paper


def test_sets_across_several_chunks_equal_one_set_at_a_time() -> None:
    """600 thin sets (N = 12: 227 a chunk, so three chunks) against single-set calls, bitwise."""
    rng = np.random.default_rng(7)
    b = rng.uniform(0.13, 0.3, 600)
    b1 = b * (1 + rng.uniform(0.03, 0.2, 600))
    nu = rng.uniform(0.28, 0.49, 600)
    r = b + rng.uniform(0, 1, 600) * (b1 - b)
    disp, stress = paper.order0_fields(r, nu, b, b1)
    for i in range(600):  # every set, so the chunk edges are among them
        d1, s1 = paper.order0_fields(r[i], nu[i], b[i], b1[i])
        assert np.array_equal(disp[:, i], d1), f"set {i}: displacement"
        assert np.array_equal(stress[:, i], s1), f"set {i}: stress"
