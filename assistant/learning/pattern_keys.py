"""Pattern keys: a run of commands packed into one ``int``, ``bits`` per command symbol.

A key holds each command of a pattern as a ``bits``-bit symbol (1-based), the most recent in the
low bits; the all-ones symbol stands for a command the table has never seen. ``PatternTable``
chooses the width (``bits_``) and re-codes its keys when its vocabulary outgrows it; a
``TableStream`` follows.
"""

from __future__ import annotations

MIN_BITS = 4
"""Fewest bits per command in a pattern key (14 distinct commands: the twelve primitives fit)."""
STREAM_BITS = 16
"""Bits per command of a table that starts empty and learns as it goes (65 534 commands), so a
growing vocabulary never makes it re-code every key it holds."""
MAX_BITS = 24
"""A table holds at most 2**24 - 2 distinct commands."""


def _sentinel(bits: int) -> int:
    """The symbol of a command the table has never seen (a frozen stream does not add it)."""
    return (1 << bits) - 1


def _bits_for(n_tokens: int) -> int:
    """Bits per command for ``n_tokens`` distinct commands plus the unknown symbol.

    >>> _bits_for(12), _bits_for(15), _bits_for(1000)
    (4, 5, 10)
    """
    return max(MIN_BITS, (n_tokens + 1).bit_length())


def _recode(key: int, old_bits: int, new_bits: int) -> int:
    """The same pattern's key with ``new_bits`` per symbol (unknown stays unknown)."""
    mask = (1 << old_bits) - 1
    old_unknown, new_unknown = mask, _sentinel(new_bits)
    symbols = []
    while key:
        symbol = key & mask
        symbols.append(new_unknown if symbol == old_unknown else symbol)
        key >>= old_bits
    out = 0
    for symbol in reversed(symbols):
        out = (out << new_bits) | symbol
    return out
