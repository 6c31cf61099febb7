"""Cold regeneration of one spec as the model grows: ``python bench/regen.py [options]``.

Renders one spec per configuration (orders 1..6 at harmonic 1, harmonics 2..4 at orders 2) in
a fresh process with an empty render cache (``PDLSYM_CACHE_DIR`` set to a new directory), with
this checkout's derivation and -- in the same run, interleaved -- with a baseline revision's
(``git archive REV derivation``, put first on ``PYTHONPATH`` as ``pdlsym_derivation``).  Each
run reports wall time and CPU time (the process and its workers); the baseline's text must be
byte-identical to the new one, and the orders-2 paper module to the committed
``generated/paper.py``.  Wall times are only comparable on an otherwise idle machine: the
ratios use CPU time as well.

The baseline at orders 3 and 4 costs minutes (~90 s and ~500 s on an idle 2-core machine):
it runs only for the configurations named in ``--baseline-for`` (default: orders 1 and 2,
harmonic 2).  Results go to bench/regen.json (atomically).  Targets: orders 2 in <= 10 s wall,
orders 4 in <= 60 s wall (issue 19); orders 4 in <= 30 s CPU, orders 6 in <= 120 s CPU
(issue 30: CPU, which a loaded machine distorts less).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
#: the last commit before the rewriting machinery was made fast (issue 19)
BASELINE = "d068361"
#: configuration -> (spec name, orders, harmonic); the paper's name for the committed module
CONFIGS = {
    "orders1": ("orders1", 1, 1),
    "orders2": ("paper", 2, 1),
    "orders3": ("orders3", 3, 1),
    "orders4": ("orders4", 4, 1),
    "orders5": ("orders5", 5, 1),
    "orders6": ("orders6", 6, 1),
    "harmonic2": ("harmonic2", 2, 2),
    "harmonic3": ("harmonic3", 2, 3),
    "harmonic4": ("harmonic4", 2, 4),
}
TARGETS = {"orders2": 10.0, "orders4": 60.0}
#: CPU-time targets (issue 30)
CPU_TARGETS = {"orders4": 30.0, "orders6": 120.0}

#: run in the child: render one spec cold, print the timing as JSON, the text to a file
CHILD = r"""
import json, resource, sys, time
w0, c0 = time.perf_counter(), time.process_time()
from pdlsym_derivation import codegen
from pdlsym_derivation.spec import Spec
name, orders, harmonic, jobs, out = sys.argv[1:]
spec = Spec(name=name, orders=int(orders), harmonic=int(harmonic))
try:
    text = codegen.render_spec(spec, use_cache=False, jobs=int(jobs))
except TypeError:  # a baseline without the jobs argument
    text = codegen.render_spec(spec, use_cache=False)
open(out, "w").write(text)
ch = resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = time.process_time() - c0 + ch.ru_utime + ch.ru_stime
print(json.dumps({"wall_s": time.perf_counter() - w0, "cpu_s": cpu, "module": codegen.__file__}))
"""


def baseline_tree(rev: str, dest: Path) -> Path:
    """``derivation/`` of ``rev`` unpacked as ``dest/pdlsym_derivation``."""
    pkg = dest / "pdlsym_derivation"
    pkg.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", rev, "derivation"], capture_output=True, check=True
    ).stdout
    subprocess.run(["tar", "-x", "--strip-components=1", "-C", str(pkg)], input=archive, check=True)
    return dest


def render(config: str, jobs: int, tmp: Path, pythonpath: Path | None) -> tuple[dict, str]:
    name, orders, harmonic = CONFIGS[config]
    cache = Path(tempfile.mkdtemp(dir=tmp, prefix="cache-"))  # cold: nothing cached
    out = cache / f"{name}.py"
    env = dict(os.environ, PDLSYM_CACHE_DIR=str(cache))
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    args = [sys.executable, "-c", CHILD, name, str(orders), str(harmonic), str(jobs), str(out)]
    proc = subprocess.run(args, env=env, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"{config}: render failed: {proc.stderr.strip().splitlines()[-1]}")
    res = json.loads(proc.stdout.strip().splitlines()[-1])
    if pythonpath is not None and not res["module"].startswith(str(pythonpath)):
        raise RuntimeError(f"baseline not imported from {pythonpath}: {res['module']}")
    return res, out.read_text()


def write_json(path: Path, data: dict) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(data, fh, indent=1, sort_keys=True)
        fh.write("\n")
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--configs", default=",".join(CONFIGS), help="comma-separated subset")
    ap.add_argument("--baseline", default=BASELINE, help="git revision of the baseline")
    ap.add_argument(
        "--baseline-for",
        default="orders1,orders2,harmonic2",
        help="configurations also rendered by the baseline ('all' for every one)",
    )
    ap.add_argument("--jobs", type=int, default=2, help="workers for the new path (>= 1)")
    ap.add_argument("--out", type=Path, default=HERE / "regen.json")
    args = ap.parse_args(argv)
    configs = args.configs.split(",")
    unknown = sorted(set(configs) - set(CONFIGS))
    if unknown:
        ap.error(f"--configs: unknown {unknown}; valid: {', '.join(CONFIGS)}")
    if args.jobs < 1:
        ap.error(f"--jobs={args.jobs} is out of range: need an integer >= 1")
    with_base = set(configs if args.baseline_for == "all" else args.baseline_for.split(","))
    committed = (ROOT / "generated" / "paper.py").read_text()
    results: dict = {"baseline": args.baseline, "jobs": args.jobs, "configs": {}}
    failed = False
    with tempfile.TemporaryDirectory(prefix="pdlsym-regen-") as d:
        tmp = Path(d)
        base_path = baseline_tree(args.baseline, tmp / "baseline")
        for config in configs:
            row: dict = {}
            new, text = render(config, args.jobs, tmp, None)
            row["new"] = new
            if config == "orders2":
                row["identical_to_committed"] = text == committed
                failed |= text != committed
            if config in with_base:
                old, old_text = render(config, 1, tmp, base_path)
                row["baseline"] = old
                row["identical_to_baseline"] = text == old_text
                row["speedup_wall"] = old["wall_s"] / new["wall_s"]
                row["speedup_cpu"] = old["cpu_s"] / new["cpu_s"]
                failed |= text != old_text
            if config in TARGETS:
                row["target_wall_s"] = TARGETS[config]
                row["met"] = new["wall_s"] <= TARGETS[config]
            if config in CPU_TARGETS:
                row["target_cpu_s"] = CPU_TARGETS[config]
                row["cpu_met"] = new["cpu_s"] <= CPU_TARGETS[config]
            results["configs"][config] = row
            print(summary(config, row), flush=True)
    results["load_average"] = os.getloadavg()
    results["time"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    write_json(args.out, results)
    print(f"load average {results['load_average'][0]:.1f}; wrote {args.out}")
    return 1 if failed else 0


def summary(config: str, row: dict) -> str:
    new = row["new"]
    line = f"{config:10s} new {new['wall_s']:6.1f} s wall {new['cpu_s']:6.1f} s cpu"
    if "baseline" in row:
        old = row["baseline"]
        line += (
            f" | baseline {old['wall_s']:6.1f} s wall {old['cpu_s']:6.1f} s cpu"
            f" | x{row['speedup_wall']:.1f} wall x{row['speedup_cpu']:.1f} cpu"
            f" | identical {row['identical_to_baseline']}"
        )
    if "identical_to_committed" in row:
        line += f" | = generated/paper.py {row['identical_to_committed']}"
    if "met" in row:
        line += f" | target <= {row['target_wall_s']:.0f} s {'MET' if row['met'] else 'NOT MET'}"
    if "cpu_met" in row:
        verdict = "MET" if row["cpu_met"] else "NOT MET"
        line += f" | target <= {row['target_cpu_s']:.0f} s cpu {verdict}"
    return line


if __name__ == "__main__":
    sys.exit(main())
