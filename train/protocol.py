"""What the two harnesses share: the in-process environment (train/harness/envlib.py over
libpronk_env.so, train/env/pke_env.c) and the LCM runner (train/harness/hil.py, pronk_sim +
pronk_fw), so that both fly and report a jump the same way and neither imports the other.

  channels()          LCM channel names, parsed from msgs/pronk_channels.h (defined there only)
  SETTLE_TICKS        the command tick: the firmware stands this long before the jump
  AFTER_STAND_TICKS   measuring goes on this long after the firmware reports standing
  REASONS             pk_reason_t names in enum order; REASON_NO_SCENE the harness's own code
  reason_name(code)   the name of a summary's `reason`
  RESULT_NAMES, RESULT_LANDED, ...   the episode outcome (a summary's `result`)
"""

from __future__ import annotations

import os

from .contracts import REPO_ROOT, constant, enum_names, enum_value

CHANNELS_H = os.path.join(REPO_ROOT, "msgs", "pronk_channels.h")

# The command tick and the measuring tail, defined in the environment library (pke_env.c)
SETTLE_TICKS = int(constant("settle_ticks"))
AFTER_STAND_TICKS = int(constant("after_stand_ticks"))


def channels() -> dict[str, str]:
    """Channel names from msgs/pronk_channels.h (the one place they are defined)."""
    ch = {}
    with open(CHANNELS_H) as f:
        for line in f:
            p = line.split()
            if len(p) >= 3 and p[0] == "#define" and p[1].startswith("PRONK_CH_"):
                ch[p[1][len("PRONK_CH_") :].lower()] = p[2].strip('"')
    return ch


# pk_reason_t names in enum order (PK_REASON_LIST in firmware/core/include/pronk/pk_codes.h)
REASONS = enum_names("reason")
# Harness reason (train/env/pke_scene.h PKE_REASON_NO_SCENE): a step target no static scene
# realises (the landing footprint overlaps the start footprint); reported rejected, not flown.
REASON_NO_SCENE = int(constant("reason_no_scene"))


def reason_name(code) -> str:
    code = int(code)
    if code == REASON_NO_SCENE:
        return "no_static_scene"
    return REASONS[code] if 0 <= code < len(REASONS) else str(code)


# Episode outcome, a summary's `result` (PKE_OUTCOME_LIST in train/env/pke_env.h)
RESULT_NAMES = dict(enumerate(enum_names("outcome")))
RESULT_LANDED = enum_value("outcome", "landed")
RESULT_REJECTED = enum_value("outcome", "rejected")
RESULT_FAILED = enum_value("outcome", "failed")
RESULT_NO_TOUCHDOWN = enum_value("outcome", "not_settled")
