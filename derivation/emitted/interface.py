"""The spec-dependent names that :mod:`.propagation` calls: each generated model module prints
them (from the derivation, :func:`pdlsym_derivation.codegen.context`) above the verbatim
numerics.  Declarations only, for the type checker and the reader; nothing here is emitted,
and the functions raise if called.
"""

from __future__ import annotations

import numpy as np

#: unit data of W_1: the values of the four boundary conditions (inner radial, inner
#: tangential, outer radial, outer tangential), cf. (2.14)
_DATA: tuple[float, float, float, float]
#: the component of z = (U, V, r S_rr, r S_rphi) each condition prescribes (0 .. 3)
_CONDITIONS: tuple[int, int, int, int]
#: q: the forcing of W_(k+1) by W_k carries r^q in the Euler form of ``_system``
_POWER: int
#: the eigenvalues of M with multiplicity (the exponents of r of the homogeneous solutions):
#: integers, the same for every nu (``pdlsym_derivation.firstorder.spectrum``)
_SPECTRUM: tuple[int, ...]
#: the 32 entries of M (4 x 4), G (4 x 2) and Ot (2 x 4), row by row, one matrix after the
#: other: the constant ones, 0 in place of those that depend on eta
_SYSTEM_CONSTANT: tuple[float, ...]
#: the positions in that layout of the entries ``_system`` returns
_SYSTEM_VARIABLE: tuple[int, ...]


def _system(eta: np.ndarray) -> tuple[np.ndarray, ...]:
    """The entries of M, G and Ot at eta = 1/2 - nu that depend on eta, each of eta's shape,
    in the order of ``_SYSTEM_VARIABLE``.  The unit-field problems in t = log r for
    z = (U, V, r T_r, r T_phi) are dz/dt = M z + r^q G w (w = (U, V) of the previous order),
    and r (S_pp, S_zz) = Ot z (:func:`pdlsym_derivation.firstorder.euler_form`)."""
    raise NotImplementedError("_system is printed into each generated module")


def _closed_form(
    r: np.ndarray, nu: np.ndarray, b: np.ndarray, b1: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """W_k (ORDERS, 2, *shape) and S_k / E0 (ORDERS, 4, *shape) from the closed form of the
    derivation (the generated helpers ``_gamma``, ``_constants<k>``, ``_field<k>``)."""
    raise NotImplementedError("_closed_form is printed into each generated module")
