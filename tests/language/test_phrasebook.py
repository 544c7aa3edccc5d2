"""Taught phrases: checked before they are kept, kept per user, matched before the grammar."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from assistant.errors import ConfigError
from assistant.language.grammar import Grammar
from assistant.language.parser import CommandParser
from assistant.language.phrasebook import TEACH_REFUSALS, PhraseBook
from assistant.paths import user_slug


@pytest.fixture
def book(tmp_path: Path) -> PhraseBook:
    return PhraseBook.load("Ada Lovelace", tmp_path)


@pytest.fixture
def taught(grammar: Grammar, book: PhraseBook) -> CommandParser:
    return CommandParser(grammar, phrasebook=book)


def test_teach_persists_across_restarts(tmp_path: Path, grammar: Grammar) -> None:
    book = PhraseBook.load("Ada Lovelace", tmp_path)
    p = CommandParser(grammar, phrasebook=book)
    assert p.parse("scoot").kind == "rejected"
    outcome = book.teach("scoot", "move left", p)
    assert outcome.kind == "meta" and outcome.meta is not None
    assert outcome.meta.argument == {"phrase": "scoot", "meaning": "move left"}
    path = tmp_path / "ada-lovelace" / "phrases.json"
    assert json.loads(path.read_text())["phrases"] == {"scoot": "move left"}
    assert [f.name for f in path.parent.iterdir()] == ["phrases.json"]  # no temporary left

    again = PhraseBook.load("Ada Lovelace", tmp_path)  # a new process, say
    assert again.phrases() == {"scoot": "move left"}
    fresh = CommandParser(grammar, phrasebook=again)
    assert [c.primitive for c in fresh.parse("scoot").commands] == ["L"]
    assert PhraseBook.load("someone else", tmp_path).phrases() == {}


def test_taught_phrase_composes_with_the_grammar(book: PhraseBook, taught: CommandParser) -> None:
    book.teach("scoot", "move left", taught)
    result = taught.parse("scoot a little")
    assert [(c.primitive, c.magnitude.value) for c in result.commands] == [("L", "very_small")]
    both = taught.parse("scoot and go down")
    assert [c.primitive for c in both.commands] == ["L", "D"]
    assert [c.primitive for c in taught.parse("um scoot please").commands] == ["L"]
    assert [c.primitive for c in taught.parse("scoto").commands] == ["L"]  # fuzzy


def test_multiword_phrase_and_meta_meaning(book: PhraseBook, taught: CommandParser) -> None:
    assert book.teach("scoot over", "move right a bit", taught).accepted
    assert book.teach("brilliant", "yes", taught).accepted
    result = taught.parse("scoot ovr")  # whole-utterance fuzzy match
    assert [(c.primitive, c.magnitude.value) for c in result.commands] == [("R", "very_small")]
    meta = taught.parse("brilliant")
    assert meta.meta is not None and meta.meta.name == "yes"


def test_grammar_alone_ignores_taught(book: PhraseBook, taught: CommandParser) -> None:
    book.teach("scoot", "move left", taught)
    assert taught.parse("scoot", use_phrasebook=False).kind == "rejected"


@pytest.mark.parametrize(
    ("phrase", "meaning", "reason"),
    [
        ("", "move left", "teach_empty"),
        ("one two three four five six seven", "move left", "teach_too_long"),
        ("scoot 3", "move left", "teach_not_words"),
        ("stop", "move left", "teach_reserved"),
        ("stop right there now", "move left", "teach_reserved"),
        ("left", "move right", "teach_known"),
        ("grab it", "open", "teach_known"),
        ("scoot", "make me a sandwich", "teach_meaning_unknown"),
        ("scoot", "", "teach_meaning_unknown"),
    ],
)
def test_refusals(
    book: PhraseBook, taught: CommandParser, phrase: str, meaning: str, reason: str
) -> None:
    outcome = book.teach(phrase, meaning, taught)
    assert outcome.kind == "rejected" and outcome.reason == reason
    assert reason in TEACH_REFUSALS
    assert book.phrases() == {}
    assert not book.path.exists()


def test_forget(book: PhraseBook, taught: CommandParser) -> None:
    book.teach("scoot", "move left", taught)
    assert taught.parse("scoot").accepted
    assert book.forget("Scoot") is True
    assert book.forget("scoot") is False
    assert taught.parse("scoot").kind == "rejected"  # the parser re-reads a changed book
    assert json.loads(book.path.read_text())["phrases"] == {}


def test_corrupt_book_is_reported_not_overwritten(tmp_path: Path) -> None:
    path = tmp_path / "ada" / "phrases.json"
    path.parent.mkdir()
    path.write_text("{not json")
    with pytest.raises(ConfigError, match="cannot read the phrase book"):
        PhraseBook.load("ada", tmp_path)
    path.write_text('{"phrases": ["scoot"]}')
    with pytest.raises(ConfigError, match="not a phrase book"):
        PhraseBook.load("ada", tmp_path)
    assert path.read_text() == '{"phrases": ["scoot"]}'


def test_user_slug() -> None:
    assert user_slug("Ada Lovelace") == "ada-lovelace"
    assert user_slug("../../etc") == "etc"
    assert user_slug("Zoë") == "zoë"  # a letter of any script is a letter
    assert user_slug("a__b  c") == "a-b-c"
    with pytest.raises(ValueError, match="letters or digits"):
        user_slug("!!")
