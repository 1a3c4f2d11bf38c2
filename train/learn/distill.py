"""Supervised regression of the policy mean onto (target -> raw action) pairs.

Used twice: to start the network at the analytic ballistic prior (train.learn.prior, zero
episodes), and to distill actions found by per-target search (train.learn.search) into the
network.  Loss: mean squared error in raw units (raw clip 5: 1 unit = 10 % of a range),
optionally weighted per sample.  The observation normalisation of PolicyNet is fixed.
"""

from __future__ import annotations

import numpy as np
import torch

from ..robots import ACTION_DIM, TARGET_DIM
from .targets import mirror_pairs, observation


def regress(
    policy,
    targets,
    raw,
    weights=None,
    epochs: int = 60,
    batch: int = 256,
    lr: float = 1e-3,
    weight_decay: float = 0.0,
    val_frac: float = 0.0,
    steps: int | None = None,
    seed: int = 0,
    lr_final: float | None = None,
) -> dict:
    """Fit policy(obs(targets)) ~= raw.  Returns {"loss": train MSE, "val": validation MSE}.

    targets (n, 6); raw (n, 13); weights (n,) or None.  `steps` (if given) overrides epochs
    as the number of minibatch updates; lr_final (if given) anneals the step size from lr to
    lr_final on a cosine.  Only the network weights are trained (log_std and the
    normalisation buffers are untouched).
    """
    g = torch.Generator().manual_seed(seed)
    obs = torch.as_tensor(observation(targets))
    y = torch.as_tensor(np.asarray(raw, np.float32))
    w = torch.ones(len(y)) if weights is None else torch.as_tensor(np.asarray(weights, np.float32))
    n = len(y)
    perm = torch.randperm(n, generator=g)
    n_val = int(val_frac * n) if n >= 20 else 0
    val_idx, tr_idx = perm[:n_val], perm[n_val:]
    params = [p for name, p in policy.named_parameters() if name != "log_std"]
    opt = torch.optim.Adam(params, lr=lr, weight_decay=weight_decay)
    n_tr = len(tr_idx)
    bs = min(batch, n_tr)
    total = steps if steps is not None else max(1, epochs * int(np.ceil(n_tr / bs)))
    sched = (
        torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=total, eta_min=lr_final)
        if lr_final is not None
        else None
    )
    losses = []
    policy.train()
    for _ in range(total):
        idx = tr_idx[torch.randint(n_tr, (bs,), generator=g)]
        pred = policy(obs[idx])
        loss = (w[idx, None] * (pred - y[idx]) ** 2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
        if sched is not None:
            sched.step()
        losses.append(loss.item())
    policy.eval()
    out = {"loss": float(np.mean(losses[-max(1, total // 10) :]))}
    if n_val:
        with torch.no_grad():
            out["val"] = float(((policy(obs[val_idx]) - y[val_idx]) ** 2).mean())
    return out


class Dataset:
    """Searched pairs: targets (n, 6), raw actions (n, 13), searched error (n,) [m]."""

    def __init__(self):
        self.targets = np.zeros((0, TARGET_DIM), np.float32)
        self.raw = np.zeros((0, ACTION_DIM), np.float32)
        self.err = np.zeros(0, np.float32)

    def add(self, targets, raw, err):
        self.targets = np.concatenate([self.targets, np.asarray(targets, np.float32)])
        self.raw = np.concatenate([self.raw, np.asarray(raw, np.float32)])
        self.err = np.concatenate([self.err, np.asarray(err, np.float32)])

    def __len__(self):
        return len(self.err)

    def state_dict(self) -> dict:
        return {
            "targets": torch.as_tensor(self.targets),
            "raw": torch.as_tensor(self.raw),
            "err": torch.as_tensor(self.err),
        }

    def load_state_dict(self, d: dict):
        self.targets = d["targets"].numpy()
        self.raw = d["raw"].numpy()
        self.err = d["err"].numpy()


def distill(policy, data: Dataset, cfg: dict, seed: int = 0) -> dict:
    """Regress the policy onto the dataset's pairs whose searched error <= cfg["max_err"]
    (<= cfg["max_err_flat"] for flat targets, when given: with hindsight relabelling every
    flat episode worth imitating is already in the data as an exact pair).
    cfg["mirror"]: also fit the mirror image of every pair (targets.mirror_pairs).
    cfg["max_steps"]: cap on the minibatch updates per call (large hindsight datasets).
    cfg["err_weight_scale"] (s [m]): weight each pair by 1 / (1 + (err / s)^2), with
    s = err_weight_scale + err_weight_dist * (horizontal target distance) when
    cfg["err_weight_dist"] is given (a 4 cm miss on a 0.8 m jump is a good pair)."""
    t, raw, w = training_pairs(data, cfg)
    if len(t) < 2:
        return {"loss": float("nan"), "n": len(t)}
    steps = None
    if cfg.get("max_steps"):
        per_epoch = int(np.ceil(len(t) * (1 - cfg["val_frac"]) / cfg["batch"]))
        steps = min(cfg["epochs"] * per_epoch, int(cfg["max_steps"]))
    st = regress(
        policy,
        t,
        raw,
        weights=w,
        epochs=cfg["epochs"],
        batch=cfg["batch"],
        lr=cfg["lr"],
        weight_decay=cfg["weight_decay"],
        val_frac=cfg["val_frac"],
        steps=steps,
        seed=seed,
    )
    st["n"] = int(len(t) // (2 if cfg.get("mirror") else 1))
    return st


def training_pairs(data: Dataset, cfg: dict):
    """The (targets, raw, weights or None) distill fits: the filters, weights and mirror
    copies of cfg (see distill)."""
    keep = data.err <= cfg["max_err"]
    if cfg.get("max_err_flat") is not None:
        flat = np.abs(data.targets[:, 2]) <= 0.02
        keep &= ~flat | (data.err <= cfg["max_err_flat"])
    t, raw, err = data.targets[keep], data.raw[keep], data.err[keep]
    w = None
    if cfg.get("err_weight_scale") and len(err):  # accurate pairs dominate where they exist; poorer ones
        sc = cfg["err_weight_scale"] + cfg.get("err_weight_dist", 0.0) * np.hypot(t[:, 0], t[:, 1])
        w = 1.0 / (1.0 + (err / sc) ** 2)  # still cover the rest
        w = w / w.mean()  # mean 1: the step size stays that of unweighted fitting
    if cfg.get("mirror"):
        mt, mraw = mirror_pairs(t, raw)
        t, raw = np.concatenate([t, mt]), np.concatenate([raw, mraw])
        w = None if w is None else np.concatenate([w, w])
    return t, raw, w
