"""The robot that is not the model through the environment: Env.set_perturbation
(pke_set_perturbation; the table PKS_PERTURB_FIELDS of sim_host/core/pks_sim.h, read through
train.contracts.perturbations).

Every field at either end of its range changes the flown jumps of the compiled-in policy;
set_perturbation() afterwards (and every field explicitly nominal) gives the fresh pool's
jumps bit for bit; unknown names and values out of range are refused naming the field, and a
refused call leaves the previous perturbation in place; pronk_sim's flags are the table's."""

import os
import subprocess

import numpy as np
import pytest

from train import contracts
from train.harness.envlib import create, lib_available
from train.harness.fake_env import FakeEnv
from train.protocol import REPO_ROOT

pytestmark = pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")

TARGETS = np.array([[0.3, 0, 0, 0, 0, 0], [0.5, 0.2, 0, 0, 0, 0], [0, 0, 0, 0, 0, 1.0]], np.float32)
FIELDS = ("result", "ach_x", "ach_y", "ach_yaw", "xy_err", "yaw_err", "ticks", "max_torque_ratio")


def _same(a, b):
    return all(np.array_equal(a[k], b[k]) for k in a)


@pytest.fixture(scope="module")
def env_and_nominal():
    env = create("go1", 2)
    return env, env.run(TARGETS, None, 2)


def test_table_contract():
    t = contracts.perturbations()
    assert list(t) == [
        "mass_scale",
        "com_x",
        "com_y",
        "friction",
        "motor_scale",
        "contact_tc",
        "slope_x",
        "slope_y",
    ]
    for name, f in t.items():
        assert f["lo"] <= f["nominal"] <= f["hi"] and f["lo"] < f["hi"], name
        assert f["unit"] and f["what"], name
    help_text = subprocess.run(
        [os.path.join(REPO_ROOT, "build", "bin", "pronk_sim"), "--help"], capture_output=True, text=True
    ).stdout
    for name in t:
        assert "--" + name.replace("_", "-") in help_text, name


def test_each_end_changes_the_jumps_and_nominal_restores(env_and_nominal):
    env, nom = env_and_nominal
    for name, f in contracts.perturbations().items():
        for v in (f["lo"], f["hi"]):
            if v == f["nominal"]:
                continue
            env.set_perturbation(**{name: v})
            s = env.run(TARGETS, None, 2)
            assert not all(np.array_equal(s[k], nom[k]) for k in FIELDS), "%s = %g changed nothing" % (
                name,
                v,
            )
    env.set_perturbation()
    assert _same(env.run(TARGETS, None, 2), nom), "set_perturbation() is not the model"
    env.set_perturbation(**{k: f["nominal"] for k, f in contracts.perturbations().items()})
    assert _same(env.run(TARGETS, None, 2), nom), "explicitly nominal is not the model"
    assert _same(create("go1", 1).run(TARGETS, None, 2), nom), "thread count or pool changed the jumps"


def test_refusals(env_and_nominal):
    env, nom = env_and_nominal
    env.set_perturbation(friction=0.5)
    pert = env.run(TARGETS[:1], None, 2)
    with pytest.raises(ValueError, match="unknown perturbation"):
        env.set_perturbation(mass=1.1)
    for kw in ({"mass_scale": 1.25}, {"com_x": -0.03}, {"slope_y": float("nan")}, {"contact_tc": 0.001}):
        name = next(iter(kw))
        with pytest.raises(ValueError, match=name):
            env.set_perturbation(**kw)
    assert _same(env.run(TARGETS[:1], None, 2), pert), "a refused call changed the perturbation"
    env.set_perturbation()
    with pytest.raises(ValueError, match="test double"):
        FakeEnv("go1").set_perturbation(friction=0.5)
