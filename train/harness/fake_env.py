"""TEST DOUBLE of libpronk_env.so: a cheap deterministic analytic jump model.

NEVER use it for shipped numbers.  It exists so the training loop, search and tests can run
before (or without) the real in-process environment.  Same interface as train.harness.envlib.Env:
run(targets, actions, mode, raw_clip, max_ticks) -> dict of (n,) arrays by summary field name.

Model (stance frame, origin on the support below the start CoM, SI units):
  lift-off position  c = r (cos th cos az, cos th sin az, sin th) + d u
  lift-off velocity  v = k r_v (cos th_v cos az, cos th_v sin az, sin th_v),  u = v/|v|
  a smooth, deterministic "tracking loss" (speed shrinks with k and short T_th, pitch tilts
  the velocity), ballistic flight to the landing CoM height, a slide after touchdown.
  Rejected (result 1) when |v| > max_liftoff_speed, the lift-off leaves the singularity box or
  the parabola never reaches the landing height; failed (2) for large lift-off roll/pitch or
  a hard landing; no touchdown (3) if the flight outlasts max_ticks.
"""

from __future__ import annotations

import numpy as np

from ..contracts import enum_value
from ..learn.prior import ballistic_prior
from ..learn.reward import RESULT_FAILED, RESULT_LANDED, RESULT_NO_TOUCHDOWN, RESULT_REJECTED
from ..robots import get_robot

G = 9.81
FIELDS = (
    "result",
    "reason",
    "ach_x",
    "ach_y",
    "ach_z",
    "ach_roll",
    "ach_pitch",
    "ach_yaw",
    "xy_err",
    "pos_err",
    "yaw_err",
    "orient_err",
    "touchdown",
    "td_x",
    "td_y",
    "td_z",
    "td_angvel",
    "bounce",
    "c_qlim",
    "c_dqlim",
    "c_tau",
    "c_fric",
    "c_unil",
    "c_sing",
    "lo_pos_err",
    "lo_orient_err",
    "lo_vel_err",
    "lo_angvel_err",
    "nonfoot",
    "fall",
    "ticks",
    "max_torque_ratio",
    "max_speed_ratio",
    "joint_limit_margin",
    "pred_x",
    "pred_y",
)
TRAJ_COLS = ("tick", "x", "y", "z", "roll", "pitch", "yaw", "phase")
# pk_reason_t values used here, by name (pk_codes.h, exported by the environment library)
R_BALLISTIC, R_WORKSPACE, R_TORQUE = (
    enum_value("reason", r) for r in ("ballistic", "workspace", "torque_limit")
)


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


class FakeEnv:
    """Analytic test double with the interface of train.harness.envlib.Env."""

    is_fake = True

    def __init__(self, robot: str = "go1", n_threads: int = 1, **_):
        self.robot_name = robot
        self.robot = get_robot(robot)
        self.fields = FIELDS
        self.traj_cols = TRAJ_COLS
        self.episodes = 0

    def set_perturbation(self, **kw):
        """The real env's robot that is not the model: the test double has no physics to
        perturb, so only the nominal robot (no arguments) is accepted."""
        if kw:
            raise ValueError("the test double cannot perturb the robot (needs libpronk_env.so)")

    def set_land_min_feet(self, n: int):
        """Accepted for the real env's training knob; the test double has no landing model."""
        if int(n) not in (0, 2, 3, 4):
            raise ValueError(f"land_min_feet {n} not in 0 (robot default), 2, 3, 4")

    def close(self):
        pass

    def run(self, targets, actions=None, mode: int = 0, raw_clip: float = 5.0, max_ticks: int = 2000) -> dict:
        t = np.atleast_2d(np.asarray(targets, dtype=np.float64))
        n = len(t)
        rb = self.robot
        if mode == 2:
            a = ballistic_prior(t, rb)
        else:
            a = np.atleast_2d(np.asarray(actions, dtype=np.float64))
            a = rb.raw_to_phys(a, raw_clip) if mode == 0 else np.clip(a, rb.action_min, rb.action_max)
        self.episodes += n
        T_th, r, th, rv, thv, roll, pitch, yaw, droll, dpitch, dyawr, k, d = a.T
        dx, dy, dz = t[:, 0], t[:, 1], t[:, 2]
        az = np.where((np.abs(dx) < 1e-5) & (np.abs(dy) < 1e-5), 0.0, np.arctan2(dy, dx))
        ca, sa = np.cos(az), np.sin(az)
        ub = np.stack([np.cos(thv) * ca, np.cos(thv) * sa, np.sin(thv)], 1)
        c = np.stack([r * np.cos(th) * ca, r * np.cos(th) * sa, r * np.sin(th)], 1) + d[:, None] * ub
        v_plan = (k * rv)[:, None] * ub
        speed = k * rv
        # planned-lift-off checks (the firmware's feasibility check)
        res = np.full(n, float(RESULT_LANDED))
        reason = np.zeros(n)
        horiz = np.hypot(c[:, 0], c[:, 1])
        bad_ws = (horiz > rb.ws_xy_max) | (c[:, 2] > rb.ws_z_max) | (c[:, 2] < rb.ws_z_min)
        bad_v = speed > rb.max_liftoff_speed
        # tracking loss: a smooth deterministic distortion of the planned lift-off velocity
        eff = 1.0 - 0.06 * (k - 1.0) - 0.08 * (1.0 - T_th) - 0.04 * np.maximum(speed - 1.8, 0)
        tilt = 0.25 * pitch + 0.05 * np.sin(2 * az)  # [rad] pitch tilts the velocity
        v = v_plan * eff[:, None]
        vh = np.hypot(v[:, 0], v[:, 1])
        vz = v[:, 2]
        cvh, svh = np.cos(-tilt), np.sin(-tilt)
        vh, vz = vh * cvh - vz * svh, vh * svh + vz * cvh
        lat = 0.03 * roll + 0.02 * np.sin(az)  # lateral velocity [m/s]
        vx = vh * ca - lat * sa
        vy = vh * sa + lat * ca
        z_land = rb.com_height + dz
        disc = vz**2 - 2 * G * (z_land - c[:, 2])
        bad_ball = disc < 0
        tf = (vz + np.sqrt(np.maximum(disc, 0))) / G
        # predicted (planned) landing
        pz = v_plan[:, 2]
        pdisc = np.maximum(pz**2 - 2 * G * (z_land - c[:, 2]), 0)
        ptf = (pz + np.sqrt(pdisc)) / G
        pred_x = c[:, 0] + v_plan[:, 0] * ptf
        pred_y = c[:, 1] + v_plan[:, 1] * ptf
        # touchdown and slide
        td_x = c[:, 0] + vx * tf
        td_y = c[:, 1] + vy * tf
        slide = 0.06 + 0.02 * (1 - T_th)  # [s] effective slide time
        ach_x = td_x + slide * vx
        ach_y = td_y + slide * vy
        ach_yaw = _wrap(yaw * 0.95 + dyawr * tf * 0.85)
        ach_roll = 0.2 * (roll + droll * tf)
        ach_pitch = 0.2 * (pitch + dpitch * tf)
        T_e = np.where((d > 0) & (k > 1), 2 * d / np.maximum(rv + k * rv, 1e-6), 0.0)
        t_thrust = T_th + T_e
        ticks = np.ceil((t_thrust + tf + 0.5) * 1000)
        hard = (
            (np.abs(roll) > 0.35)
            | (np.abs(pitch) > 0.35)
            | (np.hypot(vx, vy) > 2.8)
            | (np.abs(droll) > 0.9)
            | (np.abs(dpitch) > 0.9)
        )
        no_td = (t_thrust + tf) * 1000 > max_ticks
        res[hard] = RESULT_FAILED
        res[no_td] = RESULT_NO_TOUCHDOWN
        res[bad_ball] = RESULT_REJECTED
        reason[bad_ball] = R_BALLISTIC
        res[bad_v] = RESULT_REJECTED
        reason[bad_v] = R_TORQUE
        res[bad_ws] = RESULT_REJECTED
        reason[bad_ws] = R_WORKSPACE
        landed = res == RESULT_LANDED
        flew = (res == RESULT_LANDED) | (res == RESULT_FAILED)
        ach_x = np.where(flew, ach_x, 0.0)
        ach_y = np.where(flew, ach_y, 0.0)
        ach_z = np.where(landed, dz, 0.0)
        ach_yaw = np.where(flew, ach_yaw, 0.0)
        exy = np.hypot(ach_x - dx, ach_y - dy)
        ez = ach_z - dz
        q_err = np.abs(_wrap(ach_yaw - t[:, 5]))
        ori = np.sqrt(q_err**2 + (ach_roll - t[:, 3]) ** 2 + (ach_pitch - t[:, 4]) ** 2)
        thrust_ticks = t_thrust * 1000
        out = {
            "result": res,
            "reason": reason,
            "ach_x": ach_x,
            "ach_y": ach_y,
            "ach_z": ach_z,
            "ach_roll": ach_roll,
            "ach_pitch": ach_pitch,
            "ach_yaw": ach_yaw,
            "xy_err": exy,
            "pos_err": np.hypot(exy, ez),
            "yaw_err": q_err,
            "orient_err": ori,
            "touchdown": flew.astype(float),
            "td_x": td_x,
            "td_y": td_y,
            "td_z": z_land,
            "td_angvel": np.abs(dyawr) * 0.3 + np.abs(droll) + np.abs(dpitch),
            "bounce": np.hypot(ach_x - td_x, ach_y - td_y) * 0.5,
            "c_qlim": np.zeros(n),
            "c_dqlim": thrust_ticks * np.maximum(speed - 2.2, 0) * 2,
            "c_tau": thrust_ticks * np.maximum(speed - 2.0, 0) * 5,
            "c_fric": thrust_ticks * np.maximum(np.cos(thv) * speed - 1.6, 0) * 20,
            "c_unil": np.zeros(n),
            "c_sing": np.zeros(n),
            "lo_pos_err": 0.01 + 0.02 * (1 - T_th),
            "lo_orient_err": 0.02 + 0.1 * np.abs(yaw),
            "lo_vel_err": np.linalg.norm(v_plan, axis=1) * (1 - eff),
            "lo_angvel_err": 0.1 * np.abs(dyawr),
            "nonfoot": (res == RESULT_FAILED).astype(float),
            "fall": np.zeros(n),
            "ticks": ticks,
            "max_torque_ratio": np.clip(0.3 + 0.3 * speed, 0, 1.2),
            "max_speed_ratio": np.clip(0.2 + 0.3 * speed, 0, 1.2),
            "joint_limit_margin": 0.3 - 0.05 * speed,
            "pred_x": pred_x,
            "pred_y": pred_y,
        }
        not_run = res == RESULT_REJECTED
        for kf in (
            "c_dqlim",
            "c_tau",
            "c_fric",
            "lo_vel_err",
            "lo_angvel_err",
            "td_angvel",
            "bounce",
            "lo_pos_err",
            "lo_orient_err",
        ):
            out[kf] = np.where(not_run, 0.0, out[kf])
        return {kf: np.asarray(vv, dtype=np.float64) for kf, vv in out.items()}

    def run_traj(
        self,
        target,
        action=None,
        mode: int = 0,
        raw_clip: float = 5.0,
        max_ticks: int = 2000,
        max_rows: int = 4000,
    ):
        """One episode: (columns dict of a coarse straight-line trajectory, summary dict)."""
        s = self.run([target], None if action is None else [action], mode, raw_clip, max_ticks)
        m = int(min(s["ticks"][0], max_rows))
        w = np.linspace(0, 1, m)
        cols = {
            "tick": np.arange(m, dtype=float),
            "x": w * s["ach_x"][0],
            "y": w * s["ach_y"][0],
            "z": 0.3 + w * s["ach_z"][0],
            "roll": w * s["ach_roll"][0],
            "pitch": w * s["ach_pitch"][0],
            "yaw": w * s["ach_yaw"][0],
            "phase": np.zeros(m),
        }
        return cols, {kk: vv[0] for kk, vv in s.items()}
