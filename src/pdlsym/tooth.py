"""The whole tooth: a rigid root in a ligament of slices -- forces, moments, tipping, centre of
resistance and mobility from the 2-D model.

The slice stack is the *fast approximation*: it has no shear between slices, no axial flow of
the nearly incompressible ligament and no pressure release at the free crest.  Against the 3-D
layer (:class:`pdlsym.tooth3d.Tooth3D`, docs/tooth3d.md; measured on the paper's paraboloid)
its translation stiffness is off by -2 % at nu = 0.3, +5 % at 0.49, +21 % at 0.499 and
+66 % at 0.4999, its crest mobility by +25 %, 0 %, -35 % and -68 %, its centre of resistance
by +0.02 L, +0.03 L, -0.006 L and -0.06 L; with shear-only relaxation the effective nu drifts
toward 1/2 in time.  Use ``Tooth3D`` (``pdlsym tooth --model 3d``) where that matters.

Each horizontal slice at depth z below the alveolar crest is the paper's plane-strain annulus
b(z) <= r <= b1(z) (:class:`pdlsym.root.Root` says which width) around a rigid section that
translates by the slice displacement.  The root moves rigidly in the x-z plane: a translation
u(t) of the reference height z_ref plus a tipping theta(t) about a horizontal axis there, so

    w(z, t) = u(t) + theta(t) (z - z_ref)                 (z: depth, positive toward the apex)

(theta > 0 moves the apex toward +x relative to the crest; the vertical displacement theta x of
a tipped section is not resisted by the horizontal slices -- the slice approximation).  The
ligament force per unit height on slice z is the 2-D reaction f(z, t) of
:func:`pdlsym.quantities.evaluate` ("reaction_force", all eps-orders of the bound spec) for the
slice's own b, b1 and displacement history; all slices are evaluated at once as parameter
columns.  The force and moment *applied* to the tooth to hold the motion are

    F(t) = -int f dz,    M(t) = -int (z - z_ref) f dz       (N, N m; M about z_ref),

work-conjugate to (u, theta), so the stiffness matrix K = [[K11, K12], [K12, K22]] with
K11 = int k, K12 = int k (z - z_ref), K22 = int k (z - z_ref)^2 (k(z) the slice stiffness,
N/m^2) is symmetric.  For one kernel every slice relaxes with the same R(t), so K(t) = K(0+)
R(t)/R(0+) for a step, and the centre of resistance -- the height where a force translates the
tooth without tipping, z_CR = int k z / int k -- does not depend on time (Burstone &
Pryputniewicz 1980; the classical "third to two fifths of the root from the crest").  With
separate shear and bulk kernels the slices relax unlike each other: K*(p) is assembled and
solved at every node of the inversion, and the centre of resistance moves in time.

The integrals over z are Gauss-Legendre sums on panels between the shape's breakpoints
(``nodes`` per panel; :meth:`pdlsym.root.Root.breakpoints`: a table's points, or panels graded
toward a paraboloid's apex); :meth:`Tooth.quadrature_error` compares the rule with one of twice
the nodes.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as _v
from . import engine, frequency, quantities, transfer
from .forces import Force
from .loads import Load, Step
from .model import Model
from .root import Root

__all__ = ["CrownForce", "Motion", "Tooth", "apex_sensitivity"]

#: Gauss-Legendre nodes per panel (measured: the paper's paraboloid, graded panels, has
#: quadrature_error ~4e-15 with 16 nodes per panel and ~3e-16 with 32)
DEFAULT_NODES = 32


def _history(name: str, value: Any) -> Load | None:
    if value is None or isinstance(value, Load):
        return value
    try:
        return Step(_v.real(name, value))  # refuses strings, bools, complex by name
    except _v.ParameterError:
        raise
    except (TypeError, ValueError):
        raise ValueError(
            f"{name}={value!r} is invalid: need a number (held from t = 0) or a pdlsym load"
        ) from None


@dataclass(frozen=True)
class CrownForce:
    """A horizontal force history on the tooth, for creep (:meth:`Tooth.motion`).

    Parameters
    ----------
    history : Load or float
        F(t) in N (a load's values read as newtons: ``Step(1.0)`` is 1 N held from t = 0; a
        number is such a step).
    at : float
        Depth (m) of the line of action below the alveolar crest; negative: on the crown.
    couple : Load or float, optional
        An added couple C(t) in N m (same sign convention as :meth:`Tooth.moment`).
    """

    history: Any
    at: float = 0.0
    couple: Any = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "history", _history("history", self.history))
        object.__setattr__(self, "couple", _history("couple", self.couple))
        object.__setattr__(self, "at", _v.real("at", self.at))


@dataclass(frozen=True)
class Motion:
    """Rigid motion at times ``t`` (s): translation ``u`` (m) of the reference depth ``z_ref``
    (m below the crest) and tipping ``theta`` (rad).

    Attributes
    ----------
    t : ndarray of float
        Times, s.
    u : ndarray of float
        Translation of the section at depth ``z_ref``, m, one per time.
    theta : ndarray of float
        Tipping angle, rad, one per time (positive: the crown moves with +x).
    z_ref : float
        Reference depth below the crest, m.
    length : float
        Root length, m (the apex is at depth ``length``).
    """

    t: NDArray[np.float64]
    u: NDArray[np.float64]
    theta: NDArray[np.float64]
    z_ref: float
    #: root length (m): tipping below 1e-12 u / length is rounding, not tipping
    length: float = 1.0

    def displacement(self, z: ArrayLike) -> NDArray[np.float64]:
        """Horizontal displacement (m) of the root section at depth z: shape ``(*z, *t)``.

        Parameters
        ----------
        z : array_like of float
            Depth below the crest, m.

        Returns
        -------
        ndarray
            Displacement in m.
        """
        zz = np.asarray(z, dtype=float)[..., None]
        return self.u + self.theta * (zz - self.z_ref)

    def centre_of_rotation(self) -> NDArray[np.float64]:
        """Depth (m) where the displacement is zero, z_ref - u/theta; +inf for a translation
        (``abs(theta)`` length <= 1e-12 ``abs(u)``: a tipping of the size of the rounding)."""
        translating = np.abs(self.theta) * self.length <= 1e-12 * np.abs(self.u)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(translating, np.inf, self.z_ref - self.u / self.theta)


class Tooth:
    """A rigid root in a ligament of plane-strain slices (module docstring): the fast
    approximation; :class:`pdlsym.tooth3d.Tooth3D` solves the 3-D layer with the same methods.

    Parameters
    ----------
    model : Model
        The 2-D model (material, kernel, spec, eps-orders); its b, b1 are replaced slice by
        slice, its h stays the length scale of the dimensionless model.
    root : Root
        The shape, ligament width per slice and apex cut-off.
    nodes : int
        Gauss-Legendre nodes per panel, ``nodes >= 2``.
    z_ref : float
        Reference depth (m below the crest) of the translation u and of the moment;
        0 <= z_ref <= root length.
    """

    def __init__(
        self, model: Model, root: Root, *, nodes: int = DEFAULT_NODES, z_ref: float = 0.0
    ) -> None:
        if not isinstance(model, Model):
            raise ValueError(f"model={model!r} is invalid: need a pdlsym.Model")
        if not isinstance(root, Root):
            raise ValueError(f"root={root!r} is invalid: need a pdlsym.Root")
        if isinstance(nodes, bool) or not isinstance(nodes, int | np.integer) or nodes < 2:
            raise ValueError(f"nodes={nodes!r} is out of range: need an integer >= 2")
        zr = _v.real("z_ref", z_ref)
        if not 0.0 <= zr <= root.length:
            raise ValueError(
                f"z_ref={zr!r} m is out of range: need 0 <= z_ref <= {root.length!r} m"
            )
        if model.harmonic != 1:
            raise ValueError(
                f"model has harmonic n = {model.harmonic}: a rigid root needs the first harmonic"
            )
        self.model, self.root, self.nodes, self.z_ref = model, root, int(nodes), zr
        self.z, self.weights = self._rule(self.nodes)
        self._nodes_columns: quantities.Columns | None = None

    def with_kernel(self, kernel: Any) -> Tooth:
        """The same tooth with another (shear) kernel (``model.replace(kernel=...)``), sharing
        the slices' columns and what is derived from their geometry (a fit's loop).

        Parameters
        ----------
        kernel : Kernel
            The new kernel (the shear kernel of a model with a ``bulk_kernel``).

        Returns
        -------
        Tooth
        """
        new = copy.copy(self)
        new.model = self.model.replace(kernel=kernel)
        base = self._nodes_columns
        if base is not None:
            new._nodes_columns = base.with_kernels((kernel,), base.kernel_index, base.bulk)
        return new

    def with_modulus(self, E0: float) -> Tooth:
        """The same tooth with another instantaneous ligament modulus (``model.replace(E0=...)``),
        the slices' columns rebuilt on use.  A fit's loop over E0 needs it where the response
        does not scale with E0: a bone wall in series with the ligament.

        Parameters
        ----------
        E0 : float
            The ligament's instantaneous Young's modulus (Pa), > 0.

        Returns
        -------
        Tooth
        """
        new = copy.copy(self)
        new.model = self.model.replace(E0=E0)
        new._nodes_columns = None
        return new

    def __getstate__(self) -> dict[str, Any]:
        # pickled / deep-copied without the cache of the nodes' columns (rebuilt on use)
        return {**self.__dict__, "_nodes_columns": None}

    # ------------------------------------------------------------------ quadrature
    def _rule(self, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        x, w = np.polynomial.legendre.leggauss(n)
        pts = self.root.breakpoints()
        zs, ws = [], []
        for a, c in zip(pts[:-1], pts[1:], strict=True):
            zs.append(0.5 * (c - a) * x + 0.5 * (c + a))
            ws.append(0.5 * (c - a) * w)
        return np.concatenate(zs), np.concatenate(ws)

    def _columns(self, z: NDArray[np.float64], amplitude) -> quantities.Columns:
        """The slices at depths z as parameter columns, the rigid motion's amplitude per slice.

        The columns of the quadrature nodes are built once per Tooth (its geometry does not
        change), so what the transfer derives from them -- the unit fields and reaction
        factors per slice -- is computed once and shared by every call."""
        if z is self.z:
            if self._nodes_columns is None:
                self._nodes_columns = self._geometry(z)
            base = self._nodes_columns
        else:
            base = self._geometry(z)
        amp = np.broadcast_to(np.asarray(amplitude, dtype=float), (z.size,)).copy()
        return base.scaled(amp)

    def _geometry(self, z: NDArray[np.float64]) -> quantities.Columns:
        m = self.model
        n = z.size
        b = self.root.radius(z)
        b1 = b + self.root.width(z)
        return quantities.Columns(
            E0=np.full(n, m.E0),
            nu=np.full(n, m.nu),
            h=np.full(n, m.h),
            b=b,
            b1=b1,
            eps=np.full(n, m.eps),
            kernels=(m.kernel,),
            kernel_index=np.zeros(n, dtype=np.intp),
            amplitude=np.ones(n),
            t0=m.t0,
            bulk=m._bulk,
            **transfer.layer_columns(m, b1),
        )

    def _evaluate(self, quantity: str, z, t, load: Load, amplitude, **opts) -> NDArray[Any]:
        cols = self._columns(z, amplitude)
        return quantities.evaluate(
            quantity, self.model.solution, cols, load, t, orders=self.model.orders, **opts
        )

    def slice_stiffness(self, z: ArrayLike | None = None) -> NDArray[np.float64]:
        """k(z) = ``abs(f)`` per unit slice displacement at t = 0+ (N/m^2), at depths z (default: the
        quadrature nodes).  Through the core: the reaction force of a unit step.

        Parameters
        ----------
        z : array_like of float, optional
            Depths below the crest, m.

        Returns
        -------
        ndarray
            k(z) in N/m^2.
        """
        zz = self.z if z is None else np.atleast_1d(np.asarray(z, dtype=float))
        f = self._evaluate("reaction_force", zz, [0.0], Step(1.0), 1.0)[:, 0]
        return -f

    def _reaction(self, t, translation: Load | None, tipping: Load | None, z, **opts):
        """f(z, t) (N/m) on the slices at depths z for the rigid motion: shape (n, T)."""
        T = _v.times(t).ravel()
        out = np.zeros((z.size, T.size))
        for load, amp in ((translation, 1.0), (tipping, z - self.z_ref)):
            if load is None:
                continue
            if not isinstance(load, Load):
                raise ValueError(f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, ...)")
            out += self._evaluate("reaction_force", z, T, load, amp, **opts)
        return out

    # ------------------------------------------------------------------ prescribed motion
    def force(
        self, t: ArrayLike, load: Load | None, tipping: Load | None = None, **opts: Any
    ) -> NDArray[np.float64]:
        """Force (N) applied to the tooth for the translation ``load`` (m, of z_ref) and the
        tipping ``tipping`` (a load whose values are radians), shape of t.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        load : Load or None
            Translation of the section at ``z_ref`` (m); None: none.
        tipping : Load or None
            Tipping (a load whose values are radians); None: none.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
            Force in N, the shape of ``t``.
        """
        shape = np.shape(t)
        f = self._reaction(t, load, tipping, self.z, **opts)
        return (-(self.weights @ f)).reshape(shape)

    def moment(
        self, t: ArrayLike, load: Load | None, tipping: Load | None = None, **opts: Any
    ) -> NDArray[np.float64]:
        """Moment (N m) about z_ref applied to the tooth for the motion (see :meth:`force`).

        Parameters
        ----------
        t : array_like of float
            Times, s.
        load : Load or None
            Translation of the section at ``z_ref`` (m); None: none.
        tipping : Load or None
            Tipping (a load whose values are radians); None: none.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray
            Moment in N m, the shape of ``t``.
        """
        shape = np.shape(t)
        f = self._reaction(t, load, tipping, self.z, **opts)
        return (-((self.weights * (self.z - self.z_ref)) @ f)).reshape(shape)

    def stiffness(self, t: ArrayLike = 0.0, **opts: Any) -> NDArray[np.float64]:
        """2x2 stiffness [[K11, K12], [K12, K22]] (N/m, N, N m) for a step motion, at times t:
        shape ``(*t.shape, 2, 2)``.  [F, M] = K [u, theta].

        Parameters
        ----------
        t : array_like of float
            Times after the step, s (default t = 0+).
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        ndarray, shape ``(*t.shape, 2, 2)``
        """
        shape = np.shape(t)
        k = -self._reaction(t, Step(1.0), None, self.z, **opts)  # (n, T)
        return self._stiffness_star(k).reshape(*shape, 2, 2)

    def centre_of_resistance(self, t: float = 0.0) -> float:
        """Depth of the centre of resistance below the alveolar crest (m), int k z / int k of
        the slice stiffnesses k(z, t) under a step motion held since 0 (default t = 0+).

        With one kernel every slice relaxes alike and the centre does not move; with separate
        shear and bulk kernels (``Model(bulk_kernel=...)``) thin and thick slices relax
        differently, and it does.

        Parameters
        ----------
        t : float
            Time after the step, s.

        Returns
        -------
        float
            Depth in m.
        """
        K = self.stiffness(_v.real("t", t))
        return float(self.z_ref + K[0, 1] / K[0, 0])

    def moment_to_force_ratio(self, at: float = 0.0) -> float:
        """M/F (m) for bodily movement with the force at depth ``at`` (negative: on the crown):
        the couple per unit force that cancels the tipping, z_CR - at.

        Parameters
        ----------
        at : float
            Depth of the force below the crest, m.

        Returns
        -------
        float
            M/F in m.
        """
        return self.centre_of_resistance() - _v.real("at", at)

    def mobility(self, at: float = 0.0, t: ArrayLike | None = None) -> Any:
        """Displacement (m/N) of the point at depth ``at`` per newton applied there (no couple).

        At t = 0+ (``t=None``) the elastic value [1, a - z_ref] K^-1 [1, a - z_ref]^T; with
        ``t`` it creeps for a force held from t = 0.  At the centre of resistance it is 1/K11
        (pure translation).  Multiply by 1e6 for um/N.

        Parameters
        ----------
        at : float
            Depth of the force below the crest, m (negative: on the crown).
        t : array_like of float, optional
            Times after the force was applied, s; None: t = 0+.

        Returns
        -------
        float or ndarray
            Mobility in m/N.

        Examples
        --------
        >>> from pdlsym import Model, Root, Tooth
        >>> tooth = Tooth(Model.paper(), Root.paraboloid())
        >>> at_cr = tooth.mobility(at=tooth.centre_of_resistance())
        >>> bool(tooth.mobility(at=0.0) > at_cr > 0)  # tipping adds to the crest's mobility
        True
        """
        a = _v.real("at", at)
        v = np.array([1.0, a - self.z_ref])
        if t is None:
            return float(v @ np.linalg.solve(self.stiffness(0.0), v))
        T = _v.times(t)
        return (v @ self._creep(T.ravel(), Step(1.0), v)).reshape(T.shape)

    # ------------------------------------------------------------------ prescribed force
    def elastic_stiffness(self) -> NDArray[np.float64]:
        """K of the instantaneous modulus E0 (no relaxation): K(0+) / R(0+)."""
        return self.stiffness(0.0) / self.model.kernel.initial

    def generalized_force(self, t: ArrayLike, force: CrownForce) -> NDArray[np.float64]:
        """[F(t), M(t)] (N, N m about z_ref) of ``force``: shape ``(2, *t.shape)``.

        Parameters
        ----------
        t : array_like of float
            Times, s.
        force : CrownForce
            The force applied to the crown (its depth and couple).

        Returns
        -------
        ndarray, shape ``(2, *t.shape)``
        """
        if not isinstance(force, CrownForce):
            raise ValueError(f"force={force!r} is invalid: need a pdlsym.CrownForce")
        T = _v.times(t)
        F = np.asarray(force.history.value(T), dtype=float)
        M = F * (force.at - self.z_ref)
        if force.couple is not None:
            M = M + np.asarray(force.couple.value(T), dtype=float)
        return np.stack([F, M])

    def motion(self, t: ArrayLike, force: CrownForce, **opts: Any) -> Motion:
        """The creeping rigid motion under ``force`` (quasi-static, order 1 of (2.9)):
        [u, theta] = K_E0^-1 L^-1[[F*, M*] / (1 - K*)] (:mod:`pdlsym.creep`).

        Parameters
        ----------
        t : array_like of float
            Times, s.
        force : CrownForce
            The force (N) applied to the crown and its depth.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).

        Returns
        -------
        Motion
            Translation and tipping at every time.
        """
        if not isinstance(force, CrownForce):
            raise ValueError(f"force={force!r} is invalid: need a pdlsym.CrownForce")
        T = _v.times(t)
        q = self._creep(T.ravel(), force.history, np.array([1.0, force.at - self.z_ref]), **opts)
        if force.couple is not None:
            q = q + self._creep(T.ravel(), force.couple, np.array([0.0, 1.0]), **opts)
        return Motion(T, q[0].reshape(T.shape), q[1].reshape(T.shape), self.z_ref, self.root.length)

    def _stiffness_star(self, k: NDArray[Any]) -> NDArray[Any]:
        """K = sum_z w k(z) [[1, d], [d, d^2]] (d = z - z_ref) of slice stiffnesses k (n, ...)
        at the quadrature nodes, shape (..., 2, 2): of k(z, t) in time (:meth:`stiffness`) or of
        k*(p; z) at the nodes of an inversion (:meth:`_creep`)."""
        lev = self.z - self.z_ref
        K11, K12, K22 = (np.tensordot(self.weights * lev**j, k, axes=1) for j in range(3))
        return np.stack([np.stack([K11, K12], -1), np.stack([K12, K22], -1)], -2)

    def _k_star(self, nodes: engine.Nodes | None) -> NDArray[Any]:
        """K*(p) of the slices (:meth:`_stiffness_star` of the transfer's k*(p; z)) at an
        inversion's nodes or given points, (R, N, 2, 2); at R(0+) for ``None``, (2, 2)."""
        cols = self._columns(self.z, 1.0)
        return self._stiffness_star(transfer.of(self.model.solution, cols).k_star(cols, nodes))

    def complex_stiffness(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """K*(i omega), the quasi-static complex stiffness matrix (N/m, N, N m) under a
        harmonic rigid motion [u, theta] e^{i omega t} (:mod:`pdlsym.frequency`): storage
        ``.real``, loss ``.imag``; [F, M] = K* [u, theta].  The massless tooth; the tooth's
        inertia is :func:`pdlsym.dynamics.receptance`'s.

        Parameters
        ----------
        omega : array_like of float
            Angular frequencies, rad/s (> 0).

        Returns
        -------
        ndarray of complex, shape ``(*omega.shape, 2, 2)``
        """
        w, pts = frequency.omega_points(omega)
        return np.asarray(self._k_star(pts)[0]).reshape(*w.shape, 2, 2)

    def _creep(
        self, T, history: Load, vec, readout=None, k_star=None, **opts: Any
    ) -> NDArray[np.float64]:
        """[u, theta](t), (2, T), under the generalized force vec F(t) (``history`` in N or
        N m): q*(p) = K*(p)^-1 vec F*(p), solved at every node of the engine and inverted
        (quasi-static; the slices' k*(p) from the transfer, which need not relax alike).

        ``readout(plan)`` -> (C, 2, R, N) (``plan=None``: (C, 2) at R(0+)) maps q*(p) to
        other results at the nodes (a stress on the slices): then (C, T).  ``k_star(nodes)``
        replaces :meth:`_k_star` (another family of generalized coordinates, m x m with
        ``vec`` of length m)."""
        m = self.model
        plan, amplitude = engine.plan(Force(history), T, t0=m.t0, **quantities.options(opts))
        k_of = self._k_star if k_star is None else k_star

        def at(p):  # q* per unit force value, (m,) or (m, R, N), read out
            K = k_of(p)  # (m, m) or (R, N, m, m)
            q = np.linalg.solve(K, np.broadcast_to(vec[:, None], (*K.shape[:-1], 1)))[..., 0]
            q = np.moveaxis(q, -1, 0)
            return q if readout is None else np.einsum("cj...,j...->c...", readout(p), q)

        return engine.invert_nodes(plan, amplitude, at(plan) if plan.size else None, at(None))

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
        **opts: Any,
    ) -> NDArray[np.float64]:
        """sigma_rr (Pa) on the root surface (``side="root"``, r = b(z)) or on the alveolar
        wall (``"bone"``, r = b1(z)): shape (len(z), len(phi), len(t)).

        For a prescribed motion (``load``, ``tipping``) through the core with the kernel's
        relaxation.  For a prescribed ``force``, the order-1 stress is the elastic stress of
        the displacement K_E0^-1 [F(t), M(t)]: int R d(J * F) = F, so under a held force the
        stresses do not relax while the root creeps.

        Parameters
        ----------
        z, phi : array_like of float
            Depths below the crest (m) and polar angles (rad), 1-D.
        t : array_like of float
            Times, s.
        load : Load or None
            Translation of the section at ``z_ref`` (m); None: none.
        tipping : Load or None
            Tipping (a load whose values are radians); None: none.
        **opts
            Contour options (:func:`pdlsym.inversion.invert`).
        force : CrownForce, optional
            A prescribed force instead of ``load`` and ``tipping``.
        side : {"root", "bone"}
            The root surface r = b(z) or the alveolar wall r = b1(z).

        Returns
        -------
        ndarray, shape (len(z), len(phi), len(t))
            sigma_rr in Pa.

        Raises
        ------
        ValueError
            ``force`` given with ``load`` or ``tipping``; ``side`` invalid.
        """
        if side not in ("root", "bone"):
            raise ValueError(f"side={side!r} is invalid: need 'root' or 'bone'")
        q = "srr_inner_peak" if side == "root" else "srr_outer"
        zz = np.atleast_1d(np.asarray(z, dtype=float))
        self.root.radius(zz)  # validates z
        P = np.atleast_1d(_v.array("phi", phi))
        T = np.atleast_1d(_v.times(t))
        ang = self.model.solution.angular_factor("rr", P)
        if force is not None:
            if load is not None or tipping is not None:
                raise ValueError("force= and load/tipping are exclusive: prescribe one of them")
            s = self._force_stress(zz, T, force, side, **opts)
        else:
            s = np.zeros((zz.size, T.size))
            for ld, amp in ((load, 1.0), (tipping, zz - self.z_ref)):
                if ld is not None:
                    s += self._evaluate(q, zz, T, ld, amp, **opts)
        return s[:, None, :] * ang[None, :, None]

    def _force_stress(self, zz, T, force: CrownForce, side: str, **opts: Any):
        """sigma_rr(z, 0, t) (nz, T) under a crown force: L^-1[s*(p; z) (u* + (z - z_ref)
        theta*)], s* the slice's stress per unit displacement at the nodes (for one kernel
        s* q* is the elastic stress of K(0+)^-1 [F, M]: the stresses do not relax)."""
        m = self.model
        cols = self._columns(zz, 1.0)
        tr = transfer.of(m.solution, cols)
        r = (cols.b if side == "root" else cols.b1)[:, None]
        rr = m.solution.components.index("rr")
        lev = np.stack([np.ones(zz.size), zz - self.z_ref], axis=1)  # (nz, 2)

        def readout(plan):  # (nz, 2, ...): the slice stress of u* and of theta*
            s = tr.nodes_field(cols, r, plan, "stress")[rr, :, 0]  # (nz,) or (nz, R, N)
            return lev.reshape(*lev.shape, *(1,) * (s.ndim - 1)) * s[:, None]

        v = np.array([1.0, force.at - self.z_ref])
        out = self._creep(T, force.history, v, readout, **opts)
        if force.couple is not None:
            out = out + self._creep(T, force.couple, np.array([0.0, 1.0]), readout, **opts)
        return out

    # ------------------------------------------------------------------ accuracy
    def quadrature_error(self) -> float:
        """``max_ij abs(K_ij(n) - K_ij(2n)) / max abs(K_ij(2n))`` of the elastic stiffness: the error of
        the rule in use, estimated against a rule with twice the nodes per panel."""
        fine = Tooth(self.model, self.root, nodes=2 * self.nodes, z_ref=self.z_ref)
        K, Kf = self.stiffness(0.0), fine.stiffness(0.0)
        return float(np.max(np.abs(K - Kf)) / np.max(np.abs(Kf)))

    def __repr__(self) -> str:
        return (
            f"Tooth({self.root!r}, boundary={self.model.boundary!r}, nodes={self.nodes}, "
            f"z_ref={self.z_ref!r})"
        )


def apex_sensitivity(
    model: Model, root: Root, cutoffs: ArrayLike, u0: float, **tooth_options: Any
) -> list[dict[str, float]]:
    """Force at t = 0+ for a translation u0 (m), CR depth and crest mobility for each apex
    cut-off (m): one dict per cut-off (keys ``cutoff_m``, ``force_N``, ``cr_m``,
    ``mobility_um_per_N``, ``quadrature_error``).

    Parameters
    ----------
    model : Model
        The 2-D model of every slice.
    root : Root
        The root shape.
    cutoffs : array_like of float
        Apex cut-offs to compare, m.
    u0 : float
        Translation, m.
    **tooth_options
        Options of :class:`Tooth` (e.g. ``nodes``).

    Returns
    -------
    list of dict
    """
    rows = []
    for c in np.atleast_1d(np.asarray(cutoffs, dtype=float)):
        tooth = Tooth(model, root.replace(apex_cutoff=float(c)), **tooth_options)
        rows.append(
            {
                "cutoff_m": float(c),
                "force_N": float(tooth.force(0.0, Step(u0))),
                "cr_m": tooth.centre_of_resistance(),
                "mobility_um_per_N": 1e6 * tooth.mobility(0.0),
                "quadrature_error": tooth.quadrature_error(),
            }
        )
    return rows
