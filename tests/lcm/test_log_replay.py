"""LCM's own tools on pronk's logs: a logged HIL jump played back into a fresh pronk_fw.

1. One HIL jump (pronk_sim + pronk_fw in lockstep, hand-set action) writes an event log.
2. Inside a private network namespace (udpm ttl=0 on its own loopback) a fresh pronk_fw with
   the same flags, `lcm-logger` recording PRONK_LOW_CMD and `lcm-logplayer` replaying only the
   log's PRONK_LOW_STATE messages (the firmware's one input stream) at the logged pace.
3. The replayed firmware's low_cmd stream must equal the logged one byte for byte, tick by
   tick (the firmware is deterministic in its inputs: no wall clock reaches low_cmd).
   UDP may drop a packet when a process is descheduled too long (the firmware counts tick
   gaps, the recording shows missing answers): such a playback is retried, not compared.
Negative control: the same replay into a firmware told to jump one tick later must differ
(so the comparison can fail).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

from train.harness import hil  # noqa: E402
from train.protocol import RESULT_LANDED, SETTLE_TICKS, channels  # noqa: E402
from train.robots import HANDSET, HANDSET_TARGET  # noqa: E402

CH = channels()
ATTEMPTS = 5  # playbacks tried when UDP drops packets (a loaded machine)
# The HIL URL with 4 MB socket receive buffers (the kernel's usual rmem_max): a descheduled
# firmware or logger then finds its backlog queued instead of dropped.
URL = hil.URL + "&recv_buf_size=4194304"


def low_cmds(path: str) -> dict[int, bytes]:
    """tick -> encoded low_cmd_t bytes of an event log (a retransmit repeats the same bytes)."""
    sys.path.insert(0, hil.GEN_PY)
    import lcm
    from pronk import low_cmd_t

    out = {}
    for ev in lcm.EventLog(path, "r"):
        if ev.channel == CH["low_cmd"]:
            k = low_cmd_t.decode(ev.data).tick
            assert out.get(k, ev.data) == ev.data, "tick %d logged with two different commands" % k
            out[k] = ev.data
    return out


def replay(src_log: str, out_log: str, at_tick: int = SETTLE_TICKS) -> int:
    """One playback into a fresh pronk_fw; returns the firmware's count of tick gaps (low_state
    messages lost on the way: UDP drops them when a process is descheduled too long)."""
    fw = [
        os.path.join(hil.BIN, "pronk_fw"),
        "--robot",
        "go1",
        "--lcm-url",
        URL,
        "--jump",
        ",".join(repr(float(v)) for v in HANDSET_TARGET),
        "--at-tick",
        str(at_tick),
        "--action",
        ",".join(repr(float(v)) for v in HANDSET),
        "--watchdog-ms",
        "5000",
        "--idle-exit-s",
        "1",
    ]
    q = " ".join("'%s'" % a for a in fw)
    script = (
        "ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3\n"
        # lcm-logger 1.3.1 takes only the long forms of --lcm-url and --channel
        "lcm-logger --quiet --force --channel='%s' --lcm-url='%s' '%s' & LOGGER=$!\n"
        "%s & FW=$!\n"
        "sleep 0.5\n"  # both subscribed before the first message
        "lcm-logplayer --regexp='^%s$' --lcm-url='%s' '%s' || exit 4\n"
        "wait $FW; RC=$?\n"
        "sleep 0.3; kill -INT $LOGGER; wait $LOGGER\n"
        "exit $RC\n" % (CH["low_cmd"], URL, out_log, q, CH["low_state"], URL, src_log)
    )
    r = subprocess.run(["unshare", "--net", "bash", "-c", script], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, "replay failed (rc %d): %s %s" % (r.returncode, r.stdout, r.stderr)
    m = re.search(r"gaps (\d+)", r.stdout)
    assert m, "pronk_fw printed no tick summary: %s" % r.stdout
    return int(m.group(1))


def replay_clean(src_log: str, out_log: str, ticks, at_tick: int = SETTLE_TICKS) -> dict[int, bytes]:
    """A playback that lost no packet (firmware saw every tick, the logger every answer);
    transport losses are retried, up to ATTEMPTS times, and reported."""
    for attempt in range(1, ATTEMPTS + 1):
        gaps = replay(src_log, out_log, at_tick)
        got = low_cmds(out_log) if os.path.exists(out_log) else {}
        lost = len(set(ticks) - set(got))
        if gaps == 0 and lost == 0:
            return got
        print(
            "attempt %d: packets lost on the loopback (firmware tick gaps %d, answers not "
            "logged %d): retrying" % (attempt, gaps, lost)
        )
    raise AssertionError("no loss-free playback in %d attempts" % ATTEMPTS)


def main() -> int:
    if not hil.have_netns():
        print("SKIP: no network namespace (unshare --net) on this machine")
        return 0
    for tool in ("lcm-logger", "lcm-logplayer"):
        assert shutil.which(tool), "%s missing (liblcm-bin: make deps)" % tool
    d = tempfile.mkdtemp(prefix="pronk_replay_")
    try:
        src = os.path.join(d, "hil.lcmlog")
        summ, _, _, _ = hil.run_jump_lcm("go1", HANDSET_TARGET, action=HANDSET, log=src, netns=True)
        assert summ["result"] == RESULT_LANDED, "the logged jump did not land: %s" % summ
        ref = low_cmds(src)
        out = os.path.join(d, "replay.lcmlog")
        got = replay_clean(src, out, ref)
        missing = sorted(set(ref) - set(got))
        differ = [k for k in sorted(set(ref) & set(got)) if ref[k] != got[k]]
        print(
            "logged %d low_cmd ticks (%d..%d); replayed %d, missing %d, different %d"
            % (len(ref), min(ref), max(ref), len(got), len(missing), len(differ))
        )
        assert not missing and not differ and set(got) == set(ref), (missing[:5], differ[:5])
        # negative control: the jump one tick later must change the stream
        out2 = os.path.join(d, "replay_late.lcmlog")
        late = replay_clean(src, out2, ref, at_tick=SETTLE_TICKS + 1)
        ndiff = sum(1 for k in ref if late.get(k) != ref[k])
        print("negative control (jump at tick %d): %d ticks differ" % (SETTLE_TICKS + 1, ndiff))
        assert ndiff > 0, "the comparison cannot tell a different firmware run apart"
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
