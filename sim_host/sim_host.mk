# sim_host: MuJoCo 2.2 sim core (libpks_sim.a, C API sim_host/core/pks_sim.h) and the LCM host
# build/bin/pronk_sim, plus their tests (tests/sim_host) and benchmarks (sim_host/bench).
PKS_OBJ      := $(BUILD)/obj/sim_host
PKS_LIB      := $(BUILD)/lib/libpks_sim.a
PKS_CORE_SRC := $(wildcard sim_host/core/*.cpp)
PKS_CORE_OBJ := $(patsubst sim_host/core/%.cpp,$(PKS_OBJ)/core/%.o,$(PKS_CORE_SRC))
# The robot parameter structs come from the firmware tree, compiled as strict C99.
PKS_ROBOT_OBJ := $(PKS_OBJ)/robots/go1.o $(PKS_OBJ)/robots/aliengo.o
PKS_CXXFLAGS := $(CXXFLAGS_HOST) -MMD -MP -Isim_host/core $(FW_INC)
PKS_LIBS     := -lmujoco -lstdc++ -lm
PKS_TEST_CFLAGS := -std=gnu99 -Wall -Wextra -Werror $(OPT) -MMD -MP -Isim_host/core $(FW_INC) $(LCM_INC)

$(PKS_OBJ)/core/%.o: sim_host/core/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(PKS_CXXFLAGS) -c $< -o $@

$(PKS_OBJ)/robots/%.o: firmware/core/robots/%.c
	@mkdir -p $(@D)
	$(CC) $(FW_STD) $(FW_INC) $(OPT) -fPIC -MMD -MP -c $< -o $@

$(PKS_LIB): $(PKS_CORE_OBJ) $(PKS_ROBOT_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# --- LCM host -------------------------------------------------------------------------------
PKS_HOST_SRC := $(wildcard sim_host/host/*.cpp)
PKS_HOST_OBJ := $(patsubst sim_host/host/%.cpp,$(PKS_OBJ)/host/%.o,$(PKS_HOST_SRC))

$(PKS_OBJ)/host/%.o: sim_host/host/%.cpp $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CXX) $(PKS_CXXFLAGS) $(LCM_INC) -c $< -o $@

$(BIN)/pronk_sim: $(PKS_HOST_OBJ) $(PKS_LIB) $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CXX) $(OPT) -o $@ $(PKS_HOST_OBJ) $(PKS_LIB) $(LCM_C_LIB) -llcm $(PKS_LIBS)

# --- test and bench programs (C) ------------------------------------------------------------
$(PKS_OBJ)/tests/%.o: tests/sim_host/%.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(PKS_TEST_CFLAGS) -c $< -o $@
$(PKS_OBJ)/bench/%.o: sim_host/bench/%.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(PKS_TEST_CFLAGS) -c $< -o $@

$(BIN)/test_sim_motor: $(PKS_OBJ)/tests/test_motor.o $(PKS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lcmocka $(PKS_LIBS)
$(BIN)/test_sim_model: $(PKS_OBJ)/tests/test_model.o $(PKS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lcmocka $(PKS_LIBS)
$(BIN)/test_sim_perturb: $(PKS_OBJ)/tests/test_perturb.o $(PKS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lcmocka $(PKS_LIBS)
$(BIN)/stand_client: $(PKS_OBJ)/tests/stand_client.o $(PKS_LIB) $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -llcm $(PKS_LIBS)
$(BIN)/pks_bench: $(PKS_OBJ)/bench/pks_bench.o $(PKS_LIB) $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(PKS_LIBS)
$(BIN)/lcm_rtt: $(PKS_OBJ)/bench/lcm_rtt.o $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -llcm -lm

# Offscreen renderer (train render, make video): EGL (Mesa surfaceless), no display needed.
$(PKS_OBJ)/render/pronk_render.o: sim_host/render/pronk_render.c
	@mkdir -p $(@D)
	$(CC) $(PKS_TEST_CFLAGS) -c $< -o $@
$(BIN)/pronk_render: $(PKS_OBJ)/render/pronk_render.o $(PKS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lEGL $(PKS_LIBS)

PKS_BINS := $(BIN)/pronk_render $(BIN)/pronk_sim $(BIN)/test_sim_motor $(BIN)/test_sim_model $(BIN)/test_sim_perturb \
            $(BIN)/stand_client \
            $(BIN)/pks_bench $(BIN)/lcm_rtt
ALL_TARGETS += $(PKS_LIB) $(PKS_BINS)

-include $(wildcard $(PKS_OBJ)/*/*.d)

# --- tests ------------------------------------------------------------------------------------
.PHONY: test-sim-motor test-sim-model test-sim-perturb test-sim-lockstep test-sim-realtime sim-bench
test-sim-motor: $(BIN)/test_sim_motor
	$(BIN)/test_sim_motor
test-sim-model: $(BIN)/test_sim_model
	python3 sim_host/models/gen_mjcf.py --check
	$(BIN)/test_sim_model
# The robot that is not the model (pks_perturb_t): each field's effect, nominal = untouched.
test-sim-perturb: $(BIN)/test_sim_perturb
	$(BIN)/test_sim_perturb
test-sim-lockstep: $(BIN)/pronk_sim $(BIN)/stand_client $(LCM_STAMP)
	bash tests/sim_host/test_lockstep.sh
test-sim-realtime: $(BIN)/pronk_sim $(BIN)/stand_client $(LCM_STAMP)
	bash tests/sim_host/test_realtime.sh
TESTS += test-sim-motor test-sim-model test-sim-perturb test-sim-lockstep test-sim-realtime

# Measurements for docs/performance.md (not a gate).
sim-bench: $(BIN)/pks_bench $(BIN)/lcm_rtt $(BIN)/pronk_sim $(BIN)/stand_client
	bash sim_host/bench/run_bench.sh
