"""PocketSphinx, the embedded default recognizer: the phrase list as a grammar, plus a garbage loop.

The wheel ships the en-US acoustic model and CMUdict, so a fresh install recognizes speech with
no download. The grammar's phrases become one finite-state grammar (the weighted minimal
automaton of the list, ``weighted_fsg``), whose priors spread evenly over what a phrase *means*
rather than over the 8,684 strings (``meaning_weights``). A constrained grammar always "finds"
some phrase, so the same grammar also holds a *garbage loop*: a path of single-phone words (one per
English phone) that can absorb any sound. A command scores best through its phrase; the weather,
a cough or music scores best through the loop and is rejected as ``out_of_grammar``. How costly
each garbage phone is (``GARBAGE_PHONE_PROB``) trades false accepts against rejected commands; it
was chosen on the tuning voices of ``recordings/fixtures/`` (docs/speech.md). The loop also holds
the 200 most frequent everyday English words that no phrase uses (``background_words``): single
phones model real speech poorly, so a person's short sentence ("four queen of clubs") scored
better as the nearest command ("forward a little farther") than as phones; it now scores best
as words, and a transcript of background words alone is ``out_of_grammar`` too. One decoder, one
pass: rejection costs no second decode.
"""

from __future__ import annotations

import dataclasses
import logging
import statistics
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Hashable, Iterable, Mapping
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
GARBAGE_PHONE_PROB = 0.5
"""The garbage loop's per-phone probability: false accepts against rejected commands."""
BACKGROUND_WORDS_FILE = Path(__file__).parent / "data" / "background_words.txt"
"""The everyday words the garbage loop also holds (``scripts/background_words.py``)."""
BACKGROUND_WORD_COUNT = 200
"""How many of the most frequent English words no phrase uses join the garbage loop."""
BACKGROUND_WORD_WEIGHT = 1e-5
"""A background word's weight in the loop, relative to spelling it with garbage phones."""
MEANING_WEIGHT_EXPONENT = 0.5
"""Phrase prior ``n ** -exponent``, ``n`` the phrasings of its meaning (0 uniform, 1 by meaning)."""
DECODER_OPTIONS: dict[str, object] = {
    "bestpath": False,
    "beam": 1e-60,
    "pbeam": 1e-60,
    "wbeam": 1e-50,
    "wip": 0.1,
    "topn": 8,
    "dither": False,
}
"""Decoder settings that differ from PocketSphinx's defaults (each measured in docs/speech.md)."""
MAX_INNER_PAUSE_S = 0.5
"""Longest silence the decoder may put between a phrase's words before it is rejected."""
WARM_SEARCH = "warm"
WARM_FSG = (
    "FSG_BEGIN warm\nNUM_STATES 2\nSTART_STATE 0\nFINAL_STATE 1\nTRANSITION 0 1 1 a\nFSG_END\n"
)
"""A one-word grammar for the front end's cheap warm-up pass."""
FRAMES_PER_S = 100
"""PocketSphinx's feature frame rate (``frate``)."""
NOISE_FLOOR_DBFS = -50.0
"""A seeded Gaussian floor added before decoding, so digital silence looks like a quiet room."""


def _decoder(**kwargs: object):
    from pocketsphinx import Decoder

    try:
        return Decoder(samprate=SAMPLE_RATE_HZ, loglevel="FATAL", **{**DECODER_OPTIONS, **kwargs})
    except (RuntimeError, ValueError) as e:
        raise ModelMissing(
            f"PocketSphinx could not load its en-US model ({e}); reinstall pocketsphinx"
        ) from e


def background_words(
    exclude: Iterable[str],
    pronounce: Callable[[str], str | None],
    count: int = BACKGROUND_WORD_COUNT,
) -> dict[str, int]:
    """The ``count`` most frequent words of ``BACKGROUND_WORDS_FILE`` that are not in
    ``exclude`` (the phrases' words: a command must never be explained away as background) and
    that ``pronounce`` knows, each with its number of phones.

    A missing word list (a broken install) gives no words, with a warning: the phone loop still
    rejects, only less well.
    """
    try:
        lines = BACKGROUND_WORDS_FILE.read_text().splitlines()
    except OSError as e:
        _LOGGER.warning("no background words (%s); rejection relies on the phone loop alone", e)
        return {}
    excluded = set(exclude)
    words: dict[str, int] = {}
    for word in (w.strip() for w in lines):
        if len(words) == count:
            break
        if not word or word.startswith("#") or word in excluded:
            continue
        phones = pronounce(word)
        if phones:
            words[word] = len(phones.split())
    return words


def garbage_fsg(
    fsg: str,
    *,
    entry: float = GARBAGE_ENTRY_PROB,
    loop: float = GARBAGE_PHONE_PROB,
    words: Mapping[str, int] | None = None,
) -> str:
    """Add a garbage loop of single-phone words beside the phrases of an FSG file's text, and
    in it ``words`` (word → number of phones; ``background_words``), each weighing
    ``BACKGROUND_WORD_WEIGHT`` times what its phones would cost there."""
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
    for word, n_phones in (words or {}).items():
        weight = BACKGROUND_WORD_WEIGHT * loop**n_phones
        out.append(f"TRANSITION 0 {g} {min(1.0, entry * weight):.6g} {word}")
        out.append(f"TRANSITION {g} {g} {min(1.0, weight):.6g} {word}")
    out.append(f"TRANSITION {g} {final} 0.5")
    out.append("FSG_END")
    return "\n".join(out) + "\n"


def meaning_weights(
    phrases: Iterable[str],
    meaning: Callable[[str], Hashable],
    exponent: float = MEANING_WEIGHT_EXPONENT,
) -> dict[str, float]:
    """Each phrase's prior weight: ``n ** -exponent``, ``n`` = phrases sharing its meaning.

    A command is one of a few dozen meanings (primitive x magnitude, or a meta command) said in
    many ways; some meanings have 20x more phrasings than others. Uniform phrases hand those
    meanings a 20x prior; this flattens it (``exponent`` 0: uniform phrases, 1: uniform meanings).
    A phrase whose meaning is unknown (``meaning`` gives None: a taught phrase the default parser
    does not know) weighs as much as a phrase of a typical (median) meaning, neither favoured nor
    buried.
    """
    phrases = list(phrases)
    keys = {p: meaning(p) for p in phrases}
    count = Counter(k for k in keys.values() if k is not None)
    typical = statistics.median(count.values()) if count else 1
    return {p: (count[k] if k is not None else typical) ** -exponent for p, k in keys.items()}


def weighted_fsg(weights: Mapping[str, float], *, name: str = "commands") -> str:
    """A Sphinx FSG accepting exactly ``weights``' phrases, each with probability ∝ its weight.

    The phrase trie's weights are pushed towards the start (each arc's probability is the weight
    below it over the weight below its source), then states whose remaining word sequences *and*
    probabilities agree (to 4 digits) are merged: the weighted minimal automaton, a few hundred
    states for the grammar's 8,684 phrases (``phrases.to_fsg`` is the unweighted case).
    """
    root: dict = {}
    for phrase, w in weights.items():
        node = root
        for word in phrase.split():
            node = node.setdefault(word, {})
        node[""] = node.get("", 0.0) + w
    if not root:
        raise ValueError("a grammar needs at least one phrase")
    below: dict[int, float] = {}

    def total(node: dict) -> float:
        below[id(node)] = node.get("", 0.0) + sum(total(c) for k, c in node.items() if k)
        return below[id(node)]

    total(root)
    ids: dict[tuple, int] = {}
    sigs: list[tuple] = []

    def visit(node: dict) -> int:
        here = below[id(node)]
        arcs = tuple(
            sorted((k, visit(c), round(below[id(c)] / here, 4)) for k, c in node.items() if k)
        )
        sig = (round(node.get("", 0.0) / here, 4), arcs)
        if sig not in ids:
            ids[sig] = len(sigs)
            sigs.append(sig)
        return ids[sig]

    top = visit(root)
    order = [top] + [i for i in range(len(sigs)) if i != top]
    new = {old: k for k, old in enumerate(order)}
    final = len(order)
    lines = [
        f"FSG_BEGIN {name}",
        f"NUM_STATES {final + 1}",
        "START_STATE 0",
        f"FINAL_STATE {final}",
    ]
    for old in order:
        end, arcs = sigs[old]
        lines += [f"TRANSITION {new[old]} {new[c]} {p:.6g} {w}" for w, c, p in arcs]
        if end > 0:
            lines.append(f"TRANSITION {new[old]} {final} {end:.6g}")
    lines.append("FSG_END")
    return "\n".join(lines) + "\n"


class PocketSphinxRecognizer:
    """Grammar-constrained PocketSphinx with garbage-loop rejection.

    Args:
        phrases: every phrase the grammar accepts (taught phrases included).
        meaning: a phrase's meaning, for the phrase priors (``meaning_weights``; the speech
            pipeline passes its parser's); None for uniform phrases (``phrases.to_fsg``).
        garbage_phone_prob: the garbage loop's per-phone probability.
    """

    name = "pocketsphinx"

    def __init__(
        self,
        phrases: Iterable[str],
        *,
        meaning: Callable[[str], Hashable] | None = None,
        garbage_phone_prob: float = GARBAGE_PHONE_PROB,
    ):
        self._decoder = _decoder(lm=None)
        self._meaning = meaning
        self._garbage_phone_prob = garbage_phone_prob
        self._add_fsg(WARM_SEARCH, WARM_FSG)
        for p in PHONES:
            self._decoder.add_word(f"{GARBAGE_PREFIX}{p.lower()}", p, False)
        self.phrases: frozenset[str] = frozenset()
        self.missing_words: frozenset[str] = frozenset()
        self.set_phrases(phrases)
        self._cpu_s = 0.0
        self._audio_s = 0.0
        self._started = False
        self._rng = np.random.default_rng(0)

    def set_phrases(self, phrases: Iterable[str]) -> None:
        """Search these phrases from the next utterance on (the user taught or forgot one).

        Raises:
            ValueError: no phrase has a pronunciation.
        """
        kept, missing = split_pronounceable(unique_phrases(phrases), self._decoder.lookup_word)
        if missing:
            _LOGGER.warning("no pronunciation for %s; their phrases are left out", sorted(missing))
        if not kept:
            raise ValueError("no phrase left to recognize (every word lacks a pronunciation)")
        meaning = self._meaning
        text = to_fsg(kept) if meaning is None else weighted_fsg(meaning_weights(kept, meaning))
        vocabulary = {w for phrase in kept for w in phrase.split()}
        words = background_words(vocabulary, self._decoder.lookup_word)
        if self.phrases:
            self._decoder.remove_search("commands")
        self._add_fsg("commands", garbage_fsg(text, loop=self._garbage_phone_prob, words=words))
        self._decoder.activate_search("commands")
        self.phrases = frozenset(kept)
        self.missing_words = frozenset(missing)

    def _add_fsg(self, name: str, text: str) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"{name}.fsg"
            path.write_text(text)
            self._decoder.add_fsg(name, self._decoder.read_fsg(str(path)))

    # ---- streaming -------------------------------------------------------------------------
    def reset(self, *, warm: bytes | None = None) -> None:
        """Start a new utterance (ending one left open), with a fresh front end.

        PocketSphinx's noise removal (``remove_noise``, which the model's feat.params turn on)
        would otherwise carry its noise estimate from one utterance into the next, and a
        clip's result depended on what had been decoded before it (docs/speech.md, "Decoder
        settings"); ``reinit_feat`` costs 0.1-0.2 ms. ``warm``: audio the front end hears first
        (through the one-word ``WARM_FSG``, which costs next to nothing to search), so that the
        noise removal starts the real pass knowing this background (``transcribe``).
        """
        if self._started:
            self._decoder.end_utt()
        self._warm_up(warm)
        self._decoder.activate_search("commands")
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
        self._decoder.process_raw(self._with_floor(block.samples), False, False)
        self._cpu_s += time.process_time() - t0
        self._audio_s += len(block.samples) / SAMPLE_RATE_HZ

    def _with_floor(self, samples: np.ndarray, rng: np.random.Generator | None = None) -> bytes:
        """``samples`` plus the seeded floor (``NOISE_FLOOR_DBFS``), as the decoder's bytes;
        drawn from ``rng``, else from the utterance's stream (``reset`` seeds it)."""
        rng = rng if rng is not None else self._rng
        floor = rng.standard_normal(len(samples)) * (32768 * 10 ** (NOISE_FLOOR_DBFS / 20))
        mixed = np.clip(samples.astype(np.float64) + floor, -32768, 32767)
        return mixed.astype("<i2").tobytes()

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
        return dataclasses.replace(transcript, latency_ms=latency, rtf=rtf)

    def transcribe(self, utterance: Utterance) -> Transcript:
        """Decode a whole utterance (cepstral mean from the whole utterance).

        The front end hears the utterance once before the real pass (``reset(warm=...)``), so
        its noise removal starts from this utterance's background: measured better than a cold
        start on the tuning voices (docs/speech.md). The same audio always decodes the same,
        whatever was decoded before.
        """
        t0 = time.process_time()
        audio = self._with_floor(utterance.samples, np.random.default_rng(0))
        self.reset(warm=audio)  # zeroes the CPU count: the warm pass is charged below
        self._decoder.process_raw(audio, False, True)
        self._cpu_s += time.process_time() - t0
        self._audio_s += utterance.duration_s
        return self.result(end_of_speech_at=utterance.end_of_speech_at or None)

    # ---- internals -------------------------------------------------------------------------
    def _warm_up(self, warm: bytes | None) -> None:
        """A fresh front end, which has heard ``warm`` first when given (``reset``)."""
        self._decoder.reinit_feat()
        if warm is not None:
            self._decoder.activate_search(WARM_SEARCH)
            self._decoder.start_utt()
            self._decoder.process_raw(warm, False, True)
            self._decoder.end_utt()

    def _longest_inner_pause_s(self) -> float:
        """Seconds of the longest silence or filler between the first and the last word."""
        seg = [(s.word, s.start_frame, s.end_frame) for s in self._decoder.seg()]
        words = [i for i, (w, _, _) in enumerate(seg) if not _is_filler(w)]
        if not words:
            return 0.0
        inner = [e - s + 1 for w, s, e in seg[words[0] : words[-1] + 1] if _is_filler(w)]
        return max(inner, default=0) / FRAMES_PER_S

    def _transcript(self) -> Transcript:
        hyp = self._decoder.hyp()
        raw = hyp.hypstr if hyp is not None and hyp.hypstr else ""
        if any(w.startswith(GARBAGE_PREFIX) for w in raw.split()):
            _LOGGER.debug("garbage path won: %r", raw)
            return Transcript("", 0.0, (), self.name, 0.0, 0.0, "out_of_grammar")
        text = normalize(raw)
        if not text:
            return Transcript("", 0.0, (), self.name, 0.0, 0.0, "no_speech")
        if text not in self.phrases:  # only background words, or no final state reached
            return Transcript(
                text, 0.0, (Hypothesis(text, 0.0),), self.name, 0.0, 0.0, "out_of_grammar"
            )
        if self._longest_inner_pause_s() > MAX_INNER_PAUSE_S:
            _LOGGER.debug("%r leaves voiced audio between its words unexplained", text)
            return Transcript(
                text, 0.0, (Hypothesis(text, 0.0),), self.name, 0.0, 0.0, "out_of_grammar"
            )
        # The phrase path beat the garbage loop: that decision is the confidence. (The lattice
        # n-best and posterior cost 1-12 s per utterance on a lattice holding the garbage loop,
        # measured; a one-entry n-best keeps latency in budget.)
        return Transcript(text, 1.0, (Hypothesis(text, 1.0),), self.name, 0.0, 0.0, None)


def _is_filler(word: str) -> bool:
    """Silence, noise and null entries of a segmentation (``<sil>``, ``[NOISE]``, ``+BREATH+``)."""
    return word.startswith(("<", "[", "+", "(NULL)"))
