"""Render workers of `pdlsym generate` die with their parent (no orphans after a SIGKILL)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

pytest.importorskip("sympy")

# A parent that starts a pool with the generator's initializer, prints the worker pid and blocks on
# a long task -- then gets SIGKILLed by the test, as a user would kill `pdlsym generate`.
PARENT = textwrap.dedent(
    """
    import os, sys, time
    from concurrent.futures import ProcessPoolExecutor
    from pdlsym_derivation import printing

    def task(_):
        print(os.getpid(), flush=True)
        time.sleep(60)

    pool = ProcessPoolExecutor(1, initializer=printing.die_with_parent, initargs=(os.getpid(),))
    fut = pool.submit(task, 0)
    fut.result()
    """
)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie is dead
        return fh.read().split()[2] != "Z"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="uses /proc")
def test_worker_exits_when_parent_is_killed():
    parent = subprocess.Popen([sys.executable, "-c", PARENT], stdout=subprocess.PIPE, text=True)
    try:
        worker = int(parent.stdout.readline())
        assert _alive(worker)
        parent.send_signal(signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 10
        while _alive(worker) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _alive(worker), "the render worker outlived its killed parent"
    finally:
        if parent.poll() is None:
            parent.kill()
