# train: filled in by its owner

# ---- training package tests (owner: train/ Python package) -------------------------------
# Fast CPU tests of the reward and a training smoke run; against build/lib/libpronk_env.so
# when it exists, else on the analytic test double train/harness/fake_env.py (printed notice).
.PHONY: test-train
test-train:
	$(PY) -m pytest tests/train -q
TESTS += test-train
# ---- end training package tests ----------------------------------------------------------
