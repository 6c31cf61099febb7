"""The unit fields W_k, S_k of a generated model module by a matrix exponential, emitted verbatim.

Everything below the mark is copied into each rigid-wall model module
(:mod:`pdlsym_derivation.emitted`), after the numerics of :mod:`.expm` and after the
spec-dependent names it calls, which the module prints from the derivation
(:mod:`.interface`): ``_system``, ``_SYSTEM_CONSTANT`` and ``_SYSTEM_VARIABLE`` (the Euler
form of the unit-field problems), ``_DATA`` and ``_CONDITIONS`` (the boundary conditions of
W_1: their values and the components of z they prescribe), ``_POWER`` (the power
of r of the forcing) and ``_closed_form`` (the closed form, for thick ligaments).  The method and its measured accuracy: docs/numerics.md,
"Unit fields".
"""

from typing import TYPE_CHECKING

import numpy as np

from .expm import _exp, _solve

if TYPE_CHECKING:
    from .interface import (
        _CONDITIONS,
        _DATA,
        _POWER,
        _SPECTRUM,
        _SYSTEM_CONSTANT,
        _SYSTEM_VARIABLE,
        _closed_form,
        _system,
    )

# ---- emitted verbatim into the generated modules below this line ----

#: (set, radius) pairs per chunk, solved with their parameter sets: the temporaries stay a
#: few MB (larger stacks were slower per matrix)
_CHUNK = 1024
#: log(b1/b) above which the closed form is evaluated instead (b1/b > 4): measured against
#: 60-digit references, the exponential is <= 4e-14 up to b1/b = 3 and 2e-13 at 5, 1e-8 at
#: 100 (harmonic 2); the closed form <= 5e-13 from b1/b = 3 and <= 6e-14 from 5
_THICK = 1.3862943611198906
#: (eta, b, b1) of a harmless set, solved in place of one without a solution
_STANDIN = np.array([[0.25], [1.0], [2.0]])


#: dtype -> the constant entries of ``_coefficients``' layout (``_constants``)
_CONSTANTS: dict[np.dtype, np.ndarray] = {}


def _constants(dtype: np.dtype) -> np.ndarray:
    """``_SYSTEM_CONSTANT`` (M, G, Ot; 0 where ``_system`` sets an entry) followed by the two
    rows of the identity that O adds (e_3, e_4: r S_rr = r T_r, r S_rp = r T_phi), as an
    array of ``dtype``, made once per dtype (read-only)."""
    hit = _CONSTANTS.get(dtype)
    if hit is None:
        hit = np.array((*_SYSTEM_CONSTANT, 0, 0, 1, 0, 0, 0, 0, 1), dtype=dtype)
        hit.flags.writeable = False
        _CONSTANTS[dtype] = hit
    return hit


def _coefficients(
    eta: np.ndarray, b: np.ndarray, orders: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The orders' problems as one system dZ/dt = K Z in t = log(r/b) with constant K, shape
    (P, 4 orders, 4 orders); the scale c of Z_k, shape (P,); and O, shape (P, 4, 4), with
    r (S_rr, S_pp, S_rp, S_zz) = O z (the rows of Ot of ``_system`` and two of the identity),
    for the P parameter sets (eta, b).

    Z_k = (r/b)^(-q k) z_k / c^k for the order k = 0, 1, ..: the forcing r^q G w of
    ``_system`` becomes b^q G / c (W_(k-1) in the sub-diagonal block) and the diagonal block
    M - q k I.  c, a power of two near b^q max|G|, balances the blocks (G ~ 1/eta grows as
    nu -> 1/2): the norm of K, and with it the squarings of exp(K t), stays near one order's
    (unbalanced, W_1 of two orders lost four digits at nu = 0.49999).  Scaling by c is exact.
    """
    P, n = eta.shape[0], 4 * orders
    # M, G, Ot row by row, then the two rows of O from the identity (r S_rr = r T_r, r S_rp =
    # r T_phi): one array of constants per dtype (made once), the variable entries set in it
    flat = np.empty((P, len(_SYSTEM_CONSTANT) + 8), dtype=eta.dtype)
    flat[:] = _constants(eta.dtype)
    # one real set: its NumPy scalar through the same expressions (each operation rounds
    # as on an array, a tenth of the overhead of a one-element array's)
    one = P == 1 and eta.dtype.kind == "f"
    flat[:, _SYSTEM_VARIABLE] = np.array(_system(eta[0] if one else eta)).T
    M = flat[:, :16].reshape(P, 4, 4)
    O = flat[:, 24:].reshape(P, 4, 4)[:, [2, 0, 3, 1]]  # rows r (S_rr, S_pp, S_rp, S_zz)
    if orders == 1:
        return M, np.ones(P), O
    G = (b**_POWER)[:, None] * flat[:, 16:24]
    frac, e = np.frexp(np.maximum.reduce(np.abs(G), axis=1))
    c = np.ldexp(1.0, e - (frac < 0.7071067811865476))  # 2^round(log2 max|b^q G|)
    G = (G / c[:, None]).reshape(P, 4, 2)
    K = np.zeros((P, n, n), dtype=eta.dtype)
    for k in range(orders):
        K[:, 4 * k : 4 * k + 4, 4 * k : 4 * k + 4] = M
        if k:
            K[:, 4 * k : 4 * k + 4, 4 * k - 4 : 4 * k - 2] = G
    K.reshape(P, n * n)[:, :: n + 1] -= np.repeat(_POWER * np.arange(orders), 4)  # - q k I
    return K, c, O


def _root_state(Phi: np.ndarray, b: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Z at r = b for each set, shape (P, 4 orders), from Phi = exp(K log(b1/b)).

    Each surface prescribes two components of z = (U, V, r S_rr, r S_rphi) (``_CONDITIONS``,
    one radial, one tangential; a traction t as r S = r t): W_1 the data ``_DATA``, the
    higher orders zero (Z_k and z_k differ by a scale, zero stays zero).  The two prescribed
    components of every order at r = b are set, the other two solved so that Phi Z(b) meets
    the conditions at r = b1 (a 2 orders x 2 orders solve; for displacement data at both
    surfaces the unknowns are the tractions at b)."""
    P, n = Phi.shape[:2]
    m = n // 4
    inner, outer = list(_CONDITIONS[:2]), list(_CONDITIONS[2:])
    free = [i for i in range(4) if i not in inner]
    blocks = Phi.reshape(P, m, 4, m, 4)[:, :, outer]  # [set, order, condition, order, comp.]
    Z = np.zeros((P, m, 4), dtype=Phi.dtype)
    # the conditions at b1 less what the prescribed components at b contribute; z_0's values
    # are a traction scaled by the radius, a displacement as it is (a zero datum adds nothing,
    # a unit one no product: both exact)
    target = np.zeros((P, m, 2), dtype=Phi.dtype)
    for j in range(2):
        if not _DATA[j]:
            continue
        col = blocks[:, :, :, 0, inner[j]]
        if inner[j] > 1:
            Z[:, 0, inner[j]] = _DATA[j] * b
            target -= col * (_DATA[j] * b)[:, None, None]
        else:
            Z[:, 0, inner[j]] = _DATA[j]
            if _DATA[j] == 1.0:
                target -= col
            elif _DATA[j] == -1.0:
                target += col
            else:
                target -= col * _DATA[j]
    for j in range(2):
        if _DATA[2 + j]:
            target[:, 0, j] += _DATA[2 + j] * (b1 if outer[j] > 1 else 1.0)
    A = blocks[..., free].reshape(P, 2 * m, 2 * m)  # the conditions at b1 of the free ones
    Z[:, :, free] = _solve(A, target.reshape(P, 2 * m, 1)).reshape(P, m, 2)
    return Z.reshape(P, n)


def _fields_of_pairs(
    out: np.ndarray, x: np.ndarray, of: np.ndarray, sets: np.ndarray, orders: int
) -> None:
    """Fill ``out`` (pairs, orders, 6) for the radii ``x`` of the parameter sets
    ``sets[:, of]`` (rows eta, b, b1, or Re eta, Im eta, b, b1 for a complex nu; every set
    has a pair).

    One exponential call for the sets' exp(K log(b1/b)) and the pairs' exp(K log(r/b)),
    then the sets' root states and Z(r) = exp(K log(r/b)) Z(b) per pair (exp(0) = I exactly:
    Z(b) itself at the root).  What only bad sets, pairs at the root or the boundary need
    is done only when there are any, and with one pair per set (a single point) the
    per-pair copies of the sets' arrays are the arrays themselves: the same operations on
    the same numbers, so a value does not depend on its neighbours.
    """
    eta = sets[0] + 1j * sets[1] if len(sets) == 4 else sets[0]  # complex: (Re, Im) rows
    b, b1 = sets[-2:]
    L = np.log1p((b1 - b) / b)
    ok = (L > 0) & (L < np.inf) & np.isfinite(eta)
    good = bool(ok.all())
    if not good:
        eta, b, b1 = (np.where(ok, v, s) for v, s in zip((eta, b, b1), _STANDIN, strict=True))
    K, c, O = _coefficients(eta, b, orders)
    P = K.shape[0]
    if not np.isfinite(K).all():  # e.g. nu = 1/2: G has a pole (which does not enter
        ok &= np.logical_and.reduce(np.isfinite(K).reshape(P, -1), axis=1)  # order 1)
        K[~ok] = 0.0  # no NaN reaches a solve
        good = False
    each = P == x.size  # one pair per set: ``of`` is 0, 1, .., P - 1 (pairs sorted by set)

    def per_pair(v: np.ndarray) -> np.ndarray:
        return v if each else v[of]

    bp = per_pair(b)
    t = np.log1p((x - bp) / bp)
    moved = t != 0.0  # at r = b, exp(0) = I: only the pairs elsewhere are exponentiated
    everywhere = bool(moved.all())
    # K's diagonal blocks are M - q k I: its spectrum is M's shifted by -q k per order
    spectrum = (
        tuple(x - _POWER * k for k in range(orders) for x in _SPECTRUM) if orders > 1 else _SPECTRUM
    )
    Kp = per_pair(K) if everywhere else per_pair(K)[moved]
    X = _exp(
        np.concatenate([K, Kp]),
        np.concatenate([L if good else np.where(ok, L, 1.0), t if everywhere else t[moved]]),
        spectrum,
    )
    z = per_pair(_root_state(X[:P], b, b1))  # Z(b), per pair
    if everywhere:
        z = (X[P:] @ z[:, :, None])[..., 0]
    else:
        z[moved] = (X[P:] @ z[moved][:, :, None])[..., 0]
    z = z.reshape(-1, orders, 4)  # Z(r) per order
    for k in range(1, orders):  # z_k = c^k (r/b)^(q k) Z_k
        z[:, k] *= (per_pair(c) ** k * (x / bp) ** (_POWER * k))[:, None]
    out[:, :, :2] = z[:, :, :2]
    out[:, :, 2:] = (z @ per_pair(O).transpose(0, 2, 1)) / x[:, None, None]
    far = ok & (L > _THICK)
    if far.any():
        far = per_pair(far)
        disp, stress = _closed_form(x[far], 0.5 - per_pair(eta)[far], bp[far], per_pair(b1)[far])
        out[far] = np.concatenate([disp[:orders], stress[:orders]], axis=1).transpose(2, 0, 1)
    at_b, at_b1 = ~moved, x == per_pair(b1)
    if not everywhere or at_b1.any():  # the data, exactly (thick sets: the closed form
        for at, j in ((at_b, 0), (at_b, 1), (at_b1, 2), (at_b1, 3)):  # is not exact there)
            col = _CONDITIONS[j] + (_CONDITIONS[j] == 3)  # U, V, S_rr, S_rp in out
            out[at, 0, col] = _DATA[j]
            out[at, 1:, col] = 0.0
    if not good:
        out[~per_pair(ok)] = np.nan


def _propagation(
    r: np.ndarray,
    nu: np.ndarray | None,
    b: np.ndarray,
    b1: np.ndarray,
    orders: int,
    eta: np.ndarray | None = None,
) -> np.ndarray:
    """U, V, S_rr, S_pp, S_rp, S_zz of W_1 .. W_orders at r: shape (orders, 6, *shape).

    The distinct (set, r) pairs, grouped by parameter set (nu, b, b1), go through
    ``_fields_of_pairs`` in chunks that bound the memory; each set is solved once per chunk
    it has pairs in, each pair propagated once: Z(r) = exp(K log(r/b)) Z(b).  A thick
    ligament (b1/b > e^_THICK) takes the closed form instead: shooting across it is
    conditioned like (b1/b)^(2 (n + 1)), the closed form's basis is not nearly dependent
    there.  The data hold exactly at r = b and b1.  Sets without a solution (b1 <= b, NaN,
    coefficients that overflow) give NaN, without warnings.  Every product and solve treats
    one small matrix at a time (``_exp``): a value does not depend on how many points or
    sets share the call, nor on the chunk they land in.
    """
    with np.errstate(all="ignore"):  # once for the call: bad sets become NaN, silently
        r = np.asarray(r, dtype=float)
        b, b1 = np.asarray(b, dtype=float), np.asarray(b1, dtype=float)
        # eta = 1/2 - nu, or given (a Laplace-domain eta*(p): 1/2 - nu* would lose its digits)
        eta = np.asarray(0.5 - np.asarray(nu) if eta is None else eta)
        cplx = np.iscomplexobj(eta)  # a complex nu (a p-dependent one, nu*(p)): Re and Im rows
        eta = eta.astype(complex if cplx else float, copy=False)
        shape = np.broadcast(r, eta, b, b1).shape
        n = 5 if cplx else 4
        keys = np.empty((n, *shape))  # eta (or Re eta, Im eta), b, b1, r of every point
        keys[0], keys[n - 3], keys[n - 2], keys[n - 1] = eta.real, b, b1, r
        if cplx:
            keys[1] = eta.imag
        keys = keys.reshape(n, -1)
        size = keys.shape[1]
        back = None
        pair_set = np.zeros(size, dtype=int)
        if size > 1:  # sorted by set, then r: the distinct sets and pairs, each once
            order = np.lexsort(keys[::-1])
            keys = keys[:, order]
            new = np.ones((2, size), dtype=bool)  # a new set, a new pair
            step = keys[:, 1:] != keys[:, :-1]
            new[0, 1:] = np.logical_or.reduce(step[:-1], axis=0)
            new[1, 1:] = new[0, 1:] | step[-1]
            back = np.empty(size, dtype=int)
            back[order] = np.cumsum(new[1]) - 1
            pair_set = (np.cumsum(new[0]) - 1)[new[1]]
            sets, keys = keys[:-1, new[0]], keys[:, new[1]]
        else:
            sets = keys[:-1]
        x = keys[-1]
        out = np.empty((x.size, orders, 6), dtype=eta.dtype)
        for lo in range(0, x.size, _CHUNK):
            ids = pair_set[lo : lo + _CHUNK]
            first = ids[0]
            chunk = slice(lo, lo + _CHUNK)
            _fields_of_pairs(
                out[chunk], x[chunk], ids - first, sets[:, first : ids[-1] + 1], orders
            )
    if back is not None:
        out = out[back]
    nd = len(shape)
    return out.reshape(*shape, orders, 6).transpose(nd, nd + 1, *range(nd))
