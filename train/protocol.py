"""What the two harnesses share: the in-process environment (train/harness/envlib.py over
libpronk_env.so, train/env/pke_env.c) and the LCM runner (train/harness/hil.py, pronk_sim +
pronk_fw), so that both fly and report a jump the same way and neither imports the other.

  channels()          LCM channel names, parsed from msgs/pronk_channels.h (defined there only)
  SETTLE_TICKS        the command tick: the firmware stands this long before the jump
  AFTER_STAND_TICKS   measuring goes on this long after the firmware reports standing
  REASONS             pk_reason_t names in enum order; REASON_NO_SCENE the harness's own code
  reason_name(code)   the name of a summary's `reason`
"""
from __future__ import annotations

import os

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHANNELS_H = os.path.join(REPO_ROOT, "msgs", "pronk_channels.h")

SETTLE_TICKS = 600          # = SETTLE_TICKS in pke_env.c: the firmware stands 0.6 s first
AFTER_STAND_TICKS = 200     # = AFTER_STAND_TICKS in pke_env.c


def channels() -> dict[str, str]:
    """Channel names from msgs/pronk_channels.h (the one place they are defined)."""
    ch = {}
    with open(CHANNELS_H) as f:
        for line in f:
            p = line.split()
            if len(p) >= 3 and p[0] == "#define" and p[1].startswith("PRONK_CH_"):
                ch[p[1][len("PRONK_CH_"):].lower()] = p[2].strip('"')
    return ch


# pk_reason_t (firmware/core/include/pronk/pk_jump.h), in enum order
REASONS = ("none", "not_finite", "out_of_envelope", "busy", "not_ready", "policy", "ballistic",
           "workspace", "joint_limit", "velocity_limit", "torque_limit", "watchdog", "fall",
           "step_clearance")
# Harness reason (train/env/pke_scene.h PKE_REASON_NO_SCENE): a step target no static scene
# realises (the landing footprint overlaps the start footprint); reported rejected, not flown.
REASON_NO_SCENE = 100


def reason_name(code) -> str:
    code = int(code)
    if code == REASON_NO_SCENE:
        return "no_static_scene"
    return REASONS[code] if 0 <= code < len(REASONS) else str(code)
