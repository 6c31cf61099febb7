"""Developer-loop benchmark (issue #19): ``python bench/devloop.py [--quick] [--out FILE]``.

Every figure is the median time of fresh interpreters (the loop a developer waits for), each
next to its baseline measured in the same run; by default CPU time (user + system, workers
included), which a shared machine distorts far less than wall time (``--wall`` for wall time).
The floors are the bare interpreter and ``import pdlsym`` (numpy and the runtime).

* ``help``     -- ``pdlsym --help`` and every ``pdlsym <command> --help``; baseline: the
  interpreter importing ``scipy.optimize`` and ``scipy.stats`` besides (what ``fit --help``
  and ``prony --help`` imported before their imports were made lazy);
* ``check``    -- ``pdlsym generate --check`` on a warm render cache (no SymPy, no Jinja2);
  baseline: the render path on the same warm cache (``codegen.render_all`` + ``stale``, which
  imports SymPy and Jinja2), and whether both give the same verdict;
* ``audit``    -- ``pdlsym audit --json`` on a cache hit; baseline: the same command on an
  empty cache (derivation and every check; skipped with ``--quick``), and whether both print
  the same JSON.

Targets (issue #19): audit <= 10 s; the no-op check ~0.1 s (1.5 s before); ``--help``
~0.33 s (0.97 s before).  Results go to bench/devloop.json (atomically); timing is never
asserted in the tests.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PDLSYM = [sys.executable, "-m", "pdlsym"]
#: issue #19: audit <= 10 s; the figures the issue measured for a lazy --help and a SymPy-free check
TARGETS = {"audit_hit_s": 10.0, "check_warm_s": 0.11, "help_s": 0.33}


#: "cpu" (user + system time of the child, robust on a shared machine) or "wall"
CLOCK = "cpu"


def _run(cmd: list[str], env: dict | None = None) -> tuple[float, subprocess.CompletedProcess]:
    """(seconds by CLOCK, the finished process); the CPU time includes the child's workers."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return (cpu if CLOCK == "cpu" else wall), res


def _median(cmd: list[str], repeats: int, env: dict | None = None) -> tuple[float, int]:
    times, rc = [], 0
    for _ in range(repeats):
        dt, res = _run(cmd, env)
        times.append(dt)
        rc = res.returncode
    return statistics.median(times), rc


def bench_help(repeats: int) -> dict:
    from pdlsym.cli import COMMANDS

    out: dict = {}
    for name in ["", *COMMANDS]:
        argv = [name, "--help"] if name else ["--help"]
        out[name or "(none)"], _ = _median([*PDLSYM, *argv], repeats)
    eager = "import scipy.optimize, scipy.stats; from pdlsym.cli import main; main(['--help'])"
    baseline, _ = _median([sys.executable, "-c", eager], repeats)
    worst = max(out.values())
    floor_python, _ = _median([sys.executable, "-c", "pass"], repeats)
    floor_pdlsym, _ = _median([sys.executable, "-c", "import pdlsym"], repeats)
    return {
        "per_command_s": out,
        "worst_s": worst,
        "baseline_eager_scipy_s": baseline,
        "floor_python_s": floor_python,
        "floor_import_pdlsym_s": floor_pdlsym,
    }


RENDER_PATH = (
    "import sys\n"
    "from pathlib import Path\n"
    "from pdlsym_derivation import codegen\n"
    "files = codegen.render_all()\n"
    "diffs = codegen.stale(files, Path(sys.argv[1]))\n"
    "sys.exit(1 if diffs else 0)\n"
)


def bench_check(repeats: int) -> dict:
    out = str(ROOT / "generated")
    t_warmup, res = _run([*PDLSYM, "generate", "--check"])  # fills the cache if it is cold
    fast, rc_fast = _median([*PDLSYM, "generate", "--check", "--out", out], repeats)
    slow, rc_slow = _median([sys.executable, "-c", RENDER_PATH, out], repeats)
    return {
        "warmup_s": t_warmup,
        "warmup_rc": res.returncode,
        "warm_check_s": fast,
        "baseline_render_path_s": slow,
        "speedup": slow / fast,
        "same_verdict": rc_fast == rc_slow,
        "verdict_rc": rc_fast,
    }


def bench_audit(repeats: int, cold: bool) -> dict:
    cmd = [*PDLSYM, "audit", "--json"]
    _, first = _run(cmd)  # fills the user cache if it is cold
    hit, _ = _median(cmd, repeats)
    out = {"hit_s": hit}
    if cold:
        with tempfile.TemporaryDirectory() as empty:
            env = dict(os.environ, PDLSYM_CACHE_DIR=empty)
            t_cold, res = _run(cmd, env)
        out.update(cold_s=t_cold, speedup=t_cold / hit, same_json=res.stdout == first.stdout)
    return out


def _verdicts(results: dict) -> dict:
    v = {}
    if "audit" in results:
        v["audit_hit_s"] = results["audit"]["hit_s"]
    if "check" in results:
        v["check_warm_s"] = results["check"]["warm_check_s"]
    if "help" in results:
        v["help_s"] = results["help"]["worst_s"]
    return {k: {"value": x, "target": TARGETS[k], "met": x <= TARGETS[k]} for k, x in v.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats, no cold audit")
    ap.add_argument("--out", default=str(HERE / "devloop.json"))
    ap.add_argument("--wall", action="store_true", help="wall time instead of CPU time")
    args = ap.parse_args(argv)
    global CLOCK
    CLOCK = "wall" if args.wall else "cpu"
    repeats = 3 if args.quick else 7
    results: dict = {"python": sys.version.split()[0], "cpus": os.cpu_count(), "clock": CLOCK}
    results["help"] = bench_help(repeats)
    results["check"] = bench_check(repeats)
    results["audit"] = bench_audit(max(3, repeats // 2), cold=not args.quick)
    results["targets"] = _verdicts(results)
    text = json.dumps(results, indent=2) + "\n"
    fd, tmp = tempfile.mkstemp(dir=Path(args.out).parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, args.out)
    h, c, a = results["help"], results["check"], results["audit"]
    print(
        f"{CLOCK} time, medians; floors: python {h['floor_python_s']:.2f} s, "
        f"import pdlsym {h['floor_import_pdlsym_s']:.2f} s"
    )
    print(
        f"help: worst {h['worst_s']:.2f} s (eager scipy baseline {h['baseline_eager_scipy_s']:.2f} s)"
    )
    print(
        f"generate --check, warm: {c['warm_check_s']:.2f} s; render path "
        f"{c['baseline_render_path_s']:.2f} s ({c['speedup']:.1f}x), same verdict {c['same_verdict']}"
    )
    line = f"audit: hit {a['hit_s']:.2f} s"
    if "cold_s" in a:
        line += (
            f"; empty cache {a['cold_s']:.1f} s ({a['speedup']:.0f}x), same JSON {a['same_json']}"
        )
    print(line)
    for k, v in results["targets"].items():
        print(
            f"  {k:14s} {v['value']:7.2f} s  target <= {v['target']} s  {'MET' if v['met'] else 'NOT MET'}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
