"""The embodied pet in MuJoCo: models, physics, battery, odor, controller and the body.

Importing this package makes the headless default explicit before mujoco is imported: mujoco
otherwise picks GLFW, which needs a display. ``embodied_pet.gl.select`` chooses and checks the
backend properly (EGL, then OSMesa); call it first to render.
"""

import os as _os
import sys as _sys

if "mujoco" not in _sys.modules:
    _os.environ.setdefault("MUJOCO_GL", "egl")
