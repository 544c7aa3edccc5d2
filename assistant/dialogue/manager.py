"""The dialogue manager: a pure state machine from what was heard to what the arm should do.

``transition(config, state, event) -> (state, effects)`` has no I/O, clock or randomness, so
every path (rejections, stop, undo, compound commands, autonomous moves) is testable with plain
values. Two safety rules live here: a rejected utterance never yields a motion, and an autonomous
move is always preceded by a ``Say(AnnounceAutonomous(...))`` (or an offer awaiting "yes"). Where
that move goes and what it says of itself is ``approach.py``'s geometry.
"""

from __future__ import annotations

from dataclasses import replace

from assistant.dialogue import messages as m
from assistant.dialogue.approach import (
    announced,
    approach_action,
    ends_around,
    inverse_of,
    listed,
    moves_around,
    roll_turns,
    target_params,
    too_late,
)
from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Effect,
    Event,
    Execute,
    Finish,
    Forget,
    IntentInferred,
    ObserveIntent,
    PendingMove,
    Record,
    Say,
    StopMotion,
    Teach,
    UndoStep,
    UtteranceHeard,
)
from assistant.language.types import Command, MetaName, ParseKind, ParseResult
from assistant.learning.types import Intent
from assistant.robot.motion import plan
from assistant.robot.types import RobotState, Vec3
from assistant.sessions.events import (
    AutonomousMoveLogged,
    CommandLogged,
    ConfirmationLogged,
    GraspLogged,
    IntentLogged,
    MetaLogged,
)

Transition = tuple[DialogueState, tuple[Effect, ...]]


def transition(config: DialogueConfig, state: DialogueState, event: Event) -> Transition:
    """React to one event; returns the new state and the effects to carry out, in order."""
    if isinstance(event, UtteranceHeard):
        return _on_heard(config, state, event)
    if isinstance(event, ActionCompleted):
        return _on_completed(config, state, event)
    if isinstance(event, IntentInferred):
        return _on_intent(config, state, event)
    raise TypeError(f"expected a dialogue event, actually: {event!r}")


# --- utterances -------------------------------------------------------------------------------


def _on_heard(config: DialogueConfig, state: DialogueState, event: UtteranceHeard) -> Transition:
    parse = event.parse
    halted, state = state.halted, replace(state, halted=False)
    if parse.is_stop:
        # Stop is honoured in every state, finished or not, before anything else.
        state = replace(state, queued=(), pending=None, autonomous_rest=())
        said = () if halted else (Say(m.Stopped()),)
        return state, (StopMotion(), Record(MetaLogged("stop")), *said)
    if state.finished:
        return state, (Say(m.Finished()),)
    answer = parse.meta.name if parse.kind is ParseKind.META and parse.meta is not None else None
    if state.unconfirmed is not None and answer in ("yes", "no"):
        return _on_confirmation(config, state, event)
    if state.unconfirmed is not None:  # anything else said instead: that was a no
        state = replace(state, unconfirmed=None)
    if parse.kind is ParseKind.REJECTED:
        return state, (_say_rejected(parse),)
    if event.ask:
        state = replace(state, unconfirmed=parse)
        return state, (
            Record(ConfirmationLogged(parse.text, None)),
            Say(m.DidYouSay(parse.text)),
        )
    if parse.kind is ParseKind.META and parse.meta is not None:
        return _on_meta(config, state, event)
    if not parse.commands:  # a "command" parse always has commands; be safe anyway
        return state, (Say(m.Rejected("no_match")),)
    if state.in_flight:
        return state, (Say(m.Busy()),)
    # A new command supersedes an offered autonomous move (the user carried on: an implicit no).
    effects: list[Effect] = []
    if state.pending is not None:
        effects.append(_record_autonomous(state.pending, accepted=False))
        state = _declined(state)
    first, *rest = parse.commands
    state = replace(
        state,
        queued=tuple(rest),
        queued_stage=event.stage,
        queued_phrase=parse.text,
        last_commands=parse.commands,
        in_flight=state.in_flight + 1,
    )
    effects.append(_execute(config, first, event.robot, event.object_xyz, event.stage, parse.text))
    return state, tuple(effects)


def _on_confirmation(
    config: DialogueConfig, state: DialogueState, event: UtteranceHeard
) -> Transition:
    """Yes or no to "did you say ...?": act on what was asked about, or wait for it again."""
    assert state.unconfirmed is not None and event.parse.meta is not None
    asked, state = state.unconfirmed, replace(state, unconfirmed=None)
    yes = event.parse.meta.name is MetaName.YES
    record = Record(ConfirmationLogged(asked.text, yes))
    if not yes:
        return state, (record, Say(m.SayAgain()))
    new_state, effects = _on_heard(config, state, replace(event, parse=asked, ask=False))
    return new_state, (record, *effects)


def _say_rejected(parse: ParseResult) -> Say:
    return Say(m.Rejected(parse.reason, tuple(parse.suggestions), parse.subject))


def _execute(
    config: DialogueConfig,
    command: Command,
    robot: RobotState,
    object_xyz: Vec3,
    stage: str | None,
    phrase: str | None,
) -> Execute:
    action = plan(command, robot, object_xyz, motion=config.motion)
    return Execute(action, command=command, stage=stage, phrase=phrase)


def _on_meta(config: DialogueConfig, state: DialogueState, event: UtteranceHeard) -> Transition:
    meta = event.parse.meta
    assert meta is not None
    record = Record(MetaLogged(meta.name, meta.argument))
    if meta.name is MetaName.QUIT:
        return replace(state, finished=True), (record, Say(m.Goodbye()), Finish("quit"))
    if meta.name is MetaName.HELP:
        return state, (Say(m.Help()),)
    if meta.name is MetaName.TEACH:
        arg = meta.argument or {}
        return state, (record, Teach(arg.get("phrase", ""), arg.get("meaning", "")))
    if meta.name is MetaName.FORGET:
        return state, (record, Forget((meta.argument or {}).get("phrase", "")))
    if state.in_flight:
        return state, (Say(m.Busy()),)
    if meta.name is MetaName.UNDO:
        if not state.undo_stack:
            return state, (Say(m.NothingToUndo()),)
        *rest, step = state.undo_stack
        state = replace(state, undo_stack=tuple(rest), in_flight=state.in_flight + 1)
        said = Say(m.Undoing(step.primitive, autonomous=step.primitive is None))
        return state, (record, said, Execute(step.action))
    if meta.name is MetaName.REPEAT:
        if not state.last_commands:
            return state, (Say(m.NothingToRepeat()),)
        heard = replace(
            event,
            parse=ParseResult(
                text=event.parse.text,
                kind=ParseKind.COMMAND,
                commands=state.last_commands,
                confidence=1.0,
            ),
        )
        new_state, effects = _on_heard(config, state, heard)
        return new_state, (record, Say(m.Repeating()), *effects)
    if meta.name in (MetaName.YES, MetaName.NO):
        if state.pending is None:
            return state, (Say(m.NothingToConfirm()),)
        pending = state.pending
        if meta.name is MetaName.NO:
            state = _declined(state)
            return state, (_record_autonomous(pending, accepted=False), Say(m.Declined()))
        state = replace(state, pending=None, in_flight=state.in_flight + 1,
                        autonomous_rest=pending.rest, autonomous_reason=pending.reason)  # fmt: skip
        facts = announced(config, pending.action, pending.rest, around=pending.around,
                          habit_grasps=pending.habit_grasps)  # fmt: skip
        return state, (
            Say(m.AnnounceAutonomous(**facts)),  # type: ignore[arg-type]
            Execute(pending.action, autonomous=True),
        )
    return state, (Say(m.Help()),)


# --- completed actions ------------------------------------------------------------------------


def _on_completed(
    config: DialogueConfig, state: DialogueState, event: ActionCompleted
) -> Transition:
    result = event.result
    state = replace(state, in_flight=max(0, state.in_flight - 1), halted=result.reason == "stopped")
    effects: list[Effect] = []
    if event.command is not None:
        effects.append(Record(_command_logged(state, event)))
        state = replace(state, commands_executed=state.commands_executed + 1, last_prediction=None)
    elif event.autonomous:
        turning = event.action.kind == "rotate"
        effects.append(
            Record(
                AutonomousMoveLogged(
                    "orientation" if turning else state.autonomous_reason,
                    listed(event.action.target_xyz),
                    accepted=True,
                    result=result,
                    action=event.action,
                )
            )
        )
        if not turning:
            state = replace(state, autonomous_moves=state.autonomous_moves + 1)
    if result.ok and (event.command is not None or event.autonomous):
        inverse = inverse_of(event.action, result)
        if inverse is not None:
            primitive = None if event.command is None else event.command.primitive
            stack = (*state.undo_stack, UndoStep(inverse, primitive))[-config.max_undo :]
            state = replace(state, undo_stack=stack)
    effects.append(_say_result(config, event, habit=state.autonomous_reason == "habit"))

    holding = result.after.holding
    if holding is not None and holding == config.object_name:
        state = replace(state, finished=True, queued=())
        effects += [
            Record(GraspLogged(success=True, object=holding)),
            Say(m.Grasped(holding)),
            Finish("grasped"),
        ]
        return state, tuple(effects)

    if event.autonomous and state.autonomous_rest:
        if result.reason == "stopped":
            state = replace(state, autonomous_rest=())
        else:  # a turn the wrist refused leaves the approach still worth making
            nxt, *rest = state.autonomous_rest
            state = replace(state, autonomous_rest=tuple(rest), in_flight=state.in_flight + 1)
            effects.append(Execute(nxt, autonomous=True))
    if event.command is not None:
        command = event.command
        effects.append(ObserveIntent(command.primitive, command.magnitude.value, result))
    if state.queued:
        if result.ok:
            nxt, *rest = state.queued
            state = replace(state, queued=tuple(rest), in_flight=state.in_flight + 1)
            effects.append(
                _execute(
                    config,
                    nxt,
                    result.after,
                    event.object_xyz,
                    state.queued_stage,
                    state.queued_phrase,
                )
            )
        else:
            state = replace(state, queued=())
            effects.append(Say(m.RestCancelled()))
    return state, tuple(effects)


def _command_logged(state: DialogueState, event: ActionCompleted) -> CommandLogged:
    command = event.command
    assert command is not None
    return CommandLogged(
        index=state.commands_executed,
        primitive=command.primitive,
        magnitude=command.magnitude.value,
        factor=command.factor,
        distance_m=command.distance_m,
        angle_deg=command.angle_deg,
        action=event.action,
        result=event.result,
        phrase=event.phrase,
        stage=event.stage,
        prediction=state.last_prediction,
    )


def _say_result(config: DialogueConfig, event: ActionCompleted, *, habit: bool = False) -> Say:
    result = event.result
    kind = m.Moved if result.ok else m.Halted if result.reason == "stopped" else m.Refused
    return Say(
        kind(
            action=event.action.kind,
            primitive=None if event.command is None else event.command.primitive,
            reason=result.reason,
            detail=result.detail,
            autonomous=event.autonomous,
            cause=result.extra.get("cause"),
            possible=result.extra.get("possible"),
            grasp=result.extra.get("grasp"),
            object=config.object_name,
            around=event.autonomous
            and moves_around(event.action, event.object_xyz, config.endpoint_offset_m),
            habit=event.autonomous and habit,
        )
    )


# --- the learner's view -----------------------------------------------------------------------


def _on_intent(config: DialogueConfig, state: DialogueState, event: IntentInferred) -> Transition:
    intent = event.intent
    shown = intent.next_command is not None and event.prediction_refusal is None
    effects: list[Effect] = [
        Record(
            IntentLogged(
                index=state.commands_executed - 1,
                stage=intent.stage,
                stage_probability=intent.stage_probability or 0.0,
                approach=intent.approach,
                next_command=intent.next_command,
                next_probability=intent.next_probability or 0.0,
                next_seen=intent.next_seen,
                next_total=intent.next_total,
                shown=shown,
                withheld=None if shown else event.prediction_refusal,
            )
        )
    ]
    if shown:
        # Never shown when the arm would refuse it from here ("tilt down" when pointing down).
        prediction = {
            "command": intent.next_command,
            "probability": round(shown_probability(intent), 4),
            **({"seen": intent.next_seen} if intent.next_total else {}),
        }
        state = replace(state, last_prediction=prediction)
        effects.append(Say(m.Prediction(**prediction)))  # type: ignore[arg-type]
    if (
        not intent.approach
        or state.finished
        or state.in_flight
        or state.queued
        or state.pending is not None
        or event.robot.holding is not None
        or (
            config.approaches_per_session is not None
            and state.autonomous_moves >= config.approaches_per_session
        )
    ):
        return state, tuple(effects)
    action = approach_action(
        config, event.object_xyz, intent, learned_height=event.approach_learned_height
    )
    target = action.target_xyz
    assert target is not None
    if too_late(config, event.robot.tool_xyz, event.object_xyz, target):
        # Activated too late: the gripper is already at or past the endpoint (paper, IV-C).
        return state, tuple(effects)
    if event.approach_refusal is not None:
        # Checked whole before anything is said: a move the arm would refuse is not offered.
        effects.append(
            Record(
                AutonomousMoveLogged(
                    intent.reason,
                    listed(target),
                    accepted=False,
                    announced=False,
                    refusal=event.approach_refusal,
                )
            )
        )
        return state, tuple(effects)
    first, *rest = (*roll_turns(event.robot, intent), action)
    # Said so: the move ends with the open fingers around the object, not above it.
    around = ends_around(target, event.object_xyz, config.endpoint_offset_m)
    facts = {
        **announced(config, first, tuple(rest), around=around, habit_grasps=intent.habit_grasps),
        "stage_probability": round(intent.stage_probability or 0.0, 3),
    }
    if config.confirm_autonomous:
        if _backing_off(config, state, intent.stage):
            return state, tuple(effects)
        pending = PendingMove(
            action=first,
            reason=intent.reason,
            stage=intent.stage,
            rest=tuple(rest),
            around=around,
            habit_grasps=intent.habit_grasps,
        )
        state = replace(state, pending=pending)
        effects.append(Say(m.OfferAutonomous(**facts)))  # type: ignore[arg-type]
        return state, tuple(effects)
    state = replace(state, in_flight=state.in_flight + 1, autonomous_rest=tuple(rest),
                    autonomous_reason=intent.reason)  # fmt: skip
    effects += [Say(m.AnnounceAutonomous(**facts)), Execute(first, autonomous=True)]  # type: ignore[arg-type]
    return state, tuple(effects)


def shown_probability(intent: Intent) -> float:
    """The prediction's probability as shown: Laplace's rule of succession on the pattern's
    counts, (seen + 1) / (total + 2), so one observation shows 67 %, not 100 %; the learner's
    own estimate (seen / total, which decides whether to predict) when no counts are known.

    >>> shown_probability(Intent("D", 1.0, next_seen=1, next_total=1))
    0.6666666666666666
    """
    if intent.next_total <= 0:
        return intent.next_probability or 0.0
    return (intent.next_seen + 1) / (intent.next_total + 2)


def _declined(state: DialogueState) -> DialogueState:
    """The user said no (or carried on) to an offered move: remember when, to back off."""
    stage = state.pending.stage if state.pending is not None else None
    return replace(state, pending=None, declined=(state.commands_executed, stage))


def _backing_off(config: DialogueConfig, state: DialogueState, stage: str | None) -> bool:
    """True while a declined offer should not be repeated: same stage, few commands since."""
    if state.declined is None:
        return False
    at, declined_stage = state.declined
    recent = state.commands_executed - at < config.offer_backoff_commands
    return recent and stage == declined_stage


def _record_autonomous(pending: PendingMove, *, accepted: bool) -> Record:
    target = target_params(pending.action, pending.rest)["target_xyz"]
    return Record(AutonomousMoveLogged(pending.reason, target, accepted))  # type: ignore[arg-type]
