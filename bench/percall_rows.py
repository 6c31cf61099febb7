"""The per-call rows of issue 24 alone: pdlsym with a new input every call against the
stateless lean baseline (bench/lean.py), interleaved in one process, CPU time.

The rows and the interleaving are bench/run.py's (``_rows_new_input``, ``interleave``); this
script times only them (no sweep, tooth or first-call sections), so that two revisions can be
compared run by run::

    python bench/percall_rows.py                      # every row, this tree
    python bench/percall_rows.py new_t,new_kernel 9   # some rows, 9 repeats
    PYTHONPATH=OTHER/src python bench/percall_rows.py # another revision's pdlsym

Prints one line per row: the medians per call (us) and their ratio, and the ratio of the best
blocks.  On a shared machine compare ratios measured in one run, not times.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import run  # noqa: E402  (bench/run.py)


def main(argv: list[str]) -> None:
    run.TIMER = time.process_time
    repeats = int(argv[2]) if len(argv) > 2 else 7
    cfg = dataclasses.replace(run.FULL, repeats=repeats, inner_time=0.03)
    want = None if len(argv) < 2 or argv[1] == "all" else set(argv[1].split(","))
    for name, (pd, ln, _) in run._rows_new_input(cfg).items():
        if want is not None and name not in want:
            continue
        med, samples = run.interleave({"pdlsym": pd, "lean": ln}, {}, cfg)
        best = {k: min(v) for k, v in samples.items()}
        print(
            f"{name:28s} pdlsym {1e6 * med['pdlsym']:8.1f} us  lean {1e6 * med['lean']:7.1f} us"
            f"  ratio {med['pdlsym'] / med['lean']:5.2f}  (best {best['pdlsym'] / best['lean']:5.2f})",
            flush=True,
        )


if __name__ == "__main__":
    main(sys.argv)
