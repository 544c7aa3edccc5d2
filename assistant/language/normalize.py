"""Turn raw text (typed, recognized, or bytes off a wire) into the parser's lower-case tokens.

One tokenizer serves the grammar loader and the parser, so a grammar entry and an utterance
are always cut into words the same way. Nothing here raises for any input: invalid UTF-8 is
replaced, control characters and symbols become spaces, and only letters, digits, apostrophes
inside words and clause-breaking punctuation survive.

>>> tokenize("Um, could you MOVE down 3cm?")
['um', ',', 'could', 'you', 'move', 'down', '3', 'cm']
>>> tokenize("rotate left 45°")
['rotate', 'left', '45', 'degrees']
"""

from __future__ import annotations

import logging
import re
import unicodedata

_LOGGER = logging.getLogger(__name__)

BREAK = ","
"""The pseudo-token standing for clause-breaking punctuation (, ; . ! ? and dashes)."""

_TOKEN_RE = re.compile(
    r"[0-9]+(?:[.,][0-9]+)?"  # a written number (ASCII digits), decimals with . or ,
    r"|[^\W\d_]+(?:'[^\W\d_]+)*"  # a word, apostrophes inside (don't, i'm)
    r"|[,;.!?]|\s[-–—]+\s"  # clause breaks
)
_DIGIT_LETTER_RE = re.compile(r"([0-9])([^\W\d_])|([^\W\d_])([0-9])")
_APOSTROPHES = str.maketrans({"’": "'", "‘": "'", "`": "'", "´": "'"})
_SYMBOL_WORDS = (("°", " degrees "), ("%", " percent "), ("&", " and "), ("+", " and "))


def decode(text: str | bytes | bytearray | None) -> str:
    """The text as a ``str``; bytes are UTF-8 with invalid sequences replaced, never raised."""
    if text is None:
        return ""
    if isinstance(text, bytes | bytearray):
        return bytes(text).decode("utf-8", errors="replace")
    if not isinstance(text, str):
        return str(text)
    return text


def _split_digits(match: re.Match[str]) -> str:
    if match.group(1) is not None:
        return f"{match.group(1)} {match.group(2)}"
    return f"{match.group(3)} {match.group(4)}"


def tokenize(text: str) -> list[str]:
    """Lower-case word, number and clause-break tokens of ``text`` (see the module doctest).

    Clause-breaking punctuation becomes ``BREAK``; consecutive breaks collapse into one, and
    breaks at either end are dropped, so ``"!!!!"`` has no tokens at all.
    """
    text = unicodedata.normalize("NFKC", text).casefold().translate(_APOSTROPHES)
    for symbol, word in _SYMBOL_WORDS:
        if symbol in text:
            text = text.replace(symbol, word)
    text = _DIGIT_LETTER_RE.sub(_split_digits, text)
    text = _DIGIT_LETTER_RE.sub(_split_digits, text)  # overlapping pairs ("3cm4")
    tokens: list[str] = []
    for raw in _TOKEN_RE.findall(text):
        token = raw.strip()
        if token in {",", ";", ".", "!", "?"} or token.strip("-–—") == "":
            if tokens and tokens[-1] != BREAK:
                tokens.append(BREAK)
            continue
        tokens.append(token)
    while tokens and tokens[-1] == BREAK:
        tokens.pop()
    return tokens


def words(text: str) -> list[str]:
    """The word tokens of ``text`` without clause breaks: the form grammar entries are kept in."""
    return [t for t in tokenize(text) if t != BREAK]


def spoken(text: str) -> str:
    """``text`` as a recognizer would emit it: lower-case words joined by single spaces."""
    return " ".join(words(text))
