# pronk top-level build.  Each area owns a fragment:
#   mk/lcm.mk            LCM types -> C / C++ / Python (generated at build time)
#   firmware/firmware.mk firmware core (strict C99) and its unit tests
#   firmware/port/port.mk  the LCM port: build/bin/pronk_fw
#   sim_host/sim_host.mk sim core library + pronk_sim host
#   policy/policy.mk     compiled-in networks, ONNX Runtime conformance
#   tests/tests.mk       unit, reference and integration tests
#   firmware/image/image.mk  Cortex-M7 image (make image)
#   train/train.mk       in-process environment library and Python entry points
#   mk/visual.mk         video, report, viewer, lcm-spy and their tests (docs/visual.md)
# `make` builds everything for the host, `make test` runs every test, `make deps` installs.
SHELL    := /bin/bash
BUILD    := build
BIN      := $(BUILD)/bin
PY       := .venv/bin/python
CC       ?= gcc
CXX      ?= g++
OPT      ?= -O2 -g

# Firmware core: strict C99, no heap, no I/O.
FW_STD    := -std=c99 -Wall -Wextra -Werror -pedantic
# Include roots: the core's headers (pronk/...) and msgs/ (pronk_channels.h, pronk_fields.h).
FW_INC    := -Ifirmware/core/include -Imsgs
CXXFLAGS_HOST := -std=c++17 -Wall -Wextra -Werror $(OPT) -fPIC

ALL_TARGETS :=
TESTS :=

.PHONY: all test deps clean hil-demo image
all: build-all

deps:
	bash mk/deps.sh

include mk/lint.mk
include mk/lcm.mk
include firmware/firmware.mk
include sim_host/sim_host.mk
include policy/policy.mk
include firmware/port/port.mk
include tests/tests.mk
include tests/fuzz/fuzz.mk
include firmware/image/image.mk
include firmware/image/pil.mk
include train/env/env.mk
include train/train.mk
include mk/visual.mk

build-all: $(ALL_TARGETS)

# Every test target is independent; run them in order and stop at the first failure.
# `make test` installs what it needs first (idempotent), then builds, then runs every test.
test:
	@bash mk/deps.sh
	@$(MAKE) --no-print-directory build-all
	@set -e; for t in $(TESTS); do echo "=== $$t"; $(MAKE) --no-print-directory $$t; done; echo "=== all tests passed"

# The main job: an HIL jump demo (pronk_sim + pronk_fw over LCM in lockstep) on the shipped
# Go1 policy.  HANDSET=1 flies the hand-tuned 0.3 m forward action instead of the policy.
HIL_ARGS ?=
hil-demo:
	@bash mk/deps.sh
	@$(MAKE) --no-print-directory build-all
	$(PY) -m train hil-demo $(if $(HANDSET),--handset) $(HIL_ARGS)

clean:
	rm -rf $(BUILD)
