# tests/tests.mk - cross-area tests (the areas' own unit tests live in their fragments).
.PHONY: test_hil
# HIL integration: hand-set jump over LCM in a netns vs in-process, bit-identical.
test_hil: $(PRONK_FW) $(BIN)/pronk_sim $(PKE_LIB)
	$(PY) tests/hil/test_hil.py
TESTS += test_hil
.PHONY: test_transport
# `train jumps --transport lcm` agrees with --transport inproc.
test_transport: $(PRONK_FW) $(BIN)/pronk_sim $(PKE_LIB)
	$(PY) tests/hil/test_transport.py
TESTS += test_transport
.PHONY: test_shipped_accuracy
# The shipped Go1 policy keeps fixed floors of its shares over all commanded targets, inside every limit.
test_shipped_accuracy: $(PKE_LIB)
	$(PY) tests/policy/test_shipped_accuracy.py
TESTS += test_shipped_accuracy
.PHONY: test_link
# Hostile link cases against pronk_fw (forged ticks, host pauses per mode, stale states and the
# watchdog, random command bodies, replaced commands, readiness, a NaN IMU, flag garbage).
test_link: $(PRONK_FW) $(BIN)/pronk_sim $(PKE_LIB)
	$(PY) tests/hil/test_link.py
TESTS += test_link
.PHONY: test_watchdog
# The firmware's watchdog when pronk_sim's state stream stops mid-stand / mid-flight: damping
# 20 ms after the last state in real time (sim ticks and wall time), no run-away while a
# lockstep host pauses (pytest, ~10 s).
test_watchdog: $(PRONK_FW) $(BIN)/pronk_sim $(PKE_LIB)
	$(PY) -m pytest tests/hil/test_watchdog.py -q
TESTS += test_watchdog
.PHONY: test_rt_loss
# Real-time jumps under 5 % message loss: the hand-set jump with 5 % of the low_states, then of
# the low_cmds lost (pronk_sim --fault-drop / --fault-drop-cmd, --mode realtime) lands (pytest, ~10 s).
test_rt_loss: $(PRONK_FW) $(BIN)/pronk_sim $(PKE_LIB)
	$(PY) -m pytest tests/hil/test_rt_loss.py -q
TESTS += test_rt_loss
