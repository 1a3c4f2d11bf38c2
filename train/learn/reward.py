"""Reward of one jump episode computed from the environment's summary fields.

Two forms, selected by cfg["form"]:

* "thesis" (thesis eq. 3.28-3.29):
      R_lt = max(0, [ln(1 + 1/(alpha e + eps)) + beta exp(d)] (1 - e)^gamma - b)
      R    = R_lt exp(-(sum C)^2)
* "reference" (the thesis authors' implementation):
      R_target = exp(-e/0.1) exp(d/1.5)
      R        = R_target exp(-(C_run + C_final)^2 / 5)

e = landing error [m]: horizontal error plus the vertical error outside a dead zone
(reference) or the 3-D error (thesis); d = |(dx, dy, dz)| [m] = commanded jump size.
Costs C >= 0 are weights x summary values: path costs (summed over thrust ticks by the
environment, scaled by path_tick_scale = 1 ms tick / 5 ms reference control step) and
terminal costs (orientation error, lift-off tracking, bounce, touchdown angular velocity,
raw actions outside the clip).

Episodes that do not land cost (result: pke_outcome_t, PKE_OUTCOME_LIST in pke_env.h):
  1 rejected     -> -(reject_cost + reject_slope * excess): excess = the firmware's summary
                    field (pk_jump_status_t.excess) when present, else plan_excess = how far the
                    planned lift-off exceeds the speed/workspace limits, so the gradient
                    points back to feasibility;
  2 failed       -> fail_keep * R - fail_cost (non-foot contact or fall);
  3 not settled  -> -notd_cost (no touchdown, or not standing again before the episode ends).
"""

from __future__ import annotations

import copy

import numpy as np

from ..protocol import (  # noqa: F401  (re-exported: the outcome names learners score by)
    RESULT_FAILED,
    RESULT_LANDED,
    RESULT_NAMES,
    RESULT_NO_TOUCHDOWN,
    RESULT_REJECTED,
)
from ..robots import ACTION_INDEX

PATH_TERMS = ("c_qlim", "c_dqlim", "c_tau", "c_fric", "c_unil", "c_sing")
TERMINAL_TERMS = (
    "orient_err",
    "lo_pos_err",
    "lo_orient_err",
    "lo_vel_err",
    "lo_angvel_err",
    "bounce",
    "td_angvel",
    "action_limit",
)

# Weights are magnitudes (costs enter with a minus sign).  Path weights are per 5 ms
# reference control step; path_tick_scale converts the env's 1 ms tick sums.
REWARD_CONFIGS = {
    "reference": {
        "form": "reference",
        "err_scale": 0.1,  # [m] R_target = exp(-e/err_scale) ...
        "dist_scale": 1.5,  # [m] ... * exp(d/dist_scale)
        "cost_div": 5.0,  # exp(-(C)^2 / cost_div)
        "z_deadzone": 0.1,  # [m] vertical error ignored below this
        "weights": {
            "c_qlim": 0.001,
            "c_dqlim": 0.001,
            "c_tau": 0.001,
            "c_fric": 1e-4,
            "c_unil": 1e-4,
            "c_sing": 5.0,
            "orient_err": 3.5,
            "lo_pos_err": 2.0,
            "lo_orient_err": 1.0,
            "lo_vel_err": 0.2,
            "lo_angvel_err": 0.2,
            "bounce": 3.0,
            "td_angvel": 0.1,
            "action_limit": 5.0,
        },
    },
    "thesis": {
        "form": "thesis",
        "alpha": 0.5,
        "beta": 5.0,
        "gamma": 4.0,
        "bias": 1.0,
        "eps": 1e-12,
        "cost_div": 1.0,
        "z_deadzone": 0.0,  # thesis: 3-D error
        "weights": {
            "c_qlim": 0.001,
            "c_dqlim": 0.001,
            "c_tau": 0.001,
            "c_fric": 1e-4,
            "c_unil": 1e-4,
            "c_sing": 10.0,
            "orient_err": 2.0,
            "lo_pos_err": 5.0,
            "lo_orient_err": 1.0,
            "lo_vel_err": 0.1,
            "lo_angvel_err": 0.1,
            "bounce": 1.0,
            "td_angvel": 0.02,
            "action_limit": 10.0,
        },
    },
}
# "linear": for per-target search (train/learn/search.py, warm start, search-distill).  The
# exponential target terms above are flat beyond ~0.3 m of error, so a search started far from
# the target gets no signal; this form keeps one: r = -(e + orient_w * orient_err + cost_w * C)
# with C the reference-weighted constraint costs, and rejection / failure below any landing.
REWARD_CONFIGS["linear"] = dict(
    copy.deepcopy(REWARD_CONFIGS["reference"]), form="linear", orient_w=0.3, cost_w=0.02
)
COMMON = {
    "path_tick_scale": 0.2,  # env path costs are per 1 ms tick; weights per 5 ms step
    "raw_clip": 5.0,  # raw outputs outside [-raw_clip, raw_clip] cost action_limit
    "no_td_bounce": 2.0,  # [m] bounce value when there was no touchdown
    "no_td_angvel": 10.0,  # [rad/s] touchdown angular velocity value when none
    "reject_cost": 1.0,
    "reject_slope": 2.0,
    "fail_cost": 1.0,
    "fail_keep": 0.0,
    "notd_cost": 1.0,
    # a landed episode that flew a joint past its position limit or above its no-load speed
    # (summary joint_limit_margin < 0, max_speed_ratio > 1) scores as a failure, graded by how
    # far [per rad, per unit of speed ratio] (linear form only; off: the limits only as costs)
    "flown_limits": False,
    "flown_limit_slope": 10.0,
}


def reward_config(form: str = "reference", **overrides) -> dict:
    """A full reward config: the form's defaults + COMMON + overrides (weights merge)."""
    cfg = copy.deepcopy(REWARD_CONFIGS[form])
    cfg.update(copy.deepcopy(COMMON))
    w = overrides.pop("weights", None)
    cfg.update(overrides)
    if w:
        cfg["weights"].update(w)
    return cfg


def _f(summary, name, n):
    v = summary.get(name)
    return np.zeros(n) if v is None else np.asarray(v, dtype=np.float64)


def landing_error(summary: dict, targets, z_deadzone: float = 0.0) -> np.ndarray:
    """e [m] = xy error + |z error| where |z error| > z_deadzone (else 0)."""
    t = np.asarray(targets, dtype=np.float64)
    n = len(t)
    exy = _f(summary, "xy_err", n)
    ez = np.abs(_f(summary, "ach_z", n) - t[:, 2])
    ez = np.where(ez > z_deadzone, ez, 0.0)
    if z_deadzone <= 0.0 and "pos_err" in summary:
        return _f(summary, "pos_err", n)  # thesis: 3-D error as measured by the env
    return exy + ez


def action_limit_cost(raw, raw_clip: float = 5.0) -> np.ndarray:
    """Sum over the raw outputs (ACTION_DIM) of the amount outside [-raw_clip, raw_clip]."""
    raw = np.asarray(raw, dtype=np.float64)
    return np.sum(np.maximum(np.abs(raw) - raw_clip, 0.0), axis=-1)


def plan_excess(phys, robot) -> np.ndarray:
    """How far a planned lift-off exceeds the limits the firmware checks (>= 0, ~[m/s]+[m]):
    planned speed k r_v over max_liftoff_speed, horizontal lift-off offset r cos(theta) over the
    singularity box, and lift-off height r sin(theta) + d sin(theta_v) outside [z_min, z_max]."""
    a = np.atleast_2d(np.asarray(phys, dtype=np.float64))
    k, r, th, rv, th_v, d = (a[:, ACTION_INDEX[n]] for n in ("k", "r", "theta", "r_v", "theta_v", "d"))
    speed = k * rv
    horiz = r * np.cos(th) + d * np.cos(th_v)
    height = r * np.sin(th) + d * np.sin(th_v)
    return (
        np.maximum(speed - robot.max_liftoff_speed, 0.0)
        + np.maximum(horiz - robot.ws_xy_max, 0.0)
        + np.maximum(height - robot.ws_z_max, 0.0)
        + np.maximum(robot.ws_z_min - height, 0.0)
    )


def costs(summary: dict, raw, cfg: dict) -> dict:
    """Weighted cost terms (each (n,) >= 0) and their total under key "total"."""
    n = len(np.asarray(summary["result"]))
    w = cfg["weights"]
    out = {}
    for k in PATH_TERMS:
        out[k] = w[k] * cfg["path_tick_scale"] * _f(summary, k, n)
    td = _f(summary, "touchdown", n) > 0.5 if "touchdown" in summary else np.ones(n, bool)
    vals = {k: _f(summary, k, n) for k in TERMINAL_TERMS if k != "action_limit"}
    vals["bounce"] = np.where(td, vals["bounce"], cfg["no_td_bounce"])
    vals["td_angvel"] = np.where(td, vals["td_angvel"], cfg["no_td_angvel"])
    vals["action_limit"] = action_limit_cost(raw, cfg["raw_clip"]) if raw is not None else np.zeros(n)
    for k in TERMINAL_TERMS:
        out[k] = w[k] * vals[k]
    out["total"] = sum(out[k] for k in PATH_TERMS + TERMINAL_TERMS)
    return out


def target_term(e, d, cfg: dict) -> np.ndarray:
    """Positive landing-target reward for error e [m] and jump size d [m]."""
    e = np.asarray(e, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    if cfg["form"] == "reference":
        return np.exp(-e / cfg["err_scale"]) * np.exp(d / cfg["dist_scale"])
    ec = np.clip(e, 0.0, 1.0)
    r = (np.log1p(1.0 / (cfg["alpha"] * ec + cfg["eps"])) + cfg["beta"] * np.exp(d)) * (1.0 - ec) ** cfg[
        "gamma"
    ] - cfg["bias"]
    return np.maximum(r, 0.0)


def flown_limit_excess(summary: dict, n: int) -> np.ndarray:
    """How far a flown episode went past a joint limit [rad] plus past the no-load speed
    [fraction of it] (0 inside both)."""
    q = np.maximum(-_f(summary, "joint_limit_margin", n), 0.0)
    v = np.maximum(_f(summary, "max_speed_ratio", n) - 1.0, 0.0)
    return q + v


def compute_reward(
    summary: dict, targets, raw=None, cfg: dict | None = None, robot=None, phys=None
) -> tuple[np.ndarray, dict]:
    """Reward (n,) of n episodes and a dict of logged components.

    summary: field name -> (n,) arrays (pke_env summary); targets (n, 6); raw (n, 13) raw
    policy outputs (for the action-limit cost; None if physical actions were flown);
    robot + phys (physical actions) let rejections be shaped by plan_excess.
    """
    cfg = cfg or reward_config()
    t = np.asarray(targets, dtype=np.float64)
    res = np.asarray(summary["result"]).astype(int)
    e = landing_error(summary, t, cfg["z_deadzone"])
    d = np.linalg.norm(t[:, :3], axis=1)
    c = costs(summary, raw, cfg)
    if cfg["form"] == "linear":
        r_tg = -e
        r = -(e + cfg["orient_w"] * _f(summary, "orient_err", len(t)) + cfg["cost_w"] * c["total"])
    else:
        r_tg = target_term(e, d, cfg)
        r = r_tg * np.exp(-(c["total"] ** 2) / cfg["cost_div"])
    excess = np.zeros(len(t))
    if "excess" in summary:
        # the firmware's own measure of how far the rejected plan is past the violated limit
        excess = np.clip(np.asarray(summary["excess"], dtype=np.float64), 0.0, 5.0)
    elif robot is not None:
        if phys is None and raw is not None:
            phys = robot.raw_to_phys(raw, cfg["raw_clip"])
        if phys is not None:
            excess = plan_excess(phys, robot)
    r_rej = -(cfg["reject_cost"] + cfg["reject_slope"] * excess)
    r_fail = cfg["fail_keep"] * r - cfg["fail_cost"]
    if cfg["form"] == "linear":  # below every landing (e < ~1.5 m), rejections lowest
        r_rej = r_rej - 2.0
        r_fail = np.minimum(r, -1.5) - 0.5
    if cfg["flown_limits"] and cfg["form"] == "linear":
        over = flown_limit_excess(summary, len(t))
        r = np.where(
            (res == RESULT_LANDED) & (over > 0),
            np.minimum(r, -1.5) - 0.25 - cfg["flown_limit_slope"] * over,
            r,
        )
    r = np.where(res == RESULT_REJECTED, r_rej, r)
    r = np.where(res == RESULT_FAILED, r_fail, r)
    r = np.where(res == RESULT_NO_TOUCHDOWN, -cfg["notd_cost"] - (2.0 if cfg["form"] == "linear" else 0.0), r)
    info = {"err": e, "r_target": r_tg, "cost_total": c["total"], "result": res}
    info.update({"cost_" + k: v for k, v in c.items() if k != "total"})
    return r, info
