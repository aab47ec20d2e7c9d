"""Regenerates the README's images (docs/images/) from a grid run and a MuJoCo run.

Usage: python scripts/make_readme_images.py [--ticks 2000]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

import imageio.v3 as iio
import imageio_ffmpeg
import numpy as np

from embodied_pet import config, runner

IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"


def save_frame(video: Path, png: Path, index: int) -> None:
    """Save frame ``index`` of ``video`` as a PNG."""
    reader = imageio_ffmpeg.read_frames(str(video))
    w, h = next(reader)["size"]
    try:
        for i, raw in enumerate(reader):
            if i == index:
                iio.imwrite(png, np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3))
                return
    finally:
        reader.close()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=2000)
    args = p.parse_args()
    IMAGES.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for body in ("grid", "mujoco"):
            cfg = config.defaults()
            cfg.update(body=body, ticks=args.ticks)
            cfg["record"].update(video=body == "mujoco", rerun=False, video_every=10)
            cfg = config.validate(cfg)
            out = Path(tmp) / body
            runner.run(cfg, out, recorders=runner.recorders_for(cfg))
            shutil.copy(out / "fig4_needs.png", IMAGES / f"fig4_{body}.png")
            shutil.copy(out / "fig5_occurrences.png", IMAGES / f"fig5_{body}.png")
            if body == "mujoco":
                save_frame(out / "video.mp4", IMAGES / "frame.png", index=60)
    print(f"wrote images to {IMAGES}")


if __name__ == "__main__":
    main()
