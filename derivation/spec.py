"""The model spec: the few choices a user edits to get a different model.

A spec is a frozen dataclass, loadable from a small TOML file::

    harmonic = 1            # angular harmonic n of u = u1 cos(n phi), v = v1 sin(n phi)
    orders = 2              # number of terms of the eps-expansion (2.9)
    plane = "strain"        # "strain" (the paper) or "stress"
    boundary = "rigid"      # "rigid" translation of the root, or "as-printed" (2.14)
    outer = "rigid"         # socket wall: "rigid" (the paper) or "bone", an elastic layer
                            # b1 <= r <= b2 bonded to the ligament and clamped at b2

``outer = "bone"`` needs orders = 1 (see :class:`Spec`).  Unknown keys and bad values raise :class:`SpecError` naming the key.
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, fields
from pathlib import Path

PLANES = ("strain", "stress")
BOUNDARIES = ("rigid", "as-printed")
OUTERS = ("rigid", "bone")
SPEC_DIR = Path(__file__).parent / "specs"


class SpecError(ValueError):
    """A spec file or value that cannot be used; the message names the key."""


@dataclass(frozen=True)
class Spec:
    """What the derivation derives.  The defaults are the paper's model."""

    name: str = "paper"
    harmonic: int = 1
    orders: int = 2
    plane: str = "strain"
    boundary: str = "rigid"
    outer: str = "rigid"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise SpecError(f"name={self.name!r} is invalid: need a Python identifier")
        for key, lo, hi in (("harmonic", 1, 8), ("orders", 1, 4)):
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
        if self.outer == "bone" and (self.orders != 1 or self.harmonic != 1):
            # the eps-terms of (2.11) would need the inertia of both layers with a p-dependent
            # interface (the bone's modulus is not scaled by f(p)): not derived
            bad = "orders" if self.orders != 1 else "harmonic"
            raise SpecError(
                f"{bad}={getattr(self, bad)!r} is out of range for outer='bone': need "
                f"{bad} = 1 (the quasi-static translation; the inertia eps-terms of a two-layer "
                "wall, whose bone modulus is not scaled by f(p), are not derived)"
            )

    def as_dict(self) -> dict:
        """The spec's keys; ``outer`` only when it is not the paper's rigid wall (so that the
        rigid-wall modules, which print this dict, do not change)."""
        d = asdict(self)
        if d["outer"] == "rigid":
            del d["outer"]
        return d

    def __repr__(self) -> str:
        # the dataclass repr without a default ``outer``: the rigid-wall modules' inputs hash
        # (which reads the spec's repr) stays what it was before the key existed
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
