# tests/firmware/jump.mk - cmocka unit test of the jump phase machine (pk_jump.c), built like
# the other tests/firmware/test_<module>.c (included from firmware/firmware.mk).
#   test_fw_jump       the tests (in TESTS)
FW_JUMP_TEST := $(BIN)/test_fw_jump

$(FW_JUMP_TEST): tests/firmware/test_jump.c tests/firmware/fw_test_util.h $(FW_CORE_LIB)
	@mkdir -p $(@D)
	$(CC) $(FW_TEST_CFLAGS) -Itests/firmware $< $(FW_CORE_LIB) -lcmocka -lm -o $@

.PHONY: test_fw_jump
test_fw_jump: $(FW_JUMP_TEST)
	$<

TESTS += test_fw_jump
