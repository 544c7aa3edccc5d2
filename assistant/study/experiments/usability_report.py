"""The usability study's report folder: runs.csv, box plots after Figs. 18–19, summary.md.

Every number comes from ``usability_stats.figures`` (computed from the runs); the paper's figures
are printed beside them for comparison, never in their place.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from assistant.study.experiments import usability, usability_stats
from assistant.study.experiments.report import _pyplot, fmt, md_table, write_csv
from assistant.study.experiments.runs import StudyResult

_LOGGER = logging.getLogger(__name__)

LABELS: dict[str, str] = {
    "off": "study 1 (learner off)",
    "auto": "study 2 (learner on)",
    "auto_orient": "learner on + orientation",
}
"""How each condition is named in plots and tables."""
MEAN_MARK = {"marker": "D", "markerfacecolor": "none"}
"""The mean as a hollow diamond; whiskers reach the minimum and maximum (as Figs. 18–19)."""


def box_plots(out: Path, result: StudyResult) -> list[Path]:
    """Fig. 18 (time per condition, all users) and Fig. 19 (per group), in minutes."""
    plt = _pyplot()
    runs = result.runs
    present = [c for c in usability.CONDITIONS if any(r.condition == c for r in runs)]
    paths = []
    fig, ax = plt.subplots(figsize=(6, 4))
    data = [[r.time_s / 60 for r in runs if r.condition == c] for c in present]
    ax.boxplot(data, whis=(0, 100), showmeans=True, meanprops=MEAN_MARK)
    ax.set_xticks(range(1, len(present) + 1), [LABELS[c] for c in present], fontsize=8)
    ax.set_ylabel("time to grasp (minutes)")
    ax.set_title("Time per session (after Fig. 18)")
    fig.tight_layout()
    paths.append(out / "fig18_time.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)

    splits = ("beginner", "nonbeginner")
    fig, axes = plt.subplots(1, len(splits), figsize=(9, 4), sharey=True)
    for ax, split in zip(axes, splits, strict=True):
        data = [
            [r.time_s / 60 for r in runs if r.condition == c and usability_stats.in_row(r, split)]
            for c in present
        ]
        ax.boxplot(data, whis=(0, 100), showmeans=True, meanprops=MEAN_MARK)
        ax.set_xticks(range(1, len(present) + 1), [c for c in present], fontsize=8)
        ax.set_title(split)
    axes[0].set_ylabel("time to grasp (minutes)")
    fig.suptitle("Time per group (after Fig. 19)")
    fig.tight_layout()
    paths.append(out / "fig19_time_by_group.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    return paths


def write_report(
    out: Path,
    result: StudyResult,
    source: str,
    conservative: StudyResult | None = None,
) -> Path:
    """Write runs.csv, the box plots and summary.md into ``out``; returns summary.md's path."""
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "runs.csv", usability_stats.rows(result))
    figures = usability_stats.figures(result)
    plots = box_plots(out, result) if result.runs else []
    lines = [
        "# Usability study (paper section IV-B)",
        "",
        f"Sessions: {source}; seeds {figures['seeds'] or '-'}; {len(result.runs)} runs; "
        f"times {'measured (wall clock)' if figures['measured'] == [True] else 'modelled'} "
        "(assistant/study/timing.py).",
        "",
        "## Table IV: means per group and condition",
        "",
    ]
    header = ["group", *[f"{LABELS[c]}: commands / time (s)" for c in usability.CONDITIONS]]
    body = []
    for split, row in figures["table_iv"].items():
        cells = [split]
        for c in usability.CONDITIONS:
            v = row.get(c)
            cells.append(
                "-" if v is None else f"{fmt(v['mean_commands'], 1)} / {fmt(v['mean_time_s'], 1)}"
            )
        body.append(cells)
    lines += [md_table(header, body), ""]
    lines += ["## Headline, beside the paper", ""]
    conds = figures["conditions"]
    paper = usability_stats.PAPER
    head = [
        ("time reduction, learner on", figures["time_reduction"], paper["time_reduction"]),
        ("command reduction, learner on", figures["command_reduction"], paper["commands"]),
        ("time reduction, with orientation", figures["time_reduction_orient"], "-"),
        ("command reduction, with orientation", figures["command_reduction_orient"], "-"),
        ("p (time), all", figures["p_time"], paper["p_time"]["all"]),
        ("p (commands), all", figures["p_commands"], paper["p_commands"]["all"]),
    ]
    for c in ("auto", "auto_orient"):
        if c in conds:
            v = conds[c]
            moves = v["approaches"]
            kept = f"{moves - v['undone']} of {moves} moves" if moves else "no moves"
            head += [
                (f"runs in which the learner moved the arm ({c})",
                 f"{v['triggered_runs']} of {v['runs']}", "-"),
                (f"first trigger, median command ({c})", v["first_trigger_median"], 7),
                (f"satisfaction proxy: moves not undone ({c})", kept, paper["satisfied"]),
                (f"runs within ten commands ({c})", f"{v['within_ten_commands']} of {v['runs']}",
                 "most, expected"),
                (f"ceiling: command reduction had every move left only the close ({c})",
                 figures["command_reduction_ceiling"][c], "-"),
            ]  # fmt: skip
    head += [(f"mean arm motion per run, s ({c})", conds[c]["mean_motion_s"], "-") for c in conds]
    lines += [md_table(["figure", "ours", "paper"], [[a, fmt(b), c] for a, b, c in head]), ""]
    for name, key in (("learner on", "tests_auto"), ("with orientation", "tests_orient")):
        rows = figures[key]
        if not rows:
            continue
        lines += [f"## Tables V–VI: paired two-tailed t-tests, off vs {name}", ""]
        body = [
            [
                split,
                row["pairs"],
                *_side(row, "off"),
                *_side(row, "auto" if key == "tests_auto" else "auto_orient"),
                fmt(row["p_time"], 4),
                fmt(row["p_commands"], 4),
            ]
            for split, row in rows.items()
        ]
        header = [
            "group",
            "pairs",
            "off mean",
            "SD",
            "SE",
            "on mean",
            "SD",
            "SE",
            "p time",
            "p cmds",
        ]
        lines += [md_table(header, body), ""]
    lines += _learning_curve(figures)
    lines += _per_user(figures)
    lines += _assumptions(figures, conservative)
    spread = figures["per_seed"]["spread"]
    lines += ["## Spread across seeds", ""]
    lines += [
        md_table(
            ["figure", "mean", "SD", "min", "max"],
            [
                [k, fmt(v["mean"]), fmt(v["sd"]), fmt(v["min"]), fmt(v["max"])]
                for k, v in spread.items()
            ],
        ),
        "",
    ]
    lines += [f"Plots: {', '.join(p.name for p in plots) or 'none'}.", ""]
    path = out / "summary.md"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def _side(row: dict[str, Any], name: str) -> list[str]:
    v = row.get(name) or {}
    return [fmt(v.get("mean_time_s"), 1), fmt(v.get("sd_time_s"), 1), fmt(v.get("se_time_s"), 2)]


def _learning_curve(figures: dict[str, Any]) -> list[str]:
    """The K-th time each user grasped each object: mean commands and time per condition."""
    reps = figures["repetitions"]
    if len(reps) < 2:
        return []
    header = ["repetition", *[f"{LABELS[c]}: commands / time (s)" for c in usability.CONDITIONS]]
    body = []
    for rep in reps:
        cells = [str(rep["repetition"])]
        for c in usability.CONDITIONS:
            v = rep["conditions"].get(c)
            cells.append(
                "-" if v is None else f"{fmt(v['mean_commands'], 2)} / {fmt(v['mean_time_s'], 1)}"
            )
        body.append(cells)
    return ["## The learning curve: each user grasps each object again", "",
            md_table(header, body), ""]  # fmt: skip


def _per_user(figures: dict[str, Any]) -> list[str]:
    """Paired t-tests with one pair per user (the mean of their objects), beside the per-run."""
    rows = [
        [c, v["users"], fmt(v["p_time"], 4), fmt(v["p_commands"], 4)]
        for c, v in figures["per_user"].items()
        if v["users"]
    ]
    if not rows:
        return []
    return [
        "## Paired by user (a user's objects are not independent)",
        "",
        md_table(["off vs", "users", "p time", "p commands"], rows),
        "",
    ]


def _assumptions(figures: dict[str, Any], conservative: StudyResult | None) -> list[str]:
    """Each unmeasured assumption on and off, and the conservative run with all of them."""
    lines = ["## Unmeasured assumptions, registered and least favourable (docs/study.md)", ""]
    body = [
        [
            row["assumption"],
            str(row["registered"]),
            str(row["conservative"]),
            fmt(row["time_reduction_orient"]),
            "needs its own run (--assume)"
            if row["time_reduction_orient_conservative"] is None
            else fmt(row["time_reduction_orient_conservative"]),
        ]
        for row in figures["assumptions"]
    ]
    header = ["assumption", "registered", "conservative", "time reduction (orient)", "with it"]
    lines += [md_table(header, body), ""]
    if conservative is not None:
        low = usability_stats.json_figures(conservative)
        lines += [
            f"All at once (the conservative run, its own sessions): time reduction with "
            f"orientation {fmt(low['time_reduction_orient'])}, command reduction "
            f"{fmt(low['command_reduction_orient'])}.",
            "",
        ]
    return lines
