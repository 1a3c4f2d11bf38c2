"""Hindsight relabelling and mirror augmentation (train/learn/search.py, train/learn/targets.py).

* mirror_pairs is an involution and only valid because the robots' physical ranges of the
  negated action components are symmetric about zero (checked for both robots here);
* hindsight_pairs keeps exactly the episodes its contract names (hand-made summaries);
* on the real env a relabelled pair flies the same trajectory: its error against the
  relabelled target is the recorded lateral miss (the claim the relabelling rests on)."""

import numpy as np
import pytest

from train.harness.envlib import lib_available, make_env
from train.learn.reward import RESULT_LANDED, compute_reward, reward_config
from train.learn.search import hindsight_pairs
from train.learn.targets import MIRROR_RAW_NEGATED, mirror_pairs, observation
from train.robots import get_robot


@pytest.mark.parametrize("robot", ["go1", "aliengo"])
def test_mirrored_action_ranges_are_symmetric(robot):
    rb = get_robot(robot)
    for i in MIRROR_RAW_NEGATED:
        assert rb.action_min[i] == pytest.approx(-rb.action_max[i], abs=1e-6), i
    # and negating raw negates the physical value
    raw = np.random.default_rng(0).uniform(-5, 5, (20, 13))
    _, mraw = mirror_pairs(np.zeros((20, 6)), raw)
    p, mp = rb.raw_to_phys(raw, 5.0), rb.raw_to_phys(mraw, 5.0)
    keep = [i for i in range(13) if i not in MIRROR_RAW_NEGATED]
    np.testing.assert_allclose(mp[:, list(MIRROR_RAW_NEGATED)], -p[:, list(MIRROR_RAW_NEGATED)], atol=1e-5)
    np.testing.assert_allclose(mp[:, keep], p[:, keep], atol=1e-6)


def test_mirror_is_an_involution_and_mirrors_the_observation():
    rng = np.random.default_rng(1)
    t = rng.uniform(-0.5, 0.5, (50, 6)).astype(np.float32)
    raw = rng.uniform(-5, 5, (50, 13)).astype(np.float32)
    mt, mraw = mirror_pairs(t, raw)
    np.testing.assert_array_equal(mt[:, [0, 2, 4]], t[:, [0, 2, 4]])
    np.testing.assert_array_equal(mt[:, [1, 3, 5]], -t[:, [1, 3, 5]])
    t2, raw2 = mirror_pairs(mt, mraw)
    np.testing.assert_array_equal(t2, t)
    np.testing.assert_array_equal(raw2, raw)
    # mirrored target rotation: quaternion (w, x, y, z) -> (w, -x, y, -z)
    o, mo = observation(t), observation(mt)
    np.testing.assert_allclose(mo[:, 6:], o[:, 6:] * np.array([1, -1, 1, -1]), atol=1e-6)


def _shipped_raw(targets):
    """Raw actions of the shipped Go1 net (policy/go1/policy.onnx through ONNX Runtime)."""
    import os

    import onnxruntime as ort

    path = os.path.join(os.path.dirname(__file__), "..", "..", "policy", "go1", "policy.onnx")
    sess = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
    return sess.run(["raw"], {"obs": observation(targets)})[0].astype(np.float64)


def _short_targets(rng, n):
    t = np.zeros((n, 6), np.float32)
    t[:, 0] = rng.uniform(-0.3, 0.45, n)
    t[:, 1] = rng.uniform(-0.3, 0.3, n)
    t[:, 5] = rng.uniform(-0.6, 0.6, n)
    return t


def _summary(n):
    z = np.zeros(n)
    return {
        "result": z.copy(),
        "nonfoot": z.copy(),
        "ach_x": np.full(n, 0.3),
        "ach_y": np.full(n, -0.004),
        "ach_yaw": np.full(n, 0.05),
        "ach_roll": z.copy(),
        "ach_pitch": z.copy(),
        "joint_limit_margin": np.full(n, 0.1),
    }


def test_hindsight_filter_keeps_exactly_the_contract():
    n = 11
    t = np.zeros((n, 6))
    t[:, 0] = 0.4
    s = _summary(n)
    info = {"cost_total": np.full(n, 0.5), "cost_orient_err": np.full(n, 0.2)}
    t[1, 2] = 0.2  # 1: platform jump (scene depends on the target)
    s["result"][2] = 1  # 2: rejected
    s["nonfoot"][3] = 1  # 3: non-foot contact
    s["ach_roll"][4] = 0.2  # 4: tilted at settle
    s["joint_limit_margin"][5] = -0.01  # 5: passed a joint limit
    info["cost_total"][6] = 2.0  # 6: costly (1.8 without the orientation term)
    s["ach_y"][7] = 0.05  # 7: lateral miss 5 cm > max_err
    s["ach_x"][8] = -0.2  # 8: landed behind the start: no point on the ray
    info["cost_total"][9] = 1.1  # 9: kept: 0.9 without the orientation term
    t[10, 0] = 0.0  # 10: in place: relabelled to (0, 0), error = drift
    s["ach_x"][10], s["ach_y"][10] = 0.006, 0.008
    raw = np.arange(n * 13, dtype=float).reshape(n, 13)
    nt, nraw, err = hindsight_pairs(t, raw, s, info, {"enabled": True, "max_cost": 1.0})
    np.testing.assert_array_equal(nraw, raw[[0, 9, 10]])
    # moved along the target's own ray to the distance covered; error = the lateral miss
    np.testing.assert_allclose(nt[0], [0.3, 0, 0, 0, 0, 0.05], atol=1e-7)
    np.testing.assert_allclose(err[:2], [0.004, 0.004], atol=1e-7)
    np.testing.assert_allclose(nt[2], [0, 0, 0, 0, 0, 0.05], atol=1e-7)
    assert err[2] == pytest.approx(0.01, abs=1e-7)


@pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")
def test_relabelled_pairs_are_exact_on_the_real_env():
    env = make_env("go1", 2)
    t = _short_targets(np.random.default_rng(5), 32)
    raw = _shipped_raw(t)
    s = env.run(t, raw, 0, 5.0)
    _, info = compute_reward(s, t, raw, reward_config(form="linear"))
    nt, nraw, err = hindsight_pairs(
        t, raw, s, info, {"enabled": True, "max_cost": 10.0, "min_joint_margin": -1.0, "max_err": 0.05}
    )
    assert len(nt) >= 16, "most of these short jumps should be kept"
    s2 = env.run(nt, nraw, 0, 5.0)
    assert np.all(s2["result"] == RESULT_LANDED)
    # the same trajectory: its error against the relabelled target is the recorded one
    np.testing.assert_allclose(s2["xy_err"], err, atol=1e-4)
    assert np.max(s2["yaw_err"]) < 1e-4


@pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")
def test_mirrored_jumps_land_mirrored_on_the_real_env():
    """The premise of distill.mirror: flying the mirrored action at the mirrored target lands on
    the mirror image (to the robot's 1 mm CoM asymmetry, amplified by the landing impacts)."""
    env = make_env("go1", 2)
    t = _short_targets(np.random.default_rng(11), 40)
    raw = _shipped_raw(t)
    s = env.run(t, raw, 0, 5.0)
    mt, mraw = mirror_pairs(t, raw)
    m = env.run(mt, mraw, 0, 5.0)
    both = (s["result"] == RESULT_LANDED) & (m["result"] == RESULT_LANDED)
    assert both.sum() >= len(t) // 2
    d = np.hypot(s["ach_x"] - m["ach_x"], s["ach_y"] + m["ach_y"])[both]
    dyaw = np.abs(s["ach_yaw"] + m["ach_yaw"])[both]
    print(
        f"\n[mirror] {both.sum()} pairs: |landing - mirror| median {np.median(d) * 1e3:.2f} mm, "
        f"p90 {np.percentile(d, 90) * 1e3:.2f} mm, max {d.max() * 1e3:.2f} mm; yaw median "
        f"{np.degrees(np.median(dyaw)):.3f} deg"
    )
    assert np.median(d) < 0.005 and np.median(dyaw) < np.radians(0.5)


def test_distill_filters_mirrors_and_weights():
    """distill: max_err / max_err_flat filtering, mirrored copies, accuracy weights (the fit is
    pulled to the accurate pair where two disagree)."""
    import torch

    from train.learn.distill import Dataset, distill
    from train.policy_net import PolicyNet

    torch.manual_seed(0)
    pol = PolicyNet(hidden=(16,))
    data = Dataset()
    t = np.array([[0.3, 0.2, 0, 0, 0, 0]] * 2 + [[0.5, 0.0, 0.3, 0, 0, 0]], np.float32)
    raw = np.zeros((3, 13), np.float32)
    raw[0, 0], raw[1, 0], raw[2, 0] = 1.0, -1.0, 2.0
    raw[:, 5] = 0.8  # a roll: negated in the mirror image
    data.add(t, raw, np.array([0.001, 0.05, 0.10]))
    cfg = {
        "max_err": 0.15,
        "epochs": 400,
        "batch": 8,
        "lr": 3e-3,
        "weight_decay": 0.0,
        "val_frac": 0.0,
        "mirror": True,
        "err_weight_scale": 0.005,
    }
    st = distill(pol, data, cfg)
    assert st["n"] == 3
    with torch.no_grad():
        out = pol(torch.as_tensor(observation(np.concatenate([t, mirror_pairs(t, raw)[0]]))))
    assert out[0, 0] > 0.7  # the 1 mm pair wins over the 5 cm one
    assert out[0, 5] > 0.6 and out[3, 5] < -0.6  # mirrored copy fitted with the roll negated
    assert abs(float(out[2, 0]) - 2.0) < 0.3  # the step pair is in (max_err 0.15)
    cfg.update(max_err_flat=0.01, err_weight_scale=None)
    assert distill(PolicyNet(hidden=(16,)), data, cfg)["n"] == 2  # the 5 cm flat pair is out


def test_rescued_errors():
    from train.learn.runner import rescued_errors

    err = np.array([0.05, np.inf, 0.004, 0.08])
    start = np.array([1, 1, 1, 0])  # refused, refused, refused, landed
    np.testing.assert_array_equal(rescued_errors(err, start), [0.05, 1e9, 0.004, 0.08])
    np.testing.assert_array_equal(rescued_errors(err, start, 0.01), [0.01, 1e9, 0.004, 0.08])
