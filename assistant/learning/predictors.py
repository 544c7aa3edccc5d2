"""Next-command predictors behind one small protocol: the paper's algorithm, back-off, frequency.

Every predictor is driven the same way, one sequence (session) at a time::

    p.reset()                      # a new sequence starts (the context is cleared, knowledge kept)
    for command in sequence:
        guess = p.predict()        # Prediction | None, before the command is known
        p.observe(command)         # the actual command: score elsewhere, then update

``forget()`` drops everything learned (the *online* table, cleared between objects/users); not
calling it keeps and extends the knowledge (the *offline* table). With ``learn=False`` a
predictor only looks up what it was given (a frozen table).

- :class:`PaperPredictor` is section III-A literally: the prediction pattern C starts with the
  first two commands; after each command C is extended with it (right or wrong); C is cleared when
  it is not in the table or grows past ``max_length``, and the *next* command starts a new C,
  which is looked up only once it again holds ``min_length`` commands. It predicts the most
  probable next command of C when that probability is at least the threshold.
- :class:`BackoffPredictor` (beyond the paper, PPM-style): every recurring suffix of the
  history, single commands included, offers its best next command and the most probable after
  Witten-Bell smoothing wins; the most frequent command when none recurs; it never clears.
- :class:`FrequencyPredictor`: the paper's "Other findings" baseline, the most frequent command
  learned so far, with its relative frequency as the probability.
- ``ipam`` (:class:`assistant.learning.ipam.IpamPredictor`): Davison & Hirsh's first-order
  table with decay, the usual baseline for command-line prediction.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from assistant.learning.patterns import PatternTable
from assistant.learning.table_stream import TableStream

_LOGGER = logging.getLogger(__name__)

PREDICTOR_NAMES: tuple[str, ...] = ("paper", "backoff", "frequency", "ipam")
BLEND_ORDERS = 6
"""How many suffixes, the longest recurring one down, the back-off predictor weighs."""
BACKOFF_MAX_LENGTH = 6
"""The longest context of the back-off predictor's own table: longer ones win nothing on
shell-like traces (top-1 0.470 at 6, 0.468 at 12) and cost a third more per command."""


@dataclass(frozen=True, slots=True)
class Prediction:
    """A predicted next command."""

    command: str
    probability: float
    """P(command | context) from the learned counts, 0..1."""
    pattern_length: int | None = None
    """Length of the pattern the prediction came from; None for the frequency baseline."""


@runtime_checkable
class Predictor(Protocol):
    """What ``learn evaluate``, the experiments and the intent engine drive."""

    name: str
    threshold: float | None

    def reset(self) -> None:
        """Start a new sequence: clear the context, keep the knowledge."""

    def forget(self) -> None:
        """Drop all learned knowledge (the online table's clear)."""

    def predict(self) -> Prediction | None:
        """The next command if the predictor is confident enough (``p >= threshold``)."""

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        """Up to ``k`` candidates for the next command, best first, ignoring the threshold."""

    def observe(self, command: str) -> None:
        """The command the user actually gave: update the context (and learn, if learning)."""


class _TablePredictor:
    """Shared plumbing of the two pattern-table predictors."""

    name = "table"

    def __init__(
        self,
        table: PatternTable | None = None,
        *,
        threshold: float | None = 0.7,
        learn: bool = True,
        strict: bool = False,
    ):
        self.table = PatternTable() if table is None else table
        self.threshold = threshold
        self.learn = learn
        self.strict = strict
        self._stream: TableStream = self.table.stream(learn=learn)

    def reset(self) -> None:
        self._stream = self.table.stream(learn=self.learn)

    def forget(self) -> None:
        self.table.clear()
        self.reset()

    def _length(self) -> int:
        """Length of the pattern to predict from; 0 when there is none."""
        raise NotImplementedError

    def predict(self) -> Prediction | None:
        length = self._length()
        if length == 0:
            return None
        best = self._stream.best(length)
        if best is None:
            return None
        command, probability = best
        t = self.threshold
        if t is not None and (probability <= t if self.strict else probability < t):
            return None
        return Prediction(command, probability, length)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        length = self._length()
        return self._stream.ranked(length, k) if length else []


class PaperPredictor(_TablePredictor):
    """The prediction algorithm of paper III-A, literally (see the module docstring).

    Args:
        table: the pattern table to look up (and extend, when ``learn``); a new empty one if None.
        threshold: the paper's t (0.3..0.8); None predicts whenever C has a distribution.
        learn: extend the table with every observed command (the paper's incremental tables).
        strict: predict only when p > t (the paper's Phase II filter: "greater than 70%");
            by default p >= t.

    ``pattern`` is the current prediction pattern C.
    """

    name = "paper"

    def __init__(
        self,
        table: PatternTable | None = None,
        *,
        threshold: float | None = 0.7,
        learn: bool = True,
        strict: bool = False,
    ):
        super().__init__(table, threshold=threshold, learn=learn, strict=strict)
        self._c = 0

    def reset(self) -> None:
        super().reset()
        self._c = 0

    @property
    def pattern_length(self) -> int:
        """Length of C (0 when cleared)."""
        return self._c

    @property
    def pattern(self) -> tuple[str, ...]:
        """The current prediction pattern C, oldest command first."""
        if self._c == 0:
            return ()
        return self.table._decode(self._stream.keys[self._c - 1])

    def observe(self, command: str) -> None:
        self._stream.push(command)
        table = self.table
        c = self._c + 1
        if c > table.max_length or (c >= table.min_length and not self._stream.in_table(c)):
            c = 0  # cleared: the next command starts a new C
        self._c = c

    def _length(self) -> int:
        return self._c if self._c >= self.table.min_length else 0


class BackoffPredictor(_TablePredictor):
    """Blends the suffixes of the history that are in the table; never clears (PPM-style).

    Every suffix of the history that recurs — the longest one down to single commands, when the
    table holds patterns of one command (its own table does: ``min_length=1``, up to
    ``BACKOFF_MAX_LENGTH``), at most ``BLEND_ORDERS`` of them — offers its most
    probable next command, and the one most probable after Witten-Bell smoothing wins: a
    context seen ``n`` times with ``u`` different successors gives its best, seen ``c`` times,
    ``c / (n + u)``, so a long context seen twice does not outvote a short one seen a hundred
    times. With no recurring suffix it falls back to the most frequent command (order 0).

    The longest recurring suffix is followed as commands come: it can grow by at most one
    command per command (a longer one would contain a suffix one shorter that did not recur),
    so finding it costs a lookup or two, not one per length.
    """

    name = "backoff"

    def __init__(
        self,
        table: PatternTable | None = None,
        *,
        threshold: float | None = 0.7,
        learn: bool = True,
        strict: bool = False,
    ):
        if table is None:
            table = PatternTable(min_length=1, max_length=BACKOFF_MAX_LENGTH)
        super().__init__(table, threshold=threshold, learn=learn, strict=strict)
        self._frequency = FrequencyPredictor(threshold=None, learn=learn)
        self._longest = 0
        self._choice: tuple[str, float, int, float] | None = None

    def reset(self) -> None:
        super().reset()
        self._longest = 0
        self._choice = None

    def forget(self) -> None:
        super().forget()
        self._frequency.forget()

    def observe(self, command: str) -> None:
        stream = self._stream
        stream.push(command)
        self._frequency.observe(command)
        table = self.table
        minimum = table.min_length
        keys = stream.keys
        occ = table._occ
        recurs = table.min_count
        length = min(max(self._longest + 1, minimum), len(keys))
        while length >= minimum and occ.get(keys[length - 1], 0) < recurs:
            length -= 1
        self._longest = length if length >= minimum else 0
        self._choice = None

    def _choose(self) -> tuple[str, float, int, float] | None:
        """(command, smoothed score, context length, P) of the best suffix; cached per command."""
        if self._choice is not None or self._longest == 0:
            return self._choice
        stream = self._stream
        keys = stream.keys
        successors = self.table._next
        tops = self.table._top
        best_score = -1.0
        best_length = 0
        shortest = max(self.table.min_length, self._longest - BLEND_ORDERS + 1)
        for length in range(self._longest, shortest - 1, -1):
            value = successors.get(keys[length - 1])
            if value is None:
                continue
            if value.__class__ is int:
                score = 0.5  # seen once, followed once: 1 / (1 + 1)
            else:
                top = tops.get(keys[length - 1])
                if top is None:
                    stream.best(length)  # fills the cache
                    top = tops[keys[length - 1]]
                score = top[1] / (top[2] + len(value))
            if score > best_score:
                best_score, best_length = score, length
        if best_length == 0:
            return None
        command, probability = stream.best(best_length)  # type: ignore[misc]
        self._choice = (command, best_score, best_length, probability)
        return self._choice

    def _length(self) -> int:
        choice = self._choose()
        return 0 if choice is None else choice[2]

    def predict(self) -> Prediction | None:
        choice = self._choose()
        if choice is None:
            guess = self._frequency.predict()
            if guess is None:
                return None
            command, probability, length = guess.command, guess.probability, 0
        else:
            command, _, length, probability = choice
        t = self.threshold
        if t is not None and (probability <= t if self.strict else probability < t):
            return None
        return Prediction(command, probability, length)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        """The chosen suffix's candidates, then shorter suffixes', then the most frequent."""
        out: list[tuple[str, float]] = []
        seen: set[str] = set()
        choice = self._choose()
        lengths = [] if choice is None else [choice[2]]
        lengths += [n for n in range(self._longest, self.table.min_length - 1, -1)]
        for length in lengths:
            for command, p in self._stream.ranked(length, k):
                if command not in seen:
                    seen.add(command)
                    out.append((command, p))
            if len(out) >= k:
                return out[:k]
        for command, p in self._frequency.ranked(k):
            if command not in seen:
                seen.add(command)
                out.append((command, p))
        return out[:k]


class FrequencyPredictor:
    """The frequency baseline: the most frequent command so far, P = its relative frequency.

    The three most frequent commands are kept as the counts grow (only the observed command's
    count changes, so only it can move up), so a prediction never scans the counts.
    """

    name = "frequency"

    def __init__(self, *, threshold: float | None = None, learn: bool = True):
        self.threshold = threshold
        self.learn = learn
        self.forget()

    def reset(self) -> None:
        """A new sequence changes nothing: frequencies are context-free."""

    def forget(self) -> None:
        self.counts_: dict[str, int] = {}
        self._total = 0
        self._top: list[str] = []
        """The most frequent commands, best first; ties go to the command seen first."""
        self._first: dict[str, int] = {}
        """Command -> the order it was first seen in (the ties' rule)."""

    def fit(self, sequences: Iterable[Sequence[str]]) -> FrequencyPredictor:
        self.forget()
        for sequence in sequences:
            for command in sequence:
                self._count(command)
        return self

    def _count(self, command: str) -> None:
        counts = self.counts_
        first = self._first
        n = counts.get(command, 0) + 1
        if n == 1:
            first[command] = len(first)
        counts[command] = n
        self._total += 1
        top = self._top
        if command in top:
            top.remove(command)
        elif len(top) >= _TOP and n <= counts[top[-1]]:
            return
        i = 0
        while i < len(top) and (
            counts[top[i]] > n or (counts[top[i]] == n and first[top[i]] < first[command])
        ):
            i += 1
        top.insert(i, command)
        del top[_TOP:]

    def predict(self) -> Prediction | None:
        if not self._total:
            return None
        command = self._top[0]
        probability = self.counts_[command] / self._total
        if self.threshold is not None and probability < self.threshold:
            return None
        return Prediction(command, probability, None)

    def ranked(self, k: int = 3) -> list[tuple[str, float]]:
        if not self._total:
            return []
        if k <= _TOP:
            top = self._top[:k]
        else:
            top = sorted(self.counts_, key=lambda c: (-self.counts_[c], self._first[c]))[:k]
        return [(command, self.counts_[command] / self._total) for command in top]

    def observe(self, command: str) -> None:
        if self.learn:
            self._count(command)


_TOP = 3
"""How many of the most frequent commands the frequency baseline keeps at hand."""


def make_predictor(
    name: str,
    *,
    threshold: float | None = None,
    table: PatternTable | None = None,
    learn: bool = True,
) -> Predictor:
    """Build a predictor by name (``paper``, ``backoff``, ``frequency``, ``ipam``)."""
    if name == "paper":
        return PaperPredictor(table, threshold=threshold, learn=learn)
    if name == "backoff":
        return BackoffPredictor(table, threshold=threshold, learn=learn)
    if name == "frequency":
        return FrequencyPredictor(threshold=threshold, learn=learn)
    if name == "ipam":
        from assistant.learning.ipam import IpamPredictor

        return IpamPredictor(threshold=threshold, learn=learn)
    raise ValueError(f"expected one of {PREDICTOR_NAMES}, actually: {name!r}")
