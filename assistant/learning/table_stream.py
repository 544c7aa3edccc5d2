"""The streaming lookup over a pattern table: one live sequence, its suffix keys rolled per command.

``PatternTable.stream`` makes one. A stream feeds its sequence to the table one command at a time
and, when learning, counts the new occurrences as each command arrives (see ``TableStream``); its
lookups (``in_table``, ``best``, ``ranked``) take the pattern of the last ``length`` commands.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from assistant.learning.pattern_keys import _recode

if TYPE_CHECKING:
    from assistant.learning.patterns import PatternTable


class TableStream:
    """One live sequence over a table: rolls the keys of its last 1..max_length commands.

    ``keys[i]`` is the key of the pattern formed by the last ``i + 1`` commands. When learning,
    :meth:`push` counts the new command as the successor of every pattern ending just before it
    and counts the occurrence of every pattern ending at it — with one saving that keeps the
    table small when most long patterns occur only once (a large vocabulary): once a pattern
    ending at the new command has never been seen, neither has any longer one ending there, so
    only that shortest new one is written, and the longer ones are written (with their next
    command) when it recurs, or when the table is saved, copied or asked for every pattern. A
    pattern that recurs is therefore always written, with every count exact; only patterns seen
    once may be held back. (Not with ``min_count=1``, where one occurrence already counts.)
    """

    __slots__ = ("_bits", "_learn", "_stored", "_table", "history", "keys", "length")

    def __init__(self, table: PatternTable, *, learn: bool):
        self._table = table
        self._learn = learn
        self._bits = table.bits_
        self.keys: list[int] = []
        self.length = 0
        self.history: list[int] = []
        """The symbols of this sequence (learning streams only)."""
        self._stored = 0
        """How many of ``keys`` (shortest first) the table holds: the patterns ending at the
        last command that the next one must be counted after."""

    def key_at(self, position: int, length: int, bits: int) -> int:
        """The key of the ``length`` commands of :attr:`history` ending at ``position``."""
        key = 0
        for symbol in self.history[position - length + 1 : position + 1]:
            key = (key << bits) | symbol
        return key

    def push(self, token: str) -> None:
        table = self._table
        symbol = table.vocabulary_.get(token)
        if symbol is None:
            symbol = table._symbol(token, self._learn)
        bits = table.bits_
        old = self.keys
        if bits != self._bits:  # the table re-coded its keys: follow it
            old = [_recode(k, self._bits, bits) for k in old]
            self._bits = bits
        keep = table.max_length - 1
        new = [symbol, *[(k << bits) | symbol for k in (old[:keep] if len(old) > keep else old)]]
        if self._learn:
            history = self.history
            history.append(symbol)
            skip = table.min_length - 1
            successors = table._next
            get = successors.get
            tops = table._top
            for key in old[skip : self._stored]:
                value = get(key)
                if value is None:
                    successors[key] = symbol
                elif value.__class__ is int:
                    successors[key] = {symbol: 2} if value == symbol else {value: 1, symbol: 1}
                else:
                    n = value.get(symbol, 0) + 1
                    value[symbol] = n
                    top = tops.get(key)
                    if top is not None:
                        top[2] += 1
                        if n > top[1] or (n == top[1] and symbol < top[0]):
                            top[0] = symbol
                            top[1] = n
            if not old:
                table.n_sequences_ += 1
            occ = table._occ
            count = occ.get
            stored = len(new)
            if table.min_count > 1:
                pending = table._pending
                for i in range(skip, stored):
                    key = new[i]
                    n = count(key, 0)
                    if n == 0:
                        occ[key] = 1
                        pending[key] = (self, len(history) - 1, i + 1)
                        stored = i + 1
                        break
                    if n == 1 and key in pending:
                        table._materialise(*pending.pop(key))
                    occ[key] = n + 1
            else:
                for key in new[skip:]:
                    occ[key] = count(key, 0) + 1
            self._stored = stored
            table.n_commands_ += 1
        self.keys = new
        self.length += 1

    def in_table(self, length: int) -> bool:
        """Whether the pattern of the last ``length`` commands recurs."""
        if not self._table.min_length <= length <= len(self.keys):
            return False
        return self._table._occ.get(self.keys[length - 1], 0) >= self._table.min_count

    def best(self, length: int) -> tuple[str, float] | None:
        """The most probable next command after the last ``length`` commands, with P; or None."""
        value = self._table._next.get(self.keys[length - 1])
        if value is None:
            return None
        if type(value) is int:
            return self._table.tokens_[value], 1.0
        key = self.keys[length - 1]
        cached = self._table._top.get(key)
        if cached is None:
            top_symbol, top = 0, 0
            total = 0
            for s, n in value.items():
                total += n
                if n > top or (n == top and s < top_symbol):
                    top_symbol, top = s, n
            cached = self._table._top[key] = [top_symbol, top, total]
        return self._table.tokens_[cached[0]], cached[1] / cached[2]

    def ranked(self, length: int, k: int) -> list[tuple[str, float]]:
        """The ``k`` most probable next commands after the last ``length`` commands."""
        value = self._table._next.get(self.keys[length - 1])
        if value is None:
            return []
        if type(value) is int:
            return [(self._table.tokens_[value], 1.0)]
        total = sum(value.values())
        top = sorted(value.items(), key=lambda kv: (-kv[1], kv[0]))[:k]
        return [(self._table.tokens_[s], n / total) for s, n in top]
