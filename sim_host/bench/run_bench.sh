#!/usr/bin/env bash
# run_bench.sh - the host measurements of docs/performance.md ("Host").
# make sim-bench   (builds, then runs this; ~1 minute, inside a private network namespace)
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/sim_host/ns_lib.sh
pks_enter_ns "$0" "$@"
T=$(mktemp -d /tmp/pks_bench.XXXXXX)
trap 'rm -rf "$T"' EXIT
echo "== sim core alone (stand PD, 10 s sim), 3 runs per robot"
for r in go1 aliengo; do for i in 1 2 3; do "$BIN/pks_bench" $r 10 | grep "real time"; done; done
echo "== LCM round trip, udpm in a namespace (low_state -> low_cmd), 3 x 5000"
for i in 1 2 3; do "$BIN/lcm_rtt" "$PKS_URL" 5000; done
echo "== lockstep pronk_sim + stand_client, 10 s sim, 3 runs"
for i in 1 2 3; do
    "$BIN/stand_client" --lcm-url "$PKS_URL" --duration 10 > /dev/null &
    c=$!; sleep 0.2
    "$BIN/pronk_sim" --lcm-url "$PKS_URL" --duration 10 --log "$T/l.lcmlog"
    wait $c
done
echo "== same without the event log and ground_truth"
"$BIN/stand_client" --lcm-url "$PKS_URL" --duration 10 > /dev/null &
c=$!; sleep 0.2
"$BIN/pronk_sim" --lcm-url "$PKS_URL" --duration 10 --no-truth
wait $c
echo "== real time, 10 s with stand_client"
"$BIN/stand_client" --lcm-url "$PKS_URL" --duration 10 > /dev/null &
c=$!; sleep 0.2
"$BIN/pronk_sim" --lcm-url "$PKS_URL" --mode realtime --duration 10
wait $c
