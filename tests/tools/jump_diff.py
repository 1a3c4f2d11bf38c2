#!/usr/bin/env python3
"""Jump-by-jump comparison of two trees' libpronk_env.so: did a change alter any jump?

  .venv/bin/python tests/tools/jump_diff.py gen OLD_TREE OUT_DIR    (OLD_TREE built with make)
  .venv/bin/python tests/tools/jump_diff.py check NEW_TREE OUT_DIR

`gen` draws the inputs with OLD_TREE's own train package and records its summaries in OUT_DIR;
`check` re-flies the same inputs with NEW_TREE's library and compares.

Talks to TREE/build/lib/libpronk_env.so through ctypes directly (independent of the train/
package layout). Inputs: OUT_DIR/eval_inputs.npz (2 800 episodes: fixed-seed eval
sets flown by the compiled-in policy, a shortening set, explicit physical actions, Aliengo) and
per-tick trajectories of 24 episodes. Every summary field present in both trees is compared
bit for bit; exit 1 if any jump differs.
"""

import ctypes
import os
import sys

import numpy as np

BASE = None  # the OUT_DIR argument
fp = ctypes.POINTER(ctypes.c_float)
c_int, c_float, c_char_p, c_void_p = ctypes.c_int, ctypes.c_float, ctypes.c_char_p, ctypes.c_void_p


class Lib:
    def __init__(self, tree, robot):
        L = self.L = ctypes.CDLL(os.path.join(tree, "build/lib/libpronk_env.so"))
        L.pke_num_fields.restype = ctypes.c_int
        L.pke_field_name.restype = ctypes.c_char_p
        L.pke_field_name.argtypes = [ctypes.c_int]
        L.pke_create.restype = ctypes.c_void_p
        L.pke_create.argtypes = [
            ctypes.c_char_p,
            ctypes.c_char_p,
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_int,
        ]
        L.pke_set_max_shorten.argtypes = [ctypes.c_void_p, ctypes.c_float]
        L.pke_run.restype = ctypes.c_int
        L.pke_run.argtypes = [
            ctypes.c_void_p,
            ctypes.c_int,
            fp,
            fp,
            ctypes.c_int,
            ctypes.c_float,
            ctypes.c_int,
            fp,
        ]
        L.pke_traj_cols.restype = ctypes.c_int
        L.pke_run_traj.restype = ctypes.c_int
        L.pke_run_traj.argtypes = [
            ctypes.c_void_p,
            fp,
            fp,
            ctypes.c_int,
            ctypes.c_float,
            ctypes.c_int,
            fp,
            ctypes.c_int,
            fp,
        ]
        self.fields = [L.pke_field_name(i).decode() for i in range(L.pke_num_fields())]
        err = ctypes.create_string_buffer(512)
        self.pool = L.pke_create(robot.encode(), os.path.join(tree, "sim_host/models").encode(), 2, err, 512)
        assert self.pool, err.value

    def run(self, t, a, mode, shorten=0.0):
        t = np.ascontiguousarray(t, np.float32)
        a = np.ascontiguousarray(a, np.float32)
        out = np.zeros((len(t), len(self.fields)), np.float32)
        self.L.pke_set_max_shorten(self.pool, float(shorten))
        rc = self.L.pke_run(
            self.pool,
            len(t),
            t.ctypes.data_as(fp),
            a.ctypes.data_as(fp),
            mode,
            5.0,
            2000,
            out.ctypes.data_as(fp),
        )
        assert rc == 0, rc
        return out

    def traj(self, t, a, mode):
        nc = self.L.pke_traj_cols()
        rows = np.zeros((4000, nc), np.float32)
        summ = np.zeros(len(self.fields), np.float32)
        t = np.ascontiguousarray(t, np.float32)
        a = np.ascontiguousarray(a, np.float32)
        n = self.L.pke_run_traj(
            self.pool,
            t.ctypes.data_as(fp),
            a.ctypes.data_as(fp),
            mode,
            5.0,
            2000,
            rows.ctypes.data_as(fp),
            4000,
            summ.ctypes.data_as(fp),
        )
        assert n > 0, n
        return rows[:n]


# (name, robot, mode, max_shorten)
SETS = [
    ("flat-0.6", "go1", 2, 0.0),
    ("flat-0.9", "go1", 2, 0.0),
    ("height", "go1", 2, 0.0),
    ("height-0.75", "go1", 2, 0.0),
    ("twist", "go1", 2, 0.0),
    ("forward", "go1", 2, 0.0),
    ("omni", "go1", 2, 0.0),
    ("shorten", "go1", 2, 0.3),
    ("action", "go1", 1, 0.0),
    ("aliengo", "aliengo", 2, 0.0),
]


def gen(old_tree):
    sys.path.insert(0, old_tree)
    try:
        from train.learn.targets import eval_set
    except ImportError:  # the layout before train/ had sub-packages
        from train.targets import eval_set
    from train.robots import HANDSET, get_robot

    rng = np.random.default_rng(7)
    inp = {}
    sizes = {
        "flat-0.6": 400,
        "flat-0.9": 300,
        "height": 300,
        "height-0.75": 300,
        "twist": 300,
        "forward": 300,
        "omni": 300,
    }
    for k, n in sizes.items():
        inp[k + "_t"] = eval_set(k, n, seed=11)
        inp[k + "_a"] = np.zeros((n, 13), np.float32)
    inp["shorten_t"] = eval_set("flat-0.9", 200, seed=12)
    inp["shorten_a"] = np.zeros((200, 13), np.float32)
    rb = get_robot("go1")
    lo, hi = np.asarray(rb.action_min), np.asarray(rb.action_max)
    a = np.asarray(HANDSET, np.float32) + rng.uniform(-0.08, 0.08, (200, 13)).astype(np.float32) * (hi - lo)
    inp["action_a"] = np.clip(a, lo, hi).astype(np.float32)
    inp["action_t"] = np.tile(np.asarray([0.3, 0, 0, 0, 0, 0], np.float32), (200, 1))
    inp["aliengo_t"] = eval_set("omni", 200, seed=13)
    inp["aliengo_a"] = np.zeros((200, 13), np.float32)
    np.savez(os.path.join(BASE, "eval_inputs.npz"), **inp)
    return inp


def run_all(tree, inp):
    res, libs = {}, {}
    for name, robot, mode, sh in SETS:
        if robot not in libs:
            libs[robot] = Lib(tree, robot)
        L = libs[robot]
        res[name] = (L.fields, L.run(inp[name + "_t"], inp[name + "_a"], mode, sh))
    L = libs["go1"]
    tr = []
    for name in ("flat-0.6", "height", "twist", "forward"):
        for i in range(5):
            tr.append(L.traj(inp[name + "_t"][i], inp[name + "_a"][i], 2))
    for i in range(4):
        tr.append(L.traj(inp["action_t"][i], inp["action_a"][i], 1))
    return res, tr, L.L.pke_traj_cols()


def main():
    global BASE
    if len(sys.argv) != 4 or sys.argv[1] not in ("gen", "check"):
        print(__doc__)
        return 2
    BASE = sys.argv[3]
    os.makedirs(BASE, exist_ok=True)
    if sys.argv[1] == "gen":
        inp = gen(sys.argv[2])
        res, tr, _ = run_all(sys.argv[2], inp)
        for name, (f, out) in res.items():
            np.save(os.path.join(BASE, f"eval_{name}.npy"), out)
            with open(os.path.join(BASE, f"eval_{name}.csv"), "w") as fh:
                fh.write(",".join(f) + "\n")
                for row in out:
                    fh.write(",".join(repr(float(v)) for v in row) + "\n")
        for i, r in enumerate(tr):
            np.save(os.path.join(BASE, f"traj_{i:02d}.npy"), r)
        with open(os.path.join(BASE, "fields.txt"), "w") as fh:
            fh.write(",".join(res["flat-0.6"][0]))
        n = sum(len(o) for _, o in res.values())
        print(f"baseline: {n} episodes, {len(tr)} trajectories")
        return 0
    tree = sys.argv[2]
    inp = dict(np.load(os.path.join(BASE, "eval_inputs.npz")))
    base_fields = open(os.path.join(BASE, "fields.txt")).read().split(",")
    res, tr, _ = run_all(tree, inp)
    bad = 0
    total = 0
    for name, (f, out) in res.items():
        ref = np.load(os.path.join(BASE, f"eval_{name}.npy"))
        common = [x for x in base_fields if x in f]
        missing = [x for x in base_fields if x not in f]
        a = ref[:, [base_fields.index(x) for x in common]].view(np.uint32)
        b = out[:, [f.index(x) for x in common]].view(np.uint32)
        diff = np.any(a != b, axis=1)
        total += len(out)
        bad += int(diff.sum())
        cols = sorted({common[j] for j in np.nonzero(np.any(a != b, axis=0))[0]})
        what = ("fields: " + ",".join(cols)) if cols else ""
        what += ("  MISSING fields: " + ",".join(missing)) if missing else ""
        print(f"{name:12s} {len(out):4d} jumps  {int(diff.sum()):4d} differ  {what}")
    tbad = 0
    for i, r in enumerate(tr):
        ref = np.load(os.path.join(BASE, f"traj_{i:02d}.npy"))
        if ref.shape != r.shape or np.any(ref.view(np.uint32) != r.view(np.uint32)):
            tbad += 1
    print(f"trajectories: {len(tr)} recorded per tick, {tbad} differ")
    print(f"TOTAL {total} jumps, {bad} differ; {'IDENTICAL' if bad == 0 and tbad == 0 else 'DIFFERENT'}")
    return 1 if bad or tbad else 0


if __name__ == "__main__":
    sys.exit(main())
