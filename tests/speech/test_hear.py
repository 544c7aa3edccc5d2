"""Deciding what to act on: the stop rule, then execute, ask or refuse, from the confidences."""

from __future__ import annotations

import time

import numpy as np

from assistant.speech.hear import ASK_CONFIDENCE, STOP_SHARE, decide, heard_from
from assistant.speech.types import Heard, Hypothesis, Transcript, Utterance


def _t(*hyps: tuple[str, float], reason: str | None = None) -> Transcript:
    nbest = tuple(Hypothesis(t, c) for t, c in hyps)
    text = nbest[0].text if nbest else ""
    conf = nbest[0].confidence if nbest else 0.0
    return Transcript(text, conf, nbest, "pocketsphinx", 0.0, 0.0, reason)


def test_the_best_hypothesis_that_parses_is_taken(parser):
    parse, index, ask = decide(_t(("make me a sandwich", 0.05), ("move down a little", 0.95)),
                               parser)  # fmt: skip
    assert index == 1 and not ask
    assert parse.kind == "command" and parse.commands[0].primitive == "D"


def test_the_first_is_taken_when_it_parses(parser):
    parse, index, ask = decide(_t(("open the gripper", 0.93), ("close the gripper", 0.07)), parser)
    assert index == 0 and parse.commands[0].primitive == "O" and not ask


def test_a_recognizer_rejection_is_never_executed(parser):
    for reason in ("low_confidence", "out_of_grammar", "no_speech"):
        parse, index, _ = decide(_t(("move down a little", 0.3), reason=reason), parser)
        assert parse.kind == "rejected" and parse.reason == reason and index is None
        assert parse.commands == ()


def test_nothing_that_parses_is_out_of_grammar(parser):
    parse, index, _ = decide(_t(("what a lovely day", 0.9), ("the weather is nice", 0.1)), parser)
    assert parse.kind == "rejected" and parse.reason == "out_of_grammar" and index is None


def test_weak_lower_hypotheses_are_not_tried(parser):
    parse, index, _ = decide(_t(("what a lovely day", 0.995), ("move down a little", 0.005)),
                             parser)  # fmt: skip
    assert parse.kind == "rejected" and index is None


def test_empty_transcript_is_no_speech(parser):
    parse, _, _ = decide(Transcript("", 0.0, (), "pocketsphinx", 0.0, 0.0, None), parser)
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


def test_a_stop_that_is_one_chance_in_ten_halts(parser):
    """Issue 15: a halt is always safe, a motion where a halt was asked is not."""
    share = STOP_SHARE
    parse, index, ask = decide(_t(("move left", 1 - share), ("stop it", share)), parser)
    assert parse.kind == "meta" and parse.meta.name == "stop" and index == 1 and not ask
    parse, _, _ = decide(_t(("move left", 0.95), ("stop", share / 2)), parser)
    assert parse.kind == "command"


def test_a_stop_outranks_what_is_out_of_grammar(parser):
    parse, _, _ = decide(_t(("stopwatch", 0.7), ("stop", 0.3), reason="out_of_grammar"), parser)
    assert parse.kind == "meta" and parse.meta.name == "stop"


def test_a_middling_command_is_asked_about_and_a_weak_one_refused(parser):
    parse, index, ask = decide(_t(("move left", 0.7), ("move right", 0.3)), parser)
    assert ask and index == 0 and parse.commands[0].primitive == "L"
    parse, index, ask = decide(_t(("move left", ASK_CONFIDENCE - 0.1), ("move right", 0.45),
                                  ("hello", 0.15)), parser)  # fmt: skip
    assert parse.kind == "rejected" and parse.reason == "low_confidence" and not ask


def test_phrasings_of_one_meaning_add_up(parser):
    parse, _, ask = decide(_t(("move down", 0.5), ("go down", 0.45), ("move up", 0.05)), parser)
    assert parse.commands[0].primitive == "D" and not ask


def test_a_middling_yes_is_refused_not_asked_about(parser):
    parse, _, ask = decide(_t(("yes", 0.6), ("no", 0.4)), parser)
    assert parse.kind == "rejected" and not ask
