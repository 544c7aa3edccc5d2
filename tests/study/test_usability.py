"""The usability study (issue 18): a small study end to end, on the real assistant and arm."""

from __future__ import annotations

import argparse
import dataclasses
import json

import pytest
from scipy import stats

from assistant.errors import ConfigError
from assistant.sessions.store import load_session_folder
from assistant.study.experiments import cli, usability, usability_stats
from assistant.study.experiments.runs import Run, StudyResult, runs_of

USERS = ["u01", "u02", "u03"]
"""One user of each group of the 2010 roster."""


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory):
    """Three users, the spoon only, one seed, all three conditions; which users built the tables.

    Phase II unfiltered, so that the learner acts even with tables from two other users.
    """
    out = tmp_path_factory.mktemp("study")
    built: list[tuple[str, list[str], list[str]]] = []
    real = usability._tables

    def spy(user, off_sessions, **options):
        tables = real(user, off_sessions, **options)
        others = [s for s in off_sessions if s.user != user]
        conditions = sorted({s.start.get("study_condition") for s in others})
        built.append((user, sorted({s.user for s in others}), conditions))
        return tables

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(usability, "_tables", spy)
        result = usability.run_study(
            [2010], users=USERS, objects=["spoon"], out=out, jobs=1, settings="unfiltered"
        )
    return result, out, built


def test_a_small_study_runs_end_to_end(small):
    result, out, _ = small
    assert {r.condition for r in result.runs} == set(usability.CONDITIONS)
    for condition in usability.CONDITIONS:
        runs = [r for r in result.runs if r.condition == condition]
        assert sorted(r.user for r in runs) == USERS
        assert all(r.object_name == "spoon" and r.commands > 0 and r.time_s > 0 for r in runs)
        assert not any(r.measured for r in runs)
    figures = usability_stats.figures(result)
    assert figures["conditions"]["off"]["runs"] == 3
    assert set(figures["table_iv"]) >= {"beginner", "nonbeginner", "all"}
    for condition in usability.CONDITIONS:
        assert len(list((out / "seed-2010" / condition).glob("u0*-spoon.jsonl"))) == 3


def test_the_learner_moves_the_arm_announced_and_turns_it_with_orientation(small):
    result, out, _ = small
    auto = [r for r in result.runs if r.condition == "auto"]
    assert any(r.approaches for r in auto) and all(r.first_trigger != 0 for r in auto)
    oriented = load_session_folder(out / "seed-2010" / "auto_orient")
    moves = [e for s in oriented for e in s.of_type("autonomous_move")]
    assert {e["reason"] for e in moves} == {"orientation", "approach_stage"}
    assert all(e["announced"] for e in moves)
    plain = load_session_folder(out / "seed-2010" / "auto")
    assert {e["reason"] for s in plain for e in s.of_type("autonomous_move")} == {"approach_stage"}


def test_the_conditions_differ_only_in_the_learner_setting(small):
    _, out, _ = small
    by_condition = {
        c: {s.path.name: s for s in load_session_folder(out / "seed-2010" / c)}
        for c in usability.CONDITIONS
    }
    for name, off in by_condition["off"].items():
        for condition in ("auto", "auto_orient"):
            on = by_condition[condition][name]
            differ = {k for k in off.start | on.start if off.start.get(k) != on.start.get(k)}
            learner = {"learner_mode", "study_condition", "study_learner_settings"}
            # and the approach's pitch, if set, and (auto_orient) the predicted orientation
            assert differ - {"approach_pitch_deg", "orientation"} == learner
            assert (off.start["learner_mode"], on.start["learner_mode"]) == ("off", "offline")
            # Until the learner acts, the user says exactly the same commands.
            moved = [i for i, e in enumerate(on.events) if e["type"] == "autonomous_move"]
            before = len(
                [e for e in on.events[: moved[0] if moved else None] if e["type"] == "command"]
            )
            assert on.primitives[:before] == off.primitives[:before]


def test_the_users_of_the_study_did_not_build_its_tables(small):
    _, _, built = small
    assert [b[0] for b in built] == USERS * 2  # each user, in each learner-on condition
    for user, table_users, conditions in built:
        assert user not in table_users and sorted([*table_users, user]) == USERS
        assert conditions == ["off"]  # the tables are made of learner-off sessions only


def _run(seed, user, condition, commands, time_s) -> Run:
    group = "beginner" if user < "u3" else "advanced"
    trigger = None if condition == "off" else 5
    return Run(
        condition, seed, user, group, "spoon", commands, True, time_s, False, 5.0, trigger, 1, 0
    )


def test_the_statistics_are_computed_from_the_runs():
    off = [(20, 80.0), (18, 70.0), (25, 95.0), (15, 60.0)]
    on = [(19, 60.0), (18, 52.0), (22, 70.0), (16, 41.0)]
    runs = [_run(1, f"u{i}", "off", c, t) for i, (c, t) in enumerate(off)]
    runs += [_run(1, f"u{i}", "auto", c, t) for i, (c, t) in enumerate(on)]
    head = usability_stats.json_figures(StudyResult(runs=runs, seeds=[1]))
    assert head["p_time"] == pytest.approx(
        stats.ttest_rel([t for _, t in off], [t for _, t in on]).pvalue, abs=1e-6
    )
    assert head["p_commands"] == pytest.approx(
        stats.ttest_rel([c for c, _ in off], [c for c, _ in on]).pvalue, abs=1e-6
    )
    mean_off, mean_on = sum(t for _, t in off) / 4, sum(t for _, t in on) / 4
    assert head["time_reduction"] == pytest.approx(1 - mean_on / mean_off, abs=1e-4)
    assert head["conditions"]["auto"]["first_trigger_median"] == 5
    # Other runs, other figures: nothing is a constant.
    slower = [r if r.condition == "off" else _run(1, r.user, "auto", r.commands, r.time_s + 30)
              for r in runs]  # fmt: skip
    again = usability_stats.json_figures(StudyResult(runs=slower, seeds=[1]))
    assert again["time_reduction"] < 0 < head["time_reduction"]


def test_the_ceiling_is_the_commands_until_the_learner_moved_and_the_close():
    """Only runs where the learner moved can gain, and a grasp still needs its close."""
    off = [_run(1, f"u{i}", "off", 20, 80.0) for i in range(4)]
    fired = _run(1, "u0", "auto", 12, 50.0)  # moved after command 5
    never = [dataclasses.replace(_run(1, f"u{i}", "auto", 20, 80.0), first_trigger=None,
                                 approaches=0) for i in (1, 2, 3)]  # fmt: skip
    assert usability_stats.ceiling_commands(fired) == 6
    assert usability_stats.ceiling_commands(never[0]) == 20
    figures = usability_stats.figures(StudyResult(runs=[*off, fired, *never], seeds=[1]))
    assert figures["conditions"]["auto"]["ceiling_commands"] == (6 + 3 * 20) / 4
    assert figures["command_reduction"] == pytest.approx(0.1)  # 1 - 68 / 80
    assert figures["command_reduction_ceiling"] == {"auto": pytest.approx(0.175)}  # 1 - 66 / 80


def test_recorded_sessions_pair_every_session_by_its_mean_per_user_object_and_condition():
    """``--sessions`` (issue 18): a person's several sessions of an object all count — each
    (user, object, condition) is the mean of its sessions, then paired — not the last one."""
    runs = [
        _run(None, "ann", "off", 20, 80.0),
        _run(None, "ann", "off", 16, 60.0),  # a second learner-off session of the spoon
        _run(None, "ann", "auto", 18, 50.0),
        _run(None, "ann", "auto", 14, 40.0),
        _run(None, "ann", "auto", 13, 33.0),
        _run(None, "bob", "off", 22, 90.0),
        _run(None, "bob", "auto", 21, 81.0),
        _run(None, "cy", "off", 30, 99.0),  # never with the learner: nothing to pair
    ]
    pp = usability_stats.pairs(runs, "off", "auto")
    assert [(a.user, a.runs, b.runs) for a, b in pp] == [("ann", 2, 3), ("bob", 1, 1)]
    (ann_off, ann_on), _ = pp
    assert (ann_off.commands, ann_off.time_s) == (18.0, 70.0)
    assert (ann_on.commands, ann_on.time_s) == (15.0, 41.0)
    head = usability_stats.json_figures(StudyResult(runs=runs, seeds=[None]))
    expected = stats.ttest_rel([70.0, 90.0], [41.0, 81.0]).pvalue
    assert head["p_time"] == pytest.approx(expected)
    table = usability_stats.tests(runs, "off", "auto")["all"]
    assert table["pairs"] == 2 and table["off"]["mean_time_s"] == 80.0


def test_a_persons_session_with_a_predicted_orientation_is_auto_orient(tmp_path):
    start = {"type": "session_start", "v": 1, "t": 0.0, "user": "ann", "object": "key",
             "learner_mode": "offline", "simulated": False}  # fmt: skip
    for name, extra in (("a", {}), ("b", {"orientation": {"roll_deg": 10.0}})):
        events = [{**start, **extra}, {"type": "session_end", "v": 1, "t": 9.0, "reason": "quit"}]
        (tmp_path / f"{name}.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    assert [r.condition for r in runs_of(tmp_path)] == ["auto", "auto_orient"]


def test_json_has_exactly_the_issues_keys_and_sessions_reads_recorded_logs(small, tmp_path, capsys):
    _, out, _ = small
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    argv = ["experiment", "study", "--sessions", str(out), "--out", str(tmp_path), "--json"]
    args = parser.parse_args(argv)
    assert args.func(args) == 0
    figures = json.loads(capsys.readouterr().out)
    assert set(figures) == {
        "conditions", "time_reduction", "command_reduction", "time_reduction_orient",
        "command_reduction_orient", "p_time", "p_commands", "repetitions", "conservative",
        "per_user_p_time", "per_user_p_commands",
    }  # fmt: skip
    assert figures["conservative"] is None  # recorded sessions: their times are measured
    assert [r["repetition"] for r in figures["repetitions"]] == [1]
    assert figures["repetitions"][0]["conditions"] == figures["conditions"]
    assert set(figures["conditions"]) == set(usability.CONDITIONS)
    for value in figures["conditions"].values():
        assert set(value) == {
            "runs", "grasped", "mean_commands", "mean_time_s", "first_trigger_median"
        }  # fmt: skip
        assert value["runs"] == 3
    assert (tmp_path / "summary.md").exists() and (tmp_path / "runs.csv").exists()


def test_a_persons_session_takes_its_condition_from_its_learner_mode(tmp_path):
    events = [
        {"type": "session_start", "v": 1, "t": 0.0, "user": "ann", "group": "beginner",
         "object": "key", "learner_mode": "offline", "simulated": False},
        {"type": "command", "v": 1, "t": 12.0, "primitive": "D", "ok": True},
        {"type": "session_end", "v": 1, "t": 40.5, "reason": "quit"},
    ]  # fmt: skip
    path = tmp_path / "ann" / "s.jsonl"
    path.parent.mkdir()
    path.write_text("".join(json.dumps(e) + "\n" for e in events))
    (run,) = runs_of(tmp_path)
    assert (run.condition, run.measured, run.time_s, run.commands) == ("auto", True, 40.5, 1)


def test_a_missing_folder_is_a_message(tmp_path):
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["experiment", "study", "--sessions", str(tmp_path / "none")])
    with pytest.raises(ConfigError, match="none"):
        args.func(args)


def test_a_folder_of_practice_sessions_only_is_a_message(tmp_path):
    events = [{"type": "session_start", "v": 1, "t": 0.0, "user": "ann", "object": "comb",
               "learner_mode": "off", "simulated": False}]  # fmt: skip
    (tmp_path / "s.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["experiment", "study", "--sessions", str(tmp_path)])
    with pytest.raises(ConfigError, match="practice object"):
        args.func(args)


def test_unknown_conditions_are_refused():
    with pytest.raises(ValueError, match="conditions"):
        usability.run_study([1], conditions=["sometimes"])


def test_a_lift_after_closing_where_the_move_ended_does_not_undo_it(tmp_path):
    """Issue 18: the satisfaction proxy counted the lift after a close as undoing the move."""
    pose = {"tool_xyz": [0.34, -0.1, 0.004]}
    start = {
        "type": "session_start",
        "v": 1,
        "t": 0.0,
        "user": "ann",
        "object": "clip",
        "learner_mode": "offline",
        "simulated": False,
        "object_xyz": [0.34, -0.1, 0.003],
    }
    move = {
        "type": "autonomous_move",
        "v": 1,
        "t": 3.0,
        "reason": "approach_stage",
        "accepted": True,
        "ok": True,
        "pose_after": pose,
    }
    lift = {
        "type": "command",
        "v": 1,
        "t": 5.0,
        "primitive": "U",
        "ok": True,
        "pose_after": {"tool_xyz": [0.34, -0.1, 0.03]},
    }
    close = {"type": "command", "v": 1, "t": 4.0, "primitive": "C", "ok": True, "pose_after": pose}
    end = {"type": "session_end", "v": 1, "t": 9.0, "reason": "quit"}  # fmt: skip
    for name, events in (("a", [start, move, close, lift, end]), ("b", [start, move, lift, end])):
        (tmp_path / f"{name}.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    assert [(r.approaches, r.undone) for r in runs_of(tmp_path)] == [(1, 0), (1, 1)]
