"""train.export.pipeline_stages: the shipped policy's metadata sums every stage that led to it
(warm-start tables and chained runs), read from the files themselves."""

import numpy as np
import pytest
import torch

from train.export import pipeline_stages


def _ckpt(path, episodes, wall, it, policy):
    torch.save(
        {
            "metadata": {
                "algo": "search-distill",
                "episodes": episodes,
                "wall_s": wall,
                "iter": it,
                "config": {"policy": policy},
            }
        },
        path,
    )


def test_chain_of_tables_and_runs(tmp_path):
    w1, w2 = tmp_path / "w1.npz", tmp_path / "w2.npz"
    np.savez(w1, episodes=100, wall_s=1.5, init="")
    np.savez(w2, episodes=200, wall_s=2.5, init=str(w1), cmd="python -m train warmstart ...")
    a, b = tmp_path / "a.pt", tmp_path / "b.pt"
    _ckpt(a, 1000, 10.0, 4, {"init": "table", "init_table": str(w2)})
    _ckpt(b, 50, 1.0, 1, {"init": "ckpt", "init_ckpt": str(a)})
    st = pipeline_stages(str(b))
    assert [s["episodes"] for s in st] == [100, 200, 1000, 50]
    assert [s["kind"] for s in st] == ["warmstart", "warmstart", "search-distill", "search-distill"]
    assert st[1]["cmd"].startswith("python -m train warmstart")
    assert sum(s["wall_s"] for s in st) == pytest.approx(15.0)


def test_missing_stage_raises(tmp_path):
    b = tmp_path / "b.pt"
    _ckpt(b, 50, 1.0, 1, {"init": "ckpt", "init_ckpt": str(tmp_path / "gone.pt")})
    with pytest.raises(OSError):
        pipeline_stages(str(b))
