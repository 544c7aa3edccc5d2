"""The autonomous move with a predicted orientation: announced, turns first, a stop ends it."""

from __future__ import annotations

from dataclasses import replace

from assistant.dialogue.manager import endpoint, transition
from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Execute,
    Intent,
    IntentInferred,
    Record,
    Say,
    UtteranceHeard,
)
from assistant.language.types import Meta, ParseResult
from assistant.robot.types import ActionResult, RobotAction, RobotState

CONFIG = DialogueConfig(object_name="spoon")
ROBOT = RobotState((0.0, 60.0, -30.0, -30.0, 10.0), (0.30, 0.0, 0.25), -30.0, 10.0, 0.06)
OBJECT = (0.35, 0.0, 0.005)


def approach(**orientation: float) -> Intent:
    return Intent(stage="T", stage_probability=0.9, approach=True, **orientation)


def done(action: RobotAction, *, reason: str | None = None) -> ActionCompleted:
    result = ActionResult(ok=reason is None, before=ROBOT, after=ROBOT, reason=reason)
    return ActionCompleted(action=action, result=result, command=None, autonomous=True)


def executes(effects) -> list[RobotAction]:
    return [e.action for e in effects if isinstance(e, Execute)]


def test_turns_then_moves_one_action_at_a_time_after_the_announcement():
    state, effects = transition(
        CONFIG,
        DialogueState(),
        IntentInferred(approach(pitch_deg=-90.0, roll_deg=40.0), ROBOT, OBJECT),
    )
    assert [type(e).__name__ for e in effects] == ["Say", "Execute"]
    assert effects[0].key == "announce_autonomous" and effects[0].params["turns"] is True
    assert effects[0].params["target_xyz"] == list(endpoint(OBJECT))
    roll = effects[1].action
    assert (roll.kind, roll.joint, roll.delta_deg) == ("rotate", "roll", 30.0)
    state, effects = transition(CONFIG, state, done(roll))
    (pitch,) = executes(effects)
    assert (pitch.joint, pitch.delta_deg) == ("pitch", -60.0)
    records = [e for e in effects if isinstance(e, Record)]
    assert records[0].fields["reason"] == "orientation" and state.autonomous_moves == 0
    state, effects = transition(CONFIG, state, done(pitch))
    (move,) = executes(effects)
    assert move.kind == "move_to" and move.target_xyz == endpoint(OBJECT)
    state, effects = transition(CONFIG, state, done(move))
    assert not executes(effects) and state.autonomous_moves == 1 and state.in_flight == 0


def test_a_stop_during_a_turn_ends_the_whole_move():
    state, effects = transition(
        CONFIG,
        DialogueState(),
        IntentInferred(approach(pitch_deg=-90.0, roll_deg=40.0), ROBOT, OBJECT),
    )
    stop = ParseResult(text="stop", kind="meta", meta=Meta("stop", None), confidence=1.0)
    stopped, _ = transition(CONFIG, state, UtteranceHeard(stop, ROBOT, OBJECT))
    assert stopped.autonomous_rest == ()
    _, effects = transition(CONFIG, state, done(effects[1].action, reason="stopped"))
    assert not executes(effects)


def test_no_prediction_is_the_papers_move_and_a_close_one_needs_no_turn():
    for intent in (approach(), approach(pitch_deg=-30.4, roll_deg=-169.5)):
        state, effects = transition(CONFIG, DialogueState(), IntentInferred(intent, ROBOT, OBJECT))
        (move,) = executes(effects)
        assert move.kind == "move_to" and state.autonomous_rest == ()
        assert effects[0].params["turns"] is False


def test_confirm_mode_keeps_the_turns_for_the_yes():
    config = replace(CONFIG, confirm_autonomous=True)
    state, _ = transition(
        config, DialogueState(), IntentInferred(approach(roll_deg=-20.0), ROBOT, OBJECT)
    )
    assert state.pending is not None and state.pending.action.joint == "roll"
    yes = ParseResult(text="yes", kind="meta", meta=Meta("yes", None), confidence=1.0)
    state, effects = transition(config, state, UtteranceHeard(yes, ROBOT, OBJECT))
    assert [e.key for e in effects if isinstance(e, Say)] == ["announce_autonomous"]
    assert executes(effects)[0].joint == "roll" and state.autonomous_rest[0].kind == "move_to"
