"""Matrix exponential of the unit-field systems and linear solve of stacks of small matrices,
emitted verbatim.

Everything below the mark is copied into the generated modules (:mod:`pdlsym_derivation.emitted`);
it needs only ``np``.  Both functions treat each matrix of a stack on its own: a result does
not depend on the other matrices in the stack nor on the stack's size (``np.matmul`` and
``np.linalg.solve`` call one small gemm, resp. gesv, per matrix; every sum runs in a fixed
order, elementwise).
"""

import numpy as np

# ---- emitted verbatim into the generated modules below this line ----

#: the series of c_j(t) (see ``_exp``) is summed to _TERMS terms for rho |t| <= _THETA:
#: the first term left out is below 3^36 / 36! = 4e-25 of the largest kept; larger rho |t|
#: are scaled by 2^-s into that range and squared back s times
_THETA = 3.0
_TERMS = 36
#: spectrum -> its table (``_table``), made once per spectrum
_TABLES: dict[tuple[int, ...], np.ndarray] = {}


def _solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``np.linalg.solve`` per matrix of a stack (P, n, n), (P, n, m); a singular matrix gives
    NaN for its own set instead of aborting the stack."""
    try:
        return np.linalg.solve(A, B)
    except np.linalg.LinAlgError:
        shape = np.broadcast_shapes(A.shape[:-2], B.shape[:-2]) + B.shape[-2:]
        out = np.full(shape, np.nan, dtype=np.result_type(A, B))
        for i in range(A.shape[0]):
            try:
                out[i] = np.linalg.solve(A[i], B[i])
            except np.linalg.LinAlgError:
                pass
        return out


def _table(spectrum: tuple[int, ...]) -> np.ndarray:
    """table[k, j], shape (_TERMS, n): the coefficient of lambda^j in lambda^k modulo
    P(lambda) = prod (lambda - root) over ``spectrum`` (n roots, with multiplicity), divided
    by k!.  Exact integer arithmetic (P is monic with integer coefficients); each entry is
    rounded once (int / int is correctly rounded)."""
    hit = _TABLES.get(spectrum)
    if hit is not None:
        return hit
    P = [1]  # coefficients, lowest degree first
    for root in spectrum:
        P = [(P[i - 1] if i else 0) - root * (P[i] if i < len(P) else 0) for i in range(len(P) + 1)]
    n = len(spectrum)
    rem = [1] + [0] * (n - 1)  # lambda^k mod P
    rows, fact = [], 1
    for k in range(_TERMS):
        fact *= max(k, 1)
        rows.append([c / fact for c in rem])
        top = rem[-1]  # lambda rem = top lambda^n + ..., and lambda^n = lambda^n - P
        rem = [(rem[i - 1] if i else 0) - top * P[i] for i in range(n)]
    table = _TABLES[spectrum] = np.array(rows)
    return table


def _exp(K: np.ndarray, t: np.ndarray, spectrum: tuple[int, ...]) -> np.ndarray:
    """exp(K t) for a stack of matrices K (P, n, n) whose characteristic polynomial is
    prod (lambda - root) over ``spectrum`` (the same for every matrix of the stack), and t
    (P,) real.

    Cayley-Hamilton: P(K) = 0 reduces every power K^k, k >= n, to the powers below n, so
    exp(K t) = sum_j c_j(t) K^j (j < n) with c_j(t) = sum_k table[k, j] t^k, the series of
    e^(lambda t) reduced modulo P (``_table``; cf. C. Moler and C. Van Loan, SIAM Rev. 45
    (2003) 3-49, methods 8 and 9).  The sum over j is Horner's rule in K (n - 1 products).
    The series is summed where rho |t| <= _THETA (rho the spectral radius); larger rho |t|
    are scaled by 2^-s (exact) and squared back s times, per matrix.  No solve, and no norm
    estimate: the spectrum is known.  exp(0) = I exactly (c = (1, 0, .., 0) at t = 0).
    """
    P, n = K.shape[0], K.shape[-1]
    rho = max(map(abs, spectrum))
    s = np.maximum(np.frexp(np.abs(t) * (rho / _THETA))[1], 0)  # rho |t| 2^-s < _THETA
    ts = t * np.ldexp(1.0, -s)
    powers = np.empty((P, 1, _TERMS))  # 1, t, t^2, ..: a running product, per matrix
    powers[:, 0, 0] = 1.0
    powers[:, 0, 1:] = ts[:, None]
    np.multiply.accumulate(powers, axis=2, out=powers)
    c = (powers @ _table(spectrum))[:, 0]  # (P, n): one small product per matrix
    diag = slice(None, None, n + 1)
    X = c[:, n - 1, None, None] * K
    X.reshape(P, n * n)[:, diag] += c[:, n - 2, None]
    for j in range(n - 3, -1, -1):
        X = X @ K
        X.reshape(P, n * n)[:, diag] += c[:, j, None]
    for j in range(int(np.maximum.reduce(s, axis=None, initial=0))):
        sq = s > j
        Y = X[sq]
        X[sq] = Y @ Y
    return X
