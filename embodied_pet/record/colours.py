"""The colour of each need, shared by the figures, the video overlay and the rerun recording."""

NEED_COLOURS: dict[str, tuple[int, int, int]] = {"hunger": (0x7B, 0x2C, 0xBF),
                                                 "play": (0xD6, 0x28, 0x28)}
"""RGB: hunger (eating) purple, play red, as in the paper's Fig. 4 and Fig. 5."""


def hex_colour(need: str) -> str:
    """The need's colour as ``#rrggbb`` (for matplotlib)."""
    return "#{:02x}{:02x}{:02x}".format(*NEED_COLOURS[need])
