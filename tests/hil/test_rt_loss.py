"""Real-time jumps under 5 % message loss (pytest): pronk_sim + pronk_fw in --mode realtime, each
pair in its own private network namespace (train/harness/hil.py run_processes), the hand-set
jump with pronk_sim's fault injection losing LOSS of the low_states (--fault-drop: the firmware
sees a one-tick gap, the host applies the last command again) or of the low_cmds
(--fault-drop-cmd: the host applies the last command again).  The jump must complete: the
firmware reports it landed and standing again (jump_status), the event log scores landed
(pke_score_log, the environment's scoring) within LAND_TOL_M of the lockstep jump's landing
point, and the firmware's watchdog never fired before the host stopped.  A run that fails its
check while the host itself missed its pace (an overloaded shared machine) is void and flown
again (tests/hil/rt_retry.py), 3 runs at most, then the case is skipped.

Run: .venv/bin/python -m pytest tests/hil/test_rt_loss.py -q   (make test_rt_loss, ~10 s)
"""

from __future__ import annotations

import math
import os
import re
import sys
import tempfile

import pytest
from rt_retry import realtime_case

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train import contracts  # noqa: E402
from train.harness import hil  # noqa: E402
from train.protocol import RESULT_LANDED  # noqa: E402
from train.robots import HANDSET, HANDSET_TARGET  # noqa: E402

LOSS = 0.05  # per-tick probability of a lost message
DURATION_S = 3.0  # the jump lands and stands again by ~2.2 s
LAND_TOL_M = 0.03  # landing point vs the lockstep (loss-free) jump
FW_RESULT_LANDED = contracts.enum_value("result", "landed")
pytestmark = pytest.mark.skipif(
    not hil.have_netns(), reason="no network namespace (unshare --net fails here)"
)


def fly(mode, faults):
    fd, log = tempfile.mkstemp(prefix="pk_rtloss_", suffix=".lcmlog")
    os.close(fd)
    try:
        rc, out, err = hil.run_processes(
            "go1",
            HANDSET_TARGET,
            HANDSET,
            None,
            DURATION_S,
            log,
            extra_sim=faults,
            mode=mode,
            settle_ticks=500 if mode == "realtime" else 0,
            idle_exit_s=0.3,
        )
        assert rc == 0, out + err
        logd = hil.read_log(log)
    finally:
        os.unlink(log)
    return logd, out + err


@pytest.fixture(scope="module")
def lockstep_landing():
    logd, _ = fly("lockstep", [])
    s = hil.summarize(logd, HANDSET_TARGET)
    assert s["result"] == RESULT_LANDED
    return s


@pytest.mark.parametrize("flag", ["--fault-drop", "--fault-drop-cmd"])
def test_realtime_jump_lands_under_loss(lockstep_landing, flag):
    realtime_case(
        lambda: fly("realtime", [flag, str(LOSS), "--seed", "3"]),
        lambda r: check_landed(*r, lockstep_landing, flag),
        lambda r: r[1],
    )


def check_landed(logd, out, lockstep_landing, flag):
    n = int(re.search(r"faults injected (\d+)", out).group(1))
    assert n >= 0.5 * LOSS * DURATION_S * 1000, "only %d faults injected" % n
    st = [m for m in logd["jump_status"] if m.id == 1]
    landed = [m for m in st if m.result == FW_RESULT_LANDED and m.tick_stand > 0]
    assert landed, "the firmware never reported the jump landed: %s" % [
        (m.tick, m.phase, m.result) for m in st
    ]
    stand = landed[0].tick_stand
    wd = re.search(r"watchdog: no new low_state for [0-9.]+ ms after tick (\d+)", out)
    assert wd is None or int(wd.group(1)) >= DURATION_S * 1000 - 1, "watchdog fired mid-run: " + wd.group(0)
    s = hil.summarize(logd, HANDSET_TARGET)
    d = math.hypot(s["ach_x"] - lockstep_landing["ach_x"], s["ach_y"] - lockstep_landing["ach_y"])
    m = re.search(r"missed deadlines (\d+)", out)
    print(
        "realtime %s %.0f %%: %d faults, landed, standing at tick %d, %.1f cm from the lockstep "
        "landing, %s missed deadlines" % (flag, 100 * LOSS, n, stand, 100 * d, m.group(1) if m else "?")
    )
    assert s["result"] == RESULT_LANDED, s
    assert d <= LAND_TOL_M, "landed %.3f m from the lockstep jump" % d
