"""Cost of the generated unit fields for small and large calls (issue 24, per-call targets).

``python bench/smallcalls.py [--baseline REV] [--spec NAME] [--repeat N]``

Times, in one process and interleaved repeat by repeat (best of ``--repeat``):

* ``order0_fields`` and ``fields`` at one parameter set and one radius (a per-call
  ``Model.stress`` with a new r or nu evaluates them: users' loops);
* both at 1000 radii of one set and at 1e5 parameter sets (the sweep), to show that the small
  calls did not get cheaper at the expense of the large ones.

``--baseline REV`` times the same calls on the generated module of git revision ``REV`` (read
with ``git show REV:generated/<spec>.py`` into a temporary file and imported from there), next
to the working tree's ``pdlsym_generated.<spec>``; the baseline's values are compared with the
current ones (largest difference, relative to the largest value).
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def baseline_module(rev: str, spec: str, into: Path) -> ModuleType:
    text = subprocess.run(
        ["git", "show", f"{rev}:generated/{spec}.py"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    path = into / f"baseline_{spec}.py"
    path.write_text(text)
    loader = importlib.util.spec_from_file_location(path.stem, path)
    assert loader is not None and loader.loader is not None
    mod = importlib.util.module_from_spec(loader)
    loader.loader.exec_module(mod)
    return mod


def calibrate(fn: Callable[[], Any], budget: float) -> int:
    """Calls per repeat so that a repeat takes about ``budget`` seconds."""
    fn()
    t0 = time.perf_counter()
    fn()
    return max(1, int(budget / max(time.perf_counter() - t0, 1e-7)))


def cases(g: ModuleType) -> dict[str, Callable[[], Any]]:
    rng = np.random.default_rng(3)
    b, b1, nu, r = 0.2122, 0.2298, 0.49, 0.22
    radii = np.linspace(b, b1, 1000)
    n = 100_000
    bs = rng.uniform(0.13, 0.3, n)
    b1s = bs * (1 + rng.uniform(0.03, 0.2, n))
    nus = rng.uniform(0.28, 0.49, n)
    rs = bs + rng.uniform(0, 1, n) * (b1s - bs)
    return {
        "order0_fields 1 set 1 r": lambda: g.order0_fields(r, nu, b, b1),
        "fields 1 set 1 r": lambda: g.fields(r, nu, b, b1),
        "order0_fields 1 set 1000 r": lambda: g.order0_fields(radii, nu, b, b1),
        "fields 1 set 1000 r": lambda: g.fields(radii, nu, b, b1),
        "order0_fields 1e5 sets": lambda: g.order0_fields(rs, nus, bs, b1s),
        "fields 1e5 sets": lambda: g.fields(rs, nus, bs, b1s),
    }


def compare(a: Any, b: Any) -> float:
    x = np.concatenate([np.ravel(v) for v in a])
    y = np.concatenate([np.ravel(v) for v in b])
    return float(np.max(np.abs(x - y)) / np.max(np.abs(y)))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", metavar="REV", help="git revision to time next to this tree")
    ap.add_argument("--spec", default="paper")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--budget", type=float, default=0.05, help="seconds per repeat and case")
    args = ap.parse_args(argv)

    import pdlsym_generated

    mods = {"current": pdlsym_generated.load(args.spec)}
    with tempfile.TemporaryDirectory() as tmp:
        if args.baseline:
            mods = {"baseline": baseline_module(args.baseline, args.spec, Path(tmp)), **mods}
        table = {name: cases(g) for name, g in mods.items()}
        labels = list(table["current"])
        calls = {}
        for name in mods:
            for label in labels:
                calls[name, label] = calibrate(table[name][label], args.budget)
        best = {key: np.inf for key in calls}
        for _ in range(args.repeat):  # interleaved: drifts of the shared machine hit both
            for key, n in calls.items():
                fn = table[key[0]][key[1]]
                t0 = time.perf_counter()
                for _ in range(n):
                    fn()
                best[key] = min(best[key], (time.perf_counter() - t0) / n)
        head = f"{'case':<28}" + "".join(f"{name:>14}" for name in mods)
        print(head + ("  max rel. diff" if len(mods) > 1 else ""))
        for label in labels:
            row = f"{label:<28}"
            for name in mods:
                t = best[name, label]
                row += f"{t * 1e6:>11.1f} µs" if t < 1e-2 else f"{t * 1e3:>11.1f} ms"
            if len(mods) > 1:
                row += f"  {compare(table['baseline'][label](), table['current'][label]()):.1e}"
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
