# ns_lib.sh - shared by the sim_host LCM tests: re-run inside a private network namespace with
# loopback multicast, so LCM traffic never leaves the test.
# usage (first lines of a test):  source tests/sim_host/ns_lib.sh; pks_enter_ns "$0" "$@"
PKS_URL='udpm://239.255.76.67:7667?ttl=0'
PY=${PY:-.venv/bin/python}
BIN=${BIN:-build/bin}

pks_enter_ns() {
    if [ -z "${PKS_IN_NS:-}" ]; then
        PKS_IN_NS=1 exec unshare --net bash "$@"
    fi
    ip link set lo up
    ip route add 224.0.0.0/4 dev lo
}

fail() { echo "FAIL: $*"; exit 1; }
