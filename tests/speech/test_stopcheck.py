"""The second ear for "stop" beside PocketSphinx: people's "stop" is a stop, their commands stay."""

from __future__ import annotations

import numpy as np
import pytest
from people import person

from assistant.speech.hear import decide
from assistant.speech.stopcheck import StopCheck
from assistant.speech.types import Hypothesis, Transcript, Utterance


class _Ear:
    """A stop detector that gives every utterance the same verdict."""

    def __init__(self, nbest: tuple[Hypothesis, ...]):
        self.nbest = nbest

    def transcribe(self, utterance: Utterance) -> Transcript:
        return Transcript("", 0.0, self.nbest, "ear", 0.0, 0.0)


_UTT = Utterance(np.zeros(1600, np.int16), 0.0, 0.1, "file")
_LEFT = Transcript("move left", 1.0, (Hypothesis("move left", 1.0),), "pocketsphinx", 0.0, 0.0)


def test_the_ears_share_on_stop_is_mixed_into_the_engines_hypotheses(parser):
    ear = _Ear((Hypothesis("left", 0.7), Hypothesis("stop", 0.2), Hypothesis("halt", 0.1)))
    t = StopCheck(ear, ["stop", "halt"]).checked(_UTT, _LEFT)
    assert [(h.text, round(h.confidence, 3)) for h in t.nbest] == [
        ("move left", 0.7), ("stop", 0.2), ("halt", 0.1)]  # fmt: skip
    assert t.text == "move left" and t.confidence == pytest.approx(0.7)
    parse, _, _ = decide(t, parser)
    assert parse.is_stop, "three tenths on stop: a stop, never the motion"


def test_an_ear_that_hears_no_stop_leaves_the_command(parser):
    ear = _Ear((Hypothesis("left", 0.99), Hypothesis("stop", 0.01)))
    parse, index, ask = decide(StopCheck(ear, ["stop"]).checked(_UTT, _LEFT), parser)
    assert parse.kind == "command" and index == 0 and not ask


def test_a_refusal_keeps_its_reason_when_the_ear_is_unsure(parser):
    refused = Transcript("", 0.0, (), "pocketsphinx", 0.0, 0.0, "out_of_grammar")
    t = StopCheck(_Ear((Hypothesis("go", 0.97), Hypothesis("stop", 0.03))), ["stop"]).checked(
        _UTT, refused
    )
    parse, _, _ = decide(t, parser)
    assert parse.kind == "rejected" and parse.reason == "out_of_grammar"


@pytest.fixture(scope="module")
def sphinx_pipeline():
    from assistant.app import build_speech_pipeline

    with build_speech_pipeline("pocketsphinx") as p:
        yield p


def test_pocketsphinx_now_hears_people_say_stop(sphinx_pipeline):
    """Alone, PocketSphinx heard neither real "stop" (docs/speech.md)."""
    assert sphinx_pipeline.stop_check is not None
    for n in range(2):
        (heard,) = sphinx_pipeline.hear_file(person("stop", n))
        assert heard.parse.is_stop, n
        assert heard.acted_on.text in ("stop", "stop it", "stop now"), "shown as heard"


def test_pocketsphinx_still_executes_a_persons_command(sphinx_pipeline):
    (heard,) = sphinx_pipeline.hear_file(person("down", 0))
    assert heard.parse.kind == "command" and heard.parse.commands[0].primitive == "D"
    assert not heard.ask


def test_whisper_needs_no_second_ear():
    from assistant.app import _stop_check

    assert _stop_check("whisper:tiny.en") is None
