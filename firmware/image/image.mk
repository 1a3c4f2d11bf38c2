# firmware/image/image.mk - Cortex-M firmware image, replay under QEMU, timing budget.
#
#   make image              build/image/pronk_fw_cm7.elf/.bin (mps2-an500, Cortex-M7, fpv5-sp)
#                           and pronk_fw_cm4.elf/.bin (mps2-an386, Cortex-M4F, fpv4-sp); prints the
#                           flash/RAM use per section and module; fails above limits.mk; fails
#                           when the link carries malloc/stdio or the core calls soft doubles
#                           or float<->int64 conversions (IMG_SOFTDOUBLE_RE)
#   make test-replay        the recording REPLAY through the host build and both QEMU images;
#                           outputs must agree (tests/timing/timing.py compare)
#   make test-timing        callgrind (host) + QEMU icount (cm7, cm4) counts vs tests/timing/budget.json
#   make timing-rebaseline  DELIBERATE: rewrite budget.json from a fresh (twice-run) measurement
#   make timing-report      print the measured table (no pass/fail)
#   make timing-refnet [NET=refnet|refsmall]  policy-call cost and flash of another net size
#
# The image = startup + firmware core + the compiled-in network + the replay harness
# (firmware/image/replay_main.c: the only code with I/O, semihosting).  Network: go1 when
# policy/go1/pk_policy_go1.c exists, else testnet.

include firmware/image/limits.mk

IMG_DIR      := $(BUILD)/image
TIMING_DIR   := $(BUILD)/timing
IMG_PY       := $(if $(wildcard $(PY)),$(PY),python3)
ARM_CC       := arm-none-eabi-gcc
ARM_OBJCOPY  := arm-none-eabi-objcopy
ARM_NM       := arm-none-eabi-nm
ARM_OBJDUMP  := arm-none-eabi-objdump
QEMU_ARM     := qemu-system-arm
QEMU_FLAGS   := -nographic -semihosting-config enable=on,target=native -icount shift=0
QEMU_TIMEOUT := 120

IMG_NET      := $(if $(wildcard policy/go1/pk_policy_go1.c),go1,testnet)
IMG_NET_SRC  := policy/$(IMG_NET)/pk_policy_$(IMG_NET).c
IMG_NET_DEFS := -Ipolicy/$(IMG_NET) -DPK_NET_HEADER='"pk_policy_$(IMG_NET).h"' -DPK_NET=pk_policy_$(IMG_NET)

# Core + network + robot params: the firmware sources (firmware.mk exports FW_CORE_SRCS).
IMG_FW_SRCS  := $(FW_CORE_SRCS) $(IMG_NET_SRC)
IMG_HARNESS  := firmware/image/replay_main.c
IMG_STARTUP  := firmware/image/startup_cm7.c
IMG_HDRS     := $(wildcard firmware/core/include/pronk/*.h) tests/timing/pk_replay.h msgs/pronk_fields.h msgs/pronk_channels.h \
                msgs/pronk_frame.h firmware/image/pk_board.h firmware/image/pil_main.h

ARCH_cm7 := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard
ARCH_cm4 := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
MACHINE_cm7 := mps2-an500
MACHINE_cm4 := mps2-an386

# -O2, as the host build; -g only adds debug sections (not loaded, not in the .bin).
# The harness gets -fno-ipa-icf so the identical per-phase wrappers stay separate functions.
IMG_OPT      := -O2 -g -ffunction-sections -fdata-sections
IMG_CORE_CF  := -std=c99 -Wall -Wextra -Werror -pedantic -Wdouble-promotion $(FW_INC) $(IMG_OPT)
IMG_HARN_CF  := -std=c99 -Wall -Wextra -Werror -Wdouble-promotion -fno-ipa-icf $(FW_INC) -Itests/timing \
                -Ifirmware/image $(IMG_NET_DEFS) $(IMG_OPT)
IMG_START_CF := -std=gnu99 -Wall -Wextra -Werror $(IMG_OPT)
IMG_LDFLAGS  := -nostartfiles --specs=rdimon.specs -T firmware/image/cm7.ld -Wl,--gc-sections \
                -Wl,--defsym=PK_STACK_SIZE=$(PK_STACK_SIZE)

# Symbols the image must not define: heap and newlib stdio.
IMG_FORBIDDEN_RE := ^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|_sbrk|_sbrk_r|printf|_printf_r|_vfprintf_r|puts|fopen|_fopen_r|__sinit)$$

# Helpers the core's objects must not call: soft double, and float <-> 64-bit integer conversions
# that libgcc does through double (__aeabi_f2lz -> __aeabi_f2ulz uses __aeabi_dmul/dsub/d2uiz).
# Allowed: __aeabi_l2f (int64 -> float, integer + single-precision only, _arm_addsubsf3.o).
IMG_SOFTDOUBLE_RE := __aeabi_d|__(add|sub|mul|div)df3|__extendsfdf2|__truncdfsf2|__aeabi_f2u?lz|__aeabi_u?l2d|__fixu?n?s?sfdi

# ---------------------------------------------------------------- per-CPU image template
define PK_IMAGE_template
IMG_OBJ_$(1) := $$(patsubst %.c,$(IMG_DIR)/$(1)/obj/%.o,$(IMG_FW_SRCS)) \
                $(IMG_DIR)/$(1)/obj/replay_main.o $(IMG_DIR)/$(1)/obj/startup_cm7.o \
                $(IMG_DIR)/$(1)/obj/pil_main.o $(IMG_DIR)/$(1)/obj/msgs/pronk_frame.o
IMG_ELF_$(1) := $(IMG_DIR)/pronk_fw_$(1).elf

$(IMG_DIR)/$(1)/obj/%.o: %.c $(IMG_HDRS)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(1)) $(IMG_CORE_CF) -Ipolicy/$(IMG_NET) -c $$< -o $$@
$(IMG_DIR)/$(1)/obj/replay_main.o: $(IMG_HARNESS) $(IMG_HDRS)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(1)) $(IMG_HARN_CF) -c $$< -o $$@
$(IMG_DIR)/$(1)/obj/startup_cm7.o: $(IMG_STARTUP)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(1)) $(IMG_START_CF) -c $$< -o $$@
$(IMG_DIR)/$(1)/obj/pil_main.o: firmware/image/pil_main.c $(IMG_HDRS)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(1)) $(filter-out -DPK_NET%,$(IMG_HARN_CF)) -c $$< -o $$@

$(IMG_DIR)/pronk_fw_$(1).elf: $$(IMG_OBJ_$(1)) firmware/image/cm7.ld firmware/image/limits.mk
	$(ARM_CC) $(ARCH_$(1)) $(IMG_LDFLAGS) -Wl,-Map=$(IMG_DIR)/pronk_fw_$(1).map $$(IMG_OBJ_$(1)) -lm -o $$@.tmp
	@bad=$$$$($(ARM_NM) $$@.tmp | awk '$$$$2 ~ /^[TtWw]$$$$/ {print $$$$3}' | grep -E '$$(IMG_FORBIDDEN_RE)' || true); \
	  if [ -n "$$$$bad" ]; then echo "image: forbidden symbols linked into $$@: $$$$bad"; rm -f $$@.tmp; exit 1; fi
	@dcalls=$$$$($(ARM_NM) -A -u $$(filter $(IMG_DIR)/$(1)/obj/firmware/% $(IMG_DIR)/$(1)/obj/policy/%,$$(IMG_OBJ_$(1))) \
	    | grep -E '$(IMG_SOFTDOUBLE_RE)' || true); \
	  if [ -n "$$$$dcalls" ]; then echo "image: soft-double calls in the firmware core:"; echo "$$$$dcalls"; rm -f $$@.tmp; exit 1; fi
	@mv $$@.tmp $$@

$(IMG_DIR)/pronk_fw_$(1).bin: $(IMG_DIR)/pronk_fw_$(1).elf
	$(ARM_OBJCOPY) -O binary $$< $$@

.PHONY: image-$(1)
image-$(1): $(IMG_DIR)/pronk_fw_$(1).bin
	@$(IMG_PY) firmware/image/size_report.py $(IMG_DIR)/pronk_fw_$(1).map \
	  --elf $(IMG_DIR)/pronk_fw_$(1).elf --bin $(IMG_DIR)/pronk_fw_$(1).bin \
	  --flash-limit $(PK_FLASH_LIMIT) --ram-limit $(PK_RAM_LIMIT) --stack $(PK_STACK_SIZE) \
	  --nm $(ARM_NM) --objdump $(ARM_OBJDUMP) --label "$(1) ($(MACHINE_$(1)), net $(IMG_NET))"
endef
$(eval $(call PK_IMAGE_template,cm7))
$(eval $(call PK_IMAGE_template,cm4))

image: image-cm7 image-cm4

.PHONY: test-image
test-image: image
TESTS += test-image

# ---------------------------------------------------------------- host side (same harness)
# Fixed -O2 (not $(OPT)): host instruction budgets must not move with the developer's OPT.
TIMING_HOST_CF := -std=c99 -Wall -Wextra -Werror -O2 -g -fno-ipa-icf $(FW_INC) -Itests/timing $(IMG_NET_DEFS)
TIMING_HOST_OBJ := $(patsubst %.c,$(TIMING_DIR)/host/obj/%.o,$(IMG_FW_SRCS))
$(TIMING_DIR)/host/obj/%.o: %.c $(IMG_HDRS)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic -O2 -g $(FW_INC) -Ipolicy/$(IMG_NET) -c $< -o $@
$(TIMING_DIR)/pk_replay_host: $(IMG_HARNESS) $(TIMING_HOST_OBJ) $(IMG_HDRS)
	@mkdir -p $(@D)
	$(CC) $(TIMING_HOST_CF) $(IMG_HARNESS) $(TIMING_HOST_OBJ) -lm -o $@
$(TIMING_DIR)/synth_replay: tests/timing/synth_replay.c $(TIMING_HOST_OBJ) $(IMG_HDRS)
	@mkdir -p $(@D)
	$(CC) $(TIMING_HOST_CF) tests/timing/synth_replay.c $(TIMING_HOST_OBJ) -lm -o $@
# The replay formats against their field tables (tests/timing/pk_replay.h) and the doc.
$(TIMING_DIR)/test_replay_format: tests/timing/test_replay_format.c $(IMG_HDRS)
	@mkdir -p $(@D)
	$(CC) $(TIMING_HOST_CF) -pedantic $< -o $@
.PHONY: test-replay-format
test-replay-format: $(TIMING_DIR)/test_replay_format tests/timing/replay_format.md
	$< tests/timing/replay_format.md
TESTS += test-replay-format

# The recording.  Default: the HIL recording tests/timing/hil_handset.pkr (pronk_sim + pronk_fw
# over LCM, hand-set 0.3 m forward jump; re-record: .venv/bin/python -m train hil-record FILE).
# REPLAY=$(TIMING_SYNTH) uses the synthetic fake-plant jump (tests/timing/synth_replay.c);
# any recording in tests/timing/replay_format.md works.
TIMING_SYNTH := $(TIMING_DIR)/synth_replay.pkr
REPLAY ?= tests/timing/hil_handset.pkr
$(TIMING_SYNTH): $(TIMING_DIR)/synth_replay
	$< $@

# ---------------------------------------------------------------- runs
TIMING_PY := $(IMG_PY) tests/timing/timing.py
.PHONY: timing-run-host timing-run-cm7 timing-run-cm4 timing-run-callgrind timing-measure
timing-run-host: $(TIMING_DIR)/pk_replay_host $(REPLAY)
	$(TIMING_DIR)/pk_replay_host $(REPLAY) $(TIMING_DIR)/host.pko > $(TIMING_DIR)/host.txt
# $(call pk_qemu,CPU,ELF,ARGS,LOG): run the replay image ELF on CPU's QEMU machine with the
# harness arguments ARGS ("RECORDING OUT.pko [policyonly]"), console (PKT lines) to LOG.
pk_qemu = timeout $(QEMU_TIMEOUT) $(QEMU_ARM) -machine $(MACHINE_$(1)) $(QEMU_FLAGS) -kernel $(2) \
  -append "$(3)" > $(4) 2>&1 || { echo "QEMU $(1) run failed:"; cat $(4); exit 1; }
define PK_QEMU_RUN_template
timing-run-$(1): $(IMG_DIR)/pronk_fw_$(1).elf $$(REPLAY)
	@mkdir -p $(TIMING_DIR)
	$$(call pk_qemu,$(1),$$<,$$(REPLAY) $(TIMING_DIR)/$(1).pko,$(TIMING_DIR)/$(1).txt)
endef
$(eval $(call PK_QEMU_RUN_template,cm7))
$(eval $(call PK_QEMU_RUN_template,cm4))
timing-run-callgrind: $(TIMING_DIR)/pk_replay_host $(REPLAY)
	valgrind -q --tool=callgrind --callgrind-out-file=$(TIMING_DIR)/callgrind.out \
	  --compress-strings=no --compress-pos=no \
	  $(TIMING_DIR)/pk_replay_host $(REPLAY) $(TIMING_DIR)/host_cg.pko > $(TIMING_DIR)/host_cg.txt
timing-measure: timing-run-callgrind timing-run-cm7 timing-run-cm4 timing-run-size
	$(TIMING_PY) measure --callgrind $(TIMING_DIR)/callgrind.out \
	  --target cm7=$(TIMING_DIR)/cm7.txt --target cm4=$(TIMING_DIR)/cm4.txt \
	  --size-callgrind $(TIMING_DIR)/size_callgrind.out --size-net pk_policy_$(SIZE_NET) \
	  --size cm7=$(TIMING_DIR)/size_cm7.txt --size cm4=$(TIMING_DIR)/size_cm4.txt \
	  --net pk_policy_$(IMG_NET) --replay $(REPLAY) -o $(TIMING_DIR)/measured.json \
	  --use-action $$(grep -c '^PKT cmd_use_action 1' $(TIMING_DIR)/cm7.txt)

.PHONY: test-replay test-timing timing-rebaseline timing-report
test-replay: timing-run-host timing-run-cm7 timing-run-cm4
	@for t in cm7 cm4; do s=$$(awk '/^PKT stack_used_bytes/ {print $$3}' $(TIMING_DIR)/$$t.txt); \
	  if [ -z "$$s" ] || [ $$s -gt $$(( $(PK_STACK_SIZE) * 3 / 4 )) ]; then \
	    echo "test-replay: $$t stack high-water $$s B above 75% of PK_STACK_SIZE $(PK_STACK_SIZE)"; exit 1; fi; \
	  echo "test-replay: $$t stack high-water $$s of $(PK_STACK_SIZE) B"; done
	$(TIMING_PY) compare $(TIMING_DIR)/host.pko $(TIMING_DIR)/cm7.pko $(TIMING_DIR)/cm4.pko \
	  --recording $(REPLAY)

test-timing: timing-measure
	$(TIMING_PY) check $(TIMING_DIR)/measured.json tests/timing/budget.json

timing-report: timing-measure
	$(TIMING_PY) report $(TIMING_DIR)/measured.json tests/timing/budget.json

# Deliberate act: measure twice (must be identical), then rewrite tests/timing/budget.json.
timing-rebaseline: timing-measure
	cp $(TIMING_DIR)/measured.json $(TIMING_DIR)/measured_first.json
	$(MAKE) --no-print-directory timing-measure
	$(TIMING_PY) rebaseline $(TIMING_DIR)/measured_first.json $(TIMING_DIR)/measured.json tests/timing/budget.json

TESTS += test-replay test-timing

# Further HIL recordings of code paths the hand-set jump does not take, replayed on host, M7
# and M4 (outputs must agree as in test-replay), each with the outcome it must reach and every
# tick inside the budget's tick_worst (timing.py check-ticks).  Their plans come from the
# compiled-in go1 policy: re-record after the policy or the check changes.
#   shorten  0.9 m forward, max_shorten 0.3: refused at full length, flown at 0.90 after 2
#            re-plan ticks, lands      (.venv/bin/python -m train hil-record
#            tests/timing/hil_shorten.pkr --target 0.9,0,0,0,0,0 --max-shorten 0.3)
#   step     0.64 m forward down a 2.8 cm step: passes the thrust samples, refused by the platform
#            clearance samples (reason 13, step_clearance)   (... hil-record tests/timing/hil_step.pkr
#            --target 0.6362634,-0.05931326,-0.02768108,0,0,0)
#   stepup   0.61 m forward-left up a 4.6 cm step: every thrust sample also runs the step-up
#            housing clearance, accepted, lands   (... hil-record tests/timing/hil_stepup.pkr
#            --target 0.600141,0.1013564,0.0461272,0,0,0)
EXTRA_REPLAYS := shorten step stepup
EXTRA_CHECK_shorten := --shortened
EXTRA_CHECK_step := --result 2 --reason 13
EXTRA_CHECK_stepup := --result 4 --reason 0
define PK_EXTRA_REPLAY_template
.PHONY: test-timing-$(1)
test-timing-$(1): $(TIMING_DIR)/pk_replay_host $(IMG_DIR)/pronk_fw_cm7.elf $(IMG_DIR)/pronk_fw_cm4.elf tests/timing/hil_$(1).pkr
	$(TIMING_DIR)/pk_replay_host tests/timing/hil_$(1).pkr $(TIMING_DIR)/$(1)_host.pko > $(TIMING_DIR)/$(1)_host.txt
	$$(call pk_qemu,cm7,$(IMG_DIR)/pronk_fw_cm7.elf,tests/timing/hil_$(1).pkr $(TIMING_DIR)/$(1)_cm7.pko,$(TIMING_DIR)/$(1)_cm7.txt)
	$$(call pk_qemu,cm4,$(IMG_DIR)/pronk_fw_cm4.elf,tests/timing/hil_$(1).pkr $(TIMING_DIR)/$(1)_cm4.pko,$(TIMING_DIR)/$(1)_cm4.txt)
	$(TIMING_PY) compare $(TIMING_DIR)/$(1)_host.pko $(TIMING_DIR)/$(1)_cm7.pko \
	  $(TIMING_DIR)/$(1)_cm4.pko --recording tests/timing/hil_$(1).pkr
	$(TIMING_PY) check-ticks tests/timing/budget.json $(EXTRA_CHECK_$(1)) \
	  --target cm7=$(TIMING_DIR)/$(1)_cm7.txt --target cm4=$(TIMING_DIR)/$(1)_cm4.txt
TESTS += test-timing-$(1)
endef
$(foreach r,$(EXTRA_REPLAYS),$(eval $(call PK_EXTRA_REPLAY_template,$(r))))

# ---------------------------------------------------------------- other networks, same harness
# PK_NETIMG_*_template(NET): build/timing/NET/ holds pronk_fw_{cm7,cm4}_NET.elf and
# pk_replay_host_NET: the same core, harness and flags as the image, with pk_policy_NET compiled
# in instead of $(IMG_NET).  Networks (generated into build/timing/NET/, never committed):
#   refnet    10-512-256-128-13 placeholder (tests/timing/gen_refnet.py): the thesis reference size
#   refsmall  10-64-64-13 random ELU MLP from train/export.py: the size of the shipped go1 policy
define PK_NETIMG_cpu_template
NETOBJ_$(1)_$(2) := $(filter-out %/replay_main.o %/policy/$(IMG_NET)/pk_policy_$(IMG_NET).o,$(IMG_OBJ_$(2))) \
                    $(TIMING_DIR)/$(1)/$(2)/pk_policy_$(1).o $(TIMING_DIR)/$(1)/$(2)/replay_main.o
$(TIMING_DIR)/$(1)/$(2)/pk_policy_$(1).o: $(TIMING_DIR)/$(1)/pk_policy_$(1).c
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(2)) $(IMG_CORE_CF) -c $$< -o $$@
$(TIMING_DIR)/$(1)/$(2)/replay_main.o: $(IMG_HARNESS) $(IMG_HDRS) $(TIMING_DIR)/$(1)/pk_policy_$(1).c
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARCH_$(2)) $(filter-out -DPK_NET%,$(IMG_HARN_CF)) -I$(TIMING_DIR)/$(1) \
	  -DPK_NET_HEADER='"pk_policy_$(1).h"' -DPK_NET=pk_policy_$(1) -c $$< -o $$@
$(TIMING_DIR)/$(1)/pronk_fw_$(2)_$(1).elf: $$(NETOBJ_$(1)_$(2)) firmware/image/cm7.ld
	$(ARM_CC) $(ARCH_$(2)) $(IMG_LDFLAGS) -Wl,-Map=$(TIMING_DIR)/$(1)/pronk_fw_$(2)_$(1).map \
	  $$(NETOBJ_$(1)_$(2)) -lm -o $$@
endef
define PK_NETIMG_host_template
$(TIMING_DIR)/$(1)/host/pk_policy_$(1).o: $(TIMING_DIR)/$(1)/pk_policy_$(1).c
	@mkdir -p $$(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic -O2 -g $(FW_INC) -c $$< -o $$@
$(TIMING_DIR)/$(1)/pk_replay_host_$(1): $(IMG_HARNESS) $(IMG_HDRS) $(TIMING_DIR)/$(1)/host/pk_policy_$(1).o \
                                        $(filter-out %/policy/$(IMG_NET)/pk_policy_$(IMG_NET).o,$(TIMING_HOST_OBJ))
	$(CC) $(filter-out -DPK_NET%,$(TIMING_HOST_CF)) -I$(TIMING_DIR)/$(1) \
	  -DPK_NET_HEADER='"pk_policy_$(1).h"' -DPK_NET=pk_policy_$(1) $(IMG_HARNESS) \
	  $(filter-out %/policy/$(IMG_NET)/pk_policy_$(IMG_NET).o,$(TIMING_HOST_OBJ)) \
	  $(TIMING_DIR)/$(1)/host/pk_policy_$(1).o -lm -o $$@
endef
$(foreach n,refnet refsmall,$(foreach c,cm7 cm4,$(eval $(call PK_NETIMG_cpu_template,$(n),$(c))))$(eval $(call PK_NETIMG_host_template,$(n))))

$(TIMING_DIR)/refnet/pk_policy_refnet.c: tests/timing/gen_refnet.py
	$(IMG_PY) $< $(@D)
$(TIMING_DIR)/refsmall/pk_policy_refsmall.c: train/export.py
	$(PY) -m train export --random --seed 2 --hidden 64,64 --robot go1 --name refsmall --out $(@D)

# ---------------------------------------------------------------- shipped-size policy call
# The recording flies an explicit action, so its command tick has no policy call: the
# worst-tick row adds the call of a network of the SHIPPED size.  That is the go1 policy itself
# once policy/go1 exists (the image's own net), until then refsmall (same 10-64-64-13 shape).
# The harness's `policyonly` mode runs just that call on the recorded target.
SIZE_NET     := $(if $(filter go1,$(IMG_NET)),$(IMG_NET),refsmall)
size_elf      = $(if $(filter go1,$(IMG_NET)),$(IMG_DIR)/pronk_fw_$(1).elf,$(TIMING_DIR)/refsmall/pronk_fw_$(1)_refsmall.elf)
SIZE_HOST    := $(if $(filter go1,$(IMG_NET)),$(TIMING_DIR)/pk_replay_host,$(TIMING_DIR)/refsmall/pk_replay_host_refsmall)
.PHONY: timing-run-size
timing-run-size: $(call size_elf,cm7) $(call size_elf,cm4) $(SIZE_HOST) $(REPLAY)
	@mkdir -p $(TIMING_DIR)
	valgrind -q --tool=callgrind --callgrind-out-file=$(TIMING_DIR)/size_callgrind.out \
	  --compress-strings=no --compress-pos=no \
	  $(SIZE_HOST) $(REPLAY) $(TIMING_DIR)/size_host.pko policyonly > $(TIMING_DIR)/size_host.txt
	$(call pk_qemu,cm7,$(call size_elf,cm7),$(REPLAY) $(TIMING_DIR)/size_cm7.pko policyonly,$(TIMING_DIR)/size_cm7.txt)
	$(call pk_qemu,cm4,$(call size_elf,cm4),$(REPLAY) $(TIMING_DIR)/size_cm4.pko policyonly,$(TIMING_DIR)/size_cm4.txt)

# ---------------------------------------------------------------- reference-size network cost
# Not a test: what a network costs per policy call on the Cortex-M7 (the whole replay with it
# compiled in) and whether its float32 weights fit the flash limit.
#   make timing-refnet               10-512-256-128-13 (thesis reference, ~170 k multiply-adds)
#   make timing-refnet NET=refsmall  10-64-64-13 (the shipped go1 size, random weights)
NET ?= refnet
.PHONY: timing-refnet
timing-refnet: $(TIMING_DIR)/$(NET)/pronk_fw_cm7_$(NET).elf $(REPLAY)
	$(call pk_qemu,cm7,$<,$(REPLAY) $(TIMING_DIR)/$(NET)/cm7.pko,$(TIMING_DIR)/$(NET)/cm7.txt)
	@grep -E '^PKT (policy|net) ' $(TIMING_DIR)/$(NET)/cm7.txt
	-@$(IMG_PY) firmware/image/size_report.py $(TIMING_DIR)/$(NET)/pronk_fw_cm7_$(NET).map \
	  --flash-limit $(PK_FLASH_LIMIT) --ram-limit $(PK_RAM_LIMIT) --stack $(PK_STACK_SIZE) --label "cm7 with $(NET)" \
	  | grep -E 'net_$(NET)|pk_policy_$(NET) |flash |RAM |FAILED'
