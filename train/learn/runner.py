"""The training loop behind `python -m train train` (and `fit`): PPO or search-distill.

Run directory layout (runs/NAME/):
  config.json      the resolved config
  progress.csv     one row per iteration (episodes, wall time, reward, batch xy error, rates,
                   held-out evaluation columns when evaluated)
  tb/              TensorBoard scalars
  ckpt_last.pt     full state (policy, critic, optimisers, RNG states, counters, dataset)
  ckpt_NNNNN.pt    every log.ckpt_every iterations
  policy.pt        export-ready {"policy", "policy_config", "metadata"} (train/export.py)

--resume continues from ckpt_last.pt exactly: the same RNG streams, optimiser moments and
episode counter, and progress.csv rows after the checkpoint are dropped.
Episodes spent on held-out evaluation are counted separately (eval_episodes), not in the
training budget.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import time

import numpy as np
import torch

from ..harness.backend import add_backend_args, make_env
from ..robots import ACTION_DIM, get_robot
from . import config as C
from .distill import Dataset, distill, regress
from .ppo import PPO, Critic, make_policy
from .prior import ballistic_prior
from .reward import (
    RESULT_FAILED,
    RESULT_LANDED,
    RESULT_NO_TOUCHDOWN,
    RESULT_REJECTED,
    compute_reward,
    reward_config,
)
from .search import cma_search, population_size
from .targets import eval_set, observation, sample_targets

CSV_COLS = [
    "iter",
    "phase",
    "episodes",
    "eval_episodes",
    "wall_s",
    "reward_mean",
    "xy_err_mean",
    "xy_err_median",
    "err_mean",
    "landed",
    "fail_rate",
    "reject_rate",
    "notd_rate",
    "search_err_median",
    "std",
    "lr",
    "kl",
    "loss",
    "eval_xy_mean",
    "eval_xy_median",
    "eval_xy_p95",
    "eval_fail",
    "eval_reject",
    "hindsight_pairs",
    "data_pairs",
]


def batch_stats(summary: dict, rew: np.ndarray, info: dict) -> dict:
    """Logged statistics of one batch of episodes."""
    res = info["result"]
    landed = res == RESULT_LANDED
    xy = summary["xy_err"][landed]
    return {
        "reward_mean": float(np.mean(rew)),
        "xy_err_mean": float(np.mean(xy)) if len(xy) else float("nan"),
        "xy_err_median": float(np.median(xy)) if len(xy) else float("nan"),
        "err_mean": float(np.mean(info["err"][landed])) if landed.any() else float("nan"),
        "landed": float(landed.mean()),
        "fail_rate": float(np.mean(res == RESULT_FAILED)),
        "reject_rate": float(np.mean(res == RESULT_REJECTED)),
        "notd_rate": float(np.mean(res == RESULT_NO_TOUCHDOWN)),
    }


def policy_raw(policy, targets) -> np.ndarray:
    """Deterministic (mean) raw actions of the policy for targets (n, 6)."""
    with torch.no_grad():
        return policy(torch.as_tensor(observation(targets))).numpy().astype(np.float64)


def init_policy(cfg: dict, robot, ckpt: dict | None = None) -> torch.nn.Module:
    """Build the policy and set its starting point (prior fit / output bias / zero)."""
    pc = cfg["policy"]
    clip = cfg["env"]["raw_clip"]
    init_raw = None
    if pc["init"] == "bias":
        if pc.get("init_raw") is not None:
            init_raw = np.asarray(pc["init_raw"], np.float64)
        elif pc.get("init_phys") is not None:
            init_raw = robot.phys_to_raw(pc["init_phys"], clip)
        else:
            raise ValueError("policy.init = bias needs policy.init_raw or policy.init_phys")
    if pc["init"] == "table":  # warm start (train/learn/warmstart.py): mean of the solved rows as bias
        if not os.path.exists(pc["init_table"]):
            raise FileNotFoundError(
                f"policy.init_table {pc['init_table']!r} not found: make it with `python -m train "
                f"warmstart --out {pc['init_table']}` (docs/training.md) or pass "
                "--set policy.init_table='\"FILE\"'"
            )
        tab = np.load(pc["init_table"])
        ok = np.isfinite(tab["err"]) & (tab["err"] < pc.get("init_table_max_err", 0.3))
        init_raw = tab["raw"][ok].mean(axis=0)
    if pc["init"] == "ckpt":  # continue from another run's network (same architecture)
        st = ckpt if ckpt is not None else torch.load(pc["init_ckpt"], map_location="cpu", weights_only=False)
        pol = make_policy(pc, clip, None)
        pol.load_state_dict(st["policy"])
        return pol
    pol = make_policy(pc, clip, init_raw)
    if pc["init"] == "table":
        f = pc["prior_fit"]
        regress(
            pol,
            tab["targets"][ok],
            tab["raw"][ok],
            steps=f["steps"],
            batch=min(f["batch"], int(ok.sum())),
            lr=f["lr"],
            seed=cfg["seed"],
        )
    if pc["init"] == "prior":
        f = pc["prior_fit"]
        rng = np.random.default_rng(cfg["seed"] + 7919)
        t = sample_targets(
            rng,
            f["n"],
            cfg["targets"]["region"],
            cfg["targets"]["exclude_infeasible"],
            cfg["targets"]["feasibility"],
        )
        raw = robot.phys_to_raw(ballistic_prior(t, robot, pc["prior"]), clip)
        regress(pol, t, raw, steps=f["steps"], batch=f["batch"], lr=f["lr"], seed=cfg["seed"])
    return pol


def rescued_errors(err, start_result, rescue=None) -> np.ndarray:
    """Dataset errors of searched pairs: err [m] (inf = never landed -> 1e9); with rescue [m],
    a target whose start action (the net's own) was refused but whose search landed counts
    as at most `rescue` accurate - such pairs pull the net back inside the envelope."""
    err = np.asarray(err, np.float64)
    out = np.where(np.isfinite(err), err, 1e9)
    if rescue:
        refused = np.asarray(start_result).astype(int) == RESULT_REJECTED
        out = np.where(refused & np.isfinite(err), np.minimum(out, rescue), out)
    return out


def s0_result(out: dict) -> np.ndarray:
    """Result codes of the search's start points (the net's own actions)."""
    return np.asarray(out["start"]["info"]["result"]).astype(int)


class Trainer:
    """One training run (state + loop).  See the module docstring for the run directory."""

    def __init__(self, cfg: dict, run_dir: str, resume: bool = False, quiet: bool = False, env=None):
        self.cfg, self.run_dir, self.quiet = cfg, run_dir, quiet
        os.makedirs(run_dir, exist_ok=True)
        torch.set_num_threads(max(1, int(cfg["env"]["threads"])))
        self.robot = get_robot(cfg["robot"])
        self.env = env or make_env(
            cfg["robot"],
            cfg["env"]["threads"],
            cfg["env"]["kind"],
            quiet=quiet,
            backend=cfg["env"].get("backend", "local"),
            ray_address=cfg["env"].get("ray_address"),
        )
        self.rcfg = reward_config(**cfg["reward"])
        torch.manual_seed(cfg["seed"])
        self.rng = np.random.default_rng(cfg["seed"])
        self.gen = torch.Generator().manual_seed(cfg["seed"] + 1)
        init_ck = None  # policy.init = "ckpt": read once for the weights and the dataset
        if cfg["policy"]["init"] == "ckpt":
            init_ck = torch.load(cfg["policy"]["init_ckpt"], map_location="cpu", weights_only=False)
        self.policy = init_policy(cfg, self.robot, init_ck)
        self.critic = Critic(self.policy.obs_mean, self.policy.obs_std, cfg["critic"]["hidden"])
        self.ppo = PPO(self.policy, self.critic, cfg["ppo"], cfg["policy"]["min_std"])
        self.data = Dataset()
        if init_ck is not None and cfg["policy"].get("init_data"):
            self.data.load_state_dict(init_ck["data"])
            # pairs found with other firmware (e.g. a changed landing controller) are trusted
            # less: their error grows by this much [m] (distill.err_weight_scale, max_err)
            self.data.err = self.data.err + float(cfg["policy"].get("init_data_err_add", 0.0))
        self.iter = 0
        self.episodes = 0
        self.eval_episodes = 0
        self.wall = 0.0
        lg = cfg["log"]
        self.eval_targets = eval_set(
            lg["eval_set"], lg["eval_n"], lg["eval_seed"], cfg["targets"]["feasibility"]
        )
        self.csv_path = os.path.join(run_dir, "progress.csv")
        if resume and os.path.exists(os.path.join(run_dir, "ckpt_last.pt")):
            self.load(os.path.join(run_dir, "ckpt_last.pt"))
            self._truncate_csv()
        elif os.path.exists(self.csv_path):
            os.remove(self.csv_path)
        cfg_path = os.path.join(run_dir, "config.json")
        if resume and os.path.exists(cfg_path):  # resumed with other settings: keep the old ones
            with open(cfg_path) as f:
                old = json.load(f)
            if old != json.loads(json.dumps(cfg)):
                os.replace(cfg_path, os.path.join(run_dir, f"config_until_{self.iter:05d}.json"))
        with open(cfg_path, "w") as f:
            json.dump(cfg, f, indent=2, sort_keys=True)
        self.tb = None
        try:
            from torch.utils.tensorboard import SummaryWriter

            self.tb = SummaryWriter(os.path.join(run_dir, "tb"), purge_step=self.iter + 1)
        except Exception as e:  # tensorboard missing: CSV only
            if not quiet:
                print(f"[train] TensorBoard disabled: {e}")

    # ------------------------------------------------------------------ persistence
    def state(self) -> dict:
        return {
            "ppo": self.ppo.state_dict(),
            "data": self.data.state_dict(),
            "iter": self.iter,
            "episodes": self.episodes,
            "eval_episodes": self.eval_episodes,
            "wall": self.wall,
            "rng": self.rng.bit_generator.state,
            "gen": self.gen.get_state(),
            "torch_rng": torch.get_rng_state(),
            "policy": self.policy.state_dict(),
            "policy_config": self.policy.config(),
            "metadata": self.metadata(),
        }

    def metadata(self) -> dict:
        return {
            "robot": self.cfg["robot"],
            "preset": self.cfg.get("preset"),
            "algo": self.cfg["algo"],
            "episodes": self.episodes,
            "iter": self.iter,
            "wall_s": round(self.wall, 1),
            "env": "fake" if getattr(self.env, "is_fake", False) else "libpronk_env",
            "config": self.cfg,
        }

    def save(self):
        st = self.state()
        tmp = os.path.join(self.run_dir, "ckpt_last.pt.tmp")
        torch.save(st, tmp)
        os.replace(tmp, os.path.join(self.run_dir, "ckpt_last.pt"))
        every = self.cfg["log"]["ckpt_every"]
        if every and self.iter % every == 0:
            torch.save(st, os.path.join(self.run_dir, f"ckpt_{self.iter:05d}.pt"))
        torch.save(
            {"policy": st["policy"], "policy_config": st["policy_config"], "metadata": st["metadata"]},
            os.path.join(self.run_dir, "policy.pt"),
        )

    def load(self, path: str):
        st = torch.load(path, map_location="cpu", weights_only=False)
        self.ppo.load_state_dict(st["ppo"])
        self.data.load_state_dict(st["data"])
        self.iter, self.episodes = st["iter"], st["episodes"]
        self.eval_episodes, self.wall = st["eval_episodes"], st["wall"]
        self.rng.bit_generator.state = st["rng"]
        self.gen.set_state(st["gen"])
        torch.set_rng_state(st["torch_rng"])

    def _truncate_csv(self):
        if not os.path.exists(self.csv_path):
            return
        with open(self.csv_path) as f:
            rows = [r for r in csv.DictReader(f) if int(r["iter"]) <= self.iter]
        with open(self.csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, CSV_COLS)
            w.writeheader()
            w.writerows(rows)

    def log_row(self, row: dict):
        new = not os.path.exists(self.csv_path)
        with open(self.csv_path, "a", newline="") as f:
            w = csv.DictWriter(f, CSV_COLS, extrasaction="ignore")
            if new:
                w.writeheader()
            w.writerow({k: row.get(k, "") for k in CSV_COLS})
        if self.tb is not None:
            for k, v in row.items():
                if isinstance(v, (int, float)) and k not in ("iter",) and np.isfinite(v):
                    self.tb.add_scalar(f"train/{k}", v, self.episodes)

    # ------------------------------------------------------------------ pieces
    def sample_targets(self, n: int) -> np.ndarray:
        """Training targets.  targets.mixture = [[weight, set], ...] mixes the evaluation-set
        generators (train/learn/targets.py eval_set: flat-0.6, flat-0.9, height, twist, ...) with
        "region" (uniform over the whole training region); default: the region only."""
        tc = self.cfg["targets"]
        mix = tc.get("mixture")
        if not mix:
            return sample_targets(
                self.rng, n, tc["region"], tc["exclude_infeasible"], tc["feasibility"], tc["p_flat"]
            )
        w = np.array([m[0] for m in mix], np.float64)
        counts = self.rng.multinomial(n, w / w.sum())
        parts = []
        for (_, name), c in zip(mix, counts):
            if c == 0:
                continue
            if name == "region":
                parts.append(
                    sample_targets(
                        self.rng,
                        int(c),
                        tc["region"],
                        tc["exclude_infeasible"],
                        tc["feasibility"],
                        tc["p_flat"],
                    )
                )
            else:
                parts.append(
                    eval_set(
                        name, int(c), seed=int(self.rng.integers(1 << 31)), feas_params=tc["feasibility"]
                    )
                )
        t = np.concatenate(parts).astype(np.float32)
        return t[self.rng.permutation(len(t))]

    def land_min_feet_for(self, round_no: int) -> int:
        """Landing balance of round `round_no` (1-based) from env.land_min_feet_schedule, a list
        of [last_round, n]: rounds up to last_round train with land_min_feet n, later rounds
        with the robot's own value (0), which the firmware flies."""
        for last, n in sorted(self.cfg["env"].get("land_min_feet_schedule") or []):
            if round_no <= int(last):
                return int(n)
        return 0

    def _set_landing(self, round_no: int):
        self.env.set_land_min_feet(self.land_min_feet_for(round_no))

    def run_env(self, targets, raw):
        e = self.cfg["env"]
        s = self.env.run(targets, raw.astype(np.float32), 0, e["raw_clip"], e["max_ticks"])
        r, info = compute_reward(s, targets, raw, self.rcfg, robot=self.robot)
        return s, r, info

    def evaluate(self) -> dict:
        """Held-out fixed-seed targets, deterministic (mean) actions."""
        t = self.eval_targets
        s, r, info = self.run_env(t, policy_raw(self.policy, t))
        self.eval_episodes += len(t)
        res = info["result"]
        xy = s["xy_err"][res == RESULT_LANDED]
        return {
            "eval_xy_mean": float(np.mean(xy)) if len(xy) else float("nan"),
            "eval_xy_median": float(np.median(xy)) if len(xy) else float("nan"),
            "eval_xy_p95": float(np.percentile(xy, 95)) if len(xy) else float("nan"),
            "eval_fail": float(np.mean((res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN))),
            "eval_reject": float(np.mean(res == RESULT_REJECTED)),
        }

    def ppo_iteration(self) -> dict:
        pc = self.cfg["ppo"]
        g = max(1, int(pc["group"]))
        nt = max(1, pc["episodes_per_iter"] // g)
        t = np.repeat(self.sample_targets(nt), g, axis=0)
        obs = observation(t)
        raw, logp = self.ppo.sample(obs, g, self.gen)
        s, r, info = self.run_env(t, raw.astype(np.float64))
        self.episodes += len(t)
        st = self.ppo.update(obs, raw, logp, r.astype(np.float32), g, self.gen)
        row = batch_stats(s, r, info)
        row.update({"phase": "ppo", "std": st["std"], "lr": st["lr"], "kl": st["kl"], "loss": st["loss_pi"]})
        return row

    # ------------------------------------------------------------------ loop
    def train(self, episodes: int | None = None):
        total = int(episodes or self.cfg["episodes"])
        ft = int(self.cfg.get("finetune_episodes", 0))
        algo = self.cfg["algo"]
        bar = None
        if not self.quiet:
            from tqdm import tqdm

            bar = tqdm(total=total, initial=min(self.episodes, total), unit="ep", dynamic_ncols=True)
        lg = self.cfg["log"]
        self._set_landing(self.iter + 1)
        if self.iter == 0 and lg["eval_every"] and not os.path.exists(self.csv_path):
            row = self.evaluate()  # the initial policy (iteration 0)
            row.update(
                {
                    "iter": 0,
                    "phase": "init",
                    "episodes": 0,
                    "eval_episodes": self.eval_episodes,
                    "wall_s": 0.0,
                }
            )
            self.log_row(row)
        total = self._trim_search_tail(total, ft)  # a resumed run may already be done
        while self.episodes < total:
            t0 = time.time()
            before = self.episodes
            self._set_landing(self.iter + 1)
            if algo == "search-distill" and self.episodes < total - ft:
                # the round's start points are the network's own actions on fresh targets:
                # their batch stats measure the current policy's generalisation
                row = self._search_round(total - ft - self.episodes)
            elif algo in ("ppo", "search-distill"):
                row = self.ppo_iteration()
            else:
                raise ValueError(f"unknown algo {algo!r}")
            self.iter += 1
            self.wall += time.time() - t0
            total = self._trim_search_tail(total, ft)  # so the last round is evaluated
            if lg["eval_every"] and (self.iter % lg["eval_every"] == 0 or self.episodes >= total):
                row.update(self.evaluate())
            row.update(
                {
                    "iter": self.iter,
                    "episodes": self.episodes,
                    "eval_episodes": self.eval_episodes,
                    "wall_s": round(self.wall, 2),
                }
            )
            self.log_row(row)
            self.save()
            if bar is not None:
                bar.update(self.episodes - before)
                post = {
                    "R": f"{row.get('reward_mean', float('nan')):.3f}",
                    "xy": f"{100 * row.get('xy_err_mean', float('nan')):.1f}cm",
                }
                if "eval_xy_mean" in row:
                    post["eval"] = f"{100 * row['eval_xy_mean']:.1f}cm"
                bar.set_postfix(post)
        if bar is not None:
            bar.close()
        if self.tb is not None:
            self.tb.flush()
        return self

    def _trim_search_tail(self, total: int, ft: int) -> int:
        """The budget to run to: `total`, or - when the search phase has begun and what is left
        of it cannot fund a round's start points plus one generation (such a round would only
        refit on a few relabelled start points) - that remainder left unspent."""
        if self.cfg["algo"] == "search-distill" and self.iter > 0:
            left = total - ft - self.episodes
            if 0 < left < self.min_round_episodes():
                return self.episodes + ft
        return total

    def min_round_episodes(self) -> int:
        """Episodes of the smallest useful search round: every target's start point plus one
        CMA-ES generation (search.targets_per_round x (1 + lambda))."""
        sc = self.cfg["search"]
        nd = ACTION_DIM if sc.get("dims") is None else len(sc["dims"])
        return int(sc["targets_per_round"]) * (1 + population_size(nd, sc.get("popsize")))

    def _focus_failures(self, t: np.ndarray, n_cand: int):
        """search.focus_failures = N: fly the net once on N fresh targets (counted episodes)
        and put the ones that failed (non-foot contact, fall, no touchdown) at the front of
        this round's targets, the sampled ones after them.  Returns (targets, failures)."""
        cand = self.sample_targets(n_cand).astype(np.float64)
        _, _, info = self.run_env(cand, policy_raw(self.policy, cand))
        self.episodes += len(cand)
        res = np.asarray(info["result"]).astype(int)
        bad = cand[(res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN)]
        return np.concatenate([bad, t])[: len(t)], int(len(bad))

    def _search_round(self, budget_left: int) -> dict:
        sc = self.cfg["search"]
        t = self.sample_targets(sc["targets_per_round"]).astype(np.float64)
        n_focus = 0
        if sc.get("focus_failures"):  # screen candidates with the net; search its failures first
            t, n_focus = self._focus_failures(t, int(sc["focus_failures"]))
        x0 = policy_raw(self.policy, t)
        e = self.cfg["env"]
        out = cma_search(
            self.env,
            t,
            x0,
            self.rcfg,
            self.robot,
            sc,
            self.rng,
            e["raw_clip"],
            e["max_ticks"],
            budget=max(budget_left, len(t)),
        )
        self.episodes += out["episodes"]
        s0 = out["start"]
        row = batch_stats(s0["summary"], s0["reward"], s0["info"])
        err = rescued_errors(out["err"], s0_result(out), self.cfg["distill"].get("rescue_err"))
        self.data.add(t, out["raw"], err)
        hs_t, hs_raw, hs_err = out["hindsight"]
        if len(hs_t):  # relabelled flat episodes (search.hindsight_pairs)
            self.data.add(hs_t, hs_raw, hs_err)
        dst = distill(self.policy, self.data, self.cfg["distill"], seed=self.cfg["seed"] + self.iter)
        fin = out["err"][np.isfinite(out["err"])]
        row["focus_failures_found"] = n_focus  # TensorBoard only (not a CSV column)
        row.update(
            {
                "phase": "search",
                "search_err_median": float(np.median(fin)) if len(fin) else float("nan"),
                "hindsight_pairs": int(len(hs_t)),
                "data_pairs": int(len(self.data)),
                "loss": dst.get("loss", float("nan")),
                "kl": 0.0,
                "std": float(self.policy.log_std.detach().exp().mean()),
                "lr": self.cfg["distill"]["lr"],
            }
        )
        return row


# ---------------------------------------------------------------------- CLI
def build_parser(prog="train") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=f"python -m train {prog}")
    p.add_argument("--robot", default=None, choices=("go1", "aliengo"))
    p.add_argument("--config", default="default", help=f"preset {sorted(C.PRESETS)} or a JSON file")
    p.add_argument("--run-dir", required=True)
    p.add_argument("--resume", action="store_true")
    p.add_argument("--episodes", type=int, default=None, help="total training episodes")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--algo", choices=("ppo", "search-distill"), default=None)
    p.add_argument(
        "--env",
        choices=("auto", "real", "fake"),
        default=None,
        help="fake = the analytic test double (never for shipped numbers)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="config override, e.g. --set ppo.lr=1e-4 (JSON values)",
    )
    p.add_argument("--quiet", action="store_true")
    add_backend_args(p, default=None)  # None: the config's env.backend / env.ray_address
    return p


def config_from_args(a) -> dict:
    cfg_path = os.path.join(a.run_dir, "config.json")
    if a.resume and os.path.exists(cfg_path):
        with open(cfg_path) as f:
            cfg = json.load(f)
    else:
        cfg = C.resolve(a.config)
    over = C.parse_set(a.set)
    for key, val in (("robot", a.robot), ("seed", a.seed), ("algo", a.algo), ("episodes", a.episodes)):
        if val is not None:
            over[key] = val
    if a.threads is not None:
        over.setdefault("env", {})["threads"] = a.threads
    if a.env is not None:
        over.setdefault("env", {})["kind"] = a.env
    if a.backend is not None:
        over.setdefault("env", {})["backend"] = a.backend
    if a.ray_address is not None:
        over.setdefault("env", {})["ray_address"] = a.ray_address
    return C.deep_merge(cfg, over)


def main_train(argv=None) -> int:
    a = build_parser().parse_args(argv)
    cfg = config_from_args(a)
    tr = Trainer(cfg, a.run_dir, resume=a.resume, quiet=a.quiet)
    tr.train(cfg["episodes"])
    if not a.quiet:
        print(f"[train] done: {tr.episodes} episodes in {tr.wall:.0f} s -> {a.run_dir}/policy.pt")
    return 0


def main_fit(argv=None) -> int:
    """`fit` = `train --algo search-distill` (the default preset's pipeline)."""
    argv = list(argv or [])
    if "--algo" not in argv:
        argv += ["--algo", "search-distill"]
    return main_train(argv)
