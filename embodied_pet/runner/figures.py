"""The paper's figures: Fig. 4 (needs and process triggers over time), Fig. 5 (occurrence map)."""

from __future__ import annotations

import csv
import itertools
from array import array
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from embodied_pet.colours import hex_colour

PAPER_PROCESSES = (("hunger", "hunger", "eating"), ("play", "play", "playing"))
"""(process, need, consummatory activity) of the paper's pet, the default of both figures."""


Series = Mapping[str, Sequence[float]]
Occurrences = Mapping[str, Counter[tuple[float, float]]]


def read_episode(path: Path, processes: Sequence[tuple[str, str, str]],
                 cell: float) -> tuple[dict[str, array], dict[str, Counter[tuple[float, float]]]]:
    """What the figures need from an ``episode.csv``, read in one pass with flat memory: the
    tick, need and process series (compact arrays) and, per consummatory activity, how often
    it happened at each ``cell``-wide place.

    The activity is the table's (the agent's): a process's own activity where the library
    declares which of the body's reports serve it (``resting`` at a dock, which the body calls
    ``eating``), so Fig. 5 counts it where the table does."""
    needs = list(dict.fromkeys(n for _, n, _ in processes))
    names = ["tick", *needs, *(f"{p}_active" for p, _, _ in processes)]
    series = {name: array("d") for name in names}
    counts: dict[str, Counter[tuple[float, float]]] = {a: Counter() for _, _, a in processes if a}
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        index = [header.index(n) for n in names]
        x, y, act = header.index("x"), header.index("y"), header.index("activity")
        for row in reader:
            for name, i in zip(names, index, strict=True):
                series[name].append(float(row[i]))
            where = counts.get(row[act])
            if where is not None:
                where[(round(float(row[x]) / cell) * cell, round(float(row[y]) / cell) * cell)] += 1
    return series, counts


PLOT_POINTS = 2000
"""A need line is drawn from at most about twice this many points (its min and max per bucket),
so the figure of a long episode costs no more memory than a short one's and looks the same."""

_RC: dict[Any, Any] = {"agg.path.chunksize": 200}
"""Agg rasterises a line in runs of this many vertices: a dense zigzag (a need cycling many
times across the figure) otherwise holds a cell per pixel it crosses, tens of MB at once."""

PIECE_POINTS = 100
"""A line of the figures is drawn as pieces of at most this many points, each starting at the
point where the one before ends. Agg's own chunking (``agg.path.chunksize``) drops the two
segments around each of its chunk boundaries (matplotlib's ``RendererAgg.draw_path``): a need
line drawn whole had a gap every 200 vertices. A piece stays under that size, a step line's
too (twice its points less one vertex), so Agg draws each whole, in as little memory."""


def pieces(t: Sequence[float] | np.ndarray, v: Sequence[float] | np.ndarray,
           size: int = PIECE_POINTS) -> list[tuple[np.ndarray, np.ndarray]]:
    """``(t, v)`` cut into runs of at most ``size`` points, consecutive runs sharing their
    boundary point, so that drawn one after another they make the whole line without a gap."""
    if size < 2:
        raise ValueError(f"a piece needs at least 2 points, got {size}")
    t_arr, v_arr = np.asarray(t, float), np.asarray(v, float)
    n = len(t_arr)
    if n <= size:
        return [(t_arr, v_arr)]
    starts = range(0, n - 1, size - 1)
    return [(t_arr[a:a + size], v_arr[a:a + size]) for a in starts]


def _line(ax: Any, t: Sequence[float] | np.ndarray, v: Sequence[float] | np.ndarray,
          label: str | None = None, **style: Any) -> None:
    """Draw a line as :func:`pieces` in one style (``label`` on the first, for the legend)."""
    for i, (tt, vv) in enumerate(pieces(t, v)):
        ax.plot(tt, vv, label=label if i == 0 else None, **style)


def envelope(t: Sequence[float], v: Sequence[float],
             buckets: int = PLOT_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """The points of a line that show its shape: all of them if few, else the minimum and
    maximum of each of ``buckets`` equal runs of points, in their order."""
    t_arr, v_arr = np.asarray(t, float), np.asarray(v, float)
    n = len(v_arr)
    if n <= 2 * buckets:
        return t_arr, v_arr
    edges = np.linspace(0, n, buckets + 1).astype(int)
    keep = [0, n - 1]
    for a, b in itertools.pairwise(edges):
        chunk = v_arr[a:b]
        keep += [a + int(np.argmin(chunk)), a + int(np.argmax(chunk))]
    idx = np.unique(keep)
    return t_arr[idx], v_arr[idx]


def changes(t: Sequence[float], v: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The points of a step series where it changes (and its ends): the same step plot."""
    t_arr, v_arr = np.asarray(t, float), np.asarray(v, float)
    if len(v_arr) < 3:
        return t_arr, v_arr
    idx = np.flatnonzero(np.diff(v_arr)) + 1
    idx = np.unique(np.concatenate(([0], idx, [len(v_arr) - 1])))
    return t_arr[idx], v_arr[idx]


def trigger_label(process: str) -> str:
    """The y label of a process's trigger row in Fig. 4: the library's name for the process
    (``hunger\ntrigger``)."""
    return f"{process}\ntrigger"


def fig5_title(processes: Sequence[tuple[str, str, str]], body: str) -> str:
    """Fig. 5's title: the library's consummatory activities, ``Occurrences of eating, playing
    and resting (grid pet)``."""
    names = list(dict.fromkeys(a for _, _, a in processes if a))
    activities = " and ".join(filter(None, (", ".join(names[:-1]), names[-1]))) if names else "-"
    return f"Occurrences of {activities} ({body} pet)"


def fig4_needs(series: Series, thresholds: Mapping[str, Sequence[float]], path: Path,
               title: str = "",
               processes: Sequence[tuple[str, str, str]] = PAPER_PROCESSES) -> None:
    """Need levels (top) and the trigger state of each process below, one row each.

    Args:
        series: ``tick``, each need and ``<process>_active`` over the episode.
        processes: (process, need, activity) of each process, in the table's order.
    """
    with plt.rc_context(_RC):
        _draw_fig4(series, thresholds, path, title, processes)


def _draw_fig4(series: Series, thresholds: Mapping[str, Sequence[float]], path: Path,
               title: str, processes: Sequence[tuple[str, str, str]]) -> None:
    t = series["tick"]
    needs = list(dict.fromkeys(need for _, need, _ in processes))
    fig, axes = plt.subplots(1 + len(processes), 1, figsize=(10, 4 + len(processes)),
                             sharex=True, gridspec_kw={"height_ratios": [3] + [1] * len(processes)})
    ax = axes[0]
    for need in needs:
        colour = hex_colour(need)
        _line(ax, *envelope(t, series[need]), color=colour, lw=1.2, label=need)
        for level in thresholds.get(need, ()):
            ax.axhline(level, color=colour, lw=0.6, ls="--", alpha=0.6)
    ax.set_ylim(-0.02, 1.02)
    ax.set_ylabel("need")
    ax.legend(loc="upper right", ncols=len(needs), fontsize=8)
    ax.set_title(title or "Needs and process triggers")
    for ax, (name, need, _) in zip(axes[1:], processes, strict=True):
        _line(ax, *changes(t, series[f"{name}_active"]), drawstyle="steps-post",
              color=hex_colour(need))
        ax.set_ylim(-0.2, 1.2)
        ax.set_yticks([0, 1])
        ax.set_ylabel(trigger_label(name))
    axes[-1].set_xlabel("tick")
    _margins(fig, left=0.75, right=0.12, bottom=0.5, top=0.35)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _margins(fig: Any, left: float, right: float, bottom: float, top: float) -> None:
    """Fixed margins round the axes, in inches: what ``tight_layout`` finds for these figures'
    labels (a 0-1 axis, two-line row labels), without the extra draw it costs (0.1 s)."""
    w, h = fig.get_size_inches()
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                        hspace=0.12)


def fig5_occurrences(counts: Occurrences, food: Sequence[tuple[float, float]],
                     extent: tuple[float, float, float, float], path: Path,
                     walls: Sequence[tuple[float, float, float, float]] = (),
                     title: str = "",
                     processes: Sequence[tuple[str, str, str]] = PAPER_PROCESSES) -> None:
    """Where the agent ate (purple) and played (red), or did each process's consummatory
    activity in its need's colour: circle area grows with the count at a place; the legend
    gives each activity's ticks (an activity that never happened too, at 0).

    Transit (moving, idle) is left out. ``counts``: per activity, ticks per place (see
    :func:`read_episode`); ``extent`` is (xmin, xmax, ymin, ymax); ``walls`` are rectangles
    (x, y, width, height) drawn in grey.
    """
    colours = {activity: hex_colour(need) for _, need, activity in processes if activity}
    fig, ax = plt.subplots(figsize=(6.5, 6.5 * (extent[3] - extent[2]) / (extent[1] - extent[0])))
    for (wx, wy, ww, wh) in walls:
        ax.add_patch(plt.Rectangle((wx, wy), ww, wh, color="0.6"))
    biggest = max([c for cnt in counts.values() for c in cnt.values()] or [1])
    for activity, colour in colours.items():
        cnt = counts.get(activity, Counter())
        if cnt:
            px, py = zip(*cnt)
            sizes = [600.0 * c / biggest for c in cnt.values()]
            ax.scatter(px, py, s=sizes, color=colour, alpha=0.45, edgecolors="none",
                       label=f"{activity} ({sum(cnt.values())} ticks)")
        else:  # in the legend all the same: the title names it, the legend says it never was
            ax.scatter([], [], s=60, color=colour, alpha=0.45, edgecolors="none",
                       label=f"{activity} (0 ticks)")
    fx, fy = zip(*food)
    ax.scatter(fx, fy, marker="x", color="black", s=60, label="food")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or "Occurrences of eating and playing")
    _margins(fig, left=0.55, right=0.15, bottom=0.4, top=0.35)
    fig.savefig(path, dpi=110)
    plt.close(fig)
