"""`python -m train jumps` (train/analysis/evaluate.py): bad --max-shorten input is refused with a clear
message before anything runs, and a real-env run writes the `scale` column (1 for jumps flown
as commanded, < 1 for a refused flat jump the firmware was allowed to shorten), and a step
target no static scene realises is reported rejected (no_static_scene) without being flown."""

import csv

import pytest

from train.analysis.evaluate import main_jumps
from train.harness.envlib import lib_available


def _targets(tmp_path, rows):
    p = tmp_path / "in.csv"
    p.write_text("dx,dy,dz,droll,dpitch,dyaw\n" + "".join(",".join(map(str, r)) + "\n" for r in rows))
    return str(p)


@pytest.mark.parametrize(
    "extra, msg",
    [
        (["--max-shorten", "0.9"], "outside [0, 0.75]"),
        (["--max-shorten", "-0.1"], "outside [0, 0.75]"),
        (["--max-shorten", "0.2", "--policy", "policy/go1"], "needs the compiled-in policy"),
        (["--max-shorten", "0.2", "--env", "fake"], "needs the real environment"),
    ],
)
def test_bad_max_shorten_is_refused(tmp_path, extra, msg):
    out = tmp_path / "out.csv"
    with pytest.raises(SystemExit) as e:
        main_jumps(["--targets", _targets(tmp_path, [[0.3, 0, 0, 0, 0, 0]]), "--out", str(out)] + extra)
    assert msg in str(e.value)
    assert not out.exists()


@pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")
def test_scale_column(tmp_path):
    # 0.3 m forward flies as commanded; 0.9 m forward is refused at full length and flown
    # shorter with max_shorten 0.25 (the shipped policy; tests/hil/test_transport.py)
    out = tmp_path / "out.csv"
    assert (
        main_jumps(
            [
                "--targets",
                _targets(tmp_path, [[0.3, 0, 0, 0, 0, 0], [0.9, 0, 0, 0, 0, 0]]),
                "--out",
                str(out),
                "--max-shorten",
                "0.25",
                "--threads",
                "1",
            ]
        )
        == 0
    )
    rows = list(csv.DictReader(open(out)))
    assert [r["result"] for r in rows] == ["landed", "landed"]
    assert float(rows[0]["scale"]) == 1.0
    assert 0.75 <= float(rows[1]["scale"]) < 1.0
    assert float(rows[1]["xy_err"]) > 0.02  # the shortfall counts against the commanded target


@pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")
def test_step_without_static_scene_is_not_flown(tmp_path, capsys):
    # (0.3, 0, -0.2): the landing footprint overlaps the start footprint, so no box edge can lie
    # between them; the env used to build the step anyway and the robot, half off the box,
    # fell before jumping.  It is reported rejected / no_static_scene and nothing is flown.
    # (0.7, 0, -0.2) has a scene and reaches the firmware (which refuses it with a check reason
    # of its own: which one depends on the shipped policy's plan).
    out = tmp_path / "out.csv"
    assert (
        main_jumps(
            [
                "--targets",
                _targets(tmp_path, [[0.3, 0, -0.2, 0, 0, 0], [0.7, 0, -0.2, 0, 0, 0]]),
                "--out",
                str(out),
                "--threads",
                "1",
            ]
        )
        == 0
    )
    rows = list(csv.DictReader(open(out)))
    assert (rows[0]["result"], rows[0]["reason"]) == ("rejected", "no_static_scene")
    assert rows[1]["result"] == "rejected"
    assert rows[1]["reason"] in (
        "step_clearance",
        "workspace",
        "joint_limit",
        "velocity_limit",
        "torque_limit",
        "ballistic",
    )
    assert float(rows[0]["x"]) == 0.0 and float(rows[0]["pitch"]) == 0.0
    assert "1 of the rejected are step targets no static scene realises" in capsys.readouterr().out
