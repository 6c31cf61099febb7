"""The model spec: the few choices a user edits to get a different model.

A spec is a frozen dataclass, loadable from a small TOML file::

    harmonic = 1            # angular harmonic n of u = u1 cos(n phi), v = v1 sin(n phi)
    orders = 2              # number of terms of the eps-expansion (2.9)
    plane = "strain"        # "strain" (the paper) or "stress"
    boundary = "rigid"      # "rigid" translation of the root, or "as-printed" (2.14)
    motion = "translation"  # the root's rigid motion: "translation" (x) or "rotation" (axis)
    outer = "rigid"         # socket wall: "rigid" (the paper) or "bone", an elastic layer
                            # b1 <= r <= b2 bonded to the ligament and clamped at b2

``motion = "rotation"`` is the root turning about its long axis by theta(t): harmonic 0
(torsion), u_r = 0, u_phi(b) = b theta, u = 0 at b1.  It implies ``harmonic = 0`` (the key may
be omitted; any other harmonic is an error), and harmonic 0 needs the rotation (a translation is
the first harmonic).  The "as-printed" boundary conditions are the translation's (2.14).
``outer = "bone"`` needs orders = 1 and harmonic = 1 (see :class:`Spec`).

Boundary conditions can also be written as data, two per surface (docs/model_edits.md)::

    [boundary.inner]    # r = b, the root
    u_r = 1             # u_r, u_phi per unit load; t_rr, t_rphi per unit E0 H[u0]/h
    u_phi = -1
    [boundary.outer]    # r = b1: a sliding interface
    u_r = 0
    t_rphi = 0

``Spec.boundary`` then holds their canonical text (:func:`canonical`); the named sets are the
same data (:func:`pdlsym_derivation.boundary.conditions`).  A wrong count, two conditions of
one direction, an unknown surface or quantity, or a value that is not a finite number raise
:class:`BoundaryError` naming ``boundary.<surface>.<quantity>``.
Unknown keys and bad values raise :class:`SpecError` naming the key.
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, fields
from math import inf
from pathlib import Path

PLANES = ("strain", "stress")
BOUNDARIES = ("rigid", "as-printed")
MOTIONS = ("translation", "rotation")
#: the socket walls (one code-generation family each, :mod:`.families`), with the keys a wall
#: fixes and why: the bone's inertia eps-terms of (2.11) would need both layers with a
#: p-dependent interface (the bone's modulus is not scaled by f(p)), which is not derived
OUTER_LIMITS: dict[str, tuple[dict[str, int], str]] = {
    "rigid": ({}, ""),
    "bone": (
        {"orders": 1, "harmonic": 1},
        "the quasi-static translation; the inertia eps-terms of a two-layer wall, whose bone "
        "modulus is not scaled by f(p), are not derived",
    ),
}
OUTERS = tuple(OUTER_LIMITS)
SPEC_DIR = Path(__file__).parent / "specs"


class SpecError(ValueError):
    """A spec file or value that cannot be used; the message names the key."""


SURFACES = ("inner", "outer")
#: the quantities a condition prescribes, by direction (radial, tangential)
QUANTITIES = {"u_r": 0, "t_rr": 0, "u_phi": 1, "t_rphi": 1}
DISPLACEMENTS = ("u_r", "u_phi")

#: one condition: (surface, quantity, value per unit load)
Condition = tuple[str, str, float]


class BoundaryError(SpecError):
    """Boundary conditions that do not define one solution; the message names them."""


def _value_text(v: float) -> str:
    return repr(int(v)) if float(v).is_integer() else repr(float(v))


def canonical(conds) -> str:
    """The canonical text of a condition set (the spec's ``boundary`` for data)."""
    parts = []
    for surface in SURFACES:
        mine = [c for c in conds if c[0] == surface]
        inner = ", ".join(f"{q} = {_value_text(v)}" for _, q, v in mine)
        parts.append(f"{surface}: {inner}")
    return "; ".join(parts)


def check(conds, where: str = "boundary") -> tuple[Condition, ...]:
    """``conds`` in canonical order (inner radial, inner tangential, outer radial, outer
    tangential), or a :class:`BoundaryError` naming the offending surface or quantity."""
    out = []
    for surface in SURFACES:
        mine = [c for c in conds if c[0] == surface]
        names = [q for _, q, _ in mine]
        if len(mine) != 2:
            raise BoundaryError(
                f"{where}.{surface} has {len(mine)} condition(s) ({', '.join(names) or 'none'}): "
                "need exactly 2, one radial (u_r or t_rr) and one tangential (u_phi or t_rphi)"
            )
        for q in names:
            if q not in QUANTITIES:
                raise BoundaryError(
                    f"{where}.{surface}.{q} is invalid: need one of {', '.join(QUANTITIES)}"
                )
        dirs = sorted(mine, key=lambda c: QUANTITIES[c[1]])
        if QUANTITIES[dirs[0][1]] == QUANTITIES[dirs[1][1]]:
            kind = "radial" if QUANTITIES[dirs[0][1]] == 0 else "tangential"
            raise BoundaryError(
                f"{where}.{surface} prescribes {names[0]} and {names[1]}, both {kind}: need one "
                "radial (u_r or t_rr) and one tangential (u_phi or t_rphi) condition"
            )
        for _, q, v in dirs:
            if isinstance(v, bool) or not isinstance(v, int | float) or v != v or abs(v) == inf:
                raise BoundaryError(f"{where}.{surface}.{q}={v!r} is invalid: need a finite number")
        out += [(surface, q, v) for _, q, v in dirs]
    return tuple(out)


def parse(text: str, where: str = "boundary") -> tuple[Condition, ...]:
    """The conditions of a canonical text ("inner: u_r = 1, u_phi = -1; outer: ...")."""
    conds = []
    for part in text.split(";"):
        surface, sep, rest = part.partition(":")
        surface = surface.strip()
        if not sep or surface not in SURFACES:
            raise BoundaryError(
                f"{where}={text!r} is invalid: need 'rigid', 'as-printed' or conditions "
                "'inner: u_r = 1, u_phi = -1; outer: u_r = 0, u_phi = 0'"
            )
        for item in rest.split(","):
            q, eq, v = item.partition("=")
            try:
                value = float(v)
            except ValueError:
                raise BoundaryError(
                    f"{where}.{surface}: {item.strip()!r} is invalid: need QUANTITY = NUMBER"
                ) from None
            if not eq:
                raise BoundaryError(f"{where}.{surface}: {item.strip()!r} is invalid: need '='")
            conds.append((surface, q.strip(), int(value) if value.is_integer() else value))
    return check(conds, where)


def _from_tables(tables: dict) -> tuple[Condition, ...]:
    """The conditions of ``{"inner": {"u_r": 1, ...}, "outer": {...}}``, checked."""
    for surface, table in tables.items():
        if surface not in SURFACES:
            raise BoundaryError(
                f"boundary.{surface} is invalid: need the tables boundary.inner (r = b) and "
                "boundary.outer (r = b1)"
            )
        if not isinstance(table, dict):
            raise BoundaryError(
                f"boundary.{surface}={table!r} is invalid: need a table such as "
                "{ u_r = 0, t_rphi = 0 }"
            )
    conds = [(s_, q, v) for s_, table in tables.items() for q, v in table.items()]
    return check(conds)


@dataclass(frozen=True)
class Spec:
    """What the derivation derives.  The defaults are the paper's model."""

    name: str = "paper"
    #: None: 1 for a translation, 0 for a rotation (resolved in __post_init__)
    harmonic: int | None = None
    orders: int = 2
    plane: str = "strain"
    boundary: str = "rigid"
    motion: str = "translation"
    outer: str = "rigid"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise SpecError(f"name={self.name!r} is invalid: need a Python identifier")
        if self.motion not in MOTIONS:
            raise SpecError(f"motion={self.motion!r} is invalid: need one of {', '.join(MOTIONS)}")
        rotation = self.motion == "rotation"
        if self.harmonic is None:
            object.__setattr__(self, "harmonic", 0 if rotation else 1)
        if rotation and self.harmonic != 0:
            raise SpecError(
                f"harmonic={self.harmonic!r} conflicts with motion='rotation': a rotation about "
                "the root's axis is the harmonic 0 (torsion); omit harmonic or set it to 0"
            )
        if isinstance(self.boundary, dict):  # the TOML tables [boundary.inner], [boundary.outer]
            object.__setattr__(self, "boundary", canonical(_from_tables(self.boundary)))
        elif not isinstance(self.boundary, str):
            raise SpecError(
                f"boundary={self.boundary!r} is invalid: need one of {', '.join(BOUNDARIES)} or "
                "the tables [boundary.inner] and [boundary.outer]"
            )
        elif self.boundary not in BOUNDARIES:  # a condition text: checked, canonical
            object.__setattr__(self, "boundary", canonical(parse(self.boundary)))
        if self.is_data and self.outer != "rigid":
            raise SpecError(
                f"boundary={self.boundary!r} conflicts with outer={self.outer!r}: the bone "
                "layer's interface conditions are its own; boundary data need the rigid wall"
            )
        if rotation and not self.is_data and self.boundary != "rigid":
            raise SpecError(
                f"boundary={self.boundary!r} conflicts with motion='rotation': the as-printed "
                'conditions (2.14) are the translation\'s; need boundary = "rigid"'
            )
        if not rotation and self.harmonic == 0:
            raise SpecError(
                "harmonic=0 needs motion='rotation': the rigid translation is the first "
                "harmonic, and harmonic 0 is the torsion of a root turning about its axis"
            )
        for key, lo, hi in (("harmonic", 0 if rotation else 1, 8), ("orders", 1, 6)):
            val = getattr(self, key)
            if isinstance(val, bool) or not isinstance(val, int) or not lo <= val <= hi:
                raise SpecError(
                    f"{key}={val!r} is out of range: need an integer {lo} <= {key} <= {hi}"
                )
        if self.plane not in PLANES:
            raise SpecError(f"plane={self.plane!r} is invalid: need one of {', '.join(PLANES)}")
        if self.outer not in OUTERS:
            raise SpecError(f"outer={self.outer!r} is invalid: need one of {', '.join(OUTERS)}")
        fixed, why = OUTER_LIMITS[self.outer]
        for key, need in fixed.items():
            if getattr(self, key) != need:
                raise SpecError(
                    f"{key}={getattr(self, key)!r} is out of range for outer={self.outer!r}: "
                    f"need {key} = {need} ({why})"
                )

    @property
    def is_data(self) -> bool:
        """Boundary conditions written as data (not a named set "rigid", "as-printed")."""
        return self.boundary not in BOUNDARIES

    def as_dict(self) -> dict:
        """The spec's keys; ``motion`` and ``outer`` only when they are not the defaults (a
        translation, the paper's rigid wall), so the specs, fingerprints and cache keys written
        before these keys existed stay valid."""
        d = asdict(self)
        for key, default in (("motion", "translation"), ("outer", "rigid")):
            if d[key] == default:
                del d[key]
        return d

    def __repr__(self) -> str:
        # the dataclass repr without default keys: the rigid-wall modules' inputs hash (which
        # reads the spec's repr) stays what it was before the keys existed
        return f"Spec({', '.join(f'{k}={v!r}' for k, v in self.as_dict().items())})"

    def to_toml(self) -> str:
        lines, tables = [], []
        for k, v in self.as_dict().items():
            if k == "boundary" and self.is_data:
                for surface in SURFACES:
                    tables.append(f"\n[boundary.{surface}]")
                    tables += [f"{q} = {_value_text(x)}" for s_, q, x in parse(v) if s_ == surface]
                continue
            lines.append(f"{k} = {v!r}" if isinstance(v, int) else f'{k} = "{v}"')
        return "\n".join(lines + tables) + "\n"

    @classmethod
    def from_dict(cls, data: dict, *, source: str = "spec") -> Spec:
        known = {f.name for f in fields(cls)}
        for key in data:
            if key not in known:
                raise SpecError(
                    f"{source}: unknown key {key!r}; valid keys: {', '.join(sorted(known))}"
                )
        try:
            return cls(**data)
        except SpecError as exc:
            raise SpecError(f"{source}: {exc}") from None

    @classmethod
    def from_file(cls, path: str | Path) -> Spec:
        path = Path(path)
        data = _read(path)
        if "case" in data:
            raise SpecError(
                f"{path}: holds load cases ([[case]] tables), not one spec: each case is a "
                "spec of its own (load_cases; pdlsym.Model(spec=this file) superposes them)"
            )
        data.setdefault("name", path.stem)
        return cls.from_dict(data, source=str(path))


def _read(path: Path) -> dict:
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise SpecError(f"spec file {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise SpecError(f"spec file {str(path)!r} is a directory: need a TOML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"spec file {str(path)!r} cannot be read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path}: not valid TOML: {exc}") from None


@dataclass(frozen=True)
class LoadCase:
    """One case of a load-case file: its spec and its share of the common load."""

    spec: Spec
    #: the case's root-surface displacement per unit load: u0 = scale x load for a
    #: translation, b theta = scale x load for a rotation
    scale: float


#: most cases in one file (each is generated as a module of its own)
MAX_CASES = 8


def load_cases(path: str | Path) -> tuple[LoadCase, ...]:
    """The cases of a load-case file: ``[[case]]`` tables, each a spec (its keys, plus
    ``name`` and ``scale``), superposed at run time (linear elasticity)::

        [[case]]            # the root translated by u0(t) along x
        name = "translation"
        harmonic = 1
        [[case]]            # and turned by theta(t) = u0(t)/b about its axis at once
        name = "rotation"
        motion = "rotation"
        scale = 1.0         # b theta per unit load

    Each case is generated by the one pipeline as the spec ``<file stem>_<name>``.  The cases
    share the plane and the wall (one body); each has its own harmonic, orders, boundary and
    motion.  Refused by name (:class:`SpecError`): no cases, more than :data:`MAX_CASES`, a
    key beside ``case``, a case that is not a table, a repeated name, a scale that is not a
    finite nonzero number, cases of different planes or walls, and every error of the case's
    spec (``case[i]: ...``)."""
    path = Path(path)
    data = _read(path)
    where = str(path)
    cases = data.get("case")
    extra = sorted(set(data) - {"case"})
    if extra:
        raise SpecError(
            f"{where}: key {extra[0]!r} beside the load cases is invalid: every key belongs "
            "in a [[case]] table"
        )
    if not isinstance(cases, list) or not cases:
        raise SpecError(f"{where}: case={cases!r} is invalid: need [[case]] tables")
    if len(cases) > MAX_CASES:
        raise SpecError(
            f"{where}: {len(cases)} cases are out of range: need 1 <= cases <= {MAX_CASES}"
        )
    out: list[LoadCase] = []
    for i, case in enumerate(cases):
        src = f"{where}: case[{i}]"
        if not isinstance(case, dict):
            raise SpecError(f"{src}={case!r} is invalid: need a table of spec keys")
        case = dict(case)
        scale = case.pop("scale", 1.0)
        if (
            isinstance(scale, bool)
            or not isinstance(scale, int | float)
            or not (scale == scale and abs(scale) != inf and scale != 0)
        ):
            raise SpecError(f"{src}.scale={scale!r} is invalid: need a finite nonzero number")
        label = case.pop("name", f"case{i + 1}")
        if not isinstance(label, str) or not label.isidentifier():
            raise SpecError(f"{src}.name={label!r} is invalid: need an identifier")
        if any(c.spec.name == f"{path.stem}_{label}" for c in out):
            raise SpecError(f"{src}.name={label!r} is invalid: the name of an earlier case")
        spec = Spec.from_dict(case | {"name": f"{path.stem}_{label}"}, source=src)
        for key in ("plane", "outer"):
            if out and getattr(spec, key) != getattr(out[0].spec, key):
                raise SpecError(
                    f"{src}.{key}={getattr(spec, key)!r} is invalid: the cases superpose in one "
                    f"body, need {key} = {getattr(out[0].spec, key)!r} as in case[0]"
                )
        out.append(LoadCase(spec, float(scale)))
    return tuple(out)


def builtin_specs() -> list[Spec]:
    """The specs whose generated code is committed: the paper's and the model edits."""
    return [Spec.from_file(p) for p in sorted(SPEC_DIR.glob("*.toml"))]
