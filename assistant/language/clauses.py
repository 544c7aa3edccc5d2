"""Content items → clauses → commands: the structural reading of one utterance.

The lexer has said what each word is; this module folds numbers and units into amounts, cuts
the items into clauses of one target each, resolves verb class and direction into a primitive
(``grammar/lexicon.toml``, ``[resolve]``), and measures how well the words matched. Anything
that does not make a command raises ``Rejected`` with a reason code, which the parser returns
as a rejection.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from assistant.language.grammar import Grammar, Lexeme
from assistant.language.lexer import Item
from assistant.language.normalize import BREAK
from assistant.language.types import (
    GRIPPER,
    MAGNITUDE_FACTORS,
    ROTATIONS,
    TRANSLATIONS,
    Command,
    Magnitude,
)

FILLER_WEIGHT = 0.5
"""A filler word counts half its length in the confidence: it is understood but says little."""

UNKNOWN_WEIGHT = 3.0
"""An unknown word counts three times its length: a word we do not know may change what the
rest means ("pont down" is not "move down"; "a fair bit" with "fair" garbled is not "a bit")."""

MAX_COMMANDS = 5
"""A compound of more commands than this is refused (``too_many``): a list, not a command."""


class Rejected(Exception):
    """The utterance is refused for ``reason`` (control flow inside the parser, never raised out
    of ``CommandParser.parse``)."""

    def __init__(self, reason: str, suggestions: Sequence[str] = ()):
        super().__init__(reason)
        self.reason = reason
        self.suggestions = tuple(suggestions)


@dataclass(slots=True)
class Clause:
    """One command being assembled: a verb class, a direction or gripper word, an amount."""

    verb: str | None = None
    own_verb: bool = False
    direction: str | None = None
    grip: str | None = None
    amount: Item | None = None
    items: list[Item] = field(default_factory=list)
    joined: str = "adjacent"
    """How it joins the clause before: ``adjacent``, ``and`` (and, plus, a comma) or ``then``
    (then, after that, next): a shared magnitude never crosses a ``then``."""

    @property
    def empty(self) -> bool:
        return not self.items

    @property
    def has_target(self) -> bool:
        return self.direction is not None or self.grip is not None


def fold_amounts(content: list[Item]) -> list[Item]:
    """Fold numbers and units into ``amount`` items; a number without a unit is refused."""
    out: list[Item] = []
    i, n = 0, len(content)
    while i < n:
        item = content[i]
        nxt = content[i + 1] if i + 1 < n else None
        if item.kind == "num" or (
            item.words == ("point",) and nxt is not None and nxt.kind == "num"
        ):
            value, j, digits = _read_number(content, i)
            unit = content[j] if j < n else None
            if unit is not None and (
                unit.kind == "unit" or (unit.kind == "unit_digits" and digits)
            ):
                kind, size = unit.value  # type: ignore[misc]
                sim = min(x.similarity for x in content[i : j + 1])
                lexeme = Lexeme("amount", (kind, value * size))
                out.append(Item(lexeme, item.start, unit.end, sim, item.words + unit.words))
                i = j + 1
                continue
            raise Rejected("no_unit")
        if item.kind == "unit":
            if not item.article:  # "an inch" is one; "for centimetres" lost its number
                raise Rejected("no_unit")
            out.append(replace(item, lexeme=Lexeme("amount", item.value)))
        elif item.kind != "unit_digits":  # "in", "m" without digits mean nothing here
            out.append(item)
        i += 1
    return out


def _read_number(content: list[Item], i: int) -> tuple[float, int, bool]:
    """The number starting at ``content[i]`` ("forty five", "two and a half", "2.5"), where it
    ends, and whether it was written in digits."""
    value, j, n, digits = 0.0, i, len(content), False
    while j < n:
        item = content[j]
        nxt = content[j + 1] if j + 1 < n else None
        if item.kind == "num":
            v = float(item.value)  # type: ignore[arg-type]
            digits = digits or item.digits
            value = (value or 1.0) * 100 if v == 100 else value + v
            j += 1
        elif item.words == ("and",) and nxt is not None and nxt.kind == "num":
            j += 1
        elif item.words == ("point",) and nxt is not None and nxt.kind == "num":
            k, fraction = j + 1, ""
            while k < n and content[k].kind == "num" and float(content[k].value) in _DIGITS:  # type: ignore[arg-type]
                fraction += str(int(float(content[k].value)))  # type: ignore[arg-type]
                k += 1
            value += float("0." + fraction) if fraction else 0.0
            j = k
        else:
            break
    return value, j, digits


_DIGITS = frozenset(float(d) for d in range(10))
_AND_WORDS = frozenset({("and",), ("plus",), ("also",)})


def build_commands(
    content: list[Item], grammar: Grammar
) -> tuple[tuple[Command, ...], list[Clause]]:
    """The commands that content items make, and the clauses they were read from."""
    clauses = split_clauses(content)
    groups: list[list[Clause]] = []
    for clause in clauses:
        if clause.own_verb or not groups:
            groups.append([clause])
        else:
            groups[-1].append(clause)
    for group in groups:
        last = group[-1]
        said = [c for c in group if c.amount is not None]
        if len(group) > 1 and len(said) == 1 and said[0] is last:
            k = len(group) - 1
            while k > 0 and group[k].joined != "then":
                clause = group[k - 1]
                if (clause.grip is None) == (last.grip is None):
                    clause.amount = last.amount
                k -= 1
    commands: list[Command] = []
    for group in groups:
        head = group[0].verb
        for clause in group:
            commands.append(_command(clause, head, grammar))
    if len(commands) > MAX_COMMANDS:
        raise Rejected("too_many")
    return tuple(commands), clauses


def _command(clause: Clause, group_verb: str | None, grammar: Grammar) -> Command:
    if clause.grip is not None:
        code = clause.grip
    else:
        assert clause.direction is not None
        inherited = not clause.own_verb and group_verb is not None
        verb = clause.verb if clause.own_verb else (group_verb or "move")
        code = grammar.resolve[verb or "move"].get(clause.direction)
        if code is None and inherited:
            code = grammar.resolve["move"].get(clause.direction)
        if code is None:
            raise Rejected("bad_combination")
    amount = clause.amount
    if amount is None:
        return Command(code, Magnitude.DEFAULT, MAGNITUDE_FACTORS[Magnitude.DEFAULT])
    if amount.kind == "mag":
        mag = Magnitude(amount.value)
        return Command(code, mag, MAGNITUDE_FACTORS[mag])
    kind, size = amount.value  # type: ignore[misc]
    if code in GRIPPER or (kind == "length") != (code in TRANSLATIONS):
        raise Rejected("unit_mismatch")
    if kind == "length":
        size = round(size, 9)  # 2.5 × 0.01 is 0.025, not 0.025000000000000001
        if size <= 0:
            raise Rejected("zero_amount")
        if size > grammar.max_distance_m:
            raise Rejected("out_of_range")
        return Command(code, Magnitude.EXPLICIT, None, distance_m=size)
    assert code in ROTATIONS
    size = round(size, 9)
    if size <= 0:
        raise Rejected("zero_amount")
    if size > grammar.max_angle_deg:
        raise Rejected("out_of_range")
    return Command(code, Magnitude.EXPLICIT, None, angle_deg=size)


def split_clauses(content: list[Item]) -> list[Clause]:
    """Split content items into clauses of one target each (see the module docstring)."""
    cutter = _Cutter()
    for item in content:
        cutter.add(item)
    cutter.close()
    if not cutter.clauses:
        raise Rejected("no_match")
    return _merge_targetless(cutter.clauses)


class _Cutter:
    """Cuts content items into clauses, one item at a time: a clause ends where a conjunction
    or a break says so, or where an item would give it a second target, verb or amount."""

    def __init__(self) -> None:
        self.clauses: list[Clause] = []
        self.current = Clause()

    def close(self) -> None:
        """End the current clause (an empty one is kept open: nothing was said in it)."""
        if not self.current.empty:
            self.clauses.append(self.current)
            self.current = Clause()

    def add(self, item: Item) -> None:
        """Add one item: a joint, a verb, a target or an amount; other kinds belong to no
        clause."""
        kind = item.kind
        if kind in {"conj", "break"}:
            self._join(item)
            return
        if kind == "verb":
            self._verb(item)
        elif kind in {"dir", "implied"}:
            self._direction(item)
        elif kind == "grip":
            self._grip(item)
        elif kind in {"mag", "amount"}:
            self._amount(item)
        else:
            return
        self.current.items.append(item)

    def _join(self, item: Item) -> None:
        """A conjunction or break ends the clause and says how the next one joins it; a "then"
        among several joints wins (a shared magnitude never crosses it)."""
        self.close()
        joined = "and" if item.kind == "break" or item.words in _AND_WORDS else "then"
        if self.current.joined != "then":
            self.current.joined = joined

    def _verb(self, item: Item) -> None:
        """A verb after a target starts the next clause; two different verbs before one are
        ambiguous."""
        if self.current.has_target:
            self.close()
        elif self.current.own_verb and self.current.verb != item.value:
            raise Rejected("ambiguous")  # "rotate it move right": which verb?
        self.current.verb, self.current.own_verb = str(item.value), True

    def _direction(self, item: Item) -> None:
        """A direction (or a word implying a verb and direction, "lower") after a gripper word
        or another direction starts the next clause ("down left" is two)."""
        implied = item.kind == "implied"
        direction = item.value[1] if implied else item.value  # type: ignore[index]
        if self.current.grip is not None or self.current.direction not in {None, direction}:
            self.close()
        if implied and self.current.verb is None:
            self.current.verb, self.current.own_verb = str(item.value[0]), True  # type: ignore[index]
        self.current.direction = str(direction)

    def _grip(self, item: Item) -> None:
        """A gripper word after a direction or the other gripper word starts the next clause."""
        if self.current.direction is not None or self.current.grip not in {None, item.value}:
            self.close()
        self.current.grip = str(item.value)

    def _amount(self, item: Item) -> None:
        """A second amount starts the next clause after a target; before one it must agree."""
        if self.current.amount is not None:
            if self.current.has_target:
                self.close()
            elif self.current.amount.value != item.value:
                raise Rejected("ambiguous")
        self.current.amount = item


def _merge_targetless(clauses: list[Clause]) -> list[Clause]:
    """Give an amount said on its own ("move down, a little") to the clause before when that
    has none; any other clause without a direction or gripper word is refused."""
    merged: list[Clause] = []
    for clause in clauses:
        if clause.has_target:
            merged.append(clause)
            continue
        previous = merged[-1] if merged else None
        if (
            clause.amount is not None
            and clause.verb is None
            and previous is not None
            and previous.amount is None
        ):
            previous.amount = clause.amount
            previous.items.extend(clause.items)
            continue
        raise Rejected("no_direction")
    return merged


def confidence(tokens: Sequence[str], items: Sequence[Item], clauses: Sequence[Clause]) -> float:
    """The weakest of the whole utterance's and each clause's weighted word similarity."""
    weight = [0.0] * len(tokens)
    similarity = [0.0] * len(tokens)
    for item in items:
        for t in range(item.start, item.end):
            if tokens[t] == BREAK:
                continue
            w = float(len(tokens[t]))
            if item.kind == "filler":
                w *= FILLER_WEIGHT
            elif item.kind == "unknown":
                w *= UNKNOWN_WEIGHT
            weight[t] = w
            similarity[t] = item.similarity
    total = sum(weight)
    overall = sum(w * s for w, s in zip(weight, similarity, strict=True)) / total if total else 0.0
    worst = overall
    for clause in clauses:
        spans = {t for item in clause.items for t in range(item.start, item.end)}
        w = sum(len(tokens[t]) for t in spans)
        if w:
            part = sum(len(tokens[t]) * similarity[t] for t in spans) / w
            worst = min(worst, part)
    return worst
