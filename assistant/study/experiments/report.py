"""Report folders for the experiments: CSV of every number, PNG plots, a Markdown summary.

Plots follow the paper's figures: Figs. 4-6 (per user, objects 3-5, one threshold each),
Figs. 7-9 and 10 (net difference against the threshold, one line per object), Figs. 11-13 (per
user within a group), Figs. 14-17 (stage accuracy against the training window, one figure per
test window, unfiltered and filtered). matplotlib runs on the Agg backend (no screen).
"""

from __future__ import annotations

import csv
import logging
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

_LOGGER = logging.getLogger(__name__)


def write_csv(path: Path, rows: Sequence[dict[str, Any]]) -> Path:
    """Write ``rows`` (dicts with the same keys) as CSV; None is an empty cell."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        if not rows:
            return path
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: "" if v is None else v for k, v in row.items()})
    return path


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def fmt(value: Any, digits: int = 3) -> str:
    """A table cell: None as a dash, floats rounded, p-values in scientific form when small."""
    if value is None:
        return "–"
    if isinstance(value, float):
        if 0 < abs(value) < 10 ** (-digits):
            return f"{value:.1e}"
        return f"{value:.{digits}f}"
    return str(value)


def md_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


# -- phase 1 ---------------------------------------------------------------------------------


def _diff_by(points, key) -> dict:
    out: dict = {}
    for p in points:
        k = key(p)
        out[k] = out.get(k, 0) + p.offline_net - p.online_net
    return out


def phase1_plots(out: Path, result, study, thresholds: Sequence[float]) -> list[Path]:
    """The Figs. 4-13 analogues for one predictor's result."""
    plt = _pyplot()
    written: list[Path] = []
    later = study.objects[1:]

    def save(fig, name: str) -> None:
        path = out / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    per_user = [p for p in result.points if p.scenario == "per_user"]
    for t in (0.5, 0.6, 0.7):
        if t not in thresholds:
            continue
        diff = _diff_by(
            [p for p in per_user if p.threshold == t], lambda p: (p.user, p.object_name)
        )
        fig, ax = plt.subplots(figsize=(9, 3.6))
        width = 0.8 / max(len(later), 1)
        for j, obj in enumerate(later):
            xs = [study.number(u) + (j - (len(later) - 1) / 2) * width for u in study.users]
            ax.bar(
                xs,
                [diff.get((u, obj), 0) for u in study.users],
                width,
                label=f"object {study.objects.index(obj) + 2} ({obj})",
            )
        ax.axhline(0, color="black", lw=0.8)
        ax.set(
            xlabel="user",
            ylabel="net correct: offline − online",
            title=f"Scenario 1, per user, threshold {t}",
            xticks=range(1, len(study.users) + 1),
        )
        ax.legend(fontsize=8)
        save(fig, f"fig04-06_per_user_t{t:.1f}.png")

    def by_threshold(points, title: str, name: str, series) -> None:
        fig, ax = plt.subplots(figsize=(6, 3.6))
        for label, select in series:
            diff = _diff_by([p for p in points if select(p)], lambda p: p.threshold)
            ax.plot(list(thresholds), [diff.get(t, 0) for t in thresholds], marker="o", label=label)
        ax.axhline(0, color="black", lw=0.8)
        ax.set(xlabel="threshold t", ylabel="net correct: offline − online", title=title)
        ax.legend(fontsize=7, ncol=2)
        save(fig, name)

    def object_series(objects):
        return [
            (f"object {study.objects.index(o) + 2} ({o})", lambda p, o=o: p.object_name == o)
            for o in objects
        ]

    for group in study.group_names:
        pts = [p for p in result.points if p.scenario == "within_group" and p.group == group]
        by_threshold(
            pts,
            f"Scenario 2, {group} group",
            f"fig07-09_within_group_{group}.png",
            object_series(later),
        )
    pts = [p for p in result.points if p.scenario == "all_users"]
    by_threshold(pts, "Scenario 3, all users", "fig10_all_users.png", object_series(later))
    for group in study.group_names:
        pts = [p for p in result.points if p.scenario == "per_user_sequence" and p.group == group]
        series = [
            (f"user {study.number(u)}", lambda p, u=u: p.user == u) for u in study.users_of(group)
        ]
        by_threshold(
            pts,
            f"Scenario 4, {group} group (per-user sequence)",
            f"fig11-13_per_user_sequence_{group}.png",
            series,
        )
    return written


def backoff_plot(out: Path, paper, backoff, thresholds: Sequence[float]) -> Path:
    """Offline − online net per scenario and threshold: the paper's predictor and back-off."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for result, style in ((paper, "-"), (backoff, "--")):
        for scenario in ("per_user", "within_group", "all_users", "per_user_sequence"):
            rows = [r for r in result.rows if r["scenario"] == scenario and r["group"] is None]
            ax.plot(
                [r["threshold"] for r in rows],
                [r["offline_net"] - r["online_net"] for r in rows],
                style,
                marker="o",
                label=f"{result.predictor}: {scenario}",
            )
    ax.axhline(0, color="black", lw=0.8)
    ax.set(
        xlabel="threshold t",
        ylabel="net correct: offline − online",
        title="The paper's predictor (solid) and back-off (dashed)",
    )
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = out / "backoff_vs_paper.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# -- phase 2 ---------------------------------------------------------------------------------


def phase2_plots(out: Path, rows: Sequence[dict[str, Any]], test_windows: Sequence[int]):
    """Figs. 14-17 analogues: accuracy vs training window for each test window."""
    plt = _pyplot()
    written = []
    styles = {
        "unfiltered": ("o-", "unfiltered"),
        "filtered": ("s-", "filtered (Phase I, 0.7)"),
        "recency": ("^--", "unfiltered, recency features"),
    }
    for tw in test_windows:
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        for variant, (style, label) in styles.items():
            mine = [
                r
                for r in rows
                if r["test_window"] == tw and r["variant"] == variant and r["mean"] is not None
            ]
            ax.errorbar(
                [r["train_window"] for r in mine],
                [100 * r["mean"] for r in mine],
                yerr=[100 * (r["sd"] or 0) for r in mine],
                fmt=style,
                capsize=3,
                label=label,
            )
        ax.set(
            xlabel="training window (commands)",
            ylabel="stage accuracy (%)",
            title=f"Test window of {tw} commands (mean ± SD over batches)",
        )
        ax.set_xticks(sorted({r["train_window"] for r in rows}))
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = out / f"fig14-17_test_window_{tw}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written
