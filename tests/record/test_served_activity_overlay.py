"""The overlay says what the episode table says: resting at a dock is ``resting`` while the rest
process is active (the body reports ``eating``), in the rest need's colour (issue 17, item 3)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from embodied_pet import config, runner
from embodied_pet.colours import activity_colours, need_colour
from embodied_pet.record.hud import draw_hud
from embodied_pet.record.video_recorder import Panel, hud_state

REST = str(Path(__file__).parents[1] / "validate" / "libs" / "rest.py") + ":LIBRARY"


def test_the_overlay_says_resting_on_a_tick_the_table_does():
    lib = config.load_library(REST)
    cfg = config.validate({**config.defaults(lib), "body": "grid", "library": REST,
                           "ticks": 600})
    ep = runner.build(cfg)
    activity = ep.table.columns.index("activity")
    for _ in range(600):
        runner.step(ep)
        if ep.table.rows[-1][activity] == "resting":
            break
    else:
        raise AssertionError("the pet never rested in 600 ticks")
    assert ep.body.activity == "eating"  # what the body itself reports at the dock
    state = hud_state(ep)
    assert state.active == "rest" and state.activity == "resting"
    assert state.needs.keys() == {"hunger", "play", "rest"}
    frame = draw_hud(np.zeros((240, 320, 3), np.uint8), state)
    assert frame[:40].any()
    panel = Panel(ep, (320, 240))
    try:
        picture, shown = panel.picture()
        assert shown is not None and shown.activity == "resting" and picture.shape == (240, 320, 3)
    finally:
        panel.close()
    ep.agent.close()


def test_a_served_activity_is_drawn_in_its_needs_colour():
    colours = activity_colours(config.load_library(REST))
    assert colours == {"eating": need_colour("hunger"), "playing": need_colour("play"),
                       "resting": need_colour("rest")}
