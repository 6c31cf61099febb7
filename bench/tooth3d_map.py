"""The slice stack's error map: :class:`pdlsym.Tooth` (plane-strain slices) against the
independent Fourier-reduced 3-D reference (``tests/independent/tooth3d.py``, Taylor-Hood
P2/P1 in the meridional plane) at t = 0+ (elastic, E0 = 680 kPa).

Grid: nu in {0.3, 0.45, 0.49, 0.499, 0.4999} x ligament thickness {0.229, 0.35} mm x roots
{paraboloid R = 3.9 mm, L = 13 mm; cylinder R = 3.9 mm, L = 13 mm}.  The paraboloid's reference
is the closed layer (it wraps the apex, thickness along the normal); ``paraboloid-cut`` is the
reference on the slice stack's own domain (b(z) <= r <= b(z) + width(z), 0 <= z <= root.end,
the cut face free), which separates the apex from the rest.  The cylinder's reference has a
free crest and a free end face at z = L (the slices' domain exactly).

Quantities: K11 (force per unit bodily translation, N/mm), crest mobility (um/N), centre of
resistance (depth / L), sigma_rr on the root at phi = 0 per unit translation at a few depths
(slices / reference).  Each reference is solved on mesh levels 1 and 2 (``tooth3d.LEVELS``); the table gives level 2
and, as ``ref err``, the level-1/level-2 difference (an upper estimate of level 2's error).

Run: ``.venv/bin/python bench/tooth3d_map.py [--quick] [--out FILE.md]`` (113 s CPU;
--quick: nu = 0.49 only).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from pdlsym import Model, Root, Step, Tooth
from pdlsym._atomic import write_text
from pdlsym.kernels import Elastic

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from independent import tooth3d as ref  # noqa: E402

E0 = 680e3
R, L = 3.9e-3, 13e-3
NUS = (0.3, 0.45, 0.49, 0.499, 0.4999)
THICKNESSES = (0.229e-3, 0.35e-3)
DEPTHS = (0.1e-3, 0.5e-3, 1e-3, 6.5e-3, 12e-3)


def slices(shape, nu, delta):
    root = (
        Root.paraboloid(R, L, delta)
        if shape.startswith("paraboloid")
        else Root.cylinder(R, L, delta)
    )
    tooth = Tooth(Model(nu=nu, kernel=Elastic()), root)
    K = tooth.stiffness(0.0)
    s = tooth.surface_stress(np.array(DEPTHS), [0.0], [0.0], load=Step(1.0))[:, 0, 0]
    return root, {
        "K11": K[0, 0],
        "mob": tooth.mobility(0.0),
        "cr": tooth.centre_of_resistance() / L,
        "s": s,
    }


def reference(shape, nu, delta, root, level):
    if shape == "paraboloid":
        lay = ref.layer("paraboloid-closed", R, L, delta, level)
    elif shape == "paraboloid-cut":
        lay = ref.layer(
            "slices", R, L, delta, level, radius=root.radius, width=root.width, end=root.end
        )
    else:
        lay = ref.layer("cylinder", R, L, delta, level)
    out = ref.tooth(lay, E0, nu)
    s = out["solution"].root_stress("translation", DEPTHS)["rr"]
    return {
        "K11": out["K"][0, 0],
        "mob": out["mobility"],
        "cr": out["cr"] / L,
        "s": s,
        "dofs": out["dofs"],
        "cpu": out["cpu"],
    }


def _plain(x):
    return x.tolist() if isinstance(x, np.ndarray) else float(x)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="nu = 0.49 only")
    ap.add_argument("--out", type=Path, help="write the Markdown table here")
    args = ap.parse_args(argv)
    nus = (0.49,) if args.quick else NUS
    rows, cost, records = [], [], []
    for shape in ("paraboloid", "paraboloid-cut", "cylinder"):
        for delta in THICKNESSES:
            for nu in nus:
                root, sl = slices(shape, nu, delta)
                r0 = reference(shape, nu, delta, root, 1)
                r1 = reference(shape, nu, delta, root, 2)
                cost.append((shape, delta, nu, r1["dofs"], r1["cpu"], r0["dofs"], r0["cpu"]))
                rel = {k: sl[k] / r1[k] - 1 for k in ("K11", "mob")}
                err = {k: abs(r0[k] / r1[k] - 1) for k in ("K11", "mob")}
                ratio = sl["s"] / r1["s"]
                serr = np.abs(r0["s"] / r1["s"] - 1)
                records.append(
                    {"shape": shape, "delta": delta, "nu": nu, "slices": sl, "ref": r1, "ref1": r0}
                )
                rows.append(
                    f"| {shape} | {delta * 1e3:.3f} | {nu} "
                    f"| {r1['K11'] * 1e-3:.4g} | {100 * rel['K11']:+.2f} % ({err['K11']:.0e}) "
                    f"| {r1['mob'] * 1e6:.4g} | {100 * rel['mob']:+.2f} % ({err['mob']:.0e}) "
                    f"| {r1['cr']:.4f} | {sl['cr'] - r1['cr']:+.4f} ({abs(r0['cr'] - r1['cr']):.0e}) "
                    f"| {' / '.join(f'{x:.3g}' for x in ratio)} ({serr[0]:.0e}; {serr[1:].max():.0e}) |"
                )
                print(rows[-1], flush=True)
    head = (
        "| root | delta (mm) | nu | K11 ref (N/mm) | K11 slices - ref (ref err) "
        "| crest mobility ref (um/N) | slices - ref (ref err) | CR ref (z/L) | slices - ref (ref err) "
        "| sigma_rr slices/ref at z = "
        + ", ".join(f"{z * 1e3:g}" for z in DEPTHS)
        + " mm (ref err at 0.1 mm; below) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n"
    )
    table = head + "\n".join(rows) + "\n"
    costs = "\n".join(
        f"- {s}, delta {d * 1e3:.3f} mm, nu {nu}: level 2 {n1} dofs {c1:.2f} s CPU; level 1 {n0} dofs {c0:.2f} s"
        for s, d, nu, n1, c1, n0, c0 in cost
    )
    text = table + "\nReference cost (two rigid motions per solve, CPU, loaded):\n\n" + costs + "\n"
    if args.out:
        write_text(args.out, text)
        write_text(args.out.with_suffix(".json"), json.dumps(records, default=_plain, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    t0 = time.process_time()
    rc = main()
    print(f"CPU {time.process_time() - t0:.1f} s", file=sys.stderr)
    raise SystemExit(rc)
