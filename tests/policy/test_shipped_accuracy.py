"""The shipped Go1 policy keeps its documented accuracy.

60 fixed targets (seed 7: 24 flat <= 0.6 m, 12 flat 0.6-0.9 m, 12 step jumps, 12 in-place
twists) through libpronk_env with the compiled-in policy (mode 2, the same code pronk_fw
flies).  policy/go1/accuracy.json holds the numbers measured when the policy was exported
(`python tests/policy/test_shipped_accuracy.py --write`); this test fails when the mean xy
error, the twist yaw error, or the failure / rejection counts get worse by more than 20 %
(plus one jump for the counts, so a single borderline jump cannot flip it).
"""

import json
import os
import sys

import numpy as np

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
sys.path.insert(0, ROOT)
from train.harness.envlib import make_env  # noqa: E402
from train.learn.targets import eval_set  # noqa: E402

DOC = os.path.join(ROOT, "policy", "go1", "accuracy.json")


def targets():
    parts = [
        eval_set("flat-0.6", 24, 7),
        eval_set("flat-0.9", 12, 7),
        eval_set("height-0.75", 12, 7),
        eval_set("twist", 12, 7),
    ]
    return np.concatenate(parts).astype(np.float32)


def measure():
    t = targets()
    s = make_env("go1", 2, kind="real").run(t, None, mode=2)
    r = np.asarray(s["result"]).astype(int)
    ok = r == 0
    tw = ok.copy()
    tw[: 60 - 12] = False
    flat = ok.copy()
    flat[24:] = False
    return {
        "n": int(len(t)),
        "landed": int(ok.sum()),
        "rejected": int(np.sum(r == 1)),
        "failed": int(np.sum(r >= 2)),
        "xy_err_mean_landed": float(np.mean(s["xy_err"][ok])) if ok.any() else None,
        "flat06_xy_err_mean": float(np.mean(s["xy_err"][flat])) if flat.any() else None,
        "twist_yaw_err_mean_deg": float(np.degrees(np.mean(s["yaw_err"][tw]))) if tw.any() else None,
    }


def main():
    m = measure()
    print("shipped policy on the fixed 60:", json.dumps(m))
    if "--write" in sys.argv:
        with open(DOC, "w") as f:
            json.dump(m, f, indent=1, sort_keys=True)
            f.write("\n")
        print("wrote", DOC)
        return
    if not os.path.exists(DOC):
        print("test_shipped_accuracy: no shipped policy (policy/go1/accuracy.json missing): FAIL")
        sys.exit(1)
    with open(DOC) as f:
        d = json.load(f)
    assert m["n"] == d["n"]
    for k in ("xy_err_mean_landed", "flat06_xy_err_mean", "twist_yaw_err_mean_deg"):
        if d.get(k) is not None:
            assert m[k] is not None and m[k] <= 1.2 * d[k] + 1e-9, "%s %.4f > 1.2 x %.4f" % (k, m[k], d[k])
    for k in ("rejected", "failed"):
        assert m[k] <= int(1.2 * d[k]) + 1, "%s %d > 1.2 x %d + 1" % (k, m[k], d[k])
    assert m["landed"] >= int(0.8 * d["landed"]) - 1
    print("test_shipped_accuracy: OK (documented: %s)" % json.dumps(d))


if __name__ == "__main__":
    main()
