"""Parse latency per utterance, and how the parser fares on typos and nonsense.

Figures:
- ``parse_median_ms``, ``parse_p95_ms``: wall time of ``CommandParser.parse`` per utterance
  over a seeded mix of grammar phrases, typo'd phrases and nonsense (target ≤ 0.2 ms median);
  also split into accepted and rejected utterances (a rejection computes suggestions).
- ``typo_*``: grammar phrases with one typo (adjacent swap, substitution, deletion or insertion)
  in one word of four letters or more: the share read as the same commands, refused, or read as
  different commands (the dangerous case).
- ``nonsense_false_accept``: share of everyday sentences and word salad accepted as anything.
- ``intruder_accept``: share of grammar phrases with one everyday word slipped in ("move apple
  left") that are still accepted; an unknown word may change the meaning, so lower is safer.
- ``sweep_<t>_*``: the same two rates if the acceptance threshold were ``t`` (how
  ``ACCEPT_THRESHOLD`` was chosen).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

SEED = 20100801

NONSENSE: tuple[str, ...] = (
    "make me a sandwich",
    "what time is it",
    "turn on the light",
    "turn off the lights",
    "i left my keys at home",
    "the right answer is forty two",
    "tell me a joke",
    "play some music",
    "open the door",
    "close the window",
    "what is the weather like today",
    "how are you doing",
    "my name is ada",
    "the cat sat on the mat",
    "sing a song",
    "call my mother",
    "set an alarm for seven",
    "where is the nearest station",
    "book a table for two",
    "i like green eggs and ham",
    "remind me to buy milk",
    "who won the game last night",
    "the quick brown fox jumps over the lazy dog",
    "send an email to bob",
    "order a pizza",
    "what is your favourite colour",
    "it was a dark and stormy night",
    "pass the salt please",
    "read me the news",
    "water the plants",
    "lorem ipsum dolor sit amet",
    "banana",
    "asdf jkl",
    "qwerty uiop",
    "hello there",
    "good morning",
    "i am hungry",
    "this is a test",
    "the left wing of the building",
    "a lot of people came",
)

_SALAD = """
    apple river table garden yellow happy window phone paper music coffee orange monday friend
    school doctor summer pencil mother bottle cheese silver winter planet rabbit guitar letter
    number lemon carpet market forest castle pillow butter ticket circle bridge dinner camera
    the a of is was in with for"""
_SALAD_WORDS: tuple[str, ...] = tuple(_SALAD.split())


def _typo(word: str, rng: np.random.Generator) -> str:
    """One typo in ``word``: swap, substitute, delete or insert a letter."""
    letters = "abcdefghijklmnopqrstuvwxyz"
    i = int(rng.integers(0, len(word) - 1))
    kind = int(rng.integers(0, 4))
    if kind == 0:
        return word[:i] + word[i + 1] + word[i] + word[i + 2 :]
    if kind == 1:
        return word[:i] + letters[int(rng.integers(0, 26))] + word[i + 1 :]
    if kind == 2:
        return word[:i] + word[i + 1 :]
    return word[:i] + letters[int(rng.integers(0, 26))] + word[i:]


def typo_set(phrases: list[str], n: int, rng: np.random.Generator) -> list[tuple[str, str]]:
    """``n`` (typo'd, original) pairs, one typo in one word of four letters or more."""
    out = []
    picks = rng.choice(len(phrases), size=n, replace=False)
    for index in picks:
        phrase = phrases[int(index)]
        said = phrase.split()
        long = [i for i, w in enumerate(said) if len(w) >= 4 and w.isalpha()]
        if not long:
            continue
        j = long[int(rng.integers(0, len(long)))]
        typo = _typo(said[j], rng)
        if typo == said[j]:
            continue
        out.append((" ".join([*said[:j], typo, *said[j + 1 :]]), phrase))
    return out


def salad(n: int, rng: np.random.Generator) -> list[str]:
    """``n`` strings of two to seven everyday words that hold no command."""
    return [
        " ".join(rng.choice(_SALAD_WORDS, size=int(rng.integers(2, 8))).tolist()) for _ in range(n)
    ]


def intruders(phrases: list[str], n: int, rng: np.random.Generator) -> list[str]:
    """``n`` grammar phrases, each with one everyday word inserted at a random place."""
    out = []
    for index in rng.choice(len(phrases), size=n, replace=False):
        said = phrases[int(index)].split()
        at = int(rng.integers(0, len(said) + 1))
        word = str(rng.choice(_SALAD_WORDS[:40]))
        out.append(" ".join([*said[:at], word, *said[at:]]))
    return out


def _same(a, b) -> bool:
    return a.kind == b.kind and a.commands == b.commands and a.meta == b.meta


def _rates(parser, typos, negatives, originals, intruded) -> dict[str, float]:
    same = rejected = wrong = 0
    for (typo, _), expected in zip(typos, originals, strict=True):
        got = parser.parse(typo)
        if not got.accepted:
            rejected += 1
        elif _same(got, expected):
            same += 1
        else:
            wrong += 1
    accepted = sum(parser.parse(t).accepted for t in negatives)
    n = len(typos) or 1
    return {
        "typo_same": same / n,
        "typo_rejected": rejected / n,
        "typo_wrong": wrong / n,
        "nonsense_false_accept": accepted / (len(negatives) or 1),
        "intruder_accept": sum(parser.parse(t).accepted for t in intruded) / (len(intruded) or 1),
    }


def run(quick: bool = False) -> dict[str, object]:
    from assistant.language.grammar import load_grammar
    from assistant.language.parser import ACCEPT_THRESHOLD, CommandParser

    rng = np.random.default_rng(SEED)
    grammar = load_grammar()
    parser = CommandParser(grammar)
    phrases = grammar.phrases()
    n_typos = 300 if quick else 2000
    typos = typo_set(phrases, n_typos, rng)
    negatives = list(NONSENSE) + salad(60 if quick else 400, rng)
    originals = [parser.parse(p) for _, p in typos]
    intruded = intruders(phrases, 100 if quick else 500, rng)

    figures: dict[str, object] = {"threshold": ACCEPT_THRESHOLD, "typo_n": len(typos)}
    figures.update(_rates(parser, typos, negatives, originals, intruded))
    figures["nonsense_n"] = len(negatives)

    sample = [phrases[int(i)] for i in rng.choice(len(phrases), size=400, replace=False)]
    mix = sample + [t for t, _ in typos[:200]] + negatives[:200]
    for text in mix:  # warm caches: a running assistant has seen its words before
        parser.parse(text)
    repeats = 3 if quick else 20
    times: list[float] = []
    accepted_t: list[float] = []
    rejected_t: list[float] = []
    for _ in range(repeats):
        for text in mix:
            t0 = time.perf_counter_ns()
            result = parser.parse(text)
            dt = (time.perf_counter_ns() - t0) / 1e6
            times.append(dt)
            (accepted_t if result.accepted else rejected_t).append(dt)
    figures["parse_n"] = len(times)
    figures["parse_median_ms"] = statistics.median(times)
    figures["parse_p95_ms"] = float(np.percentile(times, 95))
    figures["parse_accepted_median_ms"] = statistics.median(accepted_t)
    figures["parse_rejected_median_ms"] = statistics.median(rejected_t)
    t0 = time.perf_counter()
    CommandParser(load_grammar())
    figures["load_grammar_and_parser_ms"] = (time.perf_counter() - t0) * 1e3

    for threshold in (0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9):
        swept = CommandParser(grammar, threshold=threshold)
        rates = _rates(swept, typos, negatives, originals, intruded)
        for name in ("typo_same", "typo_wrong", "nonsense_false_accept", "intruder_accept"):
            figures[f"sweep_{threshold:.2f}_{name}"] = rates[name]
    return figures
