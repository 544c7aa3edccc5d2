"""Every word the assistant says to its user, keyed by message or reason code (STYLE.md, 16).

Library code returns codes (``ActionResult.reason``, ``ParseResult.reason``); only this module
turns them into sentences, so the wording can be changed, translated or spoken in one place.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import singledispatch
from typing import Any

from assistant.dialogue import messages as m

PRIMITIVE_NAMES: dict[str, str] = {
    "L": "move left",
    "R": "move right",
    "F": "move forward",
    "B": "move back",
    "U": "move up",
    "D": "move down",
    "RL": "rotate left",
    "RR": "rotate right",
    "TU": "tilt up",
    "TD": "tilt down",
    "O": "open the gripper",
    "C": "close the gripper",
}

REFUSALS: dict[str, str] = {
    "out_of_reach": "I can't reach that: it is beyond the arm's reach.",
    "joint_limit": "I can't do that: the arm can't bend that far.",
    "singular": "I can't do that: the arm can't hold that pose.",
    "table_collision": "I can't do that: the gripper would hit the table.",
    "blocked": "Something blocked the arm before it got there.",
    "no_object": "There is no such object on the table.",
    "invalid": "That move is not valid.",
    "self_collision": "I can't do that: the gripper would hit the robot's own base.",
    "object_collision": "I can't do that: the gripper would go into the object.",
    "stopped": "Stopped.",
}

REJECTIONS: dict[str, str] = {
    "empty": "I didn't hear a command.",
    "too_long": "That is too long to be a command.",
    "no_match": "I didn't understand that.",
    "low_confidence": "I didn't catch that.",
    "out_of_grammar": "I didn't catch that.",
    "no_speech": "I didn't catch that.",
    "bad_audio": "I couldn't read that audio.",
    "out_of_range": "That is farther than I will move in one command (at most 50 cm or 180°).",
    "zero_amount": "Zero is no move at all. Say how far, like 'two centimetres'.",
    "ambiguous": "I'm not sure which command you meant.",
    "no_direction": "Which way? Say a direction, like 'move down' or 'rotate left'.",
    "negated": "I won't guess what you don't want. Tell me what to do instead.",
    "mixed": "Please say that on its own, separately from a move.",
    "bad_combination": "That verb and direction don't go together (try 'move forward', 'tilt up').",
    "no_unit": "How far? Say a unit, like 'two centimetres'.",
    "unit_mismatch": "Use a distance for moves and degrees for rotations.",
    "too_many": "That is too many moves at once; say them one or two at a time.",
    "teach_meaning_unknown": "I can't learn that: the meaning is not a command I know.",
    "bad_teach": "To teach me a phrase, say 'when I say <phrase>, I mean <command>'.",
    "internal_error": "Something went wrong understanding that; please say it again.",
}

TEACH_REFUSALS: dict[str, str] = {
    "teach_empty": "I can't learn an empty phrase.",
    "teach_too_long": "That phrase is too long to learn; keep it to a few words.",
    "teach_not_words": "I can only learn words you can say, without digits or symbols.",
    "teach_reserved": "I can't learn that: 'stop' always means stop.",
    "teach_known": "I already know that phrase; it means something else.",
    "teach_meaning_unknown": "I can't learn that: the meaning is not a command I know.",
}

CAUSES: dict[str, str] = {
    "table": "I can't do that: the gripper would hit the table.",
    "base": "I can't do that: the gripper would hit the robot's own base.",
    "reach": "I can't reach that: it is beyond the arm's reach.",
    "turn": "I can't do that: the arm can't turn any further that way.",
    "shoulder": "I can't do that: the arm can't stretch or bend that far.",
    "tilt": "I can't do that: the wrist can't tilt that far.",
    "roll": "I can't do that: the wrist can't roll that far.",
}
"""A refusal by what really stops it (``ActionResult.extra["cause"]``, robot/trajectory.py)."""

BEFORE: dict[str, str] = {
    "table": "the table",
    "base": "the robot's base",
    "reach": "the end of my reach",
    "turn": "the base can't turn further",
    "shoulder": "the arm can't stretch further",
}
"""What a translation meets, for "I can go down at most 2.1 cm before the table"."""

DIRECTIONS: dict[str, str] = {
    "L": "left",
    "R": "right",
    "F": "forward",
    "B": "back",
    "U": "up",
    "D": "down",
    "RL": "left",
    "RR": "right",
    "TU": "up",
    "TD": "down",
}

ROOM_MIN_M = 0.002
"""Less room than this is reported as none."""


def room(primitive: str | None, cause: str | None, possible: float | None) -> str | None:
    """What is still possible in a refused command's direction, or None when not known.

    >>> room("D", "table", 0.021)
    'I can go down at most 2.1 cm before the table.'
    >>> room("TD", "tilt", 0.0)
    "The wrist can't tilt down any further."
    """
    if primitive not in DIRECTIONS or possible is None:
        return None
    way = DIRECTIONS[primitive]
    if primitive in ("RL", "RR", "TU", "TD"):
        verb = "roll" if primitive in ("RL", "RR") else "tilt"
        if possible < 0.5:
            return f"The wrist can't {verb} {way} any further."
        return f"I can {verb} {way} at most {possible:.0f}° more."
    if possible < ROOM_MIN_M:
        return f"I can't go any further {way} from here."
    before = BEFORE.get(str(cause))
    tail = f" before {before}" if before else ""
    return f"I can go {way} at most {possible * 100:.1f} cm{tail}."


WAY_WORDS: dict[str, str] = {
    "L": "to the left",
    "R": "to the right",
    "F": "further forward",
    "B": "further back",
}
"""Where a missed object lies from the fingers, in the user's axes."""


def grasp_news(grasp: dict[str, Any], name: str) -> str:
    """After a close: whether the object is held, and when not, why and what to try.

    >>> grasp_news({"held": False, "miss": "above", "by": 0.012}, "spoon").split(". ")[0]
    "I'm not holding the spoon: the fingers closed 1.2 cm above it"
    """
    if grasp.get("held"):
        return f"The fingers have the {name}: say 'move up' to lift it."
    miss, by = grasp.get("miss"), grasp.get("by")
    head = f"I'm not holding the {name}: "
    if miss == "above" and by is not None:
        return (
            f"{head}the fingers closed {float(by) * 100:.1f} cm above it. "
            "Open the gripper, move down a little, and close again."
        )
    if miss == "along" and by is not None:
        roll = PRIMITIVE_NAMES.get(str(grasp.get("toward")), "rotate")
        return (
            f"{head}the jaws closed along its length, not across it ({float(by):.0f}° off). "
            f"Open the gripper and '{roll}' until the fingers cross it."
        )
    if miss == "beside" and by is not None:
        way = WAY_WORDS.get(str(grasp.get("toward")), "away")
        return (
            f"{head}the fingers closed beside it; it is {float(by) * 100:.1f} cm {way}. "
            "Open the gripper, line up over it, and close again."
        )
    return f"{head}it slipped out of the fingers. Open the gripper and try again."


NOISY_SNR_DB = 15.0
"""Below this speech-over-background (``Utterance.snr_db``) a refusal blames the room
(docs/speech.md, "Noise hint")."""


def noise_hint(snr_db: float | None) -> str | None:
    """What to tell a user whose speech was barely above the background, or None.

    >>> noise_hint(9.4).split(". ")[0]
    "It's noisy here: your voice was only 9 dB above the background"
    >>> noise_hint(30.0) is None
    True
    """
    if snr_db is None or snr_db >= NOISY_SNR_DB:
        return None
    return (
        f"It's noisy here: your voice was only {max(snr_db, 0.0):.0f} dB above the background. "
        "Speak closer to the microphone, or make it quieter."
    )


HELP = (
    "Say or type a move: move left/right/forward/back/up/down, rotate left/right, tilt up/down, "
    "open or close the gripper. Add how much: 'a little', 'more', 'a lot', or a distance "
    "('two centimetres'). Also: stop, undo, repeat, yes, no, help, quit. "
    "Teach me your words: 'when I say scoot, I mean move left' (and 'forget scoot')."
)


COMMAND_WORD_EXAMPLES: dict[str, str] = {
    "go": "go forward",
    "move": "move left",
    "lower": "go lower",
    "up": "move up",
    "down": "move down",
    "more": "move left more",
    "little": "move left a little",
    "grab": "grab it",
    "turn": "turn left",
}
"""A built-in command that shows a word in use, for the refusal to teach that word."""


def _the(name: str | None) -> str:
    """The object a message is about: "the spoon" (or "the object" when unnamed)."""
    return f"the {name or 'object'}"


def _place(around: bool) -> str:
    """Where an autonomous move ends, said of the object: around it, or just above it."""
    return "down around" if around else "to just above"


@singledispatch
def render(said: m.Said) -> str:
    """The sentence for one thing the assistant says (``dialogue.messages``).

    >>> render(m.Refused("translate", reason="out_of_reach"))
    "I can't reach that: it is beyond the arm's reach."
    >>> render(m.Rejected("no_match", ("move left",)))
    "I didn't understand that. Did you mean: 'move left'?"
    """
    return FIXED.get(said.KEY, said.KEY)


FIXED: dict[str, str] = {
    "stopped": "Stopped.",
    "finished": "This session is over. Type 'quit' to leave.",
    "goodbye": "Goodbye.",
    "help": HELP,
    "busy": "I'm still moving. Say 'stop' to halt me.",
    "nothing_to_undo": "There is nothing to undo.",
    "nothing_to_repeat": "There is nothing to repeat yet.",
    "nothing_to_confirm": "There is nothing to say yes or no to.",
    "repeating": "Repeating.",
    "declined": "All right, I'll stay here.",
    "say_again": "All right. Say it again, please.",
    "rest_cancelled": "I didn't carry out the rest of that command.",
}
"""The messages that are always the same sentence, by key."""


@render.register
def _(said: m.Rejected) -> str:
    if said.reason == "unknown_object":
        return (
            f"There is no {said.subject or 'such thing'} here: I can grasp the objects on the "
            "table (comb, spoon, tweezers, key, clip). To close the gripper, say 'close the "
            "gripper'."
        )
    text = REJECTIONS.get(str(said.reason), REJECTIONS["no_match"])
    suggestions = [s for s in said.suggestions if s]
    if suggestions:
        text += " Did you mean: " + quoted(suggestions[:3]) + "?"
    return text


@render.register
def _(said: m.Refused) -> str:
    text = CAUSES.get(str(said.cause)) or REFUSALS.get(str(said.reason), "I can't do that.")
    if said.autonomous:
        return "I won't move on my own after all: " + text[0].lower() + text[1:]
    more = room(said.primitive, said.cause, said.possible)
    return text if more is None else f"{text} {more}"


@render.register
def _(said: m.Halted) -> str:
    return "Stopped. The arm holds where it is."


@render.register
def _(said: m.Moved) -> str:
    how = "you grasped it" if said.habit else "it is usually grasped"
    if said.autonomous and said.action == "rotate":
        return f"I turned the gripper the way {how}."
    if said.autonomous and said.around:
        return (
            f"I moved down around {_the(said.object)}, the fingers either side of it, turned "
            f"the way {how}. Line them up if need be, then 'close the gripper'."
        )
    if said.autonomous:
        return (
            f"I moved above {_the(said.object)}, pointing down. Line the fingers up, then "
            "'move down' and 'close the gripper'."
        )
    if said.primitive:
        done = f"Done: {PRIMITIVE_NAMES.get(said.primitive, said.primitive)}."
        if isinstance(said.grasp, dict):
            return f"{done} {grasp_news(said.grasp, said.object or 'object')}"
        return done
    return "Done."


@render.register
def _(said: m.Prediction) -> str:
    name = PRIMITIVE_NAMES.get(said.command, said.command)
    seen = int(said.seen or 0)
    times = "" if not seen else ", seen once" if seen == 1 else f", seen {seen} times"
    return f"I think you'll say '{name}' next ({said.probability * 100:.0f}%{times})."


@render.register
def _(said: m.Undoing) -> str:
    if said.autonomous:
        return "Undoing my own move: back to where you had the gripper."
    if said.primitive:
        return f"Undoing '{PRIMITIVE_NAMES.get(said.primitive, said.primitive)}'."
    return "Undoing the last move."


@render.register
def _(said: m.AnnounceAutonomous) -> str:
    if said.habit_grasps:
        return (
            f"Heads up: you grasped the {said.object} this way {_times(said.habit_grasps)}, "
            "so I'm taking the gripper there. Say 'stop'."
        )
    # The object, not coordinates: the sentence is read during the move, or spoken.
    turn = ", turning the gripper as it is usually grasped" if said.turns else ""
    return f"Heads up: I'm moving on my own {_place(said.around)} {_the(said.object)}{turn}. " + (
        "Say 'stop'."
    )


@render.register
def _(said: m.OfferAutonomous) -> str:
    if said.habit_grasps:
        return (
            f"You grasped the {said.object} this way {_times(said.habit_grasps)}: shall I take "
            "the gripper there? (yes/no)"
        )
    return (
        f"You seem to be approaching {_the(said.object)}. Shall I move {_place(said.around)} "
        "it? (yes/no)"
    )


@render.register
def _(said: m.OrientationPredicted) -> str:
    if said.habit and said.source == "own":
        return (
            f"You grasped the {said.object} {_times(said.grasps)}: after your first command "
            "I'll take the gripper there, turned as you had it."
        )
    whose = "you" if said.source == "own" else "people"
    return (
        f"When I move on my own, I'll turn the gripper the way {whose} grasped the "
        f"{said.object} before ({said.grasps} grasp{'s' if said.grasps != 1 else ''})."
    )


@render.register
def _(said: m.Taught) -> str:
    return f"Got it: '{said.phrase}' means '{said.meaning}'."


@render.register
def _(said: m.Forgot) -> str:
    return f"Forgotten: '{said.phrase}' means nothing to me now."


@render.register
def _(said: m.ForgetUnknown) -> str:
    yours = (
        "Your words are " + quoted(said.taught) + "."
        if said.taught
        else "You haven't taught me any words."
    )
    return f"You haven't taught me '{said.phrase}'. {yours}"


@render.register
def _(said: m.TeachRefused) -> str:
    if said.reason == "teach_builtin":
        found = [w for w in said.words if w]
        word = f"'{found[0]}'" if found else "a word of it"
        example = COMMAND_WORD_EXAMPLES.get(found[0]) if found else None
        used = f" (as in '{example}')" if example else ""
        return (
            f"I can't learn '{said.phrase}': {word} is already one of my command words"
            f"{used}, and teaching it would change what those commands mean. "
            "Pick a word I don't know yet, like 'scoot'."
        )
    return TEACH_REFUSALS.get(
        str(said.reason), f"I can't learn that: '{said.meaning}' is not a command I know."
    )


@render.register
def _(said: m.DidYouSay) -> str:
    return f"Did you say '{said.phrase}'? (yes/no)"


@render.register
def _(said: m.DataDamaged) -> str:
    return (
        f"Your {said.what} file {said.path} could not be read, so I kept it as {said.backup} "
        "and start from the shared tables this time. Nothing else is lost."
    )


@render.register
def _(said: m.NotKept) -> str:
    return (
        f"I can't keep what I learn of your habits ({said.why}). The session goes on, but this "
        "time it will be forgotten."
    )


@render.register
def _(said: m.Grasped) -> str:
    return f"Grasped the {said.object}! Well done."


def _times(n: int) -> str:
    """How often, in words.

    >>> _times(1), _times(2), _times(4)
    ('before', 'twice before', '4 times before')
    """
    return {1: "before", 2: "twice before"}.get(n, f"{n} times before")


def quoted(texts: Iterable[str]) -> str:
    """Texts as a list the user reads: each in quotes, comma-separated.

    >>> quoted(["move forward", "move down"])
    "'move forward', 'move down'"
    """
    return ", ".join(f"'{t}'" for t in texts)
