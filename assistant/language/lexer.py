"""Tokens → lexicon items: correct each word fuzzily, then take the longest grammar entries.

Every token is first mapped onto a word the grammar knows: exactly, through a known
mis-recognition (``aliases``), or by fuzzy string similarity (edit distance with adjacent
swaps, rapidfuzz) when it is close enough and not closer to two words of different meaning. Then the
corrected words are cut into the longest entries of the lexicon ("a little more" before
"a little"). Each item keeps the similarity of its words, which the parser turns into the
utterance's confidence. Nothing here decides what the utterance means.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from rapidfuzz import process
from rapidfuzz.distance import OSA, Levenshtein

from assistant.language.grammar import Grammar, Lexeme
from assistant.language.normalize import BREAK

_LOGGER = logging.getLogger(__name__)

TOKEN_MIN_SIMILARITY = 0.75
"""A word is corrected only to a grammar word at least this ``similarity`` (one edit in four
letters: "town" → "down"). Below it, the word stays unknown."""

META_TOKEN_MIN_SIMILARITY = 0.8
"""Stricter for meta words, so everyday words do not turn into "wait" or "stop" ("what")."""

TOKEN_MARGIN = 0.05
"""A correction must beat a runner-up of a different meaning by this much ("loft" is as close
to "left" as to "lift": it stays unknown rather than being guessed). A runner-up that means
nothing alone ("toward", only in "toward me") does not count."""

FILLER_MARGIN = 0.15
"""A word this close to both a filler and a command word is left unknown."""

_CACHE_MAX = 4096
_ARTICLES = frozenset({"a", "an"})
_ASCII_DIGITS = frozenset("0123456789")
_CONTENT_KINDS = frozenset({"dir", "verb", "implied", "grip", "mag", "unit"})
_UNKNOWN = Lexeme("unknown")
_BREAK = Lexeme("break")


@dataclass(frozen=True, slots=True)
class Item:
    """One lexicon entry found in an utterance, or one unknown word."""

    lexeme: Lexeme
    start: int
    """Index of its first token."""
    end: int
    """Index one past its last token."""
    similarity: float
    """0..1: how closely the tokens matched the entry's words (1 exact, 0 unknown)."""
    words: tuple[str, ...]
    """The corrected words that make up the entry."""
    digits: bool = False
    """True for a number written in digits ("3"), which alone takes units like "in"."""
    article: bool = False
    """True when "a" or "an" comes right before it ("an inch": one inch)."""

    @property
    def kind(self) -> str:
        return self.lexeme.kind

    @property
    def value(self) -> object:
        return self.lexeme.value


class Lexer:
    """Corrects and cuts tokens into ``Item``s for one grammar plus a user's taught phrases."""

    def __init__(self, grammar: Grammar, taught: Mapping[tuple[str, ...], Lexeme] | None = None):
        self.grammar = grammar
        self.entries: dict[tuple[str, ...], Lexeme] = dict(grammar.entries)
        self.entries.update(taught or {})
        self.max_words = max(len(k) for k in self.entries)
        single: dict[str, Lexeme] = {k[0]: v for k, v in self.entries.items() if len(k) == 1}
        vocab = {w for key in self.entries for w in key}
        self._vocab_set = frozenset(vocab)
        self._meaning = {w: single.get(w) for w in vocab}
        kinds: dict[str, set[str]] = {}
        for key, lexeme in self.entries.items():
            for w in key:
                kinds.setdefault(w, set()).add(lexeme.kind)
        self._meta_only = frozenset(w for w, k in kinds.items() if k == {"meta"})
        self._content = frozenset(w for w, k in kinds.items() if k & _CONTENT_KINDS)
        # numbers are never guessed: "give" is not "five", and a wrong number is a wrong move
        self._vocab = sorted(w for w, k in kinds.items() if "num" not in k)
        self._cache: dict[str, tuple[tuple[str, ...], float]] = {}

    def is_command_word(self, word: str) -> bool:
        """True for a word the grammar gives a meaning: a direction, verb, magnitude, unit,
        gripper or meta word ("go", "lower", "more"), exactly as written; fillers and the words
        of longer entries only ("toward") are not."""
        return word in self._content or word in self._meta_only

    def _kind(self, word: str) -> str | None:
        """The kind of what ``word`` means alone, None if it only occurs inside longer entries."""
        meaning = self._meaning.get(word)
        return None if meaning is None else meaning.kind

    def correct(self, token: str) -> tuple[tuple[str, ...], float]:
        """The grammar words ``token`` stands for and how similar it is (``()`` if unknown)."""
        if token in self._vocab_set:
            return (token,), 1.0
        alias = self.grammar.aliases.get(token)
        if alias is not None:
            return alias, 1.0
        cached = self._cache.get(token)
        if cached is not None:
            return cached
        result = self._fuzzy(token)
        if len(self._cache) >= _CACHE_MAX:
            self._cache.clear()
        self._cache[token] = result
        return result

    def _fuzzy(self, token: str) -> tuple[tuple[str, ...], float]:
        if len(token) < 3 or token in self.grammar.literal or not token.isalpha():
            return (), 0.0
        found = process.extract(
            token,
            self._vocab,
            scorer=OSA.normalized_similarity,
            limit=6,
            score_cutoff=TOKEN_MIN_SIMILARITY - 0.01,
        )
        candidates = []
        for word, _, _ in found:
            if len(token) == 3 and not (
                len(word) == 4 and word in self._content and _is_subsequence(token, word)
            ):
                continue  # three letters: only a dropped letter of a content word ("dwn")
            score = similarity(token, word)
            floor = META_TOKEN_MIN_SIMILARITY if word in self._meta_only else TOKEN_MIN_SIMILARITY
            if score >= floor:
                candidates.append((score, word))
        if not candidates:
            return (), 0.0
        top = max(score for score, _ in candidates)
        near = {self._kind(w) for score, w in candidates if score >= top - FILLER_MARGIN}
        if "filler" in near and near & _CONTENT_KINDS:
            # "rwist": a garbled "twist" or a garbled "wrist"? A verb must not vanish into a
            # filler, nor a filler turn into a verb: leave it unknown.
            return (), 0.0
        # best first; at equal scores a word that means something alone before one that doesn't
        candidates.sort(key=lambda c: (c[0], self._meaning.get(c[1]) is not None), reverse=True)
        best_score, best = candidates[0]
        for score, word in candidates[1:]:
            if best_score - score >= TOKEN_MARGIN:
                break
            other = self._meaning.get(word)
            if other is not None and other != self._meaning.get(best):
                _LOGGER.debug("%r is as close to %r as to %r: left unknown", token, best, word)
                return (), 0.0
        return (best,), best_score

    def lex(self, tokens: Sequence[str]) -> list[Item]:
        """Cut ``tokens`` into the longest lexicon entries; unknown words become unknown items."""
        corrected: list[tuple[str, float, int, bool]] = []  # word, similarity, token index, digits
        for index, token in enumerate(tokens):
            if token == BREAK:
                corrected.append((BREAK, 1.0, index, False))
                continue
            if token[0] in _ASCII_DIGITS:
                corrected.append((token, 1.0, index, True))
                continue
            said, similarity = self.correct(token)
            if not said:
                corrected.append(("", 0.0, index, False))
            for word in said:
                corrected.append((word, similarity, index, False))
        items: list[Item] = []
        i = 0
        n = len(corrected)
        while i < n:
            word, similarity, index, digits = corrected[i]
            if word == BREAK:
                items.append(Item(_BREAK, index, index + 1, 1.0, (BREAK,)))
                i += 1
                continue
            if digits:
                value = float(word.replace(",", "."))
                items.append(Item(Lexeme("num", value), index, index + 1, 1.0, (word,), True))
                i += 1
                continue
            if not word:
                items.append(Item(_UNKNOWN, index, index + 1, 0.0, ()))
                i += 1
                continue
            for size in range(min(self.max_words, n - i), 0, -1):
                key = tuple(c[0] for c in corrected[i : i + size])
                lexeme = self.entries.get(key)
                if lexeme is not None:
                    part = corrected[i : i + size]
                    weight = sum(len(c[0]) for c in part) or 1
                    sim = sum(c[1] * len(c[0]) for c in part) / weight
                    article = i > 0 and corrected[i - 1][0] in _ARTICLES
                    items.append(
                        Item(lexeme, part[0][2], part[-1][2] + 1, sim, key, False, article)
                    )
                    i += size
                    break
            else:  # a known word that only occurs inside longer entries ("clock" of "clock wise")
                items.append(Item(_UNKNOWN, index, index + 1, 0.0, (word,)))
                i += 1
        return items


def similarity(token: str, word: str) -> float:
    """0..1: one minus the edits from ``token`` to ``word`` over the longer length, a swap of two
    adjacent letters costing half an edit (the commonest typo: "mvoe", "littel").

    >>> similarity("mvoe", "move"), similarity("town", "down"), similarity("dwn", "down")
    (0.875, 0.75, 0.75)
    """
    longest = max(len(token), len(word)) or 1
    osa = OSA.distance(token, word)
    swaps = Levenshtein.distance(token, word) - osa
    return 1.0 - (osa - 0.5 * swaps) / longest if swaps > 0 else 1.0 - osa / longest


def _is_subsequence(short: str, long: str) -> bool:
    it = iter(long)
    return all(ch in it for ch in short)
