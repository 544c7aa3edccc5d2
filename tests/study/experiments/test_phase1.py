"""Phase I experiments: the scenario orderings, what is paired, and the figures' shape."""

from __future__ import annotations

import pytest

from assistant.learning import PaperPredictor
from assistant.study.experiments import phase1
from assistant.study.experiments.study import load_study


@pytest.fixture(scope="module")
def study(study_dir):
    return load_study(study_dir)


@pytest.fixture(scope="module")
def results(study):
    return phase1.run_all(study)


def test_study_order_groups_and_objects(study):
    assert study.users == ["u01", "u02", "u03", "u04", "u05", "u06"]
    assert study.objects == ["spoon", "tweezers", "key", "clip"]
    assert study.users_of("beginner") == ["u01", "u04"]
    assert study.simulated is True
    assert len(study) == 24


def test_scenario_chains(study):
    per_user = phase1.chains(study, "per_user")
    assert per_user[0] == ("beginner", [("u01", o) for o in study.objects])
    within = dict(phase1.chains(study, "within_group"))
    assert within["beginner"][:3] == [("u01", "spoon"), ("u04", "spoon"), ("u01", "tweezers")]
    ((_, everyone),) = phase1.chains(study, "all_users")
    assert everyone[:2] == [("u01", "spoon"), ("u02", "spoon")] and len(everyone) == 24
    sequence = dict(phase1.chains(study, "per_user_sequence"))
    assert sequence["advanced"][:5] == [("u03", o) for o in study.objects] + [("u06", "spoon")]
    with pytest.raises(ValueError, match="scenario"):
        phase1.chains(study, "random")


def test_online_is_a_fresh_table_per_session_and_offline_carries_knowledge(study, results):
    # The online net of a point is the session run alone on an empty table.
    point = next(
        p for p in results["paper"].points if p.scenario == "per_user" and p.threshold == 0.7
    )
    session = study.of(point.user, point.object_name)[0]
    alone = phase1.trace(PaperPredictor(threshold=None), session.commands)
    assert phase1.score([alone], 0.7)[2] == point.online_net
    # the same session point has the same online net in every scenario
    online = {
        (p.scenario, p.user, p.object_name): p.online_net
        for p in results["paper"].points
        if p.threshold == 0.7
    }
    assert online[("all_users", point.user, point.object_name)] == point.online_net


def test_points_leave_out_object_2_except_in_the_per_user_sequence(results):
    points = results["paper"].points
    for scenario in ("per_user", "within_group", "all_users"):
        assert {p.object_name for p in points if p.scenario == scenario} == {
            "tweezers",
            "key",
            "clip",
        }
    seq = [p for p in points if p.scenario == "per_user_sequence" and p.threshold == 0.3]
    assert len(seq) == 24 - 3  # every session but the first of each group's chain
    assert ("u04", "spoon") in {(p.user, p.object_name) for p in seq}


def test_rows_sum_points_and_carry_a_paired_p(results):
    rows = results["paper"].rows
    row = next(r for r in rows if r["scenario"] == "all_users" and r["threshold"] == 0.5)
    pts = [p for p in results["paper"].points if p.scenario == "all_users" and p.threshold == 0.5]
    assert row["points"] == len(pts) == 18
    assert row["offline_net"] == sum(p.offline_net for p in pts)
    assert row["p_value"] is None or 0.0 <= row["p_value"] <= 1.0
    # habits recur, so keeping the table helps overall
    pooled = next(r for r in results["paper"].pooled if r["scenario"] == "all_users")
    assert pooled["offline_net"] > pooled["online_net"] and pooled["p_value"] < 0.05
    assert {r["group"] for r in rows if r["scenario"] == "within_group"} == {
        None,
        "beginner",
        "intermediate",
        "advanced",
    }


def test_paired_p():
    assert phase1.paired_p([1, 2, 3], [1, 2, 3]) is None  # no differences at all
    assert phase1.paired_p([1], [0]) is None
    # differences 2, 3, 2, 4: mean 2.75, SD 0.957, t = 5.745 with 3 df -> p = 0.0105
    assert phase1.paired_p([3, 5, 4, 6], [1, 2, 2, 2]) == pytest.approx(0.0105, abs=2e-4)


def test_baseline_and_backoff_beside(results):
    rows = results["baseline"]["rows"]
    assert {r["predictor"] for r in rows} == {"paper", "frequency", "backoff"}
    top1 = {r["predictor"]: r for r in rows if r["threshold"] is None}
    assert top1["frequency"]["predictions"] == top1["frequency"]["commands"] - 1
    assert all(r["net"] == 2 * r["correct"] - r["predictions"] for r in rows)
    figures = phase1.figures(results)
    assert set(figures) == {"scenarios", "pooled", "baseline", "backoff", "patterns"}
    keys = {"scenario", "threshold", "offline_net", "online_net", "p_value"}
    assert all(keys <= set(r) for r in figures["scenarios"] + figures["backoff"])
    assert figures["patterns"] == results["corpus"]["patterns"] > 0
