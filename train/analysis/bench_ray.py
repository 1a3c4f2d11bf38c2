"""Ray backend throughput against the local pool, and a scale-out estimate (docs/cluster.md).

In one run, interleaved: a batch like one generation of the recipe's search (its target
mixture, the shipped net's actions + N(0, sigma) raw noise, mode 0) on the local pool and
through the Ray backend (an own loopback instance with --threads CPUs, or --ray-address);
their summaries must be identical.  Then the pieces of the estimate: per-chunk Ray overhead
(a chunk's round trip to an actor and back, nothing flown), the driver's distillation time per
round (the recipe's regression, max_steps updates of batch 256 on 1 and --threads torch
threads) and its reward + CMA-ES work per episode; and from them episodes/s of recipe rounds
on N cores (nodes of --node-cores, one actor each).  Wall-clock: an idle machine.

    RAY_USAGE_STATS_ENABLED=0 .venv/bin/python -m train bench-ray [--n 384] [--repeat 4]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..harness.backend import make_env
from ..harness.ray_env import chunk_bounds
from ..learn import config as C
from ..learn.reward import RESULT_LANDED, compute_reward, reward_config
from ..learn.search import BatchCMA, population_size
from ..learn.targets import eval_set, sample_targets
from ..robots import ACTION_DIM, get_robot

OVERHEAD_CALLS = 40  # chunk round trips timed (median)
OVERHEAD_CHUNK = 64  # episodes of the timed chunk (a 2112-episode generation on 16 actors: ~33-66)
DISTILL_PAIRS = 20_000  # a mid-run dataset (the recipe adds ~2 000 pairs per round)
DISTILL_STEPS_TIMED = 300


def search_batch(n: int, seed: int, sigma: float, policy: str):
    """Targets of the recipe's mixture and the shipped net's raw actions + N(0, sigma)."""
    from .evaluate import load_policy, policy_actions

    rng = np.random.default_rng(seed)
    tc = C.resolve("recipe")["targets"]
    w = np.array([m[0] for m in tc["mixture"]])
    parts = []
    for (_, name), c in zip(tc["mixture"], rng.multinomial(n, w / w.sum())):
        if c and name == "region":
            parts.append(sample_targets(rng, int(c), tc["region"], True, tc["feasibility"], tc["p_flat"]))
        elif c:
            parts.append(eval_set(name, int(c), int(rng.integers(1 << 31)), tc["feasibility"]))
    t = np.concatenate(parts).astype(np.float32)[rng.permutation(n)]
    raw = policy_actions(load_policy(policy), t) + sigma * rng.standard_normal((n, ACTION_DIM))
    return t, raw.astype(np.float32)


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def compare(local, ray, t, raw, repeat: int) -> dict:
    """Interleaved runs of the batch; seconds per run of each and whether they agree."""
    out = {"local": [], "ray": []}
    res = {}
    for _ in range(repeat):
        for name, env in (("local", local), ("ray", ray)):
            out[name].append(timed(lambda e=env, k=name: res.__setitem__(k, e.run(t, raw, 0))))
    out["identical"] = all(np.array_equal(res["local"][k], res["ray"][k]) for k in res["local"])
    out["landed"] = float(np.mean(res["local"]["result"] == RESULT_LANDED))
    return out


def distill_s_per_step(threads: int, batch: int, mirror: bool) -> float:
    """Seconds per regression update of the recipe's net on a mid-run sized dataset."""
    import torch

    from ..learn.distill import regress
    from ..learn.ppo import make_policy

    torch.set_num_threads(threads)
    rng = np.random.default_rng(0)
    t = rng.uniform(-0.6, 0.6, (DISTILL_PAIRS * (2 if mirror else 1), 6))
    pol = make_policy(C.resolve("recipe")["policy"], 5.0, None)
    y = rng.standard_normal((len(t), ACTION_DIM))
    regress(pol, t, y, steps=20, batch=batch)  # warm-up
    return timed(lambda: regress(pol, t, y, steps=DISTILL_STEPS_TIMED, batch=batch)) / DISTILL_STEPS_TIMED


def driver_s_per_episode(summary: dict, t, raw, targets: int, lam: int) -> float:
    """Reward + one CMA-ES ask/tell of a generation (targets x lam), per episode."""
    robot, rcfg = get_robot("go1"), reward_config("linear")
    n = targets * lam
    idx = np.arange(n) % len(t)
    s = {k: v[idx] for k, v in summary.items()}
    x0 = raw[np.arange(targets) % len(raw)].astype(np.float64)
    cma = BatchCMA(x0, 0.6, None, np.random.default_rng(0))

    def gen():
        x, _ = cma.ask()
        r, _ = compute_reward(s, t[idx], raw[idx].astype(np.float64), rcfg, robot=robot)
        cma.tell(x, -r.reshape(targets, lam))

    return float(np.median([timed(gen) for _ in range(5)])) / n


def round_model(cores: int, p: dict) -> dict:
    """One recipe round on `cores` (nodes of p["node_cores"], one actor each): env seconds
    (each batch cut by ray_env.chunk_bounds, an actor's chunks in sequence, each costing
    ceil(size / threads) episode times + the per-chunk overhead), driver seconds (distill +
    reward/CMA per episode; the search waits for it between generations) and episodes/s."""
    threads = min(cores, p["node_cores"])
    actors = max(1, cores // threads)

    def batch_s(n):
        b = chunk_bounds(n, actors, threads)
        size = b[0][1] - b[0][0]
        return math.ceil(len(b) / actors) * (math.ceil(size / threads) * p["t_ep"] + p["t_chunk"])

    gen_eps = p["targets"] * p["lam"]
    env = batch_s(p["targets"]) + p["gens"] * batch_s(gen_eps) + batch_s(p["eval"])
    eps = p["targets"] * (1 + p["gens"] * p["lam"]) + p["eval"]
    drv = p["t_distill"] + eps * p["t_drv_ep"]
    return {"cores": cores, "actors": actors, "eps": eps / (env + drv), "env": env, "drv": drv}


def print_estimate(p: dict, cores_list):
    print(
        "[bench-ray] estimate, one recipe round = %d start points + %d generations x %d x %d + %d "
        "held-out = %d episodes; nodes of %d cores, one actor each:"
        % (
            p["targets"],
            p["gens"],
            p["targets"],
            p["lam"],
            p["eval"],
            p["targets"] * (1 + p["gens"] * p["lam"]) + p["eval"],
            p["node_cores"],
        )
    )
    print("  cores  actors  episodes/s  env s/round  driver s/round  driver share")
    for c in cores_list:
        m = round_model(c, p)
        print(
            "  %5d  %6d  %10.0f  %11.1f  %14.1f  %11.0f%%"
            % (c, m["actors"], m["eps"], m["env"], m["drv"], 100 * m["drv"] / (m["env"] + m["drv"]))
        )
    eps = p["targets"] * (1 + p["gens"] * p["lam"]) + p["eval"]
    drv = p["t_distill"] + eps * p["t_drv_ep"]
    n_star = next((c for c in range(1, 100_000) if round_model(c, p)["env"] <= drv), None)
    print(
        "  the driver's share passes 50 %% at ~%s cores; no cluster passes %.0f episodes/s "
        "(the driver alone: %.1f s per round)" % (n_star, eps / drv, drv)
    )


def parse(argv):
    ap = argparse.ArgumentParser(prog="python -m train bench-ray", description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=384, help="episodes of the compared batch")
    ap.add_argument("--repeat", type=int, default=4)
    ap.add_argument("--threads", type=int, default=2, help="local pool threads (and own Ray CPUs)")
    ap.add_argument("--sigma", type=float, default=0.6, help="raw noise on the net's actions")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--policy", default="policy/go1")
    ap.add_argument("--node-cores", type=int, default=8)
    ap.add_argument("--cores", default="8,32,128")
    ap.add_argument(
        "--ray-address", default=None, help="a running cluster; default: an own loopback instance"
    )
    return ap.parse_args(argv)


def main_bench_ray(argv=None) -> int:
    a = parse(argv)
    t, raw = search_batch(a.n, a.seed, a.sigma, a.policy)
    local = make_env("go1", a.threads, "real")
    ray = make_env("go1", a.threads, "real", quiet=True, backend="ray", ray_address=a.ray_address)
    for env in (local, ray):
        env.run(t[: 4 * a.threads], raw[: 4 * a.threads], 0)  # warm every worker's snapshot
    c = compare(local, ray, t, raw, a.repeat)
    eps = {k: a.n / min(c[k]) for k in ("local", "ray")}
    pair = np.array(c["local"]) / np.array(c["ray"])  # each ray run against the local run before it
    actors = ray.actors()
    print(
        f"[bench-ray] {a.n} episodes (recipe mixture, shipped net + N(0, {a.sigma}) raw; "
        f"{100 * c['landed']:.0f} % landed), {a.repeat} x local then ray, interleaved"
    )
    runs = {k: np.round(c[k], 2) for k in ("local", "ray")}
    print(f"  local ({a.threads} threads): {eps['local']:.1f} episodes/s best  (runs {runs['local']} s)")
    print(
        f"  ray ({len({x['node'] for x in actors})} node(s), {len(actors)} actor(s), {ray.threads} CPUs): "
        f"{eps['ray']:.1f} episodes/s best  (runs {runs['ray']} s)"
    )
    print(
        f"  ray / local: {eps['ray'] / eps['local']:.3f} best against best, {np.median(pair):.3f} median of "
        f"the pairs {np.round(pair, 3)}; summaries identical: {'yes' if c['identical'] else 'NO'}"
    )
    t_chunk = ray.chunk_round_trip(OVERHEAD_CHUNK, OVERHEAD_CALLS)
    print(
        f"  per-chunk overhead: {1e3 * t_chunk:.2f} ms (a {OVERHEAD_CHUNK}-episode chunk to an actor and "
        f"back, nothing flown; median of {OVERHEAD_CALLS})"
    )
    rc = C.resolve("recipe")
    sc, dc = rc["search"], rc["distill"]
    lam = population_size(ACTION_DIM, sc.get("popsize"))
    s = local.run(t, raw, 0)
    t_drv = driver_s_per_episode(s, t, raw, sc["targets_per_round"], lam)
    steps = {n: distill_s_per_step(n, dc["batch"], dc["mirror"]) for n in sorted({1, a.threads})}
    for n, v in steps.items():
        print(
            f"  driver: distill {1e3 * v:.2f} ms per update on {n} torch thread(s) -> "
            f"{v * dc['max_steps']:.1f} s per round at max_steps {dc['max_steps']}"
        )
    print(f"  driver: reward + CMA-ES {1e6 * t_drv:.1f} us per episode")
    p = {
        "t_ep": a.threads / eps["local"],
        "t_chunk": t_chunk,
        "t_distill": min(steps.values()) * dc["max_steps"],
        "t_drv_ep": t_drv,
        "targets": sc["targets_per_round"],
        "gens": sc["max_gens"],
        "lam": lam,
        "eval": rc["log"]["eval_n"] // rc["log"]["eval_every"],
        "node_cores": a.node_cores,
    }
    print(f"  per-episode cost {1e3 * p['t_ep']:.1f} ms per core (local)")
    print_estimate(p, [int(x) for x in a.cores.split(",")])
    ray.close()
    return 0 if c["identical"] else 1
