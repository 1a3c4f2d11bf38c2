"""Real-time HIL cases on a shared machine: a failed check counts only when the host kept its pace.

    realtime_case(run, check, host_output)   # run() -> r; check(r) asserts; host_output(r) -> str

A case passes on the first run whose check passes.  A failing check is the test's failure when
pronk_sim's own accounting shows it kept real time (train.harness.hil.realtime_overload); when
the host itself missed its pace, the machine was overloaded and the run says nothing about the
controller: it is void and flown again, RT_TRIES runs at most, then the case is skipped.
"""

from __future__ import annotations

import pytest

from train.harness import hil

RT_TRIES = 3  # runs of a real-time case at most


def realtime_case(run, check, host_output):
    why = None
    for _ in range(RT_TRIES):
        r = run()
        try:
            return check(r)
        except AssertionError as e:
            why = hil.realtime_overload(host_output(r))
            if why is None:
                raise
            print("real-time run void (%s; its check failed: %s), again" % (why, str(e).splitlines()[0]))
    pytest.skip("%d real-time runs void, their checks failed on an overloaded host: %s" % (RT_TRIES, why))
