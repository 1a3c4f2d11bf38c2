"""Warm start: a coarse grid of targets solved by long per-target CMA-ES, to seed the policy.

The ballistic prior (train/learn/prior.py) ignores tracking lag and the firmware's predictive
check, so from it most of the region is rejected or lands tens of centimetres short, and
short searches (a few generations) cannot get out.  Long searches can: from the hand-tuned
0.3 m action, 25 generations reach a 1.0 m forward jump.  This module solves a grid over
azimuth x distance (flat), in-place twists and a few step jumps, all started from one safe
action, and writes (targets, raw actions, errors) as .npz.  `policy.init = "table"` with
`policy.init_table = FILE` regresses the network onto the solved rows before training, so
every later search round starts near a feasible, accurate action.

    python -m train warmstart --out runs/warm_go1.npz [--gens 25] [--threads 2] [--backend ray]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from ..harness.backend import add_backend_args, make_env
from ..robots import HANDSET, get_robot
from .reward import reward_config
from .search import cma_search
from .targets import feasible


def grid_targets(
    n_az: int = 16,
    dists=(0.1, 0.25, 0.4, 0.55, 0.7, 0.85),
    yaws=(-1.5, -1.0, -0.5, 0.5, 1.0, 1.5),
    step_dz=(-0.3, -0.15, 0.15, 0.3),
    step_dist=(0.55, 0.75),
    robot: str = "go1",
) -> np.ndarray:
    """Flat azimuth x distance grid, in-place twists and step (platform) jumps, (n, 6)."""
    rows = []
    for k in range(n_az):
        a = 2 * np.pi * k / n_az
        for d in dists:
            rows.append([d * np.cos(a), d * np.sin(a), 0, 0, 0, 0])
    for y in yaws:
        rows.append([0, 0, 0, 0, 0, y])
        rows.append([0.3, 0, 0, 0, 0, y])
    for k in range(8):
        a = 2 * np.pi * k / 8
        for dz in step_dz:
            for d in step_dist:
                rows.append([d * np.cos(a), d * np.sin(a), dz, 0, 0, 0])
    t = np.array(rows, np.float64)
    return t[feasible(t, robot=robot)]


def main_warmstart(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m train warmstart", description=__doc__.split("\n")[0])
    ap.add_argument("--robot", default="go1")
    ap.add_argument("--out", required=True)
    ap.add_argument("--gens", type=int, default=25)
    ap.add_argument("--sigma", type=float, default=1.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--init", default=None, help="continue from an earlier warm-start .npz (same grid)")
    ap.add_argument("--reward", default="linear", help="reward form of the search objective")
    add_backend_args(ap)
    a = ap.parse_args(argv)
    robot = get_robot(a.robot)
    env = make_env(a.robot, a.threads, kind="real", backend=a.backend, ray_address=a.ray_address)
    t = grid_targets(robot=a.robot)
    x0 = np.tile(robot.phys_to_raw(HANDSET, 5.0), (len(t), 1))
    if a.init:
        prev = np.load(a.init)
        if prev["targets"].shape != t.shape or not np.allclose(prev["targets"], t):
            raise SystemExit("warmstart: --init was made on a different grid")
        x0 = prev["raw"].copy()
    scfg = {"sigma0": a.sigma, "max_gens": a.gens, "err_tol": 0.005, "reg": 0.0, "popsize": None}
    t0 = time.time()
    done = [0]

    def progress(n, best_err):
        done[0] += n
        print(
            "\r[warmstart] %d episodes, %.0f s, targets within 5 cm: %d/%d"
            % (done[0], time.time() - t0, int(np.sum(best_err < 0.05)), len(best_err)),
            end="",
            flush=True,
        )

    out = cma_search(
        env,
        t,
        x0,
        reward_config(a.reward),
        robot,
        scfg,
        np.random.default_rng(a.seed),
        5.0,
        2000,
        progress=progress,
    )
    print()
    err = out["err"]
    # episodes, wall time and the table it started from: train.export.pipeline_stages sums
    # the whole chain into the shipped policy's metadata
    np.savez(
        a.out,
        targets=t,
        raw=out["raw"],
        err=err,
        episodes=out["episodes"],
        wall_s=time.time() - t0,
        init=a.init or "",
        cmd=" ".join(["python -m train warmstart"] + list(argv if argv is not None else sys.argv[2:])),
    )
    fin = np.isfinite(err)
    print(
        "[warmstart] %d targets, %d episodes, %.0f s: landed %d, median err %.3f m, <5 cm %d, <2 cm %d"
        % (
            len(t),
            out["episodes"],
            time.time() - t0,
            fin.sum(),
            np.median(err[fin]) if fin.any() else np.nan,
            np.sum(err < 0.05),
            np.sum(err < 0.02),
        )
    )
    return 0
