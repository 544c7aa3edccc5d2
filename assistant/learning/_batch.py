"""Counting a whole corpus into a pattern table with numpy (``PatternTable.fit``'s fast path).

For each pattern length L the keys of all windows of L commands are built at once (a shift-or
per length on a uint64 array), windows that would cross from one sequence into the next are
masked out, and ``np.unique`` / a lexsort count the occurrences and the (pattern, next command)
pairs. The result is written into the table's dicts in exactly the form command-by-command
learning produces, so the two paths give equal tables (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from assistant.learning.patterns import PatternTable


def count_into(table: PatternTable, sequences: Sequence[Sequence[str]]) -> None:
    """Count ``sequences`` into an empty ``table`` whose symbols are already assigned."""
    if table._occ or table._next:
        raise ValueError("count_into fills an empty table only")
    lengths = np.fromiter((len(s) for s in sequences), dtype=np.int64, count=len(sequences))
    total = int(lengths.sum())
    if total == 0:
        return
    vocabulary = table.vocabulary_
    symbols = np.fromiter(
        (vocabulary[t] for s in sequences for t in s), dtype=np.uint64, count=total
    )
    # position of each command inside its own sequence, and that sequence's length
    starts = np.repeat(np.cumsum(lengths) - lengths, lengths)
    position = np.arange(total, dtype=np.int64) - starts
    own_length = np.repeat(lengths, lengths)
    remaining = own_length - position  # commands from this one to the end of its sequence

    bits = np.uint64(table.bits_)
    occ = table._occ
    successors = table._next
    keys = symbols.copy()  # keys[i]: the window of the current length starting at i
    for length in range(2, table.max_length + 1):
        n = total - length + 1
        if n <= 0:
            break
        keys = (keys[:n] << bits) | symbols[length - 1 : length - 1 + n]
        if length < table.min_length:
            continue
        valid = remaining[:n] >= length
        window_keys = keys[valid]
        unique, counts = np.unique(window_keys, return_counts=True)
        occ.update(zip(unique.tolist(), counts.tolist(), strict=True))  # lengths never collide
        # windows followed by a command of the same sequence
        idx = np.nonzero(remaining[:n] > length)[0]
        if idx.size == 0:
            continue
        pattern = keys[idx]
        following = symbols[idx + length]
        order = np.lexsort((following, pattern))
        pattern, following = pattern[order], following[order]
        change = np.ones(pattern.size, dtype=bool)
        change[1:] = (pattern[1:] != pattern[:-1]) | (following[1:] != following[:-1])
        first = np.nonzero(change)[0]
        pair_counts = np.diff(np.append(first, pattern.size))
        _merge(successors, pattern[first], following[first], pair_counts)
    table.n_commands_ += total
    table.n_sequences_ += int(np.count_nonzero(lengths))


def _merge(
    successors: dict[int, int | dict[int, int]],
    patterns: np.ndarray,
    following: np.ndarray,
    counts: np.ndarray,
) -> None:
    """Fold sorted unique (pattern, next, count) rows of one length into the successor dict.

    Patterns of different lengths never share a key, so every key here is new: a pattern seen
    with one successor once becomes a bare ``int``, any other a ``{successor: count}`` dict.
    """
    n = patterns.size
    if n == 0:
        return
    new_group = np.ones(n, dtype=bool)
    new_group[1:] = patterns[1:] != patterns[:-1]
    starts = np.flatnonzero(new_group)
    sizes = np.diff(np.append(starts, n))
    single = starts[(sizes == 1) & (counts[starts] == 1)]
    successors.update(zip(patterns[single].tolist(), following[single].tolist(), strict=True))
    keys, nexts, ns = patterns.tolist(), following.tolist(), counts.tolist()
    multi = ~((sizes == 1) & (counts[starts] == 1))
    for a, size in zip(starts[multi].tolist(), sizes[multi].tolist(), strict=True):
        b = a + size
        successors[keys[a]] = dict(zip(nexts[a:b], ns[a:b], strict=True))
