"""The pure dialogue state machine: rejections never move, stop always stops, announce first."""

from __future__ import annotations

from dataclasses import replace

import pytest

from assistant.dialogue.approach import endpoint
from assistant.dialogue.manager import transition
from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Execute,
    Finish,
    Forget,
    IntentInferred,
    Record,
    Say,
    StopMotion,
    Teach,
    UtteranceHeard,
)
from assistant.language.types import Command, Magnitude, Meta, ParseResult
from assistant.learning.types import Intent
from assistant.robot.types import ActionResult, RobotAction, RobotState

CONFIG = DialogueConfig(object_name="spoon")
ROBOT = RobotState((0.0, 60.0, -30.0, -30.0, 0.0), (0.30, 0.0, 0.25), -30.0, 0.0, 0.06)
OBJECT = (0.35, 0.0, 0.005)


def heard(parse: ParseResult, robot: RobotState = ROBOT) -> UtteranceHeard:
    return UtteranceHeard(parse=parse, robot=robot, object_xyz=OBJECT)


def command(*commands: Command) -> ParseResult:
    return ParseResult(text="x", kind="command", commands=commands, confidence=1.0)


def meta(name: str, **argument: str) -> ParseResult:
    return ParseResult(text=name, kind="meta", meta=Meta(name, argument or None), confidence=1.0)


def kinds(effects) -> list[str]:
    return [type(e).__name__ for e in effects]


def completed(
    action: RobotAction, cmd: Command | None, *, ok=True, after=None, reason=None, autonomous=False
):
    after = after or replace(ROBOT, tool_xyz=(0.30, 0.0, 0.18))
    result = ActionResult(ok=ok, before=ROBOT, after=after if ok else ROBOT, reason=reason)
    return ActionCompleted(
        action=action, result=result, command=cmd, autonomous=autonomous, object_xyz=OBJECT
    )


@pytest.mark.parametrize("reason", ["no_match", "low_confidence", "empty", "too_long"])
def test_a_rejection_never_yields_a_motion(reason):
    parse = ParseResult(
        text="make me a sandwich", kind="rejected", suggestions=("move down",), reason=reason
    )
    state, effects = transition(CONFIG, DialogueState(), heard(parse))
    assert kinds(effects) == ["Say"]
    assert effects[0].key == "rejected" and effects[0].params["suggestions"] == ["move down"]
    assert state == DialogueState()


@pytest.mark.parametrize("motion", ["toward", "paper"])
def test_a_command_is_planned_by_eq1_and_executed(motion):
    config = replace(CONFIG, motion=motion)
    state, effects = transition(config, DialogueState(), heard(command(Command("D"))))
    (execute,) = effects
    assert isinstance(execute, Execute)
    assert execute.action.kind == "translate"
    dz = execute.action.delta_xyz[2]
    # toward: 0.3 × the object's 24.5 cm below; paper: 0.3 × the distance to the object.
    distance = 0.245 if motion == "toward" else ((0.30 - 0.35) ** 2 + 0.245**2) ** 0.5
    assert dz == pytest.approx(-0.3 * distance)
    assert state.in_flight == 1


def test_completion_records_the_command_then_asks_the_learner():
    cmd = Command("D")
    _, (execute,) = transition(CONFIG, DialogueState(), heard(command(cmd)))
    state, effects = transition(CONFIG, DialogueState(in_flight=1), completed(execute.action, cmd))
    assert kinds(effects) == ["Record", "Say", "ObserveIntent"]
    record = effects[0]
    assert record.event_type == "command" and record.fields["primitive"] == "D"
    assert record.fields["pose_after"]["tool_xyz"] == [0.3, 0.0, 0.18]
    observe = effects[2]  # the command and what the arm did with it, for the learner
    assert (observe.primitive, observe.magnitude) == ("D", "default")
    assert observe.result is not None and observe.result.after.tool_xyz == (0.3, 0.0, 0.18)
    assert state.commands_executed == 1 and len(state.undo_stack) == 1 and state.in_flight == 0


def test_compound_commands_run_one_after_the_other_from_the_new_pose():
    down, left = Command("D", Magnitude.VERY_SMALL, 0.1), Command("L", Magnitude.VERY_SMALL, 0.1)
    state, (first,) = transition(CONFIG, DialogueState(), heard(command(down, left)))
    assert first.command == down and state.queued == (left,)
    state, effects = transition(CONFIG, state, completed(first.action, down))
    second = effects[-1]
    assert isinstance(second, Execute) and second.command == left
    assert second.action.delta_xyz[1] > 0 and state.queued == ()


def test_a_refused_first_part_cancels_the_rest():
    down, left = Command("D"), Command("L")
    state, (first,) = transition(CONFIG, DialogueState(), heard(command(down, left)))
    state, effects = transition(
        CONFIG, state, completed(first.action, down, ok=False, reason="table_collision")
    )
    assert not any(isinstance(e, Execute) for e in effects)
    assert [e.key for e in effects if isinstance(e, Say)] == ["refused", "rest_cancelled"]
    assert state.queued == () and state.undo_stack == ()


def test_stop_halts_in_every_state_and_clears_what_was_queued():
    busy = DialogueState(in_flight=1, queued=(Command("L"),), finished=True)
    state, effects = transition(CONFIG, busy, heard(meta("stop")))
    assert isinstance(effects[0], StopMotion)
    assert state.queued == () and state.pending is None


def test_the_stop_that_halted_a_move_is_not_answered_twice():
    """The move halts when "stop" is heard (or speech starts); the stop itself then reaches the
    dialogue, which logs it and says nothing more: "Stopped." was printed twice."""
    move = RobotAction("translate", delta_xyz=(0.0, 0.0, -0.02))
    stopped = completed(move, Command("D"), ok=False, reason="stopped")
    halted, effects = transition(CONFIG, DialogueState(in_flight=1), stopped)
    assert effects[-2].key == "halted" and halted.halted
    state, effects = transition(CONFIG, halted, heard(meta("stop")))
    assert kinds(effects) == ["StopMotion", "Record"] and not state.halted
    _, effects = transition(CONFIG, state, heard(meta("stop")))  # a stop with nothing halted
    assert kinds(effects) == ["StopMotion", "Record", "Say"] and effects[-1].key == "stopped"
    moved, _ = transition(CONFIG, halted, heard(command(Command("L"))))
    assert not moved.halted  # anything said in between: the next stop is answered


def test_commands_while_moving_are_refused_not_queued_silently():
    _state, effects = transition(CONFIG, DialogueState(in_flight=1), heard(command(Command("D"))))
    assert kinds(effects) == ["Say"] and effects[0].key == "busy"


def test_undo_moves_back_to_the_pose_before():
    cmd = Command("D")
    state, (execute,) = transition(CONFIG, DialogueState(), heard(command(cmd)))
    state, _ = transition(CONFIG, state, completed(execute.action, cmd))
    state, effects = transition(CONFIG, state, heard(meta("undo")))
    undo = effects[-1]
    assert isinstance(undo, Execute) and undo.action == RobotAction(
        "move_to", target_xyz=ROBOT.tool_xyz
    )
    assert state.undo_stack == ()
    _, effects = transition(CONFIG, replace(state, in_flight=0), heard(meta("undo")))
    assert effects[-1].key == "nothing_to_undo"


def test_repeat_replays_the_last_command_group():
    cmd = Command("F", Magnitude.MORE, 0.6)
    state, (execute,) = transition(CONFIG, DialogueState(), heard(command(cmd)))
    state, _ = transition(CONFIG, state, completed(execute.action, cmd))
    _, effects = transition(CONFIG, state, heard(meta("repeat")))
    assert isinstance(effects[-1], Execute) and effects[-1].command == cmd


def test_quit_help_and_teach():
    state, effects = transition(CONFIG, DialogueState(), heard(meta("quit")))
    assert state.finished and isinstance(effects[-1], Finish)
    _, effects = transition(CONFIG, DialogueState(), heard(meta("help")))
    assert effects[0].key == "help"
    _, effects = transition(
        CONFIG, DialogueState(), heard(meta("teach", phrase="scoot", meaning="move left"))
    )
    assert Teach("scoot", "move left") in effects
    _, effects = transition(CONFIG, DialogueState(), heard(meta("forget", phrase="scoot")))
    assert Forget("scoot") in effects


def test_grasp_finishes_the_session():
    cmd = Command("U")
    after = replace(ROBOT, holding="spoon")
    state, effects = transition(
        CONFIG, DialogueState(in_flight=1), completed(RobotAction("translate"), cmd, after=after)
    )
    assert state.finished
    assert any(isinstance(e, Record) and e.event_type == "grasp" for e in effects)
    assert isinstance(effects[-1], Finish) and effects[-1].reason == "grasped"


def approach(probability=0.9) -> Intent:
    return Intent(
        next_command="D",
        next_probability=0.8,
        stage="T",
        stage_probability=probability,
        approach=True,
    )


def test_an_autonomous_move_is_announced_before_it_starts():
    state, effects = transition(CONFIG, DialogueState(), IntentInferred(approach(), ROBOT, OBJECT))
    keys = [e.key for e in effects if isinstance(e, Say)]
    assert keys == ["prediction", "announce_autonomous"]
    execute = effects[-1]
    assert isinstance(execute, Execute) and execute.autonomous
    assert execute.action.target_xyz == endpoint(OBJECT) == (0.35, 0.0, 0.028)
    assert kinds(effects).index("Execute") > [
        type(e).__name__ + getattr(e, "key", "") for e in effects
    ].index("Sayannounce_autonomous")
    assert state.in_flight == 1 and state.last_prediction == {"command": "D", "probability": 0.8}


def test_no_autonomous_move_when_already_closer_than_the_endpoint_or_busy():
    near = replace(ROBOT, tool_xyz=(0.35, 0.0, 0.03))
    for state, robot in ((DialogueState(), near), (DialogueState(in_flight=1), ROBOT)):
        _, effects = transition(CONFIG, state, IntentInferred(approach(), robot, OBJECT))
        assert not any(isinstance(e, Execute) for e in effects)


def test_confirm_mode_offers_and_waits_for_yes():
    config = replace(CONFIG, confirm_autonomous=True)
    state, effects = transition(config, DialogueState(), IntentInferred(approach(), ROBOT, OBJECT))
    assert state.pending is not None and not any(isinstance(e, Execute) for e in effects)
    assert effects[-1].key == "offer_autonomous"
    declined, effects = transition(config, state, heard(meta("no")))
    assert declined.pending is None and not any(isinstance(e, Execute) for e in effects)
    accepted, effects = transition(config, state, heard(meta("yes")))
    assert kinds(effects) == ["Say", "Execute"] and effects[0].key == "announce_autonomous"
    assert accepted.pending is None


def test_an_autonomous_move_is_logged_with_its_outcome():
    action = RobotAction("move_to", target_xyz=endpoint(OBJECT))
    state, effects = transition(
        CONFIG,
        DialogueState(in_flight=1),
        completed(action, None, autonomous=True, ok=False, reason="stopped"),
    )
    record = effects[0]
    assert record.event_type == "autonomous_move"
    assert record.fields["stopped"] is True and record.fields["announced"] is True
    assert effects[1].key == "halted"
    assert state.undo_stack == ()
