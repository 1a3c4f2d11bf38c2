"""train.analysis.region (`python -m train region`): the polar grid, the search checked by
flying its actions again, and the CSV/PNG outputs.  Runs on the analytic test double (the
numbers are not physical; the real map is a benchmark in docs/evaluation.md, envelope)."""

import csv

import numpy as np
import pytest

from train.analysis.evaluate import load_policy, policy_actions
from train.analysis.region import feasible_region, grid, main_region, write_region_csv
from train.harness.envlib import make_env
from train.learn.config import resolve
from train.learn.reward import RESULT_LANDED, compute_reward, reward_config
from train.robots import get_robot


def test_grid_is_polar_and_flat():
    t = grid(8, (0.2, 0.5))
    assert t.shape == (16, 6)
    np.testing.assert_allclose(np.hypot(t[:, 0], t[:, 1]), np.repeat([0.2, 0.5], 8), atol=1e-12)
    assert np.all(t[:, 2:] == 0)
    az = np.degrees(np.arctan2(t[:8, 1], t[:8, 0])) % 360
    np.testing.assert_allclose(az, np.arange(0, 360, 45), atol=1e-9)


def test_search_checked_by_flying_its_actions_again(tmp_path):
    """The region's numbers against a separate evaluation: the policy's action and the search's
    returned best flown again on a fresh environment.  The search starts from the policy's
    action and keeps a candidate only when its cost (-reward + reg |x - x0|^2) is lower, so
    the best's reward is never below the start's; and it found something better somewhere."""
    env = make_env("go1", 1, kind="fake", quiet=True)
    net = load_policy("policy/go1")
    t = grid(6, (0.25, 0.55))
    r = feasible_region(env, net, t, gens=3, sigma=1.0, seed=3)
    assert r["episodes"] > len(t)
    cfg = resolve("default")
    rcfg = reward_config(**{**cfg["reward"], "form": "linear"})
    clip, ticks = float(net.raw_clip), cfg["env"]["max_ticks"]
    fresh = make_env("go1", 1, kind="fake", quiet=True)
    x0 = policy_actions(net, t).astype(np.float64)
    s0 = fresh.run(t, x0, 0, clip, ticks)
    sb = fresh.run(t, r["search_raw"].astype(np.float32), 0, clip, ticks)  # as the search flies it
    r0, _ = compute_reward(s0, t, x0, rcfg, robot=get_robot("go1"))
    rb, _ = compute_reward(sb, t, r["search_raw"], rcfg, robot=get_robot("go1"))
    np.testing.assert_array_equal(r["pol_result"], s0["result"].astype(int))
    np.testing.assert_allclose(r["pol_err"], s0["xy_err"], rtol=0, atol=1e-9)
    assert np.all(rb >= r0 - 1e-9)
    assert np.any(rb > r0 + 1e-6)
    # the reported reachable error: the better landing of the two flights
    e0 = np.where(s0["result"] == RESULT_LANDED, s0["xy_err"], np.inf)
    eb = np.where(sb["result"] == RESULT_LANDED, sb["xy_err"], np.inf)
    np.testing.assert_allclose(r["search_err"], np.minimum(e0, eb), rtol=0, atol=1e-9)
    assert np.isfinite(r["search_err"]).any()
    write_region_csv(tmp_path / "r.csv", r)
    rows = list(csv.DictReader(open(tmp_path / "r.csv")))
    assert len(rows) == len(t)
    assert {row["policy_result"] for row in rows} <= {"landed", "rejected", "failed", "not_settled"}


def test_cli_writes_outputs_and_rejects_bad_args(tmp_path, capsys):
    out = tmp_path / "reg"
    assert (
        main_region(
            [
                "--env",
                "fake",
                "--n-az",
                "4",
                "--dists",
                "0.3",
                "--gens",
                "1",
                "--out",
                str(out),
                "--threads",
                "1",
            ]
        )
        == 0
    )
    assert (out / "region.csv").exists() and (out / "region.png").stat().st_size > 1000
    with pytest.raises(SystemExit):
        main_region(["--env", "fake", "--dists", "0.3,abc", "--out", str(out)])
    with pytest.raises(SystemExit):
        main_region(["--env", "fake", "--dists", "-0.3", "--out", str(out)])
