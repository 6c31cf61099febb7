"""A generated module bound by its manifest: the one place the runtime learns what a spec is.

Every generated module (``pdlsym_generated.<name>`` or a file written by ``pdlsym generate
--out``) publishes its manifest -- ``SPEC``, ``HARMONIC``, ``ORDERS``, ``PLANE``, ``BOUNDARY``,
``STRESS_COMPONENTS``, ``ANGULAR``, ``MOTION`` -- and the evaluators ``order0_fields``, ``fields`` and
``time_factors`` of the separated Laplace-domain solution (paper, (2.9), (2.12), (2.13))

    u1*(r, p) = sum_k eps^(k-1) T_k(p) W_k(r),   sigma*(r, p)/E0 = sum_k eps^(k-1) G_k(p) S_k(r),

with G_k = -f(p) T_k and f = -1 + K*(p).  :func:`bind` turns any of the accepted spec forms
into a :class:`Solution`; nothing in the runtime keeps its own table of harmonics, orders,
angular factors or stress components.

Accepted specs
--------------
* a built-in spec name (``"paper"``, ``"as_printed"``, ``"plane_stress"``, ``"harmonic2"``,
  ``"rotation"``);
* a generated module file (``*.py``), e.g. written by ``pdlsym generate --spec my.toml --out gen``;
* a spec TOML file (``*.toml``): generated on first use into the cache directory
  (:func:`cache_dir`; needs the ``pdlsym_derivation`` layer, i.e. SymPy and Jinja2), with
  progress on stderr, then loaded from the cache;
* an already imported module object with the manifest.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import sys
import time
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "Solution",
    "Superposition",
    "bind",
    "builtin",
    "cache_dir",
    "load_case_file",
    "select",
    "superpose",
]

#: names every generated module must define (the manifest and the evaluators used here)
REQUIRED = (
    "SPEC",
    "HARMONIC",
    "ORDERS",
    "PLANE",
    "BOUNDARY",
    "STRESS_COMPONENTS",
    "ANGULAR",
    "order0_fields",
    "fields",
    "time_factors",
)

_ANGULAR = {"cos": np.cos, "sin": np.sin}
#: the root's rigid motions a generated module can describe (manifest ``MOTION``)
MOTIONS = ("translation", "rotation")


@dataclass(frozen=True, eq=False)
class Solution:
    """The manifest and evaluators of one generated module.

    Attributes
    ----------
    module : module
        The generated module.
    name : str
        Spec name (``SPEC["name"]``).
    source : str
        How it was bound: the built-in name, or the resolved path of the file.
    harmonic, orders : int
        Angular harmonic n (u ~ cos n phi, v ~ sin n phi) and number of eps-terms.
    plane, boundary : str
        ``"strain"``/``"stress"`` and the boundary-condition mode of the spec.
    components : tuple of str
        Stress components in the order of the ``fields`` output (``rr, pp, rp, zz``).
    angular : dict
        Angular factor name (``"cos"``/``"sin"``) of ``u``, ``v`` and every stress component.
    motion : str
        ``"translation"`` (the root moves by u0(t) along x; harmonic 1) or ``"rotation"``
        (it turns by theta(t) about its axis; harmonic 0, unit fields per unit b theta).  A
        module generated before ``MOTION`` existed is a translation.
    outer : str
        The socket wall: ``"rigid"`` (the paper), or ``"bone"`` -- an elastic bone layer whose
        module's fields take beta = E0 (1 - K*) / E_bone (:mod:`pdlsym.bone`).
    """

    module: types.ModuleType
    name: str
    source: str
    harmonic: int
    orders: int
    plane: str
    boundary: str
    components: tuple[str, ...]
    angular: dict[str, str]
    motion: str = "translation"
    outer: str = "rigid"
    #: unit fields of recent small calls (:func:`_field_key`): W_k, S_k depend on (r, nu, b,
    #: b1) only, and a loop over times or kernels asks for the same ones again
    _fields_memo: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_module(cls, module: types.ModuleType, source: str = "") -> Solution:
        """The Solution of a generated module, read from its manifest.

        Parameters
        ----------
        module : module
            A generated module (its ``MANIFEST`` and evaluators).
        source : str
            Where it came from (spec name or file), for messages.

        Returns
        -------
        Solution

        Raises
        ------
        ValueError
            The module is not a generated module (no or an invalid manifest).
        """
        missing = [k for k in REQUIRED if not hasattr(module, k)]
        if missing:
            where = getattr(module, "__file__", None) or module.__name__
            raise ValueError(
                f"spec={where!r} is not a pdlsym generated module: missing {', '.join(missing)}"
            )
        comps = tuple(module.STRESS_COMPONENTS)
        ang = dict(module.ANGULAR)
        bad = [k for k in ("u", "v", *comps) if ang.get(k) not in _ANGULAR]
        if bad:
            raise ValueError(
                f"spec={source or module.__name__!r}: ANGULAR lacks a cos/sin factor for {bad}"
            )
        motion = str(getattr(module, "MOTION", "translation"))
        if motion not in MOTIONS:
            raise ValueError(
                f"spec={source or module.__name__!r}: MOTION={motion!r} is invalid: need one of "
                f"{', '.join(MOTIONS)}"
            )
        return cls(
            module=module,
            name=str(module.SPEC.get("name", module.__name__)),
            source=source or module.__name__,
            harmonic=int(module.HARMONIC),
            orders=int(module.ORDERS),
            plane=str(module.PLANE),
            boundary=str(module.BOUNDARY),
            components=comps,
            angular=ang,
            motion=motion,
            outer=str(getattr(module, "OUTER", "rigid")),
        )

    # ------------------------------------------------------------------ evaluators
    def angular_factor(self, key: str, phi: np.ndarray) -> np.ndarray:
        """cos(n phi) or sin(n phi), as the manifest says for ``key`` (u, v or a component).

        Parameters
        ----------
        key : str
            ``"u"``, ``"v"`` or a stress component (``"rr"``, ``"pp"``, ``"rp"``, ``"zz"``).
        phi : ndarray of float
            Polar angle, rad.

        Returns
        -------
        ndarray
            The factor, the shape of ``phi``.
        """
        return _ANGULAR[self.angular[key]](self.harmonic * phi)

    def unit_fields(self, r, nu, b, b1, orders: int | None = None):
        """Dimensionless unit fields (W, S) for orders ``1..orders``.

        ``r, b, b1`` are divided by the root height.  Returns ``W`` of shape
        ``(orders, 2, *shape)`` -- (u, v) per unit root displacement -- and ``S`` of shape
        ``(orders, len(components), *shape)`` -- stresses / E0.  Order 1 always comes from the
        generated ``order0_fields``, so adding orders never changes the order-1 term.

        Parameters
        ----------
        r, b, b1 : array_like of float
            Radius and the inner and outer radii, divided by the root height.
        nu : array_like of float
            Poisson's ratio.
        orders : int, optional
            Number of eps-orders (default: all of the module's).

        Returns
        -------
        W, S : ndarray
            As above.
        """
        if self.outer == "bone":  # its field depends on p (pdlsym.bone): no fields of r alone
            raise ValueError(
                f"spec={self.name!r} has outer='bone': its field depends on p through "
                "E0 (1 - K*)/E_bone and has no separated unit fields; evaluate it through "
                "pdlsym.Model (stress, displacement, reaction_force, root_displacement)"
            )
        k = self.orders if orders is None else orders
        key = _field_key(r, nu, b, b1, k)
        hit = self._fields_memo.get(key) if key is not None else None
        if hit is not None:
            return hit
        W1, S1 = (np.asarray(x) for x in self.module.order0_fields(r, nu, b, b1))
        if k == 1:
            W, S = W1[None], S1[None]
        else:
            W, S = (np.array(x[:k]) for x in self.module.fields(r, nu, b, b1))
            # order 1 always from order0_fields: the same values whatever the number of orders
            W[0], S[0] = W1, S1
        if key is not None:  # the memo hands out read-only arrays: callers never write
            W.flags.writeable = S.flags.writeable = False
            if len(self._fields_memo) >= _FIELDS_MEMO:  # the oldest; threads may race here
                self._fields_memo.pop(next(iter(self._fields_memo), None), None)
            self._fields_memo[key] = (W, S)
        return W, S

    def time_factors(self, p, f, U0hat, U0init) -> np.ndarray:
        """The generated T_k(p), shape ``(orders, *shape)`` (see the module docstring).

        Parameters
        ----------
        p : ndarray of complex
            Dimensionless Laplace variable (of tau = t/t0).
        f : ndarray of complex
            1 - K*(p) of the kernel at ``p`` (the paper's f*(p)).
        U0hat : ndarray of complex
            Transform of the dimensionless root displacement u0/h.
        U0init : ndarray
            Its initial value u0(0+)/h.

        Returns
        -------
        ndarray of complex, shape ``(orders, *p.shape)``
        """
        return np.asarray(self.module.time_factors(p, f, U0hat, U0init))

    def ref(self) -> str:
        """What :func:`bind` re-binds this module from in another process: the built-in spec
        name (also for the built-in module passed as a module object), else the module's file.

        Raises ``pickle.PicklingError`` (naming ``spec``) for a module without a file."""
        names = builtin()
        if self.source in names:
            return self.source
        if self.name in names and bind(self.name).module is self.module:
            return self.name
        for candidate in (self.source, getattr(self.module, "__file__", None)):
            if candidate and Path(candidate).suffix in (".py", ".toml"):
                if Path(candidate).is_file():
                    return str(candidate)
        import pickle

        raise pickle.PicklingError(
            f"spec={self.source!r} cannot be pickled: a generated module without a file is "
            "re-bound by spec name or file only; write it to a file and pass Model(spec=FILE)"
        )

    def __reduce__(self):
        # re-bound by name or file in the receiving process; the fields memo is not pickled
        return (bind, (self.ref(),))

    def __repr__(self) -> str:
        return (
            f"Solution({self.source!r}: harmonic={self.harmonic}, orders={self.orders}, "
            f"plane={self.plane!r}, boundary={self.boundary!r}, motion={self.motion!r})"
        )


# ---------------------------------------------------------------------- binding


#: unit-field calls memoised per Solution, and the largest one (values of r, nu, b, b1)
_FIELDS_MEMO, _FIELDS_MEMO_SIZE = 32, 4096


def _field_key(r, nu, b, b1, orders: int) -> tuple | None:
    """A key for the unit fields of these arguments (their bytes and shapes), or None when
    they are large (a parameter study: the generated module caches its own solves)."""
    if all(isinstance(a, float) or (type(a) is np.ndarray and a.ndim == 0) for a in (r, nu, b, b1)):
        return (orders, float(r), float(nu), float(b), float(b1))  # one point: its values
    arrs = [a if type(a) is np.ndarray else np.asarray(a, dtype=float) for a in (r, nu, b, b1)]
    if sum(a.size for a in arrs) > _FIELDS_MEMO_SIZE:
        return None
    return (orders, *((a.shape, a.dtype.str, a.tobytes()) for a in arrs))


def builtin() -> dict[str, str]:
    """Built-in spec name -> module name (the committed ``pdlsym_generated`` package)."""
    import pdlsym_generated

    return dict(pdlsym_generated.MODULES)


_BOUND: dict[Any, Solution] = {}


def cache_dir() -> Path:
    """Where spec TOML files are generated: ``$PDLSYM_CACHE_DIR``, else the user cache
    (``$XDG_CACHE_HOME/pdlsym`` or ``~/.cache/pdlsym``) -- never inside the installation."""
    env = os.environ.get("PDLSYM_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "pdlsym"


def _load_file(path: Path) -> types.ModuleType:
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    modname = f"pdlsym_generated._file_{path.stem}_{digest}"
    if modname in sys.modules:
        return sys.modules[modname]
    spec = importlib.util.spec_from_file_location(modname, path)
    if spec is None or spec.loader is None:
        raise ValueError(f"spec={str(path)!r} cannot be imported as a Python module")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:  # a broken file: say which, with the cause
        raise ValueError(f"spec={str(path)!r} failed to import: {exc}") from exc
    sys.modules[modname] = module
    return module


def _generate(path: Path) -> Path:
    """Generate the module of a spec TOML (once) and return the path to import.

    The module is the render cache's entry (``render/`` in :func:`cache_dir`), the one
    ``pdlsym generate`` reads and writes: the same spec is rendered once for both, and the
    entry is imported where it lies (its first line, the text's sha256, is a comment; it is
    verified before use).  Only where the render cache cannot be written is the text put
    into ``generated/`` beside it."""
    try:
        from pdlsym_derivation.spec import Spec
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ValueError(f"spec={str(path)!r}: generating a spec needs {exc}") from None
    return _generate_spec(Spec.from_file(path), path.name)


def _generate_spec(spec: Any, label: str) -> Path:
    """:func:`_generate` for a ``pdlsym_derivation.spec.Spec`` (``label`` for the progress)."""
    try:
        from pdlsym_derivation import codegen, rendercache
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ValueError(f"spec={label!r}: generating a spec needs {exc}") from None
    entry = rendercache.spec_entry(spec)
    if rendercache.read_entry(entry) is not None:
        return entry
    t0 = time.perf_counter()
    print(
        f"pdlsym: generating spec {label} (harmonic={spec.harmonic}, orders={spec.orders}, "
        f"plane={spec.plane}, boundary={spec.boundary}) into {entry.parent} ...",
        file=sys.stderr,
        flush=True,
    )
    text = codegen.render_spec(spec)  # stores the entry (verified) unless the cache is unwritable
    target = entry
    if rendercache.read_entry(entry) != text:  # pragma: no cover - an unwritable render cache
        target = cache_dir() / "generated" / f"{spec.name}-{entry.stem.rsplit('-', 1)[1][:16]}.py"
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, target)  # atomic: a concurrent reader never sees half a module
    print(f"pdlsym: generated {target.name} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return target


def bind(spec: Any) -> Solution:
    """The :class:`Solution` of a spec name, module file, spec TOML file or module object.

    Raises
    ------
    ValueError
        Unknown name, missing file, a file that is not a generated module, or a spec TOML
        that cannot be generated (the message names ``spec`` and its value).

    Parameters
    ----------
    spec : str, path or module
        ``"paper"``, ``"as_printed"``, ``"plane_stress"``, ``"harmonic2"``, a generated ``.py``
        file, a spec ``.toml`` (generated on first use into the user cache) or a module.

    Returns
    -------
    Solution

    Examples
    --------
    >>> from pdlsym.solution import bind
    >>> s = bind("paper")
    >>> s.harmonic, s.plane, s.boundary
    (1, 'strain', 'rigid')
    """
    if isinstance(spec, Solution):
        return spec
    if isinstance(spec, types.ModuleType):
        return Solution.from_module(spec)
    if not isinstance(spec, str | os.PathLike):
        raise ValueError(
            f"spec={spec!r} is invalid: need a built-in spec name ({', '.join(builtin())}), "
            "a generated module file (.py), a spec file (.toml) or a module"
        )
    text = os.fspath(spec)
    names = builtin()
    if text in names:
        if text not in _BOUND:
            _BOUND[text] = Solution.from_module(importlib.import_module(names[text]), text)
        return _BOUND[text]
    path = Path(text).expanduser()
    if path.suffix not in (".py", ".toml"):
        raise ValueError(
            f"spec={text!r} is invalid: need a built-in spec name ({', '.join(names)}), "
            "a generated module file (.py) or a spec file (.toml)"
        )
    if not path.is_file():
        raise ValueError(f"spec={text!r} is invalid: no such file")
    path = path.resolve()
    stamp = (str(path), path.stat().st_mtime_ns)
    if stamp not in _BOUND:
        if path.suffix == ".toml":
            try:
                module_path = _generate(path)
            except ValueError as exc:
                msg = str(exc)
                raise ValueError(
                    msg if msg.startswith("spec=") else f"spec={text!r}: {msg}"
                ) from None
        else:
            module_path = path
        _BOUND[stamp] = Solution.from_module(_load_file(module_path), str(path))
    return _BOUND[stamp]


def select(
    plane: str,
    boundary: str,
    harmonic: int = 1,
    motion: str = "translation",
    outer: str = "rigid",
) -> str:
    """The built-in spec with this plane, boundary, harmonic, motion and outer wall (read from
    the manifests).

    Parameters
    ----------
    plane : {"strain", "stress"}
    boundary : {"rigid", "as-printed"}
    harmonic : int
        The harmonic n (0 for a rotation).
    motion : {"translation", "rotation"}
    outer : {"rigid", "bone"}

    Returns
    -------
    str
        The spec name.

    Raises
    ------
    ValueError
        No built-in spec has this combination.
    """
    found = []
    want = (plane, boundary, harmonic, motion, outer)
    for name in sorted(builtin()):
        s = bind(name)
        found.append((s.plane, s.boundary, s.harmonic, s.motion, s.outer))
        if found[-1] == want:
            return name
    avail = ", ".join(
        f"plane={p!r} boundary={b!r}"
        for p, b, h, m, o in sorted(set(found))
        if (h, m, o) == (harmonic, motion, outer)
    )
    wall = "" if outer == "rigid" else f" and outer={outer!r}"
    raise ValueError(
        f"plane={plane!r} with boundary={boundary!r}{wall} has no built-in generated module "
        f"(harmonic {harmonic}, motion {motion!r}); available: {avail or 'none'}; generate one "
        "with `pdlsym generate --spec`"
    )


@dataclass(frozen=True)
class Superposition:
    """Load cases superposed: one :class:`~pdlsym.Model` per case, each bound to its own
    generated module, the results summed (the model is linear; :func:`superpose`).

    A load is the common history: case i sees ``load * scale_i`` as its root-surface
    displacement (a translation's u0 in m; a rotation's b theta, i.e. theta = load *
    scale_i / b in rad).

    Attributes
    ----------
    names : tuple of str
        The cases' names (the ``name`` of each ``[[case]]``).
    scales : tuple of float
        Each case's root-surface displacement per unit load.
    models : tuple of Model
        The cases' models (same constants and kernel).
    """

    names: tuple[str, ...]
    scales: tuple[float, ...]
    models: tuple[Any, ...]

    def case_load(self, i: int, load: Any) -> Any:
        """The load of case ``i``: ``load * scale`` (a rotation's: divided by b, in rad).

        Parameters
        ----------
        i : int
            The case's index in :attr:`models`.
        load : Load
            The common root displacement history (Step, Ramp, History; m).
        """
        from .loads import Load

        if not isinstance(load, Load):
            raise ValueError(
                f"load={load!r} is invalid: need a root displacement (Step, Ramp, History, m); "
                "superposed cases take one displacement history"
            )
        m = self.models[i]
        return load * (self.scales[i] / m.b if m.motion == "rotation" else self.scales[i])

    def stress(self, r: Any, phi: Any, t: Any, load: Any, **inversion_options: Any) -> Any:
        """The sum of the cases' :meth:`Model.stress` (a :class:`~pdlsym.model.StressField`).

        Parameters
        ----------
        r, phi, t : array_like of float
            Radius (m), polar angle (rad) and time (s), broadcast as in :meth:`Model.stress`.
        load : Load
            The common root displacement history (m), scaled per case (:meth:`case_load`).
        **inversion_options
            Passed to each case's :meth:`Model.stress` (the Laplace inversion's options).
        """
        from .model import StressField

        parts = [
            m.stress(r, phi, t, self.case_load(i, load), **inversion_options)
            for i, m in enumerate(self.models)
        ]
        comps = {k: _sum([getattr(p_, k) for p_ in parts]) for k in ("rr", "pp", "rp", "zz")}
        return StressField(**comps, r=parts[0].r, phi=parts[0].phi, t=parts[0].t)

    def displacement(self, r: Any, phi: Any, t: Any, load: Any, **inversion_options: Any) -> Any:
        """The sum of the cases' :meth:`Model.displacement` (a
        :class:`~pdlsym.model.DisplacementField`).

        Parameters
        ----------
        r, phi, t : array_like of float
            Radius (m), polar angle (rad) and time (s), broadcast as in :meth:`Model.displacement`.
        load : Load
            The common root displacement history (m), scaled per case (:meth:`case_load`).
        **inversion_options
            Passed to each case's :meth:`Model.displacement` (the Laplace inversion's options).
        """
        from .model import DisplacementField

        parts = [
            m.displacement(r, phi, t, self.case_load(i, load), **inversion_options)
            for i, m in enumerate(self.models)
        ]
        return DisplacementField(
            ur=_sum([p_.ur for p_ in parts]),
            uphi=_sum([p_.uphi for p_ in parts]),
            r=parts[0].r,
            phi=parts[0].phi,
            t=parts[0].t,
        )

    def reaction_force(self, t: Any, load: Any, **inversion_options: Any) -> np.ndarray:
        """x-force per unit root height (N/m) on the root: the sum over the first-harmonic
        translations (:meth:`Model.reaction_force`); the other cases' tractions have no net
        force (their angular integral vanishes).

        Parameters
        ----------
        t : array_like of float
            Times in s, ``>= 0``.
        load : Load
            The common root displacement history (m), scaled per case (:meth:`case_load`).
        **inversion_options
            Passed to each case's model (the Laplace inversion's options).
        """
        return self._resultant("reaction_force", t, load, inversion_options)

    def reaction_moment(self, t: Any, load: Any, **inversion_options: Any) -> np.ndarray:
        """Moment about the root's axis per unit root height (N m/m): the sum over the
        rotations (:meth:`Model.reaction_moment`); a translation's shear sin(n phi) has none.

        Parameters
        ----------
        t : array_like of float
            Times in s, ``>= 0``.
        load : Load
            The common root displacement history (m), scaled per case (:meth:`case_load`).
        **inversion_options
            Passed to each case's model (the Laplace inversion's options).
        """
        return self._resultant("reaction_moment", t, load, inversion_options)

    def _resultant(self, what: str, t: Any, load: Any, options: dict) -> np.ndarray:
        # the cases with a resultant: first-harmonic translations (force), rotations (moment)
        def carries(m: Any) -> bool:
            if what == "reaction_force":
                return m.motion == "translation" and m.harmonic == 1
            return m.motion == "rotation"

        total = np.zeros(np.shape(t))
        for i, m in enumerate(self.models):
            if carries(m):
                total = total + getattr(m, what)(t, self.case_load(i, load), **options)
        return total


def _sum(arrays: list) -> np.ndarray:
    out = np.broadcast_arrays(*arrays)
    return np.sum(out, axis=0)


def load_case_file(spec: Any) -> Path | None:
    """The path of ``spec`` if it is a load-case file (a ``.toml`` with ``[[case]]`` tables),
    else None: :class:`~pdlsym.Model` superposes such a file's cases (:func:`superpose`).

    Parameters
    ----------
    spec : object
        A ``Model(spec=...)`` value; only an existing ``.toml`` file is read.
    """
    if not isinstance(spec, str | os.PathLike) or os.fspath(spec) in builtin():
        return None
    path = Path(os.fspath(spec)).expanduser()
    if path.suffix != ".toml" or not path.is_file():
        return None
    import tomllib

    try:
        data = tomllib.loads(path.read_text())
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return None  # bind() reports the unreadable file by name
    return path if "case" in data else None


def superpose(spec: str | os.PathLike, **model_options: Any) -> Superposition:
    """The load cases of a spec file (``[[case]]`` tables,
    ``pdlsym_derivation.spec.load_cases``; docs/model_edits.md), each generated on first use
    into the render cache like a spec TOML (:func:`bind`), as a :class:`Superposition` of
    :class:`~pdlsym.Model` (``model_options``: E0, nu, h, b, b1, rho, t0, kernel, ...).
    ``Model(spec=file, **model_options)`` returns the same.

    Parameters
    ----------
    spec : str or path
        The load-case file (TOML with ``[[case]]`` tables).
    **model_options
        The :class:`~pdlsym.Model` parameters every case's model takes (not ``spec`` and the
        keys a module fixes: plane, boundary, motion, outer).

    Returns
    -------
    Superposition

    Raises
    ------
    ValueError
        A file that is not a load-case file, a bad case (the message names
        ``case[i].key``), a case that cannot be generated, or a bad model option.
    """
    from .model import Model

    try:
        from pdlsym_derivation.spec import SpecError, load_cases
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ValueError(f"spec={os.fspath(spec)!r}: load cases need {exc}") from None
    try:
        cases = load_cases(Path(spec).expanduser())
    except SpecError as exc:
        raise ValueError(str(exc)) from None
    from pdlsym_derivation.spec import builtin_specs

    # a case that is a built-in spec but for its name binds the committed module
    committed = {repr(s_.as_dict() | {"name": ""}): s_.name for s_ in builtin_specs()}
    models = []
    for case in cases:
        name = committed.get(repr(case.spec.as_dict() | {"name": ""}))
        if name is None:
            name = str(_generate_spec(case.spec, f"{Path(spec).name}: {case.spec.name}"))
        models.append(Model(spec=name, **model_options))
    return Superposition(
        tuple(c.spec.name.removeprefix(f"{Path(spec).stem}_") for c in cases),
        tuple(c.scale for c in cases),
        tuple(models),
    )
