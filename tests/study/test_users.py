"""Simulated users: habits from the seed, group differences, phrasing from the grammar only."""

from __future__ import annotations

import numpy as np
import pytest

from assistant.language.grammar import load_grammar
from assistant.language.parser import CommandParser
from assistant.language.types import GRIPPER, PRIMITIVES
from assistant.study.corpus import make_user, roster
from assistant.study.users import GROUP_PARAMS, GROUPS, Voice, sample_habits, sample_prototype
from assistant.study.users.choice import choose_magnitude, choose_translation
from assistant.study.users.habits import MAGNITUDES, after_practice


@pytest.fixture(scope="module")
def grammar():
    return load_grammar()


@pytest.fixture(scope="module")
def parser(grammar):
    return CommandParser(grammar)


@pytest.fixture(scope="module")
def voice(grammar, parser):
    return Voice(grammar, parser)


def test_roster_is_five_per_group_interleaved():
    people = roster(2010)
    assert [p.user for p in people] == [f"u{n:02d}" for n in range(1, 16)]
    assert {g: sum(p.group == g for p in people) for g in GROUPS} == dict.fromkeys(GROUPS, 5)
    for block in range(5):
        assert {p.group for p in people[3 * block : 3 * block + 3]} == set(GROUPS)
    assert roster(2010) == people


def test_habits_are_stable_for_a_seed_and_differ_between_users():
    proto = sample_prototype("beginner", np.random.default_rng([1, 1, 0]))
    a = sample_habits("beginner", proto, np.random.default_rng([1, 2, 3]))
    b = sample_habits("beginner", proto, np.random.default_rng([1, 2, 3]))
    c = sample_habits("beginner", proto, np.random.default_rng([1, 2, 4]))
    assert a == b
    assert a != c
    assert a.to_dict() == b.to_dict()


def test_groups_differ_as_the_paper_reports():
    """Beginners are more cautious and see worse than intermediates, who are below advanced."""
    b, i, a = (GROUP_PARAMS[g] for g in GROUPS)
    assert b.aim_range[1] <= i.aim_range[1] <= a.aim_range[1]
    assert b.noise_rel > i.noise_rel > a.noise_rel
    assert b.defer_prob < i.defer_prob < a.defer_prob
    assert b.p_overreach > i.p_overreach > a.p_overreach
    assert b.p_hasty > i.p_hasty > a.p_hasty


def test_unknown_group_is_refused():
    proto = sample_prototype("advanced", np.random.default_rng(0))
    with pytest.raises(ValueError, match="expected one of"):
        sample_habits("expert", proto, np.random.default_rng(0))


def test_practice_halves_the_misjudgement_of_descriptors():
    proto = sample_prototype("intermediate", np.random.default_rng(0))
    habits = sample_habits("intermediate", proto, np.random.default_rng(5))
    after = after_practice(habits, overshoots=0, commands=20)
    assert abs(np.log(after.calibration)) == pytest.approx(abs(np.log(habits.calibration)) / 2)
    assert after.aim == habits.aim
    cautious = after_practice(habits, overshoots=10, commands=20)
    assert cautious.aim < habits.aim


def test_magnitude_fits_the_gap_for_a_precise_user():
    proto = sample_prototype("advanced", np.random.default_rng(0))
    habits = sample_habits("advanced", proto, np.random.default_rng(1))
    params = GROUP_PARAMS["advanced"]
    steps = {
        m: f * 0.2 * habits.calibration
        for m, f in zip(MAGNITUDES, (0.1, 0.3, 0.6, 0.9), strict=True)
    }
    rng = np.random.default_rng(2)
    picks = [choose_magnitude(0.18, steps, (0, 0, 0, 0), habits, params, rng) for _ in range(50)]
    small = [choose_magnitude(0.02, steps, (0, 0, 0, 0), habits, params, rng) for _ in range(50)]
    assert max(MAGNITUDES.index(m) for m in small) < min(MAGNITUDES.index(m) for m in picks)
    # A refused descriptor and every larger one are never chosen again.
    refused = [
        choose_magnitude(0.18, steps, (0,) * 4, habits, params, rng, excluded={MAGNITUDES[1]})
        for _ in range(20)
    ]
    assert set(refused) == {MAGNITUDES[0]}


def test_translation_leaves_axes_inside_tolerance_alone():
    proto = sample_prototype("advanced", np.random.default_rng(0))
    habits = sample_habits("advanced", proto, np.random.default_rng(1))
    params = GROUP_PARAMS["advanced"]
    rng = np.random.default_rng(3)
    tol = (0.01, 0.01, 0.01)
    assert choose_translation((0.005, -0.004, 0.0), tol, 0.05, habits, params, rng) is None
    code, _ = choose_translation((0.0, -0.08, 0.0), tol, 0.1, habits, params, rng)
    assert code == "R"
    code, _ = choose_translation((0.0, 0.0, -0.08), tol, 0.1, habits, params, rng)
    assert code == "D"


def test_every_phrase_said_is_in_the_grammar_and_parses_back(grammar, parser, voice):
    known = set(grammar.phrases())
    rng = np.random.default_rng(7)
    for participant in roster(2010)[:6]:
        user = make_user(participant, 2010, voice)
        for code in PRIMITIVES:
            for magnitude in MAGNITUDES[:1] if code in GRIPPER else MAGNITUDES:
                for _ in range(5):
                    said = voice.say(code, magnitude, user.habits, rng, stage="T")
                    assert said.phrase in known
                    parsed = parser.parse(said.phrase)
                    assert parsed.kind == "command"
                    assert parsed.commands == (said.command,)
                    assert said.command.primitive == code


def test_users_have_favourite_phrasings(voice):
    """The same user mostly uses the same words for the same command."""
    user = make_user(roster(2010)[0], 2010, voice)
    rng = np.random.default_rng(0)
    said = [voice.say("L", MAGNITUDES[0], user.habits, rng, stage="T").phrase for _ in range(60)]
    top = max(said.count(p) for p in set(said))
    assert top >= 0.5 * len(said)
    assert len(set(said)) > 1


def test_a_user_who_misjudges_the_words_learns_how_far_they_go(parser, voice):
    """Seeing the real steps, a user's calibration moves toward 1 (and the lesson is kept)."""
    from dataclasses import replace

    from assistant.robot.pybullet_arm import PyBulletArm
    from assistant.study.users.session import DirectDriver, run_session

    user = make_user(roster(2010)[0], 2010, voice)
    user.habits = replace(user.habits, calibration=0.5)
    with PyBulletArm(seed=3) as arm:
        arm.reset(seed=3, object_name="spoon")
        user.begin("spoon", np.random.default_rng(4))
        driver = DirectDriver(arm, parser, None, {"object": "spoon"})
        summary = run_session(user, arm, "spoon", driver)
    assert summary.commands > 0
    assert abs(np.log(user.habits.calibration)) < 0.5 * abs(np.log(0.5))


def _view(tool_xyz: tuple[float, float, float], own: tuple[float, float, float] | None = None):
    """The open gripper pointing down near the comb (at x = 0.30), fingers off it."""
    from assistant.study.users import View

    return View(
        tool_xyz=tool_xyz,
        object_xyz=(0.30, 0.0, 0.004),
        object_yaw_deg=90.0,
        object_rest_z_m=0.004,
        pitch_deg=-90.0,
        roll_error_deg=0.0,
        opening_m=0.06,
        fingers_on_object=False,
        holding=False,
        own_tool_xyz=own,
    )


def test_after_an_overshoot_the_way_back_takes_a_smaller_word(voice):
    from assistant.language.types import Command, Magnitude
    from assistant.study.users import perceive
    from assistant.study.users.voice import Utterance

    user = make_user(roster(2010)[2], 2010, voice)
    user.begin("comb", np.random.default_rng(0))
    user.plan = ("T", "G")

    before = perceive(_view((0.25, 0.0, 0.03)), user.params, np.random.default_rng(1))
    said = Utterance("move forward more", Command("F", Magnitude.MORE, 0.6), "T")
    user._remember(said, before)
    user._last_gap = 0.05
    user.next_command(_view((0.35, 0.0, 0.03)))  # went 5 cm past the object
    assert ("B", Magnitude.MORE) in user._refused


def test_a_gripper_the_arm_brought_below_the_hover_height_is_not_raised_again(voice):
    """Issue 18: after the learner's move left the open gripper around the object (below the
    height where the user slows down before the grasp), the user went "up, up, down"; the arm's
    height now stands in for the hover height. Without the move the same user goes up to it."""
    from dataclasses import replace

    from assistant.language.types import Command, Magnitude
    from assistant.study.users import perceive
    from assistant.study.users.voice import Utterance

    def view(own: tuple[float, float, float] | None):
        return _view((0.30, 0.0, 0.005), own)

    said = Utterance("move down", Command("D", Magnitude.DEFAULT, 0.3), "T")
    codes = {}
    for label, own in (("moved by the arm", (0.26, 0.0, 0.05)), ("own move", None)):
        user = make_user(roster(2010)[0], 2010, voice)
        user.begin("comb", np.random.default_rng(0))
        user.plan = ("T", "G")
        user.habits = replace(user.habits, hover_m=0.025)
        user._remember(said, perceive(view(None), user.params, np.random.default_rng(1)))
        codes[label] = user.next_command(view(own)).command.primitive
    assert codes["own move"] == "U"  # 2.5 cm below their hover point: back up to it
    assert codes["moved by the arm"] != "U"
