"""Processor in the loop: the Cortex-M image flies a fixed set of jumps of the emulated Go1.

build/image/pronk_fw_cm7.elf in QEMU mps2-an500 (-icount shift=0, -append pil) + pil_bridge +
pronk_sim in lockstep, udpm ttl=0 in a private network namespace (train/harness/hil.py).
Jumps: a short flat jump, a long one, a twist, a refused command, a shortened one and the
accepted step-up of tests/timing/hil_stepup.pkr, each commanded at tick AT_TICK as in the HIL
runs.  To keep the test short a jump is flown until TD_MARGIN ticks after its touchdown (the
short jump: until it stands again).
Checks:
  budget     every tick (pk_jump_command + pk_jump_tick, SysTick instruction counts) of every
             jump <= 10 % of 1 ms at 480 MHz (48 000 instructions) and <= the budget's
             tick_worst limit of the CPU (tests/timing/budget.json, timing.py's tolerance)
  outcome    each jump ends as its host-build twin (phases, result, shortening)
  agreement  the same command flown by pronk_fw (host build, same sim settings): the base
             position of every common tick within AGREE_M (1 mm)
  link       the short jump is flown with a corrupted state frame and a corrupted answer in
             its check, thrust and flight phases: the CRC drops them, pronk_sim's lockstep
             retransmit recovers them, the jump is the same; a blackout (no states reaching the
             target) makes the target's watchdog damp (reason watchdog) without a fall
Run: .venv/bin/python tests/hil/test_pil.py [--cpu cm7|cm4] [--elf E] [--jumps a,b] [--only budget]
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "timing"))
from timing import budget_limit  # noqa: E402

from train import contracts  # noqa: E402
from train.harness import hil  # noqa: E402
from train.protocol import SETTLE_TICKS, reason_name  # noqa: E402

SETTLE = 0  # pronk_sim built-in stand ticks before tick 0 (as the HIL runs)
AT_TICK = SETTLE_TICKS  # command tick (as the HIL runs; the firmware's boot blend takes 500)
TD_MARGIN = 100  # ticks flown after touchdown
REFUSED_TICKS = 60  # ticks flown after a refused command
AGREE_M = 1e-3  # landing agreement PIL vs host build [m]
TICK_LIMIT_480 = 48000  # 10 % of a 1 ms tick at 480 MHz, one instruction per cycle
BLACKOUT_TICK, BLACKOUT_END = 100, 300
FALL = contracts.constant("fall_angle")
PK_REJECTED = list(contracts.enum_names("result")).index("rejected")  # pk_result_t

JUMPS = [  # name, target, max_shorten, expectation
    ("short", [0.3, 0, 0, 0, 0, 0], 0.0, "flown"),
    ("long", [0.5, 0.2, 0, 0, 0, 0], 0.0, "flown"),
    ("twist", [0, 0, 0, 0, 0, 1.0], 0.0, "flown"),
    ("refused", [0.9, 0, 0, 0, 0, 0], 0.0, "refused"),
    ("shortened", [0.9, 0, 0, 0, 0, 0], 0.3, "shortened"),
    ("step", [0.600141, 0.1013564, 0.0461272, 0, 0, 0], 0.0, "flown"),
]


def fly(target, max_shorten, duration, pil=None):
    """One lockstep jump in the test's sim settings; the decoded log."""
    fd, log = tempfile.mkstemp(prefix="pronk_pil_test_", suffix=".lcmlog")
    os.close(fd)
    extra = ["--max-shorten", repr(float(max_shorten))] if max_shorten else []
    rc, out, err = hil.run_processes(
        "go1",
        target,
        None,
        None,
        duration,
        log,
        netns=hil.have_netns(),
        extra_fw=extra,
        pil=pil,
        timeout=900,
        settle_ticks=SETTLE,
        at_tick=AT_TICK,
    )
    if rc != 0:
        raise RuntimeError("run failed (rc %d):\n%s\n%s" % (rc, out, err))
    logd = hil.read_log(log)
    os.unlink(log)
    return logd, out, err


def last_status(logd):
    st = [m for m in logd["jump_status"] if m.id == 1]
    return st[-1] if st else None


def base_track(logd):
    return {m.tick: m.base_pos for m in logd["ground_truth"]}


def tilt(q):
    """|roll|, |pitch| of a w,x,y,z quaternion [rad]."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return abs(roll), abs(pitch)


def outcome(logd):
    s = last_status(logd)
    phases = [n for _, n in hil.phase_timeline(logd)]
    return s, phases


def check_outcome(name, expect, logd, ok):
    s, phases = outcome(logd)
    if expect == "refused":
        good = s is not None and s.result == PK_REJECTED
    else:
        good = s is not None and "landing" in phases and s.result != PK_REJECTED
        if expect == "shortened":
            good = good and s.scale < 1.0
    print(
        "  %s: outcome %s (result %s, reason %s, scale %.2f, phases %s)"
        % (
            name,
            "as expected" if good else "NOT " + expect,
            s.result if s else None,
            reason_name(s.reason) if s else None,
            s.scale if s else float("nan"),
            ",".join(phases),
        )
    )
    return ok and good


CMD_FIELDS = ("q_des", "dq_des", "kp", "kd", "tau_ff")


def command_diff(host, pil):
    """Ticks whose low_cmd is bit-identical in both runs, the first that is not, the largest
    difference of any command value."""
    a = {m.tick: m for m in host["low_cmd"]}
    b = {m.tick: m for m in pil["low_cmd"]}
    same, first, worst = 0, None, 0.0
    for k in sorted(set(a) & set(b)):
        d = max(abs(x - y) for f in CMD_FIELDS for x, y in zip(getattr(a[k], f), getattr(b[k], f)))
        if d == 0.0:
            same += 1
        elif first is None:
            first = k
        worst = max(worst, d)
    return same, len(set(a) & set(b)), first, worst


def agreement(name, host, pil):
    same, n, first, dmax = command_diff(host, pil)
    print(
        "  %s: low_cmd bit-identical on %d of %d ticks%s"
        % (
            name,
            same,
            n,
            "" if first is None else "; first difference at tick %d, largest %.3g" % (first, dmax),
        )
    )
    a, b = base_track(host), base_track(pil)
    common = sorted(set(a) & set(b))
    d = [math.dist(a[k], b[k]) for k in common]
    worst = max(d) if d else float("inf")
    k_end = common[-1]
    print(
        "  %s: base position PIL vs host build over %d ticks: max %.3g m, at tick %d %.3g m (limit %g m)"
        % (name, len(common), worst, k_end, d[-1], AGREE_M)
    )
    return worst <= AGREE_M


def budget_check(name, rows, limit, ok):
    worst = max(rows, key=lambda r: r["total"])
    for line in hil.pil_tick_report(rows):
        print("  %s: %s" % (name, line))
    if worst["total"] > limit:
        print(
            "  %s: FAIL: tick %d (%s%s) takes %d instructions, above the limit %d"
            % (
                name,
                worst["tick"],
                worst["phase_in"],
                ", command tick" if worst["insn_command"] else "",
                worst["total"],
                limit,
            )
        )
        return False
    return ok


def duration_for(name, expect, host_logd):
    s = last_status(host_logd)
    if expect == "refused":
        return (AT_TICK + REFUSED_TICKS) / 1000.0
    if name == "short":
        return (s.tick_stand + 50) / 1000.0
    return (s.tick_touchdown + TD_MARGIN) / 1000.0


def fault_args(host_logd):
    """Corrupted frames in the check, thrust and flight of the short jump."""
    s = last_status(host_logd)
    ticks = [AT_TICK + 5, (AT_TICK + s.tick_liftoff) // 2, (s.tick_liftoff + s.tick_touchdown) // 2]
    return [
        "--corrupt-state",
        ",".join(map(str, ticks)),
        "--corrupt-reply",
        ",".join(str(k + 1) for k in ticks),
    ]


def link_counts(out):
    return [line for line in out.splitlines() if line.startswith("pil_bridge: link")]


def blackout_test(cpu, elf, ok):
    """No states reach the target from BLACKOUT_TICK on: its watchdog must damp."""
    pil = hil.PilConfig(cpu=cpu, elf=elf, watchdog_ms=100, faults=["--blackout", str(BLACKOUT_TICK)])
    logd, out, err = fly([0.3, 0, 0, 0, 0, 0], 0.0, BLACKOUT_END / 1000.0, pil=pil)
    st = [m for m in logd["jump_status"] if m.phase == hil.PHASES.index("damping")]
    fell = max(max(tilt(m.base_quat)) for m in logd["ground_truth"])
    good = bool(st) and reason_name(st[0].reason) == "watchdog" and fell < FALL
    print(
        "  blackout at tick %d: %s; max tilt %.3f rad (fall above %.3f)"
        % (
            BLACKOUT_TICK,
            "damping from tick %d, reason %s" % (st[0].tick, reason_name(st[0].reason))
            if st
            else "NO damping",
            fell,
            FALL,
        )
    )
    for line in link_counts(out):
        print("  " + line)
    return ok and good


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--budget", default=os.path.join(hil.REPO_ROOT, "tests", "timing", "budget.json"))
    ap.add_argument("--cpu", default="cm7", choices=sorted(hil.QEMU_MACHINE))
    ap.add_argument("--elf", default=None)
    ap.add_argument("--jumps", default=None, help="comma-separated subset of %s" % [j[0] for j in JUMPS])
    ap.add_argument("--only", choices=["budget"], default=None, help="budget: no host twin, no link test")
    a = ap.parse_args()
    with open(a.budget) as f:
        bud = json.load(f)
    lim_budget = budget_limit(bud, a.cpu, bud[a.cpu]["tick_worst"])
    limit = int(min(lim_budget, TICK_LIMIT_480)) if a.cpu == "cm7" else int(lim_budget)
    print(
        "test_pil: %s image %s; tick limit %d instructions (budget tick_worst %d -> %.0f%s)"
        % (
            a.cpu,
            a.elf or "build/image/pronk_fw_%s.elf" % a.cpu,
            limit,
            bud[a.cpu]["tick_worst"],
            lim_budget,
            ", 10 %% of 1 ms at 480 MHz = %d" % TICK_LIMIT_480 if a.cpu == "cm7" else "",
        )
    )
    names = a.jumps.split(",") if a.jumps else [j[0] for j in JUMPS]
    ok, t0, worst_all = True, time.time(), []
    for name, target, ms, expect in [j for j in JUMPS if j[0] in names]:
        host, _, _ = fly(target, ms, (AT_TICK + 2000) / 1000.0)
        dur = duration_for(name, expect, host)
        fd, ticks = tempfile.mkstemp(prefix="pronk_pil_", suffix=".csv")
        os.close(fd)
        faults = fault_args(host) if name == "short" and a.only is None else []
        pil = hil.PilConfig(cpu=a.cpu, elf=a.elf, faults=faults, ticks_out=ticks)
        t1 = time.time()
        logd, out, _ = fly(target, ms, dur, pil=pil)
        rows = hil.pil_ticks(ticks)
        os.unlink(ticks)
        print(
            "%s: %d ticks in %.1f s wall (real-time factor %.3f)%s"
            % (
                name,
                len(rows),
                time.time() - t1,
                len(rows) / 1000.0 / (time.time() - t1),
                ", with corrupted frames at ticks " + faults[1] if faults else "",
            )
        )
        ok = budget_check(name, rows, limit, ok)
        worst_all.append((max(r["total"] for r in rows), name))
        if a.only:
            continue
        ok = check_outcome(name, expect, logd, ok)
        host_cut = dict(
            host,
            ground_truth=[m for m in host["ground_truth"] if m.tick <= int(dur * 1000)],
            low_cmd=[m for m in host["low_cmd"] if m.tick < int(dur * 1000)],
        )
        ok = agreement(name, host_cut, logd) and ok
        if faults:
            for line in link_counts(out):
                print("  " + line)
            drops = [int(v) for v in re.findall(r"CRC drops (\d+)", "".join(link_counts(out)))]
            if len(drops) != 2 or min(drops) < 1:
                print("  short: FAIL: the corrupted frames were not dropped on both sides: %s" % drops)
                ok = False
    if a.only is None:
        ok = blackout_test(a.cpu, a.elf, ok)
    w, wn = max(worst_all)
    print(
        "test_pil: worst tick %d instructions (%s) = %.1f %% of 1 ms at 480 MHz, %.1f %% at 216 MHz; %.0f s"
        % (w, wn, w / 4800.0, w / 2160.0, time.time() - t0)
    )
    print("test_pil: " + ("PASSED" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
