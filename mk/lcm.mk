# LCM message types: msgs/*.lcm -> build/gen/{c,cpp,py} with lcm-gen at build time.
LCM_SRC   := $(wildcard msgs/*.lcm)
GEN       := $(BUILD)/gen
LCM_STAMP := $(GEN)/.lcm_stamp
LCM_C_SRC = $(patsubst msgs/%.lcm,$(GEN)/c/pronk_%.c,$(LCM_SRC))
LCM_C_LIB := $(BUILD)/lib/libpronk_msgs.a

$(LCM_STAMP): $(LCM_SRC)
	@mkdir -p $(GEN)/c $(GEN)/cpp $(GEN)/py
	lcm-gen -c --c-cpath $(GEN)/c --c-hpath $(GEN)/c $(LCM_SRC)
	lcm-gen -x --cpp-hpath $(GEN)/cpp $(LCM_SRC)
	lcm-gen -p --ppath $(GEN)/py $(LCM_SRC)
	@touch $@

$(LCM_C_SRC): $(LCM_STAMP)

# Generated C does not pass -pedantic -Werror: it gets its own flags.
$(LCM_C_LIB): $(LCM_STAMP)
	@mkdir -p $(BUILD)/obj/msgs $(BUILD)/lib
	for f in $(LCM_C_SRC); do $(CC) -std=gnu99 -O2 -fPIC -I$(GEN)/c -c $$f -o $(BUILD)/obj/msgs/$$(basename $$f .c).o || exit 1; done
	ar rcs $@ $(BUILD)/obj/msgs/*.o

ALL_TARGETS += $(LCM_C_LIB)
