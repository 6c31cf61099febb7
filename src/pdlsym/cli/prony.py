"""``pdlsym prony``: a Prony series of a Rabotnov kernel for FEBio, Abaqus or CSV."""

from __future__ import annotations

import sys

from .. import published
from ..kernels import Rabotnov
from ..prony_export import FORMATS, prony
from .units import parse_quantity


def add_parser(sub) -> None:
    p = sub.add_parser("prony", help="Prony series of the kernel for FE codes (FEBio, Abaqus)")
    p.add_argument("--terms", type=int, default=6, help="number of exponentials (FEBio: <= 6)")
    p.add_argument("--range", default="1s:5h", help="time range t_min:t_max (default 1s:5h)")
    p.add_argument("--gamma", type=float, default=published.GAMMA)
    p.add_argument("--tau", default=f"{published.TAU:g}s", help="relaxation time (e.g. 550s)")
    p.add_argument("--relaxed-ratio", type=float, default=0.0)
    p.add_argument("--format", default="febio", choices=FORMATS)
    p.add_argument("--E0", default=None, help="FEBio: nest an isotropic elastic E (e.g. 680kPa)")
    p.add_argument("--nu", type=float, default=None, help="FEBio: its Poisson's ratio")
    p.add_argument("--out", default=None, help="write here (atomically) instead of stdout")
    p.add_argument("--plot", default=None, help="write the error curve to this image")
    p.set_defaults(func=run)


def run(args) -> int:
    parts = args.range.split(":")
    if len(parts) != 2:
        raise ValueError(f"range={args.range!r} is invalid: need t_min:t_max, e.g. 1s:5h")
    t_range = (
        parse_quantity(parts[0], "time", name="range"),
        parse_quantity(parts[1], "time", name="range"),
    )
    k = Rabotnov(
        gamma=args.gamma,
        tau=parse_quantity(args.tau, "time", name="tau"),
        relaxed_ratio=args.relaxed_ratio,
    )
    series = prony(k, args.terms, t_range)
    kw = {}
    if args.format == "febio":
        if args.terms > 6:
            series.to_febio()  # the one-line error
        if (args.E0 is None) != (args.nu is None):
            raise ValueError("--E0 and --nu go together (the nested FEBio elastic material)")
        if args.E0 is not None:
            kw = {"E0": parse_quantity(args.E0, "pressure", name="E0"), "nu": args.nu}
    text = series.format(args.format, **kw)
    if args.plot:
        series.plot(args.plot)
    if args.out:
        series.write(args.out, args.format, **kw)
    else:
        sys.stdout.write(text)
    print(
        f"pdlsym prony: {series.terms} terms, max |R - R_Prony| = {series.max_error:.3e} on "
        f"{t_range[0]:g} s .. {t_range[1]:g} s",
        file=sys.stderr,
    )
    return 0
