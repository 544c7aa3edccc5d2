"""The study as issue 30 asks for it: repetitions, pose jitter, per-user pairing, assumptions."""

from __future__ import annotations

import dataclasses
import statistics

import pytest
from scipy import stats

from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.scene import load_scene
from assistant.sessions.store import load_session_folder
from assistant.study import assumptions, timing
from assistant.study.experiments import usability, usability_stats
from assistant.study.experiments.runs import Run

USERS = ["u01", "u02", "u03"]


def _study(out, settings: str = "personal", chosen=assumptions.DEFAULT):
    return usability.run_study([2010], users=USERS, objects=["spoon"], out=out, jobs=1,
                               settings=settings, repetitions=2,
                               conditions=("off", "auto_orient"), assumptions=chosen)  # fmt: skip


@pytest.fixture(scope="module")
def twice(tmp_path_factory: pytest.TempPathFactory):
    """Three users grasp the spoon twice, with the default learner and the conservative model."""
    out = tmp_path_factory.mktemp("repetitions")
    default = _study(out / "default")
    conservative = _study(out / "conservative", chosen=assumptions.CONSERVATIVE)
    return default, conservative, out


def test_each_user_grasps_each_object_again_and_the_learner_takes_them_there(twice):
    default, _, out = twice
    assert sorted({(r.condition, r.repetition) for r in default.runs}) == [
        ("auto_orient", 1), ("auto_orient", 2), ("off", 1), ("off", 2),
    ]  # fmt: skip
    logs = {s.path.name: s for s in load_session_folder(out / "default/seed-2010/auto_orient")}
    assert sorted(logs) == [f"{u}-spoon-r{k}.jsonl" for u in USERS for k in (1, 2)]
    made = 0
    for user in USERS:
        first, second = logs[f"{user}-spoon-r1.jsonl"], logs[f"{user}-spoon-r2.jsonl"]
        assert "habit" not in {e["reason"] for e in first.of_type("autonomous_move")}
        if first.grasped:  # their own grasp of it: the early move, announced or refused
            assert second.start["orientation"]["source"] == "own"
            (habit,) = [e for e in second.of_type("autonomous_move") if e["reason"] == "habit"]
            assert habit["announced"] == habit["accepted"] != bool(habit.get("refusal"))
            made += habit["accepted"]
    assert made >= 2
    curve = usability_stats.per_repetition(default.runs)
    assert [c["repetition"] for c in curve] == [1, 2]
    orient = [c["conditions"]["auto_orient"]["mean_commands"] for c in curve]
    assert orient[1] < orient[0]  # the learner learned them


def test_the_objects_pose_varies_per_session_and_is_the_same_across_conditions(twice):
    _, _, out = twice
    starts = {}
    for condition in ("off", "auto_orient"):
        for s in load_session_folder(out / f"default/seed-2010/{condition}"):
            starts.setdefault(s.path.name, []).append(s.start["object_xyz"])
    poses = list(starts.values())
    assert all(a == b for a, b in poses)  # paired: the same scene in each condition
    xs = {tuple(a) for a, _ in poses}
    assert len(xs) == len(poses)  # each session its own pose
    spoon = load_scene().object("spoon")
    home, yaw = spoon.xyz, spoon.yaw_deg
    with PyBulletArm(start_jitter_m=0.01, start_jitter_deg=15.0) as arm:
        for seed in range(5):
            arm.reset(seed=seed, object_name="spoon")
            x, y, _ = arm.object_position("spoon")
            assert abs(x - home[0]) <= 0.0101 and abs(y - home[1]) <= 0.0101
            assert abs(((arm.object_yaw_deg("spoon") - yaw + 90) % 180) - 90) <= 15.5


def test_the_conservative_run_differs_only_in_its_assumptions(twice):
    default, conservative, out = twice
    a, b = (
        {s.path.name: s.start for s in load_session_folder(out / f"{k}/seed-2010/off")}
        for k in ("default", "conservative")
    )
    for name in a:
        differ = {k for k in a[name] | b[name] if a[name].get(k) != b[name].get(k)}
        assert differ <= {"study_assumptions", "object_xyz", "start_pose"}
        assert b[name]["study_assumptions"] == assumptions.CONSERVATIVE.to_dict()
    changed = {
        f.name
        for f in dataclasses.fields(assumptions.Assumptions)
        if getattr(assumptions.DEFAULT, f.name) != getattr(assumptions.CONSERVATIVE, f.name)
    }
    assert changed == set(assumptions.ASSUMPTION_NAMES)  # each at another value
    head = usability_stats.json_figures(default, conservative)
    assert set(head["conservative"]) == {"time_reduction_orient", "command_reduction_orient"}


def test_a_look_after_each_autonomous_move_is_charged_once_per_move(twice):
    default, _, _ = twice
    looking = dataclasses.replace(assumptions.DEFAULT, look_s=2.0)
    for session in default.sessions:
        plain = timing.session_time(session)
        looked = timing.session_time(session, assumptions=looking)
        moves = [e for e in session.of_type("autonomous_move")
                 if e["reason"] in timing.APPROACHES and e.get("accepted")]  # fmt: skip
        assert looked.total_s - plain.total_s == pytest.approx(2.0 * len(moves))


def _run(seed, user, obj, condition, commands, time_s) -> Run:
    return Run(condition, seed, user, "beginner", obj, commands, True, time_s, False, 5.0,
               None if condition == "off" else 3, 1, 0)  # fmt: skip


def test_per_user_tests_pair_each_users_mean_over_their_objects():
    runs = []
    times = {"u1": (60, 40, 50, 30), "u2": (70, 66, 64, 70), "u3": (50, 45, 52, 44)}
    for user, (a, b, c, d) in times.items():
        runs += [_run(1, user, "spoon", "off", 10, a), _run(1, user, "key", "off", 12, c)]
        runs += [_run(1, user, "spoon", "auto", 8, b), _run(1, user, "key", "auto", 9, d)]
    got = usability_stats.per_user_p(runs, "off", "auto")
    off = [statistics.fmean((a, c)) for a, b, c, d in times.values()]
    on = [statistics.fmean((b, d)) for a, b, c, d in times.values()]
    assert got["users"] == 3
    assert got["p_time"] == pytest.approx(stats.ttest_rel(off, on).pvalue, rel=1e-3)
