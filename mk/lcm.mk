# LCM message types: msgs/*.lcm -> build/gen/{c,cpp,py} with lcm-gen at build time, and the
# hand-written LCM side of pronk in msgs/ (pronk_wire: pk_* <-> pronk_* conversions; pronk_lcm:
# lcm_create retries, socket wait; pronk_clock: the monotonic clock, no LCM), all in
# build/lib/libpronk_msgs.a (one object each: a program links only what it calls).
# Include roots: msgs/ is part of FW_INC (Makefile); LCM_INC adds the generated C headers.
LCM_SRC   := $(wildcard msgs/*.lcm)
GEN       := $(BUILD)/gen
LCM_INC   := -I$(GEN)/c
LCM_STAMP := $(GEN)/.lcm_stamp
LCM_C_SRC = $(patsubst msgs/%.lcm,$(GEN)/c/pronk_%.c,$(LCM_SRC))
LCM_C_LIB := $(BUILD)/lib/libpronk_msgs.a
LCM_OBJ   := $(BUILD)/obj/msgs
LCM_GEN_OBJ = $(patsubst $(GEN)/c/%.c,$(LCM_OBJ)/gen/%.o,$(LCM_C_SRC))
WIRE_SRC  := msgs/pronk_wire.c msgs/pronk_lcm.c msgs/pronk_clock.c msgs/pronk_frame.c
WIRE_OBJ  := $(patsubst msgs/%.c,$(LCM_OBJ)/%.o,$(WIRE_SRC))

$(LCM_STAMP): $(LCM_SRC)
	@mkdir -p $(GEN)/c $(GEN)/cpp $(GEN)/py
	lcm-gen -c --c-cpath $(GEN)/c --c-hpath $(GEN)/c $(LCM_SRC)
	lcm-gen -x --cpp-hpath $(GEN)/cpp $(LCM_SRC)
	lcm-gen -p --ppath $(GEN)/py $(LCM_SRC)
	@touch $@

$(LCM_C_SRC): $(LCM_STAMP)

# Generated C does not pass -pedantic -Werror: it gets its own flags.
$(LCM_OBJ)/gen/%.o: $(GEN)/c/%.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=gnu99 -O2 -fPIC -I$(GEN)/c -c $< -o $@

$(LCM_OBJ)/%.o: msgs/%.c msgs/%.h $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic $(OPT) -fPIC -MMD -MP $(FW_INC) $(LCM_INC) -c $< -o $@

$(LCM_C_LIB): $(LCM_GEN_OBJ) $(WIRE_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

-include $(wildcard $(LCM_OBJ)/*.d)

ALL_TARGETS += $(LCM_C_LIB)

# msgs/pronk_wire against the generated LCM code (tests/msgs mirrors msgs).
$(BIN)/test_wire: tests/msgs/test_wire.c $(LCM_C_LIB)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic $(OPT) $(FW_INC) $(LCM_INC) $< $(LCM_C_LIB) -llcm -o $@
.PHONY: test-wire
test-wire: $(BIN)/test_wire
	$<
TESTS += test-wire
