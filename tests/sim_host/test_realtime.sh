#!/usr/bin/env bash
# test_realtime.sh - pronk_sim real-time mode (1 kHz absolute-deadline pacing) with stand_client
# for 10 s of sim time; the client is killed (SIGKILL) after ~5 s.  Checks liveness and
# accounting (summary line with missed deadlines), and that the host is in damping within 20 ms
# of sim time after the last command it received (from the event log's host_status).
# Real-time numbers on a shared 2-core VM are noisy: this gates behaviour, not timing quality.
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/sim_host/ns_lib.sh
pks_enter_ns "$0" "$@"

T=$(mktemp -d /tmp/pks_rt.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/stand_client" --lcm-url "$PKS_URL" --duration 1000 --idle-s 30 > "$T/client.out" &
c=$!
sleep 0.2
timeout 60 "$BIN/pronk_sim" --lcm-url "$PKS_URL" --mode realtime --duration 10 --log "$T/rt.lcmlog" \
    > "$T/host.out" &
h=$!
sleep 5
kill -KILL $c; wait $c 2>/dev/null || true
wait $h || fail "pronk_sim realtime rc $?"
cat "$T/host.out"
grep -q "realtime done: sim 10.000 s" "$T/host.out" || fail "real-time run did not complete 10 s"
grep -Eq "missed deadlines [0-9]+" "$T/host.out" || fail "summary lacks missed deadlines"
wall=$(sed -E 's/.*wall ([0-9.]+) s.*/\1/' "$T/host.out")
$PY -c "import sys; w=float('$wall'); sys.exit(0 if 9.5 < w < 20 else 1)" || fail "wall time $wall s for 10 s of real time"
$PY tests/sim_host/check_log.py damping "$T/rt.lcmlog" --max-ms 20 || fail "damping fallback"
echo "test_realtime: PASS"
