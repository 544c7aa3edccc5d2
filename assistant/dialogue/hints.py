"""The Arm panel's words: one sentence for each piece of grasp guidance (``robot.guidance``).

The guidance computes codes and numbers from the arm and the objects (``Hint``); this module, with
``prompts``, is where they become the words a person reads, so wording stays out of the robot.
"""

from __future__ import annotations

from typing import Any

from assistant.dialogue.prompts import PRIMITIVE_NAMES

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
