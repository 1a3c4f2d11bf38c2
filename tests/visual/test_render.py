"""Smoke test of the offscreen renderer (build/bin/pronk_render, train/analysis/render.py).

A few frames of the Go1 standing, rendered headless (EGL, Mesa surfaceless): in the scene of
a step target the sim core's platform box must show (its colour, lit, covers part of the
frame), in a flat scene it must not (so the check can fail), the target marker (green) must
show in both, and the scene MJCF export (--save-xml) must hold the platform.  A second or two.
"""

from __future__ import annotations

import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

from train.analysis import render  # noqa: E402
from train.contracts import robot_params  # noqa: E402
from train.harness import hil  # noqa: E402
from train.protocol import SETTLE_TICKS  # noqa: E402

SIZE = (320, 180)
STEP = [0.65, -0.08, 0.07, 0, 0, 0]  # a step up the Go1 lands (docs/results.md)
FLAT = [0.3, 0, 0, 0, 0, 0]


def standing(target, n=3) -> render.Jump:
    rb = robot_params("go1")
    ticks = np.arange(SETTLE_TICKS, SETTLE_TICKS + n)
    pos = np.tile([0.0, 0.0, float(rb["stand_height"]) + 0.02], (n, 1))
    return render.Jump(
        "go1",
        np.asarray(target, float),
        ticks,
        pos,
        np.tile([1.0, 0, 0, 0], (n, 1)),
        np.tile(rb["q_stand"], (n, 1)),
        ["stand"] * n,
        title="smoke",
    )


def frames(target) -> np.ndarray:
    sc, ok = hil.scene_numbers("go1", target)
    assert ok, target
    raw = render.render_raw(render.script(standing(target), sc, SIZE, fps=1, slowmo=1000))  # 1 ms a frame
    w, h = SIZE
    assert len(raw) == 3 * w * h * 3, len(raw)
    return np.frombuffer(raw, np.uint8).reshape(3, h, w, 3).astype(int)


def share(img, pred) -> float:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return float(np.mean(pred(r, g, b)))


def box_coloured(r, g, b):  # the platform's rgba 0.55 0.45 0.35, lit: brown, r > g > b
    return (r - g > 12) & (g - b > 12) & (r > 60)


def green(r, g, b):
    return (g - r > 60) & (g - b > 60)


def main() -> int:
    step, flat = frames(STEP), frames(FLAT)
    assert np.ptp(step[0]) > 100, "a uniform frame: nothing was drawn"
    s_box, f_box = share(step[0], box_coloured), share(flat[0], box_coloured)
    s_tg, f_tg = share(step[0], green), share(flat[0], green)
    print(
        "step scene: box %.1f %% of the pixels, target %.2f %%; flat scene: box %.1f %%, "
        "target %.2f %%" % (100 * s_box, 100 * s_tg, 100 * f_box, 100 * f_tg)
    )
    assert s_box > 0.05, "the step box does not show"
    assert f_box < 0.005, "box-coloured pixels in a flat scene: the box check cannot fail"
    assert s_tg > 1e-4 and f_tg > 1e-4, "the target marker does not show"
    lower = slice(SIZE[1] // 2, None)  # below the overlay text (the tick changes)
    assert np.array_equal(step[0][lower], step[1][lower]), "the same pose rendered twice differs"
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "scene.xml")
        render.save_scene_xml("go1", STEP, out)
        xml = open(out).read()
        assert 'name="platform"' in xml and 'name="trunk"' in xml, "scene export lacks the box or robot"
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
