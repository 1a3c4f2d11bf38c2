#!/usr/bin/env python3
"""timing.py - replay comparison and the instruction-count budget (tests/timing/budget.json).

  compare HOST.pko TARGET.pko... [--recording R]   outputs agree within tolerance, same phases
  measure --callgrind F --target cm7=cm7.txt ... [--size cm7=size_cm7.txt --size-callgrind F] -o measured.json
  check    measured.json budget.json                fail when a count exceeds budget by > tol
  report   measured.json [budget.json]              table only
  rebaseline first.json second.json budget.json     (deliberate) identical runs -> new budget

Counts: host = x86-64 instructions from callgrind (inclusive cost of the harness's noinline
wrappers, divided by their call count); cm7/cm4 = instructions under QEMU -icount shift=0
(SysTick counts x 40, so single readings are quantised to 40 instructions).
Standard library only."""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import re
import struct
import subprocess
import sys
from collections import defaultdict

# ---------------------------------------------------------------- replay output files
OUT_MAGIC = b"PKROUT01"
ENV_LIB = os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "lib", "libpronk_env.so"
)


def phases() -> list:
    """pk_phase_t names in value order, as the environment library exports them (pk_codes.h)."""
    if not os.path.exists(ENV_LIB):
        raise SystemExit(f"timing.py: {os.path.normpath(ENV_LIB)} is missing: run make")
    L = ctypes.CDLL(ENV_LIB)
    L.pke_enum_count.restype, L.pke_enum_count.argtypes = ctypes.c_int, [ctypes.c_char_p]
    L.pke_enum_name.restype, L.pke_enum_name.argtypes = ctypes.c_char_p, [ctypes.c_char_p, ctypes.c_int]
    return [L.pke_enum_name(b"phase", i).decode() for i in range(L.pke_enum_count(b"phase"))]


FIELDS = ["q_des", "dq_des", "kp", "kd", "tau_ff"]
# Tolerance of target vs host outputs.  Same C source and the same IEEE single-precision
# arithmetic (-std=c99 implies -ffp-contract=off on GCC, so no FMA contraction on either
# side); the differences come from the maths library (glibc vs newlib sinf/cosf/atan2f/
# acosf/expm1f/sqrtf: a few ulp, ~1e-7 relative) amplified by the chain IK -> Jacobian ->
# damped least squares (condition number up to ~1e2 near knee extension) and by the
# force split.  1e-4 relative + 1e-5 absolute is ~1000x the ulp-level source and still far
# below anything that matters physically (1e-5 rad, 1e-5 N m).
REL_TOL = 1e-4
ABS_TOL = 1e-5


def read_pko(path: str):
    with open(path, "rb") as f:
        d = f.read()
    if d[:8] != OUT_MAGIC:
        raise SystemExit(f"{path}: not a replay output file")
    hsize, rsize, n, per = struct.unpack_from("<IIII", d, 12)
    recs = []
    for i in range(n):
        o = hsize + i * rsize
        if o + rsize > len(d):
            raise SystemExit(f"{path}: truncated at record {i} of {n}")
        tick, pin, pout, res, why, cstep, ccmd = struct.unpack_from("<qiiiiII", d, o)
        vals = struct.unpack_from("<60f", d, o + 32)
        recs.append(dict(tick=tick, pin=pin, pout=pout, res=res, why=why, cstep=cstep, ccmd=ccmd, v=vals))
    return recs, per


def percentile(xs, p):
    xs = sorted(xs)
    if not xs:
        return 0
    k = min(len(xs) - 1, max(0, int(math.ceil(p / 100.0 * len(xs))) - 1))
    return xs[k]


def phase_table(recs, per, label):
    """Instructions per tick by the phase pk_jump_tick ran in (target files only)."""
    if not per:
        return
    names = phases()
    by = defaultdict(list)
    for r in recs:
        by[names[r["pin"]] if 0 <= r["pin"] < len(names) else str(r["pin"])].append(r["cstep"] * per)
    cmd = [(r["tick"], r["ccmd"] * per, r["cstep"] * per) for r in recs if r["ccmd"]]
    print(f"  {label}: instructions per tick (pk_jump_tick) by phase")
    print(f"    {'phase':<16}{'ticks':>7}{'mean':>10}{'p50':>10}{'p99':>10}{'max':>10}")
    for ph in names:
        if ph in by:
            xs = by[ph]
            print(
                f"    {ph:<16}{len(xs):>7}{sum(xs) / len(xs):>10.0f}{percentile(xs, 50):>10}"
                f"{percentile(xs, 99):>10}{max(xs):>10}"
            )
    for tick, c, s in cmd:
        print(f"    command tick {tick}: pk_jump_command {c} + pk_jump_tick {s} = {c + s} instructions")


def cmd_compare(a) -> int:
    host, _ = read_pko(a.host)
    ok = True
    print(
        f"compare: reference {a.host} ({len(host)} ticks), tolerance |d| <= {ABS_TOL:g} + {REL_TOL:g} |host|"
    )
    if a.recording:
        with open(a.recording, "rb") as f:
            h = f.read(160)
        flags = struct.unpack_from("<I", h, 24)[0]
        src = h[144:160].split(b"\0")[0].decode(errors="replace")
        print(f"  recording {a.recording}: source '{src}'{' (SYNTHETIC)' if flags & 1 else ''}")
    for path in a.targets:
        tgt, per = read_pko(path)
        print(f"  {path}:")
        if len(tgt) != len(host):
            print(f"    FAIL: {len(tgt)} ticks vs {len(host)}")
            ok = False
            continue
        bad_events = [
            i
            for i, (x, y) in enumerate(zip(host, tgt))
            if (x["tick"], x["pin"], x["pout"], x["res"], x["why"])
            != (y["tick"], y["pin"], y["pout"], y["res"], y["why"])
        ]
        if bad_events:
            i = bad_events[0]
            print(
                f"    FAIL: phase/result sequence differs at {len(bad_events)} ticks, "
                f"first tick {host[i]['tick']}: "
                f"host phase {host[i]['pin']}->{host[i]['pout']} "
                f"result {host[i]['res']} reason {host[i]['why']}, "
                f"target {tgt[i]['pin']}->{tgt[i]['pout']} result {tgt[i]['res']} reason {tgt[i]['why']}"
            )
            ok = False
        worst = {f: (0.0, 0.0, None) for f in FIELDS}  # max abs diff, max diff/allowed, tick
        n_bad = 0
        for x, y in zip(host, tgt):
            for k in range(60):
                hv, tv = x["v"][k], y["v"][k]
                d = abs(hv - tv)
                allowed = ABS_TOL + REL_TOL * abs(hv)
                if not (math.isfinite(hv) and math.isfinite(tv)) or d > allowed:
                    n_bad += 1
                f = FIELDS[k // 12]
                ratio = d / allowed
                if ratio > worst[f][1]:
                    worst[f] = (max(worst[f][0], d), ratio, x["tick"])
                elif d > worst[f][0]:
                    worst[f] = (d, worst[f][1], worst[f][2])
        for f in FIELDS:
            d, r, t = worst[f]
            print(
                f"    {f:<7} max |diff| {d:.3g}   max diff/allowed {r:.3f}"
                + (f" (tick {t})" if t is not None else "")
            )
        if n_bad:
            print(f"    FAIL: {n_bad} values outside tolerance")
            ok = False
        else:
            print(f"    OK: {len(tgt)} ticks x 60 values within tolerance, identical phase/result sequence")
        phase_table(tgt, per, path)
    print("compare: " + ("PASSED" if ok else "FAILED"))
    return 0 if ok else 1


# ---------------------------------------------------------------- measurement
HOST_WRAPPERS = {
    "command": "pkr_command",
    "policy": "pkb_policy",
    "plan_noact": "pkb_plan_noact",
    "thrust_plan": "pkb_thrust_plan",
    "fk4": "pkb_fk4",
    "ik4": "pkb_ik4",
    "jac4": "pkb_jac4",
    "wbc": "pkb_wbc",
    "detect": "pkb_detect",
    "step_stand": "pkr_step_stand",
    "step_thrust": "pkr_step_thrust",
    "step_flight": "pkr_step_flight",
    "step_landing": "pkr_step_landing",
    "step_check": "pkr_step_check",
    "step_cmdtick": "pkr_step_cmdtick",
}
HOST_INFO_FUNCS = [
    "pk_jump_tick",
    "pk_jump_command",
    "pk_policy_act",
    "pk_mlp_forward",
    "pk_kin_ik",
    "pk_kin_fk",
    "pk_kin_jacobian",
    "pk_kin_dq_from_v",
    "pk_wbc_force_split",
    "pk_wbc_tau_ff",
    "pk_thrust_plan",
    "pk_thrust_eval",
    "pk_touchdown_update",
    "pk_liftoff_update",
    "pk_apex_update",
]


def parse_callgrind(path: str):
    """{function: [calls, inclusive Ir]} summed over call sites (clone suffixes stripped)."""
    inc = defaultdict(lambda: [0, 0])
    cfn = None
    want_cost = False
    with open(path, errors="replace") as f:
        for line in f:
            if want_cost:
                parts = line.split()
                if len(parts) >= 2 and cfn is not None:
                    inc[cfn][1] += int(parts[1])
                want_cost = False
                continue
            if line.startswith("cfn="):
                cfn = re.sub(r"\.(constprop|isra|part|cold|lto_priv)\.\d+", "", line[4:].strip())
                cfn = re.sub(r"^\(\d+\)\s*", "", cfn)
            elif line.startswith("calls="):
                inc[cfn][0] += int(line[6:].split()[0])
                want_cost = True
    return inc


def parse_target(path: str):
    st, kv = {}, {}
    with open(path, errors="replace") as f:
        for line in f:
            if not line.startswith("PKT "):
                continue
            m = re.match(r"PKT (\w+) n=(\d+) mean=(\d+) max=(\d+)", line)
            if m:
                st[m.group(1)] = dict(n=int(m.group(2)), mean=int(m.group(3)), max=int(m.group(4)))
                continue
            p = line.split()
            if len(p) == 3:
                kv[p[1]] = int(p[2]) if p[2].isdigit() else p[2]
    if "done" not in open(path, errors="replace").read():
        raise SystemExit(f"{path}: harness did not finish")
    return st, kv


def size_policy(a):
    """The shipped-size network's policy call per platform (harness `policyonly` runs)."""
    out = {}
    if a.size_callgrind:
        calls, ir = parse_callgrind(a.size_callgrind).get("pkb_policy", [0, 0])
        if calls:
            out["host"] = int(round(ir / calls))
    for spec in a.size:
        name, path = spec.split("=", 1)
        st, kv = parse_target(path)
        if st.get("policy", {}).get("n"):
            out[name] = st["policy"]["max"]
    return out


def derive(d, use_action, ship):
    """Rows built from the measured ones.  The command tick of a recording that flies an explicit
    action (use_action = 1) has no policy call: add the shipped-size network's call (`ship`);
    with use_action = 0 the compiled-in net's call is inside, top it up to the shipped size."""
    if ship is not None:
        d["policy_ship"] = ship
    pol = d.get("policy_ship", d.get("policy", 0))
    extra = pol if use_action else max(0, pol - d.get("policy", 0))
    if "command" in d:
        d["planning"] = d["command"] + extra
    if "tick_cmd" in d:
        d["tick_cmd_policy"] = d["tick_cmd"] + extra
        rest = [d.get(k) for k in ("tick_noncmd_max", "step_check_max", "step_thrust_max")]
        if all(v is None for v in rest):  # host: means per phase (callgrind)
            rest = [d.get("step_check"), d.get("step_thrust")]
        d["tick_worst"] = max([d["tick_cmd_policy"]] + [v for v in rest if v is not None])


def cmd_measure(a) -> int:
    out = {"host": {}, "info": {}}
    ship = size_policy(a)
    cg = parse_callgrind(a.callgrind)
    for key, fn in HOST_WRAPPERS.items():
        calls, ir = cg.get(fn, [0, 0])
        if calls == 0:
            continue
        out["host"][key] = int(round(ir / calls))
    if "command" in out["host"] and "step_cmdtick" in out["host"]:
        # the command tick = pk_jump_command + pk_jump_tick of that tick (one call each: exact)
        out["host"]["tick_cmd"] = out["host"]["command"] + out["host"]["step_cmdtick"]
    derive(out["host"], a.use_action, ship.get("host"))
    out["info"]["host_functions"] = {
        fn: {"calls": cg[fn][0], "inclusive_per_call": int(round(cg[fn][1] / cg[fn][0]))}
        for fn in HOST_INFO_FUNCS
        if cg.get(fn, [0, 0])[0]
    }
    out["info"]["host_calls"] = {key: cg[fn][0] for key, fn in HOST_WRAPPERS.items() if cg.get(fn, [0, 0])[0]}
    for spec in a.target:
        name, path = spec.split("=", 1)
        st, kv = parse_target(path)
        d = {}
        for key in ["command", "policy", "plan_noact", "thrust_plan", "step_cmdtick"]:
            if key in st and st[key]["n"]:
                d[key] = st[key]["max"]
        for key in [
            "fk4",
            "ik4",
            "jac4",
            "wbc",
            "detect",
            "step_stand",
            "step_check",
            "step_thrust",
            "step_flight",
            "step_landing",
        ]:
            if key in st and st[key]["n"]:
                d[key] = st[key]["mean"]
                d[key + "_max"] = st[key]["max"]
        if st.get("tick_cmd", {}).get("n"):
            d["tick_cmd"] = st["tick_cmd"]["max"]
        if st.get("tick_noncmd", {}).get("n"):
            d["tick_noncmd_max"] = st["tick_noncmd"]["max"]
        derive(d, kv.get("cmd_use_action", 0), ship.get(name))
        out[name] = d
        info = {k: v for k, v in kv.items() if k not in ("done",)}
        info["check_ticks"] = st.get("step_check", {}).get("n", 0)
        out["info"][name] = info
    out["info"]["net"] = a.net
    out["info"]["size_net"] = a.size_net
    out["info"]["replay"] = a.replay
    out["info"]["use_action"] = a.use_action
    with open(a.o, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
    print(f"measure: wrote {a.o}")
    return 0


LABELS = {
    "policy": "policy call, compiled-in net (pk_policy_act)",
    "policy_ship": "policy call, shipped-size net (10-64-64-13)",
    "command": "pk_jump_command (valid.+set-up+ballistic)",
    "plan_noact": "pk_jump_command with an explicit action",
    "thrust_plan": "trajectory set-up (pk_thrust_plan)",
    "planning": "command-tick planning incl. shipped policy",
    "fk4": "FK, 4 legs",
    "ik4": "IK, 4 legs",
    "jac4": "Jacobian + DLS dq, 4 legs",
    "wbc": "WBC: force split + tau_ff",
    "detect": "detection (lift-off+touchdown+apex)",
    "step_stand": "phase machine tick: stand",
    "step_check": "check tick (stand + 2 check samples)",
    "step_thrust": "phase machine tick: thrust",
    "step_flight": "phase machine tick: flight",
    "step_landing": "phase machine tick: landing",
    "step_cmdtick": "pk_jump_tick on the command tick",
    "tick_cmd": "command tick (command + step), as recorded",
    "tick_cmd_policy": "command tick incl. shipped-size policy",
    "tick_noncmd": "whole tick: worst other tick",
    "tick_worst": "whole tick: worst (max of the above)",
}


def label(k):
    base = k[:-4] if k.endswith("_max") else k
    return LABELS.get(base, base) + (" [max]" if k.endswith("_max") else "")


def print_table(meas, budget=None, tol=0.10):
    plats = [p for p in ("host", "cm7", "cm4") if p in meas]
    keys = []
    for p in plats:
        for k in meas[p]:
            if k not in keys:
                keys.append(k)
    order = list(LABELS)
    keys.sort(
        key=lambda k: (
            order.index(k[:-4] if k.endswith("_max") else k)
            if (k[:-4] if k.endswith("_max") else k) in order
            else 99,
            k,
        )
    )
    hdr = f"  {'item':<52}" + "".join(f"{p:>12}" for p in plats)
    if "cm7" in plats:
        hdr += f"{'us@480MHz':>11}{'us@216MHz':>11}"
    print(hdr)
    for k in keys:
        row = f"  {label(k):<52}"
        for p in plats:
            v = meas[p].get(k)
            row += f"{v:>12}" if v is not None else f"{'-':>12}"
        if "cm7" in plats and meas["cm7"].get(k) is not None:
            v = meas["cm7"][k]
            row += f"{v / 480:>11.1f}{v / 216:>11.1f}"
        print(row)
    if "cm7" in meas and "tick_worst" in meas["cm7"]:
        m = meas["cm7"]
        w = m["tick_worst"]
        which = max(
            ("command tick incl. shipped-size policy", m.get("tick_cmd_policy", 0)),
            ("check tick", m.get("step_check_max", 0)),
            ("thrust tick", m.get("step_thrust_max", 0)),
            ("other tick", m.get("tick_noncmd_max", 0)),
            key=lambda x: x[1],
        )[0]
        print(
            f"  worst tick on cm7 ({which}): {w} instructions = {w / 480:.1f} us at 480 MHz "
            f"({w / 4800:.2f}% of the 1 ms tick), {w / 216:.1f} us at 216 MHz ({w / 2160:.2f}%)   "
            "[1 instruction/cycle approximation]"
        )
        print(
            "  10% of the tick at 480 MHz = 48000 instructions -> "
            + (
                f"holds, margin {48000 - w} instructions ({48000 / w:.2f}x)"
                if w <= 48000
                else f"exceeded {w / 48000:.2f}x ({w - 48000} instructions over)"
            )
        )
        n = meas.get("info", {}).get("cm7", {}).get("check_ticks")
        if n:
            print(
                f"  predictive check: {meas['info']['cm7'].get('check_samples')} samples over {n} ticks "
                f"(mean check tick {m.get('step_check')}, stand tick {m.get('step_stand')})"
            )


def budget_limit(bud: dict, plat: str, b: float) -> float:
    """The count above which `check` fails: budget x (1 + tolerance) + the platform's slack."""
    return b * (1 + float(bud.get("tolerance", 0.10))) + bud.get("abs_slack", {}).get(plat, 0)


def cmd_check(a) -> int:
    with open(a.measured) as f:
        meas = json.load(f)
    with open(a.budget) as f:
        bud = json.load(f)
    tol = float(bud.get("tolerance", 0.10))
    ok = True
    print(f"check: {a.measured} vs {a.budget} (fail above budget x {1 + tol:.2f} + slack)")
    print(f"  {'platform':<6} {'item':<52}{'measured':>12}{'budget':>12}{'ratio':>8}")
    for plat in ("host", "cm7", "cm4"):
        for k, b in bud.get(plat, {}).items():
            m = meas.get(plat, {}).get(k)
            lim = budget_limit(bud, plat, b)
            if m is None:
                print(f"  {plat:<6} {label(k):<52}{'missing':>12}{b:>12}{'':>8}  FAIL (not measured)")
                ok = False
                continue
            r = m / b if b else float("inf")
            flag = "" if m <= lim else "  FAIL"
            if not flag and m < 0.8 * b:
                flag = "  (much cheaper: rebaseline to tighten)"
            print(f"  {plat:<6} {label(k):<52}{m:>12}{b:>12}{r:>8.3f}{flag}")
            ok &= m <= lim
    print(
        "check: "
        + (
            "PASSED"
            if ok
            else "FAILED: a count exceeds its budget by more than "
            f"{tol:.0%}; if the extra work is intended, `make timing-rebaseline` (deliberate)"
        )
    )
    return 0 if ok else 1


def cmd_check_ticks(a) -> int:
    """A further recording (a shortened jump, a refused down jump): its replay must end with
    --result (pk_result_t; 4 landed, 2 rejected) and --reason (pk_reason_t), with --shortened
    for less than the whole target, and its worst command and non-command ticks must stay
    inside the budget's tick_worst of that platform (same tolerance as `check`)."""
    with open(a.budget) as f:
        bud = json.load(f)
    ok = True
    for spec in a.target:
        plat, path = spec.split("=", 1)
        st, kv = parse_target(path)
        b = bud[plat]["tick_worst"]
        lim = budget_limit(bud, plat, b)
        res, scale = kv.get("final_result"), kv.get("final_scale_permille")
        cmd_max, other_max = st.get("tick_cmd", {}).get("max", 0), st.get("tick_noncmd", {}).get("max", 0)
        worst = max(cmd_max, other_max)
        print(
            f"check-ticks {plat} {path}: final result {res}, scale {scale} permille, worst tick "
            f"{worst} (command {cmd_max}, others {other_max}), budget tick_worst {b} "
            f"(limit {lim:.0f})"
        )
        if res != a.result or kv.get("final_reason") != a.reason:
            print(
                f"  FAIL: the replay ends with result {res} reason {kv.get('final_reason')}, "
                f"expected {a.result} / {a.reason}"
            )
            ok = False
        if a.shortened and not (isinstance(scale, int) and scale < 1000):
            print("  FAIL: the recorded jump was not shortened")
            ok = False
        if worst > lim:
            print("  FAIL: a tick exceeds the budget's worst tick")
            ok = False
    print("check-ticks: " + ("PASSED" if ok else "FAILED"))
    return 0 if ok else 1


def cmd_report(a) -> int:
    with open(a.measured) as f:
        meas = json.load(f)
    print_table(meas)
    return 0


def cmd_rebaseline(a) -> int:
    with open(a.first) as f:
        m1 = json.load(f)
    with open(a.second) as f:
        m2 = json.load(f)
    for plat in ("host", "cm7", "cm4"):
        if m1.get(plat) != m2.get(plat):
            diff = {
                k: (m1.get(plat, {}).get(k), m2.get(plat, {}).get(k))
                for k in set(m1.get(plat, {})) | set(m2.get(plat, {}))
                if m1.get(plat, {}).get(k) != m2.get(plat, {}).get(k)
            }
            print(f"rebaseline: {plat} counts differ between two runs, refusing: {diff}")
            return 1
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "firmware/core", "policy"], capture_output=True, text=True
        ).stdout.strip()
    except OSError:
        rev, dirty = "?", ""
    bud = {
        "_doc": "Instruction-count budget per module (tests/timing/timing.py, docs/timing.md). "
        "Values = the measurement at rebaseline (headroom 0); test-timing fails when a "
        "count exceeds value x (1 + tolerance) + abs_slack[platform]. host: x86-64 "
        "instructions (callgrind, per call); cm7/cm4: instructions under QEMU -icount "
        "shift=0 (SysTick, quantised to 40). Regenerate ONLY deliberately: make timing-rebaseline.",
        "tolerance": 0.10,
        "abs_slack": {"host": 0, "cm7": 40, "cm4": 40},
        "measured_at": {
            "git": rev + ("-dirty" if dirty else ""),
            "net": m2["info"].get("net"),
            "size_net": m2["info"].get("size_net"),
            "replay": m2["info"].get("replay"),
        },
    }
    for plat in ("host", "cm7", "cm4"):
        if plat in m2:
            bud[plat] = m2[plat]
    with open(a.budget, "w") as f:
        json.dump(bud, f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"rebaseline: two runs identical; wrote {a.budget}")
    print_table(m2)
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare")
    c.add_argument("host")
    c.add_argument("targets", nargs="+")
    c.add_argument("--recording")
    m = sub.add_parser("measure")
    m.add_argument("--callgrind", required=True)
    m.add_argument("--target", action="append", default=[])
    m.add_argument("--net", default="")
    m.add_argument("--use-action", type=int, default=0, help="the recorded command flies an explicit action")
    m.add_argument("--replay", default="")
    m.add_argument("--size", action="append", default=[], help="PLAT=policyonly run of the shipped-size net")
    m.add_argument("--size-callgrind", default="", help="callgrind of the host policyonly run")
    m.add_argument("--size-net", default="")
    m.add_argument("-o", required=True)
    k = sub.add_parser("check")
    k.add_argument("measured")
    k.add_argument("budget")
    t = sub.add_parser("check-ticks")
    t.add_argument("budget")
    t.add_argument("--target", action="append", default=[], help="PLAT=harness stdout")
    t.add_argument("--shortened", action="store_true", help="the recording must fly shortened")
    t.add_argument("--result", type=int, default=4, help="expected final pk_result_t (4 landed)")
    t.add_argument("--reason", type=int, default=0, help="expected final pk_reason_t (0 none)")
    r = sub.add_parser("report")
    r.add_argument("measured")
    r.add_argument("budget", nargs="?")
    b = sub.add_parser("rebaseline")
    b.add_argument("first")
    b.add_argument("second")
    b.add_argument("budget")
    a = ap.parse_args()
    return {
        "compare": cmd_compare,
        "measure": cmd_measure,
        "check": cmd_check,
        "check-ticks": cmd_check_ticks,
        "report": cmd_report,
        "rebaseline": cmd_rebaseline,
    }[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
