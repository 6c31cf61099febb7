"""``pdlsym tooth``: the whole tooth under a crown force -- displacement, tipping, centre of
resistance and mobility from the stack of plane-strain slices (:mod:`pdlsym.tooth`, the fast
approximation, default) or the 3-D layer (``--model 3d``, :mod:`pdlsym.tooth3d`).

Example::

    pdlsym tooth --root paraboloid --force 1N --t 0.25h,1h,2h,5h
    pdlsym tooth --model 3d --nu 0.4999 --force 1N
    pdlsym tooth --root my_root.csv --force 0.5N --at=-6mm --format json
    pdlsym tooth --force 1N --outer bone --E-bone 15GPa --nu-bone 0.3
    pdlsym tooth --model 3d --force 1N --outer bone --E-bone 15GPa
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

from .. import published
from ..bone import BONE_THICKNESS
from ..model import DEFAULT_B
from ..root import SHAPES, THICKNESS_ALONG, Root
from ..tooth import DEFAULT_NODES, CrownForce, Tooth
from ..tooth3d import DEFAULT_BONE_ELEMENTS, DEFAULT_THICKNESS, Tooth3D
from . import jsonout
from .stress import PAPER_TIMES, build_model
from .units import parse_list, parse_quantity
from .wall import add_wall_options

_SHAPES = tuple(s for s in SHAPES if s != "table")


def add_parser(sub) -> None:
    p = sub.add_parser(
        "tooth", help="whole tooth under a crown force: displacement, tipping, centre of resistance"
    )
    add_tooth_options(p)
    p.add_argument("--force", default="1N", help="force held from t = 0 (default 1N)")
    p.add_argument(
        "--at",
        default="crest",
        help="line of action: 'crest', 'cr' (centre of resistance: bodily movement) or a depth "
        "below the crest, negative on the crown (write --at=-6mm)",
    )
    p.add_argument("--couple", default="0Nm", help="added couple, e.g. 5Nmm (default 0)")
    p.add_argument("--t", default=PAPER_TIMES, help=f"times (default: {PAPER_TIMES})")
    p.add_argument(
        "--omega",
        default=None,
        help="angular frequencies instead of times, e.g. 1,10,100 (rad/s) or 1Hz,1kHz: the "
        "complex stiffness K11*, its loss factor and the dynamic mobility at --at of the "
        "tooth with its mass (pdlsym.dynamics)",
    )
    add_model_options(p)
    p.add_argument("--format", default="table", choices=("table", "csv", "json"))
    p.set_defaults(func=run, b=None)


def add_tooth_options(p) -> None:
    """The root's shape and the model's material and wall (``pdlsym tooth``, ``pdlsym tap``)."""
    p.add_argument(
        "--root",
        default="paraboloid",
        help=f"{', '.join(_SHAPES)}, or a CSV file with columns z_m,b_m (depth below the crest, "
        "radius) (default: the paper's paraboloid)",
    )
    p.add_argument(
        "--crest-radius",
        default=f"{published.CREST_RADIUS * 1e3:g}mm",
        help="root radius at the alveolar crest (cylinder: the radius)",
    )
    p.add_argument("--height", default=f"{published.ROOT_HEIGHT * 1e3:g}mm", help="root length")
    p.add_argument("--apex-radius", default="0mm", help="cone: radius at the apex")
    p.add_argument(
        "--thickness", default=f"{published.THICKNESS * 1e3:g}mm", help="ligament thickness"
    )
    p.add_argument(
        "--thickness-along",
        default="normal",
        choices=THICKNESS_ALONG,
        help="the thickness is measured along the normal to the root surface (default; "
        "converted to the horizontal width of each slice) or horizontally",
    )
    p.add_argument(
        "--apex-cutoff",
        default=None,
        help="excluded length at the apex (default: where the surface is steeper than 45 "
        "degrees or the radius smaller than the thickness)",
    )
    p.add_argument("--nu", default=None, help=f"Poisson's ratio (default {published.NU:g})")
    p.add_argument(
        "--E0", default=None, help=f"instantaneous modulus (default {published.E0 / 1e3:g}kPa)"
    )
    p.add_argument("--spec", default=None, help="model: built-in spec, module (.py) or .toml")
    p.add_argument(
        "--boundary", default=None, choices=("rigid", "as-printed"), help="default: rigid"
    )
    add_wall_options(
        p,
        b2_help="outer radius of the bone layer of the 2-D model (b = "
        f"{DEFAULT_B * 1e3:.4g}mm, b1 = b + --thickness); every slice keeps its layer "
        f"thickness b2 - b1 (default {BONE_THICKNESS * 1e3:g}mm)",
    )
    p.add_argument(
        "--nodes", type=int, default=DEFAULT_NODES, help="Gauss-Legendre nodes per panel"
    )


def build_root(args) -> Root:
    length = lambda s, n: parse_quantity(s, "length", name=n)  # noqa: E731
    opts = {
        "thickness_along": args.thickness_along,
        "apex_cutoff": None
        if args.apex_cutoff is None
        else length(args.apex_cutoff, "apex-cutoff"),
    }
    thick = length(args.thickness, "thickness")
    R, L = length(args.crest_radius, "crest-radius"), length(args.height, "height")
    if args.root == "paraboloid":
        return Root.paraboloid(R, L, thick, **opts)
    if args.root == "cone":
        return Root.cone(R, L, thick, apex_radius=length(args.apex_radius, "apex-radius"), **opts)
    if args.root == "cylinder":
        return Root.cylinder(R, L, thick, **opts)
    path = Path(args.root)
    if path.suffix.lower() == ".csv":
        if not path.is_file():
            raise ValueError(f"root={args.root!r} is not a file: need a CSV with z_m,b_m")
        return Root.from_csv(path, thick, **opts)
    raise ValueError(f"root={args.root!r} is invalid: need one of {', '.join(_SHAPES)} or a .csv")


def summary(tooth: Tooth, at: float) -> dict[str, Any]:
    """Time-independent numbers of the tooth (SI units)."""
    zc = tooth.centre_of_resistance()
    info: dict[str, Any] = {
        "root_length_m": tooth.root.length,
        "apex_cutoff_m": tooth.root.cutoff,
        "cr_depth_m": zc,
        "cr_fraction_of_root": zc / tooth.root.length,
        "force_depth_m": at,
        "mobility_at_force_um_per_N": 1e6 * tooth.mobility(at),
        "translation_mobility_um_per_N": 1e6 / float(tooth.stiffness(0.0)[0, 0]),
        "bodily_moment_to_force_m": tooth.moment_to_force_ratio(at),
        "quadrature_error": tooth.quadrature_error(),
        "model": "3d" if isinstance(tooth, Tooth3D) else "slices",
    }
    if isinstance(tooth, Tooth3D):  # harmonic 0: along and about the long axis
        K = tooth.rigid_stiffness(0.0)
        info["axial_stiffness_N_per_m"] = float(K[2, 2])
        info["torsional_stiffness_Nm_per_rad"] = float(K[3, 3])
    return info


def depth(tooth: Tooth, text: str) -> float:
    """--at: 'crest', 'cr' (the centre of resistance) or a depth (negative: on the crown)."""
    where = text.strip().lower()
    if where == "crest":
        return 0.0
    if where == "cr":
        return tooth.centre_of_resistance()
    return parse_quantity(text, "length", name="at")


def add_model_options(p, prefix: str = "") -> None:
    """--model slices|3d and the 3-D mesh options (``pdlsym tooth``, ``pdlsym fit --kind
    tooth-creep``); ``prefix`` starts each help text."""
    p.add_argument(
        "--model",
        default="slices",
        choices=("slices", "3d"),
        help=f"{prefix}slices: the stack of plane-strain slices (fast; percent to tens of percent "
        "off near incompressibility, docs/tooth3d.md); 3d: the 3-D layer (Fourier-reduced mixed "
        "finite elements)",
    )
    p.add_argument(
        "--elements",
        type=int,
        default=DEFAULT_THICKNESS,
        help=f"{prefix}--model 3d: elements through the layer (default {DEFAULT_THICKNESS}; the "
        "mesh along the root is graded in proportion)",
    )
    p.add_argument(
        "--apex",
        default="cut",
        choices=("cut", "closed"),
        help=f"{prefix}--model 3d: the layer ends at --apex-cutoff (cut, default) or wraps the "
        "apex of a paraboloid down to the axis (closed)",
    )
    p.add_argument(
        "--bone-elements",
        type=int,
        default=DEFAULT_BONE_ELEMENTS,
        help=f"{prefix}--model 3d --outer bone: elements through the bone layer (default "
        f"{DEFAULT_BONE_ELEMENTS}, sizes doubling outward)",
    )


def build_tooth(args, model, root, nodes=None) -> Tooth:
    """The tooth of --model (slices or 3d) with its mesh options."""
    if args.model == "3d":
        if args.elements < 1:
            raise ValueError(f"elements={args.elements!r} is out of range: need elements >= 1")
        return Tooth3D(
            model, root, thickness=args.elements, refine=args.elements / 4.0, apex=args.apex,
            bone_elements=args.bone_elements,
        )  # fmt: skip
    if args.apex != "cut":
        raise ValueError(
            f"apex={args.apex!r} is out of range for --model slices: the slice stack ends "
            "at --apex-cutoff; use --model 3d"
        )
    return Tooth(model, root, nodes=nodes)


def run(args) -> int:
    model = build_model(args)
    root = build_root(args)
    tooth = build_tooth(args, model, root, nodes=args.nodes)
    at = depth(tooth, args.at)
    if args.omega is not None:
        return _frequency(tooth, at, parse_list(args.omega, "frequency", name="omega"), args)
    times = parse_list(args.t, "time", name="t")
    F = parse_quantity(args.force, "force", name="force")
    C = parse_quantity(args.couple, "moment", name="couple")
    mo = tooth.motion(times, CrownForce(F, at=at, couple=C or None))
    info = summary(tooth, at)
    K = tooth.stiffness(mo.t)  # under a held step motion: the centre of resistance at each t
    cr = tooth.z_ref + K[..., 0, 1] / K[..., 0, 0]
    rows = [
        {
            "t_s": float(mo.t[i]),
            "force_N": F,
            "u_crest_m": float(mo.u[i]),
            "u_at_force_m": float(mo.displacement(at)[i]),
            "u_apex_m": float(mo.displacement(root.length)[i]),
            "theta_rad": float(mo.theta[i]),
            # a translation has no centre of rotation: null in JSON, empty in CSV
            "rotation_centre_depth_m": _finite(mo.centre_of_rotation()[i]),
            "cr_depth_m": float(cr[i]),
        }
        for i in range(mo.t.size)
    ]
    jsonout.emit(args.format, info, rows, lambda: _table(tooth, info, rows), sys.stdout)
    return 0


def _frequency(tooth: Tooth, at: float, omega: list[float], args) -> int:
    """--omega: K11*(i omega), tan(delta) and the dynamic mobility at ``at`` of the tooth
    with its mass (:func:`pdlsym.dynamics.receptance`, the default body)."""
    from .. import dynamics
    from ..body import ToothBody
    from ..frequency import loss_factor

    w = np.asarray(omega, dtype=float)
    K = tooth.complex_stiffness(w)
    body = ToothBody.of(tooth.root)
    x = dynamics.receptance(tooth, w, at=at, body=body)
    rows = [
        {
            "omega_rad_s": float(w[i]),
            "f_Hz": float(w[i] / (2 * np.pi)),
            "K11_storage_N_m": float(K[i, 0, 0].real),
            "K11_loss_N_m": float(K[i, 0, 0].imag),
            "tan_delta": float(loss_factor(K[i, 0, 0])),
            "mobility_um_per_N": float(1e6 * abs(x[i])),
            "phase_deg": float(np.degrees(np.angle(x[i]))),
        }
        for i in range(w.size)
    ]
    info = {
        "force_depth_m": at,
        "tooth_mass_kg": body.mass,
        "centre_of_mass_depth_m": body.centre,
        "inertia_kg_m2": body.inertia,
    }

    def table() -> str:
        li = float(dynamics.ligament_inertia(tooth, w.max()))
        out = [
            f"tooth: {tooth.root.shape}, {body.mass * 1e3:.3g} g (ToothBody.of: dentine, "
            f"crown 10.5 mm), centre of mass {body.centre * 1e3:.3g} mm below the crest; "
            f"{_wall(tooth.model)}",
            f"harmonic force at depth {at * 1e3:g} mm; the ligament quasi-static (its own "
            f"inertia at {w.max() / (2 * np.pi):.4g} Hz: "
            + ("not available for this wall/kernel" if np.isnan(li) else f"{li:.1e} of k*")
            + ", docs/dynamics.md)",
            "",
            f"{'f (Hz)':>10} {'K11 storage (N/m)':>18} {'K11 loss (N/m)':>15} "
            f"{'tan d':>7} {'mobility (um/N)':>16} {'phase (deg)':>12}",
        ]
        for r in rows:
            out.append(
                f"{r['f_Hz']:10.4g} {r['K11_storage_N_m']:18.6g} {r['K11_loss_N_m']:15.5g} "
                f"{r['tan_delta']:7.4f} {r['mobility_um_per_N']:16.5g} {r['phase_deg']:12.2f}"
            )
        return "\n".join(out) + "\n"

    jsonout.emit(args.format, info, rows, table, sys.stdout)
    return 0


def _table(tooth: Tooth, info: dict[str, Any], rows: list[dict[str, Any]]) -> str:
    r = tooth.root
    out = [
        f"root: {r.shape}, length {r.length * 1e3:g} mm, ligament {r.thickness * 1e3:g} mm "
        f"({r.thickness_along}), "
        + (
            "apex closed (the layer wraps it); "
            if getattr(tooth, "apex", "cut") == "closed"
            else f"apex cut-off {info['apex_cutoff_m'] * 1e3:.3g} mm; "
        )
        + f"boundary {tooth.model.boundary}; {_wall(tooth.model)}; "
        f"{'mesh' if info['model'] == '3d' else 'quadrature'} error "
        f"{info['quadrature_error']:.1e}",
        _model_note(tooth),
        f"centre of resistance: {info['cr_depth_m'] * 1e3:.3f} mm below the crest at t = 0+ "
        f"({info['cr_fraction_of_root']:.3f} of the root length; column CR: at each t)",
        f"force {rows[0]['force_N']:g} N at depth {info['force_depth_m'] * 1e3:g} mm: mobility "
        f"{info['mobility_at_force_um_per_N']:.4g} um/N at t = 0+ (translation: "
        f"{info['translation_mobility_um_per_N']:.4g} um/N); bodily movement needs "
        f"M/F = {info['bodily_moment_to_force_m'] * 1e3:.3f} mm",
        *(
            [
                f"along the axis: intrusion {1e6 / info['axial_stiffness_N_per_m']:.4g} um/N, "
                f"rotation {1.0 / info['torsional_stiffness_Nm_per_rad']:.4g} mrad/(N mm) "
                "at t = 0+"
            ]
            if "axial_stiffness_N_per_m" in info
            else []
        ),
        "",
        f"{'t (h)':>8} {'u crest (um)':>13} {'u force (um)':>13} {'u apex (um)':>12} "
        f"{'tip (mrad)':>11} {'rot. centre (mm)':>17} {'CR (mm)':>8}",
    ]
    for row in rows:
        out.append(
            f"{row['t_s'] / 3600:8.4g} {row['u_crest_m'] * 1e6:13.5g} "
            f"{row['u_at_force_m'] * 1e6:13.5g} {row['u_apex_m'] * 1e6:12.5g} "
            f"{row['theta_rad'] * 1e3:11.5g} {_mm(row['rotation_centre_depth_m']):>17} "
            f"{row['cr_depth_m'] * 1e3:8.4f}"
        )
    return "\n".join(out) + "\n"


def _model_note(tooth: Tooth) -> str:
    if isinstance(tooth, Tooth3D):
        return (
            f"model: 3-D layer (Fourier-reduced Taylor-Hood elements, {tooth.thickness} through "
            f"the layer, {tooth.mesh.edges.size - 1} along it; free crest, "
            + ("closed apex" if tooth.apex == "closed" else f"cut end {tooth.end}")
            + "; docs/tooth3d.md)"
        )
    return (
        "model: stack of plane-strain slices, the fast approximation (no shear between "
        "slices, no axial flow: percent errors at nu = 0.49, tens of percent at 0.499); "
        "--model 3d solves the 3-D layer (docs/tooth3d.md)"
    )


def _wall(m) -> str:
    bulk = "" if m.bulk_kernel is None else f"; bulk {m.bulk_kernel!r} (the kernel relaxes shear)"
    if m.outer != "bone":
        return f"wall {m.outer}{bulk}"
    return (
        f"wall bone (E_bone {m.E_bone / 1e9:g} GPa, nu_bone {m.nu_bone:g}, layer "
        f"{(m.b2 - m.b1) * 1e3:g} mm){bulk}"
    )


def _finite(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _mm(x: float | None) -> str:
    return "none" if x is None else f"{x * 1e3:.5g}"
