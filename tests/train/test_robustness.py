"""`python -m train robustness` (train/analysis/robustness.py): the scoring of one condition
(refusals as standing still, failures out of the errors), the goals, the conditions (nominal
and both ends of every perturbation range), and a tiny end-to-end run writing its page."""

import numpy as np
import pytest

from train import contracts
from train.analysis import robustness as rb
from train.harness.envlib import lib_available
from train.protocol import RESULT_FAILED, RESULT_LANDED, RESULT_REJECTED

pytestmark = pytest.mark.skipif(not lib_available(), reason="needs build/lib/libpronk_env.so")


def test_score_refused_as_standing_still_failed_out():
    t_flat = np.array([[0.3, 0.4, 0, 0, 0, 0], [0.6, 0, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0]], np.float32)
    t_twist = np.array([[0, 0, 0, 0, 0, -0.5], [0, 0, 0, 0, 0, 1.0]], np.float32)
    s = {
        "result": np.array([RESULT_LANDED, RESULT_REJECTED, RESULT_FAILED, RESULT_LANDED, RESULT_REJECTED]),
        "xy_err": np.array([0.02, 0.0, 0.5, 0.01, 0.0]),
        "yaw_err": np.array([0.0, 0.0, 0.0, 0.03, 0.0]),
    }
    r = rb.score(t_flat, t_twist, s)
    assert r["landed"] == pytest.approx(2 / 5) and r["failed"] == pytest.approx(1 / 5)
    assert r["refused"] == pytest.approx(2 / 5)
    assert r["flat_err"] == pytest.approx((0.02 + 0.6) / 2)  # refused = |target|, failed left out
    assert r["flat_err_landed"] == pytest.approx(0.02)
    assert r["twist_err"] == pytest.approx((0.03 + 1.0) / 2)
    nom = dict(r)
    assert rb.ratios(r, nom)["missed"] == ["failed"]  # 20 % failed > 1 %
    worse = dict(r, landed=0.9 * r["landed"], failed=0.0, flat_err_landed=2.5 * r["flat_err_landed"])
    assert rb.ratios(worse, nom)["missed"] == ["landed", "flat error of landed jumps"]


def test_conditions_cover_both_ends_of_every_range():
    c = rb.conditions()
    assert c[0] == ("nominal", {})
    table = contracts.perturbations()
    assert len(c) == 1 + 2 * len(table)
    for name, f in table.items():
        assert {f["lo"], f["hi"]} == {kw[name] for _, kw in c[1:] if name in kw}


def test_cli_writes_page_and_figure(tmp_path):
    out, img = tmp_path / "r.md", tmp_path / "img" / "r.png"
    rc = rb.main_robustness(
        ["--n", "10", "--out", str(out), "--img", str(img), "--csv-dir", str(tmp_path / "csv")]
    )
    assert rc == 0 and img.stat().st_size > 10000
    text = out.read_text()
    assert "`python -m train robustness --n 10`" in text
    rows = [line for line in text.splitlines() if line.startswith("|")]
    assert len(rows) == 2 + len(rb.conditions())  # header, rule, one row per condition
    assert len(list((tmp_path / "csv").glob("*.csv"))) == len(rb.conditions())
