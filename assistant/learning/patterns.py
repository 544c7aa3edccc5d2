"""Phase I's pattern table: command sequences of length 2..12 that recur, with next-command counts.

Definitions (paper III-A; DESIGN.md, "The learner"):

- A *pattern* is a run of ``min_length``..``max_length`` consecutive commands inside one recorded
  sequence (a session); runs never cross from one sequence into the next.
- A pattern *recurs*, and so is *in the table*, when it occurs at least ``min_count`` (2) times
  across everything learned so far, counting every occurrence (including one at the very end of a
  sequence, which has no next command). The paper's 616 patterns are counted this way.
- Each pattern's *distribution* over the next command comes from the occurrences that have a
  next command: P(next = x | pattern) = count(pattern, x) / count(pattern, any).

The table is incremental: :class:`TableStream` feeds a live sequence one command at a time and,
when learning, counts the new occurrences as each command arrives, so a table updated command by
command equals one fitted on the finished sequences. ``fit`` is ``partial_fit`` per sequence.

Ties between equally frequent next commands go to the command the table saw first.

Speed and size: a pattern is keyed by one Python ``int`` (each command a ``bits_``-bit symbol,
the most recent in the low bits; ``fit`` and ``load`` choose ``bits_`` for the vocabulary they
know, a table that starts empty and learns command by command takes ``STREAM_BITS``, and only a
vocabulary outgrowing the width re-codes every key, to at least ``STREAM_BITS``), so the live
stream rolls its suffix keys with one shift-or per length instead of slicing tuples; a pattern
seen with one successor stores that successor as a bare ``int`` and becomes a ``{successor:
count}`` dict only on its second successor occurrence, and a looked-up pattern's best successor
is cached and kept up to date, so no lookup scans a long successor dict. ``fit`` counts with
numpy when the keys fit in 64 bits (the twelve primitives do) and gives exactly the table that
command-by-command learning gives.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

from assistant.errors import NotFittedError
from assistant.learning.model_files import model_error, read_model, write_model
from assistant.learning.pattern_keys import MAX_BITS, STREAM_BITS, _bits_for, _recode, _sentinel
from assistant.learning.table_stream import TableStream

_LOGGER = logging.getLogger(__name__)

FORMAT = "grasp-assistant/pattern-table"
FORMAT_VERSION = 1


class PatternTable:
    """Recurring command patterns and their next-command distributions (paper III-A).

    Args:
        min_length: shortest pattern (the paper: 2).
        max_length: longest pattern (the paper: 12).
        min_count: occurrences for a pattern to recur and be in the table (2).

    Learned attributes (set by ``fit``/``partial_fit``/``load``):
        vocabulary_: command -> symbol (1-based).
        tokens_: symbol -> command (``tokens_[0]`` unused).
        n_sequences_: sequences learned.
        n_commands_: commands learned.
    """

    def __init__(self, *, min_length: int = 2, max_length: int = 12, min_count: int = 2):
        self.min_length = min_length
        self.max_length = max_length
        self.min_count = min_count

    # -- learning ---------------------------------------------------------------------------

    def _validate(self) -> None:
        if not 1 <= self.min_length <= self.max_length:
            raise ValueError(
                "expected 1 <= min_length <= max_length, actually: "
                f"min_length={self.min_length!r}, max_length={self.max_length!r}"
            )
        if self.min_count < 1:
            raise ValueError(f"expected min_count >= 1, actually: {self.min_count!r}")

    def _initialise(self, bits: int = STREAM_BITS) -> None:
        self._validate()
        self.vocabulary_: dict[str, int] = {}
        self.tokens_: list[str] = [""]
        self.bits_ = bits
        self.n_sequences_ = 0
        self.n_commands_ = 0
        self._occ: dict[int, int] = {}
        self._next: dict[int, int | dict[int, int]] = {}
        self._top: dict[int, list[int]] = {}
        """Cache: key -> [best successor, its count, all successor counts], kept up to date by
        learning once a lookup has filled it, so a lookup never scans a long successor dict."""
        self._pending: dict[int, tuple[TableStream, int, int]] = {}
        """The shortest pattern seen once at a position -> (its stream, position, length): the
        longer patterns ending there are written only if it recurs (see ``TableStream``)."""

    def copy(self) -> PatternTable:
        """An independent copy (same parameters and counts) that can learn on its own."""
        self._check_fitted()
        self._complete()
        other = PatternTable(
            min_length=self.min_length, max_length=self.max_length, min_count=self.min_count
        )
        other.vocabulary_ = dict(self.vocabulary_)
        other.tokens_ = list(self.tokens_)
        other.bits_ = self.bits_
        other.n_sequences_ = self.n_sequences_
        other.n_commands_ = self.n_commands_
        other._occ = dict(self._occ)
        other._next = {k: v if type(v) is int else dict(v) for k, v in self._next.items()}
        other._top = {}
        other._pending = {}
        return other

    def clear(self) -> PatternTable:
        """Forget everything learned (the online table between objects/users); returns self."""
        self._initialise()
        return self

    def fit(self, sequences: Iterable[Sequence[str]]) -> PatternTable:
        """Learn the table from scratch from ``sequences`` (each a list of commands)."""
        sequences = [list(s) for s in sequences]
        self._initialise(_bits_for(len({t for s in sequences for t in s})))
        for sequence in sequences:
            for token in sequence:
                self._symbol(token, learn=True)
        if self.bits_ * self.max_length <= 64:
            from assistant.learning._batch import count_into

            count_into(self, sequences)
            return self
        for sequence in sequences:
            self.partial_fit(sequence)
        return self

    def partial_fit(self, sequence: Sequence[str]) -> PatternTable:
        """Add one finished sequence to the table (the offline table's extension)."""
        if not self.is_fitted:
            self._initialise()
        stream = self.stream(learn=True)
        for token in sequence:
            stream.push(token)
        return self

    @property
    def is_fitted(self) -> bool:
        return hasattr(self, "vocabulary_")

    def _check_fitted(self) -> None:
        if not self.is_fitted:
            raise NotFittedError(
                "this PatternTable is not fitted yet; call fit(sequences) or load(path) first"
            )

    def stream(self, *, learn: bool = True) -> TableStream:
        """A live sequence over this table; ``learn=False`` looks up without changing counts."""
        if not self.is_fitted:
            self._initialise()
        return TableStream(self, learn=learn)

    def _symbol(self, token: str, learn: bool) -> int:
        symbol = self.vocabulary_.get(token)
        if symbol is not None:
            return symbol
        if not learn:
            return _sentinel(self.bits_)
        symbol = len(self.tokens_)
        if symbol >= _sentinel(self.bits_):
            if self.bits_ >= MAX_BITS:
                raise ValueError(
                    f"a pattern table holds at most {_sentinel(MAX_BITS) - 1} distinct "
                    f"commands; {token!r} would be one more"
                )
            self._rekey(min(max(2 * self.bits_, STREAM_BITS), MAX_BITS))
        self.vocabulary_[token] = symbol
        self.tokens_.append(token)
        return symbol

    def _complete(self) -> None:
        """Write every pattern still held back (see ``TableStream``): the table becomes exact."""
        pending = self._pending
        while pending:
            _, item = pending.popitem()
            self._materialise(*item)

    def _materialise(self, stream: TableStream, position: int, length: int) -> None:
        """Write the patterns longer than ``length`` that end at ``position`` of ``stream``.

        Each occurred once (there), and is followed by the stream's next command if it has one.
        """
        history = stream.history
        bits = self.bits_
        key = stream.key_at(position, length, bits)
        occ = self._occ
        following = history[position + 1] if position + 1 < len(history) else None
        for n in range(length + 1, min(self.max_length, position + 1) + 1):
            key |= history[position - n + 1] << (bits * (n - 1))
            occ[key] = occ.get(key, 0) + 1
            if following is not None:
                self._add_successor(key, following)
        if following is None:
            stream._stored = len(stream.keys)  # its next command follows all of them

    def _add_successor(self, key: int, symbol: int) -> None:
        successors = self._next
        value = successors.get(key)
        if value is None:
            successors[key] = symbol
        elif type(value) is int:
            successors[key] = {symbol: 2} if value == symbol else {value: 1, symbol: 1}
        else:
            value[symbol] = value.get(symbol, 0) + 1
            self._top.pop(key, None)

    def _rekey(self, bits: int) -> None:
        """Re-code every key with ``bits`` per symbol (the vocabulary outgrew the old width)."""
        self._complete()
        old = self.bits_
        self._occ = {_recode(k, old, bits): n for k, n in self._occ.items()}
        self._next = {_recode(k, old, bits): v for k, v in self._next.items()}
        self._top = {}
        self.bits_ = bits
        _LOGGER.debug("pattern keys re-coded from %d to %d bits per command", old, bits)

    # -- looking up -------------------------------------------------------------------------

    def _key(self, pattern: Sequence[str]) -> int | None:
        key = 0
        for token in pattern:
            symbol = self.vocabulary_.get(token)
            if symbol is None:
                return None
            key = (key << self.bits_) | symbol
        return key

    def _decode(self, key: int) -> tuple[str, ...]:
        bits = self.bits_
        mask = (1 << bits) - 1
        out: list[str] = []
        while key:
            symbol = key & mask
            out.append("?" if symbol == mask else self.tokens_[symbol])
            key >>= bits
        return tuple(reversed(out))

    def occurrences(self, pattern: Sequence[str]) -> int:
        """How many times ``pattern`` occurred in what was learned (0 if never)."""
        self._check_fitted()
        self._complete()
        key = self._key(pattern)
        return 0 if key is None else self._occ.get(key, 0)

    def __contains__(self, pattern: object) -> bool:
        """True when ``pattern`` (a sequence of commands) recurs, i.e. is in the table."""
        if not isinstance(pattern, Sequence) or isinstance(pattern, str):
            return False
        if not self.min_length <= len(pattern) <= self.max_length:
            return False
        return self.occurrences(pattern) >= self.min_count

    def next_counts(self, pattern: Sequence[str]) -> dict[str, int]:
        """Counts of the command that followed ``pattern``, most frequent first."""
        self._check_fitted()
        key = self._key(pattern)
        return {} if key is None else self._counts_of(key)

    def distribution(self, pattern: Sequence[str]) -> dict[str, float]:
        """P(next | pattern), most probable first; empty when the pattern is not in the table."""
        if pattern not in self:
            return {}
        counts = self.next_counts(pattern)
        total = sum(counts.values())
        return {token: n / total for token, n in counts.items()}

    def _counts_of(self, key: int) -> dict[str, int]:
        value = self._next.get(key)
        if value is None:
            return {}
        if isinstance(value, int):
            return {self.tokens_[value]: 1}
        ranked = sorted(value.items(), key=lambda kv: (-kv[1], kv[0]))
        return {self.tokens_[s]: n for s, n in ranked}

    @property
    def n_patterns_(self) -> int:
        """Patterns in the table (recurring, of length min_length..max_length)."""
        self._check_fitted()
        threshold = self.min_count
        return sum(1 for n in self._occ.values() if n >= threshold)

    def patterns(self, *, recurring: bool = True) -> Iterator[tuple[tuple[str, ...], int]]:
        """(pattern, occurrences) pairs; only the recurring ones unless ``recurring=False``."""
        self._check_fitted()
        if not recurring:
            self._complete()
        threshold = self.min_count if recurring else 1
        for key, n in self._occ.items():
            if n >= threshold:
                yield self._decode(key), n

    def length_histogram(self) -> dict[int, int]:
        """Recurring patterns per length (the paper found three of length 12)."""
        hist: dict[int, int] = {}
        for pattern, _ in self.patterns():
            hist[len(pattern)] = hist.get(len(pattern), 0) + 1
        return dict(sorted(hist.items()))

    # -- saving -----------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready form holding every observed pattern (so learning can continue exactly)."""
        self._check_fitted()
        self._complete()
        rows = []
        for key, n in self._occ.items():
            counts = self._counts_of(key)
            rows.append([list(self._decode(key)), n, counts])
        rows.sort(key=lambda r: (len(r[0]), r[0]))
        return {
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "params": {
                "min_length": self.min_length,
                "max_length": self.max_length,
                "min_count": self.min_count,
            },
            "n_sequences": self.n_sequences_,
            "n_commands": self.n_commands_,
            "n_patterns": self.n_patterns_,
            "tokens": self.tokens_[1:],
            "patterns": rows,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PatternTable:
        if data.get("format") != FORMAT:
            raise ValueError(f"expected a {FORMAT!r} document, actually: {data.get('format')!r}")
        if int(data.get("version", 0)) > FORMAT_VERSION:
            raise ValueError(f"pattern table version {data.get('version')!r} is newer than ours")
        table = cls(**data["params"])
        table._initialise(_bits_for(len(data["tokens"])))
        for token in data["tokens"]:
            table._symbol(str(token), learn=True)
        table.n_sequences_ = int(data.get("n_sequences", 0))
        table.n_commands_ = int(data.get("n_commands", 0))
        for pattern, n, counts in data["patterns"]:
            key = table._key(pattern)
            if key is None:
                raise ValueError(f"pattern {pattern!r} uses a command missing from 'tokens'")
            table._occ[key] = int(n)
            if counts:
                table._next[key] = {table.vocabulary_[t]: int(c) for t, c in counts.items()}
        return table

    def save(self, path: Path | str) -> Path:
        """Write the table as JSON (never pickle); returns the path."""
        path = write_model(path, self.to_dict(), compact=True)
        _LOGGER.info("pattern table saved to %s (%d patterns)", path, self.n_patterns_)
        return path

    @classmethod
    def load(cls, path: Path | str) -> PatternTable:
        """Read a table written by :meth:`save`.

        Raises:
            ModelMissing: the file does not exist or is not a pattern table.
        """
        data = read_model(path, "pattern table")
        try:
            return cls.from_dict(data)
        except (ValueError, KeyError, TypeError) as e:
            raise model_error(path, "pattern table", e) from e

    def __repr__(self) -> str:
        return (
            f"PatternTable(min_length={self.min_length}, max_length={self.max_length}, "
            f"min_count={self.min_count})"
        )
