r"""Independent 3-D reference for the whole tooth: a Fourier-reduced (harmonic n) mixed finite-
element solution of the ligament layer of revolution between a rigid root and rigid bone.

Nothing is imported from ``pdlsym`` or ``pdlsym_derivation`` (numpy, scipy, scikit-fem).

Coordinates and unknowns
------------------------
Cylindrical (r, phi, z), z the depth below the alveolar crest (positive toward the apex), the
tooth axis at r = 0.  One angular harmonic n of the symmetric family::

    u_r = U(r, z) cos(n phi),   u_phi = V(r, z) sin(n phi),   u_z = W(r, z) cos(n phi),
    p   = P(r, z) cos(n phi)                                    (the mixed pressure)

and, for n = 0, the torsional family u_phi = V(r, z) (u_r = u_z = 0).

Strains (small strain in cylindrical coordinates; engineering shears g = 2 e_ij), amplitudes::

    e_rr = U_r                    e_pp = (U + n V)/r            e_zz = W_z
    g_rz = U_z + W_r              g_rp = V_r - (V + n U)/r      g_pz = V_z - n W/r

(cos(n phi) for rr, pp, zz, rz and the pressure; sin(n phi) for rp, pz).  These follow from
e_rr = d_r u_r, e_pp = (u_r + d_phi u_phi)/r, g_rp = d_phi u_r / r + d_r u_phi - u_phi/r,
g_pz = d_z u_phi + d_phi u_z / r (e.g. Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed.,
1970), and are checked here against the Cartesian strain of the 3-D field
(:func:`cartesian_check`) and by a manufactured solution whose body force is -div sigma
computed in Cartesian coordinates (:func:`manufactured`).

Mixed formulation (locking-free up to nu -> 1/2)
-----------------------------------------------
sigma = 2 mu e(u) - p I with p = -lam div u kept as an unknown (Herrmann's formulation):
find (u, p) with, for all (v, q),

    int 2 mu e(u):e(v) dV - int p div v dV                 = 0,
    - int q div u dV - int p q / lam dV                    = 0,

dV = r dr dphi dz; the phi integral gives pi (n >= 1) per squared cos or sin, 2 pi for n = 0.
Taylor-Hood triangles (P2 displacement, continuous P1 pressure) satisfy the inf-sup condition
uniformly in lam (Brezzi & Fortin, *Mixed and Hybrid Finite Element Methods*, 1991), so the
solution does not lock at nu = 0.4999.  The Fourier reduction of a body of revolution is that of
Zienkiewicz & Taylor, *The Finite Element Method*, vol. 1, ch. "axisymmetric solids with
non-symmetric load".  For n = 1 the unknowns are S = U + V, D = U - V, W: single-valuedness of
the vector field on the axis is S = 0, W = 0 at r = 0 (n = 0: U = 0; torsion: V = 0).

Boundaries
----------
* root surface: rigid motion (Dirichlet).  Translation u0 in x: U = u0, V = -u0, W = 0 (n = 1);
  tipping by theta about the horizontal y-axis through depth z_ref, u_x = theta (z - z_ref),
  u_z = -theta x: U = theta (z - z_ref), V = -U, W = -theta r (n = 1); intrusion u_z = w0:
  W = w0 (n = 0); rotation omega about the long axis: V = omega r (torsion family);
* bone surface: fixed;
* crest (z = 0): traction free (or "sliding": u_z = 0, tangential traction free);
* apex: ``closed`` (the layer wraps the apex of a paraboloid down to the axis) or ``cut``
  (the layer ends at a horizontal face z = end, traction free or sliding).

Reactions
---------
The generalized force conjugate to a unit root motion g is F = a(u_h, g_h) with g_h the
discrete lift of g (the residual at the root's Dirichlet dofs; equal to the energy 2 W / u0
and superconvergent, error ~ h^4 for smooth solutions).  Force in N, moment in N m, K in N/m,
N, N m (3-D: the full circumference).  The root-surface stress (sigma_rr and the normal
stress sigma_nn, Pa, at phi = 0) is the L2 projection onto continuous P2 of
2 mu e - p I evaluated element by element.

Use
---
``tooth(layer("paraboloid-closed", R, L, delta, level=2), E, nu)`` -> dict with ``K`` (2x2
about z_ref = 0), ``cr`` (m), ``mobility`` (m/N at the crest), ``solution.root_stress(
"translation", z)`` (Pa per m, sigma_rr and sigma_nn at phi = 0); ``axial=True`` adds the
intrusion (N/m) and torsion (N m/rad) stiffnesses.  ``layer("slices", ..., radius=root.radius,
width=root.width, end=root.end)`` is a slice stack's own domain, ``layer("cylinder", R, L,
delta)`` a cylinder with a free end face.  :func:`solve` is the general entry (any motion,
harmonic, end conditions); :func:`solve_3d` the full 3-D check.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import brentq

__all__ = [
    "Layer",
    "Solution",
    "Bone",
    "annulus_force_bonded",
    "annulus_force_closed",
    "bone_layer",
    "cartesian_check",
    "graded",
    "laplace_tooth",
    "layer",
    "lame",
    "manufactured",
    "paraboloid_layer",
    "slice_layer",
    "solve",
    "tooth",
]


def lame(E: float, nu: float) -> tuple[float, float]:
    """(lam, mu) of Young's modulus E and Poisson's ratio nu."""
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def annulus_force_closed(E: float, nu: float, b: float, b1: float) -> float:
    """Plane-strain force per unit height per unit translation (N/m^2) of a rigid disc b in an
    annulus fixed at b1 (classical harmonic-1 solution, Michell/Lame type):
    8 pi mu (1-nu)(3-4nu)(b^2+b1^2) / [(3-4nu)^2 (b^2+b1^2) ln(b1/b) - (b1^2-b^2)]."""
    mu = E / (2 * (1 + nu))
    k = 3 - 4 * nu
    s = b * b + b1 * b1
    return 8 * math.pi * mu * (1 - nu) * k * s / (k * k * s * math.log(b1 / b) - (b1 * b1 - b * b))


def _harmonic1_basis(lam: float, mu: float, r: float) -> np.ndarray:
    """The plane-strain harmonic-1 solutions of Navier's equations (u_r = U cos phi,
    u_phi = V sin phi; found by the power and log ansatz and checked by substitution):
    (U, V, S_rr, S_rphi) at r of U = (lam - mu) r^2, V = -(3 lam + 5 mu) r^2;
    U = V = r^-2; U = 1, V = -1; U = ln r, V = -ln r - (lam + mu)/(lam + 3 mu).
    Returns shape (4, 4): rows (U, V, S_rr, S_rphi), columns the solutions."""
    q = (lam + mu) / (lam + 3 * mu)
    return np.array(
        [
            [(lam - mu) * r * r, r**-2, 1.0, math.log(r)],
            [-(3 * lam + 5 * mu) * r * r, r**-2, -1.0, -math.log(r) - q],
            [-4 * mu * (lam + mu) * r, -4 * mu / r**3, 0.0, 2 * mu * (2 * lam + 3 * mu) / ((lam + 3 * mu) * r)],
            [-4 * mu * (lam + mu) * r, -4 * mu / r**3, 0.0, -2 * mu * mu / ((lam + 3 * mu) * r)],
        ]
    )  # fmt: skip


def annulus_force_bonded(
    E: float, nu: float, b: float, b1: float, E_bone: float, nu_bone: float, b2: float
) -> float:
    """Plane-strain force per unit height per unit translation (N/m^2) of a rigid disc b in
    a ligament annulus b <= r <= b1 bonded (u and the traction continuous) to a bone annulus
    b1 <= r <= b2 clamped at b2: the 8 constants of :func:`_harmonic1_basis` in the two
    layers from u = (1, -1) at b, continuity at b1 and u = 0 at b2; the force applied to the
    disc is -pi b (S_rr - S_rphi) at b."""
    lam, mu = lame(E, nu)
    lb, mb = lame(E_bone, nu_bone)
    Lb, L1, B1, B2 = (
        _harmonic1_basis(lam, mu, b),
        _harmonic1_basis(lam, mu, b1),
        _harmonic1_basis(lb, mb, b1),
        _harmonic1_basis(lb, mb, b2),
    )
    A = np.zeros((8, 8))
    rhs = np.zeros(8)
    A[0:2, :4], rhs[0:2] = Lb[:2], (1.0, -1.0)
    A[2:6, :4], A[2:6, 4:] = L1, -B1
    A[6:8, 4:] = B2[:2]
    a = np.linalg.solve(A, rhs)[:4]
    S = Lb[2:] @ a
    return float(-math.pi * b * (S[0] - S[1]))


# ---------------------------------------------------------------------------- meshes


def graded(length: float, h: float, h_start: float, h_end: float, ratio: float = 1.25):
    """Node positions on [0, length]: sizes growing geometrically (``ratio``) from ``h_start``
    at 0 and from ``h_end`` at ``length`` up to ``h``, uniform in between."""

    def run(h0, hmax):
        s, x, out = h0, 0.0, [0.0]
        while s < hmax:
            x += s
            out.append(x)
            s *= ratio
        return np.array(out)

    h = min(h, length)
    while True:  # lower the plateau size until the two geometric runs fit
        a, c = run(h_start, h), run(h_end, h)
        if a[-1] + c[-1] <= length - 0.5 * h or h <= max(h_start, h_end):
            break
        h /= 1.1
    if a[-1] + c[-1] >= length:
        n = max(2, math.ceil(length / min(h_start, h_end, h)))
        return np.linspace(0.0, length, n + 1)
    mid = length - a[-1] - c[-1]
    m = max(1, math.ceil(mid / h))
    middle = a[-1] + np.linspace(0.0, mid, m + 1)
    return np.concatenate([a[:-1], middle, length - c[::-1][1:]])


def _across(across: int, wall: float | None):
    """Fractions of the width across the layer: ``across`` equal elements, or (``wall``) sizes
    graded from ``wall`` (a fraction of the width) at both walls up to 1/across."""
    if wall is None:
        return np.linspace(0.0, 1.0, across + 1)
    return graded(1.0, 1.0 / across, wall, wall)


@dataclass
class Layer:
    """A structured meridional mesh of the ligament: nodes ``X[i, j] = (r, z)`` (m), ``i``
    along the root from the crest (i = 0) to the apex or cut end, ``j`` across from the root
    (j = 0) to the bone (j = -1).  ``closed``: the last line i = -1 lies on the axis."""

    X: np.ndarray  # (ni, nj, 2)
    closed: bool
    info: dict[str, Any] = field(default_factory=dict)
    #: the curved walls: "root"/"bone" -> (parameter of each node i, curve(parameter) -> (..., 2));
    #: with them the mesh has quadratic (isoparametric) geometry, the edge midpoints on the curves
    curves: dict[str, Any] = field(default_factory=dict)

    def mesh(self):
        from skfem import MeshTri, MeshTri2

        ni, nj, _ = self.X.shape
        idx = np.arange(ni * nj).reshape(ni, nj)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        # split each quad along alternating diagonals (no direction preferred on average)
        flip = ((np.arange(ni - 1)[:, None] + np.arange(nj - 1)[None, :]) % 2).ravel() == 1
        t1 = np.where(flip, [a, b, d], [a, b, c])
        t2 = np.where(flip, [b, c, d], [a, c, d])
        t = np.concatenate([t1, t2], axis=1)
        p = self.X.reshape(-1, 2).T
        # counter-clockwise orientation
        x0, x1, x2 = p[:, t[0]], p[:, t[1]], p[:, t[2]]
        det = (x1[0] - x0[0]) * (x2[1] - x0[1]) - (x1[1] - x0[1]) * (x2[0] - x0[0])
        t[[1, 2]] = np.where(det < 0, t[[2, 1]], t[[1, 2]])
        mesh = MeshTri(np.ascontiguousarray(p), np.ascontiguousarray(t))
        if not self.curves:
            return mesh, idx
        m2 = MeshTri2.from_mesh(mesh)
        doflocs = m2.doflocs.copy()
        nv = mesh.p.shape[1]
        for wall, j in (("root", 0), ("bone", nj - 1)):
            if wall not in self.curves:
                continue
            param, curve = self.curves[wall]
            line = np.full(nv, -1)
            line[idx[:, j]] = np.arange(ni)
            f = mesh.boundary_facets()
            i0, i1 = line[mesh.facets[0, f]], line[mesh.facets[1, f]]
            on = (i0 >= 0) & (i1 >= 0)
            mid = 0.5 * (np.asarray(param)[i0[on]] + np.asarray(param)[i1[on]])
            doflocs[:, nv + f[on]] = np.asarray(curve(mid)).T
        return MeshTri2(doflocs, mesh.t), idx


def slice_layer(
    radius,
    width,
    end: float,
    *,
    across: int = 4,
    h: float | None = None,
    h_crest: float | None = None,
    h_end: float | None = None,
    wall: float | None = None,
) -> Layer:
    """The horizontal-slice geometry: b(z) <= r <= b(z) + width(z), 0 <= z <= end (a cut
    apex), ``radius``/``width`` callables of z (m).  Element sizes along z: ``h`` (default the
    crest width), graded to ``h_crest`` at the crest and ``h_end`` at the end."""
    w0 = float(width(0.0))
    h = w0 if h is None else h
    z = graded(end, h, h_crest or h / 4, h_end or h / 4)
    t = _across(across, wall)
    b, w = np.asarray(radius(z), float), np.asarray(width(z), float)
    X = np.empty((z.size, t.size, 2))
    X[..., 0] = b[:, None] + t[None, :] * w[:, None]
    X[..., 1] = z[:, None]
    curves = {
        "root": (z, lambda q: np.stack([np.asarray(radius(q), float), q], -1)),
        "bone": (
            z,
            lambda q: np.stack([np.asarray(radius(q), float) + np.asarray(width(q), float), q], -1),
        ),
    }
    return Layer(X, closed=False, info={"shape": "slices", "end": end}, curves=curves)


def paraboloid_layer(
    R: float,
    L: float,
    delta: float,
    *,
    across: int = 4,
    h: float | None = None,
    h_crest: float | None = None,
    h_apex: float | None = None,
    wall: float | None = None,
) -> Layer:
    """The paraboloid root b(z) = R sqrt(1 - z/L) in a layer of constant thickness ``delta``
    along the normal that wraps the apex (closed): the bone surface is the normal offset
    (r, z) + delta n of the root meridian; the crest is the plane z = 0.  Along the root the
    nodes are graded by arclength (sizes ``h`` -> ``h_crest`` at the crest, ``h_apex`` at
    the apex); the bone nodes sit at the same fractions of the bone's arclength."""
    h = delta if h is None else h
    a = 2.0 * L / R**2

    def root(r):  # meridian point of the paraboloid as a function of r (smooth at the axis)
        return np.stack([r, L * (1.0 - r * r / R**2)], -1)

    def bone(r):
        g = np.stack([a * r, np.ones_like(r)], -1)
        return root(r) + delta * g / np.linalg.norm(g, axis=-1, keepdims=True)

    r_star = brentq(lambda r: float(bone(np.array(r))[1]), R, R + 2 * delta + R)

    def arclength(curve, r_top, n=40001):
        rr = r_top * np.linspace(0.0, 1.0, n) ** 1  # from the axis up to the crest
        P = curve(rr)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
        return rr, s

    rr0, s0 = arclength(root, R)
    rr1, s1 = arclength(bone, r_star)
    S0 = s0[-1]
    frac = graded(S0, h, h_crest or h / 4, h_apex or h / 2) / S0  # from the crest
    # distance from the apex along each curve: (1 - frac) of its length
    r_root = np.interp((1.0 - frac) * S0, s0, rr0)
    r_bone = np.interp((1.0 - frac) * s1[-1], s1, rr1)
    P, Q = root(r_root), bone(r_bone)
    P[0] = (R, 0.0)
    Q[0, 1] = 0.0
    P[-1, 0] = Q[-1, 0] = 0.0
    t = _across(across, wall)
    X = P[:, None, :] + t[None, :, None] * (Q - P)[:, None, :]
    r_bone[0] = r_star
    curves = {"root": (r_root, root), "bone": (r_bone, bone)}
    return Layer(
        X,
        closed=True,
        info={"shape": "paraboloid", "R": R, "L": L, "delta": delta, "frac": frac},
        curves=curves,
    )


@dataclass
class Bone:
    """An elastic bone layer bonded to a ligament layer's outer wall (j = -1): its own
    structured mesh ``layer`` (column 0 is the ligament's outer wall, node by node), Young's
    modulus ``E`` (Pa) and Poisson's ratio ``nu``; clamped on its outer wall, its top on the
    crest plane and its cut end under the ligament's face conditions."""

    layer: Layer
    E: float
    nu: float


def bone_layer(lig: Layer, thickness: float, *, across: int = 6, ratio: float = 1.6) -> Layer:
    """The bone layer outside ``lig``: on a slice/cylinder layer the horizontal thickness
    ``thickness`` beyond the ligament's outer radius (as the slices' b2 - b1); on the closed
    paraboloid the normal offset from delta to delta + ``thickness``, nodes at the same
    fractions of its arclength.  ``across`` elements, sizes growing by ``ratio`` outward."""
    w = ratio ** np.arange(across)
    t = np.concatenate([[0.0], np.cumsum(w) / w.sum()])
    inner = lig.X[:, -1, :]
    param, curve = lig.curves["bone"]
    if lig.info.get("shape") == "paraboloid":
        R, L, delta = lig.info["R"], lig.info["L"], lig.info["delta"]
        off = delta + thickness
        a = 2.0 * L / R**2

        def outer_curve(r):
            g = np.stack([a * r, np.ones_like(r)], -1)
            return np.stack([r, L * (1.0 - r * r / R**2)], -1) + off * g / np.linalg.norm(
                g, axis=-1, keepdims=True
            )

        r_top = brentq(lambda r: float(outer_curve(np.array(r))[1]), R, R + 2 * off + R)
        rr = r_top * np.linspace(0.0, 1.0, 40001)
        P = outer_curve(rr)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
        frac = lig.info["frac"]
        r_out = np.interp((1.0 - frac) * s[-1], s, rr)
        Q = outer_curve(r_out)
        Q[0, 1], Q[-1, 0] = 0.0, 0.0
        r_out[0] = r_top
        curves = {"root": (param, curve), "bone": (r_out, outer_curve)}
    else:

        def outer_curve(q):
            return np.asarray(curve(q)) + np.array([thickness, 0.0])

        Q = inner + np.array([thickness, 0.0])
        curves = {"root": (param, curve), "bone": (param, outer_curve)}
    X = inner[:, None, :] + t[None, :, None] * (Q - inner)[:, None, :]
    return Layer(X, closed=lig.closed, info={"shape": "bone", "of": lig.info}, curves=curves)


def _glue(lig_subs, lig_gidx, lig_mesh, lig_idx, N, bone: Bone, n, torsion, crest, end, intorder):
    """The bone's mixed system ``Ab`` (its own dofs, its own pressure: discontinuous at the
    interface) and the map ``P`` (Nb x Ntot) of the global unknowns (the ligament's N, then
    the bone's own) to the bone's dofs: the bone's inner-wall displacement dofs are the
    ligament's outer-wall dofs, matched by position per component.  Returns (P, Ab, Ntot,
    fixed) with ``fixed`` the bone's Dirichlet dofs in global numbers (zero values)."""
    from scipy.spatial import cKDTree

    bmesh, bidx = bone.layer.mesh()
    bbasis, Ab, _ = _problem(bmesh, bone.E, bone.nu, n, torsion, intorder)
    Ab = Ab.tocsr()
    bsubs, bgidx = bbasis.split_bases(), bbasis.split_indices()
    Nb = Ab.shape[0]

    def facets(mesh, nodes):
        on = np.zeros(mesh.p.shape[1], bool)
        on[np.asarray(nodes).ravel()] = True
        f = mesh.boundary_facets()
        return f[on[mesh.facets[0, f]] & on[mesh.facets[1, f]]]

    target = np.full(Nb, -1)
    for c in (0, 1, 2):
        lloc = lig_subs[c].get_dofs(facets=facets(lig_mesh, lig_idx[:, -1])).all()
        bloc = bsubs[c].get_dofs(facets=facets(bmesh, bidx[:, 0])).all()
        dist, k = cKDTree(lig_subs[c].doflocs[:, lloc].T).query(bsubs[c].doflocs[:, bloc].T)
        scale = float(np.max(np.abs(bmesh.p)))
        if lloc.size != bloc.size or np.max(dist) > 1e-9 * scale:
            raise ValueError("the bone's inner wall does not match the ligament's outer wall")
        target[bgidx[c][bloc]] = lig_gidx[c][lloc[k]]
    own = np.flatnonzero(target < 0)
    target[own] = N + np.arange(own.size)
    Ntot = N + own.size
    P = sp.csr_matrix((np.ones(Nb), (np.arange(Nb), target)), shape=(Nb, Ntot))
    fixed: set[int] = set()

    def fix(c, fac):
        loc = bsubs[c].get_dofs(facets=fac).all()
        fixed.update(int(target[g]) for g in bgidx[c][loc])

    for c in (0, 1, 2):
        fix(c, facets(bmesh, bidx[:, -1]))  # clamped outside
    if bone.layer.closed:
        on_axis = (1,) if torsion else {1: (0, 2), 0: (0,)}.get(n, (0, 1, 2))
        for c in on_axis:
            fix(c, facets(bmesh, bidx[-1, :]))
    for face, kind in (("crest", crest), ("end", end)):
        if face == "end" and bone.layer.closed:
            continue
        if kind == "sliding":
            fix(2, facets(bmesh, bidx[0 if face == "crest" else -1, :]))
        elif kind == "radial":
            fix(0, facets(bmesh, bidx[0 if face == "crest" else -1, :]))
    absent = (0, 2) if torsion else ((1,) if n == 0 else ())
    for c in absent:
        fixed.update(int(target[g]) for g in bgidx[c])
    if torsion:  # the torsion family has no pressure: pinned (its block is -p q / lam)
        pass
    return P, Ab, Ntot, fixed


# ---------------------------------------------------------------------------- the solver


@dataclass
class Solution:
    """Result of :func:`solve`: ``K[i, j]`` the generalized force of motion j on motion i
    (N/m, N, N m, per unit motion), ``motions`` their names, ``dofs`` the unknowns,
    ``cpu`` the process CPU seconds of assembly and solve."""

    K: np.ndarray
    motions: tuple[str, ...]
    dofs: int
    cpu: float
    fields: dict[str, Any]
    _stress: Any = None

    def root_stress(self, motion: str, z) -> dict[str, np.ndarray]:
        """sigma_rr and sigma_nn (Pa, at phi = 0; the cos amplitude) on the root surface at
        depths z (m) per unit ``motion`` (linear interpolation between the surface nodes of
        the projected P2 field)."""
        return self._stress(motion, np.atleast_1d(np.asarray(z, float)))


def _val(f):
    """The values of a field at the quadrature points (a skfem DiscreteField is an ndarray)."""
    return np.asarray(f) if isinstance(f, np.ndarray) else f.value


def _strains(n, torsion, c1, c2, c3, r):
    """Strain amplitudes (e_rr, e_pp, e_zz, g_rz | g_rp, g_pz) and div of the unknowns."""
    if torsion:
        V = c2
        zero = 0.0 * _val(V)
        cos_part = (zero, zero, zero, zero)
        sin_part = (V.grad[0] - _val(V) / r, V.grad[1])
        return cos_part, sin_part, zero
    if n == 0:
        U, W = c1, c3
        Uv, Ur, Uz, Vv, Vr, Vz = _val(U), U.grad[0], U.grad[1], 0.0, 0.0, 0.0
    else:  # unknowns S = U + V, D = U - V
        S, D = c1, c2
        Uv, Ur, Uz = (
            0.5 * (_val(S) + _val(D)),
            0.5 * (S.grad[0] + D.grad[0]),
            0.5 * (S.grad[1] + D.grad[1]),
        )
        Vv, Vr, Vz = (
            0.5 * (_val(S) - _val(D)),
            0.5 * (S.grad[0] - D.grad[0]),
            0.5 * (S.grad[1] - D.grad[1]),
        )
        W = c3
    err, epp, ezz = Ur, (Uv + n * Vv) / r, W.grad[1]
    grz = Uz + W.grad[0]
    grp = Vr - (Vv + n * Uv) / r
    gpz = Vz - n * _val(W) / r
    return (err, epp, ezz, grz), (grp, gpz), err + epp + ezz


def _weights(n, torsion):
    """phi integrals of the squared angular factors: (cos-type, sin-type)."""
    if torsion:
        return 0.0, 2 * math.pi
    return (2 * math.pi, 0.0) if n == 0 else (math.pi, math.pi)


def _problem(mesh, E, nu, n, torsion, intorder=4):
    from skfem import Basis, BilinearForm, ElementComposite, ElementTriP1, ElementTriP2, asm

    lam, mu = lame(E, nu)
    wc, ws = _weights(n, torsion)
    elem = ElementComposite(ElementTriP2(), ElementTriP2(), ElementTriP2(), ElementTriP1())
    basis = Basis(mesh, elem, intorder=intorder)

    @BilinearForm
    def form(u1, u2, u3, p, v1, v2, v3, q, w):
        r = w.x[0]
        cu, su, du = _strains(n, torsion, u1, u2, u3, r)
        cv, sv, dv = _strains(n, torsion, v1, v2, v3, r)
        e = 2 * mu * (cu[0] * cv[0] + cu[1] * cv[1] + cu[2] * cv[2]) + mu * cu[3] * cv[3]
        e = wc * (e - p * dv - q * du - p * q / lam) + ws * mu * (su[0] * sv[0] + su[1] * sv[1])
        if torsion:  # the pressure is absent: keep its block nonsingular (p = 0)
            e = e - 2 * math.pi * p * q / lam
        return e * r

    A = asm(form, basis)
    return basis, A, (lam, mu)


def _motion_data(n, torsion, motion, x, z_ref):
    """Dirichlet values (c1, c2, c3) of a unit rigid motion of the root at points x (2, N)."""
    r, z = x
    zero = np.zeros_like(r)
    if motion == "translation" and n == 1 and not torsion:
        return zero, 2.0 + zero, zero  # S = 0, D = 2 (U = 1, V = -1)
    if motion == "tipping" and n == 1 and not torsion:
        d = z - z_ref
        return zero, 2.0 * d, -r  # U = d, V = -d, W = -r
    if motion == "intrusion" and n == 0 and not torsion:
        return zero, zero, 1.0 + zero
    if motion == "torsion" and torsion:
        return zero, r, zero
    raise ValueError(f"motion={motion!r} is invalid for harmonic {n} (torsion={torsion})")


def solve(
    layer: Layer,
    E: float,
    nu: float,
    motions=("translation", "tipping"),
    *,
    harmonic: int = 1,
    torsion: bool = False,
    crest: str = "free",
    end: str = "free",
    z_ref: float = 0.0,
    body=None,
    exact=None,
    intorder: int = 4,
    bone: Bone | None = None,
) -> Solution:
    """Solve the harmonic-``harmonic`` layer for each rigid root motion in ``motions``.

    ``crest``/``end`` (the faces i = 0 and i = -1 of a cut layer): ``"free"``, ``"sliding"``
    (u_z = 0) or ``"radial"`` (u_r = 0, n = 0 only).  ``body``/``exact`` (manufactured
    solutions): a body-force amplitude function x -> (f1, f2, f3) per unit volume in the
    unknowns' components and exact Dirichlet values x -> (c1, c2, c3) on the whole boundary.
    """
    from skfem import LinearForm, asm

    cpu0 = time.process_time()
    n = int(harmonic)
    if torsion and n != 0:
        raise ValueError("torsion is the n = 0 family")
    mesh, idx = layer.mesh()
    basis, A, (lam, mu) = _problem(mesh, E, nu, n, torsion, intorder)
    subs = basis.split_bases()
    gidx = basis.split_indices()
    N = A.shape[0]

    def facets_of(nodes):
        on = np.zeros(mesh.p.shape[1], bool)
        on[np.asarray(nodes).ravel()] = True
        f = mesh.boundary_facets()
        return f[on[mesh.facets[0, f]] & on[mesh.facets[1, f]]]

    root_f = facets_of(idx[:, 0])
    bone_f = facets_of(idx[:, -1])
    crest_f = facets_of(idx[0, :])
    end_f = facets_of(idx[-1, :])

    def dofs(comp, facets):  # global dof numbers of component comp on facets
        loc = subs[comp].get_dofs(facets=facets).all()
        return gidx[comp][loc], subs[comp].doflocs[:, loc]

    fixed: dict[int, float] = {}
    lifts: list[dict[int, float]] = [dict() for _ in motions]

    def fix(comp, facets, values=None):
        g, x = dofs(comp, facets)
        for gd in g:
            fixed.setdefault(int(gd), 0.0)
        if values is not None:
            for k, gd in enumerate(g):
                fixed[int(gd)] = float(values[k])
        return g, x

    comps = (0, 1, 2)
    if exact is not None:
        allf = mesh.boundary_facets()
        for c in comps:
            g, x = dofs(c, allf)
            vals = exact(x)[c]
            for k, gd in enumerate(g):
                fixed[int(gd)] = float(vals[k])
    else:
        for c in comps:
            if bone is None:  # the socket: rigid, or bonded to the bone (below)
                fix(c, bone_f)
        for c in comps:
            g, x = fix(c, root_f)
            for m, name in enumerate(motions):
                vals = _motion_data(n, torsion, name, x, z_ref)[c]
                for k, gd in enumerate(g):
                    lifts[m][int(gd)] = float(vals[k])
        if layer.closed:
            axis_f = facets_of(idx[-1, :])
            on_axis = {1: (0, 2), 0: (0,)}.get(n, (0, 1, 2))
            if torsion:
                on_axis = (1,)
            for c in on_axis:
                fix(c, axis_f)
        for face, kind in (("crest", crest), ("end", end)):
            if face == "end" and layer.closed:
                continue
            fac = crest_f if face == "crest" else end_f
            if kind == "sliding":
                fix(2, fac)
            elif kind == "radial":
                if n != 0:
                    raise ValueError("radial ends are an n = 0 condition")
                fix(0, fac)
            elif kind != "free":
                raise ValueError(f"{face}={kind!r} is invalid: need 'free', 'sliding' or 'radial'")
    # components absent from the family: pinned to zero
    absent = (0, 2) if torsion else ((1,) if n == 0 else ())
    for c in absent:
        for gd in gidx[c]:
            fixed[int(gd)] = 0.0
    NL = N
    A = A.tocsr()
    if bone is not None:
        if exact is not None:
            raise ValueError("bone= is a tooth problem: no manufactured solution")
        P, Ab, N, bfixed = _glue(subs, gidx, mesh, idx, NL, bone, n, torsion, crest, end, intorder)
        A = (sp.block_diag([A, sp.csr_matrix((N - NL, N - NL))]) + P.T @ Ab @ P).tocsr()
        for d in bfixed:
            fixed.setdefault(d, 0.0)
    D = np.array(sorted(fixed), dtype=np.int64)
    free = np.setdiff1d(np.arange(N), D)
    AII = A[free][:, free].tocsc()
    AID = A[free][:, D]
    # symmetric equilibration by the rows' largest entries: a bonded bone many orders stiffer
    # than the ligament spreads the matrix over as many orders (the LU loses them otherwise)
    if bone is None:  # (the rigid socket's system as before)
        S = np.ones(AII.shape[0])
        lu = spla.splu(AII)
    else:
        S = 1.0 / np.sqrt(np.asarray(abs(AII).max(axis=1).todense()).ravel())
        Sd = sp.diags(S)
        lu = spla.splu((Sd @ AII @ Sd).tocsc())

    def lsolve(b):  # LU with steps of iterative refinement (the saddle point at lam >> mu)
        y = S * lu.solve(S * b)
        for _ in range(3 if bone is not None else 2):
            y = y + S * lu.solve(S * (b - AII @ y))
        return y

    cases = []
    if exact is not None:
        x = np.zeros(N)
        x[D] = [fixed[int(d)] for d in D]
        rhs = -AID @ x[D]
        if body is not None:

            @LinearForm
            def load(v1, v2, v3, q, w):
                f1, f2, f3, g = body(w.x)
                wc, ws = _weights(n, torsion)
                return ((ws if torsion else wc) * (f1 * v1 + f2 * v2 + f3 * v3) - wc * g * q) * w.x[
                    0
                ]

            rhs = rhs + asm(load, basis)[free]
        x[free] = lsolve(rhs)
        cases.append(x)
    else:
        for m in range(len(motions)):
            x = np.zeros(N)
            for d, v in lifts[m].items():
                x[d] = v
            x[free] = lsolve(-AID @ x[D])
            cases.append(x)
    K = np.zeros((len(motions), len(motions)))
    for i, xi in enumerate(cases if exact is None else []):
        Ax = A @ xi
        for j in range(len(motions)):
            gj = np.zeros(N)
            for d, v in lifts[j].items():
                gj[d] = v
            K[j, i] = gj @ Ax
    asym = float(np.max(np.abs(K - K.T)) / max(np.max(np.abs(K)), 1e-300))
    if exact is None:
        K = 0.5 * (K + K.T)  # reciprocity: the raw asymmetry is kept in fields["asymmetry"]
    cpu = time.process_time() - cpu0
    sol = Solution(
        K,
        tuple(motions),
        int(N),
        cpu,
        {
            "basis": basis,
            "x": [x[:NL] for x in cases],  # the ligament's part (stresses on the root)
            "x_all": cases,
            "mesh": mesh,
            "idx": idx,
            "n": n,
            "torsion": torsion,
            "asymmetry": asym,
        },
    )
    sol._stress = _stress_reader(sol, basis, n, torsion, lam, mu, idx, motions, layer)
    return sol


def _stress_reader(sol, basis, n, torsion, lam, mu, idx, motions, layer):
    from skfem import BilinearForm, LinearForm, asm

    subs = basis.split_bases()
    b2 = subs[0]
    M = asm(BilinearForm(lambda u, v, w: u * v), b2).tocsc()
    Mlu = spla.splu(M)
    P = layer.X[:, 0, :]  # the root meridian, crest to apex: normal = tangent turned into the layer
    tg = np.gradient(P, axis=0)
    nrm = np.stack([tg[:, 1], -tg[:, 0]], -1) / np.linalg.norm(tg, axis=1, keepdims=True)
    cache: dict[str, Any] = {}

    def project(motion):
        if motion in cache:
            return cache[motion]
        x = sol.fields["x"][sol.motions.index(motion)]
        parts = basis.split(x)
        fields = [subs[k].interpolate(parts[k][0]) for k in range(4)]
        r = np.asarray(b2.global_coordinates())[0]
        c, s, d = _strains(n, torsion, fields[0], fields[1], fields[2], r)
        p = np.asarray(fields[3])
        out = {}
        for name, val in (("rr", 2 * mu * c[0] - p), ("zz", 2 * mu * c[2] - p), ("rz", mu * c[3])):
            out[name] = Mlu.solve(asm(LinearForm(lambda v, w: w["f"] * v), b2, f=val))
        cache[motion] = out
        return out

    root_dofs = b2.get_dofs(facets=_root_facets(sol.fields["mesh"], idx)).all()
    xr = b2.doflocs[:, root_dofs]
    order = np.argsort(xr[1], kind="stable")
    xr, root_dofs = xr[:, order], root_dofs[order]

    def read(motion, z):
        """Linear interpolation in depth between the root-surface dofs (vertices and edge
        midpoints, on the curved wall) of the projected field."""
        s = project(motion)
        zz = xr[1]
        nr, nz = np.interp(zz, P[:, 1], nrm[:, 0]), np.interp(zz, P[:, 1], nrm[:, 1])
        v = {k: s[k][root_dofs] for k in s}
        snn = nr * nr * v["rr"] + 2 * nr * nz * v["rz"] + nz * nz * v["zz"]
        return {"rr": np.interp(z, zz, v["rr"]), "nn": np.interp(z, zz, snn)}

    return read


def _root_facets(mesh, idx):
    on = np.zeros(mesh.p.shape[1], bool)
    on[idx[:, 0]] = True
    f = mesh.boundary_facets()
    return f[on[mesh.facets[0, f]] & on[mesh.facets[1, f]]]


# ---------------------------------------------------------------------------- tooth results

#: mesh presets (fractions of the ligament thickness delta): level 0 and its refinement
#: level 1 (every size halved, the corner grading one step further); their difference is the
#: reference's error estimate in docs/tooth3d_accuracy.md
LEVELS = {
    0: {"across": 2, "h": 1.0, "h_crest": 1 / 32, "wall": 1 / 8},
    1: {"across": 4, "h": 0.5, "h_crest": 1 / 64, "wall": 1 / 16},
    2: {"across": 8, "h": 0.25, "h_crest": 1 / 128, "wall": 1 / 32},
    3: {"across": 16, "h": 0.125, "h_crest": 1 / 256, "wall": 1 / 64},
}


def layer(
    shape: str,
    R: float,
    L: float,
    delta: float,
    level: int = 1,
    *,
    radius=None,
    width=None,
    end=None,
) -> Layer:
    """The layer of a preset ``level``: ``"paraboloid-closed"`` (R, L, delta),
    ``"cylinder"`` (radius R, free end at L) or ``"slices"`` (callables ``radius``, ``width``
    of z and the cut depth ``end``: the slice stack's own geometry)."""
    p = LEVELS[level]
    h, hc, across, wall = p["h"] * delta, p["h_crest"] * delta, p["across"], p["wall"]
    if shape == "paraboloid-closed":
        return paraboloid_layer(
            R, L, delta, across=across, h=h, h_crest=hc, h_apex=h / 2, wall=wall
        )
    if shape == "cylinder":
        radius, width, end = (lambda z: R + 0 * z), (lambda z: delta + 0 * z), L
    elif shape != "slices":
        raise ValueError(f"shape={shape!r} is invalid")
    w0 = float(width(0.0))
    return slice_layer(
        radius,
        width,
        end,
        across=across,
        h=p["h"] * w0,
        h_crest=p["h_crest"] * w0,
        h_end=p["h_crest"] * w0,
        wall=wall,
    )


def tooth(layer: Layer, E: float, nu: float, *, z_ref: float = 0.0, axial: bool = False, **kw):
    """The whole-tooth quantities of a layer: ``K`` (2x2, [F, M] = K [u, theta] about
    z_ref; N/m, N, N m), ``cr`` (centre of resistance, depth below the crest, m),
    ``mobility`` (crest, m/N: displacement at z = 0 per newton applied there), ``solution``
    (for root stresses), and with ``axial`` the intrusion (N/m) and torsion (N m/rad)
    stiffnesses."""
    sol = solve(layer, E, nu, ("translation", "tipping"), z_ref=z_ref, **kw)
    K = sol.K
    v = np.array([1.0, 0.0 - z_ref])
    out = {
        "K": K,
        "cr": z_ref + K[0, 1] / K[0, 0],
        "mobility": float(v @ np.linalg.solve(K, v)),
        "solution": sol,
        "dofs": sol.dofs,
        "cpu": sol.cpu,
    }
    if axial:
        a = solve(layer, E, nu, ("intrusion",), harmonic=0, **kw)
        t = solve(layer, E, nu, ("torsion",), harmonic=0, torsion=True, **kw)
        out["axial"] = float(a.K[0, 0])
        out["torsion"] = float(t.K[0, 0])
    return out


# ---------------------------------------------------------------------------- checks


def _cartesian_field(n, torsion, amp, X):
    """u (3, ...) in Cartesian x, y, z of the harmonic field with amplitudes amp(r, z) ->
    (U, V, W) at Cartesian points X (3, ...)."""
    x, y, z = X
    r = np.hypot(x, y)
    phi = np.arctan2(y, x)
    U, V, W = amp(r, z)
    if torsion:
        ur, up, uz = 0 * V, V, 0 * V
    else:
        ur, up, uz = U * np.cos(n * phi), V * np.sin(n * phi), W * np.cos(n * phi)
    return np.stack([ur * np.cos(phi) - up * np.sin(phi), ur * np.sin(phi) + up * np.cos(phi), uz])


def _grad_fd(f, X, h):
    """Central-difference gradient of a vector field f (k, ...) at X (3, ...): (k, 3, ...)."""
    cols = []
    for a in range(3):
        e = np.zeros((3,) + (1,) * (X.ndim - 1))
        e[a] = h
        cols.append((f(X + e) - f(X - e)) / (2 * h))
    return np.stack(cols, axis=1)


def cartesian_check(n, torsion=False, seed=0):
    """Max difference between the harmonic strain operator and the Cartesian strain of the
    3-D field (central differences, rotated to (r, phi, z)), relative to the strain size."""
    rng = np.random.default_rng(seed)
    c = rng.normal(size=(3, 4))

    def amp(r, z):
        base = [
            np.sin(c[k, 0] * r + c[k, 1] * z) + c[k, 2] * r * z + c[k, 3] * r**2 for k in range(3)
        ]
        return base

    N = 50
    r = rng.uniform(0.5, 2.0, N)
    z = rng.uniform(-1.0, 1.0, N)
    phi = rng.uniform(0, 2 * np.pi, N)
    X = np.stack([r * np.cos(phi), r * np.sin(phi), z])
    G = _grad_fd(lambda Y: _cartesian_field(n, torsion, amp, Y), X, 1e-5)
    eps = 0.5 * (G + np.swapaxes(G, 0, 1))
    er = np.stack([np.cos(phi), np.sin(phi), 0 * phi])
    ep = np.stack([-np.sin(phi), np.cos(phi), 0 * phi])
    ez = np.stack([0 * phi, 0 * phi, 1 + 0 * phi])

    def comp(a, b):
        return np.einsum("i...,ij...,j...->...", a, eps, b)

    cart = [
        comp(er, er),
        comp(ep, ep),
        comp(ez, ez),
        2 * comp(er, ez),
        2 * comp(er, ep),
        2 * comp(ep, ez),
    ]

    class F:  # a DiscreteField-like value/grad of an amplitude (central differences)
        def __init__(self, k):
            f = lambda rr, zz: amp(rr, zz)[k]  # noqa: E731
            hh = 1e-6
            self.value = f(r, z)
            self.grad = (
                (f(r + hh, z) - f(r - hh, z)) / (2 * hh),
                (f(r, z + hh) - f(r, z - hh)) / (2 * hh),
            )

    Uf, Vf, Wf = F(0), F(1), F(2)
    if torsion:
        c1, c2, c3 = None, Vf, None
    elif n == 0:
        c1, c2, c3 = Uf, None, Wf
    else:  # S = U + V, D = U - V

        class Lin:
            def __init__(self, a, b, s):
                self.value = a.value + s * b.value
                self.grad = (a.grad[0] + s * b.grad[0], a.grad[1] + s * b.grad[1])

        c1, c2, c3 = Lin(Uf, Vf, 1.0), Lin(Uf, Vf, -1.0), Wf
    cs, ss, _ = _strains(n, torsion, c1, c2, c3, r)
    cosf, sinf = np.cos(n * phi), np.sin(n * phi)
    if torsion:
        cosf, sinf = 0 * phi, 1 + 0 * phi
    ours = [cs[0] * cosf, cs[1] * cosf, cs[2] * cosf, cs[3] * cosf, ss[0] * sinf, ss[1] * sinf]
    scale = max(np.max(np.abs(v)) for v in cart)
    return (
        max(float(np.max(np.abs(np.asarray(a) - b))) for a, b in zip(ours, cart, strict=True))
        / scale
    )


def manufactured(n, nu, levels=(2, 4, 8), E=1.0, torsion=False):
    """Manufactured-solution errors: smooth amplitudes U, V, W and an independent pressure P
    (of the size of mu, so that the exact solution stays bounded as nu -> 1/2) on
    r in [0.5, 1], z in [0, 0.5]; the body force -div(2 mu e(u) - p I) and the source
    g = div u + p/lam of the constraint are computed in Cartesian coordinates by central
    differences of the 3-D fields; all boundaries Dirichlet.  Returns
    [(h, max nodal displacement error / max displacement)] for the meshes with ``levels``
    elements per unit length."""
    lam, mu = lame(E, nu)

    def amp(r, z):
        return (
            np.sin(2 * r + z) * np.cos(z),
            0.5 + np.cos(r - 2 * z) * r,
            np.sin(3 * z) * r * r,
        )

    def pressure(r, z):
        return mu * np.cos(r + z) * r

    def cart_p(X):
        r, phi = np.hypot(X[0], X[1]), np.arctan2(X[1], X[0])
        return 0 * r if torsion else pressure(r, X[2]) * np.cos(n * phi)

    def strain(X):
        G = _grad_fd(lambda Y: _cartesian_field(n, torsion, amp, Y), X, 1e-4)
        return 0.5 * (G + np.swapaxes(G, 0, 1))

    def stress(X):
        s = 2 * mu * strain(X)
        p = cart_p(X)
        for a in range(3):
            s[a, a] = s[a, a] - p
        return s

    def body(x):  # amplitudes of -div sigma in (r, phi, z) mapped to the unknowns, and g
        r, z = x
        out = []
        for phi0 in (0.0, (math.pi / (2 * n) if n else 0.0)):
            X = np.stack([r * math.cos(phi0), r * math.sin(phi0), z])
            cols = []
            for a in range(3):
                e = np.zeros((3,) + (1,) * (X.ndim - 1))
                e[a] = 1e-3
                cols.append((stress(X + e)[:, a] - stress(X - e)[:, a]) / 2e-3)
            b = -sum(cols)  # -d_j sigma_ij
            er = np.array([math.cos(phi0), math.sin(phi0), 0.0])
            ep = np.array([-math.sin(phi0), math.cos(phi0), 0.0])
            out.append((np.einsum("i,i...->...", er, b), np.einsum("i,i...->...", ep, b), b[2]))
        (fr, _, fz), (_, fp, _) = out
        X0 = np.stack([r, 0 * r, z])
        eps = strain(X0)
        g = eps[0, 0] + eps[1, 1] + eps[2, 2] + cart_p(X0) / lam
        if torsion:
            return 0 * fp, out[0][1], 0 * fp, 0 * g
        if n == 0:
            return fr, 0 * fr, fz, g
        # test functions of S, D: v_U = (vS + vD)/2, v_V = (vS - vD)/2
        return 0.5 * (fr + fp), 0.5 * (fr - fp), fz, g

    def exact(x):
        U, V, W = amp(x[0], x[1])
        if torsion:
            return 0 * V, V, 0 * V
        if n == 0:
            return U, 0 * U, W
        return U + V, U - V, W

    res = []
    for m in levels:
        rr = np.linspace(0.5, 1.0, m + 1)
        zz = np.linspace(0.0, 0.5, m + 1)
        X = np.empty((zz.size, rr.size, 2))
        X[..., 0] = rr[None, :]
        X[..., 1] = zz[:, None]
        layer = Layer(X, closed=False)
        sol = solve(layer, E, nu, ("mms",), harmonic=n, torsion=torsion, body=body, exact=exact)
        basis = sol.fields["basis"]
        x = sol.fields["x"][0]
        errs = []
        for k, sb in enumerate(basis.split_bases()[:3]):
            gi = basis.split_indices()[k]
            ex = exact(sb.doflocs)[k]
            if np.max(np.abs(ex)) == 0:
                continue
            errs.append(np.max(np.abs(x[gi] - ex)) / np.max(np.abs(ex)))
        res.append((1.0 / m, max(errs)))
    return res


# ---------------------------------------------------------------------------- full 3-D solve


def solve_3d(
    radius,
    width,
    end: float,
    E: float,
    nu: float,
    *,
    across: int = 2,
    around: int = 24,
    along: int = 12,
    z_ref: float = 0.0,
) -> Solution:
    """A full 3-D Taylor-Hood solve (27-node Q2 hexahedra with quadratic geometry, Q1
    pressure; Brezzi & Fortin) of the slice-geometry layer b(z) <= r <= b(z) + width(z),
    0 <= z <= end (crest and end faces free), the root translated by a unit x displacement
    and tipped by a unit angle about the y-axis through z_ref (u = (z - z_ref, 0, -x)).
    Half the layer (y >= 0) with the symmetry u_y = 0, tangential traction free, on y = 0;
    ``K`` is that of the whole layer.  ``across``, ``around`` (over pi) and ``along`` are
    element counts; the elements are uniform in each direction."""
    from skfem import (
        Basis,
        BilinearForm,
        ElementHex1,
        ElementHex2,
        ElementVector,
        MeshHex,
        MeshHex2,
        asm,
    )
    from skfem.helpers import ddot, div, sym_grad

    cpu0 = time.process_time()
    lam, mu = lame(E, nu)
    ref = MeshHex2.from_mesh(
        MeshHex.init_tensor(
            np.linspace(0.0, 1.0, across + 1),
            np.linspace(0.0, math.pi, around + 1),
            np.linspace(0.0, end, along + 1),
        )
    )
    tol = 1e-9
    faces = {
        "root": ref.facets_satisfying(lambda x: x[0] < tol),
        "bone": ref.facets_satisfying(lambda x: x[0] > 1 - tol),
        "sym": ref.facets_satisfying(lambda x: (x[1] < tol) | (x[1] > math.pi - tol)),
    }
    xi, ph, z = ref.doflocs
    r = np.asarray(radius(z), float) + xi * np.asarray(width(z), float)
    mesh = MeshHex2(np.array([r * np.cos(ph), r * np.sin(ph), z]), ref.t)
    basis = Basis(mesh, ElementVector(ElementHex2()) * ElementHex1(), intorder=5)

    @BilinearForm
    def form(u, p, v, q, w):
        return 2 * mu * ddot(sym_grad(u), sym_grad(v)) - p * div(v) - q * div(u) - p * q / lam

    A = asm(form, basis).tocsr()
    bu, _ = basis.split_bases()
    gu = basis.split_indices()[0]
    N = A.shape[0]
    fixed, lifts = {}, [{}, {}]
    for name in ("root", "bone", "sym"):
        comps = ("u^2",) if name == "sym" else ("u^1", "u^2", "u^3")
        dv = bu.get_dofs(faces[name])
        for c, cname in enumerate(("u^1", "u^2", "u^3")):
            if cname not in comps:
                continue
            loc = dv.all(cname)
            for k, gd in zip(loc, gu[loc], strict=True):
                fixed.setdefault(int(gd), 0.0)
                if name == "root":
                    x, y, zz = bu.doflocs[:, k]
                    tr = (1.0, 0.0, 0.0)[c]
                    tip = (zz - z_ref, 0.0, -x)[c]
                    lifts[0][int(gd)], lifts[1][int(gd)] = tr, tip
    # the symmetry plane's u_y = 0 also on the root and bone: already zero in both motions
    D = np.array(sorted(fixed), dtype=np.int64)
    free = np.setdiff1d(np.arange(N), D)
    AII = A[free][:, free].tocsc()
    AID = A[free][:, D]
    lu = spla.splu(AII)
    cases = []
    for m in range(2):
        x = np.zeros(N)
        for d, v in lifts[m].items():
            x[d] = v
        b = -AID @ x[D]
        y = lu.solve(b)
        for _ in range(2):
            y = y + lu.solve(b - AII @ y)
        x[free] = y
        cases.append(x)
    K = np.zeros((2, 2))
    for i in range(2):
        Ax = A @ cases[i]
        for j in range(2):
            g = np.zeros(N)
            for d, v in lifts[j].items():
                g[d] = v
            K[j, i] = 2.0 * (g @ Ax)  # the half layer
    asym = float(np.max(np.abs(K - K.T)) / np.max(np.abs(K)))
    K = 0.5 * (K + K.T)
    return Solution(
        K, ("translation", "tipping"), int(N), time.process_time() - cpu0, {"asymmetry": asym}
    )


# ---------------------------------------------------------------------------- complex moduli


def _parts(mesh, n: int = 1, intorder: int = 4):
    """The harmonic-``n`` mixed system split by modulus: the shear energy per unit mu
    (``A_mu``), the coupling -p div v - q div u (``B``, no modulus) and the pressure mass
    p q (``M``), so that the system of :func:`solve` is ``mu A_mu + B - M / lam``."""
    from skfem import Basis, BilinearForm, ElementComposite, ElementTriP1, ElementTriP2, asm

    wc, ws = _weights(n, False)
    elem = ElementComposite(ElementTriP2(), ElementTriP2(), ElementTriP2(), ElementTriP1())
    basis = Basis(mesh, elem, intorder=intorder)

    @BilinearForm
    def shear(u1, u2, u3, p, v1, v2, v3, q, w):
        cu, su, _ = _strains(n, False, u1, u2, u3, w.x[0])
        cv, sv, _ = _strains(n, False, v1, v2, v3, w.x[0])
        e = 2 * (cu[0] * cv[0] + cu[1] * cv[1] + cu[2] * cv[2]) + cu[3] * cv[3]
        return (wc * e + ws * (su[0] * sv[0] + su[1] * sv[1])) * w.x[0]

    @BilinearForm
    def coupling(u1, u2, u3, p, v1, v2, v3, q, w):
        _, _, du = _strains(n, False, u1, u2, u3, w.x[0])
        _, _, dv = _strains(n, False, v1, v2, v3, w.x[0])
        return wc * (-p * dv - q * du) * w.x[0]

    @BilinearForm
    def mass(u1, u2, u3, p, v1, v2, v3, q, w):
        return wc * p * q * w.x[0]

    return basis, [asm(f, basis).tocsr() for f in (shear, coupling, mass)]


def laplace_tooth(
    layer: Layer, mu, K, *, z_ref: float = 0.0, bone: Bone | None = None, stress_z=None
):
    """The 2x2 stiffness [F, M] = K [u, theta] (about z_ref; N/m, N, N m) of the harmonic-1
    layer (free crest, free cut end or closed apex) for each pair of (complex) shear and bulk
    moduli ``mu``, ``K`` (Pa): the Laplace-domain stiffness K*(p) of a viscoelastic ligament
    at mu = mu0 g_s(p), K = K0 g_b(p) (the correspondence principle, e.g. Christensen,
    *Theory of Viscoelasticity*, 2nd ed., 1982, Sec. 2.5).  The modulus-free parts are
    assembled once (:func:`_parts`) and combined per modulus pair, lam = K - 2 mu / 3;
    each pair is one complex sparse LU.  Returns shape ``(len(mu), 2, 2)``, complex; with
    real moduli it equals :func:`tooth`'s ``K`` (checked in the tests).  ``bone``: an elastic
    bone layer bonded at the socket wall (:func:`_glue`; its moduli do not depend on p, so
    the correspondence principle does not hold for the whole tooth).  ``stress_z``: depths
    (m); then also sigma_rr (Pa per m, phi = 0) on the root at them per unit translation for
    each modulus pair, ``(K, S)`` with S of shape ``(len(mu), len(stress_z))`` (the L2
    projection onto P2 of 2 mu e_rr - p, as :meth:`Solution.root_stress`, of the real and
    the imaginary part of the complex solution)."""
    mu = np.atleast_1d(np.asarray(mu, complex))
    Kb = np.broadcast_to(np.asarray(K, complex), mu.shape)
    mesh, idx = layer.mesh()
    basis, (Amu, B, M) = _parts(mesh)
    subs, gidx = basis.split_bases(), basis.split_indices()
    N = Amu.shape[0]
    f = mesh.boundary_facets()

    def facets_of(nodes):
        on = np.zeros(mesh.p.shape[1], bool)
        on[np.asarray(nodes).ravel()] = True
        return f[on[mesh.facets[0, f]] & on[mesh.facets[1, f]]]

    motions = ("translation", "tipping")
    fixed: set[int] = set()
    lifts = np.zeros((2, N))
    NL = N
    parts = [Amu, B, M]
    if bone is not None:  # the glued bone: a constant fourth part, coefficient 1
        P, Ab, N, bfixed = _glue(subs, gidx, mesh, idx, NL, bone, 1, False, "free", "free", 4)
        pad = sp.csr_matrix((N - NL, N - NL))
        parts = [sp.block_diag([A, pad]).tocsr() for A in parts] + [(P.T @ Ab @ P).tocsr()]
        fixed.update(bfixed)
        lifts = np.zeros((2, N))
    for c in (0, 1, 2):
        if bone is None:  # the socket: fixed
            loc = subs[c].get_dofs(facets=facets_of(idx[:, -1])).all()
            fixed.update(int(g) for g in gidx[c][loc])
        loc = subs[c].get_dofs(facets=facets_of(idx[:, 0])).all()  # the root: rigid motion
        g, x = gidx[c][loc], subs[c].doflocs[:, loc]
        fixed.update(int(d) for d in g)
        for m, name in enumerate(motions):
            lifts[m, g] = _motion_data(1, False, name, x, z_ref)[c]
    if layer.closed:  # single-valuedness on the axis: S = 0, W = 0
        for c in (0, 2):
            loc = subs[c].get_dofs(facets=facets_of(idx[-1, :])).all()
            fixed.update(int(g) for g in gidx[c][loc])
    D = np.array(sorted(fixed), dtype=np.int64)
    free = np.setdiff1d(np.arange(N), D)
    # per part: the free block as COO (one pattern for every modulus pair), its load from
    # the lifts and the lifts' action (for the reactions); only the free block is refactored
    blocks = [A[free][:, free].tocoo() for A in parts]
    rows = np.concatenate([b.row for b in blocks])
    cols = np.concatenate([b.col for b in blocks])
    loads = [-(A[free][:, D] @ lifts[:, D].T) for A in parts]
    acts = [lifts @ A for A in parts]  # (2, N): g_j . A_part
    out = np.empty((mu.size, 2, 2), complex)
    if stress_z is not None:
        root_fields = _root_fields(basis, mesh, idx)
        S_out = np.empty((mu.size, np.size(stress_z)), complex)
    for k in range(mu.size):
        c = (mu[k], 1.0, -1.0 / (Kb[k] - 2.0 * mu[k] / 3.0), 1.0)[: len(parts)]  # lam = K - 2mu/3
        data = np.concatenate([ci * b.data for ci, b in zip(c, blocks, strict=True)])
        AII = sp.csc_matrix((data, (rows, cols)), shape=(free.size, free.size))
        b = sum(ci * ld for ci, ld in zip(c, loads, strict=True))
        if bone is None:
            lu = spla.splu(AII)
            y = lu.solve(b)
            for _ in range(2):  # iterative refinement (the saddle point at lam >> mu)
                y = y + lu.solve(b - AII @ y)
        else:  # equilibrated as in solve(): the bone's block may be orders stiffer
            S = 1.0 / np.sqrt(np.asarray(abs(AII).max(axis=1).todense()).ravel())
            Sd = sp.diags(S)
            lu = spla.splu((Sd @ AII @ Sd).tocsc())
            y = S[:, None] * lu.solve(S[:, None] * b)
            for _ in range(3):
                y = y + S[:, None] * lu.solve(S[:, None] * (b - AII @ y))
        X = np.array(lifts, complex)
        X[:, free] = y.T
        # K[j, i] = g_j . A x_i (no conjugation: A is complex symmetric)
        Kk = sum(ci * (a @ X.T) for ci, a in zip(c, acts, strict=True))
        out[k] = 0.5 * (Kk + Kk.T)
        if stress_z is not None:  # the translation's sigma_rr, linear in the solution
            zz, er_r, p_r = root_fields(X[0, :NL].real)
            _, er_i, p_i = root_fields(X[0, :NL].imag)
            sig = 2.0 * mu[k] * (er_r + 1j * er_i) - (p_r + 1j * p_i)
            S_out[k] = np.interp(stress_z, zz, sig.real) + 1j * np.interp(stress_z, zz, sig.imag)
    return out if stress_z is None else (out, S_out)


def _root_fields(basis, mesh, idx):
    """x (real, the harmonic-1 unknowns) -> (z, e_rr, p) on the root surface's P2 dofs sorted
    by depth: the L2 projections onto P2 of the strain e_rr and of the pressure."""
    from skfem import BilinearForm, LinearForm, asm

    subs = basis.split_bases()
    b2 = subs[0]
    Mlu = spla.splu(asm(BilinearForm(lambda u, v, w: u * v), b2).tocsc())
    root_dofs = b2.get_dofs(facets=_root_facets(mesh, idx)).all()
    xr = b2.doflocs[:, root_dofs]
    order = np.argsort(xr[1], kind="stable")
    root_dofs, zz = root_dofs[order], xr[1, order]
    r = np.asarray(b2.global_coordinates())[0]
    proj = LinearForm(lambda v, w: w["f"] * v)

    def fields(x):
        parts = basis.split(x)
        f = [subs[k].interpolate(parts[k][0]) for k in range(4)]
        c, _, _ = _strains(1, False, f[0], f[1], f[2], r)
        er = Mlu.solve(asm(proj, b2, f=c[0]))[root_dofs]
        p = Mlu.solve(asm(proj, b2, f=np.asarray(f[3])))[root_dofs]
        return zz, er, p

    return fields
