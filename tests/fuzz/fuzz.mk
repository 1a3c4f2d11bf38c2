# tests/fuzz/fuzz.mk - libFuzzer targets (clang-15, AddressSanitizer + UndefinedBehaviorSanitizer)
# and a sanitizer build of the firmware unit tests.
#   fuzz_fw_port       the port's handlers (firmware/port/fw_port.c): low_state, jump_command,
#                      host_control, watchdog
#   fuzz_host_rx       pronk_sim's message handling (sim_host/host/rx.cpp)
#   fuzz_jump_command  pk_jump_command with arbitrary commands, then the jump to its end
#   fuzz_jump_tick     pk_jump_tick with arbitrary low_state sequences
# `make test` runs test_fuzz_smoke (each target -seed=1 -runs=FUZZ_RUNS_<target> from the
# committed seeds in tests/fuzz/corpus/<target>, about 5 s each; fuzz_jump_command follows
# every taken command to its end there) and test_fw_san (the cmocka firmware tests built with
# the sanitizers).  `make fuzz` runs each target for FUZZ_SECONDS (600) or, given
# FUZZ_RUNS=N, for N inputs, with inputs of at most FUZZ_MAX_LEN_<target> bytes and its corpus
# in build/fuzz/corpus/<target> (kept between runs; crashes land in build/fuzz/crash-*);
# FUZZ_TARGETS=... picks targets.  Every target's final stats go to build/fuzz/<target>.log.
# Needs clang-15 and libclang-common-15-dev (make deps).
FZ_CC     := clang-15
FZ_CXX    := clang++-15
FZ_DIR    := $(BUILD)/fuzz
FZ_OBJ    := $(FZ_DIR)/obj
SAN_OBJ   := $(FZ_DIR)/san-obj
FZ_SAN    := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FZ_FLAGS  := -g -O2 $(FZ_SAN) -fsanitize=fuzzer-no-link
FZ_INC    := $(FW_INC) $(LCM_INC) -Ifirmware/port -Ipolicy -Isim_host/host -Isim_host/core -Itests/fuzz
FZ_TARGETS := fuzz_fw_port fuzz_host_rx fuzz_jump_command fuzz_jump_tick
FZ_BINS   := $(patsubst %,$(FZ_DIR)/%,$(FZ_TARGETS))

# Sources per layer: the core strict C99 (as in firmware.mk), the rest as their own builds do.
FZ_CORE_SRCS := $(FW_CORE_SRCS) policy/go1/pk_policy_go1.c
FZ_MSG_SRCS  = $(LCM_C_SRC) msgs/pronk_wire.c msgs/pronk_clock.c
FZ_CORE_OBJS := $(patsubst %.c,$(FZ_OBJ)/%.o,$(FZ_CORE_SRCS))
FZ_MSG_OBJS   = $(patsubst %.c,$(FZ_OBJ)/%.o,$(FZ_MSG_SRCS))
FZ_PORT_OBJ  := $(FZ_OBJ)/firmware/port/fw_port.o
FZ_RX_OBJ    := $(FZ_OBJ)/sim_host/host/rx.o

$(FZ_CORE_OBJS): $(FZ_OBJ)/%.o: %.c
	@mkdir -p $(@D)
	$(FZ_CC) $(FW_STD) $(FZ_FLAGS) $(FZ_INC) -MMD -MP -c $< -o $@
$(FZ_OBJ)/$(GEN)/c/%.o: $(GEN)/c/%.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(FZ_CC) -std=gnu99 -w $(FZ_FLAGS) $(FZ_INC) -c $< -o $@
FZ_C_RULE = @mkdir -p $(@D); $(FZ_CC) -std=c99 -Wall -Wextra -Werror $(FZ_FLAGS) $(FZ_INC) -MMD -MP -c $< -o $@
$(FZ_OBJ)/msgs/%.o: msgs/%.c $(LCM_STAMP)
	$(FZ_C_RULE)
$(FZ_OBJ)/firmware/port/%.o: firmware/port/%.c $(LCM_STAMP)
	$(FZ_C_RULE)
$(FZ_OBJ)/tests/fuzz/%.o: tests/fuzz/%.c $(LCM_STAMP)
	$(FZ_C_RULE)
$(FZ_OBJ)/sim_host/host/%.o: sim_host/host/%.cpp $(LCM_STAMP)
	@mkdir -p $(@D)
	$(FZ_CXX) -std=c++17 -Wall -Wextra -Werror $(FZ_FLAGS) $(FZ_INC) -MMD -MP -c $< -o $@
$(FZ_OBJ)/tests/fuzz/%.o: tests/fuzz/%.cpp $(LCM_STAMP)
	@mkdir -p $(@D)
	$(FZ_CXX) -std=c++17 -Wall -Wextra -Werror $(FZ_FLAGS) $(FZ_INC) -MMD -MP -c $< -o $@

FZ_DEPS_fuzz_fw_port      = $(FZ_PORT_OBJ) $(FZ_CORE_OBJS) $(FZ_MSG_OBJS)
FZ_DEPS_fuzz_host_rx      = $(FZ_RX_OBJ) $(FZ_MSG_OBJS)
FZ_DEPS_fuzz_jump_command = $(FZ_CORE_OBJS)
FZ_DEPS_fuzz_jump_tick    = $(FZ_CORE_OBJS)
FZ_MAIN_fuzz_fw_port      = tests/fuzz/fuzz_fw_port.o
FZ_MAIN_fuzz_host_rx      = tests/fuzz/fuzz_host_rx.o
FZ_MAIN_fuzz_jump_command = tests/fuzz/fuzz_jump_command.o
FZ_MAIN_fuzz_jump_tick    = tests/fuzz/fuzz_jump_tick.o

.SECONDEXPANSION:
$(FZ_BINS): $(FZ_DIR)/%: $(FZ_OBJ)/$$(FZ_MAIN_%) $$(FZ_DEPS_%)
	$(FZ_CXX) -g $(FZ_SAN) -fsanitize=fuzzer $^ -llcm -lm -o $@

# Deterministic smoke runs: fixed seed, a fixed number of inputs, from a fresh copy of the
# committed seeds (the copy receives what the run finds; the committed corpus stays as is).
FUZZ_RUNS_fuzz_fw_port      ?= 150
FUZZ_RUNS_fuzz_host_rx      ?= 100000
FUZZ_RUNS_fuzz_jump_command ?= 300
FUZZ_RUNS_fuzz_jump_tick    ?= 400
FUZZ_SECONDS ?= 600
FUZZ_RUNS ?=
FUZZ_TARGETS ?= $(FZ_TARGETS)
# Input size of the long runs [bytes]: the jump targets start from snapshots of every phase /
# of a booted port, so short sequences reach every state; a tick costs ~7 us under the
# sanitizers, a taken command's check ~70 us.
FUZZ_MAX_LEN_fuzz_fw_port      ?= 128
FUZZ_MAX_LEN_fuzz_host_rx      ?= 1024
FUZZ_MAX_LEN_fuzz_jump_command ?= 128
FUZZ_MAX_LEN_fuzz_jump_tick    ?= 64
FZ_SMOKE_ENV_fuzz_jump_command := PRONK_FUZZ_TO_END=1
# The port warns on stderr for the first malformed messages of every input (its counters start
# from the snapshot's): hundreds of MB of log in a long run.  libFuzzer keeps its own output.
FZ_LONG_FLAGS_fuzz_fw_port := -close_fd_mask=2
FZ_RUN_FLAGS := -rss_limit_mb=2048 -artifact_prefix=$(FZ_DIR)/crash- -print_final_stats=1
FZ_LONG_LIMIT = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(FUZZ_SECONDS))

.PHONY: test_fuzz_smoke fuzz fuzz-build
fuzz-build: $(FZ_BINS)
test_fuzz_smoke: $(FZ_BINS)
	@set -e; for t in $(FZ_TARGETS); do \
	  rm -rf $(FZ_DIR)/smoke/$$t && mkdir -p $(FZ_DIR)/smoke/$$t && cp tests/fuzz/corpus/$$t/* $(FZ_DIR)/smoke/$$t/; \
	  r=$$($(MAKE) -s --no-print-directory fuzz-runs-$$t); \
	  env $$($(MAKE) -s --no-print-directory fuzz-smoke-env-$$t) \
	    $(FZ_DIR)/$$t -seed=1 -runs=$$r $(FZ_RUN_FLAGS) $(FZ_DIR)/smoke/$$t > $(FZ_DIR)/smoke/$$t.log 2>&1 \
	    || { tail -40 $(FZ_DIR)/smoke/$$t.log; echo "test_fuzz_smoke: $$t FAILED"; exit 1; }; \
	  echo "test_fuzz_smoke: $$t $$r runs OK ($$(grep -o 'exec/s: [0-9]*' $(FZ_DIR)/smoke/$$t.log | tail -1))"; \
	done
fuzz-runs-%:
	@echo $(FUZZ_RUNS_$*)
fuzz-smoke-env-%:
	@echo $(FZ_SMOKE_ENV_$*)
fuzz-max-len-%:
	@echo $(FUZZ_MAX_LEN_$*)
fuzz-long-flags-%:
	@echo $(FZ_LONG_FLAGS_$*)
fuzz: $(FZ_BINS)
	@set -eo pipefail; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FZ_DIR)/corpus/$$t; \
	  echo "=== $$t: $(FZ_LONG_LIMIT)"; \
	  $(FZ_DIR)/$$t $(FZ_LONG_LIMIT) -max_len=$$($(MAKE) -s --no-print-directory fuzz-max-len-$$t) \
	    $$($(MAKE) -s --no-print-directory fuzz-long-flags-$$t) \
	    $(FZ_RUN_FLAGS) $(FZ_DIR)/corpus/$$t tests/fuzz/corpus/$$t 2>&1 | tee $(FZ_DIR)/$$t.log \
	    | { grep --line-buffered -E '^#[0-9]+ +(pulse|DONE)|ERROR|SUMMARY|stat::' || true; } \
	    || { echo "fuzz: $$t FAILED (see $(FZ_DIR)/$$t.log and $(FZ_DIR)/crash-*)"; exit 1; }; \
	done
TESTS += test_fuzz_smoke

# ---------------------------------------------------------------------------------------
# The firmware unit tests (cmocka) against a sanitizer build of the core.
SAN_CORE_OBJS := $(patsubst %.c,$(SAN_OBJ)/%.o,$(FW_CORE_SRCS))
SAN_TEST_MODS := $(FW_TEST_MODS) jump
SAN_TEST_BINS := $(patsubst %,$(FZ_DIR)/san/test_fw_%,$(SAN_TEST_MODS))
$(SAN_CORE_OBJS): $(SAN_OBJ)/%.o: %.c
	@mkdir -p $(@D)
	$(FZ_CC) $(FW_STD) -g -O1 $(FZ_SAN) $(FW_INC) -MMD -MP -c $< -o $@
$(SAN_TEST_BINS): $(FZ_DIR)/san/test_fw_%: tests/firmware/test_%.c tests/firmware/fw_test_util.h $(SAN_CORE_OBJS)
	@mkdir -p $(@D)
	$(FZ_CC) -std=c99 -Wall -Wextra -Werror -g -O1 $(FZ_SAN) $(FW_INC) -Itests/firmware $< $(SAN_CORE_OBJS) -lcmocka -lm -o $@
.PHONY: test_fw_san
test_fw_san: $(SAN_TEST_BINS)
	@set -e; for t in $^; do $$t > $$t.log 2>&1 || { cat $$t.log; exit 1; }; done; \
	echo "test_fw_san: $(words $^) firmware test programs pass under ASan + UBSan"
TESTS += test_fw_san

-include $(wildcard $(FZ_OBJ)/*/*.d $(FZ_OBJ)/*/*/*.d $(FZ_OBJ)/*/*/*/*.d $(SAN_OBJ)/*/*/*.d $(SAN_OBJ)/*/*/*/*.d)
