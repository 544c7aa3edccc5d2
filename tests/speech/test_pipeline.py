"""The one speech pipeline, end to end on real recordings: what is heard, when, and what is not.

What people's recordings are heard as is tested with the real Whisper; the pipeline's mechanics
(the order of events, drafts, push-to-talk, a bad file) with a recognizer that hears its script
(``scripted``), the endpointer and the gate still real, on the same recordings.
"""

from __future__ import annotations

import subprocess
from collections.abc import Callable, Iterator

import numpy as np
import pytest
from people import person

from assistant.errors import AudioFormatError
from assistant.paths import FIXTURES_DIR
from assistant.speech.endpoint import EndpointerConfig, SpeechStarted
from assistant.speech.pipeline import PRESS, RELEASE, SpeechPipeline
from assistant.speech.sources import blocks_of, read_audio
from assistant.speech.types import Heard
from tests.fakes import Scripted, ScriptedRecognizer


@pytest.fixture
def scripted(parser) -> Iterator[Callable[..., SpeechPipeline]]:
    """``scripted(["right"], config=...)``: a pipeline whose recognizer hears its script, one
    transcript per utterance, in order (``tests.fakes.ScriptedRecognizer``), not Whisper."""
    made: list[SpeechPipeline] = []

    def make(script: list[Scripted], **options) -> SpeechPipeline:
        made.append(SpeechPipeline(ScriptedRecognizer(script), parser, **options))
        return made[-1]

    yield make
    for pipeline in made:
        pipeline.close()


def _padded(path, lead_s: float = 0.3, tail_s: float = 1.0) -> np.ndarray:
    return np.concatenate([np.zeros(int(lead_s * 16_000), np.int16), read_audio(path),
                           np.zeros(int(tail_s * 16_000), np.int16)])  # fmt: skip


@pytest.mark.parametrize(
    ("word", "n", "primitive"),
    [("left", 0, "L"), ("down", 0, "D"), ("right", 0, "R"), ("up", 1, "U")],
)
def test_a_person_saying_a_command_word_is_heard_and_would_execute(pipeline, word, n, primitive):
    (heard,) = pipeline.hear_file(person(word, n))
    assert heard.parse.kind == "command" and not heard.ask
    assert [c.primitive for c in heard.parse.commands] == [primitive]


def test_a_person_saying_yes_is_heard_as_yes(pipeline):
    (heard,) = pipeline.hear_file(person("yes"))
    assert heard.parse.meta_name == "yes" and not heard.ask


@pytest.mark.parametrize("word", ["go", "on"])
def test_a_person_saying_a_non_command_is_refused(pipeline, word):
    """Issue 15: "go" was heard as "go up" and moved the arm."""
    for n in range(2):
        heard = pipeline.hear_file(person(word, n))
        assert all(h.parse.kind == "rejected" for h in heard), (word, n)


def test_a_person_reading_a_sentence_never_moves_the_arm(pipeline):
    """Refused, or halted on as a stop (both safe): which one sits at the stop rule's threshold
    for this clip, and moved between CPUs (issue 29); that it is no motion does not."""
    heard = pipeline.hear_file(FIXTURES_DIR / "real/pocketsphinx-testdata/real-003-clean.flac")
    assert heard and all(h.parse.kind == "rejected" or h.parse.is_stop for h in heard)


def test_speech_started_comes_before_what_was_heard(scripted):
    pipeline = scripted(["yes"])
    events = list(pipeline.events(blocks_of(_padded(person("yes"))), source="microphone"))
    assert [type(e) for e in events] == [SpeechStarted, Heard]
    assert events[1].parse.meta.name == "yes"


def test_the_recognizer_starts_on_the_draft(scripted):
    with scripted(["right"]) as p:
        (heard,) = p.heard(blocks_of(_padded(person("right"))), source="microphone")
        assert p.drafts == 1
    assert heard.parse.commands[0].primitive == "R"


def test_a_sure_command_closes_sooner_than_a_question(scripted):
    """A draft carried out at once closes the utterance after the settling silence; one to ask
    about waits out the whole closing silence (more may come: "move ... left")."""
    audio = _padded(person("right"))
    ends = {}
    for script in (["right"], [[("right", 0.6), ("left", 0.4)]]):
        with scripted(script) as p:
            (heard,) = p.heard(blocks_of(audio), source="microphone")
            ends[heard.ask] = p.settled
    assert ends == {False: 1, True: 0}


@pytest.mark.parametrize("lead_s", [0.0, 0.8])
def test_a_real_stop_after_any_silence_is_a_stop(pipeline, lead_s):
    for n in range(2):
        audio = _padded(person("stop", n), lead_s=lead_s)
        heard = list(pipeline.heard(blocks_of(audio), source="microphone"))
        assert any(h.parse.is_stop for h in heard), (n, lead_s)
        assert not any(h.parse.kind == "command" for h in heard)


@pytest.mark.parametrize("text", ["stop now", "stop it"])
def test_a_synthetic_stop_after_no_silence_is_never_a_motion(pipeline, tmp_path, text):
    """Issue 15: espeak-ng saying "stop now" after 0-0.8 s of silence was executed as "open"."""
    wav = tmp_path / "stop.wav"
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(wav), text], check=True)
    for lead_s in (0.0, 0.8):
        heard = list(pipeline.heard(blocks_of(_padded(wav, lead_s=lead_s)), source="file"))
        assert any(h.parse.is_stop for h in heard), (text, lead_s)
        assert not any(h.parse.kind == "command" for h in heard)


def test_push_to_talk_hears_the_press_and_a_silent_press_is_no_speech(scripted):
    config = EndpointerConfig(mode="push")
    with scripted(["up"], config=config) as p:
        speech = list(blocks_of(_padded(person("up", 1))))
        silence = list(blocks_of(np.zeros(16_000, np.int16)))
        stream = [PRESS, *speech, RELEASE, PRESS, *silence, RELEASE]
        first, second = p.heard(stream, source="microphone")
    assert first.parse.commands[0].primitive == "U"
    assert second.parse.kind == "rejected" and second.parse.reason == "no_speech"


def test_pocketsphinx_hears_through_the_same_pipeline_denoised(sphinx, parser):
    with SpeechPipeline(sphinx, parser, denoise=True) as p:
        assert p.denoising
        (heard,) = p.hear_file(FIXTURES_DIR / "nat-000-0-clean.flac")
    assert heard.parse.kind in ("command", "meta")


def test_a_bad_file_is_refused_before_anything_is_heard(scripted, tmp_path):
    bad = tmp_path / "bad.wav"
    bad.write_bytes(b"RIFF0000WAVEjunk")
    pipeline = scripted([])  # hears nothing: a decode would raise
    with pytest.raises(AudioFormatError, match=r"bad\.wav"):
        pipeline.hear_file(bad)


def test_speech_that_starts_during_a_move_halts_it_and_speech_before_it_does_not(parser):
    """A halt is always safe; but a command said before the move began is the next command,
    queued, not a reaction to the move (seen as a person: with slow recognition, every move was
    halted by the next word)."""
    from assistant.speech.types import Transcript, Utterance
    from assistant.tui.speech import halts

    assert halts(SpeechStarted(1.0, at=105.0), moving_since=100.0)
    assert not halts(SpeechStarted(1.0, at=99.0), moving_since=100.0)
    assert not halts(SpeechStarted(1.0, at=105.0), moving_since=None)
    utt = Utterance(np.zeros(1600, np.int16), 0.0, 0.1, "microphone")
    stop = Heard(utt, Transcript("stop", 1.0, (), "t", 0.0, 0.0), parser.parse("stop"), 0)
    left = Heard(utt, Transcript("left", 1.0, (), "t", 0.0, 0.0), parser.parse("left"), 0)
    assert halts(stop, moving_since=100.0) and not halts(left, moving_since=100.0)


@pytest.mark.parametrize("engine", ["whisper", "sphinx"])
def test_a_phrase_taught_during_the_session_is_heard_at_once_and_forgotten_at_once(
    request, tmp_path, phrases, engine
):
    """Tried as a person: a word typed as taught was heard only from the next session on, as
    the recognizer's phrase list was made when the session started."""
    from assistant.language.parser import CommandParser
    from assistant.language.phrasebook import PhraseBook
    from assistant.speech.phrases import grammar_phrases

    recognizer = request.getfixturevalue(engine)
    book = PhraseBook.load("ana", tmp_path)
    parser = CommandParser(phrasebook=book)
    wav = tmp_path / "zoom.wav"  # espeak-ng: the mechanics, not a person's accuracy
    subprocess.run(["espeak-ng", "-v", "en-us", "-w", str(wav), "zoom"], check=True)

    def said(p: SpeechPipeline) -> list[str]:
        heard = p.heard(blocks_of(_padded(wav)), source="file")
        return [c.primitive for h in heard for c in h.parse.commands]

    try:
        with SpeechPipeline(recognizer, parser, phrases_for=grammar_phrases) as p:
            assert said(p) == [] and "zoom" not in recognizer.phrases
            book.teach("zoom", "move left", parser)
            heard = said(p)
            assert "zoom" in recognizer.phrases
            if engine == "whisper":  # PocketSphinx hears espeak-ng too poorly to judge by
                assert heard == ["L"]
            (left,) = p.hear_file(person("left"))
            assert left.parse.commands[0].primitive == "L"
            book.forget("zoom")
            assert said(p) == [] and "zoom" not in recognizer.phrases
    finally:
        recognizer.set_phrases(phrases)  # the fixture is shared
