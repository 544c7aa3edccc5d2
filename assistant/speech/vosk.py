"""Vosk (Kaldi) behind the ``Recognizer`` protocol, constrained to the phrase list plus ``[unk]``.

``KaldiRecognizer(model, 16000, json.dumps(phrases + ["[unk]"]))`` only produces words of the
phrase list; anything else comes out as ``[unk]``, which is how out-of-grammar speech is
rejected. Two ways to get a confidence, chosen by ``alternatives``:

- ``alternatives > 0`` (default 5): Vosk returns an n-best list with lattice scores; the
  confidence of each entry is its softmax share (scores in nats / ``SCORE_TEMPERATURE``);
- ``alternatives == 0``: a single result with per-word posteriors (``Transcript.words``); the
  confidence is the weakest word's.

Models come from ``models/vosk/<name>/`` or ``--vosk-model PATH``; ``grasp-assistant models fetch
vosk-small-en-us`` installs the small English one. Vosk drops words its model does not know
(with a warning) and so do we, before building the phrase list.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
import time
from collections.abc import Iterable
from pathlib import Path

from assistant.errors import ModelMissing
from assistant.speech.phrases import normalize, unique_phrases
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Hypothesis, Transcript, Utterance

_LOGGER = logging.getLogger(__name__)

ACCEPT_CONFIDENCE = 0.5
"""Below this confidence the transcript carries reason ``low_confidence``."""
SCORE_TEMPERATURE = 1.0
"""Vosk's alternative scores are lattice log-likelihoods; softmax over them at this temperature."""
UNK = "[unk]"


def is_vosk_model(path: Path) -> bool:
    """A folder that looks like a Vosk model (an ``am/`` or ``final.mdl`` and a ``conf/``)."""
    return (
        path.is_dir()
        and (path / "conf").is_dir()
        and ((path / "am" / "final.mdl").is_file() or (path / "final.mdl").is_file())
    )


def load_model(path: Path | str):
    """Load a Vosk model, translating failures into ``ModelMissing``."""
    path = Path(path)
    if not is_vosk_model(path):
        raise ModelMissing(
            f"{str(path)!r} is not a Vosk model folder (expected am/final.mdl and conf/); run "
            "`grasp-assistant models fetch vosk-small-en-us` or pass --vosk-model PATH"
        )
    import vosk

    vosk.SetLogLevel(-1)
    try:
        return vosk.Model(str(path))
    except Exception as e:  # vosk raises a bare Exception when Kaldi fails to load
        raise ModelMissing(f"Vosk could not load the model at {str(path)!r}: {e}") from e


class VoskRecognizer:
    """A grammar-constrained Vosk recognizer.

    Args:
        model: a loaded ``vosk.Model`` or the path of a model folder.
        phrases: every phrase the grammar accepts (taught phrases included).
        alternatives: n-best size (0 = one result with per-word confidences).
        name: the model's name, shown as ``vosk:<name>`` in transcripts.
    """

    def __init__(
        self,
        model: object,
        phrases: Iterable[str],
        *,
        alternatives: int = 5,
        name: str | None = None,
    ):
        if isinstance(model, (str, Path)):
            name = name or Path(model).name
            model = load_model(model)
        self._model = model
        self.alternatives = alternatives
        self.name = f"vosk:{name}" if name else "vosk"
        self.set_phrases(phrases)
        self._dirty = False
        """Audio was accepted since the last result (an utterance is in progress)."""
        self._finals: list[dict] = []
        self._cpu_s = 0.0
        self._audio_s = 0.0

    def set_phrases(self, phrases: Iterable[str]) -> None:
        """Hear these phrases from the next utterance on (the user taught or forgot one).

        Raises:
            ModelMissing: the model knows none of their words.
        """
        words_known: dict[str, bool] = {}
        kept: list[str] = []
        missing: set[str] = set()
        for phrase in unique_phrases(phrases):
            ok = True
            for w in phrase.split():
                if w not in words_known:
                    words_known[w] = self._model.vosk_model_find_word(w) >= 0
                if not words_known[w]:
                    missing.add(w)
                    ok = False
            if ok:
                kept.append(phrase)
        if missing:
            _LOGGER.warning(
                "the Vosk model lacks %d words; their phrases are left out", len(missing)
            )
        if not kept:
            raise ModelMissing("the Vosk model knows none of the grammar's words (wrong language?)")
        self.phrases: frozenset[str] = frozenset(kept)
        self.missing_words: frozenset[str] = frozenset(missing)
        self._grammar_json = json.dumps([*kept, UNK], ensure_ascii=False)
        self._rec = self._new_recognizer()

    def _new_recognizer(self):
        import vosk

        rec = vosk.KaldiRecognizer(self._model, SAMPLE_RATE_HZ, self._grammar_json)
        rec.SetWords(True)
        if self.alternatives > 0:
            rec.SetMaxAlternatives(self.alternatives)
        return rec

    # ---- streaming -------------------------------------------------------------------------
    def reset(self) -> None:
        """Forget the current utterance.

        ``KaldiRecognizer.Reset`` after an abandoned utterance keeps some decoder state (a
        following utterance came out with an inserted word, measured on the Korean model), so
        an abandoned one gets a fresh recognizer; building one costs well under a millisecond.
        """
        if self._dirty:
            self._rec = self._new_recognizer()
            self._dirty = False
        else:
            self._rec.Reset()
        self._finals = []
        self._cpu_s = 0.0
        self._audio_s = 0.0

    def accept(self, block: AudioBlock) -> None:
        """Decode one 16 kHz int16 block (Vosk's own endpointer may close a segment inside)."""
        if block.sample_rate_hz != SAMPLE_RATE_HZ:
            raise ValueError(f"expected {SAMPLE_RATE_HZ} Hz, actually: {block.sample_rate_hz}")
        t0 = time.process_time()
        self._dirty = True
        if self._rec.AcceptWaveform(block.samples.astype("<i2", copy=False).tobytes()):
            self._finals.append(json.loads(self._rec.Result()))
        self._cpu_s += time.process_time() - t0
        self._audio_s += len(block.samples) / SAMPLE_RATE_HZ

    def partial(self) -> str:
        """The words so far of the utterance being decoded (for a live display)."""
        return normalize(json.loads(self._rec.PartialResult()).get("partial", ""))

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript:
        """Finish the utterance and return its transcript; the recognizer is ready for the next."""
        t0 = time.process_time()
        self._finals.append(json.loads(self._rec.FinalResult()))
        self._dirty = False
        transcript = self._transcript([f for f in self._finals if _text_of(f)])
        self._cpu_s += time.process_time() - t0
        latency = 0.0 if end_of_speech_at is None else (time.monotonic() - end_of_speech_at) * 1e3
        rtf = self._cpu_s / self._audio_s if self._audio_s else 0.0
        self.reset()
        return dataclasses.replace(transcript, latency_ms=latency, rtf=rtf)

    def transcribe(self, utterance: Utterance) -> Transcript:
        """Decode a whole utterance."""
        self.reset()
        step = SAMPLE_RATE_HZ // 10
        for i in range(0, len(utterance.samples), step):
            self.accept(
                AudioBlock(utterance.samples[i : i + step], SAMPLE_RATE_HZ, i / SAMPLE_RATE_HZ)
            )
        return self.result(end_of_speech_at=utterance.end_of_speech_at or None)

    # ---- internals -------------------------------------------------------------------------
    def _transcript(self, finals: list[dict]) -> Transcript:
        if not finals:
            return Transcript("", 0.0, (), self.name, 0.0, 0.0, "no_speech")
        # Vosk's endpointer may have cut the utterance; the command is the last non-empty segment.
        last = finals[-1]
        words: tuple[tuple[str, float], ...] = ()
        if "alternatives" in last:
            alts = [
                (normalize_unk(a.get("text", "")), float(a.get("confidence", 0.0)))
                for a in last["alternatives"]
            ]
            alts = [(t, s) for t, s in alts if t]
            if not alts:
                return Transcript("", 0.0, (), self.name, 0.0, 0.0, "no_speech")
            top = max(s for _, s in alts)
            weights: dict[str, float] = {}
            for t, s in alts:
                weights[t] = weights.get(t, 0.0) + math.exp((s - top) / SCORE_TEMPERATURE)
            total = sum(weights.values())
            nbest = tuple(
                Hypothesis(t, w / total) for t, w in sorted(weights.items(), key=lambda kv: -kv[1])
            )
        else:
            text = normalize_unk(last.get("text", ""))
            words = tuple(
                (normalize_unk(w["word"]), float(w.get("conf", 0.0)))
                for w in last.get("result", [])
            )
            conf = min((c for _, c in words), default=0.0)
            nbest = (Hypothesis(text, conf),)
        best = nbest[0]
        reason = None
        if UNK in best.text.split() or best.text not in self.phrases:
            reason = "out_of_grammar"
        elif best.confidence < ACCEPT_CONFIDENCE:
            reason = "low_confidence"
        return Transcript(best.text, best.confidence, nbest, self.name, 0.0, 0.0, reason, words)


def normalize_unk(text: str) -> str:
    """Lower-case words with Vosk's ``[unk]`` kept as a word.

    >>> normalize_unk("move [unk] Left")
    'move [unk] left'
    """
    return " ".join(
        UNK if w == UNK else normalize(w) for w in text.split() if w == UNK or normalize(w)
    )


def _text_of(final: dict) -> str:
    if "alternatives" in final:
        return " ".join(a.get("text", "") for a in final["alternatives"]).strip()
    return final.get("text", "").strip()
