"""The emulated robot's physical jump envelope: what the flown physics allows, without the
firmware's predictive refusals (a benchmark tool, not a test).

For a grid of targets - flat (azimuths x distances), steps up and down onto / off the real
static boxes of train/env/pke_scene.c, in-place and combined twists - a long per-target
batched CMA-ES (train.learn.search.BatchCMA, every instance's population in one env call per
generation) searches the 13 physical action values (pk_action_index_t order, inside the
robot's action_min .. action_max) with the predictive check OFF (Env.set_check(False):
pke_set_check), started from the shipped policy's action and from the analytic prior
(train.learn.prior), one instance per start and seed.  Each candidate is judged only on the
flown episode:

    safe = landed on its feet (result landed, no non-foot contact, no fall)
           and no joint past its position limit (joint_limit_margin >= 0)
           and flown joint speeds within the no-load speed (max_speed_ratio <= 1)
    (torques stay inside the torque-speed envelope: the motor model enforces it)
    cost = err + (VIOLATION + graded excess when not safe)
    err  = xy error (flat), 3-D position error (steps), + ORIENT_W x orientation error (twists)

Per target the best candidate over all instances is kept with its limit ratios and what binds
(speed / joint / torque / contact / none), next to the shipped firmware's verdict on the same
target with default options (compiled-in policy, check on: landed error or refused reason) and
the firmware's verdict on the study's best action (check on).  Targets outside the command
envelope (target_min .. target_max: command validation, which the knob keeps) and step targets
no static scene realises are skipped and listed.

    python -m train envelope [--n-az 16] [--dists 0.3,0.5,0.7,0.9,1.2] [--gens 20]
                             [--popsize 10] [--seeds 0] [--out runs/envelope] [--resume]

Writes OUT/envelope.csv, OUT/skipped.csv and OUT/envelope.ckpt (the search state after each
generation: --resume goes on from it), and with --docs the figures docs/img/envelope_*.png
and the table docs/envelope.md (train.analysis.envelope_report).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import os
import pickle
import sys
import time

import numpy as np

from ..harness.backend import add_backend_args, make_env
from ..learn.prior import ballistic_prior
from ..learn.reward import RESULT_LANDED, RESULT_REJECTED
from ..learn.search import BatchCMA
from ..learn.targets import feasible
from ..protocol import REPO_ROOT, reason_name
from ..robots import get_robot

ORIENT_W = 0.3  # twist targets: orientation error weight in the landing error [m/rad]
VIOLATION = 10.0  # cost added to any unsafe candidate [m]: worse than every safe one
W_EXCESS = 20.0  # graded part of a violation: per rad past a joint limit, per unit of
# speed ratio past 1 [m]
BOX_W = 5.0  # per unit of normalised action outside [0, 1] (clipped when flown) [m]
BIND_SPEED = 0.97  # what binds: max_speed_ratio above this ...
BIND_JOINT = 0.02  # ... joint_limit_margin below this [rad] ...
BIND_TORQUE = 0.99  # ... max_torque_ratio above this
SAFE_ERR = 0.05  # "flown safely within" [m] for the summary share
DEFAULT_POLICY = os.path.join(REPO_ROOT, "policy", "go1")


# ---------------------------------------------------------------- the grid


def flat_targets(n_az: int, dists) -> list:
    return [
        [d * np.cos(2 * np.pi * k / n_az), d * np.sin(2 * np.pi * k / n_az), 0, 0, 0, 0]
        for d in dists
        for k in range(n_az)
    ]


def step_targets(heights, dists, azimuths_deg) -> list:
    return [
        [d * np.cos(np.radians(a)), d * np.sin(np.radians(a)), s * h, 0, 0, 0]
        for h in heights
        for s in (1, -1)
        for d in dists
        for a in azimuths_deg
    ]


def twist_targets(yaws, dists) -> list:
    return [[d, 0, 0, 0, 0, s * y] for y in yaws for s in (1, -1) for d in dists]


def build_grid(a, robot) -> tuple[np.ndarray, list, list]:
    """(targets (n, 6), kinds (n,), skipped [(target, kind, why)])."""
    rows = [(t, "flat") for t in flat_targets(a.n_az, a.dists)]
    rows += [(t, "step") for t in step_targets(a.step_heights, a.step_dists, a.step_az)]
    rows += [(t, "twist") for t in twist_targets(a.twist_yaws, a.twist_dists)]
    keep, kinds, skipped = [], [], []
    for t, kind in rows:
        t = np.round(np.asarray(t, np.float64), 6)
        if np.any(t < robot.target_min - 1e-6) or np.any(t > robot.target_max + 1e-6):
            skipped.append((t, kind, "out_of_envelope"))
        elif kind == "step" and not feasible(t[None])[0]:
            skipped.append((t, kind, "no_static_scene"))
        else:
            keep.append(t)
            kinds.append(kind)
    return np.asarray(keep).reshape(-1, 6), kinds, skipped


# ---------------------------------------------------------------- judging a flown episode


def landing_err(s: dict, targets, kinds) -> np.ndarray:
    step = np.array([k == "step" for k in kinds])
    twist = np.array([k == "twist" for k in kinds])
    e = np.where(step, s["pos_err"], s["xy_err"])
    return e + np.where(twist, ORIENT_W * s["orient_err"], 0.0)


def safe_mask(s: dict) -> np.ndarray:
    return (
        (s["result"].astype(int) == RESULT_LANDED)
        & (s["nonfoot"] < 0.5)
        & (s["fall"] < 0.5)
        & (s["joint_limit_margin"] >= 0.0)
        & (s["max_speed_ratio"] <= 1.0)
    )


def candidate_cost(s: dict, err, u) -> np.ndarray:
    """Landing error plus the penalties of an unsafe flight and of actions outside the box."""
    res = s["result"].astype(int)
    bad_land = (res != RESULT_LANDED) | (s["nonfoot"] > 0.5) | (s["fall"] > 0.5)
    graded = (
        W_EXCESS * np.maximum(-s["joint_limit_margin"], 0.0)
        + W_EXCESS * np.maximum(s["max_speed_ratio"] - 1.0, 0.0)
        + bad_land * VIOLATION
    )
    box = BOX_W * np.sum(np.maximum(u - 1.0, 0.0) + np.maximum(-u, 0.0), axis=-1)
    return err + np.where(safe_mask(s), 0.0, VIOLATION + graded) + box


def binds(s: dict, i: int) -> str:
    """What limits candidate i: the violated limits if unsafe, else the ones it is close to."""
    out = []
    land = int(s["result"][i]) == RESULT_LANDED and s["nonfoot"][i] < 0.5 and s["fall"][i] < 0.5
    if not land:
        out.append("contact")
    if s["max_speed_ratio"][i] > (1.0 if not safe_mask(s)[i] else BIND_SPEED):
        out.append("speed")
    if s["joint_limit_margin"][i] < (0.0 if not safe_mask(s)[i] else BIND_JOINT):
        out.append("joint")
    if s["max_torque_ratio"][i] > BIND_TORQUE:
        out.append("torque")
    return "+".join(out) or "none"


# ---------------------------------------------------------------- the search


def start_actions(targets, robot, policy: str | None) -> list[tuple[str, np.ndarray]]:
    """[(name, physical actions (n, 13))]: the shipped policy's (if loadable) and the prior."""
    starts = []
    if policy:
        from .evaluate import load_policy, policy_actions

        net = load_policy(policy)
        raw = policy_actions(net, targets)
        starts.append(("policy", robot.raw_to_phys(raw, float(net.raw_clip))))
    starts.append(("prior", ballistic_prior(targets, robot)))
    return starts


class Study:
    """The whole search state (pickled as the checkpoint)."""

    def __init__(self, targets, kinds, starts, seeds, sigma, popsize, robot):
        self.targets, self.kinds = targets, kinds
        n = len(targets)
        self.lo, self.span = robot.action_min, robot.action_max - robot.action_min
        x0, self.owner, self.start_name = [], [], []
        for name, phys in starts:
            for seed in seeds:
                x0.append((phys - self.lo) / self.span)
                self.owner.append(np.arange(n))
                self.start_name += [f"{name}/s{seed}"] * n
        self.x0 = np.clip(np.concatenate(x0), 0.0, 1.0)
        self.owner = np.concatenate(self.owner)
        self.cma = BatchCMA(self.x0, sigma, popsize, np.random.default_rng(seeds[0]))
        self.gen = 0
        self.episodes = 0
        self.best_cost = np.full(n, np.inf)
        self.best_u = np.zeros((n, 13))
        self.best_s: dict = {}
        self.best_from = [""] * n
        self.history = []  # (gen, episodes, n safe <= SAFE_ERR, wall s)

    def phys(self, u):
        return (self.lo + np.clip(u, 0.0, 1.0) * self.span).astype(np.float32)

    def judge(self, env, u, inst):
        """Fly candidates u (m, 13) of instances inst (m,); keep each target's best."""
        tg = self.targets[self.owner[inst]]
        kinds = [self.kinds[k] for k in self.owner[inst]]
        s = env.run(tg, self.phys(u), mode=1)
        self.episodes += len(u)
        f = candidate_cost(s, landing_err(s, tg, kinds), u)
        for j in np.argsort(f):
            t = self.owner[inst[j]]
            if f[j] < self.best_cost[t]:
                self.best_cost[t] = f[j]
                self.best_u[t] = u[j]
                self.best_from[t] = self.start_name[inst[j]]
                row = {k: float(v[j]) for k, v in s.items()}
                row["err"] = float(
                    landing_err({k: v[j : j + 1] for k, v in s.items()}, tg[j : j + 1], kinds[j : j + 1])[0]
                )
                row["binds"] = binds(s, j)
                self.best_s[t] = row
        return f

    def step(self, env, err_tol: float = 0.0):
        """One generation of every instance whose target has no safe flight within err_tol."""
        x, _ = self.cma.ask()  # (instances, lam, 13)
        n_inst, lam = x.shape[:2]
        active = self.best_cost[self.owner] > err_tol
        idx = np.nonzero(active)[0]
        f = np.full((n_inst, lam), np.inf)
        if len(idx):
            inst = np.repeat(idx, lam)
            f[idx] = self.judge(env, x[idx].reshape(-1, 13), inst).reshape(len(idx), lam)
        self.cma.tell(x, f, active)
        self.gen += 1


def n_safe_within(st: Study, tol: float = SAFE_ERR) -> int:
    return int(sum(1 for t, r in st.best_s.items() if r["err"] <= tol and st.best_cost[t] < VIOLATION))


def run_study(env, st: Study, gens: int, ckpt: str | None, log=print, err_tol: float = 0.0):
    t0 = time.time()
    if st.gen == 0 and not st.best_s:
        st.judge(env, st.x0, np.arange(len(st.x0)))  # the start points themselves
    while st.gen < gens:
        st.step(env, err_tol)
        st.history.append((st.gen, st.episodes, n_safe_within(st), time.time() - t0))
        if ckpt:
            tmp = ckpt + ".tmp"
            with open(tmp, "wb") as fh:
                pickle.dump(st, fh)
            os.replace(tmp, ckpt)
        log(
            "gen %3d/%d  episodes %7d  safe <= %.0f cm: %d/%d  median best err %.3f m  %.0f s"
            % (
                st.gen,
                gens,
                st.episodes,
                100 * SAFE_ERR,
                n_safe_within(st),
                len(st.targets),
                np.median([r["err"] for r in st.best_s.values()]),
                time.time() - t0,
            )
        )


# ---------------------------------------------------------------- verdicts and output


def firmware_verdict(env, targets) -> dict:
    """The shipped firmware with default options: compiled-in policy, check on."""
    env.set_check(True)
    return env.run(targets, None, mode=2)


def firmware_on_actions(env, targets, phys) -> dict:
    env.set_check(True)
    return env.run(targets, phys, mode=1)


def verdict_str(s: dict, i: int, err: float) -> str:
    res = int(s["result"][i])
    if res == RESULT_REJECTED:
        return "refused:" + reason_name(int(s["reason"][i]))
    if res == RESULT_LANDED:
        return "landed"
    from ..learn.reward import RESULT_NAMES

    return RESULT_NAMES[res]


CSV_COLS = (
    [
        "kind",
        "dx",
        "dy",
        "dz",
        "droll",
        "dpitch",
        "dyaw",
        "dist",
        "azimuth_deg",
        "best_err",
        "safe",
        "binds",
        "best_from",
        "result",
        "xy_err",
        "pos_err",
        "orient_err",
        "max_torque_ratio",
        "max_speed_ratio",
        "joint_limit_margin",
        "nonfoot",
        "fall",
        "action_at_bound",
    ]
    + [f"a{i}" for i in range(13)]
    + ["fw_verdict", "fw_err", "fw_best_action_verdict", "fw_best_action_err"]
)


def result_rows(st: Study, fw: dict, fwb: dict) -> list[dict]:
    rows = []
    for i, t in enumerate(st.targets):
        b = st.best_s[i]
        u = np.clip(st.best_u[i], 0, 1)
        ph = st.phys(u[None])[0]
        fe = landing_err(fw, st.targets, st.kinds)
        fbe = landing_err(fwb, st.targets, st.kinds)
        row = {
            "kind": st.kinds[i],
            **{c: f"{t[k]:.4f}" for k, c in enumerate(CSV_COLS[1:7])},
            "dist": f"{np.hypot(t[0], t[1]):.4f}",
            "azimuth_deg": f"{np.degrees(np.arctan2(t[1], t[0])):.1f}",
            "best_err": f"{b['err']:.4f}",
            "safe": int(st.best_cost[i] < VIOLATION),
            "binds": b["binds"],
            "best_from": st.best_from[i],
            "result": int(b["result"]),
            "action_at_bound": ";".join(str(k) for k in range(13) if u[k] <= 1e-3 or u[k] >= 1 - 1e-3),
        }
        for k in (
            "xy_err",
            "pos_err",
            "orient_err",
            "max_torque_ratio",
            "max_speed_ratio",
            "joint_limit_margin",
        ):
            row[k] = f"{b[k]:.4f}"
        row["nonfoot"], row["fall"] = int(b["nonfoot"]), int(b["fall"])
        row.update({f"a{k}": f"{ph[k]:.4f}" for k in range(13)})
        row["fw_verdict"] = verdict_str(fw, i, fe[i])
        row["fw_err"] = f"{fe[i]:.4f}" if int(fw["result"][i]) != RESULT_REJECTED else ""
        row["fw_best_action_verdict"] = verdict_str(fwb, i, fbe[i])
        row["fw_best_action_err"] = f"{fbe[i]:.4f}" if int(fwb["result"][i]) != RESULT_REJECTED else ""
        rows.append(row)
    return rows


def write_csv(path, rows, cols):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)


def _floats(s: str) -> list[float]:
    return [float(v) for v in s.split(",") if v.strip()]


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="python -m train envelope", description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default="go1")
    ap.add_argument("--n-az", type=int, default=16, help="flat grid azimuths")
    ap.add_argument(
        "--dists", type=_floats, default=_floats("0.3,0.5,0.7,0.9,1.2"), help="flat grid distances [m]"
    )
    ap.add_argument(
        "--step-heights",
        type=_floats,
        default=_floats("0.1,0.2,0.3,0.4"),
        help="step heights, each up (+) and down (-) [m]",
    )
    ap.add_argument(
        "--step-dists",
        type=_floats,
        default=_floats("0.75"),
        help="[m] (a static box exists forward from 0.60-0.70 m, sideways from 0.50 m)",
    )
    ap.add_argument("--step-az", type=_floats, default=_floats("0"), help="step azimuths [deg]")
    ap.add_argument(
        "--twist-yaws", type=_floats, default=_floats("0.785398,1.570796"), help="twists, each + and - [rad]"
    )
    ap.add_argument(
        "--twist-dists",
        type=_floats,
        default=_floats("0,0.4"),
        help="forward distance of the twists (0: in place) [m]",
    )
    ap.add_argument("--gens", type=int, default=20)
    ap.add_argument("--popsize", type=int, default=10)
    ap.add_argument(
        "--err-tol",
        type=float,
        default=0.0,
        help="a target whose best safe flight lands within this [m] stops searching",
    )
    ap.add_argument(
        "--sigma",
        type=float,
        default=0.03,
        help="initial step in the normalised action [0, 1] (the landing is sensitive: "
        "a 0.01 change can move it 15 cm)",
    )
    ap.add_argument("--seeds", type=lambda s: [int(v) for v in s.split(",")], default=[0])
    ap.add_argument("--policy", default=DEFAULT_POLICY, help="'' : prior start only")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(REPO_ROOT, "runs", "envelope"))
    ap.add_argument("--resume", action="store_true", help="go on from OUT/envelope.ckpt")
    ap.add_argument(
        "--docs", action="store_true", help="also write docs/img/envelope_*.png, docs/envelope.md"
    )
    add_backend_args(ap)
    return ap.parse_args(argv)


def main_envelope(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    a = parse_args(argv)
    robot = get_robot(a.robot)
    os.makedirs(a.out, exist_ok=True)
    ckpt = os.path.join(a.out, "envelope.ckpt")
    spec = {
        k: v
        for k, v in vars(a).items()
        if k not in ("gens", "resume", "docs", "threads", "out", "err_tol", "backend", "ray_address")
    }
    key = hashlib.sha1(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:12]
    targets, kinds, skipped = build_grid(a, robot)
    write_csv(
        os.path.join(a.out, "skipped.csv"),
        [
            {"kind": k, **{c: f"{t[i]:.4f}" for i, c in enumerate(CSV_COLS[1:7])}, "why": w}
            for t, k, w in skipped
        ],
        ["kind"] + CSV_COLS[1:7] + ["why"],
    )
    env = make_env(a.robot, a.threads, kind="real", backend=a.backend, ray_address=a.ray_address)
    st = None
    if a.resume and os.path.exists(ckpt):
        with open(ckpt, "rb") as fh:
            st = pickle.load(fh)
        if getattr(st, "key", None) != key:
            print(f"envelope: {ckpt} is of other options: not resumed", file=sys.stderr)
            return 2
        print(f"envelope: resumed at generation {st.gen} ({st.episodes} episodes)")
    if st is None:
        st = Study(
            targets,
            kinds,
            start_actions(targets, robot, a.policy or None),
            a.seeds,
            a.sigma,
            a.popsize,
            robot,
        )
        st.key = key
    print(
        f"envelope: {len(targets)} targets ({kinds.count('flat')} flat, {kinds.count('step')} step, "
        f"{kinds.count('twist')} twist), {len(skipped)} skipped, {len(st.x0)} CMA-ES instances "
        f"x {st.cma.lam} per generation, check OFF"
    )
    t0 = time.time()
    env.set_check(False)
    run_study(env, st, a.gens, ckpt, err_tol=a.err_tol)
    fw = firmware_verdict(env, targets)
    fwb = firmware_on_actions(env, targets, st.phys(st.best_u))
    rows = result_rows(st, fw, fwb)
    path = os.path.join(a.out, "envelope.csv")
    write_csv(path, rows, CSV_COLS)
    print(f"envelope: {st.episodes} episodes in this study, {time.time() - t0:.0f} s this call -> {path}")
    st.calls = getattr(st, "calls", []) + [argv]
    with open(ckpt, "wb") as fh:
        pickle.dump(st, fh)
    with open(os.path.join(a.out, "meta.json"), "w") as fh:
        json.dump(
            {
                "argv": argv,
                "calls": st.calls,
                "episodes": st.episodes,
                "gens": st.gen,
                "history": st.history,
                "targets": len(targets),
                "skipped": len(skipped),
            },
            fh,
        )
    if a.docs:
        from .envelope_report import write_report

        write_report(a.out, argv)
    return 0
