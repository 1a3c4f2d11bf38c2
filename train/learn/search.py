"""Batched per-target CMA-ES over raw actions (numpy only).

The simulator is deterministic, so for a fixed target the landing is a deterministic
function of the 13 raw action values and a per-target black-box search is very effective.
`cma_search` runs one independent CMA-ES (Hansen's standard (mu/mu_w, lambda)
with rank-one + rank-mu covariance updates and cumulative step-size adaptation) per target,
all targets' populations evaluated in ONE env call per generation.

Objective (minimised): cost = -reward(summary) + reg * |x - x0|^2, with x0 the start point
(normally the network's own action), so solutions stay close to what the network already
produces and distill smoothly.  Only the raw-action indices in `dims` are searched.  A
target stops once its best landing error is below err_tol (its episodes are then saved).
"""

from __future__ import annotations

import math

import numpy as np

from ..robots import ACTION_DIM
from .reward import RESULT_LANDED, compute_reward


def population_size(n_dims: int, popsize: int | None = None) -> int:
    """CMA-ES population lambda: popsize, or Hansen's default 4 + floor(3 ln n)."""
    return popsize or 4 + int(3 * math.log(n_dims))


class BatchCMA:
    """T independent CMA-ES instances in dimension n (vectorised)."""

    def __init__(
        self, x0: np.ndarray, sigma0, popsize: int | None = None, rng: np.random.Generator | None = None
    ):
        self.T, self.n = x0.shape
        n = self.n
        self.rng = rng or np.random.default_rng(0)
        self.lam = population_size(n, popsize)
        self.mu = self.lam // 2
        w = math.log(self.mu + 0.5) - np.log(np.arange(1, self.mu + 1))
        self.w = w / w.sum()
        self.mueff = 1.0 / np.sum(self.w**2)
        me = self.mueff
        self.cc = (4 + me / n) / (n + 4 + 2 * me / n)
        self.cs = (me + 2) / (n + me + 5)
        self.c1 = 2 / ((n + 1.3) ** 2 + me)
        self.cmu = min(1 - self.c1, 2 * (me - 2 + 1 / me) / ((n + 2) ** 2 + me))
        self.ds = 1 + 2 * max(0, math.sqrt((me - 1) / (n + 1)) - 1) + self.cs
        self.chiN = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
        self.m = x0.astype(np.float64).copy()
        self.sigma = np.full(self.T, 1.0)
        s0 = np.broadcast_to(np.asarray(sigma0, np.float64), (n,))
        self.C = np.tile(np.diag(s0**2), (self.T, 1, 1))  # step sizes live in C; sigma starts 1
        self.pc = np.zeros((self.T, n))
        self.ps = np.zeros((self.T, n))
        self.gen = 0
        self._eig()

    def _eig(self):
        C = 0.5 * (self.C + np.transpose(self.C, (0, 2, 1)))
        d2, B = np.linalg.eigh(C)
        self.D = np.sqrt(np.maximum(d2, 1e-20))
        self.B = B
        self.invsqrtC = np.einsum("tij,tj,tkj->tik", B, 1 / self.D, B)

    def ask(self) -> tuple[np.ndarray, np.ndarray]:
        """Population (T, lam, n) and the underlying z."""
        z = self.rng.standard_normal((self.T, self.lam, self.n))
        y = np.einsum("tij,tj,tlj->tli", self.B, self.D, z)
        return self.m[:, None, :] + self.sigma[:, None, None] * y, y

    def tell(self, x: np.ndarray, f: np.ndarray, active: np.ndarray | None = None):
        """Update from population x (T, lam, n) with costs f (T, lam); only `active` rows."""
        act = np.ones(self.T, bool) if active is None else active
        n, mu = self.n, self.mu
        order = np.argsort(f, axis=1)[:, :mu]
        xs = np.take_along_axis(x, order[:, :, None], axis=1)  # (T, mu, n)
        m_old = self.m.copy()
        m_new = np.einsum("k,tkn->tn", self.w, xs)
        sig = self.sigma[:, None]
        dm = (m_new - m_old) / sig
        ps = (1 - self.cs) * self.ps + math.sqrt(self.cs * (2 - self.cs) * self.mueff) * np.einsum(
            "tij,tj->ti", self.invsqrtC, dm
        )
        gen = self.gen + 1
        hs = (
            np.linalg.norm(ps, axis=1) / np.sqrt(1 - (1 - self.cs) ** (2 * gen))
            < (1.4 + 2 / (n + 1)) * self.chiN
        ).astype(float)
        pc = (1 - self.cc) * self.pc + hs[:, None] * math.sqrt(self.cc * (2 - self.cc) * self.mueff) * dm
        ys = (xs - m_old[:, None, :]) / sig[:, :, None]
        rank_mu = np.einsum("k,tki,tkj->tij", self.w, ys, ys)
        C = (
            (1 - self.c1 - self.cmu) * self.C
            + self.c1
            * (np.einsum("ti,tj->tij", pc, pc) + ((1 - hs) * self.cc * (2 - self.cc))[:, None, None] * self.C)
            + self.cmu * rank_mu
        )
        sigma = self.sigma * np.exp((self.cs / self.ds) * (np.linalg.norm(ps, axis=1) / self.chiN - 1))
        a = act
        self.m[a], self.ps[a], self.pc[a], self.C[a], self.sigma[a] = m_new[a], ps[a], pc[a], C[a], sigma[a]
        self.gen = gen
        self._eig()


HINDSIGHT_DEFAULTS = {
    "enabled": False,
    "max_cost": 1.0,
    "max_tilt": 0.05,
    "min_joint_margin": 0.0,
    "max_speed_ratio": 1.0,
    "max_dist": 0.95,
    "max_err": 0.02,
}


def hindsight_pairs(targets, raw, summary: dict, info: dict, hcfg: dict):
    """Relabel flat episodes by where they actually settled (hindsight relabelling).

    On flat ground an episode depends on its target only through the thrust azimuth
    az = atan2(dy, dx) (pk_jump_command; 0 for an in-place target), the firmware's ballistic
    acceptance test and z_land (start height + dz, the same for every flat target).  So the
    target is moved ALONG its own ray to the distance s = p.u the jump actually covered (u the
    unit vector of the target, p the settled position) and given the achieved heading change:
    flown again with the same action the trajectory is the same one, and the relabelled pair's
    error is exactly the lateral miss |p - s u| (for in-place targets: the drift |p|).  The
    pair (new target, raw, that error) is kept when the error is <= max_err [m] and the jump is
    worth imitating: landed on the feet (no non-foot contact), trunk level at settle (|roll|,
    |pitch| <= max_tilt [rad]), every joint inside its limits all episode
    (joint_limit_margin >= min_joint_margin [rad]) and within the no-load speed
    (max_speed_ratio <= max_speed_ratio), path and terminal costs without the
    orientation term (which the relabelling removes) <= max_cost, s in (0.05, max_dist] m.
    Returns (targets (m, 6), raw (m, 13), err (m,)).
    """
    h = dict(HINDSIGHT_DEFAULTS, **hcfg)
    t = np.asarray(targets, np.float64)
    res = np.asarray(summary["result"]).astype(int)
    flat = (np.abs(t[:, 2]) <= 0.02) & (t[:, 3] == 0) & (t[:, 4] == 0)
    cost = info["cost_total"] - info.get("cost_orient_err", 0.0)
    x, y, yaw = summary["ach_x"], summary["ach_y"], summary["ach_yaw"]
    d = np.hypot(t[:, 0], t[:, 1])
    inplace = (np.abs(t[:, 0]) < 1e-5) & (np.abs(t[:, 1]) < 1e-5)  # pk_jump_command: az = 0
    u = np.stack([t[:, 0], t[:, 1]], 1) / np.maximum(d, 1e-9)[:, None]
    s = x * u[:, 0] + y * u[:, 1]
    err = np.where(inplace, np.hypot(x, y), np.hypot(x - s * u[:, 0], y - s * u[:, 1]))
    s = np.where(inplace, 0.0, s)
    keep = (
        flat
        & (res == RESULT_LANDED)
        & (summary["nonfoot"] < 0.5)
        & (np.abs(summary["ach_roll"]) <= h["max_tilt"])
        & (np.abs(summary["ach_pitch"]) <= h["max_tilt"])
        & (summary["joint_limit_margin"] >= h["min_joint_margin"])
        & (np.asarray(summary.get("max_speed_ratio", np.zeros(len(t)))) <= h["max_speed_ratio"])
        & (cost <= h["max_cost"])
        & (err <= h["max_err"])
        & (inplace | ((s > 0.05) & (s <= h["max_dist"])))
        & (np.abs(yaw) <= np.pi / 2)
    )
    nt = np.zeros((int(keep.sum()), 6))
    nt[:, 0] = (s * u[:, 0])[keep]
    nt[:, 1] = (s * u[:, 1])[keep]
    nt[:, 5] = yaw[keep]
    ok = (nt[:, 0] >= -0.6) & (nt[:, 0] <= 1.2) & (np.abs(nt[:, 1]) <= 0.6)
    return (
        nt[ok].astype(np.float32),
        np.asarray(raw, np.float64)[keep][ok],
        err[keep][ok].astype(np.float32),
    )


def cma_search(
    env,
    targets,
    x0_raw,
    reward_cfg: dict,
    robot,
    scfg: dict,
    rng: np.random.Generator,
    raw_clip: float = 5.0,
    max_ticks: int = 2000,
    budget: int | None = None,
    progress=None,
) -> dict:
    """Search a raw action for each target.

    targets (T, 6), x0_raw (T, 13) start actions.  Returns dict with best raw (T, 13), best
    error (T,) [m] (inf if it never landed), best reward (T,), best result code (T,),
    episodes used, generations, and "start" = {summary, reward, info} of the start points,
    which are evaluated first (1 episode per target).
    """
    targets = np.asarray(targets, np.float64)
    x0_raw = np.asarray(x0_raw, np.float64)
    T = len(targets)
    dims = np.arange(ACTION_DIM) if scfg.get("dims") is None else np.asarray(scfg["dims"], int)
    reg = scfg.get("reg", 0.0)
    hcfg = scfg.get("hindsight") or {}
    hs = []  # relabelled (target, raw) pairs per env call

    def evaluate(tg, raw, full=False):
        s = env.run(tg, raw.astype(np.float32), 0, raw_clip, max_ticks)
        r, info = compute_reward(s, tg, raw, reward_cfg, robot=robot)
        if hcfg.get("enabled"):
            hs.append(hindsight_pairs(tg, raw, s, info, hcfg))
        if full:
            return s, r, info
        return r, info["err"], info["result"]

    s0, r0, info0 = evaluate(targets, x0_raw, full=True)
    e0, res0 = info0["err"], info0["result"]
    episodes = T
    best_raw = x0_raw.copy()
    best_f = -r0
    best_err = np.where(res0 == RESULT_LANDED, e0, np.inf)
    best_r, best_res = r0.copy(), res0.copy()
    cma = BatchCMA(x0_raw[:, dims], scfg["sigma0"], scfg.get("popsize"), rng)
    lam = cma.lam
    active = best_err > scfg["err_tol"]
    gens = 0
    while active.any() and gens < scfg["max_gens"]:
        if budget is not None and episodes + active.sum() * lam > budget:
            break
        x, _ = cma.ask()  # (T, lam, nd)
        idx = np.nonzero(active)[0]
        full = np.repeat(x0_raw[idx, None, :], lam, axis=1)
        full[:, :, dims] = x[idx]
        flat = full.reshape(-1, ACTION_DIM)
        tg = np.repeat(targets[idx], lam, axis=0)
        r, e, res = evaluate(tg, flat)
        episodes += len(flat)
        f = -r + reg * np.sum((flat - np.repeat(x0_raw[idx], lam, axis=0)) ** 2, axis=1)
        f = f.reshape(len(idx), lam)
        e = np.where(res == RESULT_LANDED, e, np.inf).reshape(len(idx), lam)
        ff = np.full((T, lam), np.inf)
        ff[idx] = f
        cma.tell(x, ff, active)
        # best so far (by cost)
        j = np.argmin(f, axis=1)
        fj = f[np.arange(len(idx)), j]
        better = fj < best_f[idx]
        bi = idx[better]
        best_f[bi] = fj[better]
        best_raw[bi] = full[better, j[better]]
        best_err[bi] = e[better, j[better]]
        best_r[bi] = r.reshape(len(idx), lam)[better, j[better]]
        best_res[bi] = res.reshape(len(idx), lam)[better, j[better]]
        active = best_err > scfg["err_tol"]
        gens += 1
        if progress is not None:
            progress(len(flat), best_err)
    hs_t = np.concatenate([h[0] for h in hs]) if hs else np.zeros((0, 6))
    hs_raw = np.concatenate([h[1] for h in hs]) if hs else np.zeros((0, ACTION_DIM))
    hs_err = np.concatenate([h[2] for h in hs]) if hs else np.zeros(0)
    return {
        "raw": best_raw,
        "err": best_err,
        "reward": best_r,
        "result": best_res,
        "episodes": episodes,
        "gens": gens,
        "hindsight": (hs_t, hs_raw, hs_err),
        "start": {"summary": s0, "reward": r0, "info": info0},
    }
