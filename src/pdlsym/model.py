"""``pdlsym.Model``: the ligament model in SI units, evaluated in the time domain.

The runtime never touches SymPy: a Model is bound to one generated module (a built-in spec, a
generated module file, or a spec TOML generated on first use -- :mod:`pdlsym.solution`) and
evaluates the separated Laplace-domain solution

    u1*(r, p) = sum_k eps^(k-1) T_k(p) W_k(r),   sigma*(r, p) = E0 sum_k eps^(k-1) G_k(p) S_k(r),

through the evaluation core: unit fields W_k, S_k from the module, time factors T_k(t), G_k(t)
from the module's ``time_factors`` inverted on contours (:mod:`pdlsym.timefactors`, which
states which part -- order 1 in full, the regular part between kinks for orders >= 2 -- is
evaluated), combined by :mod:`pdlsym.quantities`.  Harmonic, orders, plane, boundary, stress
components and angular factors come from the module's manifest.

A load is a root displacement (:class:`pdlsym.loads.Load`, m) or an applied force per unit
root height (:class:`pdlsym.forces.Force`, N/m; creep): then u0*(p) = F*(p)/(k_el (1 - K*(p)))
and the same core evaluates everything (:mod:`pdlsym.forces`, :mod:`pdlsym.timefactors`).
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import types
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _validate as _v
from . import bone, frequency, published, quantities, timefactors, transfer, validity
from .forces import Force
from .kernels import Elastic, Kernel, Prony, Rabotnov
from .loads import History, Load, Ramp, Step, Superposition
from .solution import MOTIONS, Solution, bind, builtin, load_case_file, select, superpose

#: radius of the root at the alveolar crest (Provatidis 2001, as quoted by the paper), m
CREST_RADIUS = published.CREST_RADIUS
#: ligament thickness along the normal to the root surface, m
THICKNESS = published.THICKNESS
#: root height, m
ROOT_HEIGHT = published.ROOT_HEIGHT
#: Default inner radius.  The root is a circular paraboloid r(z) = R sqrt(z/h) with R = 3.9 mm
#: at the crest (z = h) and the apex at z = 0; the paper's cross-section lies in the middle
#: third of the root, whose centre z = h/2 gives b = R / sqrt(2) = 2.7577 mm.  The paper does
#: not print b; this choice is tested against the paper's quoted numbers in the report.
DEFAULT_B = CREST_RADIUS / math.sqrt(2.0)
#: the stress components in the order of :class:`StressField`'s fields
_COMPONENTS = ("rr", "pp", "rp", "zz")

_finite = _v.real
_array = _v.array


@dataclass(frozen=True)
class StressField:
    """Stress components in Pa, broadcast over (r, phi, t).

    ``r``, ``phi``, ``t`` are the points :meth:`Model.stress` evaluated at (m, rad, s; None
    for a field built by hand); :meth:`to_xarray` labels the grid with them.

    Attributes
    ----------
    rr, pp, rp, zz : ndarray
        sigma_rr, sigma_phiphi, sigma_rphi, sigma_zz in Pa, all of one shape.
    r, phi, t : ndarray or None
        The evaluation points (m, rad, s), broadcasting to that shape.
    """

    rr: np.ndarray
    pp: np.ndarray
    rp: np.ndarray
    zz: np.ndarray
    r: np.ndarray | None = field(default=None, repr=False, compare=False)
    phi: np.ndarray | None = field(default=None, repr=False, compare=False)
    t: np.ndarray | None = field(default=None, repr=False, compare=False)

    #: component -> (variable name, long_name); all in Pa
    NAMES = {
        "rr": ("sigma_rr", "radial normal stress"),
        "pp": ("sigma_phiphi", "hoop normal stress"),
        "rp": ("sigma_rphi", "shear stress"),
        "zz": ("sigma_zz", "axial normal stress (plane strain)"),
    }

    def to_xarray(self) -> Any:
        """The stresses as an :class:`xarray.Dataset` with dims ``r``, ``phi``, ``t``.

        Variables ``sigma_rr``, ``sigma_phiphi``, ``sigma_rphi``, ``sigma_zz`` (Pa);
        coordinates ``r`` (m), ``phi`` (rad), ``t`` (s), each with ``units`` and ``long_name``;
        the CF global attributes of :mod:`pdlsym.netcdf`, so that ``pdlsym.netcdf.write(ds,
        "s.nc")`` gives a CF-1.10 file.  Needs xarray (``pip install 'pdlsym[sweep]'``).

        Returns
        -------
        xarray.Dataset
            Dims ``("r", "phi", "t")``; a scalar r, phi or t is a dimension of length 1.

        Raises
        ------
        ValueError
            The field was not computed by :meth:`Model.stress`, or its points are not a grid
            (``r[:, None, None], phi[None, :, None], t[None, None, :]``, 1-D along one axis,
            or scalars).

        Examples
        --------
        >>> import numpy as np
        >>> from pdlsym import Model, Step
        >>> m = Model.paper()
        >>> s = m.stress(np.linspace(m.b, m.b1, 5)[:, None, None],
        ...              np.array([0.0, 0.5])[None, :, None], np.array([0.0, 3600.0]), Step(2e-7))
        >>> ds = s.to_xarray()
        >>> ds["sigma_rr"].dims, ds["sigma_rr"].attrs["units"]
        (('r', 'phi', 't'), 'Pa')
        """
        from .field_dataset import field_dataset

        return field_dataset(
            {
                self.NAMES[k][0]: (getattr(self, k), "Pa", self.NAMES[k][1])
                for k in ("rr", "pp", "rp", "zz")
            },
            _points(self, "StressField"),
            "pdlsym stress field",
        )


@dataclass(frozen=True)
class DisplacementField:
    """Displacements in m, broadcast over (r, phi, t) (points as in :class:`StressField`).

    Attributes
    ----------
    ur, uphi : ndarray
        u_r and u_phi in m, of one shape.
    r, phi, t : ndarray or None
        The evaluation points (m, rad, s), broadcasting to that shape.
    """

    ur: np.ndarray
    uphi: np.ndarray
    r: np.ndarray | None = field(default=None, repr=False, compare=False)
    phi: np.ndarray | None = field(default=None, repr=False, compare=False)
    t: np.ndarray | None = field(default=None, repr=False, compare=False)

    def to_xarray(self) -> Any:
        """The displacements ``u_r``, ``u_phi`` (m) as an :class:`xarray.Dataset` with dims
        ``r``, ``phi``, ``t`` (as :meth:`StressField.to_xarray`).

        Returns
        -------
        xarray.Dataset
            Dims ``("r", "phi", "t")``.

        Raises
        ------
        ValueError
            Not computed by :meth:`Model.displacement`, or the points are not a grid.
        """
        from .field_dataset import field_dataset

        return field_dataset(
            {
                "u_r": (self.ur, "m", "radial displacement"),
                "u_phi": (self.uphi, "m", "circumferential displacement"),
            },
            _points(self, "DisplacementField"),
            "pdlsym displacement field",
        )


def _restore_model(kw: dict[str, Any], ref: str, as_module: bool) -> Model:
    """The Model of :meth:`Model.__reduce__`: its spec re-bound from ``ref`` (a spec name or
    file), as the module object if the original was given one."""
    sol = bind(ref)
    return Model(**kw, spec=sol.module if as_module else ref)


def _points(f: StressField | DisplacementField, what: str) -> dict[str, np.ndarray]:
    if f.r is None or f.phi is None or f.t is None:
        raise ValueError(
            f"{what} has no points (r, phi, t): to_xarray needs a field computed by Model"
        )
    return {"r": f.r, "phi": f.phi, "t": f.t}


@dataclass(frozen=True)
class Model:
    """Viscoelastic periodontal ligament around a rigid root (SI units), bound to one spec.

    Parameters
    ----------
    E0 : float
        Instantaneous Young's modulus, Pa (paper: 680 kPa).  ``E0 > 0``, eps <= 1e-2 (below).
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
        Characteristic time, s (1 h): time is tau = t/t0 in the generated factors, and t0
        enters eps.
    kernel : Kernel
        Relaxation kernel; default ``Rabotnov(gamma=0.3, tau=550.0)``.  It relaxes the whole
        modulus at constant nu (the paper's law (2.1)) or, with ``bulk_kernel``, the shear
        modulus alone.
    bulk_kernel : Kernel, optional
        Relax the shear and the bulk modulus separately (what FE codes do): mu(t) =
        mu0 R(t) with ``kernel``, K(t) = K0 R_b(t) with this kernel (``Elastic()``: the bulk
        modulus stays elastic, shear-only relaxation).  E0 and nu are then the instantaneous
        values (mu0 = E0/(2(1 + nu)), K0 = E0/(3(1 - 2 nu))); nu*(p) depends on p, the fields
        are not separable and are evaluated at every node (:class:`pdlsym.transfer.Moduli`,
        quasi-static: orders = 1; docs/constitutive.md).  Default None: one kernel.
    spec : str, path or module, optional
        The generated module to evaluate: a built-in spec name (``"paper"``, ``"as_printed"``,
        ``"plane_stress"``, ``"harmonic2"``, ``"rotation"``), a generated module file
        (``.py``), a spec file (``.toml``: generated into the user cache on first use, progress
        on stderr) or a module.  Default: the built-in first-harmonic spec with ``plane`` and ``boundary``.
        A file or module whose highest eps-order is below double precision at these constants
        warns (:class:`pdlsym.validity.OrdersWarning`, naming eps and the order's size).
        A load-case file (``[[case]]`` tables, docs/model_edits.md) gives its cases
        superposed: a :class:`pdlsym.solution.Superposition` (:func:`pdlsym.solution.superpose`).
    boundary : {"rigid", "as-printed"}, optional
        Without ``spec``: selects the built-in module.  ``"rigid"`` (default):
        u_r(b) = u0 cos(phi), u_phi(b) = -u0 sin(phi) (a rigid translation).  ``"as-printed"``:
        the sign of the paper's (2.14) taken literally, v1(b) = +u0, with its last condition
        read as v1(b1) = 0 -- to reproduce the paper's figures.  With ``spec``: read from the
        module (passing a different value is an error).
    plane : {"strain", "stress"}, optional
        Like ``boundary``: plane strain (the paper, default) or plane stress.
    orders : int, optional
        Number of eps-terms evaluated, ``1 <= orders <= N``, N the module's (default: all, N).
    motion : {"translation", "rotation"}, optional
        Like ``boundary``: the root's rigid motion.  ``"translation"`` (default): u0(t) along
        x, harmonic 1.  ``"rotation"``: the root turns by theta(t) about its long axis
        (harmonic 0, torsion: u_r = 0, u_phi(b) = b theta, u = 0 at b1; built-in spec
        ``"rotation"``).  Then a displacement load's values are theta in rad, a
        :class:`~pdlsym.forces.Force` wraps a moment per unit root height in N m/m,
        :meth:`reaction_moment` gives the reaction (N m/m), :meth:`root_displacement` theta(t)
        (rad), :attr:`stiffness` N m/m/rad and :meth:`mobility` rad/(N m); only sigma_rphi is
        nonzero, and :meth:`reaction_force` is an error.
    outer : {"rigid", "bone"}, optional
        The socket wall.  ``"rigid"`` (default): the paper's, u = 0 at b1.  ``"bone"``: the
        ligament is bonded at b1 to an elastic bone layer b1 <= r <= b2 clamped at b2 (built-in
        spec ``bone``, quasi-static: orders = 1; :mod:`pdlsym.bone`).  With ``spec``: read from
        the module.
    E_bone, nu_bone, b2 : float, optional
        The bone layer (``outer="bone"`` only; an error otherwise): Young's modulus in Pa
        (default 15 GPa, alveolar/cortical bone 10-20 GPa), Poisson's ratio (0.3) and outer
        radius in m (default b1 + 2 mm).  ``E_bone > 0``, ``-1 < nu_bone < 0.5``, ``b2 > b1``
        with (b2 - b1)/b1 >= 1e-3.

    Validation (:mod:`pdlsym.validity`, docs/evaluation.md): eps = rho h^2 (1+nu)(1-2nu) /
    (E0 t0^2) <= 1e-2; 1e-6 <= b/h, b1/h <= 1e6; (b1 - b)/b >= 1e-3; 1e-9 <= t0 <= 1e12 s;
    times 0 <= t <= 1e150 t0.  Displacements with order-eps terms warn
    (:class:`pdlsym.validity.ExpansionWarning`) within t0 sqrt(eps) after a load kink.

    A Model pickles (multiprocessing) and deep-copies by its constructor's arguments: the
    generated module is re-bound by spec name (or its file) on unpickling, the memos are
    rebuilt, not copied; a module without a file cannot be pickled (``pickle.PicklingError``).

    ``replace(spec=...)`` takes plane, boundary, orders and motion from the new module unless
    they are given; ``replace(boundary=...)``, ``replace(plane=...)`` or ``replace(motion=...)``
    re-selects the built-in module.
    """

    E0: float = published.E0
    nu: float = published.NU
    h: float = ROOT_HEIGHT
    b: float = DEFAULT_B
    b1: float = DEFAULT_B + THICKNESS
    rho: float = published.DENSITY
    t0: float = published.T0
    kernel: Kernel = field(default_factory=Rabotnov)
    bulk_kernel: Kernel | None = None
    boundary: str | None = None
    orders: int | None = None
    plane: str | None = None
    spec: Any = None
    motion: str | None = None
    outer: str | None = None
    E_bone: float | None = None
    nu_bone: float | None = None
    b2: float | None = None
    _solution: Solution = field(init=False, repr=False, compare=False)
    #: numbers derived from the parameters alone (eps, k_el), computed once per Model
    _memo: dict = field(init=False, repr=False, compare=False)

    def __new__(cls, *args: Any, **kwargs: Any) -> Any:
        # a load-case file ([[case]] tables): its cases superposed, by superpose's one sum
        cases = load_case_file(kwargs.get("spec"))
        if cases is not None and not args:
            return superpose(cases, **{k: v for k, v in kwargs.items() if k != "spec"})
        return super().__new__(cls)

    def __post_init__(self) -> None:
        self._check_numbers()
        if not isinstance(self.kernel, Kernel):
            raise ValueError(
                f"kernel={self.kernel!r} is invalid: need a pdlsym Kernel (Rabotnov, Prony, Elastic)"
            )
        if self.bulk_kernel is not None and not isinstance(self.bulk_kernel, Kernel):
            raise ValueError(
                f"bulk_kernel={self.bulk_kernel!r} is invalid: need a pdlsym Kernel (Rabotnov, "
                "Prony, Elastic) or None (one kernel relaxes the whole modulus)"
            )
        for name, allowed in (
            ("boundary", ("rigid", "as-printed")),
            ("plane", ("strain", "stress")),
            ("motion", MOTIONS),
            ("outer", ("rigid", "bone")),
        ):
            v = getattr(self, name)
            if v is not None and v not in allowed:
                raise ValueError(
                    f"{name}={v!r} is invalid: need one of {', '.join(map(repr, allowed))}"
                )
        if self.spec is None:
            motion = self.motion or "translation"
            harmonic = 0 if motion == "rotation" else 1
            spec = select(
                self.plane or "strain",
                self.boundary or "rigid",
                harmonic,
                motion,
                outer=self.outer or "rigid",
            )
        else:
            spec = self.spec
        sol = bind(spec)
        for name in ("plane", "boundary", "motion", "outer"):
            v, have = getattr(self, name), getattr(sol, name)
            if v is not None and v != have:
                raise ValueError(
                    f"{name}={v!r} conflicts with spec={sol.source!r}, whose {name} is {have!r}"
                )
        if self.bulk_kernel is not None:
            transfer.FAMILIES[transfer.family(sol.module)].coupled(sol)  # refuses by name
            if self.orders not in (None, 1):
                raise ValueError(
                    f"orders={self.orders!r} is out of range with a bulk_kernel: need orders = 1 "
                    "(separate shear and bulk kernels are evaluated quasi-statically)"
                )
        top = 1 if self.bulk_kernel is not None else sol.orders
        o = top if self.orders is None else self.orders
        if isinstance(o, bool) or not isinstance(o, int | np.integer) or not 1 <= o <= sol.orders:
            raise ValueError(
                f"orders={self.orders!r} is out of range: need 1 <= orders <= {sol.orders} "
                f"(spec {sol.name!r} has {sol.orders} eps-terms; generate a spec with more, "
                "e.g. `pdlsym generate --spec my.toml --out DIR`, and pass Model(spec=...))"
            )
        object.__setattr__(self, "orders", int(o))
        object.__setattr__(self, "plane", sol.plane)
        object.__setattr__(self, "boundary", sol.boundary)
        object.__setattr__(self, "motion", sol.motion)
        object.__setattr__(self, "outer", sol.outer)
        self._check_bone()
        keep = spec if isinstance(spec, types.ModuleType) else sol.source
        object.__setattr__(self, "spec", keep)
        object.__setattr__(self, "_solution", sol)
        object.__setattr__(self, "_memo", {})
        self._warn_orders(stacklevel=4)

    def _check_numbers(self) -> None:
        """The numeric parameters: finite floats in range (docs/evaluation.md, validation
        rules); the constructor's and :meth:`replace`'s one check."""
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
        validity.check_geometry(self.b, self.b1, self.h)  # docs/evaluation.md: validation rules
        validity.check_t0(self.t0)
        validity.check_eps(self.rho, self.h, self.nu, self.E0, self.t0)

    def _warn_orders(self, stacklevel: int) -> None:
        """OrdersWarning for an edited (non built-in) module whose highest eps-order is below
        double precision at these constants."""
        sol = self._solution
        if self.spec is not None and sol.source not in builtin():  # an edited model
            msg = validity.orders_warning(
                sol, self._orders, self.eps, self.t0, self.nu, self.b / self.h, self.b1 / self.h
            )
            if msg:
                warnings.warn(msg, validity.OrdersWarning, stacklevel=stacklevel)

    def __copy__(self) -> Model:
        """A shallow copy sharing the bound module and the memos (``replace(kernel=...)``'s:
        nothing in them depends on the kernel); pickling and deepcopy rebuild instead."""
        new = object.__new__(Model)
        new.__dict__.update(self.__dict__)
        new.__dict__.pop("_own_columns", None)  # (its numbers or kernel are about to change)
        return new

    def __reduce__(self):
        """Pickle (multiprocessing) and ``copy.deepcopy`` by the constructor's arguments: the
        bound generated module is re-bound by spec name (or its file) in the receiving
        process, the memos are dropped and rebuilt there."""
        kw = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.init}
        spec = kw.pop("spec")
        ref = self._solution.ref()
        return (_restore_model, (kw, ref, isinstance(spec, types.ModuleType)))

    def _check_bone(self) -> None:
        """Defaults and ranges of the bone layer (docs/evaluation.md, validation rules)."""
        names = ("E_bone", "nu_bone", "b2")
        if self.outer != "bone":
            for name in names:
                if getattr(self, name) is not None:
                    raise ValueError(
                        f"{name}={getattr(self, name)!r} is invalid for outer={self.outer!r}: "
                        "the bone layer exists only with outer='bone' (Model(outer='bone', ...))"
                    )
            return
        defaults = {
            "E_bone": bone.E_BONE,
            "nu_bone": bone.NU_BONE,
            "b2": self.b1 + bone.BONE_THICKNESS,
        }
        for name in names:
            v = getattr(self, name)
            object.__setattr__(self, name, _finite(name, defaults[name] if v is None else v))
        if not self.E_bone > 0:  # type: ignore[operator]
            raise ValueError(f"E_bone={self.E_bone!r} Pa is out of range: need E_bone > 0")
        if not -1.0 < self.nu_bone < 0.5:  # type: ignore[operator]
            raise ValueError(f"nu_bone={self.nu_bone!r} is out of range: need -1 < nu_bone < 0.5")
        b2 = self.b2
        assert b2 is not None
        if not b2 > self.b1 or (b2 - self.b1) / self.b1 < 1e-3 or b2 / self.h > 1e6:
            raise ValueError(
                f"b2={b2!r} m is out of range: need b1 < b2 (b1 = {self.b1!r} m) with "
                f"(b2 - b1)/b1 >= 1e-3 and b2/h <= 1e6"
            )

    @property
    def _orders(self) -> int:
        assert self.orders is not None  # resolved in __post_init__
        return self.orders

    @property
    def _transfer(self) -> transfer.Transfer:
        """The transfer of the bound module's family (:func:`pdlsym.transfer.of`)."""
        tr = self._memo.get("transfer")
        if tr is None:
            tr = self._memo["transfer"] = transfer.of(self._solution, self._columns())
        return tr

    def _columns(self) -> transfer.Columns:
        """This model as one parameter column (:class:`pdlsym.transfer.Columns`): the
        kernel-free column is shared by the ``replace(kernel=...)`` copies (with the data the
        transfer derives from it), each with its own kernel."""
        own = self.__dict__.get("_own_columns")  # (kernel, columns) of this instance
        if own is not None and own[0] is self.kernel:
            return own[1]
        base = self._memo.get("columns")
        if base is None:
            one = np.ones(1)
            base = self._memo["columns"] = transfer.Columns(
                E0=self.E0 * one, nu=self.nu * one, h=self.h * one, b=self.b * one,
                b1=self.b1 * one, eps=self.eps * one, kernels=(self.kernel,),
                kernel_index=np.zeros(1, dtype=np.intp), amplitude=one, t0=self.t0,
                bulk=self._bulk, **transfer.layer_columns(self, self.b1 * one),
            )  # fmt: skip
        cols = (
            base
            if base.kernels == (self.kernel,)
            else base.with_kernels((self.kernel,), base.kernel_index, self._bulk)
        )
        # kept with this instance, not in the shared memo: a replace(kernel=...) copy (a
        # fit's loop) makes its own once, and no memo grows with the kernels
        object.__setattr__(self, "_own_columns", (self.kernel, cols))
        return cols

    @property
    def _bulk(self) -> tuple[Kernel, ...] | None:
        return None if self.bulk_kernel is None else (self.bulk_kernel,)

    def _not_separated(self, what: str) -> None:
        if not self._transfer.separable:
            raise ValueError(
                f"spec={self._solution.name!r} (outer={self.outer!r}) has no separated time "
                f"factors: {what} is not defined for a field that depends on p (a compliant "
                "wall: E0 (1 - K*)/E_bone; separate shear and bulk kernels: nu*(p)); use "
                "stress(), displacement(), reaction_force(), root_displacement()"
            )

    # ------------------------------------------------------------------ construction
    @classmethod
    def paper(cls) -> Model:
        """The paper's model with the project's default b (see :data:`DEFAULT_B`)."""
        return cls()

    def replace(self, **changes: Any) -> Model:
        """A copy with ``changes`` (validated); see the class docstring for spec/plane/boundary.

        An unknown name raises :class:`pdlsym.ParameterError` (a ValueError and a TypeError).

        Parameters
        ----------
        **changes
            Constructor parameters (``E0``, ``nu``, ``b``, ``b1``, ``kernel``, ``spec``, ...).

        Returns
        -------
        Model

        Raises
        ------
        ValueError
            A value out of range (:class:`pdlsym.ParameterError` for an unknown name or a wrong
            type).

        Examples
        --------
        >>> from pdlsym import Model
        >>> Model.paper().replace(nu=0.45).nu
        0.45
        """
        if len(changes) == 1 and "kernel" in changes:  # a fit's loop: the rest is valid already
            kernel = changes["kernel"]
            if type(kernel) not in _KERNELS and not isinstance(kernel, Kernel):
                raise ValueError(
                    f"kernel={kernel!r} is invalid: need a pdlsym Kernel (Rabotnov, Prony, Elastic)"
                )
            new = self.__copy__()  # shares the memos: nothing in them depends on the kernel
            object.__setattr__(new, "kernel", kernel)
            return new
        names = _INIT_FIELDS
        for k in changes:
            if k not in names:
                raise _v.ParameterError(
                    f"{k}={changes[k]!r} is not a Model parameter: need one of {', '.join(names)}"
                )
        if "spec" in changes:
            for k in ("plane", "boundary", "orders", "motion", "outer"):
                changes.setdefault(k, None)
        elif any(k in changes for k in ("plane", "boundary", "motion", "outer")):
            changes["spec"] = None
            if "outer" in changes:
                changes.setdefault("orders", None)
        if "bulk_kernel" in changes:  # the orders available change with it (1 with a bulk kernel)
            changes.setdefault("orders", None)
        only_kernel = changes.keys() <= {"kernel"}
        if changes and changes.keys() <= _NUMBERS:
            # numbers only (a loop over nu, b, E0, ...): the bound module, the choices and
            # the kernels are valid already; the numbers get the constructor's checks
            new = self.__copy__()
            for k, v in changes.items():
                object.__setattr__(new, k, v)
            new._check_numbers()
            new._check_bone()
            # the memo's angular factors depend on phi alone; the rest on the numbers
            keep = {k: v for k, v in self._memo.items() if type(k) is tuple and k[0] == "angular"}
            object.__setattr__(new, "_memo", keep)
            new._warn_orders(stacklevel=3)
            return new
        if changes.get("outer", self.outer) != "bone":
            for k in ("E_bone", "nu_bone", "b2"):  # the bone layer goes with the wall
                changes.setdefault(k, None)
        new = dataclasses.replace(self, **changes)
        if only_kernel:  # a fit's loop: the memos hold nothing that depends on the kernel
            object.__setattr__(new, "_memo", self._memo)
        return new

    # ------------------------------------------------------------------ derived numbers
    @property
    def eps(self) -> float:
        """eps = rho h^2 (1+nu)(1-2nu) / (E0 t0^2), the paper's small parameter after (2.4)."""
        e = self._memo.get("eps")
        if e is None:
            e = self._memo["eps"] = float(
                quantities.eps(self.rho, self.h, self.nu, self.E0, self.t0)
            )
        return e

    @property
    def solution(self) -> Solution:
        """The bound generated module (manifest and evaluators)."""
        return self._solution

    @property
    def generated(self):
        """The generated module this model evaluates."""
        return self._solution.module

    @property
    def harmonic(self) -> int:
        """Angular harmonic n of the bound spec (u ~ cos n phi, v ~ sin n phi)."""
        return self._solution.harmonic

    @property
    def _load_length(self) -> float:
        """What a load value is divided by for the generated factors: h (u0 in m), or h/b
        for a rotation (theta in rad; :func:`pdlsym.quantities.load_length`)."""
        return float(quantities.load_length(self._solution, self.h, self.b))

    # ------------------------------------------------------------------ evaluation helpers
    def _radius(self, r: ArrayLike) -> np.ndarray:
        top, name = (self.b1, "b1") if self.b2 is None else (self.b2, "b2")
        if type(r) is float and self.b <= r <= top:  # one radius inside: nothing to check
            return np.asarray(r)
        a = _array("r", r)
        if a.ndim == 0 and self.b <= a <= top:  # one radius inside: nothing to clip
            return a
        tol = 1e-12 * top
        if np.any(a < self.b - tol) or np.any(a > top + tol):
            raise ValueError(
                f"r={float(a.min()) if a.min() < self.b else float(a.max())!r} m is out of range: "
                f"need b <= r <= {name} = [{self.b!r}, {top!r}] m"
            )
        return np.clip(a, self.b, top)

    def _times(self, t: ArrayLike) -> np.ndarray:
        top = timefactors.TAU_MAX * self.t0
        if type(t) is float and 0.0 <= t <= top:  # one time in range
            return np.asarray(t)
        T = _v.array("t", t, lower=0.0, unit=" s")
        if T.size and T.max() > top:
            raise ValueError(
                f"t={float(T.max())!r} s is out of range: need t <= {top:g} s "
                f"({timefactors.TAU_MAX:g} t0; see pdlsym.validity)"
            )
        return T

    def _finite(self, what: str, value: np.ndarray, load: Load | Force) -> np.ndarray:
        if np.isfinite(value).all():  # the message (and the load's repr) only when needed
            return value
        return validity.check_finite(what, value, f"load={load!r}, E0={self.E0!r}, h={self.h!r}")

    def _check_load(self, load: Load | Force) -> None:
        if type(load) not in _LOADS and not isinstance(load, (Load, Force)):  # noqa: UP038
            raise ValueError(
                f"load={load!r} is invalid: need a pdlsym load (Step, Ramp, History) or a Force"
            )

    @staticmethod
    def _shape_check(*arrays: np.ndarray) -> tuple[int, ...]:
        for a in arrays:
            if a.ndim:
                break
        else:  # scalars: nothing to broadcast
            return ()
        shapes = {a.shape for a in arrays if a.ndim}
        if len(shapes) <= 1:  # scalars and one shape: nothing to broadcast
            return shapes.pop() if shapes else ()
        try:
            return np.broadcast_shapes(*(a.shape for a in arrays))
        except ValueError:
            listed = ", ".join(str(a.shape) for a in arrays)
            raise ValueError(f"r, phi, t have shapes {listed} that do not broadcast") from None

    # ------------------------------------------------------------------ results
    def time_factors(
        self, t: ArrayLike, load: Load | Force, kind: str = "stress", **inversion_options: Any
    ) -> np.ndarray:
        """Dimensionless time factors G_k(t) (``kind="stress"``) or T_k(t) of every order.

        Shape ``(orders, *t.shape)``; sigma = E0 sum_k eps^(k-1) G_k S_k and
        u = h sum_k eps^(k-1) T_k W_k.  See :mod:`pdlsym.timefactors` for what is evaluated.

        Parameters
        ----------
        t : array_like of float
            Times in s, ``>= 0``.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height).
        kind : {"stress", "displacement"}
            G_k (stress) or T_k (displacement).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray, shape ``(orders, *t.shape)``
            Dimensionless factors.
        """
        self._not_separated("time_factors")
        if kind not in timefactors.KINDS:  # (the core trusts its caller)
            raise ValueError(f"kind={kind!r} is invalid: need 'stress' or 'displacement'")
        self._check_load(load)
        T = self._times(t)
        X = self._transfer.factors(  # type: ignore[attr-defined]  # separable: checked above
            self._columns(), load, T.ravel(), kind, self._orders,
            quantities.options(inversion_options), trimmed=False,
        )[:, 0]  # fmt: skip
        return X.reshape(X.shape[0], *T.shape)

    def stress_time_factor(
        self, t: ArrayLike, load: Load | Force, **inversion_options: Any
    ) -> np.ndarray:
        """g(t) = h G_1(t) = L^-1[(1 - K*) u0hat](t) in m: sigma = E0 S_1(r) g(t)/h (order 0).

        Parameters
        ----------
        t : array_like of float
            Times in s, ``>= 0``.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray
            g(t) in m, the shape of ``t``.
        """
        self._not_separated("stress_time_factor")
        return self.h * self.time_factors(t, load, "stress", **inversion_options)[0]

    def stress(
        self,
        r: ArrayLike,
        phi: ArrayLike,
        t: ArrayLike,
        load: Load | Force,
        **inversion_options: Any,
    ) -> StressField:
        """Stresses sigma_rr, sigma_phiphi, sigma_rphi, sigma_zz in Pa at (r [m], phi [rad], t [s]).

        The arrays broadcast, e.g. ``r[:, None, None], phi[None, :, None], t[None, None, :]``.
        Fields are evaluated on r's own shape and the time factors on t's, then multiplied.
        t = 0 gives the instantaneous elastic response.  All ``orders`` eps-terms are summed;
        the order-eps stress factor is a sum of impulses at the kinks of the load, so its
        regular part vanishes between kinks (see :mod:`pdlsym.timefactors`).

        Parameters
        ----------
        r : array_like of float
            Radius, m, ``b <= r <= b1``.
        phi : array_like of float
            Polar angle from the direction of the root displacement, rad.
        t : array_like of float
            Time, s, ``0 <= t <= TAU_MAX t0``.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        StressField
            ``rr``, ``pp``, ``rp``, ``zz`` in Pa, of the broadcast shape of r, phi, t;
            :meth:`StressField.to_xarray` labels a grid.

        Raises
        ------
        ValueError
            A point out of range, or a non-finite result (named, with the load and parameters).

        Examples
        --------
        >>> from pdlsym import Model, Step
        >>> m = Model.paper()
        >>> s = m.stress(m.b, 0.0, [0.0, 3600.0], Step(18.15e-6 * m.h))
        >>> bool(s.rr[0] < s.rr[1] < 0)  # compressive, and relaxing
        True
        """
        self._check_load(load)
        R = self._radius(r)
        P = _array("phi", phi)
        T = self._times(t)
        shape = self._shape_check(R, P, T)
        sol = self._solution
        opts = quantities.options(inversion_options)
        A = self._angular(sol.components, P, len(shape))
        with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused
            X = self._transfer.grid(self._columns(), R, T, load, "stress", self._orders, opts)
            X = X.reshape(X.shape[0], *(1,) * (len(shape) + 1 - X.ndim), *X.shape[1:])
            val = self._finite("stress", X * A, load)
        C = len(sol.components)
        if val.shape != (C, *shape):
            val = np.broadcast_to(val, (C, *shape)).copy()
        if sol.components == _COMPONENTS:  # the field's own order: positional
            return StressField(val[0], val[1], val[2], val[3], R, P, T)
        return StressField(**{key: val[i] for i, key in enumerate(sol.components)}, r=R, phi=P, t=T)

    def _angular(self, keys: tuple[str, ...], P: np.ndarray, nd: int) -> np.ndarray:
        """cos(n phi) / sin(n phi) of each key (manifest), shape (len(keys), *phi padded to nd)."""
        key = ("angular", keys, nd, P.shape, P.tobytes()) if P.size <= 64 else None
        A = self._memo.get(key) if key else None
        if A is not None:
            return A
        sol, trig = self._solution, {}
        for k in keys:  # each distinct factor once
            if sol.angular[k] not in trig:
                trig[sol.angular[k]] = sol.angular_factor(k, P)
        A = np.stack([trig[sol.angular[k]] for k in keys])
        A = A.reshape(len(keys), *(1,) * (nd - P.ndim), *P.shape)
        if key:
            if len(self._memo) > 64:  # a few angles per model are typical; keep it small
                self._memo.clear()
            A.flags.writeable = False
            self._memo[key] = A
        return A

    def displacement(
        self,
        r: ArrayLike,
        phi: ArrayLike,
        t: ArrayLike,
        load: Load | Force,
        **inversion_options: Any,
    ) -> DisplacementField:
        """Displacements u_r, u_phi in m at (r [m], phi [rad], t [s]); arrays broadcast.

        Order 1 is W_1(r) u0(t) exactly; orders >= 2 add the regular part of the order-eps
        factors (nonzero between the kinks of ramps and histories; zero for steps).

        Parameters
        ----------
        r, phi, t : array_like of float
            Radius (m, ``b <= r <= b1``), angle (rad) and time (s), broadcasting.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        DisplacementField
            ``ur``, ``uphi`` in m.

        Raises
        ------
        ValueError
            A point out of range or a non-finite result.
        """
        self._check_load(load)
        R = self._radius(r)
        P = _array("phi", phi)
        T = self._times(t)
        shape = self._shape_check(R, P, T)
        sol, opts = self._solution, quantities.options(inversion_options)
        au, av = self._angular(("u", "v"), P, P.ndim)
        with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused
            X = self._transfer.grid(self._columns(), R, T, load, "displacement", self._orders, opts)
            X = X.reshape(2, *(1,) * (len(shape) + 1 - X.ndim), *X.shape[1:])
            X = self._finite("displacement", X, load)  # (then so are X cos, X sin)
            U, V = X[0] * au, X[1] * av
        if (
            self._transfer.separable
            and timefactors.live_orders(sol, load, "displacement", self._orders) > 1
        ):  # order-eps terms present: are they small?  (pdlsym.validity)
            X1 = self._transfer.grid(self._columns(), R, T, load, "displacement", 1, opts)
            X1 = X1.reshape(X.shape[0], *(1,) * (X.ndim - X1.ndim), *X1.shape[1:])
            validity.warn_invalid_expansion(
                load, T, validity.kink_window(self.eps, self.t0),
                np.hypot(U - X1[0] * au, V - X1[1] * av),
            )  # fmt: skip
        # U and V are fresh (products): copied only to broadcast, made arrays if scalars
        U, V = (
            np.broadcast_to(x, shape).copy() if x.shape != shape else np.asarray(x) for x in (U, V)
        )
        return DisplacementField(
            ur=U,
            uphi=V,
            r=R,
            phi=P,
            t=T,
        )

    def reaction_force(
        self, t: ArrayLike, load: Load | Force, **inversion_options: Any
    ) -> np.ndarray:
        """x-force per unit root height (N/m) that the ligament exerts on the root.

        F_x = int_0^{2 pi} (sigma_rr cos(phi) - sigma_rphi sin(phi)) b dphi = pi b (A_rr - A_rphi)
        for sigma_rr = A_rr cos(phi), sigma_rphi = A_rphi sin(phi) at r = b (first harmonic;
        :func:`pdlsym.quantities.reaction_force_factor`).  Negative for a root pushed in +x:
        the ligament pulls it back.  Under a :class:`~pdlsym.forces.Force` F(t) its order-0
        part is -F(t) (equilibrium); orders >= 2 add the ligament's order-eps inertia,
        except within the kink window t0 sqrt(eps) after a kink, where the expansion is
        not valid and the reaction is the quasi-static -F(t) (:func:`pdlsym.quantities.reaction`).

        Parameters
        ----------
        t : array_like of float
            Times in s.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray
            F_x in N/m (per unit root height), the shape of ``t``.
        """
        return self._reaction(t, load, "force", inversion_options)

    def reaction_moment(
        self, t: ArrayLike, load: Load | Force, **inversion_options: Any
    ) -> np.ndarray:
        """Moment per unit root height (N m/m) about the root's axis that the ligament exerts
        on the root turned by theta(t) (``motion="rotation"``).

        M_z = b^2 int_0^{2 pi} sigma_rphi(b, phi, t) dphi = 2 pi b^2 sigma_rphi(b, t)
        (:func:`pdlsym.quantities.reaction_moment_factor`); at t = 0+ it is -k theta with
        k = 4 pi mu b^2 b1^2/(b1^2 - b^2) (plane strain) and relaxes with the translation's
        time function.  Under a :class:`~pdlsym.forces.Force` (a moment per unit height M(t),
        N m/m) its order-0 part is -M(t).

        Parameters
        ----------
        t : array_like of float
            Times in s.
        load : Load or Force
            A root rotation theta(t) (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; rad)
            or a :class:`~pdlsym.forces.Force` (a moment per unit root height, N m/m).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray
            M_z in N m/m (per unit root height), the shape of ``t``.

        Raises
        ------
        ValueError
            For a translation model (the message names the motion).
        """
        return self._reaction(t, load, "moment", inversion_options)

    def _reaction(self, t: ArrayLike, load: Load | Force, what: str, opts: dict) -> np.ndarray:
        """The reaction conjugate to ``what`` ("force" or "moment") at times t (s)."""
        T = self._times(t)
        self._check_load(load)
        opts = quantities.options(opts)
        with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused
            # quantities.reaction's definition, on this model's transfer: the quasi-static
            # order inside a kink window
            X = self._transfer.reaction(self._columns(), load, T.ravel(), self._orders, opts, what)
        return self._finite(f"reaction {what}", X[0].reshape(T.shape), load)

    def elastic_stiffness(self) -> float:
        """``abs(F_x)`` per unit height per metre of root displacement at t = 0+, N/m^2 (``abs(k_el)``; see
        :attr:`stiffness` for the signed value that force control needs); for a rotation the
        moment per unit height per radian, N m/m/rad."""
        return float(abs(self._transfer.stiffness(self._columns(), restoring=False)[0]))

    @property
    def stiffness(self) -> float:
        """k_el = -E0 F_1(b)/h in N/m^2: the instantaneous stiffness of force control,
        k*(p) = k_el (1 - K*(p)) (:func:`pdlsym.quantities.elastic_stiffness`).  For a
        rotation the torsional stiffness per unit height, N m/m/rad (= N):
        4 pi mu b^2 b1^2/(b1^2 - b^2) in plane strain.  With ``outer="bone"``: the elastic
        stiffness of ligament and bone (springs in series, :class:`pdlsym.transfer.Coupled`), and
        k*(p) is not proportional to 1 - K*."""
        k = self._memo.get("stiffness")
        if k is None:
            k = self._memo["stiffness"] = float(self._transfer.stiffness(self._columns())[0])
        return k

    def complex_stiffness(self, omega: ArrayLike) -> np.ndarray:
        """k*(i omega), the quasi-static complex stiffness per unit root height (N/m^2; N for a
        rotation, per rad) under a harmonic root motion: storage ``.real``, loss ``.imag``
        (:mod:`pdlsym.frequency`).  The transfer of force control at p = i omega: with one
        kernel k_el (1 - K*(i omega)); with a compliant wall or separate shear and bulk kernels
        the coupled transfer's k*(p).

        Parameters
        ----------
        omega : array_like of float
            Angular frequencies, rad/s (> 0).

        Returns
        -------
        ndarray of complex
            The shape of ``omega``.

        Examples
        --------
        >>> from pdlsym import Model
        >>> k = Model.paper().complex_stiffness([1e-3, 1e3])
        >>> bool(abs(k[1]) > abs(k[0]) > 0)  # stiffer at high frequency
        True
        """
        w, pts = frequency.omega_points(omega)
        self._transfer.stiffness(self._columns())  # force control's checks (harmonic, sign)
        k = self._transfer.k_star(self._columns(), pts)[0, 0]
        return self._finite_complex("complex stiffness", k).reshape(w.shape)

    def complex_modulus(self, omega: ArrayLike, kind: str = "young") -> np.ndarray:
        """The material's complex modulus at angular frequencies omega (Pa): ``kind="young"``
        E*(i omega) = E0 (E*/E0)(i omega) (uniaxial stress; what a tension/compression DMA
        measures), ``"shear"`` G0 (1 - K_shear*(i omega)), G0 = E0/(2 (1 + nu)).  With one
        kernel both are the instantaneous modulus times 1 - K*(i omega).

        Parameters
        ----------
        omega : array_like of float
            Angular frequencies, rad/s (> 0).
        kind : {"young", "shear"}

        Returns
        -------
        ndarray of complex
            Pa, the shape of ``omega``.
        """
        if kind not in ("young", "shear"):
            raise ValueError(f"kind={kind!r} is invalid: need 'young' or 'shear'")
        w, pts = frequency.omega_points(omega)
        if kind == "shear":
            g = frequency.modulus_ratio((self.kernel,), pts)[0]
            out = self.E0 / (2.0 * (1.0 + self.nu)) * g
        else:
            out = (
                self.E0
                * frequency.modulus_ratio(
                    (self.kernel,), pts, solution=self._solution, nu=self.nu, bulk=self.bulk_kernel
                )[0]
            )
        return self._finite_complex("complex modulus", np.asarray(out)).reshape(w.shape)

    def _finite_complex(self, what: str, value: np.ndarray) -> np.ndarray:
        if not np.all(np.isfinite(value)):
            raise ValueError(f"{what} is not finite at these frequencies (model {self!r})")
        return np.asarray(value, dtype=complex)

    def root_displacement(
        self, t: ArrayLike, load: Load | Force, **inversion_options: Any
    ) -> np.ndarray:
        """Root displacement u0(t) in m (+x) at t [s]; theta(t) in rad for a rotation.

        For a displacement load its value; for a :class:`~pdlsym.forces.Force` the creep
        response u0 = L^-1[F*/(k_el (1 - K*))] (order-0 equilibrium of the massless root,
        :mod:`pdlsym.forces`; theta = L^-1[M*/(k_el (1 - K*))] for a rotation), inverted by
        the evaluation core.

        Parameters
        ----------
        t : array_like of float
            Times in s.
        load : Load or Force
            A root displacement (:class:`~pdlsym.loads.Step`, ``Ramp``, ``History``; m) or a
            :class:`~pdlsym.forces.Force` (N/m per unit root height; N m/m for a rotation).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray
            u0(t) in m (theta(t) in rad for a rotation), the shape of ``t``.
        """
        self._check_load(load)
        T = self._times(t)
        if not isinstance(load, Force):
            return np.asarray(load.value(T), dtype=float)
        opts = quantities.options(inversion_options)
        with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused
            u = self._transfer.root_displacement(self._columns(), load, T.ravel(), opts)
        u = u[0].reshape(T.shape)
        return self._finite("root displacement", u, load)

    def mobility(self, t: ArrayLike = 0.0, **inversion_options: Any) -> np.ndarray:
        """Tooth mobility u0(t)/F in m/N under a total force F applied at t = 0 and held,
        spread uniformly over the root height h (force per unit height F/h): the creep
        compliance J(t)/(h k_el); t = 0 gives the instantaneous mobility 1/(h k_el R(0+)).

        Parameters
        ----------
        t : array_like of float
            Times in s after the force was applied (default 0: t = 0+).
        **inversion_options
            Contour options of :func:`pdlsym.inversion.invert` (``N``, ``window``, ``delta``).

        Returns
        -------
        ndarray
            Mobility in m/N (1e6 x: um/N), the shape of ``t``; rad/(N m) for a rotation.

        Examples
        --------
        >>> from pdlsym import Model
        >>> m = Model.paper()
        >>> bool(m.mobility(3600.0) > m.mobility(0.0) > 0)  # the tooth creeps
        True
        """
        return self.root_displacement(t, Force(Step(1.0 / self.h)), **inversion_options)


#: the constructor's parameters, in order (what ``Model.replace`` accepts)
_INIT_FIELDS = tuple(f.name for f in dataclasses.fields(Model) if f.init)
# Model(...)'s signature is the dataclass's __init__, not __new__'s (*args, **kwargs)
_INIT_SIGNATURE = inspect.signature(Model.__init__)
Model.__signature__ = _INIT_SIGNATURE.replace(  # type: ignore[attr-defined]
    parameters=list(_INIT_SIGNATURE.parameters.values())[1:]
)
#: the built-in kernel types (a type check is cheaper than the ABC's isinstance)
_KERNELS = frozenset((Rabotnov, Prony, Elastic))
#: the built-in load types (likewise)
_LOADS = frozenset((Step, Ramp, History, Superposition, Force))
#: the numeric parameters, which :meth:`Model.replace` changes without re-binding the module
_NUMBERS = frozenset(("E0", "nu", "h", "b", "b1", "rho", "t0", "E_bone", "nu_bone", "b2"))
