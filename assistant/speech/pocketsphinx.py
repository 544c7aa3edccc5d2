"""PocketSphinx, the embedded default recognizer: the phrase list as a grammar, plus a garbage loop.

The wheel ships the en-US acoustic model and CMUdict, so a fresh install recognizes speech with
no download. The grammar's phrases become one finite-state grammar (the minimal automaton of
the list, every phrase equally likely; ``phrases.to_fsg``). A constrained grammar always "finds"
some phrase, so the same grammar also holds a *garbage loop*: a path of single-phone words (one per
English phone) that can absorb any sound. A command scores best through its phrase; the weather,
a cough or music scores best through the loop and is rejected as ``out_of_grammar``. How costly
each garbage phone is (``GARBAGE_PHONE_PROB``) trades false accepts against rejected commands; it
was chosen on the tuning voices of ``recordings/fixtures/`` (docs/speech.md). One decoder, one
pass: rejection costs no second decode.

Keyword spotting (``mode="kws"``) over the same phrases is available for comparison; the
benchmark measures both (docs/speech.md says which wins and why).
"""

from __future__ import annotations

import logging
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from assistant.errors import ModelMissing
from assistant.speech.phrases import normalize, split_pronounceable, to_fsg, unique_phrases
from assistant.speech.types import SAMPLE_RATE_HZ, AudioBlock, Hypothesis, Transcript, Utterance

_LOGGER = logging.getLogger(__name__)

PHONES: tuple[str, ...] = tuple(
    [
        "AA",
        "AE",
        "AH",
        "AO",
        "AW",
        "AY",
        "B",
        "CH",
        "D",
        "DH",
        "EH",
        "ER",
        "EY",
        "F",
        "G",
        "HH",
        "IH",
        "IY",
        "JH",
        "K",
        "L",
        "M",
        "N",
        "NG",
        "OW",
        "OY",
        "P",
        "R",
        "S",
        "SH",
        "T",
        "TH",
        "UH",
        "UW",
        "V",
        "W",
        "Y",
        "Z",
        "ZH",
    ]
)
"""The 39 phones of the en-US model (CMUdict's ARPAbet without stress)."""
GARBAGE_PREFIX = "gbg_"
GARBAGE_ENTRY_PROB = 0.1
"""Probability of taking the garbage loop instead of a phrase at the start."""
GARBAGE_PHONE_PROB = 0.1
"""Probability of each further garbage phone: higher rejects more (commands too), lower accepts
more non-commands and executes more misrecognized ones. Swept 1e-8..0.3 on the tuning voices
(docs/speech.md); 0.1 halves the wrong commands executed against 0.05 (7.7% vs 13.9% of command
clips, all voices) at 12 points of accuracy: a rejection is the safe error, a wrong move is not."""
DECODER_OPTIONS: dict[str, object] = {
    "bestpath": False,
    "beam": 1e-60,
    "pbeam": 1e-60,
    "wbeam": 1e-50,
    "dither": True,
    "seed": 1,
}
"""Measured on the tuning voices (docs/speech.md): the default beams (1e-48) prune the right
path of a phrase list this large so that often no final state is reached; the lattice best-path
pass re-ranks FSG results worse than the Viterbi path; dither (seeded) avoids log(0) features."""
NOISE_FLOOR_DBFS = -50.0
"""A seeded Gaussian floor added before decoding. Digitally silent stretches (exact zeros, as in
a synthesized or gated recording) give the acoustic model degenerate features; a floor far below
any microphone's own noise makes them look like a quiet room (clean accuracy 40% -> 84% on the
tuning voices; no effect on audio that already has a noise floor)."""


def _decoder(**kwargs: object):
    from pocketsphinx import Decoder

    try:
        return Decoder(samprate=SAMPLE_RATE_HZ, loglevel="FATAL", **{**DECODER_OPTIONS, **kwargs})
    except (RuntimeError, ValueError) as e:
        raise ModelMissing(
            f"PocketSphinx could not load its en-US model ({e}); reinstall pocketsphinx"
        ) from e


def garbage_fsg(
    fsg: str, *, entry: float = GARBAGE_ENTRY_PROB, loop: float = GARBAGE_PHONE_PROB
) -> str:
    """Add a garbage loop of single-phone words beside the phrases of an FSG file's text."""
    lines = fsg.strip().split("\n")
    n = int(lines[1].split()[1])
    final = int(lines[3].split()[1])
    g = n  # the new loop state
    out = [lines[0], f"NUM_STATES {n + 1}", lines[2], lines[3]]
    for line in lines[4:-1]:
        t = line.split()
        if t[1] == "0":
            t[3] = f"{float(t[3]) * (1 - entry):.6g}"
        out.append(" ".join(t))
    for p in PHONES:
        out.append(f"TRANSITION 0 {g} {entry / len(PHONES):.6g} {GARBAGE_PREFIX}{p.lower()}")
        out.append(f"TRANSITION {g} {g} {loop:.6g} {GARBAGE_PREFIX}{p.lower()}")
    out.append(f"TRANSITION {g} {final} 0.5")
    out.append("FSG_END")
    return "\n".join(out) + "\n"


class PocketSphinxRecognizer:
    """Grammar-constrained PocketSphinx with garbage-loop rejection.

    Args:
        phrases: every phrase the grammar accepts (taught phrases included).
        mode: ``fsg`` (the default, measured better; docs/speech.md) or ``kws``.
        reject: include the garbage loop (off only for measurements).
        garbage_phone_prob: the garbage loop's per-phone probability.
        kws_threshold: keyphrase detection threshold in ``kws`` mode.
    """

    def __init__(
        self,
        phrases: Iterable[str],
        *,
        mode: str = "fsg",
        reject: bool = True,
        garbage_phone_prob: float = GARBAGE_PHONE_PROB,
        kws_threshold: float = 1e-20,
    ):
        if mode not in ("fsg", "kws"):
            raise ValueError(f"expected mode 'fsg' or 'kws', actually: {mode!r}")
        self.name = "pocketsphinx" if mode == "fsg" else "pocketsphinx-kws"
        self.mode = mode
        self.reject = reject
        self._decoder = _decoder(lm=None)
        kept, missing = split_pronounceable(unique_phrases(phrases), self._decoder.lookup_word)
        if missing:
            _LOGGER.warning("no pronunciation for %s; their phrases are left out", sorted(missing))
        if not kept:
            raise ValueError("no phrase left to recognize (every word lacks a pronunciation)")
        self.phrases: frozenset[str] = frozenset(kept)
        self.missing_words: frozenset[str] = frozenset(missing)
        with tempfile.TemporaryDirectory() as tmp:
            if mode == "fsg":
                text = to_fsg(kept)
                if reject:
                    for p in PHONES:
                        self._decoder.add_word(f"{GARBAGE_PREFIX}{p.lower()}", p, False)
                    text = garbage_fsg(text, loop=garbage_phone_prob)
                fsg = Path(tmp) / "phrases.fsg"
                fsg.write_text(text)
                self._decoder.add_fsg("commands", self._decoder.read_fsg(str(fsg)))
            else:
                kws = Path(tmp) / "phrases.kws"
                kws.write_text("".join(f"{p} /{kws_threshold:g}/\n" for p in kept))
                self._decoder.add_kws("commands", str(kws))
        self._decoder.activate_search("commands")
        self._cpu_s = 0.0
        self._audio_s = 0.0
        self._started = False
        self._full_utt = False
        self._rng = np.random.default_rng(0)

    # ---- streaming -------------------------------------------------------------------------
    def reset(self) -> None:
        """Start a new utterance (ending one left open)."""
        if self._started:
            self._decoder.end_utt()
        self._decoder.start_utt()
        self._rng = np.random.default_rng(0)  # the same audio always gets the same floor
        self._started = True
        self._cpu_s = 0.0
        self._audio_s = 0.0

    def accept(self, block: AudioBlock) -> None:
        """Decode one 16 kHz int16 block."""
        if block.sample_rate_hz != SAMPLE_RATE_HZ:
            raise ValueError(f"expected {SAMPLE_RATE_HZ} Hz, actually: {block.sample_rate_hz}")
        if not self._started:
            self.reset()
        t0 = time.process_time()
        floor = self._rng.standard_normal(len(block.samples)) * (
            32768 * 10 ** (NOISE_FLOOR_DBFS / 20)
        )
        samples = np.clip(block.samples.astype(np.float64) + floor, -32768, 32767)
        self._decoder.process_raw(samples.astype("<i2").tobytes(), False, self._full_utt)
        self._cpu_s += time.process_time() - t0
        self._audio_s += len(block.samples) / SAMPLE_RATE_HZ

    def result(self, *, end_of_speech_at: float | None = None) -> Transcript:
        """Finish the utterance and return its transcript."""
        if not self._started:
            self.reset()
        t0 = time.process_time()
        self._decoder.end_utt()
        self._started = False
        transcript = self._transcript()
        self._cpu_s += time.process_time() - t0
        latency = 0.0 if end_of_speech_at is None else (time.monotonic() - end_of_speech_at) * 1e3
        rtf = self._cpu_s / self._audio_s if self._audio_s else 0.0
        return Transcript(
            transcript.text,
            transcript.confidence,
            transcript.nbest,
            transcript.engine,
            latency,
            rtf,
            transcript.reason,
        )

    def transcribe(self, utterance: Utterance) -> Transcript:
        """Decode a whole utterance in one pass (cepstral mean from the whole utterance)."""
        self.reset()
        self._full_utt = True
        try:
            self.accept(AudioBlock(utterance.samples, SAMPLE_RATE_HZ, utterance.start_s))
        finally:
            self._full_utt = False
        return self.result(end_of_speech_at=utterance.end_of_speech_at or None)

    # ---- internals -------------------------------------------------------------------------
    def _transcript(self) -> Transcript:
        hyp = self._decoder.hyp()
        raw = hyp.hypstr if hyp is not None and hyp.hypstr else ""
        if any(w.startswith(GARBAGE_PREFIX) for w in raw.split()):
            _LOGGER.debug("garbage path won: %r", raw)
            return Transcript("", 0.0, (), self.name, 0.0, 0.0, "out_of_grammar")
        text = normalize(raw)
        if self.mode == "kws" and text:
            text = _last_phrase(text, self.phrases)  # every detection is reported; take the last
        if not text:
            return Transcript("", 0.0, (), self.name, 0.0, 0.0, "no_speech")
        if text not in self.phrases:  # no final state reached: only part of a phrase fits
            return Transcript(
                text, 0.0, (Hypothesis(text, 0.0),), self.name, 0.0, 0.0, "out_of_grammar"
            )
        # The phrase path beat the garbage loop: that decision is the confidence. (The lattice
        # n-best and posterior cost 1-12 s per utterance on a lattice holding the garbage loop,
        # measured; a one-entry n-best keeps latency in budget.)
        return Transcript(text, 1.0, (Hypothesis(text, 1.0),), self.name, 0.0, 0.0, None)


def _last_phrase(text: str, phrases: frozenset[str]) -> str:
    words = text.split()
    for n in range(len(words), 0, -1):
        tail = " ".join(words[-n:])
        if tail in phrases:
            return tail
    return text
