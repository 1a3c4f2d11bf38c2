# train/env/env.mk - libpronk_env.so: the in-process batched environment (sim core + firmware core).
PKE_LIB  := $(BUILD)/lib/libpronk_env.so
PKS_LIB  ?= $(BUILD)/lib/libpks_sim.a
PKE_SRCS := train/env/pke_env.c train/env/pke_scene.c train/env/pke_score.c train/env/pke_contracts.c
PKE_CFLAGS := -std=gnu99 -Wall -Wextra -Werror $(OPT) -fPIC $(FW_INC) -Isim_host/core -Ifirmware/port -Ipolicy -Itrain/env

$(PKE_LIB): $(PKE_SRCS) train/env/pke_env.h train/env/pke_scene.h train/env/pke_score.h $(FW_POLICY_REG) $(PKS_LIB) $(FW_CORE_LIB) $(POLICY_LIB)
	@mkdir -p $(@D) $(BUILD)/obj/env
	$(CC) $(PKE_CFLAGS) -c train/env/pke_env.c -o $(BUILD)/obj/env/pke_env.o
	$(CC) $(PKE_CFLAGS) -c train/env/pke_scene.c -o $(BUILD)/obj/env/pke_scene.o
	$(CC) $(PKE_CFLAGS) -c train/env/pke_score.c -o $(BUILD)/obj/env/pke_score.o
	$(CC) $(PKE_CFLAGS) -c train/env/pke_contracts.c -o $(BUILD)/obj/env/pke_contracts.o
	$(CC) $(PKE_CFLAGS) -c $(FW_POLICY_REG) -o $(BUILD)/obj/env/fw_policies.o
	$(CXX) -shared -o $@ $(BUILD)/obj/env/pke_env.o $(BUILD)/obj/env/pke_scene.o \
	  $(BUILD)/obj/env/pke_score.o $(BUILD)/obj/env/pke_contracts.o $(BUILD)/obj/env/fw_policies.o \
	  $(PKS_LIB) $(POLICY_LIB) $(FW_CORE_LIB) -lmujoco -lpthread -lm

ALL_TARGETS += $(PKE_LIB)

# cmocka test of the static step scenes (tests/train/env mirrors train/env)
PKE_SCENE_TEST := $(BIN)/test_env_scene
$(PKE_SCENE_TEST): tests/train/env/test_scene.c train/env/pke_scene.c train/env/pke_scene.h $(FW_CORE_LIB)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic $(OPT) $(FW_INC) -Itrain/env \
	  tests/train/env/test_scene.c train/env/pke_scene.c $(FW_CORE_LIB) -lcmocka -lm -o $@

.PHONY: test_env_scene
test_env_scene: $(PKE_SCENE_TEST)
	$<
TESTS += test_env_scene
