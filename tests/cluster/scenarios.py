"""What the cluster tests fly, defined once: the driver (ray_driver.py, inside the loopback
cluster) and the tests (test_ray_backend.py, on the local pool) both take it from here."""

from __future__ import annotations

import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PY = sys.executable

EVAL = {"set": "flat-0.6", "n": 48, "seed": 5}  # a third of it refused with the check on
KILL = {"set": "flat-0.6", "n": 96, "seed": 8}  # flown with the check off, one actor killed
# two search-distill rounds of 8 targets x 1 CMA-ES generation on short flat jumps, held-out
# evaluation every round: the second round starts from the net the first one distilled
SHORT = {"dz": [0.0, 0.0], "dyaw": [0.0, 0.0], "dx": [-0.2, 0.3], "dy": [-0.2, 0.2]}
FIT_EPISODES = 200
FIT_SETS = {
    "targets.region": SHORT,
    "search.targets_per_round": 8,
    "search.max_gens": 1,
    "policy.prior_fit.steps": 200,
    "log.eval_every": 1,
    "log.eval_n": 8,
}


def fit_args(run_dir: str) -> list[str]:
    """`python -m train fit` arguments of the tiny run (add --backend / --ray-address)."""
    a = ["--config", "default", "--run-dir", run_dir, "--episodes", str(FIT_EPISODES)]
    a += ["--seed", "3", "--threads", "1", "--env", "real", "--quiet"]  # torch: 1 thread
    for k, v in FIT_SETS.items():
        a += ["--set", f"{k}={json.dumps(v)}"]
    return a


def targets(spec: dict) -> np.ndarray:
    from train.learn.targets import eval_set

    return eval_set(spec["set"], spec["n"], spec["seed"])


def run_dir_state(run_dir: str) -> dict:
    """What a run directory trained: the net's weights, the dataset, the progress rows
    without wall time (numpy arrays / lists, for equality checks)."""
    import csv

    import torch

    ck = torch.load(os.path.join(run_dir, "ckpt_last.pt"), map_location="cpu", weights_only=False)
    with open(os.path.join(run_dir, "progress.csv")) as f:
        rows = [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]
    return {
        "weights": {k: v.numpy() for k, v in ck["policy"].items()},
        "data": {k: v.numpy() for k, v in ck["data"].items()},
        "episodes": ck["episodes"],
        "rows": rows,
    }
