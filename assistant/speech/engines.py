"""Choosing and building a recognizer: ``make_recognizer(engine, extra_phrases=, ...)``.

``auto`` prefers an installed *English* Vosk model (a folder under ``models/vosk/`` whose name
says ``en``), because the design card names Vosk; otherwise it falls back to PocketSphinx, which
needs no download. ``whisper`` is Whisper tiny.en held to the phrases (the ``whisper`` extra), and
``pocketsphinx+whisper`` asks it only about what PocketSphinx rejects (``fallback.py``). The
phrase list always comes from the grammar plus the user's taught phrases.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from assistant import paths
from assistant.errors import ConfigError, ModelMissing
from assistant.speech.types import Recognizer

if TYPE_CHECKING:
    from assistant.speech.fallback import FallbackRecognizer
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer
    from assistant.speech.whisper import WhisperRecognizer

_LOGGER = logging.getLogger(__name__)

ENGINES: tuple[str, ...] = ("auto", "pocketsphinx", "vosk", "whisper", "pocketsphinx+whisper")
WHISPER_ENGINES: tuple[str, ...] = ("whisper", "pocketsphinx+whisper")
WHISPER_MODEL_HELP = (
    "a CTranslate2 Whisper folder (model.bin, tokenizer.json) for --engine whisper or "
    "pocketsphinx+whisper, e.g. faster-whisper-base.en; default: tiny.en from the whisper extra"
)
VOSK_DIR = paths.MODELS_DIR / "vosk"
"""Where ``models fetch`` installs Vosk models, one folder each."""


def installed_vosk_models(folder: Path = VOSK_DIR) -> list[Path]:
    """The Vosk model folders under ``folder``, sorted by name."""
    from assistant.speech.vosk import is_vosk_model

    if not folder.is_dir():
        return []
    return sorted(p for p in folder.iterdir() if is_vosk_model(p))


def _english(path: Path) -> bool:
    parts = path.name.lower().replace("_", "-").split("-")
    return "en" in parts or "en-us" in path.name.lower()


def find_vosk_model(
    vosk_model: Path | None = None, folder: Path = VOSK_DIR, *, english: bool = False
) -> Path:
    """The model to use: ``vosk_model`` if given, else the first (English) one installed.

    Raises:
        ModelMissing: no such model; the message says how to install one.
    """
    if vosk_model is not None:
        from assistant.speech.vosk import is_vosk_model

        if not is_vosk_model(Path(vosk_model)):
            raise ModelMissing(
                f"--vosk-model {str(vosk_model)!r} is not a Vosk model folder "
                "(expected am/final.mdl "
                "and conf/ inside)"
            )
        return Path(vosk_model)
    models = [m for m in installed_vosk_models(folder) if _english(m) or not english]
    if not models:
        raise ModelMissing(
            f"no {'English ' if english else ''}Vosk model in {str(folder)!r}; run "
            "`grasp-assistant models fetch vosk-small-en-us` on a machine with internet, or pass "
            "--vosk-model PATH (or use --engine pocketsphinx, which needs no download)"
        )
    return models[0]


def make_recognizer(
    engine: str = "auto",
    *,
    extra_phrases: Iterable[str] = (),
    vosk_model: Path | None = None,
    whisper_model: Path | None = None,
    phrases: Iterable[str] | None = None,
    vosk_dir: Path = VOSK_DIR,
) -> Recognizer:
    """Build the recognizer for ``engine``, constrained to the grammar's phrases.

    Args:
        engine: one of ``ENGINES``.
        extra_phrases: phrases the user taught (from ``PhraseBook.phrases()``).
        vosk_model: a Vosk model folder (overrides ``models/vosk/``).
        whisper_model: a CTranslate2 Whisper folder (overrides tiny.en from the ``whisper`` extra).
        phrases: the complete phrase list, instead of the grammar's (tests, benchmarks).
        vosk_dir: where installed Vosk models are looked for.

    Raises:
        ModelMissing: ``vosk`` without a model, or ``whisper`` without its extra installed (the
            message says what to do), or a model that will not load.
        ValueError: an unknown engine name.
    """
    if engine not in ENGINES:
        raise ValueError(f"expected engine one of {ENGINES}, actually: {engine!r}")
    if whisper_model is not None and engine not in WHISPER_ENGINES:
        raise ConfigError(
            f"a Whisper model is used only by --engine {' or '.join(WHISPER_ENGINES)}",
            key="--whisper-model",
        )
    if phrases is None:
        from assistant.speech.phrases import grammar_phrases

        phrase_list = grammar_phrases(extra_phrases)
    else:
        from assistant.speech.phrases import unique_phrases

        phrase_list = unique_phrases([*phrases, *extra_phrases])
    if engine == "auto":
        try:
            path = find_vosk_model(vosk_model, vosk_dir, english=vosk_model is None)
            engine = "vosk"
        except ModelMissing:
            engine = "pocketsphinx"
    if engine == "vosk":
        from assistant.speech.vosk import VoskRecognizer, load_model

        path = find_vosk_model(vosk_model, vosk_dir)
        _LOGGER.info("speech engine: Vosk, model %s", path)
        return VoskRecognizer(load_model(path), phrase_list, name=path.name)
    whisper = None
    if engine in WHISPER_ENGINES:  # first: without the extra, fail at once
        from assistant.speech.whisper import WhisperRecognizer

        whisper = WhisperRecognizer(phrase_list, model_dir=whisper_model)
        _LOGGER.info("speech engine: %s (%d phrases)", whisper.name, len(phrase_list))
    if engine == "whisper":
        return whisper
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    _LOGGER.info("speech engine: PocketSphinx (%d phrases)", len(phrase_list))
    pocketsphinx = PocketSphinxRecognizer(phrase_list)
    if whisper is None:
        return pocketsphinx
    return whisper_fallback(pocketsphinx, whisper)


def whisper_fallback(
    pocketsphinx: PocketSphinxRecognizer, whisper: WhisperRecognizer
) -> FallbackRecognizer:
    """``pocketsphinx+whisper``: Whisper re-hears what PocketSphinx rejects, weighing the phrase
    PocketSphinx gives it without its garbage loop (``fallback.py``)."""
    from assistant.speech.fallback import FallbackRecognizer

    return FallbackRecognizer(pocketsphinx, whisper, proposer=pocketsphinx.forced_phrase)
