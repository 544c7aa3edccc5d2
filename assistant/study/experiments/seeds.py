"""The experiments over several seeds: which corpora, and figures summarised across them.

One corpus of simulated users is one draw: a finding that holds on seed 2010 may not hold on
seed 7. So each experiment runs on N corpora (corpus seeds S, S+1, ..., S+N-1) and reports,
for every figure, its mean and a 95 % interval across the seeds (Student's t, n - 1 degrees of
freedom) and, for each of the paper's findings, on how many seeds it holds.

Corpora come from a :class:`CorpusSource`. :class:`GeneratedCorpora` reuses the committed seed
corpus (``recordings/corpus``) for its seed and generator version, and otherwise generates the
corpus once with the project's own generator into a git-ignored cache folder (``.cache/corpora``,
one folder per seed and generator version, written under a temporary name and renamed when
complete), so later runs reuse it.
"""

from __future__ import annotations

import json
import logging
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

_LOGGER = logging.getLogger(__name__)

DEFAULT_SEEDS = 5
"""Corpora an experiment runs on unless told otherwise."""

CONFIDENCE = 0.95
"""The interval reported across seeds."""


class CorpusSource(Protocol):
    """Where the corpus of one seed is (made if needed)."""

    def folder(self, seed: int) -> Path:
        """The folder of session logs of corpus ``seed``."""


def _manifest(folder: Path) -> dict[str, Any] | None:
    try:
        return json.loads((folder / "manifest.json").read_text("utf-8"))
    except (OSError, ValueError):
        return None


@dataclass(slots=True)
class GeneratedCorpora:
    """Corpora of the simulated users by seed: the committed one, else generated and cached.

    Args:
        cache_dir: where generated corpora are kept (default ``.cache/corpora``).
        committed: the committed seed corpus, reused when its manifest has the same seed and
            generator version.
        generate: ``generate(seed, out)`` writes a corpus (default: the project's generator).
    """

    cache_dir: Path | None = None
    committed: Path | None = None
    generate: Callable[[int, Path], Any] | None = None
    generated: list[int] = field(default_factory=list)
    """Seeds this source had to generate (the rest were reused)."""

    def folder(self, seed: int) -> Path:
        from assistant.paths import CORPUS_DIR, REPO_ROOT
        from assistant.study.corpus import GENERATOR_VERSION

        committed = CORPUS_DIR if self.committed is None else self.committed
        manifest = _manifest(committed)
        if (
            manifest is not None
            and manifest.get("seed") == seed
            and str(manifest.get("generator_version")) == GENERATOR_VERSION
        ):
            return committed
        cache = REPO_ROOT / ".cache" / "corpora" if self.cache_dir is None else self.cache_dir
        target = cache / f"seed-{seed}-v{GENERATOR_VERSION}"
        if _manifest(target) is not None:
            return target
        partial = cache / f".seed-{seed}-v{GENERATOR_VERSION}.{os.getpid()}.partial"
        _LOGGER.info("generating the corpus of seed %d into %s", seed, target)
        (self.generate or _generate)(seed, partial)
        try:
            partial.rename(target)
        except OSError:  # another run finished the same corpus first: use that one
            if _manifest(target) is None:
                raise
        self.generated.append(seed)
        return target


def _generate(seed: int, out: Path) -> None:
    from assistant.study.corpus import generate_corpus

    generate_corpus(
        seed,
        out,
        force=True,
        created_with=f"grasp-assistant corpus generate --seed {seed} (experiment cache)",
    )


@dataclass(frozen=True, slots=True)
class FixedFolder:
    """One folder for every seed (``--sessions DIR``): only the experiment's own draws vary."""

    path: Path

    def folder(self, seed: int) -> Path:
        return self.path


def seed_list(first: int, n: int) -> list[int]:
    """The corpus seeds ``first .. first + n - 1``.

    >>> seed_list(2010, 3)
    [2010, 2011, 2012]
    """
    if n < 1:
        raise ValueError(f"expected at least 1 seed, actually: {n!r}")
    return [first + i for i in range(n)]


def interval(values: Iterable[float | None]) -> dict[str, Any]:
    """Mean and 95 % t-interval of the defined ``values`` (None/nan left out).

    >>> r = interval([1.0, 2.0, 3.0]); r["n"], r["mean"], round(r["low"], 3), round(r["high"], 3)
    (3, 2.0, -0.484, 4.484)
    >>> interval([5.0])["low"] is None
    True
    """
    v = [float(x) for x in values if x is not None and not math.isnan(float(x))]
    out: dict[str, Any] = {"n": len(v), "mean": None, "low": None, "high": None}
    if not v:
        return out
    mean = sum(v) / len(v)
    out["mean"] = mean
    if len(v) > 1:
        from scipy import stats

        sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1))
        half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, len(v) - 1)) * sd / math.sqrt(len(v))
        out["low"], out["high"] = mean - half, mean + half
    return out


def across(per_seed: Sequence[dict[str, float | None]]) -> list[dict[str, Any]]:
    """Every figure's mean and interval across seeds; ``per_seed[i]`` maps figure -> value."""
    names: dict[str, None] = {}
    for figures in per_seed:
        names.update(dict.fromkeys(figures))
    rows = []
    for name in names:
        values = [f.get(name) for f in per_seed]
        rows.append({"figure": name, **interval(values), "values": values})
    return rows


def verdict(agree: int, total: int) -> str:
    """A finding reproduces when it holds on at least 80 % of the seeds, fails on at most 20 %.

    >>> verdict(5, 5), verdict(4, 5), verdict(2, 5), verdict(1, 5), verdict(0, 0)
    ('reproduces', 'reproduces', 'seed-dependent', 'does not reproduce', 'not measurable')
    """
    if total == 0:
        return "not measurable"
    share = agree / total
    if share >= 0.8:
        return "reproduces"
    if share <= 0.2:
        return "does not reproduce"
    return "seed-dependent"
