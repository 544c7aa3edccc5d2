"""Early decoding: drafts decoded during the closing silence give the closed utterance's result."""

from __future__ import annotations

from assistant.paths import FIXTURES_DIR
from assistant.speech.early import EarlyRecognizer
from assistant.speech.filestream import file_stream_factory
from assistant.speech.hear import hear
from assistant.speech.microphone import open_microphone
from assistant.speech.sources import file_utterances


def test_a_live_stream_is_heard_from_its_drafts(sphinx, parser):
    """The microphone path, paced in real time (twice as fast): each utterance was drafted,
    its draft's decode is the transcript, and that is what a whole decode of it gives."""
    early = EarlyRecognizer(sphinx)
    factory = file_stream_factory(FIXTURES_DIR / "vad-pause.flac", realtime=True, speed=2.0)
    try:
        with open_microphone(stream_factory=factory, on_draft=early.draft) as listening:
            heard = [hear(u, early, parser) for u in listening]
    finally:
        early.close()
    assert [c.primitive for h in heard for c in h.parse.commands] == ["L", "O"]
    assert early.used == len(heard) == 2
    assert early.drafts >= 2
    for h in heard:
        again = sphinx.transcribe(h.utterance)
        assert (h.transcript.text, h.transcript.nbest, h.transcript.reason) == (
            again.text,
            again.nbest,
            again.reason,
        )
        assert h.latency_ms >= 0


def test_an_utterance_that_was_not_drafted_is_decoded_when_it_closes(sphinx, parser):
    first, second = file_utterances(FIXTURES_DIR / "vad-pause.flac")
    early = EarlyRecognizer(sphinx)
    try:
        early.draft(first)  # speech resumed after this draft: it never closes
        got = early.transcribe(second)
    finally:
        early.close()
    assert early.drafts == 1 and early.used == 0
    assert got.text == sphinx.transcribe(second).text != ""
    assert got.text != sphinx.transcribe(first).text
