"""The whole tooth in 3-D: a rigid root of revolution in a ligament layer solved as a body of
revolution (Fourier-reduced mixed finite elements in the meridional plane).

:class:`pdlsym.Tooth` stacks plane-strain slices: no shear between slices, no axial flow of the
nearly incompressible ligament, no resistance to the vertical displacement of a tipped
section.  :class:`Tooth3D` solves the ligament between the rigid root r = b(z) and the rigid
socket r = b1(z) (the same :class:`pdlsym.Root`, the same layer b1 - b as the slices) as a 3-D
elastic body, with a traction-free crest z = 0 and a traction-free cut end at z = end (the
root's ``apex_cutoff``; ``end="sliding"`` and ``crest="sliding"`` instead hold u_z = 0 with no
shear, where the slices are exact on a cylinder), or (``apex="closed"``, a paraboloid) with
the layer of constant thickness along the normal wrapping the apex down to the axis.
``Model(outer="bone", E_bone=, nu_bone=, b2=)`` bonds an elastic bone layer of the slices'
thickness b2 - b1 to the socket wall, clamped outside (:class:`_Bonded`).
docs/tooth3d.md states method, assumptions and measured accuracy.

Method
------
* **Fourier reduction** (Zienkiewicz & Taylor, *The Finite Element Method*, Vol. 1, 6th ed.
  2005, Sec. 9.3): the rigid translation u along x and the tipping theta about the y axis at
  depth z_ref are the first harmonic, u_r = U(r, z) cos(phi), u_phi = V sin(phi),
  u_z = W cos(phi), with U = V = W = 0 on the socket and U = u + theta (z - z_ref),
  V = -U, W = -theta r on the root.  The strains of one harmonic are the operator
  ``derivation/meridional.py`` derives and checks by substitution (:func:`strain_operator`);
  the angular integrals (pi for n = 1) make the meridional energy the 3-D energy.  Harmonic 0
  holds the intrusion along the axis (U, W and the pressure) and the rotation about it
  (V = omega r on the root, div u = 0: no pressure): :meth:`Tooth3D.rigid_stiffness`.
* **Mixed (displacement--pressure) elements** (Brezzi & Fortin, *Mixed and Hybrid Finite
  Element Methods*, 1991, Ch. VI; Taylor & Hood 1973): biquadratic displacements, bilinear
  continuous pressure pi = K div u on a structured isoparametric mesh of the thin layer
  (``thickness`` elements through it, graded along the root toward the crest and the end);
  the pair is inf-sup stable, so the solution does not lock as nu -> 1/2 (nu = 0.4999 is
  measured in the tests).  Sparse assembly and LU with scipy.sparse.
* **The moduli enter as mu and c = mu/K only.**  With the shear energy mu A and the pressure
  pi = mu pihat the discrete system is mu [[A, B^T], [B, -c M]]; eliminating the
  displacements once, S = B A^-1 B^T, and diagonalising S phi = lambda M phi gives the
  stiffness of the generalized coordinates q = [u, theta] for *every* c exactly::

      K(mu, K) = mu (K_A + sum_i h_i h_i^T / (lambda_i + c)),   c = mu / K,

  (the Schur complement in its spectral form; lambda_i > 0).  One factorisation and one
  eigen-decomposition serve every modulus ratio, real or complex.
* **Bone** (``outer="bone"``): the elastic bone layer (the same Q2/Q1 elements on its own
  mesh, its pressure its own, so it may jump at the interface) is condensed once onto the
  interface dofs u_I, S_b per unit mu_b.  The ligament's operator above is built with u_I
  prescribed beside q, D(c) over [q, u_I]; with x = mu/mu_b the stiffness per unit mu is
  the Schur complement D_qq - D_qI (D_II + S_b/x)^-1 D_Iq.  The bone does not relax, so it
  is no longer of the form mu f(c).  For one kernel (c fixed) the pencil D_II v = s S_b v
  diagonalises it once for every x: Khat = D_qq - sum_i g_i g_i^T x/(x s_i + 1), exact at
  every node.  For separate kernels, c and x both vary with p: one dense complex solve of
  the interface per node (exact; its cost is measured in docs/tooth3d.md).

Time
----
The viscoelastic ligament is quasi-static (the order eps^0 of (2.9)); in the Laplace domain
mu*(p) = mu0 g_s(p), K*(p) = K0 g_b(p) (g = 1 - K*(p) of the shear and bulk kernels;
one kernel: g_b = g_s, the paper's (2.1) at constant nu), so K*(p) = mu0 g_s Khat(c0 g_s/g_b)
is evaluated at the engine's nodes (:meth:`Tooth3D._k_star`) and inverted by the engine's one
contraction (:func:`pdlsym.engine.invert_nodes`) -- the path :class:`pdlsym.Tooth` uses for
creep.  With one kernel c is constant and K*(p) = K_el g(p): the correspondence principle
(forces relax with R(t), the root creeps with J(t)); with an elastic bone wall it does not
(K*(p) = mu0 g Khat(c0, mu0 g/mu_b)).  Everything of :class:`pdlsym.Tooth` that
is defined by K*(p) -- creep under a :class:`~pdlsym.tooth.CrownForce`, mobility, centre of
resistance, M/F, the complex stiffness -- is inherited unchanged.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from threadpoolctl import threadpool_limits

from . import _validate as _v
from . import engine, quantities
from .kernels import one_minus_K_star_unchecked
from .loads import Load, Step
from .model import Model
from .root import Root
from .tooth import CrownForce, Tooth, _history

__all__ = ["APEX", "ENDS", "Mesh", "Tooth3D", "strain_operator"]

#: conditions of the crest z = 0 and of the cut end: traction-free, or u_z = 0 without shear
ENDS = ("free", "sliding")
#: the apex: the layer ends at the root's apex_cutoff, or wraps the apex down to the axis
APEX = ("cut", "closed")
#: default elements through the layer and the grading along the root (measured: the mesh
#: convergence in docs/tooth3d.md)
DEFAULT_THICKNESS = 4
DEFAULT_REFINE = 1.0
#: elements through a bone layer (sizes doubling outward; measured against the reference in
#: docs/tooth3d.md)
DEFAULT_BONE_ELEMENTS = 4

_GAUSS = np.polynomial.legendre.leggauss(4)


def strain_operator(
    N: NDArray[np.float64], dNr: NDArray[np.float64], dNz: NDArray[np.float64], r, n: int
) -> NDArray[np.float64]:
    """The harmonic-n strain amplitudes (rr, tt, zz, rz, rt, tz; engineering shears) per nodal
    (U, V, W) of parity +1 (u_r = U cos(n phi), u_phi = V sin(n phi), u_z = W cos(n phi)).

    The operator of ``derivation/meridional.py`` (checked there by substitution)::

        e_rr = U_r, e_tt = (U + n V)/r, e_zz = W_z, g_rz = U_z + W_r,
        g_rt = V_r - V/r - n U/r, g_tz = V_z - n W/r

    Parameters
    ----------
    N, dNr, dNz : ndarray, shape (..., k)
        k shape functions and their r- and z-derivatives (1/m) at the points.
    r : array_like, shape (...)
        Radii of the points, m (> 0).
    n : int
        The harmonic.

    Returns
    -------
    ndarray, shape (..., 6, 3 k)
        Columns node-major: (U, V, W) of node 0, then node 1, ...
    """
    k = N.shape[-1]
    B = np.zeros((*N.shape[:-1], 6, 3, k))
    Nr = N / np.asarray(r)[..., None]
    B[..., 0, 0, :] = dNr
    B[..., 1, 0, :] = Nr
    B[..., 1, 1, :] = n * Nr
    B[..., 2, 2, :] = dNz
    B[..., 3, 0, :] = dNz
    B[..., 3, 2, :] = dNr
    B[..., 4, 0, :] = -n * Nr
    B[..., 4, 1, :] = dNr - Nr
    B[..., 5, 1, :] = dNz
    B[..., 5, 2, :] = -n * Nr
    # (..., 6, 3, k) -> (..., 6, 3k) with the nodal dofs node-major: (U, V, W) of node 0, ...
    return B.transpose(*range(B.ndim - 3), -3, -1, -2).reshape(*N.shape[:-1], 6, 3 * k)


def _quad1(x):
    """Quadratic Lagrange functions on (-1, 0, 1) and their derivatives at x."""
    x = np.asarray(x, dtype=float)
    L = np.stack([x * (x - 1) / 2, 1 - x * x, x * (x + 1) / 2], -1)
    dL = np.stack([x - 0.5, -2 * x, x + 0.5], -1)
    return L, dL


def _q2(zeta, eta):
    """Biquadratic shape functions (9, node (a, b) = 3 a + b, a along zeta) and derivatives."""
    Lz, dLz = _quad1(zeta)
    Le, dLe = _quad1(eta)
    N = (Lz[..., :, None] * Le[..., None, :]).reshape(*np.shape(zeta), 9)
    Nz = (dLz[..., :, None] * Le[..., None, :]).reshape(*np.shape(zeta), 9)
    Ne = (Lz[..., :, None] * dLe[..., None, :]).reshape(*np.shape(zeta), 9)
    return N, Nz, Ne


def _q1(zeta, eta):
    """Bilinear shape functions (4, vertex (a, b) = 2 a + b)."""
    lz = np.stack([(1 - np.asarray(zeta)) / 2, (1 + np.asarray(zeta)) / 2], -1)
    le = np.stack([(1 - np.asarray(eta)) / 2, (1 + np.asarray(eta)) / 2], -1)
    return (lz[..., :, None] * le[..., None, :]).reshape(*np.shape(zeta), 4)


def _edges(pts, h_min: float, h_max: float, growth: float) -> NDArray[np.float64]:
    """Element edges on [pts[0], pts[-1]]: graded geometrically (``growth``) from ``h_min`` at
    every point of ``pts`` (the crest, a table's kinks, the end), up to ``h_max``."""
    pts = [float(x) for x in pts]
    out = [0.0]
    for a, c in zip(pts[:-1], pts[1:], strict=True):
        span = c - a
        steps: list[float] = []
        h = h_min
        while sum(steps) * 2 + h < span and h < h_max:
            steps.append(h)
            h *= growth
        mid = span - 2 * sum(steps)
        k = max(1, math.ceil(mid / h_max - 1e-9))
        inner = [mid / k] * k
        widths = np.array([*steps, *inner, *steps[::-1]])
        out.extend((a + np.cumsum(widths) * (span / widths.sum()))[:].tolist())
    e = np.array(out)
    e[-1] = pts[-1]
    return e


def _closed_paraboloid(
    root: Root, thickness: int, refine: float, offsets: tuple[float, float] | None = None,
    across: NDArray[np.float64] | None = None,
):  # fmt: skip
    """Node radii and depths (nz, nx) of the layer between the normal offsets ``offsets``
    (default (0, delta): the ligament) of a paraboloid's meridian (rho, L (1 - rho^2/R^2)),
    wrapping the apex down to the axis, the crest on the plane z = 0; nodes at the same
    fractions of the arclength of both curves (the fractions of the root's arclength, so the
    ligament's outer line and the bone's inner line coincide node by node), graded toward the
    crest and the apex, straight lines across (node fractions ``across``, default uniform)."""
    from scipy.optimize import brentq

    R, L, d = root.crest_radius, root.length, root.thickness
    a = 2.0 * L / R**2
    d0, d1 = (0.0, d) if offsets is None else offsets

    def root_pt(rho):
        return np.stack([rho, L * (1.0 - rho * rho / R**2)], -1)

    def offset_pt(rho, off):
        g = np.stack([a * rho, np.ones_like(rho)], -1)
        return root_pt(rho) + off * g / np.linalg.norm(g, axis=-1, keepdims=True)

    def by_arclength(off):  # from the crest (s = 0) to the apex
        top = R if off == 0.0 else brentq(
            lambda x: float(offset_pt(np.array(x), off)[1]), R, R + 2.0 * off
        )  # fmt: skip
        rho = top * (1.0 - np.linspace(0.0, 1.0, 40001))
        P = offset_pt(rho, off)
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(P, axis=0).T))])
        return rho, s

    rho0, s0 = by_arclength(0.0)
    edges = _edges([0.0, s0[-1]], d / (4.0 * refine), L / (24.0 * refine), 1.25)
    sn = np.empty(2 * edges.size - 1)
    sn[0::2], sn[1::2] = edges, 0.5 * (edges[:-1] + edges[1:])
    frac = sn / s0[-1]

    def line(off):
        rho, s = (rho0, s0) if off == 0.0 else by_arclength(off)
        X = offset_pt(np.interp(frac * s[-1], s, rho), off)
        X[0, 1], X[-1, 0] = 0.0, 0.0
        if off == 0.0:
            X[0, 0] = R
        return X

    P, Q = line(d0), line(d1)
    t = np.linspace(0.0, 1.0, 2 * thickness + 1) if across is None else across
    X = P[:, None, :] + t[None, :, None] * (Q - P)[:, None, :]
    return X[..., 0], X[..., 1]


def _bone_fractions(elements: int) -> NDArray[np.float64]:
    """Node fractions (2 elements + 1) across the bone layer: element sizes doubling from the
    ligament outward (the bone's field varies fastest at the interface)."""
    w = 2.0 ** np.arange(elements)
    e = np.concatenate([[0.0], np.cumsum(w) / w.sum()])
    out = np.empty(2 * elements + 1)
    out[0::2], out[1::2] = e, 0.5 * (e[:-1] + e[1:])
    return out


@dataclass(frozen=True)
class Mesh:
    """A structured mesh of the layer b(z) <= r <= b1(z), 0 <= z <= end, biquadratic geometry
    (the exact radii at the nodes).

    Attributes
    ----------
    edges : ndarray
        Element edges along the root (depths, m), crest to end.
    thickness : int
        Elements through the layer.
    r, z : ndarray, shape (nz, nx)
        Node radii and depths (m); column 0 on the root, column -1 on the socket.
    closed : bool
        The last line lies on the axis (the layer wraps the apex).
    """

    edges: NDArray[np.float64]
    thickness: int
    r: NDArray[np.float64]  # (nz, nx) node radii
    z: NDArray[np.float64]  # (nz, nx) node depths
    #: the last line lies on the axis (the layer wraps the apex)
    closed: bool = False

    @classmethod
    def of(cls, root: Root, thickness: int, refine: float, apex: str = "cut") -> Mesh:
        """The mesh of ``root``'s layer (see :class:`Tooth3D` for the grading).

        Parameters
        ----------
        root : Root
            Shape and layer.
        thickness : int
            Elements through the layer.
        refine : float
            Density along the root (1: the default grading).
        apex : {"cut", "closed"}
            The layer ends at the root's cut-off, or wraps the apex (a paraboloid).

        Returns
        -------
        Mesh
        """
        if apex == "closed":
            r, z = _closed_paraboloid(root, thickness, refine)
            return cls(z[0::2, 0].copy(), thickness, r, z, True)
        edges, zn = cls._along(root, refine)
        xi = np.linspace(0.0, 1.0, 2 * thickness + 1)
        b, w = root.radius(zn), root.width(zn)
        r = b[:, None] + xi[None, :] * w[:, None]
        return cls(edges, thickness, r, np.broadcast_to(zn[:, None], r.shape).copy())

    @classmethod
    def bone_of(
        cls, root: Root, thickness: int, refine: float, apex: str, bone: float, elements: int
    ) -> Mesh:
        """The mesh of the bone layer outside :meth:`of`'s ligament (its column 0 is the
        ligament's last column, node by node): the horizontal thickness ``bone`` (m) beyond
        b1(z) on a cut layer, as the slices' b2 - b1; the normal offset from delta to
        delta + ``bone`` on a closed one; ``elements`` across, doubling outward.

        Parameters
        ----------
        root : Root
            Shape and layer.
        thickness : int
            Elements through the ligament (its mesh's grading along the root).
        refine : float
            Density along the root.
        apex : {"cut", "closed"}
            As for :meth:`of`.
        bone : float
            Thickness of the bone layer, m.
        elements : int
            Elements through the bone.

        Returns
        -------
        Mesh
        """
        xi = _bone_fractions(elements)
        if apex == "closed":
            d = root.thickness
            r, z = _closed_paraboloid(root, thickness, refine, (d, d + bone), xi)
            return cls(z[0::2, 0].copy(), elements, r, z, True)
        edges, zn = cls._along(root, refine)
        b1 = root.radius(zn) + root.width(zn)
        r = b1[:, None] + xi[None, :] * bone
        return cls(edges, elements, r, np.broadcast_to(zn[:, None], r.shape).copy())

    @staticmethod
    def _along(root: Root, refine: float):
        """Element edges and node depths along a cut layer."""
        w0 = float(np.max(root.width(np.linspace(0.0, root.end, 64))))
        kinks = [z for z in root.breakpoints()[1:-1] if root.shape == "table"]
        pts = [0.0, *kinks, root.end]
        edges = _edges(pts, w0 / (4.0 * refine), root.length / (24.0 * refine), 1.25)
        zn = np.empty(2 * edges.size - 1)
        zn[0::2] = edges
        zn[1::2] = 0.5 * (edges[:-1] + edges[1:])
        return edges, zn

    @property
    def shape(self) -> tuple[int, int]:
        nz, nx = self.r.shape
        return int(nz), int(nx)

    def elements(self) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Node ids (E, 9) and pressure-vertex ids (E, 4) of every element."""
        nz, nx = self.shape
        ez, ex = (nz - 1) // 2, (nx - 1) // 2
        gz, gx = np.meshgrid(np.arange(ez), np.arange(ex), indexing="ij")
        jz, jx = gz.ravel(), gx.ravel()
        a = np.arange(3)
        nodes = ((2 * jz[:, None, None] + a[None, :, None]) * nx
                 + 2 * jx[:, None, None] + a[None, None, :]).reshape(-1, 9)  # fmt: skip
        v = np.arange(2)
        verts = ((jz[:, None, None] + v[None, :, None]) * (ex + 1)
                 + jx[:, None, None] + v[None, None, :]).reshape(-1, 4)  # fmt: skip
        return nodes, verts


class _Spectral:
    """The elastic operator of one mesh and harmonic, for every modulus ratio c = mu/K:
    Khat(c) = K_A + sum_i h_i h_i^T/(lambda_i + c) (module docstring), and the stresses on the
    root and the socket the same way."""

    # the eliminations and the eigen-decomposition on one BLAS thread: OpenBLAS's threads spin
    # on a loaded machine (measured: scipy.linalg.eigh of 1200 x 1200 took 12.7 s CPU with the
    # default threads on 2 busy cores, 0.49 s with one; a Tooth3D 2.7-3.0 s against 0.3-0.4 s)
    @threadpool_limits.wrap(limits=1, user_api="blas")
    def __init__(
        self, mesh: Mesh, modes, crest: str, end: str, family: str = "lateral",
        *, inner: str = "modes", outer: str = "fixed",
    ) -> None:  # fmt: skip
        """``inner``/``outer``: column 0 / -1 of the mesh moves with the rigid ``modes``
        (``"modes"``, the root), is prescribed dof by dof (``"interface"``: the bonded
        wall, identity modes over :func:`_interface_dofs`), or is fixed (``"fixed"``)."""
        import scipy.linalg as sla
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        nz, nx = mesh.shape
        nodes, verts = mesh.elements()
        E = nodes.shape[0]
        x, wq = _GAUSS
        gz, ge = np.meshgrid(x, x, indexing="ij")
        zq, eq, wq2 = gz.ravel(), ge.ravel(), (wq[:, None] * wq[None, :]).ravel()
        N, Nz, Ne = _q2(zq, eq)  # (Q, 9)
        P = _q1(zq, eq)  # (Q, 4)
        R, Z = mesh.r.ravel()[nodes], mesh.z.ravel()[nodes]  # (E, 9)
        rq = R @ N.T  # (E, Q)
        drz, dre = R @ Nz.T, R @ Ne.T
        dzz, dze = Z @ Nz.T, Z @ Ne.T
        det = drz * dze - dre * dzz
        if not np.all(det > 0) and not np.all(det < 0):
            raise ValueError("the layer's mesh folds over: need b1(z) > b(z) along the root")
        # d/dr = (dze d/dzeta - dzz d/deta)/det, d/dz = (-dre d/dzeta + drz d/deta)/det
        dNr = (dze[..., None] * Nz - dzz[..., None] * Ne) / det[..., None]
        dNz = (-dre[..., None] * Nz + drz[..., None] * Ne) / det[..., None]
        dV = np.abs(det) * rq * wq2  # r dr dz at the Gauss points
        n, (wa, wb), unused, pressure = _FAMILIES[family]
        B = strain_operator(np.broadcast_to(N, dNr.shape), dNr, dNz, rq, n)  # (E, Q, 6, 27)
        # deviatoric energy, mu = 1: 2 dev e : dev e, times the angular integrals of the
        # components (wa: rr, tt, zz, rz and the pressure; wb: rt, tz)
        D = np.zeros((6, 6))
        D[:3, :3] = 2.0 * (np.eye(3) - 1.0 / 3.0)
        D[3, 3] = D[4, 4] = D[5, 5] = 1.0
        Dw = D * np.array([wa, wa, wa, wa, wb, wb])[:, None]
        Ke = np.einsum("eq,eqia,ij,eqjb->eab", dV, B, Dw, B, optimize=True)
        div = B[..., 0, :] + B[..., 1, :] + B[..., 2, :]  # (E, Q, 27)
        Be = wa * np.einsum("eq,qp,eqa->epa", dV, P, div, optimize=True)  # (E, 4, 27)
        Me = wa * np.einsum("eq,qp,qs->eps", dV, P, P, optimize=True)
        dofs = (3 * nodes[:, :, None] + np.arange(3)).reshape(E, 27)
        nu_ = 3 * nz * nx
        npr = ((nz - 1) // 2 + 1) * ((nx - 1) // 2 + 1)
        A = sp.csr_matrix(
            (Ke.ravel(), (np.repeat(dofs, 27, 1).ravel(), np.tile(dofs, (1, 27)).ravel())),
            shape=(nu_, nu_),
        )
        Bm = sp.csr_matrix(
            (Be.ravel(), (np.repeat(verts, 27, 1).ravel(), np.tile(dofs, (1, 4)).ravel())),
            shape=(npr, nu_),
        )
        M = sp.csr_matrix(
            (Me.ravel(), (np.repeat(verts, 4, 1).ravel(), np.tile(verts, (1, 4)).ravel())),
            shape=(npr, npr),
        ).toarray()
        # boundary dofs: the root (xi = 0) moves with the rigid modes, the socket is fixed,
        # a sliding face holds W = 0
        grid = np.arange(nz * nx).reshape(nz, nx)
        fixed = np.zeros(nu_, dtype=bool)
        fixed[3 * grid[:, 0, None] + np.arange(3)] = True
        fixed[3 * grid[:, -1, None] + np.arange(3)] = True
        for comp in unused:  # a field the family does not have
            fixed[comp::3] = True
        last = "free" if mesh.closed else end  # a closed layer's last line is the axis
        for face, cond in ((grid[0, 1:-1], crest), (grid[-1, 1:-1], last)):
            if cond == "sliding":
                fixed[3 * face + 2] = True
        T: Any = None
        if mesh.closed:  # single-valued on the axis (the last line, r = 0; a bonded wall's
            # node there too)
            axis = grid[
                -1, (0 if inner == "interface" else 1) : (None if outer == "interface" else -1)
            ]
            if family == "lateral":  # u_x independent of phi: V = -U; u_z = W cos(phi): W = 0
                diag = np.ones(nu_)
                diag[3 * axis + 1] = 0.0
                T = sp.csr_matrix(
                    (
                        np.concatenate([diag, -np.ones(axis.size)]),
                        (
                            np.concatenate([np.arange(nu_), 3 * axis + 1]),
                            np.concatenate([np.arange(nu_), 3 * axis]),
                        ),
                    ),
                    shape=(nu_, nu_),
                )
                A = (T.T @ A @ T).tocsr()
                Bm = (Bm @ T).tocsr()
                fixed[3 * axis + 1] = True
                fixed[3 * axis + 2] = True
            else:  # axial: u_r = 0; torsion: u_phi = 0
                fixed[3 * axis + (0 if family == "axial" else 1)] = True
        used = [c for c in range(3) if c not in unused]
        blocks = []  # (dofs, modes) of the moving columns: the root, then a bonded wall
        for col, kind in ((0, inner), (nx - 1, outer)):
            if kind == "modes":
                Phi = modes(mesh.r[:, col], mesh.z[:, col])  # (nz, 3, m) per generalized coord.
                blocks.append(((3 * grid[:, col, None] + np.array(used)).ravel(),
                               Phi[:, used].reshape(-1, Phi.shape[-1])))  # fmt: skip
            elif kind == "interface":
                d = _interface_dofs(mesh, col, family, crest, end)
                blocks.append((d, np.eye(d.size)))
        bdofs = np.concatenate([b for b, _ in blocks])
        Phi = sla.block_diag(*[p for _, p in blocks])
        free = np.flatnonzero(~fixed)
        Aii = A[free][:, free].tocsc()
        Aib = A[free][:, bdofs]
        Abb = A[bdofs][:, bdofs]
        Bi = Bm[:, free]
        Bb = Bm[:, bdofs]
        lu = spla.splu(Aii)
        npr_ = Bi.shape[0] if pressure else 0
        rhs = np.hstack([Bi.T.toarray(), Aib @ Phi]) if pressure else Aib @ Phi
        X = lu.solve(rhs)
        Xp, Xq = X[:, :npr_], X[:, npr_:]
        KA = Phi.T @ (Abb @ Phi) - (Aib @ Phi).T @ Xq
        KA = 0.5 * (KA + KA.T)
        if pressure:
            S = Bi @ Xp
            S = 0.5 * (S + S.T)
            G = Bb @ Phi - Bi @ Xq  # (npr, m)
            lam, vec = sla.eigh(S, M)
        else:  # torsion: div u = 0, no pressure
            G, lam, vec = np.zeros((npr, Phi.shape[1])), np.zeros(0), np.zeros((npr, 0))
        if lam.size and "interface" in (inner, outer) and lam.min() > -1e-9 * lam.max():
            # a bonded layer's constant pressure mode is held by the compliant wall
            lam = np.maximum(lam, 0.0)
        if (
            lam.size
            and not lam.min() > 0
            and not ("interface" in (inner, outer) and lam.min() == 0)
        ):
            raise ValueError(
                f"the pressure operator is singular (lambda_min={lam.min()!r}): a layer closed "
                "on every side has a free pressure mode; need a free crest or end"
            )
        self.mesh, self.lam, self.KA = mesh, lam, KA
        #: generalized coordinates (the root's modes; a bonded wall's dofs follow them)
        self.m = blocks[0][1].shape[1] if inner == "modes" else Phi.shape[1]
        self.h = vec.T @ G  # (npr, m)
        self.vec, self.Xp, self.Xq, self.Phi = vec, Xp, Xq, Phi
        self.inner, self.bdofs, self.nu_, self.npr = free, bdofs, nu_, npr_
        self.D, self.T = D, T

    def stiffness(self, c: ArrayLike, x: ArrayLike | None = None) -> NDArray[Any]:
        """Khat(c), shape (*c.shape, m, m) (per unit mu; ``x`` is a bonded wall's)."""
        cc = np.asarray(c)
        w = 1.0 / (self.lam + cc[..., None])  # (..., npr)
        return self.KA + np.einsum("...i,ia,ib->...ab", w, self.h, self.h, optimize=True)

    def field(self, SA, TT, c: ArrayLike, x: ArrayLike | None = None) -> NDArray[Any]:
        """A linear readout (SA (k, M) per unit boundary motion, TT (k, npr) per unit
        pressure mode; :meth:`readout`) of the unit responses at c: (*c.shape, k, m)."""
        w = 1.0 / (self.lam + np.asarray(c)[..., None])
        m = self.m
        return SA[:, :m] + np.einsum("kp,...p,pm->...km", TT, w, self.h[:, :m], optimize=True)

    def readout(self, z: NDArray[np.float64], side: str):
        """Stress amplitudes (rr, tt, zz, rz, rt, tz per unit mu; the angular factors cos,
        cos, cos, cos, sin, sin) at the root (``side="root"``) or the socket surface at
        depths z as (S_A, T): sigma(c) = S_A q + T diag(1/(lambda + c)) h q, S_A (nz, 6, m),
        T (nz, 6, npr)."""
        mesh = self.mesh
        zc = mesh.z[:, 0 if side == "root" else -1]  # depths of the surface's nodes
        edges = zc[0::2]
        k = np.clip(np.searchsorted(edges, z, side="right") - 1, 0, edges.size - 2)
        zeta = 2.0 * (z - edges[k]) / (edges[k + 1] - edges[k]) - 1.0
        z3 = np.stack([zc[2 * k], zc[2 * k + 1], zc[2 * k + 2]], -1)
        for _ in range(8):  # Newton on the edge's quadratic z(zeta) (linear on a cut layer)
            L_, dL = _quad1(zeta)
            zeta = np.clip(zeta - (np.sum(L_ * z3, -1) - z) / np.sum(dL * z3, -1), -1.0, 1.0)
        ex = mesh.thickness
        jx = 0 if side == "root" else ex - 1
        eta = np.full(z.shape, -1.0 if side == "root" else 1.0)
        nodes, verts = mesh.elements()
        el = k * ex + jx
        N, Nz, Ne = _q2(zeta, eta)  # (nz, 9)
        P = _q1(zeta, eta)
        R, Z = mesh.r.ravel()[nodes[el]], mesh.z.ravel()[nodes[el]]
        rq = np.sum(R * N, -1)
        drz, dre = np.sum(R * Nz, -1), np.sum(R * Ne, -1)
        dzz, dze = np.sum(Z * Nz, -1), np.sum(Z * Ne, -1)
        det = drz * dze - dre * dzz
        dNr = (dze[:, None] * Nz - dzz[:, None] * Ne) / det[:, None]
        dNz = (-dre[:, None] * Nz + drz[:, None] * Ne) / det[:, None]
        Bp = strain_operator(N, dNr, dNz, rq, 1)  # (nz, 6, 27)
        dofs = (3 * nodes[el][:, :, None] + np.arange(3)).reshape(-1, 27)
        # the full displacement vector of the unit responses: u = U_q q + U_p pihat
        Uq = np.zeros((self.nu_, self.Phi.shape[1]))
        Uq[self.bdofs] = self.Phi
        Uq[self.inner] = -self.Xq
        Up = np.zeros((self.nu_, self.npr))
        Up[self.inner] = -self.Xp
        if self.T is not None:  # the dependent dofs on the axis
            Uq, Up = np.asarray(self.T @ Uq), np.asarray(self.T @ Up)
        sig_q = np.einsum("ij,pja,pam->pim", self.D, Bp, Uq[dofs], optimize=True)
        sig_p = np.einsum("ij,pja,pak->pik", self.D, Bp, Up[dofs], optimize=True)
        pv = np.zeros((z.size, self.npr))
        np.add.at(pv, (np.arange(z.size)[:, None], verts[el]), P)
        sig_p[:, :3, :] += pv[:, None, :]
        tangent = np.stack([drz, dzz], -1)  # d(r, z)/dzeta along the surface
        normal = np.stack([dzz, -drz], -1) / np.linalg.norm(tangent, axis=-1, keepdims=True)
        return sig_q, sig_p @ self.vec, normal


def _interface_dofs(mesh: Mesh, col: int, family: str, crest: str, end: str) -> NDArray[np.intp]:
    """The free dofs of the nodes of column ``col`` (the ligament--bone interface), in the
    order of the nodes along the wall: the family's fields, without W on a sliding crest or
    end and without what the axis fixes (the last node of a closed layer); the same list on
    both sides of the interface."""
    nz, nx = mesh.shape
    unused = _FAMILIES[family][2]
    used = [c for c in range(3) if c not in unused]
    keep = np.ones((nz, 3), dtype=bool)
    keep[:, list(unused)] = False
    if crest == "sliding":
        keep[0, 2] = False
    if mesh.closed:  # lateral: V = -U, W = 0; axial: U = 0; torsion: V = 0
        keep[-1, {"lateral": [1, 2], "axial": [0], "torsion": [1]}[family]] = False
    elif end == "sliding":
        keep[-1, 2] = False
    nodes = np.arange(nz) * nx + col
    d = 3 * nodes[:, None] + np.arange(3)
    del used
    return d[keep]


#: the separate-kernel interface solve: up to _RB_MIN pairs exactly, more through the
#: reduced basis, certified to a relative residual _RB_TOL, adding the _RB_ADD worst pairs
#: per pass (at most _RB_PASSES passes, then the exact solve everywhere)
_RB_MIN, _RB_TOL, _RB_ADD, _RB_PASSES = 64, 1e-10, 6, 24


def _rc(R: NDArray[np.float64], C: NDArray[Any]) -> NDArray[np.complex128]:
    """R @ C of a real and a complex matrix as two real GEMMs (no complex copy of R)."""
    return R @ C.real + 1j * (R @ C.imag)


class _Bonded:
    """The ligament bonded to an elastic bone layer (clamped outside): the ligament's
    operator with its socket wall prescribed dof by dof (the interface dofs u_I beside the
    root's q: D(c) = K_A + sum h h^T/(lambda + c) over [q, u_I], per unit mu) and the bone's
    Dirichlet-to-Neumann map on the same dofs, S_b (per unit mu_b, its pressure eliminated
    at its own constant c_b).  With x = mu/mu_b the stiffness per unit mu is the Schur
    complement on q::

        Khat(c, x) = D_qq + D_qI U_I,   U_I = -(x D_II + S_b)^-1 x D_Iq.

    One kernel (c fixed): the pencil D_II v = s S_b v (V^T S_b V = I) diagonalises it once for
    every x, U_I = -V diag(x/(x s + 1)) V^T D_Iq; x -> 0 (rigid bone) is the rigid socket.
    Separate kernels (c and x both vary with p): one dense complex solve on the interface per
    node."""

    def __init__(self, lig: _Spectral, bone: _Spectral, c_bone: float) -> None:
        self.lig, self.bone = lig, bone
        self.m, self.mesh = lig.m, lig.mesh
        self.Sb = np.real(bone.stiffness(c_bone))
        self.Sb = 0.5 * (self.Sb + self.Sb.T)
        self._pencils: dict[float, Any] = {}
        self._basis: NDArray[np.float64] | None = None  # the reduced interface basis

    def readout(self, z, side: str):
        return self.lig.readout(z, side)

    @threadpool_limits.wrap(limits=1, user_api="blas")
    def _pencil(self, c: float):
        """(V, s, g = V^T D_Iq) of D(c) at a fixed c."""
        import scipy.linalg as sla

        if c not in self._pencils:
            m = self.m
            D = np.real(self.lig.stiffness(c))
            D = 0.5 * (D + D.T)
            s, V = sla.eigh(D[m:, m:], self.Sb)
            self._pencils[c] = (V, s, V.T @ D[m:, :m])
        return self._pencils[c]

    def interface(self, c: ArrayLike, x: ArrayLike) -> NDArray[Any]:
        """U_I (*shape, nI, m): the interface's displacement per unit q."""
        xx = np.asarray(x)
        if np.ndim(c) == 0:  # one kernel
            V, s, g = self._pencil(float(np.real(c)))
            w = xx[..., None] / (xx[..., None] * s + 1.0)
            return -np.einsum("in,...n,nm->...im", V, w, g, optimize=True)
        cc = np.asarray(c)
        shape = np.broadcast_shapes(cc.shape, xx.shape)
        cf = np.broadcast_to(cc, shape).ravel().astype(complex)
        xf = np.broadcast_to(xx, shape).ravel().astype(complex)
        U = self._exact(cf, xf) if cf.size <= _RB_MIN else self._reduced(cf, xf)
        return U.reshape(*shape, *U.shape[1:])

    def _exact(self, cf, xf) -> NDArray[np.complex128]:
        """U_I at the parameter pairs (k,): one dense complex solve each, (k, nI, m)."""
        m = self.m
        out = np.empty((cf.size, self.Sb.shape[0], m), dtype=complex)
        for i in range(0, cf.size, 32):  # chunks: D(c) is (k, M, M)
            D = self.lig.stiffness(cf[i : i + 32])
            xs = xf[i : i + 32, None, None]
            out[i : i + 32] = np.linalg.solve(xs * D[:, m:, m:] + self.Sb, -xs * D[:, m:, :m])
        return out

    @threadpool_limits.wrap(limits=1, user_api="blas")
    def _reduced(self, cf, xf) -> NDArray[np.complex128]:
        """U_I at many parameter pairs through a reduced basis of exact interface solutions,
        certified node by node: a real orthonormal basis Q (the real and imaginary parts of
        the snapshots), the Galerkin solution y of Q^T A(c, x) Q y = Q^T b, and its residual
        A Q y - b at *every* pair; while a relative residual exceeds ``_RB_TOL`` the worst
        pairs are solved exactly and added (greedy).  The basis is kept for later calls."""
        lig, m = self.lig, self.m
        KA, h = lig.KA, lig.h
        KII, KIq = KA[m:, m:], KA[m:, :m]
        hI, hq = h[:, m:], h[:, :m]
        k, nI, npr = cf.size, KII.shape[0], hq.shape[0]
        w = 1.0 / (lig.lam + cf[:, None])  # (k, npr)

        def hT(z):  # hI^T z for z (k, npr, m) -> (k, nI, m): one real-complex GEMM
            zz = z.transpose(1, 0, 2).reshape(npr, -1)
            return _rc(hI.T, zz).reshape(nI, k, -1).transpose(1, 0, 2)

        # b = -x D_Iq(c) = -x (K_Iq + hI^T diag(w) hq): (k, nI, m)
        b = -xf[:, None, None] * (KIq[None] + hT(w[:, :, None] * hq[None]))
        bn = np.linalg.norm(b, axis=1)  # (k, m)
        Q = self._basis
        if Q is None:  # start from a few pairs spread over the range of x
            pick = np.unique(np.linspace(0, k - 1, 4).round().astype(int))
            pick = np.argsort(np.abs(xf))[pick]
            Q = self._extend(None, self._exact(cf[pick], xf[pick]))
        for _ in range(_RB_PASSES):
            r_ = Q.shape[1]
            KQ, SQ, HQ = KII @ Q, self.Sb @ Q, hI @ Q
            P = (HQ[:, :, None] * HQ[:, None, :]).reshape(npr, r_ * r_)
            A = xf[:, None, None] * ((Q.T @ KQ)[None] + _rc(P.T, w.T).T.reshape(k, r_, r_))
            A = A + (Q.T @ SQ)[None]
            Qb = _rc(Q.T, b.transpose(1, 0, 2).reshape(nI, -1)).reshape(r_, k, m)
            y = np.linalg.solve(A, Qb.transpose(1, 0, 2))  # (k, r, m)
            # the residual A(c, x) Q y - b, with D_II(c) = K_II + hI^T diag(w) hI
            yy = y.transpose(1, 0, 2).reshape(r_, -1)
            Ky = _rc(KQ, yy).reshape(nI, k, m).transpose(1, 0, 2)
            Sy = _rc(SQ, yy).reshape(nI, k, m).transpose(1, 0, 2)
            Hy = _rc(HQ, yy).reshape(npr, k, m).transpose(1, 0, 2)
            res = xf[:, None, None] * (Ky + hT(w[:, :, None] * Hy)) + Sy - b
            rel = np.max(np.linalg.norm(res, axis=1) / bn, axis=1)  # (k,)
            if rel.max() <= _RB_TOL:
                self._basis = Q
                return _rc(Q, yy).reshape(nI, k, m).transpose(1, 0, 2)
            worst = np.argsort(rel)[::-1][:_RB_ADD]
            worst = worst[rel[worst] > _RB_TOL]
            Q = self._extend(Q, self._exact(cf[worst], xf[worst]))
        self._basis = Q
        return self._exact(cf, xf)  # not converged: the exact solve at every pair

    @staticmethod
    def _extend(Q, U) -> NDArray[np.float64]:
        """Q with the real and imaginary parts of the snapshots U (k, nI, m), orthonormal."""
        new = np.concatenate([U.real, U.imag], axis=0).transpose(1, 0, 2).reshape(U.shape[1], -1)
        scale = max(float(np.linalg.norm(new, 2)), 1e-300)
        if Q is not None:  # twice Gram-Schmidt against the basis, then an SVD for the rest
            for _ in range(2):
                new = new - Q @ (Q.T @ new)
        u, sv, _ = np.linalg.svd(new, full_matrices=False)
        keep = u[:, sv > 1e-12 * scale]
        return keep if Q is None else np.hstack([Q, keep])

    def stiffness(self, c: ArrayLike, x: ArrayLike | None = None) -> NDArray[Any]:
        """Khat(c, x) (*shape, m, m) per unit mu."""
        return self.field(self.lig.KA[: self.m], self.lig.h[:, : self.m].T, c, x)

    def field(self, SA, TT, c: ArrayLike, x: ArrayLike | None = None) -> NDArray[Any]:
        """A linear readout of the ligament's unit responses (:meth:`_Spectral.field`) with
        the interface solved: (*shape, k, m)."""
        lig, m = self.lig, self.m
        if np.ndim(c) == 0:  # one kernel: through the pencil's modes
            w = 1.0 / (lig.lam + float(np.real(c)))
            full = SA + (TT * w) @ lig.h  # (k, M)
            V, s, g = self._pencil(float(np.real(c)))
            xx = np.asarray(x)[..., None]
            wx = xx / (xx * s + 1.0)
            return full[:, :m] - np.einsum("kn,...n,nm->...km", full[:, m:] @ V, wx, g)
        # separate kernels: SA_q + TT W h_q + SA_I U + TT W h_I U at every node, as GEMMs
        assert x is not None
        shape = np.broadcast_shapes(np.shape(c), np.shape(x))
        U = self.interface(c, x).reshape(-1, SA.shape[1] - m, m)  # (n, nI, m)
        n, nI = U.shape[:2]
        Uf = U.transpose(1, 0, 2).reshape(nI, -1)
        w = 1.0 / (lig.lam + np.broadcast_to(np.asarray(c), shape).reshape(-1, 1))  # (n, npr)
        hU = _rc(lig.h[:, m:], Uf).reshape(-1, n, m)  # (npr, n, m)
        z = w.T[:, :, None] * (lig.h[:, None, :m] + hU)
        out = _rc(TT, z.reshape(z.shape[0], -1)) + _rc(SA[:, m:], Uf)  # (k, n m)
        out = out.reshape(-1, n, m).transpose(1, 0, 2) + SA[:, :m]
        return out.reshape(*shape, *out.shape[1:])


#: the harmonic families of the rigid motions: harmonic n, angular integrals (of the
#: components rr, tt, zz, rz and the pressure; of rt, tz), the fields it lacks (0 U, 1 V,
#: 2 W) and whether it has a pressure (torsion: div u = 0)
_FAMILIES = {
    "lateral": (1, (math.pi, math.pi), (), True),  # translation along x, tipping about y
    "axial": (0, (2 * math.pi, 0.0), (1,), True),  # intrusion along the axis
    "torsion": (0, (0.0, 2 * math.pi), (0, 2), False),  # rotation about the axis
}


def _axial(r, z):
    out = np.zeros((r.size, 3, 1))
    out[:, 2, 0] = 1.0  # u_z = w
    return out


def _torsion(r, z):
    out = np.zeros((r.size, 3, 1))
    out[:, 1, 0] = r  # u_phi = omega r
    return out


def _translation_tipping(z_ref: float):
    def modes(r, z):
        out = np.zeros((r.size, 3, 2))
        out[:, 0, 0], out[:, 1, 0] = 1.0, -1.0
        d = z - z_ref
        out[:, 0, 1], out[:, 1, 1], out[:, 2, 1] = d, -d, -r
        return out

    return modes


class Tooth3D(Tooth):
    """A rigid root of revolution in a 3-D ligament layer (module docstring): the methods of
    :class:`pdlsym.Tooth` -- force, moment, stiffness(t), centre_of_resistance(t),
    moment_to_force_ratio, mobility(at, t), motion under a CrownForce, surface_stress,
    complex_stiffness -- from a Fourier-reduced mixed finite-element solution instead of the
    slice stack.

    Parameters
    ----------
    model : Model
        The material: E0, nu (the instantaneous values), kernel, bulk_kernel, t0.  Its b, b1
        and h are not used.  ``outer="bone"``: an elastic bone layer (E_bone, nu_bone) of
        the thickness b2 - b1 beyond the socket wall (horizontal on a cut layer, as the
        slices'; along the normal around a closed apex), bonded to the ligament, clamped on
        its outer surface, free at the crest and under ``end`` at the cut end.  The
        as-printed boundary conditions are refused.
    root : Root
        The shape and the layer (b1(z) = b(z) + ``root.width(z)``, as for the slices); the
        layer ends ``apex_cutoff`` above the apex.
    z_ref : float
        Reference depth (m below the crest) of the translation u and of the moment.
    thickness : int
        Biquadratic elements through the layer, >= 1 (default 4).
    refine : float
        Mesh density along the root, > 0 (1: elements from a quarter of the layer's width at
        the crest and the end, graded by 1.25 up to L/24; 2 halves them).
    crest, end : {"free", "sliding"}
        The crest z = 0 and the cut end: traction-free (default) or u_z = 0 without shear.
    apex : {"cut", "closed"}
        ``"cut"`` (default): the layer ends ``apex_cutoff`` above the apex (a horizontal face,
        ``end``).  ``"closed"``: a paraboloid's layer of constant thickness along the normal
        wraps the apex down to the axis (the root's apex_cutoff is not used).
    bone_elements : int
        With ``outer="bone"``: elements through the bone layer, >= 1 (default 4, sizes
        doubling outward).

    Raises
    ------
    ValueError
        A parameter out of range, named with its value.
    """

    def __init__(
        self,
        model: Model,
        root: Root,
        *,
        z_ref: float = 0.0,
        thickness: int = DEFAULT_THICKNESS,
        refine: float = DEFAULT_REFINE,
        crest: str = "free",
        end: str = "free",
        apex: str = "cut",
        bone_elements: int = DEFAULT_BONE_ELEMENTS,
    ) -> None:
        super().__init__(model, root, nodes=2, z_ref=z_ref)
        if apex not in APEX:
            raise ValueError(f"apex={apex!r} is invalid: need 'cut' or 'closed'")
        if apex == "closed":
            if root.shape != "paraboloid" or root.thickness_along != "normal":
                raise ValueError(
                    f"apex='closed' is out of range for a {root.shape} root with thickness "
                    f"along the {root.thickness_along}: the closed layer wraps the smooth apex "
                    "of a paraboloid at a thickness along the normal"
                )
            if end != "free":
                raise ValueError(
                    f"end={end!r} is out of range with apex='closed': the layer has no cut end"
                )
        if isinstance(bone_elements, bool) or not isinstance(bone_elements, int | np.integer):
            raise ValueError(f"bone_elements={bone_elements!r} is invalid: need an integer >= 1")
        if not 1 <= bone_elements <= 64:
            raise ValueError(
                f"bone_elements={bone_elements!r} is out of range: need 1 <= bone_elements <= 64"
            )
        self.bone_elements = int(bone_elements)
        if model.boundary != "rigid":
            raise ValueError(
                f"boundary={model.boundary!r} is out of range: Tooth3D moves the root rigidly "
                "(boundary='rigid')"
            )
        if isinstance(thickness, bool) or not isinstance(thickness, int | np.integer):
            raise ValueError(f"thickness={thickness!r} is invalid: need an integer >= 1")
        if not 1 <= thickness <= 64:
            raise ValueError(f"thickness={thickness!r} is out of range: need 1 <= thickness <= 64")
        ref = _v.real("refine", refine)
        if not 0.05 <= ref <= 20.0:
            raise ValueError(f"refine={ref!r} is out of range: need 0.05 <= refine <= 20")
        for name, cond in (("crest", crest), ("end", end)):
            if cond not in ENDS:
                raise ValueError(f"{name}={cond!r} is invalid: need 'free' or 'sliding'")
        self.thickness, self.refine, self.crest, self.end = int(thickness), ref, crest, end
        self.apex = apex
        self._ops: dict[str, _Spectral | _Bonded] = {}

    # ------------------------------------------------------------------ the operator
    @property
    def operator(self) -> _Spectral | _Bonded:
        """The lateral (harmonic-1: translation and tipping) operator, built on first use."""
        return self._family("lateral")

    def _family(self, family: str) -> _Spectral | _Bonded:
        ops = self._ops
        if family not in ops:
            mesh = ops["lateral"].mesh if "lateral" in ops else None
            if mesh is None:
                mesh = Mesh.of(self.root, self.thickness, self.refine, self.apex)
            modes = {"lateral": _translation_tipping(self.z_ref), "axial": _axial,
                     "torsion": _torsion}[family]  # fmt: skip
            if self.model.outer != "bone":
                ops[family] = _Spectral(mesh, modes, self.crest, self.end, family)
            else:
                lig = _Spectral(mesh, modes, self.crest, self.end, family, outer="interface")
                m = self.model
                assert m.b2 is not None and m.b1 is not None
                bmesh = Mesh.bone_of(
                    self.root, self.thickness, self.refine, self.apex,
                    float(m.b2) - float(m.b1), self.bone_elements,
                )  # fmt: skip
                bone = _Spectral(bmesh, None, self.crest, self.end, family, inner="interface")
                ops[family] = _Bonded(lig, bone, self._bone_moduli()[1])
        return ops[family]

    def _bone_moduli(self) -> tuple[float, float]:
        """(mu_b, c_b = mu_b/K_b) of the bone layer."""
        E, nu = self.model.E_bone, self.model.nu_bone
        assert E is not None and nu is not None  # Model(outer="bone") sets them
        return E / (2.0 * (1.0 + nu)), 3.0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))

    def _ratios(self, gs, gb):
        """(c, x) at the nodes: c = mu/K of the ligament (the scalar c0 for one kernel: the
        spectral forms' fast path) and x = mu/mu_b (None without bone)."""
        mu0, c0 = self._moduli()
        m = self.model
        c = c0 if m.bulk_kernel is None else c0 * np.asarray(gs) / np.asarray(gb)
        x = None if m.outer != "bone" else mu0 * np.asarray(gs) / self._bone_moduli()[0]
        return c, x

    @property
    def mesh(self) -> Mesh:
        """The mesh of the layer (:class:`Mesh`)."""
        return self.operator.mesh

    def __getstate__(self) -> dict[str, Any]:
        # the operators are kept (copies, pickles): they are the expensive part, and a fit's
        # with_kernel copies share them
        return {**super().__getstate__(), "_ops": self._ops}

    def with_kernel(self, kernel: Any) -> Tooth3D:
        new = copy.copy(self)
        new.model = self.model.replace(kernel=kernel)
        return new

    def _moduli(self) -> tuple[float, float]:
        """(mu0, c0 = mu0/K0) of the instantaneous moduli."""
        E, nu = self.model.E0, self.model.nu
        mu0 = E / (2.0 * (1.0 + nu))
        return mu0, 3.0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))

    def _g(self, nodes: engine.Nodes | None):
        """(g_s, g_b) = 1 - K* of the shear and bulk kernels at the nodes ((R, N)), or their
        R(0+) for None; g_b is g_s itself for one kernel."""
        m = self.model
        ks = (m.kernel,) if m.bulk_kernel is None else (m.kernel, m.bulk_kernel)
        if nodes is None:
            g = np.array([complex(k.initial) for k in ks])
        else:
            g = one_minus_K_star_unchecked(ks, nodes.zt0, nodes.log_zt0)
        return g[0], g[-1]

    def _k_star(self, nodes: engine.Nodes | None, family: str = "lateral") -> NDArray[Any]:
        """K*(p) = mu0 g_s Khat(c0 g_s/g_b) (N/m, N, N m) at the nodes, (R, N, 2, 2), or at
        R(0+) for None, (2, 2); (..., 1, 1) for the axial and torsion families."""
        mu0, _ = self._moduli()
        gs, gb = self._g(nodes)
        op = self._family(family)
        c, x = self._ratios(gs, gb)  # one kernel without bone: K = mu0 g_s Khat(c0)
        K = mu0 * np.asarray(gs)[..., None, None] * op.stiffness(c, x)
        return np.real(K) if nodes is None else K

    # ------------------------------------------------------------------ prescribed motion
    def _generalized(
        self, t, load: Load | None, tipping: Load | None, family: str = "lateral", **opts: Any
    ):
        """[F, M](t) (2, T) applied to the tooth for the prescribed motion: L^-1[K*(p) q*(p)]
        through the engine ((1, T) for the axial and torsion families, ``load`` their motion)."""
        T = _v.times(t).ravel()
        m = 2 if family == "lateral" else 1
        out = np.zeros((m, T.size))
        for ld, j in ((load, 0), (tipping, 1)):
            if ld is None:
                continue
            if not isinstance(ld, Load):
                raise ValueError(f"load={ld!r} is invalid: need a pdlsym load (Step, Ramp, ...)")
            plan, amp = engine.plan(ld, T, t0=self.model.t0, **quantities.options(opts))
            K0 = self._k_star(None, family)
            phi = np.moveaxis(self._k_star(plan, family)[..., j], -1, 0) if plan.size else None
            out += engine.invert_nodes(plan, amp, phi, K0[:, j])
        return out

    def _held(self, t, history: Load, family: str, **opts: Any) -> NDArray[np.float64]:
        """The motion (T,) under a held generalized force of a one-coordinate family:
        L^-1[F*(p) / k*(p)] through the engine (force control, as :meth:`Tooth.motion`)."""
        if not isinstance(history, Load):
            raise ValueError(f"force={history!r} is invalid: need a pdlsym load (Step, Ramp, ...)")
        T = _v.times(t).ravel()

        def k_star(nodes):  # the family's 1 x 1 K*(p): force control as Tooth.motion's
            return self._k_star(nodes, family)[..., :1, :1]

        return self._creep(T, history, np.ones(1), k_star=k_star, **opts)[0]

    # ------------------------------------------------------------------ along and about the axis
    def axial_force(self, t: ArrayLike, load: Load, **opts: Any) -> NDArray[np.float64]:
        """Force (N) along the axis applied to the tooth for the intrusion ``load`` (m, positive
        toward the apex; harmonic 0): the shape of t.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        load : Load
            The root's displacement along its axis, m.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
        """
        return self._generalized(t, load, None, "axial", **opts)[0].reshape(np.shape(t))

    def torque(self, t: ArrayLike, load: Load, **opts: Any) -> NDArray[np.float64]:
        """Moment (N m) about the long axis applied to the tooth for the rotation ``load``
        (a load whose values are radians; harmonic 0, torsion): the shape of t.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        load : Load
            The root's rotation about its axis, rad.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
        """
        return self._generalized(t, load, None, "torsion", **opts)[0].reshape(np.shape(t))

    def intrusion(self, t: ArrayLike, force: Any, **opts: Any) -> NDArray[np.float64]:
        """The root's creeping displacement along its axis (m, toward the apex) under an axial
        force history (N; a number: held from t = 0): the shape of t.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        force : Load or float
            Axial force on the tooth, N.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
        """
        h = _history("force", force)
        if h is None:
            raise ValueError("force=None is invalid: need a number (N) or a pdlsym load")
        return self._held(t, h, "axial", **opts).reshape(np.shape(t))

    def twist(self, t: ArrayLike, moment: Any, **opts: Any) -> NDArray[np.float64]:
        """The root's creeping rotation about its axis (rad) under a moment history (N m; a
        number: held from t = 0): the shape of t.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        moment : Load or float
            Moment about the long axis, N m.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
        """
        h = _history("moment", moment)
        if h is None:
            raise ValueError("moment=None is invalid: need a number (N m) or a pdlsym load")
        return self._held(t, h, "torsion", **opts).reshape(np.shape(t))

    def rigid_stiffness(self, t: ArrayLike = 0.0, **opts: Any) -> NDArray[np.float64]:
        """The 4x4 stiffness of the rigid root for a step motion at times t, shape
        ``(*t.shape, 4, 4)``: [F_x, M_y, F_z, M_z] = K [u, theta, w, omega] (translation and
        tipping about z_ref, intrusion along and rotation about the long axis; N/m, N, N m,
        N m/rad).  Block-diagonal: the harmonics of a body of revolution do not couple.

        Parameters
        ----------
        t : array_like of float
            Times after the step, s (default t = 0+).
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray, shape ``(*t.shape, 4, 4)``
        """
        shape = np.shape(t)
        out = np.zeros((*shape, 4, 4))
        out[..., :2, :2] = self.stiffness(t, **opts)
        out[..., 2, 2] = self._generalized(t, Step(1.0), None, "axial", **opts)[0].reshape(shape)
        out[..., 3, 3] = self._generalized(t, Step(1.0), None, "torsion", **opts)[0].reshape(shape)
        return out

    def force(self, t, load, tipping=None, **opts):
        return self._generalized(t, load, tipping, **opts)[0].reshape(np.shape(t))

    def moment(self, t, load, tipping=None, **opts):
        return self._generalized(t, load, tipping, **opts)[1].reshape(np.shape(t))

    def stiffness(self, t: ArrayLike = 0.0, **opts: Any) -> NDArray[np.float64]:
        shape = np.shape(t)
        F = self._generalized(t, Step(1.0), None, **opts)
        Mt = self._generalized(t, None, Step(1.0), **opts)
        K = np.stack([F, Mt], axis=-1)  # (2, T, 2): [F, M] per unit u / theta
        return np.moveaxis(K, 0, -2).reshape(*shape, 2, 2)

    def slice_stiffness(self, z=None):
        raise ValueError(
            "slice_stiffness is a property of the slice stack: Tooth3D has no slices; use "
            "Tooth(model, root).slice_stiffness"
        )

    # ------------------------------------------------------------------ fields
    def surface_stress(
        self,
        z: ArrayLike,
        phi: ArrayLike,
        t: ArrayLike,
        load: Load | None = None,
        tipping: Load | None = None,
        *,
        force: CrownForce | None = None,
        side: str = "root",
        component: str = "rr",
        **opts: Any,
    ) -> NDArray[np.float64]:
        """Stress (Pa) on the root surface (``side="root"``) or the socket wall (``"bone"``)
        at depths z, polar angles phi and times t: shape (len(z), len(phi), len(t)).

        ``component``: ``"rr"`` (sigma_rr, as :meth:`pdlsym.Tooth.surface_stress`), ``"nn"``
        (the normal stress on the inclined surface), ``"zz"``, ``"rz"``, ``"tt"``, ``"rt"``,
        ``"tz"`` (cylindrical components).  Prescribed motion (``load``, ``tipping``) or
        ``force``, as for the slices.

        Parameters
        ----------
        z, phi : array_like of float
            Depths below the crest (m; to the cut end, or to the apex of a closed layer: L on
            the root, L + thickness on the socket) and polar angles (rad), 1-D.
        t : array_like of float
            Times, s.
        load : Load or None
            Translation of the section at ``z_ref`` (m).
        tipping : Load or None
            Tipping (a load whose values are radians).
        force : CrownForce, optional
            A prescribed force instead of ``load`` and ``tipping``.
        side : {"root", "bone"}
            The root surface or the socket wall.
        component : str
            The stress component (above).
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray, shape (len(z), len(phi), len(t))
        """
        comps = ("rr", "tt", "zz", "rz", "rt", "tz", "nn")
        if component not in comps:
            raise ValueError(f"component={component!r} is invalid: need one of {', '.join(comps)}")
        if side not in ("root", "bone"):
            raise ValueError(f"side={side!r} is invalid: need 'root' or 'bone'")
        zz = np.atleast_1d(_v.array("z", z, lower=0.0, unit=" m"))
        op = self.operator
        deepest = float(op.mesh.z[-1, 0 if side == "root" else -1])
        if np.any(zz > deepest * (1 + 1e-12)):
            where = "the apex" if self.apex == "closed" else "the cut end (apex_cutoff)"
            raise ValueError(
                f"z={float(zz.max())!r} m is out of range: need 0 <= z <= {deepest!r} m "
                f"({where} on the {side} side)"
            )
        P = np.atleast_1d(_v.array("phi", phi))
        T = np.atleast_1d(_v.times(t)).ravel()
        SA, TT, normal = op.readout(np.clip(zz, 0.0, deepest), side)
        if component == "nn":  # the normal (r, z) of the surface in the meridional plane
            nr, nzc = normal[:, 0], normal[:, 1]
            w = np.stack([nr**2, 0 * nr, nzc**2, 2 * nr * nzc, 0 * nr, 0 * nr], -1)
            SA = np.einsum("zi,zim->zm", w, SA)[:, None]
            TT = np.einsum("zi,zik->zk", w, TT)[:, None]
            ang = np.cos(P)
        else:
            i = comps.index(component)
            SA, TT = SA[:, i : i + 1], TT[:, i : i + 1]
            ang = np.cos(P) if i < 4 else np.sin(P)
        SA, TT = SA[:, 0], TT[:, 0]  # (nz, m), (nz, npr)
        mu0, _ = self._moduli()

        def sigma(nodes):  # per unit q: (nz, m, R, N) at the nodes, (nz, m) at R(0+)
            gs, gb = (np.asarray(g) for g in self._g(nodes))
            c, x = self._ratios(gs, gb)
            s = mu0 * gs[..., None, None] * op.field(SA, TT, c, x)  # (..., nz, m)
            s = np.moveaxis(s, (-2, -1), (0, 1))
            return np.real(s) if nodes is None else s

        if force is not None:
            if load is not None or tipping is not None:
                raise ValueError("force= and load/tipping are exclusive: prescribe one of them")
            if not isinstance(force, CrownForce):
                raise ValueError(f"force={force!r} is invalid: need a pdlsym.CrownForce")

            def readout(plan):  # (nz, 2, ...)
                return sigma(plan)

            v = np.array([1.0, force.at - self.z_ref])
            s = self._creep(T, force.history, v, readout, **opts)
            if force.couple is not None:
                s = s + self._creep(T, force.couple, np.array([0.0, 1.0]), readout, **opts)
        else:
            s = np.zeros((zz.size, T.size))
            for ld, j in ((load, 0), (tipping, 1)):
                if ld is None:
                    continue
                if not isinstance(ld, Load):
                    raise ValueError(f"load={ld!r} is invalid: need a pdlsym load")
                plan, amp = engine.plan(ld, T, t0=self.model.t0, **quantities.options(opts))
                phi_ = sigma(plan)[:, j] if plan.size else None
                s += engine.invert_nodes(plan, amp, phi_, sigma(None)[:, j])
        return s[:, None, :] * ang[None, :, None]

    # ------------------------------------------------------------------ accuracy
    def quadrature_error(self) -> float:
        """``max_ij abs(K_ij - K_ij(fine)) / max abs(K_ij(fine))`` of the elastic stiffness
        against a mesh with twice the elements along and through the layer: the error of the
        mesh in use, estimated."""
        fine = Tooth3D(
            self.model, self.root, z_ref=self.z_ref, thickness=2 * self.thickness,
            refine=2 * self.refine, crest=self.crest, end=self.end, apex=self.apex,
            bone_elements=2 * self.bone_elements,
        )  # fmt: skip
        K, Kf = self._k_star(None), fine._k_star(None)
        return float(np.max(np.abs(K - Kf)) / np.max(np.abs(Kf)))

    mesh_error = quadrature_error

    def __repr__(self) -> str:
        return (
            f"Tooth3D({self.root!r}, thickness={self.thickness}, refine={self.refine!r}, "
            f"crest={self.crest!r}, end={self.end!r}, apex={self.apex!r}, z_ref={self.z_ref!r}"
            + (f", bone_elements={self.bone_elements})" if self.model.outer == "bone" else ")")
        )
