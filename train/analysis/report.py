"""The evaluation report (`python -m train report`): docs/results.md and docs/img/results_*.png.

Four scenarios after the thesis authors' evaluation, fixed-seed target sets of
train.learn.targets.eval_set, flown in-process by the compiled-in Go1 policy (action mode 2:
the firmware's own policy call, the code pronk_fw runs) on the Go1 and, zero-shot (the same
network, no retraining: the firmware configured with the Aliengo's robot struct scales the
raw output to the Aliengo's action ranges, as `pronk_fw --robot aliengo` does), on the Aliengo:

  forward     Δx ∈ [0, 1.2] m, |Δy| ≤ 0.3 m, flat                  (set `forward`)
  flat        Δx ∈ [−0.6, 1.2] m, |Δy| ≤ 0.6 m, flat                (set `flat`)
  steps       the same with Δz ∈ [−0.4, 0.4] m on static step boxes, only targets where such a
              box can exist for the robot; 3-D error                  (set `steps`)
  twists      in place, Δyaw ∈ [−π/2, π/2]                           (set `twist`)

Scores are shares of ALL commanded targets: a refused jump scores as the robot standing where
it was (error = |target|: horizontal for flat sets, 3-D for steps, |Δyaw| for twists), a failed
or unsettled jump as a miss.  Every number of the page comes from one run of this command.
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from ..contracts import robot_names
from ..learn.targets import eval_set
from ..protocol import RESULT_FAILED, RESULT_LANDED, RESULT_NO_TOUCHDOWN, RESULT_REJECTED
from .evaluate import run_jumps_inproc, summary_rows, write_csv

SCENARIOS = (
    ("forward", "forward"),
    ("flat", "whole flat region"),
    ("steps", "with steps"),
    ("twist", "twists"),
)
ROBOTS = robot_names()  # the robots of firmware/core/robots/ (libpronk_env)
THRESH_M = (0.05, 0.10, 0.20)
# The thesis authors' Go1 numbers: share within 5 / 10 / 20 cm [%], failed [%], twist mean yaw
# error [rad] (None: not reported).
THESIS = {"forward": (69.5, 74.6, 82.4), "flat": (60.5, 73.8, 85.1), "steps": (56.3, 69.9, 82.1)}
THESIS_FAILED = {"flat": 1.3}
THESIS_TWIST_RAD = 0.050


def scored_error(name: str, t: np.ndarray, s: dict) -> np.ndarray:
    """Per-target error [m] (twist: xy drift) with refusals as |target| and failures as inf."""
    res = np.asarray(s["result"]).astype(int)
    e = np.array(s["pos_err"] if name == "steps" else s["xy_err"], np.float64)
    ref = np.linalg.norm(t[:, :3], axis=1) if name == "steps" else np.hypot(t[:, 0], t[:, 1])
    e = np.where(res == RESULT_REJECTED, ref, e)
    return np.where((res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN), np.inf, e)


def scored_yaw(t: np.ndarray, s: dict) -> np.ndarray:
    res = np.asarray(s["result"]).astype(int)
    e = np.where(res == RESULT_REJECTED, np.abs(t[:, 5]), np.asarray(s["yaw_err"], np.float64))
    return np.where((res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN), np.inf, e)


def score(name: str, t: np.ndarray, s: dict) -> dict:
    """Headline numbers of one scenario."""
    res = np.asarray(s["result"]).astype(int)
    e = scored_error(name, t, s)
    ok = res == RESULT_LANDED
    out = {
        "n": len(t),
        "landed": int(ok.sum()),
        "refused": float(np.mean(res == RESULT_REJECTED)),
        "failed": float(np.mean((res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN))),
        "within": [float(np.mean(e <= th)) for th in THRESH_M],
        "err_landed_mean": float(np.mean(e[ok])) if ok.any() else float("nan"),
    }
    y = scored_yaw(t, s)
    out["yaw_mean_all"] = float(np.mean(y[np.isfinite(y)])) if np.isfinite(y).any() else float("nan")
    out["yaw_mean_landed"] = float(np.mean(np.asarray(s["yaw_err"])[ok])) if ok.any() else float("nan")
    return out


def bins(name: str, t: np.ndarray, s: dict) -> list[tuple[str, dict]]:
    """Breakdowns: (label, mask) -> n, landed share, share within 10 cm (or mean yaw error)."""
    h = np.hypot(t[:, 0], t[:, 1])
    groups = []
    if name in ("forward", "flat", "steps"):
        edges = np.arange(0.0, 1.45, 0.2)
        for lo, hi in zip(edges[:-1], edges[1:]):
            groups.append(("distance %.1f–%.1f m" % (lo, hi), (h >= lo) & (h < hi)))
    if name in ("flat", "steps"):
        groups += [("front (Δx ≥ 0)", t[:, 0] >= 0), ("back (Δx < 0)", t[:, 0] < 0)]
    if name == "steps":
        for lo, hi in ((-0.4, -0.2), (-0.2, 0.0), (0.0, 0.2), (0.2, 0.4)):
            groups.append(("Δz %+.1f…%+.1f m" % (lo, hi), (t[:, 2] >= lo) & (t[:, 2] < hi)))
    if name == "twist":
        for lo in range(-90, 90, 30):
            d = np.degrees(t[:, 5])
            groups.append(("Δyaw %+d…%+d°" % (lo, lo + 30), (d >= lo) & (d < lo + 30)))
    res = np.asarray(s["result"]).astype(int)
    e, y = scored_error(name, t, s), scored_yaw(t, s)
    out = []
    for label, m in groups:
        if not m.any():
            continue
        yf = y[m][np.isfinite(y[m])]
        ok = m & (res == RESULT_LANDED)
        el = np.asarray(s["pos_err"] if name == "steps" else s["xy_err"])[ok]
        out.append(
            (
                label,
                {
                    "n": int(m.sum()),
                    "landed": float(np.mean(res[m] == RESULT_LANDED)),
                    "within10": float(np.mean(e[m] <= 0.10)),
                    "within20": float(np.mean(e[m] <= 0.20)),
                    "err_landed": float(np.mean(el)) if len(el) else float("nan"),
                    "yaw_deg": float(np.degrees(np.mean(yf))) if len(yf) else float("nan"),
                    "yaw_landed_deg": float(np.degrees(np.mean(np.asarray(s["yaw_err"])[ok])))
                    if ok.any()
                    else float("nan"),
                },
            )
        )
    return out


def longest_accepted(d: dict) -> float:
    """Horizontal distance of the farthest flat target (forward or whole flat) not refused."""
    best = 0.0
    for name in ("forward", "flat"):
        t, s = d[name]
        ok = np.asarray(s["result"]).astype(int) != RESULT_REJECTED
        if ok.any():
            best = max(best, float(np.max(np.hypot(t[ok, 0], t[ok, 1]))))
    return best


def refusal_reasons(s: dict, top: int = 3) -> str:
    from ..protocol import reason_name

    res = np.asarray(s["result"]).astype(int)
    r = np.asarray(s["reason"]).astype(int)[res == RESULT_REJECTED]
    if not len(r):
        return "—"
    v, c = np.unique(r, return_counts=True)
    order = np.argsort(-c)[:top]
    return ", ".join("%s %d" % (reason_name(v[i]), c[i]) for i in order)


# ---------------------------------------------------------------- figures
def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def fig_within(sc: dict, path: str):
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
    for ax, (name, label) in zip(axes, SCENARIOS[:3]):
        x = np.arange(3)
        w = 0.27
        for k, (who, vals, c) in enumerate(
            (
                ("thesis Go1", THESIS[name], "0.6"),
                ("pronk Go1", [100 * v for v in sc["go1"][name]["within"]], "tab:blue"),
                ("pronk Aliengo (zero-shot)", [100 * v for v in sc["aliengo"][name]["within"]], "tab:orange"),
            )
        ):
            ax.bar(x + (k - 1) * w, vals, w, label=who, color=c)
        ax.set_xticks(x, ["≤ 5 cm", "≤ 10 cm", "≤ 20 cm"])
        ax.set_title(label)
        ax.set_ylim(0, 100)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("share of all commanded targets [%]")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fig_maps(data: dict, path: str):
    """Flat region: each target coloured by its scored error, refusals as crosses."""
    plt = _plt()
    import matplotlib

    fig, axes = plt.subplots(1, 2, figsize=(10, 5.2))
    for ax, robot in zip(axes, ROBOTS):
        t, s = data[robot]["flat"]
        res = np.asarray(s["result"]).astype(int)
        ok = res == RESULT_LANDED
        e = scored_error("flat", t, s)
        sc = ax.scatter(
            t[ok, 1],
            t[ok, 0],
            c=100 * e[ok],
            s=12,
            cmap="viridis",
            norm=matplotlib.colors.LogNorm(vmin=0.3, vmax=30),
        )
        rej = res == RESULT_REJECTED
        ax.scatter(t[rej, 1], t[rej, 0], marker="x", c="tab:red", s=10, lw=0.8, label="refused")
        bad = ~ok & ~rej
        if bad.any():
            ax.scatter(t[bad, 1], t[bad, 0], marker="s", c="k", s=14, label="failed / not settled")
        ax.invert_xaxis()
        ax.set_aspect("equal")
        ax.set_xlabel("Δy [m] (left +)")
        ax.set_ylabel("Δx [m]")
        ax.set_title(
            "%s: whole flat region (%d landed of %d)"
            % ("Go1" if robot == "go1" else "Aliengo (zero-shot)", ok.sum(), len(t))
        )
        ax.legend(fontsize=8, loc="lower left")
        fig.colorbar(sc, ax=ax, label="landing error [cm]", shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def fig_bins(data: dict, path: str):
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for robot, c in (("go1", "tab:blue"), ("aliengo", "tab:orange")):
        lab = "Go1" if robot == "go1" else "Aliengo (zero-shot)"
        for ax, name in zip(axes[:2], ("forward", "flat")):
            t, s = data[robot][name]
            rows = [(la, r) for la, r in bins(name, t, s) if la.startswith("distance")]
            xs = [0.1 + 0.2 * i for i in range(len(rows))]
            ax.plot(xs, [100 * r["within10"] for _, r in rows], "o-", c=c, label=lab + " ≤ 10 cm")
            ax.plot(xs, [100 * r["landed"] for _, r in rows], "s--", c=c, alpha=0.6, label=lab + " landed")
            ax.set_title(dict(SCENARIOS)[name] + ": by distance")
            ax.set_xlabel("target distance [m] (bin centre)")
            ax.set_ylim(-3, 103)
        t, s = data[robot]["twist"]
        rows = bins("twist", t, s)
        xs = [-75 + 30 * i for i in range(len(rows))]
        axes[2].plot(xs, [r["yaw_deg"] for _, r in rows], "o-", c=c, label=lab)
    axes[0].set_ylabel("share of the bin's targets [%]")
    axes[0].legend(fontsize=7)
    axes[2].set_title("twists: mean yaw error per 30° bin")
    axes[2].set_xlabel("target Δyaw [deg]")
    axes[2].set_ylabel("yaw error [deg]")
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------- the page
def _pct(v):
    return "%.1f" % (100 * v)


def _headline(sc: dict, data: dict, a) -> list[str]:
    """Title, method, scoring and the table of the four scenarios."""
    L = [
        "# Results: the thesis scenarios, Go1 and Aliengo zero-shot",
        "",
        "Generated by `%s`; every number below comes from that one run. "
        "n = %d targets per scenario and robot, seed %d (`train.learn.targets.eval_set`), flown "
        "in-process by the compiled-in Go1 policy (`libpronk_env.so`, action mode 2: the "
        "firmware's own planning, the code `pronk_fw` runs; the LCM path gives the same numbers, "
        "`tests/hil/test_transport.py`). *Zero-shot*: the Aliengo flies the same network, not "
        "retrained; the firmware with the Aliengo's robot struct scales its raw output to the "
        "Aliengo's action ranges and checks the plan against the Aliengo's limits "
        "(`pronk_fw --robot aliengo`)." % (a.cmdline, a.n, a.seed),
        "",
        "**Scoring.** Shares are of *all* commanded targets. A refused jump (the firmware's plan "
        "check said no and the robot kept standing) scores as the robot standing where it was: "
        "error = |target| (horizontal for the flat scenarios, 3-D for steps, |Δyaw| for twists). "
        "A failed jump (fall or non-foot contact) or one that did not settle is a miss. The "
        "thesis authors' numbers are their Go1 results; their refusals do not exist (their "
        "controller flies every target), so where pronk refuses, its share falls.",
        "",
        "| scenario | robot | ≤ 5 cm | ≤ 10 cm | ≤ 20 cm | landed | refused | failed "
        "| error of landed jumps (mean) | top refusal reasons |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for name, label in SCENARIOS:
        for robot in ROBOTS:
            r = sc[robot][name]
            err = (
                "%.1f° yaw" % np.degrees(r["yaw_mean_landed"])
                if name == "twist"
                else "%.1f cm%s" % (100 * r["err_landed_mean"], " (3-D)" if name == "steps" else "")
            )
            if not r["landed"]:
                err = "—"
            L.append(
                "| %s | %s | %s %% | %s %% | %s %% | %d | %s %% | %s %% | %s | %s |"
                % (
                    label,
                    "Go1" if robot == "go1" else "Aliengo (zero-shot)",
                    *[_pct(v) for v in r["within"]],
                    r["landed"],
                    _pct(r["refused"]),
                    _pct(r["failed"]),
                    err,
                    refusal_reasons(data[robot][name][1]),
                )
            )
        if name in THESIS:
            L.append(
                "| %s | *thesis Go1* | *%.1f %%* | *%.1f %%* | *%.1f %%* | | | %s | | |"
                % (label, *THESIS[name], "*%.1f %%*" % THESIS_FAILED[name] if name in THESIS_FAILED else "")
            )
    return L


def _twists_and_figures(sc: dict, figs: dict) -> list[str]:
    return [
        "",
        "Twists (in place, Δyaw ∈ [−π/2, π/2]): mean yaw error over all targets (refused = "
        "|Δyaw|) **Go1 %.3f rad**, **Aliengo %.3f rad**; over the landed jumps Go1 %.3f rad, "
        "Aliengo %.3f rad; *thesis Go1 %.3f rad*. The ≤ 5 / 10 / 20 cm columns of the twist rows "
        "are the horizontal drift."
        % (
            sc["go1"]["twist"]["yaw_mean_all"],
            sc["aliengo"]["twist"]["yaw_mean_all"],
            sc["go1"]["twist"]["yaw_mean_landed"],
            sc["aliengo"]["twist"]["yaw_mean_landed"],
            THESIS_TWIST_RAD,
        ),
        "",
        "![share within 5 / 10 / 20 cm](img/%s)" % figs["within"],
        "",
        "![by distance and yaw](img/%s)" % figs["bins"],
        "",
        "![the whole flat region](img/%s)" % figs["maps"],
        "",
    ]


def _breakdown(name: str, label: str, data: dict) -> list[str]:
    """One scenario's per-bin table, Go1 and Aliengo side by side."""
    tw = name == "twist"
    head = (
        "n | landed | yaw err | yaw err (landed)" if tw else "n | landed | ≤ 10 cm | ≤ 20 cm | err (landed)"
    )
    L = [
        "### %s" % label.capitalize(),
        "",
        "| bin | Go1 %s | Aliengo %s |" % (head, head),
        "|---|" + "---:|" * (8 if tw else 10),
    ]
    bg, ba = (dict(bins(name, *data[r][name])) for r in ROBOTS)
    for label_b in list(dict.fromkeys(list(bg) + list(ba))):
        cells = []
        for b in (bg, ba):
            r = b.get(label_b)
            if r is None:
                cells += ["0"] + [""] * (3 if tw else 4)
            elif tw:
                cells += [
                    "%d" % r["n"],
                    _pct(r["landed"]) + " %",
                    "%.1f°" % r["yaw_deg"],
                    "%.1f°" % r["yaw_landed_deg"],
                ]
            else:
                cells += [
                    "%d" % r["n"],
                    _pct(r["landed"]) + " %",
                    _pct(r["within10"]) + " %",
                    _pct(r["within20"]) + " %",
                    "%.1f cm" % (100 * r["err_landed"]) if r["landed"] else "—",
                ]
        L.append("| %s | %s |" % (label_b, " | ".join(cells)))
    L.append("")
    return L


def _reading(sc: dict, data: dict, a) -> list[str]:
    g, al = sc["go1"], sc["aliengo"]
    nfail = {r: int(round(sum(sc[r][k]["failed"] * sc[r][k]["n"] for k, _ in SCENARIOS))) for r in ROBOTS}
    return [
        "## Reading it",
        "",
        "The Go1's jumps that pronk flies land close (%.1f cm mean on forward and whole-flat "
        "targets); the gap to the thesis is the refusals (%s %% forward, %s %% whole flat, "
        "%s %% with steps): the firmware's predictive check ([check.md](check.md)) refuses "
        "plans that would pass a joint, speed or workspace limit, and the shipped policy plans "
        "many long, sideways and step jumps that way ([evaluation.md](evaluation.md), *Why it "
        "refuses*); the longest accepted flat target is %.2f m. The Aliengo, flying the Go1 network "
        "unchanged, is refused a little more often and lands less accurately (%.1f / %.1f cm "
        "mean on forward / whole flat; the network was trained on the Go1 only); "
        "failed or unsettled jumps: Go1 %d, Aliengo %d of %d each. Twists are flown in full by "
        "both. Per-target CSVs: `runs/report/<robot>_<scenario>.csv` (the `reason` column says "
        "why each refusal happened)."
        % (
            100
            * (
                g["forward"]["err_landed_mean"] * g["forward"]["landed"]
                + g["flat"]["err_landed_mean"] * g["flat"]["landed"]
            )
            / max(1, g["forward"]["landed"] + g["flat"]["landed"]),
            _pct(g["forward"]["refused"]),
            _pct(g["flat"]["refused"]),
            _pct(g["steps"]["refused"]),
            longest_accepted(data["go1"]),
            100 * al["forward"]["err_landed_mean"],
            100 * al["flat"]["err_landed_mean"],
            nfail["go1"],
            nfail["aliengo"],
            a.n * len(SCENARIOS),
        ),
        "",
    ]


def page(sc: dict, data: dict, a, figs: dict) -> str:
    L = _headline(sc, data, a) + _twists_and_figures(sc, figs)
    L += [
        "## Breakdowns",
        "",
        "Per bin: targets, share that landed, shares within 10 and 20 cm (of all the bin's "
        "targets, refused = |target|), mean error of the landed jumps; for twists the mean yaw "
        "error over all targets (refused = |Δyaw|) and over the landed ones.",
        "",
    ]
    for name, label in SCENARIOS:
        L += _breakdown(name, label, data)
    return "\n".join(L + _reading(sc, data, a))


def main_report(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m train report", description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=300, help="targets per scenario and robot")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="docs/results.md")
    ap.add_argument("--img-dir", default="docs/img")
    ap.add_argument("--csv-dir", default="runs/report")
    a = ap.parse_args(argv)
    a.cmdline = (
        "python -m train report"
        + ("" if a.n == 300 else " --n %d" % a.n)
        + ("" if a.seed == 1 else " --seed %d" % a.seed)
    )
    data, sc = {}, {}
    for robot in ROBOTS:
        data[robot], sc[robot] = {}, {}
        for name, _ in SCENARIOS:
            t = eval_set(name, a.n, a.seed, robot=robot)
            s = run_jumps_inproc(t, robot, threads=a.threads, env_kind="real")
            data[robot][name] = (np.asarray(t, np.float64), s)
            sc[robot][name] = score(name, data[robot][name][0], s)
            write_csv(os.path.join(a.csv_dir, "%s_%s.csv" % (robot, name)), summary_rows(t, s))
            r = sc[robot][name]
            print(
                "[report] %-7s %-8s within 5/10/20 cm %5.1f %5.1f %5.1f %%, landed %d, refused %.1f %%, "
                "failed %.1f %%"
                % (
                    robot,
                    name,
                    *[100 * v for v in r["within"]],
                    r["landed"],
                    100 * r["refused"],
                    100 * r["failed"],
                )
            )
    os.makedirs(a.img_dir, exist_ok=True)
    figs = {"within": "results_within.png", "bins": "results_bins.png", "maps": "results_flat_map.png"}
    fig_within(sc, os.path.join(a.img_dir, figs["within"]))
    fig_bins(data, os.path.join(a.img_dir, figs["bins"]))
    fig_maps(data, os.path.join(a.img_dir, figs["maps"]))
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write(page(sc, data, a, figs))
    print("[report] wrote %s and %s/results_*.png" % (a.out, a.img_dir))
    return 0
