"""The environment's research knob pke_set_check / Env.set_check (train.harness.envlib).

Off, a plan the firmware's predictive refusals stop (a check sample's joint limit, the
planner's ballistic test) is flown instead; a plan the check accepts flies exactly the same either way; a new
pool has the check on, and turning it on again restores the refusals."""

import ctypes

import numpy as np
import pytest

from train.harness.envlib import create, lib_available
from train.learn.reward import RESULT_LANDED, RESULT_REJECTED
from train.protocol import reason_name
from train.robots import HANDSET, HANDSET_TARGET

pytestmark = pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")


def _jumps():
    """(targets, physical actions): the hand-set jump (accepted), a thrust at theta 1.2 rad with
    a pitch rate of -0.75 rad/s (a check sample refuses it: the rear calves leave their limits),
    the hand-set jump commanded onto a 0.4 m box 0.7 m ahead (pk_plan_make's ballistic test
    refuses it: its apex is below the top)."""
    jl = list(HANDSET)
    jl[2], jl[9] = 1.2, -0.75  # theta [rad], pitch rate [rad/s]
    a = np.array([HANDSET, jl, HANDSET], np.float32)
    t = np.array([HANDSET_TARGET, HANDSET_TARGET, [0.7, 0, 0.4, 0, 0, 0]], np.float32)
    return t, a


def test_check_off_flies_refused_plans_and_default_is_on():
    env = create("go1", 2)
    assert env.check is True
    t, a = _jumps()
    on = env.run(t, a, mode=1)
    assert on["result"][0] == RESULT_LANDED
    assert [reason_name(int(r)) for r in on["reason"][1:]] == ["joint_limit", "ballistic"]
    assert np.all(on["result"][1:] == RESULT_REJECTED)
    assert np.all(on["excess"][1:] > 0)

    env.set_check(False)
    off = env.run(t, a, mode=1)
    assert np.all(off["result"] != RESULT_REJECTED), off["result"]
    assert np.all(off["ach_x"][1:] > 0.05) and np.all(off["max_speed_ratio"][1:] > 0)  # flown
    for k in on:  # the accepted plan: the same flight
        assert on[k][0] == off[k][0], k

    env.set_check(True)
    again = env.run(t, a, mode=1)
    assert np.all(again["result"][1:] == RESULT_REJECTED)
    assert create("go1", 1).run(t[1:2], a[1:2], mode=1)["result"][0] == RESULT_REJECTED


def test_set_check_rejects_other_values():
    env = create("go1", 1)
    env._lib.pke_set_check.argtypes = [ctypes.c_void_p, ctypes.c_int]
    assert env._lib.pke_set_check(env._pool, 2) == -1
    assert env._lib.pke_set_check(None, 0) == -1
