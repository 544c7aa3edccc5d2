"""Early decoding: start on an utterance while the endpointer is still waiting out its silence.

An utterance closes after ``end_silence_ms`` (500 ms) of silence, but it keeps only
``trailing_silence_ms`` of it (``EndpointerConfig``), so what the recognizer will decode is known
as soon as that much silence has passed. The endpointer then hands the utterance over as a
*draft* (``Endpointer(on_draft=...)``), and ``EarlyRecognizer`` decodes it on a worker thread
during the rest of the wait. When the utterance closes as drafted, its transcript is ready, or
nearly; when speech resumes instead (a pause inside a command), the draft is never closed and its
decode is wasted. Either way the transcript is exactly the one a whole-utterance decode of the
closed utterance gives: the draft *is* that utterance, and the decoder starts fresh on each one.

A live source gains from this; a file replayed as fast as it decodes does not (the close follows
the draft at once), so ``replay`` and the fixture tests decode without it.
"""

from __future__ import annotations

import dataclasses
import logging
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor

from assistant.speech.types import AudioBlock, Recognizer, Transcript, Utterance

_LOGGER = logging.getLogger(__name__)


class EarlyRecognizer:
    """A ``Recognizer`` that decodes drafts ahead of their close.

    Every decode, drafted or not, runs on one worker thread, one at a time: the wrapped
    recognizer is not thread-safe.

    Args:
        recognizer: the recognizer to run (``make_recognizer``).
    """

    def __init__(self, recognizer: Recognizer):
        self.recognizer = recognizer
        self.name = recognizer.name
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="early-decode")
        self._lock = threading.Lock()
        self._draft: tuple[Utterance, Future[Transcript]] | None = None
        self.drafts = 0
        """Drafts decoded."""
        self.used = 0
        """Of those, drafts whose utterance closed as drafted (the others' decode was wasted)."""

    def draft(self, utterance: Utterance) -> None:
        """Start decoding ``utterance`` now (the endpointer's ``on_draft``)."""
        future = self._worker.submit(self.recognizer.transcribe, utterance)
        with self._lock:
            self._draft = (utterance, future)
            self.drafts += 1

    def transcribe(self, utterance: Utterance) -> Transcript:
        """The transcript of ``utterance``: its draft's, if it was drafted, else decoded now.

        Its ``latency_ms`` runs from the utterance's own ``end_of_speech_at`` (the close), not
        the draft's.
        """
        with self._lock:
            draft, self._draft = self._draft, None
        if draft is not None and draft[0].samples is utterance.samples:
            self.used += 1
            transcript = draft[1].result()
        else:
            transcript = self._worker.submit(self.recognizer.transcribe, utterance).result()
        if not utterance.end_of_speech_at:
            return transcript
        latency = (time.monotonic() - utterance.end_of_speech_at) * 1e3
        return dataclasses.replace(transcript, latency_ms=latency)

    def reset(self) -> None:
        self._worker.submit(self.recognizer.reset).result()

    def accept(self, block: AudioBlock) -> None:
        self._worker.submit(self.recognizer.accept, block).result()

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript:
        return self._worker.submit(
            self.recognizer.result, end_of_speech_at=end_of_speech_at
        ).result()

    def close(self) -> None:
        """Stop the worker thread (after the decode in progress, if any)."""
        self._worker.shutdown(wait=True, cancel_futures=True)
