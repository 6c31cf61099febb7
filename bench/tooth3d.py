"""Cost of the 3-D tooth (pdlsym.Tooth3D) beside the slice stack (pdlsym.Tooth), in one run.

CPU seconds (time.process_time) of: building the 3-D operator (assembly, LU, eigenproblem),
the creep of the crest under a held crown force at 100 times, and the force of a held
translation at 100 times; one kernel and shear-only relaxation (elastic bulk).  Threaded BLAS
on a loaded machine inflates the CPU time of the setup; run with OPENBLAS_NUM_THREADS=1 for
the cost of the work itself.

    python bench/tooth3d.py [--json]
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from pdlsym import CrownForce, Elastic, Model, Root, Step, Tooth, Tooth3D


def _cpu(f):
    t0 = time.process_time()
    out = f()
    return time.process_time() - t0, out


def main(argv: list[str]) -> int:
    t = np.geomspace(1.0, 36000.0, 100)
    root = Root.paraboloid()
    force = CrownForce(1.0, at=-2e-3)
    rows = {}
    for label, model in (("one_kernel", Model()), ("shear_only", Model(bulk_kernel=Elastic()))):
        tooth = Tooth3D(model, root)
        setup, _ = _cpu(lambda tooth=tooth: tooth.operator)
        creep, _ = _cpu(lambda tooth=tooth: tooth.motion(t, force))
        relax, _ = _cpu(lambda tooth=tooth: tooth.force(t, Step(1e-6)))
        slices, _ = _cpu(lambda model=model: Tooth(model, root).motion(t, force))
        rows[label] = {
            "setup_s": setup,
            "creep_100_s": creep,
            "force_100_s": relax,
            "slices_creep_100_s": slices,
            "unknowns": int(tooth.operator.nu_ + tooth.operator.lam.size),
        }
    if "--json" in argv:
        print(json.dumps(rows, indent=1))
    else:
        for label, r in rows.items():
            print(
                f"{label}: 3-D setup {r['setup_s']:.3f} s, creep at 100 t {r['creep_100_s']:.4f} s,"
                f" force at 100 t {r['force_100_s']:.4f} s; slices creep at 100 t "
                f"{r['slices_creep_100_s']:.4f} s ({r['unknowns']} unknowns)"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
