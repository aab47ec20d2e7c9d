"""Benchmark: the video pipeline's frames per second against raw mujoco.Renderer.render() (aim >= 0.95).

Replays the states of a real MuJoCo episode (its table rows give the HUD) and measures, in one
run with interleaved repeats (the machine's speed drifts):

- raw: ``renderer.update_scene`` + ``renderer.render()`` per state;
- pipeline: what VideoRecorder does per frame (render, draw the HUD, queue for the H.264 encoder
  thread), timed up to the closed mp4, at the same size, camera and quality;
- the raw rate of every quality preset at 640x480 and 320x240, and the HUD's cost per frame;
- a real episode's ticks per second with and without a VideoRecorder;
- the showcase's wall time: ``embodied-pet run`` with its defaults (2000 MuJoCo ticks, video at
  the default playback speed, the rerun recording, the figures), as a user runs it.

Usage: python scripts/bench_render.py [--backend egl|osmesa] [--frames N] [--repeats R]
       [--size 640x480] [--camera overview] [--quality fast] [--encoders ultrafast:1,veryfast]
       [--record]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import recorded

from embodied_pet import gl

WHAT = ("video pipeline (render, overlay, encode) fps vs. raw `mujoco.Renderer` at the same size, "
        "camera, quality (aim ≥ 0.95); raw fps per quality; the showcase's wall time")


def record_states(frames: int, seed: int) -> tuple[Any, list[Any], list[Any]]:
    """Runs a MuJoCo episode; returns it, the physics state after each tick and its HUD states."""
    import mujoco

    from embodied_pet import config, runner
    from embodied_pet.record.video_recorder import hud_state

    cfg = config.validate({**config.defaults(), "ticks": frames, "seed": seed})
    ep = runner.build(cfg, record_trace=False)
    m, d = ep.body.physics.model.ptr, ep.body.physics.data.ptr
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    states, huds = [], []
    for _ in range(frames):
        runner.step(ep)
        buf = np.empty(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, buf, spec)
        states.append(buf)
        huds.append(hud_state(ep))
    return ep, states, huds


def cpu_seconds() -> float:
    """CPU time of this process (all threads) and of its finished children (ffmpeg)."""
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


def replay(ep: Any, states: list[Any], each: Any) -> float:
    """Calls ``each(i)`` after restoring each state; returns frames per second."""
    import mujoco

    m, d = ep.body.physics.model.ptr, ep.body.physics.data.ptr
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    start = time.perf_counter()
    for i, s in enumerate(states):
        mujoco.mj_setState(m, d, s, spec)
        mujoco.mj_kinematics(m, d)
        each(i)
    return len(states) / (time.perf_counter() - start)


def pipeline_vs_raw(ep: Any, states: list[Any], huds: list[Any], size: tuple[int, int],
                    camera: str, quality: str, encoders: list[tuple[str, int | None]],
                    repeats: int) -> dict[str, Any]:
    """Raw renders against the pipeline with each (x264 preset, threads), interleaved; prints
    and returns the rates (fps per repeat), ratios and CPU ms per frame."""
    from embodied_pet.bodies.rendering import MujocoFrames
    from embodied_pet.record.hud import draw_hud
    from embodied_pet.record.video import VideoWriter

    frames = MujocoFrames(ep.body.physics, size, camera, quality)
    renderer, data, cam = frames.renderer, ep.body.physics.data.ptr, frames.camera
    raw: list[float] = []
    raw_cpu: list[float] = []
    pipe: dict[tuple[str, int | None], list[float]] = {e: [] for e in encoders}
    pipe_cpu: dict[tuple[str, int | None], list[float]] = {e: [] for e in encoders}
    hud_ms: list[float] = []

    def raw_frame(i: int) -> None:
        renderer.update_scene(data, cam)
        renderer.render()

    replay(ep, states[:10], raw_frame)  # warm up
    with tempfile.TemporaryDirectory(prefix="bench_render.") as tmp:
        for r in range(repeats):
            cpu = cpu_seconds()
            raw.append(replay(ep, states, raw_frame))
            raw_cpu.append((cpu_seconds() - cpu) / len(states) * 1e3)
            for preset, threads in encoders[r % len(encoders):] + encoders[:r % len(encoders)]:
                cpu = cpu_seconds()
                writer = VideoWriter(Path(tmp) / "bench.mp4", size, 30, preset=preset,
                                     threads=threads)
                start = time.perf_counter()
                # as VideoRecorder does: the encoder thread draws the HUD before it encodes
                replay(ep, states, lambda i, w=writer: w.write(
                    frames.render(), lambda image, hud=huds[i]: draw_hud(image, hud)))
                writer.close()
                pipe[(preset, threads)].append(len(states) / (time.perf_counter() - start))
                pipe_cpu[(preset, threads)].append((cpu_seconds() - cpu) / len(states) * 1e3)
            img = frames.render()
            fresh = [dataclasses.replace(h, tick=h.tick + (r + 1) * 100_000) for h in huds]
            t = time.perf_counter()  # new tick text every frame, as in a run (no cached sprite)
            for h in fresh:
                draw_hud(img, h)
            hud_ms.append((time.perf_counter() - t) / len(huds) * 1e3)
    frames.close()
    w, h = size
    print(f"{w}x{h} {camera} {quality}: {len(states)} frames x {repeats} interleaved repeats "
          "(median; per repeat in brackets)")
    print(f"  raw Renderer.render()            : {statistics.median(raw):6.1f} fps "
          f"[{' '.join(f'{v:.0f}' for v in raw)}]  CPU {statistics.median(raw_cpu):.1f} ms/frame")
    out: dict[str, Any] = {"size": [w, h], "camera": camera, "quality": quality,
                           "frames": len(states), "repeats": repeats, "raw_fps": raw,
                           "raw_cpu_ms": statistics.median(raw_cpu), "pipeline": {}}
    for (preset, threads), rates in pipe.items():
        ratios = [p / q for p, q in zip(rates, raw)]
        ratio = statistics.median(ratios)
        label = f"x264 {preset}, threads {threads or 'auto'}"
        print(f"  pipeline {label:24s}: {statistics.median(rates):6.1f} fps "
              f"[{' '.join(f'{v:.0f}' for v in rates)}]  ratio {ratio:.2f} "
              f"[{' '.join(f'{v:.2f}' for v in ratios)}] "
              f"{'>= 0.95 met' if ratio >= 0.95 else 'below the 0.95 aim'}")
        cpu = statistics.median(pipe_cpu[(preset, threads)])
        print(f"    CPU (python + llvmpipe + ffmpeg): {cpu:.1f} ms/frame; CPU-bound ratio "
              f"{statistics.median(raw_cpu) / cpu:.2f} (what a saturated machine would give)")
        out["pipeline"][f"{preset}:{threads or 'auto'}"] = {
            "fps": rates, "ratios": ratios, "ratio": ratio, "cpu_ms": cpu,
            "cpu_bound_ratio": statistics.median(raw_cpu) / cpu}
    print(f"  HUD                              : {statistics.median(hud_ms):6.2f} ms/frame")
    out["hud_ms"] = statistics.median(hud_ms)
    return out


def presets(ep: Any, states: list[Any], repeats: int) -> dict[str, dict[str, float]]:
    """Raw fps of every quality preset at two sizes; prints and returns the medians, by quality
    and size (``"640x480"``)."""
    from embodied_pet.bodies.rendering import QUALITIES, MujocoFrames

    sizes = ((640, 480), (320, 240))
    results: dict[tuple[str, tuple[int, int]], list[float]] = {}
    sources = {(q, s): MujocoFrames(ep.body.physics, s, "overview", q)
               for q in QUALITIES for s in sizes}
    for _ in range(repeats):
        for key, src in sources.items():
            results.setdefault(key, []).append(replay(ep, states, lambda i, src=src: src.render()))
    print("raw fps per quality preset (overview camera, median):")
    print("  quality      640x480   320x240")
    for q in QUALITIES:
        print(f"  {q:10s} " + " ".join(f"{statistics.median(results[(q, s)]):9.1f}" for s in sizes))
    for src in sources.values():
        src.close()
    return {q: {f"{s[0]}x{s[1]}": statistics.median(results[(q, s)]) for s in sizes}
            for q in QUALITIES}


def episode_rates(ticks: int, size: tuple[int, int], repeats: int) -> dict[str, Any]:
    """A real episode's ticks/s without and with a VideoRecorder; prints and returns them."""
    from embodied_pet import config, runner
    from embodied_pet.record.video_recorder import VideoRecorder
    from embodied_pet.runner.folder import RunFolder

    def rate(video: bool) -> float:
        cfg = config.validate({**config.defaults(), "ticks": ticks})
        ep = runner.build(cfg, record_trace=False)
        with tempfile.TemporaryDirectory() as tmp, RunFolder(Path(tmp) / "run") as folder:
            rec = VideoRecorder(size=size) if video else None
            if rec:
                rec.start(ep, folder)
            start = time.perf_counter()
            for _ in range(ticks):
                runner.step(ep)
                if rec:
                    rec.on_tick(ep)
            if rec:
                rec.finish(ep)
            return ticks / (time.perf_counter() - start)

    off, on = [], []
    for _ in range(repeats):
        off.append(rate(False))
        on.append(rate(True))
    print(f"real episode, {ticks} ticks: {statistics.median(off):.1f} ticks/s without video, "
          f"{statistics.median(on):.1f} with VideoRecorder {size[0]}x{size[1]} fast "
          f"(ratio {statistics.median(on) / statistics.median(off):.2f})")
    return {"ticks": ticks, "repeats": repeats, "without_video": statistics.median(off),
            "with_video": statistics.median(on),
            "ratio": statistics.median(on) / statistics.median(off)}


def showcase_seconds() -> float:
    """Wall time of ``embodied-pet run`` with its defaults, in a fresh process."""
    import subprocess
    import sys

    with tempfile.TemporaryDirectory(prefix="bench_showcase.") as tmp:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "embodied_pet.cli", "run", "--quiet", "--out",
                        str(Path(tmp) / "run")], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - start


def pipeline_ratio(results: dict[str, Any]) -> float:
    """The pipeline's fps over the raw renderer's, median over the repeats, with the first
    encoder measured (the VideoRecorder's by default)."""
    return float(next(iter(results["pipeline"]["pipeline"].values()))["ratio"])


def balanced_slowdown(results: dict[str, Any]) -> float:
    """How many times slower ``balanced`` renders than ``fast`` (raw, 640x480)."""
    rates = results["presets"]
    return float(rates["fast"]["640x480"] / rates["balanced"]["640x480"])


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the pipeline/raw ratio, the raw fps per quality, the showcase."""
    pipe = results["pipeline"]
    first = next(iter(pipe["pipeline"].values()))
    w, h = pipe["size"]
    cell = (f"median {first['ratio']:.2f}, per repeat {min(first['ratios']):.2f}–"
            f"{max(first['ratios']):.2f} (SCHED_IDLE encoder, overlay in the encoder thread; "
            f"{pipe['quality']} {w}x{h}, {statistics.median(pipe['raw_fps']):.0f} fps raw)")
    if results.get("presets"):
        cell += "; raw 640x480: " + ", ".join(
            f"{q} {r['640x480']:.0f} fps" for q, r in results["presets"].items())
    if results.get("showcase_s") is not None:
        cell += f"; showcase {results['showcase_s']:.0f} s"
    return cell


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--backend", choices=gl.BACKENDS, default=None, help="default: MUJOCO_GL or auto")
    p.add_argument("--frames", type=int, default=120)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--size", default="640x480")
    p.add_argument("--camera", default="overview")
    p.add_argument("--quality", default="fast")
    p.add_argument("--encoders", default="ultrafast:1",
                   help="comma-separated x264 PRESET[:THREADS] to compare (default ultrafast:1, "
                        "the VideoRecorder's)")
    p.add_argument("--no-presets", action="store_true", help="skip the per-quality table")
    p.add_argument("--no-episode", action="store_true", help="skip the real-episode rates")
    p.add_argument("--no-showcase", action="store_true", help="skip timing the showcase run")
    recorded.add_flag(p)
    args = p.parse_args()
    size = tuple(int(v) for v in args.size.lower().split("x"))
    start = time.perf_counter()
    info = gl.select(args.backend)
    load_start = os.getloadavg()[0]
    print(f"GL backend {info.backend}: {info.renderer} ({info.vendor}); probe "
          f"{time.perf_counter() - start:.2f} s; load average {load_start:.1f} on "
          f"{os.cpu_count()} CPUs (other processes skew fps; the CPU-bound ratio less so)")
    ep, states, huds = record_states(args.frames, seed=0)
    encoders = [(e.split(":")[0], int(e.split(":")[1]) if ":" in e else None)
                for e in args.encoders.split(",")]
    results: dict[str, Any] = {
        "backend": info.backend, "renderer": info.renderer, "frames": args.frames,
        "repeats": args.repeats, "encoders": args.encoders, "load_at_start": load_start,
        "pipeline": pipeline_vs_raw(ep, states, huds, size, args.camera,  # type: ignore[arg-type]
                                    args.quality, encoders, args.repeats),
        "presets": None, "episode": None, "showcase_s": None}
    if not args.no_presets:
        results["presets"] = presets(ep, states[: max(20, args.frames // 3)],
                                     max(1, args.repeats // 2))
    if not args.no_episode:
        results["episode"] = episode_rates(args.frames, size,  # type: ignore[arg-type]
                                           max(1, args.repeats // 2))
    if not args.no_showcase:
        results["showcase_s"] = showcase_seconds()
        print(f"showcase (embodied-pet run, defaults): {results['showcase_s']:.1f} s wall "
              "(aim: within 30 s on 2 cores)")
    results["load_at_end"] = os.getloadavg()[0]
    print(f"load average at the end {results['load_at_end']:.1f}")
    if args.record:
        recorded.record("bench_render", results)


if __name__ == "__main__":
    main()
