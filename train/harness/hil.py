"""Hardware-in-the-loop runs: pronk_sim (MuJoCo Go1 host) + pronk_fw (firmware) over LCM.

One jump = one pair of fresh processes in lockstep, inside a private network namespace when
this machine lets us make one (``unshare --net``; udpm with ttl=0 on its own loopback), so
no LCM traffic leaves the machine.  The jump is queued in the firmware with ``--at-tick``
(the same tick the in-process environment commands at), the host writes an LCM event log
with sim-time stamps, and this module reads the log back into the same summary fields as
libpronk_env (train/env/pke_env.c), so the two transports can be compared value by value.

    summ, log = run_jump_lcm("go1", target, action=None)     # compiled-in policy
    summ, log = run_jump_lcm("go1", target, action=HANDSET)   # 13 physical values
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

from ..protocol import AFTER_STAND_TICKS, REPO_ROOT, SETTLE_TICKS, channels, reason_name
from ..robots import HANDSET, HANDSET_TARGET  # the hand-set jump is defined once

BIN = os.path.join(REPO_ROOT, "build", "bin")
GEN_PY = os.path.join(REPO_ROOT, "build", "gen", "py")
LIB = os.path.join(REPO_ROOT, "build", "lib", "libpronk_env.so")
URL = "udpm://239.255.76.67:7667?ttl=0"


PHASES = ["stand", "thrust", "flight_retract", "flight_extend", "landing", "damping", "check"]


def scene_flags(robot: str, target) -> tuple[list[str], bool]:
    """pronk_sim scene flags for a target, from the same scene builder the env uses."""
    L = ctypes.CDLL(LIB)
    out = (ctypes.c_double * 8)()
    t = (ctypes.c_float * 6)(*[float(v) for v in target])
    ok = bool(L.pke_scene(robot.encode(), t, out))
    scene = int(out[0])
    if scene == 0:
        return ["--scene", "flat"], ok
    name = "start-platform" if scene == 1 else "land-platform"
    return ["--scene", name, "--platform-h", repr(out[1]), "--platform-x", repr(out[2]),
            "--platform-y", repr(out[3]), "--platform-yaw", repr(out[4]),
            "--platform-sx", repr(out[5]), "--platform-sy", repr(out[6])], ok


def no_scene(robot: str, target) -> str | None:
    """Why a step target cannot be flown on static terrain (the scene builder's predicate,
    as the env applies it), or None when it can."""
    if scene_flags(robot, target)[1]:
        return None
    return ("target %s: no static scene realises this step (the landing footprint overlaps the "
            "start footprint; docs/training.md)" % ",".join("%g" % v for v in target))


def have_netns() -> bool:
    """True when `unshare --net` works here (root or user namespaces)."""
    if not shutil.which("unshare"):
        return False
    r = subprocess.run(["unshare", "--net", "true"], capture_output=True)
    return r.returncode == 0


def run_processes(robot, target, action, policy, duration, log, netns=True, extra_fw=(),
                  timeout=300):
    """Start pronk_fw and pronk_sim (lockstep) and wait for both. Returns (rc, stdout, stderr)."""
    flags, _ = scene_flags(robot, target)
    sim = [os.path.join(BIN, "pronk_sim"), "--robot", robot, "--mode", "lockstep",
           "--duration", repr(duration), "--log", log, "--lcm-url", URL, "--quiet",
           "--settle-ticks", "0"] + flags
    fw = [os.path.join(BIN, "pronk_fw"), "--robot", robot, "--lcm-url", URL,
          "--jump", ",".join(repr(float(v)) for v in target), "--at-tick", str(SETTLE_TICKS),
          "--watchdog-ms", "5000", "--idle-exit-s", "1"] + list(extra_fw)
    if action is not None:
        fw += ["--action", ",".join(repr(float(v)) for v in action)]
    if policy:
        fw += ["--policy", policy]

    def q(argv):
        return " ".join("'%s'" % a for a in argv)
    script = "%s & FW=$!; %s; RC=$?; wait $FW; exit $RC" % (q(fw), q(sim))
    if netns:
        script = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && " + script
        cmd = ["unshare", "--net", "bash", "-c", script]
    else:
        cmd = ["bash", "-c", script]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def read_log(path: str) -> dict:
    """Decode an event log into per-channel lists of (tick, message)."""
    sys.path.insert(0, GEN_PY)
    import lcm  # noqa: E402
    from pronk import ground_truth_t, jump_status_t, low_cmd_t, low_state_t  # noqa: E402
    ch = channels()
    types = {ch["low_state"]: low_state_t, ch["low_cmd"]: low_cmd_t,
             ch["ground_truth"]: ground_truth_t, ch["jump_status"]: jump_status_t}
    out = {k: [] for k in ("low_state", "low_cmd", "ground_truth", "jump_status")}
    names = {v: k for k, v in ch.items()}
    for ev in lcm.EventLog(path, "r"):
        t = types.get(ev.channel)
        if t is None:
            continue
        m = t.decode(ev.data)
        out[names[ev.channel]].append(m)
    return out


def _rpy(q):
    w, x, y, z = q
    r = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    s = max(-1.0, min(1.0, 2 * (w * y - z * x)))
    return r, math.asin(s), math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _rot(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def summarize(logd: dict, target, robot_limits=None) -> dict:
    """Episode summary from a log, with the env's field names and conventions."""
    gt = {m.tick: m for m in logd["ground_truth"]}
    st = {m.tick: m for m in logd["low_state"]}
    status = logd["jump_status"]
    s = {k: 0.0 for k in ("ach_x", "ach_y", "ach_z", "ach_roll", "ach_pitch", "ach_yaw", "xy_err",
                          "pos_err", "yaw_err", "orient_err", "nonfoot", "fall", "reason")}
    s["result"] = 3.0
    acc = [m for m in status if m.id == 1 and m.result in (1, 2)]
    s["scale"] = float(acc[-1].scale) if acc else 1.0
    if acc and acc[-1].result == 2:
        s.update(result=1.0, reason=float(acc[-1].reason), tick_end=float(SETTLE_TICKS))
        return s
    g0 = gt.get(SETTLE_TICKS)
    if g0 is None:
        raise RuntimeError("log has no ground truth at the command tick %d" % SETTLE_TICKS)
    r0 = _rpy(g0.base_quat)
    stand = [m.tick_stand for m in status if m.result == 4 and m.tick_stand >= 0]
    end = stand[0] + AFTER_STAND_TICKS + 1 if stand else max(gt)
    for k in sorted(gt):
        if k < SETTLE_TICKS:
            continue
        m = gt[k]
        r = _rpy(m.base_quat)
        if m.nonfoot_contact and k > SETTLE_TICKS:
            s["nonfoot"] = 1.0
        if abs(r[0]) > 1.0 or abs(r[1]) > 1.0:
            s["fall"] = 1.0
        if (s["nonfoot"] or s["fall"]) and k < end:
            end = k
            break
    g = gt[min(end, max(gt))]
    c, sn = math.cos(-r0[2]), math.sin(-r0[2])
    bx, by = g.base_pos[0] - g0.base_pos[0], g.base_pos[1] - g0.base_pos[1]
    fz0 = np.mean(np.reshape(g0.foot_pos, (4, 3))[:, 2])
    fz = np.mean(np.reshape(g.foot_pos, (4, 3))[:, 2])
    r = _rpy(g.base_quat)
    ach = [c * bx - sn * by, sn * bx + c * by, fz - fz0, r[0], r[1], _wrap(r[2] - r0[2])]
    t = [float(v) for v in target]
    ex, ey, ez = ach[0] - t[0], ach[1] - t[1], ach[2] - t[2]
    Ra, Rt = _rot(*ach[3:]), _rot(*t[3:])
    ang = math.acos(max(-1.0, min(1.0, 0.5 * (np.trace(Rt.T @ Ra) - 1))))
    s.update(ach_x=ach[0], ach_y=ach[1], ach_z=ach[2], ach_roll=ach[3], ach_pitch=ach[4],
             ach_yaw=ach[5], xy_err=math.hypot(ex, ey), pos_err=math.sqrt(ex * ex + ey * ey + ez * ez),
             yaw_err=abs(_wrap(ach[5] - t[5])), orient_err=ang)
    if s["nonfoot"] or s["fall"]:
        s["result"] = 2.0
    elif stand:
        s["result"] = 0.0
    s["tick_end"] = float(end)
    return s


def limit_ratios(logd: dict, rb, end: int | None = None) -> dict:
    """max |tau|/tau_max, max |dq|/dq_max and the smallest joint-limit margin [rad] over the
    ticks the env books (command tick .. end - 1; torques of those steps arrive as tau_est one
    tick later): pke_env's max_torque_ratio, max_speed_ratio, joint_limit_margin."""
    tmax = np.tile(rb["tau_max"], 4)          # rb: parse_robot_c() of firmware/core/robots/<r>.c
    vmax = np.tile(rb["dq_max"], 4)
    qlo, qhi = np.tile(rb["q_min"], 4), np.tile(rb["q_max"], 4)
    end = end if end is not None else 1 << 62
    st = [m for m in logd["low_state"] if SETTLE_TICKS <= m.tick <= end]
    if not st:
        return {"max_torque_ratio": 0.0, "max_speed_ratio": 0.0, "joint_limit_margin": 0.0}
    tau = np.array([m.tau_est for m in st[1:]] or [[0.0] * 12])
    dq = np.array([m.dq for m in st[:-1]] or [st[0].dq])
    q = np.array([m.q for m in st[:-1]] or [st[0].q])
    return {"max_torque_ratio": float(np.max(np.abs(tau) / tmax)),
            "max_speed_ratio": float(np.max(np.abs(dq) / vmax)),
            "joint_limit_margin": float(np.min(np.minimum(q - qlo, qhi - q)))}


def phase_timeline(logd: dict) -> list[tuple[int, str]]:
    """(tick, phase) at every phase change seen in jump_status."""
    out, last = [], None
    for m in logd["jump_status"]:
        if m.phase != last:
            out.append((m.tick, PHASES[m.phase] if 0 <= m.phase < len(PHASES) else str(m.phase)))
            last = m.phase
    return out


def run_jump_lcm(robot, target, action=None, policy=None, duration=3.0, log=None, netns=None,
                 max_shorten=0.0):
    """One HIL jump. Returns (summary dict, log path, log dict, fw stdout)."""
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
    rc, out, err = run_processes(robot, target, action, policy, duration, log, netns=netns,
                                 extra_fw=extra)
    if rc != 0:
        raise RuntimeError("HIL run failed (rc %d):\n%s\n%s" % (rc, out, err))
    logd = read_log(log)
    summ = summarize(logd, target)
    return summ, log, logd, out


def main_hil_demo(argv) -> int:
    ap = argparse.ArgumentParser(prog="python -m train hil-demo",
                                 description="HIL jump demo: pronk_sim + pronk_fw over LCM in lockstep")
    ap.add_argument("--robot", default="go1")
    ap.add_argument("--handset", action="store_true",
                    help="fly the hand-tuned 0.3 m forward action instead of the policy")
    ap.add_argument("--target", default=None,
                    help="dx,dy,dz,droll,dpitch,dyaw (default: 0.3 m forward for --handset, "
                         "a tour of targets for the policy)")
    ap.add_argument("--policy", default=None, help="compiled-in policy name (pronk_fw --policy)")
    ap.add_argument("--max-shorten", type=float, default=0.0, metavar="F",
                    help="with --target: a refused flat jump may be flown up to F (0..0.75) "
                         "shorter (pronk_fw --max-shorten; default 0: as commanded or refused)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds per jump")
    ap.add_argument("--log-dir", default=None, help="keep the event logs here")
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
    else:   # the tour; the 0.8 m jump may be flown up to 30 % shorter (refused at full length)
        targets = [[0.3, 0, 0, 0, 0, 0], [0.5, 0.2, 0, 0, 0, 0], [-0.3, 0.0, 0, 0, 0, 0],
                   [0.0, 0.3, 0, 0, 0, 0], [0, 0, 0, 0, 0, 1.0], [0.8, 0.0, 0, 0, 0, 0],
                   [0.6, 0.0, 0.2, 0, 0, 0]]
        shorten = [0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0]
    netns = have_netns()
    print("pronk HIL demo: robot %s, %s, transport udpm ttl=0 %s" % (
        a.robot, "hand-set action" if a.handset else "policy %s" % (a.policy or "default"),
        "in a private network namespace" if netns else "on the host loopback (no netns available)"))
    for i, (t, ms) in enumerate(zip(targets, shorten)):
        log = os.path.join(a.log_dir, "jump%02d.lcmlog" % i) if a.log_dir else None
        if a.log_dir:
            os.makedirs(a.log_dir, exist_ok=True)
        s, path, logd, fwout = run_jump_lcm(a.robot, t, action=HANDSET if a.handset else None,
                                            policy=a.policy, duration=a.duration, log=log, netns=netns,
                                            max_shorten=ms)
        st = [m for m in logd["jump_status"] if m.id == 1]
        last = st[-1] if st else None
        print("\njump %d: target dx %.2f dy %.2f dz %.2f yaw %.2f%s" % (
            i, t[0], t[1], t[2], t[5], ", may be flown up to %.0f %% shorter" % (100 * ms) if ms else ""))
        res = {0: "landed", 1: "rejected", 2: "failed", 3: "not settled"}[int(s["result"])]
        if s["result"] == 1:
            print("  rejected by the firmware's plan check: %s (robot keeps standing)"
                  % reason_name(s["reason"]))
            if not a.log_dir:
                os.unlink(path)
            continue
        if s.get("scale", 1.0) < 1.0:
            print("  full-length plan refused; flown for %.2f x the target (the longest plan the "
                  "check accepts, in steps of 0.05)" % s["scale"])
        print("  result %s: landed at x %.3f y %.3f z %.3f m, yaw %.1f deg; "
              "xy error %.3f m, yaw error %.1f deg"
              % (res, s["ach_x"], s["ach_y"], s["ach_z"], math.degrees(s["ach_yaw"]), s["xy_err"],
                 math.degrees(s["yaw_err"])))
        if last is not None:
            print("  ballistic prediction (CoM): x %.3f y %.3f, apex %.3f m; planned thrust %.3f s"
                  % (last.landing_pos[0], last.landing_pos[1], last.apex_height, last.t_liftoff))
            ph = phase_timeline(logd)
            print("  phases: " + ", ".join("%s@%.3fs" % (n, k / 1000.0) for k, n in ph))
            print("  firmware compute per tick: mean %.2f us, max %.2f us; planning tick %.1f us"
                  % (last.compute_us_mean, last.compute_us_max, last.plan_us))
            for line in fwout.splitlines():
                if "median" in line:
                    print("  " + line.strip())
        print("  log: %s" % path)
        if not a.log_dir:
            os.unlink(path)
    return 0


def log_to_pkr(logd: dict, path: str, target, action=None, cmd_tick: int = SETTLE_TICKS,
               robot: str = "go1", source: str = "hil-sim_host", max_shorten: float = 0.0) -> int:
    """Write the low_state inputs the firmware saw in a HIL log as a replay recording
    (tests/timing/replay_format.md, .pkr v1, flag HIL).  Returns the number of ticks."""
    import struct
    states = sorted({m.tick: m for m in logd["low_state"]}.values(), key=lambda m: m.tick)
    act = list(action) if action is not None else [0.0] * 13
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
            f.write(struct.pack("<q12f12f12f4f4f3f3f", m.tick, *m.q, *m.dq, *m.tau_est,
                                *m.foot_force, *m.quat, *m.gyro, *m.accel))
    return len(states)


def main_record(argv) -> int:
    """python -m train hil-record OUT.pkr: HIL jump (default: the hand-set one) -> replay recording."""
    ap = argparse.ArgumentParser(prog="python -m train hil-record",
                                 description="record the firmware inputs of a HIL jump (.pkr)")
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=2.6)
    ap.add_argument("--target", default=None,
                    help="dx,dy,dz,droll,dpitch,dyaw planned by the compiled-in policy "
                         "(default: the hand-set 0.3 m action)")
    ap.add_argument("--max-shorten", type=float, default=0.0, metavar="F",
                    help="with --target: pk_jump_cmd_t.max_shorten (stored in the header)")
    a = ap.parse_args(argv)
    target = [float(v) for v in a.target.split(",")] if a.target else HANDSET_TARGET
    action = None if a.target else HANDSET
    if no_scene("go1", target):
        ap.error(no_scene("go1", target))
    s, log, logd, _ = run_jump_lcm("go1", target, action=action, duration=a.duration,
                                   max_shorten=a.max_shorten)
    os.unlink(log)
    n = log_to_pkr(logd, a.out, target, action, max_shorten=a.max_shorten)
    print("wrote %s: %d ticks, jump result %d, landed x %.3f"
          % (a.out, n, s["result"], s.get("ach_x", float("nan"))))
    return 0
