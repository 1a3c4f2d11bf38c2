"""PPO for single-action (bandit) jump episodes.

Each episode is one (target, raw action) pair with one reward, so there is no bootstrapping:
the advantage is A = r - b(target), with the baseline b either
  "group":  the mean reward of the other samples drawn for the same target in this batch
            (each target is sampled `group` times; with an even group the noise comes in
            antithetic pairs +eps/-eps, which cancels the action-noise part of the baseline),
  "critic": a learned V(target) trained on r (MSE; the thesis/reference choice),
  "batch":  the batch mean.
Advantages are optionally normalised per batch.  The surrogate is the clipped PPO objective
(clip 0.2) over `epochs` x `minibatches` updates, with an optional entropy bonus and either a
fixed or a KL-adaptive learning rate (rsl_rl's rule).
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from ..policy_net import PolicyNet


class Critic(nn.Module):
    """V(obs): ELU MLP obs [N, 10] -> [N], sharing the policy's observation normalisation."""

    def __init__(self, obs_mean, obs_std, hidden=(64, 64)):
        super().__init__()
        self.register_buffer("obs_mean", torch.as_tensor(obs_mean).clone().float())
        self.register_buffer("obs_std", torch.as_tensor(obs_std).clone().float())
        layers, n_in = [], len(obs_mean)
        for h in hidden:
            layers += [nn.Linear(n_in, h), nn.ELU()]
            n_in = h
        layers.append(nn.Linear(n_in, 1))
        self.net = nn.Sequential(*layers)

    def forward(self, obs):
        return self.net((obs - self.obs_mean) / self.obs_std).squeeze(-1)


def make_policy(pcfg: dict, raw_clip: float, init_raw=None) -> PolicyNet:
    """A PolicyNet from the config's "policy" block (hidden, init_std), output bias init_raw."""
    return PolicyNet(hidden=pcfg["hidden"], init_std=pcfg["init_std"], raw_clip=raw_clip, init_raw=init_raw)


class PPO:
    """Bandit PPO state: policy, critic, optimisers, learning rate."""

    def __init__(self, policy: PolicyNet, critic: Critic, cfg: dict, min_std: float = 0.02):
        self.policy, self.critic, self.cfg = policy, critic, cfg
        self.lr = cfg["lr"]
        self.min_log_std = math.log(min_std)
        self.opt = torch.optim.Adam(policy.parameters(), lr=self.lr)
        self.copt = torch.optim.Adam(critic.parameters(), lr=cfg["critic_lr"])

    # ------------------------------------------------------------------ sampling
    def sample(self, obs: np.ndarray, group: int, gen: torch.Generator):
        """Raw actions for obs (n, 10) where consecutive `group` rows share a target.

        Returns (raw (n, 13), logp (n,)) as numpy.  With an even group, rows 2i and 2i+1 of
        each group get noise +eps and -eps."""
        with torch.no_grad():
            o = torch.as_tensor(obs)
            mean = self.policy(o)
            std = self.policy.log_std.clamp(min=self.min_log_std).exp()
            n = len(o)
            eps = torch.randn(n, mean.shape[1], generator=gen)
            if group >= 2 and group % 2 == 0:
                eps = eps.view(n // 2, 2, -1)
                eps[:, 1] = -eps[:, 0]
                eps = eps.view(n, -1)
            raw = mean + std * eps
            logp = torch.distributions.Normal(mean, std).log_prob(raw).sum(-1)
        return raw.numpy(), logp.numpy()

    def mean_action(self, obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return self.policy(torch.as_tensor(obs)).numpy()

    # ------------------------------------------------------------------ update
    def advantages(self, obs, rew, group: int) -> np.ndarray:
        mode = self.cfg["adv"]
        if mode == "group" and group >= 2:
            r = rew.reshape(-1, group)
            # leave-one-out mean of the same target's samples
            b = (r.sum(1, keepdims=True) - r) / (group - 1)
            adv = (r - b).reshape(-1)
        elif mode == "critic" or (mode == "group" and group < 2):
            with torch.no_grad():
                adv = rew - self.critic(torch.as_tensor(obs)).numpy()
        else:
            adv = rew - rew.mean()
        if self.cfg["adv_norm"]:
            adv = (adv - adv.mean()) / (adv.std() + 1e-8)
        return adv.astype(np.float32)

    def update(self, obs, raw, logp_old, rew, group: int, gen: torch.Generator) -> dict:
        """One PPO update on a batch (numpy arrays).  Returns logged statistics."""
        c = self.cfg
        adv = torch.as_tensor(self.advantages(obs, rew, group))
        o = torch.as_tensor(obs)
        a = torch.as_tensor(raw, dtype=torch.float32)
        lp_old = torch.as_tensor(logp_old, dtype=torch.float32)
        r_t = torch.as_tensor(rew, dtype=torch.float32)
        n = len(o)
        mb = max(1, n // c["minibatches"])
        stats = {"loss_pi": [], "loss_v": [], "kl": [], "clipfrac": []}
        for _ in range(c["epochs"]):
            perm = torch.randperm(n, generator=gen)
            for s in range(0, n - mb + 1, mb):
                idx = perm[s : s + mb]
                mean = self.policy(o[idx])
                log_std = self.policy.log_std.clamp(min=self.min_log_std)
                dist = torch.distributions.Normal(mean, log_std.exp())
                lp = dist.log_prob(a[idx]).sum(-1)
                ratio = torch.exp(lp - lp_old[idx])
                s1 = ratio * adv[idx]
                s2 = torch.clamp(ratio, 1 - c["clip"], 1 + c["clip"]) * adv[idx]
                loss_pi = -torch.min(s1, s2).mean() - c["entropy_coef"] * dist.entropy().sum(-1).mean()
                self.opt.zero_grad()
                loss_pi.backward()
                nn.utils.clip_grad_norm_(self.policy.parameters(), c["max_grad_norm"])
                self.opt.step()
                with torch.no_grad():
                    kl = (lp_old[idx] - lp).mean().item()
                    stats["kl"].append(kl)
                    stats["clipfrac"].append(((ratio - 1).abs() > c["clip"]).float().mean().item())
                stats["loss_pi"].append(loss_pi.item())
                if c["lr_schedule"] == "adaptive":
                    if kl > 2 * c["desired_kl"]:
                        self.lr = max(c["lr_min"], self.lr / 1.5)
                    elif 0 < kl < c["desired_kl"] / 2:
                        self.lr = min(c["lr_max"], self.lr * 1.5)
                    for gparam in self.opt.param_groups:
                        gparam["lr"] = self.lr
                if c["adv"] == "critic" or group < 2:
                    v = self.critic(o[idx])
                    loss_v = c["value_coef"] * ((v - r_t[idx]) ** 2).mean()
                    self.copt.zero_grad()
                    loss_v.backward()
                    nn.utils.clip_grad_norm_(self.critic.parameters(), c["max_grad_norm"])
                    self.copt.step()
                    stats["loss_v"].append(loss_v.item())
        with torch.no_grad():
            self.policy.log_std.clamp_(min=self.min_log_std)
        out = {k: float(np.mean(v)) if v else 0.0 for k, v in stats.items()}
        out["lr"] = self.lr
        out["std"] = float(self.policy.log_std.detach().exp().mean())
        return out

    def state_dict(self) -> dict:
        return {
            "policy": self.policy.state_dict(),
            "critic": self.critic.state_dict(),
            "opt": self.opt.state_dict(),
            "copt": self.copt.state_dict(),
            "lr": self.lr,
        }

    def load_state_dict(self, d: dict):
        self.policy.load_state_dict(d["policy"])
        self.critic.load_state_dict(d["critic"])
        self.opt.load_state_dict(d["opt"])
        self.copt.load_state_dict(d["copt"])
        self.lr = d["lr"]
        for g in self.opt.param_groups:
            g["lr"] = self.lr
