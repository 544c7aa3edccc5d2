"""The phrases a recognizer is constrained to, and their finite-state grammar (FSG) form.

The list comes from the command grammar (``grammar/``) plus the phrases a user taught, so the
recognizer can only ever hear something the parser accepts, or one of the few phrases the parser
refuses with a reason (an amount beyond the caps, ``Grammar.refused_phrases``), which it must be
able to hear so as not to hear a nearby command instead. For PocketSphinx the list becomes its
minimal word automaton (``to_fsg``), far smaller than a flat list of thousands of alternatives.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Callable, Iterable

_LOGGER = logging.getLogger(__name__)

_WORD = re.compile(r"^[^\W\d_][^\W\d_']*(?:'[^\W\d_]+)*$")
"""A word: letters of any script (a Korean test model's phrases too), inner apostrophes allowed."""


def normalize(text: str) -> str:
    """Lower-case words separated by single spaces, punctuation other than apostrophes removed.

    >>> normalize("  Move DOWN, a little! ")
    'move down a little'
    >>> normalize("don't  stop_now 3")
    "don't stop now"
    """
    cleaned = re.sub(r"[^\w' ]|[\d_]", " ", text.lower())
    return " ".join(w.strip("'") for w in cleaned.split() if w.strip("'"))


def grammar_phrases(extra: Iterable[str] = ()) -> list[str]:
    """Every utterance the grammar accepts, plus ``extra`` (taught phrases), then the phrases
    it refuses with a reason (``Grammar.refused_phrases``); normalized, unique.

    Raises:
        GrammarError: the grammar files are broken (from ``load_grammar``).
    """
    from assistant.language.grammar import load_grammar

    extra = [normalize(p) for p in extra]
    grammar = load_grammar()
    phrases = grammar.phrases(extra=tuple(p for p in extra if p))
    return unique_phrases(phrases + grammar.refused_phrases())


def stop_phrases() -> list[str]:
    """The phrasings of "stop" in the grammar (``grammar/meta.toml``), canonical first.

    Raises:
        GrammarError: the grammar files are broken (from ``load_grammar``).
    """
    from assistant.language.grammar import load_grammar

    return unique_phrases(load_grammar().meta_phrases("stop"))


def user_phrases(user: str | None) -> list[str]:
    """The phrases ``user`` taught (empty for no user)."""
    if not user:
        return []
    from assistant.language.phrasebook import PhraseBook

    return sorted(PhraseBook.load(user).phrases())


def unique_phrases(phrases: Iterable[str]) -> list[str]:
    """Normalize, drop empties and duplicates, keep the first order seen."""
    seen: dict[str, None] = {}
    for p in phrases:
        n = normalize(p)
        if n and all(_WORD.match(w) for w in n.split()):
            seen.setdefault(n, None)
    return list(seen)


def split_pronounceable(
    phrases: Iterable[str], lookup: Callable[[str], str | None]
) -> tuple[list[str], set[str]]:
    """Keep the phrases whose every word has a pronunciation; return them and the missing words."""
    known: dict[str, bool] = {}
    kept: list[str] = []
    missing: set[str] = set()
    for phrase in phrases:
        ok = True
        for w in phrase.split():
            if w not in known:
                known[w] = lookup(w) is not None
            if not known[w]:
                missing.add(w)
                ok = False
        if ok:
            kept.append(phrase)
    return kept, missing


def _trie(phrases: Iterable[str]) -> dict:
    root: dict = {}
    for p in phrases:
        node = root
        for w in p.split():
            node = node.setdefault(w, {})
        node[""] = {}
    return root


def minimal_automaton(phrases: Iterable[str]) -> tuple[int, list[tuple[int, int, str]], set[int]]:
    """The minimal acyclic word automaton accepting exactly ``phrases``.

    The grammar's phrase list is a cross product (phrasing x magnitude), so sharing suffixes as
    well as prefixes collapses thousands of phrases into a few hundred states; the decoder's
    search effort grows with the arcs it must expand, not with the number of phrases.

    Returns:
        (number of states, arcs ``(from, to, word)``, final states); state 0 is the start.

    >>> n, arcs, finals = minimal_automaton(["move up", "move down", "go up", "go down"])
    >>> n, len(arcs), len(finals)
    (3, 4, 1)
    """
    root = _trie(unique_phrases(phrases))
    ids: dict[tuple, int] = {}
    arcs_of: list[tuple[bool, tuple[tuple[str, int], ...]]] = []

    def visit(node: dict) -> int:
        sig = ("" in node, tuple(sorted((w, visit(c)) for w, c in node.items() if w)))
        if sig not in ids:
            ids[sig] = len(arcs_of)
            arcs_of.append(sig)
        return ids[sig]

    top = visit(root)
    # Renumber so the start is 0 (the start is the last signature registered).
    order = [top] + [i for i in range(len(arcs_of)) if i != top]
    new = {old: k for k, old in enumerate(order)}
    arcs = [(new[i], new[c], w) for i in order for w, c in arcs_of[i][1]]
    finals = {new[i] for i in order if arcs_of[i][0]}
    return len(order), arcs, finals


def to_fsg(phrases: Iterable[str], *, name: str = "commands") -> str:
    """The phrases as a Sphinx FSG file: the minimal automaton, every phrase equally likely.

    Each arc's probability is the share of the phrases below it, so every complete phrase has
    probability 1/N, as in a flat list of alternatives. (Uniform choice at each state instead
    would favour phrases that pass few branching states — "how does this work" over "move down
    a little" — and the language weight turns that into misrecognitions.) One extra state is the
    single final state, reached by a null transition from each accepting state.
    """
    n, arcs, finals = minimal_automaton(phrases)
    if not arcs:
        raise ValueError("a grammar needs at least one phrase")
    final = n
    children: list[list[int]] = [[] for _ in range(n)]
    for a, b, _ in arcs:
        children[a].append(b)
    count = [0] * n

    def phrases_below(state: int) -> int:
        if count[state] == 0:
            count[state] = (state in finals) + sum(phrases_below(c) for c in children[state])
        return count[state]

    phrases_below(0)
    lines = [f"FSG_BEGIN {name}", f"NUM_STATES {n + 1}", "START_STATE 0", f"FINAL_STATE {final}"]
    for a, b, w in arcs:
        lines.append(f"TRANSITION {a} {b} {phrases_below(b) / phrases_below(a):.6g} {w}")
    for f in sorted(finals):
        lines.append(f"TRANSITION {f} {final} {1.0 / phrases_below(f):.6g}")
    lines.append("FSG_END")
    return "\n".join(lines) + "\n"
