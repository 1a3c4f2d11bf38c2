"""Jump batches, evaluation sets and plots (`python -m train jumps|eval|plot`).

jumps  one jump per row of a targets CSV (dx,dy,dz,droll,dpitch,dyaw) -> results CSV
eval   fixed-seed target sets (train.learn.targets.eval_set), per-bin statistics, CSV + PNGs
plot   landing error vs training episodes of a run directory (progress.csv) -> PNG

Transports: "inproc" runs libpronk_env.so in this process, with the compiled-in policy
(action_mode 2) or, with --policy DIR|FILE, the Python network's raw output (mode 0).
"lcm" runs the same jumps through pronk_fw + pronk_sim over LCM in lockstep (train/harness/hil.py),
one fresh pair per target (tests/hil/test_transport.py: agrees with inproc to float precision).
--max-shorten F lets the firmware fly a refused flat jump up to F shorter (column `scale`).
"""

from __future__ import annotations

import argparse
import csv
import os

import numpy as np

from ..harness.backend import add_backend_args, make_env
from ..learn.reward import (
    RESULT_FAILED,
    RESULT_LANDED,
    RESULT_NAMES,
    RESULT_NO_TOUCHDOWN,
    RESULT_REJECTED,
)
from ..learn.targets import EVAL_SETS, eval_set, observation
from ..protocol import REASON_NO_SCENE, reason_name

TARGET_COLS = ["dx", "dy", "dz", "droll", "dpitch", "dyaw"]
OUT_COLS = TARGET_COLS + [
    "result",
    "reason",
    "x",
    "y",
    "z",
    "roll",
    "pitch",
    "yaw",
    "xy_err",
    "pos_err",
    "yaw_err",
    "orient_err",
    "nonfoot_contact",
    "max_torque_ratio",
    "max_speed_ratio",
    "joint_limit_margin",
    "scale",
]


def load_policy(path: str):
    """A PolicyNet from a run directory (its policy.pt), a checkpoint file or ckpt_last.pt."""
    from ..export import policy_from_checkpoint

    if os.path.isdir(path):
        for name in ("policy.pt", "ckpt_last.pt"):
            if os.path.exists(os.path.join(path, name)):
                path = os.path.join(path, name)
                break
    net, _ = policy_from_checkpoint(path)
    return net


def policy_actions(net, targets) -> np.ndarray:
    import torch

    with torch.no_grad():
        return net(torch.as_tensor(observation(targets))).numpy()


def run_jumps_inproc(
    targets,
    robot: str = "go1",
    policy: str | None = None,
    threads: int = 2,
    env_kind: str = "auto",
    max_ticks: int = 2000,
    env=None,
    max_shorten: float = 0.0,
    backend: str = "local",
    ray_address: str | None = None,
) -> dict:
    """Summary dict of one jump per target (n, 6) through libpronk_env (this process's pool
    or, backend "ray", Ray actors: docs/cluster.md).  max_shorten: see pk_jump_cmd_t
    (compiled-in policy only: the firmware re-plans with its own net)."""
    env = env or make_env(robot, threads, env_kind, backend=backend, ray_address=ray_address)
    if policy:
        if max_shorten:
            raise ValueError("max_shorten needs the compiled-in policy (no --policy)")
        net = load_policy(policy)
        clip = float(net.raw_clip)
        return env.run(targets, policy_actions(net, targets), 0, clip, max_ticks)
    if max_shorten:
        if getattr(env, "is_fake", False):
            raise ValueError("max_shorten needs the real environment (the test double has no firmware)")
        return env.run(targets, None, 2, 5.0, max_ticks, max_shorten=max_shorten)
    return env.run(targets, None, 2, 5.0, max_ticks)


def run_jumps_lcm(
    targets,
    robot: str = "go1",
    policy: str | None = None,
    max_shorten: float = 0.0,
    progress: bool = False,
    **kw,
) -> dict:
    """Jumps through the real firmware (pronk_fw) and emulator (pronk_sim) over LCM, one fresh
    lockstep pair per target (train/harness/hil.py), in a private network namespace when possible.
    Without --policy the firmware plans with its compiled-in policy (as inproc mode 2); with
    --policy the Python net's raw output is scaled to physical values here and flown as a
    hand-set action (pronk_fw --action)."""
    from ..harness import hil
    from ..robots import get_robot

    rb = get_robot(robot)
    t = np.asarray(targets, np.float64)
    actions = [None] * len(t)
    if policy:
        if max_shorten:
            raise ValueError("max_shorten needs the compiled-in policy (no --policy)")
        net = load_policy(policy)
        phys = rb.raw_to_phys(policy_actions(net, t), float(net.raw_clip))
        actions = list(phys)
    rows = []
    for i, (ti, ai) in enumerate(zip(t, actions)):
        if progress:  # a few seconds per jump: say where we are (stderr, one line)
            import sys

            print(
                f"\r[jumps] lcm {i + 1}/{len(t)}",
                end="" if i + 1 < len(t) else "\n",
                file=sys.stderr,
                flush=True,
            )
        if hil.no_scene(robot, ti):  # as the env: not flown
            rows.append({"result": float(RESULT_REJECTED), "reason": float(REASON_NO_SCENE), "scale": 1.0})
            continue
        summ, log, logd, _ = hil.run_jump_lcm(robot, ti, action=ai, max_shorten=max_shorten)
        os.unlink(log)
        if summ["result"] == RESULT_REJECTED:  # rejected: nothing flown (the env reports zeros too)
            summ.update(max_torque_ratio=0.0, max_speed_ratio=0.0, joint_limit_margin=0.0)
        else:
            summ.update(hil.limit_ratios(logd, robot, int(summ.get("tick_end", 1 << 62))))
        rows.append(summ)
    keys = sorted({k for r in rows for k in r})
    return {k: np.array([r.get(k, 0.0) for r in rows], np.float64) for k in keys}


def summary_rows(targets, s: dict) -> list[dict]:
    """OUT.csv rows from targets and a summary dict."""
    rows = []
    for i, t in enumerate(np.asarray(targets)):
        res = int(s["result"][i])
        reason = int(s["reason"][i]) if "reason" in s else 0
        r = {c: float(t[j]) for j, c in enumerate(TARGET_COLS)}
        r.update(
            {
                "result": RESULT_NAMES.get(res, str(res)),
                "reason": reason_name(reason),
                "x": s["ach_x"][i],
                "y": s["ach_y"][i],
                "z": s["ach_z"][i],
                "roll": s["ach_roll"][i],
                "pitch": s["ach_pitch"][i],
                "yaw": s["ach_yaw"][i],
                "xy_err": s["xy_err"][i],
                "pos_err": s["pos_err"][i],
                "yaw_err": s["yaw_err"][i],
                "orient_err": s["orient_err"][i],
                "nonfoot_contact": int(s["nonfoot"][i] > 0.5),
                "max_torque_ratio": s["max_torque_ratio"][i],
                "max_speed_ratio": s["max_speed_ratio"][i],
                "joint_limit_margin": s["joint_limit_margin"][i],
                "scale": s["scale"][i] if "scale" in s else 1.0,
            }
        )
        rows.append(r)
    return rows


def write_csv(path: str, rows: list[dict], cols=OUT_COLS):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def read_targets(path: str) -> np.ndarray:
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r.get(c, 0.0) or 0.0) for c in TARGET_COLS] for r in rows], np.float32).reshape(
        -1, 6
    )


def _common_args(p):
    p.add_argument("--robot", default="go1", choices=("go1", "aliengo"))
    p.add_argument("--transport", default="inproc", choices=("inproc", "lcm"))
    p.add_argument("--policy", default=None, help="run dir or torch checkpoint (Python net, mode 0)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument(
        "--env",
        default="auto",
        choices=("auto", "real", "fake"),
        help="fake = the analytic test double (never for shipped numbers)",
    )
    add_backend_args(p)
    p.add_argument("--max-ticks", type=int, default=2000)
    p.add_argument(
        "--max-shorten",
        type=float,
        default=0.0,
        metavar="F",
        help="a refused flat jump may be flown up to F (0..0.75) shorter, in steps of "
        "0.05 (firmware re-plans; compiled-in policy only; column `scale`); "
        "default 0: as commanded or refused",
    )


class TransportUnavailable(SystemExit):
    pass


def _run(a, targets) -> dict:
    if not 0.0 <= a.max_shorten <= 0.75:
        raise SystemExit(f"error: --max-shorten {a.max_shorten} outside [0, 0.75]")
    try:
        if a.transport == "lcm" and a.backend != "local":
            raise ValueError("--backend ray flies in process (--transport inproc)")
        if a.transport == "lcm":
            try:
                return run_jumps_lcm(
                    targets, a.robot, policy=a.policy, max_shorten=a.max_shorten, progress=True
                )
            except NotImplementedError as e:
                import sys

                print(f"error: {e}", file=sys.stderr)
                raise TransportUnavailable(2) from e
        return run_jumps_inproc(
            targets,
            a.robot,
            a.policy,
            a.threads,
            a.env,
            a.max_ticks,
            max_shorten=a.max_shorten,
            backend=a.backend,
            ray_address=a.ray_address,
        )
    except ValueError as e:  # bad option combinations (e.g. --max-shorten with --policy)
        raise SystemExit(f"error: {e}") from e


def main_jumps(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m train jumps")
    _common_args(p)
    p.add_argument("--targets", required=True, help="CSV with columns dx,dy,dz,droll,dpitch,dyaw")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    t = read_targets(a.targets)
    s = _run(a, t)
    rows = summary_rows(t, s)
    write_csv(a.out, rows)
    res = np.asarray(s["result"]).astype(int)
    nosc = int(np.sum((res == RESULT_REJECTED) & (np.asarray(s["reason"]).astype(int) == REASON_NO_SCENE)))
    print(
        f"[jumps] {len(t)} jumps -> {a.out}: landed {np.sum(res == RESULT_LANDED)}, rejected "
        f"{np.sum(res == RESULT_REJECTED)}, failed {np.sum(res == RESULT_FAILED)}, "
        f"not settled {np.sum(res == RESULT_NO_TOUCHDOWN)}"
    )
    if nosc:
        print(
            f"[jumps] {nosc} of the rejected are step targets no static scene realises "
            "(reason no_static_scene, not flown): a box edge needs the landing footprint clear "
            "of the start footprint and of the legs below the box top, 5 cm each side (Go1: "
            ">= 0.46 m sideways, >= 0.58-0.68 m forward or back; docs/evaluation.md)"
        )
    return 0


# ---------------------------------------------------------------------- statistics
def bin_spec(name: str):
    """(key function of a target row, bin edges, label) per eval set."""
    if name == "twist":
        return (lambda t: np.degrees(t[:, 5]), np.arange(-90, 91, 15), "target yaw [deg]")
    if name in ("height", "height-0.75"):
        return (lambda t: t[:, 2], np.array([-0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2]), "dz [m]")
    if name == "forward":
        return (lambda t: t[:, 0], np.arange(0, 1.21, 0.2), "dx [m]")
    if name == "flat-0.9":
        return (lambda t: np.hypot(t[:, 0], t[:, 1]), np.array([0.6, 0.7, 0.8, 0.9]), "distance [m]")
    return (
        lambda t: np.hypot(t[:, 0], t[:, 1]),
        np.array([0, 0.15, 0.3, 0.45, 0.6, 0.9, 1.35]),
        "distance [m]",
    )


def bin_table(name: str, targets, s: dict) -> list[dict]:
    """Per-bin statistics: n, mean/median/p95 xy and 3-D error [m] and yaw error [deg] over
    landed jumps, failure (failed or not settled) and rejection rates."""
    key, edges, _ = bin_spec(name)
    k = key(np.asarray(targets, np.float64))
    res = np.asarray(s["result"]).astype(int)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (k >= lo) & (k <= hi if hi == edges[-1] else k < hi)
        if not m.any():
            continue
        ok = m & (res == RESULT_LANDED)
        e, p, y = s["xy_err"][ok], s["pos_err"][ok], np.degrees(s["yaw_err"][ok])
        st = lambda v, f: float(f(v)) if len(v) else float("nan")  # noqa: E731
        out.append(
            {
                "bin": f"[{lo:g},{hi:g}]",
                "n": int(m.sum()),
                "xy_mean": st(e, np.mean),
                "xy_median": st(e, np.median),
                "xy_p95": st(e, lambda v: np.percentile(v, 95)),
                "pos_mean": st(p, np.mean),
                "yaw_mean_deg": st(y, np.mean),
                "yaw_max_deg": st(y, np.max),
                "fail_rate": float(np.mean((res[m] == RESULT_FAILED) | (res[m] == RESULT_NO_TOUCHDOWN))),
                "reject_rate": float(np.mean(res[m] == RESULT_REJECTED)),
            }
        )
    return out


def print_table(rows: list[dict], title: str):
    print(title)
    print(
        f"{'bin':>14} {'n':>5} {'xy mean':>8} {'median':>7} {'p95':>7} {'3D mean':>8} "
        f"{'yaw°':>6} {'yaw° max':>8} {'fail':>6} {'reject':>6}"
    )
    for r in rows:
        print(
            f"{r['bin']:>14} {r['n']:>5} {100 * r['xy_mean']:7.2f}c {100 * r['xy_median']:6.2f}c "
            f"{100 * r['xy_p95']:6.2f}c {100 * r['pos_mean']:7.2f}c {r['yaw_mean_deg']:6.2f} "
            f"{r['yaw_max_deg']:8.2f} {100 * r['fail_rate']:5.1f}% {100 * r['reject_rate']:5.1f}%"
        )


def plot_eval(name: str, targets, s: dict, out_dir: str) -> list[str]:
    """Thesis-style figures: error vs distance (or dz / yaw), target vs achieved distance,
    yaw error bars per 15 deg bin (twist)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.asarray(targets, np.float64)
    res = np.asarray(s["result"]).astype(int)
    ok = res == RESULT_LANDED
    key, edges, label = bin_spec(name)
    k = key(t)
    files = []
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    if name == "twist":
        centers, means = [], []
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = ok & (k >= lo) & (k <= hi)
            centers.append(0.5 * (lo + hi))
            means.append(np.degrees(np.mean(s["yaw_err"][m])) if m.any() else np.nan)
        ax[0].bar(centers, means, width=12, color="tab:blue")
        ax[0].set_xlabel(label)
        ax[0].set_ylabel("mean |yaw error| [deg]")
        ax[0].set_title("yaw error per 15° bin")
        ax[1].scatter(k[ok], np.degrees(s["ach_yaw"][ok]), s=6)
        ax[1].plot([-90, 90], [-90, 90], "k--", lw=1)
        ax[1].set_xlabel(label)
        ax[1].set_ylabel("achieved yaw [deg]")
    else:
        ax[0].scatter(k[ok], 100 * s["xy_err"][ok], s=6, alpha=0.6, label="landed")
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = ok & (k >= lo) & (k <= hi)
            if m.any():
                ax[0].hlines(100 * np.mean(s["xy_err"][m]), lo, hi, colors="r")
        bad = ~ok
        if bad.any():
            ax[0].scatter(k[bad], np.zeros(bad.sum()), marker="x", c="k", s=12, label="rejected/failed")
        ax[0].set_xlabel(label)
        ax[0].set_ylabel("xy landing error [cm]")
        ax[0].set_yscale("symlog", linthresh=1.0)
        ax[0].legend(fontsize=8)
        ax[0].set_title(f"{name}: landing error (red: bin mean)")
        d_t = np.hypot(t[:, 0], t[:, 1])
        d_a = np.hypot(s["ach_x"], s["ach_y"])
        ax[1].scatter(d_t[ok], d_a[ok], s=6)
        lim = max(1e-3, float(d_t.max()))
        ax[1].plot([0, lim], [0, lim], "k--", lw=1)
        ax[1].set_xlabel("target distance [m]")
        ax[1].set_ylabel("achieved distance [m]")
    fig.tight_layout()
    f = os.path.join(out_dir, f"eval_{name}.png")
    fig.savefig(f, dpi=110)
    plt.close(fig)
    files.append(f)
    if name != "twist":
        fig, ax = plt.subplots(figsize=(5.5, 5))
        sc = ax.scatter(
            t[ok, 1],
            t[ok, 0],
            c=100 * s["xy_err"][ok],
            s=10,
            cmap="viridis",
            norm=matplotlib.colors.LogNorm(vmin=0.1, vmax=50),
        )
        ax.scatter(t[~ok, 1], t[~ok, 0], marker="x", c="r", s=12)
        ax.invert_xaxis()
        ax.set_xlabel("dy [m] (left +)")
        ax.set_ylabel("dx [m]")
        fig.colorbar(sc, label="xy error [cm]")
        ax.set_title(f"{name}: landing error map")
        fig.tight_layout()
        f = os.path.join(out_dir, f"eval_{name}_map.png")
        fig.savefig(f, dpi=110)
        plt.close(fig)
        files.append(f)
    sh = ok & (np.asarray(s.get("scale", np.ones(len(t)))) < 1.0)
    if sh.any():  # --max-shorten: where the shortened jumps were aimed and where they landed
        fig, ax = plt.subplots(figsize=(6, 5.5))
        full = ok & ~sh
        ax.scatter(
            s["ach_y"][full],
            s["ach_x"][full],
            s=8,
            c="tab:blue",
            label=f"flown as commanded ({int(full.sum())})",
        )
        ax.scatter(
            t[sh, 1],
            t[sh, 0],
            s=10,
            facecolors="none",
            edgecolors="tab:red",
            label=f"target of a shortened jump ({int(sh.sum())})",
        )
        for i in np.where(sh)[0]:
            ax.plot([t[i, 1], s["ach_y"][i]], [t[i, 0], s["ach_x"][i]], c="tab:red", lw=0.6, alpha=0.6)
        ax.scatter(s["ach_y"][sh], s["ach_x"][sh], s=8, c="tab:red", label="its landing point")
        ax.scatter(
            t[~ok, 1], t[~ok, 0], marker="x", c="k", s=12, label=f"refused / failed ({int((~ok).sum())})"
        )
        ax.invert_xaxis()
        ax.set_aspect("equal")
        ax.set_xlabel("dy [m] (left +)")
        ax.set_ylabel("dx [m]")
        ax.set_title(f"{name}: shortened jumps (s {np.min(s['scale'][sh]):.2f}..0.95)")
        ax.legend(fontsize=7, loc="lower left")
        fig.tight_layout()
        f = os.path.join(out_dir, f"eval_{name}_shorten.png")
        fig.savefig(f, dpi=110)
        plt.close(fig)
        files.append(f)
    return files


def main_eval(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m train eval")
    _common_args(p)
    p.add_argument("--set", required=True, choices=EVAL_SETS)
    p.add_argument("--n", type=int, default=500)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None, help="output folder (default runs/eval/SET)")
    a = p.parse_args(argv)
    t = eval_set(a.set, a.n, a.seed)
    s = _run(a, t)
    out = a.out or os.path.join("runs", "eval", a.set)
    os.makedirs(out, exist_ok=True)
    write_csv(os.path.join(out, f"eval_{a.set}.csv"), summary_rows(t, s))
    rows = bin_table(a.set, t, s)
    write_csv(os.path.join(out, f"eval_{a.set}_bins.csv"), rows, list(rows[0].keys()) if rows else [])
    print_table(
        rows,
        f"[eval] set {a.set}, n {a.n}, seed {a.seed}, policy {a.policy or 'compiled-in'} ({a.transport})",
    )
    res = np.asarray(s["result"]).astype(int)
    ok = res == RESULT_LANDED
    print(
        f"[eval] overall: xy mean {100 * np.mean(s['xy_err'][ok]):.2f} cm, median "
        f"{100 * np.median(s['xy_err'][ok]):.2f} cm, "
        f"failures {100 * np.mean((res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN)):.1f}%, "
        f"rejections {100 * np.mean(res == RESULT_REJECTED):.1f}%"
        if ok.any()
        else "[eval] nothing landed"
    )
    if a.max_shorten and "scale" in s:
        sh = (res != 1) & (s["scale"] < 1.0)
        print(
            f"[eval] shortened (--max-shorten {a.max_shorten:g}): {int(sh.sum())} jumps, "
            f"flown at {np.min(s['scale'][sh]) if sh.any() else 1:.2f}..1 of their targets"
        )
    acc = res != 1
    if acc.any():  # limits over every accepted jump (landed or not): "no limit exceeded" when flown
        over = (
            (s["max_torque_ratio"] > 1.0 + 1e-6)
            | (s["max_speed_ratio"] > 1.0 + 1e-6)
            | (s["joint_limit_margin"] < 0.0)
        ) & acc
        print(
            f"[eval] limits over {int(acc.sum())} accepted jumps: torque <= "
            f"{np.max(s['max_torque_ratio'][acc]):.3f} x limit, speed <= "
            f"{np.max(s['max_speed_ratio'][acc]):.3f} x limit, joint margin >= "
            f"{np.min(s['joint_limit_margin'][acc]):+.3f} rad; {int(over.sum())} jumps past a "
            f"limit ({int((over & ok).sum())} of them landed)"
        )
    for f in plot_eval(a.set, t, s, out):
        print(f"[eval] wrote {f}")
    return 0


def main_plot(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m train plot")
    p.add_argument("--run-dir", required=True, action="append", help="run directory (repeat to overlay runs)")
    p.add_argument("--out", default=None, help="PNG path (default RUN_DIR/progress.png)")
    p.add_argument(
        "--chain",
        action="store_true",
        help="x axis = episodes of the whole pipeline: each run shifted by the "
        "episodes of the stages it started from (warm starts, earlier runs)",
    )
    a = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for rd in a.run_dir:
        with open(os.path.join(rd, "progress.csv")) as f:
            rows = list(csv.DictReader(f))
        fl = lambda r, k: float(r[k]) if r.get(k) not in (None, "") else np.nan  # noqa: E731
        ep = np.array([fl(r, "episodes") for r in rows])
        if a.chain:
            from ..export import pipeline_stages

            ep = ep + sum(st["episodes"] for st in pipeline_stages(os.path.join(rd, "ckpt_last.pt"))[:-1])
        name = os.path.basename(os.path.normpath(rd))
        ax[0].plot(ep, 100 * np.array([fl(r, "xy_err_mean") for r in rows]), lw=1, label=f"{name} batch mean")
        ev = np.array([fl(r, "eval_xy_mean") for r in rows])
        m = np.isfinite(ev)
        if m.any():
            ax[0].plot(ep[m], 100 * ev[m], "o-", ms=3, label=f"{name} held-out mean")
            ax[0].plot(
                ep[m],
                100 * np.array([fl(r, "eval_xy_median") for r in rows])[m],
                "s--",
                ms=3,
                label=f"{name} held-out median",
            )
        ax[1].plot(ep, [fl(r, "reward_mean") for r in rows], lw=1, label=name)
    xl = "episodes of the whole pipeline" if a.chain else "training episodes"
    ax[0].set_xlabel(xl)
    ax[0].set_ylabel("xy landing error [cm]")
    ax[0].set_yscale("log")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel(xl)
    ax[1].set_ylabel("mean batch reward")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    out = a.out or os.path.join(a.run_dir[0], "progress.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"[plot] wrote {out}")
    return 0
