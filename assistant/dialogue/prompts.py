"""Every word the assistant says to its user, keyed by message or reason code (STYLE.md, 16).

Library code returns codes (``ActionResult.reason``, ``ParseResult.reason``); only this module
turns them into sentences, so the wording can be changed, translated or spoken in one place.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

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


def _the(p: dict[str, Any]) -> str:
    """The object a message is about: "the spoon" (or "the object" when unnamed)."""
    return f"the {p.get('object') or 'object'}"


def _place(p: dict[str, Any]) -> str:
    """Where an autonomous move ends, said of the object: around it, or just above it."""
    return "down around" if p.get("around") else "to just above"


def render(key: str, params: dict[str, Any] | None = None) -> str:
    """The sentence for a message key and its parameters.

    >>> render("refused", {"reason": "out_of_reach"})
    "I can't reach that: it is beyond the arm's reach."
    >>> render("rejected", {"reason": "no_match", "suggestions": ["move left"]})
    "I didn't understand that. Did you mean: 'move left'?"
    """
    p = params or {}
    if key == "rejected" and p.get("reason") == "unknown_object":
        return (
            f"There is no {p.get('subject') or 'such thing'} here: I can grasp the objects on the "
            "table (comb, spoon, tweezers, key, clip). To close the gripper, say 'close the "
            "gripper'."
        )
    if key == "rejected":
        text = REJECTIONS.get(str(p.get("reason")), REJECTIONS["no_match"])
        suggestions = [s for s in p.get("suggestions") or [] if s]
        if suggestions:
            text += " Did you mean: " + quoted(suggestions[:3]) + "?"
        return text
    if key == "refused":
        text = CAUSES.get(str(p.get("cause"))) or REFUSALS.get(
            str(p.get("reason")), "I can't do that."
        )
        if p.get("autonomous"):
            return "I won't move on my own after all: " + text[0].lower() + text[1:]
        more = room(p.get("primitive"), p.get("cause"), p.get("possible"))
        return text if more is None else f"{text} {more}"
    if key == "halted":
        return "Stopped. The arm holds where it is."
    if key == "moved":
        how = "you grasped it" if p.get("habit") else "it is usually grasped"
        if p.get("autonomous") and p.get("action") == "rotate":
            return f"I turned the gripper the way {how}."
        if p.get("autonomous") and p.get("around"):
            return (
                f"I moved down around {_the(p)}, the fingers either side of it, turned the way "
                f"{how}. Line them up if need be, then 'close the gripper'."
            )
        if p.get("autonomous"):
            return (
                f"I moved above {_the(p)}, pointing down. Line the fingers up, then "
                "'move down' and 'close the gripper'."
            )
        if p.get("primitive"):
            done = f"Done: {PRIMITIVE_NAMES.get(p['primitive'], p['primitive'])}."
            grasp = p.get("grasp")
            if isinstance(grasp, dict):
                return f"{done} {grasp_news(grasp, str(p.get('object') or 'object'))}"
            return done
        return "Done."
    if key == "prediction":
        name = PRIMITIVE_NAMES.get(str(p.get("command")), str(p.get("command")))
        seen = int(p.get("seen") or 0)
        times = "" if not seen else ", seen once" if seen == 1 else f", seen {seen} times"
        return (
            f"I think you'll say '{name}' next "
            f"({float(p.get('probability', 0)) * 100:.0f}%{times})."
        )
    if key == "undoing":
        if p.get("autonomous"):
            return "Undoing my own move: back to where you had the gripper."
        if p.get("primitive"):
            return f"Undoing '{PRIMITIVE_NAMES.get(p['primitive'], p['primitive'])}'."
        return "Undoing the last move."
    if key == "announce_autonomous" and p.get("habit_grasps"):
        return (
            f"Heads up: you grasped the {p.get('object', 'object')} this way "
            f"{_times(int(p['habit_grasps']))}, so I'm taking the gripper there. Say 'stop'."
        )
    if key == "announce_autonomous":
        # The object, not coordinates: the sentence is read during the move, or spoken.
        turn = ", turning the gripper as it is usually grasped" if p.get("turns") else ""
        return f"Heads up: I'm moving on my own {_place(p)} {_the(p)}{turn}. Say 'stop'."
    if key == "orientation_predicted" and p.get("habit") and p.get("source") == "own":
        return (
            f"You grasped the {p.get('object', 'object')} {_times(int(p.get('grasps', 1)))}: "
            "after your first command I'll take the gripper there, turned as you had it."
        )
    if key == "orientation_predicted":
        whose = "you" if p.get("source") == "own" else "people"
        n = p.get("grasps", 0)
        return (
            f"When I move on my own, I'll turn the gripper the way {whose} grasped the "
            f"{p.get('object', 'object')} before ({n} grasp{'s' if n != 1 else ''})."
        )
    if key == "offer_autonomous" and p.get("habit_grasps"):
        return (
            f"You grasped the {p.get('object', 'object')} this way "
            f"{_times(int(p['habit_grasps']))}: shall I take the gripper there? (yes/no)"
        )
    if key == "offer_autonomous":
        return f"You seem to be approaching {_the(p)}. Shall I move {_place(p)} it? (yes/no)"
    if key == "taught":
        return f"Got it: '{p.get('phrase')}' means '{p.get('meaning')}'."
    if key == "forgot":
        return f"Forgotten: '{p.get('phrase')}' means nothing to me now."
    if key == "forget_unknown":
        taught = list(p.get("taught") or [])
        yours = (
            "Your words are " + quoted(taught) + "."
            if taught
            else "You haven't taught me any words."
        )
        return f"You haven't taught me '{p.get('phrase')}'. {yours}"
    if key == "teach_refused" and p.get("reason") == "teach_builtin":
        found = [w for w in p.get("words") or [] if w]
        word = f"'{found[0]}'" if found else "a word of it"
        example = COMMAND_WORD_EXAMPLES.get(found[0]) if found else None
        used = f" (as in '{example}')" if example else ""
        return (
            f"I can't learn '{p.get('phrase')}': {word} is already one of my command words"
            f"{used}, and teaching it would change what those commands mean. "
            "Pick a word I don't know yet, like 'scoot'."
        )
    if key == "teach_refused":
        return TEACH_REFUSALS.get(
            str(p.get("reason")),
            f"I can't learn that: '{p.get('meaning')}' is not a command I know.",
        )
    if key == "did_you_say":
        return f"Did you say '{p.get('phrase')}'? (yes/no)"
    if key == "data_damaged":
        return (
            f"Your {p.get('what', 'saved data')} file {p.get('path')} could not be read, so I "
            f"kept it as {p.get('backup')} and start from the shared tables this time. "
            "Nothing else is lost."
        )
    if key == "not_kept":
        return (
            f"I can't keep what I learn of your habits ({p.get('why')}). The session goes on, "
            "but this time it will be forgotten."
        )
    if key == "grasped":
        return f"Grasped the {p.get('object', 'object')}! Well done."
    fixed = {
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
    return fixed.get(key, key)


GUIDANCE_MAGNITUDES: dict[str, str] = {
    "very_small": "a little",
    "default": "",
    "more": "more",
    "a_lot": "a lot",
}
"""How a suggested command says its magnitude."""


def _length(cm: float) -> str:
    """A short length as a person reads it: millimetres under a centimetre."""
    return f"{cm * 10:.0f} mm" if cm < 1 else f"{cm:.1f} cm"


def _say_move(primitive: str, p: dict[str, Any]) -> str:
    """The translation to say, with the magnitude whose step does not overshoot, and its size."""
    phrase = f"{PRIMITIVE_NAMES[primitive]} {GUIDANCE_MAGNITUDES.get(str(p.get('magnitude')), '')}"
    return f"say '{phrase.strip()}' ({_length(float(p['step_cm']))})"


def _say_turn(command: str, p: dict[str, Any]) -> str:
    words = GUIDANCE_MAGNITUDES.get(str(p.get("magnitude")), "")
    phrase = f"{command} {words}".strip()
    return f"Say '{phrase}' ({float(p.get('turn', 0)):.0f}°)"


def _blocked_turn(turning: str, p: dict[str, Any]) -> str:
    """What to do first when the wrist cannot make even the smallest turn from here."""
    if p.get("blocked") == "table_collision":
        return f"Say 'move up' first: {turning} here would put the fingers in the table"
    if p.get("blocked") == "object":
        into = p.get("into", p.get("object"))
        return f"Say 'move up' first: {turning} here would push the fingers into the {into}"
    return f"The wrist cannot go on {turning} from here"  # no apostrophe: quotes are phrases


def render_guidance(key: str, params: dict[str, Any] | None = None) -> str:
    """The sentence for one piece of grasp guidance (``assistant.tui.guidance.Hint``).

    >>> render_guidance("roll", {"object": "spoon", "direction": "right", "degrees": 50.0,
    ...                          "along": True, "magnitude": "more", "turn": 54.0})
    "Say 'rotate right more' (54°): the jaws would close along the spoon (50° off)."

    >>> render_guidance("above", {"object": "spoon", "height_cm": 0.93, "landing": None,
    ...                           "magnitude": "more", "step_cm": 0.72})
    "Fingers 9 mm above the spoon: say 'move down more' (7 mm)."
    >>> render_guidance("above", {"object": "spoon", "height_cm": 1.23, "landing": None})
    'Fingers 1.2 cm above the spoon: move down.'
    >>> beside = {"object": "spoon", "ahead_cm": -5.0, "left_cm": 17.0, "move": "L",
    ...           "magnitude": "a_lot", "step_cm": 15.3}
    >>> render_guidance("beside", beside).split(": ")[1]
    "say 'move left a lot' (15.3 cm)."
    """
    p = params or {}
    obj = p.get("object", "object")
    if key == "holding":
        return f"Holding the {obj}."
    if key == "gripping":
        return f"Both fingers are on the {obj}: move up to lift it."
    if key == "missed":
        why = {
            "beside": "the jaws closed beside it",
            "above": "the jaws closed above it",
            "pad_on": "a finger was on top of it",
            "around": "it slipped out between the pads",
        }.get(str(p.get("cause")), "nothing was between the pads")
        return f"Missed: {why}."
    if key == "reopen":
        return "Open the gripper to try again."
    if key == "partly_closed":
        return (
            f"The gripper is partly closed ({float(p.get('opening_cm', 0)):.1f} cm), not holding."
        )
    if key == "tilt_down":
        pitch = float(p.get("pitch_deg", 0.0))
        why = f"the gripper points {abs(pitch):.0f}° down, not straight down"
        if p.get("blocked"):
            return f"{_blocked_turn('tilting down', p)}; {why}."
        return f"{_say_turn('tilt down', p)}: {why}."
    if key == "roll_ok":
        return f"Roll OK: the jaws cross the {obj}."
    if key == "roll":
        how = "along" if p.get("along") else "aslant across"
        degrees = float(p.get("degrees", 0.0))
        direction = p.get("direction")
        why = f"the jaws would close {how} the {obj} ({degrees:.0f}° off)"
        if p.get("blocked"):
            return f"{_blocked_turn(f'rotating {direction}', p)}; {why}."
        return f"{_say_turn(f'rotate {direction}', p)}: {why}."
    if key == "beside":
        parts = []
        for value, pos, neg in (
            (float(p.get("ahead_cm", 0)), "ahead", "behind"),
            (float(p.get("left_cm", 0)), "to the left", "to the right"),
        ):
            if abs(value) >= 0.5:
                parts.append(f"{abs(value):.1f} cm {pos if value > 0 else neg}")
        where = f"Fingers beside the {obj}; it is " + ", ".join(parts or ["right here"])
        return f"{where}: {_say_move(str(p['move']), p)}." if p.get("move") else f"{where}."
    if key == "above":
        do = _say_move("D", p) if p.get("step_cm") is not None else "move down"
        text = f"Fingers {_length(float(p.get('height_cm', 0)))} above the {obj}: {do}."
        if p.get("landing"):
            text += f" The {p['landing']} finger would land on it."
        return text
    if key == "table_tilt":
        say = _say_turn("tilt down", p)
        return (
            f"The table stops the fingers {_length(float(p.get('height_cm', 0)))} short of "
            f"pinching the {obj}: {say[0].lower()}{say[1:]} to point straight down."
        )
    if key == "table_close":
        return (
            f"The fingers are as low as the table lets them, "
            f"{_length(float(p.get('height_cm', 0)))} short of pinching the {obj}: "
            "close the gripper."
        )
    if key == "pad_on":
        return f"The {p.get('side')} finger is on the {obj}: move up and across."
    if key == "around":
        return f"The fingers are around the {obj}: close the gripper."
    return key


APP_LINES: dict[str, str] = {
    "starting": "Starting the simulator and the learner...",
    "welcome": "Grasp the {object}. {how} a command ('move down a little'), 'help', or 'quit'. "
    "Esc stops the arm.",
    "logging": "Logging this session to {path}",
    "after_move": "(after this move)",
    "once_ready": "(once I'm ready)",
    "dropped": "Not done, because of the stop: {inputs}.",
    "failed": "Something went wrong handling that: {error}",
    "no_speech": "No speech input: {error}",
    "nothing_heard": "No speech was heard in the audio.",
    "no_microphone": "No microphone was found, so I am not listening: type your commands. "
    "('grasp-assistant devices' lists microphones; --speech FILE plays a recording in.)",
    "no_voice_out": "Spoken replies are off: --voice-out needs espeak-ng and a sound output "
    "(none was found); they are only shown.",
    "muted": "Spoken replies muted.",
    "unmuted": "Spoken replies on.",
    "ignored_own_voice": "ignored: I was speaking",
    "voice_out_plain": "--voice-out is for the full-screen app: the line mode leaves speaking "
    "to your screen reader.",
    "narrow": "The window is {cols} columns wide: the scene is drawn from {need}. The Arm panel "
    "still says where the fingers are.",
}
"""The full-screen app's own sentences (``assistant/tui/app.py``), beside the dialogue's."""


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


def render_app(key: str, **params: Any) -> str:
    """One of the app's sentences.

    >>> render_app("welcome", object="spoon", how="Type").split(". ")[0]
    'Grasp the spoon'
    """
    return APP_LINES[key].format(**params)
