"""train.analysis.region (`python -m train region`): the polar grid, the search-vs-policy invariant and
the CSV/PNG outputs.  Runs on the analytic test double (the numbers are not physical; the
real map is a benchmark in docs/training.md)."""
import csv

import numpy as np
import pytest

from train.harness.envlib import make_env
from train.analysis.evaluate import load_policy
from train.analysis.region import feasible_region, grid, main_region, write_region_csv
from train.learn.reward import RESULT_LANDED


def test_grid_is_polar_and_flat():
    t = grid(8, (0.2, 0.5))
    assert t.shape == (16, 6)
    np.testing.assert_allclose(np.hypot(t[:, 0], t[:, 1]), np.repeat([0.2, 0.5], 8), atol=1e-12)
    assert np.all(t[:, 2:] == 0)
    az = np.degrees(np.arctan2(t[:8, 1], t[:8, 0])) % 360
    np.testing.assert_allclose(az, np.arange(0, 360, 45), atol=1e-9)


def test_search_never_worse_than_policy(tmp_path):
    env = make_env("go1", 1, kind="fake", quiet=True)
    net = load_policy("policy/go1")
    t = grid(6, (0.25, 0.55))
    r = feasible_region(env, net, t, gens=3, sigma=1.0, seed=3)
    landed = r["pol_result"] == RESULT_LANDED
    assert landed.any()
    # the search starts from the policy's action: its best is at least as good
    assert np.all(r["search_err"][landed] <= r["pol_err"][landed] + 1e-6)
    assert r["episodes"] > len(t)
    write_region_csv(tmp_path / "r.csv", r)
    rows = list(csv.DictReader(open(tmp_path / "r.csv")))
    assert len(rows) == len(t)
    assert {row["policy_result"] for row in rows} <= {"landed", "rejected", "failed", "not_settled"}


def test_cli_writes_outputs_and_rejects_bad_args(tmp_path, capsys):
    out = tmp_path / "reg"
    assert main_region(["--env", "fake", "--n-az", "4", "--dists", "0.3", "--gens", "1",
                        "--out", str(out), "--threads", "1"]) == 0
    assert (out / "region.csv").exists() and (out / "region.png").stat().st_size > 1000
    with pytest.raises(SystemExit):
        main_region(["--env", "fake", "--dists", "0.3,abc", "--out", str(out)])
    with pytest.raises(SystemExit):
        main_region(["--env", "fake", "--dists", "-0.3", "--out", str(out)])
