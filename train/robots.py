"""Robot constants the Python side needs, read from the firmware's C parameter files.

The firmware (firmware/core/robots/<robot>.c, struct pk_robot_t in pk_robot.h) is the single
source of truth for action ranges, the target envelope and the stance geometry; this module
parses the C initializer so the two can never disagree.  If the struct layout changes and the
parse fails, a hard-coded Go1 copy is used and a warning printed.

Action order (pk_action_index_t): T_th_b [s], r [m], theta [rad], r_v [m/s], theta_v [rad],
roll, pitch, yaw [rad], droll, dpitch, dyaw [rad/s], k [-], d [m].
"""
from __future__ import annotations

import dataclasses
import os
import re
import warnings

import numpy as np

ACTION_NAMES = ("T_th", "r", "theta", "r_v", "theta_v", "roll", "pitch", "yaw",
                "droll", "dpitch", "dyaw", "k", "d")
ACTION_DIM = 13
TARGET_NAMES = ("dx", "dy", "dz", "droll", "dpitch", "dyaw")
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Hand-tuned 0.3 m forward jump of the Go1 (physical action, pk_action_index_t order):
# T_th_b 0.7 s, lift-off r 0.35 m at 77 deg, 1.45 m/s at 57 deg, level, no explosive segment
# (the firmware rig's A_GOOD, tests/firmware/test_jump.c; r 0.36 plans the calves inside the
# predictive check's joint margin).  Used by `make hil-demo HANDSET=1`, the timing recording,
# bench-env and the warm start's first search.
HANDSET = [0.7, 0.35, 1.35, 1.45, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
HANDSET_TARGET = [0.3, 0.0, 0.0, 0.0, 0.0, 0.0]

# Top-level initializer elements of pk_robot_t, in declaration order (pk_robot.h).
_FIELDS = ("name", "mass", "com_offset", "hip_pos", "hip_offset", "thigh_len", "calf_len",
           "foot_radius", "q_min", "q_max", "dq_max", "tau_max", "q_stand", "q_retract",
           "stand_height", "gain_stand", "gain_thrust", "gain_flight", "gain_landing",
           "gain_damping", "touchdown_force", "touchdown_debounce", "liftoff_force",
           "ws_xy_max", "ws_z_min", "ws_z_max", "leg_reach_min", "leg_reach_max",
           "action_min", "action_max", "target_min", "target_max", "max_liftoff_speed",
           "touchdown_min_feet", "knee_clearance", "torque_margin", "check_q_margin",
           "check_dq_frac", "shorten_dq_frac", "step_margin", "step_clear", "land_kv",
           "land_kw", "stop_acc", "land_min_feet", "housing_radius")


@dataclasses.dataclass(frozen=True)
class Robot:
    """Robot constants (SI units)."""
    name: str
    mass: float                 # [kg]
    com_offset: np.ndarray      # CoM in the base frame at the stand pose [m]
    stand_height: float         # base origin above the support at q_stand [m]
    action_min: np.ndarray      # (13,) physical lower bounds
    action_max: np.ndarray      # (13,) physical upper bounds
    target_min: np.ndarray      # (6,) command envelope
    target_max: np.ndarray
    max_liftoff_speed: float    # [m/s] feasibility limit of the planned |v_lo|
    ws_xy_max: float = 0.15     # singularity box half-width [m]
    ws_z_min: float = 0.15      # [m]
    ws_z_max: float = 0.40      # [m]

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


def _tokenize_initializer(text: str):
    """Parse a C brace initializer body into nested python lists of floats/strings."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    toks = re.findall(r'\{|\}|"[^"]*"|[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?f?|[A-Za-z_]\w*', text)
    stack = [[]]
    for t in toks:
        if t == "{":
            stack.append([])
        elif t == "}":
            top = stack.pop()
            stack[-1].append(top)
        elif t.startswith('"'):
            stack[-1].append(t.strip('"'))
        elif re.match(r"[-+]?[\d.]", t):
            stack[-1].append(float(t.rstrip("f")))
        else:
            stack[-1].append(t)  # macro name (HX, HY)
    return stack[0]


def parse_robot_c(path: str) -> dict:
    """Read the pk_robot_t initializer from a firmware robot C file into a field dict."""
    with open(path) as f:
        src = f.read()
    m = re.search(r"pk_robot_t\s+\w+\s*=\s*(\{.*\})\s*;", src, flags=re.S)
    if not m:
        raise ValueError(f"no pk_robot_t initializer in {path}")
    items = _tokenize_initializer(m.group(1))[0]
    if len(items) != len(_FIELDS):
        raise ValueError(f"{path}: {len(items)} top-level fields, expected {len(_FIELDS)}")
    return dict(zip(_FIELDS, items))


_GO1_FALLBACK = dict(
    name="go1", mass=13.0994, com_offset=[0.0115, 0.0016, -0.0237], stand_height=0.3215,
    action_min=[0.4, 0.20, 0.785398, 0.5, 0.523599, -0.523599, -0.523599, -0.785398,
                -1.0, -1.0, -4.0, 1.0, 0.0],
    action_max=[1.0, 0.40, 1.570796, 5.0, 1.570796, 0.523599, 0.523599, 0.785398,
                1.0, 1.0, 4.0, 3.0, 0.3],
    target_min=[-0.6, -0.6, -0.4, -0.2618, -0.2618, -1.5708],
    target_max=[1.2, 0.6, 0.4, 0.2618, 0.2618, 1.5708],
    max_liftoff_speed=2.6, ws_xy_max=0.15, ws_z_min=0.15, ws_z_max=0.40)

_CACHE: dict = {}


def get_robot(name: str = "go1") -> Robot:
    """Robot constants by name ("go1" | "aliengo"), parsed from firmware/core/robots/NAME.c."""
    if name in _CACHE:
        return _CACHE[name]
    path = os.path.join(REPO_ROOT, "firmware", "core", "robots", f"{name}.c")
    try:
        d = parse_robot_c(path)
    except (OSError, ValueError) as e:
        if name != "go1":
            raise
        warnings.warn(f"robots: using the built-in Go1 copy ({e})")
        d = _GO1_FALLBACK
    arr = lambda k: np.asarray(d[k], dtype=np.float64)
    rb = Robot(name=name, mass=float(d["mass"]), com_offset=arr("com_offset"),
               stand_height=float(d["stand_height"]), action_min=arr("action_min"),
               action_max=arr("action_max"), target_min=arr("target_min"),
               target_max=arr("target_max"), max_liftoff_speed=float(d["max_liftoff_speed"]),
               ws_xy_max=float(d["ws_xy_max"]), ws_z_min=float(d["ws_z_min"]),
               ws_z_max=float(d["ws_z_max"]))
    _CACHE[name] = rb
    return rb
