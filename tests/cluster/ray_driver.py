"""The cluster side of tests/cluster/test_ray_backend.py: run inside loopback_cluster.py
(PRONK_RAY_ADDRESS set), flies the scenarios of scenarios.py through the Ray backend and
writes what came out to OUT:

  actors.json        the actors (pid, node, threads) of the one-per-node pool
  eval.npz           the evaluation set's summaries (compiled-in policy, check on)
  eval_nocheck.npz   the same with set_check(False) on every actor
  kill.npz, kill.json  a batch with the check off during which one actor is SIGKILLed
  idle_kill.json, eval_nocheck_idle_kill.npz  an idle actor SIGKILLed, then set_check(False)
                     and the evaluation set
  traj.npz           one run_traj episode
  fit2/              the tiny `train fit` run, its config saying env.backend "ray" and
                     env.ray_address ADDR (one actor per node: 2)
  fit1/              the same run through one actor (Trainer with RayEnv(actors=1))
  listen.txt         `ss -ltnupH` while the actors were up

    .venv/bin/python tests/cluster/loopback_cluster.py -- .venv/bin/python tests/cluster/ray_driver.py OUT
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenarios as S  # noqa: E402

sys.path.insert(0, S.ROOT)
from train.harness.ray_env import RayEnv  # noqa: E402
from train.robots import HANDSET, HANDSET_TARGET  # noqa: E402

T0 = time.time()


def log(msg: str):
    print(f"[ray_driver] {time.time() - T0:6.1f} s  {msg}", file=sys.stderr, flush=True)


def save(path, summary: dict):
    np.savez(path, **{k: np.asarray(v) for k, v in summary.items()})


def killed_batch(env: RayEnv, out: str):
    """KILL's targets with the check off; slot 0's actor is SIGKILLed once the first chunk is
    back (it still has a chunk queued), so that chunk is re-run on its replacement."""
    before = env.actors()
    victim = before[0]["pid"]
    state = {"killed": False, "progress": []}

    def kill_once(done, total):
        state["progress"].append([done, total])
        if not state["killed"]:
            log(f"SIGKILL to actor pid {victim} (the raylet reports the worker's death)")
            os.kill(victim, signal.SIGKILL)
            state["killed"] = True

    env.set_check(False)
    env.on_chunk = kill_once
    s = env.run(S.targets(S.KILL), None, 2)
    env.on_chunk = None
    env.set_check(True)
    save(os.path.join(out, "kill.npz"), s)
    info = {"victim": victim, "replaced": env.replaced, "reruns": env.reruns, "progress": state["progress"]}
    info.update(before=before, after=env.actors())
    with open(os.path.join(out, "kill.json"), "w") as f:
        json.dump(info, f)


def idle_kill(env: RayEnv, out: str):
    """An idle actor SIGKILLed, then set_check(False): the knob call finds it dead and
    replaces it (with the new value); the evaluation set with the check off follows."""
    victim = env.actors()[1]["pid"]
    replaced = env.replaced
    log(f"SIGKILL to idle actor pid {victim}")
    os.kill(victim, signal.SIGKILL)
    env.set_check(False)
    save(os.path.join(out, "eval_nocheck_idle_kill.npz"), env.run(S.targets(S.EVAL), None, 2))
    env.set_check(True)
    with open(os.path.join(out, "idle_kill.json"), "w") as f:
        json.dump({"victim": victim, "replaced": env.replaced - replaced, "after": env.actors()}, f)


def pool_scenarios(addr: str, out: str):
    env = RayEnv("go1", address=addr, kind="real", quiet=True)
    log("connected, actors up")
    with open(os.path.join(out, "actors.json"), "w") as f:
        json.dump(env.actors(), f)
    with open(os.path.join(out, "listen.txt"), "w") as f:
        f.write(subprocess.run(["ss", "-ltnupH"], capture_output=True, text=True).stdout)
    t = S.targets(S.EVAL)
    save(os.path.join(out, "eval.npz"), env.run(t, None, 2))
    env.set_check(False)
    save(os.path.join(out, "eval_nocheck.npz"), env.run(t, None, 2))
    env.set_check(True)
    log("evaluation set, check on and off")
    cols, summ = env.run_traj(HANDSET_TARGET, HANDSET, 1)
    save(os.path.join(out, "traj.npz"), {**cols, **{"s_" + k: v for k, v in summ.items()}})
    killed_batch(env, out)
    log("batch with a killed actor")
    idle_kill(env, out)
    log("knob call with a dead actor")
    env.close()


def fit(addr: str, run_dir: str, actors: int | None):
    """The tiny fit as `python -m train fit ARGS --backend ray --ray-address ADDR` parses it;
    actors None: the env from the config (one actor per node), else RayEnv(actors=...)."""
    from train.learn.runner import Trainer, build_parser, config_from_args

    argv = S.fit_args(run_dir) + ["--algo", "search-distill", "--backend", "ray", "--ray-address", addr]
    cfg = config_from_args(build_parser("fit").parse_args(argv))
    assert cfg["env"]["backend"] == "ray" and cfg["env"]["ray_address"] == addr
    env = None if actors is None else RayEnv("go1", addr, kind="real", actors=actors, cpus_per_actor=1)
    tr = Trainer(cfg, run_dir, quiet=True, env=env)
    assert isinstance(tr.env, RayEnv) and len(tr.env.actors()) == (actors or 2)
    tr.train(cfg["episodes"])
    tr.env.close()


def main() -> int:
    out = sys.argv[1]
    addr = os.environ["PRONK_RAY_ADDRESS"]
    os.makedirs(out, exist_ok=True)
    pool_scenarios(addr, out)
    fit(addr, os.path.join(out, "fit2"), None)
    log("train fit --backend ray (2 actors)")
    fit(addr, os.path.join(out, "fit1"), 1)
    log("the same run on 1 actor")
    return 0


if __name__ == "__main__":
    sys.exit(main())
