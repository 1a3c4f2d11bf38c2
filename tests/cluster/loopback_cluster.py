"""A real multi-node Ray cluster on this machine that cannot reach anything else: runs a
command with a head and N-1 worker raylets (`ray start`, separate temp dirs, N CPUs given
per node) inside private network, pid and mount namespaces.

    .venv/bin/python tests/cluster/loopback_cluster.py [--nodes 2] [--cpus 1] [--timeout 600] -- CMD ARGS...

CMD sees PRONK_RAY_ADDRESS=127.0.0.1:PORT (pass it as --ray-address) and exits with the
command's status.  Isolation:
  network  a new namespace with only `lo` up: Ray resolves the node address to 127.0.0.1
           and every service it opens listens there (nothing else exists to reach);
  pid      this script is the namespace's first process: when it exits (or the `unshare`
           that made it, the process the caller started, is killed) the kernel ends every
           Ray process of the cluster;
  mount    /dev/shm is a private tmpfs holding the object stores and the nodes' temp dirs
           (logs, sockets): all of it goes with the namespace, nothing is left on the host.
Usage stats are off (RAY_USAGE_STATS_ENABLED=0, --disable-usage-stats), no dashboard is
started (--include-dashboard=false) and the cluster takes only callers holding its token
(RAY_AUTH_MODE=token, a fresh RAY_AUTH_TOKEN in the command's environment; nothing is
written to ~/.ray).
"""

from __future__ import annotations

import argparse
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time

RAY_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_AUTH_MODE": "token"}
OBJECT_STORE_BYTES = 128 * 1024 * 1024  # per node; summaries are small
HEAD_PORT = 26379  # the GCS port (the namespace is private: no clash with anything outside)
START_TIMEOUT_S = 60
INNER_FLAG = "PRONK_LOOPBACK_CLUSTER_INNER"


def ray_bin() -> str:
    """The `ray` script of the running interpreter's environment."""
    return os.path.join(os.path.dirname(sys.executable), "ray")


def isolated() -> bool:
    """True when this process's network namespace has the loopback interface only."""
    return [name for _, name in socket.if_nameindex()] == ["lo"]


def enter_namespaces(argv: list[str]):
    """Become `unshare`, which re-runs this script as the first process of new net + pid +
    mount namespaces (exec: killing this process kills the namespace's first one)."""
    unshare = shutil.which("unshare")
    if not unshare:
        raise SystemExit("loopback_cluster: needs unshare (util-linux) and root or user namespaces")
    cmd = ["unshare", "--net", "--pid", "--fork", "--kill-child", "--mount-proc"]
    cmd += [sys.executable, os.path.abspath(__file__)] + argv
    os.execve(unshare, cmd, {**os.environ, INNER_FLAG: "1"})


def ray_start(args: list[str], temp_dir: str, env: dict):
    """`ray start ARGS` (returns once the node is up); raises with its output on failure."""
    cmd = [ray_bin(), "start", "--disable-usage-stats", f"--temp-dir={temp_dir}"] + args
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=START_TIMEOUT_S)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}")


def start_cluster(nodes: int, cpus: int, root: str, env: dict) -> str:
    """Head + nodes-1 workers on 127.0.0.1; returns the GCS address."""
    addr = f"127.0.0.1:{HEAD_PORT}"
    common = [
        "--node-ip-address=127.0.0.1",
        f"--num-cpus={cpus}",
        f"--object-store-memory={OBJECT_STORE_BYTES}",
    ]
    head = ["--head", f"--port={HEAD_PORT}", "--include-dashboard=false"]
    ray_start(head + common, os.path.join(root, "node0"), env)
    for i in range(1, nodes):
        ray_start([f"--address={addr}"] + common, os.path.join(root, f"node{i}"), env)
    wait_for_nodes(addr, nodes, env)
    return addr


def wait_for_nodes(addr: str, nodes: int, env: dict):
    """Until `ray status` lists `nodes` active nodes."""
    t0 = time.time()
    while True:
        r = subprocess.run(
            [ray_bin(), "status", f"--address={addr}"], env=env, capture_output=True, text=True
        )
        active = r.stdout.split("Active:")[-1].split("Pending:")[0] if "Active:" in r.stdout else ""
        if active.count("node_") >= nodes:
            return
        if time.time() - t0 > START_TIMEOUT_S:
            raise RuntimeError(f"loopback_cluster: {nodes} nodes not up:\n{r.stdout}\n{r.stderr}")
        time.sleep(0.5)


def reap_all():
    """Wait for every process of the namespace to be gone (pid 1 inherits them all)."""
    while True:
        try:
            os.wait()
        except ChildProcessError:
            return


def inner(a) -> int:
    """Inside the namespaces: loopback up, private /dev/shm, the cluster, the command."""
    if os.getpid() != 1:
        raise SystemExit("loopback_cluster: not the first process of its own pid namespace")
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    if not isolated():
        raise SystemExit("loopback_cluster: the network namespace has interfaces besides lo")
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1g", "tmpfs", "/dev/shm"], check=True)
    root = os.path.join("/dev/shm", "ray")
    env = {k: v for k, v in os.environ.items() if k not in (INNER_FLAG, "RAY_ADDRESS")}
    env.update(RAY_ENV, RAY_AUTH_TOKEN=secrets.token_hex(32))
    env.pop("RAY_AUTH_TOKEN_PATH", None)
    env.pop("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", None)  # multi-node needs Ray's cluster mode
    try:
        t0 = time.time()
        addr = start_cluster(a.nodes, a.cpus, root, env)
        print(
            f"[loopback_cluster] {a.nodes} nodes x {a.cpus} CPUs at {addr} ({time.time() - t0:.1f} s)",
            file=sys.stderr,
            flush=True,
        )
        cmd_env = {**env, "PRONK_RAY_ADDRESS": addr}
        try:
            return subprocess.run(a.cmd, env=cmd_env, timeout=a.timeout).returncode
        except subprocess.TimeoutExpired:
            print(f"[loopback_cluster] command still running after {a.timeout} s: ended", file=sys.stderr)
            return 124
    finally:
        # pid 1 of its own namespace: -1 reaches exactly the processes of this namespace
        os.kill(-1, signal.SIGKILL)
        reap_all()


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--nodes", type=int, default=2)
    p.add_argument("--cpus", type=int, default=1, help="CPUs given to each node")
    p.add_argument("--timeout", type=float, default=600.0, help="the command's limit [s]")
    p.add_argument("cmd", nargs=argparse.REMAINDER, help="-- COMMAND ARGS...")
    a = p.parse_args(argv)
    a.cmd = a.cmd[1:] if a.cmd[:1] == ["--"] else a.cmd
    if not a.cmd or a.nodes < 1 or a.cpus < 1:
        p.error("need --nodes >= 1, --cpus >= 1 and a command after --")
    if os.environ.get(INNER_FLAG) != "1":
        enter_namespaces(argv)
    return inner(a)


if __name__ == "__main__":
    sys.exit(main())
