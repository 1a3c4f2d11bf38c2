"""Rendered jumps (`python -m train render`): MP4 and animated GIF of one or more jumps.

Sources: a HIL event log (`--log FILE.lcmlog`, from `train hil-demo --log-dir`: base pose and
CoM from ground_truth_t, joint angles from low_state_t, phase and plan from jump_status_t),
an in-process episode (`--target`, libpronk_env's pke_run_traj rows), or the demo tour
(`--tour`: the hil-demo targets flown over LCM, one fresh pronk_sim + pronk_fw pair each).

Each jump becomes a frame script (the record format is documented in
sim_host/render/pronk_render.c); build/bin/pronk_render draws it offscreen with MuJoCo 2.2 in
the scene the sim core builds for the target (the platform box of a step jump included) and
writes raw RGB frames, which ffmpeg encodes.  Drawn: a 10 cm ground grid (bold every 50 cm),
the target (green disc, its heading as a green line), the firmware's plan from jump_status
(orange: lift-off point, ballistic CoM path, predicted CoM landing point, HIL logs only), the
CoM trace (blue), the touchdown point (blue disc) and the final base position (red disc);
top left tick, time and phase, top right the jump and its result.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from ..protocol import REPO_ROOT, RESULT_NAMES, RESULT_REJECTED, SETTLE_TICKS, reason_name
from ..robots import NUM_JOINTS

RENDER_BIN = os.path.join(REPO_ROOT, "build", "bin", "pronk_render")
G = 9.81  # [m/s^2] = PK_G (pk_types.h); ballistic preview only
FPS = 30  # video frame rate [1/s]
SLOWMO = 2.0  # video seconds per simulated second
PRE_S, POST_S = 0.25, 0.35  # shown before the command and after the robot stands again [s]
REJECTED_S = 1.2  # a refused jump: this long of the robot standing [s]
CAM_TAU_S = 0.25  # chase camera: look-at low-pass time constant [s]


@dataclasses.dataclass
class Jump:
    """One jump as per-tick arrays (world frame) plus what is drawn over it."""

    robot: str
    target: np.ndarray  # (6,)
    tick: np.ndarray  # (n,)
    pos: np.ndarray  # (n, 3) base origin
    quat: np.ndarray  # (n, 4) w x y z
    q: np.ndarray  # (n, NUM_JOINTS)
    phase: list  # (n,) phase names
    com: np.ndarray | None = None  # (n, 3)
    plan: dict | None = None  # last jump_status of the command (liftoff/landing, ticks)
    result: str = ""
    tick_touchdown: int = -1
    tick_stand: int = -1
    title: str = ""
    refused: bool = False  # the firmware refused the plan: the robot kept standing


def phase_names():
    from ..contracts import enum_names

    return list(enum_names("phase"))


def _rotz(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _yaw(qt):
    w, x, y, z = qt
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _result_text(summ: dict) -> str:
    res = int(summ["result"])
    if res == RESULT_REJECTED:
        return "refused: %s (keeps standing)" % reason_name(summ["reason"])
    txt = "%s: xy error %.1f cm, yaw error %.1f deg" % (
        RESULT_NAMES.get(res, str(res)).replace("_", " "),
        100 * summ["xy_err"],
        math.degrees(summ["yaw_err"]),
    )
    if summ.get("scale", 1.0) < 1.0:
        txt += " (flown %.2f x)" % summ["scale"]
    return txt


def jump_from_log(path: str, target, robot: str = "go1", summ: dict | None = None) -> Jump:
    """A HIL event log (hil.read_log) as a Jump; the target gives the scene and the markers."""
    from ..harness import hil

    logd = hil.read_log(path)
    gt = {m.tick: m for m in logd["ground_truth"]}
    st = {m.tick: m for m in logd["low_state"]}
    ticks = sorted(set(gt) & set(st))
    names = phase_names()
    js = sorted(logd["jump_status"], key=lambda m: m.tick)
    phase, i, cur = [], 0, 0
    for k in ticks:
        while i < len(js) and js[i].tick <= k:
            cur = js[i].phase
            i += 1
        phase.append(names[cur] if 0 <= cur < len(names) else str(cur))
    mine = [m for m in js if m.id == 1]
    last = mine[-1] if mine else None
    summ = summ or hil.summarize(logd, target, robot=robot)
    j = Jump(
        robot,
        np.asarray(target, float),
        np.array(ticks),
        np.array([gt[k].base_pos for k in ticks]),
        np.array([gt[k].base_quat for k in ticks]),
        np.array([st[k].q for k in ticks], float),
        phase,
        com=np.array([gt[k].com_pos for k in ticks]),
        result=_result_text(summ),
        refused=int(summ["result"]) == RESULT_REJECTED,
    )
    if last is not None and int(summ["result"]) != RESULT_REJECTED:
        j.plan = {
            "liftoff_pos": list(last.liftoff_pos),
            "liftoff_vel": list(last.liftoff_vel),
            "landing_pos": list(last.landing_pos),
            "apex": last.apex_height,
        }
        j.tick_touchdown, j.tick_stand = int(last.tick_touchdown), int(last.tick_stand)
    return j


def jump_from_env(target, robot: str = "go1", max_shorten: float = 0.0) -> Jump:
    """An in-process episode of the compiled-in policy (pke_run_traj) as a Jump."""
    from ..harness.envlib import create
    from ..learn.targets import euler_zyx_to_quat

    env = create(robot, 1)
    cols, _ = env.run_traj(target, mode=2, max_shorten=max_shorten)
    summ = {k: v[0] for k, v in env.run([target], None, 2, 5.0, 2000, max_shorten=max_shorten).items()}
    env.close()
    names = phase_names()
    ph = [names[int(p)] for p in cols["phase"]]
    j = Jump(
        robot,
        np.asarray(target, float),
        cols["tick"].astype(int),
        np.stack([cols["x"], cols["y"], cols["z"]], 1),
        euler_zyx_to_quat(cols["roll"], cols["pitch"], cols["yaw"]),
        np.stack([cols["q%d" % i] for i in range(NUM_JOINTS)], 1),
        ph,
        result=_result_text(summ),
        refused=int(summ["result"]) == RESULT_REJECTED,
    )
    land = [i for i, p in enumerate(ph) if p == "landing"]
    if land:
        j.tick_touchdown = int(j.tick[land[0]])
        after = [i for i in range(land[-1], len(ph)) if ph[i] == "stand"]
        j.tick_stand = int(j.tick[after[0]]) if after else -1
    return j


# ---------------------------------------------------------------- frame script
def _start(j: Jump):
    """Index of the command tick (the start pose the target is relative to)."""
    return int(np.searchsorted(j.tick, SETTLE_TICKS))


def _markers(j: Jump, support_z: float) -> list[str]:
    i0 = _start(j)
    p0, yaw0 = j.pos[i0], _yaw(j.quat[i0])
    R = _rotz(yaw0)
    t = j.target
    tg = p0 + R @ np.array([t[0], t[1], 0.0])
    tz = support_z + t[2]
    out = ["geom 0 cylinder 0.07 0.002 0 %.4f %.4f %.4f 0.1 0.75 0.2 0.8" % (tg[0], tg[1], tz + 0.002)]
    hd = R @ np.array([math.cos(t[5]), math.sin(t[5]), 0.0]) * 0.15
    out.append(
        "line 0 4 %.4f %.4f %.4f %.4f %.4f %.4f 0.1 0.6 0.1 1"
        % (tg[0], tg[1], tz + 0.005, tg[0] + hd[0], tg[1] + hd[1], tz + 0.005)
    )
    k_cmd = SETTLE_TICKS
    if j.plan:  # stance frame: heading yaw0, origin on the support below the CoM
        c0 = j.com[i0] if j.com is not None else p0
        org = np.array([c0[0], c0[1], support_z])
        lo = org + R @ np.array(j.plan["liftoff_pos"])
        v = R @ np.array(j.plan["liftoff_vel"])
        land = org + R @ np.array(j.plan["landing_pos"])
        out.append("geom %d sphere 0.02 0.02 0.02 %.4f %.4f %.4f 1 0.55 0 1" % (k_cmd, *lo))
        out.append("geom %d sphere 0.025 0.025 0.025 %.4f %.4f %.4f 1 0.55 0 1" % (k_cmd, *land))
        out.append(
            "geom %d cylinder 0.04 0.002 0 %.4f %.4f %.4f 1 0.55 0 0.7"
            % (k_cmd, land[0], land[1], tz + 0.004)
        )
        # ballistic CoM path from lift-off until it comes down to the predicted landing height
        disc = v[2] ** 2 + 2 * G * (lo[2] - land[2])
        t_end = (v[2] + math.sqrt(max(disc, 0.0))) / G
        ts = np.linspace(0, t_end, 24)
        pts = [lo + v * s + np.array([0, 0, -0.5 * G * s * s]) for s in ts]
        for a, b in zip(pts[:-1:2], pts[1::2]):  # dashed
            out.append("line %d 3 %.4f %.4f %.4f %.4f %.4f %.4f 1 0.55 0 1" % (k_cmd, *a, *b))
    if j.com is not None:  # CoM trace, drawn as the jump goes
        step = 10
        for i in range(i0, len(j.tick) - step, step):
            out.append(
                "line %d 2 %.4f %.4f %.4f %.4f %.4f %.4f 0.15 0.35 0.9 1"
                % (j.tick[i + step], *j.com[i], *j.com[i + step])
            )
    if j.tick_touchdown >= 0:
        k = int(np.searchsorted(j.tick, j.tick_touchdown))
        c = (j.com if j.com is not None else j.pos)[min(k, len(j.tick) - 1)]
        out.append(
            "geom %d cylinder 0.035 0.002 0 %.4f %.4f %.4f 0.15 0.35 0.9 0.9"
            % (j.tick_touchdown, c[0], c[1], tz + 0.006)
        )
    if j.tick_stand >= 0:
        pe = j.pos[-1]
        out.append(
            "geom %d cylinder 0.03 0.002 0 %.4f %.4f %.4f 0.85 0.1 0.1 1"
            % (j.tick_stand, pe[0], pe[1], tz + 0.008)
        )
    return out


def _window(j: Jump) -> tuple[int, int]:
    """Tick range shown: a little before the command until a little after standing again."""
    k0 = SETTLE_TICKS - int(PRE_S * 1000)
    if j.tick_stand >= 0:
        k1 = j.tick_stand + int(POST_S * 1000)
    elif j.refused:
        k1 = SETTLE_TICKS + int(REJECTED_S * 1000)
    else:
        k1 = int(j.tick[-1])
    return max(k0, int(j.tick[0])), min(k1, int(j.tick[-1]))


def script(j: Jump, scene: list[float], size=(640, 360), fps: int = FPS, slowmo: float = SLOWMO) -> str:
    """The frame script of one jump for pronk_render."""
    kind, h = int(scene[0]), float(scene[1])
    support_z = h if kind == 1 else 0.0
    lines = [
        "robot %s" % j.robot,
        _scene_record(scene),
        "size %d %d" % size,
        "title %s" % j.title.replace("\n", "|"),
    ]
    i0 = _start(j)
    p0, yaw0 = j.pos[i0], _yaw(j.quat[i0])
    tg = p0 + _rotz(yaw0) @ np.array([j.target[0], j.target[1], 0.0])
    lo, hi = np.minimum(p0, tg)[:2] - 1.0, np.maximum(p0, tg)[:2] + 1.0
    lines.append("grid %.1f %.1f %.1f %.1f 0.1" % (lo[0], hi[0], lo[1], hi[1]))
    lines += _markers(j, support_z)
    k0, k1 = _window(j)
    dt_ms = 1000.0 / (fps * slowmo)
    look = None
    alpha = 1.0 - math.exp(-dt_ms / 1000.0 / CAM_TAU_S)
    big = j.robot == "aliengo"
    az = math.degrees(yaw0) + 60.0
    lz = support_z + 0.5 * j.target[2] + (0.3 if big else 0.22)
    for k in np.arange(k0, k1 + 1e-9, dt_ms):
        i = min(int(np.searchsorted(j.tick, round(k))), len(j.tick) - 1)
        c = (j.com if j.com is not None else j.pos)[i]
        cur = np.array([c[0], c[1], lz])
        look = cur if look is None else look + alpha * (cur - look)
        txt = "tick %d  t %.3f s|phase %s" % (j.tick[i], j.tick[i] / 1000.0, j.phase[i])
        done = j.tick_stand >= 0 and j.tick[i] >= j.tick_stand
        if done or (j.refused and j.tick[i] >= SETTLE_TICKS):
            txt += "|" + j.result
        lines.append(
            "frame %d %.4f %.4f %.4f %.2f -14 %.2f %s %s %s"
            % (
                j.tick[i],
                look[0],
                look[1],
                look[2],
                az,
                2.2 if big else 1.7,
                " ".join("%.5f" % v for v in j.pos[i]),
                " ".join("%.6f" % v for v in j.quat[i]),
                " ".join("%.5f" % v for v in j.q[i]) + " " + txt,
            )
        )
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- rendering
def render_raw(scr: str) -> bytes:
    """Raw RGB24 frames of one script (pronk_render)."""
    if not os.path.exists(RENDER_BIN):
        raise SystemExit("error: %s missing: run make" % RENDER_BIN)
    r = subprocess.run(
        [RENDER_BIN, "--model-dir", os.path.join(REPO_ROOT, "sim_host", "models")],
        input=scr.encode(),
        capture_output=True,
    )
    if r.returncode != 0:
        raise RuntimeError("pronk_render failed: %s" % r.stderr.decode())
    return r.stdout


def encode(raw: bytes, size, out: str, fps: int = FPS, gif_width: int = 400, gif_fps: int = 12):
    """ffmpeg: raw RGB24 -> MP4 (H.264) or GIF (two-pass palette)."""
    if not shutil.which("ffmpeg"):
        raise SystemExit("error: ffmpeg missing (make deps)")
    inp = [
        "ffmpeg",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgb24",
        "-s",
        "%dx%d" % size,
        "-r",
        str(fps),
        "-i",
        "-",
    ]
    if out.endswith(".gif"):
        vf = (
            "fps=%d,scale=%d:-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=48:stats_mode=full[p];"
            "[b][p]paletteuse=dither=none:diff_mode=rectangle" % (gif_fps, gif_width)
        )
        cmd = inp + ["-vf", vf, out]
    else:
        cmd = inp + ["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "23", "-movflags", "+faststart", out]
    subprocess.run(cmd, input=raw, check=True)


def write_pngs(raw: bytes, size, idx, prefix: str) -> list[str]:
    """A few frames as PNG files (matplotlib), for looking at them."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    w, h = size
    n = len(raw) // (3 * w * h)
    frames = np.frombuffer(raw, np.uint8).reshape(n, h, w, 3)
    out = []
    for i in idx:
        if 0 <= i < n:
            f = "%s_%04d.png" % (prefix, i)
            mpimg.imsave(f, frames[i])
            out.append(f)
    return out


def _scene_record(scene) -> str:
    kind = int(scene[0])
    if kind == 0:  # flat: no box (pks_create still wants a positive size)
        scene = [0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]
    return "scene %d %r %r %r %r %r %r" % tuple([kind] + [float(v) for v in scene[1:7]])


def save_scene_xml(robot: str, target, out: str) -> int:
    """The scene MJCF the sim core compiles for a target (pronk_render --save-xml)."""
    from ..harness import hil

    sc, ok = hil.scene_numbers(robot, target)
    if not ok:
        raise SystemExit("error: " + hil.no_scene(robot, target))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    r = subprocess.run(
        [
            RENDER_BIN,
            "--model-dir",
            os.path.join(REPO_ROOT, "sim_host", "models"),
            "--save-xml",
            os.path.abspath(out),
        ],
        input=("robot %s\n%s\n" % (robot, _scene_record(sc))).encode(),
        capture_output=True,
    )
    if r.returncode != 0:
        raise SystemExit("error: pronk_render --save-xml failed: %s" % r.stderr.decode())
    print(
        "[render] wrote %s (%s, %s)" % (out, robot, "flat" if int(sc[0]) == 0 else "step box %.2f m" % sc[1])
    )
    return 0


def tour_jumps(robot: str, log_dir: str) -> list[Jump]:
    """The hil-demo tour flown over LCM, logs kept in log_dir."""
    from ..harness import hil

    out = []
    for n, (t, ms) in enumerate(zip(hil.TOUR_TARGETS, hil.TOUR_SHORTEN)):
        log = os.path.join(log_dir, "jump%02d.lcmlog" % n)
        summ, _, _, _ = hil.run_jump_lcm(robot, t, log=log, max_shorten=ms)
        j = jump_from_log(log, t, robot, summ)
        out.append(j)
    return out


def _title(j: Jump, n: int, total: int, src: str) -> str:
    t = j.target
    return "%s jump %d/%d (%s)|target dx %.2f dy %.2f dz %.2f m, yaw %.0f deg" % (
        "Go1" if j.robot == "go1" else "Aliengo",
        n + 1,
        total,
        src,
        t[0],
        t[1],
        t[2],
        math.degrees(t[5]),
    )


def main_render(argv=None) -> int:
    from ..harness import hil

    p = argparse.ArgumentParser(prog="python -m train render", description=__doc__.split("\n")[0])
    p.add_argument("--robot", default="go1", choices=("go1", "aliengo"))
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "--scene-xml",
        metavar="OUT.xml",
        help="write the MJCF of the scene the sim core builds for --target (robot, "
        "ground, step box) and exit: for MuJoCo's viewer (make viewer)",
    )
    src.add_argument("--log", action="append", help="HIL event log (repeat for several jumps)")
    src.add_argument("--tour", action="store_true", help="fly the hil-demo tour over LCM and render it")
    src.add_argument("--inproc", action="store_true", help="in-process episode(s) of --target")
    p.add_argument(
        "--target",
        action="append",
        default=None,
        help="dx,dy,dz,droll,dpitch,dyaw (one per --log, or the in-process jumps)",
    )
    p.add_argument("--max-shorten", type=float, default=0.0)
    p.add_argument(
        "--out",
        action="append",
        default=None,
        help="output .mp4 or .gif (repeatable; default runs/render/jumps.mp4)",
    )
    p.add_argument("--size", default="640x360")
    p.add_argument("--slowmo", type=float, default=SLOWMO, help="video seconds per simulated second")
    p.add_argument("--gif-width", type=int, default=400)
    p.add_argument("--gif-fps", type=int, default=12)
    p.add_argument("--png", default=None, metavar="PREFIX", help="also write every 20th frame as PNG")
    p.add_argument("--log-dir", default=None, help="--tour: keep the logs here")
    a = p.parse_args(argv)
    size = tuple(int(v) for v in a.size.split("x"))
    targets = [[float(v) for v in s.split(",")] for s in (a.target or [])]
    if a.scene_xml:
        return save_scene_xml(a.robot, targets[0] if targets else [0.0] * 6, a.scene_xml)
    if a.tour:
        tmp = a.log_dir or tempfile.mkdtemp(prefix="pronk_render_")
        os.makedirs(tmp, exist_ok=True)
        jumps, label = tour_jumps(a.robot, tmp), "HIL over LCM"
    elif a.log:
        if len(targets) != len(a.log):
            p.error("give one --target per --log (the log holds no target; it sets scene and markers)")
        jumps, label = [jump_from_log(f, t, a.robot) for f, t in zip(a.log, targets)], "HIL log"
    else:
        if not targets:
            p.error("--inproc needs --target")
        jumps, label = [jump_from_env(t, a.robot, a.max_shorten) for t in targets], "in-process"
    raw = bytearray()
    for n, j in enumerate(jumps):
        j.title = _title(j, n, len(jumps), label)
        sc, _ = hil.scene_numbers(a.robot, j.target)
        raw += render_raw(script(j, sc, size, slowmo=a.slowmo))
        print("[render] jump %d/%d: %s" % (n + 1, len(jumps), j.result), file=sys.stderr)
    outs = a.out or [os.path.join("runs", "render", "jumps.mp4")]
    for o in outs:
        os.makedirs(os.path.dirname(os.path.abspath(o)), exist_ok=True)
        encode(bytes(raw), size, o, gif_width=a.gif_width, gif_fps=a.gif_fps)
        print(
            "[render] wrote %s (%.1f MB, %d frames, %.1f s)"
            % (
                o,
                os.path.getsize(o) / 1e6,
                len(raw) // (3 * size[0] * size[1]),
                len(raw) / (3 * size[0] * size[1]) / FPS,
            )
        )
    if a.png:
        n = len(raw) // (3 * size[0] * size[1])
        for f in write_pngs(bytes(raw), size, range(0, n, 20), a.png):
            print("[render] wrote %s" % f)
    return 0
