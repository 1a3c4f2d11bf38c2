"""Hostile link cases against pronk_fw over LCM (udpm ttl=0 in a private network namespace).

A scripted host (this file) feeds pronk_fw standing low_states tick by tick and waits for each
low_cmd, so every case is exact in ticks.  Cases (docs/protocol.md, "Firmware port"):
  - a forged far-future tick (tick + 100 000) is refused (no answer), counted, and the real
    ticks go on being answered; five consecutive out-of-sequence ticks re-synchronise (damping);
  - stale and repeated ticks do not refresh the real-time watchdog;
  - 200 ms without a state: --mode lockstep stays standing (also with pronk_sim stopped by
    SIGSTOP for 200 ms), --mode realtime damps (watchdog) within 20 ms + one poll and then
    publishes damping low_cmds for the tick it expects;
  - random bodies with jump_command_t's fingerprint are refused as malformed (never a status
    with their id); a second command replaces a pending one (rejected_reason replaced);
  - jump_status.ready is 0 during the boot blend and 1 from the tick before the first tick a
    command is taken; id < 0 is refused as malformed;
  - a NaN quaternion: the last command held for PK_SENSOR_HOLD_TICKS ticks, then damping
    (reason sensor);
  - flags: --watchdog-ms / --at-tick / --idle-exit-s reject garbage with exit status 2;
  - pronk_sim's fault injection (--fault-drop / -dup / -drop-cmd / -delay) leaves a lockstep
    jump's log byte-identical.
Run: .venv/bin/python tests/hil/test_link.py
"""

import os
import random
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train import contracts  # noqa: E402
from train.harness import hil  # noqa: E402
from train.harness.hil import BIN, GEN_PY, URL, have_netns  # noqa: E402
from train.protocol import channels  # noqa: E402

sys.path.insert(0, GEN_PY)
import lcm  # noqa: E402
from pronk import jump_command_t, jump_status_t, low_cmd_t, low_state_t  # noqa: E402

FW = os.path.join(BIN, "pronk_fw")
CH = channels()
REASON = {n: i for i, n in enumerate(contracts.enum_names("reason"))}
PHASE = {n: i for i, n in enumerate(contracts.enum_names("phase"))}
RB = contracts.robot_params("go1")
HOLD = int(contracts.constant("sensor_hold_ticks"))
READY_TICK = 500  # first tick a command is taken (boot blend 0.5 s)


def enter_netns():
    if os.environ.get("PK_LINK_NS"):
        subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
        subprocess.run(["ip", "route", "add", "224.0.0.0/4", "dev", "lo"], check=True)
        return True
    if not have_netns():
        print("test_link: SKIP (no network namespace: unshare --net fails here)")
        return False
    env = dict(os.environ, PK_LINK_NS="1")
    sys.exit(
        subprocess.run(["unshare", "--net", sys.executable, os.path.abspath(__file__)], env=env).returncode
    )


def stand_state(tick):
    m = low_state_t()
    m.tick = tick
    m.q = list(RB["q_stand"])
    m.quat = [1.0, 0.0, 0.0, 0.0]
    m.foot_force = [32.0] * 4
    m.accel = [0.0, 0.0, 9.81]
    return m


class Link:
    """pronk_fw plus the scripted host's LCM end."""

    def __init__(self, *flags):
        self.lc = lcm.LCM(URL)
        self.cmds, self.status = [], []
        self.lc.subscribe(
            CH["low_cmd"], lambda c, d: self.cmds.append((time.monotonic(), low_cmd_t.decode(d)))
        )
        self.lc.subscribe(
            CH["jump_status"], lambda c, d: self.status.append((time.monotonic(), jump_status_t.decode(d)))
        )
        self.fw = subprocess.Popen(
            [FW, "--lcm-url", URL, "--idle-exit-s", "0.5"] + list(flags),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.tick = 0
        for _ in range(200):  # until pronk_fw is subscribed: tick 0 answered
            if self.send(stand_state(0), wait=0.05) is not None:
                break
        else:
            raise AssertionError("pronk_fw never answered tick 0")
        self.tick = 1

    def pump(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.lc.handle_timeout(max(1, int((end - time.monotonic()) * 1000)))

    def send(self, m, wait=0.5):
        """Publish m; the low_cmd answering m.tick, or None within `wait` s."""
        n0 = len(self.cmds)
        self.lc.publish(CH["low_state"], m.encode())
        end = time.monotonic() + wait
        while time.monotonic() < end:
            self.lc.handle_timeout(5)
            for _, c in self.cmds[n0:]:
                if c.tick == m.tick:
                    return c
        return None

    def run(self, n, make=stand_state):
        for _ in range(n):
            assert self.send(make(self.tick)) is not None, "tick %d not answered" % self.tick
            self.tick += 1

    def last_status(self):
        self.pump(0.02)
        return self.status[-1][1]

    def finish(self):
        out, err = self.fw.communicate(timeout=10)
        return out + err


def case_forged_tick():
    k = Link("--mode", "lockstep")
    k.run(50)
    assert k.send(stand_state(k.tick + 100000), wait=0.1) is None, "forged tick answered"
    assert k.send(stand_state(-7), wait=0.1) is None, "negative tick answered"
    k.run(50)  # the real ticks go on
    s = k.last_status()
    assert s.states_refused == 2 and s.phase == PHASE["stand"], (s.states_refused, s.phase)
    base = k.tick + 50000  # a real jump of the host's clock: resync
    for i in range(5):
        c = k.send(stand_state(base + i), wait=0.1)
        assert (c is None) == (i < 4), "resync answered at the wrong state %d" % i
    s = k.last_status()
    assert s.phase == PHASE["damping"] and s.reason == REASON["watchdog"], (s.phase, s.reason)
    out = k.finish()
    assert "out of sequence 6" in out and "resyncs 1" in out, out
    print("forged / far-future / negative ticks refused, real ticks answered; resync after 5")


def case_pause(mode):
    k = Link("--mode", mode)
    k.run(100)
    t_last = time.monotonic()
    k.pump(0.2)  # the host pauses 200 ms
    damp = [(t, s) for t, s in k.status if s.phase == PHASE["damping"]]
    late = [c for t, c in k.cmds if c.tick > k.tick - 1]
    if mode == "lockstep":
        assert not damp and not late, "lockstep: a paused host latched damping"
        k.run(20)  # and the session goes on
        print("lockstep: 200 ms host pause, still standing, ticks answered after it")
    else:
        assert damp and damp[0][1].reason == REASON["watchdog"], "realtime: no watchdog"
        dt = (damp[0][0] - t_last) * 1e3
        assert late and all(c.kp[0] == 0.0 for c in late), "no damping low_cmd while silent"
        assert 19.0 <= dt <= 60.0, "watchdog after %.1f ms" % dt
        print(
            "realtime: watchdog damping %.1f ms after the last state, %d damping low_cmds for "
            "ticks %d..%d while silent" % (dt, len(late), late[0].tick, late[-1].tick)
        )
    k.finish()


def case_sigstop_sim():
    """pronk_sim (lockstep) stopped with SIGSTOP for 200 ms: the robot keeps standing."""
    fw = subprocess.Popen(
        [FW, "--lcm-url", URL, "--mode", "lockstep", "--idle-exit-s", "0.5"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    sim = subprocess.Popen(
        [
            os.path.join(BIN, "pronk_sim"),
            "--lcm-url",
            URL,
            "--mode",
            "lockstep",
            "--duration",
            "8",
            "--settle-ticks",
            "0",
            "--quiet",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    time.sleep(0.3)
    sim.send_signal(signal.SIGSTOP)
    time.sleep(0.2)
    sim.send_signal(signal.SIGCONT)
    sim_out = sim.communicate(timeout=60)[0]
    fw_out = fw.communicate(timeout=10)[0]
    assert sim.returncode == 0, sim_out
    assert "last tick 7999, phase stand" in fw_out, fw_out
    print("pronk_sim stopped 200 ms (SIGSTOP) in lockstep: the firmware stands through it")


def case_stale_no_refresh():
    k = Link("--mode", "realtime")
    k.run(100)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 0.06:  # only repeats and stale ticks for 60 ms
        k.lc.publish(CH["low_state"], stand_state(k.tick - 1).encode())
        k.lc.publish(CH["low_state"], stand_state(k.tick - 30).encode())
        k.lc.handle_timeout(2)
    k.pump(0.02)
    assert any(s.phase == PHASE["damping"] for _, s in k.status), (
        "repeated / stale states kept the watchdog alive"
    )
    k.finish()
    print("repeated and stale states do not refresh the real-time watchdog")


def command(cid, at_tick, dx=0.3):
    m = jump_command_t()
    m.id, m.at_tick = cid, at_tick
    m.target = [dx, 0, 0, 0, 0, 0]
    return m


def case_commands():
    k = Link("--mode", "lockstep")
    k.run(READY_TICK - 2)  # through tick READY_TICK - 2
    assert k.last_status().ready == 0
    k.run(1)
    assert k.last_status().ready == 1, "not ready on the tick before the first taken tick"
    fp = command(0, 0).encode()[:8]  # the fingerprint
    rnd = random.Random(5)
    body_len = len(command(0, 0).encode()) - 8
    for i in range(300):
        k.lc.publish(CH["jump_command"], fp + bytes(rnd.getrandbits(8) for _ in range(body_len)))
        if i % 20 == 19:
            k.pump(0.01)  # no burst beyond the socket buffer
    k.lc.publish(CH["jump_command"], command(-1, 0).encode())
    k.pump(0.05)
    k.lc.publish(CH["jump_command"], command(5, 100000).encode())
    k.pump(0.05)
    k.lc.publish(CH["jump_command"], command(6, 100000, dx=9.0).encode())
    k.pump(0.05)
    k.run(5)
    ids = {s.id for _, s in k.status} | {s.rejected_id for _, s in k.status}
    assert ids <= {-1, 5}, "statuses about commands that were never sent: %s" % ids
    s = [s for _, s in k.status if s.rejected_id == 5]
    assert s and s[-1].rejected_reason == REASON["replaced"], "replaced command got no status"
    out = k.finish()
    # UDP may lose some of the burst on a loaded machine: every body that arrived is malformed
    n = int(out.split("commands malformed ")[1].split(",")[0])
    assert 0 < n <= 301 and "replaced 1," in out and "resent 0," in out, out
    print(
        "%d of the 301 messages (300 random bodies, id -1) arrived, all refused as malformed; a "
        "replaced command reported replaced" % n
    )


def case_sensor():
    k = Link("--mode", "lockstep")
    k.run(100)
    last = k.cmds[-1][1]

    def nan_quat(t):
        m = stand_state(t)
        m.quat = [float("nan"), 0.0, 0.0, 0.0]
        return m

    held = []
    for _ in range(HOLD + 1):
        held.append(k.send(nan_quat(k.tick)))
        k.tick += 1
    assert all(c.q_des == last.q_des and c.kp == last.kp for c in held[:HOLD]), "not held"
    s = k.last_status()
    assert s.phase == PHASE["damping"] and s.reason == REASON["sensor"], (s.phase, s.reason)
    assert held[-1].kp[0] == 0.0 and s.bad_states == HOLD + 1
    k.finish()
    print("NaN quaternion: last command held %d ticks, then damping (sensor)" % HOLD)


def case_sim_faults():
    """pronk_sim --fault-*: lost / duplicated / late states and lost answers in lockstep leave
    the hand-set jump's log byte-identical (jump_status carries wall-clock times: excluded)."""
    from train.robots import HANDSET, HANDSET_TARGET

    logs, outs = [], []
    for faults in (
        [],
        [
            "--fault-drop",
            "0.01",
            "--fault-dup",
            "0.01",
            "--fault-drop-cmd",
            "0.01",
            "--fault-delay",
            "0.01",
            "--fault-delay-ms",
            "3",
            "--seed",
            "7",
        ],
    ):
        log = "/tmp/pk_link_faults_%d_%d.lcmlog" % (os.getpid(), len(logs))
        rc, out, err = hil.run_processes(
            "go1",
            HANDSET_TARGET,
            HANDSET,
            None,
            3.0,
            log,
            netns=False,
            # LCM's own self-test message of pronk_fw's lcm_create may reach the log: a start-up race
            extra_sim=["--log-exclude", CH["jump_status"] + "|LCM_SELF_TEST"] + faults,
        )
        assert rc == 0, err
        logs.append(log)
        outs.append(out)
    same = open(logs[0], "rb").read() == open(logs[1], "rb").read()
    for log in logs:
        os.unlink(log)
    n = int(outs[1].split("faults injected ")[1].split()[0])
    assert n >= 50, outs[1]
    assert same, "injected faults changed the lockstep log"
    print("pronk_sim --fault-*: %d faults injected, the hand-set jump's log byte-identical" % n)


def case_flags():
    for flag, val in (
        ("--watchdog-ms", "abc"),
        ("--watchdog-ms", "1e400"),
        ("--watchdog-ms", "-5"),
        ("--at-tick", "12x"),
        ("--at-tick", "99999999999999999999"),
        ("--idle-exit-s", "nan"),
        ("--mode", "fast"),
    ):
        r = subprocess.run([FW, flag, val], capture_output=True, text=True, timeout=10)
        assert r.returncode == 2 and flag in r.stderr, (flag, val, r.returncode, r.stderr)
    print("flag garbage refused with exit status 2 and a message naming the flag")


def main():
    if not enter_netns():
        return
    case_flags()
    case_forged_tick()
    case_pause("lockstep")
    case_pause("realtime")
    case_sigstop_sim()
    case_stale_no_refresh()
    case_commands()
    case_sensor()
    case_sim_faults()
    print("test_link: OK")


if __name__ == "__main__":
    main()
