"""The autonomous move with a predicted orientation: announced, turns first, a stop ends it."""

from __future__ import annotations

from dataclasses import replace

from assistant.dialogue.approach import endpoint
from assistant.dialogue.manager import transition
from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Execute,
    IntentInferred,
    Record,
    Say,
    UtteranceHeard,
)
from assistant.language.types import Meta, ParseResult
from assistant.learning.types import Intent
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


def test_turns_the_wrist_then_approaches_at_the_predicted_pitch_after_the_announcement():
    state, effects = transition(
        CONFIG,
        DialogueState(),
        IntentInferred(approach(pitch_deg=-80.0, roll_deg=40.0), ROBOT, OBJECT),
    )
    assert [type(e).__name__ for e in effects if not isinstance(e, Record)] == ["Say", "Execute"]
    say = next(e for e in effects if isinstance(e, Say))
    assert say.key == "announce_autonomous" and say.params["turns"] is True
    assert say.params["target_xyz"] == list(endpoint(OBJECT))
    (roll,) = executes(effects)
    assert (roll.kind, roll.joint, roll.delta_deg) == ("rotate", "roll", 30.0)
    state, effects = transition(CONFIG, state, done(roll))
    (move,) = executes(effects)
    assert move.kind == "move_to" and move.target_xyz == endpoint(OBJECT)
    assert move.pitch_deg == -80.0  # the prediction's, not the default pointing down
    records = [e for e in effects if isinstance(e, Record) and e.event_type == "autonomous_move"]
    assert records[0].fields["reason"] == "orientation" and state.autonomous_moves == 0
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
    _, effects = transition(CONFIG, state, done(executes(effects)[0], reason="stopped"))
    assert not executes(effects)


def test_no_prediction_is_the_default_approach_and_a_close_roll_needs_no_turn():
    for intent, pitch in ((approach(), -90.0), (approach(roll_deg=-169.5), -90.0)):
        state, effects = transition(CONFIG, DialogueState(), IntentInferred(intent, ROBOT, OBJECT))
        (move,) = executes(effects)
        assert move.kind == "move_to" and move.pitch_deg == pitch and state.autonomous_rest == ()
        assert next(e for e in effects if isinstance(e, Say)).params["turns"] is False
    paper = replace(CONFIG, approach_pitch_deg=None)  # the paper's move keeps the pitch
    _, effects = transition(paper, DialogueState(), IntentInferred(approach(), ROBOT, OBJECT))
    assert executes(effects)[0].pitch_deg is None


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
