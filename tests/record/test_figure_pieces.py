"""Fig. 4's lines are whole (issue 17, item 13): drawn in pieces that share their ends, each small
enough that Agg's chunking, which drops the segments around its chunk boundaries, never cuts it;
its trigger rows are labelled with the library's process names."""

from __future__ import annotations

import itertools

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.backends import backend_agg

from embodied_pet.runner import figures


@pytest.mark.parametrize("n", [2, 99, 100, 101, 199, 250, 4002])
def test_pieces_share_their_ends_and_make_the_whole_line(n):
    t = np.arange(n, dtype=float)
    v = np.sin(t)
    parts = figures.pieces(t, v)
    assert all(2 <= len(tt) <= figures.PIECE_POINTS for tt, _ in parts)
    for (ta, va), (tb, vb) in itertools.pairwise(parts):
        assert (ta[-1], va[-1]) == (tb[0], vb[0])
    joined = np.concatenate([parts[0][0], *(tt[1:] for tt, _ in parts[1:])])
    assert np.array_equal(joined, t)


def test_a_piece_needs_two_points():
    with pytest.raises(ValueError, match="at least 2 points"):
        figures.pieces([0, 1, 2], [0, 1, 2], size=1)


def _ink_columns(draw) -> np.ndarray:
    with plt.rc_context(figures._RC):
        fig, ax = plt.subplots(figsize=(10, 3))
        draw(ax)
        ax.set_xlim(0, 499)
        ax.set_ylim(0, 1)
        ax.axis("off")
        fig.canvas.draw()
        red = np.asarray(fig.canvas.buffer_rgba())[..., 0].copy()
        plt.close(fig)
    inked = (red < 128).any(axis=0)
    span = np.flatnonzero(inked)
    return inked[span.min():span.max()]


def test_a_need_line_has_no_gap_where_agg_would_have_cut_it():
    t = np.arange(500.0)
    v = 0.5 + 0.3 * np.sin(t / 40)
    whole = _ink_columns(lambda ax: ax.plot(t, v, color="k", lw=1.2))
    pieced = _ink_columns(lambda ax: figures._line(ax, t, v, color="k", lw=1.2))
    assert not whole.all()  # the bug this guards against: Agg's chunks leave blank columns
    assert pieced.all()


def test_fig4_hands_agg_no_line_it_would_chunk(tmp_path, monkeypatch):
    longest: list[int] = []
    real = backend_agg.RendererAgg.draw_path

    def draw_path(self, gc, path, transform, rgbFace=None):
        if rgbFace is None:
            longest.append(len(path.vertices))
        return real(self, gc, path, transform, rgbFace)

    monkeypatch.setattr(backend_agg.RendererAgg, "draw_path", draw_path)
    n = 20_000
    t = np.arange(n, dtype=float)
    series = {"tick": t, "hunger": (t % 97) / 97, "play": (t % 53) / 53,
              "hunger_active": (t // 31) % 2, "play_active": (t // 17) % 2}
    figures.fig4_needs(series, {"hunger": [0.7]}, tmp_path / "fig4.png")
    assert max(longest) <= figures._RC["agg.path.chunksize"]


def test_the_trigger_rows_are_labelled_with_the_librarys_process_names(tmp_path, monkeypatch):
    labels: list[str] = []
    real = matplotlib.axes.Axes.set_ylabel

    def set_ylabel(self, label, *args, **kwargs):
        labels.append(label)
        return real(self, label, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "set_ylabel", set_ylabel)
    t = np.arange(10.0)
    series = {"tick": t, "hunger": t / 10, "play": t / 10, "hunger_active": t % 2,
              "play_active": t % 2}
    figures.fig4_needs(series, {}, tmp_path / "fig4.png")
    assert labels == ["need", "hunger\ntrigger", "play\ntrigger"]
