"""The paper's figures: long episodes are drawn from few points without changing the picture."""

import numpy as np

from embodied_pet.runner.figures import changes, envelope


def test_a_long_need_line_keeps_its_shape_in_few_points():
    t = np.arange(100_000, dtype=float)
    v = (np.sin(t / 900.0) + 1) / 2
    v[31_337] = 1.0  # a one-tick spike survives
    v[77_000] = 0.0
    tt, vv = envelope(t, v, buckets=500)
    assert len(tt) <= 1002 and np.all(np.diff(tt) > 0)
    assert vv.max() == 1.0 and vv.min() == 0.0 and 31_337 in tt and 77_000 in tt
    assert tt[0] == 0 and tt[-1] == 99_999


def test_a_short_line_is_drawn_whole():
    t, v = np.arange(10.0), np.linspace(0, 1, 10)
    tt, vv = envelope(t, v, buckets=500)
    assert np.array_equal(tt, t) and np.array_equal(vv, v)


def test_a_trigger_series_keeps_exactly_its_switches():
    v = np.array([0, 0, 1, 1, 1, 0, 0, 1, 1], float)
    t = np.arange(len(v), dtype=float)
    tt, vv = changes(t, v)
    assert tt.tolist() == [0, 2, 5, 7, 8] and vv.tolist() == [0, 1, 0, 1, 1]
    # a post-step plot through these points is the same function of t
    assert all(vv[np.searchsorted(tt, x, side="right") - 1] == v[int(x)] for x in t)
