"""Processor-in-the-loop benchmark (not a test): the Cortex-M image flies many fixed-seed jumps
of the evaluation sets in ONE lockstep session on flat ground, and the per-tick instruction
counts are reported per phase.

The targets are the first N/3 of each flat evaluation set of tests/tools/check_sets.py
(forward, flat, twist: the sets and seeds it scores, at its 1 000 targets per set),
interleaved.  pil_bridge --jump-list flies them one after the other: each next jump
LIST_GAP ticks after the previous one's final result with the robot ready again, so each
jump starts where the previous one left the robot.  Step targets need their box, which one
sequential session on flat ground cannot give: --steps K flies the first K step targets the
firmware accepts in-process (train.harness.envlib.Env, compiled-in policy, the same check)
as separate runs, each with its own box.

Per jump: the outcome (accepted / refused / shortened), the landing error as
train.harness.hil.summarize scores it (ground truth at the command tick vs after standing, in
the start frame), the largest tilt (a fall above contracts.constant("fall_angle")).  Per phase
(the command tick is its own row): worst tick (jump, tick), median, p99; the worst tick of all
as a fraction of 1 ms at 480 and 216 MHz (one instruction per cycle).

Run: .venv/bin/python tests/hil/pil_bench.py [--cpu cm7|cm4] [--n 210] [--steps K]
         [--json FILE] [--png FILE]          (make pil-bench)
"""

import argparse
import json
import os
import re
import sys
import tempfile
import threading
import time
import types

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tools"))
sys.path.insert(0, os.path.dirname(__file__))
from check_sets import SETS  # noqa: E402  the evaluation sets and their seeds
from test_pil import tilt  # noqa: E402

from train import contracts  # noqa: E402
from train.harness import hil  # noqa: E402
from train.learn.targets import eval_set  # noqa: E402
from train.protocol import RESULT_NAMES, RESULT_REJECTED, SETTLE_TICKS, reason_name  # noqa: E402

FLAT_SETS = ("forward", "flat", "twist")  # flown in the one session (flat ground)
SET_N = 1000  # targets per set as check_sets.py scores them; the bench flies the first ones
MAX_SHORTEN = 0.0  # as check_sets.py scores the sets (--max-shorten F: a refused flat jump
# may be flown up to F shorter)
# Ticks from a jump's end (standing, ready) to the next command.  Shorter than the scoring's
# AFTER_STAND_TICKS to keep the session short: a jump is scored at the last tick before the
# next command (stand + LIST_GAP - 1) instead of stand + AFTER_STAND_TICKS.
LIST_GAP = 50
LIST_MARGIN = 100  # ticks flown after the last jump
STEP_DURATION = 3.0  # s of sim per separate step run (the tour's)
PROGRESS_S = 60.0  # progress line this often [s wall]
FALL = contracts.constant("fall_angle")
MHZ = (480, 216)


def flat_targets(n):
    """(jump id, set name, index in the set, target) of n interleaved targets of FLAT_SETS."""
    seeds = dict(SETS)
    k = -(-n // len(FLAT_SETS))
    per = {s: eval_set(s, SET_N, seeds[s])[:k] for s in FLAT_SETS}
    out = [(s, i, [float(v) for v in per[s][i]]) for i in range(k) for s in FLAT_SETS]
    return [(j + 1,) + e for j, e in enumerate(out[:n])]


def accepted_steps(k):
    """The first k step targets (set order) the firmware accepts in-process."""
    from train.harness.envlib import Env

    seeds = dict(SETS)
    t = eval_set("steps", SET_N, seeds["steps"])
    r = Env("go1", 2).run(t, None, mode=2)["result"].astype(int)
    idx = [i for i in range(len(t)) if r[i] != RESULT_REJECTED][:k]
    print(
        "pil_bench: steps: %d of %d accepted in-process; flying %s"
        % (int(np.sum(r != RESULT_REJECTED)), len(t), idx)
    )
    return [(-(k + 1), "steps", i, [float(v) for v in t[i]]) for k, i in enumerate(idx)]


def write_list(path, jumps, max_shorten):
    with open(path, "w") as f:
        f.write("# id dx dy dz droll dpitch dyaw max_shorten (tests/hil/pil_bench.py)\n")
        for jid, _, _, t in jumps:
            f.write("%d %s %r\n" % (jid, " ".join(repr(v) for v in t), max_shorten))


def progress(ticks_path, n, t0, done, tag):
    """Every PROGRESS_S: the jump and tick the session is at (the tail of the ticks file)."""
    while not done.wait(PROGRESS_S):
        try:
            with open(ticks_path, "rb") as f:
                f.seek(max(0, os.path.getsize(ticks_path) - 200))
                last = f.read().decode(errors="replace").strip().splitlines()[-2].split(",")
            tick, jump = int(last[0]), int(last[4])
        except (OSError, IndexError, ValueError):
            continue
        dt = time.time() - t0
        print(
            "pil_bench: %sjump %d (%d in this session), tick %d, %.0f s elapsed (%.3f x real time)"
            % (tag, jump, n, tick, dt, tick / 1000.0 / dt),
            flush=True,
        )


def fly_session(jumps, cpu, max_shorten, log, ticks, tag=""):
    """All jumps in one PIL session; (bridge stdout, stderr, wall seconds)."""
    fd, lst = tempfile.mkstemp(prefix="pronk_pil_list_", suffix=".txt")
    os.close(fd)
    write_list(lst, jumps, max_shorten)
    extra = ["--jump-list", lst, "--list-gap", str(LIST_GAP), "--list-margin", str(LIST_MARGIN)]
    duration = SETTLE_TICKS / 1000.0 + 5.0 * len(jumps)  # upper bound; the bridge stops the session
    done, t0 = threading.Event(), time.time()
    th = threading.Thread(target=progress, args=(ticks, len(jumps), t0, done, tag), daemon=True)
    th.start()
    try:
        rc, out, err = hil.run_processes(
            "go1",
            None,
            None,
            None,
            duration,
            log,
            netns=hil.have_netns(),
            extra_fw=extra,
            pil=hil.PilConfig(cpu=cpu, ticks_out=ticks),
            timeout=6 * 3600,
            settle_ticks=0,
            at_tick=SETTLE_TICKS,
        )
    finally:
        done.set()
        os.unlink(lst)
    if rc != 0:
        raise RuntimeError("PIL session failed (rc %d):\n%s\n%s" % (rc, out, err))
    return out, err, time.time() - t0


def jump_slices(rows):
    """{jump id: (command tick, first tick of the next command or None)} from the tick records."""
    first = {}
    for r in rows:
        if r["jump"] > 0 and r["jump"] not in first:
            first[r["jump"]] = r["tick"]
    ids = sorted(first)
    return {j: (first[j], first[ids[i + 1]] if i + 1 < len(ids) else None) for i, j in enumerate(ids)}


def score_jump(logd, jid, target, c0, c1):
    """hil.summarize of one jump of the session: its ground truth from its command tick to the
    next command, its statuses (as command 1); plus the largest tilt."""
    gt = [m for m in logd["ground_truth"] if m.tick >= c0 and (c1 is None or m.tick < c1)]
    js = [
        types.SimpleNamespace(id=1, result=m.result, reason=m.reason, scale=m.scale, tick_stand=m.tick_stand)
        for m in logd["jump_status"]
        if m.id == jid
    ]
    s = hil.summarize({"ground_truth": gt, "jump_status": js}, target, cmd_tick=c0)
    s["max_tilt"] = max(max(tilt(m.base_quat)) for m in gt) if gt else float("nan")
    return s


def jump_record(jid, name, idx, target, s, c0, rows):
    res = RESULT_NAMES[int(s["result"])]
    mine = [r["total"] for r in rows]
    rec = {
        "id": jid,
        "set": name,
        "index": idx,
        "target": [round(v, 4) for v in target],
        "command_tick": c0,
        "result": res,
        "scale": round(s["scale"], 3),
        "max_tilt_rad": round(s["max_tilt"], 3),
        "worst_tick_insn": max(mine) if mine else None,
    }
    if int(s["result"]) == RESULT_REJECTED:
        rec["reason"] = reason_name(s["reason"])
        return rec
    sc = s["scale"]
    rec.update(
        xy_err_m=round(s["xy_err"], 4),
        xy_err_flown_m=round(float(np.hypot(s["ach_x"] - sc * target[0], s["ach_y"] - sc * target[1])), 4),
        yaw_err_rad=round(s["yaw_err"], 4),
    )
    return rec


def phase_table(rows):
    """{phase (command tick its own): worst, its jump and tick, median, p99, ticks}."""
    per = {}
    for r in rows:
        per.setdefault("command" if r["insn_command"] else r["phase_in"], []).append(r)
    out = {}
    for ph, rs in per.items():
        v = np.array([r["total"] for r in rs])
        w = rs[int(np.argmax(v))]
        out[ph] = {
            "worst": int(v.max()),
            "worst_jump": w["jump"],
            "worst_tick": w["tick"],
            "median": int(np.median(v)),
            "p99": int(np.percentile(v, 99)),
            "ticks": len(rs),
        }
    return out


def counts(recs):
    acc = [r for r in recs if r["result"] != "rejected"]
    return {
        "jumps": len(recs),
        "accepted": len(acc),
        "refused": len(recs) - len(acc),
        "shortened": sum(r["scale"] < 1.0 for r in acc),
        "landed": sum(r["result"] == "landed" for r in acc),
        "falls": sum(r["max_tilt_rad"] > FALL for r in recs),
        "xy_err_m_median": round(float(np.median([r["xy_err_m"] for r in acc])), 4) if acc else None,
        "xy_err_m_max": round(max(r["xy_err_m"] for r in acc), 4) if acc else None,
        "xy_err_flown_m_median": round(float(np.median([r["xy_err_flown_m"] for r in acc])), 4)
        if acc
        else None,
        "xy_err_flown_m_max": round(max(r["xy_err_flown_m"] for r in acc), 4) if acc else None,
    }


def session(jumps, cpu, max_shorten, keep_dir=None, tag=""):
    """Fly jumps in one session: (per-jump records, tick rows, wall s, bridge summary lines).
    keep_dir: the session's event log, tick records and bridge output stay there."""
    d = keep_dir or tempfile.mkdtemp(prefix="pronk_pil_bench_")
    os.makedirs(d, exist_ok=True)
    log, ticks = os.path.join(d, "session.lcmlog"), os.path.join(d, "ticks.csv")
    print("pil_bench: %s%d jumps in one session; ticks streamed to %s" % (tag, len(jumps), ticks), flush=True)
    out, err, wall = fly_session(jumps, cpu, max_shorten, log, ticks, tag)
    with open(os.path.join(d, "bridge.txt"), "w") as f:
        f.write(out + err)
    res = analyze(d, jumps)
    if not keep_dir:
        for f in ("session.lcmlog", "ticks.csv", "bridge.txt"):
            os.unlink(os.path.join(d, f))
        os.rmdir(d)
    return res[:2] + (wall,) + res[3:]


def analyze(d, jumps):
    """The records of a session kept in d (session.lcmlog, ticks.csv, bridge.txt): (per-jump
    records, tick rows, wall s from the bridge's summary, bridge summary lines).  A jump
    without a final result in the log (a session ended early) is left out."""
    running = not os.path.exists(os.path.join(d, "bridge.txt"))
    ticks = whole_lines(os.path.join(d, "ticks.csv")) if running else os.path.join(d, "ticks.csv")
    rows = hil.pil_ticks(ticks)
    if running:
        os.unlink(ticks)
    logd = hil.read_log(os.path.join(d, "session.lcmlog"), only=("ground_truth", "jump_status"))
    ended = {m.id for m in logd["jump_status"] if m.tick_end >= 0}
    sl, recs = jump_slices(rows), []
    for jid, name, idx, t in jumps:
        if jid not in sl or jid not in ended:
            break  # the list ended early (bridge: --jump-timeout, or the session was stopped)
        c0, c1 = sl[jid]
        s = score_jump(logd, jid, t, c0, c1)
        recs.append(jump_record(jid, name, idx, t, s, c0, [r for r in rows if r["jump"] == jid]))
    if running:  # wall time: the directory was made when the session started
        wall = os.path.getmtime(os.path.join(d, "ticks.csv")) - os.path.getmtime(d)
        print("pil_bench: %s: session still running; %d jumps with a result so far" % (d, len(recs)))
        return recs, rows, wall, []
    with open(os.path.join(d, "bridge.txt")) as f:
        txt = f.read()
    m = re.search(r"real-time factor [0-9.]+ \((\d+) sim ticks in ([0-9.]+) s wall\)", txt)
    lines = [
        ln
        for ln in txt.splitlines()
        if ln.startswith("pil_bridge: ") and not ln.startswith("pil_bridge: jump ")
    ]
    lines += [ln for ln in txt.splitlines() if ln.startswith("pil_bridge: jump list")]
    return recs, rows, float(m.group(2)) if m else float("nan"), lines


def whole_lines(path):
    """A copy of a file that is still being written, up to its last whole line."""
    with open(path) as f:
        txt = f.read()
    fd, out = tempfile.mkstemp(prefix="pronk_pil_ticks_", suffix=".csv")
    with os.fdopen(fd, "w") as f:
        f.write(txt[: txt.rfind("\n") + 1])
    return out


def fly_steps(steps, cpu):
    """Each accepted step target as its own run with its box: (records, tick rows, wall s)."""
    recs, rows, t0 = [], [], time.time()
    for k, (jid, name, idx, t) in enumerate(steps):
        fd, ticks = tempfile.mkstemp(prefix="pronk_pil_", suffix=".csv")
        os.close(fd)
        s, log, logd, _ = hil.run_jump_lcm(
            "go1", t, duration=STEP_DURATION, pil=hil.PilConfig(cpu=cpu, ticks_out=ticks)
        )
        os.unlink(log)
        mine = [dict(r, jump=jid) for r in hil.pil_ticks(ticks) if r["tick"] >= SETTLE_TICKS]
        os.unlink(ticks)
        s["max_tilt"] = max(max(tilt(m.base_quat)) for m in logd["ground_truth"] if m.tick >= SETTLE_TICKS)
        recs.append(jump_record(jid, name, idx, t, s, SETTLE_TICKS, mine))
        rows += mine
        print(
            "pil_bench: step %d/%d: %s, %.0f s elapsed"
            % (k + 1, len(steps), recs[-1]["result"], time.time() - t0),
            flush=True,
        )
    return recs, rows, time.time() - t0


def report(res):
    print(
        "\npil_bench: %s image, %d jumps in %d session(s) (%s)"
        % (res["cpu"], res["counts"]["jumps"], res["sessions"], ", ".join(FLAT_SETS))
    )
    print("  %-16s %8s %8s %8s %8s  worst at" % ("phase", "worst", "median", "p99", "ticks"))
    for ph, v in res["phases"].items():
        print(
            "  %-16s %8d %8d %8d %8d  jump %d tick %d"
            % (ph, v["worst"], v["median"], v["p99"], v["ticks"], v["worst_jump"], v["worst_tick"])
        )
    w = res["worst"]
    print(
        "  worst tick of all %d instructions (%s, jump %d tick %d) = %s"
        % (
            w["insn"],
            w["phase"],
            w["jump"],
            w["tick"],
            ", ".join("%.1f %% of 1 ms at %d MHz" % (w["pct_%d" % m], m) for m in MHZ),
        )
    )
    print("  counts: %s" % json.dumps(res["counts"]))
    print("  real-time factor %.3f: %d ticks in %.0f s wall" % (res["rtf"], res["ticks"], res["wall_s"]))
    if res.get("steps"):
        print("  steps (separate runs, each with its box): %s" % json.dumps(res["steps"]["counts"]))
        for ph, v in res["steps"]["phases"].items():
            print("    %-16s worst %d median %d" % (ph, v["worst"], v["median"]))


def worst_of(rows):
    w = max(rows, key=lambda r: r["total"])
    out = {"insn": w["total"], "jump": w["jump"], "tick": w["tick"]}
    out["phase"] = "command" if w["insn_command"] else w["phase_in"]
    out.update({"pct_%d" % m: round(w["total"] / (10.0 * m), 2) for m in MHZ})
    return out


def figure(rows, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per = {}
    for r in rows:
        per.setdefault("command" if r["insn_command"] else r["phase_in"], []).append(r["total"])
    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=80)
    bins = np.linspace(0, max(r["total"] for r in rows) * 1.05, 90)
    for ph, v in per.items():
        ax.hist(v, bins=bins, histtype="step", label="%s (%d)" % (ph, len(v)), log=True)
    ax.axvline(48000, color="k", ls=":", lw=1)
    ax.set_xlabel("instructions per tick (pk_jump_command + pk_jump_tick); dotted: 10 % of 1 ms at 480 MHz")
    ax.set_ylabel("ticks")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)


def run_parts(jumps, a):
    """The list flown in a.parts sessions at once (or scored from a.analyze): merged per-jump
    records (id order), tick rows, each session's wall time, bridge lines."""
    parts = [jumps[k :: a.parts] for k in range(a.parts)]
    base = a.analyze or a.keep_dir
    dirs = [os.path.join(base, "part%d" % k) if base else None for k in range(a.parts)]
    tags = ["session %d: " % k if a.parts > 1 else "" for k in range(a.parts)]
    out = [None] * a.parts
    if a.part is not None:  # this session only (a separate process per session)
        out = [session(parts[a.part], a.cpu, a.max_shorten, dirs[a.part], tags[a.part])]
        return out[0][0], out[0][1], [out[0][2]], out[0][3]

    def one(k):
        if a.analyze:
            out[k] = analyze(dirs[k], parts[k])
        else:
            out[k] = session(parts[k], a.cpu, a.max_shorten, dirs[k], tags[k])

    ths = [threading.Thread(target=one, args=(k,)) for k in range(a.parts)]
    for th in ths:
        th.start()
    for th in ths:
        th.join()
    if any(o is None for o in out):
        raise RuntimeError("a session failed (see above)")
    recs = sorted((r for o in out for r in o[0]), key=lambda r: r["id"])
    lines = [tags[k] + ln for k, o in enumerate(out) for ln in o[3]]
    return recs, [r for o in out for r in o[1]], [o[2] for o in out], lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cpu", default="cm7", choices=sorted(hil.QEMU_MACHINE))
    ap.add_argument("--n", type=int, default=201, help="flat targets flown in the session (default 201)")
    ap.add_argument(
        "--steps", type=int, default=0, help="also fly the first K accepted step targets, each alone"
    )
    ap.add_argument("--max-shorten", type=float, default=MAX_SHORTEN)
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument("--png", default=None, help="histogram of the per-tick instructions per phase")
    ap.add_argument(
        "--parts",
        type=int,
        default=1,
        help="fly the list in this many sessions at once (jump k in session k %% M); PIL sessions at "
        "once slow each other down on 2 shared cores: one is fastest",
    )
    ap.add_argument(
        "--keep-dir", default=None, help="keep the sessions' logs, tick records and bridge outputs here"
    )
    ap.add_argument("--part", type=int, default=None, help="with --parts M: fly only session K (0..M-1)")
    ap.add_argument("--analyze", default=None, metavar="DIR", help="score sessions kept with --keep-dir")
    a = ap.parse_args()
    jumps = flat_targets(a.n)
    recs, rows, walls, lines = run_parts(jumps, a)
    wall = max(walls)
    res = {
        "cpu": a.cpu,
        "command": "tests/hil/pil_bench.py " + " ".join(sys.argv[1:]),
        "sets": {s: dict(SETS)[s] for s in FLAT_SETS},
        "max_shorten": a.max_shorten,
        "list_gap_ticks": LIST_GAP,
        "counts": counts(recs),
        "phases": phase_table(rows),
        "worst": worst_of(rows),
        "ticks": len(rows),
        "sessions": a.parts,
        "wall_s": round(wall, 1),
        "session_wall_s": [round(w, 1) for w in walls],
        "rtf": round(len(rows) / 1000.0 / sum(walls), 4),
        "bridge": lines,
        "load_avg": [round(v, 2) for v in os.getloadavg()],
    }
    if a.steps and not a.analyze:  # after the session: PIL sessions at once slow each other down
        srecs, srows, swall = fly_steps(accepted_steps(a.steps), a.cpu)
        res["steps"] = {
            "counts": counts(srecs),
            "phases": phase_table(srows),
            "worst": worst_of(srows),
            "wall_s": round(swall, 1),
            "jumps": srecs,
        }
    res["jumps"] = recs
    report(res)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
            f.write("\n")
    if a.png:
        figure(
            rows,
            a.png,
            "%s image, %d jumps of %s in %d PIL session(s)"
            % (a.cpu, len(recs), "/".join(FLAT_SETS), a.parts),
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
