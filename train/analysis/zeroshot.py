"""Zero-shot transfer (thesis 4.1.6): fly the Go1 policy's task-space actions on the Aliengo.

The network is not retrained: for each target the Go1 policy's raw output is mapped to
physical values with the Go1 action ranges and flown by the firmware configured for the
Aliengo (its own kinematics, limits, gains and predictive check), in the Aliengo emulation.
`--scale none` flies the Go1 values as they are; `--scale froude` (default) applies dynamic
similarity with lambda = Aliengo leg length / Go1 leg length: the policy is asked for the
target divided by lambda, and its action is mapped back with lengths (r, d) x lambda, times
x sqrt(lambda), speeds x sqrt(lambda), angular rates / sqrt(lambda) - the "minimal
low-level adjustment" of the thesis, with no learning on the Aliengo.

    .venv/bin/python -m train zeroshot --policy policy/go1 [--set forward|flat-0.6|...] [--n N]
"""

from __future__ import annotations

import argparse

import numpy as np

from ..harness.envlib import make_env
from ..learn.targets import eval_set
from ..robots import get_robot
from .evaluate import bin_table, load_policy, policy_actions


def main_zeroshot(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m train zeroshot")
    ap.add_argument("--policy", required=True, help="Go1 checkpoint / run dir / policy dir with policy.pt")
    ap.add_argument("--set", default="forward")
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scale", default="froude", choices=("froude", "none"))
    a = ap.parse_args(argv)
    net = load_policy(a.policy)
    go1 = get_robot("go1")
    t = eval_set(a.set, a.n, a.seed)
    phys = go1.raw_to_phys(policy_actions(net, t), float(net.raw_clip))
    lam = (0.25 + 0.25) / (0.213 + 0.213) if a.scale == "froude" else 1.0  # leg length ratio
    ts = t.copy()
    ts[:, :3] /= lam
    phys_a = go1.raw_to_phys(policy_actions(net, ts), float(net.raw_clip))
    sq = np.sqrt(lam)
    phys_a[:, 0] *= sq  # T_th_b
    phys_a[:, 1] *= lam  # r
    phys_a[:, 3] *= sq  # r_v
    phys_a[:, 8:11] /= sq  # angular rates
    phys_a[:, 12] *= lam  # d
    res = {}
    for robot, ph in (("go1", phys), ("aliengo", phys_a)):
        env = make_env(robot, a.threads, kind="real")
        res[robot] = env.run(t, ph.astype(np.float32), mode=1)
    print("zero-shot: Go1 policy on the Aliengo, scale %s (lambda %.3f)" % (a.scale, lam))
    for robot, s in res.items():
        r = np.asarray(s["result"]).astype(int)
        ok = r == 0
        print(
            "%-8s landed %3d/%d  rejected %3d  failed %3d  xy err mean %.3f median %.3f m (landed)"
            % (
                robot,
                ok.sum(),
                len(r),
                np.sum(r == 1),
                np.sum(r >= 2),
                np.mean(s["xy_err"][ok]) if ok.any() else np.nan,
                np.median(s["xy_err"][ok]) if ok.any() else np.nan,
            )
        )
        for row in bin_table(a.set, t, s):
            print(
                "    "
                + ", ".join(
                    "%s %s" % (k, ("%.3f" % v) if isinstance(v, float) else v) for k, v in row.items()
                )
            )
    return 0
