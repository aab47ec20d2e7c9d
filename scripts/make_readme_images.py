"""Regenerates the README's images (docs/images/): the paper's figures of a grid run, a MuJoCo
run and a dog run, a frame of the side-by-side video of the three bodies, and a screenshot of a
validation report (headless Chromium: ``apt-get install -y chromium``; skipped when it is
missing).

Usage: python scripts/make_readme_images.py [--ticks 2000] [--seeds 0-3]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
from pathlib import Path

import imageio.v3 as iio
import imageio_ffmpeg
import numpy as np

from embodied_pet import config, gl, runner
from embodied_pet.validate import parse_seeds, validate

IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"
BODIES = ("grid", "mujoco", "dog")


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


def screenshot(html: Path, png: Path) -> bool:
    """A headless Chromium screenshot of ``html``; False if Chromium is not installed."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        return False
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                        "--disable-background-networking", "--disable-component-update",
                        "--disable-sync", "--no-first-run", f"--user-data-dir={profile}",
                        f"--screenshot={png}", "--window-size=1280,1500", html.as_uri()],
                       check=True, capture_output=True, timeout=120)
    return True


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--seeds", default="0-3", help="seeds of the validation report")
    args = p.parse_args()
    IMAGES.mkdir(parents=True, exist_ok=True)
    gl.select()
    from embodied_pet.runner.pair import compare

    with tempfile.TemporaryDirectory() as tmp:
        for body in BODIES:
            cfg = config.for_body(config.defaults(), body)
            cfg.update(body=body, ticks=args.ticks)
            cfg["record"].update(video=False, rerun=False)
            cfg = config.validate(cfg)
            out = Path(tmp) / body
            runner.run(cfg, out)
            shutil.copy(out / "fig4_needs.png", IMAGES / f"fig4_{body}.png")
            shutil.copy(out / "fig5_occurrences.png", IMAGES / f"fig5_{body}.png")
        cfg = config.validate({**config.defaults(), "ticks": 120})
        folder = compare(cfg, Path(tmp) / "compare", bodies=BODIES)
        save_frame(folder / "compare.mp4", IMAGES / "frame.png", index=120)
        report = Path(tmp) / "validation"
        validate(bodies=("grid", "mujoco"), seeds=parse_seeds(args.seeds), ticks=args.ticks,
                 out=report)
        if not screenshot(report / "report.html", IMAGES / "report.png"):
            print("chromium not found: docs/images/report.png left as it was")
    print(f"wrote images to {IMAGES}")


if __name__ == "__main__":
    main()
