"""`python -m train jumps --transport lcm` agrees with `--transport inproc`.

The same targets, the compiled-in default policy, once through libpronk_env (in process) and
once through pronk_sim + pronk_fw over LCM in lockstep (a private network namespace when
possible): result, reason, achieved pose, errors and limit ratios must agree to float
precision (the env stores float32; the LCM path computes from double ground truth).
A second batch flies a target whose full-length plan the firmware refuses with
max_shorten 0.25 (pk_jump_cmd_t): both transports must shorten it to the same fraction
(scale < 1) and agree on the flight as well.  A step target no static scene realises is
reported rejected (reason 100, no_static_scene) by both without being flown.
Run: .venv/bin/python tests/hil/test_transport.py
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train.analysis.evaluate import run_jumps_inproc, run_jumps_lcm  # noqa: E402

TARGETS = np.array(
    [
        [0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-0.2, 0.15, 0.0, 0.0, 0.0, 0.4],
        [0.0, 0.0, 0.0, 0.0, 0.0, -0.8],
        [0.3, 0.0, -0.2, 0.0, 0.0, 0.0],
    ],
    np.float32,
)  # no static scene: not flown
SHORTEN_TARGETS = np.array([[0.9, 0.0, 0.0, 0.0, 0.0, 0.0]], np.float32)  # refused at full length
FIELDS = (
    "ach_x",
    "ach_y",
    "ach_z",
    "ach_roll",
    "ach_pitch",
    "ach_yaw",
    "xy_err",
    "pos_err",
    "yaw_err",
    "orient_err",
    "max_torque_ratio",
    "max_speed_ratio",
    "joint_limit_margin",
)


def compare(targets, max_shorten=0.0):
    a = run_jumps_inproc(targets, "go1", threads=1, env_kind="real", max_shorten=max_shorten)
    b = run_jumps_lcm(targets, "go1", max_shorten=max_shorten)
    worst = 0.0
    for i in range(len(targets)):
        assert int(a["result"][i]) == int(b["result"][i]), "target %d: result %d vs %d" % (
            i,
            a["result"][i],
            b["result"][i],
        )
        assert int(a["reason"][i]) == int(b["reason"][i])
        for f in FIELDS:
            d = abs(float(a[f][i]) - float(b[f][i]))
            tol = 2e-6 + 2e-6 * abs(float(b[f][i]))
            assert d <= tol, "target %d field %s: inproc %.9g lcm %.9g" % (i, f, a[f][i], b[f][i])
            worst = max(worst, d)
        assert abs(float(a["scale"][i]) - float(b["scale"][i])) <= 1e-6, (
            "target %d: scale inproc %g lcm %g" % (i, a["scale"][i], b["scale"][i])
        )
        print(
            "target %s (max_shorten %g): result %d, scale %.2f, ach (%.4f, %.4f, yaw %.4f), "
            "inproc == lcm"
            % (
                targets[i].tolist(),
                max_shorten,
                a["result"][i],
                b["scale"][i],
                b["ach_x"][i],
                b["ach_y"][i],
                b["ach_yaw"][i],
            )
        )
    return a, b, worst


def main():
    base, _, worst = compare(TARGETS)
    assert int(base["result"][3]) == 1 and int(base["reason"][3]) == 100, "no-scene target flown"
    full, _, _ = compare(SHORTEN_TARGETS)
    assert int(full["result"][0]) == 1, "the shortening target is no longer refused at full length"
    a, b, w2 = compare(SHORTEN_TARGETS, max_shorten=0.25)
    assert int(a["result"][0]) == 0 and float(b["scale"][0]) < 1.0, (a["result"][0], b["scale"][0])
    n = len(TARGETS) + 2 * len(SHORTEN_TARGETS)
    print(
        "test_transport: OK (max abs difference %.2e over %d fields x %d jumps)"
        % (max(worst, w2), len(FIELDS), n)
    )


if __name__ == "__main__":
    main()
