"""``pdlsym fit``: fit a kernel to a measured curve (CSV) and print estimates with errors."""

from __future__ import annotations

import sys
import warnings
from typing import Any

from .. import published
from ..fit import INTERVALS, KERNELS, KINDS, LOSSES, fit_kernel
from ..measured import read_curve
from ..tooth3d import DEFAULT_THICKNESS
from . import jsonout
from .stress import HELP_LOAD, parse_load
from .tooth import add_model_options
from .units import parse_quantity
from .wall import add_wall_options, apply_wall, bulk_kernel, given

#: the tooth-creep options and their defaults (anything else is refused for other kinds)
_TOOTH_DEFAULTS = {
    "root": "paraboloid", "crest_radius": None, "height": None, "apex_radius": "0mm",
    "thickness_along": "normal", "apex_cutoff": None, "nodes": None, "force": "1N",
    "at": "crest", "depth": "crest", "model": "slices", "elements": DEFAULT_THICKNESS,
    "apex": "cut",
}  # fmt: skip
#: parameter -> quantity kind for --fix values with units
_FIX_UNITS = {"tau": "time", "E0": "pressure"}


def add_parser(sub) -> None:
    p = sub.add_parser("fit", help="fit a relaxation kernel to a measured curve (CSV)")
    p.add_argument("data", help="CSV with a header: time column, value column (units in header)")
    p.add_argument("--kind", default="relaxation", choices=KINDS, help="what the curve is")
    p.add_argument("--kernel", default="rabotnov", choices=KERNELS)
    p.add_argument("--terms", type=int, default=3, help="Prony terms (default 3)")
    p.add_argument(
        "--fix",
        default="",
        help="parameters held fixed, e.g. relaxed_ratio=0,tau=550s,E0=680kPa",
    )
    p.add_argument("--time-column", default=None)
    p.add_argument("--value-column", default=None)
    p.add_argument(
        "--time-unit",
        default=None,
        help="s, ms, min, h or d (default: from header, s); the frequency kinds: rad/s, Hz, kHz",
    )
    p.add_argument("--unit", default=None, help="value unit (default: from the header)")
    p.add_argument("--loss", default="linear", choices=LOSSES)
    p.add_argument("--interval", default="wald", choices=INTERVALS)
    p.add_argument("--level", type=float, default=0.95)
    p.add_argument("--starts", type=int, default=3)
    p.add_argument("--load", default=None, help=f"force-relaxation: {HELP_LOAD}")
    p.add_argument("--spec", default=None, help="force-relaxation: the model's spec")
    p.add_argument("--nu", default=None, help=f"force-relaxation: nu (default {published.NU:g})")
    p.add_argument("--b", default=None, help="force-relaxation: inner radius (e.g. 2.76mm)")
    p.add_argument("--thickness", default=None, help="force-relaxation: ligament thickness")
    add_wall_options(p, prefix="force-relaxation, tooth-creep: ")
    # tooth-creep: the tooth of `pdlsym tooth` (its root options) and the crown force
    t = "tooth-creep: "
    p.add_argument("--root", default="paraboloid", help=f"{t}paraboloid, cone, cylinder or a CSV")
    p.add_argument("--crest-radius", default=None, help=f"{t}root radius at the crest")
    p.add_argument("--height", default=None, help=f"{t}root length")
    p.add_argument("--apex-radius", default="0mm", help=f"{t}cone: radius at the apex")
    p.add_argument(
        "--thickness-along", default="normal", choices=("normal", "horizontal"),
        help=f"{t}--thickness along the root surface's normal (default) or horizontally",
    )  # fmt: skip
    p.add_argument("--apex-cutoff", default=None, help=f"{t}excluded length at the apex")
    p.add_argument("--nodes", type=int, default=None, help=f"{t}Gauss-Legendre nodes per panel")
    p.add_argument("--force", default="1N", help=f"{t}the crown force held from t = 0 (1N)")
    p.add_argument(
        "--at", default="crest",
        help=f"{t}the force's line of action: crest, cr or a depth (on the crown: --at=-2mm)",
    )  # fmt: skip
    p.add_argument(
        "--depth", default="crest", help=f"{t}where the displacement was measured (crest)"
    )
    add_model_options(p, prefix=t)
    p.add_argument("--plot", default=None, help="write data, fit and residuals to this image")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument(
        "--save",
        default=None,
        help="write the whole result as JSON (atomically), for `pdlsym prony --from`",
    )
    p.set_defaults(func=run)


def _fixed(text: str) -> dict[str, float]:
    out = {}
    for item in (s for s in text.split(",") if s.strip()):
        if "=" not in item:
            raise ValueError(f"fix={item!r} is invalid: need name=value, e.g. relaxed_ratio=0")
        k, v = (s.strip() for s in item.split("=", 1))
        base = k.rstrip("0123456789")
        out[k] = (
            parse_quantity(v, _FIX_UNITS[base], name=k)
            if base in _FIX_UNITS
            else parse_quantity(v, "length", name=k)  # a bare number (no unit allowed)
            if v and not v[-1].isalpha()
            else float("nan")
        )
        if out[k] != out[k]:
            raise ValueError(f"{k}={v!r} is invalid: need a number")
    return out


def _model(args):
    from ..model import Model

    m = Model(spec=args.spec)
    ch = {}
    if args.nu is not None:
        try:
            ch["nu"] = float(args.nu)
        except ValueError:
            raise ValueError(f"nu={args.nu!r} is invalid: need a number in (-1, 0.5)") from None
    b = parse_quantity(args.b, "length", name="b") if args.b else m.b
    th = (
        parse_quantity(args.thickness, "length", name="thickness") if args.thickness else m.b1 - m.b
    )
    ch.update(b=b, b1=b + th)
    return apply_wall(m, args, **ch)


def _tooth(args) -> dict[str, Any]:
    """tooth-creep: the tooth (`pdlsym tooth`'s root options, the model's nu, spec and wall),
    the crown force and the depth of the measured displacement, as fit_kernel's options."""
    import argparse

    from .. import published
    from ..tooth import DEFAULT_NODES, CrownForce
    from .tooth import build_root, build_tooth, depth

    geo = argparse.Namespace(**vars(args))
    for name, default in (
        ("thickness", f"{published.THICKNESS * 1e3:g}mm"),
        ("crest_radius", f"{published.CREST_RADIUS * 1e3:g}mm"),
        ("height", f"{published.ROOT_HEIGHT * 1e3:g}mm"),
    ):
        if getattr(geo, name) is None:
            setattr(geo, name, default)
    if args.b is not None:
        raise ValueError("--b is invalid for --kind tooth-creep: the root's shape sets b per slice")
    tooth = build_tooth(args, _model(args), build_root(geo), nodes=args.nodes or DEFAULT_NODES)
    F = parse_quantity(args.force, "force", name="force")
    force = CrownForce(F, at=depth(tooth, args.at))
    return {"tooth": tooth, "force": force, "depth": depth(tooth, args.depth)}


def run(args) -> int:
    from .paths import output_file

    if args.plot:
        output_file(args.plot, "--plot")  # before the fit runs
    if args.save:
        output_file(args.save, "--save")
    tooth_given = [
        f"--{k.replace('_', '-')}={getattr(args, k)}"
        for k, v in _TOOTH_DEFAULTS.items()
        if getattr(args, k) != v
    ]
    if tooth_given and args.kind != "tooth-creep":
        raise ValueError(
            f"{tooth_given[0]} is invalid for --kind {args.kind}: it is for --kind tooth-creep"
        )
    wall = given(args)
    if wall and args.kind not in ("force-relaxation", "tooth-creep"):
        raise ValueError(
            f"{wall[0]} is invalid for --kind {args.kind}: only --kind force-relaxation and "
            "tooth-creep fit through a model (whose socket wall it sets); a material curve "
            "has no wall"
        )
    curve = read_curve(
        args.data,
        args.kind,
        time_column=args.time_column,
        value_column=args.value_column,
        time_unit=args.time_unit,
        value_unit=args.unit,
    )
    # keyword arguments of fit_kernel: the model and load, then the fixed parameters
    opts: dict[str, Any] = {}
    if args.kind == "force-relaxation":
        model = _model(args)
        if args.load is None:
            raise ValueError(f"--load is required for --kind force-relaxation: {HELP_LOAD}")
        opts = {"model": model, "load": parse_load(args.load, model.h)}
    elif args.kind == "tooth-creep":
        opts = _tooth(args)
    elif bulk_kernel(args) is not None:  # a shear kernel's material curve: nu0 and the bulk
        opts = {"model": _model(args)}
    opts.update(_fixed(args.fix))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # listed in the output instead
        res = fit_kernel(
            curve.t,
            curve.y,
            args.kind,
            args.kernel,
            unit=curve.unit,
            terms=args.terms,
            loss=args.loss,
            interval=args.interval,
            level=args.level,
            starts=args.starts,
            **opts,
        )
    if args.plot:
        res.plot(args.plot)
    if args.save:
        res.save(args.save)
    if args.json:
        jsonout.dump(res.to_dict(), sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(res.summary() + "\n")
    return 0
