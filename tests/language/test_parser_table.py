"""Table-driven parser test: what people say, typos and mis-recognitions, and what must be refused.

Expected values, compactly: ``"D"`` one command at the default magnitude; ``"D.vs"``, ``"D.more"``,
``"D.lot"`` with a magnitude; ``"D=2cm"``/``"RL=45deg"`` explicit; space-separated for a
compound; ``"!stop"`` a meta command; ``"x"`` any rejection, ``"x:reason"`` a given one.
"""

from __future__ import annotations

import pytest

from assistant.language.parser import CommandParser
from assistant.language.types import Magnitude, ParseResult

_MAGS = {"vs": Magnitude.VERY_SMALL, "more": Magnitude.MORE, "lot": Magnitude.A_LOT}

TABLE: list[tuple[str, str]] = [
    # --- the twelve primitives in people's words -------------------------------------------
    ("move left", "L"),
    ("go left", "L"),
    ("left", "L"),
    ("move to the left", "L"),
    ("shift it left", "L"),
    ("slide left", "L"),
    ("move right", "R"),
    ("go to the right", "R"),
    ("right", "R"),
    ("nudge it right", "R"),
    ("move forward", "F"),
    ("go forwards", "F"),
    ("away from me", "F"),
    ("further out", "F"),
    ("push it forward", "F"),
    ("move ahead", "F"),
    ("move back", "B"),
    ("towards me", "B"),
    ("bring it closer to me", "B"),
    ("pull it back", "B"),
    ("come back", "B"),
    ("go backwards", "B"),
    ("move up", "U"),
    ("go higher", "U"),
    ("raise it", "U"),
    ("lift it up", "U"),
    ("raise the arm", "U"),
    ("up", "U"),
    ("move down", "D"),
    ("go lower", "D"),
    ("drop down", "D"),
    ("bring it down", "D"),
    ("lower the arm", "D"),
    ("lower it", "D"),
    ("down", "D"),
    ("rotate left", "RL"),
    ("turn left", "RL"),
    ("twist left", "RL"),
    ("roll left", "RL"),
    ("rotate counterclockwise", "RL"),
    ("twist it anticlockwise", "RL"),
    ("rotate right", "RR"),
    ("turn right", "RR"),
    ("twist right", "RR"),
    ("spin right", "RR"),
    ("turn clockwise", "RR"),
    ("tilt up", "TU"),
    ("tilt it up", "TU"),
    ("point up", "TU"),
    ("look up", "TU"),
    ("tilt back", "TU"),
    ("tilt down", "TD"),
    ("point down", "TD"),
    ("look down", "TD"),
    ("tilt it lower", "TD"),
    ("tilt forward", "TD"),
    ("open", "O"),
    ("open the gripper", "O"),
    ("let go", "O"),
    ("let it go", "O"),
    ("release", "O"),
    ("release it", "O"),
    ("open up", "O"),
    ("close", "C"),
    ("close the gripper", "C"),
    ("grab it", "C"),
    ("grip", "C"),
    ("pinch", "C"),
    ("grasp it", "C"),
    ("take hold of it", "C"),
    ("squeeze", "C"),
    # --- magnitudes ----------------------------------------------------------------------
    ("move down a little", "D.vs"),
    ("move down a bit", "D.vs"),
    ("move down slightly", "D.vs"),
    ("move down a tiny bit", "D.vs"),
    ("move down very little", "D.vs"),
    ("move down a bit more", "D.more"),
    ("move down a little more", "D.more"),
    ("move down more", "D.more"),
    ("move down further", "D.more"),
    ("move down a lot", "D.lot"),
    ("move down a lot more", "D.lot"),
    ("move down much more", "D.lot"),
    ("move forward a lot", "F.lot"),
    ("move far left", "L.lot"),
    ("go all the way up", "U.lot"),
    ("a little down", "D.vs"),
    ("a bit to the left", "L.vs"),
    ("move slightly left", "L.vs"),
    ("rotate left a little", "RL.vs"),
    ("turn right a lot", "RR.lot"),
    ("tilt up a bit more", "TU.more"),
    ("open a little", "O.vs"),
    ("close it a bit more", "C.more"),
    ("move down little", "D.vs"),
    ("move down lot", "D.lot"),
    ("move down bit more", "D.more"),
    # --- fillers and politeness ----------------------------------------------------------
    ("um, could you please move left", "L"),
    ("uh move the arm down a bit please", "D.vs"),
    ("can you just go up a little", "U.vs"),
    ("please, rotate the wrist left", "RL"),
    ("okay now move left", "L"),
    ("no, move left", "L"),
    ("move left again", "L"),
    ("Move LEFT!", "L"),
    ("  move\tdown  ", "D"),
    # --- typos and mis-recognitions -----------------------------------------------------
    ("mvoe dwn a littel", "D.vs"),
    ("move town", "D"),
    ("mvoe left", "L"),
    ("move lfet", "L"),
    ("move rigth", "R"),
    ("move write", "R"),
    ("go foward", "F"),
    ("move forwrad a bit", "F.vs"),
    ("move donw", "D"),
    ("move dawn", "D"),
    ("rotat left", "RL"),
    ("tlit up", "TU"),
    ("opne the gripper", "O"),
    ("colse the gripper", "C"),
    ("close the clothes", "C"),
    ("move down a littel bit more", "D.more"),
    ("stpo", "!stop"),
    ("stopp", "!stop"),
    ("releese", "O"),
    ("grabb it", "C"),
    # --- compounds -----------------------------------------------------------------------
    ("move down and left a little", "D.vs L.vs"),
    ("move down a lot and left", "D.lot L"),
    ("move left, then down a lot", "L D.lot"),
    ("down left", "D L"),
    ("rotate left and down", "RL TD"),
    ("tilt up and move left", "TU L"),
    ("turn left then forward", "RL F"),
    ("open the gripper and move up", "O U"),
    ("move down and then close", "D C"),
    ("move a little left a lot down", "L.vs D.lot"),
    # --- explicit amounts ----------------------------------------------------------------
    ("move down two centimetres", "D=2cm"),
    ("move down 3 cm", "D=3cm"),
    ("move down 3cm", "D=3cm"),
    ("go left 20 mm", "L=2cm"),
    ("move up an inch", "U=2.54cm"),
    ("half a centimetre left", "L=0.5cm"),
    ("two and a half centimetres down", "D=2.5cm"),
    ("move forward 2.5 cm", "F=2.5cm"),
    ("move down 10 in", "D=25.4cm"),
    ("rotate left 45 degrees", "RL=45deg"),
    ("rotate left forty five degrees", "RL=45deg"),
    ("turn right 90°", "RR=90deg"),
    ("rotate right one hundred eighty degrees", "RR=180deg"),
    ("tilt down ten degrees", "TD=10deg"),
    ("move up 50 cm", "U=50cm"),
    # --- meta commands -------------------------------------------------------------------
    ("stop", "!stop"),
    ("STOP!", "!stop"),
    ("halt", "!stop"),
    ("freeze", "!stop"),
    ("wait", "!stop"),
    ("hold on", "!stop"),
    ("hold!", "!stop"),  # Whisper writes a "halt" as "hold"; "take hold of it" still grasps
    ("stop moving left", "!stop"),
    ("move left stop", "!stop"),
    ("don't move", "!stop"),
    ("stop the sandwich", "!stop"),
    ("undo", "!undo"),
    ("undo that", "!undo"),
    ("scratch that", "!undo"),
    ("yes", "!yes"),
    ("yeah", "!yes"),
    ("okay", "!yes"),
    ("go ahead", "!yes"),
    ("sure", "!yes"),
    ("no", "!no"),
    ("nope", "!no"),
    ("don't", "!no"),
    ("cancel", "!no"),
    ("repeat", "!repeat"),
    ("again", "!repeat"),
    ("do that again", "!repeat"),
    ("one more time", "!repeat"),
    ("help", "!help"),
    ("what can i say", "!help"),
    ("quit", "!quit"),
    ("exit", "!quit"),
    ("goodbye", "!quit"),
    # --- refusals ------------------------------------------------------------------------
    ("", "x:empty"),
    ("   ", "x:empty"),
    ("!!!!", "x:empty"),
    ("make me a sandwich", "x:no_match"),
    ("what time is it", "x:no_match"),
    ("turn on the light", "x:no_match"),
    ("tell me a joke", "x"),
    ("open the door", "x"),
    ("i left my keys at home", "x"),
    ("the quick brown fox", "x"),
    ("asdf", "x"),
    ("go", "x:no_direction"),
    ("move", "x:no_direction"),
    ("rotate a little", "x:no_direction"),
    ("a little", "x:no_direction"),
    ("more", "x:no_direction"),
    ("3 cm", "x:no_direction"),
    ("move the sandwich left", "x:low_confidence"),
    ("please move xyzzy left", "x:low_confidence"),
    ("pont down a tiny bit", "TD.vs"),
    ("don't move left", "!stop"),
    ("don't go left", "x:negated"),
    ("do not go down", "x:negated"),
    ("never close the gripper", "x:negated"),
    ("undo and move left", "x:mixed"),
    ("move left and quit", "x:mixed"),
    ("drop it", "x:ambiguous"),
    ("pick it up", "x:ambiguous"),
    ("closer", "x:ambiguous"),
    ("back up", "x:ambiguous"),
    ("turn around", "x:ambiguous"),
    ("yes no", "x:ambiguous"),
    ("rotate it move right", "x:ambiguous"),
    ("rotate forward", "x:bad_combination"),
    ("move down two", "x:no_unit"),
    ("move left for centimetres", "x:no_unit"),
    ("move left 45 degrees", "x:unit_mismatch"),
    ("rotate left 3 cm", "x:unit_mismatch"),
    ("open 2 cm", "x:unit_mismatch"),
    ("move down 60 cm", "x:out_of_range"),
    ("move down 1 m", "x:out_of_range"),
    ("rotate left 200 degrees", "x:out_of_range"),
    ("move down 0 cm", "x:zero_amount"),
    ("left right left right left right", "x:too_many"),
    ("move left " * 120, "x:too_long"),
    ("when i say scoot i mean make me a sandwich", "x:teach_meaning_unknown"),
]


def _expected(spec: str) -> tuple[str, object]:
    if spec.startswith("!"):
        return "meta", spec[1:]
    if spec.startswith("x"):
        return "rejected", spec.partition(":")[2] or None
    commands = []
    for part in spec.split():
        if "=" in part:
            code, amount = part.split("=")
            if amount.endswith("cm"):
                commands.append((code, "explicit", round(float(amount[:-2]) / 100, 6), None))
            else:
                commands.append((code, "explicit", None, float(amount[:-3])))
        else:
            code, _, mag = part.partition(".")
            commands.append((code, (_MAGS[mag] if mag else Magnitude.DEFAULT).value, None, None))
    return "command", commands


def _observed(result: ParseResult) -> tuple[str, object]:
    if result.kind == "meta":
        assert result.meta is not None
        return "meta", result.meta.name
    if result.kind == "rejected":
        return "rejected", result.reason
    return "command", [
        (
            c.primitive,
            c.magnitude.value,
            None if c.distance_m is None else round(c.distance_m, 6),
            c.angle_deg,
        )
        for c in result.commands
    ]


def test_table_is_big_enough() -> None:
    assert len(TABLE) >= 150
    assert len({text for text, _ in TABLE}) == len(TABLE), "duplicate rows"


@pytest.mark.parametrize(("text", "spec"), TABLE, ids=[t[:40] or "<empty>" for t, _ in TABLE])
def test_parse(parser: CommandParser, text: str, spec: str) -> None:
    result = parser.parse(text)
    kind, expected = _expected(spec)
    got_kind, got = _observed(result)
    assert got_kind == kind, f"{text!r}: {result}"
    if kind == "rejected":
        assert result.commands == () and result.meta is None
        if expected is not None:
            assert got == expected, f"{text!r}: {result}"
    else:
        assert got == expected, f"{text!r}: {result}"
        assert result.confidence >= parser.threshold
