"""Jump targets: the training sampler, the feasibility predicate, observations, eval sets.

A target is a row (dx, dy, dz, droll, dpitch, dyaw): displacement of the landing point
relative to the start stance in the heading frame [m], and the desired change of the trunk
orientation (ZYX Euler) [rad].
"""

from __future__ import annotations

import ctypes
import os

import numpy as np

from ..robots import ACTION_INDEX

_LIB = None


def _scene_lib():
    """libpronk_env.so for pke_target_feasible, or None when it is not built."""
    global _LIB
    if _LIB is None:
        from ..harness.envlib import lib_path

        path = lib_path()
        _LIB = ctypes.CDLL(path) if os.path.exists(path) else False
    return _LIB or None


# Default sampling region (thesis 4): ranges are [lo, hi] per target component.
DEFAULT_REGION = {
    "dx": [-0.6, 1.2],
    "dy": [-0.6, 0.6],
    "dz": [-0.4, 0.4],
    "droll": [0.0, 0.0],
    "dpitch": [0.0, 0.0],
    "dyaw": [-np.pi / 2, np.pi / 2],
}

# Parameters of feasible(): tune these to match what the scene builder / firmware accept.
DEFAULT_FEASIBILITY = {
    "dz_flat_tol": 0.02,  # |dz| below this is a flat jump (no platform) [m]
    "min_dist_up": 0.25,  # a platform jump up needs this horizontal distance [m]
    "min_dist_down": 0.25,  # ... and a jump down this much [m]
    "max_dist_height": 1.2,  # horizontal range cap for platform jumps [m]
}


def feasible(t, params: dict | None = None, robot: str = "go1") -> np.ndarray:
    """Boolean mask: which targets (n, 6) the scene builder can realise.

    When build/lib/libpronk_env.so exists this is the scene builder's own predicate
    (pke_target_feasible: the start and landing footprints must lie on either side of a
    straight step edge, each 5 cm clear of it, train/env/pke_scene.c), so the sampler and
    the environment never disagree.
    The parametric rule below is the fallback without the library (fake env, tests).

    A platform jump (|dz| > dz_flat_tol) needs the landing point off the start support, i.e.
    a minimum horizontal distance (min_dist_up for dz > 0, min_dist_down for dz < 0) and at
    most max_dist_height.  Flat jumps are always feasible here (the firmware's envelope
    check is separate).
    """
    p = dict(DEFAULT_FEASIBILITY, **(params or {}))
    t = np.atleast_2d(np.asarray(t, dtype=np.float64))
    lib = _scene_lib()
    if lib is not None and not p.get("parametric", False):
        tf = np.ascontiguousarray(t, np.float32)
        fp = ctypes.POINTER(ctypes.c_float)
        return np.array(
            [bool(lib.pke_target_feasible(robot.encode(), row.ctypes.data_as(fp))) for row in tf], dtype=bool
        )
    h = np.hypot(t[:, 0], t[:, 1])
    dz = t[:, 2]
    flat = np.abs(dz) <= p["dz_flat_tol"]
    up_ok = (dz > 0) & (h >= p["min_dist_up"]) & (h <= p["max_dist_height"])
    down_ok = (dz < 0) & (h >= p["min_dist_down"]) & (h <= p["max_dist_height"])
    return flat | up_ok | down_ok


def sample_targets(
    rng: np.random.Generator,
    n: int,
    region: dict | None = None,
    exclude_infeasible: bool = True,
    feas_params: dict | None = None,
    p_flat: float = 0.0,
) -> np.ndarray:
    """n targets uniform in `region`; infeasible ones are resampled when asked.

    p_flat: probability that a target's dz is forced to 0 (flat jumps are the common case).
    """
    reg = dict(DEFAULT_REGION, **(region or {}))
    lo = np.array([reg[k][0] for k in ("dx", "dy", "dz", "droll", "dpitch", "dyaw")])
    hi = np.array([reg[k][1] for k in ("dx", "dy", "dz", "droll", "dpitch", "dyaw")])
    out = np.empty((0, 6))
    while len(out) < n:
        m = max(2 * (n - len(out)), 16)
        t = lo + rng.random((m, 6)) * (hi - lo)
        if p_flat > 0:
            t[rng.random(m) < p_flat, 2] = 0.0
        if exclude_infeasible:
            t = t[feasible(t, feas_params)]
        out = np.concatenate([out, t])
    return out[:n].astype(np.float32)


def euler_zyx_to_quat(roll, pitch, yaw) -> np.ndarray:
    """ZYX Euler (R = Rz(yaw) Ry(pitch) Rx(roll)) -> quaternion (w, x, y, z), shape (..., 4)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def observation(t) -> np.ndarray:
    """Policy observation (n, 10): dx dy dz droll dpitch dyaw, quat(w x y z) of the target rotation
    (PK_OBS_DIM, pk_policy_obs)."""
    t = np.atleast_2d(np.asarray(t, dtype=np.float64))
    q = euler_zyx_to_quat(t[:, 3], t[:, 4], t[:, 5])
    return np.concatenate([t, q], axis=1).astype(np.float32)


# Mirror about the heading frame's x-z plane (y -> -y): the Go1 and the Aliengo are left-right
# symmetric (kinematics, limits, gains; CoM y offset < 1 mm), so a jump to (dx, -dy, dz, -droll,
# dpitch, -dyaw) is the mirror image of a jump to (dx, dy, dz, droll, dpitch, dyaw), flown with
# the thrust's roll, yaw and their rates negated (raw indices of pk_action_index_t; their
# physical ranges are symmetric about 0, so negating raw negates the physical value:
# tests/train/test_hindsight.py checks the ranges of both robots).
MIRROR_TARGET = np.array([1, -1, 1, -1, 1, -1], np.float32)
MIRROR_RAW_NEGATED = tuple(ACTION_INDEX[n] for n in ("roll", "yaw", "droll", "dyaw"))


def mirror_pairs(targets, raw):
    """Mirror images (targets (n, 6), raw actions (n, 13)) of (target, raw action) pairs."""
    mt = np.asarray(targets, np.float32) * MIRROR_TARGET
    mraw = np.array(raw, np.float32, copy=True)
    mraw[:, list(MIRROR_RAW_NEGATED)] *= -1.0
    return mt, mraw


# ---------------------------------------------------------------- evaluation sets
EVAL_SETS = (
    "flat-0.6",
    "flat-0.9",
    "flat-disk-0.9",
    "height",
    "height-0.75",
    "twist",
    "forward",
    "omni",
    "flat",
    "steps",
)


def eval_set(
    name: str, n: int, seed: int = 0, feas_params: dict | None = None, robot: str = "go1"
) -> np.ndarray:
    """Fixed-seed evaluation targets (n, 6).

    flat-0.6: flat, omnidirectional, horizontal distance <= 0.6 m, dyaw 0
    flat-0.9: flat, distance in [0.6, 0.9] m
    flat-disk-0.9: flat, distance <= 0.9 m (e.g. the map of --max-shorten's landing points)
    height:   dz in [-0.4, +0.2] m on real static steps; horizontal distance <= 0.5 m (the
              acceptance set) and far enough that the start and landing footprints sit on
              either side of a straight step edge with 5 cm clearance, the legs of the
              robot on the ground below the box top included (an in-place up/down jump
              cannot exist on static terrain: Go1 sideways >= 0.462 m, forward up / back
              down >= 0.584 m, back up / forward down 0.60-0.68 m as its knees point back,
              so within 0.5 m only sideways steps exist)
    height-0.75: the same within 0.75 m (the set of the first shipped policy's report)
    twist:    in place, dyaw in [-pi/2, pi/2]
    forward:  dx in [0, 1.2], dy in [-0.3, 0.3], flat
    omni:     the whole training region (feasible targets only)
    flat:     the whole flat region: dx in [-0.6, 1.2], dy in [-0.6, 0.6], dyaw 0
    steps:    dx, dy as flat, dz in [-0.4, 0.4] (|dz| > 0.02), only targets where a static
              step box can exist for `robot` (the scene builder's predicate)
    """
    rng = np.random.default_rng(seed)
    if name == "twist":
        t = np.zeros((n, 6))
        t[:, 5] = rng.uniform(-np.pi / 2, np.pi / 2, n)
        return t.astype(np.float32)
    if name == "forward":
        t = np.zeros((n, 6))
        t[:, 0] = rng.uniform(0, 1.2, n)
        t[:, 1] = rng.uniform(-0.3, 0.3, n)
        return t.astype(np.float32)
    if name == "omni":
        return sample_targets(rng, n, feas_params=feas_params)
    out = np.empty((0, 6))
    while len(out) < n:
        m = 4 * n
        t = np.zeros((m, 6))
        t[:, 0] = rng.uniform(-0.6, 1.2, m)
        t[:, 1] = rng.uniform(-0.6, 0.6, m)
        h = np.hypot(t[:, 0], t[:, 1])
        if name == "flat-0.6":
            keep = h <= 0.6
        elif name == "flat-0.9":
            keep = (h >= 0.6) & (h <= 0.9)
        elif name == "flat-disk-0.9":
            keep = h <= 0.9
        elif name == "flat":
            keep = np.ones(m, bool)
        elif name == "steps":
            t[:, 2] = rng.uniform(-0.4, 0.4, m)
            keep = (np.abs(t[:, 2]) > 0.02) & feasible(t, feas_params, robot)
        elif name in ("height", "height-0.75"):
            t[:, 2] = rng.uniform(-0.4, 0.2, m)
            keep = (
                feasible(t, feas_params)
                & (np.abs(t[:, 2]) > 0.02)
                & (h <= (0.5 if name == "height" else 0.75))
            )
        else:
            raise ValueError(f"unknown eval set {name!r}; one of {EVAL_SETS}")
        out = np.concatenate([out, t[keep]])
    return out[:n].astype(np.float32)
