"""Experiments over seeds: the loop on two tiny corpora, intervals, agreement and verdicts."""

from __future__ import annotations

import math

import pytest

from assistant.learning import THRESHOLDS
from assistant.learning.synthetic import write_sessions
from assistant.study.experiments import across, seeds


@pytest.fixture(scope="module")
def two_corpora(tmp_path_factory):
    root = tmp_path_factory.mktemp("corpora")
    return seeds.GeneratedCorpora(
        cache_dir=root / "cache",
        committed=root / "none",
        generate=lambda seed, out: write_sessions(out, n_users=3, seed=seed),
    )


def test_phase1_over_two_corpora(two_corpora, tmp_path):
    result = across.run_phase1_seeds(
        two_corpora, [5, 6], tmp_path, thresholds=THRESHOLDS, write_seed_reports=False
    )
    assert result.seeds == [5, 6] and len(set(result.folders)) == 2
    by_name = {r["figure"]: r for r in result.across}
    row = by_name["all_users/all: offline − online"]
    a, b = row["values"]
    assert a != b  # two corpora, two draws
    assert row["mean"] == pytest.approx((a + b) / 2)
    assert row["low"] < row["mean"] < row["high"]  # the 95 % t-interval with 1 dof
    assert row["high"] - row["mean"] == pytest.approx(12.706 * abs(a - b) / 2, rel=1e-3)
    for f in result.findings[""]:
        assert f["measured"] <= f["seeds"] == 2
        assert 0 <= f["agree"] <= f["measured"]
        assert f["verdict"] == seeds.verdict(f["agree"], f["measured"])
    text = result.summary.read_text()
    assert "Seeds 5, 6 (2)" in text and "Which findings reproduce" in text


def test_phase2_over_two_corpora_both_readings(two_corpora, tmp_path):
    result = across.run_phase2_seeds(
        two_corpora, [5, 6], tmp_path, batches=2, write_seed_reports=False
    )
    assert set(result.findings) == {"within", "last"}
    names = {r["figure"] for r in result.across}
    assert "within unfiltered train 3 test 2: accuracy" in names
    assert "last filtered train 3 test 2: coverage" in names
    for reading in ("within", "last"):
        agg = next(f for f in result.findings[reading] if f["finding"] == "aggregate")
        assert len(agg["values"]) == 2


def test_interval_and_verdict():
    r = seeds.interval([0.8, 0.9, None, math.nan, 1.0])
    assert r["n"] == 3 and r["mean"] == pytest.approx(0.9)
    assert r["high"] - r["mean"] == pytest.approx(4.303 * 0.1 / math.sqrt(3), rel=1e-3)
    assert seeds.interval([])["mean"] is None
    assert [seeds.verdict(k, 5) for k in range(6)] == [
        "does not reproduce",
        "does not reproduce",
        "seed-dependent",
        "seed-dependent",
        "reproduces",
        "reproduces",
    ]
    with pytest.raises(ValueError, match="at least 1 seed"):
        seeds.seed_list(1, 0)


def test_the_committed_corpus_is_reused_for_its_seed(tmp_path):
    from assistant.paths import CORPUS_DIR

    source = seeds.GeneratedCorpora(cache_dir=tmp_path, generate=lambda s, o: 1 / 0)
    assert source.folder(2010) == CORPUS_DIR and source.generated == []
