"""The firmware's watchdog in sim time and wall time: pronk_sim's state stream stops (pytest).

pronk_sim + pronk_fw over LCM, each pair in its own private network namespace (udpm ttl=0,
train/harness/hil.py run_processes), the host's state-stream outage from --fault-stop-at-tick
(mid-stand) or --fault-stop-after-liftoff (mid-flight of the hand-set jump):

  realtime  the host goes on stepping at 1 kHz but sends no low_state; pronk_fw must be in
            damping (reason watchdog) WATCHDOG_MS after the last good state: its own log line
            (silence it measured, the tick and the phase it damped in), its first damping
            low_cmd (kp 0) for tick last + WATCHDOG_MS, and its damping jump_status and
            low_cmd as the host received them, in host ticks (= sim ms) after the last state.
            Wall time on a shared machine: the decision may come up to WALL_TOL_MS late; a run
            that fails its check while the host itself missed its pace is void and flown again
            (tests/hil/rt_retry.py), 3 runs at most, then the case is skipped.
  lockstep  the host pauses PAUSE_MS of wall time before a state (mid-stand, mid-flight):
            the firmware cannot know sim time would advance, so it must hold: no damping, no
            message of its own during the pause, and the run equal to the run without the
            pause (low_state / low_cmd / ground_truth byte for byte, jump_status phase by phase).

Run: .venv/bin/python -m pytest tests/hil/test_watchdog.py -q   (make test_watchdog, ~15 s)
"""

from __future__ import annotations

import os
import re
import sys
import tempfile

import pytest
from rt_retry import realtime_case

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))
from train import contracts  # noqa: E402
from train.harness import hil  # noqa: E402
from train.protocol import channels  # noqa: E402
from train.robots import HANDSET, HANDSET_TARGET  # noqa: E402

sys.path.insert(0, hil.GEN_PY)
import lcm  # noqa: E402
from pronk import jump_status_t, low_cmd_t  # noqa: E402

CH = channels()
PHASE = {n: i for i, n in enumerate(contracts.enum_names("phase"))}
REASON = {n: i for i, n in enumerate(contracts.enum_names("reason"))}
FLIGHT = ("flight_retract", "flight_extend")
PER_TICK = {CH["low_state"], CH["low_cmd"], CH["ground_truth"]}
WATCHDOG_MS = 20  # pronk_fw --watchdog-ms of these runs (1 tick = 1 ms)
WALL_TOL_MS = 5  # the shared 2-core machine: descheduled for up to this long
STAND_STOP_TICK = 700  # mid-stand: after the boot blend, no command
AFTER_LIFTOFF = 30  # mid-flight: ticks after lift-off (the hand-set jump flies ~250 ms)
PAUSE_MS = 200  # lockstep host pause
RT_SETTLE = 500  # realtime: pronk_sim's stand before tick 0 (the host damps until commands come)
NETNS = hil.have_netns()
pytestmark = pytest.mark.skipif(not NETNS, reason="no network namespace (unshare --net fails here)")


def fly(mode, duration, extra_sim, jump=True, settle=0):
    """One pronk_sim + pronk_fw run; (event list [(tick, channel, bytes)], fw output, sim output)."""
    fd, log = tempfile.mkstemp(prefix="pk_wd_", suffix=".lcmlog")
    os.close(fd)
    try:
        rc, out, err = hil.run_processes(
            "go1",
            HANDSET_TARGET if jump else None,
            HANDSET if jump else None,
            None,
            duration,
            log,
            extra_sim=list(extra_sim),
            extra_fw=["--watchdog-ms", str(WATCHDOG_MS)],
            mode=mode,
            settle_ticks=settle,
            idle_exit_s=0.3,
        )
        assert rc == 0, out + err
        ev = [(e.timestamp // 1000, e.channel, bytes(e.data)) for e in lcm.EventLog(log, "r")]
    finally:
        os.unlink(log)
    fw = "\n".join(line for line in (out + err).splitlines() if line.startswith("pronk_fw"))
    sim = "\n".join(line for line in (out + err).splitlines() if line.startswith("pronk_sim"))
    return ev, fw, sim


def decoded(ev, channel, typ):
    return [(t, typ.decode(d)) for t, c, d in ev if c == CH[channel]]


def last_state_tick(ev):
    return max(int.from_bytes(d[8:16], "big", signed=True) for _, c, d in ev if c == CH["low_state"])


def watchdog_line(fw):
    m = re.search(r"no new low_state for ([0-9.]+) ms after tick (\d+) in (\w+) -> damping", fw)
    assert m, "pronk_fw printed no watchdog line:\n" + fw
    return float(m.group(1)), int(m.group(2)), m.group(3)


def check_realtime(ev, fw, sim, phases):
    """The firmware damped WATCHDOG_MS after the last good state, in its own output."""
    k_last = last_state_tick(ev)
    m = re.search(r"outage from tick (\d+)", sim)
    assert m and int(m.group(1)) == k_last + 1, (k_last, sim)
    silent_ms, k_fw, was = watchdog_line(fw)
    assert k_fw == k_last, "the firmware's last state %d, the host's %d" % (k_fw, k_last)
    assert was in phases, "damped in %s, expected %s" % (was, phases)
    assert WATCHDOG_MS <= silent_ms <= WATCHDOG_MS + WALL_TOL_MS, "wall: damping after %.2f ms" % silent_ms
    # the firmware's first damping low_cmd: for the tick it expects the host at
    cmds = [(t, c) for t, c in decoded(ev, "low_cmd", low_cmd_t) if c.tick > k_last]
    assert cmds and all(max(c.kp) == 0.0 and min(c.kd) > 0.0 for _, c in cmds), "no damping low_cmds"
    t_cmd, first = cmds[0]
    assert WATCHDOG_MS <= first.tick - k_last <= WATCHDOG_MS + WALL_TOL_MS, (first.tick, k_last)
    # its damping jump_status, on the host's clock (host ticks = sim ms)
    st = [(t, s) for t, s in decoded(ev, "jump_status", jump_status_t) if s.phase == PHASE["damping"]]
    assert st and st[0][1].reason == REASON["watchdog"], "no watchdog damping status"
    before = [s for t, s in decoded(ev, "jump_status", jump_status_t) if t <= k_last]
    assert before and before[-1].phase != PHASE["damping"], "damping before the outage"
    t_st = st[0][0]
    assert t_st - k_last <= WATCHDOG_MS + WALL_TOL_MS and t_cmd - k_last <= WATCHDOG_MS + WALL_TOL_MS, (
        t_st,
        t_cmd,
        k_last,
    )
    print(
        "realtime, last state %d (%s): firmware damping after %.2f ms of wall time; first damping "
        "low_cmd for tick +%d; status / low_cmd received by the host at tick +%d / +%d"
        % (k_last, was, silent_ms, first.tick - k_last, t_st - k_last, t_cmd - k_last)
    )
    return silent_ms


def test_realtime_mid_stand():
    realtime_case(
        lambda: fly(
            "realtime", 1.0, ["--fault-stop-at-tick", str(STAND_STOP_TICK)], jump=False, settle=RT_SETTLE
        ),
        lambda r: check_realtime(*r, ("stand",)),
        lambda r: r[2],
    )


def test_realtime_mid_flight():
    def check(r):
        check_realtime(*r, FLIGHT)
        m = re.search(r"lift-off tick (-?\d+), outage from tick (\d+)", r[2])
        assert int(m.group(2)) == int(m.group(1)) + AFTER_LIFTOFF

    realtime_case(
        lambda: fly("realtime", 1.6, ["--fault-stop-after-liftoff", str(AFTER_LIFTOFF)], settle=RT_SETTLE),
        check,
        lambda r: r[2],
    )


@pytest.fixture(scope="module")
def lockstep_reference():
    return fly("lockstep", 2.5, [])


def jump_phases(ev):
    return [(s.tick, s.phase, s.result, s.reason) for _, s in decoded(ev, "jump_status", jump_status_t)]


@pytest.mark.parametrize("where", ["stand", "flight"])
def test_lockstep_pause_no_runaway(lockstep_reference, where):
    ref, ref_fw, _ = lockstep_reference
    at = ["--fault-stop-at-tick", "300"] if where == "stand" else ["--fault-stop-after-liftoff", "30"]
    ev, fw, sim = fly("lockstep", 2.5, at + ["--fault-stop-ms", str(PAUSE_MS)])
    m = re.search(r"lift-off tick (-?\d+), outage from tick (\d+)", sim)
    assert m, sim
    k = int(m.group(2))
    phase = [p for t, p, _, _ in jump_phases(ref) if t < k][-1]
    assert (phase == PHASE["stand"]) if where == "stand" else (phase in [PHASE[n] for n in FLIGHT]), phase
    assert "watchdog:" not in fw and "watchdog commands 0" in fw, fw
    assert "phase stand, result 4" in fw, "the jump did not land:\n" + fw
    per_tick = [e for e in ev if e[1] in PER_TICK]  # not LCM's own LCM_SELF_TEST (a start-up race)
    ref_tick = [e for e in ref if e[1] in PER_TICK]
    diff = next((i for i, (x, y) in enumerate(zip(per_tick, ref_tick)) if x != y), None)
    assert diff is None and len(per_tick) == len(ref_tick), "the pause changed the run: %d vs %d events, " % (
        len(per_tick),
        len(ref_tick),
    ) + (
        "first difference at event %d: %s tick %d vs %s tick %d"
        % (diff, *per_tick[diff][1::-1], *ref_tick[diff][1::-1])
        if diff is not None
        else ""
    )
    assert jump_phases(ev) == jump_phases(ref), "the firmware's statuses changed"
    n = re.search(r"retransmits (\d+).*ignored cmds (\d+)", sim)
    assert int(n.group(2)) <= int(n.group(1)), "low_cmds nobody asked for: " + sim
    print(
        "lockstep, %d ms host pause before tick %d (%s): firmware held, %d events identical, "
        "landed" % (PAUSE_MS, k, contracts.enum_names("phase")[phase], len(per_tick))
    )
