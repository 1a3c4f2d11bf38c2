# mk/lint.mk - the habits: one layout, a static analyser on the firmware core, the Python
# linter, and a compilation database for editors.
#   make lint     clang-format check (no file changed) + cppcheck on firmware/core + function
#                 lengths (mk/fnlen.py) + ruff;
#                 first of the TESTS, so `make test` runs it
#   make format   clang-format in place over the same files, ruff format over train/ tests/
#   make compdb   compile_commands.json at the repo root (gitignored) from a dry run of the
#                 real build (mk/compdb.py), for clangd / clang-tidy / editors
#   make tidy     clang-tidy (.clang-tidy) on the firmware core through compile_commands.json
#                 (not part of lint; skipped with a message if clang-tidy is not installed)
# Tools: Debian packages clang-format-19 and cppcheck (mk/deps.sh); ruff from the venv.

CLANG_FORMAT ?= clang-format-19
CPPCHECK     ?= cppcheck
CLANG_TIDY   ?= clang-tidy

# --- layout ----------------------------------------------------------------------------------
# Hand-written C / C++ under these folders (build/ and the generated LCM code are elsewhere).
LINT_C_DIRS := firmware sim_host train/env msgs policy/ort_check
# Not formatted, each for a reason:
#   firmware/core/robots/*.c   parameter tables (designated initializers) laid out as rows:
#                              per-leg poses four legs to a line, related fields side by side,
#                              each with its unit comment; clang-format breaks them apart
#   policy/*/pk_policy_*.[ch]  generated network weights (policy export); outside LINT_C_DIRS
LINT_FORMAT_EXCLUDE := $(wildcard firmware/core/robots/*.c)
LINT_C_SRCS := $(filter-out $(LINT_FORMAT_EXCLUDE),\
  $(sort $(shell find $(LINT_C_DIRS) -type f \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) 2>/dev/null)))

# --- static analysis of the firmware core --------------------------------------------------
# C99 as compiled; warnings, style, performance and portability checks (inconclusive ones
# too); every finding fails.  Suppressions, each with its reason: mk/cppcheck.supp.
CPPCHECK_FLAGS := --std=c99 --language=c -Ifirmware/core/include \
  --enable=warning,style,performance,portability --inconclusive \
  --suppressions-list=mk/cppcheck.supp --error-exitcode=1 --quiet \
  --template='{file}:{line}: {severity} ({id}): {message}'
CPPCHECK_SRCS := firmware/core/src firmware/core/robots

.PHONY: lint lint-format lint-cppcheck lint-fnlen lint-ruff format compdb tidy

lint: lint-format lint-cppcheck lint-fnlen lint-ruff

lint-format:
	@command -v $(CLANG_FORMAT) >/dev/null || { echo "lint: $(CLANG_FORMAT) not installed (make deps)"; exit 1; }
	@$(CLANG_FORMAT) --dry-run -Werror $(LINT_C_SRCS) \
	  || { echo "lint: the files above are not formatted; run: make format"; exit 1; }
	@echo "lint: clang-format OK ($(words $(LINT_C_SRCS)) files)"

lint-cppcheck:
	@command -v $(CPPCHECK) >/dev/null || { echo "lint: $(CPPCHECK) not installed (make deps)"; exit 1; }
	@$(CPPCHECK) $(CPPCHECK_FLAGS) $(CPPCHECK_SRCS)
	@echo "lint: cppcheck OK ($(CPPCHECK_SRCS))"

# Functions short enough to read whole: no body in the firmware core or the environment library
# longer than FNLEN_MAX lines (mk/fnlen.py prints the longest).
FNLEN_MAX  := 80
FNLEN_DIRS := firmware/core/src train/env
lint-fnlen:
	@python3 mk/fnlen.py --max $(FNLEN_MAX) $(FNLEN_DIRS)

# ruff is configured in pyproject.toml and pinned in requirements.txt (make deps installs it).
lint-ruff:
	@$(PY) -m ruff --version >/dev/null 2>&1 || { echo "lint: ruff not installed in .venv (make deps)"; exit 1; }
	@$(PY) -m ruff check train tests && $(PY) -m ruff format --check -q train tests \
	  || { echo "lint: ruff found the above (format: $(PY) -m ruff format train tests)"; exit 1; }
	@echo "lint: ruff check + format OK"

format:
	@command -v $(CLANG_FORMAT) >/dev/null || { echo "format: $(CLANG_FORMAT) not installed (make deps)"; exit 1; }
	$(CLANG_FORMAT) -i $(LINT_C_SRCS)
	$(PY) -m ruff format -q train tests

TESTS += lint

# --- compilation database ------------------------------------------------------------------
# The compile lines of everything `make` and `make test` build (dry run: nothing is built or
# run), plus the synthetic replay generator.  Run `make` once too, for the generated LCM
# headers (build/gen/c) the host and port include.
COMPDB_TARGETS = build-all $(filter-out lint,$(TESTS)) $(TIMING_SYNTH)
compdb:
	@mkdir -p $(BUILD)
	@$(MAKE) --no-print-directory -Bn $(COMPDB_TARGETS) > $(BUILD)/compdb.dryrun
	@python3 mk/compdb.py < $(BUILD)/compdb.dryrun > compile_commands.json
	@echo "compdb: wrote compile_commands.json"

tidy: compdb
	@if command -v $(CLANG_TIDY) >/dev/null; then \
	  $(CLANG_TIDY) -p . --quiet --warnings-as-errors='*' $(sort $(wildcard firmware/core/src/*.c firmware/core/robots/*.c)); \
	else echo "tidy: $(CLANG_TIDY) not installed (Debian: clang-tidy), skipped"; fi
