"""Feasible region of flat jumps (thesis 4.1.1, fig. 4.2): what the policy does on a polar
grid of targets, and what a per-target search can reach from the policy's own action.

For every grid target (azimuth x distance, flat, dyaw 0) the policy's action is flown once;
then batched CMA-ES (train.learn.search.cma_search, the training search) starts from that action
and looks for the best landing under the same firmware, predictive check included.  A target
that the policy refuses and the search cannot land accurately either is outside what this
controller can do (the envelope), not a gap of the network.

    python -m train region [--policy DIR] [--n-az 24] [--dists 0.15,0.3,...] [--gens 20]
                           [--out runs/region]

Writes region.csv (target, policy result / error / reason, search best error / result)
and region.png (two polar maps: policy, search).  Cost: about n_az x n_dist x (1 + gens x
popsize) episodes; a refused plan costs no physics (docs/training.md, environment throughput).
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
import time

import numpy as np

from ..harness.backend import add_backend_args, make_env
from ..learn.config import resolve
from ..learn.reward import RESULT_LANDED, RESULT_NAMES, RESULT_REJECTED, reward_config
from ..learn.search import cma_search
from ..protocol import reason_name
from ..robots import get_robot
from .evaluate import load_policy, policy_actions

DEFAULT_DISTS = (0.15, 0.3, 0.45, 0.55, 0.65, 0.75, 0.9)


def grid(n_az: int, dists) -> np.ndarray:
    """Flat polar grid (n_az * len(dists), 6): azimuth 0 = forward, counter-clockwise."""
    rows = []
    for d in dists:
        for k in range(n_az):
            a = 2 * np.pi * k / n_az
            rows.append([d * np.cos(a), d * np.sin(a), 0, 0, 0, 0])
    return np.asarray(rows, np.float64)


def feasible_region(
    env, net, targets, gens: int, sigma: float, seed: int = 0, robot: str = "go1", progress=None
) -> dict:
    """Policy outcome and per-target search outcome on `targets` (n, 6)."""
    cfg = resolve("default")
    rcfg = reward_config(**{**cfg["reward"], "form": "linear"})
    clip = float(net.raw_clip)
    x0 = policy_actions(net, targets).astype(np.float64)
    sc = dict(cfg["search"], sigma0=sigma, max_gens=gens, err_tol=0.005, hindsight={})
    out = cma_search(
        env,
        targets,
        x0,
        rcfg,
        get_robot(robot),
        sc,
        np.random.default_rng(seed),
        clip,
        cfg["env"]["max_ticks"],
        progress=progress,
    )
    s0 = out["start"]["summary"]
    # the search keeps its best by reward (costs included), which can land worse than the
    # start: the region's "reachable" error is the better of the two
    pol_err = np.where(np.asarray(s0["result"]).astype(int) == RESULT_LANDED, s0["xy_err"], np.inf)
    best = np.minimum(np.asarray(out["err"], np.float64), pol_err)
    res = np.where(pol_err < np.asarray(out["err"]), RESULT_LANDED, out["result"]).astype(int)
    return {
        "targets": np.asarray(targets),
        "pol_result": np.asarray(s0["result"]).astype(int),
        "pol_reason": np.asarray(s0["reason"]).astype(int),
        "pol_err": np.asarray(s0["xy_err"]),
        "search_err": best,
        "search_result": res,
        "search_raw": np.asarray(out["raw"]),
        "episodes": int(out["episodes"]),
    }


def write_region_csv(path: str, r: dict):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            [
                "dx",
                "dy",
                "dist",
                "azimuth_deg",
                "policy_result",
                "policy_reason",
                "policy_xy_err",
                "search_best_xy_err",
                "search_result",
            ]
        )
        t = r["targets"]
        for i in range(len(t)):
            pe = r["pol_err"][i] if r["pol_result"][i] == RESULT_LANDED else float("nan")
            se = r["search_err"][i] if np.isfinite(r["search_err"][i]) else float("nan")
            w.writerow(
                [
                    f"{t[i, 0]:.4f}",
                    f"{t[i, 1]:.4f}",
                    f"{np.hypot(t[i, 0], t[i, 1]):.4f}",
                    f"{np.degrees(np.arctan2(t[i, 1], t[i, 0])):.1f}",
                    RESULT_NAMES.get(int(r["pol_result"][i]), "?"),
                    reason_name(r["pol_reason"][i]),
                    f"{pe:.5f}",
                    f"{se:.5f}",
                    RESULT_NAMES.get(int(r["search_result"][i]), "?"),
                ]
            )


def plot_region(path: str, r: dict, title: str = ""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = r["targets"]
    norm = matplotlib.colors.LogNorm(vmin=0.3, vmax=30)
    fig, axs = plt.subplots(1, 2, figsize=(11, 5.2))
    panels = (
        ("policy (one call, as flown)", r["pol_result"] == RESULT_LANDED, r["pol_err"]),
        ("best of a per-target search from it", np.isfinite(r["search_err"]), r["search_err"]),
    )
    for ax, (name, ok, err) in zip(axs, panels):
        sc = ax.scatter(
            t[ok, 1],
            t[ok, 0],
            c=100 * np.asarray(err)[ok],
            s=40,
            cmap="viridis",
            norm=norm,
            edgecolors="k",
            linewidths=0.3,
        )
        ax.scatter(t[~ok, 1], t[~ok, 0], marker="x", c="r", s=30, label="refused / never landed")
        ax.invert_xaxis()
        ax.set_aspect("equal")
        ax.set_xlabel("dy [m] (left +)")
        ax.set_ylabel("dx [m]")
        ax.set_title(name)
        ax.legend(fontsize=8, loc="lower left")
    fig.colorbar(sc, ax=axs, label="xy landing error [cm]")
    fig.suptitle(title or "flat-jump feasible region")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main_region(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m train region", description=__doc__.split("\n")[0])
    p.add_argument("--robot", default="go1", choices=("go1", "aliengo"))
    p.add_argument("--policy", default="policy/go1", help="run dir, checkpoint or policy/<robot>")
    p.add_argument("--n-az", type=int, default=24)
    p.add_argument("--dists", default=",".join(str(d) for d in DEFAULT_DISTS))
    p.add_argument("--gens", type=int, default=20, help="CMA-ES generations per target")
    p.add_argument("--sigma", type=float, default=1.0, help="initial CMA-ES step [raw units]")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env", default="auto", choices=("auto", "real", "fake"))
    p.add_argument("--out", default=os.path.join("runs", "region"))
    add_backend_args(p)
    a = p.parse_args(argv)
    try:
        dists = [float(x) for x in a.dists.split(",") if x.strip()]
    except ValueError:
        p.error(f"--dists must be comma-separated metres, got {a.dists!r}")
    if a.n_az < 1 or not dists or min(dists) <= 0 or a.gens < 0:
        p.error("need --n-az >= 1, positive --dists and --gens >= 0")
    t = grid(a.n_az, dists)
    net = load_policy(a.policy)
    env = make_env(a.robot, a.threads, kind=a.env, backend=a.backend, ray_address=a.ray_address)
    t0, done = time.time(), [0]

    def progress(n, best):
        done[0] += n
        print(
            f"\r[region] {done[0]} search episodes, {time.time() - t0:.0f} s, targets within "
            f"2 cm: {int(np.sum(best < 0.02))}/{len(best)}",
            end="",
            file=sys.stderr,
            flush=True,
        )

    r = feasible_region(env, net, t, a.gens, a.sigma, a.seed, a.robot, progress)
    print(file=sys.stderr)
    os.makedirs(a.out, exist_ok=True)
    write_region_csv(os.path.join(a.out, "region.csv"), r)
    plot_region(
        os.path.join(a.out, "region.png"), r, f"{a.robot} flat jumps: {a.policy}, search {a.gens} generations"
    )
    d = np.hypot(t[:, 0], t[:, 1])
    print(f"[region] {len(t)} targets, {r['episodes']} episodes, {time.time() - t0:.0f} s")
    print(
        f"{'dist':>6} {'n':>4} {'policy landed':>13} {'refused':>8} {'policy err':>10} "
        f"{'search <2cm':>11} {'search <5cm':>11} {'search med':>10}"
    )
    for dd in dists:
        m = np.isclose(d, dd)
        pl = m & (r["pol_result"] == RESULT_LANDED)
        se = r["search_err"][m]
        print(
            f"{dd:6.2f} {m.sum():4d} {pl.sum():13d} {np.sum(r['pol_result'][m] == RESULT_REJECTED):8d} "
            f"{100 * np.mean(r['pol_err'][pl]) if pl.any() else float('nan'):9.2f}c "
            f"{np.sum(se < 0.02):11d} {np.sum(se < 0.05):11d} "
            f"{100 * np.median(se[np.isfinite(se)]) if np.isfinite(se).any() else float('nan'):9.2f}c"
        )
    print(f"[region] wrote {a.out}/region.csv and {a.out}/region.png")
    return 0
