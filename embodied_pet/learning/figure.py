"""The figure of a discovery: each need's efficiency against the exploration episodes, per body
(``discovery.png``). Imports matplotlib; :mod:`embodied_pet.learning.discovery` does not."""

from __future__ import annotations

import statistics
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from embodied_pet.learning.discovery import Candidate, Discovery

MARKERS = "osD^vP*X"


def draw(d: Discovery, path: Path) -> None:
    """One panel per need: a dot per exploration episode that ran the need's process (its
    efficiency, the candidate by marker, the body by colour), and per body the mean efficiency
    of the candidate finally kept, over the episodes that tried it so far."""
    needs = list(d.chosen)
    fig, axes = plt.subplots(1, len(needs), figsize=(5.5 * len(needs), 3.8), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, need in zip(axes[0], needs, strict=True):
        for b, body in enumerate(d.bodies):
            trials = [t for t in d.trials if t.body == body]
            colour = colours[b % len(colours)]
            for c, candidate in enumerate(d.candidates[need]):
                xs = [i + 1 for i, t in enumerate(trials)
                      if t.chosen[need] == candidate and t.efficiency.get(need) is not None]
                ys = [trials[x - 1].efficiency[need] for x in xs]
                ax.scatter(xs, ys, s=14, color=colour, marker=MARKERS[c % len(MARKERS)],
                           alpha=0.55, label=candidate.describe() if b == 0 else None)
            ax.plot(*_kept_so_far(trials, need, d.chosen[need]), color=colour, lw=1.6,
                    label=f"{body}: {d.chosen[need].describe()} (kept), mean so far")
        ax.set_title(f"{need}: efficiency per exploration episode")
        ax.set_xlabel("exploration episode (per body)")
        ax.set_ylabel(f"{need} efficiency")
        ax.set_ylim(-0.03, 1.03)
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)  # into the run folder's staging copy: renamed whole, or not at all
    plt.close(fig)


def _kept_so_far(trials: list, need: str, kept: Candidate) -> tuple[list[int], list[float]]:
    xs, ys, got = [], [], []
    for i, t in enumerate(trials, 1):
        value = t.efficiency.get(need)
        if t.chosen[need] == kept and value is not None:
            got.append(value)
            xs.append(i)
            ys.append(statistics.fmean(got))
    return xs, ys
