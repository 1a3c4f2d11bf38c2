"""Weight exporter: PolicyNet -> policy.onnx + generated C source/header + metadata.json.

    python -m train export --robot go1 --ckpt runs/x/policy.pt --out policy/go1
    python -m train export --random --seed 1 --hidden 32,32 --robot go1 --name testnet --out policy/testnet

Python API:
    export_policy(model, robot, out_dir, metadata, name=None, opset=17) -> dict
    random_policy(seed, hidden=(32, 32), raw_clip=5.0) -> PolicyNet
    policy_from_checkpoint(path) -> (PolicyNet, checkpoint_metadata: dict)
    main_export(argv) -> int   (the ``export`` subcommand)

Files written into out_dir (name defaults to robot):
    policy.onnx          input "obs" [N, 10] float32, output "raw" [N, 13] float32, opset 17,
                         normalisation included; metadata_props pk_name, pk_robot, pk_policy_abi,
                         pk_raw_clip, pk_weights_sha256
    pk_policy_<name>.c   const float arrays (%.9g, float32 round-trips) and ``const pk_mlp_t
                         pk_policy_<name>`` (firmware/core/include/pronk/pk_policy.h)
    pk_policy_<name>.h   sizes, ABI, raw_clip, hash macros; ``extern const pk_mlp_t pk_policy_<name>;``
    metadata.json        caller's metadata (config, episodes, wall time, machine, git commit) plus
                         an "export" block; sorted keys
The .c/.h/.onnx depend only on the weights (no timestamps, no paths): the same weights give
byte-identical files.

Weights hash (``pk_weights_sha256``, ``PK_POLICY_<NAME>_HASH``): SHA-256 over the little-endian
bytes of int32 [abi, n_layers, sizes[0..n_layers]] followed by float32 W0 (row-major [out][in]),
b0, W1, b1, ..., obs_mean [10], obs_std [10], raw_clip.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import io
import json
import os
import platform
import re
import struct
import subprocess
import sys
import time
import warnings
from collections.abc import Sequence

import numpy as np
import torch

from .contracts import integer, robot_names
from .policy_net import ACT_DIM, OBS_DIM, PolicyNet

# pk_policy.h's PK_POLICY_ABI, PK_MLP_MAX_LAYERS, PK_MLP_MAX_WIDTH and the robots of
# firmware/core/robots/, exported by libpronk_env
PK_POLICY_ABI = integer("policy_abi")
PK_MLP_MAX_LAYERS = integer("mlp_max_layers")
PK_MLP_MAX_WIDTH = integer("mlp_max_width")
ROBOTS = robot_names()
GENERATOR = "train/export.py"
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_NAME_RE = re.compile(r"^[a-z][a-z0-9_]*$")


# --------------------------------------------------------------------------------------------
# weights -> plain float32 arrays
# --------------------------------------------------------------------------------------------
def mlp_arrays(model: PolicyNet) -> dict:
    """Float32 numpy copies of what the firmware needs.

    Returns {"sizes": [in, h1, ..., out], "W": [array [out, in]], "b": [array [out]],
             "obs_mean": [10], "obs_std": [10], "raw_clip": float32}.
    """
    lin = model.linear_layers()
    W = [ly.weight.detach().cpu().to(torch.float32).numpy().copy() for ly in lin]
    b = [ly.bias.detach().cpu().to(torch.float32).numpy().copy() for ly in lin]
    sizes = [int(W[0].shape[1])] + [int(w.shape[0]) for w in W]
    arr = {
        "sizes": sizes,
        "W": W,
        "b": b,
        "obs_mean": model.obs_mean.detach().cpu().to(torch.float32).numpy().copy(),
        "obs_std": model.obs_std.detach().cpu().to(torch.float32).numpy().copy(),
        "raw_clip": np.float32(float(model.raw_clip)),
    }
    _check_arrays(arr)
    return arr


def _check_arrays(a: dict) -> None:
    s = a["sizes"]
    n = len(s) - 1
    if not 1 <= n <= PK_MLP_MAX_LAYERS:
        raise ValueError(f"{n} affine layers; the firmware allows 1..{PK_MLP_MAX_LAYERS}")
    if s[0] != OBS_DIM or s[-1] != ACT_DIM:
        raise ValueError(f"network maps {s[0]} -> {s[-1]}, firmware needs {OBS_DIM} -> {ACT_DIM}")
    if max(s) > PK_MLP_MAX_WIDTH:
        raise ValueError(f"layer width {max(s)} > PK_MLP_MAX_WIDTH {PK_MLP_MAX_WIDTH}")
    for i in range(n):
        if a["W"][i].shape != (s[i + 1], s[i]) or a["b"][i].shape != (s[i + 1],):
            raise ValueError(f"layer {i} shape mismatch")
    vals = a["W"] + a["b"] + [a["obs_mean"], a["obs_std"], np.array([a["raw_clip"]])]
    if not all(np.all(np.isfinite(v)) for v in vals):
        raise ValueError("non-finite weight, normalisation or raw_clip")
    if not np.all(a["obs_std"] > 0) or not a["raw_clip"] > 0:
        raise ValueError("obs_std and raw_clip must be > 0")


def weights_hash(a: dict, abi: int = PK_POLICY_ABI) -> str:
    """SHA-256 hex of the canonical weight bytes (see module docstring)."""
    h = hashlib.sha256()
    s = a["sizes"]
    h.update(struct.pack("<%di" % (2 + len(s)), abi, len(s) - 1, *s))
    for W, b in zip(a["W"], a["b"]):
        h.update(np.ascontiguousarray(W, dtype="<f4").tobytes())
        h.update(np.ascontiguousarray(b, dtype="<f4").tobytes())
    h.update(np.ascontiguousarray(a["obs_mean"], dtype="<f4").tobytes())
    h.update(np.ascontiguousarray(a["obs_std"], dtype="<f4").tobytes())
    h.update(np.asarray([a["raw_clip"]], dtype="<f4").tobytes())
    return h.hexdigest()


# --------------------------------------------------------------------------------------------
# C generation
# --------------------------------------------------------------------------------------------
def c_float(v) -> str:
    """C literal of a float32 value: %.9g (round-trips float32) + 'f'; always a valid constant."""
    v = float(np.float32(v))
    if not np.isfinite(v):
        raise ValueError("non-finite value cannot be exported")
    s = "%.9g" % v
    if "." not in s and "e" not in s:
        s += ".0"
    return s + "f"


def _c_array_body(v: np.ndarray, per_line: int = 8, indent: str = "    ") -> str:
    flat = [c_float(x) for x in np.asarray(v, dtype=np.float32).reshape(-1)]
    lines = [indent + ", ".join(flat[i : i + per_line]) + "," for i in range(0, len(flat), per_line)]
    return "\n".join(lines)


def _macs(sizes: Sequence[int]) -> int:
    return sum(sizes[i] * sizes[i + 1] for i in range(len(sizes) - 1))


def _params(sizes: Sequence[int]) -> int:
    return sum(sizes[i] * sizes[i + 1] + sizes[i + 1] for i in range(len(sizes) - 1))


def render_h(name: str, robot: str, a: dict, digest: str) -> str:
    N = "PK_POLICY_" + name.upper()
    s = a["sizes"]
    arch = "-".join(str(x) for x in s)
    return f"""/* pk_policy_{name}.h - GENERATED by {GENERATOR}; do not edit, regenerate.
 * Policy network "{name}" for robot {robot}: MLP {arch}, ELU hidden, linear output.
 * Contract and forward pass: pronk/pk_policy.h, firmware/core/src/pk_policy.c. */
#ifndef {N}_H
#define {N}_H

#include "pronk/pk_policy.h"

#define {N}_ABI      {PK_POLICY_ABI}          /* PK_POLICY_ABI it was generated for */
#define {N}_N_LAYERS {len(s) - 1}          /* affine layers */
#define {N}_SIZES    {{ {", ".join(str(x) for x in s)} }}
#define {N}_N_PARAMS {_params(s)}       /* weights + biases */
#define {N}_MACS     {_macs(s)}       /* multiply-adds per forward pass */
#define {N}_RAW_CLIP {c_float(a["raw_clip"])}     /* raw outputs clipped to [-c, c] */
#define {N}_ROBOT    "{robot}"
#define {N}_HASH     "{digest}"   /* sha256 of the weight bytes */

extern const pk_mlp_t pk_policy_{name};

#endif
"""


def render_c(name: str, robot: str, a: dict, digest: str) -> str:
    N = "PK_POLICY_" + name.upper()
    s = a["sizes"]
    n = len(s) - 1
    arch = "-".join(str(x) for x in s)
    out = [
        f"""/* pk_policy_{name}.c - GENERATED by {GENERATOR}; do not edit, regenerate.
 * Policy network "{name}" for robot {robot}: MLP {arch}, ELU hidden, linear output,
 * {_params(s)} parameters, {_macs(s)} multiply-adds.  Weights sha256 {digest}.
 * Units: obs [m, rad, quaternion], raw outputs dimensionless in [-raw_clip, raw_clip]. */
#include "pk_policy_{name}.h"

#if {N}_ABI != PK_POLICY_ABI
#error "pk_policy_{name} was generated for another PK_POLICY_ABI: regenerate it with train/export.py"
#endif
"""
    ]
    for i in range(n):
        act = "ELU" if i < n - 1 else "linear (output)"
        out.append(f"""
/* layer {i}: {s[i]} -> {s[i + 1]}, {act}; W row-major [out {s[i + 1]}][in {s[i]}] */
static const float pk_policy_{name}_W{i}[{s[i + 1] * s[i]}] = {{
{_c_array_body(a["W"][i])}
}};
static const float pk_policy_{name}_b{i}[{s[i + 1]}] = {{
{_c_array_body(a["b"][i])}
}};
""")
    pad = PK_MLP_MAX_LAYERS - n
    sizes = ", ".join([str(x) for x in s] + ["0"] * pad)
    Ws = ", ".join([f"pk_policy_{name}_W{i}" for i in range(n)] + ["0"] * pad)
    bs = ", ".join([f"pk_policy_{name}_b{i}" for i in range(n)] + ["0"] * pad)
    mean = ", ".join(c_float(x) for x in a["obs_mean"])
    std = ", ".join(c_float(x) for x in a["obs_std"])
    out.append(f"""
const pk_mlp_t pk_policy_{name} = {{
    {N}_ABI,
    {N}_N_LAYERS,
    {{ {sizes} }},
    {{ {Ws} }},
    {{ {bs} }},
    /* obs_mean [{OBS_DIM}]: dx dy dz [m], droll dpitch dyaw [rad], qw qx qy qz */
    {{ {mean} }},
    /* obs_std [{OBS_DIM}] */
    {{ {std} }},
    {N}_RAW_CLIP,
    {N}_HASH
}};
""")
    return "".join(out)


# --------------------------------------------------------------------------------------------
# ONNX
# --------------------------------------------------------------------------------------------
def onnx_bytes(model: PolicyNet, props: dict[str, str], opset: int = 17) -> bytes:
    """Serialized ONNX of model.forward: "obs" [N, 10] -> "raw" [N, 13], normalisation included."""
    import onnx

    m = copy.deepcopy(model).cpu().float().eval()
    buf = io.BytesIO()
    kw = dict(
        input_names=["obs"],
        output_names=["raw"],
        opset_version=opset,
        dynamic_axes={"obs": {0: "N"}, "raw": {0: "N"}},
        do_constant_folding=True,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with torch.no_grad():
            try:
                torch.onnx.export(m, (torch.zeros(1, OBS_DIM),), buf, dynamo=False, **kw)
            except TypeError:  # torch without the dynamo switch
                torch.onnx.export(m, (torch.zeros(1, OBS_DIM),), buf, **kw)
    proto = onnx.load_from_string(buf.getvalue())
    del proto.metadata_props[:]
    for k in sorted(props):
        e = proto.metadata_props.add()
        e.key, e.value = k, str(props[k])
    proto.doc_string = "pronk jump policy (train/export.py)"
    onnx.checker.check_model(proto)
    return proto.SerializeToString(deterministic=True)


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------
def _write_if_changed(path: str, data: bytes) -> None:
    """Write atomically; keep the file (and its mtime) when the bytes are already identical."""
    try:
        with open(path, "rb") as f:
            if f.read() == data:
                return
    except FileNotFoundError:
        pass
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def export_policy(
    model: PolicyNet,
    robot: str,
    out_dir: str,
    metadata: dict | None = None,
    name: str | None = None,
    opset: int = 17,
) -> dict:
    """Write policy.onnx, pk_policy_<name>.c/.h and metadata.json into out_dir.

    model     a PolicyNet (any device; exported in float32 on CPU; log_std is not exported)
    robot     "go1" or "aliengo" (recorded; action ranges come from the firmware robot struct)
    metadata  JSON-able dict from the caller: config, episodes, wall_time_s, machine, git_commit...
    name      C symbol suffix, default robot -> ``pk_policy_<name>``
    Returns {"name", "robot", "sizes", "weights_sha256", "files": {kind: path}}.
    """
    if robot not in ROBOTS:
        raise ValueError(f"unknown robot {robot!r}; expected one of {ROBOTS}")
    name = name or robot
    if not _NAME_RE.match(name):
        raise ValueError(f"name {name!r} must be a C identifier suffix [a-z][a-z0-9_]*")
    a = mlp_arrays(model)
    digest = weights_hash(a)
    os.makedirs(out_dir, exist_ok=True)
    files = {
        "onnx": os.path.join(out_dir, "policy.onnx"),
        "c": os.path.join(out_dir, f"pk_policy_{name}.c"),
        "h": os.path.join(out_dir, f"pk_policy_{name}.h"),
        "metadata": os.path.join(out_dir, "metadata.json"),
    }
    props = {
        "pk_name": name,
        "pk_robot": robot,
        "pk_policy_abi": str(PK_POLICY_ABI),
        "pk_raw_clip": "%.9g" % float(a["raw_clip"]),
        "pk_weights_sha256": digest,
    }
    _write_if_changed(files["onnx"], onnx_bytes(model, props, opset))
    _write_if_changed(files["c"], render_c(name, robot, a, digest).encode())
    _write_if_changed(files["h"], render_h(name, robot, a, digest).encode())
    info = {
        "name": name,
        "robot": robot,
        "abi": PK_POLICY_ABI,
        "sizes": a["sizes"],
        "activation": "elu",
        "raw_clip": float(a["raw_clip"]),
        "weights_sha256": digest,
        "onnx_opset": opset,
        "multiply_adds": _macs(a["sizes"]),
        "files": sorted(os.path.basename(p) for p in files.values()),
    }
    meta = dict(metadata or {})
    meta["export"] = info
    _write_if_changed(
        files["metadata"], (json.dumps(meta, indent=2, sort_keys=True, default=str) + "\n").encode()
    )
    return {"name": name, "robot": robot, "sizes": a["sizes"], "weights_sha256": digest, "files": files}


class _SplitMix64:
    """Tiny fixed PRNG so generated test weights never depend on torch/numpy RNG versions."""

    def __init__(self, seed: int):
        self.s = seed & 0xFFFFFFFFFFFFFFFF

    def next(self) -> int:
        self.s = (self.s + 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
        return z ^ (z >> 31)

    def uniform(self, n: int, bound: float) -> list[float]:
        """n values uniform in [-bound, bound) (24-bit mantissa steps)."""
        return [((self.next() >> 40) / 16777216.0 * 2.0 - 1.0) * bound for _ in range(n)]


def random_policy(seed: int, hidden: Sequence[int] = (32, 32), raw_clip: float = 5.0) -> PolicyNet:
    """PolicyNet with deterministic random weights: W, b ~ U(+-1/sqrt(fan_in)) on every layer
    (output included, so outputs are O(1) and exercise clipping), default obs normalisation."""
    net = PolicyNet(hidden=tuple(hidden), raw_clip=raw_clip)
    rng = _SplitMix64(seed)
    with torch.no_grad():
        for lin in net.linear_layers():
            n_out, n_in = lin.weight.shape
            bound = 1.0 / (n_in**0.5)
            lin.weight.copy_(
                torch.tensor(rng.uniform(n_out * n_in, bound), dtype=torch.float64)
                .reshape(n_out, n_in)
                .float()
            )
            lin.bias.copy_(torch.tensor(rng.uniform(n_out, bound), dtype=torch.float64).float())
    return net


def _state_dict_config(sd: dict) -> dict:
    """Infer PolicyNet kwargs from a state dict's layer shapes (net.0.weight, net.2.weight, ...)."""
    keys = sorted((int(k.split(".")[1]), k) for k in sd if re.match(r"^net\.\d+\.weight$", k))
    if not keys:
        raise ValueError("state dict has no net.<i>.weight entries (not a PolicyNet)")
    shapes = [tuple(sd[k].shape) for _, k in keys]
    return {"obs_dim": shapes[0][1], "act_dim": shapes[-1][0], "hidden": [s[0] for s in shapes[:-1]]}


def policy_from_checkpoint(path: str) -> tuple[PolicyNet, dict]:
    """Load a PolicyNet from a checkpoint. Accepted forms:
      {"policy": state_dict, "policy_config": PolicyNet.config(), "metadata": {...}}  (preferred)
      {"model" | "actor" | "state_dict": state_dict, ...}, a bare state dict, or a pickled PolicyNet.
    Returns (model, checkpoint metadata dict or {})."""
    try:
        ck = torch.load(path, map_location="cpu", weights_only=True)
    except Exception:  # a pickled module needs the full unpickler; only load trusted files
        ck = torch.load(path, map_location="cpu", weights_only=False)
    if isinstance(ck, PolicyNet):
        return ck.cpu().eval(), {}
    if not isinstance(ck, dict):
        raise ValueError(f"{path}: unsupported checkpoint type {type(ck).__name__}")
    meta = ck.get("metadata") or {}
    sd = None
    for k in ("policy", "model", "actor", "state_dict"):
        if k in ck:
            sd = ck[k]
            break
    if sd is None:
        sd = ck
    if isinstance(sd, PolicyNet):
        return sd.cpu().eval(), dict(meta)
    cfg = dict(ck.get("policy_config") or _state_dict_config(sd))
    cfg.pop("init_raw", None)
    net = PolicyNet(**cfg)
    wanted = set(net.state_dict().keys())
    net.load_state_dict({k: v for k, v in sd.items() if k in wanted}, strict=True)
    return net.eval(), dict(meta)


def _resolve(path: str) -> str:
    return path if os.path.isabs(path) else os.path.join(REPO_ROOT, path)


def pipeline_stages(ckpt: str, _depth: int = 0) -> list[dict]:
    """Every training stage that led to a checkpoint, oldest first, followed through the
    run configs: policy.init = "ckpt" -> that checkpoint (its own episodes and wall time at
    that iteration), "table" -> the warm-start .npz (its episodes, wall time and the table it
    started from).  Each stage: {kind, path, episodes, wall_s, ...}."""
    if _depth > 20:
        raise ValueError("pipeline_stages: init chain too long (a cycle?)")
    ck = torch.load(_resolve(ckpt), map_location="cpu", weights_only=False)
    meta = ck.get("metadata") or {}
    cfg = meta.get("config") or {}
    pc = cfg.get("policy") or {}
    stages: list[dict] = []
    if pc.get("init") == "ckpt" and pc.get("init_ckpt"):
        stages += pipeline_stages(pc["init_ckpt"], _depth + 1)
    elif pc.get("init") == "table" and pc.get("init_table"):
        tab, chain = pc["init_table"], []
        while tab and len(chain) < 20:
            z = np.load(_resolve(tab), allow_pickle=False)
            chain.append(
                {
                    "kind": "warmstart",
                    "path": tab,
                    "episodes": int(z["episodes"]),
                    "wall_s": round(float(z["wall_s"]), 1),
                    **({"cmd": str(z["cmd"])} if "cmd" in z.files else {}),
                }
            )
            tab = str(z["init"]) if "init" in z.files else ""
        stages += chain[::-1]
    stages.append(
        {
            "kind": meta.get("algo", "train"),
            "path": os.path.relpath(_resolve(ckpt), REPO_ROOT),
            "episodes": int(meta.get("episodes", 0)),
            "iterations": int(meta.get("iter", 0)),
            "wall_s": round(float(meta.get("wall_s", 0.0)), 1),
        }
    )
    return stages


def _git_commit() -> str | None:
    try:
        r = subprocess.run(
            ["git", "-C", REPO_ROOT, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10
        )
        return r.stdout.strip() or None if r.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def _machine() -> dict:
    return {
        "node": platform.node(),
        "platform": platform.platform(),
        "processor": platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "torch": torch.__version__,
    }


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m train export",
        description="Export a PolicyNet to ONNX + generated C (policy/<name>/).",
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--ckpt", help="checkpoint written by training (see train/policy_net.py)")
    src.add_argument("--random", action="store_true", help="deterministic random weights (test nets)")
    p.add_argument("--robot", required=True, choices=ROBOTS)
    p.add_argument("--out", required=True, help="output folder, e.g. policy/go1")
    p.add_argument("--name", default=None, help="C symbol suffix (default: the robot)")
    p.add_argument("--seed", type=int, default=1, help="--random: PRNG seed")
    p.add_argument("--hidden", default="32,32", help="--random: hidden widths, e.g. 32,32")
    p.add_argument("--raw-clip", type=float, default=5.0, help="--random: raw clip c")
    p.add_argument("--opset", type=int, default=17)
    return p


def main_export(argv: Sequence[str] | None = None) -> int:
    """CLI of ``python -m train export`` (argv excludes the subcommand). Returns an exit code."""
    args = build_parser().parse_args(argv)
    t0 = time.time()
    if args.random:
        hidden = [int(x) for x in args.hidden.split(",") if x.strip()]
        model = random_policy(args.seed, hidden, args.raw_clip)
        # no machine/commit/time here: the committed test net's metadata stays stable
        meta = {
            "source": "random",
            "config": {"seed": args.seed, "hidden": hidden, "raw_clip": args.raw_clip, "robot": args.robot},
            "episodes": 0,
        }
    else:
        model, ck_meta = policy_from_checkpoint(args.ckpt)
        meta = {"source": "checkpoint", "checkpoint": os.path.relpath(args.ckpt, REPO_ROOT)}
        meta.update(ck_meta)
        meta.setdefault("machine", _machine())
        meta.setdefault("git_commit", _git_commit())
        meta.setdefault("exported_unix_time", round(t0))
        try:
            st = pipeline_stages(args.ckpt)
            meta["pipeline"] = {
                "stages": st,
                "total_episodes": sum(x["episodes"] for x in st),
                "total_wall_s": round(sum(x["wall_s"] for x in st), 1),
            }
        except (OSError, KeyError, ValueError) as e:  # a stage's file is gone: say so
            meta["pipeline"] = {"error": f"incomplete chain: {e}"}
    r = export_policy(model, args.robot, args.out, meta, name=args.name, opset=args.opset)
    if not args.random:  # the torch net beside it: `--policy policy/<robot>` in eval, zeroshot
        torch.save(
            {
                "policy": model.state_dict(),
                "policy_config": model.config(),
                "metadata": {"weights_sha256": r["weights_sha256"], "checkpoint": meta["checkpoint"]},
            },
            os.path.join(args.out, "policy.pt"),
        )
    print(
        f"[export] {r['name']} ({r['robot']}) {'-'.join(map(str, r['sizes']))} "
        f"sha256 {r['weights_sha256'][:16]}... -> {args.out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main_export(sys.argv[1:]))
