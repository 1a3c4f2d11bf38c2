# train/train.mk - the train Python package (python -m train <command>, train/README.md):
# its tests and its lint.

# ---- training package tests ---------------------------------------------------------------
# Fast CPU tests of the package: import graph, contracts, reward, region, hindsight, CLI checks
# and a training smoke run, against build/lib/libpronk_env.so.  The package reads its contracts
# (enumerations, dimensions, robot struct: train/contracts.py) from the library at import time,
# so every target running it - these and the exporter's (policy/policy.mk, refsmall in
# firmware/image/image.mk) - builds it first.
.PHONY: test-train
test-train:
	$(PY) -m pytest tests/train -q
TESTS += test-train
test-train test_policy_regen test_policy_export: $(PKE_LIB)
$(TIMING_DIR)/refsmall/pk_policy_refsmall.c: | $(PKE_LIB)

# ---- the Ray backend on a real cluster ------------------------------------------------------
# train/harness/ray_env.py against the local pool, bit for bit: a two-node Ray cluster on this
# machine (tests/cluster/loopback_cluster.py: two raylets of 1 CPU in private network, pid and
# mount namespaces with only `lo`, usage stats off, no dashboard) flies an evaluation set, the
# check knob, a batch with a killed actor and a two-round search-distill run through 1 and 2
# actors; `--backend ray`'s own instance listens on 127.0.0.1 only.  Needs root (unshare) and ray.
.PHONY: test-cluster
test-cluster: $(PKE_LIB)
	RAY_USAGE_STATS_ENABLED=0 $(PY) -m pytest tests/cluster -q
TESTS += test-cluster

# ---- Python lint (ruff, pinned in requirements.txt; settings in pyproject.toml) ----------
.PHONY: lint-py
lint-py:
	$(PY) -m ruff check train tests
