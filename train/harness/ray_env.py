"""The environment pool on Ray: `RayEnv` has envlib.Env's interface (run, run_traj, set_check,
set_land_min_feet, fields, episodes, is_fake, robot_name, check) over Ray actors, each holding
its own libpronk_env.so pool (`EnvWorker`: an envlib.Env with threads = the CPUs given to it).

    env = RayEnv("go1", address="HEAD:PORT")   # one actor per node, all of the node's CPUs
    s = env.run(targets, actions, 0, 5.0, 2000)  # as Env.run

A batch is cut into contiguous chunks in order; idle actors take the next chunk (at most
`INFLIGHT` queued per actor) and the chunks' summaries are concatenated in order.  Every
episode is a deterministic function of (target, action) and the knobs, so the result does
not depend on the number of actors or on the cut (tests/cluster).  An actor that dies is
replaced on its node (when the node is still alive) and its chunks are run again; the knobs
(set_check, set_land_min_feet) are kept here and given to every actor, new ones included.

No address: a Ray instance is started in this process on the loopback only, with
`cpus` CPUs, no dashboard and token authentication with a fresh token kept in this
process's environment (unless RAY_AUTH_MODE is set).  Ray is imported here only (the local
backend needs no Ray), always with usage stats off.  docs/cluster.md: running on a cluster.
"""

from __future__ import annotations

import math
import os
import secrets
import sys
import time
from collections import deque

import numpy as np

from ..robots import ACTION_DIM, TARGET_DIM
from .envlib import batch_arrays

INFLIGHT = 2  # chunks queued per actor: the next one is there when the current one ends
CHUNKS_PER_ACTOR = 4  # a batch is cut into about this many chunks per actor: load balance and
# a progress count (every cut idles threads at its tail, ~1 % each on 2 threads)
MIN_EPISODES_PER_THREAD = 8  # ... but no chunk smaller than this per thread of the largest actor
MAX_RUNS_PER_CHUNK = 3  # a chunk whose actor died this often is not retried again
LOCAL_OBJECT_STORE_BYTES = 256 * 1024 * 1024  # a locally started instance: results are small
PROGRESS_DELAY_S = 2.0  # a batch's progress bar appears only when it takes longer than this


def import_ray(start_local: bool):
    """Import Ray with usage stats off; start_local: this process will start its own Ray
    instance, which then binds the loopback only (Ray's single-machine mode; must be chosen
    before Ray is first imported)."""
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    if start_local:
        if "RAY_AUTH_MODE" not in os.environ:  # Ray would write a token to ~/.ray otherwise
            os.environ["RAY_AUTH_MODE"] = "token"
            os.environ["RAY_AUTH_TOKEN"] = secrets.token_hex(32)
        if "ray" not in sys.modules:
            os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
        import ray._private.ray_constants as rc

        if rc.ENABLE_RAY_CLUSTER:
            raise RuntimeError(
                "ray_env: Ray was imported before RayEnv could pick its loopback-only mode; "
                "start Ray yourself (docs/cluster.md) and pass its address"
            )
    import ray

    return ray


def init_ray(address: str | None, cpus: int):
    """Connect to the cluster at `address`, or start a loopback-only instance with `cpus`
    CPUs; returns (ray, True when this call started an instance)."""
    ray = import_ray(start_local=address is None)
    if ray.is_initialized():
        return ray, False
    if address is None:
        ray.init(
            address="local",  # a new instance, whatever RAY_ADDRESS says
            num_cpus=int(cpus),
            include_dashboard=False,
            object_store_memory=LOCAL_OBJECT_STORE_BYTES,
            log_to_driver=False,
            configure_logging=False,
        )
        return ray, True
    ray.init(address=address, log_to_driver=False, configure_logging=False)
    return ray, False


class EnvWorker:
    """The body of one actor: an environment pool with `threads` threads (ray.remote wraps
    it in RayEnv; plain here so that workers import this module without Ray at import)."""

    def __init__(self, robot: str, threads: int, kind: str, check: bool, land_min_feet: int):
        from .envlib import make_env

        self.env = make_env(robot, threads, kind, quiet=True)
        self.threads = int(threads)
        if not check:
            self.env.set_check(False)
        self.env.set_land_min_feet(land_min_feet)

    def info(self) -> dict:
        import ray

        return {
            "pid": os.getpid(),
            "node": ray.get_runtime_context().get_node_id(),
            "threads": self.threads,
            "fields": tuple(self.env.fields),
            "traj_cols": tuple(getattr(self.env, "traj_cols", ())),
            "is_fake": bool(getattr(self.env, "is_fake", False)),
        }

    def set_check(self, on: bool):
        self.env.set_check(on)

    def set_land_min_feet(self, n: int):
        self.env.set_land_min_feet(n)

    def run(self, targets, actions, mode, raw_clip, max_ticks, max_shorten) -> dict:
        if max_shorten:
            return self.env.run(targets, actions, mode, raw_clip, max_ticks, max_shorten=max_shorten)
        return self.env.run(targets, actions, mode, raw_clip, max_ticks)

    def echo(self, targets, actions) -> dict:
        """A chunk's round trip without flying it: zero summaries of its size (the per-chunk
        overhead that `python -m train bench-ray` measures)."""
        return {k: np.zeros(len(targets)) for k in self.env.fields}

    def run_traj(self, target, action, mode, raw_clip, max_ticks, max_rows, max_shorten):
        if max_shorten:
            return self.env.run_traj(target, action, mode, raw_clip, max_ticks, max_rows, max_shorten)
        return self.env.run_traj(target, action, mode, raw_clip, max_ticks, max_rows)


def chunk_bounds(n: int, n_actors: int, max_threads: int) -> list[tuple[int, int]]:
    """Contiguous [lo, hi) slices covering 0..n in order: about CHUNKS_PER_ACTOR per actor,
    none below MIN_EPISODES_PER_THREAD episodes per thread of the largest actor."""
    if n <= 0:
        return []
    size = max(MIN_EPISODES_PER_THREAD * max(1, max_threads), math.ceil(n / (CHUNKS_PER_ACTOR * n_actors)))
    return [(lo, min(n, lo + size)) for lo in range(0, n, size)]


class _Slot:
    """One actor place: its spec (node, CPUs), the live handle and what is queued on it."""

    def __init__(self, node: str | None, cpus: int):
        self.node, self.cpus = node, int(cpus)
        self.actor = None
        self.pid = None
        self.inflight = 0
        self.generation = 0  # bumped on every (re)start: stale failures are not replaced twice


class RayEnv:
    """envlib.Env's interface over Ray actors (module docstring)."""

    is_fake = False

    def __init__(
        self,
        robot: str = "go1",
        address: str | None = None,
        cpus: int = 2,
        kind: str = "real",
        actors: int | None = None,
        cpus_per_actor: int | None = None,
        quiet: bool = False,
    ):
        """address: a running cluster ("HOST:PORT" or "auto"); None starts a loopback-only
        instance with `cpus` CPUs.  actors None: one actor per alive node with all of the
        node's CPUs; else `actors` actors of `cpus_per_actor` CPUs each (default: the
        cluster's CPUs shared out) placed by Ray.  kind: "real" or "fake" (the test double)."""
        self.ray, self._owns_ray = init_ray(address, cpus)
        self.robot_name, self.kind, self.quiet = robot, kind, quiet
        self.check, self.land_min_feet = True, 0
        self.episodes = 0
        self.replaced = 0  # actors replaced after dying (all calls)
        self.reruns: list[list[int]] = []  # [lo, hi) of the chunks run again (all calls)
        self.on_chunk = None  # callback(done episodes, batch size) after each chunk (tests)
        self._remote = self.ray.remote(max_restarts=0)(EnvWorker)
        self._slots = self._plan(actors, cpus_per_actor)
        for s in self._slots:
            self._start(s)
        info = self._infos()
        self.fields = info[0]["fields"]
        self.traj_cols = info[0]["traj_cols"]
        self.is_fake = info[0]["is_fake"]
        self.threads = sum(s.cpus for s in self._slots)

    # ------------------------------------------------------------------ actors
    def _alive_nodes(self) -> dict:
        return {n["NodeID"]: n for n in self.ray.nodes() if n.get("Alive")}

    def _plan(self, actors, cpus_per_actor) -> list[_Slot]:
        nodes = self._alive_nodes()
        if actors is None:
            slots = [_Slot(nid, int(n["Resources"].get("CPU", 0))) for nid, n in nodes.items()]
            slots = [s for s in slots if s.cpus > 0]
        else:
            total = int(sum(n["Resources"].get("CPU", 0) for n in nodes.values()))
            per = int(cpus_per_actor or max(1, total // int(actors)))
            slots = [_Slot(None, per) for _ in range(int(actors))]
        if not slots:
            raise RuntimeError("ray_env: the cluster has no node with CPUs")
        return slots

    def _start(self, s: _Slot):
        opts = {"num_cpus": s.cpus}
        if s.node is not None:
            from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

            opts["scheduling_strategy"] = NodeAffinitySchedulingStrategy(s.node, soft=False)
        s.actor = self._remote.options(**opts).remote(
            self.robot_name, s.cpus, self.kind, self.check, self.land_min_feet
        )
        s.generation += 1
        s.inflight = 0
        s.pid = None

    def _infos(self) -> list[dict]:
        """Each actor's info() (waits until all are up); notes their process ids."""
        infos = self.ray.get([s.actor.info.remote() for s in self._slots])
        for s, i in zip(self._slots, infos):
            s.pid = i["pid"]
        return infos

    def actors(self) -> list[dict]:
        """pid, node id and threads of every live actor."""
        return [{k: i[k] for k in ("pid", "node", "threads")} for i in self._infos()]

    def _replace(self, s: _Slot, err: Exception):
        """Actor of slot s died: start a new one on the same node (if it is alive), else drop
        the slot; the caller re-queues its chunks."""
        if not self.quiet:
            print(f"[ray_env] actor pid {s.pid} died ({type(err).__name__}): replaced", file=sys.stderr)
        try:
            self.ray.kill(s.actor, no_restart=True)
        except Exception:
            pass
        if s.node is not None and s.node not in self._alive_nodes():
            self._slots.remove(s)
            if not self._slots:
                raise RuntimeError("ray_env: every actor's node is gone") from err
            return
        self._start(s)
        self.replaced += 1

    def _broadcast(self, method: str, knob: str, value):
        """Set a knob on every actor and keep it here for new ones; a bad value raises its
        ValueError (and is not kept); an actor found dead is replaced, with the new value."""
        calls = [(s, s.generation, getattr(s.actor, method).remote(value)) for s in self._slots]
        dead = []
        for s, gen, ref in calls:
            try:
                self.ray.get(ref)
            except self.ray.exceptions.RayActorError as e:
                dead.append((s, gen, e))
            except self.ray.exceptions.RayTaskError as e:
                raise (e.cause if isinstance(e.cause, Exception) else e) from None
        setattr(self, knob, value)
        for s, gen, e in dead:
            if gen == s.generation and s in self._slots:
                self._replace(s, e)

    # ------------------------------------------------------------------ knobs
    def set_check(self, on: bool):
        """Env.set_check on every actor (and on the ones that replace them)."""
        self._broadcast("set_check", "check", bool(on))

    def set_land_min_feet(self, n: int):
        """Env.set_land_min_feet on every actor (and on the ones that replace them)."""
        self._broadcast("set_land_min_feet", "land_min_feet", int(n))

    # ------------------------------------------------------------------ running
    def run(
        self,
        targets,
        actions=None,
        mode: int = 0,
        raw_clip: float = 5.0,
        max_ticks: int = 2000,
        max_shorten: float = 0.0,
    ) -> dict:
        """As Env.run: n whole jumps, {field: (n,) float64}, in the order of the targets."""
        t, a = batch_arrays(targets, actions, mode)
        n = len(t)
        if not 0.0 <= float(max_shorten) <= 0.75:
            raise ValueError(f"max_shorten {max_shorten} outside [0, 0.75] (PK_SHORTEN_MAX)")
        args = (int(mode), float(raw_clip), int(max_ticks), float(max_shorten))
        parts = self._map(t, a, args)
        self.episodes += n
        if not parts:
            return {k: np.zeros(0, np.float64) for k in self.fields}
        return {k: np.concatenate([p[k] for p in parts]).astype(np.float64) for k in self.fields}

    def _map(self, t, a, args) -> list[dict]:
        """Run the chunks of (t, a) on the actors; their summaries in chunk order."""
        bounds = chunk_bounds(len(t), len(self._slots), max(s.cpus for s in self._slots))
        results: list = [None] * len(bounds)
        queue = deque(range(len(bounds)))
        runs = [0] * len(bounds)
        inflight = {}  # ObjectRef -> (chunk, slot, slot generation)
        bar = self._bar(len(t))
        done = 0
        while queue or inflight:
            self._submit(queue, inflight, bounds, runs, t, a, args)
            ready, _ = self.ray.wait(list(inflight), num_returns=1)
            for ref in ready:
                i, s, gen = inflight.pop(ref)
                s.inflight -= 1
                try:
                    results[i] = self.ray.get(ref)
                except self.ray.exceptions.RayActorError as e:
                    if runs[i] >= MAX_RUNS_PER_CHUNK:
                        raise RuntimeError(f"ray_env: chunk {bounds[i]} lost {runs[i]} actors") from e
                    if gen == s.generation and s in self._slots:
                        self._replace(s, e)
                    queue.appendleft(i)
                    self.reruns.append(list(bounds[i]))
                    continue
                except self.ray.exceptions.RayTaskError as e:
                    raise (e.cause if isinstance(e.cause, Exception) else e) from None
                lo, hi = bounds[i]
                done += hi - lo
                if bar is not None:
                    bar.update(hi - lo)
                    bar.set_postfix(actors=len(self._slots), replaced=self.replaced, refresh=False)
                if self.on_chunk is not None:
                    self.on_chunk(done, len(t))
        if bar is not None:
            bar.close()
        return results

    def _submit(self, queue, inflight, bounds, runs, t, a, args):
        """Give queued chunks to actors with room (least loaded first)."""
        while queue:
            s = min(self._slots, key=lambda x: x.inflight)
            if s.inflight >= INFLIGHT:
                return
            i = queue.popleft()
            lo, hi = bounds[i]
            ref = s.actor.run.remote(t[lo:hi], a[lo:hi], *args)
            inflight[ref] = (i, s, s.generation)
            s.inflight += 1
            runs[i] += 1

    def _bar(self, n: int):
        """One progress bar over all actors for this batch (shown after PROGRESS_DELAY_S)."""
        if self.quiet or n == 0:
            return None
        from tqdm import tqdm

        return tqdm(
            total=n,
            unit="ep",
            leave=False,
            delay=PROGRESS_DELAY_S,
            disable=None,  # a terminal only: no bar lines in logs
            dynamic_ncols=True,
            desc=f"[ray] {len(self._slots)} actors, {sum(s.cpus for s in self._slots)} CPUs",
        )

    def chunk_round_trip(self, n: int, calls: int) -> float:
        """Median seconds of sending an n-episode chunk to the first actor and getting its
        summaries back, nothing flown (EnvWorker.echo)."""
        t, a = np.zeros((n, TARGET_DIM), np.float32), np.zeros((n, ACTION_DIM), np.float32)
        ts = []
        for _ in range(calls):
            t0 = time.perf_counter()
            self.ray.get(self._slots[0].actor.echo.remote(t, a))
            ts.append(time.perf_counter() - t0)
        return float(np.median(ts))

    def run_traj(
        self,
        target,
        action=None,
        mode: int = 0,
        raw_clip: float = 5.0,
        max_ticks: int = 2000,
        max_rows: int = 4000,
        max_shorten: float = 0.0,
    ):
        """As Env.run_traj: one episode with its per-tick trajectory, on the first actor."""
        for _ in range(MAX_RUNS_PER_CHUNK):
            s = self._slots[0]
            gen = s.generation
            try:
                out = self.ray.get(
                    s.actor.run_traj.remote(target, action, mode, raw_clip, max_ticks, max_rows, max_shorten)
                )
            except self.ray.exceptions.RayActorError as e:
                if gen == s.generation:
                    self._replace(s, e)
                continue
            except self.ray.exceptions.RayTaskError as e:
                raise (e.cause if isinstance(e.cause, Exception) else e) from None
            self.episodes += 1
            return out
        raise RuntimeError("ray_env: run_traj lost its actor too often")

    def close(self):
        """Stop the actors (and the Ray instance when this object started it)."""
        for s in getattr(self, "_slots", []):
            try:
                self.ray.kill(s.actor, no_restart=True)
            except Exception:
                pass
        self._slots = []
        if getattr(self, "_owns_ray", False):
            self.ray.shutdown()
            self._owns_ray = False
