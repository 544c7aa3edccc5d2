"""Audio in: sources (microphone, files, stdin), endpointing, recognizers behind one protocol.

API overview (names are imported lazily, so ``import assistant.speech`` stays cheap):

- types: ``AudioBlock``, ``Utterance``, ``Hypothesis``, ``Transcript``, ``Heard``, ``Recognizer``
- sources: ``open_microphone``, ``list_input_devices``, ``file_utterances``, ``stdin_utterances``
- endpointing: ``Endpointer``, ``EndpointerConfig``
- recognizers: ``make_recognizer`` (``auto`` | ``pocketsphinx`` | ``vosk``)
- deciding: ``hear`` (best n-best hypothesis that parses, or a rejection with a reason)
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "AudioBlock": "types",
    "Utterance": "types",
    "Hypothesis": "types",
    "Transcript": "types",
    "Heard": "types",
    "Recognizer": "types",
    "SAMPLE_RATE_HZ": "types",
    "open_microphone": "microphone",
    "list_input_devices": "microphone",
    "file_utterances": "sources",
    "stdin_utterances": "sources",
    "Endpointer": "endpoint",
    "EndpointerConfig": "endpoint",
    "make_recognizer": "engines",
    "hear": "hear",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"assistant.speech.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'assistant.speech' has no attribute {name!r}")
