"""Analytic (ballistic) action prior: target -> physical action, no simulation.

Used to initialise the policy (regression onto the prior costs zero episodes) and as the
start point of per-target search.  The plan: a fixed lift-off pose (r, theta) in the jumping
plane az = atan2(dy, dx); a vertical lift-off speed that gives an apex `apex_margin` above the
higher of lift-off and landing CoM heights; the horizontal speed that covers the remaining
distance in the resulting flight time; k = 1, d = 0 (no explosive segment).  Yaw: half the
target yaw at lift-off (within the action range), the rest from the yaw rate over the flight.
The simulator's tracking and landing behaviour are not modelled: learning fixes the residual.
"""

from __future__ import annotations

import numpy as np

from ..robots import ACTION_DIM, ACTION_INDEX

G = 9.81
DEFAULT_PRIOR = {
    "T_th": 0.7,  # [s]   (probed on libpronk_env, flat targets <= 0.6 m: the
    "r": 0.33,  # [m]   lift-off radius    best of a 27-point grid over
    "theta": 1.3,  # [rad] lift-off elevation  T_th, r, theta)
    "apex_margin": 0.06,  # [m] apex above max(lift-off, landing) CoM height
    "apex_per_m": 0.06,  # [m] extra apex per metre of horizontal distance
    "yaw_lo_frac": 0.0,  # share of the target yaw taken at lift-off (libpronk_env:
    # 0.5 -> half the twists rejected at joint_limit, 0 -> none)
    "speed_margin": 0.98,  # fraction of max_liftoff_speed never exceeded
}


def ballistic_prior(targets, robot, params: dict | None = None) -> np.ndarray:
    """Physical actions (n, ACTION_DIM) for targets (n, 6) (pk_action_index_t order)."""
    p = dict(DEFAULT_PRIOR, **(params or {}))
    t = np.atleast_2d(np.asarray(targets, dtype=np.float64))
    n = len(t)
    dx, dy, dz, droll, dpitch, dyaw = t.T
    D_tot = np.hypot(dx, dy)
    r, th = p["r"], p["theta"]
    x_lo = r * np.cos(th)  # horizontal offset along the plane [m]
    z_lo = r * np.sin(th)  # lift-off CoM height above the support [m]
    z_land = robot.com_height + dz  # landing CoM height [m]
    D = np.maximum(D_tot - x_lo, 0.0)  # distance still to fly [m]
    h_apex = np.maximum(z_land, z_lo) + p["apex_margin"] + p["apex_per_m"] * D_tot
    vz = np.sqrt(2 * G * (h_apex - z_lo))
    t_up = vz / G
    t_down = np.sqrt(2 * np.maximum(h_apex - z_land, 1e-6) / G)
    tf = t_up + t_down  # flight time [s]
    vh = D / tf
    speed = np.hypot(vh, vz)
    vmax = p["speed_margin"] * robot.max_liftoff_speed
    speed = np.minimum(speed, vmax)
    th_v = np.arctan2(vz, vh)
    i = ACTION_INDEX
    yaw_lo = np.clip(p["yaw_lo_frac"] * dyaw, robot.action_min[i["yaw"]], robot.action_max[i["yaw"]])
    yaw_rate = (dyaw - yaw_lo) / tf
    a = np.zeros((n, ACTION_DIM))
    a[:, i["T_th"]] = p["T_th"]
    a[:, i["r"]] = r
    a[:, i["theta"]] = th
    a[:, i["r_v"]] = speed
    a[:, i["theta_v"]] = th_v
    a[:, i["roll"]] = 0.5 * droll
    a[:, i["pitch"]] = 0.5 * dpitch
    a[:, i["yaw"]] = yaw_lo
    a[:, i["dyaw"]] = yaw_rate
    a[:, i["k"]] = 1.0
    a[:, i["d"]] = 0.0
    return np.clip(a, robot.action_min, robot.action_max)
