"""The ``Recognizer`` protocol's contract, the same cases on the scripted fake and the real engines,
on one real person's "left".

``ScriptedRecognizer`` stands in for Whisper in the speech pipeline's tests of its mechanics, so
where it does not behave as the engines do, the fake is what is wrong (issue 31). The engines
are built as ``tests/speech/conftest.py`` builds them.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import numpy as np
import pytest

from assistant.language.parser import CommandParser
from assistant.speech.hear import decide
from assistant.speech.sources import blocks_of, read_audio
from assistant.speech.types import SAMPLE_RATE_HZ, Hypothesis, Recognizer, Transcript, Utterance
from tests.contracts.protocols import assert_implements
from tests.fakes import ScriptedRecognizer
from tests.speech.people import person


@pytest.fixture(scope="module")
def phrases() -> list[str]:
    from assistant.speech.phrases import grammar_phrases

    return grammar_phrases()


@pytest.fixture(scope="module")
def parser() -> CommandParser:
    return CommandParser()


@pytest.fixture(scope="module")
def whisper(phrases: list[str]) -> Recognizer:
    from assistant.speech.phrases import stop_phrases
    from assistant.speech.whisper import WhisperRecognizer

    return WhisperRecognizer(phrases, stop_phrases=stop_phrases())


@pytest.fixture(scope="module")
def sphinx(phrases: list[str]) -> Recognizer:
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    return PocketSphinxRecognizer(phrases)


@pytest.fixture(params=["scripted", "whisper", "sphinx"])
def recognizer(request: pytest.FixtureRequest, phrases: list[str]) -> Iterator[Recognizer]:
    """Each implementation, held to the grammar's phrases; the fake hears "left" each time."""
    if request.param == "scripted":
        yield ScriptedRecognizer(["left"] * 3, phrases=phrases)
        return
    engine: Recognizer = request.getfixturevalue(request.param)
    yield engine
    engine.set_phrases(phrases)  # the engines are shared by the module's cases


@pytest.fixture(scope="module")
def left() -> Utterance:
    """A real person saying "left", the whole recording."""
    path = person("left")
    samples = read_audio(path)
    return Utterance(samples, 0.0, len(samples) / SAMPLE_RATE_HZ, "file", path=str(path))


SILENCE = Utterance(np.zeros(SAMPLE_RATE_HZ, np.int16), 0.0, 1.0, "file")


def _commands(transcript: Transcript, parser: CommandParser) -> list[str]:
    """The primitives the dialogue would act on, or [] when it would refuse the utterance."""
    parse, _, _ = decide(transcript, parser)
    return [c.primitive for c in parse.commands]


def _words(transcript: Transcript) -> tuple[str, str | None, tuple[str, ...]]:
    """A transcript's text, reason and hypotheses, without the timings."""
    return transcript.text, transcript.reason, tuple(h.text for h in transcript.nbest)


def _streamed(recognizer: Recognizer, utterance: Utterance) -> None:
    for block in blocks_of(utterance.samples):
        recognizer.accept(block)


def test_has_the_protocols_methods_and_a_name(recognizer: Recognizer) -> None:
    assert_implements(recognizer, Recognizer)
    assert isinstance(recognizer.name, str) and recognizer.name


def test_an_utterance_is_one_transcript_in_the_engines_name(
    recognizer: Recognizer, left: Utterance, parser: CommandParser
) -> None:
    transcript = recognizer.transcribe(left)
    assert isinstance(transcript, Transcript) and transcript.engine == recognizer.name
    assert transcript.nbest[0] == Hypothesis(transcript.text, transcript.confidence)
    confidences = [h.confidence for h in transcript.nbest]
    assert all(0.0 <= c <= 1.0 for c in confidences)
    assert confidences == sorted(confidences, reverse=True)
    assert transcript.latency_ms >= 0.0 and transcript.rtf >= 0.0
    assert _commands(transcript, parser) == ["L"]


def test_each_utterance_is_heard_on_its_own(
    recognizer: Recognizer, left: Utterance, parser: CommandParser
) -> None:
    heard = [recognizer.transcribe(u) for u in (left, SILENCE, left)]
    assert [_commands(t, parser) for t in heard] == [["L"], [], ["L"]]
    assert heard[1].engine == recognizer.name


def test_blocks_streamed_between_reset_and_result_are_one_transcript_per_utterance(
    recognizer: Recognizer, left: Utterance
) -> None:
    """What is heard of a stream is the engine's own (PocketSphinx, its front end cold, misses
    this "left" that it hears whole); that each utterance is heard alike is the protocol's."""
    recognizer.reset()
    _streamed(recognizer, left)
    first = recognizer.result(end_of_speech_at=time.monotonic())
    assert isinstance(first, Transcript) and first.engine == recognizer.name
    assert first.latency_ms >= 0.0
    recognizer.reset()
    _streamed(recognizer, left)
    assert _words(recognizer.result()) == _words(first)


def test_reset_forgets_the_audio_fed_before_it(recognizer: Recognizer, left: Utterance) -> None:
    recognizer.reset()
    _streamed(recognizer, left)
    alone = recognizer.result()
    recognizer.reset()
    _streamed(recognizer, left)
    recognizer.reset()
    nothing = recognizer.result()
    assert (nothing.text, nothing.nbest) == ("", ())
    recognizer.reset()
    _streamed(recognizer, SILENCE)
    recognizer.reset()
    _streamed(recognizer, left)
    assert _words(recognizer.result()) == _words(alone)


def test_set_phrases_holds_it_to_the_new_phrases_from_the_next_utterance(
    recognizer: Recognizer, left: Utterance, parser: CommandParser, phrases: list[str]
) -> None:
    assert recognizer.set_phrases([p for p in phrases if "left" not in p.split()]) is None
    assert "L" not in _commands(recognizer.transcribe(left), parser)
    recognizer.set_phrases(phrases)
    assert _commands(recognizer.transcribe(left), parser) == ["L"]


# ---- the fake's own promises ---------------------------------------------------------------


def test_the_scripted_recognizer_hears_its_script_in_order_and_no_more(left: Utterance) -> None:
    fake = ScriptedRecognizer(["move down a little", [("move left", 0.8), ("stop", 0.2)]])
    first = fake.transcribe(left)
    assert (first.text, first.confidence, first.reason) == ("move down a little", 1.0, None)
    assert fake.transcribe(left).nbest == (Hypothesis("move left", 0.8), Hypothesis("stop", 0.2))
    with pytest.raises(LookupError, match=r"ran out after 2 utterances"):
        fake.transcribe(left)


def test_the_scripted_recognizer_hears_a_draft_gone_on_as_the_same_utterance(
    left: Utterance,
) -> None:
    """The pipeline decodes a draft again when the speaker went on after it."""
    fake = ScriptedRecognizer(["left", "right"])
    draft = Utterance(left.samples[: len(left.samples) // 2], 0.0, left.duration_s / 2, "file")
    assert fake.transcribe(draft).text == "left"
    assert fake.transcribe(left).text == "left"
    assert fake.transcribe(left).text == "right"  # the same audio again: the next utterance
    assert [t.text for t in fake.transcripts] == ["left", "right"]
