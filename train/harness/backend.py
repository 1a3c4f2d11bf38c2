"""Which environment pool a command flies on: `--backend local` (this process's
libpronk_env.so pool, envlib.make_env) or `--backend ray` (ray_env.RayEnv: the same
interface over Ray actors, docs/cluster.md).  Ray is imported only for the latter."""

from __future__ import annotations

from .envlib import lib_available, lib_path
from .envlib import make_env as make_local_env

BACKENDS = ("local", "ray")


def make_env(
    robot: str = "go1",
    n_threads: int = 2,
    kind: str = "auto",
    quiet: bool = False,
    backend: str = "local",
    ray_address: str | None = None,
):
    """envlib.make_env's env (kind "real" | "fake" | "auto") on the chosen backend.  "ray":
    actors on the cluster at ray_address (None: a loopback-only Ray instance started here
    with n_threads CPUs), every actor flying `kind` resolved here."""
    if backend == "local":
        return make_local_env(robot, n_threads, kind, quiet=quiet)
    if backend not in BACKENDS:
        raise ValueError(f"unknown env backend {backend!r} (one of {BACKENDS})")
    if kind not in ("auto", "real", "fake"):
        raise ValueError(f"unknown env kind {kind!r}")
    real = kind == "real" or (kind == "auto" and lib_available())
    if not real and not quiet:
        print(
            f"[backend] NOTICE: {lib_path()} not found or fake requested: the Ray actors fly the "
            "analytic TEST DOUBLE train.fake_env (numbers are not physical)"
        )
    from .ray_env import RayEnv

    return RayEnv(robot, ray_address, n_threads, "real" if real else "fake", quiet=quiet)


def add_backend_args(p, default: str | None = "local"):
    """--backend local|ray and --ray-address on an argparse parser (default None: the
    caller's config decides)."""
    p.add_argument(
        "--backend",
        choices=BACKENDS,
        default=default,
        help="local: this machine's pool; ray: Ray actors (docs/cluster.md)",
    )
    p.add_argument(
        "--ray-address",
        default=None,
        metavar="ADDR",
        help="--backend ray: a running cluster (HOST:PORT or auto); default: a loopback-only "
        "Ray instance started here with --threads CPUs",
    )
