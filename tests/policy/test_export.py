"""Export round trip of the policy network: torch vs ONNX Runtime vs the generated C.

Run: .venv/bin/python tests/policy/test_export.py   (plain asserts; also collectable by pytest)

For a few networks (deterministic random, training-like init, several depths) the test exports
with train.export.export_policy into build/test/policy/<case>/, compiles the generated C with
firmware/core/src/pk_policy.c into a shared library (strict C99 flags), and checks
  - observations: C pk_policy_obs vs Python target_obs                     <= 1e-6
  - raw outputs on 1000+ targets: torch vs ONNX Runtime vs C pk_mlp_forward <= 1e-5 (each pair)
  - the compiled struct: sizes, raw_clip, obs normalisation, and the SHA-256 recomputed from the
    C arrays == PK_POLICY_<NAME>_HASH == ONNX pk_weights_sha256
  - determinism: same weights (also via a checkpoint and the CLI) -> byte-identical files
  - a 1-ulp weight change changes the hash; malformed nets and names are rejected
"""

from __future__ import annotations

import copy
import ctypes
import hashlib
import math
import os
import shutil
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402
import onnxruntime as ort  # noqa: E402
import torch  # noqa: E402

from train import export as ex  # noqa: E402
from train.policy_net import ACT_DIM, OBS_DIM, TARGET_REGION, PolicyNet, target_obs  # noqa: E402
from train.robots import TARGET_NAMES  # noqa: E402

OUT = os.path.join(ROOT, "build", "test", "policy")
TOL = 1e-5
CC = os.environ.get("CC", "gcc")
FILES = ("policy.onnx", "metadata.json")


class PkMlp(ctypes.Structure):
    """Mirror of pk_mlp_t (pronk/pk_policy.h; PK_MLP_MAX_LAYERS, PK_OBS_DIM from libpronk_env)."""

    _fields_ = [
        ("abi_version", ctypes.c_int),
        ("n_layers", ctypes.c_int),
        ("sizes", ctypes.c_int * (ex.PK_MLP_MAX_LAYERS + 1)),
        ("W", ctypes.POINTER(ctypes.c_float) * ex.PK_MLP_MAX_LAYERS),
        ("b", ctypes.POINTER(ctypes.c_float) * ex.PK_MLP_MAX_LAYERS),
        ("obs_mean", ctypes.c_float * OBS_DIM),
        ("obs_std", ctypes.c_float * OBS_DIM),
        ("raw_clip", ctypes.c_float),
        ("weights_hash", ctypes.c_char_p),
    ]


class PkTarget(ctypes.Structure):
    _fields_ = [(n, ctypes.c_float) for n in TARGET_NAMES]  # pk_target_t (PK_TARGET_FIELDS)


def _case_dir(case: str) -> str:
    d = os.path.join(OUT, case)
    shutil.rmtree(d, ignore_errors=True)
    return d


def _files(d: str, name: str):
    return [os.path.join(d, f) for f in FILES + (f"pk_policy_{name}.c", f"pk_policy_{name}.h")]


def _read(paths):
    out = {}
    for p in paths:
        with open(p, "rb") as f:
            out[os.path.basename(p)] = f.read()
    return out


def build_c(d: str, name: str):
    """Shared library of pk_policy.c + the generated net, compiled with the firmware flags."""
    so = os.path.join(d, f"libpk_policy_{name}.so")
    cmd = [
        CC,
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-O2",
        "-fPIC",
        "-shared",
        "-I" + os.path.join(ROOT, "firmware/core/include"),
        "-I" + os.path.join(ROOT, "msgs"),
        "-I" + d,
        os.path.join(ROOT, "firmware/core/src/pk_policy.c"),
        os.path.join(d, f"pk_policy_{name}.c"),
        "-o",
        so,
        "-lm",
    ]
    subprocess.run(cmd, check=True)
    lib = ctypes.CDLL(so)
    lib.pk_mlp_forward.restype = ctypes.c_int
    lib.pk_mlp_forward.argtypes = [
        ctypes.POINTER(PkMlp),
        ctypes.POINTER(ctypes.c_float),
        ctypes.POINTER(ctypes.c_float),
        ctypes.c_void_p,
    ]
    lib.pk_policy_obs.restype = None
    lib.pk_policy_obs.argtypes = [ctypes.POINTER(PkTarget), ctypes.POINTER(ctypes.c_float)]
    net = PkMlp.in_dll(lib, f"pk_policy_{name}")
    return lib, net


def region_targets(n: int, seed: int = 5) -> np.ndarray:
    """[64 + n, 6]: the corners of the training region, then uniform random targets."""
    lo = np.array([r[0] for r in TARGET_REGION])
    hi = np.array([r[1] for r in TARGET_REGION])
    corners = np.array([[(i >> k) & 1 for k in range(6)] for i in range(64)], dtype=float)
    u = np.random.default_rng(seed).random((n, 6))
    return lo + np.concatenate([corners, u]) * (hi - lo)


def c_obs(lib, targets: np.ndarray) -> np.ndarray:
    out = np.zeros((len(targets), OBS_DIM), dtype=np.float32)
    buf = (ctypes.c_float * OBS_DIM)()
    for i, t in enumerate(targets):
        tg = PkTarget(*[float(v) for v in t])
        lib.pk_policy_obs(ctypes.byref(tg), buf)
        out[i] = np.frombuffer(buf, dtype=np.float32)
    return out


def c_forward(lib, net: PkMlp, obs: np.ndarray) -> np.ndarray:
    out = np.zeros((len(obs), ACT_DIM), dtype=np.float32)
    scratch = (ctypes.c_float * (2 * ex.PK_MLP_MAX_WIDTH))()  # pk_mlp_scratch_t
    o = (ctypes.c_float * ACT_DIM)()
    for i, x in enumerate(obs.astype(np.float32)):
        xi = (ctypes.c_float * OBS_DIM)(*x.tolist())
        rc = lib.pk_mlp_forward(ctypes.byref(net), xi, o, ctypes.cast(scratch, ctypes.c_void_p))
        assert rc == 0, f"pk_mlp_forward returned {rc}"
        out[i] = np.frombuffer(o, dtype=np.float32)
    return out


def c_struct_hash(net: PkMlp) -> str:
    """Recompute the weights hash from the compiled-in arrays (canonical bytes of export.py)."""
    n = net.n_layers
    sizes = [net.sizes[i] for i in range(n + 1)]
    h = hashlib.sha256(struct.pack("<%di" % (n + 3), net.abi_version, n, *sizes))
    for i in range(n):
        W = np.ctypeslib.as_array(net.W[i], shape=(sizes[i + 1] * sizes[i],))
        b = np.ctypeslib.as_array(net.b[i], shape=(sizes[i + 1],))
        h.update(W.astype("<f4").tobytes())
        h.update(b.astype("<f4").tobytes())
    h.update(np.array(net.obs_mean[:], dtype="<f4").tobytes())
    h.update(np.array(net.obs_std[:], dtype="<f4").tobytes())
    h.update(np.array([net.raw_clip], dtype="<f4").tobytes())
    return h.hexdigest()


def models():
    """(case, model) pairs covering depths, widths, init styles and non-default normalisation."""
    a = ex.random_policy(seed=3, hidden=(24, 16, 8), raw_clip=2.5)
    with torch.no_grad():
        a.obs_mean.copy_(torch.linspace(-0.3, 0.4, OBS_DIM))
        a.obs_std.copy_(torch.linspace(0.2, 1.7, OBS_DIM))
    torch.manual_seed(0)
    b = PolicyNet(hidden=(64, 64), init_raw=[0.1 * (i - 6) for i in range(ACT_DIM)], raw_clip=5.0)
    torch.manual_seed(1)
    c = PolicyNet(hidden=(128, 64, 32, 16, 8), out_gain=1.0)  # 6 affine layers = the maximum
    d = ex.random_policy(seed=11, hidden=(512,))  # widest allowed layer
    return [("rand3", a), ("init64", b), ("deep", c), ("wide", d)]


def check_round_trip(case: str, model: PolicyNet) -> dict:
    name = "t_" + case
    d = _case_dir(case)
    r = ex.export_policy(model, "go1", d, {"case": case}, name=name)
    lib, net = build_c(d, name)

    # compiled-in struct == exported model
    a = ex.mlp_arrays(model)
    assert net.abi_version == ex.PK_POLICY_ABI
    assert [net.sizes[i] for i in range(net.n_layers + 1)] == a["sizes"] == r["sizes"]
    assert np.array_equal(np.array(net.obs_mean[:], dtype=np.float32), a["obs_mean"])
    assert np.array_equal(np.array(net.obs_std[:], dtype=np.float32), a["obs_std"])
    assert np.float32(net.raw_clip) == a["raw_clip"]
    for i in range(net.n_layers):
        n_out, n_in = a["W"][i].shape
        W = np.ctypeslib.as_array(net.W[i], shape=(n_out * n_in,)).reshape(n_out, n_in)
        assert np.array_equal(W, a["W"][i]), f"{case}: W{i} does not round-trip through %.9g"
    hc = c_struct_hash(net)
    assert hc == net.weights_hash.decode() == r["weights_sha256"], (hc, net.weights_hash)

    sess = ort.InferenceSession(r["files"]["onnx"], providers=["CPUExecutionProvider"])
    meta = sess.get_modelmeta().custom_metadata_map
    assert meta["pk_weights_sha256"] == r["weights_sha256"]
    assert meta["pk_policy_abi"] == str(ex.PK_POLICY_ABI) and meta["pk_robot"] == "go1"
    assert [i.name for i in sess.get_inputs()] == ["obs"] and [o.name for o in sess.get_outputs()] == ["raw"]

    targets = region_targets(1000)
    obs_c = c_obs(lib, targets)
    obs_py = np.array([target_obs(*t) for t in targets])
    d_obs = float(np.max(np.abs(obs_c - obs_py)))
    assert d_obs <= 1e-6, f"{case}: pk_policy_obs vs target_obs {d_obs}"

    with torch.no_grad():
        raw_t = model.float().eval()(torch.from_numpy(obs_c)).numpy()
    raw_o = sess.run(["raw"], {"obs": obs_c})[0]
    raw_o1 = np.concatenate([sess.run(["raw"], {"obs": obs_c[i : i + 1]})[0] for i in range(8)])
    raw_c = c_forward(lib, net, obs_c)
    diffs = {
        "torch-onnx": float(np.max(np.abs(raw_t - raw_o))),
        "torch-c": float(np.max(np.abs(raw_t - raw_c))),
        "onnx-c": float(np.max(np.abs(raw_o - raw_c))),
        "onnx1-c": float(np.max(np.abs(raw_o1 - raw_c[:8]))),
        "obs": d_obs,
        "max|raw|": float(np.max(np.abs(raw_t))),
    }
    for k in ("torch-onnx", "torch-c", "onnx-c", "onnx1-c"):
        assert diffs[k] <= TOL, f"{case}: {k} max abs diff {diffs[k]} > {TOL}"
    print(
        f"  {case:8s} {'-'.join(map(str, a['sizes'])):22s} "
        + " ".join(f"{k}={v:.3g}" for k, v in diffs.items())
    )
    return diffs


def test_round_trip():
    for case, model in models():
        check_round_trip(case, model)


def test_determinism_and_checkpoint():
    torch.manual_seed(4)
    m = PolicyNet(hidden=(32, 16), init_raw=[0.05 * i for i in range(ACT_DIM)])
    meta = {"config": {"x": 1}, "episodes": 123}
    d1, d2, d3 = _case_dir("det1"), _case_dir("det2"), _case_dir("det3")
    ex.export_policy(m, "go1", d1, meta, name="go1")
    ex.export_policy(copy.deepcopy(m), "go1", d2, dict(meta), name="go1")
    f1, f2 = _read(_files(d1, "go1")), _read(_files(d2, "go1"))
    assert f1 == f2, "same weights must give byte-identical files"
    # re-export into the same folder: nothing changes
    ex.export_policy(m, "go1", d1, meta, name="go1")
    assert _read(_files(d1, "go1")) == f1

    # checkpoint -> CLI -> same .c/.h/.onnx
    ck = os.path.join(d3, "ck.pt")
    os.makedirs(d3, exist_ok=True)
    torch.save({"policy": m.state_dict(), "policy_config": m.config(), "metadata": meta}, ck)
    assert ex.main_export(["--robot", "go1", "--ckpt", ck, "--out", d3]) == 0
    f3 = _read(_files(d3, "go1"))
    for k in ("policy.onnx", "pk_policy_go1.c", "pk_policy_go1.h"):
        assert f3[k] == f1[k], f"checkpoint export differs in {k}"
    # a bare state dict (architecture inferred from shapes) gives the same bytes too
    torch.save(m.state_dict(), ck)
    m2, _ = ex.policy_from_checkpoint(ck)
    assert ex.weights_hash(ex.mlp_arrays(m2)) == ex.weights_hash(ex.mlp_arrays(m))
    # no timestamps or absolute paths in the generated sources
    for k in ("pk_policy_go1.c", "pk_policy_go1.h"):
        assert ROOT.encode() not in f1[k]
    print("  determinism: byte-identical across exports, copies and checkpoint/CLI")


def test_hash_sensitivity():
    m = ex.random_policy(seed=9, hidden=(16,))
    h0 = ex.weights_hash(ex.mlp_arrays(m))
    with torch.no_grad():
        w = m.linear_layers()[1].weight
        w[3, 5] = float(np.nextafter(np.float32(w[3, 5].item()), np.float32(np.inf)))
    h1 = ex.weights_hash(ex.mlp_arrays(m))
    assert h0 != h1
    with torch.no_grad():
        m.obs_std[2] += 1e-3
    assert ex.weights_hash(ex.mlp_arrays(m)) != h1


def test_float_literals():
    vals = [
        0.0,
        -0.0,
        1.0,
        -2.0,
        0.1,
        1e-45,
        1.17549435e-38,
        3.4028235e38,
        123456789.0,
        float(np.float32(math.pi)),
        1e-7,
    ]
    vals += list(np.random.default_rng(0).standard_normal(2000).astype(np.float32))
    for v in vals:
        s = ex.c_float(v)
        assert s.endswith("f") and ("." in s or "e" in s), s
        back = np.float32(float(s[:-1]))
        assert back == np.float32(v) and math.copysign(1, back) == math.copysign(1, np.float32(v)), (v, s)


def test_shipped_torch_net_matches_the_compiled_one():
    """policy/<robot>/policy.pt (what `--policy policy/<robot>` loads) has exactly the weights
    compiled into the firmware: same SHA-256 as metadata.json and the generated C."""
    import json

    for robot in ("go1", "aliengo"):
        d = os.path.join(ROOT, "policy", robot)
        if not os.path.exists(os.path.join(d, "metadata.json")):
            continue
        net, _ = ex.policy_from_checkpoint(os.path.join(d, "policy.pt"))
        digest = ex.weights_hash(ex.mlp_arrays(net))
        with open(os.path.join(d, "metadata.json")) as f:
            assert json.load(f)["export"]["weights_sha256"] == digest, robot
        with open(os.path.join(d, f"pk_policy_{robot}.h")) as f:
            assert digest in f.read(), robot


def test_rejects():
    def raises(fn):
        try:
            fn()
        except ValueError:
            return True
        return False

    d = _case_dir("rej")
    ok = ex.random_policy(seed=1, hidden=(8,))
    assert raises(lambda: ex.export_policy(ok, "spot", d, {}))
    assert raises(lambda: ex.export_policy(ok, "go1", d, {}, name="Bad-Name"))
    assert raises(lambda: ex.export_policy(PolicyNet(act_dim=12, hidden=(8,)), "go1", d, {}))
    assert raises(lambda: ex.export_policy(PolicyNet(hidden=(513,)), "go1", d, {}))
    assert raises(lambda: ex.export_policy(PolicyNet(hidden=(8,) * 6), "go1", d, {}))
    bad = ex.random_policy(seed=1, hidden=(8,))
    with torch.no_grad():
        bad.obs_std[0] = 0.0
    assert raises(lambda: ex.export_policy(bad, "go1", d, {}))
    bad = ex.random_policy(seed=1, hidden=(8,))
    with torch.no_grad():
        bad.linear_layers()[0].weight[0, 0] = float("nan")
    assert raises(lambda: ex.export_policy(bad, "go1", d, {}))


def main() -> int:
    tests = [(k, v) for k, v in sorted(globals().items()) if k.startswith("test_") and callable(v)]
    for k, fn in tests:
        print(f"[test_export] {k}")
        fn()
    print(f"[test_export] {len(tests)} tests passed (tol {TOL})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
