"""Videos of a sweep's worst episodes, so that a failure can be watched, not only read.

Each is the whole run folder of the episode (``videos/<body>-<room>-seed<seed>/``: video.mp4,
episode.csv, trace.jsonl, figures), rendered in a fresh process that selects its own headless GL
backend; the episode is the sweep's own (same configuration, same seed, so the same episode).
"""

from __future__ import annotations

import copy
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from embodied_pet.validate.backends import spawnable_main

FRAMES = 600
"""At most this many frames per video (a frame every few ticks in long episodes): ~20 s."""


def _render(cfg: dict[str, Any], out: str) -> None:
    from embodied_pet import config, gl, runner

    if config.body_kind(cfg).gl:
        gl.select(cfg["record"]["gl"], probe=True)
    runner.run(cfg, out, recorders=runner.recorders_for(cfg))


def render_worst(report: Any, folder: Any) -> list[str]:
    """Render the worst episode of each body into ``folder``; return the videos' paths relative
    to it (or, for a video that could not be made, why)."""
    from embodied_pet.validate import worst_episodes

    made = []
    context = multiprocessing.get_context("spawn")
    with spawnable_main(), ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        for job in worst_episodes(report).values():
            cfg = copy.deepcopy(job.config)
            every = max(1, -(-cfg["ticks"] // FRAMES))
            cfg["record"].update(video=True, rerun=False, rerun_images=False, video_every=every)
            rel = f"videos/{job.name}"
            try:
                pool.submit(_render, cfg, str(Path(folder.file(rel)))).result()
            except Exception as exc:  # noqa: BLE001 - a missing video must not lose the sweep
                made.append(f"{rel}: no video ({type(exc).__name__}: {exc})")
                continue
            made.append(f"{rel}/video.mp4")
    return made
