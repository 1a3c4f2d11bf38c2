"""Score a policy over the evaluation scenarios with the firmware's robot fields overridden
(a benchmark, not a test): 1 000 targets per scenario (forward seed 12, flat 11, steps 14,
twist 13), refusals scored as standing still (train.analysis.report.score), and the accepted
jumps that went past a joint limit or a no-load speed when flown.

    .venv/bin/python tests/tools/check_sets.py POLICY.pt ['{"plan_dq_frac": 1.0,
        "check_q_margin": [0, 0.12]}'] [N]

A field value [k, v] sets entry k of an array field (Env.set_robot_value)."""

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train.analysis.evaluate import load_policy, policy_actions  # noqa: E402
from train.analysis.report import score  # noqa: E402
from train.harness.envlib import Env  # noqa: E402
from train.learn.targets import eval_set  # noqa: E402
from train.protocol import RESULT_REJECTED  # noqa: E402

SETS = (("forward", 12), ("flat", 11), ("steps", 14), ("twist", 13))


def main():
    net = load_policy(sys.argv[1])
    cfg = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 1000
    env = Env("go1", 2)
    for k, v in cfg.items():
        if isinstance(v, list):
            env.set_robot_value(k, v[1], v[0])
        else:
            env.set_robot_value(k, v)
    for name, seed in SETS:
        t = eval_set(name, n, seed)
        s = env.run(t, policy_actions(net, t), 0, float(net.raw_clip), 2000)
        sc = score(name, t, s)
        acc = s["result"].astype(int) != RESULT_REJECTED
        print(
            f"{name:8s} within 5/10/20 cm {[round(100 * w, 1) for w in sc['within']]} %"
            f" refused {100 * sc['refused']:.1f} % failed {100 * sc['failed']:.1f} %"
            f" past a joint limit {int(np.sum(acc & (s['joint_limit_margin'] < 0)))}"
            f" above no-load speed {int(np.sum(acc & (s['max_speed_ratio'] > 1)))}"
            f" yaw {sc['yaw_mean_all']:.3f} rad",
            flush=True,
        )


if __name__ == "__main__":
    main()
