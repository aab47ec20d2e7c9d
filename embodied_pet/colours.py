"""The colour of each need, shared by the figures, the video overlay and the rerun recording."""

from __future__ import annotations

import zlib
from typing import Any

RGB = tuple[int, int, int]

NEED_COLOURS: dict[str, RGB] = {"hunger": (0x7B, 0x2C, 0xBF), "play": (0xD6, 0x28, 0x28)}
"""RGB: hunger (eating) purple, play red, as in the paper's Fig. 4 and Fig. 5."""

PALETTE: tuple[RGB, ...] = ((0x1F, 0x77, 0xB4), (0x2C, 0xA0, 0x2C), (0xFF, 0x7F, 0x0E),
                            (0x17, 0xBE, 0xCF), (0x8C, 0x56, 0x4B), (0xE3, 0x77, 0xC2))
"""Colours for the needs of other step libraries (blue, green, orange, cyan, brown, pink)."""


def need_colour(need: str) -> RGB:
    """The need's colour: the paper's for hunger and play, else one of :data:`PALETTE` chosen
    by the name (the same in every run)."""
    known = NEED_COLOURS.get(need)
    return known if known is not None else PALETTE[zlib.crc32(need.encode()) % len(PALETTE)]


def hex_colour(need: str) -> str:
    """The need's colour as ``#rrggbb`` (for matplotlib)."""
    return "#{:02x}{:02x}{:02x}".format(*need_colour(need))


def activity_colours(library: Any) -> dict[str, RGB]:
    """Each consummatory activity of a step library (``eating``) in the colour of its need, the
    activities its processes declare served by a report of the body (``resting``) too."""
    return {p.activity: need_colour(p.need) for p in library.processes if p.activity}
