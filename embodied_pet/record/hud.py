"""The heads-up overlay drawn onto video frames: need bars with threshold ticks, process, step, time.

The overlay occupies a strip at the top of the frame (:func:`layout` gives its geometry for a
frame size and the needs shown; it is computed once per size). Need bars use the figures' colours
(hunger purple, play red); a white tick marks each threshold level, a wide yellow one a threshold
the need crossed a moment ago; the bar of the active process's need has a white frame. The last
row says *why*: the latest conflict and what the step did about it, for a few seconds.
Text uses Pillow's default font at a size that scales with the frame width (legible from
320x240). Drawing touches only the strip: about 0.3-0.6 ms per 640x480 frame.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from embodied_pet.colours import need_colour

NEED_ORDER = ("hunger", "play")
"""The paper's needs, the default bars."""
TEXT = (240, 240, 240)
DIM = (150, 150, 150)
BAR_BACK = (45, 45, 45)
CROSSED = (255, 214, 0)
WHY = (255, 190, 120)


@dataclass(frozen=True)
class HudState:
    """What the overlay shows for one frame.

    Attributes:
        needs: need name -> level in [0, 1], one bar each in this order.
        thresholds: need name -> the arbiter's threshold levels for it.
        active: the active process's name, or None when none is active.
        active_need: the need of the active process (its bar is framed); None: ``active``.
        step: the executing step path (``play/S4/S3:p3+p6``).
        tick: the agent tick.
        time: simulated time in s.
        activity: what the agent did in the tick, as the episode table says it: the body's
            report (``eating``, ``playing``, ``moving``, ``idle``), or the active process's own
            activity where the library declares that the report serves it (``resting`` at a
            dock), or a derived need's (``exploring``); see ``Agent.activity``.
    """

    needs: Mapping[str, float]
    thresholds: Mapping[str, Sequence[float]]
    active: str | None
    step: str
    tick: int
    time: float
    activity: str = ""
    active_need: str | None = None
    why: str = ""
    crossed: Mapping[str, Sequence[float]] = dataclasses.field(default_factory=dict)
    chain: tuple[str, ...] = ()


@dataclass(frozen=True)
class Layout:
    """Geometry of the overlay for one frame size (pixels; boxes are x0, y0, x1, y1, exclusive).

    Attributes:
        height: rows of the frame the strip covers.
        font_px: font size.
        rows: y of each text row's top: one per need (at least two), then the step row and
            the why row.
        bars: need name -> the bar's box.
        values_x: x where each bar's value text starts.
        right_x: x where the right column's text starts.
    """

    height: int
    font_px: int
    rows: tuple[int, ...]
    bars: dict[str, tuple[int, int, int, int]]
    values_x: int
    right_x: int


@functools.lru_cache(maxsize=8)
def font(px: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """Pillow's default font at ``px`` pixels (cached; the bitmap font without FreeType)."""
    try:
        return ImageFont.load_default(size=px)
    except (TypeError, ValueError, OSError):  # Pillow without FreeType
        return ImageFont.load_default()


@functools.lru_cache(maxsize=8)
def layout(size: tuple[int, int], needs: tuple[str, ...] = NEED_ORDER) -> Layout:
    """The overlay's geometry for a (width, height) frame with a bar for each of ``needs``."""
    w, _ = size
    px = max(10, round(w / 46))
    pad = max(2, px // 4)
    row_h = px + pad + 1
    rows = tuple(pad + i * row_h for i in range(max(2, len(needs)) + 2))
    f = font(px)
    label_w = int(max(f.getlength(f"{need} ") for need in (*needs, "hunger"))) + pad
    value_w = int(f.getlength(" 0.00")) + pad
    col_w = w // 2
    bar_h = max(6, round(px * 0.75))
    bars = {}
    for i, need in enumerate(needs):
        top = rows[i] + (row_h - pad - bar_h) // 2 + 1
        bars[need] = (pad + label_w, top, col_w - value_w, top + bar_h)
    return Layout(pad + len(rows) * row_h, px, rows, bars, col_w - value_w + pad + 1,
                  col_w + 2 * pad)


@functools.lru_cache(maxsize=512)
def _fit(text: str, px: int, width: int) -> str:
    """``text`` cut at the end with an ellipsis so that it is at most ``width`` pixels wide."""
    f = font(px)
    if f.getlength(text) <= width:
        return text
    lo, hi = 0, len(text)
    while lo < hi:  # the longest prefix that fits with "..."
        mid = (lo + hi + 1) // 2
        if f.getlength(text[:mid] + "...") <= width:
            lo = mid
        else:
            hi = mid - 1
    return text[:lo] + "..."


@functools.lru_cache(maxsize=1024)
def _sprite(text: str, px: int, colour: tuple[int, int, int]) -> np.ndarray:
    """``text`` rendered once in ``colour`` on black, (h, w, 3) uint8, for max-blending."""
    f = font(px)
    ascent, descent = f.getmetrics() if hasattr(f, "getmetrics") else (px, 0)
    img = Image.new("L", (max(1, int(f.getlength(text)) + 1), ascent + descent))
    ImageDraw.Draw(img).text((0, 0), text, fill=255, font=f)
    alpha = np.asarray(img, dtype=np.uint16)[..., None]
    return (alpha * np.array(colour, dtype=np.uint16) // 255).astype(np.uint8)


def _text(strip: np.ndarray, x: float, y: int, text: str, px: int,
          colour: tuple[int, int, int], width: float | None = None) -> int:
    """Draws ``text`` (cut to ``width`` pixels) at (x, y) of ``strip``; returns its width."""
    if width is not None:
        text = _fit(text, px, int(width))
    sprite = _sprite(text, px, colour)
    x = int(x)
    h = min(sprite.shape[0], strip.shape[0] - y)
    w = min(sprite.shape[1], strip.shape[1] - x)
    if h > 0 and w > 0:
        region = strip[y:y + h, x:x + w]
        np.maximum(region, sprite[:h, :w], out=region)
    return sprite.shape[1]


def draw_hud(frame: np.ndarray, state: HudState) -> np.ndarray:
    """Draws the overlay into the top strip of ``frame`` (in place) and returns ``frame``.

    Args:
        frame: an (H, W, 3) uint8 RGB image, at least 160 pixels wide.
        state: what to show.

    Raises:
        ValueError: a frame that is not (H, W, 3) uint8 or too small for the strip.
    """
    if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
        raise ValueError(f"HUD frame must be (H, W, 3) uint8, got {frame.shape} {frame.dtype}")
    h, w = frame.shape[:2]
    lay = layout((w, h), tuple(state.needs))
    if w < 160 or h < 2 * lay.height:
        raise ValueError(f"HUD needs a frame of at least 160x{2 * lay.height}, got {w}x{h}; "
                         "render at 320x240 or larger")
    strip = frame[:lay.height]
    np.right_shift(strip, 2, out=strip)  # darken the scene under the text to a quarter
    px, pad = lay.font_px, lay.rows[0]
    tick_w = max(1, px // 7)
    framed = state.active_need or state.active
    for i, need in enumerate(state.needs):
        x0, y0, x1, y1 = lay.bars[need]
        active = framed == need
        value = min(max(float(state.needs[need]), 0.0), 1.0)
        _text(strip, pad, lay.rows[i], need, px, TEXT if active else DIM)
        strip[y0 - 1:y1 + 1, x0 - 1:x1 + 1] = TEXT if active else BAR_BACK  # the frame
        strip[y0:y1, x0:x1] = BAR_BACK
        strip[y0:y1, x0:x0 + round(value * (x1 - x0))] = need_colour(need)
        crossed = state.crossed.get(need, ())
        for level in state.thresholds.get(need, ()):
            hot = any(abs(level - c) < 1e-9 for c in crossed)
            width, grow = (3 * tick_w, 3) if hot else (tick_w, 2)
            tx = x0 + round(min(max(level, 0.0), 1.0) * (x1 - x0)) - width // 2
            strip[max(0, y0 - grow):y1 + grow, max(0, tx):tx + width] = CROSSED if hot else 255
        _text(strip, lay.values_x, lay.rows[i], f"{value:.2f}", px, TEXT)
    right_w = w - lay.right_x - pad
    _text(strip, lay.right_x, lay.rows[0], f"tick {state.tick}   t {state.time:.1f} s", px, TEXT,
          right_w)
    lx = lay.right_x + _text(strip, lay.right_x, lay.rows[1], "process ", px, DIM)
    colour = _bright(need_colour(framed) if framed else TEXT)
    activity = f" \u00b7 {state.activity}" if state.activity else ""
    _text(strip, lx, lay.rows[1], f"{state.active or 'none'}{activity}", px, colour,
          right_w - (lx - lay.right_x))
    if state.chain:
        _chain(strip, pad, lay.rows[-2], state, px, w - pad)
    else:
        _text(strip, pad, lay.rows[-2], f"step {state.step or '-'}", px, TEXT, w - 2 * pad)
    if state.why:
        _text(strip, pad, lay.rows[-1], f"why {state.why}", px, WHY, w - 2 * pad)
    return frame


def _chain(strip: np.ndarray, x: int, y: int, state: HudState, px: int, right: int) -> None:
    """``step S0 S1 S2 S3 :p3+p5``: the process's steps, the running ones bright."""
    path, _, moves = state.step.partition(":")
    running = set(path.split("/")[1:])
    x += _text(strip, x, y, "step ", px, DIM)
    for name in state.chain:
        if x >= right:
            return
        x += _text(strip, x, y, f"{name} ", px, TEXT if name in running else DIM)
    if moves and x < right:
        _text(strip, x, y, f":{moves}", px, WHY, right - x)


def _bright(rgb: tuple[int, int, int]) -> tuple[int, int, int]:
    """A lighter shade of a need colour, readable as text on the dark strip."""
    return (min(255, rgb[0] + (255 - rgb[0]) // 2), min(255, rgb[1] + (255 - rgb[1]) // 2),
            min(255, rgb[2] + (255 - rgb[2]) // 2))
