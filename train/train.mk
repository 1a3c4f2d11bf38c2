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
