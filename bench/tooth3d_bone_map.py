"""Tooth3D with a compliant bone wall against the independent 3-D reference: the measured
table of docs/tooth3d.md ("A compliant bone wall").

The cases are the tests' own (tests/test_tooth3d_bone.py: ``_compare`` at t = 0+ over
nu x E_bone/E0 x ligament thickness x root shape, cut apex; the closed apex on the
paraboloid; ``_time_errors`` in time, one kernel and shear-only), with the worst error per
quantity and E_bone/E0.  ``--cost``: CPU seconds (one BLAS thread, loaded machine) of a new paraboloid
Tooth3D with bone and of its force at 100 times, one kernel and separate kernels.

Run: ``.venv/bin/python bench/tooth3d_bone_map.py [--quick] [--cost | --cost-only] [--no-time]
[--out FILE.md]`` (the whole map: about 20 min CPU on the loaded machine).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from test_tooth3d_bone import E0, RATIOS, _compare, _time_errors  # noqa: E402

from pdlsym import Elastic, Model, Rabotnov, Root, Step  # noqa: E402
from pdlsym._atomic import write_text  # noqa: E402
from pdlsym.tooth3d import Tooth3D  # noqa: E402

NUS = (0.3, 0.45, 0.49, 0.499, 0.4999)


def _worst(rows):
    keys = ("force", "mobility", "cr", "stress")
    return {k: max(r[k] for r in rows) for k in keys}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="nu = 0.49 only")
    ap.add_argument("--cost", action="store_true")
    ap.add_argument("--cost-only", action="store_true", help="skip the map")
    ap.add_argument("--no-time", action="store_true", help="skip the time rows")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    nus = (0.49,) if a.quick else NUS
    lines = [
        "| apex | E_bone/E0 | force | crest mobility | CR (L) | root σ_rr |",
        "|---|---|---|---|---|---|",
    ]
    cpu = time.process_time()
    if a.cost_only:
        a.cost, lines = True, []
    for apex, shapes, deltas in (
        ()
        if a.cost_only
        else (
            ("cut", ("paraboloid", "cone"), (0.229e-3, 0.4e-3)),
            ("closed", ("paraboloid",), (0.229e-3, 0.4e-3)),
        )
    ):
        for ratio in RATIOS:
            rows = [
                _compare(s, d, nu, ratio, apex)
                for s in shapes
                for d in deltas
                for nu in (nus if apex == "cut" else [n for n in nus if n in (0.3, 0.49, 0.4999)])
            ]
            w = _worst(rows)
            lines.append(
                f"| {apex} | {ratio:g} | {w['force']:.1e} | {w['mobility']:.1e} | "
                f"{w['cr']:.1e} | {w['stress']:.1e} |"
            )
            print(lines[-1], flush=True)
    lines += [
        "",
        "| in time: ν (kernels) | E_bone/E0 | creep | force | CR (L) |",
        "|---|---|---|---|---|",
    ]
    for shear_only in () if a.cost_only or a.no_time else (False, True):
        for nu in (0.49,) if a.quick else (0.3, 0.49, 0.4999):
            for ratio in (1.0, 1e3):
                em, ef, ec, _, _ = _time_errors(nu, ratio, shear_only=shear_only)
                lines.append(
                    f"| {nu}{' shear-only' if shear_only else ''} | {ratio:g} | {em.max():.1e} | "
                    f"{ef.max():.1e} | {ec.max():.1e} |"
                )
                print(lines[-1], flush=True)
    lines.append(f"\n(map CPU {time.process_time() - cpu:.0f} s)")
    if a.cost:
        T = np.geomspace(1.0, 1e5, 100)
        k = Rabotnov(0.3, 550.0)
        for name, bulk in (("one kernel", None), ("separate kernels", Elastic())):
            m = Model(E0=E0, nu=0.49, kernel=k, bulk_kernel=bulk, outer="bone")
            c = time.process_time()
            tooth = Tooth3D(m, Root.paraboloid())
            tooth.force(0.0, Step(1.0))
            setup = time.process_time() - c
            c = time.process_time()
            tooth.force(T, Step(1.0))
            lines.append(
                f"cost, {name}: setup {setup:.2f} s CPU, force at 100 times "
                f"{time.process_time() - c:.2f} s CPU (loaded)"
            )
            print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    if a.out:
        write_text(Path(a.out), text)
    else:
        print(text)


if __name__ == "__main__":
    main()
