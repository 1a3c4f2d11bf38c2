"""The Ray backend (train/harness/ray_env.py) against the local pool: a real two-node Ray
cluster on this machine (loopback_cluster.py: two raylets of 1 CPU in a private network
namespace with only `lo`) flies the evaluation set, a knob, a batch during which an actor is
killed, one trajectory, `train eval` and a two-round `train fit` through 1 and 2 actors
(ray_driver.py); each must equal what the local pool gives bit for bit.  A second probe
starts `--backend ray`'s own instance in the machine's network namespace and checks that it
listens on the loopback only.  Ray missing is a failure, not a skip (requirements.txt)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenarios as S  # noqa: E402

from train.harness.envlib import make_env  # noqa: E402
from train.harness.ray_env import chunk_bounds  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER_TIMEOUT_S = 300
RAY_ENV = {"RAY_USAGE_STATS_ENABLED": "0"}
LOOPBACK = re.compile(r"^(127\.\d+\.\d+\.\d+|\[::ffff:127\.\d+\.\d+\.\d+\]|\[::1\]):\d+$")


def _env() -> dict:
    e = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    return {**e, **RAY_ENV, "PYTHONPATH": S.ROOT}


@pytest.fixture(scope="module", autouse=True)
def cluster_run(tmp_path_factory):
    """Start ray_driver.py on a fresh two-node loopback cluster at the module's start (the
    local references are computed meanwhile); killed at the end if still running (its
    `unshare --kill-child` then ends the namespace and every Ray process in it)."""
    out = str(tmp_path_factory.mktemp("ray_cluster"))
    cmd = [S.PY, os.path.join(HERE, "loopback_cluster.py"), "--nodes", "2", "--cpus", "1"]
    cmd += ["--timeout", str(DRIVER_TIMEOUT_S), "--"]
    cmd += [S.PY, os.path.join(HERE, "ray_driver.py"), out]
    with open(os.path.join(out, "driver.log"), "w") as log:
        proc = subprocess.Popen(cmd, cwd=S.ROOT, env=_env(), stdout=log, stderr=subprocess.STDOUT)
    yield proc, out
    if proc.poll() is None:
        proc.kill()
        proc.wait()


@pytest.fixture(scope="module")
def cluster_out(cluster_run):
    """The driver's output folder once it has finished (a failure shows its log)."""
    proc, out = cluster_run
    try:
        rc = proc.wait(timeout=DRIVER_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = "timeout"
    if rc != 0:
        with open(os.path.join(out, "driver.log")) as f:
            pytest.fail(f"cluster driver failed ({rc}):\n{f.read()[-8000:]}")
    return out


@pytest.fixture(scope="module")
def local_env():
    return make_env("go1", 2, "real")


@pytest.fixture(scope="module")
def local_fit(tmp_path_factory):
    from train.learn.runner import main_fit

    d = str(tmp_path_factory.mktemp("fit_local"))
    main_fit(S.fit_args(d))
    return S.run_dir_state(d)


@pytest.fixture(scope="module")
def local_refs(local_env, local_fit):
    """Everything the driver flies, flown on the local pool (requested before cluster_out,
    so it runs while the driver does)."""
    from train.robots import HANDSET, HANDSET_TARGET

    e = local_env
    ref = {"eval": e.run(S.targets(S.EVAL), None, 2), "kill_check_on": e.run(S.targets(S.KILL), None, 2)}
    e.set_check(False)
    ref["eval_nocheck"] = e.run(S.targets(S.EVAL), None, 2)
    ref["kill"] = e.run(S.targets(S.KILL), None, 2)
    e.set_check(True)
    cols, summ = e.run_traj(HANDSET_TARGET, HANDSET, 1)
    ref["traj"] = {**cols, **{"s_" + k: v for k, v in summ.items()}}
    ref["fit"] = local_fit
    return ref


def _load(path) -> dict:
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def assert_same(a: dict, b: dict):
    assert sorted(a) == sorted(b)
    diff = [k for k in a if not np.array_equal(np.asarray(a[k]), np.asarray(b[k]))]
    assert not diff, f"fields differ: {diff}"


def test_ray_is_the_pinned_version():
    with open(os.path.join(S.ROOT, "requirements.txt")) as f:
        pin = [ln.split("==")[1].strip() for ln in f if ln.startswith("ray==")]
    r = subprocess.run([S.PY, "-c", "import ray; print(ray.__version__)"], capture_output=True, text=True)
    assert r.returncode == 0, f"ray is not installed (requirements.txt): {r.stderr[-500:]}"
    assert pin and r.stdout.strip() == pin[0]


def test_chunks_are_contiguous_and_in_order():
    for n, actors, threads in [(1, 1, 1), (704, 2, 1), (704, 3, 2), (5000, 64, 2), (17, 8, 4)]:
        b = chunk_bounds(n, actors, threads)
        assert b[0][0] == 0 and b[-1][1] == n
        assert all(hi > lo for lo, hi in b) and all(b[i][1] == b[i + 1][0] for i in range(len(b) - 1))
    assert len(chunk_bounds(704, 2, 1)) == 8  # CHUNKS_PER_ACTOR per actor
    assert chunk_bounds(704, 1, 2) == [(0, 176), (176, 352), (352, 528), (528, 704)]
    assert len(chunk_bounds(40, 4, 2)) == 3  # >= MIN_EPISODES_PER_THREAD x threads each
    assert chunk_bounds(0, 2, 1) == []


def test_own_instance_listens_on_loopback_only(tmp_path):
    """`--backend ray` without an address: a Ray instance of its own that binds 127.0.0.1
    only, in the machine's real network namespace; its token stays out of ~/.ray."""
    cmd = ["unshare", "--pid", "--fork", "--kill-child", "--mount-proc"]
    cmd += [S.PY, os.path.join(HERE, "local_probe.py")]
    tmp = tempfile.mkdtemp(prefix="pronk_ray_")  # short: Ray's socket paths are limited
    env = {**_env(), "HOME": str(tmp_path), "RAY_TMPDIR": tmp}
    try:
        r = subprocess.run(cmd, cwd=S.ROOT, env=env, capture_output=True, text=True, timeout=DRIVER_TIMEOUT_S)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    assert r.returncode == 0, r.stderr[-4000:]
    res = json.loads(r.stdout.strip().splitlines()[-1])
    assert res["equal"] and res["threads"] == 2
    local = [ln.split()[4] for ln in res["ours"]]
    assert len(local) >= 4, res["ours"]  # GCS, raylet x 2, the actor
    assert all(LOOPBACK.match(a) for a in local), res["ours"]
    assert res["home_ray"] == []


def test_two_actors_on_two_nodes(local_refs, cluster_out):
    with open(os.path.join(cluster_out, "actors.json")) as f:
        actors = json.load(f)
    assert len(actors) == 2 and len({a["node"] for a in actors}) == 2
    assert all(a["threads"] == 1 for a in actors)


def test_every_ray_service_listens_on_loopback(local_refs, cluster_out):
    with open(os.path.join(cluster_out, "listen.txt")) as f:
        rows = [ln.split() for ln in f if ln.strip()]
    local = [r[4] for r in rows]
    assert any(a.endswith(":26379") for a in local), local  # the GCS is among them
    assert len(local) >= 6, local  # GCS, 2 raylets x 2, the actors' workers
    assert all(LOOPBACK.match(a) for a in local), [a for a in local if not LOOPBACK.match(a)]


def test_eval_set_equals_local(local_refs, cluster_out):
    assert_same(local_refs["eval"], _load(os.path.join(cluster_out, "eval.npz")))


def test_check_knob_reaches_every_actor(local_refs, cluster_out):
    got = _load(os.path.join(cluster_out, "eval_nocheck.npz"))
    assert_same(local_refs["eval_nocheck"], got)
    on = _load(os.path.join(cluster_out, "eval.npz"))
    assert not np.array_equal(on["result"], got["result"])  # the knob changes this set


def test_killed_actor_is_replaced_and_its_chunk_rerun(local_refs, cluster_out):
    with open(os.path.join(cluster_out, "kill.json")) as f:
        k = json.load(f)
    assert k["replaced"] >= 1 and k["reruns"], k
    done = [d for d, _ in k["progress"]]  # the progress count over all actors, chunk by chunk
    assert done == sorted(done) and done[-1] == S.KILL["n"] and {t for _, t in k["progress"]} == {S.KILL["n"]}
    after = {a["pid"] for a in k["after"]}
    assert k["victim"] not in after and len(after) == 2
    assert sorted(a["node"] for a in k["after"]) == sorted(a["node"] for a in k["before"])
    ref, on = local_refs["kill"], local_refs["kill_check_on"]
    assert_same(ref, _load(os.path.join(cluster_out, "kill.npz")))
    # a replacement that lost the knob would refuse some of the re-run episodes
    rerun = np.zeros(len(on["result"]), bool)
    for lo, hi in k["reruns"]:
        rerun[lo:hi] = True
    assert np.any(on["result"][rerun] != ref["result"][rerun])


def test_knob_call_replaces_a_dead_idle_actor(local_refs, cluster_out):
    with open(os.path.join(cluster_out, "idle_kill.json")) as f:
        k = json.load(f)
    assert k["replaced"] == 1 and k["victim"] not in {a["pid"] for a in k["after"]}
    assert_same(local_refs["eval_nocheck"], _load(os.path.join(cluster_out, "eval_nocheck_idle_kill.npz")))


def test_run_traj_equals_local(local_refs, cluster_out):
    assert_same(local_refs["traj"], _load(os.path.join(cluster_out, "traj.npz")))


@pytest.mark.parametrize("run", ["fit2", "fit1"])
def test_search_distill_round_equals_local(local_refs, cluster_out, run):
    """The same seed: the same searched pairs, progress rows and trained weights through 2
    actors on 2 nodes (`train fit --backend ray`) and through 1 actor."""
    local_fit = local_refs["fit"]
    got = S.run_dir_state(os.path.join(cluster_out, run))
    assert got["episodes"] == local_fit["episodes"] >= S.FIT_EPISODES // 2
    assert len(local_fit["rows"]) >= 3  # initial evaluation + 2 rounds
    assert got["rows"] == local_fit["rows"]
    for part in ("data", "weights"):
        assert sorted(got[part]) == sorted(local_fit[part])
        for name, v in local_fit[part].items():
            assert np.array_equal(v, got[part][name]), (part, name)
    assert len(local_fit["data"]["err"]) >= 16  # both rounds' searched pairs
