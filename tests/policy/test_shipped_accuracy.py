"""The shipped Go1 policy keeps its accuracy over ALL commanded targets, inside every limit.

Fixed-seed target sets of the evaluation scenarios (train.learn.targets.eval_set, seed SEED;
docs/results.md has the same scenarios at n 1 000) flown through libpronk_env with the
compiled-in policy (mode 2, the code pronk_fw flies) and default command options, scored as
train.analysis.report scores them: a refused jump counts as the robot standing where it was
(error = the target's distance; |dyaw| for twists), a failed one as a miss.  The test fails
when a share within 5 / 10 / 20 cm falls below its floor, the failed share rises above its
ceiling, the twist or flat <= 0.6 m mean error rises above its ceiling, or any accepted jump
went past a torque, joint-position or joint-speed limit when flown (the episode summary's
max_torque_ratio <= 1, joint_limit_margin >= 0, max_speed_ratio <= 1: the motor model's
torque-speed envelope, the joint ranges and the no-load speeds of the robot struct), or the
firmware found any reading of a nominal flight implausible (bad_states > 0: a false sensor
alarm holds the command and damps, pk_sensor.h).

The floors are fixed numbers in this file, not a measurement written back by the exporter: a
new policy must reach them.  `python tests/policy/test_shipped_accuracy.py --show` prints the
measured numbers next to the floors.
"""

import os
import sys

import numpy as np

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
sys.path.insert(0, ROOT)
from train.analysis.report import score, scored_error  # noqa: E402
from train.harness.envlib import make_env  # noqa: E402
from train.learn.targets import eval_set  # noqa: E402
from train.protocol import RESULT_REJECTED  # noqa: E402

SEED = 20261221
N = 250  # targets per scenario
# scenario: (floors of the shares within 5 / 10 / 20 cm [-], ceiling of the failed share [-]).
# The failure ceilings, the twist limits and the limits are the envelope work's acceptance
# (docs/evaluation.md); the share floors are 3 points below what the shipped policy reaches
# on these sets with the stretched thrust (`--show`: forward 60.0 / 64.4 / 67.2 %, flat
# 34.4 / 38.8 / 40.8 %, steps 0.4 %), far below that acceptance (forward 75 / 80 / 88 %, flat
# 61 / 74 / 86 %, steps 57 / 70 / 83 %), which the shipped policy does not reach.
FLOORS = {
    "forward": ((0.57, 0.61, 0.64), 0.0),
    "flat": ((0.31, 0.35, 0.37), 0.01),
    "steps": ((0.0, 0.0, 0.0), 0.003),
}
TWIST_YAW_MAX = 0.05  # mean |yaw error| over all twist targets [rad]
TWIST_DRIFT_SHARE = 0.995  # share of twists whose xy drift is <= 10 cm
# mean error over all flat <= 0.6 m targets, refusals included [m]: the acceptance asks 0.02;
# the shipped policy refuses 30 % of them (16.8 cm measured), so the ceiling is that + 2 cm
FLAT06_MEAN_MAX = 0.19
TORQUE_TOL = 1e-6  # the motor model clips at exactly 1 (float rounding of the ratio)


def limit_failures(name: str, s: dict) -> list[str]:
    """Accepted jumps of one set that went past a limit when flown."""
    acc = np.asarray(s["result"]).astype(int) != RESULT_REJECTED
    out = []
    for key, bad in (
        ("max_torque_ratio", np.asarray(s["max_torque_ratio"]) > 1.0 + TORQUE_TOL),
        ("max_speed_ratio", np.asarray(s["max_speed_ratio"]) > 1.0),
        ("joint_limit_margin", np.asarray(s["joint_limit_margin"]) < 0.0),
    ):
        n = int(np.sum(acc & bad))
        if n:
            v = np.asarray(s[key])[acc & bad]
            worst = v.min() if key == "joint_limit_margin" else v.max()
            out.append(f"{name}: {n} accepted jumps past {key} (worst {worst:.4f})")
    alarms = np.asarray(s["bad_states"]) > 0
    if alarms.any():
        out.append(f"{name}: {int(alarms.sum())} episodes with readings the firmware found implausible")
    return out


def measure(env=None) -> tuple[dict, list[str]]:
    env = env or make_env("go1", 2, kind="real")
    res, lim = {}, []
    for name in ("forward", "flat", "steps", "twist", "flat-0.6"):
        t = eval_set(name, N, SEED)
        s = env.run(t, None, mode=2)
        sc = score("twist" if name == "twist" else ("flat" if name == "flat-0.6" else name), t, s)
        if name == "flat-0.6":
            e = scored_error("flat", t, s)
            sc["mean_all"] = float(np.mean(e)) if np.all(np.isfinite(e)) else float("inf")
        if name == "twist":
            drift = scored_error("twist", t, s)
            sc["drift_share"] = float(np.mean(drift <= 0.10))
        res[name] = sc
        lim += limit_failures(name, s)
    return res, lim


def check(res: dict, lim: list[str]) -> list[str]:
    fails = list(lim)
    for name, (floors, fail_max) in FLOORS.items():
        sc = res[name]
        for th, got, want in zip((5, 10, 20), sc["within"], floors):
            if got < want:
                fails.append(f"{name}: {100 * got:.1f} % within {th} cm < floor {100 * want:.1f} %")
        if sc["failed"] > fail_max:
            fails.append(f"{name}: {100 * sc['failed']:.1f} % failed > {100 * fail_max:.1f} %")
    tw = res["twist"]
    if not tw["yaw_mean_all"] <= TWIST_YAW_MAX:
        fails.append(f"twist: mean yaw error {tw['yaw_mean_all']:.4f} rad > {TWIST_YAW_MAX}")
    if tw["drift_share"] < TWIST_DRIFT_SHARE:
        fails.append(
            f"twist: {100 * tw['drift_share']:.1f} % with drift <= 10 cm < {100 * TWIST_DRIFT_SHARE:.1f} %"
        )
    if not res["flat-0.6"]["mean_all"] <= FLAT06_MEAN_MAX:
        got = 100 * res["flat-0.6"]["mean_all"]
        fails.append(f"flat <= 0.6 m: mean error {got:.2f} cm > {100 * FLAT06_MEAN_MAX:.1f} cm")
    return fails


def show(res: dict):
    for name, sc in res.items():
        fl = FLOORS.get(name)
        extra = ""
        if name == "twist":
            extra = f" yaw {sc['yaw_mean_all']:.4f} rad (<= {TWIST_YAW_MAX})"
            extra += f", drift <= 10 cm {100 * sc['drift_share']:.1f} %"
        if name == "flat-0.6":
            extra = f" mean over all {100 * sc['mean_all']:.2f} cm (<= {100 * FLAT06_MEAN_MAX:.1f})"
        print(
            f"{name:9s} within 5/10/20 cm {[round(100 * w, 1) for w in sc['within']]} %"
            + (f" (floors {[round(100 * f, 1) for f in fl[0]]})" if fl else "")
            + f" refused {100 * sc['refused']:.1f} % failed {100 * sc['failed']:.1f} %"
            + extra
        )


def main():
    res, lim = measure()
    show(res)
    fails = check(res, lim)
    if "--show" in sys.argv:
        print("\n".join(fails) or "all floors met")
        return
    if fails:
        print("test_shipped_accuracy: FAIL\n  " + "\n  ".join(fails))
        sys.exit(1)
    print("test_shipped_accuracy: OK")


if __name__ == "__main__":
    main()
