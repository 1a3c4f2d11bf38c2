#!/usr/bin/env bash
# test_lockstep.sh - pronk_sim lockstep + stand_client over LCM udpm in a private namespace:
#  1. 10 s sim: base height settles at the measured steady state and stays within +-1 cm
#  2. two identical runs -> byte-identical event logs; a run with injected drops (retransmits) too
#  3. clear failures: unknown flag, missing model, no controller (give-up), malformed message,
#     and host_control stop.
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/sim_host/ns_lib.sh
pks_enter_ns "$0" "$@"

# Steady state of the stand PD (kp 50, kd 1.5, no feed-forward) on flat ground, measured apart
# with `build/bin/pks_bench go1 20` (sim core alone, 20 s): base z 0.29936 m.
EXPECT_Z=0.2994
T=$(mktemp -d /tmp/pks_lockstep.XXXXXX)
trap 'rm -rf "$T"' EXIT

run_pair() {  # run_pair LOG [client flags...]
    local log=$1; shift
    timeout 60 "$BIN/stand_client" --lcm-url "$PKS_URL" --duration 10 --idle-s 10 "$@" > "$T/client.out" &
    local c=$!
    sleep 0.2
    timeout 60 "$BIN/pronk_sim" --lcm-url "$PKS_URL" --mode lockstep --duration 10 --log "$log" | tee "$T/host.out"
    wait $c || fail "stand_client failed"
    cat "$T/client.out"
}

echo "--- run A"
run_pair "$T/a.lcmlog"
$PY tests/sim_host/check_log.py height "$T/a.lcmlog" --expect $EXPECT_Z --tol 0.01 --final-tol 0.002 --ticks 10000 \
    || fail "standing height"
echo "--- run B (identical)"
run_pair "$T/b.lcmlog"
cmp "$T/a.lcmlog" "$T/b.lcmlog" || fail "two identical lockstep runs gave different logs"
echo "--- run C (client drops the first copy of every 997th tick -> host retransmits)"
run_pair "$T/c.lcmlog" --drop-every 997
grep -q "retransmits 1[0-9]," "$T/host.out" || fail "expected >= 10 retransmits with injected drops"
cmp "$T/a.lcmlog" "$T/c.lcmlog" || fail "injected drops changed the log"
echo "logs identical: $(stat -c %s "$T/a.lcmlog") bytes"

echo "--- error handling"
set +e
"$BIN/pronk_sim" --no-such-flag > /dev/null 2> "$T/err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "unknown flag" "$T/err" || fail "unknown flag: rc $rc"
set +e
"$BIN/pronk_sim" --model-dir /nonexistent --lcm-url "$PKS_URL" > /dev/null 2> "$T/err"; rc=$?
set -e
[ $rc -eq 1 ] && grep -q "cannot open robot model" "$T/err" || fail "missing model: rc $rc"
"$BIN/pronk_sim" --help > "$T/help"   # not piped into grep -q: its early exit is a SIGPIPE under pipefail
grep -q -- "--platform-yaw" "$T/help" || fail "--help"
# No controller; a malformed low_cmd arrives meanwhile: counted, no crash, then a clear give-up.
( sleep 0.3; $PY -c "import lcm; lcm.LCM('$PKS_URL').publish('PRONK_LOW_CMD', b'garbage')" ) &
set +e
timeout 20 "$BIN/pronk_sim" --lcm-url "$PKS_URL" --giveup-s 1.0 --duration 1 > "$T/out" 2> "$T/err"; rc=$?
set -e
wait
cat "$T/err" "$T/out"
[ $rc -eq 3 ] && grep -q "gave up" "$T/err" || fail "give-up: rc $rc"
grep -q "malformed 1," "$T/out" || fail "malformed message not counted"
# host_control stop ends a session early and cleanly.
timeout 60 "$BIN/stand_client" --lcm-url "$PKS_URL" --duration 1000 --idle-s 3 > /dev/null &
c=$!
( sleep 0.6; $PY - <<PYEOF
import sys; sys.path.insert(0, "build/gen/py")
import lcm
from pronk import host_control_t
m = host_control_t(); m.seq = 1; m.command = 1
lcm.LCM("$PKS_URL").publish("PRONK_HOST_CONTROL", m.encode())
PYEOF
) &
timeout 60 "$BIN/pronk_sim" --lcm-url "$PKS_URL" --duration 1000 > "$T/out" || fail "stop: host rc $?"
wait
cat "$T/out"
grep -q "lockstep done" "$T/out" || fail "stop: no summary"
echo "test_lockstep: PASS"
