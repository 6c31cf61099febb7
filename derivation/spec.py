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
Unknown keys and bad values raise :class:`SpecError` naming the key.
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, fields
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
        if rotation and self.boundary != "rigid":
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
        if self.boundary not in BOUNDARIES:
            raise SpecError(
                f"boundary={self.boundary!r} is invalid: need one of {', '.join(BOUNDARIES)}"
            )
        if self.outer not in OUTERS:
            raise SpecError(f"outer={self.outer!r} is invalid: need one of {', '.join(OUTERS)}")
        fixed, why = OUTER_LIMITS[self.outer]
        for key, need in fixed.items():
            if getattr(self, key) != need:
                raise SpecError(
                    f"{key}={getattr(self, key)!r} is out of range for outer={self.outer!r}: "
                    f"need {key} = {need} ({why})"
                )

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
        lines = []
        for k, v in self.as_dict().items():
            lines.append(f"{k} = {v!r}" if isinstance(v, int) else f'{k} = "{v}"')
        return "\n".join(lines) + "\n"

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
        try:
            data = tomllib.loads(path.read_text())
        except FileNotFoundError:
            raise SpecError(f"spec file {str(path)!r} does not exist") from None
        except IsADirectoryError:
            raise SpecError(f"spec file {str(path)!r} is a directory: need a TOML file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise SpecError(f"spec file {str(path)!r} cannot be read: {exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise SpecError(f"{path}: not valid TOML: {exc}") from None
        data.setdefault("name", path.stem)
        return cls.from_dict(data, source=str(path))


def builtin_specs() -> list[Spec]:
    """The specs whose generated code is committed: the paper's and the model edits."""
    return [Spec.from_file(p) for p in sorted(SPEC_DIR.glob("*.toml"))]
