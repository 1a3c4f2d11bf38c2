"""The jump policy network, shared by training and by the exporter (train/export.py).

PolicyNet maps one observation (10 values, see ``target_obs``) to the mean of a Gaussian over the
13 raw actions.  The firmware runs exactly the same function (firmware/core/src/pk_policy.c):

    x0  = (obs - obs_mean) / obs_std                   obs [N, 10]
    x1  = ELU(W0 x0 + b0), ... hidden layers           W_i [out, in]
    raw = W_L x_L + b_L                                raw [N, 13], linear output

The firmware then clips raw to [-raw_clip, raw_clip] and maps it affinely to the robot's action
ranges (pk_policy_scale).  ``log_std`` [13] is the learnable exploration noise (training only,
never exported).  ``obs_mean``/``obs_std``/``raw_clip`` are buffers so they travel with the
state dict and are exported into the generated C.

Checkpoint convention (what ``train.export.policy_from_checkpoint`` reads):
    torch.save({"policy": net.state_dict(), "policy_config": net.config(),
                "metadata": {...}}, path)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import torch
from torch import nn

from .contracts import integer

# PK_OBS_DIM and PK_ACTION_DIM (pk_policy.h, pk_types.h), exported by libpronk_env
OBS_DIM = integer("obs_dim")  # dx dy dz [m], droll dpitch dyaw [rad], quat w x y z of the target rotation
ACT_DIM = integer("action_dim")  # pk_action_index_t order

# Training region (thesis 4): dx dy dz [m], droll dpitch dyaw [rad].  The Go1's and the Aliengo's
# target envelope (pk_robot_t target_min / target_max) is this region spelt to 4 decimals in
# float32 (yaw 1.5708f); it stays the thesis' values here because default_obs_norm() is computed
# from them and baked into every exported net (with 1.5708 the committed testnet's obs_std of
# dyaw, qw and qz would change in the 6th digit: 0.9069 -> 0.906902).
# tests/train/test_contracts.py checks it equals both robots' envelope to the struct's rounding.
TARGET_REGION = (
    (-0.6, 1.2),
    (-0.6, 0.6),
    (-0.4, 0.4),
    (-0.2618, 0.2618),
    (-0.2618, 0.2618),
    (-math.pi / 2, math.pi / 2),
)


def euler_zyx_quat(roll: float, pitch: float, yaw: float):
    """(w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll); same formula as pk_policy_obs."""
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def target_obs(dx, dy, dz, droll, dpitch, dyaw):
    """Observation [10] of one target (heading frame), as pk_policy_obs builds it."""
    return (dx, dy, dz, droll, dpitch, dyaw) + euler_zyx_quat(droll, dpitch, dyaw)


def target_obs_torch(targets: torch.Tensor) -> torch.Tensor:
    """Batched ``target_obs``: targets [N, 6] -> obs [N, 10] (same dtype)."""
    h = 0.5 * targets[:, 3:6]
    c, s = torch.cos(h), torch.sin(h)
    cr, cp, cy = c[:, 0], c[:, 1], c[:, 2]
    sr, sp, sy = s[:, 0], s[:, 1], s[:, 2]
    q = torch.stack(
        (
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ),
        dim=1,
    )
    return torch.cat((targets, q), dim=1)


def default_obs_norm(region: Sequence[Sequence[float]] = TARGET_REGION, grid: int = 16):
    """Fixed observation normalisation (mean [10], std [10]) of the uniform training region.

    Displacements and angles: mean and std of a uniform distribution on the interval.  Quaternion
    components: a midpoint-rule average over a grid of (roll, pitch, yaw) - deterministic, no RNG.
    A degenerate interval (e.g. roll fixed at 0) or a near-constant component gets std 1 (then the
    input is only centred).  Values are rounded to 7 decimals and 6 significant digits so they read well in C.
    """
    mean, std = [], []
    for lo, hi in region:
        mean.append(0.5 * (lo + hi))
        std.append((hi - lo) / math.sqrt(12.0))
    ang = [[lo + (hi - lo) * (k + 0.5) / grid for k in range(grid)] for lo, hi in region[3:6]]
    s1 = [0.0] * 4
    s2 = [0.0] * 4
    n = 0
    for r in ang[0]:
        for p in ang[1]:
            for y in ang[2]:
                q = euler_zyx_quat(r, p, y)
                for i in range(4):
                    s1[i] += q[i]
                    s2[i] += q[i] * q[i]
                n += 1
    for i in range(4):
        m = s1[i] / n
        mean.append(m)
        std.append(math.sqrt(max(s2[i] / n - m * m, 0.0)))
    std = [v if v > 1e-3 else 1.0 for v in std]
    rnd = lambda v: float(f"{round(v, 7):.6g}") + 0.0  # noqa: E731  (symmetric means -> exact 0)
    return [rnd(v) for v in mean], [rnd(v) for v in std]


class PolicyNet(nn.Module):
    """ELU MLP obs [N, obs_dim] -> raw action mean [N, act_dim], with obs normalisation inside."""

    def __init__(
        self,
        obs_dim: int = OBS_DIM,
        act_dim: int = ACT_DIM,
        hidden: Iterable[int] = (64, 64),
        activation: str = "elu",
        obs_mean: Sequence[float] | None = None,
        obs_std: Sequence[float] | None = None,
        init_raw: Sequence[float] | None = None,
        init_std: float = 0.3,
        raw_clip: float = 5.0,
        out_gain: float = 0.01,
    ):
        """
        hidden    widths of the hidden layers (the firmware allows up to 5 hidden, each <= 512)
        obs_mean, obs_std  normalisation [obs_dim]; default ``default_obs_norm()``
        init_raw  raw action [act_dim] the mean starts at (output bias); default zeros (mid-range)
        init_std  initial exploration std in raw units (log_std = log(init_std))
        raw_clip  the firmware clips raw to [-raw_clip, raw_clip] before affine scaling (reference: 5)
        out_gain  scale of the initial output weights, small so the mean starts near init_raw
        """
        super().__init__()
        if activation.lower() != "elu":
            raise ValueError("the firmware implements ELU hidden layers only")
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        self.hidden = tuple(int(h) for h in hidden)
        self.activation = "elu"
        self.init_std, self.out_gain = float(init_std), float(out_gain)
        if obs_mean is None or obs_std is None:
            m, s = default_obs_norm()
            obs_mean = m if obs_mean is None else obs_mean
            obs_std = s if obs_std is None else obs_std
        self.register_buffer(
            "obs_mean", torch.as_tensor(obs_mean, dtype=torch.float32).reshape(obs_dim).clone()
        )
        self.register_buffer(
            "obs_std", torch.as_tensor(obs_std, dtype=torch.float32).reshape(obs_dim).clone()
        )
        self.register_buffer("raw_clip", torch.tensor(float(raw_clip), dtype=torch.float32))

        layers = []
        n_in = self.obs_dim
        for h in self.hidden:
            layers += [nn.Linear(n_in, h), nn.ELU()]
            n_in = h
        layers.append(nn.Linear(n_in, self.act_dim))
        self.net = nn.Sequential(*layers)
        self.log_std = nn.Parameter(torch.full((self.act_dim,), math.log(init_std)))

        out = self.net[-1]
        with torch.no_grad():
            out.weight.mul_(out_gain)
            if init_raw is None:
                out.bias.zero_()
            else:
                out.bias.copy_(torch.as_tensor(init_raw, dtype=torch.float32).reshape(self.act_dim))

    # -- inference -----------------------------------------------------------------------
    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """obs [N, obs_dim] -> raw action mean [N, act_dim] (unclipped)."""
        return self.net((obs - self.obs_mean) / self.obs_std)

    def distribution(self, obs: torch.Tensor) -> torch.distributions.Normal:
        """Gaussian policy over raw actions (diagonal, state-independent std)."""
        mean = self.forward(obs)
        return torch.distributions.Normal(mean, self.log_std.exp().expand_as(mean))

    def linear_layers(self):
        """The affine layers in order (what the exporter writes)."""
        return [m for m in self.net if isinstance(m, nn.Linear)]

    def set_init_raw(self, init_raw: Sequence[float], out_gain: float | None = None):
        """Reset the output layer so the mean action starts at init_raw [act_dim]."""
        out = self.net[-1]
        with torch.no_grad():
            if out_gain is not None:
                nn.init.kaiming_uniform_(out.weight, a=math.sqrt(5))
                out.weight.mul_(out_gain)
            out.bias.copy_(torch.as_tensor(init_raw, dtype=torch.float32).reshape(self.act_dim))

    def config(self) -> dict:
        """Constructor kwargs (JSON-able) that rebuild this architecture; weights come from the
        state dict (which also holds obs_mean/obs_std/raw_clip)."""
        return {
            "obs_dim": self.obs_dim,
            "act_dim": self.act_dim,
            "hidden": list(self.hidden),
            "activation": self.activation,
            "raw_clip": float(self.raw_clip),
            "init_std": self.init_std,
            "out_gain": self.out_gain,
            "obs_mean": [float(v) for v in self.obs_mean],
            "obs_std": [float(v) for v in self.obs_std],
        }
