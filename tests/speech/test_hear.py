"""Choosing what to act on: the best n-best hypothesis that parses, or a rejection with a reason."""

from __future__ import annotations

import time

import numpy as np

from assistant.speech.hear import decide, heard_from
from assistant.speech.types import Heard, Hypothesis, Transcript, Utterance


def _t(*hyps: tuple[str, float], reason: str | None = None) -> Transcript:
    nbest = tuple(Hypothesis(t, c) for t, c in hyps)
    text = nbest[0].text if nbest else ""
    conf = nbest[0].confidence if nbest else 0.0
    return Transcript(text, conf, nbest, "pocketsphinx", 0.0, 0.0, reason)


def test_the_best_hypothesis_that_parses_is_taken(parser):
    parse, index = decide(_t(("make me a sandwich", 0.6), ("move down a little", 0.4)), parser)
    assert index == 1
    assert parse.kind == "command" and parse.commands[0].primitive == "D"


def test_the_first_is_taken_when_it_parses(parser):
    parse, index = decide(_t(("open the gripper", 0.7), ("close the gripper", 0.3)), parser)
    assert index == 0 and parse.commands[0].primitive == "O"


def test_a_recognizer_rejection_is_never_executed(parser):
    for reason in ("low_confidence", "out_of_grammar", "no_speech"):
        parse, index = decide(_t(("move down a little", 0.3), reason=reason), parser)
        assert parse.kind == "rejected" and parse.reason == reason and index is None
        assert parse.commands == ()


def test_nothing_that_parses_is_out_of_grammar(parser):
    parse, index = decide(_t(("what a lovely day", 0.9), ("the weather is nice", 0.1)), parser)
    assert parse.kind == "rejected" and parse.reason == "out_of_grammar" and index is None


def test_weak_lower_hypotheses_are_not_tried(parser):
    parse, index = decide(_t(("what a lovely day", 0.99), ("move down a little", 0.01)), parser)
    assert parse.kind == "rejected" and index is None


def test_empty_transcript_is_no_speech(parser):
    parse, _ = decide(Transcript("", 0.0, (), "pocketsphinx", 0.0, 0.0, None), parser)
    assert parse.reason == "no_speech"


def test_heard_to_dict_has_the_session_log_fields(parser):
    utt = Utterance(np.zeros(1600, np.int16), 1.0, 1.1, "microphone", None, time.monotonic())
    heard = heard_from(utt, _t(("stop", 0.9), ("go", 0.1)), parser)
    assert isinstance(heard, Heard)
    d = heard.to_dict()
    assert set(d) >= {"source", "audio", "engine", "nbest", "confidence", "latency_ms", "parse"}
    assert d["source"] == "microphone" and d["engine"] == "pocketsphinx"
    assert d["nbest"][0] == {"text": "stop", "confidence": 0.9}
    assert d["parse"]["kind"] == "meta" and d["parse"]["meta"] == "stop"
    assert d["latency_ms"] >= 0


def test_saved_audio_is_named_in_the_log(tmp_path, parser):
    import dataclasses

    import soundfile as sf

    from assistant.speech.sources import save_utterance

    samples = (np.sin(np.arange(8000) / 5) * 8000).astype(np.int16)
    utt = Utterance(samples, 0.0, 0.5, "microphone", None, time.monotonic())
    path = save_utterance(utt, tmp_path / "audio", "utt-0001")
    data, rate = sf.read(path, dtype="int16")
    assert rate == 16_000 and np.array_equal(data, samples)
    heard = dataclasses.replace(heard_from(utt, _t(("stop", 1.0)), parser), audio=str(path))
    assert heard.to_dict()["audio"] == str(path)
