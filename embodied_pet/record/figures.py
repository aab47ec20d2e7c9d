"""The paper's figures: Fig. 4 (needs and process triggers over time), Fig. 5 (occurrence map)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from embodied_pet.record.colours import hex_colour
from embodied_pet.record.episode import EpisodeTable

PAPER_PROCESSES = (("hunger", "hunger", "eating"), ("play", "play", "playing"))
"""(process, need, consummatory activity) of the paper's pet, the default of both figures."""

_TRIGGER_LABELS = {"hunger": "eat"}  # the paper's Fig. 4 calls the hunger process "eating"


def fig4_needs(table: EpisodeTable, thresholds: dict[str, Sequence[float]], path: Path,
               title: str = "",
               processes: Sequence[tuple[str, str, str]] = PAPER_PROCESSES) -> None:
    """Need levels (top) and the trigger state of each process below, one row each.

    Args:
        processes: (process, need, activity) of each process, in the table's order.
    """
    t = table.column("tick")
    needs = list(dict.fromkeys(need for _, need, _ in processes))
    fig, axes = plt.subplots(1 + len(processes), 1, figsize=(10, 4 + len(processes)),
                             sharex=True, gridspec_kw={"height_ratios": [3] + [1] * len(processes)})
    ax = axes[0]
    for need in needs:
        colour = hex_colour(need)
        ax.plot(t, table.column(need), color=colour, lw=1.2, label=need)
        for level in thresholds.get(need, ()):
            ax.axhline(level, color=colour, lw=0.6, ls="--", alpha=0.6)
    ax.set_ylim(-0.02, 1.02)
    ax.set_ylabel("need")
    ax.legend(loc="upper right", ncols=len(needs), fontsize=8)
    ax.set_title(title or "Needs and process triggers")
    for ax, (name, need, _) in zip(axes[1:], processes, strict=True):
        ax.step(t, [int(v) for v in table.column(f"{name}_active")], where="post",
                color=hex_colour(need))
        ax.set_ylim(-0.2, 1.2)
        ax.set_yticks([0, 1])
        ax.set_ylabel(f"{_TRIGGER_LABELS.get(name, name)}\ntrigger")
    axes[-1].set_xlabel("tick")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig5_occurrences(table: EpisodeTable, food: Sequence[tuple[float, float]],
                     extent: tuple[float, float, float, float], cell: float, path: Path,
                     walls: Sequence[tuple[float, float, float, float]] = (),
                     title: str = "",
                     processes: Sequence[tuple[str, str, str]] = PAPER_PROCESSES) -> None:
    """Where the agent ate (purple) and played (red), or did each process's consummatory
    activity in its need's colour: circle area grows with the count at a cell.

    Transit (moving, idle) is left out. ``extent`` is (xmin, xmax, ymin, ymax); ``walls`` are
    rectangles (x, y, width, height) drawn in grey; ``cell`` bins positions.
    """
    xs, ys, acts = table.column("x"), table.column("y"), table.column("activity")
    colours = {activity: hex_colour(need) for _, need, activity in processes if activity}
    counts: dict[str, Counter[tuple[float, float]]] = {a: Counter() for a in colours}
    for x, y, a in zip(xs, ys, acts):
        if a in counts:
            counts[a][(round(x / cell) * cell, round(y / cell) * cell)] += 1
    fig, ax = plt.subplots(figsize=(6.5, 6.5 * (extent[3] - extent[2]) / (extent[1] - extent[0])))
    for (wx, wy, ww, wh) in walls:
        ax.add_patch(plt.Rectangle((wx, wy), ww, wh, color="0.6"))
    biggest = max([c for cnt in counts.values() for c in cnt.values()] or [1])
    for activity, colour in colours.items():
        cnt = counts[activity]
        if cnt:
            px, py = zip(*cnt)
            sizes = [600.0 * c / biggest for c in cnt.values()]
            ax.scatter(px, py, s=sizes, color=colour, alpha=0.45, edgecolors="none",
                       label=f"{activity} ({sum(cnt.values())} ticks)")
    fx, fy = zip(*food)
    ax.scatter(fx, fy, marker="x", color="black", s=60, label="food")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or "Occurrences of eating and playing")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
