"""Robot constants the Python side needs, read from the firmware's robot struct.

The firmware (firmware/core/robots/<robot>.c, struct pk_robot_t generated from
PK_ROBOT_FIELDS in pk_robot.h) is the single source of truth for action ranges, the target
envelope and the stance geometry; the environment library exports the struct field by
field (train/contracts.py), so the two can never disagree.  Without
build/lib/libpronk_env.so this raises and says to run make.

The action vector's names and order (PK_ACTION_LIST, pk_action_index_t) and the target's
(PK_TARGET_FIELDS, pk_target_t) are exported the same way: ACTION_NAMES, ACTION_INDEX,
TARGET_NAMES below.  Importing this module needs the library.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .contracts import REPO_ROOT, enum_names, integer, robot_params  # noqa: F401  (robot_params: every field by name)

# pk_action_index_t: T_th r theta r_v theta_v roll pitch yaw droll dpitch dyaw k d
ACTION_NAMES = enum_names("action")
ACTION_DIM = integer("action_dim")
ACTION_INDEX = {name: i for i, name in enumerate(ACTION_NAMES)}  # "d" -> PK_A_D
# pk_target_t: dx dy dz [m], droll dpitch dyaw [rad]
TARGET_NAMES = enum_names("target")
TARGET_DIM = integer("target_dim")
NUM_LEGS = integer("num_legs")  # PK_NUM_LEGS (msgs/pronk_channels.h: leg and joint order)
NUM_JOINTS = integer("num_joints")  # PK_NUM_JOINTS

# Hand-tuned 0.3 m forward jump of the Go1 (physical action, pk_action_index_t order):
# T_th_b 0.7 s, lift-off r 0.35 m at 77 deg, 1.45 m/s at 57 deg, level, no explosive segment
# (the firmware rig's A_GOOD, tests/firmware/test_jump.c; r 0.36 plans the calves inside the
# predictive check's joint margin).  Used by `make hil-demo HANDSET=1`, the timing recording,
# bench-env and the warm start's first search.
HANDSET = [0.7, 0.35, 1.35, 1.45, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
HANDSET_TARGET = [0.3, 0.0, 0.0, 0.0, 0.0, 0.0]


@dataclasses.dataclass(frozen=True)
class Robot:
    """Robot constants (SI units)."""

    name: str
    mass: float  # [kg]
    com_offset: np.ndarray  # CoM in the base frame at the stand pose [m]
    stand_height: float  # base origin above the support at q_stand [m]
    action_min: np.ndarray  # (ACTION_DIM,) physical lower bounds
    action_max: np.ndarray  # (ACTION_DIM,) physical upper bounds
    target_min: np.ndarray  # (TARGET_DIM,) command envelope
    target_max: np.ndarray
    max_liftoff_speed: float  # [m/s] feasibility limit of the planned |v_lo|
    ws_xy_max: float  # singularity box half-width [m]
    ws_z_min: float  # [m]
    ws_z_max: float  # [m]

    @property
    def com_height(self) -> float:
        """Standing CoM height above the support [m]."""
        return float(self.stand_height + self.com_offset[2])

    def raw_to_phys(self, raw, raw_clip: float = 5.0) -> np.ndarray:
        """Raw policy output -> physical action: clip to [-c, c], then affine (pk_policy_scale)."""
        a = np.clip(np.asarray(raw, dtype=np.float64), -raw_clip, raw_clip)
        return self.action_min + (a + raw_clip) * (self.action_max - self.action_min) / (2 * raw_clip)

    def phys_to_raw(self, phys, raw_clip: float = 5.0) -> np.ndarray:
        """Inverse of raw_to_phys (no clipping of the physical value)."""
        p = np.asarray(phys, dtype=np.float64)
        return (p - self.action_min) * (2 * raw_clip) / (self.action_max - self.action_min) - raw_clip


_CACHE: dict = {}


def get_robot(name: str = "go1") -> Robot:
    """Robot constants by name ("go1" | "aliengo"), from the firmware's pk_robot_t."""
    if name in _CACHE:
        return _CACHE[name]
    d = robot_params(name)
    # every field by its pk_robot_t name: arrays as float64 arrays, scalars as floats
    kw = {
        f: np.asarray(d[f], np.float64) if isinstance(d[f], list) else float(d[f])
        for f in Robot.__dataclass_fields__
        if f != "name"
    }
    rb = Robot(name=name, **kw)
    _CACHE[name] = rb
    return rb
