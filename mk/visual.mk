# mk/visual.mk - seeing the jumps (docs/visual.md): rendered video, the evaluation report,
# MuJoCo's interactive viewer, LCM's own tools (lcm-spy, lcm-logger/lcm-logplayer) on pronk.
#   make video       the demo tour flown over LCM, rendered offscreen: docs/img/tour.gif (README)
#                    and runs/render/tour.mp4
#   make report      docs/results.md + docs/img/results_*.png (REPORT_N targets per scenario)
#   make viewer      MuJoCo's viewer (mujoco-simulate) on the scene of TARGET (needs a display)
#   make lcm-spy     lcm-spy decoding a replayed HIL log (LOG=FILE, default a fresh jump)
#   make lcm-spy-shot  the same under Xvfb, screenshot to docs/img/lcm_spy.png
# Tests (in TESTS): test-lcm-replay (a logged jump played back into a fresh pronk_fw gives the
# same low_cmd bytes), test-render (a few offscreen frames).

VISUAL_DEPS := $(BIN)/pronk_render $(BIN)/pronk_sim $(PRONK_FW) $(PKE_LIB)
REPORT_N ?= 300
TARGET   ?= 0.6,0,0.2,0,0,0
ROBOT    ?= go1

.PHONY: video report viewer lcm-spy lcm-spy-shot lcm-types-java test-lcm-replay test-render

video: $(VISUAL_DEPS)
	$(PY) -m train render --tour --slowmo 1.25 --out docs/img/tour.gif --out runs/render/tour.mp4

report: $(PKE_LIB)
	$(PY) -m train report --n $(REPORT_N)

viewer: $(BIN)/pronk_render $(PKE_LIB)
	$(PY) -m train render --robot $(ROBOT) --target $(TARGET) --scene-xml runs/viewer/scene.xml
	mujoco-simulate runs/viewer/scene.xml

# --- LCM tools -------------------------------------------------------------------------------
# The generated Java types (lcm-gen --java) compiled against Debian's lcm.jar, one jar.
LCM_JAVA_JAR := $(BUILD)/lib/pronk_lcmtypes.jar
$(LCM_JAVA_JAR): $(LCM_SRC)
	@rm -rf $(GEN)/java $(BUILD)/obj/java && mkdir -p $(GEN)/java $(BUILD)/obj/java $(@D)
	lcm-gen --java --jpath $(GEN)/java $(LCM_SRC)
	javac -nowarn -cp /usr/share/java/lcm.jar -d $(BUILD)/obj/java $(GEN)/java/pronk/*.java
	jar cf $@ -C $(BUILD)/obj/java .
lcm-types-java: $(LCM_JAVA_JAR)
ALL_TARGETS += $(LCM_JAVA_JAR)

lcm-spy: $(LCM_JAVA_JAR) $(VISUAL_DEPS)
	bash mk/lcm_spy.sh $(if $(LOG),--log $(LOG))
lcm-spy-shot: $(LCM_JAVA_JAR) $(VISUAL_DEPS)
	bash mk/lcm_spy.sh $(if $(LOG),--log $(LOG)) --shot docs/img/lcm_spy.png

test-lcm-replay: $(BIN)/pronk_sim $(PRONK_FW) $(PKE_LIB)
	$(PY) tests/lcm/test_log_replay.py
test-render: $(BIN)/pronk_render $(PKE_LIB)
	$(PY) tests/visual/test_render.py
TESTS += test-lcm-replay test-render
