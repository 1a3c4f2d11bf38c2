"""Environment throughput benchmark (docs/training.md): episodes/s with 1 and 2 threads and
the cost per tick of sim core + firmware core + constraint bookkeeping, next to the sim core
stepping alone (build/bin/pks_bench).  Wall-clock: run it on an otherwise idle machine.

    .venv/bin/python -m train bench-env [--n 200]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import time

import numpy as np

from ..harness.envlib import make_env
from ..learn.warmstart import HANDSET
from ..robots import REPO_ROOT


def main_bench(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m train bench-env")
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    tg = np.tile(np.array([0.3, 0, 0, 0, 0, 0], np.float32), (a.n, 1))
    act = np.tile(np.array(HANDSET, np.float32), (a.n, 1))
    res = {}
    for nt in (1, 2):
        env = make_env("go1", nt, kind="real")
        env.run(tg[:4], act[:4], mode=1)  # warm the per-worker settled snapshot
        best = None
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            s = env.run(tg, act, mode=1)
            dt = time.perf_counter() - t0
            best = dt if best is None else min(best, dt)
        ticks = float(np.sum(s["ticks"]))
        res[nt] = (a.n / best, 1e6 * best * nt / ticks)
        print(
            "threads %d: %.1f episodes/s (best of %d), %.1f us per episode tick per thread, "
            "%.0f ticks per episode after the command" % (nt, res[nt][0], a.repeat, res[nt][1], ticks / a.n)
        )
    print("second-core speed-up: %.2fx" % (res[2][0] / res[1][0]))
    bench = os.path.join(REPO_ROOT, "build", "bin", "pks_bench")
    if os.path.exists(bench):
        out = subprocess.run([bench, "go1", "10"], capture_output=True, text=True).stdout.strip()
        line = [ln for ln in out.splitlines() if "us" in ln or "tick" in ln]
        print("sim core alone (pks_bench go1 10): " + (line[0] if line else out))
    return 0
