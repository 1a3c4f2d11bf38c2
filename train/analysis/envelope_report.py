"""Figures and table of an envelope study (train/analysis/envelope.py): docs/img/envelope_*.png
and docs/envelope.md from OUT/envelope.csv, OUT/skipped.csv and OUT/meta.json.  Text below the
line HAND_MARK of an existing docs/envelope.md is kept.

    python -m train.analysis.envelope_report [OUT]      (OUT default runs/envelope)
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import sys

import numpy as np

from ..protocol import REPO_ROOT

HAND_MARK = "<!-- hand-written below: kept when the report is made again -->"
SAFE_ERR = 0.05  # [m] (envelope.SAFE_ERR)
TIGHT_ERR = 0.02  # [m]


def read_csv(path: str) -> list[dict]:
    with open(path) as fh:
        return list(csv.DictReader(fh))


def _f(rows, k) -> np.ndarray:
    return np.array([float(r[k]) if r[k] != "" else np.nan for r in rows])


def fw_accepts(r) -> bool:
    return not r["fw_verdict"].startswith("refused")


def plot_flat(path: str, rows: list[dict], skipped: list[dict]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    flat = [r for r in rows if r["kind"] == "flat"]
    dx, dy = _f(flat, "dx"), _f(flat, "dy")
    sk = [s for s in skipped if s["kind"] == "flat"]
    norm = matplotlib.colors.LogNorm(vmin=0.1, vmax=50)
    fig, axs = plt.subplots(1, 2, figsize=(12, 5.6))
    fw_ok = np.array([r["fw_verdict"] == "landed" for r in flat])
    fw_ref = np.array([r["fw_verdict"].startswith("refused") for r in flat])
    st_ok = np.array([r["safe"] == "1" for r in flat])
    panels = (
        ("shipped firmware, default options (check on)", fw_ok, _f(flat, "fw_err"), fw_ref),
        ("study: best safe flight, check off", st_ok, _f(flat, "best_err"), ~st_ok),
    )
    for ax, (name, ok, err, bad) in zip(axs, panels):
        sc = ax.scatter(
            dy[ok],
            dx[ok],
            c=100 * np.maximum(err[ok], 1e-3),
            s=60,
            cmap="viridis",
            norm=norm,
            edgecolors="k",
            linewidths=0.3,
        )
        ax.scatter(
            dy[bad],
            dx[bad],
            marker="x",
            c="r",
            s=40,
            label="refused" if bad is fw_ref else "no safe flight found",
        )
        other = ~ok & ~bad
        if other.any():
            ax.scatter(
                dy[other],
                dx[other],
                marker="s",
                facecolors="none",
                edgecolors="m",
                s=40,
                label="flown, not landed",
            )
        if sk:
            ax.scatter(
                _f(sk, "dy"),
                _f(sk, "dx"),
                marker=".",
                c="0.7",
                s=20,
                label="outside the command envelope (not run)",
            )
        ax.invert_xaxis()
        ax.set_aspect("equal")
        ax.set_xlabel("dy [m] (left +)")
        ax.set_ylabel("dx [m]")
        ax.set_title(name, fontsize=10)
        ax.legend(fontsize=7, loc="lower left")
    fig.colorbar(sc, ax=axs, label="landing error [cm]")
    fig.suptitle("Go1 flat jumps: the firmware's accepted region vs the physical envelope")
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_other(path: str, rows: list[dict]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sel = [r for r in rows if r["kind"] != "flat"]
    if not sel:
        return False
    lab = [label(r) for r in sel]
    x = np.arange(len(sel))
    st = np.where([r["safe"] == "1" for r in sel], 100 * _f(sel, "best_err"), np.nan)
    fw = 100 * _f(sel, "fw_err")
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(sel)), 4.2))
    ax.bar(x - 0.2, st, 0.4, label="study: best safe flight (check off)")
    ax.bar(x + 0.2, fw, 0.4, label="shipped firmware (default options)")
    for i, r in enumerate(sel):
        if r["fw_verdict"] != "landed":
            ax.text(
                x[i] + 0.2,
                0.5,
                r["fw_verdict"].replace("refused:", "R:"),
                rotation=90,
                fontsize=7,
                ha="center",
                va="bottom",
                color="r",
            )
        if r["safe"] != "1":
            ax.text(x[i] - 0.2, 0.5, "unsafe", rotation=90, fontsize=7, ha="center", color="k")
    ax.set_xticks(x)
    ax.set_xticklabels(lab, rotation=60, ha="right", fontsize=7)
    ax.set_yscale("symlog", linthresh=1)
    ax.set_ylabel("landing error [cm]")
    ax.legend(fontsize=8)
    ax.set_title(
        "step targets (3-D error) and twists (+ 0.3 m/rad x orientation error); R: refused", fontsize=9
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def label(r) -> str:
    s = f"({float(r['dx']):.2f},{float(r['dy']):.2f})"
    if r["kind"] == "step":
        s += f" dz {float(r['dz']):+.1f}"
    if r["kind"] == "twist":
        s += f" yaw {np.degrees(float(r['dyaw'])):+.0f}°"
    return s


def cm(v) -> str:
    return "—" if not np.isfinite(v) else f"{100 * v:.1f}"


def flat_table(rows) -> list[str]:
    flat = [r for r in rows if r["kind"] == "flat"]
    out = [
        "| distance [m] | targets | study safe ≤ 2 cm | study safe ≤ 5 cm | study median best [cm] "
        "| firmware accepts | firmware lands ≤ 5 cm |",
        "|---|---|---|---|---|---|---|",
    ]
    for d in sorted({round(float(r["dist"]), 3) for r in flat}):
        g = [r for r in flat if abs(float(r["dist"]) - d) < 1e-3]
        safe = [r for r in g if r["safe"] == "1"]
        be = _f(safe, "best_err") if safe else np.array([np.nan])
        out.append(
            f"| {d:.2f} | {len(g)} | {sum(float(r['best_err']) <= TIGHT_ERR for r in safe)} "
            f"| {sum(float(r['best_err']) <= SAFE_ERR for r in safe)} | {cm(np.median(be))} "
            f"| {sum(fw_accepts(r) for r in g)} "
            f"| {sum(r['fw_verdict'] == 'landed' and float(r['fw_err']) <= SAFE_ERR for r in g)} |"
        )
    return out


def target_table(rows, kind) -> list[str]:
    sel = [r for r in rows if r["kind"] == kind]
    out = [
        "| target | study best [cm] | safe | binds | speed ratio | joint margin [rad] | from "
        "| firmware (default) | firmware on the study's action |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in sel:
        fwe = f" {cm(float(r['fw_err']))} cm" if r["fw_err"] else ""
        fbe = f" {cm(float(r['fw_best_action_err']))} cm" if r["fw_best_action_err"] else ""
        out.append(
            f"| {label(r)} | {cm(float(r['best_err']))} | {'yes' if r['safe'] == '1' else 'no'} "
            f"| {r['binds']} | {float(r['max_speed_ratio']):.2f} "
            f"| {float(r['joint_limit_margin']):.3f} "
            f"| {r['best_from']} | {r['fw_verdict']}{fwe} | {r['fw_best_action_verdict']}{fbe} |"
        )
    return out


def summary_lines(rows) -> list[str]:
    good = [r for r in rows if r["safe"] == "1" and float(r["best_err"]) <= SAFE_ERR]
    acc = [r for r in good if fw_accepts(r)]
    lands = [r for r in good if r["fw_verdict"] == "landed" and float(r["fw_err"]) <= SAFE_ERR]
    chk = [r for r in good if not r["fw_best_action_verdict"].startswith("refused")]
    binds = {}
    for r in good:
        binds[r["binds"]] = binds.get(r["binds"], 0) + 1
    reasons = {}
    for r in good:
        if not fw_accepts(r):
            reasons[r["fw_verdict"][8:]] = reasons.get(r["fw_verdict"][8:], 0) + 1

    def pct(a, b):
        return f"{100 * a / b:.0f} %" if b else "—"

    return [
        f"- grid targets run: {len(rows)}; flown safely within 5 cm by the study: **{len(good)}**",
        f"- of those, today's firmware (compiled-in policy, default options) **accepts "
        f"{len(acc)} ({pct(len(acc), len(good))})** and lands {len(lands)} within 5 cm "
        f"({pct(len(lands), len(good))}); it refuses the others for "
        + (", ".join(f"{k} {v}" for k, v in sorted(reasons.items(), key=lambda kv: -kv[1])) or "—"),
        f"- the predictive check (on) accepts the study's own action for {len(chk)} of them "
        f"({pct(len(chk), len(good))})",
        "- what binds at the study's best safe flight (speed ratio > 0.97, joint margin < 0.02 rad, "
        "torque ratio > 0.99): "
        + ", ".join(f"{k} {v}" for k, v in sorted(binds.items(), key=lambda kv: -kv[1])),
    ]


def write_report(out_dir: str, argv=None, docs: str | None = None):
    docs = docs or os.path.join(REPO_ROOT, "docs")
    rows = read_csv(os.path.join(out_dir, "envelope.csv"))
    skipped = read_csv(os.path.join(out_dir, "skipped.csv"))
    meta = json.load(open(os.path.join(out_dir, "meta.json")))
    os.makedirs(os.path.join(docs, "img"), exist_ok=True)
    plot_flat(os.path.join(docs, "img", "envelope_flat.png"), rows, skipped)
    other = plot_other(os.path.join(docs, "img", "envelope_steps_twists.png"), rows)
    shutil.copy(os.path.join(out_dir, "envelope.csv"), os.path.join(docs, "envelope.csv"))
    md = os.path.join(docs, "envelope.md")
    hand = ""
    if os.path.exists(md):
        txt = open(md).read()
        if HAND_MARK in txt:
            hand = txt[txt.index(HAND_MARK) + len(HAND_MARK) :]
    calls = meta.get("calls") or [meta.get("argv") or argv or []]
    cmd = "\n".join("python -m train envelope " + " ".join(c) for c in calls)
    sk = {}
    for s in skipped:
        sk[(s["kind"], s["why"])] = sk.get((s["kind"], s["why"]), 0) + 1
    lines = (
        [
            "# The physical jump envelope (Go1, emulated)",
            "",
            "What the flown physics allows when the firmware's predictive refusals are switched "
            "off (`Env.set_check(False)`, `pke_set_check`), found by a per-target CMA-ES over the 13 "
            "physical action values and judged only on the flown episode, next to what the shipped "
            "firmware does with the same target today. Tool: `train/analysis/envelope.py` (method "
            "in its docstring); this page and its figures: `train/analysis/envelope_report.py`; the "
            "per-target numbers: [envelope.csv](envelope.csv).",
            "",
            "Safe = landed on its feet (result landed, no non-foot contact, no fall), every joint "
            "inside its position limits all episode (joint_limit_margin ≥ 0), flown joint speeds "
            "within the no-load speed (max_speed_ratio ≤ 1); torques are held inside the "
            "torque-speed envelope by the motor model. Landing error: xy (flat), 3-D (steps), "
            "+ 0.3 m/rad × orientation error (twists).",
            "",
            "## The run",
            "",
            "```",
            cmd,
            "```",
            "",
            f"{meta['targets']} targets, {meta['episodes']} episodes, {meta['gens']} generations"
            + (f", the last call's search {meta['history'][-1][3]:.0f} s wall" if meta.get("history") else "")
            + "; skipped (not run): "
            + (", ".join(f"{k[0]} {k[1]} {v}" for k, v in sk.items()) or "none")
            + " (listed in OUT/skipped.csv).",
            "",
            "## Summary",
            "",
        ]
        + summary_lines(rows)
        + ["", "## Flat jumps", "", "![flat envelope](img/envelope_flat.png)", ""]
        + flat_table(rows)
    )
    for kind, title in (("step", "Steps (real static boxes)"), ("twist", "Twists")):
        if any(r["kind"] == kind for r in rows):
            lines += ["", f"## {title}", ""] + target_table(rows, kind)
    if other:
        lines += ["", "![steps and twists](img/envelope_steps_twists.png)"]
    lines += ["", HAND_MARK]
    with open(md, "w") as fh:
        fh.write("\n".join(lines) + (hand if hand else "\n"))
    print(
        f"envelope report: {md}, {docs}/img/envelope_flat.png"
        + (", envelope_steps_twists.png" if other else "")
    )


if __name__ == "__main__":
    write_report(sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO_ROOT, "runs", "envelope"))
