"""The embodied pet in MuJoCo: models, physics, battery, odor, controller and the body.

Importing this package makes the headless default explicit before mujoco is imported: mujoco
otherwise picks GLFW, which needs a display. ``embodied_pet.gl.select`` chooses and checks the
backend properly (EGL, then OSMesa); call it first to render.
"""

import os as _os
import sys as _sys

if "mujoco" not in _sys.modules and not _os.environ.get("MUJOCO_GL"):
    _os.environ["MUJOCO_GL"] = "egl"
    _os.environ["EMBODIED_PET_GL_DEFAULT"] = "egl"  # not the user's choice: gl.select may change it
