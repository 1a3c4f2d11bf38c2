"""`python -m train jumps --transport lcm` agrees with `--transport inproc` (issue 4).

The same targets, the compiled-in default policy, once through libpronk_env (in process) and
once through pronk_sim + pronk_fw over LCM in lockstep (a private network namespace when
possible): result, reason, achieved pose, errors and limit ratios must agree to float
precision (the env stores float32; the LCM path computes from double ground truth).
Run: .venv/bin/python tests/hil/test_transport.py
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train.evaluate import run_jumps_inproc, run_jumps_lcm  # noqa: E402

TARGETS = np.array([[0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
                    [-0.2, 0.15, 0.0, 0.0, 0.0, 0.4],
                    [0.0, 0.0, 0.0, 0.0, 0.0, -0.8]], np.float32)
FIELDS = ("ach_x", "ach_y", "ach_z", "ach_roll", "ach_pitch", "ach_yaw", "xy_err", "pos_err",
          "yaw_err", "orient_err", "max_torque_ratio", "max_speed_ratio", "joint_limit_margin")


def main():
    a = run_jumps_inproc(TARGETS, "go1", threads=1, env_kind="real")
    b = run_jumps_lcm(TARGETS, "go1")
    worst = 0.0
    for i in range(len(TARGETS)):
        assert int(a["result"][i]) == int(b["result"][i]), "target %d: result %d vs %d" % (
            i, a["result"][i], b["result"][i])
        assert int(a["reason"][i]) == int(b["reason"][i])
        for f in FIELDS:
            d = abs(float(a[f][i]) - float(b[f][i]))
            tol = 2e-6 + 2e-6 * abs(float(b[f][i]))
            assert d <= tol, "target %d field %s: inproc %.9g lcm %.9g" % (i, f, a[f][i], b[f][i])
            worst = max(worst, d)
        print("target %s: result %d, ach (%.4f, %.4f, yaw %.4f), inproc == lcm" % (
            TARGETS[i].tolist(), a["result"][i], b["ach_x"][i], b["ach_y"][i], b["ach_yaw"][i]))
    print("test_transport: OK (max abs difference %.2e over %d fields x %d jumps)"
          % (worst, len(FIELDS), len(TARGETS)))


if __name__ == "__main__":
    main()
