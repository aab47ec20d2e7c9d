"""Frames from both interfaces under each headless GL backend, with no display."""

from __future__ import annotations

import ctypes.util
import json
import os
import subprocess
import sys

import pytest

HAS_OSMESA = ctypes.util.find_library("OSMesa") is not None

RENDER = r"""
import json, gymnasium
import embodied_pet.envs
from embodied_pet import gl, suite
env = gymnasium.make("embodied_pet/Pet-v0", body="mujoco", render_mode="rgb_array", ticks=5)
env.reset(seed=0)
env.step(1)
frame = env.render()
dm = suite.load(body="mujoco", pixels=True, size=(96, 64))
pixels = dm.reset().observation["pixels"]
print(json.dumps({"backend": gl.imported_backend(), "shape": list(frame.shape),
                  "dtype": str(frame.dtype), "lit": int((frame > 0).mean() * 100),
                  "pixels": list(pixels.shape), "pixels_dtype": str(pixels.dtype)}))
"""


def render_in_subprocess(backend: str) -> dict:
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PYOPENGL_PLATFORM")}
    env["MUJOCO_GL"] = backend
    done = subprocess.run([sys.executable, "-c", RENDER], env=env, capture_output=True,
                          text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.slow
@pytest.mark.parametrize("backend", [
    "egl",
    pytest.param("osmesa", marks=pytest.mark.skipif(
        not HAS_OSMESA, reason="libOSMesa is not installed (apt-get install -y libosmesa6)")),
])
def test_render_gives_an_rgb_frame_under_each_backend_with_no_display(backend: str) -> None:
    out = render_in_subprocess(backend)
    assert out["backend"] == backend
    assert out["shape"] == [240, 320, 3] and out["dtype"] == "uint8" and out["lit"] > 50
    assert out["pixels"] == [64, 96, 3] and out["pixels_dtype"] == "uint8"
