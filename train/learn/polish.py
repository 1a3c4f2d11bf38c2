"""python -m train polish: a final, longer regression of a network onto a run's dataset.

Every search-distill round refits the net for at most `distill.max_steps` updates at a fixed
step size, so consecutive rounds' nets scatter around the fit the data supports (the held-out
error moves by ~0.5 cm from round to round).  `polish` fits once more on the run's final
dataset (same pair filters, accuracy weights and mirror copies as the run's distill config,
train.learn.distill.training_pairs) for many more updates with a cosine-annealed step size, either
continuing from the run's net or from scratch with other hidden widths.  Zero episodes: the
output checkpoint records the source run as its parent, so `python -m train export` sums the
pipeline's episodes through it (train.export.pipeline_stages).

  python -m train polish --ckpt runs/go1_f/ckpt_last.pt --out runs/go1_f/polished.pt \\
      [--hidden 128,128] [--steps 40000] [--lr 1e-3] [--lr-final 1e-5] [--batch 512]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import torch

from ..export import policy_from_checkpoint
from .distill import Dataset, regress, training_pairs
from .ppo import make_policy


def main_polish(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m train polish", description=__doc__.split("\n")[0])
    p.add_argument("--ckpt", required=True, help="a run checkpoint with its dataset (ckpt_*.pt)")
    p.add_argument("--out", required=True, help="output checkpoint (export-ready)")
    p.add_argument(
        "--hidden",
        default=None,
        help="hidden widths, e.g. 128,128 (default: the run's; other widths start from scratch)",
    )
    p.add_argument("--scratch", action="store_true", help="start from fresh weights")
    p.add_argument("--steps", type=int, default=40000)
    p.add_argument("--batch", type=int, default=512)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--lr-final", type=float, default=1e-5)
    p.add_argument("--val-frac", type=float, default=0.05)
    p.add_argument(
        "--weight-decay",
        type=float,
        default=0.0,
        help="Adam L2 penalty on the weights (smaller weights, smaller float32 "
        "rounding; measured in docs/evaluation.md 'Conformance')",
    )
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)
    t0 = time.time()
    st = torch.load(a.ckpt, map_location="cpu", weights_only=False)
    if "data" not in st:
        raise SystemExit(f"polish: {a.ckpt} has no dataset (use a run's ckpt_*.pt, not policy.pt)")
    meta = st.get("metadata") or {}
    cfg = meta.get("config") or {}
    data = Dataset()
    data.load_state_dict(st["data"])
    dcfg = dict(cfg.get("distill") or {"max_err": 0.15})
    t, raw, w = training_pairs(data, dcfg)
    net, _ = policy_from_checkpoint(a.ckpt)
    hidden = [int(x) for x in a.hidden.split(",")] if a.hidden else list(net.hidden)
    if a.scratch or hidden != list(net.hidden):
        torch.manual_seed(a.seed)
        pc = dict(cfg.get("policy") or {}, hidden=hidden)
        pc.setdefault("init_std", 0.1)
        net = make_policy(pc, float(net.raw_clip), init_raw=np.average(raw, axis=0, weights=w))
    torch.set_num_threads(max(1, os.cpu_count() or 1))
    print(
        f"[polish] {len(t)} pairs (mirror {bool(dcfg.get('mirror'))}, weights "
        f"{'on' if w is not None else 'off'}), net {'-'.join(map(str, hidden))}, {a.steps} steps"
    )
    fit = regress(
        net,
        t,
        raw,
        weights=w,
        batch=a.batch,
        lr=a.lr,
        lr_final=a.lr_final,
        weight_decay=a.weight_decay,
        val_frac=a.val_frac,
        steps=a.steps,
        seed=a.seed,
    )
    wall = time.time() - t0
    print(
        f"[polish] train MSE {fit['loss']:.4f}, validation MSE {fit.get('val', float('nan')):.4f} "
        f"(raw units^2), {wall:.0f} s"
    )
    out_meta = {
        "robot": meta.get("robot", cfg.get("robot")),
        "algo": "polish",
        "episodes": 0,
        "iter": 0,
        "wall_s": round(wall, 1),
        "env": meta.get("env"),
        "config": {
            "robot": cfg.get("robot"),
            "policy": {"init": "ckpt", "init_ckpt": os.path.relpath(a.ckpt), "hidden": hidden},
            "polish": {
                k: getattr(a, k)
                for k in (
                    "hidden",
                    "scratch",
                    "steps",
                    "batch",
                    "lr",
                    "lr_final",
                    "val_frac",
                    "seed",
                    "weight_decay",
                )
            },
            "distill": dcfg,
        },
        "fit": fit,
    }
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    torch.save({"policy": net.state_dict(), "policy_config": net.config(), "metadata": out_meta}, a.out)
    print(f"[polish] wrote {a.out}")
    return 0
