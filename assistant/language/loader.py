"""Read and check ``grammar/*.toml`` into a ``Grammar`` (``grammar.load_grammar`` is the entry).

Every rule a file must keep is checked here, and a broken file is a ``GrammarError`` naming the
file and, when it can be found, the line: a primitive with too few phrasings, a factor that is
not the paper's, a phrase that is not lower-case words, one phrase with two meanings.
"""

from __future__ import annotations

import logging
import re
import tomllib
from pathlib import Path
from typing import Any

from assistant.errors import GrammarError
from assistant.language.grammar import (
    DIRECTIONS,
    FILES,
    MIN_PHRASINGS,
    PHRASE_RE,
    VERB_CLASSES,
    Grammar,
    Lexeme,
    MagnitudeSpec,
    PrimitiveSpec,
    plain_phrasing,
)
from assistant.language.normalize import words
from assistant.language.types import MAGNITUDE_FACTORS, META_NAMES, PRIMITIVES, Magnitude

_LOGGER = logging.getLogger(__name__)

_DROPPABLE = frozenset({"a", "an", "the"})
"""Articles a recognizer may drop: "little" is accepted for "a little"."""


class _Source:
    """One grammar file's text, to turn a key into the line it is on for error messages."""

    def __init__(self, path: Path):
        self.path = path
        try:
            self.text = path.read_text(encoding="utf-8")
        except FileNotFoundError as e:
            raise GrammarError(
                "grammar file is missing; restore it from the repository", path
            ) from e
        except (OSError, UnicodeDecodeError) as e:
            raise GrammarError(f"cannot read grammar file: {e}", path) from e
        try:
            self.data = tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as e:
            match = re.search(r"line (\d+)", str(e))
            raise GrammarError(
                f"not valid TOML: {e}", path, int(match.group(1)) if match else None
            ) from e

    def line_of(self, needle: str) -> int | None:
        for number, line in enumerate(self.text.splitlines(), start=1):
            if needle in line:
                return number
        return None

    def error(self, message: str, needle: str | None = None) -> GrammarError:
        return GrammarError(message, self.path, None if needle is None else self.line_of(needle))

    def strings(self, value: Any, where: str, *, phrase: bool = True) -> tuple[str, ...]:
        """A list of strings from the file, each checked to be lower-case words."""
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(f"{where}: expected a list of strings, actually: {value!r}", where)
        out = []
        for v in value:
            text = " ".join(v.split())
            check = text.replace(" | ", " ").replace("| ", "").replace(" |", "")
            if phrase and not PHRASE_RE.match(check):
                raise self.error(
                    f"{where}: {v!r} must be lower-case words (spell numbers as words)", f'"{v}"'
                )
            out.append(text)
        return tuple(out)

    def table(self, data: Any, key: str) -> dict[str, Any]:
        value = data.get(key) if isinstance(data, dict) else None
        if not isinstance(value, dict):
            raise self.error(f"expected a [{key}] table", key)
        return value


class _LexiconBuilder:
    """Collects lexicon entries, refusing one word sequence with two meanings."""

    def __init__(self, fillers: frozenset[str]):
        self.fillers = fillers
        self.entries: dict[tuple[str, ...], Lexeme] = {}
        self._origin: dict[tuple[str, ...], str] = {}

    def add(self, text: str, lexeme: Lexeme, source: _Source, where: str) -> None:
        key = tuple(words(text))
        if not key:
            raise source.error(f"{where}: empty entry", where)
        known = self.entries.get(key)
        if known is not None and known != lexeme:
            raise source.error(
                f"{where}: {text!r} already means {known.kind} {known.value!r} "
                f"(from {self._origin[key]}); one phrase, one meaning",
                f'"{text}"',
            )
        self.entries[key] = lexeme
        self._origin[key] = f"{source.path.name} {where}"

    def add_variants(self) -> None:
        """Also accept each entry without its articles ("little" for "a little"), unless the
        shorter form already means something else.

        A recognizer drops small words ("move down little"). Only articles are dropped: "to me"
        must not become "me".
        """
        variants: dict[tuple[str, ...], Lexeme | None] = {}
        for key, lexeme in self.entries.items():
            if lexeme.kind in {"filler", "conj"}:
                continue
            short = tuple(w for w in key if w not in _DROPPABLE)
            if not short or short == key or short in self.entries:
                continue
            if short in variants and variants[short] != lexeme:
                variants[short] = None
            else:
                variants.setdefault(short, lexeme)
        for short, lexeme in variants.items():
            if lexeme is not None:
                self.entries[short] = lexeme


def load(folder: Path) -> Grammar:
    """Read and check the grammar in ``folder`` (see ``grammar.load_grammar``)."""
    folder = Path(folder)
    src = {name: _Source(folder / name) for name in FILES}

    fillers_src = src["fillers.toml"]
    fillers = frozenset(fillers_src.strings(fillers_src.data.get("fillers", []), "fillers"))
    builder = _LexiconBuilder(fillers)

    primitives = _load_primitives(src["primitives.toml"])
    magnitudes = _load_magnitudes(src["magnitudes.toml"], builder)
    resolve = _load_lexicon(src["lexicon.toml"], builder)
    amounts = _load_amounts(src["amounts.toml"], builder)
    meta, teach, forget = _load_meta(src["meta.toml"], builder)
    aliases, literal = _load_corrections(src["corrections.toml"], builder)
    motions = {plain_phrasing(p): code for code, spec in primitives.items() for p in spec.phrasings}
    for name, said in meta.items():
        for text in said:
            if text in motions:
                raise src["meta.toml"].error(
                    f"meta.{name}: {text!r} is also a phrasing of {motions[text]}", f'"{text}"'
                )

    for key in ("conjunctions", "negations"):
        kind = "conj" if key == "conjunctions" else "neg"
        for text in fillers_src.strings(fillers_src.data.get(key, []), key):
            builder.add(text, Lexeme(kind), fillers_src, key)
    for word in sorted(fillers):
        known = builder.entries.get((word,))
        if known is not None:
            raise fillers_src.error(
                f"filler {word!r} is also a {known.kind} entry; remove it from one of them",
                f'"{word}"',
            )
        builder.add(word, Lexeme("filler"), fillers_src, "fillers")
    builder.add_variants()

    _LOGGER.info("grammar %s: %d lexicon entries", folder, len(builder.entries))
    return Grammar(
        folder=folder,
        primitives=primitives,
        magnitudes=magnitudes,
        meta=meta,
        teach_patterns=teach,
        forget_patterns=forget,
        entries=builder.entries,
        aliases=aliases,
        literal=literal,
        resolve=resolve,
        **amounts,
    )


def _load_primitives(source: _Source) -> dict[str, PrimitiveSpec]:
    table = source.table(source.data, "primitive")
    unknown = sorted(set(table) - set(PRIMITIVES))
    if unknown:
        raise source.error(f"unknown primitive codes {unknown}; known: {PRIMITIVES}", unknown[0])
    out: dict[str, PrimitiveSpec] = {}
    for code in PRIMITIVES:
        entry = table.get(code)
        if not isinstance(entry, dict):
            raise source.error(f"primitive {code!r} is missing")
        where = f"primitive.{code}"
        phrasings = source.strings(entry.get("phrasings"), f"{where}.phrasings")
        if len(set(phrasings)) < MIN_PHRASINGS:
            raise source.error(
                f"{where} has {len(set(phrasings))} phrasings; at least {MIN_PHRASINGS} needed",
                f"[{where}]",
            )
        name, canonical = entry.get("name"), entry.get("canonical")
        if not isinstance(name, str) or not isinstance(canonical, str):
            raise source.error(f"{where} needs a name and a canonical string", f"[{where}]")
        out[code] = PrimitiveSpec(code, name, canonical, phrasings)
    return out


def _load_magnitudes(source: _Source, builder: _LexiconBuilder) -> dict[Magnitude, MagnitudeSpec]:
    table = source.table(source.data, "magnitude")
    out: dict[Magnitude, MagnitudeSpec] = {}
    for mag, factor in MAGNITUDE_FACTORS.items():
        entry = table.get(mag.value)
        where = f"magnitude.{mag.value}"
        if not isinstance(entry, dict):
            raise source.error(f"[{where}] is missing")
        if not isinstance(entry.get("factor"), int | float) or entry["factor"] != factor:
            raise source.error(
                f"{where}.factor must be {factor} (the paper's factor), actually: "
                f"{entry.get('factor')!r}",
                f"[{where}]",
            )
        spec = MagnitudeSpec(
            magnitude=mag,
            factor=float(entry["factor"]),
            suffix=source.strings(entry.get("suffix", []), f"{where}.suffix"),
            infix=source.strings(entry.get("infix", []), f"{where}.infix"),
            also=source.strings(entry.get("also", []), f"{where}.also"),
        )
        if mag is not Magnitude.DEFAULT and not spec.suffix:
            raise source.error(f"{where} needs at least one suffix phrasing", f"[{where}]")
        for text in spec.suffix + spec.infix + spec.also:
            builder.add(text, Lexeme("mag", mag), source, where)
        out[mag] = spec
    unknown = sorted(set(table) - {m.value for m in MAGNITUDE_FACTORS})
    if unknown:
        raise source.error(f"unknown magnitudes {unknown}", unknown[0])
    return out


def _load_lexicon(source: _Source, builder: _LexiconBuilder) -> dict[str, dict[str, str]]:
    verbs = source.table(source.data, "verbs")
    for verb_class, texts in verbs.items():
        if verb_class not in VERB_CLASSES:
            raise source.error(
                f"unknown verb class {verb_class!r}; known {VERB_CLASSES}", verb_class
            )
        for text in source.strings(texts, f"verbs.{verb_class}"):
            builder.add(text, Lexeme("verb", verb_class), source, f"verbs.{verb_class}")
    for direction, texts in source.table(source.data, "directions").items():
        if direction not in DIRECTIONS:
            raise source.error(f"unknown direction {direction!r}; known {DIRECTIONS}", direction)
        for text in source.strings(texts, f"directions.{direction}"):
            builder.add(text, Lexeme("dir", direction), source, f"directions.{direction}")
    for text, spec in source.table(source.data, "implied").items():
        if (
            not isinstance(spec, dict)
            or spec.get("verb") not in VERB_CLASSES
            or spec.get("direction") not in DIRECTIONS
        ):
            raise source.error(f"implied.{text}: needs a known verb and direction", f"{text} =")
        builder.add(text, Lexeme("implied", (spec["verb"], spec["direction"])), source, "implied")
    resolve: dict[str, dict[str, str]] = {}
    for verb_class, mapping in source.table(source.data, "resolve").items():
        if verb_class not in VERB_CLASSES or not isinstance(mapping, dict):
            raise source.error(f"resolve.{verb_class}: unknown verb class", verb_class)
        for direction, code in mapping.items():
            if direction not in DIRECTIONS or code not in PRIMITIVES:
                raise source.error(
                    f"resolve.{verb_class}: {direction!r} = {code!r} is not a direction and a "
                    f"primitive code",
                    f"{direction} =",
                )
        resolve[verb_class] = dict(mapping)
    if set(resolve) != set(VERB_CLASSES):
        raise source.error(f"[resolve] needs every verb class {VERB_CLASSES}", "[resolve]")
    for code, texts in source.table(source.data, "gripper").items():
        if code not in {"O", "C"}:
            raise source.error(f"gripper.{code}: only O and C", f"{code} =")
        for text in source.strings(texts, f"gripper.{code}"):
            builder.add(text, Lexeme("grip", code), source, f"gripper.{code}")
    return resolve


def _load_amounts(source: _Source, builder: _LexiconBuilder) -> dict[str, Any]:
    """The caps and the spoken amounts, as ``Grammar`` fields; the units and numbers go into
    ``builder``."""
    limits = source.table(source.data, "limits")
    try:
        max_distance_m = float(limits["max_distance_m"])
        max_angle_deg = float(limits["max_angle_deg"])
    except (KeyError, TypeError, ValueError) as e:
        raise source.error("[limits] needs max_distance_m and max_angle_deg", "[limits]") from e
    units = source.table(source.data, "units")
    for kind in ("length", "angle"):
        for word, size in source.table(units, kind).items():
            if not isinstance(size, int | float) or size <= 0:
                raise source.error(f"units.{kind}.{word}: size must be positive", f"{word} =")
            builder.add(word, Lexeme("unit", (kind, float(size))), source, f"units.{kind}")
    for word, size in source.table(units, "after_digits").items():
        builder.add(word, Lexeme("unit_digits", ("length", float(size))), source, "after_digits")
    for word, value in source.table(source.data, "numbers").items():
        if not isinstance(value, int | float):
            raise source.error(f"numbers.{word}: not a number", f"{word} =")
        builder.add(word, Lexeme("num", float(value)), source, "numbers")
    said = source.table(source.data, "spoken")

    def spoken(key: str) -> tuple[str, ...]:
        return source.strings(said.get(key, []), f"spoken.{key}")

    return {
        "max_distance_m": max_distance_m,
        "max_angle_deg": max_angle_deg,
        "spoken_distances": spoken("distances"),
        "spoken_angles": spoken("angles"),
        "refused_distances": spoken("refused_distances"),
        "refused_angles": spoken("refused_angles"),
    }


def _load_meta(
    source: _Source, builder: _LexiconBuilder
) -> tuple[dict[str, tuple[str, ...]], tuple[str, ...], tuple[str, ...]]:
    table = source.table(source.data, "meta")
    meta: dict[str, tuple[str, ...]] = {}
    for name in META_NAMES:
        if name in ("teach", "forget"):
            continue
        entry = table.get(name)
        if not isinstance(entry, dict):
            raise source.error(f"[meta.{name}] is missing")
        meta[name] = source.strings(entry.get("phrasings"), f"meta.{name}.phrasings")
        if not meta[name]:
            raise source.error(f"meta.{name} needs phrasings", f"[meta.{name}]")
        for text in meta[name]:
            builder.add(text, Lexeme("meta", name), source, f"meta.{name}")
    unknown = sorted(set(table) - set(meta))
    if unknown:
        raise source.error(f"unknown meta commands {unknown}", unknown[0])
    teach = source.table(source.data, "teach").get("patterns", [])
    if not isinstance(teach, list) or not all(
        isinstance(p, str) and "{phrase}" in p and "{meaning}" in p for p in teach
    ):
        raise source.error("teach.patterns: each needs {phrase} and {meaning}", "[teach]")
    forget = source.table(source.data, "forget").get("patterns", [])
    if not isinstance(forget, list) or not all(
        isinstance(p, str) and "{phrase}" in p and "{meaning}" not in p for p in forget
    ):
        raise source.error("forget.patterns: each needs {phrase} (and no {meaning})", "[forget]")
    return meta, tuple(teach), tuple(forget)


def _load_corrections(
    source: _Source, builder: _LexiconBuilder
) -> tuple[dict[str, tuple[str, ...]], frozenset[str]]:
    aliases: dict[str, tuple[str, ...]] = {}
    for word, replacement in source.table(source.data, "aliases").items():
        if not isinstance(replacement, str) or not words(replacement):
            raise source.error(f"aliases.{word}: expected words", f"{word} =")
        aliases[word] = tuple(words(replacement))
    literal = frozenset(
        source.strings(source.table(source.data, "literal").get("words", []), "literal.words")
    )
    for text in source.strings(
        source.table(source.data, "not_commands").get("phrases", []), "not_commands"
    ):
        builder.add(text, Lexeme("not_command"), source, "not_commands")
    for text, readings in source.table(source.data, "ambiguous").items():
        said = source.strings(readings, f"ambiguous.{text}")
        builder.add(text, Lexeme("ambiguous", said), source, "ambiguous")
    return aliases, literal
