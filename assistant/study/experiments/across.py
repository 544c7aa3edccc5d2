"""Phase I and Phase II over several seeds: one report per seed, one summary across them.

``run_phase1_seeds`` / ``run_phase2_seeds`` run the experiment on each seed's corpus (a
:class:`~assistant.study.experiments.seeds.CorpusSource`), write that seed's full report folder
(``seed-<S>/``, as a single run writes it) and then, at the top of the report folder,
``summary.md`` (which of the paper's findings reproduce, on how many seeds, each figure's mean
and 95 % interval), ``findings.csv`` and ``across_seeds.csv`` (every figure of every seed).
Only the first seed's report carries the PNG plots: drawing them is most of a run's time, and
the figures across seeds are in the CSVs.

Phase II's headline is the paper's reading (windows inside one stage); the reading that labels a
window by its last command is run on the same batches and reported beside it.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from assistant.study.experiments import findings, phase1, phase2
from assistant.study.experiments.report import fmt, md_table, write_csv
from assistant.study.experiments.seeds import CorpusSource, across
from assistant.study.experiments.study import Study, load_study

_LOGGER = logging.getLogger(__name__)

READINGS: tuple[str, ...] = ("within", "last")
"""Phase II's window readings: the paper's first."""
READING_TITLES: dict[str, str] = {
    "within": "the paper's reading: windows inside one stage",
    "last": "every window, labelled by its last command's stage",
}


@dataclass(slots=True)
class SeedsResult:
    """What an experiment over seeds measured."""

    experiment: str
    seeds: list[int]
    folders: list[Path]
    findings: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    """Per reading ("" for phase 1): each finding judged over the seeds."""
    across: list[dict[str, Any]] = field(default_factory=list)
    per_seed: list[dict[str, Any]] = field(default_factory=list)
    """Per seed: the experiment's ``--json`` figures."""
    summary: Path | None = None


def run_phase1_seeds(
    source: CorpusSource,
    seeds: Sequence[int],
    out: Path,
    *,
    thresholds: Sequence[float],
    write_seed_reports: bool = True,
) -> SeedsResult:
    """Phase I on each seed's corpus, then the summary across seeds under ``out``."""
    from assistant.study.experiments.summary import write_phase1

    result = SeedsResult("phase1", list(seeds), [])
    per_seed_results, flat = [], []
    for seed in seeds:
        folder = source.folder(seed)
        study = load_study(folder)
        results = phase1.run_all(study, thresholds=thresholds)
        if write_seed_reports:
            plots = seed == seeds[0]
            write_phase1(out / f"seed-{seed}", study, results, thresholds, plots=plots)
        result.folders.append(folder)
        per_seed_results.append(results)
        flat.append(findings.phase1_figures(results))
        result.per_seed.append({"seed": seed, **phase1.figures(results)})
    result.findings[""] = findings.judge(findings.PHASE1_FINDINGS, per_seed_results)
    result.across = across(flat)
    result.summary = _write(out, result, study)
    return result


def run_phase2_seeds(
    source: CorpusSource,
    seeds: Sequence[int],
    out: Path,
    *,
    batches: int = phase2.BATCHES,
    readings: Sequence[str] = READINGS,
    write_seed_reports: bool = True,
) -> SeedsResult:
    """Phase II (each reading) on each seed's corpus, batches seeded by the seed."""
    from assistant.study.experiments.summary import write_phase2

    result = SeedsResult("phase2", list(seeds), [])
    by_reading: dict[str, list[phase2.Phase2Result]] = {r: [] for r in readings}
    flat = []
    for seed in seeds:
        folder = source.folder(seed)
        study = load_study(folder)
        figures: dict[str, Any] = {"seed": seed}
        mine: dict[str, float | None] = {}
        for reading in readings:
            r = phase2.run_phase2(study, seed=seed, batches=batches, label=reading)
            by_reading[reading].append(r)
            if write_seed_reports:
                plots = seed == seeds[0]
                write_phase2(out / f"seed-{seed}" / reading, study, r, seed, plots=plots)
            figures[reading] = phase2.figures(r)
            mine.update(findings.phase2_figures(r))
        result.folders.append(folder)
        result.per_seed.append(figures)
        flat.append(mine)
    for reading, results in by_reading.items():
        result.findings[reading] = findings.judge(findings.PHASE2_FINDINGS, results)
    result.across = across(flat)
    result.summary = _write(out, result, study)
    return result


def _ci(row: dict[str, Any], percent: bool = False) -> str:
    if row["mean"] is None:
        return "–"
    k = 100.0 if percent else 1.0
    if row["low"] is None:
        return fmt(k * row["mean"], 1 if percent else 3)
    d = 1 if percent or abs(row["mean"]) >= 1 else 3
    return f"{k * row['mean']:.{d}f} [{k * row['low']:.{d}f}, {k * row['high']:.{d}f}]"


def _findings_table(rows: list[dict[str, Any]], percent: bool) -> str:
    return md_table(
        ["finding (paper)", "we test", "ours: mean [95 % interval]", "seeds agreeing", "verdict"],
        [
            [
                r["paper"],
                r["measure"],
                _ci(r, percent),
                f"{r['agree']} / {r['measured']}",
                f"**{r['verdict']}**",
            ]
            for r in rows
        ],
    )


def _write(out: Path, result: SeedsResult, study: Study) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    rows = [{"reading": k or None, **r} for k, v in result.findings.items() for r in v]
    write_csv(
        out / "findings.csv",
        [{**r, "values": _join(r["values"]), "p_values": _join(r["p_values"])} for r in rows],
    )
    write_csv(
        out / "across_seeds.csv",
        [{**r, "values": _join(r["values"])} for r in result.across],
    )
    folders = sorted({str(f) for f in result.folders})
    simulated = "simulated users" if study.simulated else "recorded sessions"
    title = {
        "phase1": "# Phase I over seeds: offline vs online pattern tables (paper III-A)",
        "phase2": "# Phase II over seeds: grasping-stage classification (paper III-B)",
    }[result.experiment]
    lines = [
        title,
        "",
        f"Seeds {', '.join(map(str, result.seeds))} ({len(result.seeds)}); sessions from "
        f"{', '.join(f'`{f}`' for f in folders)} ({simulated}). Every figure: mean across seeds "
        "and a 95 % interval (Student's t). A finding *reproduces* when it holds on at least "
        "80 % of the seeds, *does not reproduce* when on at most 20 %, and is *seed-dependent* "
        "between. Directional findings need the paper's sign and paired p < 0.05 on a seed; "
        "level findings need our accuracy at least the paper's minus 3 points.",
        "",
    ]
    if result.experiment == "phase1":
        lines += _phase1_lines(result)
    else:
        lines += _phase2_lines(result)
    lines += [
        "",
        "Files: `findings.csv` (each finding, its value and p on every seed), "
        "`across_seeds.csv` (every figure: mean, interval, each seed's value), `seed-<S>/` "
        "(each seed's full report).",
        "",
    ]
    path = out / "summary.md"
    path.write_text("\n".join(lines), "utf-8")
    return path


def _phase1_lines(result: SeedsResult) -> list[str]:
    rows = result.findings[""]
    lines = ["## Which findings reproduce", ""]
    for verdict in ("reproduces", "seed-dependent", "does not reproduce", "not measurable"):
        mine = [r for r in rows if r["verdict"] == verdict]
        if mine:
            lines.append(f"**{verdict.capitalize()}:**")
            lines += [f"- {r['paper']} ({r['agree']} of {r['measured']} seeds)" for r in mine]
            lines.append("")
    lines += [_findings_table(rows, percent=False), ""]
    pooled = [
        r
        for r in result.across
        if r["figure"].endswith(": offline − online") and "/t=" not in r["figure"]
    ]
    lines += [
        "## Offline − online net, pooled over thresholds",
        "",
        md_table(
            ["scenario/group", "mean [95 % interval]", "per seed"],
            [
                [r["figure"].removesuffix(": offline − online"), _ci(r), _join(r["values"])]
                for r in pooled
            ],
        ),
    ]
    return lines


def _phase2_lines(result: SeedsResult) -> list[str]:
    lines = ["## Which findings reproduce", ""]
    for reading, rows in result.findings.items():
        lines.append(
            f"**{READING_TITLES[reading]}**" + (" (headline)" if reading == "within" else "")
        )
        lines.append("")
        for r in rows:
            lines.append(
                f"- {r['paper']}: **{r['verdict']}** ({r['agree']} of {r['measured']} seeds)"
            )
        lines.append("")
    for reading, rows in result.findings.items():
        lines += [f"## Findings, {READING_TITLES[reading]}", "", _findings_table(rows, True), ""]
    index = {r["figure"]: r for r in result.across}
    table = []
    for reading in result.findings:
        for variant in ("unfiltered", "filtered", *phase2.POSE_VARIANTS):
            cells = []
            for tw in phase2.TEST_WINDOWS:
                row = index.get(f"{reading} {variant} train 3 test {tw}: accuracy")
                cells.append("–" if row is None else _ci(row, percent=True))
            table.append([reading, variant, *cells])
    lines += [
        "## Train window 3, accuracy % by test window (mean [95 % interval] across seeds)",
        "",
        "Paper (Figs. 14-17): unfiltered 81.3-92.5 % at test 2-3, 96.1-97.5 % at test 4-5; "
        "filtered 97 % at test 2, 95 % at test 3.",
        "",
        md_table(["reading", "method", *(f"test {tw}" for tw in phase2.TEST_WINDOWS)], table),
    ]
    return lines


def _join(values: Sequence[Any]) -> str:
    return " ".join(fmt(v) for v in values)
