"""HIL integration test: the hand-set 0.3 m forward jump over LCM.

pronk_sim + pronk_fw in lockstep (udpm ttl=0 in a private network namespace). Checks:
  - the robot lifts off (all feet unloaded in flight), lands on its four feet with no non-foot
    contact, and stands again within 1 s of touchdown;
  - it lands within 10 cm of the firmware's ballistic prediction (CoM parabola from the plan,
    compared with the CoM at touchdown shifted by the start CoM offset);
  - the same action run in-process (libpronk_env, pke_run_traj) gives a bit-identical
    trajectory: joint positions of every low_state and q_des of every low_cmd; batched
    in-process runs (settled snapshot per worker) give the same summary.
Run: .venv/bin/python tests/hil/test_hil.py
"""

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train.harness import hil  # noqa: E402
from train.harness.envlib import Env  # noqa: E402
from train.protocol import RESULT_LANDED  # noqa: E402


def main():
    target, action = hil.HANDSET_TARGET, hil.HANDSET
    summ, log, logd, _ = hil.run_jump_lcm("go1", target, action=action, duration=3.0)
    os.unlink(log)
    st = [m for m in logd["jump_status"] if m.id == 1]
    last = st[-1]
    print(
        "HIL: result %d ach x %.4f y %.4f xy_err %.4f"
        % (summ["result"], summ["ach_x"], summ["ach_y"], summ["xy_err"])
    )
    assert summ["result"] == RESULT_LANDED, "jump did not land and stand: %s" % summ
    assert summ["nonfoot"] == 0
    assert last.tick_liftoff > 0, "no lift-off detected"
    assert last.tick_touchdown > last.tick_liftoff
    assert last.tick_stand > 0 and last.tick_stand - last.tick_touchdown <= 1000, (
        "stood again %d ticks after touchdown" % (last.tick_stand - last.tick_touchdown)
    )
    # every foot unloaded at some tick between lift-off and touchdown
    ls = {m.tick: m for m in logd["low_state"]}
    flight = [ls[k] for k in range(last.tick_liftoff, last.tick_touchdown) if k in ls]
    assert any(max(m.foot_force) < 1.0 for m in flight), "feet never all unloaded"
    # touchdown on four feet: all four loaded within 50 ms of the touchdown tick
    td = [ls[k] for k in range(last.tick_touchdown, last.tick_touchdown + 50) if k in ls]
    assert any(min(m.foot_force) > 10.0 for m in td), "not all four feet loaded at touchdown"
    # landing vs ballistic prediction (stance frame: origin below the start CoM)
    gt = {m.tick: m for m in logd["ground_truth"]}
    g0, gtd = gt[hil.SETTLE_TICKS], gt[last.tick_touchdown]
    com_td = [gtd.com_pos[0] - g0.com_pos[0], gtd.com_pos[1] - g0.com_pos[1]]
    err = math.hypot(com_td[0] - last.landing_pos[0], com_td[1] - last.landing_pos[1])
    print(
        "CoM at touchdown (%.4f, %.4f), ballistic prediction (%.4f, %.4f): %.4f m apart"
        % (com_td[0], com_td[1], last.landing_pos[0], last.landing_pos[1], err)
    )
    assert err < 0.10, "landed %.3f m from the ballistic prediction" % err

    # in-process run of the same jump: bit-identical joint trajectory
    env = Env("go1", n_threads=1)
    rows, s2 = env.run_traj(
        np.array(target, np.float32), np.array(action, np.float32), mode=1, max_ticks=3000
    )
    Q = np.stack([rows["q%d" % k] for k in range(12)], 1).astype(np.float32)
    QD = np.stack([rows["qd%d" % k] for k in range(12)], 1).astype(np.float32)
    lc = {m.tick: m for m in logd["low_cmd"]}
    n = 0
    for i, kf in enumerate(rows["tick"]):
        k = int(kf)
        if k not in ls or k not in lc:
            continue
        q_lcm = np.array(ls[k].q, np.float32)
        qd_lcm = np.array(lc[k].q_des, np.float32)
        assert np.array_equal(q_lcm, Q[i]), "q differs at tick %d: %s vs %s" % (k, q_lcm, Q[i])
        assert np.array_equal(qd_lcm, QD[i]), "q_des differs at tick %d" % k
        n += 1
    print(
        "in-process vs LCM: %d ticks bit-identical (q and q_des); in-process ach x %.4f y %.4f"
        % (n, s2["ach_x"], s2["ach_y"])
    )
    assert n > 1500, "compared only %d ticks" % n
    assert abs(s2["ach_x"] - summ["ach_x"]) < 1e-5 and abs(s2["ach_y"] - summ["ach_y"]) < 1e-5
    # batched runs restart flat episodes from a per-worker settled snapshot: same numbers
    b = env.run(
        np.array([target] * 3, np.float32), np.array([action] * 3, np.float32), mode=1, max_ticks=3000
    )
    for f in ("ach_x", "ach_y", "ach_yaw", "xy_err", "ticks"):
        assert np.all(b[f] == np.float32(s2[f])), "batched %s %s != fresh %s" % (f, b[f], s2[f])
    print("batched (settled-snapshot) episodes equal the fresh episode: ach_x %.6f" % b["ach_x"][0])
    print("test_hil: OK")


if __name__ == "__main__":
    main()
