"""The environment's research knob pke_set_check / Env.set_check (train.harness.envlib).

Off, a plan the firmware's predictive refusals stop (a check sample's joint speed, the lift-off
speed cap) is flown instead; a plan the check accepts flies exactly the same either way; a new
pool has the check on, and turning it on again restores the refusals."""

import ctypes

import numpy as np
import pytest

from train.harness.envlib import create, lib_available
from train.learn.reward import RESULT_LANDED, RESULT_REJECTED
from train.protocol import reason_name
from train.robots import HANDSET, HANDSET_TARGET, get_robot

pytestmark = pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")


def _jumps():
    """(targets, physical actions): the hand-set jump (accepted), a short thrust whose planned
    joint speeds exceed check_dq_frac (a check sample refuses it), a lift-off speed above
    max_liftoff_speed (pk_plan_make refuses it)."""
    rb = get_robot("go1")
    fast = list(HANDSET)
    fast[0], fast[3] = 0.5, 2.0  # T_th [s], lift-off speed [m/s]
    capped = list(HANDSET)
    capped[0], capped[3] = 0.5, 1.08 * rb.max_liftoff_speed
    a = np.array([HANDSET, fast, capped], np.float32)
    t = np.array([HANDSET_TARGET, [0.5, 0, 0, 0, 0, 0], [0.5, 0, 0, 0, 0, 0]], np.float32)
    return t, a


def test_check_off_flies_refused_plans_and_default_is_on():
    env = create("go1", 2)
    assert env.check is True
    t, a = _jumps()
    on = env.run(t, a, mode=1)
    assert on["result"][0] == RESULT_LANDED
    assert [reason_name(int(r)) for r in on["reason"][1:]] == ["velocity_limit", "velocity_limit"]
    assert np.all(on["result"][1:] == RESULT_REJECTED)
    assert abs(on["excess"][2] - 0.08) < 1e-3  # the lift-off cap, not a check sample

    env.set_check(False)
    off = env.run(t, a, mode=1)
    assert np.all(off["result"] == RESULT_LANDED), off["result"]
    assert np.all(off["ach_x"][1:] > 0.15) and np.all(off["max_speed_ratio"][1:] > 0)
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
