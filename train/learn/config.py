"""Named training presets and config helpers.

A config is a nested dict (JSON-able); `resolve(name, overrides)` deep-merges a preset over
BASE.  The resolved config is saved as runs/NAME/config.json.

Presets
  thesis   the thesis authors' PPO: [512,256,128] ELU, std 1.0, entropy 0.01,
           10 epochs x 4 minibatches, lr 1e-3 adaptive on KL 0.01, 4096 episodes/iteration,
           zero (mid-range) initial action, thesis reward form.
  ppo      the small PPO a prototype found best: 64-64, std 0.3 (raw units, raw clip
           5), fixed lr 3e-4, no entropy, a safe initial action, 512 episodes/iteration,
           plus paired (antithetic) sampling per target for a per-target baseline.
  default  search-distill: batched per-target CMA-ES from the network's own action, then
           supervised distillation of the searched actions into the network, repeated;
           optional PPO fine-tuning at the end (train/README.md says why).
  recipe   default plus what the shipped Go1 pipeline learned (docs/training.md): start from
           a warm-start table (policy.init_table, `python -m train warmstart`), hindsight
           relabelling of every landed search episode, mirror augmentation, accuracy-weighted
           distillation, the linear reward and a target mixture weighted towards the eval sets.
  retrain  the recipe continued from a trained network (policy.init_ckpt, the shipped Go1 policy)
           for changed firmware: flown limit excursions score as failures.
"""

from __future__ import annotations

import copy
import json

from .targets import DEFAULT_FEASIBILITY, DEFAULT_REGION

BASE = {
    "robot": "go1",
    "seed": 0,
    "algo": "ppo",  # "ppo" | "search-distill"
    "episodes": 300_000,  # total budget
    # backend "local" | "ray" (train/harness/ray_env.py; ray_address None: a loopback-only Ray
    # instance with `threads` CPUs), docs/cluster.md
    "env": {
        "kind": "auto",
        "threads": 2,
        "max_ticks": 2000,
        "raw_clip": 5.0,
        "backend": "local",
        "ray_address": None,
    },
    "targets": {
        "region": copy.deepcopy(DEFAULT_REGION),
        "exclude_infeasible": True,
        "feasibility": copy.deepcopy(DEFAULT_FEASIBILITY),
        "p_flat": 0.25,
    },
    "reward": {"form": "reference"},  # + any key of train.learn.reward.reward_config
    "policy": {
        "hidden": [64, 64],
        "init_std": 0.3,  # raw units (raw clip 5: 1 unit = 10 % of a range)
        "init": "prior",  # "prior" (fit the ballistic prior) | "bias" | "zero"
        "init_phys": None,  # "bias": safe hand-tuned physical action (13,), or
        "init_raw": None,  # ... directly a raw vector (13,)
        "prior": {},  # parameters of train.learn.prior.ballistic_prior
        "prior_fit": {"n": 8192, "steps": 1500, "lr": 3e-3, "batch": 512},
        "min_std": 0.02,  # floor of the exploration std (raw units)
    },
    "critic": {"hidden": [64, 64]},
    "ppo": {
        "episodes_per_iter": 512,
        "group": 2,  # samples per target; even -> antithetic pairs,
        # advantage = r - mean(r of the same target)
        "adv": "group",  # "group" | "critic" | "batch"
        "adv_norm": True,
        "epochs": 5,
        "minibatches": 4,
        "lr": 3e-4,
        "lr_schedule": "fixed",
        "desired_kl": 0.01,
        "lr_min": 1e-5,
        "lr_max": 1e-2,
        "clip": 0.2,
        "entropy_coef": 0.0,
        "value_coef": 1.0,
        "max_grad_norm": 1.0,
        "critic_lr": 1e-3,
    },
    "search": {
        "targets_per_round": 512,  # targets searched in parallel per round
        "dims": None,  # raw-action indices searched (None = all 13)
        "sigma0": 0.4,  # initial CMA-ES step (raw units)
        "popsize": None,  # None = 4 + floor(3 ln n)
        "max_gens": 4,  # CMA-ES generations per target and round (fake env:
        # many targets x few generations generalise best)
        "err_tol": 0.005,  # [m] stop a target once its best error is below this
        "reg": 0.002,  # cost += reg * |x - x0|^2 (raw units) keeps solutions
        # close to the network's manifold
    },
    "distill": {
        "epochs": 60,
        "batch": 256,
        "lr": 1e-3,
        "weight_decay": 0.0,
        "max_err": 0.05,  # [m] pairs with a worse searched error are dropped
        "val_frac": 0.1,
    },
    "finetune_episodes": 0,  # search-distill: PPO episodes at the end
    "log": {"ckpt_every": 10, "eval_every": 5, "eval_n": 200, "eval_seed": 12345, "eval_set": "omni"},
}

PRESETS = {
    "thesis": {
        "algo": "ppo",
        "reward": {"form": "thesis"},
        "policy": {"hidden": [512, 256, 128], "init_std": 1.0, "init": "zero"},
        "critic": {"hidden": [512, 256, 128]},
        "ppo": {
            "episodes_per_iter": 4096,
            "group": 1,
            "adv": "critic",
            "epochs": 10,
            "minibatches": 4,
            "lr": 1e-3,
            "lr_schedule": "adaptive",
            "desired_kl": 0.01,
            "entropy_coef": 0.01,
            "critic_lr": 1e-3,
        },
    },
    "ppo": {
        "algo": "ppo",
        "policy": {"hidden": [64, 64], "init_std": 0.3, "init": "prior"},
        "ppo": {
            "episodes_per_iter": 512,
            "group": 2,
            "adv": "group",
            "lr": 3e-4,
            "lr_schedule": "fixed",
            "entropy_coef": 0.0,
        },
    },
    "default": {
        "algo": "search-distill",
        "policy": {"hidden": [64, 64], "init_std": 0.1, "init": "prior"},
    },
    "recipe": {
        "algo": "search-distill",
        "episodes": 224_000,  # + the warm-start table's ~76 k = the 300 k aim
        "reward": {"form": "linear"},
        "policy": {
            "hidden": [64, 64],
            "init_std": 0.1,
            "init": "table",
            "init_table": "runs/warm_go1_2.npz",
            "init_table_max_err": 0.15,
        },
        "search": {
            "sigma0": 0.6,
            "max_gens": 12,
            "targets_per_round": 192,
            "hindsight": {"enabled": True, "max_err": 0.03},
        },
        "distill": {"max_err": 0.15, "err_weight_scale": 0.01, "mirror": True, "max_steps": 8000},
        "targets": {
            "mixture": [
                [0.3, "flat-0.6"],
                [0.15, "flat-0.9"],
                [0.1, "height"],
                [0.1, "height-0.75"],
                [0.1, "twist"],
                [0.25, "region"],
            ]
        },
        "log": {"eval_set": "flat-0.6", "ckpt_every": 1, "eval_every": 2},
        # go1_s's landing curriculum: rounds 1-8 land on >= 3 feet, later rounds on two
        # (land_min_feet 2; from scratch on two, go1_r came out worse).  A net trained so
        # flies with land_min_feet = 2 in the robot struct (docs/controller.md, landing balance).
        "env": {"land_min_feet_schedule": [[8, 3], [1_000_000, 2]]},
    },
    "retrain": {
        # the recipe continued from a trained network (the shipped Go1 policy) for changed
        # firmware: no warm start, the landing balance on two feet from the first round, flown
        # joint-limit and no-load-speed excursions scored as failures and never distilled, a
        # mixture weighted towards the evaluation scenarios and long jumps (docs/training.md)
        "algo": "search-distill",
        "episodes": 150_000,
        "reward": {"form": "linear", "flown_limits": True},
        "policy": {"hidden": [64, 64], "init_std": 0.1, "init": "ckpt", "init_ckpt": "policy/go1/policy.pt"},
        "search": {
            "sigma0": 0.6,
            "max_gens": 12,
            "targets_per_round": 192,
            "hindsight": {"enabled": True, "max_err": 0.03, "max_dist": 1.3},
        },
        "distill": {"max_err": 0.15, "err_weight_scale": 0.01, "mirror": True, "max_steps": 8000},
        "targets": {
            "mixture": [
                [0.2, "forward"],
                [0.25, "flat"],
                [0.25, "steps"],
                [0.1, "twist"],
                [0.1, "flat-0.6"],
                [0.1, "region"],
            ]
        },
        "log": {"eval_set": "flat", "ckpt_every": 1, "eval_every": 2},
        "env": {"land_min_feet_schedule": [[1_000_000, 2]]},
    },
}


def deep_merge(base: dict, over: dict) -> dict:
    """Recursive dict merge (over wins); returns a new dict."""
    out = copy.deepcopy(base)
    for k, v in (over or {}).items():
        if isinstance(v, dict) and isinstance(out.get(k), dict) and k != "region":
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def resolve(name: str = "default", overrides: dict | None = None) -> dict:
    """Preset `name` (or a path to a JSON config) over BASE, then overrides."""
    if name in PRESETS:
        cfg = deep_merge(BASE, PRESETS[name])
    else:
        with open(name) as f:
            cfg = deep_merge(BASE, json.load(f))
    cfg["preset"] = name
    return deep_merge(cfg, overrides or {})


def parse_set(items) -> dict:
    """--set a.b=1 --set c=[1,2] -> nested overrides (values parsed as JSON when possible)."""
    out: dict = {}
    for it in items or []:
        key, _, val = it.partition("=")
        try:
            v = json.loads(val)
        except json.JSONDecodeError:
            v = val
        d = out
        parts = key.split(".")
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = v
    return out
