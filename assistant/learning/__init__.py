"""The learner: Phase I next-command pattern table, Phase II stage classifier, the intent engine.

The public names are loaded on first use (PEP 562), so importing ``assistant.learning.cli`` for
``--help`` does not pull in numpy or scikit-learn.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS: dict[str, str] = {
    "labelled_of": "data",
    "sequences_of": "data",
    "session_commands": "data",
    "session_labelled": "data",
    "THRESHOLDS": "evaluate",
    "Score": "evaluate",
    "Tally": "evaluate",
    "evaluate": "evaluate",
    "evaluate_all": "evaluate",
    "run_sequence": "evaluate",
    "Intent": "types",
    "IntentEngine": "intent",
    "PatternTable": "patterns",
    "BackoffPredictor": "predictors",
    "FrequencyPredictor": "predictors",
    "PaperPredictor": "predictors",
    "Prediction": "predictors",
    "Predictor": "predictors",
    "make_predictor": "predictors",
    "StageClassifier": "stages",
    "labelled_windows": "windows",
    "sliding_windows": "windows",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'assistant.learning' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"assistant.learning.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
