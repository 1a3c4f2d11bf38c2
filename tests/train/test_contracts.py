"""The C and Python views of the shared contracts agree.

Enumerations (pk_codes.h X-macro lists, the episode outcome PKE_OUTCOME_LIST, the action vector
PK_ACTION_LIST and target fields PK_TARGET_FIELDS of pk_types.h), the named constants (also the
policy's sizes of pk_policy.h) and the robot struct are defined once in C and exported by
libpronk_env; the Python names (train.protocol: RESULT_*, REASONS, SETTLE_TICKS; the outcome
names re-exported by train.learn.reward; train.harness.hil.PHASES; train.robots: get_robot,
ACTION_NAMES, TARGET_NAMES, the dimensions; train.policy_net OBS_DIM / ACT_DIM; train.export's
ABI, MLP limits and robots) must be those exports, and they must be the values real episodes
report.  The LCM message documentation points to
pk_codes.h instead of listing values."""

import ctypes
import os
import re

import numpy as np
import pytest

from train.harness.envlib import lib_available

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
pytestmark = pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")


def _read(path):
    with open(os.path.join(REPO, path)) as f:
        return f.read()


def _header_list(path, macro):
    """Lower-case names of an X(SUFFIX, name) list in a C header (the test's own reading)."""
    src = _read(path)
    body = src[src.index(f"#define {macro}(X)") :]
    body = body[: re.search(r"\n\s*\n", body).start()]
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.DOTALL)
    return tuple(re.findall(r"X\(\s*\w+\s*,\s*(\w+)\s*\)", body))


def test_enums_lib_vs_headers_vs_python():
    from train import protocol
    from train.contracts import enum_names
    from train.harness import hil
    from train.learn import reward

    codes = "firmware/core/include/pronk/pk_codes.h"
    assert enum_names("phase") == _header_list(codes, "PK_PHASE_LIST")
    assert enum_names("result") == _header_list(codes, "PK_RESULT_LIST")
    assert enum_names("reason") == _header_list(codes, "PK_REASON_LIST")
    assert enum_names("outcome") == _header_list("train/env/pke_env.h", "PKE_OUTCOME_LIST")
    assert tuple(hil.PHASES) == enum_names("phase")
    assert tuple(protocol.REASONS) == enum_names("reason")
    assert reward.RESULT_NAMES == dict(enumerate(enum_names("outcome")))
    names = reward.RESULT_NAMES
    assert (
        names[reward.RESULT_LANDED],
        names[reward.RESULT_REJECTED],
        names[reward.RESULT_FAILED],
        names[reward.RESULT_NO_TOUCHDOWN],
    ) == ("landed", "rejected", "failed", "not_settled")
    with pytest.raises(KeyError):
        enum_names("no_such_kind")


def test_constants():
    from train import protocol
    from train.contracts import constant, constants

    assert protocol.SETTLE_TICKS == constant("settle_ticks") == 600
    assert protocol.AFTER_STAND_TICKS == constant("after_stand_ticks")
    assert protocol.REASON_NO_SCENE == constant("reason_no_scene")
    jump_h = _read("firmware/core/include/pronk/pk_jump.h")
    fall = float(re.search(r"#define PK_FALL_ANGLE\s+([0-9.]+)f", jump_h).group(1))
    assert constants()["fall_angle"] == fall


def test_enum_values_in_real_episodes():
    """The names mean what the firmware and the environment report."""
    from train import protocol
    from train.harness import hil
    from train.harness.envlib import Env
    from train.learn import reward
    from train.robots import HANDSET, HANDSET_TARGET

    env = Env("go1", n_threads=1)
    rows, s = env.run_traj(
        np.array(HANDSET_TARGET, np.float32), np.array(HANDSET, np.float32), mode=1, max_ticks=3000
    )
    assert reward.RESULT_NAMES[int(s["result"])] == "landed"
    seq = [hil.PHASES[int(p)] for i, p in enumerate(rows["phase"]) if i == 0 or p != rows["phase"][i - 1]]
    assert seq == ["stand", "check", "thrust", "flight_retract", "flight_extend", "landing", "stand"], seq
    first_move = int(rows["tick"][np.argmax(rows["phase"] != 0)])
    assert first_move == protocol.SETTLE_TICKS  # the command tick is the exported settle ticks
    out = env.run(np.array([[5.0, 0, 0, 0, 0, 0], [0.3, 0, -0.2, 0, 0, 0]], np.float32), None, 2)
    assert [reward.RESULT_NAMES[int(r)] for r in out["result"]] == ["rejected", "rejected"]
    assert protocol.reason_name(out["reason"][0]) == "out_of_envelope"
    assert protocol.reason_name(out["reason"][1]) == "no_static_scene"


def test_score_log_maps_status_results_by_name():
    """pke_score_log (the LCM path's scoring) maps pk_result_t to the outcome by name."""
    from train import protocol
    from train.contracts import enum_value
    from train.harness import hil
    from train.learn import reward

    class M:
        def __init__(self, **kw):
            self.__dict__.update(kw)

    quat, feet = [1.0, 0, 0, 0], [0.2, -0.1, 0.0, 0.2, 0.1, 0.0, -0.2, -0.1, 0.0, -0.2, 0.1, 0.0]
    gt = [
        M(
            tick=k,
            base_pos=[0.01 * (k - 600) if k > 600 else 0.0, 0, 0.3],
            base_quat=quat,
            foot_pos=feet,
            nonfoot_contact=0,
        )
        for k in range(590, 900)
    ]

    def status(res, **kw):
        base = {
            "tick": 600,
            "id": 1,
            "result": enum_value("result", res),
            "reason": 0,
            "scale": 1.0,
            "tick_stand": -1,
        }
        return M(**{**base, **kw})

    refused = hil.summarize(
        {"ground_truth": gt, "jump_status": [status("rejected", reason=enum_value("reason", "joint_limit"))]},
        [0.3, 0, 0, 0, 0, 0],
    )
    assert reward.RESULT_NAMES[int(refused["result"])] == "rejected"
    assert int(refused["reason"]) == enum_value("reason", "joint_limit")
    flying = hil.summarize({"ground_truth": gt, "jump_status": [status("accepted")]}, [0.3, 0, 0, 0, 0, 0])
    assert reward.RESULT_NAMES[int(flying["result"])] == "not_settled"
    landed = hil.summarize(
        {"ground_truth": gt, "jump_status": [status("accepted"), status("landed", tick=650, tick_stand=650)]},
        [0.3, 0, 0, 0, 0, 0],
    )
    assert reward.RESULT_NAMES[int(landed["result"])] == "landed"
    assert landed["tick_end"] == 650 + protocol.AFTER_STAND_TICKS + 1
    assert landed["ach_x"] == pytest.approx(0.01 * (landed["tick_end"] - 600))
    assert landed["xy_err"] == pytest.approx(abs(landed["ach_x"] - 0.3))


def test_robot_lib_vs_robots_py():
    from train.contracts import lib, robot_fields, robot_names, robot_params
    from train.robots import Robot, get_robot

    assert robot_names() == ("go1", "aliengo")
    names = [f[0] for f in robot_fields()]
    hdr = _read("firmware/core/include/pronk/pk_robot.h")
    body = hdr[hdr.index("#define PK_ROBOT_FIELDS(X)") : hdr.index("#define PK_ROBOT_MEMBER_")]
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.DOTALL)
    assert names == re.findall(r"X\(\s*\w+\s*,\s*(\w+)\s*,", body)
    for f in Robot.__dataclass_fields__:
        assert f in names, f
    L = lib()
    for r in robot_names():
        rb, d = get_robot(r), robot_params(r)
        for f in Robot.__dataclass_fields__:
            if f == "name":
                continue
            i = names.index(f)
            n = L.pke_robot_field_count(i)
            raw = (ctypes.c_double * n)()
            assert L.pke_robot_values(r.encode(), i, raw, n) == n
            ours = np.atleast_1d(getattr(rb, f))
            # the Python value is the float32 the firmware flies, spelt as its decimal
            assert np.array_equal(ours.astype(np.float32), np.array(raw[:], np.float32)), (r, f)
            assert np.array_equal(ours, np.atleast_1d(d[f])), (r, f)
        assert d["name"] == r and isinstance(d["touchdown_debounce"], int)
        assert len(d["hip_pos"]) == 12 and len(d["gain_stand"]) == 2
    assert get_robot("go1").stand_height != get_robot("aliengo").stand_height
    with pytest.raises(ValueError):
        robot_params("no_such_robot")


def test_lcm_doc_points_to_pk_codes():
    src = _read("msgs/jump_status_t.lcm")
    for field in ("phase", "result", "reason"):
        line = next(ln for ln in src.splitlines() if re.search(rf"int8_t\s+{field};", ln))
        assert "pk_codes.h" in line, line
        assert not re.search(r"\b\d\s+\w+,", line), "values retyped: " + line


def _header_define(path, name):
    """The integer value of `#define NAME <int>` in a C header (the test's own reading)."""
    return int(re.search(rf"#define {name}\s+(\d+)\b", _read(path)).group(1))


TYPES_H = "firmware/core/include/pronk/pk_types.h"
POLICY_H = "firmware/core/include/pronk/pk_policy.h"


def test_action_and_target_vectors():
    """pk_action_index_t (PK_ACTION_LIST) and pk_target_t (PK_TARGET_FIELDS): the names and
    sizes train.robots, train.policy_net and the learners index by are the exported ones."""
    from train import policy_net, robots
    from train.contracts import enum_names, integer
    from train.learn import targets

    src = _read(TYPES_H)
    body = src[src.index("#define PK_ACTION_LIST(X)") :]
    body = re.sub(r"/\*.*?\*/", "", body[: body.index("pk_action_index_t;")], flags=re.DOTALL)
    suffixes = re.findall(r"X\(\s*(\w+)\s*,\s*\w+\s*\)", body)
    assert suffixes[0] == "T_TH" and suffixes[-1] == "D", suffixes  # PK_A_T_TH = 0 .. PK_A_D
    assert enum_names("action") == _header_list(TYPES_H, "PK_ACTION_LIST") == robots.ACTION_NAMES
    assert len(robots.ACTION_NAMES) == _header_define(TYPES_H, "PK_ACTION_DIM") == integer("action_dim")
    assert robots.ACTION_DIM == policy_net.ACT_DIM == integer("action_dim")
    assert [robots.ACTION_INDEX[n] for n in robots.ACTION_NAMES] == list(range(robots.ACTION_DIM))
    assert [robots.ACTION_NAMES[i] for i in targets.MIRROR_RAW_NEGATED] == ["roll", "yaw", "droll", "dyaw"]

    tbody = src[src.index("#define PK_TARGET_FIELDS(X)") :]
    tnames = tuple(re.findall(r"X\(\s*(\w+)\s*,\s*\"", tbody[: tbody.index("PK_TARGET_MEMBER_")]))
    assert enum_names("target") == tnames == robots.TARGET_NAMES
    assert (
        len(tnames) == _header_define(TYPES_H, "PK_TARGET_DIM") == integer("target_dim") == robots.TARGET_DIM
    )
    assert (robots.NUM_LEGS, robots.NUM_JOINTS) == (integer("num_legs"), integer("num_joints"))
    go1 = robots.get_robot("go1")
    assert go1.action_min.shape == (robots.ACTION_DIM,) and go1.target_min.shape == (robots.TARGET_DIM,)


def test_policy_sizes_and_robots():
    """The observation size, ABI and MLP limits the exporter writes and checks are pk_policy.h's,
    and every robot list is the library's (one robot per firmware/core/robots/*.c)."""
    from train import export, policy_net
    from train.analysis import report
    from train.contracts import integer, robot_names

    assert policy_net.OBS_DIM == integer("obs_dim") == _header_define(POLICY_H, "PK_OBS_DIM")
    assert export.OBS_DIM == policy_net.OBS_DIM and export.ACT_DIM == policy_net.ACT_DIM
    assert export.PK_POLICY_ABI == integer("policy_abi") == _header_define(POLICY_H, "PK_POLICY_ABI")
    assert (
        export.PK_MLP_MAX_LAYERS == integer("mlp_max_layers") == _header_define(POLICY_H, "PK_MLP_MAX_LAYERS")
    )
    assert export.PK_MLP_MAX_WIDTH == integer("mlp_max_width") == _header_define(POLICY_H, "PK_MLP_MAX_WIDTH")
    files = sorted(os.listdir(os.path.join(REPO, "firmware", "core", "robots")))
    assert sorted(robot_names()) == sorted(f[:-2] for f in files if f.endswith(".c"))
    assert export.ROBOTS == report.ROBOTS == robot_names()
    net = policy_net.PolicyNet()
    assert (net.obs_dim, net.act_dim) == (integer("obs_dim"), integer("action_dim"))
    assert len(policy_net.target_obs(*[0.0] * integer("target_dim"))) == integer("obs_dim")


def test_training_region_is_the_robots_envelope():
    """policy_net.TARGET_REGION (the thesis' region, exact pi / 2, kept for the normalisation
    baked into exported nets) is every robot's pk_robot_t target envelope to the 4 decimals
    the struct spells it with."""
    from train.contracts import robot_names
    from train.policy_net import TARGET_REGION
    from train.robots import TARGET_DIM, get_robot

    region = np.array(TARGET_REGION, np.float64)
    assert region.shape == (TARGET_DIM, 2)
    for r in robot_names():
        rb = get_robot(r)
        env = np.stack([rb.target_min, rb.target_max], 1)
        assert np.allclose(region, env, rtol=0, atol=5e-5), (r, region, env)
