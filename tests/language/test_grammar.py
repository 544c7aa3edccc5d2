"""The grammar files: what they must hold, the phrase list built from them, and broken files."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from assistant import paths
from assistant.errors import GrammarError
from assistant.language.grammar import MIN_PHRASINGS, Grammar, load_grammar
from assistant.language.parser import CommandParser
from assistant.language.types import MAGNITUDE_FACTORS, META_NAMES, PRIMITIVES, Command, Magnitude

CMUDICT = (
    Path(__file__).resolve().parents[2]
    / ".venv/lib/python3.11/site-packages/pocketsphinx/model/en-us/cmudict-en-us.dict"
)


def test_every_primitive_has_enough_phrasings(grammar: Grammar) -> None:
    assert set(grammar.primitives) == set(PRIMITIVES)
    for code in PRIMITIVES:
        assert len(set(grammar.primitive_phrases(code))) >= MIN_PHRASINGS, code


def test_factors_are_the_papers(grammar: Grammar) -> None:
    for mag, factor in MAGNITUDE_FACTORS.items():
        assert grammar.magnitudes[mag].factor == factor


def test_meta_commands_all_present(grammar: Grammar) -> None:
    assert set(grammar.meta) == set(META_NAMES) - {"teach", "forget"}
    assert grammar.teach_patterns and grammar.forget_patterns


def test_phrases_are_finite_spoken_words_without_duplicates(grammar: Grammar) -> None:
    phrases = grammar.phrases()
    assert 1000 < len(phrases) < 20000
    assert len(phrases) == len(set(phrases))
    for phrase in phrases:
        assert re.fullmatch(r"[a-z']+( [a-z']+)*", phrase), phrase
    assert "move down a little" in phrases
    assert "move a little down" in phrases
    assert "a little down" in phrases
    assert "move down two centimetres" in phrases
    assert "rotate left forty five degrees" in phrases
    assert "stop" in phrases and "when" not in grammar.vocabulary()


def test_refused_phrases_are_amounts_the_parser_refuses_with_the_reason(grammar: Grammar) -> None:
    """Speech listens for them, so that "ten metres" is not heard as "ten millimetres"."""
    from assistant.language.parser import CommandParser

    refused = grammar.refused_phrases()
    assert "go forward ten metres" in refused and "rotate left three hundred degrees" in refused
    assert not set(refused) & set(grammar.phrases())
    parser = CommandParser()
    assert {(parser.parse(p).kind, parser.parse(p).reason) for p in refused} == {
        ("rejected", "out_of_range")
    }


def test_phrases_take_extra_user_phrases(grammar: Grammar) -> None:
    phrases = grammar.phrases(["Scoot Over", "bad 3 digits"])
    assert "scoot over" in phrases
    assert not any("3" in p for p in phrases)
    assert "scoot" in grammar.vocabulary(["scoot over"])


def test_vocabulary_is_in_the_pocketsphinx_dictionary(grammar: Grammar) -> None:
    """The recognizers are constrained to these words; each must have a pronunciation."""
    known = {line.split(maxsplit=1)[0].split("(")[0] for line in CMUDICT.open(encoding="utf-8")}
    missing = sorted(grammar.vocabulary() - known)
    assert missing == []


def test_every_phrase_parses_back_to_what_it_says(grammar: Grammar, parser: CommandParser) -> None:
    """The phrase list and the parser's lexicon are one grammar: every phrase round-trips."""
    for code in PRIMITIVES:
        for mag in Magnitude:
            for text in grammar.utterances(code, mag):
                result = parser.parse(text)
                assert result.kind == "command", (text, result)
                assert [c.primitive for c in result.commands] == [code], (text, result)
                assert result.commands[0].magnitude is mag, (text, result)
                assert result.confidence == 1.0
    for name, said in grammar.meta.items():
        for text in said:
            result = parser.parse(text)
            assert result.meta is not None and result.meta.name == name, (text, result)


def test_accessors(grammar: Grammar) -> None:
    assert grammar.canonical("D") == "move down"
    assert grammar.canonical("D", Magnitude.VERY_SMALL) == "move down a little"
    assert grammar.canonical("RL", "a_lot") == "rotate left a lot"
    assert grammar.magnitude_phrases(Magnitude.DEFAULT) == []
    assert grammar.magnitude_phrases("more")[0] == "more"
    assert "go lower" in grammar.primitive_phrases("D")
    assert "|" not in " ".join(grammar.primitive_phrases("L"))
    assert grammar.meta_phrases("stop")[0] == "stop"
    assert grammar.describe(Command("D", Magnitude.EXPLICIT, None, distance_m=0.02)) == (
        "move down 2 cm"
    )
    with pytest.raises(ValueError, match="explicit"):
        grammar.canonical("D", Magnitude.EXPLICIT)
    with pytest.raises(ValueError, match="'Z'"):
        grammar.primitive_phrases("Z")


# --- broken grammars ----------------------------------------------------------------------


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    target = tmp_path / "grammar"
    shutil.copytree(paths.GRAMMAR_DIR, target)
    return target


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def test_the_copy_loads(folder: Path) -> None:
    assert load_grammar(folder).phrases() == load_grammar().phrases()


def test_wrong_factor_names_file_and_line(folder: Path) -> None:
    _edit(folder / "magnitudes.toml", "factor = 0.6", "factor = 0.5")
    with pytest.raises(GrammarError, match=r"magnitudes\.toml:\d+: magnitude\.more\.factor") as e:
        load_grammar(folder)
    assert e.value.line is not None and e.value.path == folder / "magnitudes.toml"


def test_too_few_phrasings(folder: Path) -> None:
    text = (folder / "primitives.toml").read_text(encoding="utf-8")
    start = text.index("[primitive.C]")
    end = text.index("]", text.index("phrasings", start) + 15)
    text = (
        text[:start]
        + '[primitive.C]\nname = "c"\ncanonical = "close"\nphrasings = ["close"'
        + (text[end:])
    )
    (folder / "primitives.toml").write_text(text, encoding="utf-8")
    with pytest.raises(GrammarError, match=r"primitive\.C has 1 phrasings"):
        load_grammar(folder)


def test_invalid_toml_gives_the_line(folder: Path) -> None:
    _edit(folder / "meta.toml", "[meta.undo]", "[meta.undo")
    with pytest.raises(GrammarError, match="not valid TOML") as e:
        load_grammar(folder)
    assert e.value.path == folder / "meta.toml" and e.value.line is not None


def test_missing_file(folder: Path) -> None:
    (folder / "lexicon.toml").unlink()
    with pytest.raises(GrammarError, match=r"lexicon\.toml: grammar file is missing"):
        load_grammar(folder)


def test_one_phrase_two_meanings(folder: Path) -> None:
    _edit(folder / "meta.toml", '"undo", "undo that"', '"undo", "towards me"')
    with pytest.raises(GrammarError, match=r"meta\.undo: 'towards me' already means dir 'back'"):
        load_grammar(folder)


def test_meta_phrase_that_is_a_motion(folder: Path) -> None:
    _edit(folder / "meta.toml", '"undo", "undo that"', '"undo", "move left"')
    with pytest.raises(GrammarError, match=r"meta\.undo: 'move left' is also a phrasing of L"):
        load_grammar(folder)


def test_filler_that_is_a_command_word(folder: Path) -> None:
    _edit(folder / "fillers.toml", '"um", ', '"um", "left", ')
    with pytest.raises(GrammarError, match="filler 'left' is also a dir entry"):
        load_grammar(folder)


def test_phrase_with_digits_or_capitals(folder: Path) -> None:
    _edit(folder / "primitives.toml", '"move | left"', '"move | left 2"')
    with pytest.raises(GrammarError, match="lower-case words"):
        load_grammar(folder)


def test_unknown_primitive_code(folder: Path) -> None:
    _edit(folder / "lexicon.toml", 'down = "D", clockwise = "RR"', 'down = "D", clockwise = "XX"')
    with pytest.raises(GrammarError, match="not a direction and a primitive code"):
        load_grammar(folder)
