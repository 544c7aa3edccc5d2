"""The dialogue manager: a pure state machine from what was heard to what the arm should do.

``transition(config, state, event) -> (state, effects)`` has no I/O, clock or randomness, so
every path (rejections, stop, undo, compound commands, autonomous moves) is testable with plain
values. Two safety rules live here: a rejected utterance never yields a motion, and an autonomous
move is always preceded by a ``Say("announce_autonomous")`` (or an offer awaiting "yes").
"""

from __future__ import annotations

import math
from dataclasses import replace

from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Effect,
    Event,
    Execute,
    Finish,
    Forget,
    Intent,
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
from assistant.language.types import Command, ParseResult
from assistant.learning.orientation import roll_turn_deg, world_roll_deg
from assistant.robot.motion import plan
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3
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
        said = () if halted else (Say("stopped"),)
        return state, (StopMotion(), Record(MetaLogged("stop")), *said)
    if state.finished:
        return state, (Say("finished"),)
    answer = parse.meta.name if parse.kind == "meta" and parse.meta is not None else None
    if state.unconfirmed is not None and answer in ("yes", "no"):
        return _on_confirmation(config, state, event)
    if state.unconfirmed is not None:  # anything else said instead: that was a no
        state = replace(state, unconfirmed=None)
    if parse.kind == "rejected":
        return state, (_say_rejected(parse),)
    if event.ask:
        state = replace(state, unconfirmed=parse)
        return state, (
            Record(ConfirmationLogged(parse.text, None)),
            Say("did_you_say", {"phrase": parse.text}),
        )
    if parse.kind == "meta" and parse.meta is not None:
        return _on_meta(config, state, event)
    if not parse.commands:  # a "command" parse always has commands; be safe anyway
        return state, (Say("rejected", {"suggestions": [], "reason": "no_match"}),)
    if state.in_flight:
        return state, (Say("busy"),)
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
    yes = event.parse.meta.name == "yes"
    record = Record(ConfirmationLogged(asked.text, yes))
    if not yes:
        return state, (record, Say("say_again"))
    new_state, effects = _on_heard(config, state, replace(event, parse=asked, ask=False))
    return new_state, (record, *effects)


def _say_rejected(parse: ParseResult) -> Say:
    params = {"suggestions": list(parse.suggestions), "reason": parse.reason}
    if parse.subject is not None:
        params["subject"] = parse.subject
    return Say("rejected", params)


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
    if meta.name == "quit":
        return replace(state, finished=True), (record, Say("goodbye"), Finish("quit"))
    if meta.name == "help":
        return state, (Say("help"),)
    if meta.name == "teach":
        arg = meta.argument or {}
        return state, (record, Teach(arg.get("phrase", ""), arg.get("meaning", "")))
    if meta.name == "forget":
        return state, (record, Forget((meta.argument or {}).get("phrase", "")))
    if state.in_flight:
        return state, (Say("busy"),)
    if meta.name == "undo":
        if not state.undo_stack:
            return state, (Say("nothing_to_undo"),)
        *rest, step = state.undo_stack
        state = replace(state, undo_stack=tuple(rest), in_flight=state.in_flight + 1)
        said = Say("undoing", {"primitive": step.primitive, "autonomous": step.primitive is None})
        return state, (record, said, Execute(step.action))
    if meta.name == "repeat":
        if not state.last_commands:
            return state, (Say("nothing_to_repeat"),)
        heard = replace(
            event,
            parse=ParseResult(
                text=event.parse.text,
                kind="command",
                commands=state.last_commands,
                confidence=1.0,
            ),
        )
        new_state, effects = _on_heard(config, state, heard)
        return new_state, (record, Say("repeating"), *effects)
    if meta.name in ("yes", "no"):
        if state.pending is None:
            return state, (Say("nothing_to_confirm"),)
        pending = state.pending
        if meta.name == "no":
            state = _declined(state)
            return state, (_record_autonomous(pending, accepted=False), Say("declined"))
        state = replace(state, pending=None, in_flight=state.in_flight + 1,
                        autonomous_rest=pending.rest, autonomous_reason=pending.reason)  # fmt: skip
        params = _announced(config, pending.action, pending.rest, around=pending.around,
                            habit_grasps=pending.habit_grasps)  # fmt: skip
        return state, (
            Say("announce_autonomous", params),
            Execute(pending.action, autonomous=True),
        )
    return state, (Say("help"),)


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
                    _list(event.action.target_xyz),
                    accepted=True,
                    result=result,
                    action=event.action,
                )
            )
        )
        if not turning:
            state = replace(state, autonomous_moves=state.autonomous_moves + 1)
    if result.ok and (event.command is not None or event.autonomous):
        inverse = _inverse(event.action, result)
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
            Say("grasped", {"object": holding}),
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
            effects.append(Say("rest_cancelled"))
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
    params = {
        "habit": event.autonomous and habit,
        "action": event.action.kind,
        "primitive": None if event.command is None else event.command.primitive,
        "reason": result.reason,
        "detail": result.detail,
        "autonomous": event.autonomous,
        "cause": result.extra.get("cause"),
        "possible": result.extra.get("possible"),
        "grasp": result.extra.get("grasp"),
        "object": config.object_name,
        "around": event.autonomous and _ends_around(config, event),
    }
    if result.ok:
        return Say("moved", params)
    if result.reason == "stopped":
        return Say("halted", params)
    return Say("refused", params)


AROUND_TOLERANCE_M = 0.0005
"""An approach ending this much below the paper's endpoint went to a learned height."""


def ends_around(target_xyz: Vec3, object_xyz: Vec3, endpoint_offset_m: float) -> bool:
    """True when an approach to ``target_xyz`` ends below the paper's endpoint over the object
    (``endpoint``): at a learned height, the open fingers either side of it. What the
    announcement, the message after the move and the study's time model all say of a move.

    >>> spoon = (0.4, 0.0, 0.004)
    >>> ends_around((0.4, 0.0, 0.004), spoon, 0.023), ends_around((0.4, 0.0, 0.027), spoon, 0.023)
    (True, False)
    """
    return target_xyz[2] - object_xyz[2] < endpoint_offset_m - AROUND_TOLERANCE_M


def _ends_around(config: DialogueConfig, event: ActionCompleted) -> bool:
    """True when the completed action was an approach that ended around the object."""
    target = event.action.target_xyz
    if event.action.kind != "move_to" or target is None:
        return False
    return ends_around(target, event.object_xyz, config.endpoint_offset_m)


def _inverse(action: RobotAction, result: ActionResult) -> RobotAction | None:
    """The action that undoes ``action`` as it was actually executed."""
    before, after = result.before, result.after
    if action.kind in ("translate", "move_to"):
        pitch = None if action.pitch_deg is None else before.pitch_deg
        # Back the way it came: up to the point it came down from, if any, then back.
        return RobotAction(
            kind="move_to", target_xyz=before.tool_xyz, pitch_deg=pitch, via_xyz=action.via_xyz
        )
    if action.kind == "rotate":
        if action.joint == "roll":
            return RobotAction(
                kind="rotate", joint="roll", delta_deg=before.roll_deg - after.roll_deg
            )
        return RobotAction(
            kind="rotate", joint="pitch", delta_deg=before.pitch_deg - after.pitch_deg
        )
    if action.kind == "open":
        return RobotAction(kind="close")
    if action.kind == "close":
        return RobotAction(kind="open")
    return None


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
        effects.append(Say("prediction", dict(prediction)))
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
    to_object = _dist(event.robot.tool_xyz, event.object_xyz)
    if (
        _dist(event.robot.tool_xyz, target) <= config.trigger_margin_m
        or to_object <= config.endpoint_offset_m + config.trigger_margin_m
    ):
        # Activated too late: the gripper is already at or past the endpoint (paper, IV-C).
        return state, tuple(effects)
    if event.approach_refusal is not None:
        # Checked whole before anything is said: a move the arm would refuse is not offered.
        effects.append(
            Record(
                AutonomousMoveLogged(
                    intent.reason,
                    _list(target),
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
    params = {
        **_announced(config, first, tuple(rest), around=around, habit_grasps=intent.habit_grasps),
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
        effects.append(Say("offer_autonomous", params))
        return state, tuple(effects)
    state = replace(state, in_flight=state.in_flight + 1, autonomous_rest=tuple(rest),
                    autonomous_reason=intent.reason)  # fmt: skip
    effects += [Say("announce_autonomous", params), Execute(first, autonomous=True)]
    return state, tuple(effects)


ORIENT_TOLERANCE_DEG = 1.0
"""A predicted roll this close to the wrist's own is not worth a turn, degrees."""


def roll_turns(robot: RobotState, intent: Intent) -> tuple[RobotAction, ...]:
    """The wrist turn to a predicted roll, made before the approach (none without a prediction).

    Turning first, while the gripper is still far from the object, keeps the fingers' sweep away
    from it; the roll does not move the tool point, so the approach checked from here still holds.
    The prediction is a world roll (J1 + J5): the approach turns the base and, ending pointing
    down, rolls J5 back by as much, so J1 + J5 set now is J1 + J5 at the endpoint.

    >>> r = RobotState((0, 0, 0, -45, 10), (0.3, 0, 0.16), -45.0, 10.0, 0.06)
    >>> [(a.joint, a.delta_deg) for a in roll_turns(r, Intent(roll_deg=-150.0))]
    [('roll', 20.0)]
    """
    if intent.roll_deg is None:
        return ()
    delta = roll_turn_deg(world_roll_deg(robot.joints_deg), intent.roll_deg)
    if abs(delta) < ORIENT_TOLERANCE_DEG:
        return ()
    return (RobotAction(kind="rotate", joint="roll", delta_deg=round(delta, 4)),)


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


def approach_action(
    config: DialogueConfig,
    object_xyz: Vec3,
    intent: Intent | None = None,
    *,
    learned_height: bool = True,
) -> RobotAction:
    """The autonomous approach: to the endpoint above the object, pointing down (by default).

    The runner checks it whole on the arm before the manager may announce it. An orientation
    prediction in ``intent`` sets the pitch it ends in (``pitch_deg``), where above the object
    it ends (``offset_xy_m``: where earlier grasps of the object ended) and, unless
    ``learned_height`` is False (the runner found that move refused), how high above its
    centre (``height_m``: as high as they closed, the fingers around the object); else the
    paper's 2.3 cm; a move to a learned height passes that point first (``via_xyz``) and comes
    straight down. The arm's check refuses a move whose gripper would come within 1 mm of an
    object on the way (``object_collision``), and the runner then falls back to 2.3 cm.

    >>> approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01)).pitch_deg
    -90.0
    >>> approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01), Intent(pitch_deg=-80)).pitch_deg
    -80
    >>> by_handle = Intent(offset_xy_m=(-0.02, 0.01))
    >>> held = approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01), by_handle)
    >>> [round(v, 6) for v in held.target_xyz]
    [0.38, 0.01, 0.033]
    >>> low = approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.004), Intent(height_m=0.0))
    >>> low.target_xyz, low.via_xyz  # down onto it from the paper's height
    ((0.4, 0.0, 0.004), (0.4, 0.0, 0.027))
    """
    if intent is not None and intent.offset_xy_m is not None:
        dx, dy = intent.offset_xy_m
        object_xyz = (object_xyz[0] + dx, object_xyz[1] + dy, object_xyz[2])
    offset = config.endpoint_offset_m
    if learned_height and intent is not None and intent.height_m is not None:
        offset = intent.height_m
    target = endpoint(object_xyz, offset)
    # Below the paper's height, the open fingers come straight down onto the target from
    # there, as a hand does: a slanting line from afar would sweep them through the object.
    via = (
        endpoint(object_xyz, config.endpoint_offset_m)
        if offset < config.endpoint_offset_m
        else None
    )
    pitch = config.approach_pitch_deg
    if intent is not None and intent.pitch_deg is not None:
        pitch = intent.pitch_deg
    return RobotAction(kind="move_to", target_xyz=target, pitch_deg=pitch, via_xyz=via)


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


def endpoint(object_xyz: Vec3, offset_m: float = 0.023) -> Vec3:
    """The paper's target endpoint: directly above the object's geometric centre.

    >>> endpoint((0.4, 0.0, 0.01))
    (0.4, 0.0, 0.033)
    """
    x, y, z = object_xyz
    return (x, y, round(z + offset_m, 6))


def _record_autonomous(pending: PendingMove, *, accepted: bool) -> Record:
    target = _target_params(pending.action, pending.rest)["target_xyz"]
    return Record(AutonomousMoveLogged(pending.reason, target, accepted))  # type: ignore[arg-type]


def _target_params(action: RobotAction, rest: tuple[RobotAction, ...] = ()) -> dict[str, object]:
    """The announcement's facts: where the move ends, and whether it turns the wrist first."""
    moves = [a for a in (action, *rest) if a.kind == "move_to"]
    turns = any(a.kind == "rotate" for a in (action, *rest))
    return {"target_xyz": _list(moves[-1].target_xyz if moves else None), "turns": turns}


def _announced(
    config: DialogueConfig,
    action: RobotAction,
    rest: tuple[RobotAction, ...],
    *,
    around: bool,
    habit_grasps: int = 0,
) -> dict[str, object]:
    """What an autonomous move's offer and announcement say: its facts, the object, whether it
    ends around the object, and whether it goes where the person grasped it before."""
    params = {**_target_params(action, rest), "object": config.object_name, "around": around}
    return {**params, "habit_grasps": habit_grasps} if habit_grasps else params


def _list(xyz: Vec3 | None) -> list[float] | None:
    return None if xyz is None else [round(v, 4) for v in xyz]


def _dist(a: Vec3, b: Vec3) -> float:
    return math.dist(a, b)
