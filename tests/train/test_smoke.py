"""Training smoke tests: a few PPO iterations improve the reward; search-distill improves the
held-out error; --resume is exact.  Against build/lib/libpronk_env.so when it exists,
otherwise (with a printed notice) the analytic test double train.harness.fake_env."""

import csv
import json
import os

import numpy as np
import pytest
import torch

from train.harness.envlib import lib_available, make_env
from train.learn import config as C
from train.learn.reward import RESULT_FAILED, RESULT_LANDED, RESULT_REJECTED, compute_reward
from train.learn.runner import Trainer, policy_raw
from train.learn.targets import sample_targets
from train.robots import get_robot

REAL = lib_available()
# Short flat jumps: where the analytic prior already lands on the real env, so a few
# thousand episodes show learning (the env is ~25 episodes/s/core).
SHORT = {"dz": [0.0, 0.0], "dyaw": [0.0, 0.0], "dx": [-0.2, 0.3], "dy": [-0.2, 0.2]}


def _notice():
    if not REAL:
        print(
            "\n[test_smoke] NOTICE: build/lib/libpronk_env.so not found: running on the "
            "analytic TEST DOUBLE train.harness.fake_env (skipping the real-env part)"
        )


def _cfg(preset, **over):
    cfg = C.resolve(preset, over)
    cfg["env"]["threads"] = 2
    cfg["env"]["kind"] = "auto"
    cfg["log"]["eval_every"] = 0
    return cfg


def _mean_reward(tr, targets):
    """Deterministic (mean action) reward on fixed targets."""
    raw = policy_raw(tr.policy, targets)
    s = tr.env.run(targets, raw.astype(np.float32), 0, tr.cfg["env"]["raw_clip"], tr.cfg["env"]["max_ticks"])
    r, info = compute_reward(s, targets, raw, tr.rcfg, robot=tr.robot)
    return float(np.mean(r)), info


def test_ppo_improves(tmp_path):
    _notice()
    # real env, seed 3, 64 held-out targets: mean reward 0.686 -> 0.690 after 3 072 episodes,
    # -> 0.788 after 6 144 (seed 4: 0.695 -> 0.723 -> 0.778; 10 ms contact, 2026-12-15)
    n_ep = 6144 if REAL else 12288
    cfg = _cfg("ppo", seed=3, targets={"region": SHORT}, ppo={"episodes_per_iter": 256 if REAL else 512})
    tr = Trainer(cfg, str(tmp_path / "ppo"), quiet=True)
    held = sample_targets(np.random.default_rng(99), 64 if REAL else 128, cfg["targets"]["region"])
    r0, _ = _mean_reward(tr, held)
    tr.train(n_ep)
    r1, _ = _mean_reward(tr, held)
    print(f"[test_smoke] PPO {'real' if REAL else 'fake'} env: mean reward {r0:.4f} -> {r1:.4f}")
    # a no-op update leaves r1 == r0; demand a clear margin
    assert r1 > r0 + 0.02, (r0, r1)
    with open(tmp_path / "ppo" / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    assert int(rows[-1]["episodes"]) >= n_ep
    assert os.path.exists(tmp_path / "ppo" / "policy.pt")
    assert os.path.exists(tmp_path / "ppo" / "config.json")


def test_search_distill_improves(tmp_path):
    _notice()
    cfg = _cfg(
        "default", seed=5, search={"targets_per_round": 64 if REAL else 256, "max_gens": 2 if REAL else 3}
    )
    if REAL:
        cfg["targets"]["region"] = SHORT
    tr = Trainer(cfg, str(tmp_path / "sd"), quiet=True)
    held = sample_targets(np.random.default_rng(7), 64 if REAL else 128, cfg["targets"]["region"])
    held[:, 2] = 0.0
    r0, i0 = _mean_reward(tr, held)
    tr.train(2500 if REAL else 20000)
    r1, i1 = _mean_reward(tr, held)
    e0 = np.median(i0["err"][i0["result"] == RESULT_LANDED])
    e1 = np.median(i1["err"][i1["result"] == RESULT_LANDED])
    print(f"[test_smoke] search-distill: reward {r0:.4f} -> {r1:.4f}, median err {e0:.4f} -> {e1:.4f} m")
    assert r1 > r0 + 0.01 and e1 < e0


def test_search_budget_tail_left_unspent(tmp_path):
    """A search-distill budget whose remainder cannot fund a round's start points plus one
    generation stops there, instead of spending it on start-point-only rounds (test double)."""
    cfg = _cfg("default", seed=13, search={"targets_per_round": 32, "max_gens": 2})
    cfg["env"]["kind"] = "fake"
    tr = Trainer(cfg, str(tmp_path / "tail"), quiet=True)
    m = tr.min_round_episodes()
    assert m == 32 * (1 + 11)  # 13 raw dims: lambda = 4 + floor(3 ln 13)
    tr.train(2000)
    with open(tmp_path / "tail" / "progress.csv") as f:
        ep = [int(r["episodes"]) for r in csv.DictReader(f)]
    steps = np.diff(ep)  # row 0 is the initial evaluation
    assert len(steps) >= 2 and np.all(steps > 32), steps  # no start-point-only round
    assert 0 <= 2000 - tr.episodes < m, tr.episodes
    it = tr.iter
    tr = Trainer(cfg, str(tmp_path / "tail"), resume=True, quiet=True).train(2000)
    assert tr.iter == it  # resuming the same budget adds nothing


def test_resume_exact(tmp_path):
    # always on the deterministic test double (fast; the real env's determinism is its
    # owner's test)
    base = dict(seed=11, env={"kind": "fake"}, ppo={"episodes_per_iter": 256})
    cfg = _cfg("ppo", **base)
    cfg["env"]["kind"] = "fake"
    a = Trainer(cfg, str(tmp_path / "a"), quiet=True).train(2048)
    b = Trainer(cfg, str(tmp_path / "b"), quiet=True).train(1024)
    b = Trainer(cfg, str(tmp_path / "b"), resume=True, quiet=True).train(2048)
    assert a.episodes == b.episodes == 2048
    for (k, va), vb in zip(a.policy.state_dict().items(), b.policy.state_dict().values()):
        assert torch.equal(va, vb), k
    with open(tmp_path / "a" / "progress.csv") as f:
        ra = [r["reward_mean"] for r in csv.DictReader(f)]
    with open(tmp_path / "b" / "progress.csv") as f:
        rb = [r["reward_mean"] for r in csv.DictReader(f)]
    assert ra == rb


def test_resume_with_other_settings_keeps_the_old_config(tmp_path):
    base = dict(seed=11, env={"kind": "fake"}, ppo={"episodes_per_iter": 256})
    cfg = _cfg("ppo", **base)
    cfg["env"]["kind"] = "fake"
    Trainer(cfg, str(tmp_path / "a"), quiet=True).train(512)
    Trainer(cfg, str(tmp_path / "a"), resume=True, quiet=True).train(768)  # same settings
    assert not list((tmp_path / "a").glob("config_until_*.json"))
    cfg2 = json.loads(json.dumps(cfg))
    cfg2["ppo"]["lr"] = 1e-4
    Trainer(cfg2, str(tmp_path / "a"), resume=True, quiet=True).train(1024)
    kept = list((tmp_path / "a").glob("config_until_*.json"))
    assert [p.name for p in kept] == ["config_until_00003.json"]
    assert json.loads(kept[0].read_text())["ppo"]["lr"] == cfg["ppo"]["lr"]
    assert json.loads((tmp_path / "a" / "config.json").read_text())["ppo"]["lr"] == 1e-4


def test_fake_env_interface():
    env = make_env("go1", 1, "fake", quiet=True)
    rb = get_robot("go1")
    t = np.zeros((3, 6), np.float32)
    t[:, 0] = [0.2, 0.4, 0.6]
    s = env.run(t, None, 2)
    for k in ("result", "xy_err", "c_tau", "lo_pos_err", "bounce", "max_torque_ratio"):
        assert s[k].shape == (3,)
    assert np.all(s["result"] == RESULT_LANDED)
    too_fast = np.tile(rb.phys_to_raw((rb.action_min + rb.action_max) / 2), (3, 1))
    too_fast[:, 3] = 5.0
    assert np.all(env.run(t, too_fast, 0)["result"] == RESULT_REJECTED)


def test_recipe_preset_runs_its_pipeline(tmp_path):
    """The `recipe` preset (the shipped pipeline's settings) drives a table warm start,
    hindsight relabelling and mirrored distillation end to end (test double, one round)."""
    from train.learn.prior import ballistic_prior

    rb = get_robot("go1")
    t = np.array(
        [[0.3, 0, 0, 0, 0, 0], [0.2, 0.2, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0.5], [-0.3, 0.1, 0, 0, 0, 0]]
    )
    raw = rb.phys_to_raw(ballistic_prior(t, rb, {}), 5.0)
    tab = tmp_path / "warm.npz"
    np.savez(
        tab,
        targets=t,
        raw=raw,
        err=np.array([0.01, 0.02, 0.03, 0.5]),
        episodes=10,
        wall_s=1.0,
        init="",
        cmd="test",
    )
    cfg = C.resolve(
        "recipe",
        {
            "seed": 3,
            "env": {"kind": "fake", "threads": 1},
            "policy": {"init_table": str(tab), "prior_fit": {"steps": 20}},
            "search": {"targets_per_round": 16, "max_gens": 2},
            "distill": {"max_steps": 50},
            "log": {"eval_every": 0},
        },
    )
    assert cfg["algo"] == "search-distill" and cfg["distill"]["mirror"]
    tr = Trainer(cfg, str(tmp_path / "r"), quiet=True).train(600)
    assert tr.episodes >= 16
    # hindsight pairs (flat landed episodes) join the searched ones: more pairs than targets
    with open(tmp_path / "r" / "progress.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["phase"] == "search"]
    assert rows and int(rows[-1]["data_pairs"]) > 16 * len(rows)


def test_focus_failures_puts_the_nets_failures_first(tmp_path):
    """search.focus_failures: the round's targets start with the screened targets the net
    failed on, and the screening episodes are counted."""
    from train.harness.fake_env import FakeEnv

    class FailsBackwards(FakeEnv):  # the test double, failing every backward jump
        def run(self, targets, actions=None, mode=0, raw_clip=5.0, max_ticks=2000):
            s = super().run(targets, actions, mode, raw_clip, max_ticks)
            back = np.asarray(targets)[:, 0] < -0.05
            s["result"] = np.where(back & (s["result"] == RESULT_LANDED), float(RESULT_FAILED), s["result"])
            return s

    cfg = C.resolve(
        "default",
        {
            "seed": 5,
            "env": {"kind": "fake", "threads": 1},
            "search": {"targets_per_round": 8, "focus_failures": 64},
            "log": {"eval_every": 0},
        },
    )
    tr = Trainer(cfg, str(tmp_path / "f"), quiet=True, env=FailsBackwards("go1", 1))
    t0 = tr.sample_targets(8).astype(np.float64)
    e0 = tr.episodes
    t, n_bad = tr._focus_failures(t0, 64)
    assert tr.episodes == e0 + 64
    assert n_bad > 0 and len(t) == 8
    k = min(n_bad, 8)
    assert np.all(t[:k, 0] < -0.05)  # the failures come first
    if n_bad < 8:
        np.testing.assert_array_equal(t[k:], t0[: 8 - k])  # then the sampled targets


def test_init_from_checkpoint_carries_weights_and_dataset(tmp_path):
    """policy.init = "ckpt" with init_data: the new run starts from the checkpoint's weights
    and its dataset, the pairs' errors raised by init_data_err_add."""
    base = {
        "seed": 4,
        "env": {"kind": "fake", "threads": 1},
        "search": {"targets_per_round": 8, "max_gens": 1},
        "log": {"eval_every": 0},
    }
    a = Trainer(C.resolve("default", base), str(tmp_path / "a"), quiet=True).train(200)
    assert len(a.data) > 0
    cfg = C.resolve(
        "default",
        {
            **base,
            "policy": {
                "init": "ckpt",
                "init_data": True,
                "init_data_err_add": 0.02,
                "init_ckpt": str(tmp_path / "a" / "ckpt_last.pt"),
            },
        },
    )
    b = Trainer(cfg, str(tmp_path / "b"), quiet=True)
    for (k, va), vb in zip(a.policy.state_dict().items(), b.policy.state_dict().values()):
        assert torch.equal(va, vb), k
    assert len(b.data) == len(a.data)
    np.testing.assert_allclose(b.data.err, a.data.err + 0.02, rtol=0, atol=1e-6)


def test_land_min_feet_schedule_reaches_the_env_per_round(tmp_path):
    """env.land_min_feet_schedule [[last_round, n]]: rounds up to last_round train with n,
    later ones with the robot's own value (0); the recipe preset asks 3 for rounds 1-8, then 2."""
    assert C.resolve("recipe")["env"]["land_min_feet_schedule"] == [[8, 3], [1_000_000, 2]]
    cfg = C.resolve(
        "default",
        {
            "seed": 1,
            "env": {"kind": "fake", "threads": 1, "land_min_feet_schedule": [[2, 3], [1, 4]]},
            "search": {"targets_per_round": 8, "max_gens": 1},
            "distill": {"max_steps": 5},
            "log": {"eval_every": 0},
        },
    )
    tr = Trainer(cfg, str(tmp_path / "r"), quiet=True)
    assert [tr.land_min_feet_for(k) for k in (1, 2, 3, 9)] == [4, 3, 0, 0]
    seen = []
    real_set = tr.env.set_land_min_feet
    tr.env.set_land_min_feet = lambda n: (seen.append(n), real_set(n))
    tr.train(400)
    assert tr.iter >= 3
    assert seen[:4] == [4, 4, 3, 0]  # before iteration 0's evaluation, then rounds 1, 2, 3
    with pytest.raises(ValueError):
        tr.env.set_land_min_feet(1)


@pytest.mark.skipif(not REAL, reason="needs build/lib/libpronk_env.so")
def test_env_land_min_feet_knob_changes_a_two_foot_landing():
    """The hand-set 0.3 m jump comes down on two feet first: its landing differs between the
    two-foot split and landing on >= 3 feet; 0 restores the robot's own value exactly."""
    from train.robots import HANDSET, HANDSET_TARGET

    env = make_env("go1", 1, kind="real")
    t = np.array([HANDSET_TARGET], np.float32)
    a = np.array([HANDSET], np.float32)
    keys = ("ach_x", "ach_y", "ach_yaw", "bounce")
    base = [env.run(t, a, 1)[k][0] for k in keys]
    env.set_land_min_feet(2)
    two = [env.run(t, a, 1)[k][0] for k in keys]
    env.set_land_min_feet(3)
    three = [env.run(t, a, 1)[k][0] for k in keys]
    env.set_land_min_feet(0)
    again = [env.run(t, a, 1)[k][0] for k in keys]
    assert two != three  # (0.274 m either way: the difference is the landing, ~1e-4 m)
    assert again == base and base in (two, three)
    with pytest.raises(ValueError):
        env.set_land_min_feet(5)
