"""The parser's contract: the threshold on both sides, nothing raises, no guess is a motion."""

from __future__ import annotations

import doctest

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from assistant.language import cli, grammar, lexer, normalize, parser, phrasebook
from assistant.language.grammar import Grammar
from assistant.language.lexer import TOKEN_MIN_SIMILARITY, similarity
from assistant.language.parser import (
    ACCEPT_THRESHOLD,
    MAX_TEXT_CHARS,
    CommandParser,
)
from assistant.language.types import ParseResult, Rejection

_SETTINGS = settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


# --- the acceptance threshold -------------------------------------------------------------


def test_threshold_default_and_attribute(parser: CommandParser) -> None:
    assert parser.threshold == ACCEPT_THRESHOLD == 0.75
    assert TOKEN_MIN_SIMILARITY == 0.75


@pytest.mark.parametrize(
    ("text", "confidence"),
    [
        # "move" 4 + "left" 4 known; an unknown word weighs three times its length
        ("move xy left", 8 / (8 + 2 * 3)),  # 0.571
        ("town", 0.75),  # one substitution in four letters: exactly the threshold
        ("move town", (4 + 3) / 8),  # 0.875
        ("mvoe left", (3.5 + 4) / 8),  # a swap costs half an edit: 0.9375
    ],
)
def test_confidence_is_what_the_docstring_says(text: str, confidence: float) -> None:
    loose = CommandParser(threshold=0.0)
    assert loose.parse(text).confidence == pytest.approx(confidence)


def test_threshold_both_sides(grammar: Grammar) -> None:
    """Just at the threshold is accepted; just below it is refused as low_confidence."""
    at = CommandParser(grammar).parse("town")
    assert at.kind == "command" and at.confidence == pytest.approx(ACCEPT_THRESHOLD)
    below = CommandParser(grammar, threshold=0.751).parse("town")
    assert below.kind == "rejected" and below.reason == "low_confidence"
    assert below.suggestions[0] == "move down"  # the guess is offered, not executed
    # an unknown word pulls a motion below the threshold; a looser parser would take it
    strict = CommandParser(grammar).parse("please move xyzzy left")
    assert strict.kind == "rejected" and strict.reason == "low_confidence"
    loose = CommandParser(grammar, threshold=0.3).parse("please move xyzzy left")
    assert loose.kind == "command" and loose.commands[0].primitive == "L"


def test_similarity_examples() -> None:
    assert similarity("move", "move") == 1.0
    assert similarity("mvoe", "move") == 0.875
    assert similarity("town", "down") == 0.75
    assert similarity("lights", "right") < TOKEN_MIN_SIMILARITY


def test_literal_words_are_not_corrected(parser: CommandParser) -> None:
    assert parser.parse("rotate the light").kind == "rejected"
    assert parser.parse("turn night").kind == "rejected"


def test_numbers_are_never_guessed(parser: CommandParser) -> None:
    assert parser.parse("move left thre centimetres").kind == "rejected"
    assert parser.parse("give me a little left").kind == "rejected"


# --- properties ---------------------------------------------------------------------------


def _check(result: ParseResult, threshold: float) -> None:
    assert result.kind in {"command", "meta", "rejected"}
    assert result.reason != "internal_error"
    assert len(result.suggestions) <= 3
    if result.kind == "command":
        assert result.commands and result.meta is None and result.reason is None
        assert result.confidence >= threshold
    elif result.kind == "meta":
        assert result.meta is not None and not result.commands
    else:
        assert not result.commands and result.meta is None
        assert isinstance(result.reason, Rejection)
    result.to_dict()  # always serializable


@_SETTINGS
@given(st.text(max_size=300))
def test_no_text_raises(parser: CommandParser, text: str) -> None:
    _check(parser.parse(text), parser.threshold)


@_SETTINGS
@given(st.binary(max_size=300))
def test_no_bytes_raise(parser: CommandParser, data: bytes) -> None:
    _check(parser.parse(data), parser.threshold)


def _word_soup(g: Grammar) -> st.SearchStrategy[str]:
    known = sorted(g.vocabulary())
    junk = ["xyzzy", "sandwich", "3", "45", "2.5", "cm", ",", "!", "lft", "mvoe", "dwn", "the"]
    return st.lists(st.sampled_from(known + junk), max_size=12).map(" ".join)


@settings(max_examples=300, deadline=None)
@given(data=st.data(), threshold=st.floats(0.3, 1.0))
def test_nothing_below_the_threshold_is_a_motion(data: st.DataObject, threshold: float) -> None:
    p = _PARSERS.setdefault(round(threshold, 2), CommandParser(_GRAMMAR, threshold=threshold))
    text = data.draw(_word_soup(_GRAMMAR))
    result = p.parse(text)
    _check(result, p.threshold)


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_stop_anywhere_stops(data: st.DataObject) -> None:
    phrase = data.draw(st.sampled_from(_GRAMMAR.phrases()))
    said = phrase.split()
    at = data.draw(st.integers(0, len(said)))
    text = " ".join([*said[:at], "stop", *said[at:]])
    result = _PARSER.parse(text)
    assert result.meta is not None and result.meta.name == "stop", text


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_no_motion_phrase_is_heard_as_stop(data: st.DataObject) -> None:
    code = data.draw(st.sampled_from(sorted(_GRAMMAR.primitives)))
    phrase = data.draw(st.sampled_from(_GRAMMAR.utterances(code)))
    result = _PARSER.parse(phrase)
    assert result.kind == "command" and result.commands[0].primitive == code


_GRAMMAR = grammar.load_grammar()
_PARSER = CommandParser(_GRAMMAR)
_PARSERS: dict[float, CommandParser] = {}


# --- inputs that are not commands ---------------------------------------------------------


def test_long_input_refused_before_work(parser: CommandParser) -> None:
    result = parser.parse("move left " * 1000)
    assert result.reason == "too_long" and len(result.text) <= MAX_TEXT_CHARS + 1


def test_invalid_utf8_is_replaced(parser: CommandParser) -> None:
    result = parser.parse(b"\xff\xfemove \xc3(left")
    assert "\ufffd" in result.text
    assert parser.parse(b"\xff\xfe\xfd").reason == "empty"
    assert parser.parse(b"move left").commands[0].primitive == "L"


def test_non_ascii_digits(parser: CommandParser) -> None:
    """Regression (found by hypothesis): a Brahmi digit is \\d but not a float."""
    assert parser.parse("\U00011052").kind == "rejected"
    assert parser.parse("\U00011052").reason != "internal_error"
    assert parser.parse("move down \uff13 cm").commands[0].distance_m == 0.03  # fullwidth 3


def test_rejections_offer_three_suggestions(parser: CommandParser) -> None:
    result = parser.parse("rotate a little")
    assert result.reason == "no_direction"
    assert result.suggestions == (
        "rotate left a little",
        "rotate right a little",
        "tilt up a little",
    )
    assert len(parser.parse("make me a sandwich").suggestions) == 3
    assert parser.parse("drop it").suggestions[:2] == ("open the gripper", "move down")


def test_to_dict_has_the_cli_keys(parser: CommandParser) -> None:
    d = parser.parse("move down 3 cm").to_dict()
    assert {"text", "kind", "commands", "meta", "confidence", "suggestions"} <= set(d)
    assert d["commands"] == [
        {
            "primitive": "D",
            "magnitude": "explicit",
            "factor": None,
            "distance_m": 0.03,
            "angle_deg": None,
        }
    ]
    assert ParseResult.from_dict(d) == parser.parse("move down 3 cm")


def test_teach_frame(parser: CommandParser) -> None:
    result = parser.parse("When I say scoot, I mean move left.")
    assert result.kind == "meta" and result.meta is not None
    assert result.meta.name == "teach"
    assert result.meta.argument == {"phrase": "scoot", "meaning": "move left"}
    assert parser.parse("when i say scoot i mean banana").reason == "teach_meaning_unknown"
    assert parser.parse("say what you mean").reason == "bad_teach"


@pytest.mark.parametrize(
    "text", ["forget scoot", "Forget the word scoot.", "forget what scoot means", "unlearn scoot"]
)
def test_forget_frame(parser: CommandParser, text: str) -> None:
    result = parser.parse(text)
    assert result.kind == "meta" and result.meta is not None
    assert (result.meta.name, result.meta.argument) == ("forget", {"phrase": "scoot"})


def test_forget_it_is_never_mind_not_a_phrase_to_forget(parser: CommandParser) -> None:
    assert parser.parse("forget it").kind == "rejected"


def test_doctests() -> None:
    for module in (normalize, grammar, lexer, parser, phrasebook, cli):
        failed, _ = doctest.testmod(module)
        assert failed == 0, module.__name__
