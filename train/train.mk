# train/train.mk - the train Python package (python -m train <command>, train/README.md):
# its tests and its lint.

# ---- training package tests ---------------------------------------------------------------
# Fast CPU tests of the package: import graph, reward, region, hindsight, CLI checks and a
# training smoke run; against build/lib/libpronk_env.so when it exists, else on the analytic
# test double train/harness/fake_env.py (printed notice).
.PHONY: test-train
test-train:
	$(PY) -m pytest tests/train -q
TESTS += test-train

# ---- Python lint (ruff, pinned in requirements.txt; settings in pyproject.toml) ----------
.PHONY: lint-py
lint-py:
	$(PY) -m ruff check train tests
