"""The weighted grammar automaton: exactly the phrases, each with its prior, few states."""

from __future__ import annotations

import math

import pytest

from assistant.speech.pocketsphinx import meaning_weights, weighted_fsg


def _paths(fsg: str) -> dict[str, float]:
    """Every word sequence from the start to the final state, with its probability."""
    lines = fsg.strip().split("\n")
    final = int(lines[3].split()[1])
    arcs: dict[int, list[tuple[int, float, str]]] = {}
    for line in lines[4:-1]:
        t = line.split()
        arcs.setdefault(int(t[1]), []).append((int(t[2]), float(t[3]), t[4] if len(t) > 4 else ""))
    out: dict[str, float] = {}

    def walk(state: int, words: tuple[str, ...], p: float) -> None:
        if state == final:
            out[" ".join(words)] = out.get(" ".join(words), 0.0) + p
        for to, q, w in arcs.get(state, []):
            walk(to, (*words, w) if w else words, p * q)

    walk(0, (), 1.0)
    return out


def test_every_phrase_and_only_those_with_its_weight():
    weights = {"move up": 1.0, "move down": 1.0, "move down a little": 0.5, "stop": 2.0}
    got = _paths(weighted_fsg(weights))
    assert set(got) == set(weights)
    total = sum(weights.values())
    for phrase, w in weights.items():
        assert got[phrase] == pytest.approx(w / total, rel=1e-3)


def test_no_phrase_is_an_error():
    with pytest.raises(ValueError):
        weighted_fsg({})


def test_meaning_weights_flatten_the_meanings_with_many_phrasings():
    phrases = ["go left", "move left", "shift left", "stop"]
    w = meaning_weights(phrases, lambda p: p.split()[-1], exponent=0.5)
    assert w["stop"] == 1.0 and w["go left"] == pytest.approx(1 / math.sqrt(3))


def test_a_phrase_of_unknown_meaning_weighs_like_a_typical_one():
    phrases = ["go left", "move left", "shift left", "go right", "stop", "scoot over"]
    w = meaning_weights(phrases, lambda p: None if p == "scoot over" else p.split()[-1])
    assert w["scoot over"] == pytest.approx(1.0)  # median of the counts 3, 1, 1 is 1


def test_grammar_automaton_is_complete_and_small(phrases, parser):
    from assistant.speech.hear import meaning

    fsg = weighted_fsg(meaning_weights(phrases, lambda p: meaning(parser.parse(p))))
    assert int(fsg.split("\n")[1].split()[1]) < 1000  # states, for 8,452 phrases
    got = _paths(fsg)
    assert set(got) == set(phrases)
    assert sum(got.values()) == pytest.approx(1.0, rel=1e-2)
