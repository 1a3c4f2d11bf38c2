"""The side of test_ray_backend.py that needs no cluster: `--backend ray` with no address
starts its own Ray instance here.  Run as the first process of a private pid namespace
(so `ss -p` names only this probe's processes and its end ends them all) in the machine's
own network namespace, where Ray could bind every interface.  Prints one JSON line: the
listening sockets of the instance, whether its summaries equal the local pool's, and what
appeared under $HOME/.ray.

    unshare --pid --fork --kill-child --mount-proc .venv/bin/python tests/cluster/local_probe.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenarios as S  # noqa: E402

sys.path.insert(0, S.ROOT)
from train.harness.backend import make_env  # noqa: E402


def main() -> int:
    t = S.targets(S.EVAL)[:16]
    ref = make_env("go1", 2, "real").run(t, None, 2)
    env = make_env("go1", 2, "real", quiet=True, backend="ray")
    got = env.run(t, None, 2)
    lines = subprocess.run(["ss", "-ltnupH"], capture_output=True, text=True).stdout.splitlines()
    out = {
        "ours": [ln for ln in lines if "users:((" in ln],  # this pid namespace's sockets only
        "equal": all(np.array_equal(ref[k], got[k]) for k in ref),
        "threads": env.threads,
        "home_ray": sorted(os.listdir(os.path.join(os.environ["HOME"], ".ray")))
        if os.path.isdir(os.path.join(os.environ["HOME"], ".ray"))
        else [],
    }
    env.close()
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
