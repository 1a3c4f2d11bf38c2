"""The envelope study's judgement of a flown episode (train/analysis/envelope.py): an unsafe
flight always costs more than any safe one, and `binds` names the limit."""

import numpy as np

from train.analysis.envelope import VIOLATION, binds, build_grid, candidate_cost, parse_args, safe_mask
from train.learn.reward import RESULT_FAILED, RESULT_LANDED
from train.robots import get_robot


def _summary(**kw):
    s = {
        "result": np.array([RESULT_LANDED] * 5, float),
        "nonfoot": np.zeros(5),
        "fall": np.zeros(5),
        "joint_limit_margin": np.full(5, 0.1),
        "max_speed_ratio": np.full(5, 0.8),
        "max_torque_ratio": np.full(5, 0.9),
    }
    s.update(kw)
    return s


def test_unsafe_costs_more_than_safe():
    s = _summary(
        result=np.array([RESULT_LANDED, RESULT_FAILED, RESULT_LANDED, RESULT_LANDED, RESULT_LANDED], float),
        joint_limit_margin=np.array([0.1, 0.1, -0.01, 0.1, 0.005]),
        max_speed_ratio=np.array([0.8, 0.8, 0.8, 1.02, 0.99]),
    )
    err = np.array([0.9, 0.0, 0.0, 0.0, 0.01])
    f = candidate_cost(s, err, np.full((5, 13), 0.5))
    assert list(safe_mask(s)) == [True, False, False, False, True]
    assert f[0] < VIOLATION and np.all(f[1:4] > VIOLATION) and f[4] < f[0]
    assert [binds(s, i) for i in range(5)] == ["none", "contact", "joint", "speed", "speed+joint"]


def test_grid_skips_outside_the_command_envelope():
    a = parse_args(
        [
            "--n-az",
            "4",
            "--dists",
            "0.9",
            "--step-heights",
            "0.2",
            "--step-dists",
            "0.3",
            "--twist-dists",
            "0",
        ]
    )
    t, kinds, skipped = build_grid(a, get_robot("go1"))
    why = {(k, w) for _, k, w in skipped}
    assert ("flat", "out_of_envelope") in why  # 0.9 m sideways / backwards
    assert np.all(np.abs(t[:, 1]) <= 0.6) and kinds.count("twist") == 4
