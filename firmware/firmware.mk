# firmware/firmware.mk - firmware core (strict C99, no heap, no I/O) and its unit tests.
# Exports for other fragments (port, env library, image):
#   FW_CORE_SRCS  core sources: every firmware/core/src/*.c and firmware/core/robots/*.c
#   FW_CORE_OBJS  their objects (strict C99 + -fPIC)
#   FW_CORE_LIB   build/lib/libpronk_core.a
# Link the archive with -lm.  The port (firmware/port) is built by its own rules.

FW_OBJ_DIR   := $(BUILD)/obj/fw
FW_CORE_SRCS := $(sort $(wildcard firmware/core/src/*.c) $(wildcard firmware/core/robots/*.c))
FW_CORE_OBJS := $(patsubst firmware/%.c,$(FW_OBJ_DIR)/%.o,$(FW_CORE_SRCS))
FW_CORE_LIB  := $(BUILD)/lib/libpronk_core.a
FW_CFLAGS    := $(FW_STD) $(FW_INC) $(OPT) -fPIC

$(FW_CORE_OBJS): $(FW_OBJ_DIR)/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(CC) $(FW_CFLAGS) -MMD -MP -c $< -o $@

# The archive is rebuilt from scratch whenever the object list changes (a removed source
# must not leave a stale member behind); the list file is rewritten only when it differs.
FW_CORE_LIST := $(FW_OBJ_DIR)/core_objs.list
$(FW_CORE_LIST): FORCE
	@mkdir -p $(@D)
	@echo '$(FW_CORE_OBJS)' | cmp -s - $@ || echo '$(FW_CORE_OBJS)' > $@

$(FW_CORE_LIB): $(FW_CORE_OBJS) $(FW_CORE_LIST)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $(FW_CORE_OBJS)

.PHONY: FORCE
FORCE:

ALL_TARGETS += $(FW_CORE_LIB)

# ---------------------------------------------------------------------------------------
# No heap and no stdio in the core: fail if any core object references one of these.
FW_FORBIDDEN_RE := ^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|__libc_malloc|.*printf.*|puts|putchar|fputs|fputc|putc|fopen.*|fclose|fread|fwrite|fflush|fgets|fgetc|getc|getchar|.*scanf.*|perror|fseek|ftell|rewind|tmpfile|freopen|fdopen|setvbuf|stdout|stderr|stdin)$$

.PHONY: check_fw_nm
check_fw_nm: $(FW_CORE_LIB)
	@undef=$$(nm -u $(FW_CORE_LIB) | awk 'NF >= 2 {print $$NF}' | sed 's/@.*//' | sort -u); \
	defs=$$(nm --defined-only $(FW_CORE_LIB) | awk 'NF >= 3 {print $$NF}' | sort -u); \
	ext=$$(comm -23 <(echo "$$undef") <(echo "$$defs") | tr '\n' ' '); \
	bad=$$(echo "$$undef" | grep -E '$(FW_FORBIDDEN_RE)' || true); \
	if [ -n "$$bad" ]; then echo "check_fw_nm: FAIL, forbidden symbols in $(FW_CORE_LIB):"; \
	  nm -A -u $(FW_CORE_LIB) | grep -E -w "$$(echo $$bad | tr ' ' '|')"; exit 1; fi; \
	echo "check_fw_nm: OK, external symbols of $(FW_CORE_LIB): $$ext"

TESTS += check_fw_nm

# ---------------------------------------------------------------------------------------
# Unit tests (cmocka): tests/firmware/test_<module>.c -> build/bin/test_fw_<module>
FW_TEST_CFLAGS := -std=c99 -Wall -Wextra -Werror $(FW_INC) $(OPT)
FW_TEST_MODS   := kin traj wbc ballistic pd detect check plan sensor
FW_TEST_BINS   := $(patsubst %,$(BIN)/test_fw_%,$(FW_TEST_MODS))

$(FW_TEST_BINS): $(BIN)/test_fw_%: tests/firmware/test_%.c tests/firmware/fw_test_util.h $(FW_CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(FW_TEST_CFLAGS) -Itests/firmware $< $(FW_CORE_LIB) -lcmocka -lm -o $@

.PHONY: $(patsubst %,test_fw_%,$(FW_TEST_MODS))
$(patsubst %,test_fw_%,$(FW_TEST_MODS)): test_fw_%: $(BIN)/test_fw_%
	$<

TESTS += $(patsubst %,test_fw_%,$(FW_TEST_MODS))
include tests/firmware/jump.mk

# Independent double-precision reference (Eigen 3.4): kinematics, Jacobian, force split.
FW_EIGEN_INC := -isystem /usr/include/eigen3
$(BIN)/ref_kin_wbc: tests/ref/ref_kin_wbc.cpp $(FW_CORE_LIB)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_HOST) $(FW_EIGEN_INC) $(FW_INC) $< $(FW_CORE_LIB) -lm -o $@

.PHONY: test_ref_kin_wbc
test_ref_kin_wbc: $(BIN)/ref_kin_wbc
	$<

TESTS += test_ref_kin_wbc

.PHONY: fw-core fw-test
fw-core: $(FW_CORE_LIB)
fw-test: $(filter check_fw_nm test_fw_% test_ref_kin_wbc,$(TESTS))
	@set -e; for t in $^; do echo "=== $$t"; $(MAKE) --no-print-directory $$t; done

-include $(FW_CORE_OBJS:.o=.d)
