"""Choosing and building a recognizer: ``make_recognizer(engine, extra_phrases=, ...)``.

``auto`` prefers an installed *English* Vosk model (a folder under ``models/vosk/`` whose name
says ``en``), because the design card names Vosk; otherwise Whisper tiny.en held to the phrases,
which ships with the package and did best on real people's voices (docs/speech.md).
``pocketsphinx`` stays selectable (its model ships in its wheel too). The phrase list always
comes from the grammar plus the user's taught phrases.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Hashable, Iterable
from pathlib import Path

from assistant import paths
from assistant.errors import ConfigError, ModelMissing
from assistant.speech.types import Recognizer

_LOGGER = logging.getLogger(__name__)

ENGINES: tuple[str, ...] = ("auto", "whisper", "pocketsphinx", "vosk")
ENGINE_HELP = (
    "speech recogniser (auto: an installed English Vosk model, else Whisper tiny.en, which ships "
    "with the package; pocketsphinx: CMU's embedded model, worse on real voices, with Whisper "
    "still listening for 'stop')"
)
WHISPER_MODEL_HELP = (
    "another CTranslate2 Whisper folder (model.bin, tokenizer.json) for the Whisper engine, e.g. "
    "faster-whisper-base.en; default: the bundled tiny.en"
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
    meaning: Callable[[str], Hashable] | None = None,
) -> Recognizer:
    """Build the recognizer for ``engine``, constrained to the grammar's phrases.

    Args:
        engine: one of ``ENGINES``.
        extra_phrases: phrases the user taught (from ``PhraseBook.phrases()``).
        vosk_model: a Vosk model folder (overrides ``models/vosk/``).
        whisper_model: a CTranslate2 Whisper folder (overrides tiny.en from the ``whisper`` extra).
        phrases: the complete phrase list, instead of the grammar's (tests, benchmarks).
        vosk_dir: where installed Vosk models are looked for.
        meaning: what a phrase means to the parser (PocketSphinx spreads its priors over
            meanings rather than phrasings); None: uniform phrases.

    Raises:
        ModelMissing: ``vosk`` without a model, or ``whisper`` without its extra installed (the
            message says what to do), or a model that will not load.
        ValueError: an unknown engine name.
    """
    if engine not in ENGINES:
        raise ValueError(f"expected engine one of {ENGINES}, actually: {engine!r}")
    if whisper_model is not None and engine not in ("auto", "whisper"):
        raise ConfigError("a Whisper model is used only by --engine whisper", key="--whisper-model")
    if phrases is None:
        from assistant.speech.phrases import grammar_phrases

        phrase_list = grammar_phrases(extra_phrases)
    else:
        from assistant.speech.phrases import unique_phrases

        phrase_list = unique_phrases([*phrases, *extra_phrases])
    if engine == "auto":
        try:
            find_vosk_model(vosk_model, vosk_dir, english=vosk_model is None)
            engine = "vosk" if whisper_model is None else "whisper"
        except ModelMissing:
            engine = "whisper"
    if engine == "vosk":
        from assistant.speech.vosk import VoskRecognizer, load_model

        path = find_vosk_model(vosk_model, vosk_dir)
        _LOGGER.info("speech engine: Vosk, model %s", path)
        return VoskRecognizer(load_model(path), phrase_list, name=path.name)
    if engine == "whisper":
        from assistant.speech.phrases import stop_phrases
        from assistant.speech.whisper import WhisperRecognizer

        whisper = WhisperRecognizer(phrase_list, stop_phrases=stop_phrases(),
                                    model_dir=whisper_model)  # fmt: skip
        _LOGGER.info("speech engine: %s (%d phrases)", whisper.name, len(phrase_list))
        return whisper
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    _LOGGER.info("speech engine: PocketSphinx (%d phrases)", len(phrase_list))
    return PocketSphinxRecognizer(phrase_list, meaning=meaning)
