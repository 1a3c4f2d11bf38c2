# firmware/image/pil.mk - processor in the loop: the Cortex-M7 image flies the emulated Go1.
#
#   make pil-demo           the hil-demo tour flown by build/image/pronk_fw_cm7.elf in QEMU
#                           (-append pil): QEMU + build/bin/pil_bridge instead of pronk_fw
#   make test-pil           a fixed set of PIL jumps: every tick inside the budget, landing
#                           agreement with the host-build HIL jump, a corrupted / dropped frame
#                           survived (tests/hil/test_pil.py)
#   make pil-budget-fail-demo  the same gate on an image with PK_PIL_EXTRA_WORK busy work in
#                           every tick: must FAIL (shows the gate can fail)
#   make pil-bench          benchmark: 201 evaluation-set jumps in one PIL session
#                           (pil_bridge --jump-list; tests/hil/pil_bench.py)
#   make test-pil-list      the bridge's --jump-list against a fake target (no QEMU)
# The bridge links LCM and msgs/ (pronk_wire, pronk_frame); the image links msgs/pronk_frame.c
# compiled for the target (image.mk).
PIL_BRIDGE := $(BIN)/pil_bridge
$(PIL_BRIDGE): firmware/image/pil_bridge.c msgs/pronk_frame.h $(FW_CORE_LIB) $(LCM_C_LIB) $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror $(OPT) $(FW_INC) $(LCM_INC) $< $(LCM_C_LIB) $(FW_CORE_LIB) -llcm -lm -o $@
ALL_TARGETS += $(PIL_BRIDGE)

PIL_ARGS ?=
PIL_BENCH_ARGS ?= --n 201 --steps 3 --json tests/timing/pil_bench_cm7.json --png docs/img/pil_bench_cm7.png
.PHONY: pil-demo test-pil pil-budget-fail-demo pil-bench
pil-demo: build-all $(IMG_DIR)/pronk_fw_cm7.elf
	$(PY) -m train hil-demo --pil $(PIL_ARGS)

# A benchmark, not a test (not in TESTS; 75 min on the 2-core VM): 201 fixed-seed jumps of
# the flat evaluation sets in one PIL session, worst tick per phase (tests/hil/pil_bench.py,
# docs/pil.md).
pil-bench: build-all $(IMG_DIR)/pronk_fw_cm7.elf $(IMG_DIR)/pronk_fw_cm4.elf
	$(PY) tests/hil/pil_bench.py $(PIL_BENCH_ARGS)

test-pil: build-all $(IMG_DIR)/pronk_fw_cm7.elf $(IMG_DIR)/pronk_fw_cm4.elf
	$(PY) tests/hil/test_pil.py --budget tests/timing/budget.json
TESTS += test-pil

# PK_PIL_EXTRA_WORK iterations of a volatile loop (6 instructions each on the M7) in every
# tick, inside the measured region: 1000 -> +6000 instructions, which puts the command and
# check ticks (~44 000) over the 48 000 limit.  Flies only the refused command (the shortest
# run that has command and check ticks).
PIL_EXTRA_WORK ?= 1000
PIL_BUSY_ELF := $(IMG_DIR)/busy/pronk_fw_cm7_busy.elf
$(IMG_DIR)/busy/pil_main.o: firmware/image/pil_main.c $(IMG_HDRS)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARCH_cm7) $(filter-out -DPK_NET%,$(IMG_HARN_CF)) -DPK_PIL_EXTRA_WORK=$(PIL_EXTRA_WORK) -c $< -o $@
$(PIL_BUSY_ELF): $(filter-out %/pil_main.o,$(IMG_OBJ_cm7)) $(IMG_DIR)/busy/pil_main.o firmware/image/cm7.ld
	$(ARM_CC) $(ARCH_cm7) $(IMG_LDFLAGS) $(filter-out %/pil_main.o,$(IMG_OBJ_cm7)) $(IMG_DIR)/busy/pil_main.o -lm -o $@
pil-budget-fail-demo: build-all $(PIL_BUSY_ELF)
	@if $(PY) tests/hil/test_pil.py --budget tests/timing/budget.json --elf $(PIL_BUSY_ELF) --only budget --jumps refused; then \
	  echo "pil-budget-fail-demo: the gate PASSED with $(PIL_EXTRA_WORK) extra iterations per tick: it cannot fail"; exit 1; \
	else echo "pil-budget-fail-demo: the gate FAILED as it must with $(PIL_EXTRA_WORK) extra iterations per tick"; fi

# The link's frames, CRC and payloads (msgs/pronk_frame, the object both sides link).
$(BIN)/test_frame: tests/msgs/test_frame.c $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic $(OPT) $(FW_INC) $< $(LCM_C_LIB) -o $@
.PHONY: test-frame
test-frame: $(BIN)/test_frame
	$<
TESTS += test-frame

# pil_bridge --jump-list against a scripted fake target (no QEMU, no sim): the list parser's
# errors, the sequencing of the commands, the session's stop, the jump id per tick.
$(BIN)/test_pil_list: tests/hil/test_pil_list.c msgs/pronk_frame.h $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic $(OPT) $(FW_INC) $< $(LCM_C_LIB) -o $@
.PHONY: test-pil-list
test-pil-list: $(BIN)/test_pil_list $(PIL_BRIDGE)
	$< $(PIL_BRIDGE)
TESTS += test-pil-list
