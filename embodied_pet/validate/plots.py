"""Figures of a sweep's report (matplotlib, PNG): step success per body, the distribution of each
need's level, ticks to the goal per step and body, each process's efficiency per body."""

from __future__ import annotations

import functools
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from embodied_pet.colours import hex_colour
from embodied_pet.side_by_side import side_by_side

DPI = 90


def _bodies(report: Any) -> list[str]:
    return list(dict.fromkeys(j.body for j in report.jobs))


def success_heatmap(report: Any, path: Path) -> bool:
    """Steps (rows) x bodies (columns): the pooled reach rate (done / the attempts not
    preempted), in each cell."""
    rows = report.parity()
    bodies = _bodies(report)
    if not rows:
        return False
    data = np.array([[r[f"{b}.reach"] for b in bodies] for r in rows], float)
    fig, ax = plt.subplots(figsize=(1.6 + 1.4 * len(bodies), 0.8 + 0.45 * len(rows)))
    image = ax.imshow(np.ma.masked_invalid(data), cmap="RdYlGn", vmin=0.0, vmax=1.0,
                      aspect="auto")
    for (i, j), v in np.ndenumerate(data):
        ax.text(j, i, "-" if math.isnan(v) else f"{v:.2f}", ha="center", va="center", fontsize=9)
    ax.set_xticks(range(len(bodies)), bodies)
    ax.set_yticks(range(len(rows)), [r["step"] for r in rows])
    ax.set_title("steps reaching their goal, per body")
    fig.colorbar(image, ax=ax, fraction=0.05)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


def need_distributions(report: Any, path: Path) -> bool:
    """Per need, the share of ticks spent at each level, one line per body."""
    hist: dict[str, dict[str, np.ndarray]] = defaultdict(dict)
    for job, res in zip(report.jobs, report.results, strict=True):
        for need, counts in res.get("need_histograms", {}).items():
            h = hist[need].setdefault(job.body, np.zeros(len(counts)))
            h += counts
    if not hist:
        return False
    fig, axes = plt.subplots(1, len(hist), figsize=(4 * len(hist), 3), squeeze=False)
    styles = ("-", "--", ":", "-.")
    for ax, (need, per_body) in zip(axes[0], hist.items(), strict=True):
        for k, (body, counts) in enumerate(per_body.items()):
            share = counts / counts.sum()
            edges = np.linspace(0.0, 1.0, len(counts) + 1)
            ax.stairs(share, edges, color=hex_colour(need), ls=styles[k % len(styles)],
                      lw=1.5, label=body)
        ax.set_xlabel(f"{need} level")
        ax.set_ylabel("share of ticks")
        ax.legend(fontsize=8)
    fig.suptitle("need levels over all episodes")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


def _grouped_boxes(groups: dict[str, dict[str, list[float]]], bodies: list[str], title: str,
                   ylabel: str, path: Path) -> bool:
    names = [g for g, per in groups.items() if any(per.get(b) for b in bodies)]
    if not names:
        return False
    fig, ax = plt.subplots(figsize=(min(9.0, max(4.0, 0.9 * len(names) * len(bodies))), 3.2))
    width = 0.8 / len(bodies)
    for k, body in enumerate(bodies):
        data = [groups[g].get(body) or [math.nan] for g in names]
        pos = [i + (k - (len(bodies) - 1) / 2) * width for i in range(len(names))]
        box = ax.boxplot(data, positions=pos, widths=width * 0.9, patch_artist=True,
                         manage_ticks=False)
        for patch in box["boxes"]:
            patch.set_facecolor(f"C{k}")
            patch.set_alpha(0.5)
        ax.plot([], [], color=f"C{k}", lw=6, alpha=0.5, label=body)
    ax.set_xticks(range(len(names)), names)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


def ticks_to_goal(report: Any, path: Path) -> bool:
    """Per step and body, the episodes' median ticks to the goal."""
    groups: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for s in report.steps:
        if not math.isnan(s["ticks_median"]):
            groups[s["step"]][s["body"]].append(s["ticks_median"])
    return _grouped_boxes(groups, _bodies(report), "ticks to the goal (episode medians)",
                          "ticks", path)


def efficiency(report: Any, path: Path) -> bool:
    """Per process and body, the episodes' efficiency (activity ticks / active ticks)."""
    groups: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for e in report.episodes:
        for key, value in e.items():
            if key.endswith(".efficiency") and isinstance(value, float) and not math.isnan(value):
                groups[key.split(".")[0]][e["body"]].append(value)
    return _grouped_boxes(groups, _bodies(report), "process efficiency per episode",
                          "efficiency", path)


FIGURES = (("steps reaching their goal per body", "success.png", success_heatmap),
           ("need levels", "needs.png", need_distributions),
           ("ticks to the goal", "ticks_to_goal.png", ticks_to_goal),
           ("process efficiency", "efficiency.png", efficiency))


def write_all(report: Any, folder: Path) -> list[tuple[str, Path]]:
    """Every figure the report has data for, as PNG files in ``folder``, drawn side by side
    (:func:`~embodied_pet.side_by_side.side_by_side`)."""
    folder.mkdir(parents=True, exist_ok=True)
    pieces = [functools.partial(draw, report, folder / filename) for _, filename, draw in FIGURES]
    drawn = side_by_side(pieces)  # each figure in a forked helper at the same time
    return [(name, folder / filename)
            for (name, filename, _), done in zip(FIGURES, drawn, strict=True) if done]
