"""The Fourier-reduced (harmonic n) strain operator of a body of revolution, for the 3-D tooth.

A displacement field of one angular harmonic n in cylindrical coordinates (r, theta, z)::

    parity +1:  u_r = U(r, z) cos(n theta),  u_theta = V(r, z) sin(n theta),  u_z = W(r, z) cos(n theta)
    parity -1:  u_r = U(r, z) sin(n theta),  u_theta = V(r, z) cos(n theta),  u_z = W(r, z) sin(n theta)

has strains whose angular dependence separates: the components rr, theta-theta, zz and rz
carry the angular factor of u_r, the components r-theta and theta-z that of u_theta, and
their amplitudes are a linear operator B in (U, V, W) and their first derivatives in the
meridional plane (Zienkiewicz & Taylor, *The Finite Element Method*, Vol. 1, 6th ed. 2005,
Sec. 9.3 "axisymmetric solids with non-symmetric loading")::

    e_rr = U_r,      e_tt = (U + s n V)/r,       e_zz = W_z,     g_rz = U_z + W_r,
    g_rt = V_r - V/r - s n U/r,                  g_tz = V_z - s n W/r          (s = parity)

(engineering shears g = 2 e).  n = 1, parity +1 holds the rigid translation along x
(U = u, V = -u) and the tipping about the y axis (U = theta (z - z_ref), V = -U,
W = -theta r); n = 0, parity +1 the axisymmetric motion along the axis (U, W), n = 0,
parity -1 the torsion about it (V alone).

:func:`derive` computes B from the textbook cylindrical strain--displacement relations and
:func:`check` verifies it by substitution along an independent route: the Cartesian
components of the same field, differentiated in Cartesian coordinates by the chain rule,
symmetrised and rotated back to (r, theta, z) -- residual 0 for a symbolic n, both parities.
The runtime's meridional finite elements (``pdlsym.tooth3d``) evaluate this operator;
``tests/test_tooth3d_derivation.py`` compares the two at random points.
"""

from __future__ import annotations

import functools

import sympy as sp

__all__ = ["COMPONENTS", "FIELDS", "check", "derive", "operator"]

#: Voigt order of the strain amplitudes (engineering shears)
COMPONENTS = ("rr", "tt", "zz", "rz", "rt", "tz")
#: the columns of B: each field and its r- and z-derivatives
FIELDS = ("U", "U_r", "U_z", "V", "V_r", "V_z", "W", "W_r", "W_z")

r, z, theta = sp.symbols("r z theta", positive=True)
n = sp.Symbol("n", integer=True, nonnegative=True)
U, V, W = (sp.Function(name)(r, z) for name in ("U", "V", "W"))


def _angular(parity: int) -> tuple[sp.Expr, sp.Expr]:
    """The angular factors (of u_r and u_z, of u_theta) of a parity."""
    if parity == 1:
        return sp.cos(n * theta), sp.sin(n * theta)
    return sp.sin(n * theta), sp.cos(n * theta)


def _cylindrical_strain(ur, ut, uz) -> dict[str, sp.Expr]:
    """The textbook small-strain components in cylindrical coordinates (engineering shears)."""
    return {
        "rr": sp.diff(ur, r),
        "tt": (ur + sp.diff(ut, theta)) / r,
        "zz": sp.diff(uz, z),
        "rz": sp.diff(ur, z) + sp.diff(uz, r),
        "rt": sp.diff(ut, r) - ut / r + sp.diff(ur, theta) / r,
        "tz": sp.diff(ut, z) + sp.diff(uz, theta) / r,
    }


@functools.lru_cache(maxsize=2)
def derive(parity: int = 1) -> dict[str, sp.Expr]:
    """Strain amplitudes (the angular factor divided out) of the harmonic-n field of
    ``parity``: a dict over :data:`COMPONENTS`, linear in U, V, W and their derivatives."""
    if parity not in (1, -1):
        raise ValueError(f"parity={parity!r} is invalid: need +1 or -1")
    a, b = _angular(parity)
    e = _cylindrical_strain(U * a, V * b, W * a)
    out = {}
    for comp in COMPONENTS:
        factor = a if comp in ("rr", "tt", "zz", "rz") else b
        out[comp] = sp.simplify(sp.expand_trig(e[comp] / factor))
    return out


def operator(parity: int = 1) -> sp.Matrix:
    """B (6 x 9): the strain amplitudes of :data:`COMPONENTS` per column of :data:`FIELDS`,
    entries in r, n."""
    amp = derive(parity)
    cols = [U, U.diff(r), U.diff(z), V, V.diff(r), V.diff(z), W, W.diff(r), W.diff(z)]
    syms = sp.symbols("c0:9")
    rows = []
    for comp in COMPONENTS:
        expr = amp[comp]
        # replace derivatives first, then the functions themselves
        for s_, c in sorted(zip(syms, cols, strict=True), key=lambda p: -sp.count_ops(p[1])):
            expr = expr.subs(c, s_)
        rows.append([sp.simplify(sp.diff(expr, s_)) for s_ in syms])
    B = sp.Matrix(rows)
    # linear: nothing left after removing B times the columns
    lin = B * sp.Matrix(syms)
    for k, comp in enumerate(COMPONENTS):
        expr = amp[comp]
        for s_, c in sorted(zip(syms, cols, strict=True), key=lambda p: -sp.count_ops(p[1])):
            expr = expr.subs(c, s_)
        assert sp.simplify(expr - lin[k]) == 0, comp
    return B


def check(parity: int = 1) -> dict[str, sp.Expr]:
    """Residuals (all 0) of the strain amplitudes against the Cartesian route: the field's
    Cartesian components u_x, u_y, u_z as functions of (r, theta, z), differentiated by
    d/dx = cos d/dr - sin/r d/dtheta, d/dy = sin d/dr + cos/r d/dtheta, symmetrised, rotated to
    (r, theta, z) and divided by the angular factor."""
    a, b = _angular(parity)
    ur, ut, uz = U * a, V * b, W * a
    c, s = sp.cos(theta), sp.sin(theta)
    ux = ur * c - ut * s
    uy = ur * s + ut * c

    def dx(f):
        return c * sp.diff(f, r) - s / r * sp.diff(f, theta)

    def dy(f):
        return s * sp.diff(f, r) + c / r * sp.diff(f, theta)

    def dz(f):
        return sp.diff(f, z)

    comps = (ux, uy, uz)
    grad = sp.Matrix(3, 3, lambda i, j: (dx, dy, dz)[j](comps[i]))
    eps = (grad + grad.T) / 2
    Q = sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])  # columns: e_r, e_theta, e_z
    e = Q.T * eps * Q
    cart = {
        "rr": e[0, 0],
        "tt": e[1, 1],
        "zz": e[2, 2],
        "rz": 2 * e[0, 2],
        "rt": 2 * e[0, 1],
        "tz": 2 * e[1, 2],
    }
    amp = derive(parity)
    # cos(theta), sin(theta) as symbols C, S: the residual is a polynomial in them, reduced
    # modulo C^2 + S^2 - 1 (cos(n theta), sin(n theta) stay as they are)
    C, S_ = sp.symbols("C S")
    res = {}
    for comp in COMPONENTS:
        factor = a if comp in ("rr", "tt", "zz", "rz") else b
        poly = sp.expand((cart[comp] - amp[comp] * factor).subs({c: C, s: S_}))
        res[comp] = sp.reduced(poly, [C**2 + S_**2 - 1], C, S_)[1] if poly != 0 else poly
    return res
