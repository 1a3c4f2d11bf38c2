"""`--backend local|ray` and `--ray-address` reach the environment factory from every
command that makes an env (train/fit through the config's env.backend, eval, jumps,
warmstart, envelope, region), local by default; an unknown backend is refused.  The
factory is replaced by a stub here (no env, no Ray); tests/cluster flies the real thing."""

import importlib
import os
import subprocess
import sys

import pytest

from train.harness import backend

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDR = "127.0.0.1:1"  # never contacted: the stub stops the command first


class Made(Exception):
    pass


@pytest.fixture
def seen(monkeypatch):
    calls = []

    def stub(*args, **kw):
        calls.append(kw)
        raise Made

    for mod in (
        "train.learn.runner",
        "train.analysis.evaluate",
        "train.learn.warmstart",
        "train.analysis.envelope",
        "train.analysis.region",
    ):
        monkeypatch.setattr(importlib.import_module(mod), "make_env", stub)
    return calls


def _commands(tmp_path):
    out = str(tmp_path / "o")
    return {
        "fit": ("train.learn.runner:main_fit", ["--run-dir", out, "--set", "policy.prior_fit.steps=1"]),
        "eval": ("train.analysis.evaluate:main_eval", ["--set", "flat-0.6", "--n", "2", "--out", out]),
        "warmstart": ("train.learn.warmstart:main_warmstart", ["--out", out + ".npz"]),
        "envelope": ("train.analysis.envelope:main_envelope", ["--out", out, "--n-az", "2", "--policy", ""]),
        "region": ("train.analysis.region:main_region", ["--out", out, "--n-az", "1", "--dists", "0.3"]),
    }


def _run(spec, argv):
    mod, fn = spec.split(":")
    with pytest.raises(Made):
        getattr(importlib.import_module(mod), fn)(argv)


@pytest.mark.parametrize("cmd", ["fit", "eval", "warmstart", "envelope", "region"])
def test_backend_options_reach_the_env_factory(cmd, seen, tmp_path):
    spec, argv = _commands(tmp_path)[cmd]
    _run(spec, argv)
    assert seen[-1]["backend"] == "local" and seen[-1].get("ray_address") is None
    _run(spec, argv + ["--backend", "ray", "--ray-address", ADDR])
    assert seen[-1]["backend"] == "ray" and seen[-1]["ray_address"] == ADDR


def test_fit_takes_the_backend_from_the_config(seen, tmp_path):
    spec, argv = _commands(tmp_path)["fit"]
    _run(spec, argv + ["--set", "env.backend=ray", "--set", f'env.ray_address="{ADDR}"'])
    assert seen[-1]["backend"] == "ray" and seen[-1]["ray_address"] == ADDR


def test_jumps_over_lcm_refuses_the_ray_backend(tmp_path):
    from train.analysis.evaluate import main_jumps

    t = tmp_path / "t.csv"
    t.write_text("dx,dy,dz,droll,dpitch,dyaw\n0.3,0,0,0,0,0\n")
    argv = ["--targets", str(t), "--out", str(tmp_path / "o.csv"), "--transport", "lcm", "--backend", "ray"]
    with pytest.raises(SystemExit, match="inproc"):
        main_jumps(argv)


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        backend.make_env("go1", 1, "fake", quiet=True, backend="mpi")


def test_local_backend_needs_no_ray():
    """With `import ray` made to fail, the commands import and the local backend flies."""
    code = (
        "import sys; sys.modules['ray'] = None\n"
        "import train.learn.runner, train.analysis.evaluate, train.learn.warmstart\n"
        "import train.analysis.envelope, train.analysis.region\n"
        "from train.harness.backend import make_env\n"
        "s = make_env('go1', 1, 'auto', quiet=True).run([[0.3, 0, 0, 0, 0, 0]], None, 2)\n"
        "print(int(s['result'][0]))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0 and r.stdout.strip() == "0", r.stderr[-2000:]
