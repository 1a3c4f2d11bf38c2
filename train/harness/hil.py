"""Hardware-in-the-loop runs: pronk_sim (MuJoCo Go1 host) + pronk_fw (firmware) over LCM.

One jump = one pair of fresh processes in lockstep, inside a private network namespace when
this machine lets us make one (``unshare --net``; udpm with ttl=0 on its own loopback), so
no LCM traffic leaves the machine.  The jump is queued in the firmware with ``--at-tick``
(the same tick the in-process environment commands at), the host writes an LCM event log
with sim-time stamps, and this module reads the log back into the same summary fields as
libpronk_env (train/env/pke_env.c), so the two transports can be compared value by value.

    summ, log = run_jump_lcm("go1", target, action=None)     # compiled-in policy
    summ, log = run_jump_lcm("go1", target, action=HANDSET)   # 13 physical values

Processor in the loop (``pil=PilConfig()``): the firmware is the Cortex-M7 image
build/image/pronk_fw_cm7.elf in QEMU (``-append pil``), its UART0 on a unix socket, joined to
LCM by build/bin/pil_bridge (firmware/image/pil_bridge.c) in place of pronk_fw.
"""

from __future__ import annotations

import argparse
import ctypes
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from .. import contracts
from ..contracts import enum_names
from ..protocol import (
    REPO_ROOT,
    RESULT_NAMES,
    RESULT_REJECTED,
    SETTLE_TICKS,
    channels,
    reason_name,
)
from ..robots import ACTION_DIM, HANDSET, HANDSET_TARGET, NUM_JOINTS, NUM_LEGS  # HANDSET: defined once

BIN = os.path.join(REPO_ROOT, "build", "bin")
GEN_PY = os.path.join(REPO_ROOT, "build", "gen", "py")
LIB = contracts.lib_path()
URL = "udpm://239.255.76.67:7667?ttl=0"

PHASES = list(enum_names("phase"))  # pk_phase_t names (pk_codes.h)
# The demo tour (`train hil-demo`, `train render --tour`); the 0.9 m jump may be flown up to
# 30 % shorter (refused at full length).
TOUR_TARGETS = (
    (0.3, 0, 0, 0, 0, 0),
    (0.5, 0.2, 0, 0, 0, 0),
    (-0.3, 0.0, 0, 0, 0, 0),
    (0.0, 0.3, 0, 0, 0, 0),
    (0, 0, 0, 0, 0, 1.0),
    (0.9, 0.0, 0, 0, 0, 0),
    (0.6, 0.0, 0.2, 0, 0, 0),
)
TOUR_SHORTEN = (0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0)

IMAGE = os.path.join(REPO_ROOT, "build", "image")
QEMU_MACHINE = {"cm7": "mps2-an500", "cm4": "mps2-an386"}  # as firmware/image/image.mk
# Same instruction clock as the replay runs: -icount shift=0 (1 ns per instruction, SysTick
# counts x 40 = instructions; firmware/image/pk_board.h).
QEMU_FLAGS = [
    "-nographic",
    "-monitor",
    "none",
    "-semihosting-config",
    "enable=on,target=native",
    "-icount",
    "shift=0",
]
# pronk_sim's lockstep retransmit timeout in PIL runs: QEMU's UART model delivers one byte per
# I/O-thread iteration, so a tick's round trip takes 10-20 ms; a 20 ms timeout would re-send most
# states and double the traffic.  A lost frame costs this much wall time.
PIL_SIM_TIMEOUT_MS = 200
PIL_SIM_GIVEUP_S = 60


class PilConfig:
    """A processor-in-the-loop run: which image, how the bridge behaves, what it records."""

    def __init__(self, cpu="cm7", elf=None, watchdog_ms=5000, faults=(), ticks_out=None):
        self.cpu = cpu
        self.elf = elf or os.path.join(IMAGE, "pronk_fw_%s.elf" % cpu)
        self.watchdog_ms = watchdog_ms  # target time (SysTick); as pronk_fw --watchdog-ms
        self.faults = list(faults)  # extra pil_bridge options (fault injection)
        self.ticks_out = ticks_out  # per-tick instruction counts (csv)


def pil_ticks(path: str) -> list[dict]:
    """The bridge's per-tick records: tick, phase_in, insn_command, insn_tick, jump (the id
    of the last command sent), total."""
    import csv

    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("tick", "insn_command", "insn_tick", "jump"):
            r[k] = int(r[k])
        r["total"] = r["insn_command"] + r["insn_tick"]
    return rows


def scene_numbers(robot: str, target) -> tuple[list[float], bool]:
    """The scene builder's numbers for a target (pke_scene: kind, h, x, y, yaw, size_x,
    size_y, gap) and its feasibility flag: the scene the env and pronk_sim fly on."""
    L = ctypes.CDLL(LIB)
    out = (ctypes.c_double * 8)()
    t = (ctypes.c_float * 6)(*[float(v) for v in target])
    ok = bool(L.pke_scene(robot.encode(), t, out))
    return list(out), ok


def scene_flags(robot: str, target) -> tuple[list[str], bool]:
    """pronk_sim scene flags for a target, from the same scene builder the env uses."""
    out, ok = scene_numbers(robot, target)
    scene = int(out[0])
    if scene == 0:
        return ["--scene", "flat"], ok
    name = "start-platform" if scene == 1 else "land-platform"
    return [
        "--scene",
        name,
        "--platform-h",
        repr(out[1]),
        "--platform-x",
        repr(out[2]),
        "--platform-y",
        repr(out[3]),
        "--platform-yaw",
        repr(out[4]),
        "--platform-sx",
        repr(out[5]),
        "--platform-sy",
        repr(out[6]),
    ], ok


def no_scene(robot: str, target) -> str | None:
    """Why a step target cannot be flown on static terrain (the scene builder's predicate,
    as the env applies it), or None when it can."""
    if scene_flags(robot, target)[1]:
        return None
    return (
        "target %s: no static scene realises this step (the landing footprint overlaps the "
        "start footprint; docs/evaluation.md)" % ",".join("%g" % v for v in target)
    )


def have_netns() -> bool:
    """True when `unshare --net` works here (root or user namespaces)."""
    if not shutil.which("unshare"):
        return False
    r = subprocess.run(["unshare", "--net", "true"], capture_output=True)
    return r.returncode == 0


def _pil_commands(pil: PilConfig, jump_args: list[str], sock: str) -> tuple[list[str], list[str]]:
    """QEMU (the image, its UART0 on a unix socket it serves) and the bridge that joins it."""
    qemu = (
        ["qemu-system-arm", "-machine", QEMU_MACHINE[pil.cpu]]
        + QEMU_FLAGS
        + [
            "-chardev",
            "socket,id=pil,path=%s,server=on,wait=on" % sock,
            "-serial",
            "chardev:pil",
            "-kernel",
            pil.elf,
            "-append",
            "pil",
        ]
    )
    bridge = (
        [
            os.path.join(BIN, "pil_bridge"),
            "--socket",
            sock,
            "--lcm-url",
            URL,
            "--watchdog-ms",
            str(pil.watchdog_ms),
            "--idle-exit-s",
            "1",
        ]
        + jump_args
        + pil.faults
    )
    if pil.ticks_out:
        bridge += ["--ticks-out", pil.ticks_out]
    return qemu, bridge


def run_processes(
    robot,
    target,
    action,
    policy,
    duration,
    log,
    netns=True,
    extra_fw=(),
    timeout=300,
    pil=None,
    settle_ticks=0,
    at_tick=SETTLE_TICKS,
    extra_sim=(),
    mode="lockstep",
    idle_exit_s=1.0,
):
    """Start pronk_fw (or, with pil, QEMU + pil_bridge) and pronk_sim and wait for them all.
    settle_ticks: pronk_sim's built-in stand before tick 0; at_tick: the command's tick (the
    defaults are the env's; target None: no command); extra_sim: more pronk_sim flags (e.g.
    fault injection); mode: both programs' --mode (lockstep | realtime); idle_exit_s:
    pronk_fw --idle-exit-s.  Returns (rc, stdout, stderr)."""
    flags, _ = scene_flags(robot, target if target is not None else [0.0] * 6)
    sim = (
        [
            os.path.join(BIN, "pronk_sim"),
            "--robot",
            robot,
            "--mode",
            mode,
            "--duration",
            repr(duration),
            "--log",
            log,
            "--lcm-url",
            URL,
            "--quiet",
            "--settle-ticks",
            str(settle_ticks),
        ]
        + flags
        + list(extra_sim)
    )
    jump = [] if target is None else ["--jump", ",".join(repr(float(v)) for v in target)]
    jump += ["--at-tick", str(at_tick)] + list(extra_fw)
    if action is not None:
        jump += ["--action", ",".join(repr(float(v)) for v in action)]

    def q(argv):
        return " ".join("'%s'" % a for a in argv)

    if pil is not None:
        if robot != "go1" or policy:
            raise ValueError("the image flies go1 with its compiled-in policy only")
        sim += ["--timeout-ms", str(PIL_SIM_TIMEOUT_MS), "--giveup-s", str(PIL_SIM_GIVEUP_S)]
        sock = os.path.join(tempfile.mkdtemp(prefix="pronk_pil_"), "uart0.sock")
        qemu, bridge = _pil_commands(pil, jump, sock)
        script = (
            "%s >/dev/null 2>&1 & QEMU=$!; %s & BR=$!; %s; RC=$?; wait $BR || RC=$?; "
            "wait $QEMU || RC=$?; rm -rf %s; exit $RC"
            % (q(qemu), q(bridge), q(sim), q([os.path.dirname(sock)]))
        )
    else:
        fw = [
            os.path.join(BIN, "pronk_fw"),
            "--robot",
            robot,
            "--lcm-url",
            URL,
            "--mode",
            mode,
            "--idle-exit-s",
            repr(float(idle_exit_s)),
        ] + jump
        if policy:
            fw += ["--policy", policy]
        script = "%s & FW=$!; %s; RC=$?; wait $FW; exit $RC" % (q(fw), q(sim))
    if netns:
        script = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && " + script
        cmd = ["unshare", "--net", "bash", "-c", script]
    else:
        cmd = ["bash", "-c", script]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


# A real-time run whose host could not keep its own 1 ms period says nothing about the
# controller (the shared machine was overloaded): more than this share of its ticks missed their
# deadline, or one finished this late [us].  At load ~6 on the 2-core VM hosts miss 10-15 % by
# up to ~7 ms and the real-time HIL checks still hold; at load ~7+ 25-50 % by 10-14 ms.
RT_MAX_MISSED_SHARE = 0.25
RT_MAX_LATE_US = 10000.0


def realtime_overload(out: str) -> str | None:
    """Why a `--mode realtime` run of pronk_sim was not real time, from its summary line in
    out (None: it kept the pace)."""
    import re

    m = re.search(r"realtime done: sim ([0-9.]+) s.*missed deadlines (\d+).*max late ([0-9.]+) us", out)
    if not m:
        return "no real-time summary line"
    ticks, missed, late = 1000.0 * float(m.group(1)), int(m.group(2)), float(m.group(3))
    if missed > RT_MAX_MISSED_SHARE * max(ticks, 1.0) or late > RT_MAX_LATE_US:
        return "host overloaded: %d of %.0f deadlines missed, max late %.0f us" % (missed, ticks, late)
    return None


def read_log(path: str, only=None) -> dict:
    """Decode an event log into per-channel lists of messages (only: these channel keys, e.g.
    ("ground_truth", "jump_status"); the others stay empty and are not decoded)."""
    sys.path.insert(0, GEN_PY)
    import lcm  # noqa: E402
    from pronk import ground_truth_t, jump_status_t, low_cmd_t, low_state_t  # noqa: E402

    ch = channels()
    types = {
        ch["low_state"]: low_state_t,
        ch["low_cmd"]: low_cmd_t,
        ch["ground_truth"]: ground_truth_t,
        ch["jump_status"]: jump_status_t,
    }
    out = {k: [] for k in ("low_state", "low_cmd", "ground_truth", "jump_status")}
    names = {v: k for k, v in ch.items()}
    if only is not None:
        types = {c: t for c, t in types.items() if names[c] in only}
    for ev in lcm.EventLog(path, "r"):
        t = types.get(ev.channel)
        if t is None:
            continue
        m = t.decode(ev.data)
        out[names[ev.channel]].append(m)
    return out


_SUMMARY_KEYS = (
    "ach_x",
    "ach_y",
    "ach_z",
    "ach_roll",
    "ach_pitch",
    "ach_yaw",
    "xy_err",
    "pos_err",
    "yaw_err",
    "orient_err",
    "nonfoot",
    "fall",
    "reason",
    "result",
    "scale",
)


def _score_lib():
    """libpronk_env's log scoring (pke_score_log, pke_limit_ratios_log: pke_env.h)."""
    L = contracts.lib()
    if not getattr(L, "_pke_score_sigs", False):
        ptr = ctypes.POINTER
        ll, i32, f32, f64 = ctypes.c_longlong, ctypes.c_int, ctypes.c_float, ctypes.c_double
        L.pke_score_log.restype = ctypes.c_int
        L.pke_score_log.argtypes = [
            ctypes.c_char_p,
            ptr(f64),
            i32,
            i32,
            ptr(ll),
            ptr(f64),
            ptr(f64),
            ptr(f64),
            ptr(i32),
            i32,
            ptr(ll),
            ptr(i32),
            ptr(i32),
            ptr(f32),
            ptr(ll),
            ptr(f64),
            ptr(ll),
        ]
        L.pke_num_fields.restype = ctypes.c_int
        L.pke_field_name.restype = ctypes.c_char_p
        L.pke_field_name.argtypes = [ctypes.c_int]
        L.pke_limit_ratios_log.restype = ctypes.c_int
        L.pke_limit_ratios_log.argtypes = [
            ctypes.c_char_p,
            i32,
            ll,
            i32,
            ptr(ll),
            ptr(f32),
            ptr(f32),
            ptr(f32),
            ptr(f64),
        ]
        L._pke_score_sigs = True
    return L


def _arr(rows, dtype, width=None):
    """Contiguous numpy array of per-row values (width columns) and its ctypes pointer."""
    a = np.ascontiguousarray(
        np.array(rows, dtype=dtype).reshape(len(rows), width) if width else np.array(rows, dtype=dtype)
    )
    return a, a.ctypes.data_as(ctypes.POINTER(np.ctypeslib.as_ctypes_type(dtype)))


def summarize(
    logd: dict, target, robot_limits=None, robot: str = "go1", cmd_tick: int = SETTLE_TICKS
) -> dict:
    """Episode summary from a log, with the env's field names and conventions: the same C
    scoring as the in-process episodes (pke_score_log) on the logged ground truth and
    jump_status (about command id 1, commanded at cmd_tick)."""
    L = _score_lib()
    gtd = {m.tick: m for m in logd["ground_truth"]}
    gt = [gtd[k] for k in sorted(gtd)]
    js = logd["jump_status"]
    keep = []  # numpy arrays alive during the call

    def col(rows, dtype, width=None):
        a, p = _arr(rows, dtype, width)
        keep.append(a)
        return p

    t = (ctypes.c_double * 6)(*[float(v) for v in target])
    out = (ctypes.c_double * L.pke_num_fields())()
    end = ctypes.c_longlong()
    rc = L.pke_score_log(
        robot.encode(),
        t,
        int(cmd_tick),
        len(gt),
        col([m.tick for m in gt], np.int64),
        col([m.base_pos for m in gt], np.float64, 3),
        col([m.base_quat for m in gt], np.float64, 4),
        col([m.foot_pos for m in gt], np.float64, 3 * NUM_LEGS),
        col([m.nonfoot_contact for m in gt], np.int32),
        len(js),
        col([m.id for m in js], np.int64),
        col([m.result for m in js], np.int32),
        col([m.reason for m in js], np.int32),
        col([m.scale for m in js], np.float32),
        col([m.tick_stand for m in js], np.int64),
        out,
        ctypes.byref(end),
    )
    if rc == -2:
        raise RuntimeError("log has no ground truth at the command tick %d" % cmd_tick)
    if rc != 0:
        raise RuntimeError("pke_score_log failed (%d)" % rc)
    names = [L.pke_field_name(i).decode() for i in range(L.pke_num_fields())]
    row = dict(zip(names, out))
    s = {k: float(row[k]) for k in _SUMMARY_KEYS}
    s["tick_end"] = float(end.value)
    return s


def limit_ratios(logd: dict, rb, end: int | None = None) -> dict:
    """max |tau|/tau_max, max |dq|/dq_max and the smallest joint-limit margin [rad] over the
    ticks the env books (command tick .. end - 1; torques of those steps arrive as tau_est one
    tick later): pke_env's max_torque_ratio, max_speed_ratio, joint_limit_margin, computed by
    the same C code (pke_limit_ratios_log).  rb: the robot name (or its robot_params dict)."""
    L = _score_lib()
    robot = rb if isinstance(rb, str) else rb["name"]
    end = end if end is not None else 1 << 62
    st = logd["low_state"]
    a = [_arr([m.tick for m in st], np.int64)] + [
        _arr([getattr(m, f) for m in st], np.float32, NUM_JOINTS) for f in ("q", "dq", "tau_est")
    ]
    out = (ctypes.c_double * 3)()
    if L.pke_limit_ratios_log(robot.encode(), SETTLE_TICKS, int(end), len(st), *[p for _, p in a], out):
        raise RuntimeError("pke_limit_ratios_log failed")
    return {
        "max_torque_ratio": float(out[0]),
        "max_speed_ratio": float(out[1]),
        "joint_limit_margin": float(out[2]),
    }


def phase_timeline(logd: dict) -> list[tuple[int, str]]:
    """(tick, phase) at every phase change seen in jump_status."""
    out, last = [], None
    for m in logd["jump_status"]:
        if m.phase != last:
            out.append((m.tick, PHASES[m.phase] if 0 <= m.phase < len(PHASES) else str(m.phase)))
            last = m.phase
    return out


def run_jump_lcm(
    robot, target, action=None, policy=None, duration=3.0, log=None, netns=None, max_shorten=0.0, pil=None
):
    """One HIL jump (pil: a PilConfig, the image in QEMU flies it). Returns (summary dict,
    log path, log dict, fw stdout)."""
    why = no_scene(robot, target)
    if why:
        raise ValueError(why)
    if netns is None:
        netns = have_netns()
    own = log is None
    if own:
        fd, log = tempfile.mkstemp(prefix="pronk_hil_", suffix=".lcmlog")
        os.close(fd)
    extra = ["--max-shorten", repr(float(max_shorten))] if max_shorten else []
    rc, out, err = run_processes(
        robot,
        target,
        action,
        policy,
        duration,
        log,
        netns=netns,
        extra_fw=extra,
        pil=pil,
        timeout=900 if pil else 300,
    )
    if rc != 0:
        raise RuntimeError("HIL run failed (rc %d):\n%s\n%s" % (rc, out, err))
    logd = read_log(log)
    summ = summarize(logd, target, robot=robot)
    return summ, log, logd, out


def main_hil_demo(argv) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m train hil-demo",
        description="HIL jump demo: pronk_sim + pronk_fw over LCM in lockstep",
    )
    ap.add_argument("--robot", default="go1")
    ap.add_argument(
        "--handset", action="store_true", help="fly the hand-tuned 0.3 m forward action instead of the policy"
    )
    ap.add_argument(
        "--target",
        default=None,
        help="dx,dy,dz,droll,dpitch,dyaw (default: 0.3 m forward for --handset, "
        "a tour of targets for the policy)",
    )
    ap.add_argument("--policy", default=None, help="compiled-in policy name (pronk_fw --policy)")
    ap.add_argument(
        "--max-shorten",
        type=float,
        default=0.0,
        metavar="F",
        help="with --target: a refused flat jump may be flown up to F (0..0.75) "
        "shorter (pronk_fw --max-shorten; default 0: as commanded or refused)",
    )
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds per jump")
    ap.add_argument("--log-dir", default=None, help="keep the event logs here")
    ap.add_argument(
        "--pil",
        action="store_true",
        help="processor in the loop: the Cortex-M image in QEMU flies the jumps "
        "(QEMU + pil_bridge instead of pronk_fw)",
    )
    ap.add_argument(
        "--pil-cpu",
        default="cm7",
        choices=sorted(QEMU_MACHINE),
        help="with --pil: build/image/pronk_fw_CPU.elf (default cm7)",
    )
    a = ap.parse_args(argv)
    if not 0.0 <= a.max_shorten <= 0.75:
        ap.error("--max-shorten must be in [0, 0.75]")
    if a.target:
        targets = [[float(v) for v in a.target.split(",")]]
        shorten = [a.max_shorten]
        if no_scene(a.robot, targets[0]):
            ap.error(no_scene(a.robot, targets[0]))
    elif a.handset:
        targets = [HANDSET_TARGET]
        shorten = [0.0]
    else:  # the tour
        targets, shorten = [list(t) for t in TOUR_TARGETS], list(TOUR_SHORTEN)
    netns = have_netns()
    print(
        "pronk %s demo: robot %s, %s, transport udpm ttl=0 %s"
        % (
            "PIL (%s image in QEMU %s)" % (a.pil_cpu, QEMU_MACHINE[a.pil_cpu]) if a.pil else "HIL",
            a.robot,
            "hand-set action" if a.handset else "policy %s" % (a.policy or "default"),
            "in a private network namespace" if netns else "on the host loopback (no netns available)",
        )
    )
    for i, (t, ms) in enumerate(zip(targets, shorten)):
        log = os.path.join(a.log_dir, "jump%02d.lcmlog" % i) if a.log_dir else None
        if a.log_dir:
            os.makedirs(a.log_dir, exist_ok=True)
        pil = None
        if a.pil:
            fd, ticks = tempfile.mkstemp(prefix="pronk_pil_", suffix=".csv")
            os.close(fd)
            pil = PilConfig(cpu=a.pil_cpu, ticks_out=ticks)
        s, path, logd, fwout = run_jump_lcm(
            a.robot,
            t,
            action=HANDSET if a.handset else None,
            policy=a.policy,
            duration=a.duration,
            log=log,
            netns=netns,
            max_shorten=ms,
            pil=pil,
        )
        if pil:
            fwout += "\n".join(pil_tick_report(pil_ticks(pil.ticks_out)))
            os.unlink(pil.ticks_out)
        st = [m for m in logd["jump_status"] if m.id == 1]
        last = st[-1] if st else None
        print(
            "\njump %d: target dx %.2f dy %.2f dz %.2f yaw %.2f%s"
            % (i, t[0], t[1], t[2], t[5], ", may be flown up to %.0f %% shorter" % (100 * ms) if ms else "")
        )
        res = RESULT_NAMES[int(s["result"])].replace("_", " ")
        if s["result"] == RESULT_REJECTED:
            print(
                "  rejected by the firmware's plan check: %s (robot keeps standing)"
                % reason_name(s["reason"])
            )
            for line in fwout.splitlines():
                if line.startswith(("pil_bridge: real-time", "pil: ")):
                    print("  " + line.strip())
            if not a.log_dir:
                os.unlink(path)
            continue
        if s.get("scale", 1.0) < 1.0:
            print(
                "  full-length plan refused; flown for %.2f x the target (the longest plan the "
                "check accepts, in steps of 0.05)" % s["scale"]
            )
        print(
            "  result %s: landed at x %.3f y %.3f z %.3f m, yaw %.1f deg; "
            "xy error %.3f m, yaw error %.1f deg"
            % (
                res,
                s["ach_x"],
                s["ach_y"],
                s["ach_z"],
                math.degrees(s["ach_yaw"]),
                s["xy_err"],
                math.degrees(s["yaw_err"]),
            )
        )
        if last is not None:
            print(
                "  ballistic prediction (CoM): x %.3f y %.3f, apex %.3f m; planned thrust %.3f s"
                % (last.landing_pos[0], last.landing_pos[1], last.apex_height, last.t_liftoff)
            )
            ph = phase_timeline(logd)
            print("  phases: " + ", ".join("%s@%.3fs" % (n, k / 1000.0) for k, n in ph))
            print(
                "  firmware compute per tick: mean %.2f us, max %.2f us; planning tick %.1f us%s"
                % (
                    last.compute_us_mean,
                    last.compute_us_max,
                    last.plan_us,
                    " (target instructions at 480 per us)" if a.pil else "",
                )
            )
            for line in fwout.splitlines():
                if line.startswith(("pronk_fw: tick compute", "pil_bridge: real-time", "pil: ")):
                    print("  " + line.strip())
        print("  log: %s" % path)
        if not a.log_dir:
            os.unlink(path)
    return 0


MHZ_TARGETS = (480, 216)  # Cortex-M7 clocks the budget is quoted at (docs/timing.md)


def pil_tick_report(rows: list[dict]) -> list[str]:
    """Per-tick instruction counts of a PIL run: median, p99, worst (tick, phase), per phase."""
    if not rows:
        return ["pil: no ticks recorded"]
    tot = sorted(r["total"] for r in rows)
    w = max(rows, key=lambda r: r["total"])
    per = {}
    for r in rows:
        ph = r["phase_in"] + (" (command)" if r["insn_command"] else "")
        per[ph] = max(per.get(ph, 0), r["total"])
    frac = ", ".join("%.1f %% of 1 ms at %d MHz" % (w["total"] / (10.0 * m), m) for m in MHZ_TARGETS)
    return [
        "pil: instructions per tick: median %d, p99 %d, worst %d at tick %d (%s%s) = %s"
        % (
            tot[len(tot) // 2],
            tot[int(0.99 * (len(tot) - 1) + 0.5)],
            w["total"],
            w["tick"],
            w["phase_in"],
            ", command tick" if w["insn_command"] else "",
            frac,
        ),
        "pil: worst tick per phase: " + ", ".join("%s %d" % kv for kv in per.items()),
    ]


def log_to_pkr(
    logd: dict,
    path: str,
    target,
    action=None,
    cmd_tick: int = SETTLE_TICKS,
    robot: str = "go1",
    source: str = "hil-sim_host",
    max_shorten: float = 0.0,
) -> int:
    """Write the low_state inputs the firmware saw in a HIL log as a replay recording
    (tests/timing/replay_format.md, .pkr v1, flag HIL).  Returns the number of ticks."""
    import struct

    states = sorted({m.tick: m for m in logd["low_state"]}.values(), key=lambda m: m.tick)
    act = list(action) if action is not None else [0.0] * ACTION_DIM
    hdr = struct.pack("<8sIIIIIf", b"PKRPLAY1", 1, 160, 208, len(states), 2, float(max_shorten))
    hdr += struct.pack("<qq", int(cmd_tick), 1)
    hdr += struct.pack("<6f", *[float(v) for v in target])
    hdr += struct.pack("<I", 1 if action is not None else 0)
    hdr += struct.pack("<13f", *[float(v) for v in act])
    hdr += struct.pack("<16s16s", robot.encode(), source.encode())
    assert len(hdr) == 160
    with open(path, "wb") as f:
        f.write(hdr)
        for m in states:
            f.write(
                struct.pack(
                    "<q12f12f12f4f4f3f3f",
                    m.tick,
                    *m.q,
                    *m.dq,
                    *m.tau_est,
                    *m.foot_force,
                    *m.quat,
                    *m.gyro,
                    *m.accel,
                )
            )
    return len(states)


def main_record(argv) -> int:
    """python -m train hil-record OUT.pkr: HIL jump (default: the hand-set one) -> replay recording."""
    ap = argparse.ArgumentParser(
        prog="python -m train hil-record", description="record the firmware inputs of a HIL jump (.pkr)"
    )
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=2.6)
    ap.add_argument(
        "--target",
        default=None,
        help="dx,dy,dz,droll,dpitch,dyaw planned by the compiled-in policy "
        "(default: the hand-set 0.3 m action)",
    )
    ap.add_argument(
        "--max-shorten",
        type=float,
        default=0.0,
        metavar="F",
        help="with --target: pk_jump_cmd_t.max_shorten (stored in the header)",
    )
    a = ap.parse_args(argv)
    target = [float(v) for v in a.target.split(",")] if a.target else HANDSET_TARGET
    action = None if a.target else HANDSET
    if no_scene("go1", target):
        ap.error(no_scene("go1", target))
    s, log, logd, _ = run_jump_lcm(
        "go1", target, action=action, duration=a.duration, max_shorten=a.max_shorten
    )
    os.unlink(log)
    n = log_to_pkr(logd, a.out, target, action, max_shorten=a.max_shorten)
    print(
        "wrote %s: %d ticks, jump result %d, landed x %.3f"
        % (a.out, n, s["result"], s.get("ach_x", float("nan")))
    )
    return 0
