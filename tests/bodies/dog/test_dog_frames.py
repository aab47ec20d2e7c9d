"""The dog renders the same frames with EGL and with OSMesa (both on the CPU, headless)."""

from __future__ import annotations

import ctypes.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HAS_OSMESA = ctypes.util.find_library("OSMesa") is not None

RENDER = r"""
import sys, numpy as np
from embodied_pet import gl
gl.select(sys.argv[1])
from embodied_pet.bodies.dog.body import DogBody
from embodied_pet.bodies.dog.settings import DogSettings
from embodied_pet.bodies.rendering import MujocoFrames
body = DogBody(DogSettings(), seed=int(sys.argv[3]))
body._movement.initiate((1, 1))
body.tick()  # mid-room, legs in their stance after a move
frames = []
for camera in ("overview", "quadruped/x", "quadruped/egocentric"):
    source = MujocoFrames(body.physics, (160, 120), camera, "fast")
    frames.append(source.render())
    source.close()
body.close()
np.save(sys.argv[2], np.stack(frames))
"""


def _frames(backend: str, path: Path, seed: int) -> np.ndarray:
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    done = subprocess.run([sys.executable, "-c", RENDER, backend, str(path), str(seed)], env=env,
                          capture_output=True, text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr
    return np.load(path)


@pytest.mark.skipif(not HAS_OSMESA, reason="libOSMesa is not installed "
                                           "(apt-get install -y libosmesa6)")
def test_egl_and_osmesa_give_the_same_frames_of_the_dog(tmp_path):
    egl = _frames("egl", tmp_path / "egl.npy", seed=5)
    osmesa = _frames("osmesa", tmp_path / "osmesa.npy", seed=5)
    assert egl.shape == (3, 120, 160, 3) and egl.std() > 10  # a picture, not a blank buffer
    assert not np.array_equal(egl[0], egl[1])  # three cameras, three views
    np.testing.assert_array_equal(egl, osmesa)
