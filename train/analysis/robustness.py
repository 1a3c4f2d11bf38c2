"""The shipped policy on a robot that is not the model (`python -m train robustness`).

A fixed-seed set of flat and twist targets (train.learn.targets.eval_set "flat" and "twist")
flown in-process by the compiled-in Go1 policy with the default command (action mode 2, no
shortening) under the nominal sim and each single perturbation of the sim core at both ends of
its range (Env.set_perturbation; the table PKS_PERTURB_FIELDS of sim_host/core/pks_sim.h, read
through train.contracts.perturbations()); the firmware flies the nominal robot struct, not told.

Scoring as train/analysis/report.py: shares of ALL commanded targets; a refused jump scores as
the robot standing where it was (error |target| horizontally for flat targets, |Δyaw| for
twists), a failed one (fall, non-foot contact or not standing again) counts in the failed share
and not in the errors.  Goals per perturbation: landed share >= LANDED_RATIO_GOAL x nominal,
failed share <= FAILED_GOAL, scored mean errors (flat [m] and twist [rad]) and the mean error
of the landed flat jumps <= ERROR_RATIO_GOAL x nominal.  Writes a markdown table
(docs/robustness.md), a figure (docs/img/robustness.png) and per-episode CSVs.
"""

from __future__ import annotations

import argparse
import datetime
import os
import time

import numpy as np

from ..contracts import perturbations
from ..learn.targets import eval_set
from ..protocol import RESULT_FAILED, RESULT_LANDED, RESULT_NO_TOUCHDOWN, RESULT_REJECTED
from .evaluate import summary_rows, write_csv

LANDED_RATIO_GOAL = 0.95  # landed share / nominal landed share, at least
FAILED_GOAL = 0.01  # failed share, at most
ERROR_RATIO_GOAL = 2.0  # scored mean error / nominal, at most (flat and twist each)
FLAT_SHARE = 0.8  # of --n: flat targets; the rest twists
CHUNK = 100  # episodes per env call (progress)


def conditions() -> list[tuple[str, dict]]:
    """(label, perturbation kwargs): nominal, then every field at its low and its high end."""
    out = [("nominal", {})]
    for name, f in perturbations().items():
        for v in (f["lo"], f["hi"]):
            if v != f["nominal"]:
                out.append(("%s = %s" % (name, _fmt(name, v)), {name: v}))
    return out


def _fmt(name: str, v: float) -> str:
    if name.startswith("slope"):
        return "%+.0f°" % np.degrees(v)
    if name.startswith("com"):
        return "%+.0f cm" % (100 * v)
    if name == "contact_tc":
        return "%.0f ms" % (1000 * v)
    return "%g" % v


def targets(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(flat targets, twist targets) of the fixed-seed sets."""
    n_flat = int(round(FLAT_SHARE * n))
    return eval_set("flat", n_flat, seed), eval_set("twist", n - n_flat, seed)


def score(t_flat: np.ndarray, t_twist: np.ndarray, s: dict) -> dict:
    """Shares and errors of one condition's summary s (flat rows first, then twists)."""
    res = np.asarray(s["result"]).astype(int)
    nf = len(t_flat)
    failed = (res == RESULT_FAILED) | (res == RESULT_NO_TOUCHDOWN)
    refused = res == RESULT_REJECTED
    landed = res == RESULT_LANDED
    e_flat = np.where(refused[:nf], np.hypot(t_flat[:, 0], t_flat[:, 1]), np.asarray(s["xy_err"])[:nf])
    e_yaw = np.where(refused[nf:], np.abs(t_twist[:, 5]), np.asarray(s["yaw_err"])[nf:])
    ok_f, ok_t = ~failed[:nf], ~failed[nf:]
    return {
        "n": len(res),
        "landed": float(np.mean(landed)),
        "refused": float(np.mean(refused)),
        "failed": float(np.mean(failed)),
        "flat_err": float(np.mean(e_flat[ok_f])) if ok_f.any() else float("nan"),
        "flat_err_landed": float(np.mean(e_flat[landed[:nf]])) if landed[:nf].any() else float("nan"),
        "twist_err": float(np.mean(e_yaw[ok_t])) if ok_t.any() else float("nan"),
    }


def ratios(r: dict, nom: dict) -> dict:
    """Ratios to nominal and the goals met."""
    q = {
        "landed_ratio": r["landed"] / nom["landed"] if nom["landed"] > 0 else float("nan"),
        "flat_ratio": r["flat_err"] / nom["flat_err"],
        "flat_landed_ratio": r["flat_err_landed"] / nom["flat_err_landed"],
        "twist_ratio": r["twist_err"] / nom["twist_err"],
    }
    q["missed"] = [
        name
        for name, ok in (
            ("landed", q["landed_ratio"] >= LANDED_RATIO_GOAL),
            ("failed", r["failed"] <= FAILED_GOAL),
            ("flat error", q["flat_ratio"] <= ERROR_RATIO_GOAL),
            ("flat error of landed jumps", q["flat_landed_ratio"] <= ERROR_RATIO_GOAL),
            ("twist error", q["twist_ratio"] <= ERROR_RATIO_GOAL),
        )
        if not ok
    ]
    return q


def fly(env, t: np.ndarray, label: str, t_start: float) -> dict:
    """One condition, in chunks (progress on stdout)."""
    parts = []
    for i in range(0, len(t), CHUNK):
        parts.append(env.run(t[i : i + CHUNK], None, 2))
        print(
            "\r[robustness] %-24s %4d / %d  (%.0f s)"
            % (label, min(i + CHUNK, len(t)), len(t), time.time() - t_start),
            end="",
            flush=True,
        )
    print()
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def _pct(v: float) -> str:
    return "%.1f %%" % (100 * v)


def table(rows: list[tuple[str, dict, dict]]) -> list[str]:
    L = [
        "| condition | landed | ÷ nominal | failed | flat error | ÷ nominal | flat error, landed jumps "
        "| ÷ nominal | twist yaw error | ÷ nominal | goals missed |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for label, r, q in rows:
        L.append(
            "| %s | %s | %.3f | %s | %.1f cm | %.2f | %.1f cm | %.2f | %.2f° | %.2f | %s |"
            % (
                label,
                _pct(r["landed"]),
                q["landed_ratio"],
                _pct(r["failed"]),
                100 * r["flat_err"],
                q["flat_ratio"],
                100 * r["flat_err_landed"],
                q["flat_landed_ratio"],
                np.degrees(r["twist_err"]),
                q["twist_ratio"],
                ", ".join("**%s**" % m for m in q["missed"]) or "—",
            )
        )
    return L


def figure(rows: list[tuple[str, dict, dict]], path: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [r[0] for r in rows]
    y = np.arange(len(rows))[::-1]
    panels = (
        ("landed share ÷ nominal", [q["landed_ratio"] for _, _, q in rows], LANDED_RATIO_GOAL, "min"),
        ("failed share [%]", [100 * r["failed"] for _, r, _ in rows], 100 * FAILED_GOAL, "max"),
        ("flat error ÷ nominal", [q["flat_ratio"] for _, _, q in rows], ERROR_RATIO_GOAL, "max"),
        (
            "flat error of landed jumps ÷ nominal",
            [q["flat_landed_ratio"] for _, _, q in rows],
            ERROR_RATIO_GOAL,
            "max",
        ),
        ("twist yaw error ÷ nominal", [q["twist_ratio"] for _, _, q in rows], ERROR_RATIO_GOAL, "max"),
    )
    fig, axes = plt.subplots(1, len(panels), figsize=(17, 0.32 * len(rows) + 1.6), sharey=True)
    for ax, (title, v, goal, kind) in zip(axes, panels):
        v = np.asarray(v, float)
        bad = v < goal if kind == "min" else v > goal
        ax.barh(y, v, color=np.where(bad, "tab:red", "tab:blue"))
        ax.axvline(goal, color="k", ls="--", lw=1)
        ax.set_title(title + (" (goal ≥ %g)" if kind == "min" else " (goal ≤ %g)") % goal, fontsize=9)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(y)
    axes[0].set_yticklabels(labels, fontsize=8)
    fig.suptitle("Shipped Go1 policy on a robot that is not the model (red: goal missed)", fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def page(rows, a, n_flat, n_twist, img_rel: str) -> list[str]:
    missed = [label for label, _, q in rows[1:] if q["missed"]]
    nom = rows[0][1]
    L = [
        "# Robustness: the shipped policy on a robot that is not the model",
        "",
        "Generated by `%s` on %s (%.0f s on %d threads). %d fixed-seed targets (seed %d): %d of the "
        'whole flat region (`eval_set("flat")`, Δx ∈ [−0.6, 1.2] m, |Δy| ≤ 0.6 m) and %d twists in '
        'place (`eval_set("twist")`, Δyaw ∈ [−π/2, π/2]), flown in-process by the compiled-in Go1 '
        "policy with the default command (action mode 2, no shortening) under the nominal sim and under "
        "each single perturbation of the sim core at both ends of its range "
        "([protocol.md](protocol.md#a-robot-that-is-not-the-model)); the firmware flies the nominal robot "
        "struct and is not told."
        % (a.cmdline, a.date, a.elapsed, a.threads, n_flat + n_twist, a.seed, n_flat, n_twist),
        "",
        "**Scoring** (as [results.md](results.md)): shares of all commanded targets; a refused jump "
        "scores as the robot standing where it was (flat error = |target| horizontally, twist error "
        "= |Δyaw|); a failed jump (fall, non-foot contact or not standing again) counts in *failed* "
        "and not in the errors; the flat error over all targets is dominated by the refusals (|target|), "
        "so the mean over the landed flat jumps only (*flat error, landed jumps*: the controller's "
        "accuracy) is judged too. **Goals**: landed share ≥ %.2f × nominal, failed ≤ %.0f %%, each of "
        "the three errors ≤ %.0f × nominal." % (LANDED_RATIO_GOAL, 100 * FAILED_GOAL, ERROR_RATIO_GOAL),
        "",
    ]
    L += table(rows)
    L += [
        "",
        "![robustness](%s)" % img_rel,
        "",
        "Nominal: %s landed, %s refused, %s failed. "
        % (_pct(nom["landed"]), _pct(nom["refused"]), _pct(nom["failed"]))
        + (
            "Perturbations that miss a goal: %s. " % ", ".join(missed)
            if missed
            else "Every perturbation meets every goal. "
        )
        + "The policy was not retrained for this; per-episode rows are in `%s`." % a.csv_dir,
        "",
    ]
    return L


def main_robustness(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m train robustness", description=__doc__.split("\n")[0])
    ap.add_argument(
        "--n",
        type=int,
        default=500,
        help="targets per condition (%.0f %% flat, the rest twists)" % (100 * FLAT_SHARE),
    )
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="docs/robustness.md")
    ap.add_argument("--img", default="docs/img/robustness.png")
    ap.add_argument("--csv-dir", default="runs/robustness")
    a = ap.parse_args(argv)
    if a.n < 10:
        ap.error("--n must be >= 10")
    from ..harness.envlib import create

    a.cmdline = (
        "python -m train robustness"
        + ("" if a.n == 500 else " --n %d" % a.n)
        + ("" if a.seed == 1 else " --seed %d" % a.seed)
    )
    t_flat, t_twist = targets(a.n, a.seed)
    t = np.concatenate([t_flat, t_twist])
    env = create("go1", a.threads)
    t0 = time.time()
    conds = conditions()
    print(
        "[robustness] %d conditions x %d targets (%d flat, %d twists)"
        % (len(conds), len(t), len(t_flat), len(t_twist))
    )
    rows, nom = [], None
    for i, (label, kw) in enumerate(conds):
        env.set_perturbation(**kw)
        s = fly(env, t, "%d/%d %s" % (i + 1, len(conds), label), t0)
        write_csv(
            os.path.join(a.csv_dir, "%s.csv" % (label.replace(" ", "").replace("=", "_") or "nominal")),
            summary_rows(t, s),
        )
        r = score(t_flat, t_twist, s)
        nom = nom or r
        q = ratios(r, nom)
        rows.append((label, r, q))
        print(
            "[robustness] %-24s landed %5.1f %% (x%.3f) failed %4.1f %% flat err %.1f cm (x%.2f) "
            "twist %.2f° (x%.2f)%s"
            % (
                label,
                100 * r["landed"],
                q["landed_ratio"],
                100 * r["failed"],
                100 * r["flat_err"],
                q["flat_ratio"],
                np.degrees(r["twist_err"]),
                q["twist_ratio"],
                "  MISSED: " + ", ".join(q["missed"]) if q["missed"] else "",
            )
        )
    env.set_perturbation()
    a.elapsed = time.time() - t0
    a.date = datetime.date.today().isoformat()
    figure(rows, a.img)
    img_rel = os.path.relpath(os.path.abspath(a.img), os.path.dirname(os.path.abspath(a.out)))
    with open(a.out, "w") as f:
        f.write("\n".join(page(rows, a, len(t_flat), len(t_twist), img_rel)))
    print("[robustness] wrote %s and %s (%.0f s)" % (a.out, a.img, a.elapsed))
    return 0
