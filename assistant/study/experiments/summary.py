"""Writing each experiment's report folder: CSVs, plots and the Markdown beside the paper's.

The paper's figures quoted here are for comparison only; nothing is fitted to them.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from assistant.study.experiments import phase1, phase2
from assistant.study.experiments.report import (
    backoff_plot,
    md_table,
    phase1_plots,
    phase2_plots,
    write_csv,
)
from assistant.study.experiments.study import Study

_LOGGER = logging.getLogger(__name__)

PAPER_PHASE1 = {
    "per_user": "most points favour the offline table (Figs. 4-6; no p given)",
    "within_group": "offline better: p < 0.00002 beginner, p < 0.002 intermediate and advanced",
    "all_users": "offline better: p < 0.00001",
    "per_user_sequence": "beginner p < 0.02 favouring *online*; intermediate p > 0.1, "
    "advanced p > 0.2 (no difference)",
}


def _t(threshold: float | None) -> str:
    return "–" if threshold is None else f"{threshold:.1f}"


def _provenance(study: Study, seed: int | None) -> str:
    simulated = {True: "simulated users", False: "recorded sessions", None: "origin not stated"}[
        study.simulated
    ]
    return (
        f"Sessions: `{study.folder}` — {len(study)} sessions, {len(study.users)} users, "
        f"objects {', '.join(study.objects)}; {simulated}."
        + ("" if seed is None else f" Seed {seed}.")
    )


def write_phase1(
    out: Path, study: Study, results: dict[str, Any], thresholds, *, plots: bool = True
) -> Path:
    """CSVs, plots (unless not ``plots``) and ``summary.md`` of phase 1 under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paper, backoff = results["paper"], results["backoff"]
    write_csv(out / "points.csv", phase1.points_table(paper))
    write_csv(out / "scenarios.csv", paper.rows)
    write_csv(out / "pooled.csv", paper.pooled + backoff.pooled)
    write_csv(out / "backoff_points.csv", phase1.points_table(backoff))
    write_csv(out / "backoff_scenarios.csv", backoff.rows)
    write_csv(out / "baseline.csv", results["baseline"]["rows"])
    write_csv(out / "prediction_shares.csv", results["baseline"]["shares_at_0.7"])
    corpus = results["corpus"]
    write_csv(
        out / "patterns_by_length.csv",
        [{"length": k, "patterns": v} for k, v in corpus["by_length"].items()],
    )
    if plots:
        phase1_plots(out, paper, study, thresholds)
        backoff_plot(out, paper, backoff, thresholds)

    lines = [
        "# Phase I: offline vs online pattern tables (paper III-A)",
        "",
        _provenance(study, None),
        "",
        "## The pattern table",
        "",
        md_table(
            ["", "ours", "paper"],
            [
                ["sessions", corpus["sessions"], 60],
                ["commands", corpus["commands"], 1052],
                ["recurring patterns (length 2..12, occurring ≥ 2 times)", corpus["patterns"], 616],
                ["patterns of length 12", corpus["by_length"].get(12, 0), 3],
            ],
        ),
        "",
        "## Net correct predictions, offline minus online",
        "",
        "Each point is one (user, object) session: offline net − online net (+1 right, −1 "
        "wrong). p: two-tailed paired t-test over the points (offline vs online net). "
        "Scenarios 1-3 leave object 2 out, as the paper's figures do.",
        "",
    ]
    for scenario in phase1.SCENARIOS:
        lines += [
            f"### Scenario {phase1.SCENARIO_TITLES[scenario]}",
            "",
            f"Paper: {PAPER_PHASE1[scenario]}.",
            "",
        ]
        table = []
        for r in paper.rows:
            if r["scenario"] == scenario:
                table.append(
                    [
                        r["group"] or "all",
                        f"{r['threshold']:.1f}",
                        r["points"],
                        r["offline_net"],
                        r["online_net"],
                        r["offline_net"] - r["online_net"],
                        r["p_value"],
                    ]
                )
        for r in paper.pooled:
            if r["scenario"] == scenario:
                table.append(
                    [
                        r["group"] or "all",
                        "pooled",
                        r["points"],
                        r["offline_net"],
                        r["online_net"],
                        r["offline_net"] - r["online_net"],
                        r["p_value"],
                    ]
                )
        lines += [
            md_table(["group", "t", "points", "offline", "online", "difference", "p"], table),
            "",
        ]
    lines += [
        '## The frequency baseline (paper: "Other findings")',
        "",
        "All users, object to object, offline table. `t = –`: a guess before every command "
        "(top-1). The paper reports its algorithm above the frequency prediction.",
        "",
        md_table(
            ["predictor", "t", "commands", "predictions", "correct", "net", "precision"],
            [
                [
                    r["predictor"],
                    _t(r["threshold"]),
                    r["commands"],
                    r["predictions"],
                    r["correct"],
                    r["net"],
                    r["precision"],
                ]
                for r in results["baseline"]["rows"]
                if r["predictor"] != "backoff"
            ],
        ),
        "",
        "Which commands the paper's predictor predicts (t = 0.7), against how often they occur:",
        "",
        md_table(
            ["command", "share of predictions", "share of commands"],
            [
                [s["command"], s["share_of_predictions"], s["share_of_commands"]]
                for s in results["baseline"]["shares_at_0.7"]
            ],
        ),
        "",
        "## Beyond the paper: the back-off predictor",
        "",
        "Longest matching suffix, never clearing; the same scenarios (pooled over thresholds) "
        "and the same all-users run.",
        "",
        md_table(
            ["scenario", "group", "points", "offline", "online", "difference", "p"],
            [
                [
                    r["scenario"],
                    r["group"] or "all",
                    r["points"],
                    r["offline_net"],
                    r["online_net"],
                    r["offline_net"] - r["online_net"],
                    r["p_value"],
                ]
                for r in backoff.pooled
            ],
        ),
        "",
        md_table(
            ["predictor", "t", "predictions", "correct", "net", "precision"],
            [
                [
                    r["predictor"],
                    _t(r["threshold"]),
                    r["predictions"],
                    r["correct"],
                    r["net"],
                    r["precision"],
                ]
                for r in results["baseline"]["rows"]
                if r["predictor"] in ("paper", "backoff")
            ],
        ),
        "",
        "Files: `points.csv` (every point), `scenarios.csv`, `pooled.csv`, `baseline.csv`, "
        "`backoff_*.csv`, `prediction_shares.csv`, `patterns_by_length.csv`; plots `fig*.png`, "
        "`backoff_vs_paper.png`.",
        "",
    ]
    path = out / "summary.md"
    path.write_text("\n".join(lines), "utf-8")
    return path


def write_phase2(
    out: Path, study: Study, result: phase2.Phase2Result, seed: int, *, plots: bool = True
) -> Path:
    """CSVs, plots (unless not ``plots``) and ``summary.md`` of phase 2 under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    rows = phase2.rows(result)
    write_csv(out / "accuracy.csv", rows)
    per_batch = [
        {"variant": v, "train_window": w, "test_window": tw, "batch": b, "accuracy": a}
        for (v, w, tw), values in result.accuracy.items()
        for b, a in enumerate(values)
    ]
    write_csv(out / "accuracy_per_batch.csv", per_batch)
    aggregates = [
        phase2.aggregate_test(result, v)
        for v in ("filtered", "filtered_confident", "filtered_frozen", "recency")
    ]
    write_csv(out / "aggregate.csv", aggregates)
    if plots:
        phase2_plots(out, rows, result.test_windows)

    def cell(r: dict[str, Any]) -> str:
        if r["mean"] is None:
            return "–"
        sd = "" if r["sd"] is None else f" ± {100 * r['sd']:.1f}"
        return f"{100 * r['mean']:.1f}{sd}"

    table = []
    for w in result.train_windows:
        for tw in result.test_windows:
            mine = {
                r["variant"]: r for r in rows if r["train_window"] == w and r["test_window"] == tw
            }
            f = mine["filtered"]
            table.append(
                [
                    w,
                    tw,
                    cell(mine["unfiltered"]),
                    cell(f),
                    None if f["coverage"] is None else f"{100 * f['coverage']:.1f}",
                    f["p_value"],
                    cell(mine["filtered_confident"]),
                    cell(mine["filtered_frozen"]),
                    cell(mine["recency"]),
                ]
            )
    n_train, n_test = result.splits[0]
    lines = [
        "# Phase II: grasping-stage classification (paper III-B)",
        "",
        _provenance(study, seed),
        "",
        f"{len(result.splits)} random batches of {n_train} training / {n_test} test sessions. "
        "MultinomialNB over the command counts of each window; a window's label is the stage of "
        "its last command. Accuracy in % (mean ± SD over batches). *Filtered*: only test windows "
        "whose last command Phase I (t = 0.7, table from the training sessions, learning "
        "within the test session as the engine does) predicted right; *coverage*: the share "
        "(%) of test windows that pass. p: two-tailed paired t-test, "
        "unfiltered vs filtered, over the batches. *Confident*: the looser filter (predicted "
        "with p ≥ 0.7, right or wrong). *Frozen*: right, with the training table not learning "
        "from the test session. *Recency*: counts + the last command, unfiltered.",
        "",
        md_table(
            [
                "train",
                "test",
                "unfiltered",
                "filtered",
                "coverage %",
                "p",
                "confident",
                "frozen",
                "recency",
            ],
            table,
        ),
        "",
        "Aggregate over every window pair and batch (Table III's last line):",
        "",
        md_table(
            ["against unfiltered", "pairs", "unfiltered mean", "mean", "p"],
            [
                [a["variant"], a["pairs"], a["unfiltered_mean"], a["mean"], a["p_value"]]
                for a in aggregates
            ],
        ),
        "",
        "## The paper's figures (Figs. 14-17, Table III)",
        "",
        "- unfiltered, test window 2-3: 81.3-92.5 %; test window 4-5 with training window 3-4: "
        "96.1-97.5 %;",
        "- filtered, test window 2: +5 to +14 points (p < 0.01); test window 3: equal except "
        "train 2 (unfiltered better, filtered SD 9.3);",
        "- train 3, filtered: 97 % at test 2, 95 % at test 3; train 4 / test 5: 100 %;",
        "- aggregate: equal at 95 % confidence, filtered better at 90 %.",
        "- The paper trained on windows 2..4 in its figures; we also report 5 and 6.",
        "",
        "Files: `accuracy.csv`, `accuracy_per_batch.csv`, `aggregate.csv`, "
        "`fig14-17_test_window_*.png`.",
        "",
    ]
    path = out / "summary.md"
    path.write_text("\n".join(lines), "utf-8")
    return path
