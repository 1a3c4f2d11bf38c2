#!/usr/bin/env python3
"""Checks on pronk_sim event logs (LCM event log, timestamps = sim time in us).

check_log.py height LOG --expect Z [--tol 0.01] [--final-tol 0.002] [--ticks N]
    every ground_truth base height within Z +- tol, the mean of the last second within
    final-tol, no non-foot contact, and (optionally) exactly N low_cmd answers.
check_log.py damping LOG [--max-ms 20]
    real time: after the last low_cmd, a host_status with damping = 1 follows within max-ms of
    sim time; before that the host was out of damping (commands were applied).
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "build", "gen", "py"))
import lcm  # noqa: E402
from pronk import ground_truth_t, host_status_t  # noqa: E402


def events(path):
    log = lcm.EventLog(path, "r")
    for ev in log:
        yield ev.channel, ev.timestamp, ev.data


def cmd_height(a):
    z, nonfoot, n_cmd = [], 0, 0
    for ch, _ts, data in events(a.log):
        if ch == "PRONK_GROUND_TRUTH":
            gt = ground_truth_t.decode(data)
            z.append(gt.base_pos[2])
            nonfoot += gt.nonfoot_contact
        elif ch == "PRONK_LOW_CMD":
            n_cmd += 1
    if not z:
        sys.exit("check_log: no ground_truth in %s" % a.log)
    lo, hi = min(z), max(z)
    tail = z[-1000:]
    final = sum(tail) / len(tail)
    print(
        "check_log: %d states, base z min %.5f max %.5f final(1 s mean) %.5f, expected %.4f +- %.3f, "
        "non-foot contact ticks %d, low_cmd %d" % (len(z), lo, hi, final, a.expect, a.tol, nonfoot, n_cmd)
    )
    ok = True
    if lo < a.expect - a.tol or hi > a.expect + a.tol:
        print("check_log: FAIL base height left the +-%.3f band" % a.tol)
        ok = False
    if abs(final - a.expect) > a.final_tol:
        print("check_log: FAIL final height %.5f not within %.4f of %.4f" % (final, a.final_tol, a.expect))
        ok = False
    if nonfoot:
        print("check_log: FAIL non-foot contact")
        ok = False
    if a.ticks is not None and n_cmd != a.ticks:
        print("check_log: FAIL %d low_cmd events, expected %d" % (n_cmd, a.ticks))
        ok = False
    return 0 if ok else 1


def cmd_damping(a):
    last_cmd_ts, n_cmd, statuses = None, 0, []
    for ch, ts, data in events(a.log):
        if ch == "PRONK_LOW_CMD":
            last_cmd_ts = ts
            n_cmd += 1
        elif ch == "PRONK_HOST_STATUS":
            statuses.append((ts, host_status_t.decode(data)))
    if last_cmd_ts is None:
        sys.exit("check_log: FAIL no low_cmd in the log")
    live = [s for ts, s in statuses if ts <= last_cmd_ts and not s.damping]
    after = [(ts, s) for ts, s in statuses if ts >= last_cmd_ts and s.damping]
    if not live:
        print("check_log: FAIL the host never left damping while commands came")
        return 1
    if not after:
        print("check_log: FAIL no damping status after the last command")
        return 1
    dt_ms = (after[0][0] - last_cmd_ts) / 1000.0
    last = statuses[-1][1]
    print(
        "check_log: %d low_cmd, last at sim %.3f s; damping from sim %.3f s (%.0f ms later, limit %d); "
        "final status: missed deadlines %d, stale %d, sim %.3f s, wall %.3f s"
        % (
            n_cmd,
            last_cmd_ts * 1e-6,
            after[0][0] * 1e-6,
            dt_ms,
            a.max_ms,
            last.missed_deadlines,
            last.stale_commands,
            last.sim_time,
            last.wall_time,
        )
    )
    if dt_ms > a.max_ms:
        print("check_log: FAIL damping too late")
        return 1
    return 0


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="what", required=True)
    h = sub.add_parser("height")
    h.add_argument("log")
    h.add_argument("--expect", type=float, required=True)
    h.add_argument("--tol", type=float, default=0.01)
    h.add_argument("--final-tol", type=float, default=0.002)
    h.add_argument("--ticks", type=int)
    d = sub.add_parser("damping")
    d.add_argument("log")
    d.add_argument("--max-ms", type=float, default=20.0)
    a = p.parse_args()
    return cmd_height(a) if a.what == "height" else cmd_damping(a)


if __name__ == "__main__":
    sys.exit(main())
