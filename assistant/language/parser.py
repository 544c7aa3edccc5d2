"""Text → ``ParseResult``: motion commands, a meta command, or a rejection with suggestions.

The parser never raises and never guesses a motion. Any input (typed, recognized, bytes, 10 kB,
invalid UTF-8) becomes a ``ParseResult``; an utterance is accepted only when its words match the
grammar with a confidence of at least ``threshold``, and every refusal carries a ``reason`` code
(``types.Rejection``) and the three closest commands.

How an utterance is read (``grammar/*.toml`` holds the words):

1. Teaching frames ("when I say scoot I mean move left") become a ``teach`` meta command once
   the meaning parses, and "forget scoot" a ``forget`` one; a user's taught phrases are matched
   before the grammar.
2. Words are corrected fuzzily and cut into lexicon entries (``lexer.Lexer``).
3. A stop word anywhere halts: "stop" is never read as a motion, whatever else was said.
4. Phrases with two readings ("drop it") are refused as ``ambiguous``; negated motions ("don't
   move left") as ``negated``.
5. The rest is split into clauses, one command each: a verb class (move, rotate, tilt) plus a
   direction, or a gripper word, plus an optional magnitude or explicit amount. Clauses break at
   "and"/"then"/punctuation, or where a second direction starts ("down left"). A clause without
   its own verb takes the previous one's ("rotate left and down" is RL, TD), and a magnitude at
   the end of such a run applies to all of it ("move down and left a little": both a little).

>>> p = CommandParser()
>>> [c.primitive for c in p.parse("mvoe dwn a littel").commands]
['D']
>>> p.parse("make me a sandwich").kind
<ParseKind.REJECTED: 'rejected'>
"""

from __future__ import annotations

import logging
import re
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from rapidfuzz import fuzz, process

from assistant.language._partial import partial_suggestions
from assistant.language.clauses import (
    Clause,
    Rejected,
    build_commands,
    confidence,
    fold_amounts,
)
from assistant.language.grammar import Grammar, Lexeme, load_grammar
from assistant.language.lexer import Item, Lexer
from assistant.language.normalize import BREAK, decode, tokenize, words
from assistant.language.types import (
    PRIMITIVES,
    Command,
    Magnitude,
    Meta,
    MetaName,
    ParseKind,
    ParseResult,
)

_LOGGER = logging.getLogger(__name__)

ACCEPT_THRESHOLD = 0.75
"""Accept an utterance whose confidence (its words' weakest-clause similarity to grammar words,
0..1) is at least this: one edit in a four-letter word; chosen in docs/language.md."""

MAX_TEXT_CHARS = 500
"""Longer input is refused as ``too_long`` before any work: no spoken command is this long."""

MAX_TOKENS = 60
TAUGHT_MIN_SIMILARITY = 0.85
"""A whole utterance this close to a taught phrase (fuzz.ratio) takes its meaning."""


_PASSIVE_METAS = frozenset({"yes", "no", "repeat"})
_AMOUNT_REASONS = frozenset({"out_of_range", "zero_amount"})
"""Refusals of a well-understood command whose amount is wrong."""
_TEACH_WORDS = frozenset({"say", "mean", "means"})
NOT_FORGOTTEN = frozenset({"it", "that", "this", "about it", "about that", "all that"})
"""After "forget", these words mean "never mind" ("forget it"), not a phrase to forget."""


class CommandParser:
    """Parses utterances against a grammar, a threshold, and optionally a user's phrase book.

    Args:
        grammar: the grammar; default ``load_grammar()``.
        threshold: the acceptance confidence (see ``ACCEPT_THRESHOLD``).
        phrasebook: a ``PhraseBook`` whose taught phrases are matched before the grammar; it is
            re-read whenever it changes.
    """

    def __init__(
        self,
        grammar: Grammar | None = None,
        *,
        threshold: float = ACCEPT_THRESHOLD,
        phrasebook: Any | None = None,
    ):
        self.grammar = grammar if grammar is not None else load_grammar()
        self.threshold = threshold
        self.phrasebook = phrasebook
        self._base = Lexer(self.grammar)
        self._taught_lexer = self._base
        self._taught_version: object = None
        self._taught: dict[str, str] = {}
        self._whole_taught: dict[str, str] = {}
        """Taught phrases holding built-in words (taught before they were refused): they are
        matched only as a whole utterance, so built-in phrases keep their meaning."""
        self._teach_res = [_pattern_re(p) for p in self.grammar.teach_patterns]
        self._forget_res = [_pattern_re(p) for p in self.grammar.forget_patterns]
        choices = []
        for code in PRIMITIVES:
            for mag in (Magnitude.DEFAULT, Magnitude.VERY_SMALL, Magnitude.MORE, Magnitude.A_LOT):
                choices.append(self.grammar.canonical(code, mag))
        choices.extend(self.grammar.meta[name][0] for name in self.grammar.meta)
        self._choices = choices

    # --- public ----------------------------------------------------------------------------

    def parse(self, text: str | bytes, *, use_phrasebook: bool = True) -> ParseResult:
        """Read one utterance. Never raises; see the module docstring for how it reads.

        Args:
            text: what was typed or recognized; bytes are decoded as UTF-8, errors replaced.
            use_phrasebook: False ignores taught phrases (the phrase book checks new phrases
                against the grammar alone).
        """
        shown = ""
        try:
            raw = decode(text)
            shown = raw if len(raw) <= MAX_TEXT_CHARS else raw[:MAX_TEXT_CHARS] + "…"
            if len(raw) > MAX_TEXT_CHARS:
                return ParseResult(text=shown, kind=ParseKind.REJECTED, reason="too_long")
            return self._parse(shown, use_phrasebook=use_phrasebook, allow_teach=True)
        except Exception:  # the contract is "never raises"; a bug is logged and refused
            _LOGGER.exception("parser failed on %r", shown[:80])
            return ParseResult(text=shown, kind=ParseKind.REJECTED, reason="internal_error")

    def command_words(self, phrase: str) -> list[str]:
        """The words of ``phrase`` that already mean something in the built-in grammar.

        A taught phrase holding one would change what built-in commands mean ("go" taught as
        "move left" turned "go forward" into two moves), so the phrase book refuses it.

        >>> CommandParser().command_words("go")
        ['go']
        >>> CommandParser().command_words("scoot over")
        []
        """
        return [w for w in words(phrase) if self._base.is_command_word(w)]

    # --- the steps -------------------------------------------------------------------------

    def _parse(self, shown: str, *, use_phrasebook: bool, allow_teach: bool) -> ParseResult:
        tokens = tokenize(shown)
        said = [t for t in tokens if t != BREAK]
        if not said:
            return ParseResult(text=shown, kind=ParseKind.REJECTED, reason="empty")
        if len(tokens) > MAX_TOKENS:
            return ParseResult(text=shown, kind=ParseKind.REJECTED, reason="too_long")
        if allow_teach:
            learned = self._learned(shown, said)
            if learned is not None:
                return learned
        lexer = self._lexer(use_phrasebook)  # first: it re-reads a changed phrase book
        if use_phrasebook:
            whole = self._whole_meaning(shown, said)
            if whole is not None:
                return whole
        items = _expand_taught(lexer.lex(tokens))
        early = self._before_structure(shown, said, tokens, items, use_phrasebook)
        if early is not None:
            return early
        return self._read(shown, said, tokens, items)

    def _learned(self, shown: str, said: list[str]) -> ParseResult | None:
        """A teach or forget sentence (read first: its phrase may be any words), else None."""
        taught = self._teach(shown, said) if _TEACH_WORDS.intersection(said) else None
        # the grammar's [forget] patterns say which words start a forget
        return taught if taught is not None else self._forget(shown, said)

    def _whole_meaning(self, shown: str, said: list[str]) -> ParseResult | None:
        """A taught phrase holding built-in words takes its meaning only as the whole utterance."""
        whole = self._whole_taught.get(" ".join(said))
        if whole is None:
            return None
        meant = self._parse(whole, use_phrasebook=False, allow_teach=False)
        return replace(meant, text=shown) if meant.accepted else None

    def _before_structure(
        self,
        shown: str,
        said: list[str],
        tokens: list[str],
        items: list[Item],
        use_phrasebook: bool,
    ) -> ParseResult | None:
        """What decides before the structure is read: an exact stop word anywhere, a whole
        utterance close to a taught phrase, a grasp of an unknown object; else None."""
        for item in items:
            if item.kind == "meta" and item.value == "stop" and item.similarity == 1.0:
                return ParseResult(
                    text=shown, kind=ParseKind.META, meta=Meta(MetaName.STOP), confidence=1.0
                )
        if use_phrasebook and self._taught and any(i.kind == "unknown" for i in items):
            fuzzy = self._fuzzy_taught(shown, said)
            if fuzzy is not None:
                return fuzzy
        named = _unknown_object(items, tokens)
        if named is None:
            return None
        # "grab the fork": a grasp of something that is not on the table is not a close.
        rejected = self._reject(shown, said, "unknown_object", ("close the gripper",))
        return replace(rejected, subject=named, suggestions=("close the gripper",))

    def _read(
        self, shown: str, said: list[str], tokens: list[str], items: list[Item]
    ) -> ParseResult:
        """Read the content words' structure; accept it only as confident as the threshold asks."""
        content = [i for i in items if i.kind not in {"filler", "unknown"}]
        try:
            outcome, clauses = self._interpret(content)
        except Rejected as e:
            return self._refuse_structure(shown, said, tokens, items, content, e)
        score = confidence(tokens, items, clauses)
        if isinstance(outcome, Meta):
            if score < self.threshold:
                return self._reject(shown, said, "low_confidence", (self._meta_words(outcome),))
            return ParseResult(text=shown, kind=ParseKind.META, meta=outcome, confidence=score)
        if score < self.threshold:
            guess = tuple(self.grammar.describe(c) for c in outcome)
            return self._reject(shown, said, "low_confidence", guess, confidence=score)
        _LOGGER.debug("parsed %r as %s (%.3f)", shown, outcome, score)
        return ParseResult(text=shown, kind=ParseKind.COMMAND, commands=outcome, confidence=score)

    def _refuse_structure(
        self,
        shown: str,
        said: list[str],
        tokens: list[str],
        items: list[Item],
        content: list[Item],
        rejected: Rejected,
    ) -> ParseResult:
        """Refuse content that makes no command, for the structure's reason unless too few words
        were understood to blame the structure; offer what the understood words fit first."""
        reason = rejected.reason
        if confidence(tokens, items, ()) < self.threshold:
            # too few words understood to blame the structure ("make me a sandwich")
            targets = {i.kind for i in content} & {"dir", "implied", "grip", "meta"}
            reason = "low_confidence" if targets else "no_match"
        first = rejected.suggestions or tuple(self._partial(content))
        return self._reject(shown, said, reason, first)

    def _lexer(self, use_phrasebook: bool) -> Lexer:
        if not use_phrasebook or self.phrasebook is None:
            return self._base
        version = self.phrasebook.version
        if version != self._taught_version:
            self._taught = dict(self.phrasebook.phrases())
            self._whole_taught = {
                " ".join(words(k)): v for k, v in self._taught.items() if self.command_words(k)
            }
            entries: dict[tuple[str, ...], Lexeme] = {}
            for phrase, meaning in self._taught.items():
                if self.command_words(phrase):
                    continue
                meant = tuple(
                    i
                    for i in self._base.lex(tokenize(meaning))
                    if i.kind not in {"filler", "unknown"}
                )
                if words(phrase) and meant:
                    entries[tuple(words(phrase))] = Lexeme("taught", meant)
            self._taught_lexer = Lexer(self.grammar, entries) if entries else self._base
            self._taught_version = version
        return self._taught_lexer

    def _fuzzy_taught(self, shown: str, said: list[str]) -> ParseResult | None:
        found = process.extractOne(
            " ".join(said),
            list(self._taught),
            scorer=fuzz.ratio,
            score_cutoff=TAUGHT_MIN_SIMILARITY * 100,
        )
        if found is None:
            return None
        meaning = self._parse(self._taught[found[0]], use_phrasebook=False, allow_teach=False)
        if not meaning.accepted:
            return None
        return replace(meaning, text=shown, confidence=min(meaning.confidence, found[1] / 100))

    def _teach(self, shown: str, said: list[str]) -> ParseResult | None:
        joined = " ".join(said)
        for pattern in self._teach_res:
            match = pattern.match(joined)
            if match is None:
                continue
            phrase, meaning = match["phrase"].strip(), match["meaning"].strip()
            parsed = self._parse(meaning, use_phrasebook=False, allow_teach=False)
            if not parsed.accepted:
                return self._reject(shown, said, "teach_meaning_unknown", parsed.suggestions)
            argument = {"phrase": phrase, "meaning": meaning}
            return ParseResult(
                text=shown,
                kind=ParseKind.META,
                meta=Meta(MetaName.TEACH, argument=argument),
                confidence=1.0,
            )
        if "say" in said and ("mean" in said or "means" in said):
            return self._reject(shown, said, "bad_teach", ())
        return None

    def _forget(self, shown: str, said: list[str]) -> ParseResult | None:
        joined = " ".join(said)
        for pattern in self._forget_res:
            match = pattern.match(joined)
            if match is not None and match["phrase"].strip() not in NOT_FORGOTTEN:
                argument = {"phrase": match["phrase"].strip()}
                return ParseResult(
                    text=shown,
                    kind=ParseKind.META,
                    meta=Meta(MetaName.FORGET, argument=argument),
                    confidence=1.0,
                )
        return None

    def _interpret(self, content: list[Item]) -> tuple[Meta | tuple[Command, ...], list[Clause]]:
        kinds = {i.kind for i in content}
        if "not_command" in kinds:
            raise Rejected("no_match")
        for item in content:
            if item.kind == "ambiguous":
                raise Rejected("ambiguous", item.value)  # type: ignore[arg-type]
        metas = [str(i.value) for i in content if i.kind == "meta"]
        if "stop" in metas:  # a stop word that was corrected, not exact: confidence decides
            return Meta(MetaName.STOP), []
        content = fold_amounts(content)
        negated = "neg" in kinds
        if kinds & {"dir", "implied", "grip"}:
            if negated:
                raise Rejected("negated")
            if set(metas) - _PASSIVE_METAS:
                raise Rejected("mixed")
            return build_commands([i for i in content if i.kind != "meta"], self.grammar)
        return self._meta(metas, content, negated), []

    def _meta(self, metas: list[str], content: list[Item], negated: bool) -> Meta:
        stray = {i.kind for i in content} - {"meta", "conj", "break", "neg"}
        if not metas:
            if negated and not stray:
                return Meta(MetaName.NO)
            raise Rejected("no_direction" if stray & {"verb", "mag", "amount"} else "no_match")
        names = set(metas)
        strong = names - {"yes", "no"}
        if len(strong) > 1 or names == {"yes", "no"}:
            raise Rejected("ambiguous", [self.grammar.meta[n][0] for n in sorted(names)])
        name = strong.pop() if strong else names.pop()
        if stray:
            raise Rejected("mixed")
        if negated and name != "no":
            raise Rejected("negated")
        return Meta(name)

    # --- refusals --------------------------------------------------------------------------

    def _reject(
        self,
        shown: str,
        said: Sequence[str],
        reason: str,
        first: Sequence[str] = (),
        *,
        confidence: float = 0.0,
    ) -> ParseResult:
        query = " ".join(said)[:200]
        if reason in _AMOUNT_REASONS and first:
            found = []  # the words were understood: offer what fits them, not "yes"
        else:
            found = process.extract(query, self._choices, scorer=fuzz.WRatio, limit=6)
        suggestions = list(dict.fromkeys([*first, *(c for c, _, _ in found)]))[:3]
        return ParseResult(
            text=shown,
            kind=ParseKind.REJECTED,
            confidence=confidence,
            suggestions=tuple(suggestions),
            reason=reason,
        )

    def _partial(self, content: list[Item]) -> list[str]:
        """Commands that fit the words that were understood ("rotate a bit" → "rotate left a
        little"...), to offer first when the whole did not make a command."""
        return partial_suggestions(content, self.grammar)

    def _meta_words(self, meta: Meta) -> str:
        return self.grammar.meta[meta.name][0]


def _pattern_re(pattern: str) -> re.Pattern[str]:
    marked = pattern.replace("{phrase}", "qqphraseqq").replace("{meaning}", "qqmeaningqq")
    body = re.escape(" ".join(words(marked)))
    body = body.replace("qqphraseqq", r"(?P<phrase>.+?)").replace("qqmeaningqq", r"(?P<meaning>.+)")
    return re.compile(f"^{body}$")


def _unknown_object(items: list[Item], tokens: Sequence[str]) -> str | None:
    """The word a grasp names when it is no object the grammar knows ("grab the fork"), else
    None: a close word, "the", then a word that is unknown or was only bent into a shorter
    filler ("fork" into "for"; a misspelt object keeps its length: "spon" is the spoon)."""
    for grip, article, thing in zip(items, items[1:], items[2:], strict=False):
        if not (grip.kind == "grip" and grip.value == "C" and article.words == ("the",)):
            continue
        said = " ".join(tokens[thing.start : thing.end])
        bent = (
            thing.kind == "filler"
            and thing.similarity < 1.0
            and len(said) > len(" ".join(thing.words))
        )
        if thing.kind == "unknown" or bent:
            return said
    return None


def _expand_taught(items: list[Item]) -> list[Item]:
    """Replace each taught phrase by its meaning's items, keeping the phrase's place and match."""
    if not any(i.kind == "taught" for i in items):
        return items
    out: list[Item] = []
    for item in items:
        if item.kind != "taught":
            out.append(item)
            continue
        for meant in item.value:  # type: ignore[attr-defined]
            out.append(replace(meant, start=item.start, end=item.end, similarity=item.similarity))
    return out
