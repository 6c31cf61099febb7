"""``pdlsym.Model``: the paper's ligament model in SI units, evaluated in the time domain.

The runtime never touches SymPy: it evaluates the generated modules (``pdlsym_generated``),
which expose the separated Laplace-domain solution

    u1*(r, p) = sum_k eps^(k-1) T_k(p) W_k(r),   sigma*(r, p) = E0 sum_k eps^(k-1) G_k(p) S_k(r),

and inverts only the scalar time factors:

* order 0 (k = 1): G_1 = (1 - K*(p)) u0hat(p), whose inverse is the hereditary response
  g(t) = int_0^t R(t - s) du0(s) (:func:`pdlsym.inversion.response`, fast contour inversion);
  T_1 = u0hat, so the order-0 displacement is W_1(r) u0(t) exactly;
* order 1 (k = 2): G_2 = p^2 u0hat - p u0(0+) is the transform of (t0^2) d^2u0/dt^2, which for
  every load made of steps and ramps is a sum of Dirac impulses at the kinks: its regular part
  vanishes, so the order-eps stress correction is exactly zero between kinks.  The displacement
  factor T_2 = G_2/(1 - K*) is, between kinks, sum_i dslope_i * t0^2 * Q(t - t_i) with
  Q = L^-1[K*/(1 - K*)], which we invert numerically.  Its size is eps ~ 6e-16 relative.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _validate as _v
from . import inversion
from .kernels import Elastic, Kernel, Rabotnov
from .loads import Load

#: radius of the root at the alveolar crest (Provatidis 2001, as quoted by the paper), m
CREST_RADIUS = 3.9e-3
#: ligament thickness along the normal to the root surface, m
THICKNESS = 0.229e-3
#: root height, m
ROOT_HEIGHT = 13.0e-3
#: Default inner radius.  The root is a circular paraboloid r(z) = R sqrt(z/h) with R = 3.9 mm
#: at the crest (z = h) and the apex at z = 0; the paper's cross-section lies in the middle
#: third of the root, whose centre z = h/2 gives b = R / sqrt(2) = 2.7577 mm.  The paper does
#: not print b; this choice is tested against the paper's quoted numbers in the report.
DEFAULT_B = CREST_RADIUS / math.sqrt(2.0)

_MODULES = {
    ("strain", "rigid"): "paper",
    ("strain", "as-printed"): "as_printed",
    ("stress", "rigid"): "plane_stress",
}


_finite = _v.real
_array = _v.array


@dataclass(frozen=True)
class StressField:
    """Stress components in Pa, broadcast over (r, phi, t)."""

    rr: np.ndarray
    pp: np.ndarray
    rp: np.ndarray
    zz: np.ndarray


@dataclass(frozen=True)
class DisplacementField:
    """Displacements in m, broadcast over (r, phi, t)."""

    ur: np.ndarray
    uphi: np.ndarray


@dataclass(frozen=True)
class Model:
    """Viscoelastic periodontal ligament around a rigid root translated along x (SI units).

    Parameters
    ----------
    E0 : float
        Instantaneous Young's modulus, Pa (paper: 680 kPa).  ``E0 > 0``.
    nu : float
        Poisson's ratio (constant in time, as in the paper), ``-1 < nu < 0.5``.
    h : float
        Root height, m (13.0 mm): the length scale of the dimensionless model.
    b, b1 : float
        Inner (root surface) and outer (alveolar) radii, m; ``0 < b < b1``.  Default
        b = 3.9 mm / sqrt(2) (see :data:`DEFAULT_B`), b1 = b + 0.229 mm.
    rho : float
        Density, kg/m^3 (1.06 g/cm^3).
    t0 : float
        Characteristic time, s (1 h); enters only through eps.
    kernel : Kernel
        Relaxation kernel; default ``Rabotnov(gamma=0.3, tau=550.0)``.
    boundary : {"rigid", "as-printed"}
        ``"rigid"``: u_r(b) = u0 cos(phi), u_phi(b) = -u0 sin(phi) (a rigid translation).
        ``"as-printed"``: the sign of the paper's (2.14) taken literally, v1(b) = +u0, with its
        last condition read as v1(b1) = 0 -- to reproduce the paper's figures.
    orders : int
        Number of eps-terms (1 or 2).
    plane : {"strain", "stress"}
        Plane strain (the paper) or plane stress (a model edit; rigid boundary only).
    """

    E0: float = 680e3
    nu: float = 0.49
    h: float = ROOT_HEIGHT
    b: float = DEFAULT_B
    b1: float = DEFAULT_B + THICKNESS
    rho: float = 1060.0
    t0: float = 3600.0
    kernel: Kernel = field(default_factory=Rabotnov)
    boundary: str = "rigid"
    orders: int = 2
    plane: str = "strain"

    def __post_init__(self) -> None:
        for name in ("E0", "nu", "h", "b", "b1", "rho", "t0"):
            object.__setattr__(self, name, _finite(name, getattr(self, name)))
        if self.nu >= 0.5 or self.nu <= -1.0:
            hint = (
                " (nu = 0.5 is incompressible: the model's lambda is infinite; try 0.4999)"
                if self.nu == 0.5
                else ""
            )
            raise ValueError(f"nu={self.nu!r} is out of range: need -1 < nu < 0.5{hint}")
        for name in ("E0", "h", "rho", "t0"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name}={getattr(self, name)!r} is out of range: need {name} > 0")
        if not 0 < self.b < self.b1:
            raise ValueError(f"b={self.b!r}, b1={self.b1!r} are out of range: need 0 < b < b1")
        if not isinstance(self.kernel, Kernel):
            raise ValueError(
                f"kernel={self.kernel!r} is invalid: need a pdlsym Kernel (Rabotnov, Prony, Elastic)"
            )
        if self.boundary not in ("rigid", "as-printed"):
            raise ValueError(f"boundary={self.boundary!r} is invalid: need 'rigid' or 'as-printed'")
        if self.plane not in ("strain", "stress"):
            raise ValueError(f"plane={self.plane!r} is invalid: need 'strain' or 'stress'")
        if isinstance(self.orders, bool) or self.orders not in (1, 2):
            raise ValueError(
                f"orders={self.orders!r} is out of range: need 1 or 2 (the generated code has 2 eps-terms)"
            )
        if (self.plane, self.boundary) not in _MODULES:
            raise ValueError(
                f"plane={self.plane!r} with boundary={self.boundary!r} has no generated module; "
                f"available: {sorted(_MODULES)}"
            )

    # ------------------------------------------------------------------ construction
    @classmethod
    def paper(cls) -> Model:
        """The paper's model with the project's default b (see :data:`DEFAULT_B`)."""
        return cls()

    def replace(self, **changes: Any) -> Model:
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ derived numbers
    @property
    def eps(self) -> float:
        """eps = rho h^2 (1+nu)(1-2nu) / (E0 t0^2), the paper's small parameter after (2.4)."""
        return self.rho * self.h**2 * (1 + self.nu) * (1 - 2 * self.nu) / (self.E0 * self.t0**2)

    @property
    def generated(self):
        """The generated module this model evaluates."""
        import pdlsym_generated

        return pdlsym_generated.load(_MODULES[(self.plane, self.boundary)])

    # ------------------------------------------------------------------ evaluation helpers
    def _radius(self, r: ArrayLike) -> np.ndarray:
        a = _array("r", r)
        tol = 1e-12 * self.b1
        if np.any(a < self.b - tol) or np.any(a > self.b1 + tol):
            raise ValueError(
                f"r={float(a.min()) if a.min() < self.b else float(a.max())!r} m is out of range: "
                f"need b <= r <= b1 = [{self.b!r}, {self.b1!r}] m"
            )
        return np.clip(a, self.b, self.b1)

    def _times(self, t: ArrayLike) -> np.ndarray:
        return _v.array("t", t, lower=0.0, unit=" s")

    def _check_load(self, load: Load) -> None:
        if not isinstance(load, Load):
            raise ValueError(f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History)")

    def _fields(self, r: np.ndarray):
        g = self.generated
        return g.fields(r / self.h, self.nu, self.b / self.h, self.b1 / self.h)

    def _order0(self, r: np.ndarray):
        """(W_1, S_1) only: a quarter of the statements of the full ``fields``."""
        g = self.generated
        return g.order0_fields(r / self.h, self.nu, self.b / self.h, self.b1 / self.h)

    @staticmethod
    def _shape_check(*arrays: np.ndarray) -> tuple[int, ...]:
        try:
            return np.broadcast_shapes(*(a.shape for a in arrays))
        except ValueError:
            shapes = ", ".join(str(a.shape) for a in arrays)
            raise ValueError(f"r, phi, t have shapes {shapes} that do not broadcast") from None

    # ------------------------------------------------------------------ results
    def stress_time_factor(self, t: ArrayLike, load: Load, **inversion_options: Any) -> np.ndarray:
        """g(t) = L^-1[(1 - K*) u0hat](t) in m: sigma = E0 S_1(r) g(t)/h (order 0)."""
        self._check_load(load)
        return np.asarray(
            inversion.response(self.kernel, load, self._times(t), **inversion_options), dtype=float
        )

    def stress(
        self, r: ArrayLike, phi: ArrayLike, t: ArrayLike, load: Load, **inversion_options: Any
    ) -> StressField:
        """Stresses sigma_rr, sigma_phiphi, sigma_rphi, sigma_zz in Pa at (r [m], phi [rad], t [s]).

        The arrays broadcast, e.g. ``r[:, None, None], phi[None, :, None], t[None, None, :]``.
        Fields are evaluated on r's own shape and the time factor on t's, then multiplied.
        t = 0 gives the instantaneous elastic response.  The order-eps correction of the stress
        is zero between the kinks of the load (see the module docstring).
        """
        R = self._radius(r)
        P = _array("phi", phi)
        T = self._times(t)
        shape = self._shape_check(R, P, T)
        _, S1 = self._order0(R)
        g = self.stress_time_factor(T, load, **inversion_options) / self.h
        n = self.generated.HARMONIC
        c, s = np.cos(n * P), np.sin(n * P)
        amp = self.E0 * g
        out = {}
        for i, key in enumerate(("rr", "pp", "rp", "zz")):
            ang = s if key == "rp" else c
            val = (S1[i] * amp) * ang  # r x t first: the smaller product
            out[key] = val if val.shape == shape else np.broadcast_to(val, shape).copy()
        return StressField(**out)

    def displacement(
        self, r: ArrayLike, phi: ArrayLike, t: ArrayLike, load: Load, **inversion_options: Any
    ) -> DisplacementField:
        """Displacements u_r, u_phi in m at (r [m], phi [rad], t [s]); arrays broadcast."""
        self._check_load(load)
        R = self._radius(r)
        P = _array("phi", phi)
        T = self._times(t)
        shape = self._shape_check(R, P, T)
        W1, _ = self._order0(R)
        n = self.generated.HARMONIC
        u0t = np.asarray(load.value(T), dtype=float)
        U = W1[0] * u0t
        V = W1[1] * u0t
        if self.orders >= 2:
            corr = self._order2_displacement_factor(T, load, **inversion_options)
            if np.any(corr != 0):
                W, _ = self._fields(R)
                U = U + self.eps * W[1, 0] * corr
                V = V + self.eps * W[1, 1] * corr
        return DisplacementField(
            ur=np.broadcast_to(U * np.cos(n * P), shape).copy(),
            uphi=np.broadcast_to(V * np.sin(n * P), shape).copy(),
        )

    def _order2_displacement_factor(self, T: np.ndarray, load: Load, **opts: Any) -> np.ndarray:
        """Regular part of L^-1[T_2] in m: sum_i dslope_i t0^2 Q(t - t_i), Q = L^-1[K*/(1-K*)]."""
        out = np.zeros_like(T, dtype=float)
        if isinstance(self.kernel, Elastic):
            return out
        kernel = self.kernel

        def F(p):
            k = np.asarray(kernel.K_star(p), dtype=complex)
            return k / (1.0 - k)

        _, idx, dt, _, slopes = inversion.shifted_pieces(load, T.ravel())
        keep = slopes != 0.0
        if np.any(keep):
            q = np.real(inversion.invert(F, dt[keep], **opts))
            flat = np.bincount(idx[keep], weights=slopes[keep] * self.t0**2 * q, minlength=T.size)
            out = flat.reshape(T.shape)
        return out

    def reaction_force(self, t: ArrayLike, load: Load, **inversion_options: Any) -> np.ndarray:
        """x-force per unit root height (N/m) that the ligament exerts on the root.

        F_x = int_0^{2 pi} (sigma_rr cos(phi) - sigma_rphi sin(phi)) b dphi = pi b (A_rr - A_rphi)
        for sigma_rr = A_rr cos(phi), sigma_rphi = A_rphi sin(phi) at r = b (first harmonic).
        Negative for a root pushed in +x: the ligament pulls it back.
        """
        if self.generated.HARMONIC != 1:
            raise ValueError("reaction_force needs the first harmonic (n = 1)")
        T = self._times(t)
        _, S = self._order0(np.asarray(self.b))
        g = self.stress_time_factor(T, load, **inversion_options) / self.h
        return np.pi * self.b * self.E0 * (S[0] - S[2]) * g

    def elastic_stiffness(self) -> float:
        """|F_x| per unit height per metre of root displacement at t = 0+, N/m^2."""
        _, S = self._order0(np.asarray(self.b))
        return float(abs(np.pi * self.b * self.E0 * (S[0] - S[2]) / self.h))
