"""Reward terms on hand-made summaries (train/learn/reward.py), both forms."""

import numpy as np
import pytest

from train.learn.reward import action_limit_cost, compute_reward, plan_excess, reward_config, target_term
from train.robots import get_robot

FORMS = ("reference", "thesis")


def summary(n=1, **kw):
    """A clean landed summary: zero costs, touchdown, errors from kw."""
    s = {
        k: np.zeros(n)
        for k in (
            "result",
            "reason",
            "ach_x",
            "ach_y",
            "ach_z",
            "xy_err",
            "pos_err",
            "yaw_err",
            "orient_err",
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
            "bounce",
            "td_angvel",
        )
    }
    s["touchdown"] = np.ones(n)
    for k, v in kw.items():
        s[k] = np.broadcast_to(np.asarray(v, float), (n,)).copy()
    return s


T = np.array([[0.4, 0.1, 0.0, 0.0, 0.0, 0.0]])


@pytest.mark.parametrize("form", FORMS)
def test_monotonic_in_error(form):
    cfg = reward_config(form)
    errs = [0.001, 0.01, 0.03, 0.1, 0.3]
    r = [compute_reward(summary(xy_err=e, pos_err=e), T, None, cfg)[0][0] for e in errs]
    assert all(a > b for a, b in zip(r, r[1:])), r


@pytest.mark.parametrize("form", FORMS)
def test_distance_weighting(form):
    cfg = reward_config(form)
    e = np.full(2, 0.05)
    d = np.array([0.2, 1.0])
    r = target_term(e, d, cfg)
    assert r[1] > r[0]


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize(
    "term", ["c_tau", "c_sing", "orient_err", "lo_pos_err", "bounce", "td_angvel", "c_fric"]
)
def test_penalties_reduce_reward(form, term):
    cfg = reward_config(form)
    base = compute_reward(summary(xy_err=0.02, pos_err=0.02), T, None, cfg)[0][0]
    pen = compute_reward(summary(xy_err=0.02, pos_err=0.02, **{term: 5.0}), T, None, cfg)[0][0]
    assert pen < base, (term, pen, base)


@pytest.mark.parametrize("form", FORMS)
def test_action_limit(form):
    cfg = reward_config(form)
    raw_in = np.zeros((1, 13))
    raw_out = np.zeros((1, 13))
    raw_out[0, 3] = 5.5
    assert action_limit_cost(raw_out)[0] == pytest.approx(0.5)
    s = summary(xy_err=0.02, pos_err=0.02)
    assert compute_reward(s, T, raw_out, cfg)[0][0] < compute_reward(s, T, raw_in, cfg)[0][0]


@pytest.mark.parametrize("form", FORMS)
def test_failure_costs(form):
    cfg = reward_config(form)
    rb = get_robot("go1")
    worst_landed = compute_reward(summary(xy_err=0.5, pos_err=0.5), T, None, cfg)[0][0]
    for res in (1, 2, 3):
        r = compute_reward(summary(result=res, xy_err=0.0, pos_err=0.0), T, np.zeros((1, 13)), cfg, robot=rb)[
            0
        ][0]
        assert r < 0 <= worst_landed, (res, r)
    # rejection shaped by how far the plan exceeds the limits
    ok = rb.phys_to_raw((rb.action_min + rb.action_max) / 2)
    fast = ok.copy()
    fast[3] = 5.0
    fast[11] = 5.0  # r_v, k at the top of their ranges
    s = summary(result=1)
    r_ok = compute_reward(s, T, ok[None], cfg, robot=rb)[0][0]
    r_fast = compute_reward(s, T, fast[None], cfg, robot=rb)[0][0]
    assert r_fast < r_ok
    assert plan_excess(rb.raw_to_phys(fast)[None], rb)[0] > 0


def test_no_touchdown_defaults_cost():
    cfg = reward_config("reference")
    a = compute_reward(summary(xy_err=0.02), T, None, cfg)[0][0]
    b = compute_reward(summary(xy_err=0.02, touchdown=0.0), T, None, cfg)[0][0]
    assert b < a


def test_reference_values():
    cfg = reward_config("reference")
    r, info = compute_reward(summary(xy_err=0.1), T, None, cfg)
    d = np.linalg.norm(T[0, :3])
    assert r[0] == pytest.approx(np.exp(-1.0) * np.exp(d / 1.5))
    # vertical dead zone 0.1 m
    r2, _ = compute_reward(summary(xy_err=0.1, ach_z=0.05), T, None, cfg)
    assert r2[0] == pytest.approx(r[0])


def test_thesis_values():
    cfg = reward_config("thesis")
    e, d = 0.1, np.linalg.norm(T[0, :3])
    exp = (np.log1p(1 / (0.5 * e + 1e-12)) + 5 * np.exp(d)) * (1 - e) ** 4 - 1
    r, _ = compute_reward(summary(xy_err=e, pos_err=e), T, None, cfg)
    assert r[0] == pytest.approx(exp)
